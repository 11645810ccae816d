"""
The node's publishing without a node (buoy_mooring_ros.ros.publishing): snapshot to messages.

:class:`StatePublisher` publishes into stand-in publishers that keep what they get; the
serialized messages are deserialized here and compared with the snapshot of a real
model (§10.2: three lines, at its start state), with one stamp for the whole tick.
"""
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import markers
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.ros.publishing import Publishers
from buoy_mooring_ros.ros.publishing import StatePublisher

pytestmark = pytest.mark.node

CONFIG = Path(__file__).resolve().parents[1] / 'config'
WALL_START = 1.7e9      # s since the epoch
STATUS = '/buoy_mooring: simulation'


class FakePublisher:
    """Keeps every message published, deserialized when it came as bytes."""

    def __init__(self, kind):
        self.kind, self.messages = kind, []

    def publish(self, message):
        from rclpy.serialization import deserialize_message

        if isinstance(message, bytes):
            message = deserialize_message(message, self.kind)
        assert isinstance(message, self.kind), type(message)
        self.messages.append(message)


def fake_publishers(lines, clock):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseArray
    from geometry_msgs.msg import PoseStamped
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64MultiArray
    from visualization_msgs.msg import MarkerArray

    return Publishers(
        pose=FakePublisher(PoseStamped), odom=FakePublisher(Odometry),
        mooring_wrench=FakePublisher(WrenchStamped),
        lines=[(FakePublisher(PoseArray), FakePublisher(Float64MultiArray),
                FakePublisher(WrenchStamped)) for _ in lines],
        markers=FakePublisher(MarkerArray), fixed_markers=FakePublisher(MarkerArray),
        diagnostics=FakePublisher(DiagnosticArray),
        clock=FakePublisher(Clock) if clock else None)


@pytest.fixture(scope='module')
def case():
    """Return (system, snapshot at t = 2.5 s) of §10.2's start state."""
    system = parameter_files.load_system(CONFIG / 'paper_10_2_three_lines.yaml')
    model = assembly.MooringModel(system)
    return system, outputs.snapshot(model, 2.5, model.initial_state())


def make_publisher(system, clock=False):
    publishers = fake_publishers(system.lines, clock)
    return StatePublisher(publishers, 'world', 'buoy', markers.buoy_shape(system.buoy), clock,
                          WALL_START, STATUS), publishers


def seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


def xyz(v):
    return [v.x, v.y, v.z]


def test_one_tick_publishes_every_state_topic_once_with_one_stamp(case):
    system, snap = case
    publisher, topics = make_publisher(system, clock=True)
    publisher.state(snap, ())
    singles = [topics.pose, topics.odom, topics.mooring_wrench, topics.markers, topics.clock]
    singles += [p for line in topics.lines for p in line]
    assert all(len(p.messages) == 1 for p in singles)
    assert topics.fixed_markers.messages == [] and topics.diagnostics.messages == []
    stamps = {seconds(p.messages[0].header.stamp) for p in singles
              if hasattr(p.messages[0], 'header')}
    stamps |= {seconds(m.header.stamp) for m in topics.markers.messages[0].markers}
    stamps.add(seconds(topics.clock.messages[0].clock))
    assert stamps == {2.5}       # with /clock: the simulated time


def test_the_messages_hold_the_snapshot(case):
    system, snap = case
    publisher, topics = make_publisher(system)
    publisher.state(snap, ())
    pose = topics.pose.messages[0]
    assert pose.header.frame_id == 'world'
    assert xyz(pose.pose.position) == snap.position.tolist()
    odom = topics.odom.messages[0]
    assert odom.child_frame_id == 'buoy'
    assert xyz(odom.twist.twist.linear) == snap.velocity_body.tolist()
    assert xyz(topics.mooring_wrench.messages[0].wrench.force) == snap.mooring_force.tolist()
    for (nodes, tensions, fairlead), line in zip(topics.lines, snap.lines.values()):
        assert [xyz(p.position) for p in nodes.messages[0].poses] == line.nodes.tolist()
        assert list(tensions.messages[0].data) == line.tensions.tolist()
        assert xyz(fairlead.messages[0].wrench.force) == line.fairlead_force.tolist()
        assert xyz(fairlead.messages[0].wrench.torque) == [0.0, 0.0, 0.0]


def test_without_clock_stamps_are_the_wall_start_plus_simulated_time(case):
    system, snap = case
    publisher, topics = make_publisher(system, clock=False)
    publisher.state(snap, ())
    assert topics.clock is None
    assert seconds(topics.pose.messages[0].header.stamp) == pytest.approx(WALL_START + 2.5)


def test_start_sets_the_colour_scale_and_latches_the_fixed_markers_first(case):
    from visualization_msgs.msg import Marker

    system, snap = case
    publisher, topics = make_publisher(system)
    publisher.start(snap, system)
    largest = max(float(np.max(line.tensions)) for line in snap.lines.values())
    assert publisher.tension_reference == max(1.0, 2.0 * largest)
    (fixed,) = topics.fixed_markers.messages
    assert fixed.markers[0].action != Marker.DELETEALL
    anchors = [m.text for m in fixed.markers if m.ns == 'anchors']
    assert anchors == [line.name for line in system.lines]
    assert len(topics.pose.messages) == 1


def test_a_moving_end_point_leaves_the_anchors_and_gets_its_own_marker(case):
    from visualization_msgs.msg import Marker

    system, snap = case
    publisher, topics = make_publisher(system)
    moved = [system.lines[1].name]
    publisher.fixed_markers(system, moved, snap.t, delete_first=True)
    publisher.state(snap, moved)
    (fixed,) = topics.fixed_markers.messages
    assert fixed.markers[0].action == Marker.DELETEALL
    anchors = [m.text for m in fixed.markers if m.ns == 'anchors']
    assert anchors == [line.name for line in system.lines if line.name not in moved]
    ends = [m for m in topics.markers.messages[0].markers if m.ns == 'end_points']
    assert [m.id for m in ends] == [1]
    assert xyz(ends[0].pose.position) == snap.lines[moved[0]].nodes[-1].tolist()


def test_clearing_deletes_all_markers_on_both_publishers(case):
    from visualization_msgs.msg import Marker

    system, snap = case
    publisher, topics = make_publisher(system)
    publisher.clear_markers(system, snap.t)
    assert [m.action for m in topics.markers.messages[0].markers] == [Marker.DELETEALL]
    assert topics.fixed_markers.messages[0].markers[0].action == Marker.DELETEALL
    assert len(topics.fixed_markers.messages[0].markers) > 1


def test_diagnostics_carry_the_level_name_and_values(case):
    from diagnostic_msgs.msg import DiagnosticStatus

    system, snap = case
    publisher, topics = make_publisher(system)
    publisher.diagnostics(snap.t, 1, 'falling behind', {'state': 'running'})
    (status,) = topics.diagnostics.messages[0].status
    assert status.level == DiagnosticStatus.WARN
    assert (status.name, status.message) == (STATUS, 'falling behind')
    assert [(v.key, v.value) for v in status.values] == [('state', 'running')]
