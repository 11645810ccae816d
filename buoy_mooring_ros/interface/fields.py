"""
The fields of the published messages, as plain values: nested dicts, lists, numbers, strings.

One function per kind of message of docs/interface.md, "Published topics" (the markers
are in :mod:`buoy_mooring_ros.interface.markers`).  A dict names the fields that are
set; a field left out keeps the message type's default (zero, empty, identity
quaternion).  Float fields are Python floats, integer fields ints, sequences lists.
A header is ``{'stamp': {'sec', 'nanosec'}, 'frame_id'}`` (:func:`header`).  Units SI;
world frame unless said.
"""

from typing import Any, Callable, Dict, Iterable, List, Mapping, Sequence

import numpy as np

from buoy_mooring_ros.model.events import Event
from buoy_mooring_ros.model.outputs import Snapshot

Fields = Dict[str, Any]
"""The fields of one message (or of one nested message)."""

IDENTITY = (0.0, 0.0, 0.0, 1.0)
"""Quaternion [x, y, z, w] of the poses in ``lines/<line>/nodes`` and of the end points."""

OK = 0
"""diagnostic_msgs/msg/DiagnosticStatus level OK (WARN 1, ERROR 2)."""


def stamp(seconds: float) -> Fields:
    """Return a builtin_interfaces/Time of ``seconds`` (s, >= 0), to the nanosecond."""
    nanoseconds = int(round(seconds * 1e9))
    return {'sec': nanoseconds // 1_000_000_000, 'nanosec': nanoseconds % 1_000_000_000}


def header(seconds: float, frame_id: str) -> Fields:
    """Return a std_msgs/Header stamped ``seconds`` (s) in frame ``frame_id``."""
    return {'stamp': stamp(seconds), 'frame_id': frame_id}


def xyz(v: Sequence[float]) -> Fields:
    """Return a Point or Vector3 of ``v`` (3,)."""
    return {'x': float(v[0]), 'y': float(v[1]), 'z': float(v[2])}


def quaternion(q: Sequence[float]) -> Fields:
    """Return a Quaternion of [x, y, z, w] ``q``."""
    return {'x': float(q[0]), 'y': float(q[1]), 'z': float(q[2]), 'w': float(q[3])}


def pose(position: Sequence[float], orientation: Sequence[float] = IDENTITY) -> Fields:
    """Return a Pose: ``position`` (3,) m and quaternion ``orientation``."""
    return {'position': xyz(position), 'orientation': quaternion(orientation)}


def pose_stamped(snap: Snapshot, stamped: Fields) -> Fields:
    """Return ``buoy/pose``: G and the orientation of B, world frame."""
    return {'header': stamped, 'pose': pose(snap.position, snap.orientation)}


def odometry(snap: Snapshot, stamped: Fields, buoy_frame: str) -> Fields:
    """Return ``buoy/odom``: pose in the world frame, twist in the buoy frame, no covariance."""
    return {'header': stamped, 'child_frame_id': buoy_frame,
            'pose': {'pose': pose(snap.position, snap.orientation)},
            'twist': {'twist': {'linear': xyz(snap.velocity_body),
                                'angular': xyz(snap.angular_velocity_body)}}}


def wrench_stamped(force: Sequence[float], moment: Sequence[float], stamped: Fields) -> Fields:
    """Return a WrenchStamped of ``force`` (N) and ``moment`` (N m)."""
    return {'header': stamped, 'wrench': {'force': xyz(force), 'torque': xyz(moment)}}


def node_poses(nodes: np.ndarray, stamped: Fields) -> Fields:
    """Return ``lines/<line>/nodes``: P_0..P_{n+1} (n + 2, 3) m, identity orientations."""
    return {'header': stamped, 'poses': [pose(p) for p in np.asarray(nodes).tolist()]}


def tensions(values: np.ndarray) -> Fields:
    """Return ``lines/<line>/tensions``: S_1..S_{n+1} (N), index 0 at the buoy."""
    data = np.asarray(values, dtype=float).tolist()
    return {'layout': {'dim': [{'label': 'segment', 'size': len(data), 'stride': len(data)}],
                       'data_offset': 0},
            'data': data}


def length(value: float) -> Fields:
    """Return ``lines/<line>/length``: the unstretched length out (m), std_msgs/Float64."""
    return {'data': float(value)}


def clock(stamped: Fields) -> Fields:
    """Return ``/clock``: the stamp of ``stamped``."""
    return {'clock': stamped['stamp']}


def end_point_frame(line: str) -> str:
    """Return the frame id of line ``line``'s end point at rest."""
    return f'{line}_end_point'


def transform(stamped: Fields, child: str, position: Sequence[float],
              orientation: Sequence[float] = IDENTITY) -> Fields:
    """Return a TransformStamped ``header.frame_id -> child`` of ``position`` (3,) m."""
    return {'header': stamped, 'child_frame_id': child,
            'transform': {'translation': xyz(position), 'rotation': quaternion(orientation)}}


def tf_buoy(snap: Snapshot, stamped: Fields, buoy_frame: str) -> Fields:
    """Return the ``/tf`` TFMessage of the buoy's pose: ``world_frame -> buoy_frame``."""
    return {'transforms': [transform(stamped, buoy_frame, snap.position, snap.orientation)]}


def tf_end_points(stamped: Fields, points: Mapping[str, Sequence[float]]) -> Fields:
    """Return the ``/tf_static`` TFMessage of the end points at rest {line: (3,) m}."""
    return {'transforms': [transform(stamped, end_point_frame(line), point)
                           for line, point in points.items()]}


def diagnostics(stamped: Fields, name: str, level: int, message: str,
                values: Mapping[str, str]) -> Fields:
    """Return a DiagnosticArray of one status ``name`` (``level`` 0 OK, 1 WARN, 2 ERROR)."""
    return {'header': stamped,
            'status': [{'level': int(level), 'name': name, 'message': message,
                        'hardware_id': name,
                        'values': [{'key': k, 'value': v} for k, v in values.items()]}]}


def event_status(event: Event) -> Fields:
    """
    Return the DiagnosticStatus of one event, level OK.

    ``name`` ``<line>/<segment>``, ``message`` the kind, ``hardware_id`` the line and
    ``values`` the pairs ``line, segment, kind, t, tension`` (s, N), the numbers in
    ``repr``, which parses back to the same doubles.
    """
    values = {'line': event.line, 'segment': str(event.segment), 'kind': event.kind,
              't': repr(float(event.t)), 'tension': repr(float(event.tension))}
    return {'level': OK, 'name': f'{event.line}/{event.segment}', 'message': event.kind,
            'hardware_id': event.line,
            'values': [{'key': key, 'value': value} for key, value in values.items()]}


def events(found: Iterable[Event], header_of: Callable[[float], Fields]) -> List[Fields]:
    """
    Return the ``mooring_events`` messages of ``found``: one DiagnosticArray per event time.

    ``found`` are the events of one update (model/events.py); one message per event time,
    in the order found, with the :func:`event_status` of its events in the order found;
    ``header_of(t)`` is the header of simulated time ``t`` (s), stamped as the state topics.
    """
    by_time: Dict[float, List[Fields]] = {}
    for event in found:
        by_time.setdefault(event.t, []).append(event_status(event))
    return [{'header': header_of(t), 'status': group} for t, group in by_time.items()]
