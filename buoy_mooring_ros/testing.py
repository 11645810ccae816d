"""
A pytest plugin for tests that start ``mooring_node`` and talk to it over ROS 2.

Installed with the package and registered as the pytest plugin
``buoy_mooring_ros.testing`` (entry point ``pytest11``), so any pytest run in the same
environment has its fixtures; the package's own node tests use it too.  README.md has an
example test to copy.

Isolation: every test process claims a ``ROS_DOMAIN_ID`` of its own
(:func:`ros_domain_id`), and every node it starts and its probe use that domain with
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, so test runs on one machine never see each
other.  A node is started in a clean environment (:func:`clean_env`): the ros-jazzy-*
wheels re-execute Python at start-up with their own ``LD_LIBRARY_PATH`` and mark that
with ``_ROS_WHEELS_BOOTSTRAP_COMPLETE``; a child that inherited both would skip its own
start-up and might load another environment's libraries.

Fixtures:

- ``ros_probe``: an rclpy node (``test_probe``) in a fresh context on the test's domain;
- ``mooring_node``: ``mooring_node(params_file, *ros_args)`` starts the installed node and
  returns a :class:`NodeProcess`; every node started so is stopped with SIGINT after the
  test;
- ``ros_domain``: the test process's ``ROS_DOMAIN_ID``.

Helpers: :func:`running_node` and :func:`ros_context` (the same as context managers, for
fixtures of a wider scope), :func:`wait_for_message`, :class:`Recorder` (every message
of some topics), :func:`wait_matched` (before publishing an input), :func:`call` and
:func:`set_parameters` (services), :func:`shipped_params` and :func:`write_params`
(parameter files), :func:`stamp_seconds`, :func:`all_finite`.

rclpy is imported only inside the helpers, so loading the plugin costs nothing in a
pytest run that does not use it.  (One module of about 470 lines, half of them
docstrings: a plugin is the one module that its entry point names, and its users read
its helpers on one page.)
"""

import contextlib
import fcntl
import functools
import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import time
from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional

import pytest

PACKAGE = 'buoy_mooring_ros'
DOMAIN_IDS = range(1, 102)
"""ROS_DOMAIN_ID values that map to valid UDP ports on Linux with the default DDS settings."""
PASSED_THROUGH = ('PATH', 'HOME', 'USER', 'LANG', 'LC_ALL', 'TMPDIR', 'RMW_IMPLEMENTATION')
"""Variables that :func:`clean_env` keeps from the test's environment."""
ROS_SOURCED = ('AMENT_PREFIX_PATH', 'COLCON_PREFIX_PATH', 'LD_LIBRARY_PATH', 'PYTHONPATH',
               'ROS_DISTRO', 'ROS_PYTHON_VERSION', 'ROS_VERSION')
"""Variables of a sourced ROS 2 installation (apt, colcon), kept only outside the wheels."""
WHEELS_BOOTSTRAP = '_ROS_WHEELS_BOOTSTRAP_COMPLETE'
"""Set by the ros-jazzy-* wheels' start-up re-exec, together with LD_LIBRARY_PATH."""
START_TIMEOUT = 60.0
"""s: from a node's start to its first message (imports, compiled model, static solve)."""
MATCH_TIME = 1.0
"""s: a publisher sees a subscriber before the subscriber sees it; wait this long more."""
REMOVE = object()
"""Value for :func:`write_params` that leaves a parameter out."""

_held_locks: List[Any] = []   # open lock files of the claimed domain id, for the process


# ------------------------------------------------------------ environment
@functools.lru_cache(maxsize=None)
def ros_domain_id() -> int:
    """
    Return a ROS_DOMAIN_ID in 1..101 that no other test process holds.

    The search starts at an offset taken from the process id and claims the first id whose
    lock file (``<tmp>/buoy_mooring_ros_domain_<id>.lock``) it can lock; the lock is held
    until the process ends, so concurrent test runs on one machine never share a domain.
    The same id is returned for the whole test process.
    """
    start = os.getpid() % len(DOMAIN_IDS)
    for k in range(len(DOMAIN_IDS)):
        domain = DOMAIN_IDS[(start + k) % len(DOMAIN_IDS)]
        path = Path(tempfile.gettempdir()) / f'buoy_mooring_ros_domain_{domain}.lock'
        handle = open(path, 'a')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _held_locks.append(handle)
        return domain
    raise RuntimeError(f'all ROS domain ids {DOMAIN_IDS} are taken by other test processes')


def clean_env(**extra: str) -> Dict[str, str]:
    """
    Return a minimal environment for a ROS process started by a test.

    Keeps PATH, HOME, USER, LANG, LC_ALL, TMPDIR and RMW_IMPLEMENTATION, and sets
    ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and ``ROS_DOMAIN_ID`` from
    :func:`ros_domain_id`. Under the ros-jazzy-* wheels (a venv), ``LD_LIBRARY_PATH``,
    ``PYTHONPATH`` and ``_ROS_WHEELS_BOOTSTRAP_COMPLETE`` are dropped so that the child's
    own start-up sets its libraries again; under a sourced ROS 2 (apt) the variables of
    the sourced installation (``AMENT_PREFIX_PATH``, ``LD_LIBRARY_PATH``, ``PYTHONPATH``,
    ``ROS_DISTRO``, ...) are kept. ``extra`` entries are set last (e.g. ``PYTHONPATH=...``).
    """
    keep = PASSED_THROUGH
    if WHEELS_BOOTSTRAP not in os.environ:
        keep = keep + ROS_SOURCED
    env = {name: os.environ[name] for name in keep if name in os.environ}
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['ROS_DOMAIN_ID'] = str(ros_domain_id())
    env.update(extra)
    return env


def venv_executable(name: str) -> Path:
    """Return the path of console script ``name`` next to the running Python (venv bin/)."""
    return Path(sys.executable).parent / name


def installed_executable(name: str = 'mooring_node') -> Path:
    """
    Return the installed executable ``name`` of buoy_mooring_ros.

    The venv's console script (:func:`venv_executable`) when there is one (``make test``),
    else ``<prefix>/lib/buoy_mooring_ros/<name>`` of the prefix that the ament index
    names (``colcon test`` after ``colcon build``, where console scripts live there).
    """
    executable = venv_executable(name)
    if executable.exists():
        return executable
    return _prefix() / 'lib' / PACKAGE / name


def offline_command() -> list:
    """
    Return the command line of the offline command ``buoy-mooring-sim``.

    The installed script next to the running Python when there is one (``make test``),
    else the module run with ``-P``, so that the package is imported from ``sys.path``
    (``PYTHONPATH``, the venv) and not from the current directory.
    """
    script = venv_executable('buoy-mooring-sim')
    if script.exists():
        return [str(script)]
    return [sys.executable, '-P', '-m', 'buoy_mooring_ros.offline.cli']


def _prefix() -> Path:
    """Return the install prefix of the package: the venv, else the ament index's."""
    if (Path(sys.prefix) / 'share' / PACKAGE / 'package.xml').is_file():
        return Path(sys.prefix)
    from ament_index_python.packages import get_package_prefix

    return Path(get_package_prefix(PACKAGE))


def shipped_params(name: str = 'default.yaml') -> Path:
    """Return the installed parameter file ``share/buoy_mooring_ros/config/<name>``."""
    return _prefix() / 'share' / PACKAGE / 'config' / name


def write_params(directory, base, changes: Optional[Mapping[str, Any]] = None,
                 name: str = 'params.yaml') -> Path:
    """
    Write parameter file ``base`` with ``changes`` into ``directory``; return its path.

    ``base`` is a path or the name of a shipped file (:func:`shipped_params`);
    ``changes`` maps flat parameter names (``line.a1.length``) to values, or to
    :data:`REMOVE` to leave one out.
    """
    import yaml

    from buoy_mooring_ros.interface import parameter_files

    base = Path(base)
    params = parameter_files.load_parameter_file(
        base if base.is_file() else shipped_params(str(base)))
    for key, value in (changes or {}).items():
        if value is REMOVE:
            params.pop(key, None)
        else:
            params[key] = value
    path = Path(directory) / name
    path.write_text(yaml.safe_dump({'buoy_mooring': {'ros__parameters': params}}))
    return path


# ------------------------------------------------------------ the node
class NodeProcess:
    """A started node: the process, its combined stdout/stderr, and how to stop it."""

    def __init__(self, process: subprocess.Popen, log_path: Path) -> None:
        self.process = process
        self.log_path = log_path

    def output(self) -> str:
        """Return what the process has written to stdout and stderr so far."""
        return self.log_path.read_text(errors='replace')

    def running(self) -> bool:
        """Return whether the process has not exited yet."""
        return self.process.poll() is None

    def stop(self, timeout: float = 10.0) -> int:
        """
        Send SIGINT, wait up to ``timeout`` (s), then kill; return the exit status.

        An exit status of 0 is a clean shutdown; a negative one is the signal that ended
        it (-9 when it had to be killed).
        """
        if self.running():
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        return self.process.returncode


@contextlib.contextmanager
def running_node(params_file, *ros_args: str, executable=None, env=None,
                 stop_timeout: float = 10.0) -> Iterator[NodeProcess]:
    """
    Start ``mooring_node --ros-args --params-file PARAMS [ros_args...]``; stop it on exit.

    Parameters
    ----------
    params_file : str or Path
        Parameter file in the ``buoy_mooring: ros__parameters:`` layout.
    *ros_args : str
        More ``--ros-args`` arguments, e.g. ``'-p', 'real_time_factor:=0.0'`` or
        ``'-r', '__ns:=/buoy2'``.
    executable : str or Path, optional
        Program to start; default ``installed_executable('mooring_node')``.
    env : dict, optional
        Environment; default :func:`clean_env`.
    stop_timeout : float
        Seconds to wait after SIGINT before killing the process (s).

    Yields
    ------
    NodeProcess
        Call ``.stop()`` inside the ``with`` block to check the exit status; on leaving
        the block a node still running is stopped the same way. ``.output()`` returns its
        log (stdout and stderr), useful in assertion messages.

    """
    program = Path(executable) if executable else installed_executable('mooring_node')
    command = [str(program), '--ros-args', '--params-file', str(params_file), *ros_args]
    with tempfile.TemporaryDirectory(prefix='mooring_node_') as tmp:
        log_path = Path(tmp) / 'output.log'
        with open(log_path, 'w') as log:
            process = subprocess.Popen(
                command, env=clean_env() if env is None else env, stdin=subprocess.DEVNULL,
                stdout=log, stderr=subprocess.STDOUT)
        node = NodeProcess(process, log_path)
        try:
            yield node
        finally:
            node.stop(stop_timeout)


@contextlib.contextmanager
def ros_context() -> Iterator[Any]:
    """
    Initialise rclpy in the test process on :func:`ros_domain_id`, localhost only.

    Yields an ``rclpy.node.Node`` named ``test_probe`` in a fresh context; the node and
    the context are shut down on exit. Sets ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``
    in the test process's environment (read by rclpy at init). rclpy installs no signal
    handler, so Ctrl-C still stops pytest.
    """
    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    context = Context()
    rclpy.init(context=context, domain_id=ros_domain_id(),
               signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('test_probe', context=context)
    try:
        yield node
    finally:
        node.destroy_node()
        context.try_shutdown()


# ------------------------------------------------------------ talking to it
def wait_for_message(node, msg_type, topic: str, timeout: float = START_TIMEOUT,
                     process: Optional[NodeProcess] = None):
    """
    Return the first message of ``msg_type`` on ``topic``, waiting up to ``timeout`` (s).

    ``node`` is a probe (:func:`ros_context`); the subscription uses the default QoS
    (reliable, volatile, depth 10). With ``process`` (a :class:`NodeProcess`), waiting
    stops early when that process exits. Raises AssertionError naming the topic, the
    time waited and the process output when nothing arrives.
    """
    from rclpy.executors import SingleThreadedExecutor

    received: List[Any] = []
    subscription = node.create_subscription(msg_type, topic, received.append, 10)
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    start = time.monotonic()
    try:
        while not received and time.monotonic() - start < timeout:
            if process is not None and not process.running():
                break
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.remove_node(node)
        executor.shutdown()
        node.destroy_subscription(subscription)
    if not received:
        waited = time.monotonic() - start
        log = process.output() if process is not None else ''
        status = '' if process is None or process.running() else (
            f', process exited with {process.process.returncode}')
        raise AssertionError(
            f'no {msg_type.__name__} on {topic} within {waited:.1f} s{status}\n{log}')
    return received[0]


class Recorder:
    """Subscribe ``probe`` to ``topics`` {name: message type}; keep every message, in order."""

    def __init__(self, probe, topics: Mapping[str, Any], qos=10) -> None:
        from rclpy.executors import SingleThreadedExecutor

        self.probe = probe
        self.messages: Dict[str, List[Any]] = {topic: [] for topic in topics}
        self._subscriptions = [
            probe.create_subscription(kind, topic, self.messages[topic].append, qos)
            for topic, kind in topics.items()]
        self.executor = SingleThreadedExecutor(context=probe.context)
        self.executor.add_node(probe)

    def spin(self, seconds: float) -> None:
        """Process messages for ``seconds`` (s, wall)."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)

    def wait(self, predicate: Callable[[], Any], timeout: float,
             node: Optional[NodeProcess] = None, what: str = 'condition') -> None:
        """Spin until ``predicate()`` is true; fail after ``timeout`` (s) naming ``what``."""
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end:
                log = node.output() if node is not None else ''
                raise AssertionError(f'{what} not met within {timeout} s\n{log[-3000:]}')
            if node is not None and not node.running():
                raise AssertionError(f'node exited while waiting for {what}\n{node.output()}')
            self.executor.spin_once(timeout_sec=0.05)

    def wait_count(self, topic: str, count: int, timeout: float,
                   node: Optional[NodeProcess] = None) -> List[Any]:
        """Wait until ``count`` more messages arrived on ``topic``; return those."""
        start = len(self.messages[topic])
        self.wait(lambda: len(self.messages[topic]) >= start + count, timeout, node,
                  f'{count} messages on {topic}')
        return self.messages[topic][start:]

    def wait_quiet(self, topic: str, quiet: float, timeout: float,
                   node: Optional[NodeProcess] = None) -> int:
        """
        Wait until nothing came on ``topic`` for ``quiet`` (s, wall); return the count then.

        For a publisher that should have stopped (a paused or failed node): what it sent
        before is let arrive first, since messages on different topics are not ordered
        against each other (an ERROR on /diagnostics may come before the last poses).
        Quiet means also that nothing is waiting to be taken once the time is up (a
        process held off the CPU for longer than ``quiet`` is not quiet).  Fails after
        ``timeout`` (s) if the topic never goes quiet, or if ``node`` exits.
        """
        received = self.messages[topic]
        end = time.monotonic() + timeout
        count, since = len(received), time.monotonic()
        while True:
            self.executor.spin_once(timeout_sec=0.05)
            now = time.monotonic()
            if len(received) != count:
                count, since = len(received), now
            elif now - since >= quiet:
                self.executor.spin_once(timeout_sec=0.0)     # what is waiting to be taken
                if len(received) == count:
                    return count
                count, since = len(received), time.monotonic()
            if now > end:
                log = node.output() if node is not None else ''
                raise AssertionError(f'{topic} not quiet for {quiet:g} s within {timeout} s '
                                     f'({count} messages)\n{log[-3000:]}')
            if node is not None and not node.running():
                raise AssertionError(f'node exited while waiting for {topic} to go quiet\n'
                                     f'{node.output()}')

    def clear(self) -> None:
        """Forget the messages received so far."""
        for received in self.messages.values():
            received.clear()

    def close(self) -> None:
        """Destroy the subscriptions and the executor."""
        for subscription in self._subscriptions:
            self.probe.destroy_subscription(subscription)
        self.executor.remove_node(self.probe)
        self.executor.shutdown()


def _spin_until(probe, done: Callable[[], bool], timeout: float,
                recorder: Optional[Recorder] = None) -> None:
    """Spin ``probe`` (with ``recorder``'s executor if given) until ``done()`` or timeout."""
    from rclpy.executors import SingleThreadedExecutor

    executor = recorder.executor if recorder else SingleThreadedExecutor(context=probe.context)
    if recorder is None:
        executor.add_node(probe)
    try:
        end = time.monotonic() + timeout
        while not done() and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
    finally:
        if recorder is None:
            executor.remove_node(probe)
            executor.shutdown()


def wait_matched(probe, publisher, timeout: float = 10.0,
                 recorder: Optional[Recorder] = None) -> None:
    """
    Wait until the node subscribes to ``publisher`` (a probe's publisher of an input).

    A message published before both ends have matched is lost; after the publisher sees
    the subscriber this also waits :data:`MATCH_TIME`, for the other direction.
    """
    _spin_until(probe, lambda: publisher.get_subscription_count() > 0, timeout, recorder)
    assert publisher.get_subscription_count() > 0, (
        f'nothing subscribes to {publisher.topic_name} within {timeout} s')
    end = time.monotonic() + MATCH_TIME
    _spin_until(probe, lambda: time.monotonic() >= end, MATCH_TIME + 1.0, recorder)


def call(probe, kind, name: str, request, timeout: float = 60.0,
         recorder: Optional[Recorder] = None):
    """Call service ``name`` of type ``kind`` and return the response (fail on timeout)."""
    client = probe.create_client(kind, name)
    try:
        # Spun while the service is discovered, so that a recorder loses no message then.
        _spin_until(probe, client.service_is_ready, timeout, recorder)
        assert client.service_is_ready(), f'service {name} not available'
        future = client.call_async(request)
        _spin_until(probe, future.done, timeout, recorder)
        assert future.done(), f'no answer from {name} within {timeout} s'
        return future.result()
    finally:
        probe.destroy_client(client)


def set_parameters(probe, node_name: str, values: Mapping[str, Any],
                   recorder: Optional[Recorder] = None):
    """Set parameters of ``node_name`` over its set_parameters service; return the results."""
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter

    request = SetParameters.Request(parameters=[
        Parameter(name, value=value).to_parameter_msg() for name, value in values.items()])
    return call(probe, SetParameters, f'{node_name}/set_parameters', request,
                recorder=recorder).results


def stamp_seconds(header) -> float:
    """Return a header's stamp in seconds."""
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def all_finite(message) -> bool:
    """Return True when every float field of ``message`` (recursively) is finite."""
    if isinstance(message, float):
        return math.isfinite(message)
    if isinstance(message, (list, tuple)) or type(message).__name__ == 'array':
        return all(all_finite(value) for value in message)
    if hasattr(message, 'get_fields_and_field_types'):
        return all(all_finite(getattr(message, field))
                   for field in message.get_fields_and_field_types())
    return True


# ------------------------------------------------------------ fixtures
@pytest.fixture
def ros_domain() -> int:
    """Return this test process's ROS_DOMAIN_ID (:func:`ros_domain_id`)."""
    return ros_domain_id()


@pytest.fixture
def ros_probe():
    """Yield a probe node in a fresh rclpy context on the test's domain (:func:`ros_context`)."""
    with ros_context() as probe:
        yield probe


@pytest.fixture
def mooring_node():
    """
    Return ``start(params_file=shipped default.yaml, *ros_args, **options)``.

    ``start`` starts the installed node (:func:`running_node`, same arguments) and
    returns its :class:`NodeProcess`; the nodes still running after the test are stopped
    with SIGINT.
    """
    with contextlib.ExitStack() as nodes:
        def start(params_file=None, *ros_args: str, **options) -> NodeProcess:
            return nodes.enter_context(running_node(
                params_file if params_file is not None else shipped_params(), *ros_args,
                **options))
        yield start
