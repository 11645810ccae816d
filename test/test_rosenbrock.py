"""
The linearly implicit integrator ROS2 and the stiff Jacobian it uses.

ROS2 must be second order whatever Jacobian it is given (a W-method), L-stable on stiff
springs, and, with :class:`StiffJacobian`, accurate on the paper's cases at the step
sizes of the waves.
"""
from pathlib import Path

import numpy as np
import pytest
from scipy import sparse
from scipy.integrate import solve_ivp
from scipy.sparse.linalg import splu

from buoy_mooring_ros.model import config
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.model.jacobian import StiffJacobian
from buoy_mooring_ros.model.rosenbrock import ROS2
from buoy_mooring_ros.model.rosenbrock import ROS34PW2

CONFIG = Path(__file__).resolve().parents[1] / 'config'


def oscillator(t, y):
    """Return dy/dt of a forced and lightly damped spring, natural frequency 2 rad/s."""
    return np.array([y[1], -4.0 * y[0] - 0.1 * y[1] + np.cos(t)])


@pytest.mark.parametrize('exact', [True, False])
@pytest.mark.parametrize('solver, order, steps', [(ROS2, 2, (160, 320, 640)),
                                                  (ROS34PW2, 3, (40, 80, 160))])
def test_order_with_exact_and_with_wrong_jacobian(solver, order, steps, exact):
    """
    Fixed steps, halved twice: the error falls by 2^order, also with a wrong Jacobian.

    The W-method property: the order holds for any matrix in W (here half the true
    one).  The ratio must lie within 10 % of 2^order (measured: ROS2 3.82 and 3.92 with
    the exact matrix, 3.89 and 3.95 with the wrong one; ROS34PW2 8.08-8.14 and 7.98-7.99;
    the next term of the error series is O(h)).
    """
    matrix = np.array([[0.0, 1.0], [-4.0, -0.1]]) * (1.0 if exact else 0.5)
    reference = solve_ivp(oscillator, (0.0, 2.0), [1.0, 0.0], method='DOP853',
                          rtol=1e-12, atol=1e-12).y[:, -1]
    errors = []
    for count in steps:
        h = 2.0 / count
        integrator = solver(oscillator, 0.0, np.array([1.0, 0.0]), 2.0,
                            jac=lambda t, y: sparse.csc_matrix(matrix), first_step=h,
                            rtol=1e3, atol=1e3, max_step=h)
        while integrator.status == 'running':
            integrator.step()
        errors.append(np.abs(integrator.y - reference).max())
    for coarse, fine in zip(errors, errors[1:]):
        assert abs(coarse / fine / 2**order - 1.0) < 0.1, errors


def test_l_stable_on_a_stiff_spring():
    """
    A spring of 10^6 rad/s stepped at h = 0.1 s is damped out, not amplified.

    L-stability: the stiff component decays within a few steps whatever h (|R(inf)| = 0).
    """
    stiff = np.array([[0.0, 1.0], [-1e12, 0.0]])

    def rate(t, y):
        return stiff @ y

    solver = ROS2(rate, 0.0, np.array([1.0, 0.0]), 1.0,
                  jac=lambda t, y: sparse.csc_matrix(stiff), first_step=0.1,
                  rtol=1e6, atol=1e6, max_step=0.1)
    for _ in range(5):
        solver.step()
    assert np.abs(solver.y[0]) < 1e-3


def build(name: str, **overrides) -> MooringModel:
    """Return the model of config/<name>.yaml with flat-name overrides."""
    return MooringModel(config.load_system(CONFIG / f'{name}.yaml', overrides))


def jacobians(damping: float) -> tuple:
    """Return (analytic, central-difference) Jacobians on a perturbed §11 state."""
    overrides = {'waves.components': [], 'buoy.drag_coefficient': [0.0, 0.0, 0.0],
                 'seabed.stiffness': 0.0}
    neutral = 1025.0 * np.pi / 4 * 0.0099975**2      # kg/m: no net weight
    for name in ('a1', 'a2', 'a3'):
        overrides.update({f'line.{name}.drag_normal': 0.0,
                          f'line.{name}.drag_tangential': 0.0,
                          f'line.{name}.added_mass_normal': 0.0,
                          f'line.{name}.mass_per_length': neutral,
                          f'line.{name}.damping': damping,
                          f'line.{name}.masses': 4})
    overrides['line.a1.attachment'] = [0.3, 0.2, -0.5]
    overrides['line.a2.attachment'] = [-0.3, 0.4, -0.5]
    model = build('paper_11_three_lines_in_waves', **overrides)
    rng = np.random.default_rng(7)
    y = equilibrium.solve(model).state + rng.normal(0.0, 1e-3, model.size)
    y[model.n_q:] += rng.normal(0.0, 0.05, model.n_u)
    y[:4] /= np.linalg.norm(y[:4])      # a unit quaternion, as integrated states are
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


@pytest.mark.parametrize('coordinates, masses', [('quaternion', 10), ('angles', 10),
                                                 ('quaternion', 1)])
def test_banded_solve_of_w_equals_the_sparse_lu(coordinates, masses):
    """
    The banded solve of (I - c J) x = b through the masses' speeds equals scipy's splu.

    On a perturbed §11 state with offset attachments, for Euler parameters and angles
    and for lines of one mass (first and last at once): to 1e-10 relative (the two
    eliminations differ in round-off only; measured 1e-14).
    """
    overrides = {f'line.{name}.masses': masses for name in ('a1', 'a2', 'a3')}
    overrides.update({'line.a1.attachment': [0.3, 0.1, -0.2],
                      'orientation_coordinates': coordinates})
    model = build('paper_11_three_lines_in_waves', **overrides)
    rng = np.random.default_rng(5)
    y = model.initial_state() + rng.normal(0.0, 1e-2, model.size)
    if coordinates == 'quaternion':
        y[:4] /= np.linalg.norm(y[:4])
    linearization = StiffJacobian(model).linearization(0.0, y)
    c = 0.04
    w = sparse.identity(model.size, format='csc') - c * linearization.matrix()
    b = rng.normal(size=model.size)
    expected = splu(w.tocsc()).solve(b)
    computed = linearization.factor(c).solve(b)
    np.testing.assert_allclose(computed, expected, rtol=0, atol=1e-10 * np.abs(expected).max())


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


def test_dense_and_sparse_factorizations_take_the_same_steps(monkeypatch):
    """
    W factored dense (LAPACK, up to DENSE_SIZE unknowns) or by splu gives the same run.

    §10.3 (73 unknowns) over 2 s in waves from equilibrium: the two LUs differ in
    round-off only, so the step sequence is the same and the end states agree to 1e-9 of
    their scale (measured 3.5e-14).
    """
    from buoy_mooring_ros.model import rosenbrock

    model = build('paper_10_3_sphere_in_waves')
    y0 = equilibrium.solve(model).state
    assert model.size <= rosenbrock.DENSE_SIZE
    dense = integrate.simulate(model, 2.0, y0, method='ROS34PW2')
    monkeypatch.setattr(rosenbrock, 'DENSE_SIZE', 0)
    sparse_run = integrate.simulate(model, 2.0, y0, method='ROS34PW2')
    assert dense.nfev == sparse_run.nfev
    np.testing.assert_allclose(dense.y[:, -1], sparse_run.y[:, -1], rtol=0,
                               atol=1e-9 * np.abs(dense.y[:, -1]).max())
