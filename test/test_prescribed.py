"""
The host-driven buoy (model/prescribed.py, ``buoy.motion: prescribed``): the lines alone.

Checks, on §10.1's elastic catenary (config/paper_10_1_catenary.yaml, test_paper_10_1.py)
unless said otherwise: the planned motion's rates are those of its knots; a prescribed
buoy held still at the free equilibrium pose keeps the static solve's wrench and Irvine's
tensions although its own loads no longer balance; a slow prescribed surge follows the
quasi-static curve of force against offset; the free model's own buoy motion fed back as
the prescribed motion gives the free model's tensions (mooring alone = coupled system);
the hand-over free <-> prescribed keeps the state; the Jacobian has no buoy rows then;
the harmonic motion of the parameters is followed.
"""
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import optimize

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import catenary
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import jacobian
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import prescribed
from buoy_mooring_ros.model import trajectory
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.simulation import Simulation

pytestmark = pytest.mark.model

PAPER_10_1 = Path(__file__).resolve().parents[1] / 'config' / 'paper_10_1_catenary.yaml'
START = {'initial_state': 'equilibrium'}
PRESCRIBED = {'initial_state': 'equilibrium', 'buoy.motion': 'prescribed'}
"""A prescribed buoy's static start solves the lines alone at buoy.position: the tests
below put it at the free buoy's static pose (:func:`held_at_rest`)."""


def simulation(**overrides) -> Simulation:
    """Return a simulation of the §10.1 file with flat-name overrides."""
    return Simulation(parameter_files.load_system(PAPER_10_1, overrides))


def held_at_rest(**overrides) -> Simulation:
    """Return a simulation with the buoy prescribed, held at the free buoy's static pose."""
    rest = simulation(**START, **overrides).snapshot().position
    return simulation(**PRESCRIBED, **overrides, **{'buoy.position': rest.tolist()})


def test_rates_are_those_of_the_planned_knots():
    """
    rate_at gives the velocity of motion_at and the slope of that velocity.

    A plan from a moving start onto a moving target (module trajectory.py): the velocity
    agrees to rounding (1e-12 m/s), the acceleration with the central difference of the
    velocity, exact for a piecewise-linear velocity away from its knots (1e-9 m/s^2).
    """
    plan = trajectory.plan(0.0, [0.0, 0.0, 0.0], [0.3, -0.1, 0.0], [0.5, 0.2, -0.1],
                           [0.2, 0.0, 0.1], 0.05, 2.0)
    out, rates = np.empty(6), np.empty(6)
    h = 1e-6
    for t in np.linspace(-0.1, 0.3, 81):
        if np.min(np.abs(plan.times - t)) < 2 * h:
            continue
        prescribed.rate_at(plan.times, plan.velocities, plan.times.size, t, rates)
        trajectory.motion_at(plan.position, plan.times, plan.velocities, plan.times.size,
                             t, out)
        np.testing.assert_allclose(rates[:3], out[3:], atol=1e-12)
        ahead, behind = plan(t + h)[1], plan(t - h)[1]
        np.testing.assert_allclose(rates[3:], (ahead - behind) / (2 * h), atol=1e-9)


def test_held_still_at_equilibrium_keeps_the_static_wrench_and_irvine_tensions():
    """
    Held at the free equilibrium pose, the buoy keeps the static solve's wrench.

    The same system: the prescribed buoy put at the pose of equilibrium.solve (its static
    start then solves the lines alone there), at rest, is the static state, and the lines
    stay on it.  To show that the buoy's own loads no
    longer count, H = 1000 N is removed at once: a free buoy then moves by metres within
    10 s, the prescribed one not at all.  Wrench to 1e-6 of the loads (the static
    solve's residual), tensions = Irvine's at the segment midpoints to 1e-4 (half
    lumping, test_paper_10_1.py's tolerance).
    """
    free = simulation(**START)
    rest = free.snapshot()
    held = held_at_rest()
    for sim in (free, held):
        sim.set_external([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 'world')
    for t in np.arange(0.5, 10.01, 0.5):
        snap = held.advance(t)
    assert np.linalg.norm(free.advance(10.0).position - rest.position) > 1.0
    scale = np.abs(rest.mooring_force).max()
    np.testing.assert_allclose(snap.mooring_force, rest.mooring_force, atol=1e-6 * scale)
    np.testing.assert_allclose(snap.mooring_force, [-1000.0, 0.0, -9245.7], atol=0.1)
    np.testing.assert_allclose(snap.position, rest.position, atol=1e-9)
    line = held.system.lines[0]
    w = catenary.submerged_weight_per_length(line.mass_per_length[0], line.diameter[0],
                                             held.system.water.density,
                                             held.system.water.gravity)
    length = float(line.segment_length.sum())
    s = length - (np.arange(line.masses + 1) + 0.5) * length / (line.masses + 1)
    irvine = catenary.tension(s, 1000.0, -rest.mooring_force[2], length, w)
    np.testing.assert_allclose(snap.lines['a1'].tensions, irvine, rtol=1e-4)


def quasi_static_force(model: MooringModel, position: np.ndarray, guess: np.ndarray,
                       y: np.ndarray) -> np.ndarray:
    """
    Return the static mooring force (3,) N on the buoy held with G at ``position`` (x, z).

    The free model's equilibrium.solve under the external force (F_x, 0, F_z) that puts
    G there: then the lines balance that force and the net buoyancy.
    """
    buoyancy = -model.buoy.net_weight

    def miss(force):
        model.set_external_load([force[0], 0.0, force[1]], [0.0, 0.0, 0.0], 'world')
        state = equilibrium.solve(model, y_guess=y).state
        return (outputs.snapshot(model, 0.0, state).position - position)[[0, 2]]

    force = optimize.fsolve(miss, guess, xtol=1e-10)
    return -np.array([force[0], 0.0, force[1] + buoyancy])


@pytest.mark.needs_jit
def test_slow_surge_follows_the_quasi_static_curve():
    """
    Surge by 1 m over 50 s: the wrench is the static force at each offset.

    G moves by x_0 + A (1 - cos(2 pi t / T)), A = 0.5 m, T = 100 s, samples at 10 Hz;
    T is 50 times the line's slowest transverse mode (2 L / sqrt(T / m) = 2 s) and far
    above its axial ones.  The force from the quasi-static curve differs by the line's
    inertia and drag: at most its whole mass with added mass times the largest
    acceleration A (2 pi / T)^2, plus its normal drag at the largest speed A 2 pi / T
    over its whole length (an upper bound, both about 1 N here); that is the tolerance.
    The reference is the discrete model's own static solve with G at the offset.
    """
    sim = held_at_rest()
    start = sim.buoy_pose()
    amplitude, period = np.array([0.5, 0.0, 0.0]), 100.0
    line = sim.system.lines[0]
    length = float(line.segment_length.sum())
    rho = sim.system.water.density
    area = math.pi / 4.0 * line.diameter[0] ** 2
    mass = length * (line.mass_per_length[0] + rho * area * line.added_mass_normal[0])
    omega = 2.0 * math.pi / period
    drag = (0.5 * rho * line.diameter[0] * line.drag_normal[0] * length
            * (amplitude[0] * omega) ** 2)
    tolerance = mass * amplitude[0] * omega ** 2 + drag
    model = MooringModel(parameter_files.load_system(PAPER_10_1, {}))
    y = equilibrium.solve(model).state
    guess = np.array([1000.0, 0.0])
    surge = prescribed.HarmonicMotion(start, amplitude, period)
    for i in range(1, 501):
        sim.prescribed_sample(surge.sample(sim.t), sim.t)
        snap = sim.advance(0.1 * i)
        if i % 100 == 0:
            reference = quasi_static_force(model, snap.position, guess, y)
            guess = np.array([-reference[0], -reference[2] + model.buoy.net_weight])
            np.testing.assert_allclose(snap.mooring_force, reference, atol=tolerance)
    assert snap.position[0] - start.position[0] == pytest.approx(1.0, abs=1e-3)
    assert tolerance < 2.0


@pytest.mark.needs_jit
def test_free_motion_fed_back_gives_the_free_tensions():
    """
    Closed loop: the free buoy's motion, prescribed, gives the same tension history.

    A free run in a 2 m, 8 s sea records the buoy's pose and twist every 0.02 s (the
    host's samples); the prescribed run with the same sea follows them.  The lines then
    differ only by the planner's interpolation error of P_0 (position dx, velocity dv,
    measured at the samples): at most k_1 dx + C^S dv in any tension, the force of S_1's
    spring (k_1 = EA / l_1) and structural damper over that error.  Both errors are
    checked against the planner's own bound.
    """
    waves = {'waves.components': [2.0, 8.0, 0.0, 0.0]}
    free = simulation(**START, **waves)
    times = np.arange(0.02, 20.0 + 1e-9, 0.02)
    samples, tensions, poses = [], [], []
    for t in times:
        samples.append((free.t, free.buoy_pose()))
        tensions.append(free.advance(t).lines['a1'].tensions.copy())
        poses.append(free.buoy_pose())
    follower = held_at_rest(**waves)
    followed, moved = [], []
    for (stamp, pose), t in zip(samples, times):
        follower.prescribed_sample(pose, stamp)
        followed.append(follower.advance(t).lines['a1'].tensions.copy())
        moved.append(follower.buoy_pose())
    dx = max(np.linalg.norm(a.position - b.position) for a, b in zip(poses, moved))
    dv = max(np.linalg.norm(a.velocity - b.velocity) for a, b in zip(poses, moved))
    heave = np.ptp([p.position[2] for p in poses])
    assert heave > 0.05 and dx < 1e-3 * heave, (heave, dx)
    line = free.system.lines[0]
    area = math.pi / 4.0 * line.diameter[0] ** 2
    k1 = line.youngs_modulus[0] * area / line.segment_length[0]
    bound = k1 * dx + line.damping[0] * dv
    difference = np.abs(np.array(followed) - np.array(tensions)).max()
    assert difference <= bound, (difference, bound, dx, dv)
    # The planner arrives on a sample's position and velocity one sample period T_s
    # (0.02 s) after it, when the motion has moved on: a velocity lag of a_max T_s, and
    # the blend that catches up the position lag (a_max T_s^2 / 2 over T_s / 2) adds as
    # much again: dv <= 2 a_max T_s, dx <= a_max T_s^2 (a_max from the recorded
    # velocities, a mean over T_s: 5 % for its gap to the peak).
    accel = 1.05 * max(np.linalg.norm(b.velocity - a.velocity) / 0.02
                       for a, b in zip(poses[:-1], poses[1:]))
    assert dv <= 2.0 * accel * 0.02, (dv, accel)
    assert dx <= accel * 0.02 ** 2, (dx, accel)


def test_hand_over_keeps_the_state_and_the_wrench():
    """
    Hand-over free -> prescribed -> free at run time: the state (so the wrench) stays.

    In a 2 m, 8 s sea the buoy moves; at each switch the state before and after is the
    same (the free state, then the buoy where its motion is; to rounding), the prescribed
    motion starts with the buoy's twist, and the Jacobian has no buoy rows while
    prescribed (its Schur block is the identity).
    """
    sim = simulation(**START, **{'waves.components': [2.0, 8.0, 0.0, 0.0]})
    sim.advance(3.0)
    before = sim.snapshot()
    y = sim.stepper.y.copy()
    sim.set_buoy_motion('prescribed')
    np.testing.assert_array_equal(sim.stepper.y, y)
    after = sim.snapshot()
    np.testing.assert_allclose(after.mooring_force, before.mooring_force, rtol=1e-12)
    motion = sim.model.inputs.buoy_motion
    np.testing.assert_allclose(motion.velocities[0, 0], before.velocity, rtol=1e-12)
    np.testing.assert_allclose(motion.velocities[1, 0], before.angular_velocity,
                               rtol=1e-12, atol=1e-15)
    jac = jacobian.StiffJacobian(sim.model)
    rows = jac(sim.t, sim.stepper.y).tocsr()[sim.model.n_q:sim.model.n_q + 6]
    assert rows.count_nonzero() == 0 or np.abs(rows.toarray()).max() == 0.0
    held = sim.advance(4.0)
    sim.set_buoy_motion('free')
    released = sim.snapshot()
    for field in ('position', 'orientation', 'velocity', 'angular_velocity',
                  'mooring_force'):
        np.testing.assert_allclose(getattr(released, field), getattr(held, field),
                                   rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(released.lines['a1'].tensions, held.lines['a1'].tensions,
                               rtol=1e-12)
    assert sim.advance(5.0).is_finite()
    ok, message = sim.settle()
    assert ok, message


def test_harmonic_motion_from_the_parameters_is_followed():
    """
    ``buoy.prescribed.amplitude`` drives the buoy without a host: x_0 + A (1 - cos).

    Heave A = 0.2 m, T = 20 s, sampled at 50 Hz: at t = T / 2 G is 2 A above its start.
    The planner follows a sampled target with a velocity lag of one sample period at
    most, so its position error stays below the largest acceleration times the square of
    two sample periods, A (2 pi / T)^2 (0.04 s)^2 (3e-5 m here); 1e-4 m allows the
    planner's blends.  Settling solves the lines alone: the buoy stays where the motion
    has it.
    """
    sim = held_at_rest(**{'buoy.prescribed.amplitude': [0.0, 0.0, 0.2],
                          'buoy.prescribed.period': 20.0})
    start = sim.snapshot().position.copy()
    for t in np.arange(1.0, 10.01, 1.0):
        snap = sim.advance(t)
        expected = start[2] + 0.2 * (1.0 - math.cos(2.0 * math.pi * t / 20.0))
        assert snap.position[2] == pytest.approx(expected, abs=1e-4)
    np.testing.assert_allclose(snap.position[:2], start[:2], atol=1e-9)
    pose = sim.buoy_pose()
    ok, message = sim.settle()
    assert ok and 'mooring force' in message, message
    np.testing.assert_array_equal(sim.buoy_pose().position, pose.position)
