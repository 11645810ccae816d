"""
Speed of the node at ``real_time_factor`` 0 and of the bare Stepper, per parameter file.

For each parameter file (default: the five of config/) it measures:

* the node: starts the installed ``mooring_node`` as a process of its own
  (``mooring_node --ros-args --params-file FILE -p real_time_factor:=0.0``: as fast as
  possible), subscribes to ``/diagnostics`` with rclpy and records every
  ``/buoy_mooring: simulation`` status for ``--seconds`` wall seconds after the first:

  - the real-time factor over every ``--window`` (10 s) wall window from the first
    status: the simulated time gained over the window (``simulated time (s)``, the
    simulated time reached, interpolated linearly between statuses to the window's
    edges; the node's stamps are wall time, no ``/clock``, by default) divided by its
    length; reported: the smallest and the median over the whole windows, and their
    number;
  - the last values of ``real-time factor measured`` (the node's own measure over its
    last 1 s diagnostics window, and its range over all statuses after the first) and
    of ``publishing wall time per tick (ms)``, and the last simulated time;
  - what the bounded-cost mode cost in accuracy (docs/model.md, "Real time"): the steps
    at the floor and below it among all the integrator's steps (the last status's
    totals) and the largest error estimate accepted at the floor over all statuses
    (x the tolerance).

  Then it sends SIGINT and checks that the node exits with status 0.  The node runs with
  ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and ``ROS_DOMAIN_ID`` ``--domain`` (87), as
  this process does, in a minimal environment (the rclpy wheels set their libraries at
  start-up again);
* the bare ``integrate.Stepper``, without ROS: built from the same model and initial state
  as the node's (``Simulation``: ``initial_state`` equilibrium or as_given), advanced in
  ``--tick`` (0.02 s) ticks over the first ``--simulated`` simulated seconds; simulated
  seconds per wall second (the start-up, e.g. the static solve, not counted).

It prints the load average first, a line per file as it goes, then a Markdown table
(degrees of freedom: 6 + 3 sum of masses; integrator: what ``auto`` resolves to).

Run from the repository root after ``make test`` (which installs the node in .venv):
``.venv/bin/python bench/node_speed.py`` (``--help`` for options; each file takes
``--seconds`` of node time plus its start-up and the Stepper run).  Measurements are in
docs/benchmarks.md.
"""
import argparse
import contextlib
import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import time
from typing import Dict, Iterator, List, Optional, Union

import numpy

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import schema  # noqa: E402
from buoy_mooring_ros.interface.parameters import from_params  # noqa: E402
from buoy_mooring_ros.model import assembly  # noqa: E402
from buoy_mooring_ros.model import integrate  # noqa: E402
from buoy_mooring_ros.ros import parameters  # noqa: E402
from buoy_mooring_ros.simulation import Simulation  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CONFIGS = ('default.yaml', 'paper_10_1_catenary.yaml', 'paper_10_2_three_lines.yaml',
           'paper_10_3_sphere_in_waves.yaml', 'paper_11_three_lines_in_waves.yaml')
NODE_NAME = 'buoy_mooring'      # buoy_mooring_ros.node.NODE_NAME
STATUS_NAME = f'/{NODE_NAME}: simulation'
RTF_KEY = 'real-time factor measured'
PUBLISHING_KEY = 'publishing wall time per tick (ms)'
SIM_TIME_KEY = 'simulated time (s)'
STEPS_KEY = 'integrator steps'
FLOOR_STEPS_KEY = 'steps at the floor'
SUB_FLOOR_STEPS_KEY = 'steps below the floor'
FLOOR_ERROR_KEY = 'largest error at the floor in window (x tolerance)'
LEVEL_KEY = 'level'
"""Key of :func:`values_of` for the status's level (not one of the node's own keys)."""
STATUS_MARGIN = 1.5     # s of statuses recorded past --seconds (they come at about 1 Hz)
# Environment of the node, as buoy_mooring_ros.testing.clean_env builds it (this script
# does not import the plugin, which needs pytest).
PASSED_THROUGH = ('PATH', 'HOME', 'USER', 'LANG', 'LC_ALL', 'TMPDIR', 'RMW_IMPLEMENTATION')
ROS_SOURCED = ('AMENT_PREFIX_PATH', 'COLCON_PREFIX_PATH', 'LD_LIBRARY_PATH', 'PYTHONPATH',
               'ROS_DISTRO', 'ROS_PYTHON_VERSION', 'ROS_VERSION')
WHEELS_BOOTSTRAP = '_ROS_WHEELS_BOOTSTRAP_COMPLETE'


def node_env(domain: int) -> Dict[str, str]:
    """
    Return the node's environment: minimal, localhost discovery, ROS_DOMAIN_ID ``domain``.

    Under the ros-jazzy-* wheels (this process was re-executed by their start-up, which
    sets ``_ROS_WHEELS_BOOTSTRAP_COMPLETE`` and ``LD_LIBRARY_PATH``) the variables of a
    ROS installation are dropped, so that the node's own start-up sets them again; under
    a sourced ROS 2 they are kept.
    """
    keep = PASSED_THROUGH
    if WHEELS_BOOTSTRAP not in os.environ:
        keep = keep + ROS_SOURCED
    env = {name: os.environ[name] for name in keep if name in os.environ}
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['ROS_DOMAIN_ID'] = str(domain)
    return env


def node_executable() -> Path:
    """Return the installed ``mooring_node``: the venv's bin/, else its lib/ copy."""
    venv = Path(sys.executable).parent
    for path in (venv / 'mooring_node', venv.parent / 'lib' / 'buoy_mooring_ros' /
                 'mooring_node'):
        if path.exists():
            return path
    raise SystemExit(f'no installed mooring_node next to {sys.executable}: run `make test`')


def values_of(message) -> Optional[Dict[str, Union[str, bytes]]]:
    """Return the key/values and level of the node's simulation status in ``message``."""
    for status in message.status:
        if status.name == STATUS_NAME:
            return {LEVEL_KEY: status.level, **{item.key: item.value for item in status.values}}
    return None


def stop(process: subprocess.Popen, timeout: float) -> int:
    """Send SIGINT, wait up to ``timeout`` (s), then kill; return the exit status."""
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    return process.returncode


def measure_node(path: Path, probe, args: argparse.Namespace) -> dict:
    """
    Run the node on ``path`` at ``--real-time-factor``; return its last diagnostics.

    Keys: ``rtf``, ``publishing`` and ``sim_time`` (strings as the node sends them, or
    None without diagnostics), ``sim_first`` (simulated time of the first message),
    ``rtf_range`` (min, max of the measured factor after the
    first message), ``messages``, ``errors`` (statuses at level ERROR: a failed
    integration), ``exit`` (exit status) and ``note`` (what went wrong); ``floor`` (steps
    at the floor, below it, all steps; the largest error at the floor) or None.
    """
    from diagnostic_msgs.msg import DiagnosticArray
    from diagnostic_msgs.msg import DiagnosticStatus
    from rclpy.executors import SingleThreadedExecutor

    received: List[tuple] = []

    def on_diagnostics(message) -> None:
        values = values_of(message)
        if values is not None:
            received.append((time.monotonic(), values))

    subscription = probe.create_subscription(DiagnosticArray, '/diagnostics',
                                             on_diagnostics, 10)
    executor = SingleThreadedExecutor(context=probe.context)
    executor.add_node(probe)
    command = [str(node_executable()), '--ros-args', '--params-file', str(path),
               '-p', f'real_time_factor:={args.real_time_factor:g}']
    for assignment in args.param:
        command += ['-p', assignment]
    tow = towing_publisher(probe, args.tow)
    result = {'rtf': None, 'publishing': None, 'sim_time': None, 'sim_first': None,
              'rtf_range': None, 'windows': [], 'messages': 0, 'errors': 0, 'exit': None,
              'note': '', 'floor': None}
    with tempfile.TemporaryDirectory(prefix='node_speed_') as tmp:
        log_path = Path(tmp) / 'output.log'
        with open(log_path, 'w') as log:
            process = subprocess.Popen(command, env=node_env(args.domain),
                                       stdin=subprocess.DEVNULL, stdout=log,
                                       stderr=subprocess.STDOUT)
        try:
            start = time.monotonic()
            end = start + args.startup_timeout
            next_sample = time.monotonic()
            while time.monotonic() < end and process.poll() is None:
                executor.spin_once(timeout_sec=0.01 if tow else 0.1)
                if tow and received and time.monotonic() >= next_sample:
                    tow()       # as `ros2 topic pub -r 20`, once the node is up
                    next_sample += TOW_PERIOD
                # one status period (about 1 s) past --seconds: the last window's edge
                # lies between two statuses
                if received and end > received[0][0] + args.seconds + STATUS_MARGIN:
                    end = received[0][0] + args.seconds + STATUS_MARGIN
            if process.poll() is not None:
                result['note'] = f'exited early with status {process.returncode}'
            elif not received:
                result['note'] = f'no diagnostics within {args.startup_timeout:g} s'
        finally:
            result['exit'] = stop(process, args.stop_timeout)
            executor.remove_node(probe)
            executor.shutdown()
            probe.destroy_subscription(subscription)
        output = log_path.read_text(errors='replace')
    if result['note'] or result['exit'] != 0:
        print(f'--- node log ({path.name}, exit status {result["exit"]}) ---\n{output}'
              f'--- end of node log ---', flush=True)
    if received:
        last = received[-1][1]
        result.update(rtf=last.get(RTF_KEY), publishing=last.get(PUBLISHING_KEY),
                      sim_time=last.get(SIM_TIME_KEY), messages=len(received),
                      sim_first=received[0][1].get(SIM_TIME_KEY),
                      errors=sum(values[LEVEL_KEY] == DiagnosticStatus.ERROR
                                 for _, values in received))
        factors = [float(values[RTF_KEY]) for _, values in received[1:] if RTF_KEY in values]
        if factors:
            result['rtf_range'] = (min(factors), max(factors))
        result['windows'] = window_factors(received, args.window)
        errors = [float(values[FLOOR_ERROR_KEY]) for _, values in received
                  if FLOOR_ERROR_KEY in values]
        if STEPS_KEY in last and errors:
            result['floor'] = (int(last[FLOOR_STEPS_KEY]), int(last[SUB_FLOOR_STEPS_KEY]),
                               int(last[STEPS_KEY]), max(errors))
    return result


def floor_summary(floor: Optional[tuple]) -> str:
    """Return the accuracy cost of the bounded-cost mode as a phrase (:func:`measure_node`)."""
    if floor is None:
        return 'no floor counts'
    at, below, steps, error = floor
    return (f'{at} of {steps} steps at the floor ({100.0 * at / max(steps, 1):.3g} %), '
            f'{below} below it, largest error there {error:.3g} x the tolerance')


TOW_PERIOD = 0.05
"""s between the towing samples (20 Hz, as in issue 10's towing case)."""


def towing_publisher(probe, tow: Optional[list]):
    """Return a function that publishes the towing point ``tow`` (line, x, y, z), or None."""
    if not tow:
        return None
    from geometry_msgs.msg import PointStamped

    line, point = tow[0], [float(value) for value in tow[1:]]
    publisher = probe.create_publisher(PointStamped, f'/lines/{line}/end_point', 10)
    message = PointStamped()
    message.header.frame_id = 'world'
    message.point.x, message.point.y, message.point.z = point

    def publish() -> None:
        message.header.stamp = probe.get_clock().now().to_msg()
        publisher.publish(message)
    return publish


def window_factors(received: List[tuple], window: float) -> List[float]:
    """
    Return the real-time factor over each whole ``window`` (s) from the first status.

    ``received`` holds (wall time, status values) pairs; the simulated time at a window
    edge is interpolated linearly between the statuses around it.
    """
    points = [(wall, float(values[SIM_TIME_KEY])) for wall, values in received
              if SIM_TIME_KEY in values]
    if len(points) < 2 or window <= 0.0:
        return []
    walls, sims = zip(*points)
    count = int((walls[-1] - walls[0]) // window)
    edges = [walls[0] + k * window for k in range(count + 1)]
    sim_at = [float(numpy.interp(edge, walls, sims)) for edge in edges]
    return [(b - a) / window for a, b in zip(sim_at[:-1], sim_at[1:])]


def window_summary(factors: List[float]) -> str:
    """Return 'min / median (n windows)' of the window factors, or 'n/a'."""
    if not factors:
        return 'n/a'
    return (f'{min(factors):.3g} / {float(numpy.median(factors)):.3g} '
            f'({len(factors)})')


def measure_stepper(path: Path, args: argparse.Namespace) -> dict:
    """
    Advance a bare Stepper from the node's initial state over ``--simulated`` seconds.

    The flat parameters are read as the node reads them (with ``real_time_factor`` 0);
    ``Simulation`` builds the model and the initial state (``initial_state``), and a new
    ``integrate.Stepper`` of that model is advanced in ``--tick`` ticks.  Returns ``dof``,
    ``method`` (what ``auto`` resolves to), ``rate`` (simulated s per wall s),
    ``cpu_rate`` (simulated s per CPU second of this process: on a busy machine the
    wall rate measures the machine's other work too), ``steps``
    and ``note`` (a failure and the simulated time it reached, or why it did not start).
    """
    flat = parameters.from_files([str(path)], NODE_NAME)
    flat['real_time_factor'] = 0.0
    try:
        sim = Simulation(from_params(flat))
    except schema.ConfigError as error:     # bad parameters, or no static solution
        return {'dof': 'n/a', 'method': 'n/a', 'rate': float('nan'),
                'cpu_rate': float('nan'), 'steps': 0,
                'note': f'not started: {error}'}
    model = sim.model
    stepper = integrate.Stepper(model, sim.y0)
    ticks = max(1, round(args.simulated / args.tick))
    result = {'dof': assembly.degrees_of_freedom(model),
              'method': integrate.resolve_method(model), 'note': ''}
    start, cpu_start = time.perf_counter(), time.process_time()
    try:
        for k in range(1, ticks + 1):
            stepper.advance_to(k * args.tick)
    except RuntimeError as error:
        result['note'] = f'failed at t = {stepper.t:.3f} s: {error}'
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu_start
    result['rate'] = stepper.t / wall if wall > 0.0 else float('nan')
    result['cpu_rate'] = stepper.t / cpu if cpu > 0.0 else float('nan')
    result['steps'] = stepper.n_steps
    return result


def table(rows: List[tuple]) -> str:
    """Return the Markdown table of (file name, node result, Stepper result) rows."""
    lines = ['| parameter file | degrees of freedom | integrator (auto) '
             '| node r over 10 s windows: min / median (windows) | node r, last 1 s '
             '| node publishing ms/tick | Stepper alone: sim s per wall s (per CPU s) '
             '| node simulated time (s) '
             '| node exit |',
             '|---|---|---|---|---|---|---|---|---|']
    for name, node, stepper in rows:
        rtf = node['rtf'] if node['rtf'] is not None else 'n/a'
        publishing = node['publishing'] if node['publishing'] is not None else 'n/a'
        sim_time = f'{float(node["sim_time"]):.1f}' if node['sim_time'] is not None else 'n/a'
        rate = ('n/a' if stepper['dof'] == 'n/a' else
                f'{stepper["rate"]:.3g} ({stepper["cpu_rate"]:.3g})'
                + (' (failed)' if stepper['note'] else ''))
        lines.append(f'| `{name}` | {stepper["dof"]} | {stepper["method"]} '
                     f'| {window_summary(node["windows"])} | {rtf} '
                     f'| {publishing} | {rate} | {sim_time} | {node["exit"]} |')
    return '\n'.join(lines)


def parse_args(argv=None) -> argparse.Namespace:
    """Return the command-line options."""
    parser = argparse.ArgumentParser(
        description='Real-time factor of the installed node (real_time_factor 0 by default) and '
                    'simulated seconds per wall second of the bare Stepper, per '
                    'parameter file.')
    parser.add_argument('--files', nargs='+', type=Path,
                        default=[REPO / 'config' / name for name in CONFIGS],
                        help='parameter files (default: the five of config/)')
    parser.add_argument('--seconds', type=float, default=60.0,
                        help='wall seconds of the node after its first /diagnostics '
                             '(default 60)')
    parser.add_argument('--window', type=float, default=10.0,
                        help='wall seconds of each window of the real-time factor '
                             '(default 10)')
    parser.add_argument('--simulated', type=float, default=20.0,
                        help='simulated seconds of the Stepper run (default 20)')
    parser.add_argument('--tick', type=float, default=0.02,
                        help='simulated time per Stepper.advance_to, s (default 0.02, 50 Hz)')
    parser.add_argument('--real-time-factor', type=float, default=0.0,
                        help="the node's real_time_factor (default 0: as fast as possible)")
    parser.add_argument('--tow', nargs=4, metavar=('LINE', 'X', 'Y', 'Z'),
                        help="publish LINE's end point at X Y Z (m, world) at 20 Hz once "
                             'the node is up (the towing case of issue 10: a1 15 0 0)')
    parser.add_argument('--param', action='append', default=[], metavar='NAME:=VALUE',
                        help='one more parameter of the node (repeatable), e.g. '
                             'initial_state:=equilibrium')
    parser.add_argument('--domain', type=int, default=87,
                        help='ROS_DOMAIN_ID of this process and the node (default 87)')
    parser.add_argument('--startup-timeout', type=float, default=120.0,
                        help='wall seconds to wait for the first /diagnostics (default 120)')
    parser.add_argument('--stop-timeout', type=float, default=15.0,
                        help='wall seconds to wait for the node after SIGINT before '
                             'killing it (default 15)')
    return parser.parse_args(argv)


@contextlib.contextmanager
def probe_node(name: str, domain: int) -> Iterator:
    """Yield an rclpy node ``name`` of its own context on ``domain``, localhost only."""
    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ['ROS_DOMAIN_ID'] = str(domain)
    context = Context()
    rclpy.init(context=context, domain_id=domain,
               signal_handler_options=SignalHandlerOptions.NO)
    probe = rclpy.create_node(name, context=context)
    try:
        yield probe
    finally:
        probe.destroy_node()
        context.try_shutdown()


def main(argv=None) -> int:
    """Run the measurements and print the table; return 1 if a node did not exit 0."""
    args = parse_args(argv)
    load = ', '.join(f'{value:.2f}' for value in os.getloadavg())
    print(f'load average {load} ({os.cpu_count()} CPUs)')
    print(f'node: {args.seconds:g} s wall after its first /diagnostics, real_time_factor '
          f'{args.real_time_factor:g}{", towing " + " ".join(args.tow) if args.tow else ""}, '
          f'ROS_DOMAIN_ID {args.domain}; Stepper: {args.simulated:g} s simulated in '
          f'{args.tick:g} s ticks', flush=True)

    rows = []
    with probe_node('node_speed_probe', args.domain) as probe:
        for path in args.files:
            node = measure_node(path, probe, args)
            spread = ('' if node['rtf_range'] is None else
                      f', range {node["rtf_range"][0]:.3g}-{node["rtf_range"][1]:.3g}')
            print(f'{path.name}: node r over {args.window:g} s windows min / median '
                  f'{window_summary(node["windows"])}, r = {node["rtf"]}{spread} over '
                  f'{node["messages"]} diagnostics, publishing {node["publishing"]} ms/tick, '
                  f'simulated time '
                  f'{node["sim_first"]} -> {node["sim_time"]} s, exit status {node["exit"]}; '
                  f'{floor_summary(node["floor"])}'
                  + (f' ({node["note"]})' if node['note'] else ''), flush=True)
            stepper = measure_stepper(path, args)
            print(f'{path.name}: Stepper {stepper["method"]} {stepper["rate"]:.3g} sim s/wall '
                  f's, {stepper["steps"]} steps'
                  + (f' ({stepper["note"]})' if stepper['note'] else ''), flush=True)
            rows.append((path.name, node, stepper))
    print()
    print(table(rows))
    return 0 if all(node['exit'] == 0 for _, node, _ in rows) else 1


if __name__ == '__main__':
    sys.exit(main())
