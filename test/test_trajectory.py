"""End-point trajectory from samples (buoy_mooring_ros.model.trajectory): bounds and tracking."""
import numpy as np
import pytest

from buoy_mooring_ros.model import trajectory

pytestmark = pytest.mark.model

MAX_SPEED = 2.0  # m/s


def sample_motion(motion, t0: float, t1: float, n: int = 4001):
    """Return times, positions (n, 3) and velocities (n, 3) of ``motion`` on [t0, t1]."""
    times = np.linspace(t0, t1, n)
    positions, velocities = zip(*(motion(t) for t in times))
    return times, np.array(positions), np.array(velocities)


def stream(tracker, times, path, stamped=True):
    """Feed samples path(t) at ``times`` to ``tracker``; return the plans made."""
    plans = []
    for t in times:
        tracker.update(t, path(t), stamp=t if stamped else None)
        plans.append(tracker.trajectory)
    return plans


def test_single_far_sample_is_reached_at_bounded_speed_and_held():
    tracker = trajectory.EndPointTracker(0.0, [0.0, 0.0, 0.0], MAX_SPEED)
    assert tracker.update(0.0, [10.0, 0.0, 0.0])
    times, positions, velocities = sample_motion(tracker, 0.0, 10.0)
    speed = np.linalg.norm(velocities, axis=1)
    assert speed.max() <= MAX_SPEED * (1 + 1e-12)
    np.testing.assert_allclose(positions[-1], [10.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(velocities[-1], 0.0, atol=1e-12)
    # Not slower than needed: at the bound for most of the way (10 m at 2 m/s is 5 s).
    assert tracker.trajectory.t_end < 5.0 + 0.5


def test_motion_is_continuous_in_position_and_velocity():
    tracker = trajectory.EndPointTracker(0.0, [0.0, 0.0, 0.0], MAX_SPEED)
    tracker.update(0.0, [1.0, 2.0, 0.5])
    times, positions, velocities = sample_motion(tracker, 0.0, 3.0, 30001)
    dt = times[1] - times[0]
    # The position is the integral of the velocity (trapezoid rule, exact up to the kinks).
    integral = positions[0] + np.concatenate([np.zeros((1, 3)), np.cumsum(
        0.5 * (velocities[1:] + velocities[:-1]) * dt, axis=0)])
    np.testing.assert_allclose(positions, integral, atol=1e-6)
    # No velocity jumps: the acceleration is bounded by max_speed over half a period.
    largest_acceleration = 2.0 * MAX_SPEED / (0.5 * trajectory.DEFAULT_SAMPLE_PERIOD)
    assert np.abs(np.diff(velocities, axis=0)).max() <= largest_acceleration * dt * (1 + 1e-9)


def test_replanning_keeps_position_and_velocity_continuous():
    tracker = trajectory.EndPointTracker(0.0, [0.0, 0.0, 0.0], MAX_SPEED)
    tracker.update(0.0, [3.0, 0.0, 0.0], stamp=0.0)
    before = tracker(0.37)
    tracker.update(0.37, [0.0, 3.0, 0.0], stamp=0.37)
    after = tracker(0.37)
    np.testing.assert_allclose(after[0], before[0], atol=1e-12)
    np.testing.assert_allclose(after[1], before[1], atol=1e-12)


@pytest.mark.parametrize('rate', [10.0, 20.0, 50.0])
def test_constant_velocity_target_is_followed_without_lag(rate):
    velocity = np.array([0.8, -0.3, 0.1])

    def path(t):
        return np.array([1.0, 2.0, 3.0]) + velocity * t

    tracker = trajectory.EndPointTracker(0.0, path(0.0), MAX_SPEED)
    times = np.arange(0.0, 5.0, 1.0 / rate)
    stream(tracker, times, path)
    # After a few samples the end point is on the target and moves with it.
    for t in times[-20:]:
        position, motion_velocity = tracker(t)
        np.testing.assert_allclose(motion_velocity, velocity, atol=1e-9)
    position, _ = tracker(times[-1])
    np.testing.assert_allclose(position, path(times[-1]), atol=1e-9)


def test_jittered_samples_track_within_a_small_error_and_stay_bounded():
    rng = np.random.default_rng(1)
    velocity = np.array([1.5, 0.0, 0.0])
    times = np.cumsum(rng.uniform(0.02, 0.1, 200))
    tracker = trajectory.EndPointTracker(times[0], velocity * times[0], MAX_SPEED)
    stream(tracker, times, lambda t: velocity * t, stamped=True)
    _, positions, velocities = sample_motion(tracker, times[0], times[-1], 20001)
    assert np.linalg.norm(velocities, axis=1).max() <= MAX_SPEED * (1 + 1e-12)
    position, _ = tracker(times[-1])
    assert np.linalg.norm(position - velocity * times[-1]) < 0.1 * 1.5


def test_late_and_repeated_samples_are_ignored():
    tracker = trajectory.EndPointTracker(0.0, [0.0, 0.0, 0.0], MAX_SPEED)
    assert tracker.update(1.0, [1.0, 0.0, 0.0], stamp=5.0)
    plan = tracker.trajectory
    assert not tracker.update(1.1, [2.0, 0.0, 0.0], stamp=5.0)      # repeated stamp
    assert not tracker.update(1.2, [3.0, 0.0, 0.0], stamp=4.0)      # late
    assert tracker.trajectory is plan


def test_samples_that_stop_bring_the_end_point_to_rest_near_the_last_sample():
    velocity = np.array([1.0, 0.0, 0.0])
    tracker = trajectory.EndPointTracker(0.0, [0.0, 0.0, 0.0], MAX_SPEED)
    times = np.arange(0.0, 2.0, 0.05)
    stream(tracker, times, lambda t: velocity * t)
    position, rest = tracker(times[-1] + 5.0)
    np.testing.assert_allclose(rest, 0.0, atol=1e-12)
    overshoot = position[0] - velocity[0] * times[-1]
    assert 0.0 <= overshoot <= 1.5 * 0.05 * velocity[0] * 2 + 1e-9


def test_target_faster_than_the_bound_is_followed_at_the_bound():
    tracker = trajectory.EndPointTracker(0.0, [0.0, 0.0, 0.0], MAX_SPEED)
    times = np.arange(0.0, 3.0, 0.05)
    stream(tracker, times, lambda t: np.array([5.0 * t, 0.0, 0.0]))
    _, _, velocities = sample_motion(tracker, 0.0, 3.0)
    assert np.linalg.norm(velocities, axis=1).max() <= MAX_SPEED * (1 + 1e-12)


def test_without_stamps_arrival_times_measure_the_velocity():
    velocity = np.array([0.0, 0.5, 0.0])
    tracker = trajectory.EndPointTracker(0.0, [0.0, 0.0, 0.0], MAX_SPEED)
    times = np.arange(0.0, 3.0, 0.04)
    stream(tracker, times, lambda t: velocity * t, stamped=False)
    np.testing.assert_allclose(tracker(times[-1])[1], velocity, atol=1e-9)


def test_bad_speed_bound_is_rejected():
    with pytest.raises(ValueError, match='max_speed'):
        trajectory.EndPointTracker(0.0, [0.0, 0.0, 0.0], 0.0)
