"""
Start-up with many lumped masses per line: the static solve and the first steps.

The limit ``line.<name>.masses`` (``schema.MAX_MASSES``) is the number of masses per line
up to which the node and the offline command start in seconds.  This benchmark measures,
on every shipped parameter file with every line cut into ``--masses`` masses and
``initial_state: equilibrium``, the wall time of building the run
(:class:`buoy_mooring_ros.simulation.Simulation`: the model, the static solve, the
stepper) and of its first 0.1 simulated seconds, and whether the static solve's Newton
iteration converged by itself (else its slower trust-region fallback ran).  The schema's
maximum is lifted for the measurement, so that counts above it can be timed.

Run from the repository root (a few minutes; numba's cache warm)::

    .venv/bin/python bench/many_masses.py
    .venv/bin/python bench/many_masses.py --masses 200 500 1000 --markdown docs/benchmarks.md
"""
import argparse
import contextlib
import dataclasses
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import report  # noqa: E402

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.interface import parameters  # noqa: E402
from buoy_mooring_ros.model import sparse_newton  # noqa: E402
from buoy_mooring_ros.simulation import Simulation  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIRST_STEPS = 0.1
"""s: simulated time of the first steps timed after the start."""


def lift_mass_limit() -> None:
    """Let from_params accept any number of masses (the measurement goes beyond it)."""
    spec = parameters._LINE['masses']
    parameters._LINE['masses'] = dataclasses.replace(spec, maximum=None)


@contextlib.contextmanager
def newton_outcomes():
    """Record, in the list yielded, whether each static solve's Newton iteration converged."""
    newton = sparse_newton.solve
    converged = []

    def recorded(*args, **kwargs):
        result = newton(*args, **kwargs)
        converged.append(result is not None)
        return result

    sparse_newton.solve = recorded
    try:
        yield converged
    finally:
        sparse_newton.solve = newton


def measure(path: Path, masses: int) -> list:
    """Return [file, masses, lines, start s, first steps s, Newton converged] of one run."""
    flat = parameter_files.load_parameter_file(path)
    for line in flat['lines']:
        flat[f'line.{line}.masses'] = masses
    flat['initial_state'] = 'equilibrium'
    system = parameters.from_params(flat)
    with newton_outcomes() as converged:
        start = time.perf_counter()
        sim = Simulation(system)
        built = time.perf_counter() - start
        sim.advance(FIRST_STEPS)
        stepped = time.perf_counter() - start - built
    return [path.name, masses, len(system.lines), f'{built:.2f}', f'{stepped:.2f}',
            'yes' if all(converged) else 'no (fallback)']


def main() -> None:
    """Parse the arguments, run the measurements and print or write the table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--masses', type=int, nargs='+', default=[100, 200, 500, 1000])
    parser.add_argument('--files', nargs='+', type=Path,
                        default=sorted((ROOT / 'config').glob('*.yaml')))
    parser.add_argument('--markdown', type=Path, help='write the table into this file')
    args = parser.parse_args()
    lift_mass_limit()
    rows = []
    for path in args.files:
        for masses in args.masses:
            rows.append(measure(path, masses))
            print(' '.join(str(cell) for cell in rows[-1]), flush=True)
    text = (report.header('Start-up with many masses per line') + '\n' + report.table(
        ['file', 'masses per line', 'lines', 'start s', f'first {FIRST_STEPS:g} s s',
         'Newton converged'], rows))
    if args.markdown:
        report.write_markdown(args.markdown, text, Path(__file__).name)
    else:
        print(text)


if __name__ == '__main__':
    main()
