"""
How long the integrator keeps a Jacobian: what each age costs in counts, and in accuracy.

A Rosenbrock-W method keeps its order with any Jacobian, so one may be kept for several
steps (``rosenbrock.Tableau.jacobian_age``: 16 for ROS2 and ROS34PW2, 4 for ROS3PW); a
step that fails with an older one renews it at once.  For a case of the MoorDyn
comparison (``--case``: the matched model, start state and cached reference of
bench/compare_moordyn.py) and each of ``--methods`` at the default tolerances (or
``--rtol``), one run over the case's window per age of ``--ages`` (the method's tableau
with that age) reports the steps, rejected tries, right-hand sides, Jacobians and
factorizations, the RMS of the buoy-end tensions against the reference over the
accuracy window, and the CPU seconds of the run (the compiled Stepper, called every
``--tick`` as the node calls it every tick).  It needs ``moordyn`` (the case's setup is
the comparison's, MoorDyn's static state included).  The counts are exact and do not
depend on the machine; the CPU time of one run does (pair runs, or weigh the counts with
bench/kernel_costs.py's costs per call).

Run from the repository root: ``python bench/jacobian_age.py --case fine_8x100`` (the
first run compiles for a minute or two; ``--help``).
"""
import argparse
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import compare_moordyn  # noqa: E402
import moordyn_cases  # noqa: E402
import numpy as np  # noqa: E402
import report  # noqa: E402

from buoy_mooring_ros.model import integrate  # noqa: E402
from buoy_mooring_ros.model import rosenbrock  # noqa: E402


def run(case: dict, method: str, age: int, rtol: float = None) -> dict:
    """
    Run ``method`` with Jacobians kept ``age`` steps over the window; return its figures.

    ``rtol`` = atol, by default the model's configuration.
    """
    model, y0, ticks = case['model'], case['y0'], case['ticks']
    shipped = rosenbrock.METHODS[method]
    rosenbrock.METHODS[method] = shipped._replace(jacobian_age=age)
    try:        # the Stepper takes its tableau from METHODS when it starts
        stepper = integrate.Stepper(model, y0, method=method, rtol=rtol, atol=rtol)
    finally:
        rosenbrock.METHODS[method] = shipped
    if stepper._tableau.jacobian_age != age:     # a floor steps with another method
        raise RuntimeError(f'{method} stepped with another tableau: the case sets a floor')
    start = time.process_time()
    states = [y0] + [stepper.advance_to(t).copy() for t in ticks[1:]]
    cpu = time.process_time() - start
    scalars = stepper._state.scalars
    tensions = compare_moordyn.buoy_tensions(model, ticks, np.array(states))
    return {'steps': stepper.n_steps, 'rejected': int(scalars[rosenbrock.REJECTED]),
            'nfev': stepper.nfev, 'njev': stepper.njev, 'nlu': int(scalars[rosenbrock.NLU]),
            'cpu': cpu, 'rms': compare_moordyn.error(case, tensions[1:])}


def main(argv=None) -> int:
    """Run every method and age once and print their table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--case', default='paper_11', choices=list(moordyn_cases.CASES))
    parser.add_argument('--methods', nargs='+', default=['ROS34PW2', 'ROS3PW'],
                        choices=list(rosenbrock.METHODS))
    parser.add_argument('--ages', nargs='+', type=int, default=[4, 8, 16, 64])
    parser.add_argument('--rtol', type=float, default=None,
                        help='rtol = atol of every run (default: the tolerances of the file)')
    compare_moordyn.add_case_arguments(parser)
    args = parser.parse_args(argv)
    if min(args.ages) < 1:
        parser.error('--ages: every age must be at least 1 step')
    print(report.header('Jacobian age (bench/jacobian_age.py)', [sys.argv[0], *sys.argv[1:]]),
          flush=True)
    case = compare_moordyn.setup_case(args.case, args)
    compare_moordyn.warm_up(case['model'], case['y0'],
                            argparse.Namespace(warmup=0.5, tick=args.tick))   # compiles
    tolerances = 'default tolerances' if args.rtol is None else f'rtol = atol {args.rtol:g}'
    print(f'\n{args.case}, {case["seconds"]:g} s, {tolerances}; RMS over '
          f'{case["accuracy"]:g} s\n')
    print('| method | age (steps) | steps | rejected | rhs | Jacobians | factorizations '
          '| RMS (N) | CPU s |')
    print('|---|---|---|---|---|---|---|---|---|')
    for method in args.methods:
        for age in args.ages:
            r = run(case, method, age, args.rtol)
            shipped = ' (shipped)' if age == rosenbrock.METHODS[method].jacobian_age else ''
            print(f'| {method} | {age}{shipped} | {r["steps"]} | {r["rejected"]} | '
                  f'{r["nfev"]} | {r["njev"]} | {r["nlu"]} | {r["rms"]:.3g} | '
                  f'{r["cpu"]:.3g} |', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
