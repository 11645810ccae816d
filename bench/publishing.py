"""
Cost of the node's publishing per tick: building the state messages and publishing them.

It measures the node's own publish path as the source tree has it now: a
:class:`~buoy_mooring_ros.ros.node.MooringNode` is created in this process on a parameter
file (default config/default.yaml: 3 lines of 10 masses), its simulation thread is
stopped at once, and its ``state_publisher.state`` (everything the node sends on a tick: buoy
pose, odometry and mooring wrench, each line's nodes, tensions and fairlead force, the
moving markers, ``/clock`` when enabled) is called here on a Snapshot of the same file at
its static equilibrium (``parameter_files.load_system``, ``assembly.MooringModel``,
``equilibrium.solve(model).state``, ``outputs.snapshot``), with the stamp of tick k at
k / ``publish_rate`` (the file's rate).  Two measurements per tick, in alternating
blocks of ``--block`` ticks so that a drift of the machine falls on both:

* ``build``: ``rclpy.publisher.Publisher.publish`` replaced by a no-op, so that only the
  messages are built (the node's calls into :mod:`buoy_mooring_ros.ros.messages`);
* ``build + publish``: the real publishers (the node's topics and QoS); nothing
  subscribes to them (the number of matched subscriptions is printed and should be 0):
  rclpy still converts every message to its C form and hands it to the middleware.

Diagnostics (once a second) and the fixed markers (on a reset or a moved end point) are
not part of a tick and not measured.  It prints the load average, the case, and for both
measurements the median, 90th percentile and largest wall time per tick (ms) over
``--ticks`` ticks each (after ``--warmup`` ticks), and the publishing alone (difference of
the medians) against ``--target``.

Run from the repository root: ``.venv/bin/python bench/publishing.py`` (``--help`` for
options).  This process and its node use ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and
``ROS_DOMAIN_ID`` ``--domain``; pick a domain that no other process on the machine uses,
or the count of subscriptions is not 0 and the figures include their delivery.
"""
import argparse
import dataclasses
import os
from pathlib import Path
import sys
import time
from typing import Callable, List
from unittest import mock

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model import assembly  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model import outputs  # noqa: E402
from buoy_mooring_ros.ros.settings import node_settings  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DEFAULT_FILE = REPO / 'config' / 'default.yaml'


def equilibrium_snapshot(path: Path) -> outputs.Snapshot:
    """Return the Snapshot at t = 0 s of the parameter file ``path`` at static equilibrium."""
    system = parameter_files.load_system(path)
    model = assembly.MooringModel(system)
    state = equilibrium.solve(model).state
    return outputs.snapshot(model, 0.0, state)


def time_ticks(publish: Callable, snaps: List[outputs.Snapshot]) -> np.ndarray:
    """Return the wall time (s) of ``publish(snap)`` for each of ``snaps``, in order."""
    times = np.empty(len(snaps))
    clock = time.perf_counter
    for k, snap in enumerate(snaps):
        start = clock()
        publish(snap)
        times[k] = clock() - start
    return times


def no_publish(publisher, message) -> None:
    """Stand in for ``Publisher.publish``: drop ``message``."""


def measure(node, snap: outputs.Snapshot, rate: float, args: argparse.Namespace) -> dict:
    """
    Time ``node.state_publisher.state`` tick by tick, with and without the publish calls.

    Returns ``build`` and ``total`` (arrays of wall times per tick, s), ``publishes`` (calls
    of ``Publisher.publish`` in one tick) and ``subscriptions`` (matched subscriptions of
    the node's publishers, summed).
    """
    from rclpy.publisher import Publisher

    ticks = args.warmup + args.ticks

    def publish(snapshot: outputs.Snapshot) -> None:
        node.state_publisher.state(snapshot, ())

    snaps = [dataclasses.replace(snap, t=k / rate) for k in range(1, ticks + 1)]
    build: List[np.ndarray] = []
    total: List[np.ndarray] = []
    for start in range(0, ticks, args.block):
        block = snaps[start:start + args.block]
        with mock.patch.object(Publisher, 'publish', no_publish):
            build.append(time_ticks(publish, block))
        total.append(time_ticks(publish, block))
    calls = []
    with mock.patch.object(Publisher, 'publish', lambda publisher, message: calls.append(
            publisher.topic_name)):
        publish(snaps[-1])
    subscriptions = sum(publisher.get_subscription_count() for publisher in node.publishers)
    return {'build': np.concatenate(build)[args.warmup:],
            'total': np.concatenate(total)[args.warmup:],
            'publishes': len(calls), 'subscriptions': subscriptions}


def summary(name: str, times: np.ndarray) -> str:
    """Return a table row: ``name``, median, 90th percentile and largest (ms) of ``times``."""
    median, p90 = np.percentile(times, [50.0, 90.0]) * 1e3
    return f'| {name} | {median:.3f} | {p90:.3f} | {1e3 * times.max():.3f} | {times.size} |'


def parse_args(argv=None) -> argparse.Namespace:
    """Return the command-line options."""
    parser = argparse.ArgumentParser(
        description="Wall time per tick of the node's publishing (StatePublisher.state): "
                    'building the messages, and building and publishing them with no '
                    'subscribers.')
    parser.add_argument('--file', type=Path, default=DEFAULT_FILE,
                        help='parameter file (default config/default.yaml)')
    parser.add_argument('--ticks', type=int, default=2000,
                        help='timed ticks of each measurement (default 2000)')
    parser.add_argument('--warmup', type=int, default=100,
                        help='ticks run first and not counted (default 100)')
    parser.add_argument('--block', type=int, default=100,
                        help='ticks per block; the measurements alternate (default 100)')
    parser.add_argument('--target', type=float, default=1.0,
                        help='wall time per tick to compare the medians with, ms (default 1)')
    parser.add_argument('--domain', type=int, default=86,
                        help='ROS_DOMAIN_ID of this process (default 86)')
    args = parser.parse_args(argv)
    if args.ticks < 1 or args.warmup < 0 or args.block < 1:
        parser.error('--ticks and --block must be >= 1, --warmup >= 0')
    return args


def main(argv=None) -> int:
    """Run the measurement and print the table; return 1 when the median misses --target."""
    args = parse_args(argv)
    load = ', '.join(f'{value:.2f}' for value in os.getloadavg())
    print(f'load average {load} ({os.cpu_count()} CPUs)', flush=True)
    snap = equilibrium_snapshot(args.file)
    masses = [line.tensions.size - 1 for line in snap.lines.values()]
    rate = node_settings(parameter_files.load_system(args.file)).publish_rate

    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    from buoy_mooring_ros.ros.node import MooringNode

    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ['ROS_DOMAIN_ID'] = str(args.domain)
    context = Context()
    rclpy.init(context=context, domain_id=args.domain,
               signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = MooringNode([str(args.file)], context=context)
        try:
            node.stop()     # its simulation thread: this process publishes instead
            result = measure(node, snap, rate, args)
        finally:
            node.destroy_node()
    finally:
        context.try_shutdown()
    print(f'{args.file.name}: {len(masses)} lines of {masses} masses, {rate:g} Hz; '
          f'{result["publishes"]} publish calls per tick, {result["subscriptions"]} matched '
          f'subscriptions, ROS_DOMAIN_ID {args.domain}')
    print()
    print('| per tick (ms) | median | 90th percentile | largest | ticks |')
    print('|---|---|---|---|---|')
    print(summary('build', result['build']))
    print(summary('build + publish', result['total']))
    median = 1e3 * np.median(result['total'])
    publishing = median - 1e3 * np.median(result['build'])
    print()
    print(f'publish calls alone (difference of the medians): {publishing:.3f} ms; '
          f'build + publish median {median:.3f} ms against the target {args.target:g} ms: '
          f'{"met" if median <= args.target else "MISSED"}')
    return 0 if median <= args.target else 1


if __name__ == '__main__':
    sys.exit(main())
