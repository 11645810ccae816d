"""
Start-up of the installed node: wall seconds from starting it to its first ``buoy/pose``.

Issue 10's targets: the first start after an install within 20 s, later starts within 3 s
to the first ``buoy/pose``.  Per parameter file (``--files``; default ``default.yaml``
and §11), the installed ``mooring_node`` (as ``node_speed.py`` finds it) is started
``--runs`` times, each time from ``Popen`` until a probe that subscribed before the start
receives its first ``buoy/pose`` (so Python's start, the imports and DDS discovery are
counted, as a user's ``ros2 topic echo`` sees it); the node is then stopped with SIGINT.
The node's own log line "model ready in X s" (the simulation built: model, start state
and the compiled kernels loaded, or compiled) is reported beside it.

``--cold`` first deletes the numba cache of the installed package (the ``*.nbi`` and
``*.nbc`` files under its directory), so that the first start compiles every kernel, as
the first start after an install built without them (``BUOY_MOORING_ROS_COMPILE=0``, or a
build whose Python could not import numba; setup.py); that start writes the cache again,
and the later starts load it.  Its first run waits up to ``--cold-timeout`` seconds.

Another installation than the venv's: ``--colcon-prefix PREFIX`` starts a colcon install's
node (``PREFIX`` is ``install/buoy_mooring_ros``; its site-packages go on the node's
``PYTHONPATH``, as sourcing ``install/setup.bash`` does), ``--venv DIR`` another venv's
(``DIR/bin/mooring_node``).  ``--fresh`` says in the table that the first start is the first
since that install, which then compiled (or shipped) the kernels itself: run it right after
``colcon build`` or ``pip install .``.

Run from the repository root after ``make test`` (which installs the node in .venv):
``.venv/bin/python bench/startup.py [--cold] [--markdown PATH]``.
"""
import argparse
import os
from pathlib import Path
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))

import node_speed  # noqa: E402
import report  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
FILES = ('default.yaml', 'paper_11_three_lines_in_waves.yaml')
READY = re.compile(r'model ready in ([0-9.]+) s')
"""The node's log line once its model is built and the kernels are loaded."""


PACKAGE = 'buoy_mooring_ros'


def colcon_site_packages(prefix: Path) -> Path:
    """Return the directory of a colcon install ``prefix`` that holds the package."""
    return next(prefix.glob(f'lib/python*/site-packages/{PACKAGE}/__init__.py')).parent.parent


def installed_package(args: argparse.Namespace) -> Path:
    """Return the directory of the buoy_mooring_ros package that the node imports."""
    if args.colcon_prefix:
        return colcon_site_packages(args.colcon_prefix) / PACKAGE
    python = args.venv / 'bin' / 'python' if args.venv else Path(sys.executable)
    code = 'import buoy_mooring_ros, os; print(os.path.dirname(buoy_mooring_ros.__file__))'
    done = subprocess.run([str(python), '-P', '-c', code], capture_output=True, text=True,
                          check=True, cwd=tempfile.gettempdir())
    return Path(done.stdout.strip())


def node_command(args: argparse.Namespace) -> tuple:
    """Return the node's executable and its environment (``--colcon-prefix``, ``--venv``)."""
    env = node_speed.node_env(args.domain)
    if args.colcon_prefix:
        env['PYTHONPATH'] = os.pathsep.join(
            filter(None, [str(colcon_site_packages(args.colcon_prefix)),
                          env.get('PYTHONPATH')]))
        env['AMENT_PREFIX_PATH'] = os.pathsep.join(
            filter(None, [str(args.colcon_prefix), env.get('AMENT_PREFIX_PATH')]))
        return args.colcon_prefix / 'lib' / PACKAGE / 'mooring_node', env
    if args.venv:
        return args.venv / 'bin' / 'mooring_node', env
    return node_speed.node_executable(), env


def clear_cache(package: Path) -> int:
    """Delete numba's cache files under ``package``; return how many were deleted."""
    files = [*package.rglob('*.nbi'), *package.rglob('*.nbc')]
    for path in files:
        path.unlink()
    return len(files)


def first_pose(path: Path, probe, args, timeout: float) -> dict:
    """
    Start the node on ``path``; return the wall seconds to its first ``buoy/pose``.

    Keys: ``pose`` (s, None if none came within ``timeout``), ``ready`` (s, from the log
    line, or None), ``exit`` (exit status after SIGINT), ``note``.
    """
    from geometry_msgs.msg import PoseStamped
    from rclpy.executors import SingleThreadedExecutor

    received = []
    subscription = probe.create_subscription(PoseStamped, 'buoy/pose',
                                             lambda message: received.append(time.monotonic()),
                                             10)
    executor = SingleThreadedExecutor(context=probe.context)
    executor.add_node(probe)
    executable, env = node_command(args)
    command = [str(executable), '--ros-args', '--params-file', str(path)]
    result = {'pose': None, 'ready': None, 'exit': None, 'note': ''}
    with tempfile.TemporaryDirectory(prefix='startup_') as tmp:
        log_path = Path(tmp) / 'output.log'
        with open(log_path, 'w') as log:
            start = time.monotonic()
            process = subprocess.Popen(command, env=env,
                                       stdin=subprocess.DEVNULL, stdout=log,
                                       stderr=subprocess.STDOUT)
        try:
            while (not received and process.poll() is None
                   and time.monotonic() - start < timeout):
                executor.spin_once(timeout_sec=0.01)
            if received:
                result['pose'] = received[0] - start
            elif process.poll() is not None:
                result['note'] = f'exited early with status {process.returncode}'
            else:
                result['note'] = f'no buoy/pose within {timeout:g} s'
        finally:
            result['exit'] = node_speed.stop(process, args.stop_timeout)
            executor.remove_node(probe)
            executor.shutdown()
            probe.destroy_subscription(subscription)
        ready = READY.search(log_path.read_text(errors='replace'))
    if ready:
        result['ready'] = float(ready.group(1))
    return result


def fmt(value) -> str:
    """Return seconds with two decimals, or 'n/a'."""
    return 'n/a' if value is None else f'{value:.2f}'


def parse_args(argv=None) -> argparse.Namespace:
    """Return the command-line options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--files', nargs='+', type=Path,
                        default=[REPO / 'config' / name for name in FILES])
    parser.add_argument('--runs', type=int, default=5, help='starts per file')
    parser.add_argument('--cold', action='store_true',
                        help="delete the installed package's numba cache first")
    parser.add_argument('--fresh', action='store_true',
                        help='the first start is the first since the install (no --cold)')
    where = parser.add_mutually_exclusive_group()
    where.add_argument('--colcon-prefix', type=Path, default=None,
                       help="a colcon install's install/buoy_mooring_ros to start the node of")
    where.add_argument('--venv', type=Path, default=None,
                       help='another venv to start the node of (DIR/bin/mooring_node)')
    parser.add_argument('--timeout', type=float, default=60.0,
                        help='wall seconds to wait for the first buoy/pose of a warm start')
    parser.add_argument('--cold-timeout', type=float, default=600.0,
                        help='the same for the compiling start (--cold)')
    parser.add_argument('--domain', type=int, default=88, help='ROS_DOMAIN_ID (default 88)')
    parser.add_argument('--stop-timeout', type=float, default=15.0,
                        help='wall seconds after SIGINT before the node is killed')
    parser.add_argument('--markdown', type=Path, default=None,
                        help='also write the table to this Markdown file')
    return parser.parse_args(argv)


def main(argv=None) -> int:
    """Run the starts and print the table; return 1 if a start failed."""
    args = parse_args(argv)
    argv = sys.argv[1:] if argv is None else argv
    head = report.header('Start-up of the node (bench/startup.py)', [sys.argv[0], *argv])
    print(head, flush=True)
    if args.cold:
        package = installed_package(args)
        print(f'# deleted {clear_cache(package)} numba cache files under {package}', flush=True)

    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    context = Context()
    rclpy.init(context=context, domain_id=args.domain,
               signal_handler_options=SignalHandlerOptions.NO)
    probe = rclpy.create_node('startup_probe', context=context)
    rows, failed, cold, fresh = [], False, args.cold, args.fresh
    try:
        for path in args.files:
            for run in range(1, args.runs + 1):
                kind = ('first after install (compiles)' if cold
                        else 'first after install' if fresh else 'cached')
                result = first_pose(path, probe, args,
                                    args.cold_timeout if cold or fresh else args.timeout)
                cold = fresh = False
                failed = failed or result['pose'] is None or result['exit'] != 0
                rows.append([path.name, run, kind, fmt(result['pose']), fmt(result['ready']),
                             result['exit'], result['note']])
                print(f'# {path.name} run {run} ({kind}): first buoy/pose after '
                      f'{fmt(result["pose"])} s, model ready in {fmt(result["ready"])} s, '
                      f'exit {result["exit"]} {result["note"]}', flush=True)
    finally:
        probe.destroy_node()
        context.try_shutdown()
    text = '\n\n'.join([head, report.table(
        ['file', 'run', 'start', 'first buoy/pose (s)', "node's 'model ready in' (s)",
         'exit status', 'note'], rows)]) + '\n'
    print(text)
    if args.markdown:
        report.write_markdown(args.markdown, text, 'startup.py')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
