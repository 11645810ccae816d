"""
Wall time of the static solve with touchdown: 3 lines x 50 masses, 8 lines x 100 masses.

Issue #21's targets: under 1 s and under 5 s.  The system is a standard mooring,
bench/cases/standard/chain_200m_60.yaml (studless chain from a vessel in 200 m of water,
60 % of each line on the seabed), with its lines cut into the masses asked for and, for
8 lines, its line l1 repeated every 45 degrees.  Timed: ``equilibrium.solve`` (the
catenary start and the lumped-mass solve, the buoy held), after a first solve that
compiles the kernels; the median of ``--repeats`` solves, and whether Newton's iteration
converged by itself (else its trust-region fallback ran).

Run from the repository root::

    .venv/bin/python bench/static_timings.py
    .venv/bin/python bench/static_timings.py --repeats 9 --case OTHER_CASE.yaml
"""
import argparse
import math
from pathlib import Path
import statistics
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from many_masses import newton_outcomes  # noqa: E402 (bench/, the script's folder)

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.interface import parameters  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

CASE = Path(__file__).resolve().parent / 'cases' / 'standard' / 'chain_200m_60.yaml'
SIZES = ((3, 50), (8, 100))
"""(lines, masses per line) of the issue's two targets."""


def flat_params(path: Path, lines: int, masses: int) -> dict:
    """Return the file's flat parameters with ``lines`` copies of l1, ``masses`` each."""
    flat = parameter_files.load_parameter_file(path)
    first = {key[len('line.l1.'):]: value for key, value in flat.items()
             if key.startswith('line.l1.')}
    for key in [key for key in flat if key.startswith('line.')]:
        del flat[key]
    names = [f'l{k + 1}' for k in range(lines)]
    for k, name in enumerate(names):
        angle = 2.0 * math.pi * k / lines
        c, s = math.cos(angle), math.sin(angle)
        for key, value in first.items():
            flat[f'line.{name}.{key}'] = value
        arm, radius = first['attachment'][0], first['end_point'][0]
        flat[f'line.{name}.attachment'] = [arm * c, arm * s, 0.0]
        flat[f'line.{name}.end_point'] = [radius * c, radius * s, 0.0]
        flat[f'line.{name}.masses'] = masses
    flat['lines'] = names
    return flat


def time_solve(model: MooringModel, repeats: int) -> tuple:
    """Return (median s, all times s, Newton converged every time, residual N)."""
    with newton_outcomes() as converged:
        equilibrium.solve(model, hold_buoy=True)        # compiles the kernels
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            result = equilibrium.solve(model, hold_buoy=True)
            times.append(time.perf_counter() - start)
    return statistics.median(times), times, all(converged), result.residual


def main() -> None:
    """Print a Markdown table of the timings."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--case', type=Path, default=CASE, help='parameter file (its l1)')
    parser.add_argument('--repeats', type=int, default=5, help='timed solves (default 5)')
    args = parser.parse_args()
    print(f'case {args.case.name}, median of {args.repeats} solves after a first one')
    print('| lines x masses | target s | median s | all s | Newton converged | residual N |')
    print('| --- | --- | --- | --- | --- | --- |')
    for (lines, masses), target in zip(SIZES, (1.0, 5.0)):
        model = MooringModel(parameters.from_params(flat_params(args.case, lines, masses)))
        median, times, converged, residual = time_solve(model, args.repeats)
        print(f'| {lines} x {masses} | {target:g} | {median:.3f} | '
              f'{", ".join(f"{t:.3f}" for t in times)} | {"yes" if converged else "no"} '
              f'| {residual:.3g} |', flush=True)


if __name__ == '__main__':
    main()
