"""
Outgoing messages of buoy_mooring_ros.ros.messages, built in this process (no node).

The state messages of a tick go out serialized (the serialized_* functions: templates
with the changing numbers written in).  Here they are deserialized and compared with
the Snapshot they come from (positions, velocities, forces, tensions, stamps, frames,
layouts) and with the message objects that the plain builders return for the same
arguments.  The snapshots are made up (seeded random numbers, slack segments included),
so the tests do not depend on the model.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from buoy_mooring_ros.interface import markers
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.ros import messages
from buoy_mooring_ros.ros import templates
from buoy_mooring_ros.testing import ros_context

pytestmark = pytest.mark.node

WORLD, BUOY = 'world', 'buoy'
RADIUS = 0.75           # m
SPHERE = markers.BuoyShape(markers.SPHERE, (2.0 * RADIUS,) * 3, (0.0, 0.0, 0.0))
REFERENCE = 1500.0      # N, the colour scale's top


def make_snapshot(seed: int = 0, masses=(10, 10, 10), t: float = 12.34) -> outputs.Snapshot:
    """Return a made-up Snapshot at ``t`` (s) of lines a1, a2, ... of ``masses`` masses."""
    rng = np.random.default_rng(seed)
    points = rng.normal(scale=10.0, size=(sum(n + 2 for n in masses), 3))
    lines, start = {}, 0
    for k, n in enumerate(masses):
        tensions = rng.uniform(-100.0, 2.0 * REFERENCE, size=n + 1)
        tensions[min(1, n)] = 0.0      # slack segments on every line
        tensions[-1] = -5.0
        lines[f'a{k + 1}'] = outputs.LineOutput(     # nodes: rows of one array, as in outputs
            points[start:start + n + 2], tensions, rng.normal(size=3), rng.normal(size=3))
        start += n + 2
    quaternion = rng.normal(size=4)
    vectors = rng.normal(size=(8, 3))
    return outputs.Snapshot(
        t=t, position=vectors[0], orientation=quaternion / np.linalg.norm(quaternion),
        velocity=vectors[1], angular_velocity=vectors[2], angular_velocity_body=vectors[3],
        velocity_body=vectors[4], angles=vectors[5], lines=lines, mooring_force=vectors[6],
        mooring_moment=vectors[7], slack_segments=len(masses))


def header(t: float, frame: str = WORLD):
    from std_msgs.msg import Header

    return Header(stamp=messages.stamp(t), frame_id=frame)


def received(serialized, kind):
    """Return ``serialized`` as a subscriber gets it: a ``kind`` message object."""
    from rclpy.serialization import deserialize_message

    assert isinstance(serialized, bytes), type(serialized)
    return deserialize_message(serialized, kind)


def xyz(p) -> list:
    return [p.x, p.y, p.z]


def xyzw(q) -> list:
    return [q.x, q.y, q.z, q.w]


def seconds(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def test_stamp_rounds_to_the_nanosecond_and_carries_into_seconds():
    assert (messages.stamp(1.5).sec, messages.stamp(1.5).nanosec) == (1, 500_000_000)
    carried = messages.stamp(2.9999999999)
    assert (carried.sec, carried.nanosec) == (3, 0)
    big = messages.stamp(1_797_500_000.123456789)
    assert big.sec == 1_797_500_000 and abs(big.nanosec - 123_456_789) <= 256


def test_pose_is_the_snapshot_with_the_tick_stamp_in_the_world_frame():
    from geometry_msgs.msg import PoseStamped

    snap = make_snapshot()
    message = received(messages.serialized_pose_stamped(snap, header(snap.t)), PoseStamped)
    assert message.header.frame_id == WORLD
    assert (message.header.stamp.sec, message.header.stamp.nanosec) == (12, 340_000_000)
    assert xyz(message.pose.position) == snap.position.tolist()       # exact, float64
    assert xyzw(message.pose.orientation) == snap.orientation.tolist()


def test_odometry_has_the_world_pose_and_the_buoy_frame_twist():
    from nav_msgs.msg import Odometry

    snap = make_snapshot(1)
    message = received(messages.serialized_odometry(snap, header(snap.t), BUOY), Odometry)
    assert (message.header.frame_id, message.child_frame_id) == (WORLD, BUOY)
    assert seconds(message.header.stamp) == pytest.approx(snap.t, abs=1e-9)
    assert xyz(message.pose.pose.position) == snap.position.tolist()
    assert xyzw(message.pose.pose.orientation) == snap.orientation.tolist()
    assert xyz(message.twist.twist.linear) == snap.velocity_body.tolist()
    assert xyz(message.twist.twist.angular) == snap.angular_velocity_body.tolist()
    assert not np.any(message.pose.covariance) and not np.any(message.twist.covariance)


def test_wrenches_are_the_mooring_and_fairlead_forces():
    from geometry_msgs.msg import WrenchStamped

    snap = make_snapshot(2)
    mooring = received(messages.serialized_wrench(snap.mooring_force, snap.mooring_moment,
                                                  header(snap.t)), WrenchStamped)
    assert xyz(mooring.wrench.force) == snap.mooring_force.tolist()
    assert xyz(mooring.wrench.torque) == snap.mooring_moment.tolist()
    line = snap.lines['a2']
    fairlead = received(messages.serialized_wrench(line.fairlead_force, np.zeros(3),
                                                   header(snap.t)), WrenchStamped)
    assert xyz(fairlead.wrench.force) == line.fairlead_force.tolist()
    assert xyz(fairlead.wrench.torque) == [0.0, 0.0, 0.0]
    assert fairlead.header == mooring.header


def test_line_nodes_are_p0_to_pn_plus_1_with_identity_orientations():
    from geometry_msgs.msg import PoseArray

    snap = make_snapshot(3, masses=(10, 4))
    for line in snap.lines.values():
        message = received(messages.serialized_node_poses(line.nodes, header(snap.t)),
                           PoseArray)
        assert message.header.frame_id == WORLD
        assert seconds(message.header.stamp) == pytest.approx(snap.t, abs=1e-9)
        assert [xyz(pose.position) for pose in message.poses] == line.nodes.tolist()
        assert {tuple(xyzw(pose.orientation)) for pose in message.poses} == {(0, 0, 0, 1)}


def test_tensions_are_the_segments_from_the_buoy_in_one_labelled_dimension():
    from std_msgs.msg import Float64MultiArray

    snap = make_snapshot(4, masses=(10, 3))
    for line in snap.lines.values():
        message = received(messages.serialized_tensions(line.tensions), Float64MultiArray)
        (dim,) = message.layout.dim
        assert (dim.label, dim.size, dim.stride) == ('segment', line.tensions.size,
                                                     line.tensions.size)
        assert message.layout.data_offset == 0
        assert message.data.tolist() == line.tensions.tolist()    # index 0 at the buoy
        assert min(message.data) < 0.0 and 0.0 in message.data   # slack passed as it is


@pytest.mark.parametrize('moved', [(), ('a2',), ('a1', 'a3')])
def test_markers_show_the_buoy_the_lines_and_the_moved_end_points(moved):
    from visualization_msgs.msg import Marker
    from visualization_msgs.msg import MarkerArray

    snap = make_snapshot(5)
    message = received(messages.serialized_state_markers(snap, header(snap.t), SPHERE,
                                                         REFERENCE, moved), MarkerArray)
    for marker in message.markers:
        assert marker.header.frame_id == WORLD
        assert seconds(marker.header.stamp) == pytest.approx(snap.t, abs=1e-9)
    markers = {(m.ns, m.id): m for m in message.markers}
    assert len(markers) == 1 + len(snap.lines) + len(moved)
    buoy = markers[('buoy', 0)]
    assert xyz(buoy.pose.position) == snap.position.tolist()
    assert xyz(buoy.scale) == [2.0 * RADIUS] * 3
    for index, (name, line) in enumerate(snap.lines.items()):
        strip = markers[(f'lines/{name}', 0)]
        assert strip.type == Marker.LINE_STRIP
        assert [xyz(p) for p in strip.points] == line.nodes.tolist()
        vertex = messages.vertex_tensions(line.tensions)
        colors = np.array([[c.r, c.g, c.b, c.a] for c in strip.colors])
        assert colors.shape == (line.nodes.shape[0], 4)
        np.testing.assert_array_equal(
            colors, messages.tension_rgba(vertex, REFERENCE).astype(np.float32))
        assert np.any(vertex <= 0.0)
        assert np.all(colors[vertex <= 0.0] == np.float32(messages.SLACK_COLOR))
        end = markers.get(('end_points', index))
        assert (end is not None) == (name in moved)
        if end is not None:
            assert xyz(end.pose.position) == line.nodes[-1].tolist()


def test_colours_run_blue_to_red_up_to_the_reference_and_grey_when_slack():
    rgba = messages.tension_rgba([0.0, -1.0, 0.5 * REFERENCE, REFERENCE, 3.0 * REFERENCE],
                                 REFERENCE)
    np.testing.assert_array_equal(rgba, [messages.SLACK_COLOR, messages.SLACK_COLOR,
                                         [0.5, 0.2, 0.5, 1.0], [1.0, 0.2, 0.0, 1.0],
                                         [1.0, 0.2, 0.0, 1.0]])
    share = 1e-3 / REFERENCE
    colors = messages.tension_colors([1e-3, REFERENCE], REFERENCE)
    assert [(c.r, c.g, c.b, c.a) for c in colors] == [(share, 0.2, 1.0 - share, 1.0),
                                                      (1.0, 0.2, 0.0, 1.0)]


def test_vertex_tensions_average_the_segments_meeting_there():
    np.testing.assert_array_equal(messages.vertex_tensions([10.0, 20.0, -4.0]),
                                  [10.0, 15.0, 8.0, -4.0])


def test_vertex_colours_of_all_lines_at_once_are_those_of_each_line():
    lines = [np.array([10.0, 20.0, -4.0]), np.array([300.0]), np.array([0.0, 5.0, 6.0, 1e4])]
    colours = markers.vertex_rgba(lines, REFERENCE)
    assert len(colours) == len(lines)
    for tensions, rgba in zip(lines, colours):
        np.testing.assert_array_equal(
            rgba, messages.tension_rgba(messages.vertex_tensions(tensions), REFERENCE))


DISCUS = markers.BuoyShape(markers.CYLINDER, (3.0, 3.0, 2.0), (0.1, -0.2, 0.4))


def test_a_cylinder_buoy_is_drawn_as_its_hull():
    """The marker of a cylinder: its diameter and height, centred off G by the offset."""
    from visualization_msgs.msg import Marker
    from visualization_msgs.msg import MarkerArray

    snap = make_snapshot(3)
    message = received(messages.serialized_state_markers(snap, header(snap.t), DISCUS,
                                                         REFERENCE, ()), MarkerArray)
    buoy = next(m for m in message.markers if m.ns == 'buoy')
    assert buoy.type == Marker.CYLINDER and xyz(buoy.scale) == [3.0, 3.0, 2.0]
    x, y, z, w = snap.orientation
    c = Rotation.from_quat([x, y, z, w]).as_matrix()
    np.testing.assert_allclose(xyz(buoy.pose.position),
                               snap.position + c @ np.array(DISCUS.offset), atol=1e-12)


@pytest.mark.parametrize('seed', range(4))
def test_serialized_messages_are_the_builders_messages(seed):
    snap = make_snapshot(seed, masses=(10, 2 + seed, 10), t=1e9 + 0.02 * seed)
    h = header(snap.t)
    moved = list(snap.lines)[:seed % 3]
    pairs = [
        (messages.serialized_pose_stamped(snap, h), messages.pose_stamped(snap, h)),
        (messages.serialized_odometry(snap, h, BUOY), messages.odometry(snap, h, BUOY)),
        (messages.serialized_wrench(snap.mooring_force, snap.mooring_moment, h),
         messages.wrench(snap.mooring_force, snap.mooring_moment, h)),
        (messages.serialized_state_markers(snap, h, SPHERE, REFERENCE, moved),
         messages.state_markers(snap, h, SPHERE, REFERENCE, moved)),
        (messages.serialized_state_markers(snap, h, DISCUS, REFERENCE, moved),
         messages.state_markers(snap, h, DISCUS, REFERENCE, moved)),
    ]
    for line in snap.lines.values():
        pairs += [(messages.serialized_node_poses(line.nodes, h),
                   messages.node_poses(line.nodes, h)),
                  (messages.serialized_tensions(line.tensions),
                   messages.tensions(line.tensions))]
    for serialized, message in pairs:
        assert templates.same_message(serialized, message), type(message).__name__


def test_a_template_is_not_changed_by_filling_it():
    from geometry_msgs.msg import PoseArray

    first, second = make_snapshot(6, masses=(5,), t=1.0), make_snapshot(7, masses=(5,), t=2.0)
    nodes_1, nodes_2 = first.lines['a1'].nodes, second.lines['a1'].nodes
    one = messages.serialized_node_poses(nodes_1, header(first.t))
    two = messages.serialized_node_poses(nodes_2, header(second.t))
    again = received(messages.serialized_node_poses(nodes_1, header(first.t)), PoseArray)
    assert received(one, PoseArray) == again != received(two, PoseArray)
    assert again.header.stamp.sec == 1


def test_templates_follow_frames_and_sizes():
    from geometry_msgs.msg import PoseArray

    snap = make_snapshot(8, masses=(1, 30))
    for frame in ('world', 'a_much_longer_frame_name'):      # moves every later offset
        for line in snap.lines.values():
            message = received(messages.serialized_node_poses(line.nodes, header(3.0, frame)),
                               PoseArray)
            assert message.header.frame_id == frame
            assert [xyz(pose.position) for pose in message.poses] == line.nodes.tolist()


def test_fill_refuses_an_array_of_another_shape():
    template = messages.node_poses_template(WORLD, 4)
    with pytest.raises(ValueError, match='shape'):
        template.fill(header(1.0), np.zeros((5, 7)))
    with pytest.raises(ValueError, match='arrays expected'):
        template.fill(header(1.0))


def test_locate_refuses_a_block_that_is_not_where_it_is_put():
    from geometry_msgs.msg import PoseStamped

    def nowhere(message, values):
        """Put the values nowhere: the block cannot be found."""

    def more_than_the_block(message, values):
        """Put the values, and change another field too: the block does not map to it."""
        templates.put(message.pose.position, messages.POINT_FIELDS, values.tolist())
        message.pose.orientation.w = 0.5

    def make(h):
        return PoseStamped(header=h)

    template = messages.locate(make, WORLD, 1, [(lambda m, v: templates.put(
        m.pose.position, messages.POINT_FIELDS, v.tolist()), (3,), np.dtype(np.float64))])
    assert len(template.stamps) == 1 and len(template.blocks) == 1
    with pytest.raises(messages.LayoutError, match='found 0 times'):
        messages.locate(make, WORLD, 1, [(nowhere, (3,), np.dtype(np.float64))])
    with pytest.raises(messages.LayoutError, match='stamps found'):
        messages.locate(make, WORLD, 2, [])
    with pytest.raises(messages.LayoutError, match='not the message'):
        messages.locate(make, WORLD, 1, [(more_than_the_block, (3,), np.dtype(np.float64))])


def test_an_unmapped_layout_publishes_message_objects(monkeypatch):
    from geometry_msgs.msg import PoseStamped

    def refuse(*args):
        raise messages.LayoutError('test')

    monkeypatch.setattr(messages, 'locate', refuse)
    messages.pose_stamped_template.cache_clear()
    try:
        snap = make_snapshot(9)
        with pytest.warns(RuntimeWarning, match='could not be mapped'):
            message = messages.serialized_pose_stamped(snap, header(snap.t))
        assert isinstance(message, PoseStamped)
        assert message == messages.pose_stamped(snap, header(snap.t))
    finally:
        messages.pose_stamped_template.cache_clear()


def test_a_subscriber_receives_the_published_bytes():
    from geometry_msgs.msg import PoseArray
    from rclpy.executors import SingleThreadedExecutor

    snap = make_snapshot(10)
    line = snap.lines['a3']
    with ros_context() as node:
        got = []
        publisher = node.create_publisher(PoseArray, 'test_messages/nodes', 10)
        node.create_subscription(PoseArray, 'test_messages/nodes', got.append, 10)
        executor = SingleThreadedExecutor(context=node.context)
        executor.add_node(node)
        try:
            for _ in range(100):
                publisher.publish(messages.serialized_node_poses(line.nodes, header(snap.t)))
                executor.spin_once(timeout_sec=0.05)
                if got:
                    break
        finally:
            executor.shutdown()
    assert got, 'nothing received'
    assert [xyz(pose.position) for pose in got[0].poses] == line.nodes.tolist()
    assert seconds(got[0].header.stamp) == pytest.approx(snap.t, abs=1e-9)
