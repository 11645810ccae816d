"""
The one declaration of the published topics, rendered by the node and by the bag: equal.

For every topic of :data:`buoy_mooring_ros.interface.topics.TOPICS`, the fields of one
made-up state become an rclpy message (the node's :func:`~buoy_mooring_ros.ros.render.
to_message`) and a rosbags message (the offline bag's
:func:`~buoy_mooring_ros.offline.bag.to_message`); both must hold the same values field
by field, as objects and on the wire (each serialized by its own library, read back by
rosbags).  Where the node sends serialization templates instead of message objects (the
state topics of a tick), the template's bytes must be rclpy's serialization of the
declared message.  A topic added to the declaration is checked here without an edit.
"""

import dataclasses

import numpy as np
import pytest

from buoy_mooring_ros.interface import fields
from buoy_mooring_ros.interface import markers
from buoy_mooring_ros.interface import topics
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.events import Event

pytestmark = pytest.mark.node

pytest.importorskip('rosbags', reason='the bag writer needs rosbags (requirements)')

WORLD, BUOY = 'world', 'buoy'
RADIUS = 0.75           # m
SHAPE = markers.BuoyShape(markers.CYLINDER, (2.0 * RADIUS, 2.0 * RADIUS, 1.0),
                          (0.0, 0.1, 0.3))   # a cylinder off G: the pose rotated offset
REFERENCE = 1500.0      # N, the colour scale's top
LINES = {'a1': 6, 'a2': 3}
"""Made-up lines: name -> masses."""


def snapshot(seed: int, t: float) -> outputs.Snapshot:
    """Return a made-up Snapshot at ``t`` (s) of :data:`LINES`, slack segments included."""
    rng = np.random.default_rng(seed)
    lines = {}
    for name, n in LINES.items():
        tensions = rng.uniform(-100.0, 2.0 * REFERENCE, size=n + 1)
        tensions[1] = 0.0
        lines[name] = outputs.LineOutput(rng.normal(scale=10.0, size=(n + 2, 3)), tensions,
                                         rng.normal(size=3), rng.normal(size=3))
    q = rng.normal(size=4)
    v = rng.normal(size=(8, 3))
    return outputs.Snapshot(t=t, position=v[0], orientation=q / np.linalg.norm(q),
                            velocity=v[1], angular_velocity=v[2], angular_velocity_body=v[3],
                            velocity_body=v[4], angles=v[5], lines=lines, mooring_force=v[6],
                            mooring_moment=v[7], slack_segments=2)


def declared(topic: topics.Topic, seed: int):
    """Return [(label, plain fields)] of ``topic`` for made-up states of ``seed``."""
    snap = snapshot(seed, 1e9 + 0.37 * seed)
    header = fields.header(snap.t, WORLD)
    if topic.rate == topics.TICK:
        tick = topics.Tick(snap, header, BUOY, SHAPE, REFERENCE, tuple(LINES)[:seed % 3],
                           {name: 10.0 + k + 0.1 * seed for k, name in enumerate(LINES)})
        return [(line, topic.fields(tick, line))
                for line in (LINES if topic.per_line else [None])]
    if topic.rate == topics.FIXED:
        anchors = {name: line.nodes[-1] for name, line in snap.lines.items()}
        return [(first, topic.fields(topics.Fixed(header, anchors, 20.0, 31.5, first)))
                for first in (False, True)]
    if topic.key == 'diagnostics':
        return [(None, topic.fields(header, '/buoy_mooring: simulation', seed % 3, 'running',
                                    {'state': 'running', 'slack segments': '2'}))]
    assert topic.key == 'mooring_events', f'{topic.key}: a rate without a test'
    found = [Event(snap.t, 'a1', 1, 'slack_start', 0.0),
             Event(snap.t - 0.2, 'a2', 0, 'snap', 1234.5),
             Event(snap.t, 'a2', 2, 'slack_end', 3.25)]
    return [(index, message) for index, message in enumerate(
        topic.fields(found, lambda t: fields.header(t, WORLD)))]


def rclpy_tree(message):
    """Return an rclpy message as plain values (bytes fields as ints)."""
    if hasattr(message, 'get_fields_and_field_types'):
        return {name: rclpy_tree(getattr(message, name))
                for name in message.get_fields_and_field_types()}
    if isinstance(message, bytes):
        return message[0]
    if isinstance(message, (list, tuple, np.ndarray)) or type(message).__name__ == 'array':
        return [rclpy_tree(item) for item in message]
    return message.item() if isinstance(message, np.generic) else message


def rosbags_tree(message, store):
    """Return a rosbags message (of type store ``store``) as plain values, constants left out."""
    if dataclasses.is_dataclass(message):
        _, definitions = store.fielddefs[message.__msgtype__]
        return {name: rosbags_tree(getattr(message, name), store) for name, _ in definitions}
    if isinstance(message, (list, tuple, np.ndarray)):
        return [rosbags_tree(item, store) for item in message]
    return message.item() if isinstance(message, np.generic) else message


def renderable(topic: topics.Topic, values):
    """
    Return (type name, fields) that both libraries can render.

    tf2_msgs has no wheel (the venv): there a TFMessage is compared transform by
    transform, as geometry_msgs/msg/TransformStamped, its only field's type.
    """
    from buoy_mooring_ros.ros import render

    if render.message_class(topic.type) is None:
        assert topic.type == 'tf2_msgs/msg/TFMessage', topic.type
        return [('geometry_msgs/msg/TransformStamped', item) for item in values['transforms']]
    return [(topic.type, values)]


@pytest.mark.parametrize('seed', range(3))
@pytest.mark.parametrize('topic', topics.TOPICS, ids=lambda topic: topic.key)
def test_the_node_and_the_bag_render_every_topic_alike(topic, seed):
    from rclpy.serialization import serialize_message
    from rosbags.typesys import get_typestore
    from rosbags.typesys import Stores

    from buoy_mooring_ros.offline import bag
    from buoy_mooring_ros.ros import render

    store = get_typestore(Stores.ROS2_JAZZY)
    for label, values in declared(topic, seed):
        for kind, part in renderable(topic, values):
            node = render.to_message(kind, part)
            recorded = bag.to_message(store, kind, part)
            assert rclpy_tree(node) == rosbags_tree(recorded, store), (topic.key, label)
            # On the wire (float32 colours rounded): rclpy's bytes read by rosbags.
            wire = store.deserialize_cdr(serialize_message(node), kind)
            again = store.deserialize_cdr(store.serialize_cdr(recorded, kind), kind)
            assert rosbags_tree(wire, store) == rosbags_tree(again, store), (topic.key, label)


def serialized(key: str, snap: outputs.Snapshot, header, moved, line):
    """Return what the node publishes for the templated topic ``key`` (ros/publishing.py)."""
    from buoy_mooring_ros.ros import messages

    one = snap.lines.get(line)
    return {
        'pose': lambda: messages.serialized_pose_stamped(snap, header),
        'odom': lambda: messages.serialized_odometry(snap, header, BUOY),
        'mooring_wrench': lambda: messages.serialized_wrench(
            snap.mooring_force, snap.mooring_moment, header),
        'nodes': lambda: messages.serialized_node_poses(one.nodes, header),
        'tensions': lambda: messages.serialized_tensions(one.tensions),
        'fairlead_force': lambda: messages.serialized_wrench(one.fairlead_force, np.zeros(3),
                                                             header),
        'markers': lambda: messages.serialized_state_markers(snap, header, SHAPE,
                                                             REFERENCE, moved),
    }[key]()


TEMPLATED = ('pose', 'odom', 'mooring_wrench', 'nodes', 'tensions', 'fairlead_force', 'markers')
"""The topics that StatePublisher.state sends as serialization templates."""


@pytest.mark.parametrize('seed', range(3))
@pytest.mark.parametrize('key', TEMPLATED)
def test_the_templates_are_the_declared_messages(key, seed):
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Header

    from buoy_mooring_ros.ros import messages
    from buoy_mooring_ros.ros import render
    from buoy_mooring_ros.ros import templates

    topic = topics.BY_KEY[key]
    snap = snapshot(seed, 1e9 + 0.37 * seed)
    header = Header(stamp=messages.stamp(snap.t), frame_id=WORLD)
    moved = tuple(LINES)[:seed % 3]
    tick = topics.Tick(snap, render.plain_header(header), BUOY, SHAPE, REFERENCE, moved, {})
    for line in (LINES if topic.per_line else [None]):
        sent = serialized(key, snap, header, moved, line)
        expected = render.to_message(topic.type, topic.fields(tick, line))
        assert isinstance(sent, bytes), key
        assert len(sent) == len(serialize_message(expected)), key
        assert templates.same_message(sent, expected), (key, line)


def test_the_colour_scale_is_twice_the_largest_tension_and_at_least_1_n():
    """The scale that the node and the bag take from their first state (markers.py)."""
    snap = snapshot(5, 0.0)
    largest = max(float(np.max(line.tensions)) for line in snap.lines.values())
    assert markers.tension_reference(snap) == 2.0 * largest
    calm = dataclasses.replace(snap, lines={name: dataclasses.replace(
        line, tensions=np.zeros_like(line.tensions)) for name, line in snap.lines.items()})
    assert markers.tension_reference(calm) == 1.0   # N: the floor of the scale
