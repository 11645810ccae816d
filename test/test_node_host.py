"""
The host-driven buoy in the node: ``buoy.motion`` and ``buoy/prescribed_odom``.

One node for the module: §10.1 (one line), four masses, at static equilibrium, in real
time (50 ticks a second), ``buoy.prescribed.timeout`` 0.5 s, stamps in simulated time
(``publish_clock``, for the co-simulated host).  Each test starts with
``buoy.motion`` free and ``~/reset`` (the static state).  The probe plays the host:
it publishes odometry samples at about 50 Hz; in the hardware-in-the-loop test a
separate process does (test/host_buoy.py).
"""
import json
import math
from pathlib import Path
import subprocess
import sys

import numpy as np
import pytest

from buoy_mooring_ros.testing import all_finite
from buoy_mooring_ros.testing import call
from buoy_mooring_ros.testing import clean_env
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import set_parameters
from buoy_mooring_ros.testing import stamp_seconds
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import wait_matched

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

CONFIG = Path(__file__).resolve().parents[1] / 'config'
ROS_ARGS = ['-p', 'line.a1.masses:=4', '-p', 'initial_state:=equilibrium',
            '-p', 'buoy.prescribed.timeout:=0.5', '-p', 'publish_clock:=true']
WAIT = 60.0     # s, wall: longest wait for a condition of simulated time
TICK = 0.02     # s: a tick of the node at its 50 Hz (wall and simulated time alike)
STATIC = np.array([-1000.0, 0.0, -9245.709])
"""N: the static mooring force of §10.1, -(H + net buoyancy) (test_paper_10_1.py)."""


@pytest.fixture(scope='module')
def session():
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry

    with ros_context() as probe, running_node(CONFIG / 'paper_10_1_catenary.yaml',
                                              *ROS_ARGS) as process:
        recorder = Recorder(probe, {'/buoy/mooring_wrench': WrenchStamped,
                                    '/buoy/odom': Odometry})
        recorder.wait_count('/buoy/odom', 1, START_TIMEOUT, process)
        host = probe.create_publisher(Odometry, '/buoy/prescribed_odom', 10)
        wait_matched(probe, host, recorder=recorder)
        yield process, probe, recorder, host
        recorder.close()


@pytest.fixture
def node(session):
    """Free buoy, reset; yield the session once a state after the reset has arrived."""
    from std_srvs.srv import Trigger

    process, probe, recorder, host = session
    results = set_parameters(probe, '/buoy_mooring', {'buoy.motion': 'free'},
                             recorder=recorder)
    assert results[0].successful, results[0].reason
    response = call(probe, Trigger, '/buoy_mooring/reset', Trigger.Request(),
                    recorder=recorder)
    assert response.success, response.message
    recorder.spin(0.3)
    recorder.clear()
    recorder.wait_count('/buoy/odom', 1, WAIT, process)
    return session


def forces(recorder) -> np.ndarray:
    return np.array([[m.wrench.force.x, m.wrench.force.y, m.wrench.force.z]
                     for m in recorder.messages['/buoy/mooring_wrench']])


def positions(recorder) -> np.ndarray:
    return np.array([[m.pose.pose.position.x, m.pose.pose.position.y,
                      m.pose.pose.position.z] for m in recorder.messages['/buoy/odom']])


def sample(position, frame='world', child='buoy', quaternion=(0.0, 0.0, 0.0, 1.0),
           linear=(0.0, 0.0, 0.0)):
    """Return a host sample: G at ``position`` (m), twist ``linear`` (m/s, buoy frame)."""
    from nav_msgs.msg import Odometry

    message = Odometry()
    message.header.frame_id, message.child_frame_id = frame, child
    p, q = message.pose.pose.position, message.pose.pose.orientation
    p.x, p.y, p.z = (float(v) for v in position)
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion)
    v = message.twist.twist.linear
    v.x, v.y, v.z = (float(c) for c in linear)
    return message


def stream(session, position, seconds: float, **fields) -> None:
    """Publish the same sample at about 50 Hz for ``seconds`` (s, wall)."""
    process, probe, recorder, host = session
    for _ in range(int(seconds / TICK)):
        host.publish(sample(position, **fields))
        recorder.spin(TICK)


def test_held_host_buoy_gives_the_static_wrench_without_a_jump(node):
    """
    Hand-over to prescribed at rest, samples at the equilibrium pose: the wrench is static.

    The same system (test_prescribed.py): the wrench before, at and after the hand-over
    is the static force to 0.01 N (the static solve's residual is 1e-6 of the loads), and
    its largest change between two ticks is below that.
    """
    process, probe, recorder, host = node
    rest = positions(recorder)[-1]
    results = set_parameters(probe, '/buoy_mooring', {'buoy.motion': 'prescribed'},
                             recorder=recorder)
    assert results[0].successful, results[0].reason
    stream(node, rest, 1.0)
    series = forces(recorder)
    assert len(series) > 25
    np.testing.assert_allclose(series, np.broadcast_to(STATIC, series.shape), atol=0.01)
    assert np.abs(np.diff(series, axis=0)).max() < 0.01
    np.testing.assert_allclose(positions(recorder)[-1], rest, atol=1e-9)


def test_host_moves_the_buoy_and_hands_it_back(node):
    """
    The host moves G by 0.3 m in x: the buoy follows, the wrench follows; then free.

    A jump of the samples is followed at no more than buoy.prescribed.max_speed (2 m/s:
    0.04 m a tick, 1e-6 m for rounding); the horizontal pull grows (the line leans
    more); the hand-over back to free keeps the state: the wrench changes across it by
    no more per tick than it does at most per tick after it (a wrench the probe missed,
    starved of the CPU, makes a change span more than one tick: each is divided by the
    ticks between the stamps).
    """
    process, probe, recorder, host = node
    rest = positions(recorder)[-1]
    set_parameters(probe, '/buoy_mooring', {'buoy.motion': 'prescribed'}, recorder=recorder)
    target = rest + np.array([0.3, 0.0, 0.0])
    stream(node, target, 1.5)
    moved = positions(recorder)
    assert np.abs(moved[-1] - target).max() < 1e-3
    assert np.linalg.norm(np.diff(moved, axis=0), axis=1).max() <= 2.0 * TICK + 1e-6
    pulled = forces(recorder)[-1]
    pulled_at = stamp_seconds(recorder.messages['/buoy/mooring_wrench'][-1].header)
    assert pulled[0] < STATIC[0] - 10.0
    recorder.clear()
    set_parameters(probe, '/buoy_mooring', {'buoy.motion': 'free'}, recorder=recorder)
    recorder.wait_count('/buoy/mooring_wrench', 20, WAIT, process)
    series = forces(recorder)
    stamps = [stamp_seconds(m.header) for m in recorder.messages['/buoy/mooring_wrench']]
    ticks = np.round(np.diff([pulled_at] + stamps) / TICK)
    assert ticks.min() >= 1
    per_tick = np.abs(np.diff(series, axis=0)).max(axis=1) / ticks[1:]
    # The buoy, released off its equilibrium, starts to move: the wrench changes smoothly
    # from the held value (no larger change per tick than the largest later one).
    assert np.abs(series[0] - pulled).max() / ticks[0] <= per_tick.max() + 1e-6
    assert all(all_finite(m) for m in recorder.messages['/buoy/mooring_wrench'])


def test_bad_samples_are_refused_and_silence_warns(node):
    """
    Bad samples are refused naming the topic, a free buoy's ignored, a silence warned.

    NaN, inf, a wrong frame_id or child_frame_id, a quaternion of norm 2 are rejected; a
    free buoy ignores samples with a warning; no sample for the timeout warns once.
    """
    process, probe, recorder, host = node
    rest = positions(recorder)[-1]
    process_output = process.output
    stream(node, rest, 0.1)
    recorder.wait(lambda: 'buoy.motion is free' in process_output(), WAIT, process,
                  'the free buoy warning')
    set_parameters(probe, '/buoy_mooring', {'buoy.motion': 'prescribed'}, recorder=recorder)
    for bad in ({'position': [math.nan, 0.0, 0.0]},
                {'position': rest, 'linear': [math.inf, 0.0, 0.0]},
                {'position': rest, 'frame': 'map'},
                {'position': rest, 'child': 'base_link'},
                {'position': rest, 'quaternion': [0.0, 0.0, 0.0, 2.0]}):
        host.publish(sample(**bad))
    for text in ('pose.position must be finite', 'twist.linear must be finite',
                 'unknown frame_id "map"', 'unknown child_frame_id "base_link"',
                 'unit quaternion'):
        recorder.wait(lambda: text in process_output(), WAIT, process, text)
    assert '/buoy/prescribed_odom' in process_output()
    recorder.clear()
    silent = process_output().count('no sample for')     # earlier tests' silences
    recorder.wait(lambda: process_output().count('no sample for') > silent, WAIT, process,
                  'the timeout warning')
    recorder.spin(1.0)      # two timeouts more: still one warning
    assert process_output().count('no sample for') == silent + 1
    held = positions(recorder)
    assert len(held) > 10
    np.testing.assert_allclose(held, np.broadcast_to(rest, held.shape), atol=1e-9)
    assert all(all_finite(m) for m in recorder.messages['/buoy/mooring_wrench'])


HOST = Path(__file__).resolve().parent / 'host_buoy.py'


def test_a_host_process_settles_where_the_free_buoy_rests(node):
    """
    Hardware in the loop: a separate host integrates a buoy under the node's wrench.

    test/host_buoy.py (own process, clean environment) moves a rigid body of 1000 kg
    with the §10.1 buoy's net buoyancy and H = 1000 N, linear damping c, on the node's
    clock (each wrench held until the next stamp, one tick of lag), from 0.2 m beside and
    0.1 m below the free equilibrium.  It must settle where the node's free buoy rests
    (the static pose, the same loads).  The mooring's surge stiffness is k = 300 N/m (the
    quasi-static curve of test_prescribed.py: H grows by 300 N over 1 m), so c = 2
    sqrt(k m) = 1100 N s/m damps surge critically with time constant sqrt(m / k) = 1.8 s
    (heave, stiffer, is underdamped and decays as exp(-c t / 2 m)): after 20 s of
    simulated time the start offset has decayed to (1 + t / tau) exp(-t / tau) 0.2 m =
    5e-5 m.  The lag of one tick (0.02 s, 1 % of tau) changes the decay rate, not the
    rest pose; 5 mm is 2.5 % of the start offset: the host has come to the free buoy's
    rest, not to another pose.
    """
    process, probe, recorder, host = node
    rest = positions(recorder)[-1]
    set_parameters(probe, '/buoy_mooring', {'buoy.motion': 'prescribed'}, recorder=recorder)
    lift = 9245.709        # N: (rho_f V_0 - M_0) g of §10.1 (test_paper_10_1.py)
    start = rest + np.array([0.2, 0.0, -0.1])
    command = [sys.executable, str(HOST), '--start', *map(str, start), '--lift', str(lift),
               '--force', '1000.0', '0.0', '0.0', '--damping', '1100.0', '--duration', '20.0']
    host_process = subprocess.Popen(command, env=clean_env(), stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, text=True)
    try:
        while host_process.poll() is None:
            recorder.spin(0.5)
        output = host_process.stdout.read()
    finally:
        if host_process.poll() is None:
            host_process.kill()
    assert host_process.returncode == 0, output
    result = json.loads(output.strip().splitlines()[-1])
    assert result['wrenches'] > 500, result
    np.testing.assert_allclose(result['position'], rest, atol=5e-3)
    np.testing.assert_allclose(positions(recorder)[-1], result['position'], atol=0.05)
