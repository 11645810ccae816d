"""
Every topic the node publishes, declared once (docs/interface.md, "Published topics").

:data:`TOPICS` lists them: name (relative ones are in the node's namespace; ``{line}``
stands for each line's name), message type, QoS, rate, and the function from a state to
the message's fields as plain values (:mod:`buoy_mooring_ros.interface.fields`).  The
node creates its publishers from this list and renders the fields with rclpy
(:mod:`buoy_mooring_ros.ros.render`; the state topics of a tick go out through
serialization templates of those messages, :mod:`buoy_mooring_ros.ros.messages`); the
offline bag renders the same fields with rosbags (:mod:`buoy_mooring_ros.offline.bag`).
test/test_renderings.py holds both renderings equal, field by field, for every topic.
Adding a topic or a field is one edit here (or in fields.py, markers.py) and its test.

The rate says what ``fields`` takes:

* :data:`TICK`: every publish tick, ``fields(tick, line)`` of a :class:`Tick` (``line``
  the line's name for per-line topics, else None);
* :data:`FIXED`: at start-up and when the fixed things change (an end point starts to
  move, a reset), ``fields(fixed)`` of a :class:`Fixed`;
* :data:`EVENT`: when there is something to say; ``fields`` takes that topic's own
  arguments (see each).
"""

from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterable, Optional, Tuple

import numpy as np

from buoy_mooring_ros.interface import fields
from buoy_mooring_ros.interface import markers
from buoy_mooring_ros.model.outputs import Snapshot

RELIABLE, BEST_EFFORT = 'reliable', 'best_effort'
VOLATILE, TRANSIENT_LOCAL = 'volatile', 'transient_local'
TICK, FIXED, EVENT = 'tick', 'fixed', 'event'


@dataclass(frozen=True)
class Qos:
    """A publisher's QoS: ``reliability``, ``durability``, history keep last ``depth``."""

    reliability: str
    durability: str
    depth: int


STATE_QOS = Qos(RELIABLE, VOLATILE, 10)
"""State topics, /clock and /diagnostics: what ``ros2 topic echo`` takes by default."""

FIXED_QOS = Qos(RELIABLE, TRANSIENT_LOCAL, 1)
"""Fixed markers and ``/tf_static``: latched for late subscribers."""

TF_QOS = Qos(RELIABLE, VOLATILE, 100)
"""``/tf``: tf2_ros' TransformBroadcaster's QoS."""

EVENTS_DEPTH = 10000
"""History depth (messages) of ``mooring_events``: the node's publisher (reliable,
transient local, keep last) and the offered QoS of the offline bag.  One tick publishes at
most 1 + (ticks in a snap window) messages: one for the tick's own time (starts, ends,
snaps peaking at it) and one per earlier peak time of the windows it closes, which lie
within ``events.snap_window`` (<= 1 s) before it.  As fast as possible the node publishes
thousands a wall second where lines chatter (§11 after a1's break), before a subscriber
started beside it has matched: 1000 held about 0.6 s of that, and such a subscriber got
none of the first events (test_node_parting); 10000 holds several seconds.  A subscriber
that falls behind by up to 10000 messages (§11 publishes about 11 a simulated second
before the break) loses none."""

EVENTS_QOS = Qos(RELIABLE, TRANSIENT_LOCAL, EVENTS_DEPTH)
"""``mooring_events``: keep last :data:`EVENTS_DEPTH`, transient local (a late
transient-local subscriber gets the history)."""


@dataclass(frozen=True)
class Tick:
    """What the topics of one publish tick are made of."""

    snap: Snapshot
    header: fields.Fields          # the tick's stamp, world frame (fields.header)
    buoy_frame: str
    buoy_shape: markers.BuoyShape  # the buoy's marker
    tension_reference: float       # N, the red end of the colour scale
    moved: Tuple[str, ...]         # lines whose end point follows lines/<line>/end_point
    lengths: Dict[str, float]      # unstretched length out (m) of each line


@dataclass(frozen=True)
class Fixed:
    """What the topics of the fixed things are made of."""

    header: fields.Fields
    anchors: Dict[str, np.ndarray]  # end points at rest (3,) m, per line
    depth: float                    # m, of the water
    extent: float                   # m, half-width of the seabed and surface patches
    delete_first: bool              # start with DELETEALL (an end point moved, a reset)


@dataclass(frozen=True)
class Topic:
    """One published topic; see the module docstring."""

    key: str
    name: str
    type: str  # noqa: A003 (the ROS name of the field)
    qos: Qos
    rate: str
    fields: Callable[..., Any]
    setting: Optional[str] = None
    """The node's boolean parameter that switches the topic on (none: always on)."""
    overridable: bool = True
    """The node honours ``qos_overrides.<topic>.publisher.*`` for it."""

    @property
    def per_line(self) -> bool:
        """Return whether there is one such topic per line."""
        return '{line}' in self.name

    def names(self, lines: Iterable[str]) -> Tuple[str, ...]:
        """Return the topic's names for lines ``lines`` (one name unless per line)."""
        return tuple(self.name.format(line=line) for line in lines) if self.per_line \
            else (self.name,)


def _line(tick: Tick, line: str) -> Any:
    return tick.snap.lines[line]


TOPICS: Tuple[Topic, ...] = (
    Topic('pose', 'buoy/pose', 'geometry_msgs/msg/PoseStamped', STATE_QOS, TICK,
          lambda tick, line: fields.pose_stamped(tick.snap, tick.header)),
    Topic('odom', 'buoy/odom', 'nav_msgs/msg/Odometry', STATE_QOS, TICK,
          lambda tick, line: fields.odometry(tick.snap, tick.header, tick.buoy_frame)),
    Topic('mooring_wrench', 'buoy/mooring_wrench', 'geometry_msgs/msg/WrenchStamped',
          STATE_QOS, TICK, lambda tick, line: fields.wrench_stamped(
              tick.snap.mooring_force, tick.snap.mooring_moment, tick.header)),
    Topic('nodes', 'lines/{line}/nodes', 'geometry_msgs/msg/PoseArray', STATE_QOS, TICK,
          lambda tick, line: fields.node_poses(_line(tick, line).nodes, tick.header)),
    Topic('tensions', 'lines/{line}/tensions', 'std_msgs/msg/Float64MultiArray', STATE_QOS,
          TICK, lambda tick, line: fields.tensions(_line(tick, line).tensions)),
    Topic('fairlead_force', 'lines/{line}/fairlead_force', 'geometry_msgs/msg/WrenchStamped',
          STATE_QOS, TICK, lambda tick, line: fields.wrench_stamped(
              _line(tick, line).fairlead_force, np.zeros(3), tick.header)),
    Topic('markers', 'markers', 'visualization_msgs/msg/MarkerArray', STATE_QOS, TICK,
          lambda tick, line: markers.state_markers(tick.snap, tick.header, tick.buoy_shape,
                                                   tick.tension_reference, tick.moved)),
    Topic('clock', '/clock', 'rosgraph_msgs/msg/Clock', STATE_QOS, TICK,
          lambda tick, line: fields.clock(tick.header), setting='publish_clock'),
    Topic('tf', '/tf', 'tf2_msgs/msg/TFMessage', TF_QOS, TICK,
          lambda tick, line: fields.tf_buoy(tick.snap, tick.header, tick.buoy_frame),
          setting='publish_tf', overridable=False),
    Topic('length', 'lines/{line}/length', 'std_msgs/msg/Float64', STATE_QOS, TICK,
          lambda tick, line: fields.length(tick.lengths[line]), overridable=False),
    Topic('fixed_markers', 'markers/fixed', 'visualization_msgs/msg/MarkerArray', FIXED_QOS,
          FIXED, lambda fixed: markers.fixed_markers(fixed.header, fixed.anchors, fixed.depth,
                                                     fixed.extent, fixed.delete_first)),
    Topic('tf_static', '/tf_static', 'tf2_msgs/msg/TFMessage', FIXED_QOS, FIXED,
          lambda fixed: fields.tf_end_points(fixed.header, fixed.anchors),
          setting='publish_tf_static', overridable=False),
    Topic('diagnostics', '/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', STATE_QOS,
          EVENT, fields.diagnostics),
    Topic('mooring_events', 'mooring_events', 'diagnostic_msgs/msg/DiagnosticArray',
          EVENTS_QOS, EVENT, fields.events),
)
"""Every published topic.  ``diagnostics``: ``fields(header, name, level, message,
values)`` (:func:`~buoy_mooring_ros.interface.fields.diagnostics`), about once a
second; ``mooring_events``: ``fields(events, header_of)``, a list of messages
(:func:`~buoy_mooring_ros.interface.fields.events`)."""

BY_KEY: Dict[str, Topic] = {topic.key: topic for topic in TOPICS}
"""The topics by their key."""


def switched_on(topic: Topic, settings: Any) -> bool:
    """Return whether ``topic`` is published with ``settings`` (booleans by parameter name)."""
    return topic.setting is None or bool(getattr(settings, topic.setting))
