"""
What the static solve's relaxation costs: config/surface_buoy.yaml on slack 160 m chains.

Per number of masses a line (``--masses``): the simulated seconds of dynamics the static
solve runs before it finds the rest state in the file's 0.2 m/s current
(:mod:`buoy_mooring_ros.model.relaxation`), how it found it (the residual within the
tolerance, or Newton's method from the relaxed state), the residual, the wall time of
the whole solve (its failed Newton and least-squares starts included), and how far G
moves over ``--seconds`` of calm water after it; ``--friction 0`` relaxes without the
friction's damping.  docs/model.md, "A slack chain in a current".

Run from the repository root: ``python bench/relaxation_start.py`` (``--help``).  The
first run compiles the model (a minute or two).
"""
import argparse
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
import report  # noqa: E402

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model import integrate  # noqa: E402
from buoy_mooring_ros.model import outputs  # noqa: E402
from buoy_mooring_ros.model import relaxation  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

FILE = Path(__file__).resolve().parents[1] / 'config' / 'surface_buoy.yaml'
SLACK = {f'line.c{i}.length': 160.0 for i in (1, 2, 3)}


def main(argv=None) -> int:
    """Time the solve per number of masses and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--masses', type=int, nargs='+', default=[4, 20])
    parser.add_argument('--seconds', type=float, default=60.0,
                        help='simulated s of calm water after the solve')
    parser.add_argument('--friction', type=float, default=relaxation.FRICTION,
                        help='relaxation.FRICTION (0: relax without damping)')
    args = parser.parse_args(argv)
    relaxation.FRICTION = args.friction
    rows = []
    for masses in args.masses:
        overrides = {**SLACK, **{f'line.c{i}.masses': masses for i in (1, 2, 3)},
                     'waves.spectrum.hs': 0.0}
        model = MooringModel(parameter_files.load_system(FILE, overrides))
        start = time.perf_counter()
        try:
            solution = equilibrium.solve(model)
        except equilibrium.EquilibriumError as error:
            why = str(error).split('; ')[-1].split('. In the node')[0]
            rows.append([masses, 'refused', why, '',
                         f'{time.perf_counter() - start:.1f} s', ''])
            continue
        wall = time.perf_counter() - start
        stepper = integrate.Stepper(model, solution.state)
        before = outputs.snapshot(model, 0.0, solution.state).position
        after = outputs.snapshot(model, args.seconds, stepper.advance_to(args.seconds)).position
        how = ('residual within the tolerance' if solution.iterations == 1
               else "Newton's method from the relaxed state")
        rows.append([masses, f'{solution.relaxed:g} s', how, f'{solution.residual:.3g} N',
                     f'{wall:.1f} s', f'{np.abs(after - before).max():.2g} m'])
    print(report.header('The static solve on slack chains in a current'))
    print(report.table(['masses a line', 'dynamics before the rest', 'how',
                        'largest force residual', 'wall time of the solve',
                        f'G moves over {args.seconds:g} s'], rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
