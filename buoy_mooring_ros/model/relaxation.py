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
state; without it a grounded mass swept past its anchor swings back and forth for good
(measured: 3.4 cm with a period of about 90 s after 1800 s).  A model without friction
is relaxed with :data:`FRICTION` on both coefficients (and its own ``c_v``), which is put
back afterwards.  The integration uses the model's tolerances: at a looser one (rtol
1e-3) the integration's own error keeps the near-slack grounded segments chattering and
the lines never come to rest.

Time is frozen at the solve's ``t`` for everything but the current's ramp, so lines with
moving end points or winches are not relaxed (their rest is not the dynamics' end state).
"""

import contextlib
from typing import Callable, Iterator, Optional, TypeVar

import numpy as np

from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model.assembly import MooringModel

CHECK_INTERVAL = 50.0
"""s of simulated time between two looks at the state reached."""

DURATION = 3000.0
"""s of simulated time after which the relaxation gives up.  config/surface_buoy.yaml on
160 m chains comes to rest in 450 s with 4 masses a line and in 1100 s with 20
(docs/model.md, "A slack chain in a current")."""

FRICTION = 0.5
"""Friction coefficient (transverse and axial) that damps the grounded masses of a model
without seabed friction while it relaxes."""

Rest = TypeVar('Rest')


def relax(model: MooringModel, still_rest: np.ndarray, t: float,
          at_rest: Callable[[np.ndarray], Optional[Rest]]) -> Optional[tuple]:
    """
    Return (rest, simulated s) of the first state the dynamics reach that is at rest, or None.

    From ``still_rest``, the rest state without current at time ``t`` (s), the current
    of the model's fluid at ``t`` is ramped in and the dynamics run; every
    :data:`CHECK_INTERVAL` after the ramp the state reached, with its velocities set to
    zero, goes to ``at_rest``, which returns the rest state found from it or None.  None
    when the end points or the winches move, when nothing is at rest within
    :data:`DURATION`, or when the integration fails (a state out of bounds).  The model's
    fluid and friction are restored in every case.
    """
    if not _frozen(model, t):
        return None
    config = model.config
    calm = waves.FluidField((), 'airy', config.water.depth, config.water.gravity)
    flow = waves.FluidField((), 'airy', config.water.depth, config.water.gravity,
                            current=model.fluid.current_at(t))
    fluid = model.fluid
    ramped = waves.RampedField(calm, flow, t, config.waves.ramp_time)
    ramp_end = t + config.waves.ramp_time
    try:
        with _damped(model):
            model.set_fluid(ramped)
            stepper = integrate.Stepper(model, still_rest, t)
            reached = t
            while reached < t + DURATION:
                reached = max(reached + CHECK_INTERVAL, ramp_end)
                try:
                    state = stepper.advance_to(reached).copy()
                except RuntimeError:    # the integration failed (integrate.Stepper._fail)
                    return None
                state[model.n_q:] = 0.0
                model.set_fluid(fluid)          # the static equations at t, in the current
                rest = at_rest(state)
                model.set_fluid(ramped)
                if rest is not None:
                    return rest, reached - t
    finally:
        model.set_fluid(fluid)
    return None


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


def _frozen(model: MooringModel, t: float) -> bool:
    """Return True when the end points and the winches' lengths stay as at ``t`` (s)."""
    later = t + DURATION
    positions, velocities = model.end_points(t)
    if np.any(velocities) or not np.array_equal(positions, model.end_points(later)[0]):
        return False
    lengths = model.layout_at(t).length.copy()
    return bool(np.array_equal(lengths, model.layout_at(later).length))
