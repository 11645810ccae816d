"""
Lines that part, offline (docs/interface.md, "Lines that part"): ``buoy-mooring-sim run``.

One short run of config/default.yaml parts line a1 at its segment 3 at t = 0.25 s
(``--set line.a1.failure.time=0.25 --set line.a1.failure.segment=3``) and writes the CSV,
the events, the bag and the figure; a second run, the same without the failure, is the
reference.  Up to the break the two are the same run (the same integrator calls: equal to
the bit), so the ``part`` row's tension is the reference's at 0.25 s.  From the break on
the segment carries nothing: exactly 0 N, since its stiffness and damping are 0.  Bad
``failure`` parameters exit 2 with one line naming the parameter.
"""
import csv
import importlib.util
from pathlib import Path
import subprocess
from types import SimpleNamespace

import numpy as np
import pytest

from buoy_mooring_ros.interface.markers import PARTED_COLOR
from buoy_mooring_ros.model.parting import Part
from buoy_mooring_ros.offline import plots
from buoy_mooring_ros.offline import series
from buoy_mooring_ros.testing import offline_command

pytestmark = [pytest.mark.simulation, pytest.mark.usefixtures('compiled_model')]

CASE = Path(__file__).resolve().parents[1] / 'config' / 'default.yaml'
FAILURE_TIME = 0.25   # s: an output time of both runs, so that they stop at the same times
SEGMENT = 3           # S_4: neither end of the line, not the default 0
STEP = 0.05           # s: --output-step of both runs (and the bag's)
DURATION = 0.5        # s: five outputs after the break
TIMEOUT = 300.0       # s: imports and numba's cache; a first compile is done up front
HAS_ROSBAGS = importlib.util.find_spec('rosbags') is not None
PARTING = ['--set', f'line.a1.failure.time={FAILURE_TIME}',
           '--set', f'line.a1.failure.segment={SEGMENT}']


def sim(*args) -> subprocess.CompletedProcess:
    """Run ``buoy-mooring-sim run`` on CASE with ``args``; return the finished process."""
    return subprocess.run(offline_command() + ['run', str(CASE), '--quiet',
                                               *[str(a) for a in args]],
                          capture_output=True, text=True, timeout=TIMEOUT,
                          stdin=subprocess.DEVNULL)


def columns(path: Path) -> dict:
    """Return the columns of a run's CSV: {name: values (rows,)}."""
    names, table = series.read_csv(path)
    return {name: table[:, k] for k, name in enumerate(names)}


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    """Run the parting case (CSV, events, figure, bag if rosbags is there) and the intact one."""
    directory = tmp_path_factory.mktemp('parting')
    paths = SimpleNamespace(csv=directory / 'parted.csv', events=directory / 'events.csv',
                            plot=directory / 'parted.png', bag=directory / 'bag',
                            intact=directory / 'intact.csv')
    bag = ['--bag', paths.bag] if HAS_ROSBAGS else []
    common = ['--duration', DURATION, '--output-step', STEP]
    parted = sim(*common, *PARTING, '--csv', paths.csv, '--events', paths.events,
                 '--plot', paths.plot, *bag)
    assert parted.returncode == 0, parted.stderr
    intact = sim(*common, '--csv', paths.intact)
    assert intact.returncode == 0, intact.stderr
    with open(paths.events, newline='') as stream:
        paths.rows = list(csv.DictReader(stream))
    return paths


def test_the_part_row_gives_line_segment_time_and_the_tension_at_the_break(runs):
    parts = [row for row in runs.rows if row['kind'] == 'part']
    assert len(parts) == 1, runs.rows
    (part,) = parts
    assert (part['line'], int(part['segment']), float(part['t'])) == (
        'a1', SEGMENT, FAILURE_TIME)
    intact = columns(runs.intact)
    (at_break,) = np.flatnonzero(intact['t'] == FAILURE_TIME)
    # Exact: the same run up to the break, and both files are written with repr.
    assert float(part['tension']) == intact[f'lines.a1.tensions.{SEGMENT}'][at_break]
    assert float(part['tension']) > 0.0   # default.yaml's lines are taut (about 800 N)


def test_the_segment_carries_nothing_from_the_break_on(runs):
    parted, intact = columns(runs.csv), columns(runs.intact)
    before, after = parted['t'] < FAILURE_TIME, parted['t'] >= FAILURE_TIME
    assert before.sum() == 5 and after.sum() == 6   # 0 to 0.2 s; 0.25 to 0.5 s
    # Before it, the run is the intact one to the bit (a failure time changes nothing).
    for name, values in parted.items():
        np.testing.assert_array_equal(values[before], intact[name][before], err_msg=name)
    tension = parted[f'lines.a1.tensions.{SEGMENT}']
    assert np.all(tension[before] > 0.0)
    # Exactly 0 N: k_k = C^S_k = 0 multiply the stretch and its rate (docs/model.md).
    assert tension[after].tolist() == [0.0] * 6
    # The other lines still hold the buoy: taut at the buoy end.
    assert np.all(parted['lines.a2.tensions.0'] > 0.0)
    assert np.all(parted['lines.a3.tensions.0'] > 0.0)


def test_the_parted_segment_reports_no_slack_events(runs):
    # Its tension is 0 from the break on, which is not a slack episode (model/events.py).
    assert [row['kind'] for row in runs.rows
            if (row['line'], int(row['segment'])) == ('a1', SEGMENT)] == ['part']


def test_the_figure_of_a_run_in_which_a_line_parts_is_the_excursion(runs):
    data = runs.plot.read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n'
    parted = SimpleNamespace(parts={'a1': Part(SEGMENT, FAILURE_TIME, 800.0, 'time')})
    assert plots.choose(parted, None) == 'excursion'   # before any look at the sea state
    assert plots.break_marks(parted) == [(FAILURE_TIME, 'line a1 parts at S_4, t = 0.25 s')]


@pytest.mark.skipif(not HAS_ROSBAGS, reason='the bag writer needs rosbags (requirements)')
def test_the_bag_carries_the_part_event_the_zero_tension_and_the_parted_colour(runs):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import get_typestore
    from rosbags.typesys import Stores

    store = get_typestore(Stores.ROS2_JAZZY)
    messages = {'/mooring_events': [], '/lines/a1/tensions': [], '/markers': []}
    with AnyReader([runs.bag], default_typestore=store) as reader:
        wanted = [c for c in reader.connections if c.topic in messages]
        for connection, received, raw in reader.messages(connections=wanted):
            messages[connection.topic].append(
                (received, reader.deserialize(raw, connection.msgtype)))
    at_break = round(FAILURE_TIME * 1e9)   # ns: the stamps are the simulated time
    found = [(received, message, status) for received, message in messages['/mooring_events']
             for status in message.status if status.message == 'part']
    assert len(found) == 1
    received, message, status = found[0]
    stamp = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
    assert received == stamp == at_break
    assert (status.level, status.name, status.hardware_id) == (0, f'a1/{SEGMENT}', 'a1')
    (row,) = [row for row in runs.rows if row['kind'] == 'part']
    assert {value.key: value.value for value in status.values} == row   # repr, to the bit
    for received, tensions in messages['/lines/a1/tensions']:
        assert (tensions.data[SEGMENT] == 0.0) == (received >= at_break), received
    for received, markers in messages['/markers']:
        (strip,) = [m for m in markers.markers if m.ns == 'lines/a1']
        colours = [(c.r, c.g, c.b, c.a) for c in strip.colors[SEGMENT:SEGMENT + 2]]
        assert (colours == [PARTED_COLOR] * 2) == (received >= at_break), received


@pytest.mark.parametrize('setting, message', [
    ('line.a1.failure.segment=99', 'line.a1.failure.segment: segment 99 is not on the line'),
    ('line.a1.on_break=x', 'line.a1.on_break: unknown value "x"'),
    ('line.zz.parted=true', 'line.zz.parted: unknown line "zz"'),
])
def test_a_bad_failure_parameter_exits_2_with_one_line_naming_it(setting, message):
    done = sim('--duration', 0.1, '--set', setting)
    assert done.returncode == 2, done.stderr
    assert done.stdout == ''
    assert done.stderr.count('\n') == 1 and done.stderr.startswith(message), done.stderr
