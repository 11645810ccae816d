"""
Smooth, speed-bounded end-point trajectory from streamed position samples.

A towing point or a moving anchor arrives as position samples (``lines/<line>/end_point``,
typically 10-50 Hz, sometimes late, repeated or missing).  The model needs a prescribed
motion ``t -> (position, velocity)`` of the end point P_{n+1} that is continuous in position
and velocity (an abrupt velocity step would show up as a tension spike through the
structural damping of eq. (7.5)).  This module turns the samples into such a motion.

Form of the motion: the velocity is piecewise linear in time between knots, the
position its integral (piecewise quadratic), so the motion is C^1 and the acceleration
piecewise constant.  Every knot velocity lies in the ball ``|v| <= max_speed``; a linear
blend of two vectors inside a ball stays inside it, so the speed bound holds at all times,
not only at the knots.

Plan made at each new sample (time t0, sample x, present p0 and v0 of the motion): the
target is assumed to move on at its estimated velocity ``v_t`` (from the last two
samples), and the motion

1. blends v0 -> v_c over ``a`` (half the sample period),
2. holds v_c for ``c >= 0`` (only when the target is far: the approach at ``max_speed``),
3. blends v_c -> v_t over ``a``, arriving on the moving target x + v_t (t - t0),
4. follows the target at v_t for one more sample period (a late or missing sample),
5. and blends v_t -> 0 over ``a``: without further samples the end point comes to rest.

Arriving on the target fixes v_c: with s = a + c the time from the start of phase 1 to
the middle of phase 3, ``(v_c - v_t) s = (x - p0) - (v0 - v_t) a / 2`` (the blends
contribute their mean velocity), and c is the smallest hold for which
``|v_c| <= max_speed``.  A target moving at constant velocity is then followed without
lag, and a single sample (``ros2 topic pub --once``) is reached and held at rest.  After
the target stops, the end point overshoots by at most about ``v_t`` times 1.5 sample
periods before the next (repeated) sample brings it back.

Units: s, m, m/s; positions and velocities are world-frame vectors of shape (3,).
"""

from dataclasses import dataclass
import math
from typing import Optional, Tuple

import numpy as np

from buoy_mooring_ros.model.compiled import kernel
SAMPLE_PERIOD_RANGE = (0.02, 0.1)
"""Assumed sample period (s) is the measured one clipped to this range (50 to 10 Hz)."""

DEFAULT_SAMPLE_PERIOD = 0.1
"""Sample period (s) assumed before two samples have been seen."""

STALE_AFTER = 0.5
"""A sample more than this (s) after the previous one starts from a resting target."""

TARGET_SPEED_SHARE = 0.9
"""The target velocity estimate is clipped to this share of ``max_speed`` (catch-up room)."""


@dataclass(frozen=True)
class Trajectory:
    """
    Motion with piecewise-linear velocity: knots ``times`` (k,) and ``velocities`` (k, 3).

    ``position`` (3,) m is the position at ``times[0]`` (s); the velocity is constant
    before the first and after the last knot.
    """

    position: np.ndarray
    times: np.ndarray
    velocities: np.ndarray

    @classmethod
    def rest(cls, t: float, position) -> 'Trajectory':
        """Return a motion at rest at ``position`` (3,) m from time ``t`` (s) on."""
        return cls(np.array(position, dtype=float), np.array([float(t)]), np.zeros((1, 3)))

    def __call__(self, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """Return position (3,) m and velocity (3,) m/s at time ``t`` (s), world frame."""
        out = np.empty(6)
        motion_at(self.position, self.times, self.velocities, self.times.size, float(t), out)
        return out[:3], out[3:]

    @property
    def t_end(self) -> float:
        """Return the time (s) of the last knot; from then on the velocity is constant."""
        return float(self.times[-1])


@kernel(counted=False)
def motion_at(position: np.ndarray, times: np.ndarray, velocities: np.ndarray, knots: int,
              t: float, out: np.ndarray) -> None:
    """
    Write position (m) and velocity (m/s) of a :class:`Trajectory` at ``t`` (s) into ``out`` (6,).

    ``position`` (3,) at ``times[0]``; the first ``knots`` entries of ``times`` (K,) and
    ``velocities`` (K, 3) are the knots (the rest is padding).  Piecewise-linear velocity,
    its integral the position; constant velocity before the first and after the last knot.
    """
    for d in range(3):
        out[d] = position[d]
    if t <= times[0]:
        for d in range(3):
            out[d] += velocities[0, d] * (t - times[0])
            out[3 + d] = velocities[0, d]
        return
    k = 0
    while k + 1 < knots and times[k + 1] <= t:
        duration = times[k + 1] - times[k]
        for d in range(3):
            out[d] += 0.5 * (velocities[k, d] + velocities[k + 1, d]) * duration
        k += 1
    if k == knots - 1:
        for d in range(3):
            out[d] += velocities[k, d] * (t - times[k])
            out[3 + d] = velocities[k, d]
        return
    share = (t - times[k]) / (times[k + 1] - times[k])
    for d in range(3):
        velocity = velocities[k, d] + share * (velocities[k + 1, d] - velocities[k, d])
        out[d] += 0.5 * (velocities[k, d] + velocity) * (t - times[k])
        out[3 + d] = velocity


def _clip(velocity: np.ndarray, speed: float) -> np.ndarray:
    norm = float(np.linalg.norm(velocity))
    return velocity if norm <= speed else velocity * (speed / norm)


def _approach_time(error: np.ndarray, target_velocity: np.ndarray, max_speed: float,
                   shortest: float) -> float:
    """Return the smallest s >= ``shortest`` with |v_t + error / s| <= max_speed (s)."""
    e2 = float(error @ error)
    if e2 == 0.0:
        return shortest
    # |v_t + e u|^2 = max_speed^2 with u = 1 / s: e2 u^2 + 2 (v_t . e) u + |v_t|^2 - v^2.
    b = float(target_velocity @ error)
    c = float(target_velocity @ target_velocity) - max_speed**2
    u = (-b + math.sqrt(max(b * b - e2 * c, 0.0))) / e2
    return max(shortest, 1.0 / u) if u > 0.0 else shortest


def plan(t0: float, position, velocity, target, target_velocity, sample_period: float,
         max_speed: float) -> Trajectory:
    """
    Return the motion from (``position``, ``velocity``) at ``t0`` onto a moving target.

    The target is at ``target`` (3,) m at ``t0`` (s) and moves at ``target_velocity``
    (3,) m/s; ``sample_period`` (s) is the expected time to the next sample and
    ``max_speed`` (m/s) the speed bound.  Phases 1-5 of the module docstring.  The
    ``velocity`` and ``target_velocity`` are clipped to ``max_speed``.
    """
    p0 = np.asarray(position, dtype=float)
    v0 = _clip(np.asarray(velocity, dtype=float), max_speed)
    v_t = _clip(np.asarray(target_velocity, dtype=float), TARGET_SPEED_SHARE * max_speed)
    a = 0.5 * sample_period
    error = (np.asarray(target, dtype=float) - p0) - 0.5 * a * (v0 - v_t)
    s = _approach_time(error, v_t, max_speed, a)
    v_c = _clip(v_t + error / s, max_speed)
    c = s - a
    times = t0 + np.cumsum([0.0, a, c, a, sample_period, a])
    velocities = np.array([v0, v_c, v_c, v_t, v_t, np.zeros(3)])
    return Trajectory(p0, times, velocities)


class EndPointTracker:
    """
    Turn end-point samples into a :class:`Trajectory` (callable ``t -> (p, v)``).

    Parameters
    ----------
    t : float
        Start time (s).
    position : array_like, shape (3,)
        Initial end-point position, world frame, m.
    max_speed : float
        Speed bound of the motion (m/s), > 0.

    """

    def __init__(self, t: float, position, max_speed: float) -> None:
        if not max_speed > 0.0:
            raise ValueError(f'max_speed: must be > 0 (got {max_speed})')
        self.max_speed = float(max_speed)
        self.trajectory = Trajectory.rest(t, position)
        self._last: Optional[Tuple[float, np.ndarray]] = None
        self.sample_period = DEFAULT_SAMPLE_PERIOD

    def __call__(self, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """Return position (3,) m and velocity (3,) m/s at ``t`` (s), world frame."""
        return self.trajectory(t)

    def update(self, t: float, sample, stamp: Optional[float] = None) -> bool:
        """
        Take a sample ``sample`` (3,) m received at model time ``t`` (s).

        ``stamp`` (s) is the sample's own time (its header stamp), used to measure the
        target's velocity and the sample period; without it ``t`` is used.  A sample
        not newer than the last one (late or repeated stamp) is ignored: returns False.
        Otherwise the motion from ``t`` on is replanned (the motion before ``t`` is
        unchanged) and True is returned.
        """
        stamp = float(t if stamp is None else stamp)
        sample = np.array(sample, dtype=float)
        target_velocity = np.zeros(3)
        if self._last is not None:
            last_stamp, last_sample = self._last
            interval = stamp - last_stamp
            if interval <= 0.0:
                return False
            if interval <= STALE_AFTER:
                target_velocity = (sample - last_sample) / interval
                self.sample_period = float(np.clip(interval, *SAMPLE_PERIOD_RANGE))
            else:
                self.sample_period = DEFAULT_SAMPLE_PERIOD
        self._last = (stamp, sample)
        position, velocity = self.trajectory(t)
        self.trajectory = plan(t, position, velocity, sample, target_velocity,
                               self.sample_period, self.max_speed)
        return True
