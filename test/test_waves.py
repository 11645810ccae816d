"""
Tests of the fluid field (buoy_mooring_ros.model.waves) against theory and references.

Symbols follow the module docstring: world frame with z above the seabed, SWL at z = h,
theta = k (x cos beta + y sin beta) - omega t + psi.  Each tolerance is justified where it
is used.
"""

import math

import numba
import numpy as np
import pytest

from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model.waves import FluidField
from buoy_mooring_ros.model.waves import material_acceleration
from buoy_mooring_ros.model.waves import RampedField
from buoy_mooring_ros.model.waves import wave_number
from buoy_mooring_ros.model.waves import WaveComponent

pytestmark = pytest.mark.model

G = 9.81
EPS = np.finfo(float).eps

# Shallow-water case: depth 10 m and k = 0.08 rad/m, so k h = 0.8; the period follows
# from the linear dispersion relation.  H = 1 m gives steepness k H / 2 = 0.04 and
# Ursell number H L^2 / h^3 = 6.2, inside the range of Stokes second order.
SHALLOW_DEPTH = 10.0
SHALLOW_K = 0.08
SHALLOW_OMEGA = math.sqrt(G * SHALLOW_K * math.tanh(SHALLOW_K * SHALLOW_DEPTH))
SHALLOW_PERIOD = 2.0 * math.pi / SHALLOW_OMEGA

# The paper's case (sections 10.3 and 11): T = 5 s in 25 m of water, k h ~ 4.0.
PAPER_PERIOD = 5.0
PAPER_DEPTH = 25.0


def stokes(height, period=SHALLOW_PERIOD, depth=SHALLOW_DEPTH, direction=0.0, phase=0.0,
           current=(0.0, 0.0, 0.0)):
    """Return a one-component Stokes second-order field."""
    return FluidField([WaveComponent(height, period, direction, phase)], 'stokes2', depth,
                      G, current)


def airy(height, period=SHALLOW_PERIOD, depth=SHALLOW_DEPTH, direction=0.0, phase=0.0,
         current=(0.0, 0.0, 0.0)):
    """Return a one-component linear field."""
    return FluidField([WaveComponent(height, period, direction, phase)], 'airy', depth, G,
                      current)


def sea_state(current=(0.0, 0.0, 0.0)):
    """Return three superposed linear components of different periods and directions."""
    rows = [(0.6, 6.0, 0.0, 0.3), (0.4, 4.5, 0.9, -1.2), (0.3, 9.0, -2.0, 2.5)]
    return FluidField(rows, 'stokes2', SHALLOW_DEPTH, G, current)


def submerged_points(n, depth, height, seed=0):
    """Return random points (n, 3) between just above the seabed and below any trough."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(-60.0, 60.0, size=(n, 2))
    z = rng.uniform(0.05 * depth, depth - height, size=n)
    return np.column_stack([xy, z])


def fd_gradient(field, x, t, step):
    """Return the central-difference velocity gradient, shape (n, 3, 3), [p, i, j]."""
    grad = np.empty((len(x), 3, 3))
    for j in range(3):
        dx = np.zeros(3)
        dx[j] = step
        grad[:, :, j] = (field.kinematics(x + dx, t)[0]
                         - field.kinematics(x - dx, t)[0]) / (2.0 * step)
    return grad


def fd_material_acceleration(field, x, t, dt):
    """Return the central difference of u along the particle path x(t +- dt) = x +- u dt."""
    u = field.kinematics(x, t)[0]
    return (field.kinematics(x + u * dt, t + dt)[0]
            - field.kinematics(x - u * dt, t - dt)[0]) / (2.0 * dt)


@pytest.mark.parametrize('period, depth', [(PAPER_PERIOD, PAPER_DEPTH),
                                           (SHALLOW_PERIOD, SHALLOW_DEPTH),
                                           (1.0, 1000.0), (60.0, 5.0)])
def test_wave_number_satisfies_linear_dispersion_relation(period, depth):
    omega = 2.0 * math.pi / period
    k = wave_number(period, depth, G)
    # brentq stops within a few ulp of k h; the residual is then a few eps of omega^2.
    assert abs(G * k * math.tanh(k * depth) - omega ** 2) <= 1e-13 * omega ** 2


def test_wave_number_reaches_the_textbook_limits():
    # The shallow case was built from k = 0.08: recovered to the solver's precision.
    assert wave_number(SHALLOW_PERIOD, SHALLOW_DEPTH, G) == pytest.approx(SHALLOW_K, 1e-13)
    # Deep water (k h ~ 4000, tanh = 1 in double precision): k = omega^2 / g.
    omega = 2.0 * math.pi
    assert wave_number(1.0, 1000.0, G) == pytest.approx(omega ** 2 / G, 1e-13)
    # The paper's case: deep-water wave length g T^2 / (2 pi) = 39.0 m, k h = 4.03.
    assert wave_number(PAPER_PERIOD, PAPER_DEPTH, G) * PAPER_DEPTH == pytest.approx(4.027,
                                                                                    1e-3)


@pytest.mark.parametrize('field', [stokes(1.0, current=(0.4, -0.1, 0.0)), sea_state()],
                         ids=['stokes_shallow', 'airy_three_components'])
def test_velocity_is_divergence_free_and_irrotational(field):
    x = submerged_points(200, SHALLOW_DEPTH, 1.2)
    step = 1e-3
    grad = fd_gradient(field, x, 3.7, step)
    u_max = np.max(np.abs(field.kinematics(x, 3.7)[0]))
    k_max = 2.0 * float(np.max(field.wave_numbers))
    # Central differences err by (K step)^2 / 6 times |d2u/dx2| ~ K |grad u| per term,
    # plus rounding eps |u| / step; ten times that bounds the six sums below.
    tol = 10.0 * ((k_max * step) ** 2 / 6.0 * k_max * u_max + EPS * u_max / step)
    divergence = np.trace(grad, axis1=1, axis2=2)
    curl = grad - np.transpose(grad, (0, 2, 1))
    assert np.max(np.abs(divergence)) <= tol, (np.max(np.abs(divergence)), tol)
    assert np.max(np.abs(curl)) <= tol, (np.max(np.abs(curl)), tol)
    # The field is not trivially zero: the gradient is many orders above the tolerance.
    assert np.max(np.abs(grad)) > 1e5 * tol


@pytest.mark.parametrize('field', [stokes(1.0, current=(0.4, -0.1, 0.0)), sea_state()],
                         ids=['stokes_shallow', 'airy_three_components'])
def test_bottom_velocity_and_acceleration_are_horizontal(field):
    rng = np.random.default_rng(1)
    x = np.column_stack([rng.uniform(-60.0, 60.0, size=(50, 2)), np.zeros(50)])
    u, a = field.kinematics(x, 2.1)
    # sinh(K z) = 0 exactly at z = 0 in the exponential form, so w and Dw/Dt vanish to
    # rounding of the horizontal magnitudes.
    assert np.max(np.abs(u[:, 2])) <= 10.0 * EPS * np.max(np.abs(u))
    assert np.max(np.abs(a[:, 2])) <= 10.0 * EPS * np.max(np.abs(a))
    assert np.max(np.abs(u[:, :2])) > 0.1
    # A lumped mass pressed into the seabed spring sees the field at z = 0.
    below = field.kinematics(x - [0.0, 0.0, 0.3], 2.1)
    np.testing.assert_array_equal(below[0], u)
    np.testing.assert_array_equal(below[1], a)


def kinematic_surface_residual(field, t):
    """Return max |d eta/dt + u d eta/dx + v d eta/dy - w| at the surface over one L."""
    length = 2.0 * math.pi / field.wave_numbers[0]
    xy = np.column_stack([np.linspace(0.0, length, 64), np.full(64, 3.0)])
    dt, dx = 1e-4, 1e-3
    eta = field.elevation(xy, t)
    eta_t = (field.elevation(xy, t + dt) - field.elevation(xy, t - dt)) / (2.0 * dt)
    eta_x = (field.elevation(xy + [dx, 0.0], t) - field.elevation(xy - [dx, 0.0], t)) / (2 * dx)
    eta_y = (field.elevation(xy + [0.0, dx], t) - field.elevation(xy - [0.0, dx], t)) / (2 * dx)
    # 1e-8 m below the surface so that the points count as wet; that shifts w by
    # 1e-8 k omega H / 2 ~ 1e-10 m/s, far below the residuals measured (> 1e-7 m/s).
    x = np.column_stack([xy, field.depth + eta - 1e-8])
    u = field.kinematics(x, t)[0]
    residual = eta_t + u[:, 0] * eta_x + u[:, 1] * eta_y - u[:, 2]
    return float(np.max(np.abs(residual)))


@pytest.mark.parametrize('make, order', [(stokes, 3), (airy, 2)], ids=['stokes2', 'airy'])
def test_kinematic_free_surface_condition_holds_to_the_order_of_the_theory(make, order):
    # Steepness k H / 2 = 0.008 and 0.004 (oblique wave, k h = 0.8).  A theory of order n
    # leaves a residual O(H^(n+1)); halving H must divide it by 2^(n+1).  Higher orders and
    # the finite differences (relative errors ~1e-8) shift the exponent by O(k H) < 0.05.
    residual = [kinematic_surface_residual(make(height, direction=0.4), 1.3)
                for height in (0.2, 0.1)]
    exponent = math.log2(residual[0] / residual[1])
    assert exponent == pytest.approx(order, abs=0.1), (residual, exponent)


def test_stokes_tends_to_airy_linearly_in_wave_height():
    x = submerged_points(100, SHALLOW_DEPTH, 0.5)
    relative = []
    for height in (0.4, 0.2, 0.1):
        u_s, u_a = stokes(height).kinematics(x, 0.8)[0], airy(height).kinematics(x, 0.8)[0]
        eta_s, eta_a = stokes(height).elevation(x, 0.8), airy(height).elevation(x, 0.8)
        relative.append((np.max(np.abs(u_s - u_a)) / np.max(np.abs(u_a)),
                         np.max(np.abs(eta_s - eta_a)) / np.max(np.abs(eta_a))))
    relative = np.array(relative)
    # The second-order terms are O(H^2) and the first-order ones O(H): the relative
    # difference halves with H, exactly up to rounding (1e-12).
    np.testing.assert_allclose(relative[1:] / relative[:-1], 0.5, rtol=1e-9)
    assert 1e-3 < relative[-1, 0] < 1e-2


def dean_dalrymple(height, k, omega, depth, x, z, t, phase):
    """
    Return u, w, du/dt, dw/dt, eta of the Stokes second-order wave along +x.

    Dean & Dalrymple (1991), Stokes second-order wave on finite depth, with their z + h
    written as z (height above the seabed).
    """
    theta = k * x - omega * t + phase
    length = 2.0 * math.pi / k
    first = height / 2.0 * G * k / omega / math.cosh(k * depth)
    second = 3.0 / 16.0 * height ** 2 * omega * k / math.sinh(k * depth) ** 4
    u = (first * np.cosh(k * z) * np.cos(theta)
         + second * np.cosh(2 * k * z) * np.cos(2 * theta))
    w = (first * np.sinh(k * z) * np.sin(theta)
         + second * np.sinh(2 * k * z) * np.sin(2 * theta))
    du_dt = (first * omega * np.cosh(k * z) * np.sin(theta)
             + 2.0 * second * omega * np.cosh(2 * k * z) * np.sin(2 * theta))
    dw_dt = (-first * omega * np.sinh(k * z) * np.cos(theta)
             - 2.0 * second * omega * np.sinh(2 * k * z) * np.cos(2 * theta))
    eta = (height / 2.0 * np.cos(theta)
           + math.pi * height ** 2 / (8.0 * length) * math.cosh(k * depth)
           * (2.0 + math.cosh(2.0 * k * depth)) / math.sinh(k * depth) ** 3
           * np.cos(2.0 * theta))
    return u, w, du_dt, dw_dt, eta


def test_shallow_water_stokes_matches_dean_dalrymple_formulas():
    height, phase = 1.0, 0.4
    field = stokes(height, phase=phase)
    rng = np.random.default_rng(2)
    x = rng.uniform(-50.0, 50.0, 40)
    z = rng.uniform(0.0, SHALLOW_DEPTH - height, 40)
    t = rng.uniform(0.0, 20.0)
    points = np.column_stack([x, np.zeros(40), z])
    u, du_dt, _ = field.velocity_derivatives(points, t)
    expected = dean_dalrymple(height, SHALLOW_K, SHALLOW_OMEGA, SHALLOW_DEPTH, x, z, t, phase)
    computed = (u[:, 0], u[:, 2], du_dt[:, 0], du_dt[:, 2], field.elevation(points, t))
    # Same formulas in another algebraic form (exponentials instead of cosh/sinh) and k
    # from the solver (1e-15 relative): agreement to 1e-12 of each quantity's scale.
    for name, want, got in zip(('u', 'w', 'du/dt', 'dw/dt', 'eta'), expected, computed):
        scale = np.max(np.abs(want))
        assert np.max(np.abs(got - want)) <= 1e-12 * scale, (name, t, want, got)
    np.testing.assert_array_equal(u[:, 1], 0.0)


def crest_velocity_change(height, period, depth):
    """Return (u_stokes - u_airy) / u_airy at the SWL under a crest."""
    x = np.array([[0.0, 0.0, depth]])
    return (stokes(height, period, depth).kinematics(x, 0.0)[0][0, 0]
            / airy(height, period, depth).kinematics(x, 0.0)[0][0, 0] - 1.0)


def test_second_order_matters_in_shallow_water_not_in_the_papers_case():
    # Ratio of the cos 2 theta to the cos theta term at the SWL:
    # (3/8) k H cosh(2kh) / (sinh^3(kh) cosh(kh)) = 8.3 % for k h = 0.8, H = 1 m, and
    # 8e-5 for the paper's T = 5 s, h = 25 m with H = 0.5 m (amplitude 0.25 m, sec. 11).
    shallow = crest_velocity_change(1.0, SHALLOW_PERIOD, SHALLOW_DEPTH)
    paper = crest_velocity_change(0.5, PAPER_PERIOD, PAPER_DEPTH)
    assert 0.05 < shallow < 0.12, shallow
    assert 0.0 < paper < 1e-3, paper


@pytest.mark.parametrize('field', [stokes(1.0, direction=0.5, current=(0.5, -0.3, 0.05)),
                                   sea_state(current=(-0.2, 0.4, 0.0))],
                         ids=['stokes_with_current', 'airy_three_components'])
def test_material_acceleration_is_the_derivative_along_a_particle_path(field):
    x = submerged_points(200, SHALLOW_DEPTH, 1.2, seed=3)
    t, dt = 4.2, 1e-3
    u, a = field.kinematics(x, t)
    fd = fd_material_acceleration(field, x, t, dt)
    # The straight path x +- u dt is symmetric, so the central difference errs by
    # O((nu dt)^2) with the rate nu ~ omega + K |u| < 3 1/s: < 1e-5 |a|, plus rounding
    # eps |u| / dt.
    tol = 1e-5 * np.max(np.abs(a)) + 10.0 * EPS * np.max(np.abs(u)) / dt
    assert np.max(np.abs(fd - a)) <= tol, (np.max(np.abs(fd - a)), tol)
    # With the current the convective term (U . grad) u is a large part of a.
    u_again, du_dt, grad_u = field.velocity_derivatives(x, t)
    assert np.max(np.abs(a - du_dt)) > 1e3 * tol
    # The explicit gradient (used by RampedField) gives the same a to rounding; its
    # velocity is the kernel's to rounding too (the same sums, which the compiled kernel
    # may evaluate with fused multiply-adds on the CPU it was compiled for).
    np.testing.assert_allclose(u_again, u, rtol=0, atol=4.0 * EPS * np.max(np.abs(u)))
    np.testing.assert_allclose(material_acceleration(u, du_dt, grad_u), a, rtol=0,
                               atol=1e-14 * np.max(np.abs(a)))


def test_points_near_the_surface_sum_the_same_terms_after_their_phases():
    # At or below a field's lowest possible surface the kernel sums the terms in one
    # pass; above it, it takes the phases first for the elevation (a different code
    # path over the same sums).  Both against the numpy formulation of the gradient.
    field = stokes(1.0, direction=0.5, current=(0.5, -0.3, 0.05))
    sea = field.sea
    np.testing.assert_array_equal(sea.paired, [True, False])    # Stokes's second term
    assert sea.lowest[0] == SHALLOW_DEPTH - sea.crest      # one field: its crest bound
    rng = np.random.default_rng(11)
    xy = rng.uniform(-60.0, 60.0, size=(200, 2))
    surface = field.depth + field.elevation(xy, 2.3)
    low = np.full(100, sea.lowest[0])
    z = np.concatenate([low, rng.uniform(sea.lowest[0], surface[100:])])
    assert np.all(z[100:] > sea.lowest[0]) and np.all(z <= surface)
    x = np.column_stack([xy, z])
    u, a = field.kinematics(x, 2.3)
    u_check, du_dt, grad_u = field.velocity_derivatives(x, 2.3)
    # As in the particle-path test above: the same sums in another order.
    np.testing.assert_allclose(u, u_check, rtol=0, atol=4.0 * EPS * np.max(np.abs(u)))
    np.testing.assert_allclose(a, material_acceleration(u_check, du_dt, grad_u), rtol=0,
                               atol=1e-14 * np.max(np.abs(a)))


def test_airy_components_superpose_linearly():
    combined = sea_state()
    parts = [FluidField([c], 'airy', SHALLOW_DEPTH, G) for c in combined.components]
    x = submerged_points(100, SHALLOW_DEPTH, 1.3)
    u = combined.kinematics(x, 5.5)[0]
    eta = combined.elevation(x, 5.5)
    # Sums of the same terms in another order: equal to rounding (1e-13 of the scale).
    u_sum = sum(part.kinematics(x, 5.5)[0] for part in parts)
    eta_sum = sum(part.elevation(x, 5.5) for part in parts)
    assert np.max(np.abs(u - u_sum)) <= 1e-13 * np.max(np.abs(u))
    assert np.max(np.abs(eta - eta_sum)) <= 1e-13 * np.max(np.abs(eta))


def test_direction_rotates_the_field():
    beta = 0.7
    rotation = np.array([[math.cos(beta), -math.sin(beta), 0.0],
                         [math.sin(beta), math.cos(beta), 0.0], [0.0, 0.0, 1.0]])
    along_x = stokes(1.0, phase=0.2, current=(0.3, 0.1, 0.0))
    rotated = stokes(1.0, direction=beta, phase=0.2, current=rotation @ [0.3, 0.1, 0.0])
    x = submerged_points(100, SHALLOW_DEPTH, 1.2, seed=4)
    u0, a0 = along_x.kinematics(x, 1.9)
    u1, a1 = rotated.kinematics(x @ rotation.T, 1.9)
    # Rotating the points changes theta by rounding of |k x| ~ 10 rad: 1e-13 relative.
    np.testing.assert_allclose(u1, u0 @ rotation.T, rtol=0, atol=1e-13 * np.max(np.abs(u0)))
    np.testing.assert_allclose(a1, a0 @ rotation.T, rtol=0, atol=1e-13 * np.max(np.abs(a0)))
    np.testing.assert_allclose(rotated.elevation(x @ rotation.T, 1.9),
                               along_x.elevation(x, 1.9), rtol=0, atol=1e-14)


def test_points_above_the_surface_get_no_velocity_and_no_acceleration():
    field = stokes(1.0, direction=0.3, current=(0.5, 0.2, 0.0))
    rng = np.random.default_rng(5)
    xy = rng.uniform(-60.0, 60.0, size=(50, 2))
    surface = field.depth + field.elevation(xy, 0.6)
    for dz in (0.01, 3.0):
        u, a = field.kinematics(np.column_stack([xy, surface + dz]), 0.6)
        np.testing.assert_array_equal(u, 0.0)
        np.testing.assert_array_equal(a, 0.0)
    # Just below the surface: the wave velocity plus the current (rounding only).
    x = np.column_stack([xy, surface - 0.01])
    waves_only = stokes(1.0, direction=0.3).kinematics(x, 0.6)[0]
    assert np.all(np.linalg.norm(waves_only, axis=1) > 0.05)
    np.testing.assert_allclose(field.kinematics(x, 0.6)[0], waves_only + [0.5, 0.2, 0.0],
                               rtol=0, atol=1e-15)
    # Still water with a current: the current acts below the SWL only.
    still = FluidField((), 'stokes2', 20.0, G, (0.5, 0.0, 0.0))
    u, a = still.kinematics(np.array([[0.0, 0.0, 19.9], [0.0, 0.0, 20.1]]), 0.0)
    np.testing.assert_array_equal(u, [[0.5, 0.0, 0.0], [0.0, 0.0, 0.0]])
    np.testing.assert_array_equal(a, 0.0)


def test_short_waves_in_deep_water_stay_finite():
    # k h ~ 4000: cosh(k h) overflows double precision; the exponential form does not.
    field = stokes(0.1, period=1.0, depth=1000.0)
    z = np.array([0.0, 500.0, 999.0, 1000.0])
    u, a = field.kinematics(np.column_stack([np.zeros(4), np.zeros(4), z]), 0.0)
    assert np.all(np.isfinite(u)) and np.all(np.isfinite(a))
    # Deep-water limits: under a crest at the SWL the speed is (H/2) omega (the
    # second-order velocity vanishes like exp(-2 k h)), at the seabed it underflows to 0,
    # and the crest is at H/2 + k H^2 / 8 (eta_2 -> k H^2 / 8 for k h >> 1).
    assert u[3, 0] == pytest.approx(0.05 * 2.0 * math.pi, rel=1e-12)
    assert u[0, 0] == 0.0
    assert field.elevation(np.zeros((1, 2)), 0.0)[0] == pytest.approx(
        0.05 + wave_number(1.0, 1000.0, G) * 0.1 ** 2 / 8.0, rel=1e-12)


def test_one_row_is_stokes_and_several_rows_are_linear():
    one = WaveComponent(0.5, 6.0)
    assert FluidField([one], 'stokes2', SHALLOW_DEPTH).second_order
    assert not FluidField([one], 'airy', SHALLOW_DEPTH).second_order
    assert not FluidField([one, WaveComponent(0.2, 4.0)], 'stokes2', SHALLOW_DEPTH).second_order
    # Rows as an array of shape (k, 4), as the config and the waves topic provide them.
    table = FluidField(np.array([[0.5, 6.0, 0.0, 0.0]]), 'stokes2', SHALLOW_DEPTH)
    assert table.components == (one,)


def test_ursell_number_and_calm_flags():
    field = stokes(0.2, PAPER_PERIOD, PAPER_DEPTH)
    length = 2.0 * math.pi / field.wave_numbers[0]
    assert field.ursell_number == pytest.approx(0.2 * length ** 2 / PAPER_DEPTH ** 3, 1e-14)
    assert field.ursell_number < 0.1
    assert stokes(1.0).ursell_number == pytest.approx(1.0 * (2 * math.pi / 0.08) ** 2 / 1000)
    calm = FluidField.calm(PAPER_DEPTH, G)
    assert calm.is_calm and calm.ursell_number == 0.0
    assert FluidField([WaveComponent(0.0, 5.0)], 'stokes2', PAPER_DEPTH).is_calm
    assert not FluidField((), 'stokes2', PAPER_DEPTH, G, (0.0, 0.1, 0.0)).is_calm
    assert not field.is_calm
    u, a = calm.kinematics(np.array([[1.0, 2.0, 3.0]]), 0.0)
    np.testing.assert_array_equal(u, 0.0)
    np.testing.assert_array_equal(a, 0.0)


def make_ramp(t_start=10.0, duration=8.0):
    """Return a ramp from a Stokes wave to a sea state with a current."""
    old = stokes(1.0, direction=0.2)
    new = sea_state(current=(0.3, -0.2, 0.0))
    return old, new, RampedField(old, new, t_start, duration)


def test_ramp_weight_is_c1_and_the_field_ends_exactly_at_new():
    old, new, ramp = make_ramp()
    assert ramp.weight(10.0) == (0.0, 0.0)
    assert ramp.weight(18.0) == (1.0, 0.0)
    # dr/dt matches the central difference of r with step h = 1e-5 s, inside (error
    # (pi / D)^3 h^2 / 12 ~ 1e-12, rounding eps / h ~ 2e-11) and at the ends, where d2r/dt2
    # jumps by (pi / D)^2 / 2 and the difference errs by (pi / D)^2 h / 8 = 1.9e-7.
    for t in np.linspace(10.0, 18.0, 17):
        rate = (ramp.weight(t + 1e-5)[0] - ramp.weight(t - 1e-5)[0]) / 2e-5
        at_end = t in (10.0, 18.0)
        assert ramp.weight(t)[1] == pytest.approx(rate, abs=3e-7 if at_end else 1e-10), t
    # C1 at the ends: 1 - r and dr/dt vanish like eps^2 and eps approaching t_end.
    for eps in (1e-2, 1e-3):
        r, rate = ramp.weight(18.0 - eps)
        assert 1.0 - r <= (math.pi * eps / 8.0) ** 2
        assert rate <= (math.pi / 8.0) ** 2 * eps
    x = submerged_points(30, SHALLOW_DEPTH, 1.3)
    for t in (18.0, 25.0):
        for got, want in zip(ramp.kinematics(x, t), new.kinematics(x, t)):
            np.testing.assert_array_equal(got, want)
        np.testing.assert_array_equal(ramp.elevation(x, t), new.elevation(x, t))
    for got, want in zip(ramp.kinematics(x, 9.0), old.kinematics(x, 9.0)):
        np.testing.assert_array_equal(got, want)


def test_ramp_acceleration_includes_the_weight_rate_term():
    old, new, ramp = make_ramp()
    x = submerged_points(100, SHALLOW_DEPTH, 1.3, seed=6)
    t, dt = 14.0, 1e-3
    u, a = ramp.kinematics(x, t)
    fd = fd_material_acceleration(ramp, x, t, dt)
    # Same bound as for a single field: O((nu dt)^2) relative plus rounding.
    tol = 1e-5 * np.max(np.abs(a)) + 10.0 * EPS * np.max(np.abs(u)) / dt
    assert np.max(np.abs(fd - a)) <= tol, (np.max(np.abs(fd - a)), tol)
    # The dr/dt (u_new - u_old) term is far above the tolerance, so the check sees it.
    rate = ramp.weight(t)[1]
    assert np.max(np.abs(rate * (new.kinematics(x, t)[0] - old.kinematics(x, t)[0]))) > 100 * tol


def test_zero_ramp_time_is_a_step():
    old, new, ramp = make_ramp(duration=0.0)
    x = submerged_points(5, SHALLOW_DEPTH, 1.3)
    np.testing.assert_array_equal(ramp.kinematics(x, 9.999)[0], old.kinematics(x, 9.999)[0])
    np.testing.assert_array_equal(ramp.kinematics(x, 10.0)[0], new.kinematics(x, 10.0)[0])


@pytest.mark.parametrize('make, field', [
    (lambda: stokes(-0.1), 'waves.components[0].height'),
    (lambda: stokes(0.1, period=0.0), 'waves.components[0].period'),
    (lambda: stokes(0.1, period=float('nan')), 'waves.components[0].period'),
    (lambda: FluidField([(0.1, 5.0, 0.0, 0.0), (0.1, 5.0, float('inf'), 0.0)], 'airy', 10.0),
     'waves.components[1].direction'),
    (lambda: stokes(0.1, phase=float('nan')), 'waves.components[0].phase'),
    (lambda: FluidField([(0.1, 5.0, 0.0)], 'airy', 10.0), 'waves.components[0]'),
    (lambda: stokes(0.1, depth=0.0), 'water.depth'),
    (lambda: stokes(0.1, depth=float('nan')), 'water.depth'),
    (lambda: FluidField((), 'airy', 10.0, -9.81), 'water.gravity'),
    (lambda: stokes(0.1, current=(0.0, float('nan'), 0.0)), 'current'),
    (lambda: stokes(0.1, current=(0.0, 1.0)), 'current'),
    (lambda: FluidField((), 'cnoidal', 10.0), 'waves.theory'),
    (lambda: RampedField(stokes(0.1), airy(0.1), 0.0, -1.0), 'waves.ramp_time'),
    (lambda: RampedField(stokes(0.1), airy(0.1), float('nan'), 1.0), 'ramp.t_start'),
    (lambda: RampedField(stokes(0.1), airy(0.1, depth=12.0), 0.0, 1.0), 'water.depth'),
])
def test_bad_input_raises_naming_the_field(make, field):
    with pytest.raises(ValueError) as error:
        make()
    assert str(error.value).startswith(field + ': '), str(error.value)


def nested_ramp():
    """Return fields A, B, C and the ramps A -> B over [2, 7) s and (A -> B) -> C over [4, 7) s."""
    a = stokes(1.0, direction=0.2, current=(0.1, 0.2, 0.0))
    b = sea_state(current=(0.3, -0.2, 0.0))
    c = FluidField((), 'airy', SHALLOW_DEPTH, G, (0.0, 0.5, 0.0))
    first = RampedField(a, b, 2.0, 5.0)
    return a, b, c, first, RampedField(first, c, 4.0, 3.0)


def test_nested_ramp_matches_the_composition_of_the_ramps():
    a, b, c, first, ramp = nested_ramp()
    # Three fields, two blends: (1 - r1)(1 - r2), r1 (1 - r2) and r2, (W6).
    np.testing.assert_array_equal(ramp.sea.field_start, [0, 2, 5, 5])
    np.testing.assert_array_equal(ramp.sea.factors, [[-1, -1], [1, -1], [0, 1]])
    np.testing.assert_array_equal(ramp.sea.ramps, [[2.0, 5.0], [4.0, 3.0]])
    # Submerged points and points within 1.5 m of the SWL, wet for some fields only.
    rng = np.random.default_rng(8)
    near_swl = np.column_stack([rng.uniform(-60.0, 60.0, size=(100, 2)),
                                rng.uniform(SHALLOW_DEPTH - 1.5, SHALLOW_DEPTH + 1.5, 100)])
    x = np.vstack([submerged_points(100, SHALLOW_DEPTH, 1.3, seed=7), near_swl])
    for t in (3.0, 4.0, 5.3, 6.9):
        u, a_kernel = ramp.kinematics(x, t)
        u_check, du_dt, grad_u = ramp.velocity_derivatives(x, t)
        a_check = material_acceleration(u_check, du_dt, grad_u)
        # Same products summed in another order, with the weights multiplied out rather
        # than nested: every entry is a sum of < 20 products, each rounded to eps of its
        # size (<= the largest value; the phases, ~10 rad, carry 10 eps more).  That is
        # ~1e-14 of the largest value (measured <= 5e-16); 1e-12 leaves room for other
        # libm / BLAS and is still 1e10 below the scale.
        assert np.max(np.abs(u - u_check)) <= 1e-12 * np.max(np.abs(u_check)), t
        assert np.max(np.abs(a_kernel - a_check)) <= 1e-12 * np.max(np.abs(a_check)), t
        np.testing.assert_allclose(ramp.elevation(x, t),
                                   (1.0 - ramp.weight(t)[0]) * first.elevation(x, t),
                                   rtol=0, atol=1e-12 * np.max(np.abs(a.elevation(x, t))))
        assert np.any(np.all(u == 0.0, axis=1)) and not np.all(u == 0.0)
    # Inside both blends the rate terms dr/dt (u_new - u_old) of both are large, and
    # some points are below the surface of A only or of B only.
    assert first.weight(5.3)[1] > 0.1 and ramp.weight(5.3)[1] > 0.1
    dry_a, dry_b = (np.all(field.kinematics(x, 5.3)[0] == 0.0, axis=1) for field in (a, b))
    assert np.any(dry_a & ~dry_b) and np.any(dry_b & ~dry_a)
    # Before the second blend exactly the first ramp, from its end on exactly C.
    for t, settled in ((3.9, first), (7.0, c), (12.0, c)):
        for got, want in zip(ramp.kinematics(x, t), settled.kinematics(x, t)):
            np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(first.kinematics(x, 7.5)[1], b.kinematics(x, 7.5)[1])


def test_sea_of_a_calm_field():
    calm = FluidField.calm(PAPER_DEPTH, G)
    sea = calm.sea
    # One field without terms and without current, no blend.
    assert sea.calm is True and sea.depth == PAPER_DEPTH
    assert sea.terms.shape == (0, waves.TERM_COLUMNS) and sea.terms.dtype == np.float64
    assert sea.field_start.dtype == np.int64 and sea.factors.dtype == np.int64
    np.testing.assert_array_equal(sea.field_start, [0, 0])
    np.testing.assert_array_equal(sea.current, np.zeros((1, 3)))
    assert sea.ramps.shape == (0, 2) and sea.factors.shape == (1, 0)
    # The kernels write zeros over whatever the outputs held, wet or dry.
    x = np.array([[1.0, 2.0, 3.0], [0.0, 0.0, PAPER_DEPTH + 1.0], [5.0, 0.0, -1.0]])
    u, a, eta = np.full((3, 3), np.nan), np.full((3, 3), np.nan), np.full(3, np.nan)
    waves.kinematics(sea, x, 0.5, u, a)
    waves.elevation(sea, x, 0.5, eta)
    np.testing.assert_array_equal(u, 0.0)
    np.testing.assert_array_equal(a, 0.0)
    np.testing.assert_array_equal(eta, 0.0)
    # Zero wave height is calm too, a current alone is not; a ramp is calm when both are.
    assert FluidField([WaveComponent(0.0, 5.0)], 'stokes2', PAPER_DEPTH).sea.calm
    current = FluidField((), 'airy', PAPER_DEPTH, G, (0.0, 0.1, 0.0))
    assert not current.sea.calm and current.sea.terms.shape == (0, waves.TERM_COLUMNS)
    assert RampedField(calm, calm, 1.0, 2.0).sea.calm
    assert not RampedField(calm, current, 1.0, 2.0).sea.calm


def test_every_sea_has_the_same_compiled_type():
    # numba compiles (and caches) the kernels once per argument type: every Sea must
    # have the same one, C-contiguous read-only arrays of fixed dtypes.
    _, _, _, first, ramp = nested_ramp()
    seas = [stokes(1.0).sea, sea_state().sea, FluidField.calm(SHALLOW_DEPTH).sea,
            first.sea, ramp.sea]
    types = {numba.typeof(sea) for sea in seas}
    assert len(types) == 1, types
    for sea in seas:
        for array in sea[:5]:
            assert array.flags.c_contiguous and not array.flags.writeable
        assert isinstance(sea.depth, float) and isinstance(sea.calm, bool)
    # The kernel called directly gives what the method returns.
    x = submerged_points(20, SHALLOW_DEPTH, 1.3, seed=9)
    u, a = np.empty((20, 3)), np.empty((20, 3))
    waves.kinematics(ramp.sea, x, 5.0, u, a)
    for got, want in zip((u, a), ramp.kinematics(x, 5.0)):
        np.testing.assert_array_equal(got, want)
