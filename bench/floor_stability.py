"""
Whether the step floor of the bounded-cost mode keeps a run bounded, and what it costs.

The node's floor (docs/model.md, "Real time") accepts steps at ``integrator.min_step``
with an error estimate up to ``rosenbrock.FLOOR_ERROR_LIMIT`` times the tolerance and
yields below it beyond that.  This benchmark runs parameter files with given floors on
the node's simulation layer (:class:`buoy_mooring_ros.simulation.Simulation`, outputs
every 0.1 s, as ``buoy-mooring-sim run``) and prints per run: how far it got (or its
failure), the wall time, the integrator steps, the steps at the floor above the
tolerance, the steps below the floor and the largest error estimate accepted at the
floor (x the tolerance).  The code before the floor could yield has no sub-floor count
(printed ``-``).

Run from the repository root (about a minute per 60 s of fine_8x100)::

    .venv/bin/python bench/floor_stability.py bench/cases/fine_8x100.yaml --floors 0 0.02 0.05
    .venv/bin/python bench/floor_stability.py config/chain_polyester_chain_clump.yaml \
        --duration 60 --floors 0 0.01 0.05
"""
import argparse
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.simulation import Simulation  # noqa: E402

OUTPUT_STEP = 0.1
"""s: between outputs, the offline command's default."""


def run(path: str, floor: float, duration: float) -> dict:
    """Return the measures of one run of ``path`` with ``floor`` (s) over ``duration`` (s)."""
    sim = Simulation(parameter_files.load_system(path, {'integrator.min_step': floor},
                                                 ros_rules=True))
    stepper = sim.stepper
    largest = 0.0
    outcome = 'ran'
    start = time.perf_counter()
    with np.errstate(all='ignore'):
        for t in np.arange(OUTPUT_STEP, duration + 1e-9, OUTPUT_STEP):
            try:
                sim.advance(float(t))
            except RuntimeError as error:
                outcome = str(error)
                break
            largest = max(largest, stepper.last_floor_error)
    wall = time.perf_counter() - start
    return {'outcome': outcome, 't': sim.t, 'wall': wall, 'steps': stepper.n_steps,
            'floor': stepper.floor_steps, 'sub': getattr(stepper, 'sub_floor_steps', None),
            'error': largest}


def main() -> None:
    """Print one markdown table row per floor."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('params', help='parameter file of the node')
    parser.add_argument('--duration', type=float, default=60.0, help='simulated s')
    parser.add_argument('--floors', type=float, nargs='+', default=[0.0, 0.02, 0.05],
                        help='integrator.min_step values (s)')
    args = parser.parse_args()
    print('| floor ms | outcome | t reached s | wall s | steps | at the floor above tol '
          '| below the floor | largest error at the floor (x tol) |')
    print('|---|---|---|---|---|---|---|---|')
    for floor in args.floors:
        m = run(args.params, floor, args.duration)
        sub = '-' if m['sub'] is None else m['sub']
        print(f"| {1e3 * floor:g} | {m['outcome']} | {m['t']:.2f} | {m['wall']:.1f} "
              f"| {m['steps']} | {m['floor']} | {sub} | {m['error']:.3g} |", flush=True)


if __name__ == '__main__':
    main()
