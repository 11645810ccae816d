"""
A rosbag2 of an offline run: the node's topics, as ``ros2 bag record -o NAME`` writes.

``buoy-mooring-sim run ... --bag NAME`` writes the directory ``NAME/`` (``metadata.yaml``
and one storage file, MCAP by default or SQLite 3) with the topics the node publishes,
from their one declaration (:data:`buoy_mooring_ros.interface.topics.TOPICS`: names,
message types, QoS and fields; docs/interface.md, "Published topics"), under their
names in the root namespace:

* every output: the topics of a tick (``/buoy/pose``, ``/buoy/odom``,
  ``/buoy/mooring_wrench``, per line ``/lines/<line>/nodes``, ``.../tensions``,
  ``.../fairlead_force`` and ``.../length``, ``/markers``, ``/clock``, and ``/tf`` with
  ``publish_tf``);
* at the first output: the fixed things (``/markers/fixed``, and ``/tf_static`` with
  ``publish_tf_static``), as the node publishes them at start-up (the end points of an
  offline run never move);
* ``/mooring_events``: the slack and snap events found in the tensions of the outputs
  by an :class:`~buoy_mooring_ros.model.events.EventDetector` (the detector of
  ``--events``), the node's messages: one per event time among the events of one
  output, stamped with that time, written after the output's state topics with its time
  as the receive time (a snap's stamp, its peak, is earlier); the snaps whose window is
  open at the end are written on :meth:`BagWriter.close`, received at the last output's
  time.

``/diagnostics`` is not written: its content is the node's wall-clock run.  Stamps are
those of the node with ``publish_clock: true``: the simulated time from 0, the same in
every header of one output, on ``/clock`` and as the bag's receive time.  The markers'
colour scale is the node's: twice the largest tension of the first output.

The messages are made with the pure-Python ``rosbags`` library and its ROS 2 Jazzy type
store (same type names and hashes as a Jazzy graph), imported only when a bag is
written: :func:`to_message` renders the declared fields (a field left out gets the
type's default, as in rclpy).  Units SI, world frame unless said.
"""

from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence

import numpy as np

from buoy_mooring_ros.interface import fields
from buoy_mooring_ros.interface import markers
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import topics
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.events import Event
from buoy_mooring_ros.model.events import EventDetector
from buoy_mooring_ros.model.system import SystemConfig

STORAGES = ('mcap', 'sqlite3')
"""Storage formats of ``--bag-storage``, as ``ros2 bag record -s`` names them."""

FORMAT_VERSION = 9
"""rosbag2 metadata version of ROS 2 Jazzy's ``ros2 bag record``."""

DEFAULTS = {'geometry_msgs/msg/Quaternion': {'w': 1.0}}
"""Fields whose default in the message definition is not zero (rosbags has no defaults)."""

_DTYPES = {'bool': np.bool_, 'byte': np.uint8, 'char': np.uint8, 'uint8': np.uint8,
           'int8': np.int8, 'uint16': np.uint16, 'int16': np.int16, 'uint32': np.uint32,
           'int32': np.int32, 'uint64': np.uint64, 'int64': np.int64,
           'float32': np.float32, 'float64': np.float64}
"""numpy dtypes of the primitive arrays of rosbags' messages, by ROS type name."""

RECORDED = (topics.TICK, topics.FIXED)
"""Rates of the declared topics that the bag writes besides ``/mooring_events``."""


class BagError(RuntimeError):
    """The bag cannot be written (the directory exists, ``rosbags`` is missing)."""


def _rosbags() -> Any:
    """Return the ``rosbags`` modules used here, or raise BagError naming the install."""
    try:
        from rosbags import interfaces
        from rosbags.rosbag2 import StoragePlugin
        from rosbags.rosbag2 import Writer
        from rosbags.typesys import get_typestore
        from rosbags.typesys import Stores
    except ImportError:
        raise BagError('--bag needs the Python package rosbags '
                       '(pip install "buoy_mooring_ros[bag]")') from None
    return interfaces, StoragePlugin, Writer, get_typestore(Stores.ROS2_JAZZY)


def to_message(store: Any, type_name: str, values: Optional[Mapping[str, Any]] = None) -> Any:
    """
    Return the rosbags message of ``type_name`` (in ``store``) with the fields ``values``.

    ``values`` are plain values (:mod:`buoy_mooring_ros.interface.fields`); a field left
    out gets its type's default: zero, empty, :data:`DEFAULTS`.
    """
    values = {**DEFAULTS.get(type_name, {}), **(values or {})}
    _, definitions = store.fielddefs[type_name]
    return store.types[type_name](**{
        name: _value(store, node, args, values.get(name)) for name, (node, args) in definitions})


def _value(store: Any, node: Any, args: Any, value: Any) -> Any:
    """Return the rosbags value of a field of kind (``node``, ``args``) from ``value``."""
    from rosbags.interfaces import Nodetype

    if node == Nodetype.BASE:
        kind = args[0]
        if kind == 'string':
            return '' if value is None else value
        if kind in ('float32', 'float64'):
            return 0.0 if value is None else float(value)
        if kind == 'bool':
            return bool(value)
        return 0 if value is None else int(value)
    if node == Nodetype.NAME:
        return to_message(store, args, value)
    (item_node, item_args), size = args
    count = size if node == Nodetype.ARRAY else 0
    if item_node == Nodetype.BASE and item_args[0] != 'string':
        dtype = _DTYPES[item_args[0]]
        return np.zeros(count, dtype) if value is None else np.asarray(value, dtype)
    items = [None] * count if value is None else value
    return [_value(store, item_node, item_args, item) for item in items]


class BagWriter:
    """
    Write one output of a run at a time into a new rosbag2 directory; see the module.

    Parameters
    ----------
    path : str or Path
        The bag directory to create; it must not exist (as for ``ros2 bag record -o``).
    system : SystemConfig
        The system of the run: its lines, frames (``world_frame``, ``buoy_frame``), buoy
        radius, anchors, water depth and ``publish_tf``, ``publish_tf_static``.
    line_lengths : callable
        ``line_lengths(t)``: the unstretched length out (m) of each line at ``t`` (s), in
        the order of the lines (:meth:`MooringModel.line_lengths`).
    storage : str
        One of :data:`STORAGES`.
    events : EventDetector, optional
        A fresh detector over the same lines: with it the bag has ``/mooring_events``.

    Notes
    -----
    Use as a context manager, or call :meth:`close`; a bag that is not closed has no
    ``metadata.yaml``.

    """

    def __init__(self, path, system: SystemConfig,
                 line_lengths: Callable[[float], Sequence[float]], storage: str = 'mcap',
                 events: Optional[EventDetector] = None) -> None:
        if storage not in STORAGES:
            raise BagError(f'unknown bag storage "{storage}" (one of: {", ".join(STORAGES)})')
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f'{self.path}: exists already (a bag is written to a new directory)')
        interfaces, plugins, writer_class, self.store = _rosbags()
        self.system, self.line_lengths = system, line_lengths
        self.lines = [line.name for line in system.lines]
        self.world_frame = parameters.parameter(system.params, 'world_frame')
        self.buoy_frame = parameters.parameter(system.params, 'buoy_frame')
        plugin = plugins.MCAP if storage == 'mcap' else plugins.SQLITE3
        self.writer = writer_class(self.path, version=FORMAT_VERSION, storage_plugin=plugin)
        never = interfaces.QosTime(0, 0)   # the rmw default: no deadline, lifespan, lease

        def qos(declared: topics.Qos) -> Any:
            return interfaces.Qos(
                interfaces.QosHistory.KEEP_LAST, declared.depth,
                {topics.RELIABLE: interfaces.QosReliability.RELIABLE,
                 topics.BEST_EFFORT: interfaces.QosReliability.BEST_EFFORT}[declared.reliability],
                {topics.VOLATILE: interfaces.QosDurability.VOLATILE,
                 topics.TRANSIENT_LOCAL: interfaces.QosDurability.TRANSIENT_LOCAL}[
                    declared.durability],
                never, never, interfaces.QosLiveliness.AUTOMATIC, never, False)

        on = {'publish_clock': True}   # the stamps are those of publish_clock: true
        self.topics = [topic for topic in topics.TOPICS if topic.rate in RECORDED and (
            topic.setting is None or on.get(topic.setting)
            or parameters.parameter(system.params, topic.setting))]
        self.events, self._received = events, 0
        if events is not None:
            self.topics.append(topics.BY_KEY['mooring_events'])
        self.writer.open()
        self.connections: Dict[str, Any] = {
            name: self.writer.add_connection(name, topic.type, typestore=self.store,
                                             offered_qos_profiles=[qos(topic.qos)])
            for topic in self.topics for name in self._names(topic)}
        self.tension_reference: Optional[float] = None

    @staticmethod
    def _absolute(name: str) -> str:
        return name if name.startswith('/') else f'/{name}'

    def _names(self, topic: topics.Topic) -> List[str]:
        """Return the bag's names of ``topic`` (the root namespace's)."""
        return [self._absolute(name) for name in topic.names(self.lines)]

    def __enter__(self) -> 'BagWriter':
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def close(self) -> None:
        """Finish the bag: write the snaps of the open windows and ``metadata.yaml``."""
        if self.writer is not None:
            if self.events is not None:
                self._write_events(self.events.finish(), self._received)
            self.writer.close()
            self.writer = None

    # ------------------------------------------------------------ messages
    def _write(self, name: str, received: int, message: Mapping[str, Any]) -> None:
        """Write the plain ``message`` on topic ``name``, received at ``received`` (ns)."""
        connection = self.connections[name]
        self.writer.write(connection, received, self.store.serialize_cdr(
            to_message(self.store, connection.msgtype, message), connection.msgtype))

    def _header(self, t: float) -> fields.Fields:
        return fields.header(t, self.world_frame)

    def _write_events(self, found: Sequence[Event], received: int) -> None:
        """Write the messages of the events ``found`` with receive time ``received`` (ns)."""
        topic = topics.BY_KEY['mooring_events']
        for message in topic.fields(found, self._header):
            self._write(self._absolute(topic.name), received, message)

    def write(self, snap: outputs.Snapshot) -> None:
        """Write the messages of one output ``snap`` (simulated time ``snap.t`` s)."""
        header = self._header(snap.t)
        received = header['stamp']['sec'] * 1_000_000_000 + header['stamp']['nanosec']
        first = self.tension_reference is None
        if first:
            self.tension_reference = markers.tension_reference(snap)
        tick = topics.Tick(snap, header, self.buoy_frame, markers.buoy_shape(self.system.buoy),
                           self.tension_reference, (),
                           dict(zip(self.lines, self.line_lengths(snap.t))))
        fixed = topics.Fixed(header, markers.anchors(self.system, ()),
                             self.system.water.depth, markers.extent(self.system), False)
        for topic in self.topics:
            if topic.rate == topics.TICK:
                for line, name in zip(self.lines if topic.per_line else [None],
                                      self._names(topic)):
                    self._write(name, received, topic.fields(tick, line))
            elif topic.rate == topics.FIXED and first:
                self._write(self._names(topic)[0], received, topic.fields(fixed))
        self._received = received
        if self.events is not None:
            self._write_events(self.events.observe(snap), received)
