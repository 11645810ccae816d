"""
What the node reports about its run: ``/diagnostics`` once a second and a status line.

docs/interface.md, "Diagnostics" and "Starting the node".  :class:`Reporter` keeps the
totals of the simulation thread (:class:`Counters`), takes a window of them every
:data:`DIAGNOSTICS_PERIOD` of wall time, and makes of it the level, message and values of
the one diagnostic status, and every :data:`STATUS_PERIOD` the one-line status log.  It
is ROS-free: what it makes goes out through the two callables it is given (the node's
diagnostics publisher and logger).  It is used by the simulation thread only
(:class:`~buoy_mooring_ros.ros.loop.SimulationLoop`); the count of rejected inputs, which
the executor's threads write, comes through ``rejected()`` (a locked read).
"""

from dataclasses import dataclass
from dataclasses import field
from dataclasses import fields
from dataclasses import replace
from typing import Callable, Dict, Optional, Tuple

from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import rosenbrock

DIAGNOSTICS_PERIOD = 1.0
"""Wall-clock seconds between /diagnostics messages."""

STATUS_PERIOD = 10.0
"""Wall-clock seconds between the one-line status logs."""

OK, WARN, ERROR = 0, 1, 2
"""Levels of diagnostic_msgs/msg/DiagnosticStatus."""


@dataclass
class Counters:
    """Totals of the simulation thread since start-up (wall times in s)."""

    ticks: int = 0
    steps: int = 0
    floor_steps: int = 0
    sub_floor_steps: int = 0
    overruns: int = 0
    rejected: int = 0
    integration: float = 0.0
    publishing: float = 0.0

    def since(self, before: 'Counters') -> 'Counters':
        """Return the increments since ``before``."""
        return Counters(*(getattr(self, f.name) - getattr(before, f.name)
                          for f in fields(self)))


@dataclass(frozen=True)
class Tick:
    """One published tick, as the simulation thread measured it."""

    steps: int
    """Integrator steps taken in the tick."""
    floor_steps: int
    """Steps at the step floor since start-up (the stepper's total)."""
    floor_error: float
    """Largest error estimate of a step at the floor in the tick (x the tolerance)."""
    integration: float
    """Wall time (s) of the integration."""
    publishing: float
    """Wall time (s) of the publishing."""
    overrun: bool
    """The tick ended after the next one was due."""
    sub_floor_steps: int = 0
    """Steps below the floor since start-up (the stepper's total: the floor yielded)."""


@dataclass(frozen=True)
class RunState:
    """The state of the run that a report shows (read on the simulation thread)."""

    t: float
    """Simulated time reached (s)."""
    failure: Optional[str]
    """Why the integration failed, or None."""
    paused: bool
    real_time_factor: float
    """The target."""
    overruns: int
    """Step overruns since start-up (the pacer's count)."""
    steps: int
    """Integrator steps since start-up."""
    rhs_evaluations: int
    floor_steps: int
    """Integrator steps at the floor since start-up."""
    min_step: float
    """The integrator's present step floor (s)."""
    step_cost: float
    """Running mean of the wall time of one integrator step (s)."""
    events: Dict[str, int] = field(default_factory=dict)
    """Slack and snap events published since start-up, per line and kind
    ({``events <line> <kind>``: count}, :meth:`buoy_mooring_ros.ros.events.EventLog.counts`)."""
    sub_floor_steps: int = 0
    """Integrator steps below the floor since start-up (where the floor yielded)."""


class Reporter:
    """
    Diagnostics and status lines of the run; see the module docstring.

    Parameters
    ----------
    publish : callable
        ``publish(t, level, message, values)`` sends the diagnostic status (``t`` the
        simulated time, s; ``level`` :data:`OK`, :data:`WARN` or :data:`ERROR`; ``values``
        {key: text}).
    info : callable
        ``info(text)`` logs the status line.
    rejected : callable
        ``rejected()`` returns the count of input messages rejected since start-up.
    now, t : float
        Wall time (s, steady clock) and simulated time (s) at the start.

    """

    def __init__(self, publish: Callable[[float, int, str, Dict[str, str]], None],
                 info: Callable[[str], None], rejected: Callable[[], int] = lambda: 0,
                 now: float = 0.0, t: float = 0.0) -> None:
        self._publish, self._info, self._rejected = publish, info, rejected
        self.counters = Counters()
        self.measured_rtf = 0.0
        """Simulated seconds per wall second over the last window."""
        self.last_snapshot: Optional[outputs.Snapshot] = None
        """The state published last (for the slack segments and the status line)."""
        self._floor_error = 0.0
        self._window: Tuple[float, float, Counters] = (now, t, Counters())
        self._next_diagnostics = now
        self._next_status = now + STATUS_PERIOD

    def restart(self, now: float, t: float) -> None:
        """Start the first window at wall ``now`` (s) and simulated ``t`` (s)."""
        self._window = (now, t, replace(self.counters))
        self._next_diagnostics = now
        self._next_status = now + STATUS_PERIOD

    def published(self, snap: outputs.Snapshot) -> None:
        """Keep ``snap`` as the state published last (a tick, or the state after a jump)."""
        self.last_snapshot = snap

    def tick(self, snap: outputs.Snapshot, tick: Tick) -> None:
        """Count a published tick of state ``snap``."""
        self.last_snapshot = snap
        counters = self.counters
        counters.ticks += 1
        counters.steps += tick.steps
        counters.floor_steps = tick.floor_steps
        counters.sub_floor_steps = tick.sub_floor_steps
        counters.integration += tick.integration
        counters.publishing += tick.publishing
        counters.overruns += tick.overrun
        self._floor_error = max(self._floor_error, tick.floor_error)

    def report(self, now: float, state: Callable[[], RunState]) -> None:
        """
        Publish the diagnostics and log the status line when they are due at ``now``.

        ``state()`` returns the run's state; it is called only when something is due.
        """
        if now >= self._next_diagnostics:
            self._next_diagnostics = now + DIAGNOSTICS_PERIOD
            run = state()
            self._publish(run.t, *self.diagnostics(now, run))
        if now >= self._next_status:
            self._next_status = now + STATUS_PERIOD
            self._info(self.status_line(state()))

    def status_line(self, state: RunState) -> str:
        """Return the status line: simulated time, real-time factor, tensions at the buoy."""
        snap = self.last_snapshot
        tensions = ', '.join(f'{name} {line.tensions[0]:.1f} N'
                             for name, line in snap.lines.items()) if snap else 'none'
        tensions = tensions or 'no lines'
        return (f't = {state.t:.2f} s, real-time factor {self.measured_rtf:.3g} (target '
                f'{state.real_time_factor:g}), tension at the buoy: {tensions}')

    def diagnostics(self, now: float, state: RunState) -> Tuple[int, str, Dict[str, str]]:
        """
        Close the window at wall ``now`` (s); return its (level, message, values).

        The next window starts at ``now``.
        """
        wall0, t0, before = self._window
        self.counters.rejected = self._rejected()
        window = self.counters.since(before)
        elapsed = max(now - wall0, 1e-9)
        self.measured_rtf = (state.t - t0) / elapsed
        self._window = (now, state.t, replace(self.counters))
        overruns, rejected, ticks = window.overruns, window.rejected, max(window.ticks, 1)
        snap = self.last_snapshot
        if state.failure:
            level = ERROR
            text = f'integration failed, holding (call ~/reset): {state.failure}'
        elif state.paused:
            level, text = OK, 'paused'
        elif overruns:
            level = WARN
            text = f'falling behind real time ({overruns} step overruns in {elapsed:.1f} s)'
        elif rejected:
            level, text = WARN, f'{rejected} input messages rejected'
        elif window.floor_steps:
            level = WARN
            text = (f'accuracy bounded to keep real time: {window.floor_steps} steps at the '
                    f'{1e3 * state.min_step:.3g} ms floor, error estimate up to '
                    f'{self._floor_error:.3g} x the tolerance')
            if window.sub_floor_steps:
                text += (f', {window.sub_floor_steps} steps below the floor (it yields to '
                         f'errors above {rosenbrock.FLOOR_ERROR_LIMIT:g} x)')
        else:
            level, text = OK, 'running'
        parted = parted_text(snap)
        if parted and not state.failure:
            level = max(level, WARN)
            text = parted if text == 'running' else f'{parted}; {text}'
        values = {
            'simulated time (s)': f'{state.t:.6f}',
            'real-time factor target': f'{state.real_time_factor:g}',
            'real-time factor measured': f'{self.measured_rtf:.4g}',
            'step overruns': str(state.overruns),
            'step overruns in window': str(overruns),
            'integrator steps per tick': f'{window.steps / ticks:.3g}',
            'integration wall time per tick (ms)': f'{1e3 * window.integration / ticks:.3g}',
            'publishing wall time per tick (ms)': f'{1e3 * window.publishing / ticks:.3g}',
            'integrator steps': str(state.steps),
            'integrator step floor (ms)': f'{1e3 * state.min_step:.3g}',
            'integrator wall time per step (us)': f'{1e6 * state.step_cost:.3g}',
            'steps at the floor': str(state.floor_steps),
            'steps at the floor in window': str(window.floor_steps),
            'largest error at the floor in window (x tolerance)': f'{self._floor_error:.3g}',
            'steps below the floor': str(state.sub_floor_steps),
            'steps below the floor in window': str(window.sub_floor_steps),
            'rhs evaluations': str(state.rhs_evaluations),
            'slack segments': str(snap.slack_segments if snap else 0),
            'parted lines': parted or 'none',
            **{key: str(count) for key, count in state.events.items()},
            'rejected inputs': str(self.counters.rejected),
            'state': 'failed' if state.failure else 'paused' if state.paused else 'running',
        }
        self._floor_error = 0.0
        return level, text, values


def parted_text(snap: Optional[outputs.Snapshot]) -> str:
    """Return what ``snap`` says of the parted lines ('' if none): each line's break."""
    if snap is None:
        return ''
    parts = [f'line {name} parted at segment {line.parted.segment} (t = {line.parted.t:.3f} '
             f's, {line.parted.tension:.4g} N, {line.parted.cause})'
             for name, line in snap.lines.items() if line.parted is not None]
    return ', '.join(parts)
