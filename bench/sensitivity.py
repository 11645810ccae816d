"""
How fast two runs of a case part: MoorDyn converged, and ours with one input nudged.

On §11 MoorDyn converged and our converged reference lie 333 N RMS apart over the 60 s
window of ``bench/compare_moordyn.py`` (docs/benchmarks.md).  This asks whether that is a
difference of the physics or the case's own sensitivity: the RMS of the buoy-end tensions
against the full benchmark's reference (the same cache in build/bench) over consecutive
windows of simulated time (``--windows``, s), for

* MoorDyn converged: RK4 with our kinematics pushed (WaveKin 1) at ``--dtm`` (1.25 ms,
  the converged run of the full benchmark);
* ours at rtol = atol 1e-7 and at the default tolerances (the integration's error alone);
* ours at rtol = atol 1e-7 with one physical input changed by ``--nudge`` (0.1 %): the
  buoy's drag coefficients, and its added mass (neither moves the static state, so
  every run starts from the same one).

A difference that grows by the same factor per second whatever its start is the case
amplifying it, not a model.  Run from the repository root with ``moordyn`` installed:
``python bench/sensitivity.py`` (``--help``); about four minutes on §11.
"""
import argparse
import math
from pathlib import Path
import sys
import types

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import compare_moordyn  # noqa: E402
import moordyn_cases  # noqa: E402
import numpy as np  # noqa: E402
import report  # noqa: E402

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402


def windowed_rms(ticks: np.ndarray, run: np.ndarray, ref: np.ndarray,
                 edges: list) -> list:
    """Return the RMS (N) of ``run - ref`` over each window [edges[k], edges[k + 1])."""
    n = min(len(run), len(ref))
    windows = [(ticks[:n] >= lo) & (ticks[:n] < hi) for lo, hi in zip(edges[:-1], edges[1:])]
    return [compare_moordyn.rms(run[:n][inside], ref[:n][inside]) for inside in windows]


def nudged(name: str, overrides: dict) -> tuple:
    """Return our model of case ``name`` with ``overrides`` and its static start state."""
    model = MooringModel(parameter_files.load_system(
        moordyn_cases.CASES[name], {**moordyn_cases.overrides(name), **overrides}))
    return model, moordyn_cases.start_state(name, model)


def main(argv=None) -> int:
    """Run MoorDyn converged and our variants; print the table of windowed RMS."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--case', default='paper_11', choices=list(moordyn_cases.CASES))
    parser.add_argument('--dtm', type=float, default=0.00125, help='MoorDyn RK4 dtM (s)')
    parser.add_argument('--nudge', type=float, default=1e-3, help='relative change')
    parser.add_argument('--windows', type=float, nargs='+',
                        default=[0, 5, 10, 20, 30, 37, 45, 60],
                        help='window edges (s of simulated time)')
    args = parser.parse_args(argv)
    case = compare_moordyn.setup_case(args.case, types.SimpleNamespace(
        seconds=args.windows[-1], tick=0.02, warmup=1.0, accuracy_seconds=None))
    ticks, ref = case['ticks'], case['ref']
    edges = list(args.windows)
    edges[-1] += 0.5 * (ticks[1] - ticks[0])
    rows = []
    md = compare_moordyn.moordyn_window(case, 'rk4', 1, args.dtm, math.inf, retries=1)
    rows.append((f'MoorDyn RK4, pushed, dtM {args.dtm:g} s',
                 windowed_rms(ticks, np.vstack([ref[:1], md['tensions']]), ref, edges)))
    buoy = case['model'].config.buoy
    factor = 1.0 + args.nudge
    variants = [
        ('ours, rtol 1e-7', {}, 1e-7),
        ('ours, default tolerances', {}, None),
        (f'ours, rtol 1e-7, buoy drag coefficients x {factor:g}',
         {'buoy.drag_coefficient': [c * factor for c in buoy.drag_coefficient]}, 1e-7),
        (f'ours, rtol 1e-7, buoy added mass x {factor:g}',
         {'buoy.added_mass': [a * factor for a in buoy.added_mass]}, 1e-7),
    ]
    for label, overrides, rtol in variants:
        model, y0 = nudged(args.case, overrides)
        run = compare_moordyn.run_ours(model, y0, ticks, rtol=rtol)
        tensions = compare_moordyn.buoy_tensions(model, ticks[:len(run['states'])],
                                                 run['states'])
        rows.append((label + (f' ({run["note"]})' if run['note'] else ''),
                     windowed_rms(ticks, tensions, ref, edges)))
    windows = zip(args.windows[:-1], args.windows[1:])
    head = ['run'] + [f'{lo:g}-{hi:g} s' for lo, hi in windows]
    print(report.header(f'{args.case}: RMS (N) of the buoy-end tensions against the '
                        f'reference, by window of simulated time'))
    cells = [[label] + [compare_moordyn.fmt(v) for v in values] for label, values in rows]
    print(report.table(head, cells))
    return 0


if __name__ == '__main__':
    sys.exit(main())
