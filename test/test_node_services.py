"""
Services of the node (``~/pause``, ``~/reset``, ``~/settle``) and two nodes side by side.

The services share one node: §10.1 from the paper's start (the buoy rises from 13 m as
the line stretches), four masses, as fast as possible, with ``/clock``; a vessel's
``~/settle`` (config/chain_catenary_vessel.yaml) has a node of its own, in a namespace.
"""
import json
from pathlib import Path
import re
import subprocess
import time

import numpy as np
import pytest

from buoy_mooring_ros.testing import call
from buoy_mooring_ros.testing import offline_command
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import stamp_seconds
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import write_params

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

CONFIG = Path(__file__).resolve().parents[1] / 'config'
BASE = 'paper_10_1_catenary.yaml'
OVERRIDES = {'line.a1.masses': 4, 'real_time_factor': 0.0}
ROS_ARGS = ['-p', 'line.a1.masses:=4', '-p', 'real_time_factor:=0.0', '-p',
            'publish_clock:=true']
WAIT = 60.0  # s
QUIET = 0.5
"""s (wall) without a new pose after which the poses sent before a pause are taken to have
arrived: a running node publishes one every tick, many a second, so one that went on
while paused would never be quiet this long; the subscription's depth of 10 bounds what
can be in flight."""
QUIET_TIMEOUT = 10.0
"""s (wall) within which /buoy/pose must go quiet after a pause."""


def topic_types():
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Odometry
    from visualization_msgs.msg import MarkerArray

    return {'/buoy/pose': PoseStamped, '/buoy/odom': Odometry,
            '/diagnostics': DiagnosticArray, '/markers': MarkerArray}


@pytest.fixture(scope='module')
def node():
    with ros_context() as probe, running_node(CONFIG / BASE, *ROS_ARGS) as process:
        recorder = Recorder(probe, topic_types())
        recorder.wait_count('/buoy/pose', 1, START_TIMEOUT, process)
        yield process, probe, recorder
        recorder.close()


def position(message):
    p = message.pose.position
    return np.array([p.x, p.y, p.z])


def latest_stamp(recorder, topic='/buoy/pose'):
    return stamp_seconds(recorder.messages[topic][-1].header)


def service(node, kind, name, request):
    process, probe, recorder = node
    response = call(probe, kind, f'/buoy_mooring/{name}', request, recorder=recorder)
    assert process.running(), process.output()
    return response


def test_pause_stops_simulated_time_and_resume_goes_on(node):
    from std_srvs.srv import SetBool

    process, probe, recorder = node
    response = service(node, SetBool, 'pause', SetBool.Request(data=True))
    assert response.success and response.message.startswith('paused'), response.message
    recorder.wait_quiet('/buoy/pose', QUIET, QUIET_TIMEOUT, process)   # sent before the pause
    held = latest_stamp(recorder)
    paused_at = float(re.search(r't = ([0-9.]+) s', response.message).group(1))
    # none from after it (the message rounds t to the millisecond)
    assert held <= paused_at + 5e-4 + 1e-9, (held, response.message)
    recorder.spin(1.5)
    assert latest_stamp(recorder) == held, 'simulated time went on while paused'
    # /diagnostics says so (at 1 Hz; a loaded machine may hold a message for a while).
    recorder.wait(lambda: any({v.key: v.value for v in m.status[0].values}['state'] == 'paused'
                              for m in recorder.messages['/diagnostics'][-3:]), WAIT, process,
                  'a /diagnostics message saying paused')
    response = service(node, SetBool, 'pause', SetBool.Request(data=False))
    assert response.success and response.message.startswith('running'), response.message
    recorder.wait(lambda: latest_stamp(recorder) > held + 1.0, WAIT, process,
                  'simulated time after resume')


def test_reset_goes_back_to_the_initial_state_and_time_goes_on(node):
    from std_srvs.srv import SetBool
    from std_srvs.srv import Trigger
    from visualization_msgs.msg import Marker

    process, probe, recorder = node
    start = latest_stamp(recorder)
    recorder.wait(lambda: position(recorder.messages['/buoy/pose'][-1])[2] > 14.0, WAIT,
                  process, 'the buoy rising above 14 m')
    # Paused, so that the state published at the reset is not pushed out of the
    # subscriber's queue (depth 10) by the states that follow at real_time_factor 0.
    assert service(node, SetBool, 'pause', SetBool.Request(data=True)).success
    time.sleep(0.5)
    before = len(recorder.messages['/buoy/pose'])
    response = service(node, Trigger, 'reset', Trigger.Request())
    assert response.success, response.message
    # The reset's state may already have come in while the service call was spinning.
    recorder.wait(lambda: any(np.array_equal(position(m), [0.0, 0.0, 13.0])
                              for m in recorder.messages['/buoy/pose'][before:]), WAIT,
                  process, 'the state at the reset')
    assert service(node, SetBool, 'pause', SetBool.Request(data=False)).success
    recorder.wait_count('/buoy/pose', 1, WAIT, process)
    after = recorder.messages['/buoy/pose'][before:]
    # The state at the reset is published at once: the buoy back at 13 m, at rest.
    initial = [k for k, m in enumerate(after)
               if np.array_equal(position(m), [0.0, 0.0, 13.0])]
    assert initial, f'no pose at the initial position after reset: {position(after[0])}'
    stamps = [stamp_seconds(m.header) for m in after[initial[0]:]]
    assert stamps[0] >= start and stamps == sorted(stamps), 'stamps ran backwards after reset'
    # RViz is told to drop what it shows: DELETEALL, then the fixed markers again.
    recorder.wait(lambda: any(marker.action == Marker.DELETEALL
                              for message in recorder.messages['/markers']
                              for marker in message.markers), 10.0, process, 'DELETEALL')


def test_settle_jumps_to_the_static_equilibrium_under_the_present_loads(node):
    from buoy_mooring_ros.interface import parameter_files
    from buoy_mooring_ros.model import assembly
    from buoy_mooring_ros.model import equilibrium
    from buoy_mooring_ros.model import outputs
    from std_srvs.srv import Trigger

    process, probe, recorder = node
    recorder.wait_count('/buoy/pose', 10, WAIT, process)
    response = service(node, Trigger, 'settle', Trigger.Request())
    assert response.success, response.message
    settled = float(re.search(r't = ([0-9.]+) s', response.message).group(1))
    recorder.clear()
    recorder.wait_count('/buoy/odom', 20, WAIT, process)
    # Odometry of before the jump may still be on the way: keep the ticks after it.
    after = [m for m in recorder.messages['/buoy/odom']
             if stamp_seconds(m.header) > settled + 1e-6]
    model = assembly.MooringModel(parameter_files.load_system(CONFIG / BASE, overrides=OVERRIDES))
    expected = outputs.snapshot(model, 0.0, equilibrium.solve(model).state).position
    first, last = after[0], after[-1]
    for odom in (first, last):
        np.testing.assert_allclose(position(odom.pose), expected, atol=1e-4)
    twist = first.twist.twist.linear
    np.testing.assert_allclose([twist.x, twist.y, twist.z], 0.0, atol=1e-6)


VESSEL = 'chain_catenary_vessel.yaml'
VESSEL_HELD = {'waves.components': [], 'buoy.prescribed.amplitude': [0.0, 0.0, 0.0]}
"""The vessel held at its start pose in calm water: the node's settle and the offline
static solve then solve the same lines (the mooring force of the settle message is
evaluated in the present sea, the static solve's loads are without waves)."""


def test_settle_of_a_vessel_reports_the_offline_equilibrium_s_mooring_force(tmp_path):
    """
    ``~/settle`` with a prescribed buoy solves the lines alone and reports their force.

    The force in the message is the offline ``equilibrium`` command's ``mooring.force``
    on the same file.  Tolerances: the message prints 6 significant digits (rounding at
    most 5e-6 of the value), and either solve is accepted with a largest force residual
    up to 1e-6 of the force scale (``equilibrium.solve``; 4.1 N of a 4.09e6 N scale, the
    lines' net weight, here); the forces are 1.66e6 N down and 1.9e3 N towards c1 (the
    current's drag).
    """
    from buoy_mooring_ros.interface import parameter_files
    from buoy_mooring_ros.model import equilibrium
    from buoy_mooring_ros.model.assembly import MooringModel
    from geometry_msgs.msg import PoseStamped
    from std_srvs.srv import Trigger

    params = write_params(tmp_path, CONFIG / VESSEL, VESSEL_HELD)
    offline = subprocess.run(offline_command() + ['equilibrium', str(params)],
                             capture_output=True, text=True, timeout=120)
    assert offline.returncode == 0, offline.stderr
    expected = json.loads(offline.stdout)['mooring']['force']
    with ros_context() as probe, running_node(params, '-r', '__ns:=/vessel') as process:
        recorder = Recorder(probe, {'/vessel/buoy/pose': PoseStamped})
        try:
            recorder.wait_count('/vessel/buoy/pose', 5, START_TIMEOUT, process)
            response = call(probe, Trigger, '/vessel/buoy_mooring/settle', Trigger.Request(),
                            recorder=recorder)
            assert process.running(), process.output()
        finally:
            recorder.close()
    assert response.success, response.message
    found = re.search(r'buoy at \[([^]]+)\] m, mooring force \[([^]]+)\] N, largest force '
                      r'residual (\S+) N', response.message)
    assert found, response.message
    pose, force = ([float(v) for v in group.split(',')] for group in found.groups()[:2])
    scale = equilibrium._force_scale(MooringModel(parameter_files.load_system(params)))
    assert float(found.group(3)) <= 1e-6 * scale, response.message
    np.testing.assert_allclose(pose, [0.0, 0.0, 50.0], atol=5e-5)   # held: 4 decimals
    np.testing.assert_allclose(force, expected, rtol=5e-6, atol=1e-6 * scale)
    assert force[2] < -1.6e6 and force[0] > 0.0, force


def test_settle_that_cannot_converge_is_reported_and_the_node_goes_on(node):
    from diagnostic_msgs.msg import DiagnosticStatus
    from geometry_msgs.msg import WrenchStamped
    from std_srvs.srv import Trigger

    process, probe, recorder = node
    publisher = probe.create_publisher(WrenchStamped, '/buoy/wrench', 10)
    try:
        recorder.wait(lambda: publisher.get_subscription_count() > 0, 10.0, process,
                      'wrench subscriber')
        recorder.spin(1.0)   # until the subscriber has matched the publisher too
        # Down, within the wrench topic's load limit (1.35e5 N here), more than the net
        # buoyancy: the buoy leaves the water column through the seabed (ERROR) and no
        # static equilibrium exists (a 1e300 N wrench, used before, is now refused).
        message = WrenchStamped()
        message.header.frame_id = 'world'
        message.wrench.force.z = -18000.0
        publisher.publish(message)
        diagnostics = recorder.messages['/diagnostics']
        recorder.wait(lambda: diagnostics and diagnostics[-1].status[0].level
                      == DiagnosticStatus.ERROR, WAIT, process, 'ERROR on /diagnostics')
        response = service(node, Trigger, 'settle', Trigger.Request())
        assert not response.success and response.message.startswith('settle failed'), (
            response.message)
        response = service(node, Trigger, 'reset', Trigger.Request())
        assert response.success, response.message
        recorder.clear()
        recorder.wait_count('/buoy/pose', 5, WAIT, process)
    finally:
        probe.destroy_publisher(publisher)


def test_status_line_every_ten_seconds_gives_time_speed_and_tensions(node):
    process, probe, recorder = node
    pattern = re.compile(r'\] \[buoy_mooring\]: t = [0-9.]+ s, real-time factor [0-9.e+-]+ '
                         r'\(target 0\), tension at the buoy: a1 -?[0-9.]+ N')
    recorder.wait(lambda: pattern.search(process.output()), 15.0, process,
                  'the periodic status line')


def test_two_nodes_in_different_namespaces_do_not_interfere():
    from geometry_msgs.msg import PoseStamped
    from std_srvs.srv import SetBool

    common = ['-p', 'line.a1.masses:=4', '-p', 'real_time_factor:=0.0']
    with ros_context() as probe, \
            running_node(CONFIG / BASE, *common, '-r', '__ns:=/b1') as one, \
            running_node(CONFIG / BASE, *common, '-r', '__ns:=/b2', '-p',
                         'buoy.position:=[0.0, 0.0, 12.0]') as two:
        recorder = Recorder(probe, {'/b1/buoy/pose': PoseStamped,
                                    '/b2/buoy/pose': PoseStamped})
        try:
            recorder.wait_count('/b1/buoy/pose', 1, START_TIMEOUT, one)
            recorder.wait_count('/b2/buoy/pose', 1, START_TIMEOUT, two)
            response = call(probe, SetBool, '/b1/buoy_mooring/pause', SetBool.Request(data=True),
                            recorder=recorder)
            assert response.success
            recorder.wait_quiet('/b1/buoy/pose', QUIET, QUIET_TIMEOUT, one)
            held = latest_stamp(recorder, '/b1/buoy/pose')
            running = latest_stamp(recorder, '/b2/buoy/pose')
            recorder.spin(1.5)
            assert latest_stamp(recorder, '/b1/buoy/pose') == held
            assert latest_stamp(recorder, '/b2/buoy/pose') > running
            assert all(m.header.frame_id == 'world' for m in recorder.messages['/b2/buoy/pose'])
            # Each follows its own parameters: the buoys started at 13 m and 12 m.
            starts = {topic: position(received[0])[2]
                      for topic, received in recorder.messages.items()}
            assert starts['/b1/buoy/pose'] >= 13.0 and starts['/b2/buoy/pose'] >= 12.0
            names = set(probe.get_node_names_and_namespaces())
            assert {('buoy_mooring', '/b1'), ('buoy_mooring', '/b2')} <= names
        finally:
            recorder.close()
        assert one.stop() == 0 and two.stop() == 0
