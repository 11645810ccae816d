"""
The step floor of the bounded-cost mode: the cost model that keeps integration in real time.

While the node paces against the wall clock (a real-time factor r > 0), the integrator
runs in its bounded-cost mode (:mod:`buoy_mooring_ros.model.rosenbrock`): its step floor
is set after every tick from the measured wall time of a step c, as ``r c /
integrator.realtime_budget`` (at least ``integrator.min_step``, at most
:data:`FLOOR_LIMIT`), so that integration takes that share of the wall clock however stiff
the moment is, while the floor's steps keep their error estimate within
rosenbrock.FLOOR_ERROR_LIMIT x the tolerance (beyond it the floor yields, and the run
slows down rather than blowing up); steps above the floor are the adaptive ones, with
their accuracy (docs/model.md, "Real time").  Units s.
"""

from buoy_mooring_ros.model.system import IntegratorConfig

FLOOR_LIMIT = 0.05
"""s: the step floor of the bounded-cost mode is never set above this."""

STEP_EVALUATIONS = 8
"""A first estimate of a step's cost, in right-hand sides: four stages, the end point,
and the Jacobian and factorization, before the first tick has measured it (the start of
a run may be its stiffest moment: the paper's release from straight lines)."""

COST_SMOOTHING = 0.2
"""Weight of the newest tick in the running mean of the wall time per step."""


class StepFloor:
    """
    The floor (s) of the integrator's steps from the pacing and the measured cost of a step.

    Parameters
    ----------
    settings : IntegratorConfig
        ``integrator.min_step`` (s) and ``integrator.realtime_budget`` (share of the wall
        clock); replaced with :attr:`settings` when the parameters change.
    rhs_cost : float
        Measured wall time (s) of one right-hand side: the first estimate of a step's
        cost is :data:`STEP_EVALUATIONS` of them.

    """

    def __init__(self, settings: IntegratorConfig, rhs_cost: float) -> None:
        self.settings = settings
        self.real_time_factor = 0.0
        self.step_cost = STEP_EVALUATIONS * rhs_cost
        """Running mean of the wall time of one integrator step (s); at first an estimate."""

    def current(self) -> float:
        """Return the step floor now (s): ``integrator.min_step``, raised while pacing."""
        floor = self.settings.min_step
        if self.real_time_factor > 0.0:
            floor = max(floor, self.real_time_factor * self.step_cost
                        / self.settings.realtime_budget)
        return min(floor, FLOOR_LIMIT)

    def set_pacing(self, real_time_factor: float) -> float:
        """Pace at ``real_time_factor`` (0: not paced); return the new floor (s)."""
        self.real_time_factor = float(real_time_factor)
        return self.current()

    def measured(self, steps: int, wall_time: float) -> float:
        """Take the wall time (s) of ``steps`` steps into the mean; return the floor (s)."""
        if steps > 0:
            cost = wall_time / steps
            self.step_cost = (cost if self.step_cost == 0.0 else
                              (1.0 - COST_SMOOTHING) * self.step_cost + COST_SMOOTHING * cost)
        return self.current()
