"""
Packaging: the colcon install space, the venv as a ROS prefix, the Python version check.

The colcon build runs once per module in a temporary workspace (``--base-paths`` pointing
at this repository), so nothing is written into the source tree.  The build compiles the
model's kernels into the install (setup.py's ``build_py``), and the installed package
loads them from there instead of compiling.
"""
import importlib.metadata
import math
import os
from pathlib import Path
import re
import shutil
import subprocess
import sys
import tarfile
from types import SimpleNamespace
import xml.etree.ElementTree as ElementTree

import pytest

from buoy_mooring_ros.interface import topics
from buoy_mooring_ros.model.kernel_cache import source_digest
from buoy_mooring_ros.testing import clean_env
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import wait_for_message

pytestmark = pytest.mark.packaging

PACKAGE = 'buoy_mooring_ros'
REPO = Path(__file__).resolve().parents[1]
EXECUTABLES = ('mooring_node', 'buoy-mooring-sim')
INDEX_MARKER = Path('share/ament_index/resource_index/packages') / PACKAGE
SUPPORTED_PYTHONS = ((3, 11), (3, 12))
IN_VENV = sys.prefix != sys.base_prefix
VENV_BIN = Path(sys.executable).parent
COLCON_TIMEOUT = 600.0  # s: the build compiles the model (68 s at load 4.7 on the shared
# 2-core machine; the warm-up took up to 372 s at load 10, docs/benchmarks.md)
COLCON_TEST_TIMEOUT = COLCON_TIMEOUT + 60.0  # s, pytest-timeout of the first test, which builds
POSE_TIMEOUT = 300.0  # s, process start to the first buoy/pose: an install without the
# cached kernels compiles the model (measured 163 s for a colcon install that did not
# compile, on the shared 2-core machine at load 3.9)
LOAD_TIMEOUT = POSE_TIMEOUT  # s, the warm-up on the installed cache: long enough that a
# cache miss shows as compiled kernels, not as a timeout
CACHE_LOG = re.compile(r"\[cache\] data (loaded from|saved to) '([^']+)'")
"""numba's log of a cached kernel read or written (NUMBA_DEBUG_CACHE=1, numba.core.caching)."""

needs_venv = pytest.mark.skipif(not IN_VENV, reason='the venv route only (make test)')


@pytest.fixture(scope='module')
def colcon_install(tmp_path_factory):
    """Build the package with colcon in a temporary workspace; return its paths."""
    search_path = os.pathsep.join([str(VENV_BIN), os.environ.get('PATH', '')])
    colcon = shutil.which('colcon', path=search_path)
    assert colcon, 'colcon not found (the venv route installs it from requirements-test.txt)'
    workspace = tmp_path_factory.mktemp('colcon_ws')
    repo_before = sorted(path.name for path in REPO.iterdir())
    result = subprocess.run(
        [colcon, '--log-base', str(workspace / 'log'), 'build',
         '--base-paths', str(REPO),
         '--build-base', str(workspace / 'build'),
         '--install-base', str(workspace / 'install'),
         '--event-handlers', 'console_cohesion+'],
        cwd=workspace, stdin=subprocess.DEVNULL, capture_output=True, text=True,
        timeout=COLCON_TIMEOUT)
    assert result.returncode == 0, f'colcon build failed:\n{result.stdout}\n{result.stderr}'
    prefix = workspace / 'install' / PACKAGE
    return SimpleNamespace(
        prefix=prefix,
        site_packages=next(prefix.glob(f'**/{PACKAGE}/__init__.py')).parent.parent,
        repo_before=repo_before,
        repo_after=sorted(path.name for path in REPO.iterdir()))


@pytest.mark.timeout(COLCON_TEST_TIMEOUT)
def test_colcon_install_space_has_package_files(colcon_install):
    prefix = colcon_install.prefix
    share = prefix / 'share' / PACKAGE
    assert (share / 'package.xml').is_file()
    assert (prefix / INDEX_MARKER).is_file()
    config_files = sorted(path.name for path in (REPO / 'config').glob('*.yaml'))
    assert 'default.yaml' in config_files
    installed = sorted(path.name for path in (share / 'config').glob('*.yaml'))
    assert installed == config_files


@pytest.mark.timeout(COLCON_TEST_TIMEOUT)
def test_colcon_installs_console_scripts_where_ros2_run_looks(colcon_install):
    for name in EXECUTABLES:
        executable = colcon_install.prefix / 'lib' / PACKAGE / name
        assert executable.is_file(), f'{executable} missing'
        assert os.access(executable, os.X_OK), f'{executable} not executable'
        # setuptools' console script, not the wheel-only copy from scripts/ (setup.py).
        assert executable.read_text() != (REPO / 'scripts' / name).read_text()


@pytest.mark.timeout(COLCON_TEST_TIMEOUT)
def test_colcon_build_leaves_source_tree_clean(colcon_install):
    assert colcon_install.repo_after == colcon_install.repo_before


@pytest.mark.timeout(COLCON_TEST_TIMEOUT)
def test_colcon_install_loads_the_kernels_it_was_built_with(colcon_install, tmp_path):
    package = colcon_install.site_packages / PACKAGE
    cache = package / 'model' / '__pycache__'
    shipped = sorted(path.name for path in cache.glob('*.nbc'))
    assert shipped, f'the build left no compiled kernels in {cache}'
    assert (cache / 'kernels.sha256').read_text() == source_digest(package / 'model')
    env = clean_env(NUMBA_DEBUG_CACHE='1')
    env['PYTHONPATH'] = os.pathsep.join(
        filter(None, [str(colcon_install.site_packages), env.get('PYTHONPATH')]))
    params = colcon_install.prefix / 'share' / PACKAGE / 'config' / 'default.yaml'
    result = subprocess.run([sys.executable, '-P', '-m', f'{PACKAGE}.warm_up', str(params)],
                            cwd=tmp_path, env=env, stdin=subprocess.DEVNULL,
                            capture_output=True, text=True, timeout=LOAD_TIMEOUT)
    assert result.returncode == 0, result.stdout + result.stderr
    log = CACHE_LOG.findall(result.stdout)
    saved = [path for kind, path in log if kind == 'saved to']
    loaded = {Path(path) for kind, path in log if kind == 'loaded from'}
    # A kernel loaded from the cache holds its callees: those are not loaded on their own.
    assert saved == [], 'compiled instead of loading the shipped cache'
    assert {path.parent for path in loaded} == {cache}
    assert {path.name for path in loaded} <= set(shipped)
    assert any(path.name.startswith('rosenbrock.advance-') for path in loaded), loaded


@pytest.mark.timeout(max(COLCON_TEST_TIMEOUT, POSE_TIMEOUT + 120.0))
def test_colcon_installed_node_publishes_pose_and_stops_on_sigint(colcon_install):
    from geometry_msgs.msg import PoseStamped

    prefix = colcon_install.prefix
    env = clean_env()
    # What sourcing install/setup.bash adds for this package.
    env['PYTHONPATH'] = os.pathsep.join(
        filter(None, [str(colcon_install.site_packages), env.get('PYTHONPATH')]))
    env['AMENT_PREFIX_PATH'] = os.pathsep.join(
        filter(None, [str(prefix), env.get('AMENT_PREFIX_PATH')]))
    params = prefix / 'share' / PACKAGE / 'config' / 'default.yaml'
    with ros_context() as probe, running_node(
            params, executable=prefix / 'lib' / PACKAGE / 'mooring_node', env=env) as node:
        pose = wait_for_message(probe, PoseStamped, 'buoy/pose', POSE_TIMEOUT, node)
        status = node.stop()
    assert status == 0, f'exit status {status} after SIGINT\n{node.output()}'
    assert pose.header.frame_id == 'world'
    q = pose.pose.orientation
    assert math.isclose(math.hypot(q.x, q.y, q.z, q.w), 1.0, rel_tol=1e-6)


def test_sdist_has_what_its_wheel_build_needs(tmp_path):
    # A wheel built from the sdist (pip install buoy_mooring_ros-0.1.0.tar.gz) installs the
    # ros2-run copies of scripts/ and compiles the model on config/default.yaml (setup.py).
    source = tmp_path / 'source'
    shutil.copytree(REPO, source, ignore=shutil.ignore_patterns(
        '.git', '.venv', 'build', 'install', 'log', '*.egg-info', '__pycache__', '.pytest_cache'))
    result = subprocess.run([sys.executable, 'setup.py', '-q', 'sdist', '-d', str(tmp_path)],
                            cwd=source, stdin=subprocess.DEVNULL, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    (sdist,) = tmp_path.glob(f'{PACKAGE}-*.tar.gz')
    with tarfile.open(sdist) as archive:
        names = {name.split('/', 1)[-1] for name in archive.getnames()}
    needed = {'setup.py', 'config/default.yaml', *(f'scripts/{name}' for name in EXECUTABLES)}
    assert needed - names == set()


@needs_venv
def test_venv_prefix_has_ros_run_executables():
    prefix = Path(sys.prefix)
    assert (prefix / INDEX_MARKER).is_file()
    assert (prefix / 'share' / PACKAGE / 'package.xml').is_file()
    for name in EXECUTABLES:
        executable = prefix / 'lib' / PACKAGE / name
        assert executable.is_file(), f'{executable} missing'
        assert os.access(executable, os.X_OK), f'{executable} not executable'
        assert executable.read_text() == (REPO / 'scripts' / name).read_text()


@needs_venv
def test_venv_prefix_found_by_ament_index(monkeypatch):
    from ament_index_python.packages import get_package_prefix
    from ament_index_python.packages import get_package_share_directory

    monkeypatch.setenv('AMENT_PREFIX_PATH', sys.prefix)
    assert Path(get_package_prefix(PACKAGE)) == Path(sys.prefix)
    assert Path(get_package_share_directory(PACKAGE)) == Path(sys.prefix) / 'share' / PACKAGE


@needs_venv
def test_venv_ros_run_copy_starts_node_with_installed_params():
    from geometry_msgs.msg import PoseStamped

    prefix = Path(sys.prefix)
    # What `ros2 run` needs: the venv's bin on PATH (for `#!/usr/bin/env python3`).
    env = clean_env()
    env['PATH'] = os.pathsep.join([str(VENV_BIN), env.get('PATH', '')])
    env['AMENT_PREFIX_PATH'] = sys.prefix
    params = prefix / 'share' / PACKAGE / 'config' / 'default.yaml'
    with ros_context() as probe, running_node(
            params, executable=prefix / 'lib' / PACKAGE / 'mooring_node', env=env) as node:
        wait_for_message(probe, PoseStamped, 'buoy/pose', POSE_TIMEOUT, node)
        status = node.stop()
    assert status == 0, f'exit status {status} after SIGINT\n{node.output()}'


def test_package_xml_matches_installed_distribution():
    root = ElementTree.parse(REPO / 'package.xml').getroot()
    assert root.get('format') == '3'
    assert root.findtext('name') == PACKAGE
    assert root.findtext('export/build_type') == 'ament_python'
    assert root.findtext('version') == importlib.metadata.version(PACKAGE)


ROSDEP_KEYS = {'yaml': 'python3-yaml', 'numpy': 'python3-numpy', 'scipy': 'python3-scipy',
               'numba': 'python3-numba', 'matplotlib': 'python3-matplotlib',
               'pytest': 'python3-pytest', 'rosbags': 'python3-rosbags-pip',
               'distributed': 'python3-distributed', 'pyarrow': 'python3-pyarrow'}
"""rosdep keys of the Python modules whose key is not the module's name."""


def imported_modules(paths) -> set:
    """Return the top-level names of the modules that the files ``paths`` import."""
    import ast

    names = set()
    for path in paths:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names.update(alias.name.split('.')[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names.add(node.module.split('.')[0])
    return names - set(sys.stdlib_module_names) - {PACKAGE}


def test_package_xml_declares_every_package_the_code_imports():
    root = ElementTree.parse(REPO / 'package.xml').getroot()
    declared = {element.text for element in root.iter()
                if element.tag in ('depend', 'exec_depend', 'test_depend')}
    sources = sorted((REPO / PACKAGE).rglob('*.py')) + sorted((REPO / 'launch').glob('*.py'))
    needed = {ROSDEP_KEYS.get(name, name) for name in imported_modules(sources)}
    # The node loads the message types of its topics by name (ros/render.py).
    needed |= {topic.type.split('/')[0] for topic in topics.TOPICS}
    assert needed - declared == set(), 'imported but not declared in package.xml'
    unused = declared - needed - {'ament_flake8', 'ament_pep257', 'python3-pytest-timeout'}
    assert unused == set(), 'declared in package.xml but imported nowhere'


def test_python_version_is_supported():
    version = sys.version_info[:2]
    assert version in SUPPORTED_PYTHONS, (
        f'Python {version[0]}.{version[1]}: buoy_mooring_ros is set up and tested with '
        'Python 3.11 or 3.12 (the versions of the ros-jazzy-* wheels)')


@pytest.mark.skipif(shutil.which('make') is None, reason='make not installed')
def test_make_refuses_unsupported_python_naming_working_versions(tmp_path):
    fake = tmp_path / 'python3.13'
    fake.write_text('#!/bin/sh\nexit 1\n')
    fake.chmod(0o755)
    result = subprocess.run(
        ['make', '--no-print-directory', '-s', '-C', str(REPO), 'check-python',
         f'PYTHON={fake}'],
        stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
    assert result.returncode != 0
    assert 'Python 3.11 or 3.12' in result.stderr, result.stderr
    accepted = subprocess.run(
        ['make', '--no-print-directory', '-s', '-C', str(REPO), 'check-python',
         f'PYTHON={sys.executable}'],
        stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
    assert accepted.returncode == 0, accepted.stderr
    assert accepted.stdout.strip() == sys.executable
