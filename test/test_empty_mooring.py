"""
A buoy without mooring lines (``lines: []``, issue 27): a drifting buoy, through the stack.

Checks: a parameter file with ``lines: []`` is read (rcl reads an empty YAML sequence as a
parameter without a value, docs/interface.md, "Parameters"; the node's side is
test_node_empty_mooring.py) and leaving ``lines`` out is still refused; the model's arrays
without lines have the dtypes and ranks of a moored model's, so the compiled kernels take
them without a new signature; a neutrally buoyant free buoy (M_0 = rho_f V_0) stays at rest
exactly in calm water and drifts with a current as the quadratic drag law says, (M_0 + A)
dv/dt = c (U - v)|U - v|, and is pushed by an external force within its load limit as
(M_0 + A) dv/dt = F - c v|v|; a prescribed buoy follows its harmonic motion; the static solve
and ``~/settle`` keep a neutral buoy where it is, and the solve refuses one in a current
with a message that says why; the offline command writes its CSV, JSON, events, bag and
figure without line columns or line topics.

Until the buoy's partial submergence lands, a free buoy without lines and with net
buoyancy rises out of the water (the model's buoy is always fully submerged, eq. (5.1)):
the free cases here are neutral.
"""
import csv
import json
import math
from pathlib import Path
import warnings

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface.schema import ConfigError
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import jacobian
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.offline import cli
from buoy_mooring_ros.simulation import Simulation
from buoy_mooring_ros.simulation.host_buoy import MOTION_SAMPLE_PERIOD

pytestmark = pytest.mark.simulation

REPO = Path(__file__).resolve().parents[1]
DEFAULT = REPO / 'config' / 'default.yaml'

DENSITY = 1025.0
RADIUS = 0.5
VOLUME = 4.0 / 3.0 * math.pi * RADIUS**3
NEUTRAL = DENSITY * VOLUME
"""kg: M_0 = rho_f V_0, no net weight or buoyancy (5.1)."""
ADDED_MASS = 250.0
DRAG_AREA = 0.8
DRAG_COEFFICIENT = 0.5
START = (0.0, 0.0, 10.0)

FILE = f"""\
buoy_mooring:
  ros__parameters:
    initial_state: as_given
    water: {{density: {DENSITY}, depth: 25.0, gravity: 9.81}}
    buoy:
      radius: {RADIUS}
      volume: {VOLUME!r}
      mass: {NEUTRAL!r}
      added_mass: [{ADDED_MASS}, {ADDED_MASS}, {ADDED_MASS}]
      drag_area: [{DRAG_AREA}, {DRAG_AREA}, {DRAG_AREA}]
      drag_coefficient: [{DRAG_COEFFICIENT}, {DRAG_COEFFICIENT}, {DRAG_COEFFICIENT}]
      position: [{START[0]}, {START[1]}, {START[2]}]
    lines: []
"""
"""A neutrally buoyant sphere without lines, in calm water, as a user writes it."""


@pytest.fixture
def drifting(tmp_path) -> Path:
    """Return the path of :data:`FILE`."""
    path = tmp_path / 'drifting.yaml'
    path.write_text(FILE)
    return path


def system(path: Path, **overrides):
    """Return the system of ``path`` with flat-name overrides, read with ROS 2's rules."""
    return parameter_files.load_system(path, overrides, ros_rules=True)


def test_an_empty_list_of_lines_is_read_and_leaving_lines_out_is_not(drifting, tmp_path):
    flat = parameter_files.load_parameter_files([drifting], ros_rules=True)
    assert flat['lines'] == []
    assert system(drifting).lines == ()
    missing = tmp_path / 'missing.yaml'
    missing.write_text(FILE.replace('    lines: []\n', ''))
    with pytest.raises(ConfigError) as error:
        system(missing)
    assert error.value.parameter == 'lines', str(error.value)


def test_the_arrays_without_lines_have_the_dtypes_and_ranks_of_a_moored_model(drifting):
    """
    Same dtype and number of dimensions for every array the kernels take.

    numba compiles one signature per dtype, rank and layout of each argument: the arrays of
    a model without lines (empty along the lines, masses, points or rows) must match a
    moored model's, or the first drifting run would compile the model again.
    """
    moored, alone = MooringModel(system(DEFAULT)), MooringModel(system(drifting))

    def arrays(model):
        found = {}
        for group, value in (('layout', model.layout), ('blocks', model.mass_blocks),
                             ('buoy', model.buoy), ('inputs', model.inputs),
                             ('work', model.work), ('scaled', model.work.scaled),
                             ('scaled.layout', model.work.scaled.layout),
                             ('structure', jacobian.structure(model)),
                             ('linearization', jacobian.empty_linearization(model)),
                             ('factorization', jacobian.empty_factorization(model))):
            for name, item in value._asdict().items():
                if isinstance(item, np.ndarray):
                    found[f'{group}.{name}'] = (item.dtype, item.ndim, item.flags.c_contiguous)
        return found

    expected = arrays(moored)
    assert arrays(alone) == expected
    assert alone.layout.n_points == alone.layout.length.size == alone.n_masses == 0
    assert alone.size == 13      # Euler parameters (4), G (3), omega and v^G (6)


def test_a_run_without_lines_compiles_no_new_kernel_signature(drifting):
    """After a moored run, a drifting one uses the same compiled signatures (numba only)."""
    numba = pytest.importorskip('numba')
    if numba.config.DISABLE_JIT:
        pytest.skip('numba is disabled (NUMBA_DISABLE_JIT=1): nothing is compiled')
    import importlib
    import pkgutil

    from buoy_mooring_ros import model as package
    from numba.core.dispatcher import Dispatcher

    def signatures():
        found = {}
        for info in pkgutil.iter_modules(package.__path__):
            module = importlib.import_module(f'{package.__name__}.{info.name}')
            found.update({f'{info.name}.{name}': len(item.signatures)
                          for name, item in vars(module).items()
                          if isinstance(item, Dispatcher)})
        return found

    moored = Simulation(system(DEFAULT))
    moored.advance(0.2)
    moored.settle()
    before = signatures()
    alone = Simulation(system(drifting, **{'current': [0.5, 0.0, 0.0]}))
    alone.advance(0.2)
    alone.settle()
    assert before and signatures() == before


def test_a_neutral_buoy_stays_at_rest_exactly_in_calm_water(drifting):
    """No load acts (no net weight, no current, no lines): every derivative is zero."""
    sim = Simulation(system(drifting))
    y0 = sim.stepper.y.copy()
    snap = sim.advance(20.0)
    np.testing.assert_array_equal(sim.stepper.y, y0)
    np.testing.assert_array_equal(snap.position, START)
    np.testing.assert_array_equal(snap.orientation, [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(snap.velocity, 0.0)
    assert snap.lines == {}
    np.testing.assert_array_equal(snap.mooring_force, 0.0)


def test_a_neutral_buoy_drifts_with_the_current_as_the_quadratic_drag_law(drifting):
    """
    From rest in a current U along x: (M_0 + A) dv/dt = c w |w|, w = U - v, c = rho A_D C_D / 2.

    Then w(t) = U / (1 + k U t) with k = c / (M_0 + A) (0.26 1/m here), and
    x(t) = U t - ln(1 + k U t) / k: v tends to U, the slip falls as 1 / t.  The fluid
    inertia (rho_f V_0 + A) a_F is zero in a steady current.  Tolerance: the integrator's
    tolerance tol = 5e-6 (rtol and atol).  A convergence study of this case (ROS34PW2, tol
    5e-5, 5e-6, 5e-7, 5e-8; outputs every 0.5 s over 20 s) gave largest errors that follow
    tol: 2.60, 3.63, 4.06, 4.20 tol in x (the global error of the integrated speed) and
    0.22, 0.29, 0.34, 0.36 tol in v; the test allows 5 tol in x and tol in v.  Nothing
    acts across the current: y and the orientation stay as
    they were, z up to the rounding of the dense output about 10 m (at most 1.8e-15 m in
    that study: a few ulps; 1e-13 m allowed).
    """
    current, tol = 0.5, 5e-6
    sim = Simulation(system(drifting, **{'current': [current, 0.0, 0.0],
                                         'integrator.rtol': tol, 'integrator.atol': tol}))
    k = 0.5 * DENSITY * DRAG_AREA * DRAG_COEFFICIENT / (NEUTRAL + ADDED_MASS)
    for t in np.arange(0.5, 20.01, 0.5):
        snap = sim.advance(t)
        slip = current / (1.0 + k * current * t)
        x = current * t - math.log(1.0 + k * current * t) / k
        assert snap.velocity[0] == pytest.approx(current - slip, abs=tol), (t, snap.velocity)
        assert snap.position[0] == pytest.approx(x, abs=5.0 * tol), (t, snap.position)
        np.testing.assert_array_equal(snap.velocity[1:], 0.0)
        assert snap.position[1] == 0.0
        assert snap.position[2] == pytest.approx(START[2], abs=1e-13)
        np.testing.assert_array_equal(snap.orientation, [0.0, 0.0, 0.0, 1.0])
    assert current - snap.velocity[0] < 0.3 * current     # the slip at 20 s: 0.28 U


def test_a_neutral_buoy_without_lines_is_pushed_as_the_quadratic_drag_law(drifting):
    """
    From rest under F along x: (M_0 + A) dv/dt = F - c v |v|, c = rho A_D C_D / 2.

    Then v(t) = V tanh(c V t / (M_0 + A)) with V = sqrt(F / c), the terminal speed, and
    x(t) = (M_0 + A) / c ln cosh(c V t / (M_0 + A)).  The load limit of a buoy without
    lines is its drag in the fastest current admitted, rho A_D C_D U^2 / 2 with U = 12 m/s
    (limits.load_limits; its net buoyancy and lines give nothing here): a force 0.1 % below
    it is taken, one 0.1 % above it is refused.  Nothing acts across the force: y, z and
    the orientation stay as they were.  Tolerance: a convergence study of this case
    (tol = rtol = atol 5e-5, 5e-6, 5e-7, 5e-8; outputs every 0.5 s over 20 s) gave largest
    errors of 1.48, 1.88, 2.26, 2.53 tol in v and 11.1, 15.1, 17.7, 19.9 tol in x (the
    global error of the integrated speed): the test runs at 5e-6 and allows 3 tol in v,
    25 tol in x.
    """
    force, tol = 100.0, 5e-6
    c = 0.5 * DENSITY * DRAG_AREA * DRAG_COEFFICIENT
    limit = c * 12.0**2
    system(drifting, **{'external.force': [limit * 0.999, 0.0, 0.0]})
    with pytest.raises(ConfigError, match='external.force'):
        system(drifting, **{'external.force': [limit * 1.001, 0.0, 0.0]})
    sim = Simulation(system(drifting, **{'external.force': [force, 0.0, 0.0],
                                         'integrator.rtol': tol, 'integrator.atol': tol}))
    inertia, speed = NEUTRAL + ADDED_MASS, math.sqrt(force / c)
    for t in np.arange(0.5, 20.01, 0.5):
        snap = sim.advance(t)
        phase = c * speed * t / inertia
        assert snap.velocity[0] == pytest.approx(speed * math.tanh(phase), abs=3.0 * tol), t
        assert snap.position[0] == pytest.approx(inertia / c * math.log(math.cosh(phase)),
                                                 abs=25.0 * tol), t
        np.testing.assert_array_equal(snap.velocity[1:], 0.0)
        assert snap.position[1] == 0.0
        assert snap.position[2] == pytest.approx(START[2], abs=1e-13)   # as the drift's
        np.testing.assert_array_equal(snap.orientation, [0.0, 0.0, 0.0, 1.0])
    assert snap.velocity[0] > 0.9 * speed       # near the terminal speed by 20 s


def test_a_prescribed_buoy_without_lines_follows_its_harmonic_motion(drifting):
    """
    ``buoy.prescribed.amplitude`` moves a buoy without lines: G at x_0 + A (1 - cos(2 pi t / T)).

    A buoyant buoy (300 kg for 536 kg of water displaced): prescribed, it is where the
    motion puts it.  Tolerance as in test_prescribed.py: the planner follows the sampled
    target with a velocity lag of one sample period h at most, so the position error stays
    below the largest acceleration times (2 h)^2, |A| (2 pi / T)^2 (2 h)^2 (3.4e-4 m here).
    The static start and ``~/settle`` have no lines to solve: the buoy stays where it is and
    the mooring force is zero.
    """
    amplitude, period = np.array([0.5, 0.0, 0.2]), 10.0
    sim = Simulation(system(drifting, **{
        'initial_state': 'equilibrium', 'buoy.mass': 300.0, 'buoy.motion': 'prescribed',
        'buoy.prescribed.amplitude': amplitude.tolist(), 'buoy.prescribed.period': period}))
    bound = np.linalg.norm(amplitude) * (2.0 * math.pi / period)**2 * (2 * MOTION_SAMPLE_PERIOD)**2
    np.testing.assert_array_equal(sim.snapshot().position, START)
    for t in np.arange(1.0, 10.01, 1.0):
        snap = sim.advance(t)
        expected = np.array(START) + amplitude * (1.0 - math.cos(2.0 * math.pi * t / period))
        np.testing.assert_allclose(snap.position, expected, rtol=0.0, atol=bound)
    pose = sim.buoy_pose()
    ok, message = sim.settle()
    assert ok and 'mooring force [0, 0, 0] N' in message, message
    np.testing.assert_array_equal(sim.buoy_pose().position, pose.position)


def test_the_static_solve_keeps_a_neutral_buoy_and_refuses_one_in_a_current(drifting):
    """
    Without lines the buoy rests only where its own loads cancel.

    Neutral in calm water: the solve returns the guess itself (residual 0 N), so does
    ``~/settle``.  In a current nothing balances the drag: the solve fails and says why.
    """
    model = MooringModel(system(drifting))
    result = equilibrium.solve(model)
    assert result.residual == 0.0
    np.testing.assert_array_equal(result.state, model.initial_state())
    sim = Simulation(system(drifting, **{'initial_state': 'equilibrium'}))
    ok, message = sim.settle()
    assert ok, message
    np.testing.assert_array_equal(sim.snapshot().position, START)
    # ... and without evaluating anything at a NaN pose on the way (its Newton matrix is
    # singular in floating point: sparse_newton ends a start on a non-finite step)
    with warnings.catch_warnings(), pytest.raises(
            equilibrium.EquilibriumError, match='a buoy without lines rests only where its '
                                                'own loads'):
        warnings.simplefilter('error', RuntimeWarning)
        equilibrium.solve(MooringModel(system(drifting, **{'current': [0.2, 0.0, 0.0]})))


def test_the_offline_command_writes_a_run_without_lines(drifting, tmp_path, capsys):
    """``equilibrium`` and ``run`` with its outputs: no line columns, events or topics."""
    pytest.importorskip('rosbags', reason='the bag writer needs rosbags (requirements)')
    from rosbags.highlevel import AnyReader

    assert cli.main(['equilibrium', str(drifting)]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed['lines'] == {}
    assert printed['mooring'] == {'force': [0.0, 0.0, 0.0], 'moment': [0.0, 0.0, 0.0]}
    assert printed['buoy']['position'] == list(START)
    out = {name: tmp_path / name
           for name in ('run.csv', 'run.json', 'events.csv', 'run.png', 'bag')}
    status = cli.main(['run', str(drifting), '--duration', '1', '--quiet', '--set',
                       'current=[0.5, 0.0, 0.0]', '--csv', str(out['run.csv']),
                       '--json', str(out['run.json']), '--events', str(out['events.csv']),
                       '--plot', str(out['run.png']), '--bag', str(out['bag'])])
    assert status == 0, capsys.readouterr().err
    with open(out['run.csv'], newline='') as stream:
        header = next(csv.reader(stream))
    keys = ('position', 'orientation', 'velocity', 'angular_velocity')
    assert header == (['t'] + [f'buoy.{key}.{i}' for key in keys
                               for i in range(4 if key == 'orientation' else 3)]
                      + ['sea.elevation'])
    snapshots = json.loads(out['run.json'].read_text())
    assert len(snapshots) == 11 and all(s['lines'] == {} for s in snapshots)
    assert snapshots[-1]['buoy']['velocity'][0] > 0.0          # it drifts
    assert out['events.csv'].read_text().splitlines() == ['t,line,segment,kind,tension']
    assert out['run.png'].read_bytes().startswith(b'\x89PNG\r\n\x1a\n')
    with AnyReader([out['bag']]) as reader:
        topics = {connection.topic for connection in reader.connections}
    assert '/buoy/pose' in topics and not [t for t in topics if t.startswith('/lines/')]
