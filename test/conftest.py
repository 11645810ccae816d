"""
Configuration and fixtures of the project's tests, and their tiers.

Every test module says which tier it belongs to with ``pytestmark`` (:data:`TIERS`, the
markers of setup.cfg); a test without exactly one tier stops the collection.  ``make
test`` runs every tier, and the ``model`` tier again as plain Python
(``NUMBA_DISABLE_JIT=1``), in the parallel jobs of test/run.sh; ``pytest -m model`` (or
``simulation``, ``node``, ``packaging``) runs one.

The helpers that start the node and talk to it come from the package's pytest plugin,
:mod:`buoy_mooring_ros.testing` (its fixtures ``ros_probe``, ``mooring_node`` and
``ros_domain``; its functions are imported by the test modules).  The plugin is
registered by the installed package's entry point; it is loaded here too when the
package is importable without that entry point (a source tree on PYTHONPATH).
"""
from pathlib import Path

import pytest

PLUGIN = 'buoy_mooring_ros.testing'

TIERS = ('model', 'simulation', 'node', 'packaging')
"""The tiers, bottom up: the physics in-process; the ROS-free layers above it (parameters,
files, the simulation, the offline command); the node's modules and the node over DDS;
install, build, caches, import rules and linters."""


def pytest_configure(config):
    """Load the package's pytest plugin unless its entry point already did."""
    if not config.pluginmanager.has_plugin(PLUGIN):
        config.pluginmanager.import_plugin(PLUGIN)


def tier(item) -> str:
    """Return the tier of a test, or '' when it has not exactly one."""
    found = [name for name in TIERS if item.get_closest_marker(name) is not None]
    return found[0] if len(found) == 1 else ''


def pytest_collection_modifyitems(session, config, items):
    """
    Refuse tests that are not in exactly one of :data:`TIERS`; order them top tier first.

    The packaging and node tiers wait on processes (pip, colcon, numba compiling in them,
    nodes in real time), the lower ones compute in-process: run first, the long waits
    overlap the rest when pytest-xdist shares the modules out in this order (``make
    test``), and the short model tests fill the workers' ends.
    """
    untiered = sorted({item.nodeid.split('::')[0] for item in items if not tier(item)})
    if untiered:
        raise pytest.UsageError(
            'each test module needs exactly one tier, pytestmark = pytest.mark.<tier> with '
            f'<tier> one of {", ".join(TIERS)} (test/conftest.py): ' + ', '.join(untiered))
    items.sort(key=lambda item: -TIERS.index(tier(item)))   # stable: file order within


@pytest.fixture(scope='session')
def compiled_model() -> float:
    """
    Compile the model's kernels once (return the seconds it took).

    For the tests that start processes (the node, the offline command): their modules
    ask for it (``pytest.mark.usefixtures('compiled_model')``).  numba caches the kernels
    next to the modules imported, so that those processes load them instead of each
    compiling them again.  ``make test`` has compiled them when it installed the package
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
