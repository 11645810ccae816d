"""
Cost of an input stream to the node: state rate and CPU per message under a 1 kHz flood.

Starts the installed node on ``config/default.yaml`` at real_time_factor 1 (its own DDS
domain) and measures, from this process, ``buoy/pose``'s rate and the node's CPU time
(``/proc/<pid>/stat``, user + system): over ``--quiet`` s without input, then over
``--seconds`` s of valid messages at ``--rate`` Hz from a reliable publisher, on
``buoy/wrench`` (the default; a fast controller: small loads that change every message)
or on ``lines/a1/end_point`` (a towing point jittering +- 0.1 m about the anchor).  The
CPU that a message costs is the difference of the two phases' CPU rates over the message
rate.  The same flood into a bare rclpy subscriber (an EventsExecutor and a callback that
keeps the message) gives the floor that DDS and rclpy set.  Issue 24's target: the state
topics keep >= 95 % of their rate.  Throughout the node's phases ``~/pause`` (false: no
effect) is called every :data:`SERVICE_PERIOD` and its answer timed; ``--hogs N`` runs N
processes that keep a core busy each, for a loaded machine.

    python bench/input_flood.py --markdown
"""

import argparse
import contextlib
import math
import os
import subprocess
import sys
import time

from buoy_mooring_ros.testing import clean_env
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import shipped_params
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import wait_matched


def _stream(kind, fill) -> list:
    """Return 100 messages of ``kind``, frame ``world``, ``fill(message, k)`` setting message k."""
    messages = []
    for k in range(100):
        message = kind()
        message.header.frame_id = 'world'
        fill(message, k)
        messages.append(message)
    return messages


def wrenches():
    """Return the type and 100 messages of a ``buoy/wrench`` flood: small, all different."""
    from geometry_msgs.msg import WrenchStamped

    def fill(message, k):
        message.wrench.force.x = 100.0 + k
    return WrenchStamped, _stream(WrenchStamped, fill)


def end_points():
    """Return the type and messages of a ``lines/a1/end_point`` flood: its anchor +- 0.1 m."""
    from geometry_msgs.msg import PointStamped

    def fill(message, k):
        message.point.x = 12.0 + 0.1 * (-1) ** k
    return PointStamped, _stream(PointStamped, fill)


def end_point_jumps():
    """Return the type and messages of test_node_fuzz's valid ``lines/a2/end_point``s."""
    from geometry_msgs.msg import PointStamped

    def fill(message, k):
        message.point.x = -6.0 + (0.2 if (k * 7919) % 11 < 5 else 0.0)
        message.point.y = 10.392304845413264
    return PointStamped, _stream(PointStamped, fill)


FLOODS = {'/buoy/wrench': wrenches, '/lines/a1/end_point': end_points,
          '/lines/a2/end_point': end_point_jumps}
"""Topics that can be flooded: {name: function returning (type, messages)}."""

BARE_SUBSCRIBER = """
import sys
import rclpy
from rclpy.experimental import EventsExecutor
from geometry_msgs.msg import PointStamped, WrenchStamped
rclpy.init()
node = rclpy.create_node('bare_subscriber')
kept = []
kind = WrenchStamped if sys.argv[1] == '/buoy/wrench' else PointStamped
node.create_subscription(kind, sys.argv[1], lambda m: kept.insert(0, m), 10)
executor = EventsExecutor()
executor.add_node(node)
try:
    while rclpy.ok():
        executor.spin_once(timeout_sec=1.0)
        del kept[1:]
except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
    pass
"""
"""A subscriber that does nothing with its messages: the cost of taking them."""


@contextlib.contextmanager
def bare_subscriber(topic: str):
    """Run :data:`BARE_SUBSCRIBER` on ``topic`` in a process of its own; yield it."""
    process = subprocess.Popen([sys.executable, '-c', BARE_SUBSCRIBER, topic], env=clean_env(),
                               stdin=subprocess.DEVNULL)
    try:
        yield process
    finally:
        process.terminate()
        process.wait()


def cpu_seconds(pid: int) -> float:
    """Return the user + system CPU time (s) of process ``pid`` and its threads."""
    with open(f'/proc/{pid}/stat') as stat:
        fields = stat.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


SERVICE_PERIOD = 0.5
"""s between two timed calls of ``~/pause`` during the node's phases."""

HOG = 'while True: pass'
"""A process that keeps one core busy (``--hogs``)."""


def phase(recorder, pid: int, seconds: float, publish=None, rate: float = 0.0,
          pause=None):
    """
    Spin ``seconds`` (publishing ``publish(k)`` at ``rate`` Hz); return the counts.

    With ``pause`` (a client of ``~/pause``) a call every :data:`SERVICE_PERIOD`, and the
    longest and the median answer time (s).
    """
    from std_srvs.srv import SetBool

    poses = len(recorder.messages['/buoy/pose'])
    cpu = cpu_seconds(pid)
    start = time.monotonic()
    sent, pending, answers = 0, None, []
    while (now := time.monotonic()) - start < seconds:
        if publish is not None:
            due = int((now - start) * rate) + 1
            while sent < due:
                publish(sent)
                sent += 1
        if pause is not None and pending is None and now - start >= SERVICE_PERIOD * len(
                answers):
            pending = (pause.call_async(SetBool.Request(data=False)), now)
        if pending is not None and pending[0].done():
            answers.append(now - pending[1])
            pending = None
        recorder.executor.spin_once(timeout_sec=0.0005 if publish else 0.02)
    elapsed = time.monotonic() - start
    answers.sort()
    return {'seconds': elapsed, 'sent': sent,
            'pose_hz': (len(recorder.messages['/buoy/pose']) - poses) / elapsed,
            'cpu': (cpu_seconds(pid) - cpu) / elapsed,
            'answer_max': answers[-1] if answers else math.nan,
            'answer_median': answers[len(answers) // 2] if answers else math.nan}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--quiet', type=float, default=8.0)
    parser.add_argument('--seconds', type=float, default=10.0)
    parser.add_argument('--rate', type=float, default=1000.0)
    parser.add_argument('--topic', choices=sorted(FLOODS), default='/buoy/wrench')
    parser.add_argument('--hogs', type=int, default=0,
                        help='processes that keep a core busy each during the node phases')
    parser.add_argument('--markdown', action='store_true')
    args = parser.parse_args()

    from geometry_msgs.msg import PoseStamped
    from std_srvs.srv import SetBool

    kind, messages = FLOODS[args.topic]()

    def publish(k):
        publisher.publish(messages[k % len(messages)])

    with ros_context() as probe, running_node(shipped_params(),
                                              '-p', 'real_time_factor:=1.0') as node:
        recorder = Recorder(probe, {'/buoy/pose': PoseStamped}, qos=500)
        recorder.wait_count('/buoy/pose', 1, START_TIMEOUT, node)
        publisher = probe.create_publisher(kind, args.topic, 10)
        pause = probe.create_client(SetBool, '/buoy_mooring/pause')
        assert pause.wait_for_service(timeout_sec=30.0), 'no ~/pause service'
        wait_matched(probe, publisher, recorder=recorder)
        recorder.spin(2.0)
        pid = node.process.pid
        hogs = [subprocess.Popen([sys.executable, '-c', HOG]) for _ in range(args.hogs)]
        try:
            quiet = phase(recorder, pid, args.quiet, pause=pause)
            flood = phase(recorder, pid, args.seconds, publish, args.rate, pause=pause)
            after = phase(recorder, pid, args.quiet, pause=pause)
        finally:
            for hog in hogs:
                hog.kill()
                hog.wait()
        assert node.running(), node.output()[-2000:]
    with ros_context() as probe, bare_subscriber(args.topic) as bare:
        recorder = Recorder(probe, {'/buoy/pose': PoseStamped})
        publisher = probe.create_publisher(kind, args.topic, 10)
        wait_matched(probe, publisher, timeout=60.0, recorder=recorder)
        bare_quiet = phase(recorder, bare.pid, args.quiet)
        bare_flood = phase(recorder, bare.pid, args.seconds, publish, args.rate)

    def per_message(quiet, flood):
        return (flood['cpu'] - quiet['cpu']) * flood['seconds'] / max(flood['sent'], 1)

    node_cost, bare_cost = per_message(quiet, flood), per_message(bare_quiet, bare_flood)
    load = os.getloadavg()[0]
    if args.markdown:
        print('| | quiet | flood | after |')
        print('|---|---|---|---|')
        print(f"| `buoy/pose` (Hz) | {quiet['pose_hz']:.2f} | {flood['pose_hz']:.2f} | "
              f"{after['pose_hz']:.2f} |")
        print(f"| node CPU (cores) | {quiet['cpu']:.3f} | {flood['cpu']:.3f} | "
              f"{after['cpu']:.3f} |")
        print('| `~/pause` answer, median / longest (ms) | ' + ' | '.join(
            f"{1e3 * p['answer_median']:.1f} / {1e3 * p['answer_max']:.1f}"
            for p in (quiet, flood, after)) + ' |')
        print(f"\n{flood['sent']} messages in {flood['seconds']:.1f} s; CPU per message: "
              f'node {1e6 * node_cost:.0f} us, bare subscriber {1e6 * bare_cost:.0f} us; '
              f'load average {load:.1f}, {args.hogs} hogs')
    else:
        print(quiet, flood, after, bare_quiet, bare_flood, sep='\n')
        print(f'CPU per message: node {1e6 * node_cost:.0f} us, bare subscriber '
              f'{1e6 * bare_cost:.0f} us; load {load:.1f}')


if __name__ == '__main__':
    main()
