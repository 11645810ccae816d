"""
From snapshots to messages: what the node publishes, with one stamp per tick.

docs/interface.md, "Published topics".  :class:`StatePublisher` turns a
:class:`~buoy_mooring_ros.model.outputs.Snapshot` into the state topics of a tick (the
serialized_* functions of :mod:`buoy_mooring_ros.ros.messages`), all with one header;
keeps the markers' bookkeeping (the tension colour scale, fixed markers published again
with ``DELETEALL`` when an end point starts to move or on a reset); stamps (the simulated
time on ``/clock``, else the wall time at the start plus the simulated time); the TF
frames where tf2_msgs is installed; and sends the diagnostic status that
:class:`~buoy_mooring_ros.ros.reporting.Reporter` makes.  The messages are those of the
declared topics (:mod:`buoy_mooring_ros.interface.topics`): the state topics through
the serialization templates of :mod:`buoy_mooring_ros.ros.messages`, the others rendered
with :func:`buoy_mooring_ros.ros.render.to_message`.

It only calls ``publish(message)`` on the objects of :class:`Publishers` (rclpy
publishers in the node, recording fakes in the unit tests), from the simulation thread
only.  Units SI, world frame.
"""

from dataclasses import dataclass
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple

import numpy as np
from std_msgs.msg import Header

from buoy_mooring_ros.interface import markers
from buoy_mooring_ros.interface import topics
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.system import SystemConfig
from buoy_mooring_ros.ros import messages
from buoy_mooring_ros.ros.render import plain_header
from buoy_mooring_ros.ros.render import to_message


@dataclass(frozen=True)
class Publishers:
    """Where each topic goes: objects with ``publish(message)``."""

    pose: Any
    odom: Any
    mooring_wrench: Any
    lines: Sequence[Tuple[Any, Any, Any]]
    """Per line, in the order of the parameter ``lines``: (nodes, tensions, fairlead_force)."""
    markers: Any
    """Moving markers (volatile)."""
    fixed_markers: Any
    """Fixed markers (transient local)."""
    diagnostics: Any
    clock: Optional[Any] = None
    """``/clock``, with ``publish_clock`` only."""
    tf: Optional[Any] = None
    """``/tf`` (world -> buoy), with ``publish_tf`` where tf2_msgs is installed."""
    tf_static: Optional[Any] = None
    """``/tf_static`` (the end points at rest), with ``publish_tf_static`` likewise."""


class StatePublisher:
    """
    Publishing of the node's state; see the module docstring.

    Parameters
    ----------
    publishers : Publishers
        The topics.
    world_frame, buoy_frame : str
        Frame ids of the headers and of the odometry's child frame.
    buoy_shape : BuoyShape
        The buoy's marker (:func:`buoy_mooring_ros.interface.markers.buoy_shape`).
    publish_clock : bool
        Stamps are the simulated time (and go on ``/clock``); else ``wall_start`` + it.
    wall_start : float
        Wall-clock time (s since the epoch) at simulated time 0.
    status_name : str
        Name of the diagnostic status (``<node's full name>: simulation``).

    """

    def __init__(self, publishers: Publishers, world_frame: str, buoy_frame: str,
                 buoy_shape: markers.BuoyShape, publish_clock: bool, wall_start: float,
                 status_name: str) -> None:
        self.publishers = publishers
        self.world_frame, self.buoy_frame = world_frame, buoy_frame
        self.buoy_shape = buoy_shape
        self.publish_clock = publish_clock
        self.wall_start = float(wall_start)
        self.status_name = status_name
        self.tension_reference = 1.0
        """Tension (N) at the red end of the colour scale: twice the largest at start-up."""

    def stamp_seconds(self, t: float) -> float:
        """Return the stamp (s) of simulated time ``t`` (s)."""
        return t if self.publish_clock else self.wall_start + t

    def header(self, t: float) -> Header:
        """Return the header of the messages of simulated time ``t`` (s)."""
        return Header(stamp=messages.stamp(self.stamp_seconds(t)), frame_id=self.world_frame)

    def start(self, snap: outputs.Snapshot, system: SystemConfig) -> None:
        """Set the colour scale from the first state ``snap``; publish the fixed markers and it."""
        self.tension_reference = markers.tension_reference(snap)
        self.fixed_markers(system, (), snap.t, delete_first=False)
        self.state(snap, ())

    def state(self, snap: outputs.Snapshot, moved: Iterable[str]) -> None:
        """Publish one consistent state: every state topic with one stamp."""
        header = self.header(snap.t)
        publishers = self.publishers
        publishers.pose.publish(messages.serialized_pose_stamped(snap, header))
        publishers.odom.publish(messages.serialized_odometry(snap, header, self.buoy_frame))
        publishers.mooring_wrench.publish(messages.serialized_wrench(
            snap.mooring_force, snap.mooring_moment, header))
        for (nodes, tensions, fairlead), line in zip(publishers.lines, snap.lines.values()):
            nodes.publish(messages.serialized_node_poses(line.nodes, header))
            tensions.publish(messages.serialized_tensions(line.tensions))
            fairlead.publish(messages.serialized_wrench(line.fairlead_force, np.zeros(3),
                                                        header))
        publishers.markers.publish(messages.serialized_state_markers(
            snap, header, self.buoy_shape, self.tension_reference, moved))
        if publishers.clock is not None or publishers.tf is not None:
            tick = self.tick(snap, moved, header)
            for key in ('clock', 'tf'):
                if getattr(publishers, key) is not None:
                    getattr(publishers, key).publish(render(topics.BY_KEY[key], tick, None))

    def tick(self, snap: outputs.Snapshot, moved: Iterable[str], header: Header,
             lengths: Optional[Mapping[str, float]] = None) -> topics.Tick:
        """Return the :class:`~buoy_mooring_ros.interface.topics.Tick` of ``snap`` (lengths m)."""
        return topics.Tick(snap, plain_header(header), self.buoy_frame, self.buoy_shape,
                           self.tension_reference, tuple(moved), dict(lengths or {}))

    def fixed_markers(self, system: SystemConfig, moved: Iterable[str], t: float,
                      delete_first: bool) -> None:
        """
        Publish the seabed, the surface and the anchors of the lines not in ``moved``.

        Their frames ``<line>_end_point`` go on ``/tf_static`` when it is published.

        ``delete_first`` starts with ``DELETEALL`` (an end point started to move, a reset).
        """
        fixed = topics.Fixed(plain_header(self.header(t)), markers.anchors(system, moved),
                             system.water.depth, markers.extent(system), delete_first)
        self.publishers.fixed_markers.publish(render(topics.BY_KEY['fixed_markers'], fixed))
        if self.publishers.tf_static is not None:   # the whole set again, as tf2 wants
            self.publishers.tf_static.publish(render(topics.BY_KEY['tf_static'], fixed))

    def clear_markers(self, system: SystemConfig, t: float) -> None:
        """Clear every marker (a reset): ``DELETEALL`` on both, then the fixed ones again."""
        self.publishers.markers.publish(messages.delete_all(self.header(t)))
        self.fixed_markers(system, (), t, delete_first=True)

    def diagnostics(self, t: float, level: int, text: str, values: Dict[str, str]) -> None:
        """Publish the diagnostic status: ``level`` 0 OK, 1 WARN, 2 ERROR, at simulated ``t``."""
        self.publishers.diagnostics.publish(messages.diagnostics(
            self.header(t), self.status_name, level, text, values))


def render(topic: topics.Topic, *context: Any) -> Any:
    """Return the rclpy message of ``topic`` for ``context`` (its fields' arguments)."""
    return to_message(topic.type, topic.fields(*context))
