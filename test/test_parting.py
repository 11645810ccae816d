"""
Lines that part (issue 23, model/parting.py, simulation/run.py): the physics of a break.

The cases are the default mooring (config/default.yaml: the §11 buoy on three light 20 m
lines, 10 masses each) in calm water, started at its static equilibrium, and the
conservative §10.2 system of test/test_energy.py for the energy balance.  A parted
segment carries nothing, so a mooring parted at the buoy's segment of a line with
``paper`` lumping (segment S_1 wholly on P_1: nothing of that line stays on the buoy) is
the mooring without that line plus a free piece held by the anchor.
"""
import math
from pathlib import Path

import numpy as np
import pytest
from test_energy import conservative_model     # test/ is on pytest's path (rootdir)
from test_energy import DRIFT
from test_energy import energy
from test_energy import RTOL

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import bounds
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import parting
from buoy_mooring_ros.model.events import EventDetector
from buoy_mooring_ros.simulation import failures
from buoy_mooring_ros.simulation import Simulation

pytestmark = pytest.mark.simulation

CONFIG = Path(__file__).resolve().parents[1] / 'config'
CALM = {'waves.components': [], 'current': [0.0, 0.0, 0.0], 'initial_state': 'equilibrium'}
ATOL = 5e-5       # m: integrator.atol of config/default.yaml, the positions' error scale


def default_params(**overrides) -> dict:
    """Return config/default.yaml's flat parameters in calm water, with ``overrides``."""
    params = parameter_files.load_parameter_file(CONFIG / 'default.yaml')
    params.update(CALM)
    params.update(overrides)
    return params


def without_line(params: dict, name: str) -> dict:
    """Return ``params`` with line ``name`` removed."""
    kept = {key: value for key, value in params.items()
            if not key.startswith(f'line.{name}.')}
    kept['lines'] = [line for line in params['lines'] if line != name]
    return kept


def static_snapshot(params: dict) -> outputs.Snapshot:
    """Return the snapshot of the static solve of ``params``."""
    model = assembly.MooringModel(parameters.from_params(params))
    return outputs.snapshot(model, 0.0, equilibrium.solve(model).state)


def test_a_mooring_parted_at_the_buoy_comes_to_rest_where_it_would_without_the_line():
    """
    a1 parted at the buoy: the buoy swings to the static solve of the file without a1.

    A buoy drag coefficient of 20 makes the swing about the a2-a3 axis overdamped at
    first (c x0 / m = 905 C_D 6 m / 2518 kg = 43): the buoy creeps most of the 6 m in
    about a minute (against a linear restoring force, quadratic drag makes sqrt(x) fall
    linearly), where the realistic 0.2 swings for an hour (the amplitude of a quadratic
    damping decays as 1/t).  What is left, a slow swing of millimetres, is checked as
    a damped oscillation about the static position: over the last 60 s (longer than its
    period, 60 s) the buoy's range of each coordinate contains it, up to the integrator's
    tolerance, and that range has shrunk since the window that ended 100 s before: below
    0.8 of it, where the 1/t decay of a quadratic damping gives 200/300 = 0.67 (measured
    0.50).  The anchor's
    piece lies on the seabed, slack: every mass at the depth w_j / k_E (1.6e-5 m) at
    which its net weight rests on the seabed spring (5.3), within the integrator's
    absolute tolerance on positions, and no tension above the stiffness of a segment
    times that tolerance.  ``~/settle`` then solves the parted mooring to the static
    solve without a1 to the solver's tolerance.
    """
    params = default_params(**{'line.a1.lumping': 'paper', 'seabed.damping': 50.0,
                               'buoy.drag_coefficient': [20.0, 20.0, 20.0]})
    static = static_snapshot(without_line(params, 'a1'))
    sim = Simulation(parameters.from_params(params))
    assert sim.part(0, 0)
    window = []
    for t in np.arange(0.5, 300.01, 0.5):
        snap = sim.advance(t)
        window.append(snap.position)
    positions = np.array(window)
    last, before = positions[-120:], positions[-320:-200]
    low, high = last.min(axis=0), last.max(axis=0)
    assert np.all(low - ATOL <= static.position) and np.all(static.position <= high + ATOL), (
        low, high, static.position)
    assert np.all(high - low < 0.8 * (before.max(axis=0) - before.min(axis=0)) + ATOL)
    piece = snap.lines['a1']
    line = sim.system.lines[0]
    weight = sim.model.layout.point_weight[1:line.masses + 1]
    np.testing.assert_allclose(piece.nodes[1:-1, 2], -weight / sim.system.seabed_stiffness,
                               rtol=0.0, atol=ATOL)
    stiffness = sim.model.layout.stiffness[1:line.masses + 1]
    assert np.all(piece.tensions[1:] <= stiffness * ATOL)
    ok, message = sim.settle()
    assert ok, message
    np.testing.assert_allclose(sim.snapshot().position, static.position, rtol=0.0, atol=1e-9)


@pytest.mark.parametrize('name, line, segment', [('default.yaml', 0, 4),
                                                 ('paper_11_three_lines_in_waves.yaml', 1, 3)])
def test_settle_hangs_the_buoys_piece_and_lays_the_anchors_on_the_seabed(name, line, segment):
    """
    The static solve of a parted mooring: each piece at rest on its own.

    Parted mid-line, in calm water without current: the piece on the buoy hangs
    plumb below its attachment (its masses' horizontal position that of the attachment
    to 1e-6 m, far above the solver's force tolerance over these 20 m lines) and the
    anchor's piece lies on the seabed at its masses' resting depth w_j / k_E, slack.
    (config/chain_polyester_chain_clump.yaml has no such state: its buoy's 9.7 t of net
    buoyancy lift it above the surface on the two lines left, outside the model of a
    submerged buoy.)
    """
    params = parameter_files.load_parameter_file(CONFIG / name)
    params.update(CALM)
    sim = Simulation(parameters.from_params(params))
    name_of = sim.line_names[line]
    sim.part(line, segment)
    ok, message = sim.settle()
    assert ok, message
    snap = sim.snapshot()
    nodes = snap.lines[name_of].nodes
    hanging = nodes[1:segment + 1]
    below_buoy = hanging[hanging[:, 2] > 1e-3]
    np.testing.assert_allclose(below_buoy[:, :2] - nodes[0, :2], 0.0, atol=1e-6)
    assert snap.lines[name_of].tensions[segment] == 0.0
    first = sim.model.layout.attachment_index[line]
    weight = sim.model.layout.point_weight[first + segment + 1:first + len(nodes) - 1]
    np.testing.assert_allclose(nodes[segment + 1:-1, 2],
                               -weight / sim.system.seabed_stiffness, atol=1e-9)


def parted_energy(model: assembly.MooringModel, y: np.ndarray, line: int,
                  segment: int) -> float:
    """
    Return the energy (J) that ``segment`` of ``line`` holds in state ``y``, from the config.

    Its strain energy 1/2 k Z_9^2 and the kinetic energy of its added mass on its two end
    masses, 1/2 w rho_f V C_a |v|^2 each with the lumping weights w (isotropic added mass,
    C_a,t = C_a,n, as in the conservative model): what the break takes from the energy
    of test_energy.py's reckoning (model/parting.py).  ``segment`` joins two lumped masses.
    """
    snap = outputs.snapshot(model, 0.0, y)
    nodes = snap.lines[model.line_names[line]].nodes
    cfg = model.config.lines[line]
    length = cfg.segment_length[segment]
    area = math.pi / 4.0 * cfg.diameter[segment]**2
    k = cfg.youngs_modulus[segment] * area / length
    stretch = max(np.linalg.norm(nodes[segment + 1] - nodes[segment]) - length, 0.0)
    first = sum(other.masses for other in model.config.lines[:line])
    speeds = model.split(y)[4][first + segment - 1:first + segment + 1]
    added = model.config.water.density * area * length * cfg.added_mass_normal[segment]
    layout = model.layout
    row = layout.segment_rows(line).start + segment
    weights = np.array([layout.to_left[row], layout.to_right[row]])
    return 0.5 * k * stretch**2 + 0.5 * added * float(weights @ (speeds**2).sum(axis=1))


def total(model: assembly.MooringModel, y: np.ndarray) -> tuple:
    """Return (total mechanical energy J, kinetic J) of test_energy's reckoning."""
    parts = energy(model, y)
    return parts['kinetic'] + parts['gravity'] + parts['seabed'] + parts['elastic'], \
        parts['kinetic']


def test_the_break_releases_the_segments_own_energy_and_nothing_else():
    """
    Conservative §10.2 (test_energy.py): a1 parts at t = 1 s at its second segment, taut.

    Before the break the total energy is conserved; from it on, the energy without what
    the parted segment held (:func:`parted_energy`: its spring and its added mass) is
    conserved instead, to test_energy's DRIFT of the largest kinetic energy (the
    integration's error at its RTOL): the break takes exactly that, and the parted
    segment does no work afterwards.  The released energy is checked to be there (> 1 J).
    """
    model = conservative_model('paper_10_2_three_lines.yaml', {})
    y0 = model.initial_state()
    first = integrate.simulate(model, 1.0, y0, method='DOP853', rtol=RTOL, atol=1e-12,
                               max_step=0.0)
    y1 = first.y[:, -1]
    released = parted_energy(model, y1, 0, 1)
    assert released > 1.0
    before, _ = total(model, y1)
    model.part(0, parting.Part(1, 1.0, 0.0, 'command'))
    times = np.linspace(1.0, 3.0, 101)
    after = integrate.simulate(model, 3.0, y1, t0=1.0, t_eval=times, method='DOP853',
                               rtol=RTOL, atol=1e-12, max_step=0.0)
    assert after.success, after.message
    history = [total(model, y) for y in after.y.T]
    energies = np.array([e for e, _ in history]) - np.array(
        [parted_energy(model, y, 0, 1) for y in after.y.T])
    kinetic = max(k for _, k in history)
    assert abs(energies[0] - (before - released)) <= 1e-9 * abs(before)
    assert np.abs(energies - energies[0]).max() <= DRIFT * kinetic


def test_with_damping_the_energy_after_the_break_never_rises():
    """
    §10.2 with line damping and drag on: after the break the energy only falls.

    The conservative model (isotropic added mass, which conserves energy: test_energy.py)
    with the segments' structural damping 5 N s/m and the drag of the buoy (C_D 0.5) and
    the lines (1.2, 0.01) restored: between samples 0.02 s apart the energy without the
    parted segment's share (:func:`parted_energy`) falls or stays, up to the conservative
    run's DRIFT of the largest kinetic energy (the integration error; the dissipation
    only adds to the fall).
    """
    drag = {'buoy.drag_coefficient': [0.5, 0.5, 0.5]}
    for line in ('a1', 'a2', 'a3'):
        drag.update({f'line.{line}.damping': 5.0, f'line.{line}.drag_normal': 1.2,
                     f'line.{line}.drag_tangential': 0.01})
    model = conservative_model('paper_10_2_three_lines.yaml', drag)
    first = integrate.simulate(model, 1.0, model.initial_state(), method='DOP853',
                               rtol=RTOL, atol=1e-12, max_step=0.0)
    y1 = first.y[:, -1]
    model.part(0, parting.Part(1, 1.0, 0.0, 'command'))
    times = np.linspace(1.0, 3.0, 101)
    after = integrate.simulate(model, 3.0, y1, t0=1.0, t_eval=times, method='DOP853',
                               rtol=RTOL, atol=1e-12, max_step=0.0)
    history = [total(model, y) for y in after.y.T]
    energies = np.array([e for e, _ in history]) - np.array(
        [parted_energy(model, y, 0, 1) for y in after.y.T])
    kinetic = max(k for _, k in history)
    assert np.diff(energies).max() <= DRIFT * kinetic
    assert energies[-1] < energies[0] - 100 * DRIFT * kinetic     # it does dissipate


def tension_series(params: dict, duration: float) -> tuple:
    """Return the tick times (s) and a1's tensions (ticks, 11) N, ticks 0.02 s apart."""
    sim = Simulation(parameters.from_params(params))
    times = np.arange(1, int(round(duration / 0.02)) + 1) * 0.02
    return times, np.array([sim.advance(t).lines['a1'].tensions for t in times])


def test_the_tension_trigger_fires_at_the_first_check_at_or_above_the_breaking_load():
    """
    default.yaml in its waves: a1 goes slack once a period and snaps taut again.

    With a breaking load far above every tension (rated, so checked on the same 0.02 s
    grid) the run gives the tensions at the checks; with a breaking load between the
    resting tension and the first snap's peak the line parts at the first check where a
    segment reaches it, at that segment (the largest ratio to the load: here the
    largest tension, the load is one value for the line), with that tension: equal to
    the bit, the runs being the same integration up to the break.
    """
    params = parameter_files.load_parameter_file(CONFIG / 'default.yaml')
    params['line.a1.breaking_load'] = 1e9
    times, tensions = tension_series(params, 16.0)
    load = 0.5 * (tensions[0].max() + tensions.max())
    first = int(np.argmax(tensions.max(axis=1) >= load))
    assert tensions.max(axis=1)[first] >= load > tensions[0].max()
    params['line.a1.breaking_load'] = load
    sim = Simulation(parameters.from_params(params))
    detector = EventDetector(sim.line_names, [11, 11, 11])
    events = []
    for t in times[:first + 5]:
        events += detector.observe(sim.advance(t))
    parts = [event for event in events if event.kind == 'part']
    assert len(parts) == 1
    part = parts[0]
    segment = int(np.argmax(tensions[first]))
    assert (part.t, part.line, part.segment, part.tension) == (
        times[first], 'a1', segment, tensions[first, segment])
    assert sim.parted['a1'].cause == 'tension'
    assert sim.snapshot().lines['a1'].tensions[segment] == 0.0
    assert not [e for e in events if e.line == 'a1' and e.segment == segment
                and e.kind != 'part' and e.t > part.t]


def test_a_failure_time_parts_the_line_exactly_then_and_once():
    """
    ``failure.time`` 7.345 s, between two checks and two ticks.

    The break is at 7.345 s exactly (the integration stops there), with the tension of
    the segment in the state then: that of an unbroken run advanced to 7.345 s, equal
    to the bit (the same integration).  After ``reset`` the line is whole again and the
    spent time does not part it again; ``parted`` set at run time parts it at
    ``failure.segment``, and a failure time set in the past parts it at once.
    """
    params = default_params(**{'line.a2.failure.time': 7.345, 'line.a2.failure.segment': 3})
    whole = Simulation(parameters.from_params(default_params()))
    reference = whole.advance(7.345).lines['a2'].tensions[3]
    sim = Simulation(parameters.from_params(params))
    sim.advance(7.0)
    assert sim.parted == {}
    sim.advance(8.0)
    assert sim.parted['a2'] == parting.Part(3, 7.345, reference, 'time')
    rigged = assembly.MooringModel(sim.system).layout
    assert sim.model.layout.stiffness[sim.model.layout.segment_rows(1)][3] == 0.0
    sim.reset()
    assert sim.parted == {}
    np.testing.assert_array_equal(sim.model.layout.stiffness, rigged.stiffness)
    np.testing.assert_array_equal(sim.model.layout.damping, rigged.damping)
    sim.advance(sim.t + 1.0)
    assert sim.parted == {}
    runtime = default_params(**{'line.a3.parted': True, 'line.a3.failure.segment': 10})
    sim.apply_runtime(parameters.from_params(runtime), ['line.a3.parted'])
    assert sim.parted['a3'].segment == 10 and sim.parted['a3'].cause == 'command'
    past = default_params(**{'line.a1.failure.time': 1.0})
    sim.apply_runtime(parameters.from_params(past), ['line.a1.failure.time'])
    sim.advance(sim.t + failures.BREAK_CHECK_PERIOD)
    assert sim.parted['a1'].t == pytest.approx(sim.t - failures.BREAK_CHECK_PERIOD, abs=1e-12)
    assert sim.parted['a1'].cause == 'time'


def test_hold_and_lines_without_a_breaking_load_of_their_own_stop_with_error():
    """
    ``on_break: hold`` keeps the ERROR and hold of a divergence, naming the load.

    default.yaml's lines have no breaking load of their own: their bound is 10 E A of the
    weakest segment (the divergence bound), which never parts them.
    """
    params = parameter_files.load_parameter_file(CONFIG / 'default.yaml')
    system = parameters.from_params(params)
    assert not system.lines[0].rated.any()
    model = assembly.MooringModel(system)
    snap = outputs.snapshot(model, 0.0, model.initial_state())
    huge = outputs.LineOutput(snap.lines['a1'].nodes, np.full(11, 1e12),
                              snap.lines['a1'].fairlead_force, snap.lines['a1'].moment)
    over = outputs.Snapshot(**{**snap.__dict__, 'lines': {**snap.lines, 'a1': huge},
                               'values': None})
    assert bounds.breaks(over, system) == {}
    assert 'line.a1.breaking_load' in bounds.out_of_bounds(over, system, np.zeros((0, 4)))
    params.update({'line.a1.breaking_load': 1000.0, 'line.a1.on_break': 'hold',
                   'waves.components': [0.6, 6.0, 0.0, 0.0]})
    sim = Simulation(parameters.from_params(params))
    with pytest.raises(RuntimeError, match='above its breaking load 1000 N'):
        for t in np.arange(0.1, 20.0, 0.1):
            sim.advance(t)
    assert sim.parted == {}


@pytest.mark.parametrize('key, value, message', [
    ('line.a1.failure.segment', 11, 'line.a1.failure.segment: segment 11 is not on the line'),
    ('line.a1.failure.segment', -1, 'line.a1.failure.segment: must be >= 0'),
    ('line.a1.failure.time', math.nan, 'line.a1.failure.time: must be finite'),
    ('line.a1.on_break', 'snap', 'line.a1.on_break: unknown value "snap"'),
    ('line.a1.parted', 'yes', 'line.a1.parted: must be true or false'),
    ('line.zz.parted', True, 'line.zz.parted: unknown line "zz"'),
])
def test_bad_failure_parameters_are_refused_naming_them(key, value, message):
    params = default_params(**{key: value})
    with pytest.raises(schema.ConfigError, match=message.replace('(', r'\(')):
        parameters.from_params(params)


def test_the_detector_reports_a_break_once_and_no_slack_of_the_parted_segment():
    """A snapshot's Part is one ``part`` event; the parted segment's 0 N is no slack start."""
    detector = EventDetector(['a1'], [3])
    part = parting.Part(1, 0.5, 123.0, 'tension')
    assert detector.update(0.0, [np.array([5.0, 5.0, 5.0])]) == []
    found = detector.update(1.0, [np.array([5.0, 0.0, 5.0])], [part])
    assert [(e.t, e.segment, e.kind, e.tension) for e in found] == [(0.5, 1, 'part', 123.0)]
    assert detector.update(2.0, [np.array([5.0, 0.0, 0.0])], [part])[0].kind == 'slack_start'
    assert [e.segment for e in detector.update(3.0, [np.array([5.0, 0.0, 0.0])], [part])] == []
    assert detector.counts['part'] == 1


def test_parted_in_the_parameter_file_parts_the_line_at_the_start():
    """``parted: true`` in the file: the line parts at t = 0, after the initial state."""
    params = default_params(**{'line.a2.parted': True, 'line.a2.failure.segment': 2})
    sim = Simulation(parameters.from_params(params))
    intact = Simulation(parameters.from_params(default_params()))
    part = sim.parted['a2']
    assert (part.segment, part.t, part.cause) == (2, 0.0, 'command')
    assert part.tension == intact.snapshot().lines['a2'].tensions[2]
    np.testing.assert_array_equal(sim.y0, intact.y0)   # the static solve of the intact mooring
    assert sim.snapshot().lines['a2'].tensions[2] == 0.0
