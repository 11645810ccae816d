"""
What damping slack segments (MoorDyn's convention) changes: steps, time and tensions.

Per case (``--cases``, the cases of ``bench/moordyn_cases.py``), from our static state:
the paper's convention (structural damping while taut only, (7.5)) and
``line.<l>.slack_damping`` true on every line, each at the default tolerances, in
``--pairs`` ABAB pairs over the case's window (``compare_moordyn.window``); each side's
reference is the same convention at ``--reference-rtol``.  Reported per convention: the
median throughput (simulated s per wall s), steps and right-hand sides, and the RMS of
the buoy-end tensions (N) over the case's accuracy window (``compare_moordyn.ACCURACY``:
the first 10 s on §11, whose sensitivity amplifies any difference) against its own
reference (the integration's error) and against the paper convention's (what the
convention changes, with that error).
docs/model.md, "Structural damping on slack segments".

Run from the repository root: ``python bench/slack_damping.py`` (``--help``).  The
references take minutes on fine_8x100 (about 100 s each at rtol 1e-7 over 20 s).
"""
import argparse
from pathlib import Path
import statistics
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import compare_moordyn  # noqa: E402
import moordyn_cases  # noqa: E402
import numpy as np  # noqa: E402
import report  # noqa: E402

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

CONVENTIONS = {'paper (7.5): taut only': False, 'slack_damping: always': True}


def model_of(name: str, slack_damping: bool) -> MooringModel:
    """Return case ``name`` with ``slack_damping`` on every line (else the file's own)."""
    overrides = moordyn_cases.overrides(name) if slack_damping else {}
    return MooringModel(parameter_files.load_system(moordyn_cases.CASES[name], overrides))


def timed(model: MooringModel, y0: np.ndarray, ticks: np.ndarray, **options) -> dict:
    """Return :func:`compare_moordyn.run_ours` of the whole window; raise if it failed."""
    run = compare_moordyn.run_ours(model, y0, ticks, **options)
    if run['note']:
        raise RuntimeError(run['note'])
    return run


def case_rows(name: str, args) -> list:
    """Return the table rows of case ``name``."""
    models = {label: model_of(name, on) for label, on in CONVENTIONS.items()}
    y0 = moordyn_cases.start_state(name, next(iter(models.values())))
    seconds = compare_moordyn.window(name, args)
    ticks = np.round(np.arange(0.0, seconds + 0.5 * args.tick, args.tick), 9)
    scored = ticks <= compare_moordyn.ACCURACY.get(name, seconds) + 1e-9
    references = {}
    for label, model in models.items():
        run = timed(model, y0, ticks, rtol=args.reference_rtol)
        references[label] = compare_moordyn.buoy_tensions(model, ticks, run['states'])[scored]
    speeds = {label: [] for label in models}
    last = {}
    for _ in range(args.pairs):
        for label, model in models.items():
            last[label] = timed(model, y0, ticks)
            speeds[label].append(last[label]['simulated'] / last[label]['wall'])
    paper = next(iter(models))
    rows = []
    for label, model in models.items():
        run = last[label]
        tensions = compare_moordyn.buoy_tensions(model, ticks, run['states'])[scored]
        rows.append([name, label, f'{statistics.median(speeds[label]):.3g}', run['steps'],
                     run['nfev'], f'{compare_moordyn.rms(tensions, references[label]):.3g}',
                     f'{compare_moordyn.rms(tensions, references[paper]):.3g}'])
    return rows


def main(argv=None) -> int:
    """Run every case and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--cases', nargs='+', default=['paper_11', 'fine_8x100'],
                        choices=list(moordyn_cases.CASES))
    parser.add_argument('--pairs', type=int, default=3)
    parser.add_argument('--reference-rtol', type=float, default=1e-7)
    parser.add_argument('--seconds', type=float, default=None,
                        help="simulated seconds (default: the case's window)")
    parser.add_argument('--tick', type=float, default=0.01, help='output step (s)')
    args = parser.parse_args(argv)
    load = report.LoadMonitor()
    rows = []
    for name in args.cases:
        load.sample()
        rows += case_rows(name, args)
        load.sample()
    print(report.header('Structural damping on slack segments'))
    windows = ', '.join(f'the first {seconds:g} s on {name}'
                        for name, seconds in compare_moordyn.ACCURACY.items())
    print(f'Load average during the runs: {load.summary()}. RMS over {windows}, elsewhere '
          f'over the whole window.\n')
    print(report.table(['case', 'structural damping', 'sim s / wall s (median)', 'steps',
                        'rhs', 'RMS vs its own reference (N)',
                        "RMS vs the paper convention's reference (N)"], rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
