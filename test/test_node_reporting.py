"""
The node's diagnostics and status lines without ROS (buoy_mooring_ros.ros.reporting).

A :class:`Reporter` is fed made-up ticks and run states at chosen wall times; what it
publishes and logs is recorded.  The levels, messages and keys are those of
docs/interface.md, "Diagnostics".
"""
from dataclasses import replace
import re
from types import SimpleNamespace

import numpy as np
import pytest

from buoy_mooring_ros.ros import reporting
from buoy_mooring_ros.ros.reporting import Reporter
from buoy_mooring_ros.ros.reporting import RunState
from buoy_mooring_ros.ros.reporting import Tick

pytestmark = pytest.mark.node

RUNNING = RunState(t=0.0, failure=None, paused=False, real_time_factor=1.0, overruns=0,
                   steps=0, rhs_evaluations=0, floor_steps=0, min_step=0.0, step_cost=1e-5)
TICK = Tick(steps=3, floor_steps=0, floor_error=0.0, integration=0.002, publishing=0.001,
            overrun=False)
STATUS_LINE = re.compile(r't = [0-9.]+ s, real-time factor [0-9.e+-]+ \(target [0-9.]+\), '
                         r'tension at the buoy: a1 -?[0-9.]+ N')


def snapshot(t, slack=0):
    """Return a stand-in snapshot of one line a1 with 800 N at the buoy."""
    return SimpleNamespace(t=t, slack_segments=slack, lines={
        'a1': SimpleNamespace(tensions=np.array([800.0, 790.0]), parted=None)})


def make(rejected=0):
    published, logged = [], []
    reporter = Reporter(lambda t, level, text, values: published.append(
        (t, level, text, values)), logged.append, lambda: rejected, now=100.0, t=0.0)
    return reporter, published, logged


def test_levels_are_those_of_diagnostic_status():
    from diagnostic_msgs.msg import DiagnosticStatus

    assert [bytes([level]) for level in (reporting.OK, reporting.WARN, reporting.ERROR)] == [
        DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR]


def test_a_window_reports_the_measured_real_time_factor_and_the_work_per_tick():
    reporter, _, _ = make()
    for k in range(50):
        reporter.tick(snapshot(0.02 * (k + 1), slack=2), TICK)
    level, text, values = reporter.diagnostics(101.0, replace(RUNNING, t=1.0, steps=150))
    assert (level, text) == (reporting.OK, 'running')
    assert values['real-time factor measured'] == '1'
    assert values['real-time factor target'] == '1'
    assert values['integrator steps per tick'] == '3'
    assert values['integration wall time per tick (ms)'] == '2'
    assert values['publishing wall time per tick (ms)'] == '1'
    assert values['integrator steps'] == '150'
    assert values['slack segments'] == '2'
    assert values['simulated time (s)'] == '1.000000'
    assert values['state'] == 'running'
    # The next window starts where this one ended.
    reporter.tick(snapshot(1.5), TICK)
    _, _, values = reporter.diagnostics(102.0, replace(RUNNING, t=1.5))
    assert values['real-time factor measured'] == '0.5'
    assert values['integrator steps per tick'] == '3'


@pytest.mark.parametrize('state, tick, rejected, level, words', [
    (replace(RUNNING, failure='state is not finite'), TICK, 0, reporting.ERROR,
     'integration failed, holding (call ~/reset): state is not finite'),
    (replace(RUNNING, paused=True), TICK, 0, reporting.OK, 'paused'),
    (RUNNING, replace(TICK, overrun=True), 0, reporting.WARN, 'falling behind real time'),
    (RUNNING, TICK, 3, reporting.WARN, '3 input messages rejected'),
    (replace(RUNNING, min_step=0.005), replace(TICK, floor_steps=4, floor_error=2.0), 0,
     reporting.WARN, 'accuracy bounded to keep real time: 4 steps at the 5 ms floor'),
])
def test_the_level_and_message_say_what_went_on_in_the_window(
        state, tick, rejected, level, words):
    reporter, _, _ = make(rejected)
    reporter.tick(snapshot(0.02), tick)
    got_level, text, values = reporter.diagnostics(101.0, state)
    assert got_level == level and text.startswith(words), text
    assert values['state'] == ('failed' if state.failure else
                               'paused' if state.paused else 'running')
    assert values['rejected inputs'] == str(rejected)
    # Nothing new in the next window: back to the state's own level.
    level, text, _ = reporter.diagnostics(102.0, state)
    if not (state.failure or state.paused):
        assert (level, text) == (reporting.OK, 'running')


def test_steps_below_the_floor_are_counted_and_said_when_the_floor_yields():
    """The floor yielded to errors above the limit: the window's count is in the message."""
    reporter, _, _ = make()
    state = replace(RUNNING, min_step=0.05, sub_floor_steps=7)
    reporter.tick(snapshot(0.02), replace(TICK, floor_steps=9, floor_error=80.0,
                                          sub_floor_steps=7))
    level, text, values = reporter.diagnostics(101.0, state)
    assert level == reporting.WARN
    assert text.endswith(', 7 steps below the floor (it yields to errors above 100 x)'), text
    assert values['steps below the floor'] == '7'
    assert values['steps below the floor in window'] == '7'
    reporter.tick(snapshot(0.04), replace(TICK, floor_steps=9, sub_floor_steps=7))
    _, text, values = reporter.diagnostics(102.0, state)
    assert values['steps below the floor in window'] == '0'
    assert 'below the floor' not in text


def test_reports_are_due_once_a_second_and_status_lines_every_ten():
    reporter, published, logged = make()
    reporter.published(snapshot(0.0))
    for now in np.arange(100.0, 121.0, 0.25):
        reporter.report(now, lambda: RUNNING)
    assert len(published) == 21          # at 100, 101, ..., 120 s
    assert len(logged) == 2              # at 110 and 120 s
    assert all(STATUS_LINE.fullmatch(line) for line in logged), logged
    assert published[0][0] == RUNNING.t


def test_a_status_line_before_any_state_says_none():
    reporter, _, _ = make()
    assert reporter.status_line(RUNNING).endswith('tension at the buoy: none')
