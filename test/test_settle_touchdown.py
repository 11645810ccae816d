"""
Settling with line on the seabed (``Simulation.settle``), without the node.

A prescribed buoy (a vessel, config/chain_catenary_vessel.yaml) settles the lines alone
where its motion has it: the static solve of the lines with the buoy held there.  A free
buoy on config/chain_polyester_chain_clump.yaml, pushed and let go in calm water, comes
to rest, with the seabed's damping, at the static state the solve gives.  And the static
mooring force does not depend on the phase of the sea the solve leaves out.
"""
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import sparse_newton
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.simulation import Simulation

pytestmark = pytest.mark.simulation

CONFIG = Path(__file__).resolve().parents[1] / 'config'
VESSEL = CONFIG / 'chain_catenary_vessel.yaml'
CLUMP = CONFIG / 'chain_polyester_chain_clump.yaml'
CALM = {'waves.components': []}


def test_settle_of_a_prescribed_buoy_is_the_lines_alone_static_solve():
    """
    The vessel surges 2 m in 60 s; settled 15 s in, the lines are solved at its pose then.

    Expected: ``equilibrium.solve(hold_buoy=True)`` of the same file with the buoy placed
    at that pose; both start from the same catenaries and end within a largest force
    residual of 1e-6 of the force scale (4.1 N of 4.09e6 N, the solve's acceptance): the
    lumped masses agree within 1e-6 m (measured: equal to rounding); the 2 m surge moves
    the fairlead of c1 by 2 m, which the check would see.  The mooring force of the
    message is the present one, with the vessel moving at 0.21 m/s against lines at rest
    (their damping: 2.1e4 N more than the static solve's), so it is not compared here.
    """
    sim = Simulation(parameter_files.load_system(VESSEL, CALM))
    sim.advance(15.0)
    pose = sim.buoy_pose()
    assert 1.9 < pose.position[0] < 2.1, pose.position   # 2 (1 - cos(pi / 2)) m = 2 m
    ok, message = sim.settle()
    assert ok and 'mooring force' in message, message
    np.testing.assert_array_equal(sim.buoy_pose().position, pose.position)
    settled = sim.snapshot()

    held = MooringModel(parameter_files.load_system(
        VESSEL, dict(CALM, **{'buoy.position': pose.position.tolist()})))
    static = equilibrium.solve(held, hold_buoy=True)
    assert static.residual <= 1e-6 * equilibrium._force_scale(held)
    expected = outputs.snapshot(held, 0.0, static.state)
    for name, line in expected.lines.items():
        np.testing.assert_allclose(settled.lines[name].nodes, line.nodes, atol=1e-6)


@pytest.mark.slow
def test_a_free_buoy_pushed_and_let_go_comes_to_rest_at_the_static_state():
    """
    Calm water, the file's current: 30 kN for 20 s, then nothing, for 480 s.

    The buoy (3.3 m down, 5.4 m off its static pose after the push) swings back with
    its excursion decaying by e every ~30 s (measured: 0.15 m 40 s after release, 2.9e-3
    m at 160 s, 7.9e-5 m at 280 s; seabed damping 1.5e4 N s/m, the lines' damping and
    drag), then stays within 1e-5 m of the static pose (a steady 6.6e-6 m in z and speeds
    of 1e-5 m/s: the integrator's tolerances, 5e-5).  The checks: the decay (the
    excursion at 280 s below 1e-3 m, 13 e-folds of the 3.3 m push) and the rest: the
    run's end is the static state within 5e-5 m (the integrator's atol), buoy and every
    lumped mass, the clump's included, and its mooring force within 1e-3 of the
    lines' pull (their tension at the buoy).

    The static state is the start-up solve's (``equilibrium.solve`` from the file's
    guess), the one ``settle`` solves for; ``settle`` itself, started from the state at
    rest, does not converge on this file yet (reported separately).
    """
    sim = Simulation(parameter_files.load_system(CLUMP, CALM))
    static = sim.snapshot()
    g_static = static.position.copy()
    sim.set_external([3.0e4, 0.0, 0.0], [0.0, 0.0, 0.0], 'world')
    pushed = sim.advance(20.0)
    assert np.linalg.norm(pushed.position - g_static) > 3.0
    sim.set_external([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 'world')
    excursion = {t: np.linalg.norm(sim.advance(t).position - g_static)
                 for t in (60.0, 180.0, 300.0, 500.0)}
    assert excursion[60.0] > excursion[180.0] > excursion[300.0], excursion
    assert excursion[300.0] < 1e-3, excursion
    rest = sim.snapshot()
    np.testing.assert_allclose(rest.position, g_static, atol=5e-5)
    for name, line in static.lines.items():
        np.testing.assert_allclose(rest.lines[name].nodes, line.nodes, atol=5e-5)
    (clump,) = sim.system.lines[0].bodies
    assert static.lines['m1'].nodes[clump.node][2] < 0.0    # on the seabed, at rest
    pull = max(float(line.tensions[0]) for line in static.lines.values())
    np.testing.assert_allclose(rest.mooring_force, static.mooring_force, atol=1e-3 * pull)


def test_the_static_mooring_force_does_not_depend_on_the_sea_s_phase():
    """
    The mooring force of a static state does not depend on the time it is solved at.

    The vessel's lines solved alone: the state is the same at t = 0 and t = 5 s (the
    solve leaves the waves out), and so is the mooring force reported with it
    (``equilibrium`` prints it at t = 0, ``~/settle`` at the present time): the lines'
    at rest in the current, :func:`equilibrium.mooring_wrench`.  A snapshot of the state
    would add the present waves' drag (2011 N and 1940 N of surge force at 0 and 5 s,
    1861 N in calm water); in calm water the two are one evaluation of the same loads
    (round-off, 1e-9 of the force).
    """
    model = MooringModel(parameter_files.load_system(VESSEL))
    first = equilibrium.solve(model, t=0.0, hold_buoy=True)
    later = equilibrium.solve(model, t=5.0, hold_buoy=True)
    np.testing.assert_array_equal(first.state, later.state)
    force, moment = equilibrium.mooring_wrench(model, first.state, 0.0)
    np.testing.assert_array_equal(equilibrium.mooring_wrench(model, later.state, 5.0)[0],
                                  force)
    calm = MooringModel(parameter_files.load_system(VESSEL, {'waves.components': []}))
    snap = outputs.snapshot(calm, 0.0, first.state)
    scale = np.linalg.norm(force)
    np.testing.assert_allclose(force, snap.mooring_force, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(moment, snap.mooring_moment, rtol=0, atol=1e-9 * scale)


def _heap(masses: int = 15, push: float = 3000.0) -> MooringModel:
    """Return config/seabed_friction.yaml pushed ``push`` N towards a2 and a3, still water."""
    params = parameter_files.load_parameter_file(CONFIG / 'seabed_friction.yaml')
    params.update({'waves.components': [], 'current': [0.0, 0.0, 0.0],
                   'external.force': [-push, 0.0, 0.0]})
    params.update({f'line.{line}.masses': masses for line in params['lines']})
    return MooringModel(parameters.from_params(params))


def test_a_heap_starts_slack_up_to_its_hanging_part():
    """
    The static solve starts a heap slack: no segment beyond its catenary's top tension.

    config/seabed_friction.yaml pushed 3 kN towards two of its anchors: a2 and a3 go slack,
    a hanging part above a heap on the seabed (H = 0).  The heap's masses lie in a zigzag
    whose segments are 0.9 of their length (equilibrium.HEAP_SLACK), and the one at the
    touchdown in the line's plane, so that no segment of the start is stretched (the
    zigzag once took the arclengths in the masses' order, from the buoy, and stretched the
    two segments at the touchdown by 29 % and 33 %: a start 2800 times the loads off,
    from which the solve failed with 15 masses a line); and the solve converges.  The
    hanging part is stretched by its weight, at most V / (E A) with V the catenary's
    vertical force at the top; 1e-9: rounding of lengths of 2 m.
    """
    model = _heap()
    y = model.initial_state()
    c = model.rotation_matrix(y)
    position, c = equilibrium.catenary_pose(model, c @ model.split(y)[1], c,
                                            equilibrium._force_scale(model))
    guess = equilibrium.catenary_guess(model, position, c)
    layout = model.layout
    heaps = 0
    for i, line in enumerate(model.config.lines):
        top = position + c @ line.attachment
        solution = equilibrium._solve_line(model, i, top, 0.0)[0]
        heaps += solution.heap
        masses = guess[sum(other.masses for other in model.config.lines[:i]):][:line.masses]
        chain = np.vstack([top, masses, model.end_points(0.0)[0][i]])
        stretch = (np.linalg.norm(np.diff(chain, axis=0), axis=1)
                   / layout.length[layout.segment_rows(i)] - 1.0)
        if solution.heap:     # hanging: stretched at most by the tension V at its top
            ea = np.min(line.youngs_modulus * np.pi / 4.0 * line.diameter**2)
            assert np.all(stretch <= solution.vertical / ea + 1e-9), (line.name, stretch)
    assert heaps == 2
    solved = equilibrium.solve(model)
    assert solved.residual <= 1e-6 * equilibrium._force_scale(model)   # the solve's own test


@pytest.mark.parametrize('masses', [5, 10, 20, 30, 60])
def test_a_heap_rests_plumb_below_its_buoy_with_any_number_of_masses(masses, monkeypatch):
    """
    The heap of :func:`_heap` starts with 5 to 60 masses a line, by Newton's method.

    With 20 and 30 masses a line the solve once failed (1.5 N and 0.017 N left after
    least squares): the start hung the heap's last mass up to a segment's length above
    the seabed, beside the touchdown mass instead of above it, and Newton's steps
    stretched the slack segment between them by a quarter of its length.  The start now
    hangs the masses plumb (``equilibrium._plumb``), a step stops past the first kink it
    crosses and a failed line search damps the next step (``sparse_newton.solve``).

    Checked: Newton's method converges (least squares does not take over), and the rest state
    is the frictionless heap's (H = 0 on a2 and a3): their hanging masses lie plumb below
    the fairlead.  Tolerance: the segment above the k-th hanging mass from the bottom
    carries at least k w l (w = 33 N/m submerged, l the segment length), so a mass off
    the plumb line of the one above by d is pulled back by at least w d; the solve's own
    acceptance (NEWTON_ACCEPTED, 1e-9 of the 3e3 N force scale) bounds that force at
    3e-6 N, so d <= 9e-8 m a segment, and the offsets add up over at most 30 hanging
    masses (60 a line) to 2.7e-6 m; 1e-5 m.  (Measured: 5e-12 m.)
    """
    model = _heap(masses)
    newton, results = sparse_newton.solve, []
    monkeypatch.setattr(sparse_newton, 'solve',
                        lambda *args: results.append(newton(*args)) or results[-1])
    solved = equilibrium.solve(model)
    assert len(results) == 1 and results[0] is not None     # no least squares after it
    assert solved.residual <= sparse_newton.NEWTON_ACCEPTED * equilibrium._force_scale(model)
    snapshot = outputs.snapshot(model, 0.0, solved.state)
    for name in ('a2', 'a3'):
        nodes = snapshot.lines[name].nodes
        hanging = nodes[1:][nodes[1:, 2] > 0.0]
        assert len(hanging) >= 1, name
        np.testing.assert_allclose(hanging[:, :2], np.broadcast_to(nodes[0, :2], (len(
            hanging), 2)), rtol=0, atol=1e-5)


@pytest.mark.parametrize('masses', [16, 30])
def test_nearly_slack_lines_start_from_the_lumped_catenaries(masses, monkeypatch):
    """
    Pushed 1.5 kN instead of 3 kN, a2 and a3 are not heaps but nearly slack.

    At rest they pull with H = 7.3 N (16 masses a line) and 8.5 N: their grounded parts
    are taut by strains of 4e-7 and 5e-7, sideways held by T / l = 4.1 N/m and 8.7 N/m
    against the 9.5e6 N/m and 1.7e7 N/m of their axis, and the lumped lines pull 19 N
    less and 9 N more down than their continuous catenaries.  From the continuous
    catenaries' buoy pose Newton's steps move the buoy, and the grounded masses across
    that weak stiffness, and stall; the solve fails over to a second start, the pose on
    the lumped lines' catenaries (``equilibrium.catenary_pose(lumped=True)``), from which
    it converges (with 30 iterations a start instead of 150, neither start converged
    with 30 masses, and least squares failed after 26 s, 0.12 N left).  Checked: the
    first Newton iteration fails, the second converges, within the solve's acceptance
    (NEWTON_ACCEPTED of the force scale).
    """
    model = _heap(masses, push=1500.0)
    newton, results = sparse_newton.solve, []
    monkeypatch.setattr(sparse_newton, 'solve',
                        lambda *args: results.append(newton(*args)) or results[-1])
    solved = equilibrium.solve(model)
    assert len(results) == 2 and results[0] is None and results[1] is not None
    assert solved.residual <= sparse_newton.NEWTON_ACCEPTED * equilibrium._force_scale(model)


def test_a_heap_whose_masses_all_hang_starts_on_its_catenary():
    """
    Three 16 m lines anchored 0.5 m out below the buoy, pushed down 500 N: heaps (H = 0).

    Their lumped masses all hang plumb above the seabed (5 masses 2.7 m apart, the
    lowest 1.36 m up), while the catenary lays 1.3 m on it: no mass of the plumb layout
    touches down, and the start once divided by the zero length of its
    grounded part (ZeroDivisionError; before that, an IndexError in the zigzag).  Now
    such a heap starts on the catenary's layout: the start is finite, every mass at or
    above its rest height on the seabed spring.
    """
    params = parameter_files.load_parameter_file(CONFIG / 'seabed_friction.yaml')
    params.update({'waves.components': [], 'current': [0.0, 0.0, 0.0],
                   'external.force': [0.0, 0.0, -500.0]})
    ends = {'a1': [0.5, 0.0, 0.0], 'a2': [-0.25, 0.433, 0.0], 'a3': [-0.25, -0.433, 0.0]}
    for line, end in ends.items():
        params.update({f'line.{line}.end_point': end, f'line.{line}.length': 16.0,
                       f'line.{line}.masses': 5})
    model = MooringModel(parameters.from_params(params))
    y = model.initial_state()
    c = model.rotation_matrix(y)
    position, c = equilibrium.catenary_pose(model, c @ model.split(y)[1], c,
                                            equilibrium._force_scale(model))
    heaps = [equilibrium._solve_line(model, i, position + c @ line.attachment, 0.0)[0].heap
             for i, line in enumerate(model.config.lines)]
    assert all(heaps), heaps
    guess = equilibrium.catenary_guess(model, position, c)
    assert np.all(np.isfinite(guess))
    rest = -equilibrium._mass_weights(model.layout) / model.buoy.seabed_stiffness
    assert np.all(guess[:, 2] >= rest - 1e-12)
