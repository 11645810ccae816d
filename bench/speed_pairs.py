"""
Ours at a few tolerances against one fixed MoorDyn configuration, in ABAB pairs.

The short form of ``bench/compare_moordyn.py`` for measuring a change of the integrator:
no search of MoorDyn's schemes and time steps, the configuration is given (``--moordyn
SCHEME WAVE_KIN DTM``, by default the fastest accurate configuration of §11 in the full
run of docs/benchmarks.md, aca2 with our kinematics pushed at 1.43 ms).  Per pair every
tolerance of ours (``--rtols``, rtol = atol; ``default`` the schema's) runs once, then
MoorDyn once (an entry ``METHOD:RTOL``, e.g. ``ROS3PW:2.5e-3``, runs that integrator of
ours; a bare one ``integrator.method`` auto, i.e. ROS34PW2), each over the case's window
from the same start state as in the full benchmark, a new Stepper or MoorDyn instance
per run; MoorDyn runs the whole window unless it blows up
(``compare_moordyn.DIVERGENCE``; until 2026-12-24 its runs stopped at half the static
tension away from the reference, on §11 at about 36.7 s). Reported per run: the median
throughput (simulated s per wall s) over the pairs, the RMS of the buoy-end tensions
against the full benchmark's reference (the same cache in build/bench) over its accuracy
window (``compare_moordyn.ACCURACY``, ``--accuracy-seconds``) and over the whole window,
steps and right-hand sides of ours, and the median and range over the pairs of ours /
MoorDyn; the 1-minute load average around the runs.

Run from the repository root with ``moordyn`` installed:
``python bench/speed_pairs.py --case paper_11 --rtols default 2e-3 ROS3PW:2.5e-3``
(``--help``).
"""
import argparse
import math
import os
from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import compare_moordyn  # noqa: E402
import moordyn_cases  # noqa: E402
import numpy as np  # noqa: E402
import report  # noqa: E402

from buoy_mooring_ros.model import integrate  # noqa: E402


def run_of(entry: str) -> tuple:
    """Return (method or None for auto, rtol or None for the default) of a ``--rtols`` entry."""
    method, _, rtol = entry.rpartition(':')
    return None if method in ('', 'auto') else method, None if rtol == 'default' else float(rtol)


def label(model, run: tuple) -> str:
    """Return the table's name of a run of :func:`run_of` on ``model``."""
    return f'{integrate.resolve_method(model, run[0])} {run[1] or "default"}'


def main(argv=None) -> int:
    """Run the pairs and print their table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--case', default='paper_11', choices=list(moordyn_cases.CASES))
    parser.add_argument('--moordyn', nargs=3, default=['aca2', '1', '0.00143'],
                        metavar=('SCHEME', 'WAVE_KIN', 'DTM'))
    parser.add_argument('--rtols', nargs='+', default=['default', '2e-3'])
    parser.add_argument('--pairs', type=int, default=3)
    compare_moordyn.add_case_arguments(parser)
    parser.add_argument('--warmup', type=float, default=0.5,
                        help='untimed simulated seconds first')
    args = parser.parse_args(argv)
    head = report.header('Paired speed (bench/speed_pairs.py)', [sys.argv[0], *sys.argv[1:]])
    print(head, flush=True)
    case = compare_moordyn.setup_case(args.case, args)
    model, y0, ticks = case['model'], case['y0'], case['ticks']
    runs = [run_of(entry) for entry in args.rtols]
    unknown = sorted({m for m, _ in runs if m is not None and m not in integrate.SOLVERS})
    if unknown:
        parser.error(f'--rtols: unknown integrator {", ".join(unknown)} (one of: '
                     f'{", ".join(integrate.SOLVERS)}, or auto)')
    compare_moordyn.warm_up(model, y0, args)
    scheme, wave_kin, dt = args.moordyn[0], int(args.moordyn[1]), float(args.moordyn[2])
    ours = {run: [] for run in runs}
    figures, theirs, loads = {}, [], [os.getloadavg()[0]]
    for _ in range(args.pairs):
        for run in runs:
            result = compare_moordyn.run_ours(model, y0, ticks, method=run[0], rtol=run[1])
            ours[run].append(result['simulated'] / result['wall'])
            tensions = compare_moordyn.buoy_tensions(model, ticks, result['states'])
            figures[run] = (compare_moordyn.error(case, tensions[1:]),
                            compare_moordyn.rms(tensions, case['ref']), result['steps'],
                            result['nfev'])
            loads.append(os.getloadavg()[0])
        md = compare_moordyn.moordyn_window(case, scheme, wave_kin, dt, math.inf, retries=1)
        theirs.append(md['throughput'])
        md_rms = (compare_moordyn.error(case, md['tensions']),
                  compare_moordyn.rms(md['tensions'], case['ref'][1:]))
        loads.append(os.getloadavg()[0])
        print('# pair: ' + ', '.join(f'{label(model, r)} {ours[r][-1]:.3g}' for r in runs)
              + f', MoorDyn {theirs[-1]:.3g} s/s', flush=True)
    print(f'\n{args.case}, {case["seconds"]:g} s, {args.pairs} pairs, load average '
          f'{min(loads):.2f}-{max(loads):.2f}\n')
    print(f'| run | sim s / wall s (median) | RMS vs reference over {case["accuracy"]:g} s '
          '(N) | over the window (N) | steps | rhs | ours / MoorDyn: median (range) |')
    print('|---|---|---|---|---|---|---|')
    for run in runs:
        ratios = [a / b for a, b in zip(ours[run], theirs)]
        scored, whole, steps, nfev = figures[run]
        print(f'| ours {label(model, run)} | {np.median(ours[run]):.3g} | '
              f'{scored:.3g} | {whole:.3g} | {steps} | {nfev} | {np.median(ratios):.3g} '
              f'({min(ratios):.3g}-{max(ratios):.3g}) |')
    print(f'| MoorDyn {scheme}, WaveKin {wave_kin}, dtM {dt:g} s | {np.median(theirs):.3g} | '
          f'{md_rms[0]:.3g} | {md_rms[1]:.3g} | | | |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
