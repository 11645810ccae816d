"""The simulation layer without ROS (buoy_mooring_ros.simulation): inputs and services."""
from pathlib import Path
import time

import numpy as np
import pytest

from buoy_mooring_ros import simulation
from buoy_mooring_ros.interface import limits
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import bounds
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.simulation import FLOOR_LIMIT
from buoy_mooring_ros.simulation import Simulation

pytestmark = pytest.mark.simulation

CONFIG = Path(__file__).resolve().parents[1] / 'config'
OVERRIDES = {'line.a1.masses': 4, 'water.depth': 30.0,
             'waves.ramp_time': 1.0}


@pytest.fixture
def sim():
    return Simulation(parameter_files.load_system(CONFIG / 'paper_10_1_catenary.yaml', OVERRIDES))


def test_a_new_sea_state_is_ramped_in_and_then_replaces_the_ramp(sim):
    sim.advance(0.5)
    sim.set_sea(components=np.array([[1.0, 6.0, 0.0, 0.0]]))
    assert isinstance(sim.model.fluid, waves.RampedField)
    sim.advance(1.4)
    assert isinstance(sim.model.fluid, waves.RampedField)
    sim.advance(1.6)
    fluid = sim.model.fluid
    assert isinstance(fluid, waves.FluidField) and len(fluid.components) == 1


def test_a_current_parameter_keeps_the_sea_state_from_the_topic(sim):
    sim.set_sea(components=np.array([[1.0, 6.0, 0.0, 0.0]]), ramp_time=0.0)
    changed = parameter_files.load_system(CONFIG / 'paper_10_1_catenary.yaml',
                                          {**OVERRIDES, 'current': [0.2, 0.0, 0.0]})
    sim.apply_runtime(changed, ['current'])
    sim.advance(1.1)
    fluid = sim.model.fluid
    assert len(fluid.components) == 1
    np.testing.assert_array_equal(fluid.current, [0.2, 0.0, 0.0])


def test_end_point_samples_move_the_end_point_at_bounded_speed(sim):
    assert sim.end_point_samples({0: (np.array([2.0, 0.0, 0.0]), None)}) == 1
    assert sim.moved_lines == ['a1']
    positions = []
    for t in np.arange(0.05, 2.0, 0.05):
        positions.append(sim.advance(t).lines['a1'].nodes[-1])
    speeds = np.linalg.norm(np.diff(positions, axis=0), axis=1) / 0.05
    bound = sim.model.config.lines[0].end_point_max_speed
    assert bound == 2.0                  # line.<name>.end_point_max_speed, default
    assert speeds.max() <= bound + 1e-9
    np.testing.assert_allclose(positions[-1], [2.0, 0.0, 0.0], atol=1e-12)
    # A sample with a stamp not newer than the last one is not used.
    sim.end_point_samples({0: (np.array([5.0, 0.0, 0.0]), 10.0)})
    assert sim.end_point_samples({0: (np.array([6.0, 0.0, 0.0]), 10.0)}) == 0


def test_a_failed_integration_holds_until_reset(sim):
    sim.advance(0.2)
    sim.set_external([1e300, 0.0, 0.0], [0.0, 0.0, 0.0], 'world')
    with pytest.raises(RuntimeError):
        sim.advance(0.4)
    assert sim.failure
    with pytest.raises(RuntimeError):
        sim.advance(0.6)
    sim.reset()
    assert sim.failure is None and sim.t == pytest.approx(0.2, abs=0.2)
    np.testing.assert_array_equal(sim.stepper.y, sim.y0)
    snap = sim.advance(sim.t + 0.1)
    assert np.all(np.isfinite(snap.position))


def test_reset_restores_the_parameters_inputs(sim):
    sim.end_point_samples({0: (np.array([2.0, 0.0, 0.0]), None)})
    sim.set_external([0.0, 5000.0, 0.0], [0.0, 0.0, 0.0], 'world')
    sim.advance(1.0)
    sim.reset()
    assert sim.moved_lines == []
    np.testing.assert_array_equal(sim.model.end_points(sim.t)[0][0], [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(sim.model.external_load(np.eye(3))[0], [1000.0, 0.0, 0.0])
    assert sim.t == 1.0


def test_settle_reaches_rest_and_reports(sim):
    sim.advance(1.0)
    ok, message = sim.settle()
    assert ok and message.startswith('settled at t = 1.000 s'), message
    snap = sim.snapshot()
    np.testing.assert_allclose(snap.velocity, 0.0, atol=1e-12)
    later = sim.advance(3.0)
    np.testing.assert_allclose(later.position, snap.position, atol=1e-4)


def test_settle_holds_a_current_set_at_run_time(sim):
    """
    Settle solves under the present current, not the parameter file's.

    A 0.3 m/s current from the waves topic (calm file otherwise): after settle the state
    stays put as in test_settle_reaches_rest_and_reports (1e-4 m over 3 s); solved under
    the file's current of zero it drifts downstream by centimetres.
    """
    sim.set_sea(current=[0.3, 0.0, 0.0], ramp_time=0.0)
    sim.advance(1.0)
    ok, message = sim.settle()
    assert ok, message
    snap = sim.snapshot()
    later = sim.advance(3.0)
    np.testing.assert_allclose(later.position, snap.position, atol=1e-4)


def test_pacing_sets_the_step_floor_from_the_measured_cost_of_a_step(sim):
    """
    Paced against the wall clock, the floor is r c / budget (c the wall time of a step).

    Clipped to [integrator.min_step, FLOOR_LIMIT]; not paced, the floor is min_step (0).
    """
    sim.set_pacing(2.0)
    for t in np.arange(0.02, 0.5, 0.02):
        sim.advance(t)
    budget = sim.system.integrator.realtime_budget
    assert sim.step_cost > 0.0
    assert sim.min_step == pytest.approx(min(2.0 * sim.step_cost / budget, FLOOR_LIMIT))
    sim.set_pacing(0.0)
    assert sim.min_step == sim.system.integrator.min_step == 0.0


def test_the_bounded_cost_floor_caps_the_steps_through_snaps():
    """
    §11 released from straight unstretched lines: every segment snaps taut at once.

    With a floor of 5 ms a simulated second costs at most 200 steps, where the adaptive
    integrator takes more (measured 357: the axial ringing, ~15 ms period); steps at the
    floor are counted, the state stays finite and the tensions stay those of a snap
    (the buoy's net buoyancy, ~8 kN, shared by three lines at rest, peaks of a few kN
    per line: below 10 kN each, none negative).
    """
    system = parameter_files.load_system(CONFIG / 'paper_11_three_lines_in_waves.yaml',
                                         {'integrator.min_step': 0.005})
    sim = Simulation(system)
    free = Simulation(parameter_files.load_system(CONFIG / 'paper_11_three_lines_in_waves.yaml'))
    for t in np.arange(0.02, 1.0001, 0.02):
        snap = sim.advance(t)
        free.advance(t)
        tensions = np.concatenate([line.tensions for line in snap.lines.values()])
        assert np.all(np.isfinite(tensions)) and 0.0 <= tensions.min()
        assert tensions.max() < 1e4
    assert sim.stepper.n_steps <= 1.0 / 0.005 + 1
    assert sim.stepper.floor_steps > 0
    assert free.stepper.n_steps > 1.0 / 0.005 + 1      # the floor was what bounded it


def test_a_catenary_start_that_fails_is_a_startup_error_naming_initial_state(monkeypatch):
    """A failure inside the static solve's catenary start is one line, not a traceback."""
    from buoy_mooring_ros.model import lumped_catenary
    from buoy_mooring_ros.simulation import StartupError

    def fail(*args, **kwargs):
        raise RuntimeError('elastic catenary not solved')

    monkeypatch.setattr(lumped_catenary, 'solve', fail)
    with pytest.raises(StartupError) as error:
        Simulation(parameter_files.load_system(CONFIG / 'default.yaml'))
    assert str(error.value).startswith('initial_state: static solve failed: elastic catenary')


def test_a_deadline_cuts_the_integration_at_a_step_and_the_next_call_goes_on(sim):
    """
    Cut into one step per call, the run reaches the same state as in one call.

    Exactly the same: the cut falls at the end of a step and the next call takes the
    steps that the single call would have taken (only where Python re-enters differs).
    """
    whole = Simulation(sim.system)
    expected = whole.advance(0.5).position
    calls = 0
    while True:
        snap = sim.advance(0.5, time.monotonic())
        calls += 1
        if snap is not None:
            break
        assert 0.0 < sim.t < 0.5 and sim.stepper.last_steps == 1
    assert calls > 2 and sim.t == 0.5
    np.testing.assert_array_equal(snap.position, expected)


def spun_up() -> Simulation:
    """
    Return §10.1 from equilibrium, failed: a torque within the load limits spun it up.

    The buoy's surface speed passes MAX_SPEED; the simulation holds at the failure.
    """
    sim = Simulation(parameter_files.load_system(
        CONFIG / 'paper_10_1_catenary.yaml', {**OVERRIDES, 'initial_state': 'equilibrium'}))
    largest = limits.load_limits(sim.system.water, sim.system.buoy, sim.system.lines)
    sim.set_external([0.0, 0.0, 0.0], [0.0, 0.0, 0.9 * largest.torque], 'buoy')
    t = sim.t
    with pytest.raises(RuntimeError, match='out of bounds.*surface speed'):
        for _ in range(2000):
            t += 0.02
            sim.advance(t)
    return sim


def test_a_state_out_of_bounds_fails_and_removing_the_cause_recovers():
    """
    A torque within the load limits spins the buoy up past MAX_SPEED: failure, hold.

    The torque set back to 0 goes on from the last good state, and the buoy's rotation
    then decays under rotational drag (§10.1 from equilibrium, as the node test).
    """
    sim = spun_up()
    good_t, good_y = sim._good
    assert good_t < sim.t
    with pytest.raises(RuntimeError):
        sim.advance(sim.t + 0.02)      # holds
    sim.set_external([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 'world')
    assert sim.failure is None
    np.testing.assert_array_equal(sim.stepper.y, good_y)
    for _ in range(50):
        snap = sim.advance(sim.t + 0.02)
    assert bounds.out_of_bounds(snap, sim.system, sim._sea.components) is None


def test_a_winch_target_after_a_failure_goes_on_from_the_last_good_state():
    """A new winch target is an input like the others: it recovers from a failure."""
    sim = spun_up()
    good_y = sim._good[1]
    sim.set_length_target(0, sim.line_lengths()[0])
    assert sim.failure is None
    np.testing.assert_array_equal(sim.stepper.y, good_y)


def test_tensions_above_the_breaking_load_are_out_of_bounds():
    """With ``on_break: hold`` (a line that parts there instead: test_parting.py)."""
    system = parameter_files.load_system(CONFIG / 'paper_10_1_catenary.yaml',
                                         {**OVERRIDES, 'line.a1.breaking_load': 10.0,
                                          'line.a1.on_break': 'hold',
                                          'initial_state': 'equilibrium'})
    sim = Simulation(system)
    snap = sim.snapshot()
    reason = bounds.out_of_bounds(snap, system, sim._sea.components)
    assert reason and 'line.a1.breaking_load' in reason
    default = Simulation(parameter_files.load_system(CONFIG / 'paper_10_1_catenary.yaml',
                                                     OVERRIDES))
    line = default.system.lines[0]
    assert line.breaking_load == pytest.approx(
        limits.BREAKING_STRAIN * np.min(line.youngs_modulus * np.pi / 4 * line.diameter**2))


def test_calls_cut_by_their_deadline_without_progress_are_a_stall(sim, monkeypatch):
    """With STALL_RATE above any progress, a run of cut calls longer than STALL_TIME fails."""
    monkeypatch.setattr(simulation.run, 'STALL_TIME', 0.05)
    monkeypatch.setattr(simulation.run, 'STALL_RATE', 1e9)
    start = time.monotonic()
    with pytest.raises(RuntimeError, match='integrator stalled'):
        while time.monotonic() - start < 30.0:
            sim.advance(100.0, time.monotonic())
    assert 'stalled' in sim.failure
    sim.reset()
    assert sim.failure is None


def test_a_stream_of_sea_states_nests_ramps_twice_at_most(sim):
    for k in range(20):
        sim.set_sea(components=np.array([[0.2 + 0.01 * k, 6.0, 0.0, 0.0]]))
        sim.advance(sim.t + 0.02)
    fluid = sim.model.fluid
    assert isinstance(fluid, waves.RampedField) and isinstance(fluid.old, waves.RampedField)
    assert not isinstance(fluid.old.old, waves.RampedField)
