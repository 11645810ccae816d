"""
What an input stream costs the integrator: a restart per tick, warm or from scratch.

Every input change restarts the integrator at the present state so that no step
straddles it (simulation/run.py).  A stream (a controller's wrench at the node's 50 Hz)
restarts it once per tick.  Since 2026-12-24 such a restart keeps the step size and the
Jacobian (``warm``, :func:`buoy_mooring_ros.model.rosenbrock.restart`) and its first
step ends at the next tick at the latest; before, each restart started from scratch
(``cold``: Hairer's first step, a new Jacobian), which this benchmark reproduces by
restarting the stepper at a copy of its state (a jump).  Per file: the integrator steps,
right-hand sides and Jacobians per simulated second and the wall time of 20 s of
simulated time in 0.02 s ticks, after 5 s of spin-up, without a stream (``none``) and
with a wrench of 50 sin(0.5 t) N along x set every tick, warm and cold; and the largest
difference of the buoy's position between warm and cold at the end (m: the integration
error the two paths differ by, of the order of the tolerance).

Run from the repository root::

    .venv/bin/python bench/restart_cost.py
    .venv/bin/python bench/restart_cost.py config/default.yaml bench/cases/fine_3x50.yaml
"""
import argparse
import os
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.interface import parameters  # noqa: E402
from buoy_mooring_ros.simulation import Simulation  # noqa: E402

TICK, SPIN_UP, TICKS = 0.02, 5.0, 1000
FILES = ('config/default.yaml', 'bench/cases/fine_3x50.yaml', 'bench/cases/fine_8x100.yaml')


def run(path: str, mode: str) -> dict:
    """Return the counts per simulated second, the wall time (s) and the end position."""
    sim = Simulation(parameters.from_params(parameter_files.load_parameter_file(path)))
    sim.advance(SPIN_UP)
    stepper = sim.stepper
    start = (stepper.n_steps, stepper.nfev, stepper.njev)
    wall = time.perf_counter()
    for k in range(1, TICKS + 1):
        t = SPIN_UP + TICK * k
        if mode != 'none':
            sim.set_external([50.0 * np.sin(0.5 * t), 0.0, 0.0], [0.0, 0.0, 0.0], 'world')
        if mode == 'cold':
            stepper.reset(stepper.y.copy(), stepper.t)
        sim.advance(t)
    wall = time.perf_counter() - wall
    seconds = TICK * TICKS
    steps, rhs, jacobians = ((now - before) / seconds for now, before in zip(
        (stepper.n_steps, stepper.nfev, stepper.njev), start))
    return {'steps': steps, 'rhs': rhs, 'jacobians': jacobians, 'wall': wall,
            'position': sim.snapshot().position}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('files', nargs='*', default=list(FILES))
    args = parser.parse_args()
    print(f'load {os.getloadavg()[0]:.2f}; {TICKS} ticks of {TICK} s after {SPIN_UP} s')
    print('| file | stream | steps/s | rhs/s | Jacobians/s | wall (s) | wall / none |')
    print('|---|---|---|---|---|---|---|')
    for path in args.files:
        results = {mode: run(path, mode) for mode in ('none', 'warm', 'cold')}
        for mode, r in results.items():
            print(f'| {Path(path).name} | {mode} | {r["steps"]:.1f} | {r["rhs"]:.1f} | '
                  f'{r["jacobians"]:.1f} | {r["wall"]:.2f} | '
                  f'{r["wall"] / results["none"]["wall"]:.2f} |')
        gap = np.abs(results['warm']['position'] - results['cold']['position']).max()
        print(f'|  | warm vs cold: largest position difference {gap:.2e} m | | | | | |')


if __name__ == '__main__':
    main()
