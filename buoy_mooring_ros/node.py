"""
The ROS 2 node ``buoy_mooring``: the mooring model in paced real time (docs/interface.md).

A thin layer over the model library: parameters come from the schema of
:mod:`buoy_mooring_ros.model.config` (:mod:`buoy_mooring_ros.ros.parameters`), the run
from :class:`buoy_mooring_ros.ros.simulation.Simulation`, the messages from
:mod:`buoy_mooring_ros.ros.messages`.

Threads: a dedicated simulation thread advances the model tick by tick, paced against
the steady clock (:class:`buoy_mooring_ros.ros.pacing.Pacer`, ``time.monotonic``; never the
node's ROS clock) and publishes every topic from there.  A MultiThreadedExecutor in the
main thread serves subscriptions, services and parameter requests; they never touch the
model: they check their input and hand a command to the simulation thread, which runs
it between two ticks (services wait for its result).  A slow ``~/settle`` therefore
delays the simulation, never another service.
"""

from concurrent.futures import Future
from dataclasses import dataclass
from dataclasses import fields
from dataclasses import replace
import math
from pathlib import Path
import queue
import sys
import threading
import time
from typing import Callable, Dict, List, Optional, Sequence

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PointStamped
from geometry_msgs.msg import PoseArray
from geometry_msgs.msg import PoseStamped
from geometry_msgs.msg import Vector3Stamped
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
import numpy as np
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray
from std_msgs.msg import Header
from std_srvs.srv import SetBool
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray
import yaml

from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import config
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.ros import messages
from buoy_mooring_ros.ros import parameters
from buoy_mooring_ros.ros.pacing import Pacer
from buoy_mooring_ros.ros.simulation import Simulation

NODE_NAME = 'buoy_mooring'
EXIT_BAD_PARAMETERS = 2
"""Exit status for a bad parameter file (the offline command's too)."""

STATE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)
"""State topics, /clock and /diagnostics: what ``ros2 topic echo`` takes by default."""

FIXED_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""Markers of fixed things (seabed, surface, anchors): latched for late subscribers."""

INPUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                       reliability=ReliabilityPolicy.BEST_EFFORT,
                       durability=DurabilityPolicy.VOLATILE)
"""Inputs: best effort matches both reliable and best-effort publishers."""

DIAGNOSTICS_PERIOD = 1.0
"""Wall-clock seconds between /diagnostics messages."""

STATUS_PERIOD = 10.0
"""Wall-clock seconds between the one-line status logs."""

WARNING_THROTTLE = 2.0
"""A rejected input of one kind on one topic is logged at most once per this (s)."""

IDLE_WAIT = 0.02
"""Wall-clock wait (s) of the simulation thread while paused or failed."""

SERVICE_TIMEOUT = 120.0
"""Longest wait (s) of a service for the simulation thread."""


@dataclass
class Counters:
    """Totals of the simulation thread since start-up (wall times in s)."""

    ticks: int = 0
    steps: int = 0
    floor_steps: int = 0
    overruns: int = 0
    rejected: int = 0
    integration: float = 0.0
    publishing: float = 0.0

    def since(self, before: 'Counters') -> 'Counters':
        """Return the increments since ``before``."""
        return Counters(*(getattr(self, f.name) - getattr(before, f.name)
                          for f in fields(self)))


class MooringNode(Node):
    """
    The buoy and mooring simulation node; see the module docstring.

    Raises :class:`~buoy_mooring_ros.model.config.ConfigError` (after destroying itself)
    when the parameters are bad or the initial state cannot be built.
    """

    def __init__(self, parameter_files: Sequence[str] = (), **kwargs) -> None:
        super().__init__(NODE_NAME, allow_undeclared_parameters=False,
                         automatically_declare_parameters_from_overrides=False, **kwargs)
        try:
            self._flat = parameters.from_files(parameter_files, self.get_name())
            self._flat.update(parameters.given(self._parameter_overrides))
            system = config.from_params(self._flat)
            parameters.declare(self, self._flat, [line.name for line in system.lines])
            self.get_logger().info('preparing the compiled model (numba compiles it on the '
                                   'first start after an install and caches it)')
            ready = time.monotonic()
            self.sim = Simulation(system)
            self.get_logger().info(f'model ready in {time.monotonic() - ready:.1f} s')
            self.sim.set_pacing(system.runtime.real_time_factor)
        except config.ConfigError:
            self.destroy_node()
            raise
        runtime = system.runtime
        self.world_frame, self.buoy_frame = runtime.world_frame, runtime.buoy_frame
        self.publish_clock = runtime.publish_clock
        self._commands: queue.SimpleQueue = queue.SimpleQueue()
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._paused = False
        self._pending_end_points: Dict[int, tuple] = {}
        self._pending_lock = threading.Lock()
        self._rejected = 0
        self._logged_failure: Optional[str] = None
        self._warned: Dict[tuple, float] = {}
        self._create_interfaces(system)
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self._log_startup(system)
        self._thread = threading.Thread(target=self._run, name='simulation', daemon=True)
        self._thread.start()

    # ---------------------------------------------------------------- set-up
    def _create_interfaces(self, system: config.SystemConfig) -> None:
        def publisher(kind, topic, qos=STATE_QOS, entity=None):
            return self.create_publisher(
                kind, topic, qos, qos_overriding_options=(
                    QoSOverridingOptions.with_default_policies(entity_id=entity)))

        def subscription(kind, topic, callback):
            return self.create_subscription(
                kind, topic, callback, INPUT_QOS,
                qos_overriding_options=QoSOverridingOptions.with_default_policies())

        self._pose_pub = publisher(PoseStamped, 'buoy/pose')
        self._odom_pub = publisher(Odometry, 'buoy/odom')
        self._wrench_pub = publisher(WrenchStamped, 'buoy/mooring_wrench')
        self._line_pubs = [
            (publisher(PoseArray, f'lines/{line.name}/nodes'),
             publisher(Float64MultiArray, f'lines/{line.name}/tensions'),
             publisher(WrenchStamped, f'lines/{line.name}/fairlead_force'))
            for line in system.lines]
        self._markers_pub = publisher(MarkerArray, 'markers')
        self._fixed_markers_pub = publisher(MarkerArray, 'markers', FIXED_QOS, 'fixed')
        self._diagnostics_pub = publisher(DiagnosticArray, '/diagnostics')
        self._clock_pub = publisher(Clock, '/clock') if self.publish_clock else None
        subscription(Float64MultiArray, 'waves', self._on_waves)
        subscription(Vector3Stamped, 'current', self._on_current)
        subscription(WrenchStamped, 'buoy/wrench', self._on_wrench)
        for index, line in enumerate(system.lines):
            subscription(PointStamped, f'lines/{line.name}/end_point',
                         self._end_point_callback(index, line.name))
        services = ReentrantCallbackGroup()
        self.create_service(Trigger, '~/reset', self._on_reset, callback_group=services)
        self.create_service(SetBool, '~/pause', self._on_pause, callback_group=services)
        self.create_service(Trigger, '~/settle', self._on_settle, callback_group=services)

    def _log_startup(self, system: config.SystemConfig) -> None:
        model = self.sim.model
        lines = ', '.join(f'{line.name}: {line.masses} masses, {line.segment_length.sum():g} m'
                          for line in system.lines)
        integrator = system.integrator
        rtf = system.runtime.real_time_factor
        self.get_logger().info(
            f'simulating a buoy of {system.buoy.mass:g} kg on {len(system.lines)} line(s) '
            f'({lines}): {assembly.degrees_of_freedom(model)} degrees of freedom, '
            f'{system.orientation_coordinates} orientation, integrator '
            f'{self.sim.stepper.method} (rtol {integrator.rtol:g}, atol {integrator.atol:g}), '
            f'initial state {system.initial_state}; real-time factor '
            f'{rtf:g}{" (as fast as possible)" if rtf == 0 else ""}, publishing at '
            f'{system.runtime.publish_rate:g} Hz, stamps '
            f'{"simulated time on /clock" if self.publish_clock else "wall time"}')

    # ------------------------------------------------------------ parameters
    def _check_parameters(self, changed) -> SetParametersResult:
        try:
            config.from_params(parameters.updated(self._flat, changed))
        except config.ConfigError as error:
            return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, changed) -> None:
        self._flat = parameters.updated(self._flat, changed)
        system = config.from_params(self._flat)
        names = [parameter.name for parameter in changed]

        def apply():
            if 'real_time_factor' in names:
                self._pacer.set_real_time_factor(system.runtime.real_time_factor,
                                                 time.monotonic(), self.sim.t)
                self.sim.set_pacing(system.runtime.real_time_factor)
            self.sim.apply_runtime(system, names)
        self._submit(apply)

    # ---------------------------------------------------------------- inputs
    def _reject(self, topic: str, error: Exception) -> None:
        """Count a rejected message and warn, at most once per kind and WARNING_THROTTLE."""
        self._rejected += 1
        reason = str(error)
        key = (topic, reason.split(' (got')[0])
        now = time.monotonic()
        if now - self._warned.get(key, -math.inf) >= WARNING_THROTTLE:
            self._warned[key] = now
            self.get_logger().warning(
                f'rejected a message on {self.resolve_topic_name(topic)}: {reason}; '
                'the simulation goes on with the last good input')

    def _on_waves(self, message: Float64MultiArray) -> None:
        try:
            rows = messages.wave_rows(message)
            water = self.sim.system.water
            # Builds (and so checks) the field here; the simulation builds its own.
            waves.FluidField(rows, self.sim.system.waves.theory, water.depth, water.gravity)
        except ValueError as error:
            self._reject('waves', error)
            return
        self._submit(lambda: self.sim.set_sea(components=rows))

    def _on_current(self, message: Vector3Stamped) -> None:
        try:
            messages.check_frame(message.header.frame_id, [self.world_frame])
            current = messages.vector(message.vector, 'vector')
        except messages.InputError as error:
            self._reject('current', error)
            return
        self._submit(lambda: self.sim.set_sea(current=current))

    def _on_wrench(self, message: WrenchStamped) -> None:
        try:
            frame = messages.check_frame(message.header.frame_id,
                                         [self.world_frame, self.buoy_frame])
            force = messages.vector(message.wrench.force, 'wrench.force')
            torque = messages.vector(message.wrench.torque, 'wrench.torque')
        except messages.InputError as error:
            self._reject('buoy/wrench', error)
            return
        kind = 'world' if frame == self.world_frame else 'buoy'
        self._submit(lambda: self.sim.set_external(force, torque, kind))

    def _end_point_callback(self, index: int, line: str) -> Callable:
        topic = f'lines/{line}/end_point'

        def callback(message: PointStamped) -> None:
            try:
                messages.check_frame(message.header.frame_id, [self.world_frame])
                position = messages.point(message.point, 'point')
                if position[2] < 0.0:
                    raise messages.InputError(f'point is below the seabed (z = '
                                              f'{position[2]:g} m)')
            except messages.InputError as error:
                self._reject(topic, error)
                return
            with self._pending_lock:
                self._pending_end_points[index] = (position,
                                                   messages.header_seconds(message.header))
            self._wake.set()
        return callback

    # -------------------------------------------------------------- services
    def _on_reset(self, request: Trigger.Request, response: Trigger.Response):
        def reset():
            self.sim.reset(config.from_params(self._flat))
            with self._pending_lock:
                self._pending_end_points.clear()
            self._after_jump(reset_markers=True)
            return True, f'reset to the initial state at t = {self.sim.t:.3f} s'
        response.success, response.message = self._call(reset)
        return response

    def _on_pause(self, request: SetBool.Request, response: SetBool.Response):
        def pause():
            self._paused = bool(request.data)
            self._pacer.anchor(time.monotonic(), self.sim.t)
            return True, f'{"paused" if self._paused else "running"} at t = {self.sim.t:.3f} s'
        response.success, response.message = self._call(pause)
        return response

    def _on_settle(self, request: Trigger.Request, response: Trigger.Response):
        def settle():
            ok, text = self.sim.settle()
            if ok:
                self._after_jump(reset_markers=False)
            return ok, text
        response.success, response.message = self._call(settle)
        return response

    # ------------------------------------------------- simulation thread API
    def _submit(self, command: Callable, future: Optional[Future] = None) -> None:
        self._commands.put((command, future))
        self._wake.set()

    def _call(self, command: Callable) -> tuple:
        """Run ``command`` in the simulation thread; return its (success, message)."""
        future: Future = Future()
        self._submit(command, future)
        deadline = time.monotonic() + SERVICE_TIMEOUT
        while True:
            try:
                return future.result(timeout=0.5)
            except TimeoutError:
                if self._stop.is_set():
                    return False, 'failed: the node is shutting down'
                if time.monotonic() > deadline:
                    return False, f'failed: no answer within {SERVICE_TIMEOUT:g} s'
            except Exception as error:  # the command failed: report it, do not crash
                return False, f'failed: {error or type(error).__name__}'

    def stop(self) -> None:
        """Stop the simulation thread, wait for it, and fail the commands still queued."""
        self._stop.set()
        self._wake.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout=10.0)
        while True:     # services waiting for the simulation thread answer at once
            try:
                _, future = self._commands.get_nowait()
            except queue.Empty:
                return
            if future is not None:
                future.set_exception(RuntimeError('the node is shutting down'))

    # ------------------------------------------------------ simulation thread
    def _run(self) -> None:
        system = self.sim.system
        self._pacer = Pacer(system.runtime.publish_rate, system.runtime.real_time_factor,
                            time.monotonic(), self.sim.t)
        self._wall_start = time.time()
        self._init_reporting()
        try:
            self._publish_fixed_markers(delete_first=False)
            self._publish(self.sim.snapshot())
            while not self._stop.is_set():
                self._tick()
        except Exception as error:  # after shutdown publishing fails: end quietly
            if self.context.ok() and not self._stop.is_set():
                self.get_logger().fatal(f'simulation thread stopped: {error}')
                raise

    def _run_commands(self) -> bool:
        """Run queued commands; return True when one of them ran."""
        ran = False
        with self._pending_lock:
            samples, self._pending_end_points = self._pending_end_points, {}
        if samples and not self.sim.failure:
            self.sim.end_point_samples(samples)
            self._moved_lines_changed()
        while True:
            try:
                command, future = self._commands.get_nowait()
            except queue.Empty:
                return ran
            ran = True
            try:
                result = command()
            except Exception as error:  # report to the caller, keep simulating
                if future is None:
                    self.get_logger().error(f'input not applied: {error}')
                else:
                    future.set_exception(error)
                continue
            if future is not None:
                future.set_result(result)

    def _tick(self) -> None:
        self._run_commands()
        self._report(time.monotonic())
        if self.sim.failure and self.sim.failure != self._logged_failure:
            self._logged_failure = self.sim.failure
            self.get_logger().error(f'integration failed, holding the last good state '
                                    f'(call ~/reset or ~/settle): {self.sim.failure}')
        if self._paused or self.sim.failure:
            self._wake.wait(IDLE_WAIT)
            self._wake.clear()
            self._pacer.anchor(time.monotonic(), self.sim.t)
            return
        generation = self._pacer.generation
        t, due = self._pacer.next_tick()
        while not self._stop.is_set():
            remaining = due - time.monotonic()
            if remaining <= 0.0:
                break
            self._wake.wait(min(remaining, 0.05))
            self._wake.clear()
            self._run_commands()
        if (self._stop.is_set() or self._paused or self.sim.failure
                or self._pacer.generation != generation or t <= self.sim.t):
            return      # a command moved the schedule or the state: plan this tick again
        start = time.monotonic()
        try:
            snap = self.sim.advance(t)
        except RuntimeError:
            return      # sim.failure is set: logged and reported from the next tick on
        integrated = time.monotonic()
        self._publish(snap)
        now = time.monotonic()
        counters = self._counters
        counters.ticks += 1
        counters.steps += self.sim.stepper.last_steps
        counters.floor_steps = self.sim.stepper.floor_steps
        self._floor_error = max(self._floor_error, self.sim.stepper.last_floor_error)
        counters.integration += integrated - start
        counters.publishing += now - integrated
        counters.overruns += self._pacer.finished(now)

    def _after_jump(self, reset_markers: bool) -> None:
        """Publish the new state at once and restart the schedule (reset, settle)."""
        if reset_markers:
            self._markers_pub.publish(messages.delete_all(self._header()))
            self._moved = ()
            self._publish_fixed_markers(delete_first=True)
        self._publish(self.sim.snapshot())
        self._pacer.anchor(time.monotonic(), self.sim.t)

    # ---------------------------------------------------------- publishing
    def _stamp_seconds(self, t: float) -> float:
        return t if self.publish_clock else self._wall_start + t

    def _header(self, t: Optional[float] = None) -> Header:
        t = self.sim.t if t is None else t
        return Header(stamp=messages.stamp(self._stamp_seconds(t)), frame_id=self.world_frame)

    def _publish(self, snap) -> None:
        """Publish one consistent state: every state topic with one stamp."""
        header = self._header(snap.t)
        self._pose_pub.publish(messages.serialized_pose_stamped(snap, header))
        self._odom_pub.publish(messages.serialized_odometry(snap, header, self.buoy_frame))
        self._wrench_pub.publish(messages.serialized_wrench(
            snap.mooring_force, snap.mooring_moment, header))
        for (nodes, tensions, fairlead), line in zip(self._line_pubs, snap.lines.values()):
            nodes.publish(messages.serialized_node_poses(line.nodes, header))
            tensions.publish(messages.serialized_tensions(line.tensions))
            fairlead.publish(messages.serialized_wrench(line.fairlead_force, np.zeros(3),
                                                        header))
        self._markers_pub.publish(messages.serialized_state_markers(
            snap, header, self.sim.system.buoy.radius, self._tension_reference,
            self.sim.moved_lines))
        if self._clock_pub is not None:
            self._clock_pub.publish(Clock(clock=header.stamp))
        self._last_snapshot = snap

    def _publish_fixed_markers(self, delete_first: bool) -> None:
        system = self.sim.system
        moved = set(self.sim.moved_lines)
        anchors = {line.name: line.end_point for line in system.lines if line.name not in moved}
        reach = [np.hypot(*point[:2]) for point in
                 [line.end_point for line in system.lines] + [system.buoy.position]]
        extent = max(5.0, messages.SEABED_SIZE * max(reach))
        self._fixed_markers_pub.publish(messages.fixed_markers(
            self._header(), anchors, system.water.depth, extent, delete_first))

    def _moved_lines_changed(self) -> None:
        moved = tuple(self.sim.moved_lines)
        if moved != self._moved:
            self._moved = moved
            self._publish_fixed_markers(delete_first=True)

    # ----------------------------------------------------------- reporting
    def _init_reporting(self) -> None:
        snap = self.sim.snapshot()
        self._tension_reference = max(
            1.0, 2.0 * max(float(np.max(line.tensions)) for line in snap.lines.values()))
        self._moved = ()
        self._counters = Counters()
        now = time.monotonic()
        self._window = (now, self.sim.t, Counters())
        self._next_diagnostics = now
        self._next_status = now + STATUS_PERIOD
        self._measured_rtf = 0.0
        self._floor_error = 0.0

    def _report(self, now: float) -> None:
        if now >= self._next_diagnostics:
            self._next_diagnostics = now + DIAGNOSTICS_PERIOD
            self._publish_diagnostics(now)
        if now >= self._next_status:
            self._next_status = now + STATUS_PERIOD
            snap = getattr(self, '_last_snapshot', None)
            tensions = ', '.join(f'{name} {line.tensions[0]:.1f} N'
                                 for name, line in snap.lines.items()) if snap else 'none'
            self.get_logger().info(
                f't = {self.sim.t:.2f} s, real-time factor {self._measured_rtf:.3g} (target '
                f'{self._pacer.real_time_factor:g}), tension at the buoy: {tensions}')

    def _publish_diagnostics(self, now: float) -> None:
        wall0, t0, before = self._window
        self._counters.rejected = self._rejected
        window = self._counters.since(before)
        elapsed = max(now - wall0, 1e-9)
        self._measured_rtf = (self.sim.t - t0) / elapsed
        self._window = (now, self.sim.t, replace(self._counters))
        pacer = self._pacer
        overruns, rejected, ticks = window.overruns, window.rejected, max(window.ticks, 1)
        snap = getattr(self, '_last_snapshot', None)
        if self.sim.failure:
            level = DiagnosticStatus.ERROR
            text = f'integration failed, holding (call ~/reset): {self.sim.failure}'
        elif self._paused:
            level, text = DiagnosticStatus.OK, 'paused'
        elif overruns:
            level = DiagnosticStatus.WARN
            text = f'falling behind real time ({overruns} step overruns in {elapsed:.1f} s)'
        elif rejected:
            level, text = DiagnosticStatus.WARN, f'{rejected} input messages rejected'
        elif window.floor_steps:
            level = DiagnosticStatus.WARN
            text = (f'accuracy bounded to keep real time: {window.floor_steps} steps at the '
                    f'{1e3 * self.sim.min_step:.3g} ms floor, error estimate up to '
                    f'{self._floor_error:.3g} x the tolerance')
        else:
            level, text = DiagnosticStatus.OK, 'running'
        values = {
            'simulated time (s)': f'{self.sim.t:.6f}',
            'real-time factor target': f'{pacer.real_time_factor:g}',
            'real-time factor measured': f'{self._measured_rtf:.4g}',
            'step overruns': str(pacer.overruns),
            'step overruns in window': str(overruns),
            'integrator steps per tick': f'{window.steps / ticks:.3g}',
            'integration wall time per tick (ms)': f'{1e3 * window.integration / ticks:.3g}',
            'publishing wall time per tick (ms)': f'{1e3 * window.publishing / ticks:.3g}',
            'integrator steps': str(self.sim.stepper.n_steps),
            'integrator step floor (ms)': f'{1e3 * self.sim.min_step:.3g}',
            'integrator wall time per step (us)': f'{1e6 * self.sim.step_cost:.3g}',
            'steps at the floor': str(self.sim.stepper.floor_steps),
            'steps at the floor in window': str(window.floor_steps),
            'largest error at the floor in window (x tolerance)': f'{self._floor_error:.3g}',
            'rhs evaluations': str(self.sim.stepper.nfev),
            'slack segments': str(snap.slack_segments if snap else 0),
            'rejected inputs': str(self._rejected),
            'state': 'failed' if self.sim.failure else 'paused' if self._paused else 'running',
        }
        self._diagnostics_pub.publish(messages.diagnostics(
            self._header(), f'{self.get_fully_qualified_name()}: simulation', level, text,
            values))
        self._floor_error = 0.0


def _one_line(error: Exception) -> str:
    return ' '.join(str(error).split()) or type(error).__name__


def _parameter_files(args) -> List[str]:
    """Return the ``--params-file`` arguments of the command line ``args``."""
    return [path for flag, path in zip(args, args[1:]) if flag == '--params-file']


def _check_parameter_files(paths) -> None:
    """
    Raise ConfigError for a ``--params-file`` that is not readable YAML.

    rcl would refuse it too, but with a message of its own before ours.
    """
    for path in paths:
        try:
            yaml.safe_load(Path(path).read_text())
        except OSError as error:
            raise config.ConfigError(path, f'cannot read parameter file '
                                           f'({error.strerror})') from None
        except yaml.YAMLError as error:
            raise config.ConfigError(path, f'not a valid YAML file ({_one_line(error)})'
                                     ) from None


def main(args=None) -> int:
    """Run the node until SIGINT; return the exit status (2 for bad parameters)."""
    files = _parameter_files(sys.argv if args is None else args)
    try:
        _check_parameter_files(files)
    except config.ConfigError as error:
        print(f'[ERROR] [{NODE_NAME}]: {error}', file=sys.stderr)
        return EXIT_BAD_PARAMETERS
    try:
        rclpy.init(args=args)
    except Exception as error:  # e.g. a parameter file that rcl cannot parse
        print(f'[ERROR] [{NODE_NAME}]: {_one_line(error)}', file=sys.stderr)
        return EXIT_BAD_PARAMETERS
    try:
        node = MooringNode(files)
    except config.ConfigError as error:
        rclpy.logging.get_logger(NODE_NAME).error(str(error))
        rclpy.try_shutdown()
        return EXIT_BAD_PARAMETERS
    except (KeyboardInterrupt, ExternalShutdownException):
        rclpy.try_shutdown()
        return 0
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.stop()
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
