"""
The simulation thread of the node: a paced loop over a Simulation, fed by an inbox.

ROS-free but for ros/events.py's message types.  docs/interface.md, "Time and pacing",
"Services".

Threads and ownership.  :class:`SimulationLoop` runs in a thread of its own and is the
only one that touches its :class:`~buoy_mooring_ros.simulation.Simulation`, its
:class:`~buoy_mooring_ros.ros.pacing.Pacer`, the pause state, its events'
:class:`~buoy_mooring_ros.ros.events.EventLog` and the publisher and reporter it is given.
The executor's threads reach it only through its :class:`~buoy_mooring_ros.ros.inbox.Inbox`
(ros/inbox.py), which holds, behind a lock:

* *commands* (services, parameter changes): queued in order and run between two ticks;
  a service waits for its command's result (:meth:`SimulationLoop.call`);
* *latched inputs* (sea state, current, wrench, one end-point sample and one winch target
  per line): a new message replaces the one not yet taken.  They
  do not wake the loop; it takes them once per tick, just before it integrates (and along
  with any command, in arrival order), and applies them together
  (:meth:`Simulation.batch`), so that input streams cost at most one restart of the
  integrator per tick whatever their rates.  Inputs of kinds that the loop does not know
  are applied by the function registered for them (:meth:`SimulationLoop.on_input`).

Each item carries the number of its arrival, so that the loop applies commands and
inputs in the order in which they came.

A tick: wait until it is due (running the commands that wake the loop), take the inbox,
report, integrate to the tick's time, publish the state and its events, account for the
wall time.  While paused or failed the loop only takes its inbox and reports, every
:data:`IDLE_WAIT`.

Bounded work: one pass of the loop integrates for at most :data:`WORK_BUDGET` of wall
time (a deadline handed to :meth:`Simulation.advance`).  A tick that is not done by then
stays pending: the next pass takes the inbox, reports and goes on integrating towards
the same tick's time without waiting, and publishes when it gets there.  So commands
(services, parameters) wait for at most about one budget, ``/diagnostics`` keeps its rate
and a stop is seen within a budget, however long the tick takes; simulated time lags,
and the pacer counts the overruns.
"""

from concurrent.futures import Future
import functools
import threading
import time
from typing import Any, Callable, Dict, Hashable, Optional, Sequence, Tuple

import numpy as np

from buoy_mooring_ros.model.system import SystemConfig
from buoy_mooring_ros.ros.events import EventLog
from buoy_mooring_ros.ros.inbox import COMMAND
from buoy_mooring_ros.ros.inbox import Inbox
from buoy_mooring_ros.ros.pacing import Pacer
from buoy_mooring_ros.ros.reporting import RunState
from buoy_mooring_ros.ros.reporting import Tick
from buoy_mooring_ros.ros.settings import node_settings
from buoy_mooring_ros.simulation import Simulation

IDLE_WAIT = 0.02
"""Wall-clock wait (s) of the simulation thread while paused or failed."""

WAKE_CHECK = 0.05
"""Longest wait (s) of the simulation thread without looking at its stop flag."""

SERVICE_TIMEOUT = 120.0
"""Longest wait (s) of a service for the simulation thread."""

WORK_BUDGET = 0.1
"""Longest integration (s, wall) in one pass of the loop: services wait about this long for
the simulation thread at most, well inside the 1 s of docs/interface.md, and it is five
ticks at the default 50 Hz, so that a tick that only overruns a little is not split."""

FAILURE_LOG_THROTTLE = 2.0
"""s (wall): a failure of the integration is logged at most once in this long."""


class SimulationLoop:
    """
    The paced loop of the node; see the module docstring.

    Parameters
    ----------
    sim : Simulation
        The run; from now on touched by the loop's thread only.
    publish_rate : float
        Ticks per second (Hz).
    publisher : StatePublisher
        :class:`~buoy_mooring_ros.ros.publishing.StatePublisher` or a stand-in with its
        methods ``start``, ``state``, ``fixed_markers`` and ``clear_markers``.
    reporter : Reporter
        :class:`~buoy_mooring_ros.ros.reporting.Reporter`.
    log_error : callable
        ``log_error(text)`` logs an error (a failed integration, an input not applied).
    clock : callable
        Steady clock (s); :func:`time.monotonic`.
    alive : callable
        ``alive()`` is False once the process shuts down: the loop then ends quietly
        when publishing fails.
    publish_events : callable
        ``publish_events(events)`` sends the events of a state (ros/events.py, EventLog).

    """

    def __init__(self, sim: Simulation, publish_rate: float, publisher, reporter,
                 log_error: Callable[[str], None] = lambda text: None,
                 clock: Callable[[], float] = time.monotonic,
                 alive: Callable[[], bool] = lambda: True,
                 publish_events: Callable[[list], None] = lambda events: None) -> None:
        self.sim = sim
        self.inbox = Inbox()
        self._publisher, self._reporter = publisher, reporter
        self._log_error, self._clock, self._alive = log_error, clock, alive
        self._pacer = Pacer(publish_rate, sim.real_time_factor, clock(), sim.t)
        self._events = EventLog(sim.system.lines, sim.system.events, publish_events)
        self._paused = False
        self._moved: Tuple[str, ...] = ()
        self._appliers: Dict[str, Callable[[Dict[Hashable, Any]], None]] = {}
        self._logged_failure: Optional[str] = None
        self._failure_logged_at = -FAILURE_LOG_THROTTLE
        self._steps, self._integration = 0, 0.0
        """Steps and integration wall time (s) of the passes of a pending tick."""
        self._pending: Optional[Tuple[float, int]] = None
        """A tick not finished in its pass: (simulated time s, pacer generation)."""
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self.run, name='simulation', daemon=True)
        self.parted: Tuple[str, ...] = tuple(sim.parted)
        """Names of the parted lines (written by the simulation thread, read by any)."""

    # ------------------------------------------------------------ any thread
    def start(self) -> None:
        """Start the simulation thread."""
        self._thread.start()

    def stop(self, timeout: float = 10.0) -> None:
        """Stop the simulation thread, wait for it, and fail the commands still queued."""
        self._stop.set()
        self.inbox.wake()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)
        for key, value in self.inbox.take():  # services waiting for the loop answer at once
            if key == COMMAND and value[1] is not None:
                value[1].set_exception(RuntimeError('the node is shutting down'))

    @property
    def stopped(self) -> bool:
        """Return whether :meth:`stop` was called."""
        return self._stop.is_set()

    def submit(self, command: Callable[[], Any]) -> None:
        """Run ``command()`` on the simulation thread between two ticks; do not wait."""
        self.inbox.submit(command)

    def call(self, command: Callable[[], Tuple[bool, str]],
             timeout: float = SERVICE_TIMEOUT) -> Tuple[bool, str]:
        """Run ``command()`` on the simulation thread; return its (success, message)."""
        future: Future = Future()
        self.inbox.submit(command, future)
        deadline = time.monotonic() + timeout
        while True:
            try:
                return future.result(timeout=0.5)
            except TimeoutError:
                if self._stop.is_set():
                    return False, 'failed: the node is shutting down'
                if time.monotonic() > deadline:
                    return False, f'failed: no answer within {timeout:g} s'
            except Exception as error:  # the command failed: report it, do not crash
                return False, f'failed: {error or type(error).__name__}'

    def latch_waves(self, rows: np.ndarray) -> None:
        """Take the sea state (k, 4) rows from the next tick on."""
        self.inbox.latch('waves', rows)

    def latch_current(self, current: np.ndarray) -> None:
        """Take the current (3,) m/s from the next tick on."""
        self.inbox.latch('current', current)

    def latch_wrench(self, wrench: Tuple[np.ndarray, np.ndarray, str]) -> None:
        """Take the external (force N, torque N m, frame 'world' or 'buoy') from the next tick."""
        self.inbox.latch('wrench', wrench)

    def latch_end_point(self, index: int,
                        sample: Tuple[np.ndarray, Optional[float]]) -> None:
        """Take the end-point sample (position (3,) m, stamp s or None) of line ``index``."""
        self.inbox.latch(('end_point', index), sample)

    def on_input(self, kind: str, apply: Callable[[Dict[Hashable, Any]], None]) -> None:
        """
        Register ``apply`` for the latched inputs ``(kind, part)`` (see :meth:`latch`).

        On the simulation thread, in the batch of a tick's inputs, ``apply({part:
        value})`` gets the latest value of each part that arrived since the last tick.
        Call it before :meth:`start`.
        """
        self._appliers[kind] = apply

    def latch(self, kind: str, part: Hashable, value: Any) -> None:
        """Take ``value`` as input ``part`` of a registered ``kind`` at the next tick."""
        self.inbox.latch((kind, part), value)

    def set_parameters(self, system: SystemConfig, names: Sequence[str]) -> None:
        """Apply the run-time parameters ``names`` of ``system`` (validated) between ticks."""
        self.inbox.submit(lambda: self._apply_parameters(system, names))

    def reset(self) -> Tuple[bool, str]:
        """``~/reset``: back to the initial state; return (success, message)."""
        return self.call(self._reset)

    def pause(self, paused: bool) -> Tuple[bool, str]:
        """``~/pause``: stop (True) or resume (False) simulated time."""
        return self.call(lambda: self._pause(paused))

    def settle(self) -> Tuple[bool, str]:
        """``~/settle``: jump to the static equilibrium under the present loads."""
        return self.call(self._settle)

    # ----------------------------------------------------- simulation thread
    def run(self) -> None:
        """:meth:`begin`, then :meth:`tick` until :meth:`stop` (the thread's target)."""
        try:
            self.begin()
            while not self._stop.is_set():
                self.tick()
        except Exception as error:  # after shutdown publishing fails: end quietly
            if self._alive() and not self._stop.is_set():
                self._log_error(f'simulation thread stopped: {error}')
                raise

    def begin(self) -> None:
        """Start the schedule and the reports now, and publish the first state."""
        now = self._clock()
        self._pacer.anchor(now, self.sim.t)
        self._reporter.restart(now, self.sim.t)
        snap = self.sim.snapshot()
        self._publisher.start(snap, self.sim.system)
        self._events.update(snap)
        self._reporter.published(snap)

    def tick(self) -> None:
        """Run one pass: wait until due, take the inbox, report, integrate, publish."""
        sim, pacer = self.sim, self._pacer
        if self._paused or sim.failure:
            self._pending = None
            self._idle()
            return
        if self._pending is None:
            generation = pacer.generation
            t, due = pacer.next_tick()
            while not self._stop.is_set():
                remaining = due - self._clock()
                if remaining <= 0.0:
                    break
                if self.inbox.wait(min(remaining, WAKE_CHECK)):
                    self.take_inbox()
        else:
            t, generation = self._pending
        self._pending = None
        self.take_inbox()
        self._reporter.report(self._clock(), self.run_state)
        if (self._stop.is_set() or self._paused or sim.failure
                or pacer.generation != generation or t <= sim.t):
            return      # a command moved the schedule or the state: plan this tick again
        start = self._clock()
        try:
            snap = sim.advance(t, start + WORK_BUDGET)
        except RuntimeError:
            return      # sim.failure is set: logged and reported from the next tick on
        finally:
            self._note_parts()     # a break before a failure or a deadline counts too
        integrated = self._clock()
        self._integration += integrated - start
        if snap is None:
            self._pending = (t, generation)
            self._steps += sim.stepper.last_steps
            return
        self._publisher.state(snap, self._moved)
        self._events.update(snap)
        now = self._clock()
        stepper = sim.stepper
        steps, self._steps = self._steps + stepper.last_steps, 0
        integration, self._integration = self._integration, 0.0
        self._reporter.tick(snap, Tick(
            steps=steps, floor_steps=stepper.floor_steps,
            floor_error=stepper.last_floor_error, integration=integration,
            publishing=now - integrated, overrun=pacer.finished(now),
            sub_floor_steps=stepper.sub_floor_steps))

    def _idle(self) -> None:
        """Paused or failed: take the inbox, report, wait a little."""
        sim = self.sim
        now = self._clock()
        if (sim.failure and sim.failure != self._logged_failure
                and now - self._failure_logged_at >= FAILURE_LOG_THROTTLE):
            self._logged_failure, self._failure_logged_at = sim.failure, now
            self._log_error(f'integration failed, holding the last good state '
                            f'(call ~/reset or ~/settle): {sim.failure}')
        self.take_inbox()
        self._reporter.report(self._clock(), self.run_state)
        self.inbox.wait(IDLE_WAIT)
        self._pacer.anchor(self._clock(), sim.t)

    def run_state(self) -> RunState:
        """Return what a report shows of the run now."""
        sim, stepper = self.sim, self.sim.stepper
        return RunState(t=sim.t, failure=sim.failure, paused=self._paused,
                        real_time_factor=self._pacer.real_time_factor,
                        overruns=self._pacer.overruns, steps=stepper.n_steps,
                        rhs_evaluations=stepper.nfev, floor_steps=stepper.floor_steps,
                        min_step=sim.min_step, step_cost=sim.step_cost,
                        events=self._events.counts(),
                        sub_floor_steps=stepper.sub_floor_steps)

    def take_inbox(self) -> None:
        """Apply what the inbox holds, in arrival order: inputs batched, commands one by one."""
        inputs: Dict[Hashable, Any] = {}
        for key, value in self.inbox.take():
            if key == COMMAND:
                self._apply_inputs(inputs)
                inputs = {}
                self._run_command(*value)
            else:
                inputs[key] = value
        self._apply_inputs(inputs)

    def _run_command(self, command: Callable, future: Optional[Future]) -> None:
        try:
            result = command()
        except Exception as error:  # report to the caller, keep simulating
            if future is None:
                self._log_error(f'input not applied: {error}')
            else:
                future.set_exception(error)
            return
        finally:
            self._note_parts()
        if future is not None:
            future.set_result(result)

    def _note_parts(self) -> None:
        """Update :attr:`parted` from the simulation (after a tick, after a command)."""
        self.parted = tuple(self.sim.parted)

    def _apply_inputs(self, inputs: Dict[Hashable, Any]) -> None:
        """
        Apply latched inputs: sea state, wrench, end-point samples, the registered kinds.

        Any of them also ends a failure (the simulation goes on from its last good state:
        the input may have removed the cause).
        """
        if not inputs:
            return
        sim = self.sim
        sea = {name: inputs[key] for key, name in (('waves', 'components'),
                                                   ('current', 'current')) if key in inputs}
        changes = []
        if sea:
            changes.append(lambda: sim.set_sea(**sea))
        if 'wrench' in inputs:
            changes.append(lambda: sim.set_external(*inputs['wrench']))
        parts: Dict[str, Dict[Hashable, Any]] = {}
        for key, value in inputs.items():
            if isinstance(key, tuple):
                parts.setdefault(key[0], {})[key[1]] = value
        samples = parts.pop('end_point', None)
        if samples:
            changes.append(lambda: sim.end_point_samples(samples))
        changes += [functools.partial(self._appliers[kind], values)
                    for kind, values in parts.items()]
        with sim.batch():   # one restart of the integrator for all of them
            for change in changes:
                try:
                    change()
                except Exception as error:  # a bad input must not stop the simulation
                    self._log_error(f'input not applied: {error}')
        if samples:
            moved = tuple(sim.moved_lines)
            if moved != self._moved:
                self._moved = moved
                self._publisher.fixed_markers(sim.system, moved, sim.t, delete_first=True)

    def _apply_parameters(self, system: SystemConfig, names: Sequence[str]) -> None:
        sim = self.sim
        if 'real_time_factor' in names:
            rtf = node_settings(system).real_time_factor
            self._pacer.set_real_time_factor(rtf, self._clock(), sim.t)
            sim.set_pacing(rtf)
        sim.apply_runtime(system, names)
        self._events.set_thresholds(system.events)

    def _after_jump(self, reset_markers: bool) -> None:
        """Publish the new state at once; restart the events and the schedule (jumps)."""
        sim = self.sim
        if reset_markers:
            self._moved = ()
            self._publisher.clear_markers(sim.system, sim.t)
        snap = sim.snapshot()
        self._publisher.state(snap, self._moved)
        self._events.restart(snap)
        self._reporter.published(snap)
        self._pacer.anchor(self._clock(), sim.t)

    def _reset(self) -> Tuple[bool, str]:
        self.sim.reset()
        self._after_jump(reset_markers=True)
        return True, f'reset to the initial state at t = {self.sim.t:.3f} s'

    def _pause(self, paused: bool) -> Tuple[bool, str]:
        if bool(paused) != self._paused:    # the same state again keeps the schedule
            self._paused = bool(paused)
            self._pacer.anchor(self._clock(), self.sim.t)
        return True, f'{"paused" if self._paused else "running"} at t = {self.sim.t:.3f} s'

    def _settle(self) -> Tuple[bool, str]:
        ok, text = self.sim.settle()
        if ok:
            self._after_jump(reset_markers=False)
        return ok, text
