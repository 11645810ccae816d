"""
The declared topics (:mod:`buoy_mooring_ros.interface.topics`) rendered with rclpy.

:func:`message_class` imports a message type by its name, :func:`to_message` makes the
message object of a topic's plain fields (a field left out keeps the type's default),
:func:`qos_profile` the rclpy QoS of a declared one, :func:`plain_header` the plain
fields of an rclpy header.
"""

import functools
import importlib
from typing import Any, Dict, Mapping, Optional, Tuple

from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from std_msgs.msg import Header

from buoy_mooring_ros.interface import topics
from buoy_mooring_ros.interface.fields import Fields

_RELIABILITY = {topics.RELIABLE: ReliabilityPolicy.RELIABLE,
                topics.BEST_EFFORT: ReliabilityPolicy.BEST_EFFORT}
_DURABILITY = {topics.VOLATILE: DurabilityPolicy.VOLATILE,
               topics.TRANSIENT_LOCAL: DurabilityPolicy.TRANSIENT_LOCAL}


@functools.lru_cache(maxsize=None)
def message_class(type_name: str) -> Optional[type]:
    """Return the message class of ``type_name`` ('pkg/msg/Name'), or None if not installed."""
    package, interface, name = type_name.split('/')
    try:
        module = importlib.import_module(f'{package}.{interface}')
    except ImportError:
        return None
    return getattr(module, name)


def qos_profile(qos: topics.Qos) -> QoSProfile:
    """Return the rclpy QoSProfile of the declared ``qos`` (keep last)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=qos.depth,
                      reliability=_RELIABILITY[qos.reliability],
                      durability=_DURABILITY[qos.durability])


@functools.lru_cache(maxsize=None)
def _kinds(cls: type) -> Tuple[Dict[str, type], frozenset]:
    """Return ({field: element class} of the sequences of messages, the byte fields) of ``cls``."""
    elements, octets = {}, set()
    for name, slot in zip(cls.get_fields_and_field_types(), cls.SLOT_TYPES):
        value_type = getattr(slot, 'value_type', None)
        if value_type is not None and hasattr(value_type, 'namespaces'):
            elements[name] = message_class('/'.join([*value_type.namespaces, value_type.name]))
        if getattr(slot, 'typename', None) == 'octet':
            octets.add(name)
    return elements, frozenset(octets)


def fill(message: Any, values: Mapping[str, Any]) -> Any:
    """Set the fields ``values`` (nested plain values) of the rclpy ``message``; return it."""
    elements, octets = _kinds(type(message))
    for name, value in values.items():
        if isinstance(value, Mapping):
            fill(getattr(message, name), value)
        elif name in elements:
            kind = elements[name]
            setattr(message, name, [fill(kind(), item) for item in value])
        elif name in octets:
            setattr(message, name, bytes([value]))
        else:
            setattr(message, name, value)
    return message


def to_message(type_name: str, values: Mapping[str, Any]) -> Any:
    """Return the rclpy message of type ``type_name`` with the fields ``values``."""
    return fill(message_class(type_name)(), values)


def plain_header(header: Header) -> Fields:
    """Return the plain fields of the rclpy ``header``."""
    return {'stamp': {'sec': header.stamp.sec, 'nanosec': header.stamp.nanosec},
            'frame_id': header.frame_id}
