"""
README's `make run` from a fresh clone, in a venv with the oldest supported pip.

Debian 12's python3.11 makes venvs with pip 23.0.1, which installs a project without
pyproject.toml by the legacy ``setup.py install`` unless told otherwise; that put the
console scripts in lib/ only and `make run` failed with exit status 127 while `make
test` passed.  Here the Makefile makes the venv of a copy of the repository (the files
that a clone of the working tree has: tracked and new files, not the ignored ones such
as .venv), pip is set back to 23.0.1 in it, and then the README's command runs as
written: it must install everything, start the node and publish ``buoy/pose``, and stop
on SIGINT.  It downloads the run-time wheels from the package index: minutes.
"""
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

import pytest

from buoy_mooring_ros.testing import clean_env
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import wait_for_message

pytestmark = pytest.mark.packaging

OLDEST_PIP = '23.0.1'
"""pip of Debian 12's python3.11 venvs: the oldest one that the set-up supports."""
RUN_TIMEOUT = 900.0     # s: dependencies from the index, a wheel, numba compiling the model
PASSED_TO_PIP = ('SSL_CERT_FILE', 'REQUESTS_CA_BUNDLE', 'http_proxy', 'https_proxy',
                 'no_proxy', 'HTTP_PROXY', 'HTTPS_PROXY', 'NO_PROXY')
"""The machine's settings for reaching the package index (besides the PIP_* ones)."""


class _Unavailable(Exception):
    pass


def clone_files(repo: Path):
    """Return the files of a clone of the working tree ``repo`` (tracked and new ones)."""
    if shutil.which('git') is None or not (repo / '.git').exists():
        raise _Unavailable('not a git checkout')
    listed = subprocess.run(
        ['git', '-C', str(repo), 'ls-files', '-z', '--cached', '--others',
         '--exclude-standard'], capture_output=True, check=True).stdout.decode()
    return [name for name in listed.split('\0') if name and (repo / name).is_file()]


def fresh_clone(repo: Path, target: Path) -> Path:
    """Copy the files of a clone of ``repo`` to ``target``; return it."""
    for name in clone_files(repo):
        destination = target / name
        destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(repo / name, destination)
    return target


def make_env() -> dict:
    """Return the environment of the `make` commands: clean, plus the index settings."""
    env = clean_env()
    env.update({name: value for name, value in os.environ.items()
                if name.startswith('PIP_') or name in PASSED_TO_PIP})
    return env


@pytest.mark.slow
@pytest.mark.timeout(RUN_TIMEOUT + 300.0)
@pytest.mark.skipif(shutil.which('make') is None, reason='make not installed')
@pytest.mark.skipif(sys.prefix == sys.base_prefix, reason='the venv route only (make test)')
def test_make_run_from_a_fresh_clone_with_the_oldest_pip(repo, tmp_path):
    from geometry_msgs.msg import PoseStamped

    try:
        clone = fresh_clone(repo, tmp_path / 'clone')
    except _Unavailable as reason:
        pytest.skip(str(reason))
    env = make_env()
    python = getattr(sys, '_base_executable', sys.executable)
    subprocess.run(['make', '--no-print-directory', '.venv/bin/python', f'PYTHON={python}'],
                   cwd=clone, env=env, stdin=subprocess.DEVNULL, check=True, timeout=300)
    venv_python = clone / '.venv' / 'bin' / 'python'
    subprocess.run([str(venv_python), '-m', 'pip', 'install', '--quiet',
                    f'pip=={OLDEST_PIP}'], env=env, stdin=subprocess.DEVNULL, check=True,
                   timeout=300)
    version = subprocess.run([str(venv_python), '-m', 'pip', '--version'], env=env,
                             capture_output=True, text=True, check=True).stdout
    assert version.startswith(f'pip {OLDEST_PIP} '), version

    log_path = tmp_path / 'make_run.log'
    with open(log_path, 'w') as log:
        # The README's command, in a process group of its own: SIGINT reaches make and
        # the node as Ctrl-C would.
        process = subprocess.Popen(['make', 'run'], cwd=clone, env=env,
                                   stdin=subprocess.DEVNULL, stdout=log,
                                   stderr=subprocess.STDOUT, start_new_session=True)
    try:
        with ros_context() as probe:
            start = time.monotonic()
            received = None
            while received is None and process.poll() is None:
                try:
                    received = wait_for_message(probe, PoseStamped, 'buoy/pose', 10.0)
                except AssertionError:
                    assert time.monotonic() - start < RUN_TIMEOUT, (
                        f'no buoy/pose within {RUN_TIMEOUT} s\n{log_path.read_text()}')
        output = log_path.read_text()
        assert received is not None, (
            f'make run exited with {process.returncode}\n{output}')
        assert received.header.frame_id == 'world'
        assert (clone / '.venv' / 'bin' / 'mooring_node').is_file()
        assert (clone / '.venv' / 'lib' / 'buoy_mooring_ros' / 'mooring_node').is_file()
        assert 'setup.py install' not in output, output
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGINT)
            try:
                process.wait(30.0)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
        shutil.rmtree(clone, ignore_errors=True)   # its .venv is most of a gigabyte
    assert 'simulating a buoy' in log_path.read_text()
