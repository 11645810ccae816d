"""
Seabed friction (issue 15, model/seabed.py): Coulomb on a dragged line, nothing at rest.

The drag case: a buoy of net buoyancy equal to the weight lumped at its two attachments,
between two 8 m chain-like lines (w = 43.4 N/m submerged, 8 masses each) lying straight
along x on the seabed under about 2500 N of tension; both end points are towed at 5 cm/s
(reached over a 5 s ramp) along the lines (axial) or across them (transverse).  Fluid
drag is off, so in a steady tow the end points' pull is the friction on the masses, and
with every mass sliding faster than the stick regime's speed ``s F_n / c_v`` that is
``mu F_n`` on each: ``mu`` times the submerged weight of the length on the seabed.  Here
that length is ``L - l`` per line (the outer halves of the two end segments hang on the
buoy and the end points: ``half`` lumping), all of it in contact.
"""
import math

import numpy as np
import pytest
from scipy import sparse
from scipy.sparse.linalg import splu
from test_energy import conservative_model     # test/ is on pytest's path (rootdir)
from test_energy import DRIFT
from test_energy import energy_history
from test_energy import RTOL

from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import jacobian
from buoy_mooring_ros.model import trajectory

pytestmark = pytest.mark.model

DENSITY, GRAVITY = 1025.0, 9.81
DIAMETER, MASS_PER_LENGTH = 0.0288, 5.09          # m, kg/m: w = 43.4 N/m submerged
AREA = math.pi / 4.0 * DIAMETER**2
WEIGHT = (MASS_PER_LENGTH - DENSITY * AREA) * GRAVITY   # N/m
LENGTH, MASSES = 8.0, 8
SEGMENT = LENGTH / (MASSES + 1)
SEABED = 1.0e5            # N/m: the masses sink 0.39 mm
SPAN = 0.1                # m beyond the unstretched lines: about 2500 N of tension
EA = 2.0e5                # N
MU_T, MU_A = 0.5, 0.25    # two different coefficients, so each case shows which one acts
DAMPING = 7000.0          # N s/m: the stick regime ends at 38.6 N / 7000 N s/m = 5.5 mm/s
SPEED, RAMP = 0.05, 5.0   # m/s, s
SETTLE, WINDOW, SAMPLE = 15.0, 20.0, 0.01    # s
# The integrator's tolerances: at the default 5e-5 (on 0.39 mm of sinking) the masses
# ring on the seabed spring, which has no damping, at several cm/s; at these the masses
# at rest stay below 3e-5 m/s (measured).
TOLERANCES = {'rtol': 1e-7, 'atol': 1e-8}


def drag_params(**overrides) -> dict:
    """Return the parameters of the two-line drag case (module docstring)."""
    radius = 0.3
    volume = 4.0 / 3.0 * math.pi * radius**3
    params = {
        'initial_state': 'equilibrium', 'water.depth': 10.0, 'seabed.stiffness': SEABED,
        'seabed.friction.transverse': MU_T, 'seabed.friction.axial': MU_A,
        'seabed.friction.damping': DAMPING, 'buoy.radius': radius,
        'buoy.mass': DENSITY * volume - WEIGHT * SEGMENT / GRAVITY,
        'buoy.drag_coefficient': [0.0, 0.0, 0.0], 'buoy.rotational_drag_coefficient': 0.0,
        'buoy.position': [0.0, 0.0, 0.05], 'lines': ['a1', 'a2']}
    for name, sign in (('a1', 1.0), ('a2', -1.0)):
        prefix = f'line.{name}.'
        params.update({
            prefix + 'attachment': [sign * radius, 0.0, 0.0],
            prefix + 'end_point': [sign * (radius + LENGTH + SPAN), 0.0, 0.0],
            prefix + 'length': LENGTH, prefix + 'masses': MASSES,
            prefix + 'diameter': DIAMETER, prefix + 'youngs_modulus': EA / AREA,
            prefix + 'mass_per_length': MASS_PER_LENGTH, prefix + 'damping': 50.0,
            prefix + 'drag_normal': 0.0, prefix + 'drag_tangential': 0.0})
    params.update(overrides)
    return params


def tow(direction: np.ndarray) -> dict:
    """Tow both end points at SPEED along ``direction``; return window means and extremes."""
    model = assembly.MooringModel(parameters.from_params(drag_params()))
    y = equilibrium.solve(model).state
    for line in range(2):
        start = model.config.lines[line].end_point
        model.set_end_point(line, trajectory.Trajectory(
            np.array(start), np.array([0.0, RAMP]), np.array([[0.0, 0.0, 0.0],
                                                              SPEED * direction])))
    stepper = integrate.Stepper(model, y, **TOLERANCES)
    stepper.advance_to(SETTLE)
    layout = model.layout
    pulls, normals, slowest, tension = [], [], np.inf, 0.0
    for t in np.arange(SETTLE, SETTLE + WINDOW, SAMPLE):
        y = stepper.advance_to(float(t))
        model.rhs(float(t), y)
        c = model.rotation_matrix(y)
        # The force that moves the end points: minus the line loads on them (their own
        # motion is prescribed and steady), world frame.
        pulls.append(-(model.work.forces[layout.end_index] @ c.T).sum(0))
        depth = -(model.work.points[layout.mass_index] @ c.T)[:, 2]
        normals.append(SEABED * np.maximum(depth, 0.0).sum())
        assert np.all(depth > 0.0), f't = {t:.2f} s: a mass left the seabed ({depth})'
        speeds = np.linalg.norm(y[model.n_q + 6:].reshape(-1, 3), axis=1)
        slowest = min(slowest, float(speeds.min()))
        tension = max(tension, float(model.work.tension.max()))
    pulls = np.array(pulls)
    half = len(pulls) // 2
    return {'pull': pulls.mean(0), 'halves': (pulls[:half].mean(0), pulls[half:].mean(0)),
            'normal': float(np.mean(normals)), 'slowest': slowest, 'tension': tension,
            'tangent': model.work.tangent @ model.rotation_matrix(y).T}


BOTTOM_WEIGHT = 2 * WEIGHT * (LENGTH - SEGMENT)    # N: the two lines' length on the seabed


@pytest.fixture(scope='module')
def resting() -> tuple:
    """Return the drag case's model and its state at rest (static solve, done once)."""
    model = assembly.MooringModel(parameters.from_params(drag_params()))
    return model, equilibrium.solve(model).state


@pytest.mark.needs_jit
@pytest.mark.parametrize('case, direction, mu', [
    ('axial', np.array([1.0, 0.0, 0.0]), MU_A),
    ('transverse', np.array([0.0, 1.0, 0.0]), MU_T)])
def test_a_line_dragged_slowly_needs_the_coulomb_force(case, direction, mu):
    """
    The mean pull over 20 s of a steady tow is mu W_bottom within 1 %.

    Budget of the 1 %: (a) the pull is not constant: the buoy sways between the lines,
    undamped (sliding friction does not depend on the speed), by +-19 N with a 3.3 s
    period across and +-4.4 N with 0.4 s along (measured); a mean over 20 s is within
    amplitude x period / (pi x 20 s) = 1.0 N (0.32 %) of the steady value, and the two
    10 s halves within twice that (1.3 %) of each other; (b) the end points stay at
    z = 0 while the masses sink h = w l / k_E = 0.39 mm, so each end segment carries
    T h / l of the last mass's weight: 2 T h / l < 2.4 N (0.37 %) for the two lines,
    checked on the model's own normal forces (measured 2.1-2.2 N); (c) across, the
    lines bow by their friction (largest slope 0.061 measured, mu w L / T = 0.07
    expected): the friction's share along the tow is above cos 0.07 (0.25 %).  Measured:
    -0.33 % along (the end segments' share), +0.01 % across.  In the stick regime the
    force would be mu c_v V instead, a third of the Coulomb force here: each mass must
    slide faster than s F_n / c_v = 5.5 mm/s all through the window.
    """
    result = tow(direction)
    expected = mu * BOTTOM_WEIGHT
    stick_speed = WEIGHT * SEGMENT / DAMPING
    assert result['slowest'] > stick_speed, (
        f'{case}: slowest mass {result["slowest"]:.4f} m/s, in the stick regime below '
        f'{stick_speed:.4f} m/s')
    end_support = 2 * result['tension'] * (WEIGHT * SEGMENT / SEABED) / SEGMENT
    assert abs(result['normal'] - BOTTOM_WEIGHT) < end_support, (
        f'{case}: normal forces {result["normal"]:.2f} N, expected the weight on the '
        f'seabed {BOTTOM_WEIGHT:.2f} N within {end_support:.2f} N')
    first, second = (np.dot(h, direction) for h in result['halves'])
    assert abs(first - second) < 0.013 * expected, (
        f'{case}: mean pulls of the two halves {first:.2f} N and {second:.2f} N differ '
        f'by more than 1.3 % of {expected:.2f} N')
    pull = np.dot(result['pull'], direction)
    assert abs(pull - expected) < 0.01 * expected, (
        f'{case}: steady pull {pull:.2f} N, expected mu W = {mu:g} x {BOTTOM_WEIGHT:.2f} N '
        f'= {expected:.2f} N within 1 %')
    sideways = np.linalg.norm(result['pull'][:2] - pull * direction[:2])
    assert sideways < 0.01 * expected, f'{case}: pull across the tow {sideways:.3g} N'


def test_friction_is_zero_at_rest_and_off_is_a_no_op(resting):
    """
    At rest the friction vanishes: dy/dt with friction equals dy/dt without, bit for bit.

    The same with friction off (both coefficients 0) whatever the other two settings:
    the kernel returns before touching the forces, so the paper's cases are unchanged.
    """
    on, y = resting
    off = assembly.MooringModel(parameters.from_params(drag_params(
        **{'seabed.friction.transverse': 0.0, 'seabed.friction.axial': 0.0})))
    other = assembly.MooringModel(parameters.from_params(drag_params(
        **{'seabed.friction.transverse': 0.0, 'seabed.friction.axial': 0.0,
           'seabed.friction.damping': 1.0, 'seabed.friction.static_scale': 3.0})))
    assert np.array_equal(on.rhs(0.0, y), off.rhs(0.0, y))
    moving = y.copy()
    moving[on.n_q:] += 0.01 * np.sin(np.arange(on.n_u))       # every speed nonzero
    assert not np.array_equal(on.rhs(0.0, moving), off.rhs(0.0, moving))
    assert np.array_equal(off.rhs(0.0, moving), other.rhs(0.0, moving))


@pytest.mark.needs_jit
def test_a_line_at_rest_on_the_seabed_stays_at_rest(resting):
    """
    From rest on the seabed, friction on: 20 s later every speed is still below 1e-4 m/s.

    The friction is zero at rest and only opposes motion, so nothing starts it; the
    integrator's noise at these tolerances stays below 3e-5 m/s (friction on or off).
    """
    model, y = resting
    stepper = integrate.Stepper(model, y, **TOLERANCES)
    for t in (5.0, 10.0, 20.0):
        speed = np.abs(stepper.advance_to(t)[model.n_q:]).max()
        assert speed < 1e-4, f't = {t:g} s: largest speed {speed:.3g}'


@pytest.mark.needs_jit
def test_friction_only_takes_energy_out():
    """
    §10.2 released from rest with friction and nothing else dissipative: E never rises.

    The heavy lines fall onto the seabed near the anchors and slide there; without
    friction their energy is conserved to DRIFT of the largest kinetic energy
    (test_energy.py).  With it, no sample's energy may exceed an earlier one by more than
    that drift, and the friction must have taken out much more than it (100 times).
    """
    friction = {'seabed.friction.transverse': 1.0, 'seabed.friction.axial': 0.7}
    history = energy_history(conservative_model('paper_10_2_three_lines.yaml', friction),
                             RTOL)
    total, scale = history['total'], history['kinetic'].max()
    rise = np.max(total - np.minimum.accumulate(total)) / scale
    assert rise < DRIFT, f'energy rose by {rise:.3g} of the largest kinetic energy'
    assert history['depth'].max() > 0.01, 'no mass pressed into the seabed'
    lost = (total[0] - total[-1]) / scale
    assert lost > 100 * DRIFT, f'friction took out {lost:.3g} of the largest kinetic energy'


def moving_state(model: assembly.MooringModel, rest: np.ndarray) -> np.ndarray:
    """Return the state ``rest`` of ``model`` with random speeds, in both regimes."""
    rng = np.random.default_rng(3)
    y = rest.copy()
    speeds = rng.normal(0.0, 0.02, (model.n_u - 6) // 3 * 3).reshape(-1, 3)
    speeds[::2] *= 0.05         # every other mass slower than 5.5 mm/s: the stick regime
    y[model.n_q + 6:] = speeds.ravel()
    return y


def test_the_jacobian_has_the_friction_s_speed_derivative(resting):
    """
    In the masses' rows the Jacobian's speed columns equal central differences of dy/dt.

    Those columns hold the structural damping and the friction (stick regime:
    mu c_v P; Coulomb: (mu F_n / |V|) (P - e e^T)); drag and added mass are off here, and
    the rest of these rows depends on positions only.  Masses in both regimes, none
    within a step of the stick speed.  Central differences with a 1e-7 m/s step agree to
    1.1e-9 of the largest entry (9e-9 with 1e-8, 1.5e-7 with 1e-9: round-off); allowed
    1e-7.  Without the friction the same columns differ by the stick regime's
    mu c_v / m (hundreds per second).
    """
    model, rest = resting
    y = moving_state(model, rest)
    analytic = jacobian.StiffJacobian(model)(0.0, y).toarray()
    rows = slice(model.n_q + 6, model.size)
    numeric = np.empty((model.size - model.n_q - 6, model.size - model.n_q - 6))
    for i in range(numeric.shape[1]):
        step = np.zeros(model.size)
        step[model.n_q + 6 + i] = 1e-7
        numeric[:, i] = ((model.rhs(0.0, y + step) - model.rhs(0.0, y - step)) / 2e-7)[rows]
    np.testing.assert_allclose(analytic[rows, rows], numeric,
                               atol=1e-7 * np.abs(numeric).max())
    free = assembly.MooringModel(parameters.from_params(drag_params(
        **{'seabed.friction.transverse': 0.0, 'seabed.friction.axial': 0.0})))
    without = jacobian.StiffJacobian(free)(0.0, y).toarray()[rows, rows]
    assert np.abs(without - numeric).max() > 100.0, 'friction leaves the Jacobian unchanged'


def test_the_structured_solve_with_friction_equals_the_sparse_lu(resting):
    """(I - c J) x = b by the block solve, friction blocks included, equals splu (1e-10)."""
    model, rest = resting
    y = moving_state(model, rest)
    stiff = jacobian.StiffJacobian(model)
    linearization = stiff.linearization(0.0, y)
    assert np.abs(linearization.seabed_damping).max() > 0.0
    c = 0.01
    w = sparse.identity(model.size, format='csc') - c * jacobian.matrix(model, linearization)
    b = np.random.default_rng(4).normal(size=model.size)
    expected = splu(w.tocsc()).solve(b)
    np.testing.assert_allclose(stiff.solve(linearization, c, b), expected, rtol=0,
                               atol=1e-10 * np.abs(expected).max())


@pytest.mark.parametrize('name, value, reason', [
    ('seabed.friction.transverse', -0.1, 'must be >= 0'),
    ('seabed.friction.axial', -1.0, 'must be >= 0'),
    ('seabed.friction.axial', float('nan'), 'must be finite'),
    ('seabed.friction.damping', 0.0, 'must be > 0'),
    ('seabed.friction.static_scale', 0.5, 'must be >= 1'),
    ('seabed.friction.transverse', 'rough', 'must be a number')])
def test_bad_friction_values_are_refused_naming_the_parameter(name, value, reason):
    """A bad value gives the one-line ConfigError ``<parameter>: <reason>``."""
    with pytest.raises(schema.ConfigError) as error:
        parameters.from_params(drag_params(**{name: value}))
    message = str(error.value)
    assert message.startswith(f'{name}: {reason}') and '\n' not in message, message
