"""
Surface buoys (docs/model.md, "Surface buoys"): drafts, periods, waves and energy.

Each check is against the closed form of the floating body it names: Archimedes'
draft, the heave period 2 pi sqrt((m + A_33) / (rho g A_wp)) and the roll period from
the metacentric height, the decrement of quadratic drag, the heave of a buoy in waves
much longer than itself, and the energy of a damped buoy in calm water.  The buoys
drift: no lines (``lines: []``).  Moored: a buoy its slack lines let float, and
config/surface_buoy.yaml on slack chains in a current.
"""

import math
from pathlib import Path
import re

import numpy as np
import pytest
from scipy import optimize

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import hydrostatics
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import relaxation
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.simulation import Simulation

pytestmark = pytest.mark.simulation

RHO, G, DEPTH = 1025.0, 9.81, 50.0
RADIUS, HEIGHT, OFFSET = 1.5, 2.0, 0.4          # the discus of config/surface_buoy.yaml
MASS = 3000.0
REPO = Path(__file__).resolve().parents[1]

# Tight integration for the periods and the energy: at rtol 1e-9 the phase error over
# a few periods is ~1e-8 of a period, far inside the tolerances below.
RTOL, ATOL = 1e-9, 1e-10


def drifting(tmp_path: Path, buoy: str, extra: str = '') -> MooringModel:
    """Return the model of a parameter file with ``buoy`` (YAML flow map) and no lines."""
    path = tmp_path / 'drifting.yaml'
    path.write_text(f"""buoy_mooring:
  ros__parameters:
    initial_state: as_given
    water: {{density: {RHO}, depth: {DEPTH}, gravity: {G}}}
    buoy: {buoy}
    lines: []
{extra}""")
    return MooringModel(parameter_files.load_system(path, ros_rules=True))


def cylinder(tmp_path: Path, drag: float = 0.0, added: str = '[-1.0, -1.0, -1.0]',
             extra: str = '') -> MooringModel:
    return drifting(tmp_path, f'{{shape: cylinder, radius: {RADIUS}, height: {HEIGHT}, '
                              f'shape_offset: [0.0, 0.0, {OFFSET}], mass: {MASS}, '
                              f'drag_coefficient: [{drag}, {drag}, {drag}], '
                              f'added_mass: {added}, position: [0.0, 0.0, {DEPTH}]}}', extra)


def wet(model: MooringModel, y: np.ndarray) -> np.ndarray:
    """Return the wetted part of state ``y`` in still water (hydrostatics.submerged)."""
    buoy, out = model.buoy, np.zeros(hydrostatics.WET_SIZE)
    hydrostatics.submerged(buoy.shape, buoy.radius, buoy.half_height, buoy.shape_offset,
                           model.rotation_matrix(y), np.ascontiguousarray(model.split(y)[1]),
                           buoy.still_level, out)
    return out


def at_rest(model: MooringModel) -> np.ndarray:
    return equilibrium.solve(model).state


def heeled(model: MooringModel, rest: np.ndarray, axis: int, angle: float) -> np.ndarray:
    """Return ``rest`` turned by ``angle`` (rad) about b_1 or b_2 (``axis``), G held."""
    y = rest.copy()
    g_pos = model.rotation_matrix(rest) @ model.split(rest)[1]
    y[:4] = 0.0
    y[axis], y[3] = math.sin(angle / 2), math.cos(angle / 2)
    k = model.n_orientation
    y[k:k + 3] = model.rotation_matrix(y).T @ g_pos     # OG . b_i of the turned buoy
    return y


def crossings(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Return the times of the upward zero crossings of ``x``, linearly interpolated."""
    up = np.flatnonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))
    return t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])


def heave_rows(model: MooringModel) -> tuple:
    k = model.n_orientation
    return k + 2, model.n_q + 5      # OG . b_3 and v . b_3 (upright: z and its rate)


# The static solve's state is off the exact rest by its force residual (N, what it
# reports) over the stiffness it acts on; 1e-12 m more is the rounding of heights of 50 m.
ROUNDING = 1e-12


def test_the_sphere_floats_at_archimedes_draft(tmp_path):
    radius, mass = 0.5, 200.0
    model = drifting(tmp_path, f'{{radius: {radius}, mass: {mass}, '
                               f'position: [0.0, 0.0, {DEPTH}]}}')
    solved = equilibrium.solve(model)
    volume = 4.0 / 3.0 * math.pi * radius**3
    fraction = mass / (RHO * volume)
    cap = optimize.brentq(lambda k: k * k * (3 * radius - k) / (4 * radius**3) - fraction,
                          0.0, 2.0 * radius, xtol=1e-15)
    z = model.split(solved.state)[1][2]
    waterplane = RHO * G * math.pi * (radius**2 - (cap - radius) ** 2)   # N/m in heave
    assert z == pytest.approx(DEPTH - (cap - radius),
                              abs=solved.residual / waterplane + ROUNDING)
    assert wet(model, solved.state)[0] == pytest.approx(
        fraction, abs=solved.residual / (RHO * G * volume) + ROUNDING)


def test_the_cylinder_floats_upright_at_archimedes_draft(tmp_path):
    model = cylinder(tmp_path)
    solved = equilibrium.solve(model)
    draft = MASS / (RHO * math.pi * RADIUS**2)
    z = model.split(solved.state)[1][2]
    stiffness = RHO * G * math.pi * RADIUS**2     # N/m in heave
    tolerance = solved.residual / stiffness + ROUNDING
    assert z == pytest.approx(DEPTH - draft + 0.5 * HEIGHT - OFFSET, abs=tolerance)
    # upright: a heel would be the residual moment over the righting M g GM (~28 kN m)
    np.testing.assert_allclose(model.rotation_matrix(solved.state), np.eye(3),
                               atol=solved.residual / (MASS * G * 0.9) + ROUNDING)
    report = equilibrium.afloat(model, solved.state)   # what `buoy-mooring-sim equilibrium` says
    assert report['draft'] == pytest.approx(draft, abs=tolerance)
    assert report['displaced_volume'] == pytest.approx(
        MASS / RHO, abs=math.pi * RADIUS**2 * tolerance)


def test_heave_period_and_decay(tmp_path):
    """Free heave of the discus: the period of m + A_33 on rho g A_wp, and its drag decay."""
    model = cylinder(tmp_path)
    rest = at_rest(model)
    z_row, _ = heave_rows(model)
    z_rest = rest[z_row]
    fraction = wet(model, rest)[0]
    added = fraction * model.config.buoy.added_mass[2]
    period = 2.0 * math.pi * math.sqrt((MASS + added) / (RHO * G * math.pi * RADIUS**2))
    y0 = rest.copy()
    y0[z_row] += 0.01
    t = np.linspace(0.0, 4.0 * period, 4001)
    run = integrate.simulate(model, t[-1], y0, t_eval=t, rtol=RTOL, atol=ATOL)
    times = crossings(t, run.y[z_row] - z_rest)
    # The stiffness rho g A_wp is exact while the waterline is on the side wall; the added
    # mass f A_33 changes with the draft by +-0.01 m / H = 0.5 % of itself, which changes
    # the period at second order in that (a first-order change averages out over a cycle):
    # 1e-4 of it.
    assert np.diff(times).mean() == pytest.approx(period, rel=1e-4)

    drag = 1.0
    damped = cylinder(tmp_path, drag=drag)
    amplitude0 = 0.05
    y0 = at_rest(damped).copy()
    y0[z_row] += amplitude0
    t = np.linspace(0.0, 4.0 * period, 8001)
    run = integrate.simulate(damped, t[-1], y0, t_eval=t, rtol=RTOL, atol=ATOL)
    x = run.y[z_row] - z_rest
    peaks = [x[i] for i in range(1, x.size - 1) if x[i - 1] < x[i] >= x[i + 1] and x[i] > 0]
    peaks = np.array([amplitude0] + peaks)
    # Quadratic drag c |x'| x' with c = 1/2 rho C_D A_B^(3) takes (8/3) c w^2 A^3 a cycle
    # from the energy 1/2 k A^2: the amplitude falls by (8/3) (c / (m + A_33)) A^2 a cycle
    # (harmonic balance, first order in (8/3) c A / m ~ 0.09 here; the neglected terms are
    # of its square relative to the decrement: 1 %, so 3 % is the tolerance).
    c = 0.5 * RHO * drag * math.pi * RADIUS**2
    predicted = 8.0 / 3.0 * c / (MASS + added) * (peaks[:-1] * peaks[1:])
    np.testing.assert_allclose(-np.diff(peaks), predicted, rtol=0.03)


@pytest.mark.parametrize('axis', [0, 1], ids=['roll', 'pitch'])
def test_roll_and_pitch_periods_from_the_metacentric_height(tmp_path, axis):
    model = cylinder(tmp_path)
    rest = at_rest(model)
    draft = MASS / (RHO * math.pi * RADIUS**2)
    # GM = KB + BM - KG: B at half the draft, BM = I_wp / V = R^2 / (4 T), G at H/2 - offset
    # above the keel
    metacentric = 0.5 * draft + RADIUS**2 / (4.0 * draft) - (0.5 * HEIGHT - OFFSET)
    inertia = model.config.buoy.inertia[axis]
    period = 2.0 * math.pi * math.sqrt(inertia / (MASS * G * metacentric))
    angle = 0.02
    y0 = heeled(model, rest, axis, angle)
    t = np.linspace(0.0, 4.0 * period, 4001)
    run = integrate.simulate(model, t[-1], y0, t_eval=t, rtol=RTOL, atol=ATOL)
    roll = 2.0 * np.arcsin(run.y[axis])
    # the restoring moment is W GM sin(phi) + W (BM / 2) tan^2(phi) sin(phi) (wall-sided):
    # at phi = 0.02 rad that hardening shortens the period by ~(BM / GM) phi^2 / 4 = 1.4e-4
    # of it (the sin(phi) softening takes some back); heave couples in at second order
    # only: 2e-4 allows both
    assert np.diff(crossings(t, roll)).mean() == pytest.approx(period, rel=2e-4)


def test_in_long_waves_the_buoy_rides_the_surface(tmp_path):
    """Heave RAO -> 1: a 1 m sphere in 20 s waves (its own heave period ~1.4 s)."""
    wave = 0.2
    model = drifting(tmp_path, f'{{radius: 0.5, mass: 268.3, position: [0.0, 0.0, {DEPTH}]}}',
                     f'    waves: {{theory: airy, components: [{wave}, 20.0, 0.0, 0.0]}}\n')
    y0 = at_rest(model)
    z_row, _ = heave_rows(model)
    t = np.linspace(0.0, 120.0, 6001)
    run = integrate.simulate(model, t[-1], y0, t_eval=t, rtol=1e-8, atol=1e-9)
    late = t >= 60.0                   # the last three wave periods
    omega = 2.0 * math.pi / 20.0
    basis = np.column_stack([np.cos(omega * t[late]), np.sin(omega * t[late]),
                             np.ones(late.sum())])
    fit = np.linalg.lstsq(basis, run.y[z_row][late], rcond=None)[0]
    # Linear heave: RAO = (k_h - w^2 (rho V + A) e^(-k d_B)) / (k_h - w^2 (m + A)): with
    # m = rho V (afloat) it departs from 1 by (w / w_n)^2 (1 - e^(-k d_B)) < 1e-4.  The
    # sea is there at full height from t = 0, the buoy at rest in still water: its free
    # heave (1.4 s) started so still rings at 60 s, about 0.015 m, since only drag damps
    # it (no radiation damping, docs/model.md); its leak into the fit over 60 s at the
    # wave's frequency is below 1/(w_n 60 s) of it, 2e-4 m: 1 % allows it.
    assert math.hypot(fit[0], fit[1]) == pytest.approx(0.5 * wave, rel=0.01)


def test_a_damped_buoy_never_gains_energy(tmp_path):
    """In calm water with drag the mechanical energy falls (no added mass: module notes)."""
    model = cylinder(tmp_path, drag=1.0, added='[0.0, 0.0, 0.0]')
    rest = at_rest(model)
    z_row, _ = heave_rows(model)
    y0 = heeled(model, rest, 0, 0.2)
    y0[z_row] += 0.3                    # and lifted 0.3 m along its axis
    t = np.arange(0.0, 20.0, 0.02)
    run = integrate.simulate(model, t[-1], y0, t_eval=t, rtol=RTOL, atol=ATOL)
    inertia, buoy = model.config.buoy.inertia, model.buoy
    energy = []
    for y in run.y.T:
        c = model.rotation_matrix(y)
        _, og, _, u, _ = model.split(y)
        part = wet(model, y)
        centre = c @ (og + part[1:4])
        kinetic = 0.5 * MASS * u[3:] @ u[3:] + 0.5 * inertia @ u[:3] ** 2
        # the hydrostatic potential rho g f V_0 (h - z_B) of the wetted part (its
        # derivatives are the buoyancy and its moment) and the weight's M_0 g z_G
        potential = MASS * G * (c @ og)[2] + part[0] * buoy.displaced_mass * G * (
            DEPTH - centre[2])
        energy.append(kinetic + potential)
    energy = np.array(energy)
    assert energy[-1] < energy[0] - 0.5 * (energy[0] - energy.min())     # it does decay
    # between samples it may rise only by the integration's error: rtol 1e-9 of the
    # potential energy's scale M g z ~ 1.5e6 J is 1.5e-3 J
    assert np.diff(energy).max() <= 1.5e-3


def test_a_buoy_its_lines_cannot_hold_under_floats(tmp_path):
    """The default buoy on 40 m lines in 25 m of water: slack, they let it rise and float."""
    path = tmp_path / 'long_lines.yaml'
    lines = ''.join(f'      {name}: {{end_point: [{x}, {y}, 0.0], length: 40.0, masses: 4, '
                    f'diameter: 0.0099975, youngs_modulus: 6.369e8, '
                    f'mass_per_length: 0.08949}}\n'
                    for name, x, y in (('a1', 12.0, 0.0), ('a2', -6.0, 10.392304845413264),
                                       ('a3', -6.0, -10.392304845413264)))
    path.write_text('buoy_mooring:\n  ros__parameters:\n    initial_state: equilibrium\n'
                    '    water: {density: 1025.0, depth: 25.0, gravity: 9.81}\n'
                    '    buoy: {radius: 0.75, mass: 1611.0, position: [0.0, 0.0, 16.5]}\n'
                    '    lines: [a1, a2, a3]\n    line:\n' + lines)
    model = MooringModel(parameter_files.load_system(path, ros_rules=True))
    rest = at_rest(model)
    fraction = wet(model, rest)[0]
    # afloat, carrying the buoy and the hanging parts of its lines (at most their weight,
    # 3 x 40 m x 0.08949 kg/m less their buoyancy, in all)
    lines_mass = 3 * 40.0 * 0.08949
    assert 1611.0 / (1025.0 * model.config.buoy.volume) <= fraction
    assert fraction <= (1611.0 + lines_mass) / (1025.0 * model.config.buoy.volume)


SLACK = {f'line.c{i}.length': 160.0 for i in (1, 2, 3)}
"""config/surface_buoy.yaml's chains 20 m longer: 160 m, 0.8 m longer than an "L" (straight
down the 49.2 m below the fairleads at rest without current, then flat along the 110 m
to the anchors): nothing holds their grounded parts but the seabed."""
COARSE = {**SLACK, **{f'line.c{i}.masses': 4 for i in (1, 2, 3)}}
"""The same with 4 masses a line: the relaxation comes to rest in seconds."""


def test_a_slack_chain_in_a_current_starts_where_the_dynamics_bring_it_to_rest():
    """
    The surface buoy on slack chains in its file's 0.2 m/s current: at rest after a relaxation.

    At rest only a line's tension holds the current's drag on its grounded part
    (docs/model.md, "A slack chain in a current"): Newton's method and least squares find
    no rest state, the same solve does without the current, so the dynamics run from
    that rest with the current ramped in (model/relaxation.py) until Newton's method
    converges from the state reached (at 450 s with 4 masses a line, measured).  The
    buoy has drifted downstream (+x: 24 m from its rest without the current, measured;
    the check asks for 10 m), and the rest holds: over 20 s in calm water G moves by
    less than 1e-4 m (measured about 1e-6 m: Newton's residual is 3e-8 N, the
    integration's tolerance 5e-5 m).
    """
    path = REPO / 'config' / 'surface_buoy.yaml'
    coarse = {**COARSE, 'waves.spectrum.hs': 0.0}
    model = MooringModel(parameter_files.load_system(path, coarse))
    rest = equilibrium.solve(model)
    assert rest.relaxed > 0.0
    assert rest.residual <= 1e-6 * equilibrium._force_scale(model)
    still = equilibrium.solve(MooringModel(parameter_files.load_system(
        path, {**coarse, 'current': [0.0, 0.0, 0.0]})))
    drift = (outputs.snapshot(model, 0.0, rest.state).position
             - outputs.snapshot(model, 0.0, still.state).position)
    assert drift[0] > 10.0, drift

    run = Simulation(parameter_files.load_system(path, coarse))
    np.testing.assert_array_equal(run.y0, rest.state)
    start = run.snapshot().position
    assert np.abs(run.advance(20.0).position - start).max() < 1e-4


def test_the_relaxation_steps_with_ros34pw2_whatever_the_run_s_method():
    """
    With ``integrator.method: ROS3PW`` the relaxation comes to the same rest.

    ROS3PW is not L-stable, and on the friction's stick regime (a stiff damper) it gave
    up after 20000 steps for 50 s (docs/model.md, "Time integration"): the relaxation
    steps with rosenbrock.STIFF_METHOD, so the start is that of the default method to the
    last bit (the same steps from the same state).
    """
    path = REPO / 'config' / 'surface_buoy.yaml'
    coarse = {**COARSE, 'waves.spectrum.hs': 0.0}
    default = equilibrium.solve(MooringModel(parameter_files.load_system(path, coarse)))
    chosen = equilibrium.solve(MooringModel(parameter_files.load_system(
        path, {**coarse, 'integrator.method': 'ROS3PW'})))
    assert chosen.relaxed > 0.0
    np.testing.assert_array_equal(chosen.state, default.state)


def test_the_relaxation_of_slack_chains_at_20_masses_needs_the_friction_s_damping():
    """
    The file's own 20 masses a line: at rest after about 800 s, by the residual (measured).

    Without the friction's damping the grounded end of c1 swings for good and the solve
    refuses after 3000 s (measured, docs/model.md, "A slack chain in a current"); with
    it the residual of a relaxed state comes within the solve's tolerance, and Newton's
    method is not needed (the solve's report counts one evaluation).
    """
    path = REPO / 'config' / 'surface_buoy.yaml'
    model = MooringModel(parameter_files.load_system(path, {**SLACK, 'waves.spectrum.hs': 0.0}))
    rest = equilibrium.solve(model)
    assert rest.relaxed > 0.0 and rest.iterations == 1


def test_a_relaxation_stopped_by_the_wall_limit_or_a_held_buoy_says_so(monkeypatch):
    """The 4-mass slack chains: a wall limit of 0 s, or a prescribed (held) buoy, refuses."""
    path = REPO / 'config' / 'surface_buoy.yaml'
    coarse = {**COARSE, 'waves.spectrum.hs': 0.0}
    model = MooringModel(parameter_files.load_system(path, coarse))
    with pytest.raises(equilibrium.EquilibriumError, match='not relaxed: a prescribed buoy'):
        equilibrium.solve(model, hold_buoy=True)
    monkeypatch.setattr(relaxation, 'WALL_LIMIT', 0.0)
    with pytest.raises(equilibrium.EquilibriumError,
                       match='did not come to rest within 0 s of wall time'):
        equilibrium.solve(model)


def test_settle_says_when_the_dynamics_brought_the_rest():
    """Simulation.settle on the 4-mass slack chains: its answer says how long they took."""
    path = REPO / 'config' / 'surface_buoy.yaml'
    coarse = {**COARSE, 'waves.spectrum.hs': 0.0}
    run = Simulation(parameter_files.load_system(path, coarse))
    assert run.start_note.startswith('the rest state in the current was reached by ')
    run.advance(1.0)
    ok, message = run.settle()
    assert ok, message
    assert re.search(r'; the rest state in the current was reached by \d+ s of the dynamics',
                     message), message


@pytest.mark.parametrize('own', [False, True])
def test_the_relaxation_damps_with_the_file_s_friction_or_its_own(own):
    """relaxation._damped: the file's friction if it has one, else FRICTION; restored."""
    overrides = {'seabed.friction.transverse': 0.3, 'seabed.friction.axial': 0.2} if own else {}
    model = MooringModel(parameter_files.load_system(REPO / 'config' / 'surface_buoy.yaml',
                                                     overrides))
    before = model.buoy.seabed_friction.copy()
    with relaxation._damped(model):
        inside = model.buoy.seabed_friction.copy()
    np.testing.assert_array_equal(model.buoy.seabed_friction, before)
    expected = before.copy()
    if not own:
        expected[:2] = relaxation.FRICTION
    np.testing.assert_array_equal(inside, expected)


def test_a_slack_chain_that_does_not_come_to_rest_in_time_is_refused_with_the_way_round(
        monkeypatch):
    """
    The same with the relaxation cut at 100 s, before it comes to rest: refused, the way round.

    The static solve fails, naming the lines on the seabed, the relaxation's time and the
    way round.  The way round as the message says: the rest state without current, then
    the current set once running, ramped in over waves.ramp_time (10 s), in calm water.
    The buoy drifts downstream (+x) without a failure of the run: 9.5 m in 60 s with 20
    masses a line (measured; the check asks for 1 m, the sign and more than the slack of
    a taut mooring).
    """
    monkeypatch.setattr(relaxation, 'DURATION', 100.0)
    path = REPO / 'config' / 'surface_buoy.yaml'
    coarse = COARSE
    model = MooringModel(parameter_files.load_system(path, coarse))
    fluid, friction = model.fluid, model.buoy.seabed_friction.copy()
    with pytest.raises(equilibrium.EquilibriumError) as refused:
        equilibrium.solve(model)
    # the relaxation's ramped current and friction are gone again
    assert model.fluid is fluid
    np.testing.assert_array_equal(model.buoy.seabed_friction, friction)
    message = str(refused.value)
    assert 'static solve did not converge' in message
    assert 'without the current it converges' in message
    assert 'the current drags lines that lie on the seabed (c1, c2, c3)' in message
    assert ('; the dynamics, the current ramped in, did not come to rest within 100 s.'
            in message)
    assert 'start with current [0, 0, 0] and set the current once running' in message

    calm = {**SLACK, 'current': [0.0, 0.0, 0.0], 'waves.spectrum.hs': 0.0}
    run = Simulation(parameter_files.load_system(path, calm))
    start = run.snapshot().position
    run.set_sea(current=[0.2, 0.0, 0.0])
    end = run.advance(60.0).position
    assert end[0] - start[0] > 1.0, (start, end)


def test_a_solve_that_fails_for_another_reason_does_not_blame_the_current():
    """
    config/seabed_friction.yaml with a buoy heavier than its water: no word of the current.

    Its lines lie partly on the seabed in a current, but the solve fails without the
    current too (the lines cannot hold up a sinking buoy of 5 t), so the failure names no
    current (a reviewer's case: the message once blamed the current for it).
    """
    coarse = {f'line.{line}.masses': 4 for line in ('a1', 'a2', 'a3')}   # quicker
    with pytest.raises(equilibrium.EquilibriumError) as refused:
        equilibrium.solve(MooringModel(parameter_files.load_system(
            REPO / 'config' / 'seabed_friction.yaml', {'buoy.mass': 5000.0, **coarse})))
    assert 'static solve did not converge' in str(refused.value)
    assert 'current' not in str(refused.value)


def test_a_buoy_too_heavy_for_its_lines_is_refused_below_the_seabed():
    """
    The 5 t buoy of the test above in still water: its rest state is below the seabed.

    Newton's method finds it: G 7.1 m below the seabed (z = 0), hanging from the lines'
    first masses, pressed 1.1 m into the seabed spring (5.3), which the buoy itself does
    not touch in the model.  An equilibrium of the equations, but not one to start a buoy
    from: the solve refuses it and says why, with the net weight (5000 kg less the
    1812 kg of water its 1.77 m^3 displace, times g: 3.13e4 N).
    """
    coarse = {f'line.{line}.masses': 4 for line in ('a1', 'a2', 'a3')}
    with pytest.raises(equilibrium.EquilibriumError, match=r'below the seabed.*3\.128e\+04 N'):
        equilibrium.solve(MooringModel(parameter_files.load_system(
            REPO / 'config' / 'seabed_friction.yaml',
            {'buoy.mass': 5000.0, 'current': [0.0, 0.0, 0.0], **coarse})))
