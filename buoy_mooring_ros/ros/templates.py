"""
Serialization templates: a message layout serialized once, its numbers written in per tick.

The state topics of a tick go out as their serialized bytes (Publisher.publish sends
bytes as they are, without converting a message object field by field): a template,
the middleware's serialization of what the builders of messages.py return for placeholder
values, is copied and the numbers that change from tick to tick (stamps, positions,
velocities, forces, tensions, colours) are written into the copy with numpy, at byte
offsets found once per layout (frames, line sizes, moved lines, buoy radius) and
cached.  Each offset is found in a serialization with distinct values in that field
alone, and the filled template must deserialize to the message object with the same
values (:func:`locate`), so subscribers receive what the builders of messages.py return for the
same arguments (test/test_messages.py).  When a layout cannot be mapped so
(:class:`LayoutError`), the serialized_* functions return that message object instead.

This module is the generic part (:class:`Template`, :func:`locate`); the templates of the
node's topics and the serialized_* functions are in :mod:`buoy_mooring_ros.ros.messages`.
"""

from dataclasses import dataclass
import struct
from typing import Any, Callable, List, Optional, Sequence, Tuple

from builtin_interfaces.msg import Time
import numpy as np
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from std_msgs.msg import Header

SENTINEL_STAMP = (1_234_567_891, 987_654_321)
"""(sec, nanosec) of the placeholder stamp whose bytes mark the headers in a template."""

_STAMP = struct.Struct('=iI')


class LayoutError(RuntimeError):
    """A field was not found, exactly once, in the serialization of a message."""


@dataclass(frozen=True)
class Block:
    """Numbers of a template: an array of ``shape`` and ``dtype`` at byte ``offset``."""

    offset: int
    shape: Tuple[int, ...]
    dtype: np.dtype


@dataclass(frozen=True)
class Template:
    """
    The serialization of one message layout and where its changing numbers lie.

    ``stamps`` are the byte offsets of the headers' stamps (int32 sec, uint32 nanosec),
    ``blocks`` those of the arrays that :meth:`fill` takes, in its order.
    """

    base: bytes
    stamps: Tuple[int, ...]
    blocks: Tuple[Block, ...]

    def fill(self, header: Optional[Header], *values: np.ndarray) -> bytes:
        """Return the message with ``header``'s stamp and ``values``, one array per block."""
        if len(values) != len(self.blocks):
            raise ValueError(f'{len(self.blocks)} arrays expected, got {len(values)}')
        buffer = bytearray(self.base)
        if self.stamps:
            when = header.stamp
            stamp = _STAMP.pack(when.sec, when.nanosec)
            for offset in self.stamps:
                buffer[offset:offset + _STAMP.size] = stamp
        for block, value in zip(self.blocks, values):
            data = np.asarray(value, dtype=block.dtype)
            if data.shape != block.shape:
                raise ValueError(f'array of shape {block.shape} expected, got {data.shape}')
            buffer[block.offset:block.offset + data.nbytes] = data.tobytes()
        return bytes(buffer)


BlockSpec = Tuple[Callable[[Any, np.ndarray], None], Tuple[int, ...], np.dtype]
"""(put, shape, dtype): ``put(message, values)`` writes such an array into the object."""


def put(item: Any, paths: Sequence[str], values: Sequence[float]) -> None:
    """Set the dotted attributes ``paths`` ('position.x', ...) of ``item`` to ``values``."""
    for path, value in zip(paths, values):
        *parents, name = path.split('.')
        target = item
        for parent in parents:
            target = getattr(target, parent)
        setattr(target, name, value)


def rows(paths: Sequence[str], items: Callable[[Any], Sequence[Any]]) -> Callable:
    """Return ``write(message, values)``: row i of values to ``paths`` of ``items(message)[i]``."""
    def write(message: Any, values: np.ndarray) -> None:
        table = np.reshape(values, (-1, len(paths))).tolist()
        for item, row in zip(items(message), table):
            put(item, paths, row)
    return write


def _find(data: bytes, pattern: bytes) -> List[int]:
    """Return every byte offset of ``pattern`` in ``data``."""
    found, offset = [], data.find(pattern)
    while offset >= 0:
        found.append(offset)
        offset = data.find(pattern, offset + 1)
    return found


def same_message(serialized: bytes, message: Any) -> bool:
    """
    Return whether ``serialized`` holds ``message``, field by field as sent.

    Both are compared deserialized (float32 fields rounded as on the wire); padding
    bytes, which a serialization does not always write, do not count.
    """
    kind = type(message)
    return (deserialize_message(serialized, kind)
            == deserialize_message(serialize_message(message), kind))


def _sentinel(shape: Tuple[int, ...], dtype: np.dtype) -> np.ndarray:
    """Return distinct values of ``shape``, exact in ``dtype``, that no placeholder has."""
    return -(1000.5 + np.arange(int(np.prod(shape)), dtype=dtype)).reshape(shape)


def locate(make: Callable[[Header], Any], frame_id: str, headers: int,
           blocks: Sequence[BlockSpec]) -> Template:
    """
    Return the :class:`Template` of the messages that ``make(header)`` builds.

    ``make`` builds the message object with placeholder values and ``header`` (frame
    ``frame_id``) in each of its ``headers`` headers; each block is found in the
    serialization of a new object with :func:`_sentinel` values put in that block only.
    Raises :class:`LayoutError` unless every stamp and block is found exactly once, with
    the length unchanged, and the template filled with another stamp and the sentinels
    deserializes to the object with them.  (Padding bytes of a serialization are not
    always written, so bytes are compared only where the fields lie.)
    """
    header = Header(stamp=Time(sec=SENTINEL_STAMP[0], nanosec=SENTINEL_STAMP[1]),
                    frame_id=frame_id)
    base = serialize_message(make(header))
    stamps = _find(base, _STAMP.pack(*SENTINEL_STAMP))
    if len(stamps) != headers:
        raise LayoutError(f'{len(stamps)} stamps found in the serialization, '
                          f'{headers} expected')
    located, sentinels = [], []
    for put, shape, dtype in blocks:
        message = make(header)
        sentinels.append(_sentinel(shape, dtype))
        put(message, sentinels[-1])
        marked = serialize_message(message)
        found = _find(marked, sentinels[-1].tobytes())
        if len(found) != 1 or len(marked) != len(base):
            raise LayoutError(f'a block of shape {shape} found {len(found)} times')
        located.append(Block(found[0], tuple(shape), dtype))
    template = Template(base, tuple(stamps), tuple(located))
    check_header = Header(stamp=Time(sec=1, nanosec=2), frame_id=frame_id)
    expected = make(check_header)
    for (put, _, _), values in zip(blocks, sentinels):
        put(expected, values)
    if not same_message(template.fill(check_header, *sentinels), expected):
        raise LayoutError('the filled template is not the message with those values')
    return template
