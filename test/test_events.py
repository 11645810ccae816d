"""
Slack and snap events (issue 15): the detector, and the offline command's ``--events``.

On §11 (config/paper_11_three_lines_in_waves.yaml) line a1 goes slack once or twice a
wave period and snaps taut; the events that one offline run writes with ``--events`` are
checked against the slack episodes read from the tension columns of the same run's CSV.
"""
import csv
from pathlib import Path
import subprocess

import numpy as np
import pytest

from buoy_mooring_ros.model.events import Event
from buoy_mooring_ros.model.events import EventDetector
from buoy_mooring_ros.model.events import EventThresholds
from buoy_mooring_ros.offline import series
from buoy_mooring_ros.testing import offline_command

pytestmark = [pytest.mark.simulation, pytest.mark.usefixtures('compiled_model')]

CONFIG = Path(__file__).resolve().parents[1] / 'config'
PAPER_11 = CONFIG / 'paper_11_three_lines_in_waves.yaml'
TICK = 0.02
"""s: output step of the §11 run (the node's publish tick at 50 Hz)."""
DURATION = 8.0
"""s: §11's first 8 s, more than one and a half wave periods (T = 5 s)."""


def detect(series_of_tensions, times, thresholds=EventThresholds()):
    """Run a one-line, one-segment detector over a series; return all its events."""
    detector = EventDetector(['a'], [1], thresholds)
    events = []
    for t, tension in zip(times, series_of_tensions):
        events += detector.update(t, [np.array([tension])])
    return events + detector.finish(), detector.counts


def test_an_episode_gives_start_end_and_the_snap_peak():
    times = np.arange(10) * 0.1
    tension = [5.0, 0.0, 0.0, 3.0, 9.0, 7.0, 8.0, 6.0, 6.0, 6.0]
    events, counts = detect(tension, times, EventThresholds(snap_window=0.35))
    assert [(e.kind, e.t, e.tension) for e in events] == [
        ('slack_start', times[1], 0.0), ('slack_end', times[3], 3.0),
        ('snap', times[4], 9.0)]
    assert counts == {'slack_start': 1, 'slack_end': 1, 'snap': 1, 'part': 0}


def test_a_window_ends_at_the_next_slack_start_and_small_peaks_are_no_snap():
    times = np.arange(8) * 0.1
    tension = [0.0, 2.0, 4.0, 0.0, 1.0, 0.5, 0.5, 0.5]
    events, _ = detect(tension, times, EventThresholds(snap_tension=3.0, snap_window=1.0))
    kinds = [(e.kind, e.t) for e in events]
    # Slack at the first tick starts an episode; the first window closes at t = 0.3 with
    # its peak 4 N; the second peaks at 1 N, below snap_tension: no snap.
    assert kinds == [('slack_start', 0.0), ('slack_end', times[1]), ('snap', times[2]),
                     ('slack_start', times[3]), ('slack_end', times[4])]


def test_taut_lines_report_nothing():
    events, counts = detect(np.linspace(100.0, 300.0, 50), np.arange(50) * 0.1)
    assert events == [] and sum(counts.values()) == 0


def episodes(mask: np.ndarray):
    """Return [(first slack index, first taut index or None)] of a boolean series."""
    found, start = [], None
    for j, slack in enumerate(mask):
        if slack and start is None:
            start = j
        elif not slack and start is not None:
            found.append((start, j))
            start = None
    return found + ([(start, None)] if start is not None else [])


def read_events(path: Path):
    """Return the events of an ``--events`` file, and its header."""
    with open(path, newline='') as stream:
        rows = list(csv.reader(stream))
    return rows[0], [Event(float(t), line, int(k), kind, float(tension))
                     for t, line, k, kind, tension in rows[1:]]


@pytest.fixture(scope='module')
def paper_11_run(tmp_path_factory):
    """One offline run of §11 with --csv and --events: (names, values, header, events)."""
    folder = tmp_path_factory.mktemp('events')
    done = subprocess.run(offline_command() + [
        'run', str(PAPER_11), '--duration', str(DURATION), '--output-step', str(TICK),
        '--csv', str(folder / 'run.csv'), '--events', str(folder / 'events.csv'),
        '--quiet'], capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stderr
    names, values = series.read_csv(folder / 'run.csv')
    return (names, values) + read_events(folder / 'events.csv')


def test_paper_11_slack_episodes_of_a1_match_the_tension_series(paper_11_run):
    names, values, header, events = paper_11_run
    assert header == ['t', 'line', 'segment', 'kind', 'tension']
    t = values[:, names.index('t')]
    window = EventThresholds().snap_window
    checked = 0
    for k in range(11):
        tension = values[:, names.index(f'lines.a1.tensions.{k}')]
        mine = [e for e in events if e.line == 'a1' and e.segment == k]
        found = episodes(tension <= 0.0)
        starts = [e.t for e in mine if e.kind == 'slack_start']
        ends = [e.t for e in mine if e.kind == 'slack_end']
        # Same ticks: the detector sees the very tensions written to the CSV, so start
        # and end agree to the tick (to the float, written with repr).
        assert starts == [t[i] for i, _ in found], k
        assert ends == [t[j] for _, j in found if j is not None], k
        snaps = [e for e in mine if e.kind == 'snap']
        assert len(snaps) == len(ends), k
        for snap, (_, j) in zip(snaps, [f for f in found if f[1] is not None]):
            # The window: from the slack end for snap_window or to the next slack start.
            later = [i for i, _ in found if i > j]
            stop = min(later[0] if later else len(t), np.searchsorted(t, t[j] + window,
                                                                      side='right'))
            assert snap.tension == np.max(tension[j:stop]), (k, snap)
            assert snap.t == t[j + int(np.argmax(tension[j:stop]))], (k, snap)
        checked += len(found)
    # §11: a1 starts straight and unstretched (slack at t = 0) and slackens again in the
    # waves; at least one episode after the start in 8 s (docs/model.md, §11).
    assert checked > 11, checked


def test_calm_equilibrium_reports_no_event(tmp_path):
    path = tmp_path / 'events.csv'
    done = subprocess.run(offline_command() + [
        'run', str(PAPER_11), '--duration', '2.0', '--output-step', str(TICK), '--events',
        str(path), '--quiet', '--set', 'initial_state=equilibrium',
        '--set', 'waves.components=[]'], capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stderr
    header, events = read_events(path)
    assert header == ['t', 'line', 'segment', 'kind', 'tension'] and events == []
