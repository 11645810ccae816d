"""
The static solve's last start in a current: the rest state that the dynamics reach.

Where Newton's method and least squares find no rest state in a current but the same
solve does in still water (slack lines on the seabed: only their tension holds the
current's drag on their grounded part, docs/model.md, "A slack chain in a current"),
:func:`relax` runs the model's own dynamics from the rest state in still water, with the
current ramped in over ``waves.ramp_time`` and no waves, as MoorDyn's initial-condition
generation does, and hands the state reached, every :data:`CHECK_INTERVAL`, to the
caller's test of rest (the static solve's residual, then Newton's method from there).

The seabed's friction damps the grounded masses while they move (:mod:`seabed`: the
damper ``mu c_v V`` of its stick regime) and vanishes at rest, so it changes no rest
state.  Without it a grounded mass swept past its anchor can swing back and forth for
good (config/surface_buoy.yaml on 160 m chains with 20 masses a line: 3.4 cm with a
period of about 90 s after 1800 s; with 4 masses a line the dynamics come to rest
without it).  A model without friction is relaxed with :data:`FRICTION` on both
coefficients (and its own ``c_v``), put back afterwards.  The integration uses the
model's tolerances: at a looser one (rtol 1e-3) the integration's own error keeps the
near-slack grounded segments chattering and the lines never come to rest, and at the
default 5e-5 the 20-mass chains below were at rest by no look before 1500 s, so it is
at most :data:`TOLERANCE`.  Its method is
always ``rosenbrock.STIFF_METHOD`` (ROS34PW2), whatever ``integrator.method``: the
friction's stick regime is a stiff damper, which a method that is not L-stable (ROS3PW)
steps through only in tens of thousands of steps (docs/model.md, "Time integration").

The relaxation's time runs from the solve's ``t``: end points and winches must stay as
they are at ``t`` over it (looked at on every check), since their rest is not the
dynamics' end state otherwise.  It gives up after :data:`DURATION` of simulated time or
:data:`WALL_LIMIT` of wall time, whichever comes first.
"""

import contextlib
import time
from typing import Any, Callable, Iterator, NamedTuple, Optional

import numpy as np

from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import rosenbrock
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model.assembly import MooringModel

CHECK_INTERVAL = 50.0
"""s of simulated time between two looks at the state reached."""

DURATION = 3000.0
"""s of simulated time after which the relaxation gives up.  config/surface_buoy.yaml on
160 m chains comes to rest after about 450 s with 4 masses a line and 950 s with 20
(docs/model.md, "A slack chain in a current"; a look or two later or earlier with
another BLAS kernel: the dynamics near rest amplify rounding)."""

WALL_LIMIT = 60.0
"""s of wall time after which the relaxation gives up (a node's start and ``~/settle``
wait for it), counted from its first step (not the integrator's compilation).  Four to
six times what that file with 20 masses a line takes (docs/benchmarks.md, "Slack chains
in a current: the relaxation's cost"); the solve's failed starts before the relaxation
come on top."""

TOLERANCE = 2.5e-5
"""Largest rtol and atol of the relaxation's integration (the model's where tighter): with
the step control's error estimates at a third of the tolerance, config/surface_buoy.yaml
with 20 masses a line comes to rest after 950 s at 2.5e-5, and at 5e-5 no look finds
it at rest before 1500 s, where Newton's method then takes 442 iterations from the state
reached (docs/benchmarks.md, "W's factorization kept for steps within 1.3x")."""

FRICTION = 0.5
"""Friction coefficient (transverse and axial) that damps the grounded masses of a model
without seabed friction while it relaxes."""


class Outcome(NamedTuple):
    """What :func:`relax` came to."""

    rest: Any               # what ``at_rest`` returned, None if nothing was at rest
    seconds: float          # s of simulated time run
    why: str                # why there is no rest ('' when there is)


def relax(model: MooringModel, still_rest: np.ndarray, t: float,
          at_rest: Callable[[np.ndarray], Optional[Any]]) -> Outcome:
    """
    Run the dynamics from ``still_rest`` into the current until ``at_rest`` finds a rest.

    ``still_rest`` is the rest state without current at time ``t`` (s); the current of
    the model's fluid at ``t`` is ramped in and the dynamics run.  Every
    :data:`CHECK_INTERVAL` from the end of the ramp on, the state reached, with its
    velocities set to zero, goes to ``at_rest``, which returns the rest found from it or
    None.  The model's fluid and friction are restored in every case.
    """
    config = model.config
    ramped = waves.RampedField(waves.steady(config.water),
                               waves.steady(config.water, model.fluid.current_at(t)), t,
                               config.waves.ramp_time)
    fluid = model.fluid
    ends, lengths = model.end_points(t)[0].copy(), model.layout_at(t).length.copy()
    if np.any(model.end_points(t)[1]):
        return Outcome(None, 0.0, 'not relaxed: end points move')
    reached = t
    try:
        with _damped(model):
            model.set_fluid(ramped)
            # compiled (or loaded) here
            stepper = integrate.Stepper(
                model, still_rest, t, method=rosenbrock.STIFF_METHOD,
                rtol=min(config.integrator.rtol, TOLERANCE),
                atol=min(config.integrator.atol, TOLERANCE))
            deadline = time.monotonic() + WALL_LIMIT
            while reached < t + DURATION:
                reached = max(reached + CHECK_INTERVAL, t + config.waves.ramp_time)
                try:
                    state = stepper.advance_to(reached, deadline).copy()
                except RuntimeError as error:   # integrate.Stepper._fail
                    return Outcome(None, stepper.t - t, f'the dynamics, the current '
                                   f'ramped in: {error}')
                if stepper.t < reached:         # the deadline came first
                    return Outcome(None, stepper.t - t, f'the dynamics, the current ramped '
                                   f'in, did not come to rest within {WALL_LIMIT:g} s of '
                                   f'wall time, {stepper.t - t:.4g} s simulated')
                if not (np.array_equal(model.end_points(reached)[0], ends)
                        and np.array_equal(model.layout_at(reached).length, lengths)):
                    return Outcome(None, reached - t, 'not relaxed: end points or winches '
                                   'move')
                state[model.n_q:] = 0.0
                model.set_fluid(fluid)          # the static equations at t, in the current
                rest = at_rest(state)
                model.set_fluid(ramped)
                if rest is not None:
                    return Outcome(rest, reached - t, '')
    finally:
        model.set_fluid(fluid)
    return Outcome(None, reached - t, f'the dynamics, the current ramped in, did not come '
                   f'to rest within {DURATION:g} s')


@contextlib.contextmanager
def _damped(model: MooringModel) -> Iterator[None]:
    """Give a model without seabed friction :data:`FRICTION` while in the block."""
    coefficients = model.buoy.seabed_friction
    kept = coefficients.copy()
    if not coefficients[:2].any():
        coefficients[:2] = FRICTION
    try:
        yield
    finally:
        coefficients[:] = kept
