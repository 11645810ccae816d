"""
:class:`Simulation`: model, stepper and inputs of one run, without any ROS.

:class:`Simulation` owns the :class:`~buoy_mooring_ros.model.assembly.MooringModel` and
its :class:`~buoy_mooring_ros.model.integrate.Stepper` and applies the node's inputs to
them between publish ticks: sea state and current (ramped in over ``waves.ramp_time``
with :class:`~buoy_mooring_ros.model.waves.RampedField`), external wrench, end-point
samples (:class:`~buoy_mooring_ros.model.trajectory.EndPointTracker`), winch targets
(:class:`~buoy_mooring_ros.model.winch.Winch`), the host-driven buoy
(:class:`~buoy_mooring_ros.simulation.host_buoy.HostBuoy`, ``buoy.motion``), reset and
settle.  Every input change restarts the stepper, so that no integrator step straddles
it.  It is used from one thread only (the node's simulation thread,
:mod:`buoy_mooring_ros.ros.loop`).  Units SI, world frame.

Lines that part (:mod:`~buoy_mooring_ros.model.parting`): at a rated segment's breaking
load, checked on the grid of :mod:`~buoy_mooring_ros.simulation.failures` and at the end
of each :meth:`Simulation.advance` (:func:`~buoy_mooring_ros.model.bounds.breaks`); at a
line's ``failure.time``, reached exactly; or by :meth:`Simulation.part` (``parted``
set).  Each break is an input change:
the integrator restarts after it.

Inputs: every change of an input goes through :meth:`Simulation.batch`, which goes on
from the last good state after a failure and restarts the integrator once at its end,
for all the changes made inside it (the node's loop applies each tick's inputs in one).

Real time: while the node paces against the wall clock (:meth:`Simulation.set_pacing`
with a real-time factor r > 0), the integrator runs in its bounded-cost mode, with the
step floor of :class:`~buoy_mooring_ros.simulation.step_floor.StepFloor`.

Bounded work and holding (docs/interface.md, "Bad input and failures"): the node gives
every :meth:`Simulation.advance` a wall-clock deadline; the integrator stops at the first
step end after it and the caller goes on from there in its next call, so that no call
blocks for long whatever the equations do.  The simulation *fails* and holds (no more
integration, :attr:`Simulation.failure` says why) when the state is not finite, when it
is outside the physical bounds of :func:`~buoy_mooring_ros.model.bounds.out_of_bounds`
(speeds, tensions against ``line.<name>.breaking_load``, points outside the water
column), or when the integrator is stalled: every call cut by its deadline for
:data:`STALL_TIME` while simulated time advanced by less than :data:`STALL_RATE` of the
wall time.  It recovers by :meth:`Simulation.reset`, :meth:`Simulation.settle`, or any
new input (the cause may be gone: the wrench set back to 0, say), which restarts from
the last good state.
"""

import contextlib
import functools
import time
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import bounds
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import parting
from buoy_mooring_ros.model import prescribed
from buoy_mooring_ros.model import trajectory
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model import winch
from buoy_mooring_ros.model.system import SystemConfig
from buoy_mooring_ros.simulation.failures import all_failure_parameters
from buoy_mooring_ros.simulation.failures import FailureSchedule
from buoy_mooring_ros.simulation.failures import next_check
from buoy_mooring_ros.simulation.host_buoy import HostBuoy
from buoy_mooring_ros.simulation.host_buoy import MOTION_SAMPLE_PERIOD
from buoy_mooring_ros.simulation.start import relaxation_note
from buoy_mooring_ros.simulation.start import start_state
from buoy_mooring_ros.simulation.step_floor import StepFloor

RHS_SAMPLES = 20
"""Right-hand sides timed for the first estimate of a step's cost (step_floor.py)."""

STALL_TIME = 2.0
"""s (wall): a stall is judged over this long a run of calls cut by their deadline."""

STALL_RATE = 0.01
"""Simulated seconds per wall second below which such a run is a stall.  The node's
bounded-cost mode keeps a sane model far above it; where its floor yields to the error
(docs/model.md, "Real time") a run slows down, and one that slows down to this rate
is judged stalled."""


def _input(method):
    """Make ``method`` an input change: inside :meth:`Simulation.batch`, however it is called."""
    @functools.wraps(method)
    def changing(self, *args, **kwargs):
        with self.batch():
            return method(self, *args, **kwargs)
    return changing


class Simulation:
    """
    Model, stepper and inputs of one run; see the module docstring.

    Parameters
    ----------
    system : SystemConfig
        The validated configuration (:func:`~buoy_mooring_ros.interface.parameters.from_params`).

    Raises
    ------
    StartupError
        ``initial_state: equilibrium`` and the static solve does not converge.

    """

    def __init__(self, system: SystemConfig) -> None:
        self.system = system
        self.model = assembly.MooringModel(system)
        self._limits = bounds.seabed_limits(system)   # of parameters fixed at start-up
        self.y0, self.start_note = start_state(self.model)
        """The start state, and '' or how the static solve reached it (start.start_state)."""
        self.stepper = integrate.Stepper(self.model, self.y0)
        self.line_names = [line.name for line in system.lines]
        self.winches = self._start_winches(system)
        self.failure: Optional[str] = None
        self._trackers: Dict[int, trajectory.EndPointTracker] = {}
        self._sea = system.sea
        self.floor = StepFloor(system.integrator, self._rhs_cost())
        self._good = (self.stepper.t, self.y0)
        self._stall: Optional[Tuple[float, float]] = None
        self._deferred: Optional[bool] = None   # in batch(): whether a restart is due
        self.host = HostBuoy(system.prescribed.table)
        self.set_buoy_motion(system.prescribed.motion)
        self.failures = FailureSchedule()
        self._failure_parameters(system, all_failure_parameters(system))

    def _rhs_cost(self) -> float:
        """Return the wall time (s) of one right-hand side at the initial state (measured)."""
        start = time.perf_counter()
        for _ in range(RHS_SAMPLES):
            self.model.rhs(0.0, self.y0)
        return (time.perf_counter() - start) / RHS_SAMPLES

    @property
    def t(self) -> float:
        """Return the simulated time (s) reached."""
        return self.stepper.t

    @property
    def moved_lines(self) -> Sequence[str]:
        """Return the names of the lines whose end point follows samples."""
        return [self.line_names[i] for i in sorted(self._trackers)]

    # ------------------------------------------------------------- stepping
    def set_pacing(self, real_time_factor: float) -> None:
        """Pace at ``real_time_factor`` (> 0: against the wall clock, bounded cost; 0: not)."""
        self.stepper.set_min_step(self.floor.set_pacing(real_time_factor))

    @property
    def real_time_factor(self) -> float:
        """Return the real-time factor paced at (0: not paced)."""
        return self.floor.real_time_factor

    @property
    def step_cost(self) -> float:
        """Return the running mean of the wall time of one integrator step (s)."""
        return self.floor.step_cost

    @property
    def min_step(self) -> float:
        """Return the integrator's present step floor (s, 0 for none)."""
        return self.stepper.min_step

    @contextlib.contextmanager
    def batch(self):
        """
        Make the input changes inside the ``with`` block one change, with one restart.

        After a failure it first goes back to the last good state (the new input may have
        removed the cause).  Restarts at the present state asked for inside it are made
        once, at its end; a restart at another state (a jump) is made at once.  A batch
        inside a batch is part of the outer one.
        """
        if self._deferred is not None:
            yield
            return
        self._recover()
        self._deferred = False
        try:
            yield
        finally:
            due, self._deferred = self._deferred, None
            if due:
                self._restart()

    def _restart(self, y: Optional[np.ndarray] = None, t: Optional[float] = None) -> None:
        """
        Restart the stepper (after an input change or a jump of the state).

        Inside :meth:`batch` a restart at the present state is deferred to its end.

        A state whose derivative overflows (absurd loads, say a wrench of 1e300 N) fails
        here: an integrator's first step size is not defined for it (ROS2 would take
        steps of length 0).
        """
        if self._deferred is not None and y is None and t is None:
            self._deferred = True
            return
        with np.errstate(all='ignore'):   # an overflow shows up as a failure
            self.stepper.reset(y, t)
            rate = self.model.rhs(self.stepper.t, self.stepper.y)
            if not np.isfinite(np.dot(rate, rate)):
                self.failure = (f'the state derivative overflows at t = {self.stepper.t:.6g} '
                                's (loads too large)')

    def advance(self, t: float, deadline: Optional[float] = None
                ) -> Optional[outputs.Snapshot]:
        """
        Integrate to ``t`` (s) and return the snapshot there.

        With a ``deadline`` (s, :func:`time.monotonic`) the integration may stop earlier
        (:meth:`Stepper.advance_to`): it then returns None, and the next call goes on.
        Raises RuntimeError (and keeps ``failure``) when the integration fails, the state
        stops being finite or leaves the physical bounds (:func:`bounds.out_of_bounds`), or the
        integrator is stalled; the simulation then holds until :meth:`reset`,
        :meth:`settle` or a new input.
        """
        if self.failure:
            raise RuntimeError(self.failure)
        if self.host.source is not None:
            return self._advance_source(t, deadline)
        while True:     # through the failure times and the break checks up to t
            when, index = self.failures.next_time(t)
            if when <= self.t:
                self.part(index, cause='time')
                continue
            stop = min(when, next_check(self.t, t, self.system, self.model.parts))
            snap = self._integrate(stop, deadline)
            if snap is None:
                return None
            if stop == when:
                self.part(index, cause='time')
                continue
            broke = self._part_overloaded(snap)
            if stop == t:
                return self.snapshot() if broke else snap

    def _integrate(self, t: float, deadline: Optional[float]) -> Optional[outputs.Snapshot]:
        """:meth:`advance` to ``t`` (s), without the failure times and break checks."""
        try:
            with np.errstate(all='ignore'):
                y = self._on_motion(self.stepper.advance_to(t, deadline), self.stepper.t)
                reached = self.stepper.t
                snap = outputs.snapshot(self.model, reached, y)
            self._measure_cost()
            if not is_finite(snap):
                raise RuntimeError(f'state is not finite at t = {reached:.6g} s')
            bound = bounds.out_of_bounds(snap, self.system, self._sea.components, self._limits)
            if bound:
                raise RuntimeError(f'state out of bounds at t = {reached:.6g} s: {bound}')
            self._check_progress(reached >= t)
        except Exception as error:  # any failure of the model holds the simulation
            self.failure = str(error) or type(error).__name__
            raise RuntimeError(self.failure) from None
        self._good = (reached, y)
        fluid = self.model.fluid
        if isinstance(fluid, waves.RampedField) and reached >= fluid.t_end:
            self.model.set_fluid(fluid.new)   # same field from t_end on: no restart
        return snap if reached >= t else None

    def _part_overloaded(self, snap: outputs.Snapshot) -> bool:
        """Part the lines of ``snap`` at their breaking loads (:func:`bounds.breaks`)."""
        found = bounds.breaks(snap, self.system)
        for index, (segment, tension) in found.items():
            with self.batch():
                self.failures.spend(index)
                self.model.part(index, parting.Part(segment, snap.t, tension, 'tension'))
                self.stepper.renew_jacobian()
                self._restart()
        return bool(found)

    def _check_progress(self, complete: bool) -> None:
        """Raise RuntimeError when calls have been cut by their deadline for too long."""
        if complete:
            self._stall = None
            return
        now, t = time.monotonic(), self.stepper.t
        if self._stall is None:
            self._stall = (now, t)
            return
        wall0, t0 = self._stall
        if now - wall0 < STALL_TIME:
            return
        if t - t0 < STALL_RATE * (now - wall0):
            raise RuntimeError(f'integrator stalled: {t - t0:.3g} s simulated in '
                               f'{now - wall0:.1f} s of wall time (t = {t:.6g} s)')
        self._stall = (now, t)

    def _recover(self) -> None:
        """After a failure, go on from the last good state (a new input may remove the cause)."""
        if self.failure:
            self.failure = None
            self._stall = None
            self.stepper.reset(self._good[1], self.stepper.t)

    def _measure_cost(self) -> None:
        """Take the wall time of the last steps into the step floor's cost model."""
        floor = self.floor.measured(self.stepper.last_steps, self.stepper.last_wall_time)
        if self.floor.real_time_factor > 0.0:
            self.stepper.set_min_step(floor)

    def snapshot(self) -> outputs.Snapshot:
        """Return the snapshot of the present state (raises RuntimeError if not finite)."""
        with np.errstate(all='ignore'):
            snap = outputs.snapshot(self.model, self.stepper.t, self._on_motion())
        if not is_finite(snap):
            raise RuntimeError(f'state is not finite at t = {self.stepper.t:.6g} s')
        return snap

    # --------------------------------------------------------------- inputs
    @_input
    def set_sea(self, components: Optional[np.ndarray] = None,
                current: Optional[Sequence[float]] = None, theory: Optional[str] = None,
                ramp_time: Optional[float] = None) -> None:
        """
        Change waves (k, 4) rows, current (3,) m/s and/or theory; ramp over ``ramp_time``.

        What is not given stays.  ``ramp_time`` defaults to ``waves.ramp_time``; 0 steps.
        The components of the present ``waves.spectrum`` (``system.waves.spectral``) add
        to ``components``.
        The ramp starts from the present field (:func:`_ramp_start`).
        """
        self._sea = self._sea.changed(components, current, theory,
                                      spectral=self.system.waves.spectral)
        new = self._sea.field(self.system.water)
        duration = self.system.waves.ramp_time if ramp_time is None else ramp_time
        if duration > 0.0:
            new = waves.RampedField(_ramp_start(self.model.fluid, self.t), new, self.t,
                                    duration)
        self.model.set_fluid(new)
        self._restart()

    @_input
    def set_external(self, force: Sequence[float], torque: Sequence[float],
                     frame: str) -> None:
        """Set the external force (N) and torque (N m) at G, in ``frame`` world or buoy."""
        self.model.set_external_load(force, torque, frame)
        self._restart()

    @_input
    def end_point_samples(self, samples: Dict[int, Tuple[np.ndarray, Optional[float]]]
                          ) -> int:
        """
        Take end-point samples {line index: (position (3,) m, stamp s or None)}.

        Returns how many were used (late or repeated ones are not).
        """
        used = 0
        for index, (position, stamp) in samples.items():
            tracker = self._trackers.get(index)
            if tracker is None:
                start = self.model.end_points(self.t)[0][index]
                speed = self.model.config.lines[index].end_point_max_speed
                tracker = trajectory.EndPointTracker(self.t, start, speed)
                self._trackers[index] = tracker
            if tracker.update(self.t, position, stamp):
                used += 1
                self.model.set_end_point(index, motion=tracker)   # its new trajectory
        if used:
            self._restart()
        return used

    @_input
    def apply_runtime(self, system: SystemConfig, names: Sequence[str]) -> None:
        """Apply the run-time parameters ``names`` that changed, from ``system``."""
        self.system = system
        self.floor.settings = system.integrator
        sea = {}
        if 'waves.components' in names or 'waves.theory' in names:
            sea.update(components=system.waves.components, theory=system.waves.theory)
        if 'current' in names:
            sea.update(current=system.current)
        if any(name.startswith('waves.spectrum.') for name in names):
            sea.setdefault('theory', system.waves.theory)   # spectral rows: from system
        if sea:     # what did not change (a sea state from the topic, say) stays
            self.set_sea(**sea)
        if any(name.startswith('external.') for name in names):
            external = system.external
            self.set_external(external.force, external.torque, external.frame)
        self._winch_parameters(system, names)
        self._failure_parameters(system, names)
        if 'buoy.motion' in names:
            self.set_buoy_motion(system.prescribed.motion)

    # ----------------------------------------------------------- line failure
    @_input
    def part(self, index: int, segment: Optional[int] = None, cause: str = 'command') -> bool:
        """
        Part line ``index`` now at ``segment`` (default its ``failure.segment``).

        Returns False when the line has parted already (it stays as it is).  The break's
        tension is the segment's at the present state (model/parting.py).
        """
        self.failures.spend(index)
        if index in self.model.parts:
            return False
        line = self.system.lines[index]
        segment = line.failure.segment if segment is None else int(segment)
        tension = float(self.snapshot().lines[line.name].tensions[segment])
        self.model.part(index, parting.Part(segment, self.t, tension, cause))
        self.stepper.renew_jacobian()
        self._restart()
        return True

    @property
    def parted(self) -> Dict[str, parting.Part]:
        """Return the lines parted so far: {line name: their break}."""
        return {self.line_names[index]: part for index, part in self.model.parts.items()}

    def _failure_parameters(self, system: SystemConfig, names: Sequence[str]) -> None:
        """Arm the changed ``failure.time`` of the lines; part those with ``parted`` set."""
        for index in self.failures.update(system, names, self.model.parts):
            self.part(index)

    # -------------------------------------------------------------- winches
    def _start_winches(self, system: SystemConfig, t: float = 0.0) -> list:
        """Return the lines' winches at their initial lengths, heading for winch_target."""
        winches = winch.start(system.lines, t)
        for index, unit in enumerate(winches):
            self.model.set_winch(index, unit.ramp)
        self.stepper.reset()        # the inputs changed
        return winches

    def set_length_target(self, index: int, target: float) -> str:
        """
        Send line ``index``'s winch to ``target`` (m) from its present length.

        Returns a warning ('' if none): a target beyond the winch limits is clamped to
        them.  Raises ValueError for a non-finite target (nothing changes).  Like every
        input, after a failure it goes on from the last good state.
        """
        unit = self.winches[index]
        _, warning = unit.set_target(self.t, target)
        with self.batch():
            self.model.set_winch(index, unit.ramp)
            self._restart()
        return warning

    def line_lengths(self) -> np.ndarray:
        """Return the unstretched lengths (nu,) m of the lines at the present time."""
        return self.model.line_lengths(self.t)

    def _winch_parameters(self, system: SystemConfig, names: Sequence[str]) -> None:
        """Apply changed ``line.<line>.winch_target`` parameters."""
        for index, line in enumerate(system.lines):
            if schema.line_parameter_name(line.name, 'winch_target') in names:
                self.set_length_target(index, line.winch_target)

    # ------------------------------------------------------------- services
    def reset(self, system: Optional[SystemConfig] = None) -> None:
        """
        Go back to the initial state; inputs back to the parameters' values.

        Simulated time goes on (stamps and ``/clock`` never run backwards).  Inputs that
        came from topics (sea state, current, wrench, end points) are dropped; parted
        lines are re-rigged (failure times already passed stay spent).
        """
        system = system or self.system
        self.system = system
        self.floor.settings = system.integrator
        self._sea = system.sea
        self.model.set_fluid(self._sea.field(system.water))
        self.model.set_external_load(system.external.force, system.external.torque,
                                     system.external.frame)
        for index, line in enumerate(system.lines):
            self.model.set_end_point(index, motion=None, position=line.end_point)
        self._trackers.clear()
        self.model.rig()
        self.winches = self._start_winches(system, self.t)
        self.failure = None
        self._stall = None
        self._good = (self.t, self.y0)
        self._restart(self.y0, self.t)
        self.set_buoy_motion('free')
        self.set_buoy_motion(system.prescribed.motion)

    def settle(self) -> Tuple[bool, str]:
        """
        Jump to the static equilibrium under the present loads; return (ok, message).

        A prescribed buoy stays at its present pose (the host's): only the lines are
        solved, and the message gives the mooring force the host then feels, the lines'
        at rest (:func:`equilibrium.mooring_wrench`: without the waves' drag, and
        without the damping of lines at rest against a moving vessel).
        """
        held = self.host.tracker is not None
        y = self._on_motion() if held else self.stepper.y
        guess = y if np.all(np.isfinite(y)) else self.y0
        try:
            with np.errstate(all='ignore'):
                result = equilibrium.solve(self.model, y_guess=guess, t=self.t,
                                           hold_buoy=held)
        except Exception as error:  # report any failure of the solve, keep the state
            return False, f'settle failed: {error}'
        if not (np.isfinite(result.residual) and np.all(np.isfinite(result.state))):
            return False, (f'settle failed: the static solve gave a non-finite state '
                           f'(largest force residual {result.residual:.3g} N)')
        self.failure = None
        self._stall = None
        self._good = (self.t, result.state)
        self._restart(result.state, self.t)
        position = self.snapshot().position
        wrench = ''
        if held:
            force = equilibrium.mooring_wrench(self.model, result.state, self.t)[0]
            wrench = f', mooring force [{force[0]:.6g}, {force[1]:.6g}, {force[2]:.6g}] N'
        note = relaxation_note(result)
        return True, (f'settled at t = {self.t:.3f} s: buoy at [{position[0]:.4f}, '
                      f'{position[1]:.4f}, {position[2]:.4f}] m{wrench}, largest force '
                      f'residual {result.residual:.3g} N{"; " + note if note else ""}')

    # --------------------------------------------------------- host-driven buoy
    @property
    def buoy_motion(self) -> str:
        """Return ``free`` or ``prescribed`` (parameter ``buoy.motion``)."""
        return self.host.mode

    def _on_motion(self, y: Optional[np.ndarray] = None, t: Optional[float] = None
                   ) -> np.ndarray:
        """Return the state (default: the present one) with a prescribed buoy on its motion."""
        return self.host.on_motion(self.model.inputs.buoy_motion, self.model.angles,
                                   self.t if t is None else t,
                                   self.stepper.y if y is None else y)

    def buoy_pose(self) -> prescribed.Pose:
        """Return the buoy's present pose and twist (world frame) from the state."""
        model, y = self.model, self._on_motion()
        k, n_q = model.n_orientation, model.n_q
        c = model.rotation_matrix(y)
        return prescribed.Pose(c @ y[k:k + 3], c, c @ y[n_q + 3:n_q + 6], c @ y[n_q:n_q + 3])

    def set_buoy_motion(self, mode: str) -> None:
        """
        Make the buoy ``free`` or ``prescribed``: a hand-over at the present state.

        free -> prescribed: the motion starts at the present pose and twist and comes to
        rest until samples arrive (:meth:`prescribed_sample`), or follows the motion of
        the parameters (``buoy.prescribed.*``) from then on; prescribed -> free: the
        state stays, the buoy's own equations take over.  Neither jumps the state, so the
        mooring wrench is continuous.  The same mode again changes nothing.
        """
        if mode == self.buoy_motion:
            return
        with self.batch():
            if mode == 'free':
                y = self._on_motion()
                self.host.stop()
                self.model.set_buoy_motion(None)
                self._restart(y, self.t)
                return
            self.model.set_buoy_motion(self.host.start(self.t, self.buoy_pose(),
                                                       self.system.prescribed))
            self.stepper.renew_jacobian()     # the buoy's rows follow its host now
            self._restart()

    def prescribed_sample(self, sample: prescribed.Pose, stamp: Optional[float] = None
                          ) -> bool:
        """
        Take a buoy pose sample (world frame; ``stamp`` s, its own time, or None).

        Returns False when it is not used: the buoy is free, or the sample is not newer
        than the last one.  The first sample stops the motion of the parameters.
        """
        if self.host.tracker is None:
            return False
        with self.batch():
            motion = self.host.sample(self.t, sample, stamp)
            if motion is None:
                return False
            self.model.set_buoy_motion(motion)
            self._restart(self._on_motion(), self.t)
            return True

    def _advance_source(self, t: float, deadline: Optional[float]
                        ) -> Optional[outputs.Snapshot]:
        """:meth:`advance` on the motion of the parameters: a sample every MOTION_SAMPLE_PERIOD."""
        host = self.host
        followed, host.source = host.source, None
        t0, source = followed
        try:
            while True:
                if host.tracker.update(self.t, source.sample(self.t - t0)):
                    self.model.set_buoy_motion(host.tracker.motion)
                    self._restart(self._on_motion(), self.t)
                end = min(t, self.t + MOTION_SAMPLE_PERIOD)
                snap = self.advance(end, deadline)
                if snap is None or end >= t:
                    return snap
        finally:
            if host.tracker is not None:
                host.source = followed


def is_finite(snap: outputs.Snapshot) -> bool:
    """Return True when every number that the node publishes from ``snap`` is finite."""
    return snap.is_finite() and bool(np.all(np.isfinite(snap.velocity_body))
                                     and np.all(np.isfinite(snap.angular_velocity_body)))


def _ramp_start(fluid, t: float):
    """
    Return the field that a new ramp at ``t`` (s) starts from: ramps nest twice at most.

    A change during a ramp ramps from that ramp (continuous).  A change during a ramp
    that itself started during a ramp ramps from the inner ramp instead, dropping the
    outer one's blend: a jump of the field by the outer weight times the change of its
    target, once the integrator restarts anyway.  Otherwise a stream of sea states (a
    topic at 50 Hz) nests one ramp per tick, with the fields of every state since the
    first: each right-hand side costs more and more, the step floor of the bounded-cost
    mode follows the cost up to FLOOR_LIMIT, and in such a stream steps that long on the
    approximate Jacobian diverged within 2 s of simulated time.
    """
    if not isinstance(fluid, waves.RampedField):
        return fluid
    if t >= fluid.t_end:
        return fluid.new
    inner = fluid.old
    if isinstance(inner, waves.RampedField):
        return inner.new if t >= inner.t_end else inner
    return fluid
