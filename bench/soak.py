"""
Soak test of the node: real time on config/default.yaml with inputs at realistic rates.

Starts the installed node (``buoy_mooring_ros.testing.running_node``, its own DDS
domain) at real_time_factor 1 and, from this process, publishes for ``--seconds``:

* ``lines/a1/end_point`` at 20 Hz (a towing point moving +-1 m around its anchor with a
  60 s period), ``buoy/wrench`` at 10 Hz (a slowly turning horizontal force of 200 N),
  ``current`` at 1 Hz and ``waves`` every 10 s (0.3 m and 0.4 m, 6 s, in turn).

It records the node's resident set size (``/proc/<pid>/status`` VmRSS) every
``--sample`` s, the rate of ``buoy/pose`` and ``lines/a1/tensions`` in windows of that
length, and every ``/diagnostics`` status (level, step overruns, rejected inputs), and
prints a summary (markdown with ``--markdown``) for docs/benchmarks.md.

    python bench/soak.py --seconds 300 --markdown
"""

import argparse
import math
import time

from buoy_mooring_ros.testing import all_finite
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import shipped_params
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import wait_matched

LEVELS = {0: 'OK', 1: 'WARN', 2: 'ERROR'}


def rss_kb(pid: int) -> int:
    """Return the resident set size (kB) of process ``pid``."""
    with open(f'/proc/{pid}/status') as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    return 0


def _level(status) -> int:
    """Return a DiagnosticStatus level as an int (rclpy gives a byte)."""
    level = status.level
    return level[0] if isinstance(level, bytes) else int(level)


def messages(t: float, k: int):
    """Return the input messages due at wall time ``t`` (s since start), tick ``k`` of 20 Hz."""
    from geometry_msgs.msg import PointStamped
    from geometry_msgs.msg import Vector3Stamped
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import Float64MultiArray
    from std_msgs.msg import MultiArrayDimension

    out = []
    point = PointStamped()
    point.header.frame_id = 'world'
    point.point.x = 12.0 + math.sin(2.0 * math.pi * t / 60.0)
    out.append(('end_point', point))
    if k % 2 == 0:
        wrench = WrenchStamped()
        wrench.header.frame_id = 'world'
        wrench.wrench.force.x = 200.0 * math.cos(2.0 * math.pi * t / 120.0)
        wrench.wrench.force.y = 200.0 * math.sin(2.0 * math.pi * t / 120.0)
        out.append(('wrench', wrench))
    if k % 20 == 0:
        current = Vector3Stamped()
        current.header.frame_id = 'world'
        current.vector.y = 0.1 + 0.05 * math.sin(2.0 * math.pi * t / 300.0)
        out.append(('current', current))
    if k % 200 == 0:
        height = 0.3 if (k // 200) % 2 == 0 else 0.4
        waves = Float64MultiArray(data=[height, 6.0, 0.0, 0.0])
        waves.layout.dim = [MultiArrayDimension(label='component', size=1, stride=4),
                            MultiArrayDimension(label='field', size=4, stride=4)]
        out.append(('waves', waves))
    return out


def main() -> None:
    """Run the soak and print its figures."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PointStamped
    from geometry_msgs.msg import PoseStamped
    from geometry_msgs.msg import Vector3Stamped
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import Float64MultiArray

    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--seconds', type=float, default=300.0, help='soak length (s, wall)')
    parser.add_argument('--sample', type=float, default=10.0,
                        help='RSS and rate window (s, wall)')
    parser.add_argument('--markdown', action='store_true', help='print markdown tables')
    args = parser.parse_args()

    with ros_context() as probe, running_node(shipped_params(), '-p',
                                              'real_time_factor:=1.0') as node:
        topics = {'/buoy/pose': PoseStamped, '/lines/a1/tensions': Float64MultiArray,
                  '/diagnostics': DiagnosticArray}
        recorder = Recorder(probe, topics, qos=200)
        recorder.wait_count('/buoy/pose', 1, START_TIMEOUT, node)
        recorder.spin(2.0)      # start-up transient out of the windows
        publishers = {
            'end_point': probe.create_publisher(PointStamped, '/lines/a1/end_point', 10),
            'wrench': probe.create_publisher(WrenchStamped, '/buoy/wrench', 10),
            'current': probe.create_publisher(Vector3Stamped, '/current', 10),
            'waves': probe.create_publisher(Float64MultiArray, '/waves', 10)}
        for publisher in publishers.values():
            wait_matched(probe, publisher, recorder=recorder)
        pid = node.process.pid
        recorder.clear()
        start = time.monotonic()
        samples, sent, k = [], 0, 0
        counts = dict.fromkeys(topics, 0)
        window_start = start
        nonfinite = 0
        while time.monotonic() - start < args.seconds:
            now = time.monotonic()
            while start + k / 20.0 <= now:
                for name, message in messages(k / 20.0, k):
                    publishers[name].publish(message)
                    sent += 1
                k += 1
            recorder.executor.spin_once(timeout_sec=0.005)
            for topic in ('/buoy/pose', '/lines/a1/tensions'):
                received = recorder.messages[topic]
                nonfinite += sum(not all_finite(m) for m in received)
                counts[topic] += len(received)
                received.clear()
            if now - window_start >= args.sample:
                elapsed = now - window_start
                samples.append((now - start, rss_kb(pid),
                                counts['/buoy/pose'] / elapsed,
                                counts['/lines/a1/tensions'] / elapsed))
                counts = dict.fromkeys(topics, 0)
                window_start = now
        diagnostics = [m.status[0] for m in recorder.messages['/diagnostics']]
        recorder.close()
        code = node.stop()
    levels = {name: sum(1 for s in diagnostics if _level(s) == level)
              for level, name in LEVELS.items()}
    last = {v.key: v.value for v in diagnostics[-1].values} if diagnostics else {}
    rates = [s[2] for s in samples]
    print(f'soak {args.seconds:g} s, {sent} input messages, exit status {code}')
    print(f'RSS first/last/max: {samples[0][1]} / {samples[-1][1]} / '
          f'{max(s[1] for s in samples)} kB (growth {samples[-1][1] - samples[0][1]} kB)')
    print(f'/buoy/pose rate per window: min {min(rates):.2f}, max {max(rates):.2f} Hz')
    print(f'diagnostics: {len(diagnostics)} messages, levels {levels}, step overruns '
          f'{last.get("step overruns")}, rejected inputs {last.get("rejected inputs")}, '
          f'non-finite state messages {nonfinite}')
    if args.markdown:
        print('\n| wall s | RSS kB | /buoy/pose Hz | /lines/a1/tensions Hz |')
        print('|---|---|---|---|')
        for wall, rss, pose, tensions in samples:
            print(f'| {wall:.0f} | {rss} | {pose:.2f} | {tensions:.2f} |')


if __name__ == '__main__':
    main()
