"""
Convergence of the lumped-mass line with the number of masses, and the stepper's states.

Statics (§10.3: the 1.5 m sphere on its 20 m line in 25 m of water, no waves).  A
lumped-mass chain under gravity carries in each segment exactly the continuous line's
tension at some arclength: the weight lumped above the segment is that of the line above
a point of it.  So

* the line force on the buoy is the buoy's net buoyancy plus the external force, for any
  number of masses (force balance of the buoy);
* the tension B_1 of the first segment is the continuous tension at the buoy, T(L0),
  with ``paper`` lumping (S_1 wholly on P_1), and T(L0 - l/2), at the middle of S_1,
  with ``half`` lumping (half of S_1 on the buoy): it tends to T(L0) only at first order
  in the segment length l there;
* for a vertical line the buoy position is exact too (the stretch of each segment is
  the midpoint rule applied to a linear tension);
* for an inclined line the segments are straight chords of a curved line, and the buoy
  position converges at second order in l to Irvine's elastic catenary (10.3)-(10.4).

The discrete static states of the inclined line are built here by marching the force
balance from the buoy down to the anchor (exact, no iteration), and checked to be
equilibria of the model: its accelerations there are round-off.

Dynamics: :class:`integrate.Stepper` at 0.02 s ticks gives the states of
:func:`integrate.simulate` with ``t_eval`` at the same ticks, to the tolerance.
"""
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import catenary
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.system import SystemConfig

pytestmark = pytest.mark.model

CONFIG = Path(__file__).resolve().parents[1] / 'config'
CASE = CONFIG / 'paper_10_3_sphere_in_waves.yaml'
MASSES = (10, 20, 40)
UP = np.array([0.0, 0.0, 1.0])


def _system(masses: int, lumping: str, pull: float) -> SystemConfig:
    """Return §10.3 in still water with ``masses`` masses and a horizontal ``pull`` (N)."""
    params = parameter_files.load_parameter_file(CASE)
    params.update({'line.a1.masses': masses, 'line.a1.lumping': lumping,
                   'waves.components': [], 'initial_state': 'as_given',
                   'external.force': [pull, 0.0, 0.0], 'external.frame': 'world'})
    return parameters.from_params(params)


def _line_constants(cfg: SystemConfig) -> tuple:
    """Return L0 (m), EA (N), w (N/m) of the line and V (N), the buoy's net buoyancy."""
    line = cfg.lines[0]
    water = cfg.water
    w = catenary.submerged_weight_per_length(line.mass_per_length[0], line.diameter[0],
                                             water.density, water.gravity)
    area = np.pi / 4.0 * line.diameter[0]**2
    buoyancy = (water.density * cfg.buoy.volume - cfg.buoy.mass) * water.gravity
    return float(line.segment_length.sum()), line.youngs_modulus[0] * area, w, buoyancy


def discrete_static_line(cfg: SystemConfig) -> tuple:
    """
    Return G (3,) and the mass positions (n, 3), world, of the static lumped-mass line.

    March down from the buoy: the buoy's balance gives the pull of S_1 (external force,
    net buoyancy and, for ``half`` lumping, the weight of S_1's upper half at P_0), each
    mass's balance the pull of the next segment; each segment is a straight chord of its
    stretched length ``l + B / k``.  Line attached at G, no current.
    """
    line = cfg.lines[0]
    rho, g = cfg.water.density, cfg.water.gravity
    n = line.masses
    upper, lower = np.full(n + 1, 0.5), np.full(n + 1, 0.5)
    if line.lumping == 'paper':
        upper[0], lower[0], upper[-1], lower[-1] = 0.0, 1.0, 1.0, 0.0
    length = line.segment_length
    area = np.pi / 4.0 * line.diameter**2
    weight = (line.mass_per_length - rho * area) * g * length
    stiffness = line.youngs_modulus * area / length
    buoyancy = (rho * cfg.buoy.volume - cfg.buoy.mass) * g * UP
    pull = -(cfg.external.force + buoyancy) + upper[0] * weight[0] * UP   # B_1 t_1
    chords = []
    for k in range(n + 1):
        tension = np.linalg.norm(pull)
        chords.append(pull / tension * (length[k] + tension / stiffness[k]))
        if k < n:
            pull = pull + (lower[k] * weight[k] + upper[k + 1] * weight[k + 1]) * UP
    nodes = line.end_point - np.cumsum(np.array(chords)[::-1], axis=0)[::-1]
    return nodes[0], nodes[1:]


def _check(quantity: str, expected, computed, tolerance: float, context: str) -> None:
    error = np.max(np.abs(np.asarray(computed) - np.asarray(expected)))
    assert error <= tolerance, (f'{context}: {quantity}: expected {expected}, computed '
                                f'{computed}, error {error:.3g} > {tolerance:.3g}')


@pytest.mark.parametrize('lumping', ['half', 'paper'])
def test_vertical_line_statics_are_exact_for_any_number_of_masses(lumping):
    """
    §10.3 in still water: the model's static state is the continuous line's, n = 10..40.

    Buoy height ``L0 + (V L0 - w L0^2 / 2) / EA`` above the anchor (20.786 m), line
    force on the buoy V (1965.18 N), B_1 = V (``paper``) or V - w l / 2 (``half``).
    Measured errors of equilibrium.solve: below 7e-11 m and 4e-10 N (allowed 1e-8, 1e-6).
    """
    for n in MASSES:
        cfg = _system(n, lumping, 0.0)
        model = assembly.MooringModel(cfg)
        y = equilibrium.solve(model).state
        snap = outputs.snapshot(model, 0.0, y)
        length, ea, w, buoyancy = _line_constants(cfg)
        height = length + (buoyancy * length - 0.5 * w * length**2) / ea
        segment = length / (n + 1)
        first = buoyancy - (0.5 * w * segment if lumping == 'half' else 0.0)
        context = f'{lumping} lumping, {n} masses'
        _check('G (m)', cfg.lines[0].end_point + height * UP, snap.position, 1e-8, context)
        _check('line force on the buoy (N)', [0.0, 0.0, -buoyancy],
               snap.lines['a1'].fairlead_force, 1e-6, context)
        _check('B_1 (N)', first, snap.lines['a1'].tensions[0], 1e-6, context)


@pytest.mark.parametrize('lumping', ['half', 'paper'])
def test_inclined_line_converges_at_second_order(lumping):
    """
    §10.3 pulled sideways by 1000 N: the buoy position converges as l^2 to the catenary.

    With n + 1 segments the error ratio of second order between n = 10, 20, 40 is
    (21/11)^2 = 3.64 and (41/21)^2 = 3.81.  Measured errors 3.7e-9, 1.0e-9, 2.7e-10 m
    (``half``; ratios 3.645, 3.812) and 3.9e-8, 1.1e-8, 2.9e-9 m (``paper``; 3.556,
    3.763); allowed: ratios within 10 % of second order.  The line force on the buoy is
    |(H, V)| = 2204.98 N for every n; B_1 is T(L0) (``paper``) or T(L0 - l/2) (``half``,
    whose error to T(L0) halves with l: 0.072, 0.038, 0.019 N).  The states are the
    model's equilibria: its largest acceleration is 1.5e-13 of B_1 / m_j (allowed 1e-11).
    """
    pull = 1000.0
    errors = []
    for n in MASSES:
        cfg = _system(n, lumping, pull)
        model = assembly.MooringModel(cfg)
        position, masses = discrete_static_line(cfg)
        y = model.pack(np.eye(3), position, masses)
        length, ea, w, buoyancy = _line_constants(cfg)
        context = f'{lumping} lumping, {n} masses'
        accelerations = model.rhs(0.0, y)[model.n_q:]
        scale = np.hypot(pull, buoyancy) / model.layout.point_mass[model.layout.mass_index].min()
        _check('static accelerations (m/s^2)', 0.0, accelerations, 1e-11 * scale, context)
        a, b = catenary.span(pull, buoyancy, length, ea, w)
        exact = cfg.lines[0].end_point + np.array([a, 0.0, b])
        errors.append(np.linalg.norm(position - exact))
        snap = outputs.snapshot(model, 0.0, y)
        _check('|line force on the buoy| (N)', np.hypot(pull, buoyancy),
               np.linalg.norm(snap.lines['a1'].fairlead_force), 1e-8, context)
        at = length - (0.5 * length / (n + 1) if lumping == 'half' else 0.0)
        _check('B_1 (N)', catenary.tension(at, pull, buoyancy, length, w),
               snap.lines['a1'].tensions[0], 1e-8, context)
    segments = np.array(MASSES) + 1.0
    expected = (segments[1:] / segments[:-1])**2
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all(np.abs(ratios / expected - 1.0) < 0.1), (
        f'{lumping} lumping: buoy position errors {errors} m for n = {MASSES}: ratios '
        f'{ratios}, expected (second order) {expected}')


@pytest.mark.needs_jit
@pytest.mark.parametrize('method, tolerance', [('ROS2', 1e-4), ('DOP853', 1e-6)])
def test_stepper_ticks_give_the_states_of_simulate(method, tolerance):
    """
    §10.3 in waves from equilibrium, 1 s: Stepper.advance_to at 0.02 s = simulate(t_eval).

    Both drive the same solver from the same state, so they take the same steps and read
    the ticks off the same dense output: identical states, to 1e-12 (round-off of the
    two paths' arithmetic).  simulate runs 0.5 s past the last tick, so that the step
    that solve_ivp shortens to end at t_end is not one that holds a tick (a tick inside a
    shortened step differs by that step's own error and the dense output's, not
    controlled by the solver: 7.9 tolerances at 1.0 s for DOP853, measured against a
    reference at rtol 1e-11, where simulate's step end was off by 0.0025).  ROS2 at
    rtol = atol = 1e-4, DOP853 at 1e-6.
    """
    cfg = _system(10, 'half', 0.0)
    params = dict(cfg.params)
    params['waves.components'] = [0.2, 5.0, 0.0, 0.0]
    model = assembly.MooringModel(parameters.from_params(params))
    y0 = equilibrium.solve(model).state
    rtol = atol = tolerance
    ticks = np.arange(1, 51) * 0.02
    result = integrate.simulate(model, ticks[-1] + 0.5, y0, t_eval=ticks, method=method,
                                rtol=rtol, atol=atol)
    assert result.success, result.message
    stepper = integrate.Stepper(model, y0, method=method, rtol=rtol, atol=atol)
    for i, t in enumerate(ticks):
        y = stepper.advance_to(t)
        expected = result.y[:, i]
        error = np.abs(y - expected)
        worst = int(np.argmax(error / (np.abs(expected) + 1.0)))
        assert np.all(error <= 1e-12 * (np.abs(expected) + 1.0)), (
            f'{method}, t = {t:.2f} s: state[{worst}] expected (simulate) '
            f'{expected[worst]:.15g}, computed (Stepper) {y[worst]:.15g}')
    assert stepper.t == ticks[-1]
    assert stepper.n_steps > 0 and stepper.nfev > 0


def test_static_solver_finds_the_inclined_equilibrium_with_20_masses():
    """
    equilibrium.solve returns the discrete static state of §10.3 pulled by 1000 N, n = 20.

    To 1e-8 m against the state worked down from the buoy (the discretization error is
    1e-9 m).  This once failed: least_squares with the inexact LSMR trust-region solver
    stopped at its evaluation limit 4.8e-5 m off; the sparse Newton solve converges in a
    few steps.
    """
    cfg = _system(20, 'half', 1000.0)
    model = assembly.MooringModel(cfg)
    position, masses = discrete_static_line(cfg)
    result = equilibrium.solve(model)
    snap = outputs.snapshot(model, 0.0, result.state)
    context = f'equilibrium.solve ({result.iterations} evaluations, residual ' \
              f'{result.residual:.3g} N)'
    _check('G (m)', position, snap.position, 1e-8, context)
    _check('masses (m)', masses, snap.lines['a1'].nodes[1:-1], 1e-8, context)
