"""
Winches in the node: ``lines/<line>/length_target`` in, ``lines/<line>/length`` out.

One node for the module: §10.1 (one line), four masses, at static equilibrium, in real
time (50 ticks a second: the probe sees every tick), winch speed 0.5 m/s and a longest
length of 14.5 m.  Each test starts with ``~/reset`` (the winch back to 13 m).
"""
import math
from pathlib import Path

import pytest

from buoy_mooring_ros.testing import all_finite
from buoy_mooring_ros.testing import call
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import set_parameters
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import wait_matched

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

CONFIG = Path(__file__).resolve().parents[1] / 'config'
ROS_ARGS = ['-p', 'line.a1.masses:=4', '-p', 'initial_state:=equilibrium',
            '-p', 'line.a1.winch_speed:=0.5', '-p', 'line.a1.winch_max_length:=14.5']
SPEED, TICK = 0.5, 1.0 / 50.0        # m/s; s of simulated time per tick at r = 1
WAIT = 60.0  # s, wall: longest wait for a condition of simulated time


@pytest.fixture(scope='module')
def session():
    from std_msgs.msg import Float64
    from std_msgs.msg import Float64MultiArray

    with ros_context() as probe, running_node(CONFIG / 'paper_10_1_catenary.yaml',
                                              *ROS_ARGS) as process:
        recorder = Recorder(probe, {'/lines/a1/length': Float64,
                                    '/lines/a1/tensions': Float64MultiArray})
        recorder.wait_count('/lines/a1/length', 1, START_TIMEOUT, process)
        target = probe.create_publisher(Float64, '/lines/a1/length_target', 10)
        wait_matched(probe, target, recorder=recorder)
        yield process, probe, recorder, target
        recorder.close()


@pytest.fixture
def node(session):
    """Reset the shared node; yield it once a length after the reset has arrived."""
    from std_srvs.srv import Trigger

    process, probe, recorder, target = session
    response = call(probe, Trigger, '/buoy_mooring/reset', Trigger.Request(),
                    recorder=recorder)
    assert response.success, response.message
    recorder.spin(0.2)
    recorder.clear()
    recorder.wait_count('/lines/a1/length', 1, WAIT, process)
    return session


def lengths(recorder):
    return [m.data for m in recorder.messages['/lines/a1/length']]


def send(session, value):
    from std_msgs.msg import Float64

    process, probe, recorder, target = session
    target.publish(Float64(data=float(value)))


def test_length_reaches_the_target_at_the_winch_speed(node):
    """
    A target of 14 m is reached at the winch speed and held.

    The published length goes from 13 m to 14 m, never faster than the winch speed
    (0.5 m/s x 0.02 s = 0.01 m a tick; 1e-9 m for rounding), and stays there; the
    tensions stay finite.
    """
    process, probe, recorder, target = node
    assert lengths(recorder)[-1] == pytest.approx(13.0, abs=1e-12)
    send(node, 14.0)
    recorder.wait(lambda: lengths(recorder)[-1] == pytest.approx(14.0, abs=1e-9), WAIT,
                  process, 'length 14 m')
    recorder.spin(0.5)
    series = lengths(recorder)
    steps = [b - a for a, b in zip(series, series[1:])]
    assert min(steps) >= -1e-12
    assert max(steps) <= SPEED * TICK + 1e-9
    assert sum(1 for s in steps if s > 0.0) >= (14.0 - 13.0) / (SPEED * TICK) - 1
    assert series[-1] == pytest.approx(14.0, abs=1e-9)
    assert all(all_finite(m) for m in recorder.messages['/lines/a1/tensions'])


def test_bad_targets_are_refused_or_clamped_with_a_warning(node):
    """Non-finite targets are rejected naming the topic; 100 m is clamped to 14.5 m."""
    process, probe, recorder, target = node
    for bad in (math.nan, math.inf):
        send(node, bad)
    recorder.wait(lambda: 'length target must be finite' in process.output(), WAIT, process,
                  'a rejection warning')
    assert '/lines/a1/length_target' in process.output()
    recorder.spin(0.3)
    assert all(value == pytest.approx(13.0, abs=1e-12) for value in lengths(recorder))
    send(node, 100.0)
    recorder.wait(lambda: lengths(recorder)[-1] == pytest.approx(14.5, abs=1e-9), WAIT,
                  process, 'length clamped at 14.5 m')
    assert 'outside the winch limits' in process.output()
    assert all(math.isfinite(value) and value <= 14.5 + 1e-9 for value in lengths(recorder))


def test_winch_target_parameter_at_run_time(node):
    """line.a1.winch_target is a run-time parameter: 13.5 m is reached; 20 m is refused."""
    process, probe, recorder, target = node
    results = set_parameters(probe, '/buoy_mooring', {'line.a1.winch_target': 20.0},
                             recorder=recorder)
    assert not results[0].successful and 'winch_target' in results[0].reason
    results = set_parameters(probe, '/buoy_mooring', {'line.a1.winch_target': 13.5},
                             recorder=recorder)
    assert results[0].successful, results[0].reason
    recorder.wait(lambda: lengths(recorder)[-1] == pytest.approx(13.5, abs=1e-9), WAIT,
                  process, 'length 13.5 m')
    set_parameters(probe, '/buoy_mooring', {'line.a1.winch_target': -1.0}, recorder=recorder)
