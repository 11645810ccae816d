"""
Orientation coordinates: Euler parameters (quaternion) against the paper's 1-2-3 angles.

Both describe the same rotation matrix C = [N C B] (2.4); only the kinematic equations
differ: ``dq/dt = 1/2 q (x) (omega_B, 0)`` for the quaternion, (3.1) for the angles,
which divide by cos(theta_2).  Away from theta_2 = +-90 deg the two runs of one system
must give the same world-frame motion to the integrator's tolerance; near it the angle
rates grow like |omega| / cos(theta_2), while the quaternion rate stays |omega| / 2.
"""
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs

pytestmark = pytest.mark.model

CONFIG = Path(__file__).resolve().parents[1] / 'config'
SPIN_UP = 1.0          # angular acceleration of the spin tests (rad/s^2)


def _model(name: str, coordinates: str, overrides: dict) -> assembly.MooringModel:
    params = parameter_files.load_parameter_file(CONFIG / name)
    params.update({'orientation_coordinates': coordinates, 'initial_state': 'as_given'})
    params.update(overrides)
    return assembly.MooringModel(parameters.from_params(params))


def _world_state(model: assembly.MooringModel, y: np.ndarray) -> tuple:
    """Return C (3, 3), G (3,) and all line nodes (world, m) of state ``y``."""
    snap = outputs.snapshot(model, 0.0, y)
    nodes = np.concatenate([line.nodes for line in snap.lines.values()])
    return model.rotation_matrix(y), snap.position, nodes


def _same_start(quaternion: assembly.MooringModel, angles: assembly.MooringModel,
                y: np.ndarray) -> np.ndarray:
    """Return the angles model's state of the quaternion model's (static) state ``y``."""
    snap = outputs.snapshot(quaternion, 0.0, y)
    masses = np.concatenate([line.nodes[1:-1] for line in snap.lines.values()])
    return angles.pack(quaternion.rotation_matrix(y), snap.position, masses)


@pytest.mark.needs_jit
def test_quaternion_and_angles_give_the_same_motion_away_from_the_singularity():
    """
    §11 in waves, lines attached off G, an external torque: the buoy turns by 55 deg.

    Start: the static equilibrium (lines taut, so the motion is smooth), then the torque
    [150, 300, -100] N m (world) is applied.  Two masses per line, DOP853 at rtol 1e-7 for
    1.5 s (theta2 up to 59 deg).  Measured largest differences over 11 samples: G 7e-14 m,
    line nodes 1e-10 m, C 2e-14; allowed 1e-6 m and 1e-6 (ten times rtol).
    """
    overrides = {'line.a1.attachment': [0.5, 0.0, 0.0],
                 'line.a2.attachment': [-0.25, 0.433, 0.2],
                 'line.a3.attachment': [-0.25, -0.433, -0.2],
                 'line.a1.masses': 2, 'line.a2.masses': 2, 'line.a3.masses': 2}
    name = 'paper_11_three_lines_in_waves.yaml'
    by_quaternion = _model(name, 'quaternion', overrides)
    by_angles = _model(name, 'angles', overrides)
    y_quaternion = equilibrium.solve(by_quaternion).state
    y_angles = _same_start(by_quaternion, by_angles, y_quaternion)
    times = np.linspace(0.0, 1.5, 11)
    runs = []
    for model, y0 in ((by_quaternion, y_quaternion), (by_angles, y_angles)):
        model.set_external_load([0.0, 0.0, 0.0], [150.0, 300.0, -100.0], 'world')
        result = integrate.simulate(model, times[-1], y0, t_eval=times, method='DOP853',
                                    rtol=1e-7, atol=1e-9)
        assert result.success, result.message
        runs.append([_world_state(model, y) for y in result.y.T])
    turned = np.degrees(Rotation.from_matrix(runs[0][-1][0] @ runs[0][0][0].T).magnitude())
    assert turned > 30.0, f'the buoy turned by {turned:.1f} deg only: expected a large rotation'
    for t, (c_q, g_q, nodes_q), (c_a, g_a, nodes_a) in zip(times, *runs):
        theta2 = np.degrees(np.arcsin(-c_a[2, 0]))
        assert abs(theta2) < 80.0, f't = {t:.2f} s: theta2 = {theta2:.1f} deg, too close to 90'
        for quantity, expected, computed, tolerance in (
                ('G (m)', g_q, g_a, 1e-6), ('line nodes (m)', nodes_q, nodes_a, 1e-6),
                ('C', c_q, c_a, 1e-6)):
            error = np.abs(computed - expected).max()
            assert error < tolerance, (
                f't = {t:.2f} s: {quantity}: expected (quaternion) {expected}, computed '
                f'(angles) {computed}, difference {error:.3g} > {tolerance:g}')


def _spin_model(coordinates: str, tilt: float) -> assembly.MooringModel:
    """
    Return §10.1 without its pull: a buoy on a vertical line at G, tilted about N_1.

    A torque along b_2 (buoy frame) then spins it about b_2 with no other torque: line at
    G, no drag, so ``omega_2 = (T / I_2) t`` and ``C(t) = C_0 R_2(T t^2 / (2 I_2))``.
    """
    overrides = {'external.force': [0.0, 0.0, 0.0],
                 'buoy.orientation': list(Rotation.from_rotvec([tilt, 0.0, 0.0]).as_quat())}
    return _model('paper_10_1_catenary.yaml', coordinates, overrides)


def test_quaternion_run_spins_smoothly_through_theta2_of_90_degrees():
    """
    Spun about b_2 = N_2 from rest, theta2 of the 1-2-3 angles goes through 90 deg.

    The quaternion run follows the exact rotation C_0 R_2(phi(t)), phi = T t^2 / 2 I_2,
    from phi = 0 to 2.9 rad: measured largest error in C 2e-15 (allowed 1e-9); its rate
    has norm |omega| / 2 throughout.
    """
    model = _spin_model('quaternion', 0.0)
    inertia = model.config.buoy.inertia[1]
    torque = inertia * SPIN_UP
    y0 = equilibrium.solve(model).state
    c0 = model.rotation_matrix(y0)
    model.set_external_load([0.0, 0.0, 0.0], [0.0, torque, 0.0], 'buoy')
    times = np.linspace(0.0, 2.4, 97)
    result = integrate.simulate(model, times[-1], y0, t_eval=times, method='DOP853',
                                rtol=1e-9, atol=1e-11)
    assert result.success, result.message
    closest = 90.0
    for t, y in zip(times, result.y.T):
        phi = 0.5 * torque / inertia * t**2
        expected = c0 @ Rotation.from_rotvec([0.0, phi, 0.0]).as_matrix()
        computed = model.rotation_matrix(y)
        error = np.abs(computed - expected).max()
        assert error < 1e-9, (f't = {t:.3f} s: C: expected {expected}, computed {computed}, '
                              f'error {error:.3g}')
        omega = model.split(y)[3][:3]
        rate = model.rhs(t, y)[:4]
        assert abs(np.linalg.norm(rate) - 0.5 * np.linalg.norm(omega)) < 1e-12, (
            f't = {t:.3f} s: |dq/dt| = {np.linalg.norm(rate):.15g}, expected |omega| / 2 = '
            f'{0.5 * np.linalg.norm(omega):.15g}')
        closest = min(closest, abs(90.0 - np.degrees(np.arcsin(-computed[2, 0]))))
    assert closest < 1.0, f'theta2 came within {closest:.3g} deg of 90 only'
    assert 0.5 * torque / inertia * times[-1]**2 > np.pi / 2


def test_angle_rates_blow_up_like_one_over_cos_theta2():
    """
    The rates (3.1) at the closest approach to theta2 = 90 deg grow like |omega| / tilt.

    The buoy tilted by ``tilt`` about N_1 and spun about b_2 passes theta2 = 90 deg - tilt
    (cos theta2 = sin tilt) at phi = 90 deg.  There the model's d theta / dt (angles
    coordinates) has a largest component of about |omega| / tilt: measured
    |d theta/dt| tilt / |omega| = 1.000 for tilts of 1e-2, 1e-4 and 1e-6 rad (rates of
    1e2, 1e4, 1e6 rad/s at |omega| = 1 rad/s), against |dq/dt| = |omega| / 2 for the
    quaternion at the same state.
    """
    for tilt in (1e-2, 1e-4, 1e-6):
        by_angles = _spin_model('angles', tilt)
        by_quaternion = _spin_model('quaternion', tilt)
        y_static = equilibrium.solve(by_quaternion).state
        c0 = by_quaternion.rotation_matrix(y_static)
        snap = outputs.snapshot(by_quaternion, 0.0, y_static)
        masses = snap.lines['a1'].nodes[1:-1]
        c = c0 @ Rotation.from_rotvec([0.0, np.pi / 2, 0.0]).as_matrix()
        omega = c @ np.array([0.0, 1.0, 0.0])                 # 1 rad/s about b_2, world
        cos_theta2 = np.sqrt(1.0 - c[2, 0]**2)
        for model in (by_angles, by_quaternion):
            y = model.pack(c, snap.position, masses, angular_velocity=omega)
            rate = model.rhs(0.0, y)[:model.n_orientation]
            if model is by_angles:
                peak = np.abs(rate).max()
                assert abs(peak * cos_theta2 - 1.0) < 1e-3, (
                    f'tilt {tilt:g} rad: expected |d theta/dt| cos theta2 = 1 rad/s, '
                    f'computed {peak * cos_theta2:.6g} (peak rate {peak:.4g} rad/s, '
                    f'cos theta2 {cos_theta2:.3g})')
                assert peak > 0.5 / tilt
            else:
                assert abs(np.linalg.norm(rate) - 0.5) < 1e-12, (
                    f'tilt {tilt:g} rad: |dq/dt| = {np.linalg.norm(rate):.15g}, expected 0.5')
