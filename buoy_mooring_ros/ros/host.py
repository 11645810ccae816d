"""
The node's host-driven buoy: ``buoy/prescribed_odom`` in, the samples' timeout watched.

docs/interface.md, "Host-driven buoy".  A sample (nav_msgs/Odometry, like ``buoy/odom``:
pose of G in ``world_frame``, twist in ``child_frame_id`` = ``buoy_frame``) is checked
in the executor thread by :func:`odometry` (frames, finite numbers, a unit quaternion;
else rejected and counted like any bad message,
:class:`~buoy_mooring_ros.ros.inputs.Rejections`) and handed to the simulation thread as
a command (:class:`HostSamples`): only the newest sample waiting is applied, so a host
faster than the publish tick costs one replan per tick.  There
:meth:`~buoy_mooring_ros.simulation.Simulation.prescribed_sample` replans the motion from
the present state.  A sample while ``buoy.motion`` is ``free`` is ignored with a warning;
while ``prescribed``, no sample for ``buoy.prescribed.timeout`` s of wall time warns once
(the buoy holds its last pose) until samples come again.  Units SI.
"""

import math
import threading
import time
from typing import Callable, Dict, Optional, Tuple

import numpy as np

from buoy_mooring_ros.model import prescribed
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.ros.inputs import check_frame
from buoy_mooring_ros.ros.inputs import header_seconds
from buoy_mooring_ros.ros.inputs import InputError
from buoy_mooring_ros.ros.inputs import WARNING_THROTTLE
from buoy_mooring_ros.simulation import Simulation

TOPIC = 'buoy/prescribed_odom'

QUATERNION_TOLERANCE = 0.01
"""A sample's orientation quaternion must have a norm within this of 1 (then normalized)."""

WATCH_PERIOD = 0.25
"""s (wall): how often the node looks for a sample timeout."""


def _finite(values, what: str) -> np.ndarray:
    array = np.array(values, dtype=float)
    if not np.all(np.isfinite(array)):
        raise InputError(f'{what} must be finite (got {array.tolist()})')
    return array


def odometry(message, world_frame: str, buoy_frame: str
             ) -> Tuple[prescribed.Pose, Optional[float]]:
    """
    Return (world-frame pose and twist, stamp s or None) of a ``buoy/prescribed_odom``.

    ``header.frame_id`` must be ``world_frame`` and ``child_frame_id`` ``buoy_frame``;
    the twist (in the buoy frame, as in ``buoy/odom``) is turned into world components
    with the sample's orientation.  Raises InputError naming the field.
    """
    check_frame(message.header.frame_id, [world_frame])
    if message.child_frame_id != buoy_frame:
        raise InputError(f'unknown child_frame_id "{message.child_frame_id}" (expected '
                         f'"{buoy_frame}": the twist is in the buoy frame)')
    pose, twist = message.pose.pose, message.twist.twist
    position = _finite([pose.position.x, pose.position.y, pose.position.z],
                       'pose.position')
    q = pose.orientation
    quaternion = _finite([q.x, q.y, q.z, q.w], 'pose.orientation')
    norm = float(np.linalg.norm(quaternion))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        raise InputError(f'pose.orientation must be a unit quaternion (norm {norm:.6g})')
    c = rotation.matrix_from_quaternion(quaternion / norm)
    velocity = _finite([twist.linear.x, twist.linear.y, twist.linear.z], 'twist.linear')
    angular = _finite([twist.angular.x, twist.angular.y, twist.angular.z], 'twist.angular')
    return (prescribed.Pose(position, c, c @ velocity, c @ angular),
            header_seconds(message.header))


class HostSamples:
    """
    Subscription side of the host's samples: commands for the simulation thread.

    ``submit(command)`` runs a command between two ticks; ``warn(text)`` logs a warning;
    ``timeout`` (s, wall) is ``buoy.prescribed.timeout``; ``clock`` the steady clock (s).
    """

    def __init__(self, sim: Simulation, submit: Callable, warn: Callable[[str], None],
                 timeout: float, clock: Callable[[], float] = time.monotonic) -> None:
        self._sim, self._submit, self._warn, self._clock = sim, submit, warn, clock
        self.timeout = float(timeout)
        self._lock = threading.Lock()
        self._waiting: Optional[Tuple[prescribed.Pose, Optional[float]]] = None
        self._last = clock()            # wall time of the last sample (or of the start)
        self._silent_warned = False
        self._warned: Dict[str, float] = {}

    def accept(self, sample: Tuple[prescribed.Pose, Optional[float]]) -> None:
        """Apply ``sample`` (from :func:`odometry`) from the next tick on."""
        with self._lock:
            queued = self._waiting is not None
            self._waiting = sample
            self._last = self._clock()
        if not queued:
            self._submit(self._apply)

    def _apply(self) -> None:
        """On the simulation thread: the newest waiting sample."""
        with self._lock:
            sample, self._waiting = self._waiting, None
        if sample is None:
            return
        if self._sim.buoy_motion != 'prescribed':
            self._throttled('free', f'{TOPIC}: sample ignored, buoy.motion is free (set it '
                                    'to prescribed to drive the buoy)')
            return
        self._silent_warned = False
        self._sim.prescribed_sample(*sample)

    def watch(self) -> None:
        """Timer callback: look for a timeout on the simulation thread."""
        self._submit(self._check_timeout)

    def _check_timeout(self) -> None:
        if self._sim.buoy_motion != 'prescribed':
            with self._lock:
                self._last = self._clock()
            self._silent_warned = False
            return
        with self._lock:
            silence = self._clock() - self._last
        if silence > self.timeout and not self._silent_warned:
            self._silent_warned = True
            self._warn(f'{TOPIC}: no sample for {silence:.1f} s (buoy.prescribed.timeout '
                       f'{self.timeout:g} s) while buoy.motion is prescribed: the buoy '
                       'holds its last pose')

    def _throttled(self, kind: str, text: str) -> None:
        now = self._clock()
        if now - self._warned.get(kind, -math.inf) >= WARNING_THROTTLE:
            self._warned[kind] = now
            self._warn(text)
