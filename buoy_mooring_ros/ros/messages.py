"""
Outgoing messages of the node's contract as rclpy objects, and the state topics serialized.

The fields of every message are declared once, ROS-free, in
:mod:`buoy_mooring_ros.interface` (docs/interface.md, "Published topics"); the builders
here render them with :func:`buoy_mooring_ros.ros.render.to_message` for the arguments
the node has (rclpy headers).  The serialized_* functions return the state topics of a
tick already serialized, the cheap form for the node's tick (see "outgoing, serialized"
below, and :mod:`buoy_mooring_ros.ros.templates`).  The incoming messages are checked in
:mod:`buoy_mooring_ros.ros.inputs`.  Units SI; world frame unless said.
"""

import array
import functools
from types import SimpleNamespace
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union
import warnings

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from geometry_msgs.msg import PoseStamped
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
import numpy as np
from std_msgs.msg import ColorRGBA
from std_msgs.msg import Float64MultiArray
from std_msgs.msg import Header
from visualization_msgs.msg import MarkerArray

from buoy_mooring_ros.interface import fields
from buoy_mooring_ros.interface import markers
from buoy_mooring_ros.interface.markers import line_rgba
from buoy_mooring_ros.interface.markers import SEABED_SIZE  # noqa: F401 (the contract's)
from buoy_mooring_ros.interface.markers import SLACK_COLOR  # noqa: F401
from buoy_mooring_ros.interface.markers import tension_rgba
from buoy_mooring_ros.interface.markers import vertex_tensions  # noqa: F401
from buoy_mooring_ros.model.outputs import Snapshot
from buoy_mooring_ros.ros.render import plain_header
from buoy_mooring_ros.ros.render import to_message
from buoy_mooring_ros.ros.templates import BlockSpec
from buoy_mooring_ros.ros.templates import LayoutError
from buoy_mooring_ros.ros.templates import locate
from buoy_mooring_ros.ros.templates import rows
from buoy_mooring_ros.ros.templates import Template


# ------------------------------------------------------------------ outgoing
def stamp(seconds: float) -> Time:
    """Return a builtin_interfaces/Time of ``seconds`` (s, >= 0)."""
    return Time(**fields.stamp(seconds))


def pose_stamped(snap: Snapshot, header: Header) -> PoseStamped:
    """Return ``buoy/pose``."""
    return to_message('geometry_msgs/msg/PoseStamped',
                      fields.pose_stamped(snap, plain_header(header)))


def odometry(snap: Snapshot, header: Header, buoy_frame: str) -> Odometry:
    """Return ``buoy/odom``: pose in the world frame, twist in the buoy frame."""
    return to_message('nav_msgs/msg/Odometry',
                      fields.odometry(snap, plain_header(header), buoy_frame))


def wrench(force: Sequence[float], moment: Sequence[float], header: Header) -> WrenchStamped:
    """Return a WrenchStamped of ``force`` (N) and ``moment`` (N m)."""
    return to_message('geometry_msgs/msg/WrenchStamped',
                      fields.wrench_stamped(force, moment, plain_header(header)))


def node_poses(nodes: np.ndarray, header: Header) -> PoseArray:
    """Return ``lines/<line>/nodes``: P_0..P_{n+1} (n + 2, 3), identity orientations."""
    return to_message('geometry_msgs/msg/PoseArray',
                      fields.node_poses(nodes, plain_header(header)))


def tensions(values: np.ndarray) -> Float64MultiArray:
    """Return ``lines/<line>/tensions``: S_1..S_{n+1} (N), index 0 at the buoy."""
    return to_message('std_msgs/msg/Float64MultiArray', fields.tensions(values))


def tension_colors(tensions: np.ndarray, reference: float) -> list:
    """Return ColorRGBA of ``tensions`` (N): grey when slack, blue to red up to ``reference``."""
    return [ColorRGBA(r=r, g=g, b=b, a=a)
            for r, g, b, a in tension_rgba(tensions, reference).tolist()]


def state_markers(snap: Snapshot, header: Header, buoy_shape: markers.BuoyShape,
                  tension_reference: float, moved: Iterable[str]) -> MarkerArray:
    """Return ``markers`` (:func:`buoy_mooring_ros.interface.markers.state_markers`)."""
    return to_message('visualization_msgs/msg/MarkerArray', markers.state_markers(
        snap, plain_header(header), buoy_shape, tension_reference, moved))


def fixed_markers(header: Header, anchors: Dict[str, np.ndarray], depth: float,
                  extent: float, delete_first: bool) -> MarkerArray:
    """Return ``markers/fixed`` (:func:`buoy_mooring_ros.interface.markers.fixed_markers`)."""
    return to_message('visualization_msgs/msg/MarkerArray', markers.fixed_markers(
        plain_header(header), anchors, depth, extent, delete_first))


def delete_all(header: Header) -> MarkerArray:
    """Return a MarkerArray that clears every marker of the display (DELETEALL)."""
    return to_message('visualization_msgs/msg/MarkerArray',
                      markers.delete_all(plain_header(header)))


def diagnostics(header: Header, name: str, level: int, message: str,
                values: Dict[str, str]) -> DiagnosticArray:
    """Return a DiagnosticArray with one status ``name`` (OK/WARN/ERROR ``level``, 0-2)."""
    return to_message('diagnostic_msgs/msg/DiagnosticArray', fields.diagnostics(
        plain_header(header), name, level, message, values))


# ------------------------------------------------------- outgoing, serialized
# The state topics of a tick go out as their serialized bytes, from templates
# (:mod:`buoy_mooring_ros.ros.templates`) of what the builders above return: equal to
# those messages (test/test_messages.py).  When a layout cannot be mapped
# (:class:`LayoutError`), the serialized_* functions return that message object instead.

TEMPLATE_CACHE = 64
"""Templates kept per kind of message (least recently used ones are dropped)."""

POSE_FIELDS = ('position.x', 'position.y', 'position.z',
               'orientation.x', 'orientation.y', 'orientation.z', 'orientation.w')
TWIST_FIELDS = ('linear.x', 'linear.y', 'linear.z', 'angular.x', 'angular.y', 'angular.z')
WRENCH_FIELDS = ('force.x', 'force.y', 'force.z', 'torque.x', 'torque.y', 'torque.z')
POINT_FIELDS = ('x', 'y', 'z')
COLOR_FIELDS = ('r', 'g', 'b', 'a')
IDENTITY = fields.IDENTITY

_F8 = np.dtype(np.float64)
_F4 = np.dtype(np.float32)

Outgoing = Union[bytes, PoseStamped, Odometry, WrenchStamped, PoseArray,
                 Float64MultiArray, MarkerArray]
"""What the serialized_* functions return, all accepted by ``Publisher.publish``."""


def _template(make: Callable[[Header], Any], frame_id: str, headers: int,
              blocks: Sequence[BlockSpec]) -> Optional[Template]:
    """Return :func:`locate`'s Template, or None (with a warning) on a LayoutError."""
    try:
        return locate(make, frame_id, headers, blocks)
    except LayoutError as error:
        warnings.warn(f'publishing message objects, the serialization could not be mapped: '
                      f'{error}', RuntimeWarning)
        return None


def _placeholder(lines: Sequence[Tuple[str, int]] = ()) -> Any:
    """Return a stand-in Snapshot at rest: buoy at the origin, lines of (name, k nodes)."""
    zero = np.zeros(3)
    return SimpleNamespace(
        position=zero, orientation=np.array(IDENTITY), velocity_body=zero,
        angular_velocity_body=zero,
        lines={name: SimpleNamespace(nodes=np.zeros((k, 3)), tensions=np.zeros(k - 1),
                                     parted=None)
               for name, k in lines})


@functools.lru_cache(maxsize=TEMPLATE_CACHE)
def pose_stamped_template(frame_id: str) -> Optional[Template]:
    """Return the template of ``buoy/pose``: one block, the pose (7,)."""
    return _template(lambda header: pose_stamped(_placeholder(), header), frame_id, 1,
                     [(rows(POSE_FIELDS, lambda m: [m.pose]), (7,), _F8)])


@functools.lru_cache(maxsize=TEMPLATE_CACHE)
def odometry_template(frame_id: str, buoy_frame: str) -> Optional[Template]:
    """Return the template of ``buoy/odom``: blocks pose (7,) and twist (6,)."""
    return _template(lambda header: odometry(_placeholder(), header, buoy_frame), frame_id, 1,
                     [(rows(POSE_FIELDS, lambda m: [m.pose.pose]), (7,), _F8),
                      (rows(TWIST_FIELDS, lambda m: [m.twist.twist]), (6,), _F8)])


@functools.lru_cache(maxsize=TEMPLATE_CACHE)
def wrench_template(frame_id: str) -> Optional[Template]:
    """Return the template of a WrenchStamped: one block, force and torque (6,)."""
    return _template(lambda header: wrench(np.zeros(3), np.zeros(3), header), frame_id, 1,
                     [(rows(WRENCH_FIELDS, lambda m: [m.wrench]), (6,), _F8)])


@functools.lru_cache(maxsize=TEMPLATE_CACHE)
def node_poses_template(frame_id: str, count: int) -> Optional[Template]:
    """Return the template of ``lines/<line>/nodes`` of ``count`` nodes: poses (count, 7)."""
    return _template(lambda header: node_poses(np.zeros((count, 3)), header), frame_id, 1,
                     [(rows(POSE_FIELDS, lambda m: m.poses), (count, 7), _F8)])


def _put_data(message: Float64MultiArray, values: np.ndarray) -> None:
    """Set ``message.data`` to ``values`` (n,)."""
    message.data = array.array('d', values)


@functools.lru_cache(maxsize=TEMPLATE_CACHE)
def tensions_template(count: int) -> Optional[Template]:
    """Return the template of ``lines/<line>/tensions`` of ``count`` segments: data (count,)."""
    return _template(lambda header: tensions(np.zeros(count)), '', 0,
                     [(_put_data, (count,), _F8)])


def _marker_blocks(lines: Sequence[Tuple[str, int]], moved: Sequence[bool]) -> List[BlockSpec]:
    """Return the blocks of :func:`state_markers`' MarkerArray, in its order of markers."""
    def marker(index: int) -> Callable[[Any], Any]:
        return lambda m: m.markers[index]
    blocks = [(rows(POSE_FIELDS, lambda m: [m.markers[0].pose]), (7,), _F8)]
    index = 1
    for (_, count), is_moved in zip(lines, moved):
        strip = marker(index)
        blocks.append((rows(POINT_FIELDS, lambda m, s=strip: s(m).points), (count, 3), _F8))
        blocks.append((rows(COLOR_FIELDS, lambda m, s=strip: s(m).colors), (count, 4), _F4))
        index += 1
        if is_moved:
            point = marker(index)
            blocks.append((rows(POINT_FIELDS, lambda m, p=point: [p(m).pose.position]),
                           (3,), _F8))
            index += 1
    return blocks


@functools.lru_cache(maxsize=TEMPLATE_CACHE)
def state_markers_template(frame_id: str, buoy_shape: markers.BuoyShape,
                           lines: Tuple[Tuple[str, int], ...],
                           moved: Tuple[bool, ...]) -> Optional[Template]:
    """
    Return the template of :func:`state_markers` for lines of (name, k nodes).

    ``moved`` flags the lines with an end-point marker.  Blocks: buoy pose (7,), then per
    line its points (k, 3), vertex colours (k, 4) float32 and, if moved, its end (3,).
    """
    names = [name for (name, _), is_moved in zip(lines, moved) if is_moved]

    def make(header: Header) -> MarkerArray:
        return state_markers(_placeholder(lines), header, buoy_shape, 1.0, names)
    return _template(make, frame_id, 1 + len(lines) + len(names), _marker_blocks(lines, moved))


def _pose_values(snap: Snapshot) -> np.ndarray:
    """Return the buoy pose (7,): position of G (m), quaternion [x, y, z, w] of B in N."""
    return np.concatenate((snap.position, snap.orientation))


def serialized_pose_stamped(snap: Snapshot, header: Header) -> Outgoing:
    """Return :func:`pose_stamped`, serialized."""
    template = pose_stamped_template(header.frame_id)
    if template is None:
        return pose_stamped(snap, header)
    return template.fill(header, _pose_values(snap))


def serialized_odometry(snap: Snapshot, header: Header, buoy_frame: str) -> Outgoing:
    """Return :func:`odometry`, serialized."""
    template = odometry_template(header.frame_id, buoy_frame)
    if template is None:
        return odometry(snap, header, buoy_frame)
    return template.fill(header, _pose_values(snap),
                         np.concatenate((snap.velocity_body, snap.angular_velocity_body)))


def serialized_wrench(force: Sequence[float], moment: Sequence[float],
                      header: Header) -> Outgoing:
    """Return :func:`wrench`, serialized: ``force`` (N) and ``moment`` (N m)."""
    template = wrench_template(header.frame_id)
    if template is None:
        return wrench(force, moment, header)
    return template.fill(header, np.concatenate((force, moment)))


def serialized_node_poses(nodes: np.ndarray, header: Header) -> Outgoing:
    """Return :func:`node_poses`, serialized: ``nodes`` (n + 2, 3) m."""
    template = node_poses_template(header.frame_id, len(nodes))
    if template is None:
        return node_poses(nodes, header)
    poses = np.empty((len(nodes), 7))
    poses[:, :3] = nodes
    poses[:, 3:] = IDENTITY
    return template.fill(header, poses)


def serialized_tensions(values: np.ndarray) -> Outgoing:
    """Return :func:`tensions`, serialized: ``values`` (n + 1,) N."""
    template = tensions_template(len(values))
    if template is None:
        return tensions(values)
    return template.fill(None, values)


def serialized_state_markers(snap: Snapshot, header: Header, buoy_shape: markers.BuoyShape,
                             tension_reference: float, moved: Iterable[str]) -> Outgoing:
    """Return :func:`state_markers`, serialized."""
    moved = set(moved)
    lines = tuple((name, len(line.nodes)) for name, line in snap.lines.items())
    flags = tuple(name in moved for name in snap.lines)
    template = state_markers_template(header.frame_id, buoy_shape, lines, flags)
    if template is None:
        return state_markers(snap, header, buoy_shape, tension_reference, moved)
    values = [buoy_shape.pose(snap)]
    colors = line_rgba(snap, tension_reference)
    for line, rgba, is_moved in zip(snap.lines.values(), colors, flags):
        values.append(line.nodes)
        values.append(rgba)
        if is_moved:
            values.append(line.nodes[-1])
    return template.fill(header, *values)
