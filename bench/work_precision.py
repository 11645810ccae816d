"""
Work against accuracy: what each tolerance of each integrator costs, and buys, on a case.

For a case of the MoorDyn comparison (``--case``: the matched model, start state and
cached reference of bench/compare_moordyn.py) one run per entry of ``--runs``
(``METHOD:RTOL``, rtol = atol; ``METHOD:default`` the file's tolerances) over the case's
window, with the shipped step control and Jacobian age, reports the steps, rejected
tries, right-hand sides, Jacobians and factorizations, the RMS of the buoy-end tensions
against the reference over the accuracy window, and the CPU seconds of the compiled
Stepper's run (:func:`jacobian_age.run`).  The counts are exact and do not depend on the
machine, so two commits (a worktree each) compare at equal accuracy by their counts,
weighed by bench/kernel_costs.py's CPU per call if wanted; the CPU time of one run
depends on the machine's load.

Run from the repository root with ``moordyn`` installed (the case's setup is the
comparison's): ``python bench/work_precision.py --case paper_11 --runs ROS34PW2:2e-5
ROS34PW2:default ROS34PW2:1e-4 ROS3PW:1e-3`` (the first run compiles for a minute or
two; ``--help``).
"""
import argparse
import math
from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import compare_moordyn  # noqa: E402
import jacobian_age  # noqa: E402
import moordyn_cases  # noqa: E402
import report  # noqa: E402
import speed_pairs  # noqa: E402

from buoy_mooring_ros.model import rosenbrock  # noqa: E402


def parse_run(text: str) -> tuple:
    """Return (method, rtol or None) of a ``METHOD:RTOL`` entry (:func:`speed_pairs.run_of`)."""
    try:
        method, rtol = speed_pairs.run_of(text)
    except ValueError:          # RTOL not a number
        method, rtol = None, math.nan
    if method not in rosenbrock.METHODS or not (
            rtol is None or (math.isfinite(rtol) and rtol > 0.0)):
        raise ValueError(f'{text!r}: expected METHOD:RTOL with METHOD one of '
                         f'{", ".join(rosenbrock.METHODS)} and RTOL a positive number or '
                         'default')
    return method, rtol


def main(argv=None) -> int:
    """Run every entry of ``--runs`` once and print their table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--case', default='paper_11', choices=list(moordyn_cases.CASES))
    parser.add_argument('--runs', nargs='+', default=['ROS34PW2:default'],
                        help="METHOD:RTOL entries (rtol = atol; RTOL default: the file's)")
    compare_moordyn.add_case_arguments(parser)
    args = parser.parse_args(argv)
    try:
        runs = [parse_run(text) for text in args.runs]
    except ValueError as error:
        parser.error(f'--runs: {error}')
    print(report.header('Work against accuracy (bench/work_precision.py)',
                        [sys.argv[0], *(sys.argv[1:] if argv is None else argv)]), flush=True)
    case = compare_moordyn.setup_case(args.case, args)
    compare_moordyn.warm_up(case['model'], case['y0'],
                            argparse.Namespace(warmup=0.5, tick=args.tick))   # compiles
    print(f'\n{args.case}, {case["seconds"]:g} s; RMS over {case["accuracy"]:g} s\n')
    print('| method | rtol = atol | steps | rejected | rhs | Jacobians | factorizations '
          '| RMS (N) | CPU s |')
    print('|---|---|---|---|---|---|---|---|---|')
    for method, rtol in runs:
        try:
            r = jacobian_age.run(case, method, rosenbrock.METHODS[method].jacobian_age, rtol)
        except RuntimeError as error:       # a floor, or an integration that failed
            parser.error(f'{method}: {error}')
        shown = 'default' if rtol is None else f'{rtol:g}'
        print(f'| {method} | {shown} | {r["steps"]} | {r["rejected"]} | {r["nfev"]} | '
              f'{r["njev"]} | {r["nlu"]} | {r["rms"]:.3g} | {r["cpu"]:.3g} |', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
