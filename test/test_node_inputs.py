"""
Inputs of the node: towing point, waves, current, wrench; bad messages; a divergence.

One node for the module: §10.1 (one line, horizontal force 1000 N) starting at static
equilibrium, four masses, as fast as possible, with ``/clock`` (stamps are simulated
times), in 30 m of water so that waves reach the buoy.  Each test starts with
``~/reset`` (state and inputs back to the parameters').
"""
import math
from pathlib import Path
import re
import time

import numpy as np
import pytest

from buoy_mooring_ros.testing import all_finite
from buoy_mooring_ros.testing import call
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import stamp_seconds
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import wait_matched

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

CONFIG = Path(__file__).resolve().parents[1] / 'config'
BASE = 'paper_10_1_catenary.yaml'
ROS_ARGS = ['-p', 'line.a1.masses:=4', '-p', 'real_time_factor:=0.0', '-p',
            'publish_clock:=true', '-p', 'initial_state:=equilibrium', '-p',
            'water.depth:=30.0', '-p', 'waves.ramp_time:=2.0']
WAIT = 60.0  # s, wall: longest wait for a condition of simulated time


def topic_types():
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseArray
    from geometry_msgs.msg import PoseStamped
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import Float64MultiArray

    return {'/buoy/pose': PoseStamped, '/lines/a1/nodes': PoseArray,
            '/lines/a1/tensions': Float64MultiArray,
            '/lines/a1/fairlead_force': WrenchStamped, '/diagnostics': DiagnosticArray}


class Inputs:
    """Publishers of the four inputs, reliable and best effort."""

    def __init__(self, probe):
        from geometry_msgs.msg import PointStamped
        from geometry_msgs.msg import Vector3Stamped
        from geometry_msgs.msg import WrenchStamped
        from rclpy.qos import QoSProfile
        from rclpy.qos import ReliabilityPolicy
        from std_msgs.msg import Float64MultiArray

        best_effort = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.publishers = {
            'waves': probe.create_publisher(Float64MultiArray, '/waves', 10),
            'current': probe.create_publisher(Vector3Stamped, '/current', 10),
            'end_point': probe.create_publisher(PointStamped, '/lines/a1/end_point', 10),
            'end_point_best_effort': probe.create_publisher(
                PointStamped, '/lines/a1/end_point', best_effort),
            'wrench': probe.create_publisher(WrenchStamped, '/buoy/wrench', 10),
        }
        self.matched = set()

    def send(self, recorder, name, message, node):
        """Publish ``message``; the first time, wait until both ends have matched."""
        publisher = self.publishers[name]
        if name not in self.matched:
            wait_matched(recorder.probe, publisher, recorder=recorder)
            self.matched.add(name)
        publisher.publish(message)
        recorder.spin(0.05)


def waves_message(rows, dims=None):
    from std_msgs.msg import Float64MultiArray
    from std_msgs.msg import MultiArrayDimension

    rows = np.atleast_2d(np.asarray(rows, dtype=float)) if len(rows) else np.zeros((0, 4))
    message = Float64MultiArray(data=[float(v) for v in rows.ravel()])
    if dims is None:
        dims = [('component', len(rows), rows.size), ('field', 4, 4)]
    message.layout.dim = [MultiArrayDimension(label=label, size=size, stride=stride)
                          for label, size, stride in dims]
    return message


def vector_message(kind, frame, values):
    message = kind()
    message.header.frame_id = frame
    target = message.vector if hasattr(message, 'vector') else message.point
    target.x, target.y, target.z = (float(v) for v in values)
    return message


def wrench_message(frame, force, torque=(0.0, 0.0, 0.0)):
    from geometry_msgs.msg import WrenchStamped

    message = WrenchStamped()
    message.header.frame_id = frame
    message.wrench.force.x, message.wrench.force.y, message.wrench.force.z = map(float, force)
    message.wrench.torque.x, message.wrench.torque.y, message.wrench.torque.z = map(
        float, torque)
    return message


@pytest.fixture(scope='module')
def session():
    with ros_context() as probe, running_node(CONFIG / BASE, *ROS_ARGS) as process:
        recorder = Recorder(probe, topic_types())
        recorder.wait_count('/buoy/pose', 1, START_TIMEOUT, process)
        yield process, probe, recorder, Inputs(probe)
        recorder.close()


@pytest.fixture
def node(session):
    """Reset the shared node; yield it with the pose right after the reset."""
    from std_srvs.srv import Trigger

    process, probe, recorder, inputs = session
    # Let messages of the previous test still on their way arrive before the reset (as
    # fast as possible, a towing sample that came after it would drag this test's anchor).
    recorder.spin(0.5)
    response = call(probe, Trigger, '/buoy_mooring/reset', Trigger.Request(),
                    recorder=recorder)
    assert response.success, response.message
    reset_time = float(re.search(r't = ([0-9.]+) s', response.message).group(1))
    recorder.clear()
    # Poses of before the reset may still be on the way: take the first tick after it.
    recorder.wait(lambda: any(stamp_seconds(m.header) > reset_time + 1e-6
                              for m in recorder.messages['/buoy/pose']), WAIT, process,
                  'a pose after the reset')
    first = next(m for m in recorder.messages['/buoy/pose']
                 if stamp_seconds(m.header) > reset_time + 1e-6)
    return process, probe, recorder, inputs, first


def position(pose_message):
    p = pose_message.pose.position
    return np.array([p.x, p.y, p.z])


def wait_sim_time(recorder, process, seconds):
    """Wait until the pose stamps advanced by ``seconds`` (s, simulated); return poses."""
    if not recorder.messages['/buoy/pose']:
        recorder.wait_count('/buoy/pose', 1, WAIT, process)
    start = stamp_seconds(recorder.messages['/buoy/pose'][-1].header)
    recorder.wait(lambda: stamp_seconds(recorder.messages['/buoy/pose'][-1].header)
                  >= start + seconds, WAIT, process, f'{seconds} s of simulated time')
    return recorder.messages['/buoy/pose']


def test_towing_point_drags_the_buoy_and_moves_at_bounded_speed(node):
    from geometry_msgs.msg import PointStamped

    process, probe, recorder, inputs, first = node
    start = position(first)
    target = (3.0, 0.0, 0.0)
    inputs.send(recorder, 'end_point_best_effort',
                vector_message(PointStamped, 'world', target), process)
    poses = wait_sim_time(recorder, process, 20.0)
    moved = position(poses[-1]) - start
    assert moved[0] > 1.0, f'buoy moved {moved} m after the anchor moved +3 m in x'
    after_reset = stamp_seconds(first.header)
    nodes = [n for n in recorder.messages['/lines/a1/nodes']
             if stamp_seconds(n.header) >= after_reset]
    ends = np.array([[n.poses[-1].position.x, n.poses[-1].position.y, n.poses[-1].position.z]
                     for n in nodes])
    times = np.array([stamp_seconds(n.header) for n in nodes])
    np.testing.assert_allclose(ends[-1], target, atol=1e-9)
    speeds = np.linalg.norm(np.diff(ends, axis=0), axis=1) / np.diff(times)
    assert speeds.max() <= 2.0 + 1e-6, f'end point speed {speeds.max()} m/s'


def test_streamed_towing_samples_move_the_buoy_the_same_way(node):
    from geometry_msgs.msg import PointStamped

    process, probe, recorder, inputs, first = node
    start = position(first)
    for k in range(40):
        inputs.send(recorder, 'end_point',
                    vector_message(PointStamped, 'world', (0.0, -0.05 * k, 0.0)), process)
    # As fast as possible, the node covers seconds of simulated time while a sample is on
    # its way: wait for the effect, not for a span of simulated time.
    recorder.wait(lambda: position(recorder.messages['/buoy/pose'][-1])[1] - start[1] < -0.5,
                  WAIT, process, 'the buoy 0.5 m along -y after the anchor moved -2 m in y')


def tension_amplitude(wrenches, period, since, periods=4):
    """Return the amplitude (N) at 1/period of |fairlead force| over the last periods."""
    wrenches = sorted((w for w in wrenches if stamp_seconds(w.header) >= since),
                      key=lambda w: stamp_seconds(w.header))
    times = np.array([stamp_seconds(w.header) for w in wrenches])
    force = np.array([math.hypot(w.wrench.force.x, w.wrench.force.y, w.wrench.force.z)
                      for w in wrenches])
    keep = times >= times[-1] - periods * period
    times, force = times[keep], force[keep]
    force = force - np.polyval(np.polyfit(times, force, 1), times)
    phase = np.exp(-2j * np.pi * times / period)
    return 2.0 * abs(np.trapezoid(force * phase, times)) / (times[-1] - times[0])


def test_waves_message_changes_the_tension_spectrum(node):
    process, probe, recorder, inputs, first = node
    period, height = 6.0, 1.0
    wait_sim_time(recorder, process, 4 * period)
    since = stamp_seconds(first.header)
    calm = tension_amplitude(recorder.messages['/lines/a1/fairlead_force'], period, since)
    inputs.send(recorder, 'waves', waves_message([[height, period, 0.0, 0.0]]), process)
    recorder.clear()
    wait_sim_time(recorder, process, 2.0 + 2 * period)  # ramp and start-up
    recorder.clear()
    wait_sim_time(recorder, process, 4 * period)
    waves = tension_amplitude(recorder.messages['/lines/a1/fairlead_force'], period, since)
    assert waves > 1.0 and waves > 100.0 * calm, (
        f'tension amplitude at T = {period} s: calm {calm:.3g} N, waves {waves:.3g} N')


def test_current_drags_the_buoy_downstream(node):
    from geometry_msgs.msg import Vector3Stamped

    process, probe, recorder, inputs, first = node
    inputs.send(recorder, 'current', vector_message(Vector3Stamped, 'world', (0.0, 0.5, 0.0)),
                process)
    wait_sim_time(recorder, process, 15.0)
    assert position(recorder.messages['/buoy/pose'][-1])[1] - position(first)[1] > 0.2


def test_wrench_in_the_buoy_frame_pushes_the_buoy(node):
    process, probe, recorder, inputs, first = node
    inputs.send(recorder, 'wrench', wrench_message('buoy', (0.0, 0.0, -3000.0)), process)
    # As fast as possible, seconds of simulated time may pass before the message arrives:
    # wait for the effect (3000 N down against the line's ~1000 N pull moves G by metres).
    recorder.wait(lambda: position(recorder.messages['/buoy/pose'][-1])[2]
                  < position(first)[2] - 0.2, WAIT, process, 'the buoy 0.2 m lower')


BAD_MESSAGES = [
    # (input, message factory, topic in the warning, words of the reason)
    ('waves', lambda: waves_message([[math.nan, 5.0, 0.0, 0.0]]), '/waves', 'finite'),
    ('waves', lambda: waves_message([[1.0, 0.0, 0.0, 0.0]]), '/waves', 'period must be > 0'),
    ('waves', lambda: waves_message([[1.0, 5.0, 0.0, 0.0]], [('component', 1, 4),
                                                             ('field', 3, 3)]),
     '/waves', 'layout.dim'),
    ('waves', lambda: waves_message([[1.0, 5.0, 0.0, 0.0]], [('component', 2, 8),
                                                             ('field', 4, 4)]),
     '/waves', 'need 8 values'),
    ('current', lambda: _vector3('world', (math.nan, 0.0, 0.0)), '/current', 'finite'),
    ('current', lambda: _vector3('buoy', (0.5, 0.0, 0.0)), '/current', 'frame_id "buoy"'),
    ('end_point', lambda: _point('world', (math.inf, 0.0, 0.0)), '/lines/a1/end_point',
     'finite'),
    ('end_point', lambda: _point('map', (1.0, 0.0, 0.0)), '/lines/a1/end_point',
     'frame_id "map"'),
    ('end_point', lambda: _point('world', (1.0, 0.0, -2.0)), '/lines/a1/end_point',
     'below the seabed'),
    ('wrench', lambda: wrench_message('world', (0.0, 0.0, 0.0), (math.nan, 0.0, 0.0)),
     '/buoy/wrench', 'torque must be finite'),
    ('wrench', lambda: wrench_message('', (100.0, 0.0, 0.0)), '/buoy/wrench',
     'frame_id ""'),
    # The crashes and freezes of issue 11, now refused by config's validators.
    ('waves', lambda: waves_message([[1e300, 6.0, 0.0, 0.0]]), '/waves',
     'beyond the breaking limit'),
    ('wrench', lambda: wrench_message('buoy', (0.0, 0.0, 0.0), (0.0, 0.0, 1e9)),
     '/buoy/wrench', 'wrench.torque: magnitude 1e+09 N m is above'),
    ('wrench', lambda: wrench_message('world', (1e15, 0.0, 0.0)), '/buoy/wrench',
     'wrench.force: magnitude 1e+15 N is above'),
    ('wrench', lambda: wrench_message('world', (0.0, 1e9, 0.0)), '/buoy/wrench',
     'wrench.force: magnitude 1e+09 N is above'),
    ('end_point', lambda: _point('world', (1e300, 0.0, 0.0)), '/lines/a1/end_point',
     'is beyond any mooring'),
    ('current', lambda: _vector3('world', (1e6, 0.0, 0.0)), '/current',
     'above any current at sea'),
]


def _vector3(frame, values):
    from geometry_msgs.msg import Vector3Stamped

    return vector_message(Vector3Stamped, frame, values)


def _point(frame, values):
    from geometry_msgs.msg import PointStamped

    return vector_message(PointStamped, frame, values)


def test_bad_messages_are_rejected_with_a_warning_and_the_state_goes_on(node):
    process, probe, recorder, inputs, first = node
    for name, factory, _, _ in BAD_MESSAGES:
        inputs.send(recorder, name, factory(), process)
    wait_sim_time(recorder, process, 5.0)
    patterns = [re.compile(rf'WARN.*rejected a message on {re.escape(topic)}: .*'
                           rf'{re.escape(reason)}') for _, _, topic, reason in BAD_MESSAGES]
    # On a loaded machine the executor may take the last messages after those 5 s.
    try:
        recorder.wait(lambda: all(p.search(process.output()) for p in patterns), WAIT, process,
                      'a warning for each bad message')
    except AssertionError:
        pass        # the assertions below name the missing one
    log = process.output()
    for (name, _, topic, reason), pattern in zip(BAD_MESSAGES, patterns):
        assert pattern.search(log), f'no warning on {topic} naming "{reason}"\n{log[-4000:]}'
    # The inputs stayed those of the parameters: the buoy is still at rest.
    np.testing.assert_allclose(position(recorder.messages['/buoy/pose'][-1]), position(first),
                               atol=1e-6)
    assert all(all_finite(m) for received in recorder.messages.values() for m in received)


RUNAWAY_TORQUE = 17000.0
"""N m, about the vertical in the buoy frame: below the largest torque that the wrench topic
takes here (limits.load_limits: 1.35e5 N, the one line of §10.1 and the buoy's drag in a
12 m/s current, times the arm of 1 m), so it is accepted; it spins the buoy up until its
surface speed |omega| R_B passes bounds.MAX_SPEED (about 8 s of simulated time, measured
offline)."""

SERVICE_DEADLINE = 1.0
"""s: docs/interface.md promises an answer within 1 s whatever the integrator does (the
loop integrates for at most loop.WORK_BUDGET, 0.1 s, between two looks at its inbox)."""


QUIET = 0.5
"""s (wall) without a new pose after which those in flight are taken to have arrived: the
node publishes a pose every tick, many a second as fast as possible, so a node that kept
publishing while failed would never be quiet this long; the subscription's depth of 10
bounds what can be in flight (9 poses in the CI run that failed without this wait)."""

QUIET_TIMEOUT = 10.0
"""s (wall) within which /buoy/pose must go quiet: a node that goes on publishing fails
the test here, naming the topic, instead of after WAIT."""


def test_divergence_is_error_holds_and_recovers(node):
    """
    A load that drives the state out of bounds: ERROR, hold, services answer, recovery.

    Recovery twice: by removing the cause (the wrench set back to 0: the run goes on from
    the last good state) and by ``~/reset`` (back to the initial state).
    """
    from diagnostic_msgs.msg import DiagnosticStatus
    from std_srvs.srv import SetBool
    from std_srvs.srv import Trigger

    process, probe, recorder, inputs, first = node

    def level():
        diagnostics = recorder.messages['/diagnostics']
        return diagnostics[-1].status[0].level if diagnostics else None

    def diverge():
        inputs.send(recorder, 'wrench', wrench_message('buoy', (0.0, 0.0, 0.0),
                                                       (0.0, 0.0, RUNAWAY_TORQUE)), process)
        recorder.wait(lambda: level() == DiagnosticStatus.ERROR, WAIT, process,
                      'ERROR on /diagnostics')
        assert 'out of bounds' in recorder.messages['/diagnostics'][-1].status[0].message

    diverge()
    # As fast as possible, poses published before the failure may arrive after the ERROR
    # (topics are not ordered against each other): wait until none came for QUIET s.
    held = recorder.wait_quiet('/buoy/pose', QUIET, QUIET_TIMEOUT, process)
    recorder.spin(1.5)
    assert len(recorder.messages['/buoy/pose']) == held, 'poses published while failed'
    times = [{v.key: v.value for v in m.status[0].values}['simulated time (s)']
             for m in recorder.messages['/diagnostics'][-2:]]
    assert len(set(times)) == 1, f'simulated time went on while holding: {times}'
    # The poses let arrive were of before the failure: none is stamped (publish_clock:
    # simulated time) after the last good state that the node holds.
    last = stamp_seconds(recorder.messages['/buoy/pose'][held - 1].header)
    assert last <= float(times[0]) + 1e-6, (last, times[0])
    for request in range(3):
        start = time.monotonic()
        response = call(probe, SetBool, '/buoy_mooring/pause', SetBool.Request(data=False),
                        recorder=recorder)
        assert time.monotonic() - start < SERVICE_DEADLINE and response.success
    assert all(all_finite(m) for received in recorder.messages.values() for m in received)

    inputs.send(recorder, 'wrench', wrench_message('buoy', (0.0, 0.0, 0.0)), process)
    recorder.wait(lambda: len(recorder.messages['/buoy/pose']) > held + 10, WAIT, process,
                  'poses again after the wrench went back to 0')
    recorder.wait(lambda: level() != DiagnosticStatus.ERROR, WAIT, process,
                  'no ERROR once the cause is gone')

    diverge()
    response = call(probe, Trigger, '/buoy_mooring/reset', Trigger.Request(),
                    recorder=recorder)
    assert response.success, response.message
    recorder.clear()
    recorder.wait(lambda: level() == DiagnosticStatus.OK, WAIT, process, 'OK after reset')
    poses = wait_sim_time(recorder, process, 1.0)
    np.testing.assert_allclose(position(poses[-1]), position(first), atol=1e-6)
    assert all(all_finite(m) for received in recorder.messages.values() for m in received)
