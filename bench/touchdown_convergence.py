"""
Convergence of the static solve with touchdown in the number of lumped masses.

The cases of test/test_seabed_catenary.py (their parameters and closed forms are imported
from it): the 410 m chain in 50 m of water (Jonkman's (2007) elastic catenary with seabed
friction, C_B 0 and 1) and, with ``--pieces``, the chain-polyester-chain line with its
clump (the piecewise catenary).  Each is solved by :func:`equilibrium.solve` with the
fairlead held, for each number of masses (``--masses``, or the sections' segments times
each of ``--refine``); printed per run: n, the errors dH and dV (N) of the fairlead
forces against the closed form, and dH n^2 / H, dV n^2 / V (the coefficients of the
O(1/n^2) error, which change sign with where the touchdown falls between two masses).
"""

import argparse
from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'test'))

import numpy as np  # noqa: E402
import test_seabed_catenary as cases  # noqa: E402

from buoy_mooring_ros.interface import parameters  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model import seabed_catenary  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402


def exact(params: dict, friction: float, pieces: bool) -> np.ndarray:
    """Return the closed form's fairlead (H, V) (N) of the case of ``params``."""
    line = equilibrium.catenary_line(MooringModel(parameters.from_params(params)), 0)
    if pieces:
        line = seabed_catenary.Line(line.length, line.weight, line.stiffness,
                                    line.point_weight, friction)
        return cases.closed_form(lambda f: cases.piecewise_span(f, line),
                                 np.array([cases.PIECE_SPAN, cases.PIECE_HEIGHT]),
                                 (2.5e5, 1.2e5))[0]
    w, ea = float(line.weight[0]), float(line.stiffness[0])
    return cases.closed_form(lambda f: cases.jonkman_span(f, cases.LENGTH, w, ea, friction),
                             np.array([cases.SPAN, cases.DEPTH]), (8e5, 5e5))[0]


def main() -> None:
    """Print the convergence table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--masses', type=int, nargs='+',
                        default=[10, 20, 40, 80, 160, 320])
    parser.add_argument('--pieces', action='store_true',
                        help='the chain-polyester-chain line with its clump')
    parser.add_argument('--refine', type=int, nargs='+', default=[1, 2, 4, 8, 16])
    parser.add_argument('--friction', type=float, nargs='+', default=[0.0, 1.0])
    args = parser.parse_args()
    print(f'{"C_B":>4} {"n":>5} {"dH (N)":>10} {"dV (N)":>10} {"dH n^2/H":>9} '
          f'{"dV n^2/V":>9}')
    for friction in args.friction:
        runs = args.refine if args.pieces else args.masses
        reference = None
        for run in runs:
            params = (cases.pieces_params(run, friction) if args.pieces
                      else cases.chain_params(run, friction))
            if reference is None:
                reference = exact(params, friction, args.pieces)
            model = MooringModel(parameters.from_params(params))
            n = model.config.lines[0].masses
            error = cases.held_forces(model) - reference
            scaled = error * n**2 / reference
            print(f'{friction:4.1f} {n:5d} {error[0]:10.1f} {error[1]:10.1f} '
                  f'{scaled[0]:9.2f} {scaled[1]:9.2f}')


if __name__ == '__main__':
    main()
