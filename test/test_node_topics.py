"""
Published state of the node: contract topics, types, frames, QoS, stamps and values.

One node for the module: §10.1 (one line, the paper's start) with four masses, as fast
as possible, with ``/clock``, so that stamps are simulated times and the published
state can be compared with the library run offline on the same parameters.
"""
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.testing import all_finite
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import stamp_seconds
from buoy_mooring_ros.testing import START_TIMEOUT

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

CONFIG = Path(__file__).resolve().parents[1] / 'config'
BASE = 'paper_10_1_catenary.yaml'
MASSES = 4
OVERRIDES = {'line.a1.masses': MASSES, 'real_time_factor': 0.0, 'publish_clock': True}
QOS_OVERRIDE = 'qos_overrides./lines/a1/end_point.subscription.reliability'
ROS_ARGS = [arg for name, value in OVERRIDES.items()
            for arg in ('-p', f'{name}:={str(value).lower()}')] + [
    '-p', f'{QOS_OVERRIDE}:=reliable']
PUBLISH_RATE = 50.0  # Hz, from the file

STATE_TOPICS = {
    '/buoy/pose': 'geometry_msgs/msg/PoseStamped',
    '/buoy/odom': 'nav_msgs/msg/Odometry',
    '/buoy/mooring_wrench': 'geometry_msgs/msg/WrenchStamped',
    '/lines/a1/nodes': 'geometry_msgs/msg/PoseArray',
    '/lines/a1/tensions': 'std_msgs/msg/Float64MultiArray',
    '/lines/a1/fairlead_force': 'geometry_msgs/msg/WrenchStamped',
    '/markers': 'visualization_msgs/msg/MarkerArray',
    '/markers/fixed': 'visualization_msgs/msg/MarkerArray',
    '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
    '/clock': 'rosgraph_msgs/msg/Clock',
}
INPUT_TOPICS = {
    '/waves': 'std_msgs/msg/Float64MultiArray',
    '/current': 'geometry_msgs/msg/Vector3Stamped',
    '/lines/a1/end_point': 'geometry_msgs/msg/PointStamped',
    '/buoy/wrench': 'geometry_msgs/msg/WrenchStamped',
}


def message_types():
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseArray
    from geometry_msgs.msg import PoseStamped
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64MultiArray
    from visualization_msgs.msg import MarkerArray

    return {'/buoy/pose': PoseStamped, '/buoy/odom': Odometry,
            '/buoy/mooring_wrench': WrenchStamped, '/lines/a1/nodes': PoseArray,
            '/lines/a1/tensions': Float64MultiArray,
            '/lines/a1/fairlead_force': WrenchStamped, '/markers': MarkerArray,
            '/markers/fixed': MarkerArray, '/diagnostics': DiagnosticArray, '/clock': Clock}


@pytest.fixture(scope='module')
def run():
    """Start the node, record about 3 s of wall time of every topic; yield the record."""
    with ros_context() as probe, running_node(CONFIG / BASE, *ROS_ARGS) as process:
        recorder = Recorder(probe, message_types())
        recorder.wait_count('/buoy/pose', 1, START_TIMEOUT, process)
        recorder.wait(lambda: len(recorder.messages['/diagnostics']) >= 2, 10.0, process,
                      'two diagnostics messages')
        recorder.spin(1.0)
        yield process, probe, recorder
        recorder.close()


def offline_model():
    from buoy_mooring_ros.interface import parameter_files
    from buoy_mooring_ros.model import assembly

    system = parameter_files.load_system(CONFIG / BASE, overrides=OVERRIDES)
    return system, assembly.MooringModel(system)


def by_stamp(messages):
    return {stamp_seconds(message.header): message for message in messages}


def test_every_contract_topic_has_its_type(run):
    process, probe, recorder = run
    graph = dict(probe.get_topic_names_and_types())
    for topic, kind in {**STATE_TOPICS, **INPUT_TOPICS}.items():
        assert graph.get(topic) == [kind], f'{topic}: {graph.get(topic)}'


def test_state_topics_are_published_in_the_world_frame(run):
    process, probe, recorder = run
    received = recorder.messages
    for topic in ('/buoy/pose', '/buoy/odom', '/buoy/mooring_wrench', '/lines/a1/nodes',
                  '/lines/a1/fairlead_force'):
        assert received[topic], f'nothing on {topic}'
        assert {m.header.frame_id for m in received[topic]} == {'world'}, topic
    assert {m.child_frame_id for m in received['/buoy/odom']} == {'buoy'}
    assert all(marker.header.frame_id == 'world'
               for message in received['/markers'] for marker in message.markers)


def test_state_qos_is_reliable_volatile_and_inputs_accept_best_effort(run):
    from rclpy.qos import DurabilityPolicy
    from rclpy.qos import ReliabilityPolicy

    process, probe, recorder = run
    for topic in ('/buoy/pose', '/buoy/odom', '/lines/a1/tensions', '/diagnostics', '/clock'):
        (info,) = probe.get_publishers_info_by_topic(topic)
        assert info.qos_profile.reliability == ReliabilityPolicy.RELIABLE, topic
        assert info.qos_profile.durability == DurabilityPolicy.VOLATILE, topic
    # One publisher and one durability per marker topic, so echo and bag record match it.
    for topic, durability in (('/markers', DurabilityPolicy.VOLATILE),
                              ('/markers/fixed', DurabilityPolicy.TRANSIENT_LOCAL)):
        (info,) = probe.get_publishers_info_by_topic(topic)
        assert info.qos_profile.durability == durability, topic
        assert info.qos_profile.reliability == ReliabilityPolicy.RELIABLE, topic
    for topic in INPUT_TOPICS:
        (info,) = probe.get_subscriptions_info_by_topic(topic)
        expected = (ReliabilityPolicy.RELIABLE if topic in QOS_OVERRIDE
                    else ReliabilityPolicy.BEST_EFFORT)   # the override is honoured
        assert info.qos_profile.reliability == expected, topic


def test_stamps_are_simulated_ticks_and_clock_follows_them(run):
    process, probe, recorder = run
    stamps = [stamp_seconds(m.header) for m in recorder.messages['/buoy/pose']]
    assert stamps == sorted(stamps) and len(set(stamps)) == len(stamps)
    ticks = np.array(stamps) * PUBLISH_RATE
    np.testing.assert_allclose(ticks, np.round(ticks), atol=1e-6)
    clock = [m.clock.sec + 1e-9 * m.clock.nanosec for m in recorder.messages['/clock']]
    assert clock == sorted(clock)
    clock_ticks = np.array(clock) * PUBLISH_RATE
    np.testing.assert_allclose(clock_ticks, np.round(clock_ticks), atol=1e-6)
    assert set(clock) & set(stamps), 'no /clock time is a pose stamp'
    # As fast as possible: simulated time runs ahead of the wall clock's few seconds.
    assert max(stamps) > 0.0


def test_one_tick_has_one_stamp_and_one_state_on_all_topics(run):
    process, probe, recorder = run
    received = recorder.messages
    poses = by_stamp(received['/buoy/pose'])
    odoms = by_stamp(received['/buoy/odom'])
    nodes = by_stamp(received['/lines/a1/nodes'])
    wrenches = by_stamp(received['/buoy/mooring_wrench'])
    fairleads = by_stamp(received['/lines/a1/fairlead_force'])
    common = set(poses) & set(odoms) & set(nodes) & set(wrenches) & set(fairleads)
    assert common, 'no stamp seen on every state topic'
    for t in common:
        position = poses[t].pose.position
        assert odoms[t].pose.pose.position == position
        assert nodes[t].poses[0].position == position   # attachment at G in §10.1
        assert wrenches[t].wrench.force == fairleads[t].wrench.force   # one line


def test_published_state_is_the_library_run_offline(run):
    from buoy_mooring_ros.model import integrate
    from buoy_mooring_ros.model import outputs

    process, probe, recorder = run
    poses = by_stamp(recorder.messages['/buoy/pose'])
    odoms = by_stamp(recorder.messages['/buoy/odom'])
    nodes = by_stamp(recorder.messages['/lines/a1/nodes'])
    fairleads = by_stamp(recorder.messages['/lines/a1/fairlead_force'])
    times = sorted(set(poses) & set(odoms))[:60]
    assert times, 'no pose and odometry at one stamp'
    system, model = offline_model()
    y0 = model.initial_state()
    result = integrate.simulate(model, times[-1] + 1.0, y0, t_eval=times)
    tolerance = 10.0 * system.integrator.atol
    for k, t in enumerate(times):
        snap = outputs.snapshot(model, t, result.y[:, k])
        p = poses[t].pose
        published = [p.position.x, p.position.y, p.position.z]
        np.testing.assert_allclose(published, snap.position, rtol=10 * system.integrator.rtol,
                                   atol=tolerance, err_msg=f'buoy position at t = {t} s')
        q = p.orientation
        np.testing.assert_allclose([q.x, q.y, q.z, q.w], snap.orientation, atol=1e-6,
                                   err_msg=f'orientation at t = {t} s')
        twist = odoms[t].twist.twist
        np.testing.assert_allclose([twist.linear.x, twist.linear.y, twist.linear.z],
                                   snap.velocity_body, rtol=1e-4, atol=1e-4,
                                   err_msg=f'buoy-frame velocity at t = {t} s')
        if t in nodes:
            published = [[p.position.x, p.position.y, p.position.z] for p in nodes[t].poses]
            np.testing.assert_allclose(published, snap.lines['a1'].nodes, atol=tolerance,
                                       rtol=10 * system.integrator.rtol,
                                       err_msg=f'line nodes at t = {t} s')
        if t in fairleads:
            force = fairleads[t].wrench.force
            np.testing.assert_allclose([force.x, force.y, force.z],
                                       snap.lines['a1'].fairlead_force, rtol=1e-4, atol=1e-2,
                                       err_msg=f'fairlead force at t = {t} s')


def test_line_topics_have_the_contract_layout(run):
    process, probe, recorder = run
    nodes = recorder.messages['/lines/a1/nodes'][-1]
    assert len(nodes.poses) == MASSES + 2
    end = nodes.poses[-1].position
    assert (end.x, end.y, end.z) == (0.0, 0.0, 0.0)     # the anchor of §10.1
    tensions = recorder.messages['/lines/a1/tensions'][-1]
    assert [d.label for d in tensions.layout.dim] == ['segment']
    assert tensions.layout.dim[0].size == len(tensions.data) == MASSES + 1
    assert min(tensions.data) >= 0.0


def test_markers_show_buoy_and_line_coloured_per_vertex(run):
    from visualization_msgs.msg import Marker

    process, probe, recorder = run
    markers = {(m.ns, m.id): m for m in recorder.messages['/markers'][-1].markers}
    buoy = markers[('buoy', 0)]
    assert buoy.type == Marker.SPHERE
    assert (buoy.scale.x, buoy.scale.y, buoy.scale.z) == (2.0, 2.0, 2.0)   # radius 1 m
    strip = markers[('lines/a1', 0)]
    assert strip.type == Marker.LINE_STRIP
    assert len(strip.points) == len(strip.colors) == MASSES + 2


def test_fixed_markers_are_latched_for_late_subscribers(run):
    from rclpy.qos import DurabilityPolicy
    from rclpy.qos import QoSProfile
    from visualization_msgs.msg import MarkerArray

    process, probe, recorder = run
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    late = Recorder(probe, {'/markers/fixed': MarkerArray}, qos=latched)
    try:
        late.wait(lambda: late.messages['/markers/fixed'], 10.0, process, 'latched markers')
    finally:
        late.close()
    namespaces = {marker.ns for marker in late.messages['/markers/fixed'][0].markers}
    assert {'seabed', 'surface', 'anchors'} <= namespaces
    # The moving markers are not on the latched topic, the fixed ones not on `markers`.
    assert not namespaces & {'buoy', 'lines/a1'}
    assert not {marker.ns for message in recorder.messages['/markers']
                for marker in message.markers} & {'seabed', 'surface', 'anchors'}


def test_diagnostics_report_the_run(run):
    from diagnostic_msgs.msg import DiagnosticStatus

    process, probe, recorder = run
    (status,) = recorder.messages['/diagnostics'][-1].status
    assert status.name == '/buoy_mooring: simulation'
    assert status.level == DiagnosticStatus.OK, status.message
    values = {item.key: item.value for item in status.values}
    for key in ('real-time factor measured', 'step overruns', 'integrator steps per tick',
                'slack segments', 'simulated time (s)'):
        assert key in values, key
    assert float(values['real-time factor measured']) > 0.0
    assert values['real-time factor target'] == '0'


def test_no_published_number_is_non_finite(run):
    process, probe, recorder = run
    for topic, received in recorder.messages.items():
        assert all(all_finite(message) for message in received), topic


def test_start_up_line_says_what_is_simulated(run):
    process, probe, recorder = run
    line = next(line for line in process.output().splitlines() if 'simulating' in line)
    for words in ('1 line(s)', f'a1: {MASSES} masses', f'{6 + 3 * MASSES} degrees of freedom',
                  'integrator', 'initial state as_given', 'as fast as possible'):
        assert words in line, f'"{words}" not in: {line}'


def test_sigint_stops_the_node_with_exit_status_0(run):
    process, probe, recorder = run
    assert process.stop() == 0, process.output()


def test_tf_has_world_to_buoy_at_the_pose_stamps_and_static_end_points(run):
    """Where tf2_msgs is installed (ROS 2 from apt); the venv has no wheel of it."""
    pytest.importorskip('tf2_msgs', reason='tf2_msgs is not installed (no wheel; apt has it)')
    from rclpy.qos import DurabilityPolicy
    from rclpy.qos import QoSProfile
    from tf2_msgs.msg import TFMessage

    process, probe, recorder = run
    dynamic = Recorder(probe, {'/tf': TFMessage})
    static = Recorder(probe, {'/tf_static': TFMessage},
                      qos=QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    try:
        dynamic.wait(lambda: len(dynamic.messages['/tf']) >= 5, 10.0, process, '/tf')
        static.wait(lambda: static.messages['/tf_static'], 10.0, process, '/tf_static')
        recorder.spin(0.5)
    finally:
        dynamic.close()
        static.close()
    poses = by_stamp(recorder.messages['/buoy/pose'])
    matched = 0
    for message in dynamic.messages['/tf']:
        (transform,) = message.transforms
        assert (transform.header.frame_id, transform.child_frame_id) == ('world', 'buoy')
        pose = poses.get(stamp_seconds(transform.header))
        if pose is not None:
            matched += 1
            t = transform.transform.translation
            assert (t.x, t.y, t.z) == (pose.pose.position.x, pose.pose.position.y,
                                       pose.pose.position.z)
    assert matched, 'no /tf stamp is a pose stamp'
    (transform,) = static.messages['/tf_static'][-1].transforms
    assert (transform.header.frame_id, transform.child_frame_id) == ('world', 'a1_end_point')
    t = transform.transform.translation
    assert (t.x, t.y, t.z) == (0.0, 0.0, 0.0)     # the anchor of §10.1
