"""
Configuration and fixtures of the project's tests.

The helpers that start the node and talk to it come from the package's pytest plugin,
:mod:`buoy_mooring_ros.testing` (its fixtures ``ros_probe``, ``mooring_node`` and
``ros_domain``; its functions are imported by the test modules).  The plugin is
registered by the installed package's entry point; it is loaded here too when the
package is importable without that entry point (a source tree on PYTHONPATH).
"""
from pathlib import Path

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

    numba caches them next to the modules imported, so that the processes the tests
    start (the node, the offline command) load them instead of each compiling them
    again.  ``make test`` has compiled them when it installed the package
    (:mod:`buoy_mooring_ros.warm_up`); a run of pytest after an install made otherwise
    compiles them here, before any test waits for a process to answer.
    """
    from buoy_mooring_ros.warm_up import compile_kernels

    return compile_kernels(Path(__file__).resolve().parents[1] / 'config' / 'default.yaml')


@pytest.fixture(scope='session')
def repo() -> Path:
    """Return the root of the repository."""
    return Path(__file__).resolve().parents[1]


@pytest.fixture(scope='session')
def config_dir(repo) -> Path:
    """Return the repository's config/ (the shipped parameter files)."""
    return repo / 'config'
