"""
The node's input messages: checked, turned into plain values, or rejected and counted.

docs/interface.md, "Subscribed topics" and "Rejected messages".  The subscription
callbacks run in the executor's threads: each one hands its message to
:class:`InputChecks`, which returns the values to latch for the simulation thread
(:class:`~buoy_mooring_ros.ros.loop.SimulationLoop`) or raises
:class:`~buoy_mooring_ros.ros.InputError` naming the problem, and then to
:class:`Rejections`, which counts it and logs a warning at most once per
:data:`WARNING_THROTTLE` per topic and kind of problem.

Threads: both classes are called from any executor thread.  What they share is behind a
lock of their own: the wave theory of :class:`InputChecks` (a run-time parameter, set by
the parameter callback), the count and the throttle times of :class:`Rejections` (the
count is read by the simulation thread for ``/diagnostics``).  Units SI, world frame.
"""

import math
import threading
import time
from typing import Callable, Dict, Optional, Sequence, Tuple

from geometry_msgs.msg import Point
from geometry_msgs.msg import Vector3
import numpy as np
from std_msgs.msg import Float64MultiArray
from std_msgs.msg import Header

from buoy_mooring_ros.interface import limits
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model import waves

WARNING_THROTTLE = 2.0
"""A rejected input of one kind on one topic is logged at most once per this (s, wall)."""

WAVE_CACHE = 32
"""Sea-state messages whose check result is kept: a stream that repeats itself (or a flood)
costs a dictionary look-up per message, not a wave-number solve per row."""

WAVE_FIELDS = 4
"""Columns of a ``waves`` row: height H (m), period T (s), direction (rad), phase (rad)."""


class InputError(ValueError):
    """An input message is malformed; ``str(error)`` says what is wrong."""


def _finite(values: np.ndarray, what: str) -> np.ndarray:
    if not np.all(np.isfinite(values)):
        raise InputError(f'{what} must be finite (got {values.tolist()})')
    return values


def vector(v: Vector3, what: str) -> np.ndarray:
    """Return a Vector3 as a finite array (3,), or raise InputError naming ``what``."""
    return _finite(np.array([v.x, v.y, v.z], dtype=float), what)


def point(p: Point, what: str) -> np.ndarray:
    """Return a Point as a finite array (3,), or raise InputError naming ``what``."""
    return _finite(np.array([p.x, p.y, p.z], dtype=float), what)


def _checked(validator: Callable, *args):
    """Return ``validator(*args)`` (a config check), its ConfigError as an InputError."""
    try:
        return validator(*args)
    except schema.ConfigError as error:
        raise InputError(str(error)) from None


def check_frame(frame_id: str, allowed: Sequence[str]) -> str:
    """Return ``frame_id`` if it is one of ``allowed``, else raise InputError."""
    if frame_id not in allowed:
        raise InputError(f'unknown frame_id "{frame_id}" (expected '
                         + ' or '.join(f'"{f}"' for f in allowed) + ')')
    return frame_id


def wave_rows(message: Float64MultiArray, depth: Optional[float] = None,
              gravity: float = 9.81, theory: str = 'airy') -> np.ndarray:
    """
    Return the sea state of a ``waves`` message as a validated (k, 4) array.

    ``layout.dim`` must be [component (k), field (4)] with ``data`` holding exactly
    k * 4 values after ``layout.data_offset``; the rows are checked like the parameter
    ``waves.components`` (:func:`limits.wave_table`: finite, H >= 0 m, T within the
    periods of sea waves, and given the ``depth`` m, H within the breaking limit).
    """
    dims = message.layout.dim
    if len(dims) != 2 or dims[1].size != WAVE_FIELDS:
        shape = [(d.label, d.size) for d in dims]
        raise InputError(f'layout.dim must be [component (k), field (4)] (got {shape})')
    data = np.asarray(message.data, dtype=float)[message.layout.data_offset:]
    rows = dims[0].size
    if data.size != rows * WAVE_FIELDS:
        raise InputError(f'{rows} components need {rows * WAVE_FIELDS} values after '
                         f'data_offset (got {data.size})')
    try:
        return limits.wave_table('waves', data, depth, gravity, theory)
    except schema.ConfigError as error:
        raise InputError(str(error)) from None


def header_seconds(header: Header) -> Optional[float]:
    """Return the header stamp in seconds, or None when it is zero (not set)."""
    if header.stamp.sec == 0 and header.stamp.nanosec == 0:
        return None
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


class InputChecks:
    """
    The checks of the four inputs; see the module docstring.

    Parameters
    ----------
    world_frame, buoy_frame : str
        The frame ids (parameters ``world_frame``, ``buoy_frame``).
    depth : float
        Water depth (m): sea states within its breaking limit, end points in the column.
    gravity : float
        Gravitational acceleration (m/s^2), to check a sea state as the model builds it.
    theory : str
        Present ``waves.theory``; changed with :meth:`set_theory`.
    limits : LoadLimits, optional
        Largest wrench (:func:`limits.load_limits`); None checks finiteness only.

    Notes
    -----
    Each input is checked by the validator of its kind in
    :mod:`~buoy_mooring_ros.interface.limits`, the one that the parameter file and run-time
    parameter updates go through (docs/interface.md).

    """

    def __init__(self, world_frame: str, buoy_frame: str, depth: float, gravity: float,
                 theory: str, limits: Optional[limits.LoadLimits] = None) -> None:
        self.world_frame, self.buoy_frame = world_frame, buoy_frame
        self._depth, self._gravity = float(depth), float(gravity)
        self._limits = limits
        self._wave_checks: Dict[tuple, object] = {}
        self._lock = threading.Lock()
        self._theory = theory

    def set_theory(self, theory: str) -> None:
        """Check later sea states with ``theory`` (``waves.theory`` changed at run time)."""
        with self._lock:
            self._theory = theory

    def waves(self, message) -> np.ndarray:
        """Return the (k, 4) rows [H m, T s, direction rad, phase rad] of a ``waves`` message."""
        with self._lock:
            theory = self._theory
        dims = tuple((d.size, d.stride) for d in message.layout.dim)
        key = (theory, dims, message.layout.data_offset,
               np.asarray(message.data, dtype=float).tobytes())
        with self._lock:
            result = self._wave_checks.get(key)
        if result is None:
            try:
                result = self._check_waves(message, theory)
            except InputError as error:
                result = error
            with self._lock:
                if len(self._wave_checks) >= WAVE_CACHE:
                    self._wave_checks.pop(next(iter(self._wave_checks)))
                self._wave_checks[key] = result
        if isinstance(result, InputError):
            raise InputError(str(result))
        return result.copy()

    def _check_waves(self, message, theory: str) -> np.ndarray:
        rows = wave_rows(message, self._depth, self._gravity, theory)
        try:   # the field is built (and so checked) here; the simulation builds its own
            with np.errstate(all='raise'):
                waves.FluidField(rows, theory, self._depth, self._gravity)
        except (ValueError, ArithmeticError) as error:
            raise InputError(f'waves: no sea state from these rows ({error})') from None
        return rows

    def current(self, message) -> np.ndarray:
        """Return the velocity (3,) m/s of a ``current`` message (Vector3Stamped)."""
        check_frame(message.header.frame_id, [self.world_frame])
        return _checked(limits.check_current, 'vector', vector(message.vector, 'vector'))

    def wrench(self, message) -> Tuple[np.ndarray, np.ndarray, str]:
        """Return (force (3,) N, torque (3,) N m, 'world' or 'buoy') of a ``buoy/wrench``."""
        frame = check_frame(message.header.frame_id, [self.world_frame, self.buoy_frame])
        force = vector(message.wrench.force, 'wrench.force')
        torque = vector(message.wrench.torque, 'wrench.torque')
        if self._limits is not None:
            force, torque = _checked(limits.check_external_load, force, torque,
                                     self._limits, ('wrench.force', 'wrench.torque'))
        return force, torque, 'world' if frame == self.world_frame else 'buoy'

    def end_point(self, message) -> Tuple[np.ndarray, Optional[float]]:
        """Return (position (3,) m, stamp s or None) of a ``lines/<line>/end_point``."""
        check_frame(message.header.frame_id, [self.world_frame])
        position = _checked(limits.check_end_point, 'point', point(message.point, 'point'),
                            self._depth)
        return position, header_seconds(message.header)


class Rejections:
    """
    Count of the rejected input messages, with throttled warnings.

    Parameters
    ----------
    warn : callable
        ``warn(text)`` logs a warning (the node's logger).
    resolve : callable
        ``resolve(topic)`` returns the topic's full name, for the warning.
    clock : callable
        Steady clock (s); :func:`time.monotonic`.

    """

    def __init__(self, warn: Callable[[str], None], resolve: Callable[[str], str] = str,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self._warn, self._resolve, self._clock = warn, resolve, clock
        self._lock = threading.Lock()
        self._count = 0
        self._warned: Dict[Tuple[str, str], float] = {}

    @property
    def count(self) -> int:
        """Return the number of messages rejected since start-up."""
        with self._lock:
            return self._count

    def reject(self, topic: str, error: Exception) -> bool:
        """Count a message on ``topic`` rejected for ``error``; return True if it was logged."""
        reason = str(error)
        key = (topic, reason.split(' (got')[0])
        now = self._clock()
        with self._lock:
            self._count += 1
            log = now - self._warned.get(key, -math.inf) >= WARNING_THROTTLE
            if log:
                self._warned[key] = now
        if log:
            self._warn(f'rejected a message on {self._resolve(topic)}: {reason}; the '
                       'simulation goes on with the last good input')
        return log


def checked(check: Callable, rejections: Rejections, topic: str,
            accept: Callable) -> Callable:
    """
    Return a subscription callback: ``accept(check(message))``, or a counted rejection.

    ``check`` is one of :class:`InputChecks`' methods (it raises
    :class:`~buoy_mooring_ros.ros.InputError` for a bad message).
    """
    def callback(message) -> None:
        try:
            value = check(message)
        except InputError as error:
            rejections.reject(topic, error)
            return
        accept(value)
    return callback
