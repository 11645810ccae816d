"""
Cost of the compiled pieces of one integrator step, per call, and of a step on average.

For a parameter file (default: §11, 3 lines of 10 masses, from its static equilibrium)
the model is advanced ``--settle`` simulated seconds into its waves, then each kernel is
called ``--calls`` times in a compiled loop (so that no Python dispatch is counted) at
that state, best of five batches, in CPU microseconds of this process (on a busy machine
the wall time measures the other work too):

* ``assembly.evaluate``: the right-hand side; ``waves.write_kinematics`` (the fluid velocity and
  acceleration at every row midpoint and at G), ``assembly.line_loads`` and
  ``assembly.present_lengths`` (the winches' scaling of the layout, :mod:`winch`) are
  parts of it;
* ``jacobian.linearize`` (the stiff blocks), ``jacobian.factor`` (W = I - c J by block LU
  and the buoy's Schur complement) and ``jacobian.solve`` (one stage's solve).

Then the Stepper runs ``--seconds`` simulated seconds in 0.02 s ticks, as the node steps
at real_time_factor 0: simulated seconds per CPU second, steps per simulated second,
CPU microseconds per step, and per step the right-hand sides, Jacobians, factorizations
and rejected tries, from which the step's cost is split among the kernels above.

Run from the repository root: ``python bench/kernel_costs.py`` (``--help``).  Compiling
the loops takes a minute or two the first time (numba caches the model's kernels, not
these loops).
"""
import argparse
import os
from pathlib import Path
import sys
import time

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model import assembly  # noqa: E402
from buoy_mooring_ros.model import jacobian  # noqa: E402
from buoy_mooring_ros.model import rosenbrock  # noqa: E402
from buoy_mooring_ros.model import rotation  # noqa: E402
from buoy_mooring_ros.model import waves  # noqa: E402
from buoy_mooring_ros.simulation import Simulation  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TICK = 0.02     # s, the node's publish tick


@numba.njit
def _evaluate(n, t, y, layout, blocks, buoy, inputs, out, work):
    for i in range(n):
        assembly.evaluate(t + 1e-9 * i, y, layout, blocks, buoy, inputs, out, work)


@numba.njit
def _kinematics(n, sea, x, t, u, a, scratch):
    for i in range(n):
        waves.write_kinematics(sea, x, t + 1e-9 * i, u, a, scratch)


@numba.njit
def _line_loads(n, layout, points, velocities, up, arms, density, seabed, friction, damping,
                work):
    for i in range(n):
        assembly.line_loads(layout, points, velocities, up, arms, density, seabed, friction,
                            damping, work)


@numba.njit
def _lengths(n, t, layout, blocks, buoy, inputs, work):
    for i in range(n):
        assembly.present_lengths(layout, blocks, buoy, inputs, t + 1e-9 * i, work)


@numba.njit
def _linearize(n, t, y, layout, blocks, buoy, inputs, structure, lin, work):
    for i in range(n):
        jacobian.linearize(t, y, layout, blocks, buoy, inputs, structure, False, lin, work)


@numba.njit
def _factor(n, lin, structure, c, angles, fac):
    for i in range(n):
        jacobian.factor(lin, structure, c * (1.0 + 1e-12 * i), angles, fac)


@numba.njit
def _solve(n, lin, structure, fac, angles, b, x):
    for i in range(n):
        jacobian.solve(lin, structure, fac, angles, b, x)


def per_call(function, calls: int, *args) -> float:
    """Return the best CPU microseconds per call of ``function(calls, *args)`` of five."""
    function(1, *args)
    best = np.inf
    for _ in range(5):
        start = time.process_time()
        function(calls, *args)
        best = min(best, time.process_time() - start)
    return best / calls * 1e6


def main(argv=None) -> int:
    """Print the table of the kernels' costs and of an average step."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--file', type=Path,
                        default=ROOT / 'config' / 'paper_11_three_lines_in_waves.yaml')
    parser.add_argument('--initial-state', default='equilibrium',
                        choices=['equilibrium', 'as_given'])
    parser.add_argument('--settle', type=float, default=1.0, help='simulated s first')
    parser.add_argument('--calls', type=int, default=2000, help='calls per batch')
    parser.add_argument('--seconds', type=float, default=60.0,
                        help='simulated s of the Stepper run')
    args = parser.parse_args(argv)
    print(f'# {args.file.name}, load average {os.getloadavg()[0]:.2f} at the start')
    sim = Simulation(parameter_files.load_system(
        args.file, overrides={'initial_state': args.initial_state}))
    sim.advance(args.settle)
    model, state = sim.model, sim.stepper._state
    work, layout = model.work, model.layout
    y = state.y.copy()
    out = np.empty_like(y)
    angles = model.buoy.angles
    common = (layout, model.mass_blocks, model.buoy, model.inputs)
    assembly.evaluate(args.settle, y, *common, out, work)
    c = rotation.orientation_matrix(y[:model.n_orientation], angles)
    costs = {
        'evaluate (rhs)': per_call(_evaluate, args.calls, args.settle, y, *common, out, work),
        '  of it: waves.write_kinematics': per_call(
            _kinematics, args.calls, model.inputs.sea, work.world.copy(), args.settle,
            work.world_velocity, work.world_accel, model.inputs.wave_scratch),
        '  of it: line_loads': per_call(
            _line_loads, args.calls, layout, work.points.copy(), work.velocities.copy(),
            c[2].copy(), layout.attachment, model.buoy.density, model.buoy.seabed_stiffness,
            model.buoy.seabed_friction, model.buoy.seabed_damping, work),
        '  of it: assembly.present_lengths': per_call(_lengths, args.calls, args.settle,
                                                      *common, work),
        'linearize': per_call(_linearize, args.calls, args.settle, y, *common,
                              state.structure, state.lin, work),
        'factor': per_call(_factor, args.calls, state.lin, state.structure, 1e-3, angles,
                           state.fac),
        'solve': per_call(_solve, args.calls, state.lin, state.structure, state.fac, angles,
                          np.random.default_rng(1).standard_normal(y.size), out),
    }
    stepper, scalars = sim.stepper, state.scalars
    before = scalars.copy()
    t, start = sim.t, time.process_time()
    while t < args.settle + args.seconds - 1e-9:
        t += TICK
        stepper.advance_to(t)
    cpu = time.process_time() - start
    done = scalars - before
    steps = done[rosenbrock.STEPS]
    n_stages = stepper._tableau.m.size      # one solve per stage of every try
    per_step = {'evaluate (rhs)': done[rosenbrock.NFEV] / steps,
                'linearize': done[rosenbrock.NJEV] / steps,
                'factor': done[rosenbrock.NLU] / steps,
                'solve': n_stages * (steps + done[rosenbrock.REJECTED]) / steps}
    print(f'masses {model.n_masses}, unknowns {y.size}, mass per line '
          f'{model.n_masses // len(model.line_names)}')
    print('| piece | CPU us per call | calls per step | CPU us per step |')
    print('|---|---|---|---|')
    accounted = 0.0
    for name, cost in costs.items():
        calls = per_step.get(name)
        share = '' if calls is None else f'{calls:.3g} | {calls * cost:.1f}'
        accounted += 0.0 if calls is None else calls * cost
        print(f'| {name} | {cost:.2f} | {share or " | "} |')
    print(f'| the step, measured | | | {cpu / steps * 1e6:.1f} '
          f'(kernels above: {accounted:.1f}) |')
    print(f'Stepper over {args.seconds:g} s: {args.seconds / cpu:.3g} simulated s per CPU s, '
          f'{steps / args.seconds:.0f} steps per simulated s, rejected tries '
          f'{done[rosenbrock.REJECTED] / steps:.3f} per step')
    return 0


if __name__ == '__main__':
    sys.exit(main())
