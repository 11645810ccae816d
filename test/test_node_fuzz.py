"""
Fuzz of every input topic of the node, as its own process (issue 11).

One node on config/default.yaml at real-time factor 1 (three lines, 50 Hz).  After a
quiet baseline, two floods (reliable, then best-effort publishers): each input topic in
turn gets 1 s of messages at 1 kHz, drawn from bad ones (NaN, infinities, 1e300, the
loads and sea states of the issue's crashes, wrong array shapes, unknown frames) and
valid ones, twice round, about 24,000 messages in all.  Throughout, the services and the
parameter service are called once a second.  Asserted: the state topics keep their
baseline rate within 10 %, ``/diagnostics`` keeps about 1 Hz, every service answers
within 1 s, no output carries a non-finite number, the node never fails, a bad run-time
parameter is refused naming it, and SIGINT ends the node promptly with status 0.
The test takes about a minute of wall time after the node's start.
"""
import math
import os
import random
import time

import pytest

from buoy_mooring_ros.testing import all_finite
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import shipped_params
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import wait_matched

pytestmark = [pytest.mark.node, pytest.mark.wall_clock,
              pytest.mark.usefixtures('compiled_model')]

FLOOD_RATE = 1000.0
"""Hz: the issue's flood rate, per topic, during its slot."""
SLOT = 1.0
"""s: each input topic is flooded for this long in turn."""
ROUNDS = 2
"""Rounds over the topics per flood (two floods: reliable, best effort)."""
BASELINE = 8.0
"""s of quiet before the floods, to measure the rates that the floods must keep."""
RATE_MARGIN = 0.10
"""The issue's 10 %: a flood's mean state rate within 10 % of the quiet baseline.  Both
are counted over 8-12 s windows, so the edge effect (messages in flight, at most the
recorder's backlog of a few ticks) is below 1 %; the baseline is measured in the same run,
so that the load of other processes on the machine is common to both."""
SERVICE_DEADLINE = 1.0
"""s: the answer time that docs/interface.md promises for services and parameters."""
SERVICE_PERIOD = 1.0
"""s between two service calls during the floods."""
STOP_DEADLINE = 2.0
"""s from SIGINT to the exit: the issue asks for about 1 s.  The loop sees the stop within
one pass (loop.WORK_BUDGET, 0.1 s), then rclpy shuts down (about 0.3 s measured on main);
the rest is the scheduling delay of a loaded 2-core machine.  A blocked node (the issue:
SIGINT ignored for more than 10 s) is far beyond it."""
SEED = 11
MAX_LOAD = 2.0
"""Runnable processes per core (1-minute load average at the end of the floods) above which
the rates are not compared: with more than two per core the node's share of a core moves
by more than RATE_MARGIN from one phase to the next (measured here at loads 5-14 on 2
cores: flood rates from -1 % to -36 % with one code)."""
PUBLISH_RATE = 50.0
"""Hz: publish_rate of config/default.yaml."""

STATE_TOPICS = ('/buoy/pose', '/buoy/odom', '/buoy/mooring_wrench', '/lines/a1/tensions',
                '/lines/a2/nodes', '/lines/a3/fairlead_force')


def output_types():
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseArray
    from geometry_msgs.msg import PoseStamped
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from std_msgs.msg import Float64MultiArray

    return {'/buoy/pose': PoseStamped, '/buoy/odom': Odometry,
            '/buoy/mooring_wrench': WrenchStamped, '/lines/a1/tensions': Float64MultiArray,
            '/lines/a2/nodes': PoseArray, '/lines/a3/fairlead_force': WrenchStamped,
            '/diagnostics': DiagnosticArray}


BAD = [math.nan, math.inf, -math.inf, 1e300, -1e300]


def waves_variants():
    from std_msgs.msg import Float64MultiArray
    from std_msgs.msg import MultiArrayDimension

    def message(data, dims=((1, 4), (4, 4)), offset=0):
        m = Float64MultiArray(data=[float(v) for v in data])
        m.layout.data_offset = offset
        m.layout.dim = [MultiArrayDimension(label=f'd{i}', size=size, stride=stride)
                        for i, (size, stride) in enumerate(dims)]
        return m

    out = [message([v, 6.0, 0.0, 0.0]) for v in BAD]
    out += [message([0.3, v, 0.0, 0.0]) for v in BAD + [0.0, -6.0, 1e9]]
    out += [message([0.3, 6.0, v, v]) for v in BAD]
    out += [message([1e300, 6.0, 0.0, 0.0]), message([50.0, 6.0, 0.0, 0.0]),
            message([0.3, 6.0, 0.0], ((1, 3), (3, 3))), message([0.3, 6.0, 0.0, 0.0], ()),
            message([0.3, 6.0, 0.0, 0.0], ((2, 8), (4, 4))),
            message([0.3, 6.0, 0.0, 0.0], ((1, 4), (2, 2), (2, 1))),
            message([0.3, 6.0, 0.0, 0.0], offset=3), message([], ((0, 0), (4, 4)))]
    valid = [message([0.3, 6.0, 0.0, 0.0]), message([0.4, 6.0, 0.2, 0.0])]
    return out, valid


def stamped(kind, field, frame, values):
    m = kind()
    m.header.frame_id = frame
    target = getattr(m, field)
    target.x, target.y, target.z = (float(v) for v in values)
    return m


def current_variants():
    from geometry_msgs.msg import Vector3Stamped

    out = [stamped(Vector3Stamped, 'vector', 'world', (v, 0.0, 0.0)) for v in BAD]
    out += [stamped(Vector3Stamped, 'vector', 'world', (0.0, 0.0, 1e6)),
            stamped(Vector3Stamped, 'vector', 'buoy', (0.1, 0.0, 0.0)),
            stamped(Vector3Stamped, 'vector', '', (0.1, 0.0, 0.0)),
            stamped(Vector3Stamped, 'vector', 'map', (0.1, 0.0, 0.0))]
    valid = [stamped(Vector3Stamped, 'vector', 'world', (0.0, 0.1, 0.0)),
             stamped(Vector3Stamped, 'vector', 'world', (0.05, 0.1, 0.0))]
    return out, valid


def wrench(frame, force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0)):
    from geometry_msgs.msg import WrenchStamped

    m = WrenchStamped()
    m.header.frame_id = frame
    f, t = m.wrench.force, m.wrench.torque
    f.x, f.y, f.z = map(float, force)
    t.x, t.y, t.z = map(float, torque)
    return m


def wrench_variants():
    out = [wrench('world', (v, 0.0, 0.0)) for v in BAD]
    out += [wrench('buoy', torque=(0.0, 0.0, v)) for v in BAD]
    out += [wrench('buoy', torque=(0.0, 0.0, 1e9)), wrench('world', (1e15, 0.0, 0.0)),
            wrench('world', (0.0, 1e9, 0.0)), wrench('map', (100.0, 0.0, 0.0)),
            wrench('', (100.0, 0.0, 0.0))]
    valid = [wrench('world', (100.0, 0.0, 0.0)), wrench('buoy', (0.0, 50.0, 0.0)),
             wrench('world')]
    return out, valid


def end_point_variants(anchor):
    from geometry_msgs.msg import PointStamped

    x, y, z = anchor
    out = [stamped(PointStamped, 'point', 'world', (v, y, z)) for v in BAD]
    out += [stamped(PointStamped, 'point', 'world', (x, y, v)) for v in BAD]
    out += [stamped(PointStamped, 'point', 'world', (x, y, -5.0)),
            stamped(PointStamped, 'point', 'world', (x, y, 100.0)),
            stamped(PointStamped, 'point', 'map', anchor),
            stamped(PointStamped, 'point', '', anchor)]
    valid = [stamped(PointStamped, 'point', 'world', anchor),
             stamped(PointStamped, 'point', 'world', (x + 0.2, y, z))]
    return out, valid


ANCHORS = {'a1': (12.0, 0.0, 0.0), 'a2': (-6.0, 10.392304845413264, 0.0),
           'a3': (-6.0, -10.392304845413264, 0.0)}


def fuzz_inputs():
    """Return {topic: (message type, bad messages, valid messages)}."""
    from geometry_msgs.msg import PointStamped
    from geometry_msgs.msg import Vector3Stamped
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import Float64MultiArray

    inputs = {'/waves': (Float64MultiArray, *waves_variants()),
              '/current': (Vector3Stamped, *current_variants()),
              '/buoy/wrench': (WrenchStamped, *wrench_variants())}
    for name, anchor in ANCHORS.items():
        inputs[f'/lines/{name}/end_point'] = (PointStamped, *end_point_variants(anchor))
    return inputs


class Services:
    """Clients of ``~/pause`` and the parameter service, timed while the recorder spins."""

    def __init__(self, probe):
        from rcl_interfaces.srv import SetParameters
        from std_srvs.srv import SetBool

        self.pause = probe.create_client(SetBool, '/buoy_mooring/pause')
        self.parameters = probe.create_client(SetParameters, '/buoy_mooring/set_parameters')
        for client in (self.pause, self.parameters):
            assert client.wait_for_service(timeout_sec=30.0), client.srv_name
        self.latencies = []
        self.refusals = []
        self._pending = None
        self._count = 0

    def poll(self, now):
        """Start a call when none is pending; take a finished one's answer."""
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter
        from std_srvs.srv import SetBool

        if self._pending is None:
            self._count += 1
            if self._count % 2:
                future = self.pause.call_async(SetBool.Request(data=False))
                kind = 'pause'
            else:
                request = SetParameters.Request(parameters=[
                    Parameter('external.force', value=[1e300, 0.0, 0.0]).to_parameter_msg()])
                future = self.parameters.call_async(request)
                kind = 'parameter'
            self._pending = (kind, future, now)
            return
        kind, future, started = self._pending
        if future.done():
            self.latencies.append((kind, now - started))
            response = future.result()
            if kind == 'pause':
                assert response.success, response.message
            else:
                self.refusals.append(response.results[0])
            self._pending = None

    @property
    def busy(self):
        return self._pending is not None


def run_phase(recorder, publishers, inputs, services, rounds, rng, slots):
    """
    Flood each topic in turn; return the number of messages sent and the duration.

    Appends (topic, seconds, poses received) of each slot to ``slots``.
    """
    sent = 0
    start = time.monotonic()
    next_call = start
    for _ in range(rounds):
        for topic, (_, bad, valid) in inputs.items():
            messages = [rng.choice(valid) if rng.random() < 0.3 else rng.choice(bad)
                        for _ in range(int(FLOOD_RATE * SLOT))]
            slot_start = time.monotonic()
            poses = len(recorder.messages['/buoy/pose'])
            k = 0
            while k < len(messages):
                now = time.monotonic()
                due = min(len(messages), int((now - slot_start) * FLOOD_RATE) + 1)
                while k < due:
                    publishers[topic].publish(messages[k])
                    k += 1
                    sent += 1
                # Take what arrives until the next message is due: a loop that polls
                # would keep one of the machine's two cores busy, away from the node.
                next_due = slot_start + k / FLOOD_RATE
                recorder.executor.spin_once(timeout_sec=max(0.0, next_due - time.monotonic()))
                if services.busy or now >= next_call:
                    services.poll(now)
                    if not services.busy:
                        next_call = now + SERVICE_PERIOD
            slots.append((topic, time.monotonic() - slot_start,
                          len(recorder.messages['/buoy/pose']) - poses))
    return sent, time.monotonic() - start


def counts(recorder):
    return {topic: len(received) for topic, received in recorder.messages.items()}


@pytest.fixture(scope='module')
def fuzzed():
    """Start the node, run the baseline and the two floods; return what was measured."""
    from rclpy.qos import QoSProfile
    from rclpy.qos import ReliabilityPolicy

    with ros_context() as probe, running_node(shipped_params(),
                                              '-p', 'real_time_factor:=1.0') as node:
        recorder = Recorder(probe, output_types(), qos=500)
        recorder.wait_count('/buoy/pose', 1, START_TIMEOUT, node)
        inputs = fuzz_inputs()
        best_effort = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
        publishers = {
            'reliable': {topic: probe.create_publisher(kind, topic, 10)
                         for topic, (kind, _, _) in inputs.items()},
            'best effort': {topic: probe.create_publisher(kind, topic, best_effort)
                            for topic, (kind, _, _) in inputs.items()}}
        for group in publishers.values():
            for publisher in group.values():
                wait_matched(probe, publisher, recorder=recorder)
        services = Services(probe)
        recorder.spin(2.0)      # past the start-up and the discovery traffic
        rng = random.Random(SEED)
        phases, slots = {}, []
        before = counts(recorder)
        start = time.monotonic()
        recorder.spin(BASELINE)
        phases['baseline'] = (0, time.monotonic() - start, before, counts(recorder))
        for qos, group in publishers.items():
            before = counts(recorder)
            sent, seconds = run_phase(recorder, group, inputs, services, ROUNDS, rng,
                                      slots)
            phases[qos] = (sent, seconds, before, counts(recorder))
        load = os.getloadavg()[0]
        recorder.spin(1.0)
        alive = node.running()
        stop_start = time.monotonic()
        code = node.stop()
        stop_time = time.monotonic() - stop_start
        messages = {topic: list(received) for topic, received in recorder.messages.items()}
        recorder.close()
        yield {'phases': phases, 'slots': slots, 'load': load, 'services': services,
               'messages': messages,
               'alive': alive, 'exit': code, 'stop_time': stop_time,
               'log': node.output()}


def require_real_time(fuzzed):
    """
    Skip a rate comparison when the node could not keep real time even while quiet.

    On a machine so loaded that the quiet baseline is more than RATE_MARGIN below the
    publish rate, the rates measure the machine's load, not the floods (the rates are
    the only wall-clock figures this module compares; the answer times are asserted
    regardless).
    """
    baseline = rate(fuzzed['phases']['baseline'], '/buoy/pose')
    load = fuzzed['load']
    if load > MAX_LOAD * os.cpu_count():
        pytest.skip(f'load average {load:.1f} on {os.cpu_count()} cores: the share of the '
                    'machine that the node gets varies between the phases by more than the margin')
    if baseline < (1.0 - RATE_MARGIN) * PUBLISH_RATE:
        pytest.skip(f'the node kept {baseline:.1f} Hz of {PUBLISH_RATE:g} Hz while quiet: '
                    'the machine is too loaded to compare rates')


def rate(phase, topic):
    sent, seconds, before, after = phase
    return (after[topic] - before[topic]) / seconds


def test_the_floods_send_at_least_ten_thousand_messages(fuzzed):
    phases = fuzzed['phases']
    sent = sum(phase[0] for phase in phases.values())
    print(f'messages sent: {sent}; phases (s): '
          + ', '.join(f'{name} {phase[1]:.1f}' for name, phase in phases.items()))
    assert sent >= 10_000
    assert fuzzed['alive'], fuzzed['log'][-3000:]
    statuses = [m.status[0] for m in fuzzed['messages']['/diagnostics']]
    states = {next(v.value for v in s.values if v.key == 'state') for s in statuses}
    failures = [line for line in fuzzed['log'].splitlines() if 'integration failed' in line]
    assert states == {'running'}, (states, failures[:5])    # the node never failed


def test_state_topics_keep_their_rate_during_the_floods(fuzzed):
    require_real_time(fuzzed)
    phases = fuzzed['phases']
    print('/buoy/pose during the 1 kHz slots (Hz): ' + ', '.join(
        f'{topic} {poses / seconds:.1f}' for topic, seconds, poses in fuzzed['slots']))
    for topic in STATE_TOPICS:
        baseline = rate(phases['baseline'], topic)
        assert baseline > 0.0, topic
        for name in ('reliable', 'best effort'):
            flood = rate(phases[name], topic)
            print(f'{topic}: baseline {baseline:.2f} Hz, {name} flood {flood:.2f} Hz')
            assert abs(flood - baseline) <= RATE_MARGIN * baseline, (topic, name, flood,
                                                                     baseline)


def test_diagnostics_keep_about_one_hertz(fuzzed):
    """
    One status a DIAGNOSTICS_PERIOD (1 s) of wall time, checked every pass of the loop.

    Passes are at most about loop.WORK_BUDGET (0.1 s) plus a tick's publishing apart, so
    statuses come every 1.0-1.1 s: in W s there are at least W / 1.1 - 1 of them (the
    window's two edges) and at most W / 1.0 + 1.
    """
    require_real_time(fuzzed)
    for name, phase in fuzzed['phases'].items():
        seconds = phase[1]
        count = phase[3]['/diagnostics'] - phase[2]['/diagnostics']
        print(f'/diagnostics during {name}: {count} in {seconds:.1f} s')
        assert seconds / 1.1 - 1 <= count <= seconds + 1, (name, count, seconds)


def test_services_and_parameters_answer_within_one_second(fuzzed):
    services = fuzzed['services']
    assert len(services.latencies) >= 10
    longest = max(seconds for _, seconds in services.latencies)
    print(f'service calls: {len(services.latencies)}, longest answer {longest:.3f} s')
    assert longest < SERVICE_DEADLINE, services.latencies
    assert services.refusals and all(not result.successful and 'external.force'
                                     in result.reason for result in services.refusals)


def test_no_output_carries_a_non_finite_number(fuzzed):
    bad = {topic: sum(not all_finite(m) for m in received)
           for topic, received in fuzzed['messages'].items()}
    print(f'non-finite messages: {bad}')
    assert not any(bad.values()), bad


def test_sigint_ends_the_node_promptly(fuzzed):
    print(f'SIGINT to exit: {fuzzed["stop_time"]:.2f} s')
    assert fuzzed['exit'] == 0, fuzzed['log'][-3000:]
    assert fuzzed['stop_time'] < STOP_DEADLINE
