"""
What the bounded-cost mode of the integrator costs in accuracy on snap loads.

The node, while it paces against the wall clock, puts a floor under the integrator's
step (docs/model.md, "Real time"): a step at the floor is accepted with an error estimate
of up to 100 x the tolerance (the floor yields beyond it; before 2026-12-24 whatever the
estimate).  This benchmark measures, offline and on the node's own simulation layer
(:class:`buoy_mooring_ros.simulation.Simulation`, end-point samples included), what
each floor costs against the adaptive reference:

* cases: §11 from equilibrium in the file's waves (``paper_11``), and the towing case of
  issue 10 (``towing``: ``config/default.yaml`` from equilibrium, line a1's end point
  streamed at 20 Hz from t = 2 s at x = 15 m, 3 m outward: a1 snaps);
* runs: the adaptive integrator at tolerances ``--reference-rtol`` (the reference) and
  at the file's own (``integrator.rtol``), then the file's tolerances with each floor of
  ``--floors`` (ms);
* per run: integrator steps and steps at the floor per simulated second, the wall time
  per simulated second (0.02 s ticks, the node's 50 Hz; one run, the machine's load in
  the header), the RMS error of the buoy-end tensions against the reference, and, per
  snap (:mod:`tension_events`: slack at the buoy end, then the first peak), the peak's
  error (N) and the shift of its time (ms), mean and largest; tensions are sampled every
  ``--sample`` s (dense output: the samples do not change the steps).

Run from the repository root (a few minutes)::

    .venv/bin/python bench/realtime_cost.py                      # both cases, 60 s each
    .venv/bin/python bench/realtime_cost.py --cases towing --duration 20 --floors 2 5
    .venv/bin/python bench/realtime_cost.py --markdown docs/benchmarks.md

With ``--markdown`` the tables are written into that file between this script's result
markers (:func:`report.write_markdown`).
"""
import argparse
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
import report  # noqa: E402
import tension_events  # noqa: E402

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.simulation import Simulation  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASES = {
    'paper_11': ('config/paper_11_three_lines_in_waves.yaml', {'initial_state': 'equilibrium'},
                 None),
    'towing': ('config/default.yaml', {}, (0, 2.0, np.array([15.0, 0.0, 0.0]), 0.05)),
}
"""name -> (parameter file, overrides, towing (line, start s, target m, sample period s))."""

TICK = 0.02
"""s: the node's publish period at its default 50 Hz, the tick of the timed runs."""


def build(case: str, rtol: float = None) -> Simulation:
    """Return the simulation of ``case`` (tolerances ``rtol`` if given, else the file's)."""
    path, overrides, _ = CASES[case]
    overrides = dict(overrides)
    if rtol is not None:
        overrides.update({'integrator.rtol': rtol, 'integrator.atol': rtol})
    return Simulation(parameter_files.load_system(ROOT / path, overrides))


def run(case: str, duration: float, step: float, floor: float, rtol: float = None) -> dict:
    """
    Run ``case`` for ``duration`` s in ticks of ``step`` s with a step floor ``floor`` s.

    Returns the sample times, the buoy-end tensions (samples, lines), the wall time and
    the stepper's counts.
    """
    sim = build(case, rtol)
    sim.stepper.set_min_step(floor)
    towing = CASES[case][2]
    names = list(sim.line_names)
    times = np.arange(1, int(round(duration / step)) + 1) * step
    tensions = np.empty((len(times), len(names)))
    next_sample = towing[1] if towing else np.inf
    start = time.perf_counter()
    for k, t in enumerate(times):
        if t >= next_sample:        # the samples a towing controller streams
            line, _, target, period = towing
            sim.end_point_samples({line: (target, next_sample)})
            next_sample += period
        snap = sim.advance(float(t))
        tensions[k] = [snap.lines[name].tensions[0] for name in names]
    wall = time.perf_counter() - start
    return {'times': times, 'tensions': tensions, 'names': names, 'wall': wall,
            'steps': sim.stepper.n_steps, 'floor_steps': sim.stepper.floor_steps,
            'static': np.maximum(tensions[0], 1.0)}


def row(label: str, accuracy: dict, timed: dict, reference: dict, duration: float) -> list:
    """Return the table row of one run (``accuracy`` sampled finely, ``timed`` at TICK)."""
    rms = float(np.sqrt(np.mean((accuracy['tensions'] - reference['tensions']) ** 2)))
    ref_snaps = tension_events.line_snaps(reference['times'], reference['tensions'],
                                          reference['static'], reference['names'])
    snaps = tension_events.line_snaps(accuracy['times'], accuracy['tensions'],
                                      reference['static'], accuracy['names'])
    errors = tension_events.snap_errors(ref_snaps, snaps)
    largest = float(accuracy['tensions'].max() - reference['tensions'].max())
    return [label, f'{accuracy["steps"] / duration:.0f}',
            f'{accuracy["floor_steps"] / duration:.0f}',
            f'{timed["wall"] / duration * 1e3:.1f}', f'{rms:.2f}',
            f'{errors["matched"]}/{len(ref_snaps)}',
            f'{errors["peak_mean"]:.1f} / {errors["peak_max"]:.1f}',
            f'{errors["shift_mean"] * 1e3:.1f} / {errors["shift_max"] * 1e3:.1f}',
            f'{largest:+.1f}']


def case_table(case: str, duration: float, sample: float, floors: list,
               reference_rtol: float) -> str:
    """Return the Markdown table of one case."""
    reference = run(case, duration, sample, 0.0, reference_rtol)
    head = ['run', 'steps per s', 'at the floor per s', 'wall ms per s', 'RMS N',
            'snaps found', 'peak error mean / max N', 'peak time shift mean / max ms',
            'largest tension - reference N']
    rows = []
    for label, floor in [('adaptive', 0.0)] + [(f'floor {f:g} ms', f * 1e-3) for f in floors]:
        accuracy = run(case, duration, sample, floor)
        timed = run(case, duration, TICK, floor)
        rows.append(row(label, accuracy, timed, reference, duration))
    static = ', '.join(f'{name} {value:.0f} N' for name, value in
                       zip(reference['names'], reference['static']))
    return '\n'.join([
        f'### {case}, {duration:g} s', '',
        f'Reference: adaptive ROS34PW2 at rtol = atol = {reference_rtol:g}, largest buoy-end '
        f'tension {reference["tensions"].max():.0f} N, tensions at the start {static}; the '
        "runs use the file's tolerances.  Tensions sampled every "
        f'{sample * 1e3:g} ms; '
        f'wall time at {TICK * 1e3:g} ms ticks.', '',
        report.table(head, rows), ''])


def main(argv: list = None) -> int:
    """Run the benchmark (see the module docstring); return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--cases', nargs='+', choices=sorted(CASES), default=sorted(CASES))
    parser.add_argument('--duration', type=float, default=60.0, help='s per run')
    parser.add_argument('--floors', type=float, nargs='+', default=[1.0, 2.0, 5.0, 10.0],
                        help='step floors, ms')
    parser.add_argument('--sample', type=float, default=0.002,
                        help='s between tension samples of the accuracy runs')
    parser.add_argument('--reference-rtol', type=float, default=1e-7)
    parser.add_argument('--markdown', type=Path, help='write the tables into this file')
    args = parser.parse_args(argv)
    text = '\n'.join([report.header('Bounded-cost mode: accuracy on snap loads', argv)] +
                     [case_table(case, args.duration, args.sample, args.floors,
                                 args.reference_rtol) for case in args.cases])
    print(text)
    if args.markdown:
        report.write_markdown(args.markdown, text, Path(__file__).name)
    return 0


if __name__ == '__main__':
    sys.exit(main())
