"""
The compiled Rosenbrock-W integrators and the stiff Jacobian they use.

ROS2 and ROS34PW2 must keep their order with the approximate Jacobian (W-methods; ROS3PW
its W-order 2), damp what they cannot resolve (L-stable; at a floor ROS3PW steps as
ROS34PW2), solve W exactly through its block structure, and, with
:class:`StiffJacobian`, be accurate on the paper's cases at the step sizes of the waves.
"""
from pathlib import Path

import numpy as np
import pytest
from scipy import sparse
from scipy.sparse.linalg import splu

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import jacobian
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import rosenbrock
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.model.jacobian import StiffJacobian
from buoy_mooring_ros.model.rosenbrock import Rosenbrock

pytestmark = pytest.mark.model

CONFIG = Path(__file__).resolve().parents[1] / 'config'


def fixed_steps(model: MooringModel, y0: np.ndarray, scheme: str, count: int,
                duration: float, **options) -> Rosenbrock:
    """Return the integrator after ``count`` equal steps over ``duration`` (s)."""
    h = duration / count
    solver = Rosenbrock(model.rhs, 0.0, y0, duration, model=model, scheme=scheme,
                        first_step=h, max_step=h, **options)
    while solver.status == 'running':
        solver.step()
    assert solver.status == 'finished'
    return solver


@pytest.mark.needs_jit
@pytest.mark.parametrize('scheme, lowest, highest',
                         [('ROS2', 2, 2), ('ROS34PW2', 3, 3), ('ROS3PW', 2, 3)])
def test_order_with_the_approximate_jacobian(scheme, lowest, highest):
    """
    Fixed steps, halved three times: the error falls by 2^order with the stiff Jacobian.

    The W-method property: the order holds for any matrix in W, here the approximate
    Jacobian that leaves out drag, fluid inertia, gravity and the turning terms.  §10.2
    (soft lines) from equilibrium with the buoy pushed, 1 s in 25 to 200 steps, against
    DOP853 at 1e-12; the ratio must lie within 10 % of 2^order (measured: ROS2 4.01-4.09,
    ROS34PW2 7.96-7.99, the same with the Jacobian kept 4 or 16 steps; the next term of
    the error series is O(h)).  ROS3PW is of order 3 with the exact Jacobian and 2 with
    any other: its ratio lies between, within 10 % of 4 and 8 (measured 8.21-8.69, the
    terms of the Jacobian's defect are small here).  Tolerances of 1e3 accept every
    step.
    """
    model = build('paper_10_2_three_lines')
    y0 = equilibrium.solve(model).state
    y0[model.n_q + 3:model.n_q + 6] += [0.05, 0.02, 0.1]
    reference = integrate.simulate(model, 1.0, y0, method='DOP853', rtol=1e-12,
                                   atol=1e-12).y[:, -1]
    errors = [np.abs(fixed_steps(model, y0, scheme, count, 1.0, rtol=1e3, atol=1e3).y
                     - reference).max() for count in (50, 100, 200)]
    for coarse, fine in zip(errors, errors[1:]):
        assert 0.9 * 2**lowest < coarse / fine < 1.1 * 2**highest, errors


def test_bounded_cost_steps_are_stable_through_snaps():
    """
    Steps of 50 ms, three times the axial period, damp the lines' axial ringing.

    §11 released from straight unstretched lines (``as_given``): every segment snaps
    taut in the first step and rings at ~15 ms.  In the bounded-cost mode (``min_step``,
    slack segments taut in the Jacobian) ROS34PW2 with 20 fixed steps over 1 s, its
    Jacobian taken at steps 0 and 16 (it is kept 16 steps and no step fails), stays
    bounded: every speed below 5 m/s (the buoy rises at ~0.5 m/s, the largest speed at
    1 s; an undamped ringing would grow by orders of magnitude a step, as it does with a
    Jacobian without the slack segments: 1e43 after three steps).
    """
    model = build('paper_11_three_lines_in_waves')
    solver = fixed_steps(model, model.initial_state(), 'ROS34PW2', 20, 1.0,
                         rtol=1e6, atol=1e6, min_step=0.05)
    assert np.all(np.isfinite(solver.y))
    assert np.abs(solver.y[model.n_q:]).max() < 5.0


def test_the_stiff_limits_of_the_methods():
    """
    R(infinity): 0 for ROS2 and ROS34PW2 (L-stable), 1 - sqrt(3) for ROS3PW.

    Rang & Angermann (2005) give R(infinity) = 1 - sqrt(3) (-0.732) for ROS3PW and its
    embedded method alike, and 0 for ROS34PW2 with 0.48 in magnitude for its embedded
    method; the tableaus' coefficients are printed to 16-17 digits, so 1e-12.
    """
    limits = {name: rosenbrock.stiff_limit(tab) for name, tab in rosenbrock.METHODS.items()}
    assert abs(limits['ROS2']) < 1e-12 and abs(limits['ROS34PW2']) < 1e-12, limits
    assert abs(limits['ROS3PW'] - (1.0 - np.sqrt(3.0))) < 1e-12, limits
    embedded = rosenbrock.METHODS['ROS3PW']._replace(m=rosenbrock.METHODS['ROS3PW'].m_hat)
    assert abs(rosenbrock.stiff_limit(embedded) - (1.0 - np.sqrt(3.0))) < 1e-12
    assert rosenbrock.L_STABLE == ('ROS2', 'ROS34PW2')


def stability(tab: rosenbrock.Tableau, z: complex, ratio: float) -> complex:
    """R(z) of one step on y' = lambda y, z = h lambda, with W factored at ratio x h."""
    stages = []
    for i in range(tab.m.size):
        point = 1.0 + sum(tab.a[i, j] * stages[j] for j in range(i))
        coupling = sum(tab.c[i, j] * stages[j] for j in range(i))
        stages.append((z * point + coupling) / (1.0 / tab.gamma - ratio * z))
    return 1.0 + tab.m @ np.array(stages)


def test_a_factorization_serves_only_steps_the_methods_stay_stable_at():
    """
    Steps within KEEP_FACTOR of W's own: A-stable, and the L-stable two damp a stiff mode.

    A step h on W factored at h_W takes the matrix (h_W / h) J (rosenbrock's docstring).
    At both ends of the band (h_W / h = 1.3 and 1 / 1.3) |R(z)| stays at most 1 over a
    polar grid of the left half-plane (|z| from 0.1 to 1e8; 1e-12 for the rounding), and
    the limit R(infinity) of ROS2 and ROS34PW2 is at most 0.46 in magnitude (computed:
    0.458 for ROS34PW2 at h_W / h = 1.3, 0.271 at 1 / 1.3; ROS2 0.200 and 0.233) where
    it is 0 at h = h_W; ROS3PW's 0.557 and 0.757 there (0.732 at h = h_W).  The
    band cannot be 2: from a step about 1.63 times h_W's on, ROS34PW2 amplifies what it
    cannot resolve (|R(infinity)| = 1.33 at h_W / h = 0.6, 6.5 at 0.5).  Inside the band
    ROS3PW's limit peaks at 0.775 (h_W / h = 0.845): 0.78 is allowed over nine ratios.
    """
    assert rosenbrock.KEEP_FACTOR == 1.3
    grid = [r * np.exp(1j * angle) for r in np.logspace(-1, 8, 60)
            for angle in np.linspace(0.5 * np.pi, np.pi, 25)]
    for name, tab in rosenbrock.METHODS.items():
        for ratio in (rosenbrock.KEEP_FACTOR, 1.0 / rosenbrock.KEEP_FACTOR):
            largest = max(abs(stability(tab, z, ratio)) for z in grid)
            assert largest <= 1.0 + 1e-12, (name, ratio, largest)
            limit = rosenbrock.stiff_limit(tab, ratio)
            assert abs(stability(tab, -1e12, ratio) - limit) < 1e-9, (name, ratio)
        for ratio in np.linspace(1.0 / rosenbrock.KEEP_FACTOR, rosenbrock.KEEP_FACTOR, 9):
            limit = abs(rosenbrock.stiff_limit(tab, ratio))
            assert limit <= (0.46 if name in rosenbrock.L_STABLE else 0.78), (name, ratio)
    stiff = rosenbrock.METHODS['ROS34PW2']
    assert abs(rosenbrock.stiff_limit(stiff, 0.6)) > 1.3
    assert abs(rosenbrock.stiff_limit(stiff, 0.5)) > 6.4


def test_a_floor_steps_ros3pw_as_ros34pw2():
    """
    With a floor ROS3PW, which is not L-stable, takes ROS34PW2's steps; without, its own.

    §11 from equilibrium, 1 s with a 20 ms floor: the states are those of ROS34PW2 with
    the same floor to the last bit.  The floor lifted, the next second is ROS3PW's: three
    right-hand sides a step (one for each of its two later stages and the one at the
    step's end; a step retried for an old Jacobian costs more, so at least three).
    """
    model = build('paper_11_three_lines_in_waves')
    y0 = equilibrium.solve(model).state
    floored = integrate.Stepper(model, y0, method='ROS3PW', min_step=0.02)
    l_stable = integrate.Stepper(model, y0, method='ROS34PW2', min_step=0.02)
    np.testing.assert_array_equal(floored.advance_to(1.0), l_stable.advance_to(1.0))
    floored.set_min_step(0.0)
    nfev, steps = floored.nfev, floored.n_steps
    floored.advance_to(2.0)
    per_step = (floored.nfev - nfev) / (floored.n_steps - steps)
    assert 3.0 <= per_step < 3.5, per_step


def test_setting_or_lifting_a_floor_renews_the_jacobian():
    """
    With a floor the Jacobian takes slack segments as taut: one taken without is renewed.

    §11 from equilibrium: 1 s without a floor, then a 20 ms floor, then another floor,
    then none.  Turning the floor on or off marks the Jacobian for renewal and the next
    step takes one (its age is below the 16 steps after which it would be renewed
    anyway); changing a floor's value keeps it.
    """
    model = build('paper_11_three_lines_in_waves')
    stepper = integrate.Stepper(model, equilibrium.solve(model).state, method='ROS34PW2')
    stepper.advance_to(1.0)
    scalars = stepper._state.scalars
    for floor, renewed in ((0.02, True), (0.03, False), (0.0, True)):
        scalars[rosenbrock.AGE] = 0.0       # no renewal for age within the next step
        njev = stepper.njev
        stepper.set_min_step(floor)
        assert (scalars[rosenbrock.HAVE_JACOBIAN] == 0.0) == renewed, floor
        stepper.advance_to(scalars[rosenbrock.T] + 1e-6)     # one step past the last one
        assert stepper.njev - njev == (1 if renewed else 0), floor


def build(name: str, **overrides) -> MooringModel:
    """Return the model of config/<name>.yaml with flat-name overrides."""
    return MooringModel(parameter_files.load_system(CONFIG / f'{name}.yaml', overrides))


def perturbed(damping: float, slack_damping: bool = False, slack: bool = False) -> tuple:
    """
    Return (model, state): a perturbed §11 state, the non-stiff loads of the lines off.

    ``slack``: a1's first mass moved 5 % of the way to its attachment, which leaves that
    line's first segment slack by about 0.14 m (its static stretch is about 6 cm).
    """
    overrides = {'waves.components': [], 'buoy.drag_coefficient': [0.0, 0.0, 0.0],
                 'seabed.stiffness': 0.0}
    neutral = 1025.0 * np.pi / 4 * 0.0099975**2      # kg/m: no net weight
    for name in ('a1', 'a2', 'a3'):
        overrides.update({f'line.{name}.drag_normal': 0.0,
                          f'line.{name}.drag_tangential': 0.0,
                          f'line.{name}.added_mass_normal': 0.0,
                          f'line.{name}.mass_per_length': neutral,
                          f'line.{name}.damping': damping,
                          f'line.{name}.slack_damping': slack_damping,
                          f'line.{name}.masses': 4})
    overrides['line.a1.attachment'] = [0.3, 0.2, -0.5]
    overrides['line.a2.attachment'] = [-0.3, 0.4, -0.5]
    model = build('paper_11_three_lines_in_waves', **overrides)
    rng = np.random.default_rng(7)
    y = equilibrium.solve(model).state + rng.normal(0.0, 1e-3, model.size)
    y[model.n_q:] += rng.normal(0.0, 0.05, model.n_u)
    y[:4] /= np.linalg.norm(y[:4])      # a unit quaternion, as integrated states are
    if slack:
        first = slice(model.n_q - 3 * model.layout.n_masses,
                      model.n_q - 3 * model.layout.n_masses + 3)     # a1's q_1
        y[first] *= 0.95
        model.rhs(0.0, y)
        assert model.work.tension[0] == 0.0
    return model, y


def jacobians(damping: float, slack_damping: bool = False, slack: bool = False) -> tuple:
    """Return (model, analytic, central-difference) Jacobians on a :func:`perturbed` state."""
    model, y = perturbed(damping, slack_damping, slack)
    analytic = StiffJacobian(model)(0.0, y).toarray()
    numeric = np.empty_like(analytic)
    for i in range(model.size):
        step = np.zeros(model.size)
        step[i] = 1e-7
        numeric[:, i] = (model.rhs(0.0, y + step) - model.rhs(0.0, y - step)) / 2e-7
    rows = np.r_[4:model.n_q, model.n_q + 6:model.size]
    return model, analytic[rows], numeric[rows]


def test_stiff_jacobian_matches_finite_differences_in_the_stiff_rows():
    """
    The analytic Jacobian is exact in the kinematic and lumped-mass rows.

    On a perturbed §11 state with offset attachments, with the non-stiff loads of those
    rows switched off (drag, waves, added mass, and the lines' net weight, by neutrally
    buoyant lines: gravity turns with the buoy frame).  Without damping every column is
    exact; with damping the velocity columns are, while the position columns leave out
    the damping force's turning with the segment (C^S |dv| / L, about 5e-6 of the largest
    entry here).  Central differences with a 1e-7 step are good to about 1e-7 of the
    largest entry (they change by less than that from a 1e-6 to a 1e-8 step).
    """
    model, analytic, numeric = jacobians(damping=0.0)
    np.testing.assert_allclose(analytic, numeric, atol=1e-6 * np.abs(numeric).max())
    model, analytic, numeric = jacobians(damping=50.0)
    speeds = slice(model.n_q, model.size)
    np.testing.assert_allclose(analytic[:, speeds], numeric[:, speeds],
                               atol=1e-6 * np.abs(numeric).max())


def test_slack_damping_damps_a_slack_segment_by_its_stretch_rate():
    """
    With ``slack_damping`` a slack segment's ends get -/+ C^S (rate) t, eq. (7.5) slack.

    a1's first segment is slack (:func:`perturbed`): the two right-hand sides differ by
    that force alone, which on a1's first mass (a mass block m I here: no added mass) is
    an acceleration of -C^S ((v_1 - v_0) . t_1) t_1 / m_1, to round-off of the terms that
    both share (1e-9 of the largest acceleration).
    """
    taut_only, y = perturbed(damping=50.0, slack=True)
    damped, _ = perturbed(damping=50.0, slack_damping=True, slack=True)
    difference = damped.rhs(0.0, y) - taut_only.rhs(0.0, y)
    work = damped.work
    t = work.tangent[0].copy()
    rate = (work.velocities[1] - work.velocities[0]) @ t
    assert abs(rate) > 1e-3          # the perturbed speeds stretch or shorten it
    first = slice(damped.n_q + 6, damped.n_q + 9)
    expected = -50.0 * rate * t / damped.layout.point_mass[1]
    scale = np.abs(damped.rhs(0.0, y)).max()
    np.testing.assert_allclose(difference[first], expected, atol=1e-9 * scale)
    others = np.ones(damped.size, bool)
    others[first] = False
    others[damped.n_q:damped.n_q + 6] = False        # the buoy takes the other end's force
    np.testing.assert_array_equal(difference[others], 0.0)


@pytest.mark.parametrize('slack_damping', [False, True])
def test_the_jacobian_damps_a_slack_segment_as_the_right_hand_side_does(slack_damping):
    """
    The velocity columns are exact with a slack segment, damped or not while slack.

    As above with damping (the position columns leave out the damping force's turning),
    a1's first segment slack: with ``slack_damping`` it is damped in the right-hand side
    and in the Jacobian, without it in neither; the damping's share in the velocity
    columns of a mass (C^S / m, about 160 1/s here) is far above the 1e-6 of the largest
    entry that central differences resolve, so a Jacobian that left it out (or put it in
    without the right-hand side) fails.
    """
    model, analytic, numeric = jacobians(damping=50.0, slack_damping=slack_damping,
                                         slack=True)
    speeds = slice(model.n_q, model.size)
    np.testing.assert_allclose(analytic[:, speeds], numeric[:, speeds],
                               atol=1e-6 * np.abs(numeric).max())


@pytest.mark.parametrize('coordinates, masses', [('quaternion', 10), ('angles', 10),
                                                 ('quaternion', 1)])
def test_structured_solve_of_w_equals_the_sparse_lu(coordinates, masses):
    """
    The block solve of (I - c J) x = b through the masses' speeds equals scipy's splu.

    On a perturbed §11 state with offset attachments, for Euler parameters and angles
    and for lines of one mass (first and last at once): to 1e-10 relative (the two
    eliminations differ in round-off only; measured 3e-12 to 7e-16).
    """
    overrides = {f'line.{name}.masses': masses for name in ('a1', 'a2', 'a3')}
    overrides.update({'line.a1.attachment': [0.3, 0.1, -0.2],
                      'orientation_coordinates': coordinates})
    model = build('paper_11_three_lines_in_waves', **overrides)
    rng = np.random.default_rng(5)
    y = model.initial_state() + rng.normal(0.0, 1e-2, model.size)
    if coordinates == 'quaternion':
        y[:4] /= np.linalg.norm(y[:4])
    stiff = StiffJacobian(model)
    linearization = stiff.linearization(0.0, y)
    c = 0.04
    w = sparse.identity(model.size, format='csc') - c * jacobian.matrix(model, linearization)
    b = rng.normal(size=model.size)
    expected = splu(w.tocsc()).solve(b)
    computed = stiff.solve(linearization, c, b)
    np.testing.assert_allclose(computed, expected, rtol=0, atol=1e-10 * np.abs(expected).max())


@pytest.mark.needs_jit
@pytest.mark.parametrize('method, bound, evaluations',
                         [('auto', 3e-4, 1000), ('ROS2', 2.5e-3, 2000)])
def test_rosenbrock_on_the_sphere_in_waves_against_a_tight_reference(
        method, bound, evaluations):
    """
    The default integrator and ROS2 follow a tight reference on §10.3.

    From equilibrium over 10 s at the default rtol = atol = 5e-5, RMS error of the
    tension at the buoy against DOP853 at 1e-9, as a share of its 1236 N range: `auto`
    (ROS34PW2 here) 0.091 N, 0.007 %, with 404 rhs evaluations; ROS2 0.92 N, 0.07 %, with
    946; RK45 at 1e-6 needs 22700, held by stability.  The bounds are four and three and a
    half times the measured errors, and two and a half and two times the measured
    evaluations.
    """
    model = build('paper_10_3_sphere_in_waves')
    y0 = equilibrium.solve(model).state
    times = np.linspace(0.0, 10.0, 101)
    reference = integrate.simulate(model, 10.0, y0, t_eval=times, method='DOP853',
                                   rtol=1e-9, atol=1e-9)
    result = integrate.simulate(model, 10.0, y0, t_eval=times,
                                method=integrate.resolve_method(model, method))

    def tension(run):
        return np.array([outputs.snapshot(model, t, run.y[:, i]).lines['a1'].tensions[0]
                         for i, t in enumerate(run.t)])

    expected, computed = tension(reference), tension(result)
    rms = np.sqrt(np.mean((computed - expected) ** 2))
    assert rms < bound * np.ptp(expected), (rms, np.ptp(expected))
    assert result.nfev < evaluations


def test_the_stepper_and_solve_ivp_take_the_same_steps():
    """
    The compiled loop of the Stepper and the OdeSolver for solve_ivp are one integrator.

    §10.3 (73 unknowns) in waves from equilibrium, the state at 2 s: solve_ivp runs on
    to 2.5 s so that its steps are not cut at 2 s; both then interpolate the same step
    through 2 s, so the states agree to round-off (1e-12 of their scale).
    """
    model = build('paper_10_3_sphere_in_waves')
    y0 = equilibrium.solve(model).state
    run = integrate.simulate(model, 2.5, y0, t_eval=[2.0], method='ROS34PW2')
    stepper = integrate.Stepper(model, y0, method='ROS34PW2')
    y = stepper.advance_to(2.0)
    np.testing.assert_allclose(y, run.y[:, 0], rtol=0, atol=1e-12 * np.abs(y).max())


def test_simulate_without_t_eval_keeps_every_step():
    """
    Without ``t_eval`` solve_ivp returns the state after each step, not one state n times.

    The OdeSolver's ``y`` once was the integrator's work array, which solve_ivp keeps by
    reference, so the trajectory came back constant.  §10.3 in waves for 2 s: the states
    differ from step to step, and the last is the one that ``t_eval=[2.0]`` interpolates
    at the end of the same last step (round-off, 1e-12 of the state's scale).
    """
    model = build('paper_10_3_sphere_in_waves')
    y0 = equilibrium.solve(model).state
    run = integrate.simulate(model, 2.0, y0, method='ROS34PW2')
    assert run.y.shape[1] == run.t.size > 2
    assert np.all(np.abs(np.diff(run.y, axis=1)).max(axis=0) > 0.0)
    at_end = integrate.simulate(model, 2.0, y0, t_eval=[2.0], method='ROS34PW2')
    np.testing.assert_allclose(run.y[:, -1], at_end.y[:, 0], rtol=0,
                               atol=1e-12 * np.abs(at_end.y).max())
