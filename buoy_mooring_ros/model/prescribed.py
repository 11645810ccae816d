"""
The host-driven buoy: its motion prescribed by pose samples (parameter ``buoy.motion``).

With ``buoy.motion: prescribed`` the buoy B no longer obeys its own equations of motion
(4.2)-(4.4): it follows a motion given by the host (a vessel simulator, the navigation
of a real buoy), and the lines respond to it.  The state keeps its layout (9.26).  The
kernels take the buoy where its motion is at t: :func:`on_motion` puts the buoy's rows
of the state (orientation coordinates, OG . b, omega . b, v^G . b) on the motion before
anything else is computed, so the lines see P_0 move with the buoy exactly as for a
free one (their q_j are relative to P_0 already), and the line loads on the buoy
(``buoy/mooring_wrench``) are those the host's buoy feels.  The buoy's rows of dy/dt
(:func:`buoy_rows`) are the motion's rates: kinematics (3.1)-(3.2) as for the free buoy,
``d(omega . b)/dt = C^T alpha`` and ``d(v^G . b)/dt = C^T a - omega x v^G`` (3.5), with
a, alpha the motion's acceleration and angular acceleration in the world frame N (the
omega x omega term of the first vanishes), C = [N C B]; the integrator's copy of these
rows follows the motion and is never read back.

The motion: pose samples (position of G, orientation, velocity of G and angular velocity,
world frame) become a C^1 motion by :func:`trajectory.plan`, the planner of the towing
end points: velocity piecewise linear in time (knots), acceleration piecewise constant,
speed bounded (``buoy.prescribed.max_speed``); at every sample the plan starts again
from the planned pose and twist at that time (C^1).  The orientation is planned the
same way on the rotation vector phi of the sample relative to the planned orientation
C_0 (world frame, ``buoy.prescribed.max_rate`` its rate bound): C = exp([phi]x) C_0, and
the rate of phi is taken as the angular velocity (exact to second order in the angle
turned per sample period).  Two other designs failed (seen in development): integrating
the motion's accelerations in the state drifted by centimetres within seconds (each
input change restarts the integrator from the Hermite interpolation of a step that
crossed the plan's kinks), and replanning from that integrated state amplified the
error by about 1.5 a sample at 50 Hz.
The sample's twist is the target's velocity (no finite differences); its stamp gives
the sample period (clipped as for the end points, :data:`trajectory.SAMPLE_PERIOD_RANGE`).

Bounded acceleration: each blend of the plan lasts half the sample period a, so the
acceleration is at most 2 ``max_speed`` / a (and 2 ``max_rate`` / a), whatever the
samples do: a sample that jumps is approached at the speed bound, at least one sample
period later.  When samples stop, the plan follows the last sample's velocity for one
sample period and comes to rest over a (the towing end points' phases 4-5): the buoy
holds.

Motions from the parameters (:class:`MotionSource`, ``sample(t) -> Pose``): the harmonic
motion of ``buoy.prescribed.amplitude`` (:class:`HarmonicMotion`) and the C^2 splines
through the samples of ``buoy.prescribed.file`` (:class:`SampledMotion`).  The
simulation layer samples them into the same :class:`BuoyTracker` as a host's samples,
each with its velocity, so the buoy follows them as it follows a host.  Units SI,
frames as stated.
"""

import math
from typing import NamedTuple, Optional, Protocol

import numpy as np
from scipy import interpolate
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline

from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model import trajectory
from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel

KNOTS = 6
"""Knots of one plan (:func:`trajectory.plan`): its phases 1-5."""


class Motion(NamedTuple):
    """The prescribed buoy motion as the kernels take it (world frame)."""

    active: bool                # the buoy's pose and rows of dy/dt come from this motion
    times: np.ndarray           # (2, K) knot times, s: row 0 translation, row 1 rotation
    velocities: np.ndarray      # (2, K, 3) knot velocity of G (m/s), angular velocity (rad/s)
    knots: np.ndarray           # (2,) knots in use
    start: np.ndarray           # (2, 3) G (m) and the rotation vector (rad) at times[:, 0]
    reference: np.ndarray       # (3, 3) C at the start of the plan (rotation vector 0)
    state: np.ndarray           # (size,) scratch: the state with the buoy on the motion
    rates: np.ndarray           # (2, 6) scratch: position, velocity; rotation vector, rate
    frames: np.ndarray          # (2, 3, 3) scratch: C on the motion, the planned turn


def free(size: int = 1) -> Motion:
    """Return the inactive motion (the buoy obeys (4.2)-(4.4)); ``size`` of the state."""
    return Motion(False, np.zeros((2, KNOTS)), np.zeros((2, KNOTS, 3)),
                  np.ones(2, dtype=np.int64), np.zeros((2, 3)), np.eye(3), np.zeros(size),
                  np.zeros((2, 6)), np.zeros((2, 3, 3)))


@kernel
def on_motion(motion: Motion, t: float, y: np.ndarray, angles: bool) -> np.ndarray:
    """
    Return the state ``y`` with the buoy's rows on the motion at ``t`` (s), or ``y`` itself.

    A free buoy (inactive motion): ``y``.  Otherwise ``motion.state``, overwritten by
    :func:`write_on_motion`.
    """
    if not motion.active:
        return y
    write_on_motion(motion, t, y, angles)
    return motion.state


@kernel
def write_on_motion(motion: Motion, t: float, y: np.ndarray, angles: bool) -> None:
    """
    Write the state ``y`` with the buoy's rows on the (active) motion at ``t`` (s).

    Into ``motion.state``: the lines' rows of ``y`` and the buoy's pose and twist of the
    motion: orientation coordinates (1-2-3 angles if ``angles``, else the quaternion) of
    C = exp([phi]x) C_0, OG . b, omega . b (omega the rate of phi) and v^G . b (2.5),
    (2.11).
    """
    k = 3 if angles else 4
    n_masses = (y.size - k - 9) // 6
    n_q = k + 3 + 3 * n_masses
    linear, angular = motion.rates[0], motion.rates[1]
    trajectory.motion_at(motion.start[0], motion.times[0], motion.velocities[0],
                         motion.knots[0], t, linear)
    trajectory.motion_at(motion.start[1], motion.times[1], motion.velocities[1],
                         motion.knots[1], t, angular)
    turn, c = motion.frames[1], motion.frames[0]
    rotation.matrix_from_rotation_vector(angular[:3], turn)
    for i in range(3):
        for m in range(3):
            c[i, m] = (turn[i, 0] * motion.reference[0, m] + turn[i, 1] * motion.reference[1, m]
                       + turn[i, 2] * motion.reference[2, m])
    out = motion.state
    out[:] = y
    orientation = rotation.angles_from_matrix(c) if angles else rotation.quaternion_from_matrix(c)
    for d in range(k):
        out[d] = orientation[d]
    for d in range(3):      # world to buoy components: C^T x
        out[k + d] = c[0, d] * linear[0] + c[1, d] * linear[1] + c[2, d] * linear[2]
        out[n_q + d] = c[0, d] * angular[3] + c[1, d] * angular[4] + c[2, d] * angular[5]
        out[n_q + 3 + d] = c[0, d] * linear[3] + c[1, d] * linear[4] + c[2, d] * linear[5]


@kernel
def rate_at(times: np.ndarray, velocities: np.ndarray, knots: int, t: float,
            out: np.ndarray) -> None:
    """
    Write velocity and acceleration at ``t`` (s) of piecewise-linear knots into ``out`` (6,).

    ``times`` (K,), ``velocities`` (K, 3) as in :func:`trajectory.motion_at` (the first
    ``knots`` in use); constant velocity, zero acceleration, outside the knots.  At a knot
    the acceleration is that of the interval after it.
    """
    if t < times[0] or knots == 1:
        k = 0 if t < times[0] else knots - 1
        for d in range(3):
            out[d] = velocities[k, d]
            out[3 + d] = 0.0
        return
    k = 0
    while k + 1 < knots and times[k + 1] <= t:
        k += 1
    if k == knots - 1:
        for d in range(3):
            out[d] = velocities[k, d]
            out[3 + d] = 0.0
        return
    duration = times[k + 1] - times[k]
    share = (t - times[k]) / duration
    for d in range(3):
        slope = (velocities[k + 1, d] - velocities[k, d]) / duration
        out[d] = velocities[k, d] + share * (velocities[k + 1, d] - velocities[k, d])
        out[3 + d] = slope


@helper
def buoy_rows(motion: Motion, t: float, c: np.ndarray, omega: np.ndarray, v: np.ndarray,
              rows: np.ndarray, scratch: np.ndarray) -> None:
    """
    Write the prescribed buoy's speed rows of dy/dt at ``t`` (s) into ``rows`` (6,).

    ``rows`` = [d(omega . b)/dt (rad/s^2), d(v^G . b)/dt (m/s^2)] = [C^T alpha,
    C^T a - omega x v^G] (3.5); ``c`` (3, 3) = [N C B] of the state, ``omega`` and ``v``
    (3,) its omega . b and v^G . b.  ``scratch`` (6,) is overwritten.
    """
    rate_at(motion.times[1], motion.velocities[1], motion.knots[1], t, scratch)
    for d in range(3):
        rows[d] = c[0, d] * scratch[3] + c[1, d] * scratch[4] + c[2, d] * scratch[5]
    rate_at(motion.times[0], motion.velocities[0], motion.knots[0], t, scratch)
    turning = (omega[1] * v[2] - omega[2] * v[1], omega[2] * v[0] - omega[0] * v[2],
               omega[0] * v[1] - omega[1] * v[0])
    for d in range(3):
        rows[3 + d] = (c[0, d] * scratch[3] + c[1, d] * scratch[4] + c[2, d] * scratch[5]
                       - turning[d])


class Pose(NamedTuple):
    """A pose and twist of the buoy, world frame: a sample, or the present state."""

    position: np.ndarray            # (3,) G, m
    rotation: np.ndarray            # (3, 3) C = [N C B]
    velocity: np.ndarray            # (3,) v^G, m/s
    angular_velocity: np.ndarray    # (3,) omega, rad/s


class BuoyTracker:
    """
    Turn buoy pose samples into the :class:`Motion` of the kernels; module docstring.

    Parameters
    ----------
    max_speed : float
        Speed bound of G (m/s), > 0.
    max_rate : float
        Bound of the angular speed (rad/s), > 0.

    """

    def __init__(self, max_speed: float, max_rate: float) -> None:
        self.max_speed, self.max_rate = float(max_speed), float(max_rate)
        self.sample_period = trajectory.DEFAULT_SAMPLE_PERIOD
        self._last_stamp: Optional[float] = None
        self._linear = trajectory.Trajectory.rest(0.0, np.zeros(3))
        self._angular = trajectory.Trajectory.rest(0.0, np.zeros(3))
        self._reference = np.eye(3)
        self.motion = free()

    def pose(self, t: float) -> Pose:
        """
        Return the planned pose and twist at ``t`` (s), world frame.

        The orientation is the planned rotation vector applied to the orientation at the
        start of the plan, as :func:`on_motion` computes it.
        """
        position, velocity = self._linear(t)
        turn, angular_velocity = self._angular(t)
        return Pose(position, rotation.rotation_vector_matrix(turn) @ self._reference,
                    velocity, angular_velocity)

    def start(self, t: float, present: Pose) -> Motion:
        """
        Start at ``t`` (s) from the ``present`` state: come to rest, no jump (hand-over).

        The velocities blend to zero over half the default sample period, as after a
        last sample; the buoy then holds until a sample arrives.
        """
        self._last_stamp = None
        self.sample_period = trajectory.DEFAULT_SAMPLE_PERIOD
        a = 0.5 * self.sample_period
        turn = rotation.rotation_vector_matrix(a * present.angular_velocity)
        coasting = Pose(present.position + a * present.velocity, turn @ present.rotation,
                        np.zeros(3), np.zeros(3))
        return self._plan(t, present, coasting)

    def update(self, t: float, sample: Pose, stamp: Optional[float] = None) -> bool:
        """
        Take a ``sample`` received at model time ``t`` (s).

        ``stamp`` (s, the sample's own time) measures the sample period; without it ``t``
        is used.  A sample not newer than the last one is ignored: returns False.
        Otherwise the motion from ``t`` on is planned again from the planned pose and
        twist at ``t`` (C^1) and True is returned.
        """
        stamp = float(t if stamp is None else stamp)
        if self._last_stamp is not None:
            interval = stamp - self._last_stamp
            if interval <= 0.0:
                return False
            self.sample_period = (float(np.clip(interval, *trajectory.SAMPLE_PERIOD_RANGE))
                                  if interval <= trajectory.STALE_AFTER
                                  else trajectory.DEFAULT_SAMPLE_PERIOD)
        self._last_stamp = stamp
        self._plan(t, self.pose(t), sample)
        return True

    def _plan(self, t: float, present: Pose, target: Pose) -> Motion:
        self._linear = trajectory.plan(t, present.position, present.velocity,
                                       target.position, target.velocity,
                                       self.sample_period, self.max_speed)
        turn = Rotation.from_matrix(target.rotation @ present.rotation.T).as_rotvec()
        self._angular = trajectory.plan(t, np.zeros(3), present.angular_velocity, turn,
                                        target.angular_velocity, self.sample_period,
                                        self.max_rate)
        self._reference = present.rotation
        self.motion = free()._replace(
            active=True, times=np.array([self._linear.times, self._angular.times]),
            velocities=np.array([self._linear.velocities, self._angular.velocities]),
            knots=np.full(2, KNOTS, dtype=np.int64),
            start=np.array([self._linear.position, np.zeros(3)]),
            reference=np.array(present.rotation, dtype=float))
        return self.motion


class MotionSource(Protocol):
    """A motion of the buoy from the parameters, fed to the :class:`BuoyTracker` as samples."""

    def sample(self, t: float) -> Pose:
        """Return the pose and twist (world frame) ``t`` (s) after the buoy became prescribed."""


class HarmonicMotion(NamedTuple):
    """
    G at x_0 + A (1 - cos(2 pi t / T)), the orientation held (``buoy.prescribed.amplitude``).

    It starts at rest at x_0 (no velocity step to ring the lines) and swings to
    x_0 + 2 A and back.  ``start``: the pose where the buoy became prescribed, x_0 (m)
    and the orientation; ``amplitude`` A (3,) m, world frame; ``period`` T (s)
    (``buoy.prescribed.period``).
    """

    start: Pose
    amplitude: np.ndarray
    period: float

    def sample(self, t: float) -> Pose:
        """Return the pose and twist at ``t`` (s) since the start (:class:`MotionSource`)."""
        omega = 2.0 * math.pi / self.period
        phase = omega * t
        return Pose(self.start.position + self.amplitude * (1.0 - math.cos(phase)),
                    self.start.rotation, self.amplitude * omega * math.sin(phase), np.zeros(3))


class SampledMotion:
    """
    The C^2 motion through pose samples (``buoy.prescribed.file``), world frame.

    G: :class:`scipy.interpolate.CubicSpline` through the positions (not-a-knot ends), its
    derivative the velocity.  The orientation C = Rz(yaw) Ry(pitch) Rx(roll)
    (``Rotation.from_euler('xyz', [roll, pitch, yaw])``, lower case: extrinsic x-y-z, the
    space-three 1-2-3 angles of (2.4)): :class:`scipy.spatial.transform.RotationSpline`,
    whose rotation vector from one sample to the next is a cubic of time (the shortest
    turn: a yaw that wraps at +-pi turns the short way), with angular rate and
    acceleration continuous.  That rate is in the buoy frame B (scipy composes C_i
    exp([phi]x) with phi in B; its documentation does not say, test_motion_file.py checks
    it), so omega = C times it.  Before the first time the first pose is held at rest,
    after the last time the last pose.

    Parameters
    ----------
    times : array_like, shape (n,)
        Sample times (s), strictly increasing, n >= 2.
    positions : array_like, shape (n, 3)
        G (m), world frame.
    angles : array_like, shape (n, 3)
        Roll, pitch and yaw (rad).

    """

    def __init__(self, times, positions, angles) -> None:
        self.times = np.asarray(times, dtype=float)
        positions = np.asarray(positions, dtype=float)
        rotations = Rotation.from_euler('xyz', angles)
        self._position = interpolate.CubicSpline(self.times, positions, axis=0)
        self._velocity = self._position.derivative()
        self._rotation = RotationSpline(self.times, rotations)
        self._ends = tuple(Pose(positions[i], rotations[i].as_matrix(), np.zeros(3),
                                np.zeros(3)) for i in (0, -1))

    def sample(self, t: float) -> Pose:
        """Return the pose and twist at ``t`` (s) since the start (:class:`MotionSource`)."""
        if t < self.times[0]:
            return self._ends[0]
        if t > self.times[-1]:
            return self._ends[1]
        c = self._rotation(t).as_matrix()
        return Pose(self._position(t), c, self._velocity(t), c @ self._rotation(t, 1))
