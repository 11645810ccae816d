"""
The ROS 2 node ``buoy_mooring``: the mooring model in paced real time (docs/interface.md).

This module holds the wiring only: parameters (:mod:`buoy_mooring_ros.ros.parameters`),
publishers, subscriptions, services and ``main()``.  The work is done by collaborators
that have their own unit tests:

* :class:`~buoy_mooring_ros.ros.loop.SimulationLoop`: the simulation thread, which owns
  the :class:`~buoy_mooring_ros.simulation.Simulation`, paces it against the steady clock
  and takes commands and latched inputs from its inbox;
* :class:`~buoy_mooring_ros.ros.inputs.InputChecks` and
  :class:`~buoy_mooring_ros.ros.inputs.Rejections`: the input messages checked, or
  rejected with a throttled warning;
* :class:`~buoy_mooring_ros.ros.publishing.StatePublisher`: snapshots to messages;
* :class:`~buoy_mooring_ros.ros.reporting.Reporter`: ``/diagnostics`` and status lines.

Threads: the simulation thread publishes every topic.  rclpy's EventsExecutor in the
main thread serves subscriptions, services and parameter requests, one at a time; they
never touch the simulation: they check their input and hand it to the loop's inbox
(services wait for the result, at most about one pass of the loop).  The wait-set
executors rebuild their wait set over every entity of the node for each message (0.5 ms
here), so that an input stream at 1 kHz took half a core and the state topics' rate with
it; the EventsExecutor does not (bench/input_flood.py, docs/benchmarks.md).  The flat
parameter dictionary belongs to the parameter callbacks, behind a lock; a change reaches
the simulation thread as a validated configuration, in the inbox.
"""

import functools
import gc
import sys
import threading
import time
from typing import Dict, List, Sequence

from geometry_msgs.msg import PointStamped
from geometry_msgs.msg import Vector3Stamped
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.exceptions import ParameterNotDeclaredException
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions
from std_msgs.msg import Float64
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool
from std_srvs.srv import Trigger

from buoy_mooring_ros import warm_up
from buoy_mooring_ros.interface import limits
from buoy_mooring_ros.interface import markers
from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.interface import topics
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model.system import SystemConfig
from buoy_mooring_ros.ros import events
from buoy_mooring_ros.ros import host
from buoy_mooring_ros.ros import parameters
from buoy_mooring_ros.ros import render
from buoy_mooring_ros.ros import winches
from buoy_mooring_ros.ros.inputs import checked
from buoy_mooring_ros.ros.inputs import InputChecks
from buoy_mooring_ros.ros.inputs import Rejections
from buoy_mooring_ros.ros.loop import SimulationLoop
from buoy_mooring_ros.ros.publishing import Publishers
from buoy_mooring_ros.ros.publishing import StatePublisher
from buoy_mooring_ros.ros.reporting import Reporter
from buoy_mooring_ros.ros.settings import node_settings
from buoy_mooring_ros.ros.settings import NodeSettings
from buoy_mooring_ros.simulation import Simulation

NODE_NAME = 'buoy_mooring'
EXIT_BAD_PARAMETERS = 2
"""Exit status for a bad parameter file (the offline command's too)."""

SPIN_TIMEOUT = 1.0
"""s: longest wait of the executor for work; SIGINT and shutdown wake it at once."""

PARTS_PERIOD = 0.1
"""s (wall): how often the node looks for lines parted or re-rigged, to mirror them in
``line.<line>.parted`` (a comparison of two tuples; rclpy's EventsExecutor has no guard
conditions for the simulation thread to wake it with)."""

INPUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                       reliability=ReliabilityPolicy.BEST_EFFORT,
                       durability=DurabilityPolicy.VOLATILE)
"""Inputs: best effort matches both reliable and best-effort publishers."""


class MooringNode(Node):
    """
    The buoy and mooring simulation node; see the module docstring.

    Raises :class:`~buoy_mooring_ros.interface.schema.ConfigError` (after destroying itself)
    when the parameters are bad or the initial state cannot be built.
    """

    def __init__(self, parameter_files: Sequence[str] = (), **kwargs) -> None:
        super().__init__(NODE_NAME, allow_undeclared_parameters=False,
                         automatically_declare_parameters_from_overrides=False, **kwargs)
        try:
            flat = parameters.merged(parameters.from_files(parameter_files, self.get_name()),
                                     parameters.given(self._parameter_overrides),
                                     parameter_files)
            system = motion_files.system_from_params(flat)
            parameters.declare(self, flat, [line.name for line in system.lines])
            self.get_logger().info(warm_up.start_message())
            ready = time.monotonic()
            sim = Simulation(system)
            self.get_logger().info(f'model ready in {time.monotonic() - ready:.1f} s')
            settings = node_settings(system)
            sim.set_pacing(settings.real_time_factor)
        except schema.ConfigError:
            self.destroy_node()
            raise
        self._parameters_lock = threading.Lock()
        self._flat = flat
        """Every parameter (flat names); the parameter callbacks' own, behind the lock."""
        self._motion = system.prescribed.table
        """The motion file's samples, read once: ``buoy.prescribed.file`` is read-only."""
        self._parted_parameters = {line.name: schema.line_parameter_name(line.name, 'parted')
                                   for line in system.lines}
        self.rejections = Rejections(self.get_logger().warning, self.resolve_topic_name)
        self.checks = InputChecks(settings.world_frame, settings.buoy_frame, system.water.depth,
                                  system.water.gravity, system.waves.theory,
                                  limits.load_limits(system.water, system.buoy, system.lines))
        created = self._create_publishers(system, settings)
        self.state_publisher = StatePublisher(
            self._state_publishers(created), settings.world_frame,
            settings.buoy_frame, markers.buoy_shape(system.buoy), settings.publish_clock,
            time.time(), f'{self.get_fully_qualified_name()}: simulation')
        self.reporter = Reporter(self.state_publisher.diagnostics, self.get_logger().info,
                                 lambda: self.rejections.count, time.monotonic(), sim.t)
        self._log_startup(system, settings, sim)
        self.loop = SimulationLoop(sim, settings.publish_rate,
                                   winches.LengthPublisher(self.state_publisher, sim,
                                                           created['length']),
                                   self.reporter, self.get_logger().error,
                                   alive=self.context.ok,
                                   publish_events=events.EventPublisher(
                                       created['mooring_events'][0],
                                       self.state_publisher.header))
        self._mirrored = self.loop.parted
        """The parted lines as :meth:`_mirror_parts` last mirrored them."""
        self._create_inputs(system)
        self.create_timer(PARTS_PERIOD, self._mirror_parts)
        self.add_pre_set_parameters_callback(self._name_undeclared)
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self.loop.start()

    # ---------------------------------------------------------------- set-up
    def _create_publishers(self, system: SystemConfig,
                           settings: NodeSettings) -> Dict[str, list]:
        """
        Return {key: [publisher per name]} of the declared topics (interface/topics.py).

        Those switched off by ``settings`` are left out, and so are ``/tf`` and
        ``/tf_static`` where tf2_msgs is not installed (said once at INFO).
        """
        created, missing = {}, []
        lines = [line.name for line in system.lines]
        for topic in topics.TOPICS:
            if not topics.switched_on(topic, settings):
                continue
            kind = render.message_class(topic.type)
            if kind is None:
                missing.append(topic)
                continue
            options = ({'qos_overriding_options': QoSOverridingOptions.with_default_policies()}
                       if topic.overridable else {})
            created[topic.key] = [self.create_publisher(kind, name,
                                                        render.qos_profile(topic.qos),
                                                        **options)
                                  for name in topic.names(lines)]
        if missing:
            self.get_logger().info(
                f'{" and ".join(topic.setting for topic in missing)}: tf2_msgs is not '
                f'installed (ROS 2 from apt has it, the venv has no wheel of it): '
                f'{" and ".join(topic.name for topic in missing)} are not published')
        return created

    @staticmethod
    def _state_publishers(created: Dict[str, list]) -> Publishers:
        """Return the state topics' :class:`Publishers` among the ``created`` ones."""
        def one(key):
            return created[key][0] if key in created else None

        return Publishers(pose=one('pose'), odom=one('odom'),
                          mooring_wrench=one('mooring_wrench'),
                          lines=list(zip(created['nodes'], created['tensions'],
                                         created['fairlead_force'])),
                          markers=one('markers'), fixed_markers=one('fixed_markers'),
                          diagnostics=one('diagnostics'), clock=one('clock'), tf=one('tf'),
                          tf_static=one('tf_static'))

    def _create_inputs(self, system: SystemConfig) -> None:
        """Subscriptions (checked, then latched in the loop's inbox) and services."""
        def subscription(kind, topic, check, accept):
            return self.create_subscription(
                kind, topic, checked(check, self.rejections, topic, accept), INPUT_QOS,
                qos_overriding_options=QoSOverridingOptions.with_default_policies())

        loop, checks = self.loop, self.checks
        subscription(Float64MultiArray, 'waves', checks.waves, loop.latch_waves)
        subscription(Vector3Stamped, 'current', checks.current, loop.latch_current)
        subscription(WrenchStamped, 'buoy/wrench', checks.wrench, loop.latch_wrench)
        for index, line in enumerate(system.lines):
            subscription(PointStamped, f'lines/{line.name}/end_point', checks.end_point,
                         functools.partial(loop.latch_end_point, index))
        self.host = host.HostSamples(loop.sim, loop.submit, self.get_logger().warning,
                                     system.prescribed.timeout)
        subscription(Odometry, host.TOPIC, functools.partial(
            host.odometry, world_frame=checks.world_frame, buoy_frame=checks.buoy_frame),
            self.host.accept)
        self.create_timer(host.WATCH_PERIOD, self.host.watch)
        targets = winches.WinchTargets(loop.sim, loop.latch, self.get_logger().warning)
        loop.on_input(winches.KIND, targets.apply)
        for index, line in enumerate(system.lines):
            subscription(Float64, f'lines/{line.name}/length_target', winches.length_target,
                         functools.partial(targets.accept, index))
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/pause', self._on_pause)
        self.create_service(Trigger, '~/settle', self._on_settle)

    def _log_startup(self, system: SystemConfig, settings: NodeSettings,
                     sim: Simulation) -> None:
        lines = ', '.join(f'{line.name}: {line.masses} masses, {line.segment_length.sum():g} m'
                          for line in system.lines)
        moored = (f'on {len(system.lines)} line(s) ({lines})' if system.lines
                  else 'without lines (drifting)')
        integrator = system.integrator
        rtf = settings.real_time_factor
        self.get_logger().info(
            f'simulating a buoy of {system.buoy.mass:g} kg {moored}: '
            f'{assembly.degrees_of_freedom(sim.model)} degrees of freedom, '
            f'{system.orientation_coordinates} orientation, integrator '
            f'{sim.stepper.method} (rtol {integrator.rtol:g}, atol {integrator.atol:g}), '
            f'initial state {system.initial_state}'
            f'{" (" + sim.start_note + ")" if sim.start_note else ""}; real-time factor '
            f'{rtf:g}{" (as fast as possible)" if rtf == 0 else ""}, publishing at '
            f'{settings.publish_rate:g} Hz, stamps '
            f'{"simulated time on /clock" if settings.publish_clock else "wall time"}')

    # ------------------------------------------------------------ parameters
    def _name_undeclared(self, changed: List[Parameter]) -> List[Parameter]:
        """
        Refuse parameters that the node has not declared, naming them; else pass ``changed``.

        rclpy 7.1.5 refuses them after this callback with the names left out ("Invalid
        access to undeclared parameter(s): []": its generator of the names is spent by
        ``any()`` before ``list()``); the parameter service answers with the text of the
        same exception raised here with the names (``line.a9.parted`` of a line a9 that is
        not in ``lines``, say).
        """
        undeclared = [parameter.name for parameter in changed
                      if not self.has_parameter(parameter.name)]
        if undeclared:
            raise ParameterNotDeclaredException(undeclared)
        return changed

    def _check_parameters(self, changed) -> SetParametersResult:
        refusal = (parameters.read_only_change(
            changed, lambda name: self.get_parameter(name).value)
            or parameters.rerig_change(changed, self.loop.parted))
        if refusal:
            return SetParametersResult(successful=False, reason=refusal)
        try:
            with self._parameters_lock:
                flat = parameters.updated(self._flat, changed)
            motion_files.system_from_params(flat, self._motion)
        except schema.ConfigError as error:
            return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, changed) -> None:
        names = [parameter.name for parameter in changed]
        with self._parameters_lock:
            self._flat = parameters.updated(self._flat, changed)
            system = motion_files.system_from_params(self._flat, self._motion)
            self.checks.set_theory(system.waves.theory)
            self.loop.set_parameters(system, names)   # in the order of the changes

    def _mirror_parts(self) -> None:
        """
        Make ``line.<line>.parted`` say which lines have parted, when that changed.

        A break or a reset changes :attr:`SimulationLoop.parted`; only then are the
        parameters set, so that a ``parted`` set true that the simulation has not applied
        yet is not set back to false.  A refused change is tried again at the next call.
        """
        parted = self.loop.parted
        if parted == self._mirrored:
            return
        changes = [Parameter(name, Parameter.Type.BOOL, line in parted)
                   for line, name in self._parted_parameters.items()
                   if self.get_parameter(name).value != (line in parted)]
        refused = [result.reason for result in self.set_parameters(changes)
                   if not result.successful]
        if refused:
            self.get_logger().warning(f'parted lines not mirrored: {"; ".join(refused)}')
        else:
            self._mirrored = parted

    # -------------------------------------------------------------- services
    def _on_reset(self, request: Trigger.Request, response: Trigger.Response):
        response.success, response.message = self.loop.reset()
        return response

    def _on_pause(self, request: SetBool.Request, response: SetBool.Response):
        response.success, response.message = self.loop.pause(bool(request.data))
        return response

    def _on_settle(self, request: Trigger.Request, response: Trigger.Response):
        response.success, response.message = self.loop.settle()
        return response

    def stop(self) -> None:
        """Stop the simulation thread, wait for it, and fail the commands still queued."""
        self.loop.stop()


def _one_line(error: Exception) -> str:
    return ' '.join(str(error).split()) or type(error).__name__


def _parameter_files(args) -> List[str]:
    """Return the ``--params-file`` arguments of the command line ``args``."""
    return [path for flag, path in zip(args, args[1:]) if flag == '--params-file']


def _node_name(args) -> str:
    """Return the node's name after a ``__node:=`` (or ``__name:=``) remapping in ``args``."""
    name = NODE_NAME
    for arg in args:
        for rule in ('__node:=', '__name:='):
            before, found, after = arg.partition(rule)
            if found and after and before in ('', f'{NODE_NAME}:'):
                name = after
    return name


def _check_parameter_files(paths, node_name: str = NODE_NAME) -> None:
    """
    Raise ConfigError for ``--params-file`` files that the node cannot take.

    The offline command's reader with ROS 2's rules
    (:func:`buoy_mooring_ros.interface.parameter_files.load_parameter_files`), before rcl parses
    the files: what rcl refuses (YAML errors, aliases, mixed lists, keys without values)
    and files without the node's section (empty, misspelt node name) are one line naming
    the file or the parameter, the offline command's line, instead of rcl's own.
    """
    parameter_files.load_parameter_files(paths, node_name, ros_rules=True)


def main(args=None) -> int:
    """Run the node until SIGINT; return the exit status (2 for bad parameters)."""
    argv = sys.argv if args is None else args
    files = _parameter_files(argv)
    try:
        _check_parameter_files(files, _node_name(argv))
    except schema.ConfigError as error:
        print(f'[ERROR] [{NODE_NAME}]: {error}', file=sys.stderr)
        return EXIT_BAD_PARAMETERS
    try:
        rclpy.init(args=args)
    except Exception as error:  # e.g. a parameter file that rcl cannot parse
        print(f'[ERROR] [{NODE_NAME}]: {_one_line(error)}', file=sys.stderr)
        return EXIT_BAD_PARAMETERS
    try:
        node = MooringNode(files)
    except schema.ConfigError as error:
        rclpy.logging.get_logger(NODE_NAME).error(str(error))
        rclpy.try_shutdown()
        return EXIT_BAD_PARAMETERS
    except (KeyboardInterrupt, ExternalShutdownException):
        rclpy.try_shutdown()
        return 0
    executor = EventsExecutor()
    executor.add_node(node)
    try:
        while node.context.ok():   # spin() of rclpy 7.1.6 keeps a core busy while idle
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.stop()
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    # The process ends now: spare it the collector's walks over the compiled model's object
    # graph at interpreter exit (1.5 s of a SIGINT's 1.8 s on a loaded 2-core machine).
    gc.disable()
    gc.freeze()
    return 0
