"""
Outgoing messages of the node's contract (docs/interface.md, "Published topics").

One :class:`~buoy_mooring_ros.model.outputs.Snapshot` becomes the state topics (all with
one header), the RViz markers and the diagnostics; the serialized_* functions return
the state topics of a tick already serialized, the cheap form for the node's tick (see
"outgoing, serialized" below, and :mod:`buoy_mooring_ros.ros.templates`).  The incoming
messages are checked in :mod:`buoy_mooring_ros.ros.inputs`.  (About 420 lines: every
outgoing message of the contract in one place.)  Units SI; world frame
unless said.
"""

import array
import functools
from types import SimpleNamespace
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union
import warnings

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import Point
from geometry_msgs.msg import Pose
from geometry_msgs.msg import PoseArray
from geometry_msgs.msg import PoseStamped
from geometry_msgs.msg import Quaternion
from geometry_msgs.msg import Vector3
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
import numpy as np
from std_msgs.msg import ColorRGBA
from std_msgs.msg import Float64MultiArray
from std_msgs.msg import Header
from std_msgs.msg import MultiArrayDimension
from visualization_msgs.msg import Marker
from visualization_msgs.msg import MarkerArray

from buoy_mooring_ros.model.outputs import Snapshot
from buoy_mooring_ros.ros.templates import BlockSpec
from buoy_mooring_ros.ros.templates import LayoutError
from buoy_mooring_ros.ros.templates import locate
from buoy_mooring_ros.ros.templates import rows
from buoy_mooring_ros.ros.templates import Template

LINE_WIDTH = 0.05
"""Width (m) of the line strips in RViz (the real diameters are a few mm)."""

SEABED_SIZE = 1.5
"""The seabed and surface patches extend this factor beyond the anchors."""

BUOY_COLOR = (1.0, 0.55, 0.0, 1.0)
ANCHOR_COLOR = (0.3, 0.3, 0.3, 1.0)
TOWING_COLOR = (0.9, 0.1, 0.9, 1.0)
SEABED_COLOR = (0.55, 0.45, 0.3, 0.6)
SURFACE_COLOR = (0.2, 0.5, 0.9, 0.15)
SLACK_COLOR = (0.6, 0.6, 0.6, 1.0)


# ------------------------------------------------------------------ outgoing
def stamp(seconds: float) -> Time:
    """Return a builtin_interfaces/Time of ``seconds`` (s, >= 0)."""
    nanoseconds = int(round(seconds * 1e9))
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def _point(p: Sequence[float]) -> Point:
    return Point(x=float(p[0]), y=float(p[1]), z=float(p[2]))


def _vector(v: Sequence[float]) -> Vector3:
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _quaternion(q: Sequence[float]) -> Quaternion:
    return Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def _color(rgba: Sequence[float]) -> ColorRGBA:
    return ColorRGBA(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=float(rgba[3]))


def buoy_pose(snap: Snapshot) -> Pose:
    """Return the pose of G and B in the world frame."""
    return Pose(position=_point(snap.position), orientation=_quaternion(snap.orientation))


def pose_stamped(snap: Snapshot, header: Header) -> PoseStamped:
    """Return ``buoy/pose``."""
    return PoseStamped(header=header, pose=buoy_pose(snap))


def odometry(snap: Snapshot, header: Header, buoy_frame: str) -> Odometry:
    """Return ``buoy/odom``: pose in the world frame, twist in the buoy frame."""
    message = Odometry(header=header, child_frame_id=buoy_frame)
    message.pose.pose = buoy_pose(snap)
    message.twist.twist.linear = _vector(snap.velocity_body)
    message.twist.twist.angular = _vector(snap.angular_velocity_body)
    return message


def wrench(force: Sequence[float], moment: Sequence[float], header: Header) -> WrenchStamped:
    """Return a WrenchStamped of ``force`` (N) and ``moment`` (N m)."""
    message = WrenchStamped(header=header)
    message.wrench.force = _vector(force)
    message.wrench.torque = _vector(moment)
    return message


def node_poses(nodes: np.ndarray, header: Header) -> PoseArray:
    """Return ``lines/<line>/nodes``: P_0..P_{n+1} (n + 2, 3), identity orientations."""
    return PoseArray(header=header, poses=[Pose(position=Point(x=x, y=y, z=z))
                                           for x, y, z in nodes.tolist()])


def tensions(values: np.ndarray) -> Float64MultiArray:
    """Return ``lines/<line>/tensions``: S_1..S_{n+1} (N), index 0 at the buoy."""
    message = Float64MultiArray(data=array.array('d', values))
    message.layout.dim = [MultiArrayDimension(label='segment', size=len(values),
                                              stride=len(values))]
    return message


def tension_rgba(tensions: np.ndarray, reference: float) -> np.ndarray:
    """Return RGBA (k, 4) of ``tensions`` (k,) N: grey if slack, blue to red to ``reference``."""
    tensions = np.asarray(tensions, dtype=float)
    share = np.minimum(np.maximum(tensions / reference, 0.0), 1.0)
    rgba = np.empty((share.size, 4))
    rgba[:, 0] = share
    rgba[:, 1] = 0.2
    rgba[:, 2] = 1.0 - share
    rgba[:, 3] = 1.0
    rgba[tensions <= 0.0] = SLACK_COLOR
    return rgba


def tension_colors(tensions: np.ndarray, reference: float) -> list:
    """Return ColorRGBA of ``tensions`` (N): grey when slack, blue to red up to ``reference``."""
    return [ColorRGBA(r=r, g=g, b=b, a=a)
            for r, g, b, a in tension_rgba(tensions, reference).tolist()]


def vertex_tensions(tensions: np.ndarray) -> np.ndarray:
    """
    Return the tensions (N) at a line's n + 2 vertices from those of its n + 1 segments.

    Inner vertices average the two segments meeting there; the ends take their segment's.
    """
    t = np.asarray(tensions, dtype=float)
    before, after, _ = _vertex_segments((t.size,))
    return 0.5 * (t[before] + t[after])


def vertex_rgba(tensions: Sequence[np.ndarray], reference: float) -> List[np.ndarray]:
    """
    Return :func:`tension_rgba` of :func:`vertex_tensions` of each line, (n_i + 2, 4) each.

    ``tensions``: the segment tensions (n_i + 1,) N of every line; computed for all lines
    together, a few array operations per tick whatever the number of lines.
    """
    before, after, splits = _vertex_segments(tuple(len(t) for t in tensions))
    segments = np.concatenate(tensions)
    return np.split(tension_rgba(0.5 * (segments[before] + segments[after]), reference),
                    splits)


@functools.lru_cache(maxsize=64)
def _vertex_segments(segments: Tuple[int, ...]) -> Tuple[np.ndarray, np.ndarray, List[int]]:
    """
    Return the two segments meeting at each vertex of lines of ``segments`` segments each.

    Indices into the lines' segments concatenated: vertex j of a line lies between its
    segments j - 1 and j, the end vertices on their own segment twice; and the indices
    at which the vertices of the next line start (for ``np.split``).
    """
    before, after, splits, start = [], [], [], 0
    for n in segments:
        inner = np.arange(start, start + n)
        before.append(np.concatenate(([start], inner)))
        after.append(np.concatenate((inner, [start + n - 1])))
        start += n
        splits.append(start + len(splits) + 1)
    return np.concatenate(before), np.concatenate(after), splits[:-1]


def _marker(header: Header, namespace: str, index: int, kind: int) -> Marker:
    marker = Marker(header=header, ns=namespace, id=index, type=kind, action=Marker.ADD)
    marker.pose.orientation.w = 1.0
    return marker


def state_markers(snap: Snapshot, header: Header, buoy_radius: float,
                  tension_reference: float, moved: Iterable[str]) -> MarkerArray:
    """
    Return the moving markers: buoy sphere, lines coloured by tension, moved end points.

    Vertex colours average the tensions of the segments meeting there. ``moved`` names
    the lines whose end point follows ``lines/<line>/end_point``.
    """
    buoy = _marker(header, 'buoy', 0, Marker.SPHERE)
    buoy.pose = buoy_pose(snap)
    buoy.scale = _vector([2.0 * buoy_radius] * 3)
    buoy.color = _color(BUOY_COLOR)
    markers = [buoy]
    moved = set(moved)
    for index, (name, line) in enumerate(snap.lines.items()):
        strip = _marker(header, f'lines/{name}', 0, Marker.LINE_STRIP)
        strip.scale.x = LINE_WIDTH
        strip.points = [Point(x=x, y=y, z=z) for x, y, z in line.nodes.tolist()]
        strip.colors = tension_colors(vertex_tensions(line.tensions), tension_reference)
        strip.color = _color((1.0, 1.0, 1.0, 1.0))
        markers.append(strip)
        if name in moved:
            point = _marker(header, 'end_points', index, Marker.SPHERE)
            point.pose.position = _point(line.nodes[-1])
            point.scale = _vector([0.3, 0.3, 0.3])
            point.color = _color(TOWING_COLOR)
            markers.append(point)
    return MarkerArray(markers=markers)


def fixed_markers(header: Header, anchors: Dict[str, np.ndarray], depth: float,
                  extent: float, delete_first: bool) -> MarkerArray:
    """
    Return the fixed markers: seabed and still-water patches and the anchors.

    ``anchors`` maps line names to end points (3,) m that do not move; ``extent`` (m) is
    the half-width of the patches; ``delete_first`` starts with DELETEALL (after a reset).
    """
    markers = []
    if delete_first:
        markers.append(Marker(header=header, action=Marker.DELETEALL))
    for namespace, z, thickness, color in (('seabed', 0.0, 0.05, SEABED_COLOR),
                                           ('surface', depth, 0.01, SURFACE_COLOR)):
        patch = _marker(header, namespace, 0, Marker.CUBE)
        patch.pose.position.z = z - 0.5 * thickness if namespace == 'seabed' else z
        patch.scale = _vector([2.0 * extent, 2.0 * extent, thickness])
        patch.color = _color(color)
        markers.append(patch)
    for index, (name, position) in enumerate(anchors.items()):
        anchor = _marker(header, 'anchors', index, Marker.CUBE)
        anchor.text = name
        anchor.pose.position = _point(position)
        anchor.scale = _vector([0.4, 0.4, 0.4])
        anchor.color = _color(ANCHOR_COLOR)
        markers.append(anchor)
    return MarkerArray(markers=markers)


def delete_all(header: Header) -> MarkerArray:
    """Return a MarkerArray that clears every marker of the display (DELETEALL)."""
    return MarkerArray(markers=[Marker(header=header, action=Marker.DELETEALL)])


def diagnostics(header: Header, name: str, level: int, message: str,
                values: Dict[str, str]) -> DiagnosticArray:
    """Return a DiagnosticArray with one status ``name`` (OK/WARN/ERROR ``level``)."""
    status = DiagnosticStatus(level=level, name=name, message=message, hardware_id=name,
                              values=[KeyValue(key=k, value=v) for k, v in values.items()])
    return DiagnosticArray(header=header, status=[status])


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
IDENTITY = (0.0, 0.0, 0.0, 1.0)
"""Quaternion [x, y, z, w] of the poses in ``lines/<line>/nodes``."""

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
        lines={name: SimpleNamespace(nodes=np.zeros((k, 3)), tensions=np.zeros(k - 1))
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
def state_markers_template(frame_id: str, buoy_radius: float, lines: Tuple[Tuple[str, int], ...],
                           moved: Tuple[bool, ...]) -> Optional[Template]:
    """
    Return the template of :func:`state_markers` for lines of (name, k nodes).

    ``moved`` flags the lines with an end-point marker.  Blocks: buoy pose (7,), then per
    line its points (k, 3), vertex colours (k, 4) float32 and, if moved, its end (3,).
    """
    names = [name for (name, _), is_moved in zip(lines, moved) if is_moved]

    def make(header: Header) -> MarkerArray:
        return state_markers(_placeholder(lines), header, buoy_radius, 1.0, names)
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


def serialized_state_markers(snap: Snapshot, header: Header, buoy_radius: float,
                             tension_reference: float, moved: Iterable[str]) -> Outgoing:
    """Return :func:`state_markers`, serialized."""
    moved = set(moved)
    lines = tuple((name, len(line.nodes)) for name, line in snap.lines.items())
    flags = tuple(name in moved for name in snap.lines)
    template = state_markers_template(header.frame_id, float(buoy_radius), lines, flags)
    if template is None:
        return state_markers(snap, header, buoy_radius, tension_reference, moved)
    values = [_pose_values(snap)]
    colors = vertex_rgba([line.tensions for line in snap.lines.values()], tension_reference)
    for line, rgba, is_moved in zip(snap.lines.values(), colors, flags):
        values.append(line.nodes)
        values.append(rgba)
        if is_moved:
            values.append(line.nodes[-1])
    return template.fill(header, *values)
