"""
The node's ``mooring_events`` topic and its counts on ``/diagnostics`` (issue 15).

One node of §11 (config/paper_11_three_lines_in_waves.yaml: three lines of 10 masses,
straight and unstretched at the start, in a 5 s wave) as fast as possible, with
``/clock`` (stamps = simulated time), serves every test.  The fixture pauses it, resets
it (a fresh detector at the initial state, where four segments of each line are slack), runs
:data:`DURATION` of simulated time and pauses again; the events received since the reset
must be those that :class:`~buoy_mooring_ros.model.events.EventDetector` finds in the
tensions received on ``lines/<line>/tensions`` over the same ticks.  The last test turns
the sea calm, settles and runs on: no event.
"""
from pathlib import Path
import re
from types import SimpleNamespace

import numpy as np
import pytest

from buoy_mooring_ros.model.events import Event
from buoy_mooring_ros.model.events import EventDetector
from buoy_mooring_ros.model.events import EventThresholds
from buoy_mooring_ros.testing import all_finite
from buoy_mooring_ros.testing import call
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import stamp_seconds
from buoy_mooring_ros.testing import START_TIMEOUT

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

PAPER_11 = Path(__file__).resolve().parents[1] / 'config' / 'paper_11_three_lines_in_waves.yaml'
LINES = ('a1', 'a2', 'a3')
SEGMENTS = 11
"""Segments per line (10 masses)."""
TICK = 0.02
"""s: the publish tick (publish_rate 50 Hz, the default)."""
SNAP_WINDOW = 0.49
"""s: ``events.snap_window``, 24.5 ticks: half a tick from a whole number of ticks, so that
the stamps the test has (rounded to the nanosecond) close each window at the same tick as
the node's exact times do (at 0.5 s, 25 ticks, rounding could decide a tie)."""
DURATION = 7.0
"""s of simulated time after the reset: a1 goes slack in the first wave trough, about
4.9 s after the start, and snaps taut about 1 s later (test_events.py, the offline run)."""
CALM = 2.0
"""s of simulated time in calm water after the settle."""
DEPTH = 10000
"""Queue depth of the test's subscriptions, and the node's publishers of the recorded state
topics (qos_overrides): more than the ticks of the run, so none is lost."""
STATE_TOPICS = ['/buoy/pose'] + [f'/lines/{line}/tensions' for line in LINES]
ROS_ARGS = ['-p', 'real_time_factor:=0.0', '-p', 'publish_clock:=true', '-p',
            f'events.snap_window:={SNAP_WINDOW}'] + [
    arg for topic in STATE_TOPICS
    for arg in ('-p', f'qos_overrides.{topic}.publisher.depth:={DEPTH}')]
WAIT = 600.0
"""s: the longest wait for simulated time (a loaded machine runs §11 slower than real time)."""
DRAIN = 1.0
"""s (wall): paused, the node publishes no state; once nothing came in for this long, what
was on its way has arrived (a loaded machine can hold messages for more than one drain, so
the drain repeats until a quiet one)."""


def qos(durability='volatile', depth=DEPTH):
    from rclpy.qos import DurabilityPolicy
    from rclpy.qos import QoSProfile
    from rclpy.qos import ReliabilityPolicy

    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE,
                      durability=getattr(DurabilityPolicy, durability.upper()))


def service(node, kind, name, request):
    response = call(node.probe, kind, f'/buoy_mooring/{name}', request,
                    recorder=node.recorder)
    assert response.success, response.message
    return response


def pause(node, paused):
    from std_srvs.srv import SetBool

    service(node, SetBool, 'pause', SetBool.Request(data=paused))
    if paused:
        drain(node)


def drain(node):
    """
    Spin until no state or event message came in for :data:`DRAIN` s (at most :data:`WAIT`).

    /diagnostics goes on at 1 Hz while paused, so it does not count.
    """
    def counts():
        return {topic: n for topic, n in marks(node).items() if topic != '/diagnostics'}

    seen, waited = None, 0.0
    while counts() != seen and waited < WAIT:
        seen = counts()
        node.recorder.spin(DRAIN)
        waited += DRAIN


def last_stamp(node):
    return stamp_seconds(node.recorder.messages['/buoy/pose'][-1].header)


def run_until(node, t):
    """Resume, wait until the state at simulated ``t`` (s) came in, pause and drain."""
    pause(node, False)
    node.recorder.wait(lambda: last_stamp(node) >= t, WAIT, node.process, f'simulated t {t}')
    pause(node, True)


def marks(node):
    return {topic: len(received) for topic, received in node.recorder.messages.items()}


def received_events(messages):
    """Return the events of ``mooring_events`` messages, in the order received."""
    found = []
    for message in messages:
        for status in message.status:
            values = {value.key: value.value for value in status.values}
            found.append(Event(float(values['t']), values['line'], int(values['segment']),
                               values['kind'], float(values['tension'])))
    return found


def after_jump(found, t_jump):
    """
    Drop the leading snaps of the windows that a jump at ``t_jump`` (s) closed.

    A fresh detector's first tick has slack starts only, so the snaps that lead are the
    old detector's, with peaks at or before the jump.
    """
    k = 0
    while k < len(found) and found[k].kind == 'snap':
        assert found[k].t <= t_jump + 1e-9, found[k]
        k += 1
    return found[k:]


@pytest.fixture(scope='module')
def node():
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from std_msgs.msg import Float64MultiArray
    from std_srvs.srv import Trigger

    topics = {'/buoy/pose': PoseStamped, '/diagnostics': DiagnosticArray,
              **{f'/lines/{line}/tensions': Float64MultiArray for line in LINES}}
    with ros_context() as probe, running_node(PAPER_11, *ROS_ARGS) as process:
        recorder = Recorder(probe, topics, qos())
        # Transient local: the events of the ticks before this subscription matched too.
        recorder.messages['/mooring_events'] = []
        events = probe.create_subscription(DiagnosticArray, '/mooring_events',
                                           recorder.messages['/mooring_events'].append,
                                           qos('transient_local'))
        node = SimpleNamespace(process=process, probe=probe, recorder=recorder)
        recorder.wait_count('/buoy/pose', 1, START_TIMEOUT, process)
        pause(node, True)
        node.before = marks(node)
        reset = service(node, Trigger, 'reset', Trigger.Request())
        node.t_reset = float(re.search(r't = ([0-9.]+) s', reset.message).group(1))
        run_until(node, node.t_reset + DURATION)
        yield node
        probe.destroy_subscription(events)
        recorder.close()


def series(node, since):
    """Return (stamps (k,), {line: tensions (k, 11)}) of the states received since ``since``."""
    received = node.recorder.messages
    stamps = np.array([stamp_seconds(m.header)
                       for m in received['/buoy/pose'][since['/buoy/pose']:]])
    tensions = {line: np.array([m.data for m in received[f'/lines/{line}/tensions'][
        since[f'/lines/{line}/tensions']:]]) for line in LINES}
    for line in LINES:
        assert tensions[line].shape == (len(stamps), SEGMENTS), line
    return stamps, tensions


def replay(stamps, tensions, thresholds):
    """Return the events of a fresh detector over the received series, per tick."""
    detector = EventDetector(LINES, [SEGMENTS] * len(LINES), thresholds)
    return [event for k, t in enumerate(stamps)
            for event in detector.update(t, [tensions[line][k] for line in LINES])]


def key(event):
    """Sort key; tick times lie on a 0.02 s grid, far from the 1 us rounding boundaries."""
    return (round(event.t, 6), event.line, event.segment, event.kind)


def test_the_events_are_the_detectors_over_the_published_tensions(node):
    stamps, tensions = series(node, node.before)
    # Every tick since the reset came in, none twice: the reset's state, then one state a
    # tick (stamps are whole nanoseconds: a difference holds two roundings of 0.5 ns).
    assert abs(stamps[0] - node.t_reset) <= 1e-9
    np.testing.assert_allclose(np.diff(stamps), TICK, rtol=0, atol=1.1e-9)
    assert stamps[-1] >= node.t_reset + DURATION
    found = after_jump(received_events(
        node.recorder.messages['/mooring_events'][node.before['/mooring_events']:]),
        node.t_reset)
    expected = replay(stamps, tensions, EventThresholds(snap_window=SNAP_WINDOW))
    # The same events, tensions to the bit (the node's detector saw the very doubles it
    # published); times to the stamps' nanosecond.  The order may differ within one tick
    # only (one message per event time), hence the sorting.
    found_sorted, expected_sorted = sorted(found, key=key), sorted(expected, key=key)
    assert [key(e) for e in found_sorted] == [key(e) for e in expected_sorted]
    assert [e.tension for e in found_sorted] == [e.tension for e in expected_sorted]
    assert max(abs(a.t - b.t) for a, b in zip(found_sorted, expected_sorted)) <= 0.5e-9
    # The reset started a fresh detector: every segment slack at the initial state (the
    # lines start unstretched) starts an episode at the reset's time, although it was
    # slack or had been slack before the reset.
    first = [e for e in found if abs(e.t - node.t_reset) <= 1e-9]
    slack = [(line, k, 'slack_start') for line in LINES for k in range(SEGMENTS)
             if tensions[line][0, k] <= 0.0]
    assert slack and sorted((e.line, e.segment, e.kind) for e in first) == slack
    # And each snap is the largest received tension of its window, at its tick.
    checked = 0
    for line in LINES:
        for k in range(SEGMENTS):
            mine = [e for e in found if e.line == line and e.segment == k]
            ends = [e for e in mine if e.kind == 'slack_end']
            snaps = [e for e in mine if e.kind == 'snap']
            starts = [e.t for e in mine if e.kind == 'slack_start']
            assert len(starts) >= len(ends) >= len(snaps) >= len(ends) - 1, (line, k)
            for end, snap in zip(ends, snaps):
                j = int(np.argmin(np.abs(stamps - end.t)))
                # The window: from the slack end to the first tick at or after
                # end + SNAP_WINDOW (included), or to the next slack start (excluded).
                later = [s for s in starts if s > end.t]
                stop = min(np.searchsorted(stamps, later[0] - 1e-6) if later else len(stamps),
                           np.searchsorted(stamps, end.t + SNAP_WINDOW) + 1)
                window = tensions[line][j:stop, k]
                assert snap.tension == window.max(), (line, k, snap)
                assert abs(snap.t - stamps[j + int(np.argmax(window))]) <= 1e-9, (line, k)
                checked += 1
    # a1 slackens in the first wave trough and snaps taut: episodes after the start.
    assert checked > SEGMENTS, checked


def test_no_non_finite_number_and_one_time_per_message(node):
    for message in node.recorder.messages['/mooring_events']:
        assert all_finite(message)
        times = {value.value for status in message.status for value in status.values
                 if value.key == 't'}
        assert len(times) == 1
        assert abs(float(times.pop()) - stamp_seconds(message.header)) <= 0.5e-9
        for status in message.status:
            values = {value.key: value.value for value in status.values}
            assert np.isfinite(float(values['tension'])) and float(values['tension']) >= 0.0
            assert status.name == f'{values["line"]}/{values["segment"]}'
            assert status.message == values['kind']


def test_diagnostics_count_the_events_published(node):
    from buoy_mooring_ros.ros.events import EVENTS_DEPTH

    received = received_events(node.recorder.messages['/mooring_events'])
    # All since start-up came in: the history (transient local) holds EVENTS_DEPTH.
    assert len(node.recorder.messages['/mooring_events']) < EVENTS_DEPTH
    count = len(node.recorder.messages['/diagnostics'])
    diagnostics = node.recorder.wait_count('/diagnostics', 1, 30.0, node.process)[-1]
    assert len(node.recorder.messages['/diagnostics']) > count
    values = {value.key: value.value for value in diagnostics.status[0].values}
    for line in LINES:
        for kind in ('slack_start', 'slack_end', 'snap'):
            assert int(values[f'events {line} {kind}']) == sum(
                e.line == line and e.kind == kind for e in received), (line, kind)


def test_a_late_subscriber_gets_the_history(node):
    from diagnostic_msgs.msg import DiagnosticArray

    late = []
    subscription = node.probe.create_subscription(
        DiagnosticArray, '/mooring_events', late.append, qos('transient_local'))
    try:
        node.recorder.wait(lambda: len(late) >= len(node.recorder.messages['/mooring_events']),
                           30.0, node.process, 'the history of mooring_events')
    finally:
        node.probe.destroy_subscription(subscription)
    assert received_events(late) == received_events(node.recorder.messages['/mooring_events'])


def test_calm_water_at_equilibrium_reports_no_event(node):
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter
    from std_srvs.srv import Trigger

    # Calm at once (ramp 0 s), then the static equilibrium: every line taut.
    request = SetParameters.Request(parameters=[
        Parameter('waves.ramp_time', value=0.0).to_parameter_msg(),
        Parameter('waves.components', Parameter.Type.DOUBLE_ARRAY, []).to_parameter_msg()])
    results = call(node.probe, SetParameters, '/buoy_mooring/set_parameters', request,
                   recorder=node.recorder).results
    assert all(result.successful for result in results), results
    before = marks(node)
    settled = service(node, Trigger, 'settle', Trigger.Request())
    t_settle = float(re.search(r't = ([0-9.]+) s', settled.message).group(1))
    run_until(node, t_settle + CALM)
    stamps, tensions = series(node, before)
    assert stamps[-1] >= t_settle + CALM
    assert all(tensions[line].min() > 0.0 for line in LINES), 'a segment slack in calm water'
    found = received_events(node.recorder.messages['/mooring_events'][
        before['/mooring_events']:])
    assert after_jump(found, t_settle) == []
