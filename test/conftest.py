"""
Configuration and fixtures of the project's tests.

The helpers that start the node and talk to it come from the package's pytest plugin,
:mod:`buoy_mooring_ros.testing` (its fixtures ``ros_probe``, ``mooring_node`` and
``ros_domain``; its functions are imported by the test modules).  The plugin is
registered by the installed package's entry point; it is loaded here too when the
package is importable without that entry point (a source tree on PYTHONPATH).
"""
from pathlib import Path
import time

import pytest

PLUGIN = 'buoy_mooring_ros.testing'


def pytest_configure(config):
    """Load the package's pytest plugin unless its entry point already did."""
    if not config.pluginmanager.has_plugin(PLUGIN):
        config.pluginmanager.import_plugin(PLUGIN)


@pytest.fixture(scope='session', autouse=True)
def compiled_model() -> float:
    """
    Compile the model's kernels once, before any test (return the seconds it took).

    numba caches them next to the installed modules, so that the processes the tests
    start (the node, the offline command) load them instead of each compiling them
    again: on a fresh install the first compile takes minutes on 2 cores, longer than a
    test waits for a process to answer.  Under ``NUMBA_DISABLE_JIT=1`` it costs ~1 s.
    """
    from buoy_mooring_ros.model import config
    from buoy_mooring_ros.simulation import Simulation

    start = time.monotonic()
    sim = Simulation(config.load_system(Path(__file__).resolve().parents[1] / 'config'
                                        / 'default.yaml'))
    sim.advance(0.02)
    return time.monotonic() - start


@pytest.fixture(scope='session')
def repo() -> Path:
    """Return the root of the repository."""
    return Path(__file__).resolve().parents[1]


@pytest.fixture(scope='session')
def config_dir(repo) -> Path:
    """Return the repository's config/ (the shipped parameter files)."""
    return repo / 'config'
