"""
The node's TF frames (docs/interface.md, "TF"): ``/tf`` and ``/tf_static`` messages.

``world_frame -> buoy_frame`` is the buoy's pose (G and the orientation of B in the
world frame), on ``/tf`` every tick with the tick's stamp; ``world_frame ->
<line>_end_point`` is the position of each end point at rest (identity rotation), on
``/tf_static``.  The type tf2_msgs/msg/TFMessage comes with a ROS 2 installation only
(there is no wheel of tf2_msgs), so this module imports it when asked
(:func:`message_type`) and the node publishes TF only where it can be imported.
Units m, world frame.
"""

from typing import Any, Mapping, Optional, Sequence

from geometry_msgs.msg import TransformStamped
from std_msgs.msg import Header


def message_type() -> Optional[Any]:
    """Return tf2_msgs/msg/TFMessage, or None where tf2_msgs is not installed."""
    try:
        from tf2_msgs.msg import TFMessage
    except ImportError:
        return None
    return TFMessage


def end_point_frame(line: str) -> str:
    """Return the frame id of line ``line``'s end point at rest."""
    return f'{line}_end_point'


def transform(header: Header, child: str, position: Sequence[float],
              orientation: Sequence[float] = (0.0, 0.0, 0.0, 1.0)) -> TransformStamped:
    """Return ``header.frame_id -> child``: ``position`` (3,) m, quaternion [x, y, z, w]."""
    message = TransformStamped(header=header, child_frame_id=child)
    translation, rotation = message.transform.translation, message.transform.rotation
    translation.x, translation.y, translation.z = (float(v) for v in position)
    rotation.x, rotation.y, rotation.z, rotation.w = (float(v) for v in orientation)
    return message


def buoy(kind: Any, header: Header, buoy_frame: str, position: Sequence[float],
         orientation: Sequence[float]) -> Any:
    """Return the ``/tf`` message (of type ``kind``) of the buoy's pose."""
    return kind(transforms=[transform(header, buoy_frame, position, orientation)])


def end_points(kind: Any, header: Header, points: Mapping[str, Sequence[float]]) -> Any:
    """Return the ``/tf_static`` message of the end points at rest {line: position (3,)}."""
    return kind(transforms=[transform(header, end_point_frame(line), point)
                            for line, point in points.items()])
