"""
Lines that part, in the node (issue 23): the node as its own process, talked to over DDS.

docs/interface.md, ``line.<name>.on_break``, ``failure.time``, ``failure.segment`` and
``parted``.  Two kinds of node serve the module, one at a time:

* §11 (config/paper_11_three_lines_in_waves.yaml) with ``line.a1.failure.time`` 20 s,
  against the offline command on the same file and parameters (``buoy-mooring-sim run
  --events``).  Two nodes, each in the namespace /p11, started in their test and stopped
  before the next one: as fast as possible (``real_time_factor`` 0), where the node's
  integration is the offline command's, and in real time (1), where it is not (the
  bounded-cost mode, docs/model.md "Real time").  They come first, so that the calm
  node below is not running while they are.
* One node of config/default.yaml in calm water (no waves, no current), at equilibrium,
  in real time, with ``/clock`` (stamps = simulated time), serves the other tests; each
  starts with ``~/reset``.  Line a1 has a breaking load of its own, :data:`BREAKING_LOAD`
  (``breaking_load`` is not a run-time parameter); a2 and a3 have none (they never part).

Lines are parted as ``ros2 param set /buoy_mooring line.a1.parted true`` does: the probe,
another process, calls the node's parameter service with the value typed from its text.
"""
import math
from pathlib import Path
import re
import subprocess
from types import SimpleNamespace

import numpy as np
import pytest
from test_node_events import received_events  # test/ is on pytest's path

from buoy_mooring_ros.interface.topics import EVENTS_DEPTH
from buoy_mooring_ros.model.events import Event
from buoy_mooring_ros.simulation import failures
from buoy_mooring_ros.testing import all_finite
from buoy_mooring_ros.testing import call
from buoy_mooring_ros.testing import clean_env
from buoy_mooring_ros.testing import offline_command
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import set_parameters
from buoy_mooring_ros.testing import stamp_seconds
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import wait_matched
from buoy_mooring_ros.testing import write_params

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

CONFIG = Path(__file__).resolve().parents[1] / 'config'
PAPER_11 = CONFIG / 'paper_11_three_lines_in_waves.yaml'
LINES = ('a1', 'a2', 'a3')
NODE = '/buoy_mooring'
WAIT = 60.0
"""s (wall): the longest wait for a condition of simulated time (a loaded machine)."""
TICK = 0.02
"""s: the calm node's publish tick (publish_rate 50 Hz, real time)."""
DRAIN = 0.3
"""s (wall): paused, the node publishes no state; once nothing came in for this long,
what was on its way has arrived (the wait repeats until a quiet one)."""

# ---------------------------------------------------------------- §11, failure at 20 s
FAILURE_TIME = 20.0
"""s: ``line.a1.failure.time`` of the §11 runs (the issue's case)."""
CUT = 21.0
"""s: events up to this time are compared.  A snap comes out when its window closes, at
most ``events.snap_window`` (0.5 s) after its slack end: all those up to CUT are out once
the run has reached :data:`REACHED`; the offline run's end (:data:`DURATION`) closes
windows too (EventDetector.finish), but only those opened after CUT."""
REACHED = 21.6
"""s: simulated time that a node must reach before its events are read."""
DURATION = 22.0
"""s: duration of the offline runs."""
EXACT_RATE = 64.0
"""Hz: ``publish_rate`` of the node as fast as possible.  Its ticks are k / 64 s, the
doubles that ``--output-step 0.015625`` gives the offline command (exact binary
fractions); at 50 Hz the node's ticks k * 0.02 and the offline command's (k * 0.02
rounded to 12 decimals) differ in the last bit at some k, the integrator lands steps on
them, and the tensions of the two runs then differ by up to 4e-11 N (measured: same
events, times within 4e-15 s)."""
P11_ARGS = ['-r', '__ns:=/p11', '-p', 'publish_clock:=true',
            '-p', f'line.a1.failure.time:={FAILURE_TIME}']
PART_TOLERANCE = 0.7
"""N: the break's tension in real time against the offline run's.  At the default
tolerance (rtol = atol = 5e-5) it is 0.0067 N off that of a run at 100 x tighter
tolerances (575.6561 N against 575.6495 N), 0.00065 N at 10 x tighter: the error goes
with the tolerance.  In real time the bounded-cost mode accepts steps at its floor with
error estimates up to 100 x the tolerance (docs/model.md, "Real time"): up to 101 x
0.0067 N between the two runs."""
SNAP_TOLERANCE = 4.0
"""N: snap peaks of the intact lines in real time against the offline run's: 101 x their
largest error at the default tolerance, 0.037 N (against 100 x tighter; 0.0035 N at 10 x
tighter), as for :data:`PART_TOLERANCE`."""

# ------------------------------------------------------------------ the calm node
BREAKING_LOAD = 1000.0
"""N: line a1's breaking load, 23 % above its largest tension at rest, 811.19 N
(``buoy-mooring-sim equilibrium config/default.yaml`` in calm water: the segment at the
buoy).  At rest a1 holds a third of the buoy's net buoyancy, 1966 N."""
PULL = 1000.0
"""N: the wrench that pulls a1 past its breaking load, on the buoy towards -x (away from
a1's anchor at x = 12 m).  Held, it would stretch a1 to 1882 N at rest (the static solve
with ``external.force`` [-1000, 0, 0]): 1.9 x its breaking load."""
CALM_ARGS = ['-p', 'waves.components:=[]', '-p', 'current:=[0.0, 0.0, 0.0]',
             '-p', 'publish_clock:=true']
A1_ANCHOR = np.array([12.0, 0.0, 0.0])
"""m: a1's end point (config/default.yaml); a2 and a3 are its mirror images in y = 0."""
BUOY_MASS = 1611.0 + 907.0
"""kg: the buoy's mass and added mass in x (config/default.yaml)."""
DRIFT_TOLERANCE = 0.1
"""Relative: the buoy's x displacement 1 s after a1 parts against -1/2 a t^2, with a its
acceleration just after the break (a1's pull removed, every other force as it was: a1's
x force on the buoy at rest over the buoy's mass and added mass).  The estimate leaves
out that a2 and a3 take up a1's vertical share as the buoy rises (811 to 979 N in that
second) and tilt: offline (the calm file, a1 parted at segment 3 at t = 0.5 s, real-time
factor 0 and 1 alike) it is 1.4 % off at 1 s, and -7 % to +9 % from 0.2 to 2 s."""
SHARE = 1.4
"""The peak tension of a2 and a3 in the 3 s after a1 parts, at least this times theirs at
rest.  They then hold the net buoyancy alone, half each instead of a third: 1.5 x their
vertical load at rest, at a vertical fraction of their pull of 0.80 at the start and at
most 0.86 over the buoy's swing towards the a2-a3 axis (at x = -6 m: 10.39 m across, a
20.4 m line), 1.40 x their tension at rest or more, which a sudden load reaches and
overshoots (offline: 1.21 x at 1 s, 1.57 x at 2 s, a peak of 1.68 x by 3 s)."""


def ros2_param_set(probe, recorder, name, text, node=NODE):
    """Set ``name`` from ``text`` as ``ros2 param set`` does; return the result."""
    from rcl_interfaces.msg import Parameter as ParameterMessage
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import get_parameter_value   # ros2cli's typing of the text

    request = SetParameters.Request(parameters=[
        ParameterMessage(name=name, value=get_parameter_value(text))])
    (result,) = call(probe, SetParameters, f'{node}/set_parameters', request,
                     recorder=recorder).results
    return result


def get_parameter(probe, recorder, name, node=NODE):
    """Return the value of parameter ``name`` as Python."""
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python

    (value,) = call(probe, GetParameters, f'{node}/get_parameters',
                    GetParameters.Request(names=[name]), recorder=recorder).values
    return parameter_value_to_python(value)


def events_qos():
    from rclpy.qos import DurabilityPolicy
    from rclpy.qos import QoSProfile
    from rclpy.qos import ReliabilityPolicy

    return QoSProfile(depth=EVENTS_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def offline_events(tmp_path, output_step):
    """
    Return the events of ``buoy-mooring-sim run`` of §11 with a1 failing at 20 s.

    The command runs in the node's environment (``clean_env``): OpenBLAS, under the LU
    factorizations of the integrator, chooses its kernels by the CPU unless
    ``OPENBLAS_CORETYPE`` names one, and kernels round differently (with the test's
    ``OPENBLAS_CORETYPE=Haswell`` and without it, §11's tensions differ by 3e-11 N at
    the second tick).
    """
    import csv

    path = tmp_path / f'events_{output_step:g}.csv'
    subprocess.run([*offline_command(), 'run', str(PAPER_11), '--duration', str(DURATION),
                    '--output-step', repr(output_step), '--events', str(path), '--quiet',
                    '--set', f'line.a1.failure.time={FAILURE_TIME}'],
                   check=True, stdout=subprocess.DEVNULL, timeout=WAIT, env=clean_env())
    with open(path) as stream:
        return [Event(float(row['t']), row['line'], int(row['segment']), row['kind'],
                      float(row['tension'])) for row in csv.DictReader(stream)]


def key(event):
    """Sort key: the node sends one message per event time, in a tick's order of times."""
    return (event.t, event.line, event.segment, event.kind)


def up_to_cut(found):
    return sorted((event for event in found if event.t <= CUT), key=key)


def status_of(message, name):
    """Return the DiagnosticStatus ``name`` of a /diagnostics message, or None."""
    return next((status for status in message.status if status.name == name), None)


def run_p11(*ros_args, topics=()):
    """
    Run §11 until :data:`REACHED` in /p11; return (events, other messages, parted).

    ``topics`` {name: type} are recorded besides ``mooring_events`` (transient local: the
    events of the ticks before the subscription matched too) and ``buoy/pose``.
    """
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped

    recorded = {'/p11/buoy/pose': PoseStamped, **dict(topics)}
    # Subscribed before the node starts, which is the earliest a subscription can match.
    # The node does not wait for it: as fast as possible it publishes thousands of events
    # a wall second past the break, so the history (EVENTS_DEPTH messages) must hold
    # those of the time discovery takes (with 1000, none up to CUT came in the
    # fresh-clone CI of 04d0811, b01939e and ff9caae).
    with ros_context() as probe:
        recorder = Recorder(probe, recorded, 100)
        events = []
        subscription = probe.create_subscription(DiagnosticArray, '/p11/mooring_events',
                                                 events.append, events_qos())
        with running_node(PAPER_11, *P11_ARGS, *ros_args) as process:
            poses = recorder.messages['/p11/buoy/pose']
            recorder.wait(lambda: poses and stamp_seconds(poses[-1].header) >= REACHED,
                          WAIT, process, f'simulated time {REACHED} s')
            # §11's release from straight lines has slack starts at t = 0 in every run.
            recorder.wait(lambda: events, WAIT, process, '/p11/mooring_events')
            parted = get_parameter(probe, recorder, 'line.a1.parted', '/p11/buoy_mooring')
            recorder.spin(0.2)     # what was on its way
            probe.destroy_subscription(subscription)
            recorder.close()
            assert process.running(), process.output()
    return events, recorder.messages, parted


def test_as_fast_as_possible_the_events_are_the_offline_command_s(tmp_path):
    """
    §11, a1 failing at 20 s, real-time factor 0: the events are the offline run's, exactly.

    Without pacing the node integrates as the offline command does (no step floor; its
    deadlines cut the integration at step ends, which does not change the steps), at the
    same output times (:data:`EXACT_RATE`): the same doubles, events and tensions alike.
    """
    messages, _, parted = run_p11('-p', 'real_time_factor:=0.0',
                                  '-p', f'publish_rate:={EXACT_RATE}')
    assert all(all_finite(message) for message in messages)
    found = up_to_cut(received_events(messages))
    expected = up_to_cut(offline_events(tmp_path, 1.0 / EXACT_RATE))
    assert found == expected
    # Not vacuous: the break, and the slack episodes of §11's release from straight lines
    # and of a1 in the wave troughs before the break and after it (206 events up to CUT).
    assert [key(e) for e in found if e.kind == 'part'] == [(FAILURE_TIME, 'a1', 0, 'part')]
    assert len(found) > 100, len(found)
    assert parted is True     # the node mirrored the break into the parameter


@pytest.mark.wall_clock
def test_in_real_time_the_break_is_the_offline_command_s(tmp_path):
    """
    §11 with a1 failing at 20 s in real time: nothing non-finite; the events that can agree do.

    Paced, the node integrates in the bounded-cost mode: another integration path than
    the offline command's (same file, ``--output-step 0.02``: the node's 50 Hz ticks).
    Equal whatever the path: the break (time, line, segment: ``failure.time`` is reached
    exactly) and the initial slack starts (the initial state is the same).  Within the
    integration error (:data:`PART_TOLERANCE`, :data:`SNAP_TOLERANCE`): the break's
    tension, and the snaps of a2 and a3 (they go slack in the release from straight lines
    only).  Not compared: a1's slack episodes, which come and go with the path (its
    segments chatter about 0 N in the wave troughs, and its pieces after the break: the
    offline runs at 1, 0.1 and 0.01 x the default tolerance give 253, 220 and 247
    events of a1 up to 22 s).

    Marked ``wall_clock``: the step floor follows the machine's load.  With the xdist
    workers and the packaging builds beside it (load 4 and more), the floor's larger error
    let a2 go slack twice more than offline (CI of 136001c).  ``make test`` runs that
    marker after the other tiers, with only the niced linters beside it.  The floor's
    error still depends on the load: the test checks the node's paced path against the
    offline command's, so a loaded machine can fail it, as it can fail the rates of
    test_node_fuzz.py.
    """
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseArray
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64MultiArray
    from visualization_msgs.msg import MarkerArray

    topics = {'/p11/buoy/odom': Odometry, '/p11/buoy/mooring_wrench': WrenchStamped,
              '/p11/markers': MarkerArray, '/clock': Clock, '/diagnostics': DiagnosticArray,
              **{f'/p11/lines/{line}/{name}': kind for line in LINES
                 for name, kind in (('nodes', PoseArray), ('tensions', Float64MultiArray),
                                    ('fairlead_force', WrenchStamped))}}
    messages, states, parted = run_p11(topics=topics)
    for topic, received in states.items():
        assert received, topic
        assert all(all_finite(message) for message in received), topic
    assert all(all_finite(message) for message in messages)
    found = up_to_cut(received_events(messages))
    expected = up_to_cut(offline_events(tmp_path, 0.02))

    (part,) = [e for e in found if e.kind == 'part']
    (offline_part,) = [e for e in expected if e.kind == 'part']
    assert key(part) == key(offline_part) == (FAILURE_TIME, 'a1', 0, 'part')
    assert abs(part.tension - offline_part.tension) <= PART_TOLERANCE, (part, offline_part)
    assert parted is True
    # The parted segment reports nothing more.
    assert not [e for e in found if e.line == 'a1' and e.segment == 0 and e.t > part.t]
    starts = [e for e in found if e.t == 0.0]
    assert starts == [e for e in expected if e.t == 0.0] and len(starts) >= len(LINES)
    for line in ('a2', 'a3'):
        mine = [e for e in found if e.line == line and e.t > 0.0]
        theirs = [e for e in expected if e.line == line and e.t > 0.0]
        assert sorted((e.segment, e.kind) for e in mine) == sorted(
            (e.segment, e.kind) for e in theirs), line
        snaps = {e.segment: e.tension for e in mine if e.kind == 'snap'}
        for event in theirs:
            if event.kind == 'snap':
                assert abs(snaps[event.segment] - event.tension) <= SNAP_TOLERANCE, event


# ------------------------------------------------------------------ the calm node
@pytest.fixture(scope='module')
def calm(tmp_path_factory):
    """Start the calm node (module docstring); yield (process, probe, recorder, wrench)."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import Float64MultiArray

    params = write_params(tmp_path_factory.mktemp('calm'), CONFIG / 'default.yaml',
                          {'line.a1.breaking_load': BREAKING_LOAD})
    topics = {'/buoy/pose': PoseStamped, '/diagnostics': DiagnosticArray,
              '/lines/a1/fairlead_force': WrenchStamped,
              **{f'/lines/{line}/tensions': Float64MultiArray for line in LINES}}
    with ros_context() as probe, running_node(params, *CALM_ARGS) as process:
        recorder = Recorder(probe, topics, 100)
        recorder.messages['/mooring_events'] = []
        events = probe.create_subscription(DiagnosticArray, '/mooring_events',
                                           recorder.messages['/mooring_events'].append,
                                           events_qos())
        recorder.wait_count('/buoy/pose', 1, START_TIMEOUT, process)
        calm = SimpleNamespace(process=process, probe=probe, recorder=recorder)
        # A rated line's break checks, on the grid t = k 0.02 s, once stalled the
        # simulation at t = 0.58 s (0.58 / 0.02 rounds below 29): it runs on.
        run_until(calm, 1.0)
        calm.wrench = probe.create_publisher(WrenchStamped, '/buoy/wrench', 10)
        wait_matched(probe, calm.wrench, recorder=recorder)
        yield calm
        probe.destroy_subscription(events)
        recorder.close()


@pytest.fixture
def node(calm):
    """
    Reset the calm node; return it once a1 reads intact and a state after the reset came.

    The reset is made paused: nothing is published then, so that ``node.since``, where
    each topic's messages after the reset start, marks the same tick on every topic (the
    reset's state first).  ``node.reset`` is the simulated time of the reset (s).
    """
    from std_srvs.srv import Trigger

    recorder = calm.recorder
    pause(calm, True)
    calm.since = {topic: len(received) for topic, received in recorder.messages.items()}
    response = call(calm.probe, Trigger, f'{NODE}/reset', Trigger.Request(), recorder=recorder)
    assert response.success, response.message
    calm.reset = float(re.search(r't = ([0-9.]+) s', response.message).group(1))
    pause(calm, False)
    recorder.wait(lambda: not any(get_parameter(calm.probe, recorder, f'line.{line}.parted')
                                  for line in LINES), WAIT, calm.process,
                  'every line.<line>.parted false after the reset')
    run_until(calm, calm.reset + TICK)
    return calm


def pause(node, paused):
    """Pause or resume; once paused, wait until what was on its way has arrived."""
    from std_srvs.srv import SetBool

    response = call(node.probe, SetBool, f'{NODE}/pause', SetBool.Request(data=paused),
                    recorder=node.recorder)
    assert response.success, response.message
    seen = None
    while paused and seen != counts(node):   # /diagnostics goes on while paused
        seen = counts(node)
        node.recorder.spin(DRAIN)


def counts(node):
    return {topic: len(received) for topic, received in node.recorder.messages.items()
            if topic != '/diagnostics'}


def last_stamp(node):
    return stamp_seconds(node.recorder.messages['/buoy/pose'][-1].header)


def run_until(node, t):
    """Wait until the node has published the state at simulated ``t`` (s)."""
    node.recorder.wait(lambda: last_stamp(node) >= t - 1e-9, WAIT, node.process,
                       f'simulated time {t:.3f} s')


def since(node, topic):
    return node.recorder.messages[topic][node.since[topic]:]


def series(node, topic):
    """Return [(stamp s, message)] of ``topic`` since the reset."""
    return [(stamp_seconds(m.header), m) for m in since(node, topic)]


def tensions(node, line):
    """Return [(stamp s, array (11,) N)]: the segment tensions of ``line`` since the reset."""
    stamps = [stamp for stamp, _ in series(node, '/buoy/pose')]
    received = since(node, f'/lines/{line}/tensions')
    # Float64MultiArray has no header: the k-th tensions since the reset are the k-th
    # pose's (a tick publishes both; reliable, each topic in order; node.since).
    return [(t, np.array(m.data)) for t, m in zip(stamps, received)]


def at(pairs, t):
    """Return the value of the last pair stamped ``t`` (s, to the nanosecond of a stamp)."""
    return [value for stamp, value in pairs if abs(stamp - t) <= 1e-9][-1]


def wait_part(node, line):
    """Wait for the part event of ``line`` since the reset; return it."""
    def parts():
        return [e for e in received_events(since(node, '/mooring_events'))
                if e.kind == 'part' and e.line == line]

    node.recorder.wait(parts, WAIT, node.process, f'a part event of {line}')
    (part,) = parts()
    return part


def simulation_status(node, after):
    """
    Wait for a /diagnostics status of the node at simulated time > ``after`` (s).

    Returns the newest (status, its values {key: value}).
    """
    def newer():
        statuses = [status_of(message, f'{NODE}: simulation')
                    for message in since(node, '/diagnostics')]
        found = [(status, {v.key: v.value for v in status.values})
                 for status in statuses if status is not None]
        return [(status, values) for status, values in found
                if float(values['simulated time (s)']) > after]

    node.recorder.wait(newer, WAIT, node.process, f'/diagnostics after t = {after:.3f} s')
    return newer()[-1]


def test_a_line_parted_by_ros2_param_set(node):
    """
    ``ros2 param set /buoy_mooring line.a1.parted true`` (after failure.segment 3) parts a1.

    The part event names the line, the segment, the time of the break and the segment's
    tension then (the one published at that tick); the segment's tension is 0 on
    ``lines/a1/tensions`` from then on; /diagnostics warns naming the line; the buoy
    drifts away from a1's anchor, and the peak tensions of a2 and a3 rise.
    """
    from diagnostic_msgs.msg import DiagnosticStatus

    probe, recorder = node.probe, node.recorder
    run_until(node, node.reset + 0.5)
    result = ros2_param_set(probe, recorder, 'line.a1.failure.segment', '3')
    assert result.successful, result.reason
    before = last_stamp(node)
    result = ros2_param_set(probe, recorder, 'line.a1.parted', 'true')
    assert result.successful, result.reason
    part = wait_part(node, 'a1')
    assert (part.line, part.segment, part.kind) == ('a1', 3, 'part')
    assert before <= part.t <= last_stamp(node)
    a1 = tensions(node, 'a1')
    assert part.tension == at(a1, part.t)[3] > 0.0
    run_until(node, part.t + 3.0)
    a1 = tensions(node, 'a1')
    after = [values for t, values in a1 if t > part.t + 1e-9]
    assert after and all(values[3] == 0.0 for values in after)
    status, values = simulation_status(node, part.t)
    assert status.level == DiagnosticStatus.WARN, status
    assert 'line a1 parted at segment 3' in status.message and 'command' in status.message
    assert values['parted lines'].startswith('line a1 parted at segment 3')
    assert get_parameter(probe, recorder, 'line.a1.parted') is True

    poses = series(node, '/buoy/pose')
    start = at(poses, part.t).pose.position
    start = np.array([start.x, start.y, start.z])
    moved = at(poses, part.t + 1.0).pose.position
    moved = np.array([moved.x, moved.y, moved.z]) - start
    later = at(poses, part.t + 3.0).pose.position
    later = np.array([later.x, later.y, later.z]) - start
    # Away from a1's anchor, along -x: a2 and a3 are mirror images in y = 0.
    away = (A1_ANCHOR - start)[:2] / np.linalg.norm((A1_ANCHOR - start)[:2])
    assert np.dot(later[:2], away) < 0.0 and later[0] < 0.0, later
    assert abs(later[1]) <= 1e-3 * abs(later[0]), later    # y: rounding (1e-16 m offline)
    # 1 s after the break: -1/2 a t^2 with a1's x pull at the break gone.
    pull = at(series(node, '/lines/a1/fairlead_force'), part.t).wrench.force.x
    expected = -0.5 * pull / BUOY_MASS * 1.0 ** 2
    assert moved[0] == pytest.approx(expected, rel=DRIFT_TOLERANCE), (moved, expected)
    for line in ('a2', 'a3'):
        series_of_line = tensions(node, line)
        rest = max(values.max() for t, values in series_of_line if t <= part.t)
        peak = max(values.max() for t, values in series_of_line if t > part.t)
        assert peak >= SHARE * rest, (line, rest, peak)


def test_a_line_parts_at_its_breaking_load(node):
    """
    A wrench pulls a1 past its breaking load: the node parts it, and says so by itself.

    The part event's tension is at least the breaking load, no intact a1 was published
    above it (the node checks every tick), /diagnostics gives the cause, and
    ``line.a1.parted`` turns true without anyone setting it (the node mirrors the break).
    """
    from geometry_msgs.msg import WrenchStamped

    probe, recorder = node.probe, node.recorder
    run_until(node, node.reset + 0.2)
    rest = max(values.max() for t, values in tensions(node, 'a1'))
    assert rest < BREAKING_LOAD
    assert get_parameter(probe, recorder, 'line.a1.parted') is False
    message = WrenchStamped()
    message.header.frame_id = 'world'
    message.wrench.force.x = -PULL
    node.wrench.publish(message)
    part = wait_part(node, 'a1')
    assert (part.line, part.kind) == ('a1', 'part')
    assert part.tension >= BREAKING_LOAD
    a1 = tensions(node, 'a1')
    assert all(values.max() < BREAKING_LOAD for t, values in a1 if t < part.t - 1e-9)
    # Checked on the 0.02 s grid and at each tick's end (simulation/failures.py): the break
    # is at one of those times (a tick's message may be lost on a loaded machine: it
    # missed the one at the break once, so the time is not looked up among those received).
    grid = part.t / failures.BREAK_CHECK_PERIOD
    assert (abs(grid - round(grid)) <= 1e-6
            or min(abs(t - part.t) for t, _ in a1) <= 1e-9), part
    published = [values for t, values in a1 if t >= part.t - 1e-9]
    assert published and all(values[part.segment] == 0.0 for values in published)
    recorder.wait(lambda: get_parameter(probe, recorder, 'line.a1.parted') is True, WAIT,
                  node.process, 'line.a1.parted true by itself')
    status, values = simulation_status(node, part.t)
    assert f'line a1 parted at segment {part.segment}' in status.message
    assert 'tension)' in status.message, status.message
    run_until(node, part.t + 0.1)
    after = [values for t, values in tensions(node, 'a1') if t > part.t + 1e-9]
    assert after and all(values[part.segment] == 0.0 for values in after)


def test_only_reset_rigs_a_parted_line_again(node):
    """
    ``parted`` false for a parted line is refused naming it; ``~/reset`` re-rigs it.

    A second ``parted`` true changes nothing; after the reset a1's tensions are those of
    the initial state again (the reset before the test published them), the parameter
    reads false, and /diagnostics no longer warns of it.
    """
    from diagnostic_msgs.msg import DiagnosticStatus
    from std_srvs.srv import Trigger

    probe, recorder = node.probe, node.recorder
    initial = at(tensions(node, 'a1'), node.reset)
    assert np.all(initial > 0.0)
    for name, text in (('line.a1.failure.segment', '5'), ('line.a1.parted', 'true')):
        result = ros2_param_set(probe, recorder, name, text)
        assert result.successful, (name, result.reason)
    part = wait_part(node, 'a1')
    assert part.segment == 5
    refused = ros2_param_set(probe, recorder, 'line.a1.parted', 'false')
    assert not refused.successful
    assert refused.reason.startswith('line.a1.parted: line a1 has parted'), refused.reason
    assert '~/reset' in refused.reason
    assert get_parameter(probe, recorder, 'line.a1.parted') is True
    again = ros2_param_set(probe, recorder, 'line.a1.parted', 'true')
    assert again.successful, again.reason
    run_until(node, last_stamp(node) + 0.5)
    assert len([e for e in received_events(since(node, '/mooring_events'))
                if e.kind == 'part']) == 1

    response = call(probe, Trigger, f'{NODE}/reset', Trigger.Request(), recorder=recorder)
    assert response.success, response.message
    reset = float(re.search(r't = ([0-9.]+) s', response.message).group(1))
    recorder.wait(lambda: get_parameter(probe, recorder, 'line.a1.parted') is False, WAIT,
                  node.process, 'line.a1.parted false after the reset')
    run_until(node, reset + 0.2)
    a1 = tensions(node, 'a1')
    # The reset's state is the initial state: the same doubles as after the first reset.
    np.testing.assert_array_equal(at(a1, reset), initial)
    assert all(np.all(values > 0.0) for t, values in a1 if t > reset + 1e-9)
    status, values = simulation_status(node, reset)
    # No WARN about a parted line; the level itself may be WARN for another reason on a
    # loaded machine ('falling behind real time': overruns), which is not this test's.
    assert status.level != DiagnosticStatus.ERROR, status
    assert 'parted' not in status.message and values['parted lines'] == 'none', status


BAD_INPUTS = (
    # (parameter, value, words of the refusal)
    ('line.a1.failure.segment', 11, 'line.a1.failure.segment'),    # a1's are 0 to 10
    ('line.a1.failure.segment', -1, 'line.a1.failure.segment'),
    ('line.a1.failure.time', math.nan, 'line.a1.failure.time: must be finite'),
    ('line.a1.on_break', 'snap', 'line.a1.on_break'),
    ('line.a9.parted', True, 'line.a9.parted'),                     # no line a9
)


def test_bad_failure_parameters_are_refused_naming_them(node):
    """A segment out of range, a time not finite, an unknown on_break or line: refused."""
    probe, recorder = node.probe, node.recorder
    segment = get_parameter(probe, recorder, 'line.a1.failure.segment')
    for name, value, words in BAD_INPUTS:
        (result,) = set_parameters(probe, NODE, {name: value}, recorder)
        assert not result.successful, (name, value)
        assert words in result.reason, (name, value, result.reason)
    run_until(node, last_stamp(node) + 0.2)
    assert not [e for e in received_events(since(node, '/mooring_events')) if e.kind == 'part']
    assert get_parameter(probe, recorder, 'line.a1.on_break') == 'part'
    assert get_parameter(probe, recorder, 'line.a1.failure.time') == -1.0
    assert get_parameter(probe, recorder, 'line.a1.failure.segment') == segment
    assert not get_parameter(probe, recorder, 'line.a1.parted')
    assert node.process.running()
