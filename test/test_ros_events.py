"""
The node's events without a node (buoy_mooring_ros.ros.events): EventLog and the messages.

Made-up tension series of two lines go through an :class:`EventLog` whose ``publish``
builds the real diagnostic_msgs messages; what they hold is read back as a subscriber
would (docs/interface.md, ``mooring_events``).
"""
import math
from types import SimpleNamespace

import numpy as np

import pytest

from buoy_mooring_ros.model.events import Event
from buoy_mooring_ros.model.events import EventDetector
from buoy_mooring_ros.model.events import EventThresholds
from buoy_mooring_ros.ros import events
from buoy_mooring_ros.ros.publishing import StatePublisher

pytestmark = pytest.mark.node

LINES = [SimpleNamespace(name='a1', masses=1), SimpleNamespace(name='a2', masses=0)]
"""Two lines: a1 with two segments, a2 with one."""
TICK = 0.02


def snap(t, a1, a2):
    """Return a stand-in snapshot at ``t`` with the segment tensions of both lines."""
    return SimpleNamespace(t=t, lines={'a1': SimpleNamespace(tensions=np.array(a1, float),
                                                             parted=None),
                                       'a2': SimpleNamespace(tensions=np.array([a2], float),
                                                             parted=None)})


SERIES = [snap(k * TICK, a1, a2) for k, (a1, a2) in enumerate([
    ([5.0, 4.0], 3.0), ([0.0, 4.0], 3.0), ([0.0, 0.0], 3.0), ([2.0, 6.0], 0.0),
    ([9.0, 7.0], 0.0), ([8.0, 5.0], 1.0), ([6.0, 5.0], 2.5), ([6.0, 5.0], 2.0)])]
"""a1/0 and a1/1 go slack and snap taut, a2/0 goes slack and back."""


def header_of(t):
    """Return a header stamped with ``t`` (s), as a node with publish_clock would."""
    return StatePublisher(None, 'world', 'buoy', 1.0, True, 0.0, '').header(t)


def fields(status):
    return {value.key: value.value for value in status.values}


def record(thresholds=EventThresholds(snap_window=0.05)):
    sent = []
    log = events.EventLog(LINES, thresholds, events.EventPublisher(
        SimpleNamespace(publish=sent.append), header_of))
    return log, sent


def test_the_events_are_the_detectors_and_each_message_holds_one_time():
    log, sent = record()
    found = [event for state in SERIES for event in log.update(state)]
    reference = EventDetector(['a1', 'a2'], [2, 1], log.thresholds)
    assert found == [event for state in SERIES for event in reference.update(
        state.t, [line.tensions for line in state.lines.values()])]
    assert {event.kind for event in found} == {'slack_start', 'slack_end', 'snap'}
    received = [(message.header, status) for message in sent for status in message.status]
    assert len(received) == len(found)
    for (header, status), event in zip(received, found):
        values = fields(status)
        # The stamp is the event's time, to the nanosecond of builtin_interfaces/Time.
        assert abs(header.stamp.sec + 1e-9 * header.stamp.nanosec - event.t) <= 0.5e-9
        assert header.frame_id == 'world'
        assert status.name == f'{event.line}/{event.segment}'
        assert status.message == event.kind and status.hardware_id == event.line
        assert values == {'line': event.line, 'segment': str(event.segment),
                          'kind': event.kind, 't': repr(event.t),
                          'tension': repr(event.tension)}
        # repr gives the float back to the bit.
        assert float(values['tension']) == event.tension and float(values['t']) == event.t
    for message in sent:
        assert len({fields(status)['t'] for status in message.status}) == 1
    counts = log.counts()
    assert set(counts) == {f'events {line} {kind}' for line in ('a1', 'a2')
                           for kind in ('slack_start', 'slack_end', 'snap', 'part')}
    assert sum(counts.values()) == len(found)
    assert counts['events a2 slack_start'] == 1 and counts['events a1 snap'] == 2


def test_a_restart_closes_the_open_windows_and_starts_afresh():
    log, sent = record(EventThresholds(snap_window=1.0))
    for state in SERIES[:5]:           # a1's windows are open at t = 0.08 s
        log.update(state)
    jumped = snap(0.1, [0.0, 3.0], 0.0)
    found = log.restart(jumped)
    # First the snaps of the open windows (peak 9 N and 7 N at 0.08 s), then the new
    # detector's first tick: every segment slack at the jump starts an episode, a2/0's
    # too although it was slack before the jump already.
    assert [(e.kind, e.line, e.segment, e.t, e.tension) for e in found] == [
        ('snap', 'a1', 0, SERIES[4].t, 9.0), ('snap', 'a1', 1, SERIES[4].t, 7.0),
        ('slack_start', 'a1', 0, 0.1, 0.0), ('slack_start', 'a2', 0, 0.1, 0.0)]
    assert log.counts()['events a2 slack_start'] == 2   # counts run on since start-up


def test_new_thresholds_apply_from_the_next_update():
    log, _ = record()
    log.update(SERIES[0])
    log.set_thresholds(EventThresholds(slack_tension=4.5))
    # a1/1 at 4 N is now slack; a2/0 at 3 N too.
    assert [(e.line, e.segment, e.kind) for e in log.update(SERIES[1])] == [
        ('a1', 0, 'slack_start'), ('a1', 1, 'slack_start'), ('a2', 0, 'slack_start')]


def test_no_non_finite_number_is_published():
    log, sent = record()
    log.update(snap(0.0, [0.0, 1.0], 1.0))
    log.update(snap(TICK, [math.inf, 1.0], 1.0))   # a1/0 ends with an infinite tension
    found = log.update(snap(2 * TICK, [0.0, 1.0], 1.0))  # closes its window: an inf peak
    assert found == [Event(2 * TICK, 'a1', 0, 'slack_start', 0.0)]
    values = [float(fields(status)[key]) for message in sent for status in message.status
              for key in ('t', 'tension')]
    assert values and all(math.isfinite(value) for value in values)
    assert log.counts()['events a1 slack_end'] == 0 and log.counts()['events a1 snap'] == 0


def test_the_counts_go_to_the_diagnostics_values():
    from buoy_mooring_ros.ros.reporting import Reporter
    from buoy_mooring_ros.ros.reporting import RunState

    log, _ = record()
    for state in SERIES:
        log.update(state)
    run = RunState(t=SERIES[-1].t, failure=None, paused=False, real_time_factor=1.0,
                   overruns=0, steps=0, rhs_evaluations=0, floor_steps=0, min_step=0.0,
                   step_cost=0.0, events=log.counts())
    _, _, values = Reporter(lambda *report: None, lambda text: None).diagnostics(1.0, run)
    assert {key: values[key] for key in log.counts()} == {
        key: str(count) for key, count in log.counts().items()}
    assert values['events a1 slack_start'] == '2' and values['events a1 snap'] == '2'
