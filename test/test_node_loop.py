"""
The node's simulation thread without ROS (buoy_mooring_ros.ros.loop): inbox, ticks, services.

The loop runs a real Simulation of §10.1 (four masses) and publishes into a stand-in
publisher that records the calls; the reporter is the real one with recording callables.
Most tests call :meth:`SimulationLoop.tick` themselves, in the test's thread, as fast as
possible (real_time_factor 0); the threaded ones start the loop's own thread.
"""
from dataclasses import fields
from pathlib import Path
import threading
import time

import numpy as np
import pytest

from buoy_mooring_ros.interface import limits
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.ros import winches
from buoy_mooring_ros.ros.loop import COMMAND
from buoy_mooring_ros.ros.loop import Inbox
from buoy_mooring_ros.ros.loop import SimulationLoop
from buoy_mooring_ros.ros.reporting import Reporter
from buoy_mooring_ros.ros.settings import node_settings
from buoy_mooring_ros.ros.settings import NodeSettings
from buoy_mooring_ros.simulation import Simulation

pytestmark = pytest.mark.node

CONFIG = Path(__file__).resolve().parents[1] / 'config'
OVERRIDES = {'line.a1.masses': 4, 'real_time_factor': 0.0, 'waves.ramp_time': 0.0}
RATE = 50.0     # Hz, publish_rate of the file


class FakePublisher:
    """Records what the loop asks to publish: (kind, simulated time, details)."""

    def __init__(self):
        self.calls = []

    def start(self, snap, system):
        self.calls.append(('start', snap.t, None))

    def state(self, snap, moved):
        self.calls.append(('state', snap.t, tuple(moved)))

    def fixed_markers(self, system, moved, t, delete_first):
        self.calls.append(('fixed', t, (tuple(moved), delete_first)))

    def clear_markers(self, system, t):
        self.calls.append(('clear', t, None))

    def kinds(self):
        return [kind for kind, _, _ in self.calls]

    def states(self):
        return [t for kind, t, _ in self.calls if kind == 'state']


def make_loop(overrides=None, **options):
    """Return (loop, publisher, errors, diagnostics) on §10.1 with ``overrides``."""
    system = parameter_files.load_system(CONFIG / 'paper_10_1_catenary.yaml',
                                         {**OVERRIDES, **(overrides or {})})
    sim = Simulation(system)
    settings = node_settings(system)
    sim.set_pacing(settings.real_time_factor)
    publisher, errors, diagnostics = FakePublisher(), [], []
    reporter = Reporter(lambda t, level, text, values: diagnostics.append((level, text, values)),
                        lambda text: None)
    loop = SimulationLoop(sim, settings.publish_rate, publisher, reporter,
                          errors.append, **options)
    return loop, publisher, errors, diagnostics


def report_now(loop):
    """Make the next report due at once (they come once a second of wall time)."""
    loop._reporter.restart(0.0, loop.sim.t)


def count_calls(monkeypatch, sim, name):
    """Count the calls of ``sim.<name>`` (and still make them)."""
    calls = []
    method = getattr(sim, name)

    def counted(*args, **kwargs):
        calls.append((args, kwargs))
        return method(*args, **kwargs)
    monkeypatch.setattr(sim, name, counted)
    return calls


# ------------------------------------------------------------------ settings
def test_node_settings_are_the_front_end_parameters_that_the_validator_checks():
    # parameters.from_params checks parameters.FRONT_END_PARAMETERS with the rest of a file, and
    # node_settings reads NodeSettings' fields: a setting missing from either list would
    # go unchecked, or unread
    assert {field.name for field in fields(NodeSettings)} == set(parameters.FRONT_END_PARAMETERS)


# ------------------------------------------------------------------ inbox
def test_inbox_keeps_the_latest_input_of_each_kind_and_every_command_in_order():
    inbox = Inbox()
    inbox.latch('wrench', 1)
    inbox.submit('first')
    inbox.latch('current', 'c')
    inbox.latch('wrench', 2)          # replaces 1, and now comes after 'first'
    inbox.submit('second')
    items = inbox.take()
    assert [(key, value if key != COMMAND else value[0]) for key, value in items] == [
        (COMMAND, 'first'), ('current', 'c'), ('wrench', 2), (COMMAND, 'second')]
    assert inbox.take() == []


def test_latched_inputs_do_not_wake_the_loop_and_commands_do():
    inbox = Inbox()
    inbox.latch('wrench', 1)
    assert not inbox.wait(0.01)
    inbox.submit(lambda: None)
    assert inbox.wait(0.01)
    assert not inbox.wait(0.0)        # the wake-up is used once


# ------------------------------------------------------------------ ticks
def test_each_tick_advances_one_publish_period_and_publishes_that_state():
    loop, publisher, errors, _ = make_loop()
    loop.begin()
    for _ in range(5):
        loop.tick()
    assert publisher.kinds() == ['start'] + ['state'] * 5
    assert publisher.states() == pytest.approx([k / RATE for k in range(1, 6)])
    assert loop.sim.t == pytest.approx(5 / RATE)
    assert loop._reporter.counters.ticks == 5 and loop._reporter.counters.steps > 0
    assert loop._reporter.last_snapshot.t == pytest.approx(5 / RATE)
    assert errors == []


def test_a_flood_of_one_input_is_applied_once_per_tick_with_the_latest_value(monkeypatch):
    """A thousand wrenches between two ticks cost one restart, and the last one holds."""
    loop, publisher, errors, _ = make_loop()
    loop.begin()
    calls = count_calls(monkeypatch, loop.sim, 'set_external')
    for k in range(1000):
        loop.latch_wrench((np.array([float(k), 0.0, 0.0]), np.zeros(3), 'world'))
    loop.tick()
    assert len(calls) == 1
    force, _ = loop.sim.model.external_load(np.eye(3))
    np.testing.assert_array_equal(force, [999.0, 0.0, 0.0])
    loop.tick()
    assert len(calls) == 1            # nothing new: nothing applied
    assert publisher.kinds().count('state') == 2 and errors == []


def test_a_stream_of_winch_targets_is_one_batched_input_a_tick(monkeypatch):
    """Winch targets are latched: the latest of each line a tick, with one restart."""
    loop, _, errors, _ = make_loop()
    warnings = []
    targets = winches.WinchTargets(loop.sim, loop.latch, warnings.append)
    loop.on_input(winches.KIND, targets.apply)
    loop.begin()
    applied = count_calls(monkeypatch, loop.sim, 'set_length_target')
    restarts = count_calls(monkeypatch, loop.sim.stepper, 'reset')
    length = float(loop.sim.line_lengths()[0])
    for k in range(50):
        targets.accept(0, length - 0.001 * k)
    loop.latch_wrench((np.array([10.0, 0.0, 0.0]), np.zeros(3), 'world'))
    loop.tick()
    assert [args for args, _ in applied] == [(0, length - 0.049)]
    assert len(restarts) == 1 and errors == [] and warnings == []
    loop.tick()
    assert len(applied) == 1            # nothing new: nothing applied


def test_waves_and_current_of_one_tick_make_one_change_of_the_sea(monkeypatch):
    loop, _, _, _ = make_loop()
    loop.begin()
    calls = count_calls(monkeypatch, loop.sim, 'set_sea')
    rows = np.array([[1.0, 6.0, 0.0, 0.0]])
    loop.latch_waves(rows)
    loop.latch_current(np.array([0.0, 0.2, 0.0]))
    loop.tick()
    assert len(calls) == 1
    np.testing.assert_array_equal(calls[0][1]['components'], rows)
    np.testing.assert_array_equal(loop.sim.model.fluid.current, [0.0, 0.2, 0.0])


def test_inputs_and_commands_apply_in_the_order_they_came():
    """A current parameter set after a current message wins, and the other way round."""
    loop, _, _, _ = make_loop()
    loop.begin()
    system = parameter_files.load_system(CONFIG / 'paper_10_1_catenary.yaml',
                                         {**OVERRIDES, 'current': [0.3, 0.0, 0.0]})
    loop.latch_current(np.array([0.1, 0.0, 0.0]))
    loop.set_parameters(system, ['current'])
    loop.tick()
    np.testing.assert_array_equal(loop.sim.model.fluid.current, [0.3, 0.0, 0.0])
    loop.set_parameters(system, ['current'])
    loop.latch_current(np.array([0.1, 0.0, 0.0]))
    loop.tick()
    np.testing.assert_array_equal(loop.sim.model.fluid.current, [0.1, 0.0, 0.0])


def test_an_end_point_that_starts_to_move_publishes_the_fixed_markers_again():
    loop, publisher, _, _ = make_loop()
    loop.begin()
    loop.latch_end_point(0, (np.array([1.0, 0.0, 0.0]), None))
    loop.tick()
    fixed = [details for kind, _, details in publisher.calls if kind == 'fixed']
    assert fixed == [(('a1',), True)]
    assert publisher.calls[-1][2] == ('a1',)      # the state's markers show it moving
    loop.latch_end_point(0, (np.array([1.5, 0.0, 0.0]), None))
    loop.tick()
    assert publisher.kinds().count('fixed') == 1   # the same lines move: nothing new


def test_a_failed_integration_is_logged_once_and_no_state_is_published_until_reset():
    loop, publisher, errors, diagnostics = make_loop()
    loop.begin()
    loop.tick()
    loop.latch_wrench((np.array([1e300, 0.0, 0.0]), np.zeros(3), 'world'))
    for _ in range(5):
        loop.tick()
    assert loop.sim.failure
    assert len(errors) == 1 and 'integration failed' in errors[0], errors
    assert len(publisher.states()) == 1
    report_now(loop)
    loop.tick()
    assert diagnostics[-1][0] == 2 and diagnostics[-1][2]['state'] == 'failed'
    loop.submit(loop._reset)
    loop.tick()
    assert loop.sim.failure is None
    assert publisher.kinds()[-2:] == ['clear', 'state']   # the reset's state at once
    loop.tick()
    assert len(publisher.states()) == 3


def test_pause_stops_simulated_time_and_reports_paused():
    loop, publisher, _, diagnostics = make_loop()
    loop.begin()
    loop.tick()
    loop.submit(lambda: loop._pause(True))
    loop.tick()
    t = loop.sim.t
    report_now(loop)
    for _ in range(3):
        loop.tick()
    assert loop.sim.t == t
    assert diagnostics[-1][:2] == (0, 'paused')
    loop.submit(lambda: loop._pause(False))
    loop.tick()
    loop.tick()
    assert loop.sim.t > t


def test_resuming_a_running_loop_keeps_its_schedule():
    """``~/pause`` false to a running node changes nothing: no tick is dropped or moved."""
    loop, _, _, _ = make_loop()
    loop.begin()
    loop.tick()
    schedule = loop._pacer.generation
    loop.submit(lambda: loop._pause(False))
    loop.tick()
    assert loop._pacer.generation == schedule
    loop.submit(lambda: loop._pause(True))
    loop.tick()
    assert loop._pacer.generation == schedule + 1


# ---------------------------------------------------------- the thread
def test_services_answer_from_the_running_thread_and_stop_fails_the_waiting_ones():
    loop, publisher, errors, _ = make_loop()
    loop.start()
    try:
        ok, message = loop.pause(True)
        assert ok and message.startswith('paused at t = '), message
        ok, message = loop.reset()
        assert ok and message.startswith('reset to the initial state'), message
        ok, message = loop.settle()
        assert ok and message.startswith('settled at t = '), message
        ok, message = loop.call(lambda: 1 / 0)
        assert not ok and message.startswith('failed: '), message
    finally:
        loop.stop()
    assert loop.call(lambda: (True, 'never run'), timeout=2.0) == (
        False, 'failed: the node is shutting down')
    assert errors == []


def test_inputs_latched_from_many_threads_reach_the_running_loop():
    loop, _, errors, _ = make_loop()
    loop.start()
    try:
        def flood(k):
            for i in range(200):
                loop.latch_wrench((np.array([0.0, 0.0, -float(k)]), np.zeros(3), 'world'))
        threads = [threading.Thread(target=flood, args=(k,)) for k in range(4)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        ok, _ = loop.call(lambda: (True, ''))     # the inbox is taken before this runs
        assert ok
        force, _ = loop.call(lambda: loop.sim.model.external_load(np.eye(3)))
        assert force[2] in (0.0, -1.0, -2.0, -3.0)
    finally:
        loop.stop()
    assert errors == []


def test_paced_ticks_follow_the_wall_clock():
    """At real_time_factor 1 and 50 Hz, simulated time keeps up with the wall clock."""
    loop, publisher, _, _ = make_loop({'real_time_factor': 1.0})
    start = time.monotonic()
    loop.start()
    try:
        time.sleep(1.0)
        t = loop.call(lambda: (True, loop.sim.t))[1]
    finally:
        loop.stop()
    elapsed = time.monotonic() - start
    assert 0.5 <= t <= elapsed + 1.0 / RATE, (t, elapsed)
    stamps = np.diff(publisher.states())
    np.testing.assert_allclose(stamps, 1.0 / RATE)   # one period of simulated time per tick


def test_a_tick_over_its_work_budget_is_finished_over_several_passes(monkeypatch):
    """
    With no work budget every pass takes one integrator step: the tick stays pending.

    Commands run between the passes, nothing is published before the tick's time is
    reached, and the state then published is the tick's, with every step counted.
    """
    from buoy_mooring_ros.ros import loop as loop_module

    monkeypatch.setattr(loop_module, 'WORK_BUDGET', 0.0)
    loop, publisher, errors, _ = make_loop()
    loop.begin()
    ran = []
    passes = 0
    while publisher.kinds().count('state') == 0:
        loop.submit(lambda: ran.append(loop.sim.t))
        loop.tick()
        passes += 1
        assert passes < 1000
    assert passes > 1 and len(ran) == passes
    assert ran[-1] < 1 / RATE and sorted(ran) == ran     # commands ran between passes
    assert publisher.states() == [pytest.approx(1 / RATE)]
    assert loop._reporter.counters.steps == loop.sim.stepper.n_steps
    assert errors == []


def test_a_divergence_holds_and_a_new_input_goes_on_from_the_last_good_state():
    """A runaway torque (accepted: within the load limits) fails; a wrench of 0 recovers."""
    loop, publisher, errors, diagnostics = make_loop()
    loop.begin()
    largest = limits.load_limits(loop.sim.system.water, loop.sim.system.buoy,
                                 loop.sim.system.lines)
    loop.latch_wrench((np.zeros(3), np.array([0.0, 0.0, 0.9 * largest.torque]), 'buoy'))
    for _ in range(2000):
        loop.tick()
        if loop.sim.failure:
            break
    assert 'out of bounds' in loop.sim.failure, loop.sim.failure
    published = publisher.kinds().count('state')
    good = loop.sim._good[1].copy()
    for _ in range(3):
        loop.tick()
    assert publisher.kinds().count('state') == published
    report_now(loop)
    loop.tick()
    assert diagnostics[-1][0] == 2 and 'out of bounds' in diagnostics[-1][1]
    assert len(errors) == 1
    loop.latch_wrench((np.zeros(3), np.zeros(3), 'world'))
    loop.tick()
    assert loop.sim.failure is None
    np.testing.assert_array_equal(loop.sim.stepper.y, good)
    loop.tick()
    assert publisher.kinds().count('state') == published + 1
