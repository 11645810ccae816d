"""
Convergence in the number of lumped masses: slack episodes and buoy-end tensions in waves.

Each case (``--cases``, files of :data:`moordyn_cases.CASES`; default §11 and the four
files of the scaling series: the 8-line files repeat the lines of the 3-line ones, but
hold the buoy otherwise, and the fine 8 lines go slack in the waves where the 3 do not)
is rebuilt with every line cut into each of ``--masses`` (10 25 50 100) masses
(``line.<name>.masses``; all else as in the file) and run over ``--seconds`` (60)
simulated seconds in the file's waves, from its static equilibrium
(:func:`moordyn_cases.start_state`; waves at full height from t = 0, as in
``compare_moordyn.py``), with our integrator ``--method`` (auto) at ``--rtol``
(= atol; default 1e-5: on §11 a run at 1e-6 moves the buoy-end peaks by at most 0.6 N,
below the differences between 25, 50 and 100 masses, docs/benchmarks.md), sampled every
``--tick`` (0.01 s).

Per run and line it reports, from the tick samples:

* slack episodes at the buoy end (the buoy-end segment's tension at or below
  :data:`tension_events.SLACK_FRACTION` of its static value, until it next exceeds
  :data:`tension_events.RELEASE_FRACTION` of it: :func:`tension_events.slack_episodes`)
  and on the line (the smallest segment tension of the line, the same thresholds), the
  start of the first of these and the total time with a segment at or below the slack
  threshold;
* peak and RMS (root mean square) of the buoy-end tension;
* against the run of the same case with the most masses: the RMS of the difference of
  the buoy-end tension and the difference of its peak (N), i.e. the discretisation
  error of the coarser runs, taking the finest as converged.

So it tells whether the slack of a case is physics (present, at the same times, at every
resolution) or discretisation (only in some), and how many masses a given accuracy
needs.  The tables go to stdout and, with ``--markdown PATH``, to that file (between the
result markers of ``report.write_markdown``, under the run's header).

Run from the repository root: ``python bench/convergence.py`` (``--help``); a smoke run:
``python bench/convergence.py --cases paper_11 --masses 10 25 --seconds 2``.
"""
import argparse
import json
import math
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import moordyn_cases  # noqa: E402
import numpy as np  # noqa: E402
import report  # noqa: E402
import tension_events  # noqa: E402

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model import integrate  # noqa: E402
from buoy_mooring_ros.model import outputs  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

CASES = ('paper_11', 'fine_3x50', 'long_3x50', 'fine_8x100', 'long_8x100')
MASSES = (10, 25, 50, 100)


def build(case: str, masses: int) -> MooringModel:
    """Return the model of ``case`` with every line cut into ``masses`` lumped masses."""
    path = moordyn_cases.CASES[case]
    names = [line.name for line in parameter_files.load_system(path).lines]
    return MooringModel(parameter_files.load_system(
        path, {f'line.{name}.masses': masses for name in names}))


def run(model: MooringModel, y0: np.ndarray, args) -> dict:
    """
    Advance a Stepper tick by tick; return the tension samples and the run's figures.

    ``tensions``: one array per line, (ticks, segments) in N, buoy end first (the
    start state included); ``wall`` (s), ``steps``, ``note`` (a failure and when).
    """
    method = None if args.method == 'auto' else args.method
    stepper = integrate.Stepper(model, y0, method=method, rtol=args.rtol, atol=args.rtol)
    ticks = np.round(np.arange(0.0, args.seconds + 0.5 * args.tick, args.tick), 9)
    samples = [outputs.snapshot(model, 0.0, y0)]
    start, note = time.perf_counter(), ''
    for t in ticks[1:]:
        try:
            y = stepper.advance_to(t)
        except RuntimeError as error:
            note = f'failed at {stepper.t:.3g} s: {error}'
            break
        samples.append(outputs.snapshot(model, t, y))
    wall = time.perf_counter() - start
    names = list(samples[0].lines)
    tensions = {name: np.array([s.lines[name].tensions for s in samples]) for name in names}
    return {'times': ticks[:len(samples)], 'tensions': tensions, 'wall': wall,
            'steps': stepper.n_steps, 'method': stepper.method, 'note': note}


def line_figures(times: np.ndarray, tensions: np.ndarray) -> dict:
    """Return the slack and tension figures of one line ((ticks, segments) tensions, N)."""
    threshold = tension_events.SLACK_FRACTION * float(tensions[0, 0])
    release = tension_events.RELEASE_FRACTION * float(tensions[0, 0])
    end = tensions[:, 0]
    weakest = tensions.min(axis=1)
    tick = float(times[1] - times[0]) if len(times) > 1 else math.nan
    episodes = tension_events.slack_episodes(weakest, threshold, release)
    return {'slack_end': len(tension_events.slack_episodes(end, threshold, release)),
            'slack_line': len(episodes),
            'first_slack': float(times[episodes[0][0]]) if episodes else math.nan,
            'slack_time': float(np.sum(weakest <= threshold)) * tick,
            'peak': float(end.max()), 'rms': float(np.sqrt(np.mean(end ** 2))),
            'end': end}


def study(case: str, args) -> list:
    """Run ``case`` at every ``--masses``; return one row of figures per run."""
    rows = []
    for masses in sorted(args.masses):
        model = build(case, masses)
        y0 = moordyn_cases.start_state(f'{case} x {masses}', model)
        result = run(model, y0, args)
        lines = {name: line_figures(result['times'], t)
                 for name, t in result['tensions'].items()}
        rows.append({'case': case, 'masses': masses, 'total': model.n_masses,
                     'method': result['method'], 'wall': result['wall'],
                     'steps': result['steps'], 'note': result['note'],
                     'simulated': float(result['times'][-1]), 'lines': lines})
        print(f'# {case} {masses} masses per line: {rows[-1]["simulated"]:g} s '
              f'in {result["wall"]:.1f} s wall, {result["steps"]} steps {result["note"]}; '
              + ', '.join(f'{name} slack {f["slack_end"]}/{f["slack_line"]}, peak '
                          f'{f["peak"]:.1f} N' for name, f in lines.items()), flush=True)
    finest = rows[-1]
    for row in rows:
        for name, figures in row['lines'].items():
            best = finest['lines'][name]['end']
            n = min(len(best), len(figures['end']))
            figures['rms_diff'] = float(np.sqrt(np.mean((figures['end'][:n] - best[:n]) ** 2)))
            figures['peak_diff'] = figures['peak'] - finest['lines'][name]['peak']
    return rows


def table(rows: list, finest: int) -> str:
    """Return the Markdown table of all runs (a row per run and line)."""
    head = ['case', 'masses per line', 'line', 'slack episodes: buoy end / any segment',
            'first slack (s)', 'slack time (s)', 'buoy-end peak (N)', 'buoy-end RMS (N)',
            f'vs {finest} masses: RMS of difference (N)', 'peak difference (N)',
            'integrator', 'wall (s)', 'note']
    out = []
    for row in rows:
        partial = '' if not row['note'] else f' ({row["simulated"]:g} s)'
        for name, f in row['lines'].items():
            out.append([row['case'], row['masses'], name,
                        f'{f["slack_end"]} / {f["slack_line"]}',
                        '' if math.isnan(f['first_slack']) else f'{f["first_slack"]:.2f}',
                        f'{f["slack_time"]:.2f}',
                        f'{f["peak"]:.1f}', f'{f["rms"]:.1f}', f'{f["rms_diff"]:.3g}',
                        f'{f["peak_diff"]:+.3g}', row['method'],
                        f'{row["wall"]:.1f}{partial}', row['note']])
    return report.table(head, out)


def parse(argv=None) -> argparse.Namespace:
    """Return the command-line options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--cases', nargs='+', default=list(CASES),
                        choices=list(moordyn_cases.CASES))
    parser.add_argument('--masses', nargs='+', type=int, default=list(MASSES),
                        help='masses per line (the largest is the converged reference)')
    parser.add_argument('--seconds', type=float, default=60.0, help='simulated seconds')
    parser.add_argument('--tick', type=float, default=0.01, help='sampling step (s)')
    parser.add_argument('--method', default='auto', choices=['auto', *integrate.SOLVERS])
    parser.add_argument('--rtol', type=float, default=1e-5, help='rtol = atol')
    parser.add_argument('--markdown', type=Path, default=None,
                        help='also write the table to this Markdown file')
    parser.add_argument('--json', type=Path,
                        default=moordyn_cases.CACHE / 'convergence.json')
    return parser.parse_args(argv)


def main(argv=None) -> None:
    """Run the study and print its table."""
    args = parse(argv)
    argv = sys.argv[1:] if argv is None else argv
    head = report.header('Convergence in the number of masses (bench/convergence.py)',
                         [sys.argv[0], *argv])
    print(head, flush=True)
    rows = [row for case in args.cases for row in study(case, args)]
    text = '\n\n'.join([head, table(rows, max(args.masses))]) + '\n'
    print(text)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    for row in rows:
        for figures in row['lines'].values():
            figures.pop('end')
    args.json.write_text(json.dumps(rows, indent=1, default=float))
    if args.markdown:
        report.write_markdown(args.markdown, text, 'convergence.py')
        print(f'# table written to {args.markdown}')


if __name__ == '__main__':
    main()
