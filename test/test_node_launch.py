"""
Launch file and RViz configuration shipped with the node.

``launch`` and ``launch_ros`` come with a ROS 2 installation, not with the venv's
wheels (the package registry has no ros-jazzy-launch or ros-jazzy-launch-ros wheel;
PyPI's ``launch`` is an unrelated project): the launch description is built and run only
where they can be imported; the checks of the file's text run everywhere.
"""
import ast
import importlib.util
import os
from pathlib import Path
import sys

import pytest
import yaml

pytestmark = pytest.mark.node

REPO = Path(__file__).resolve().parents[1]
LAUNCH_FILE = REPO / 'launch' / 'buoy_mooring.launch.py'
RVIZ_FILE = REPO / 'rviz' / 'buoy_mooring.rviz'
PACKAGE = 'buoy_mooring_ros'


def launch_available() -> bool:
    return all(importlib.util.find_spec(name) is not None for name in ('launch', 'launch_ros'))


def test_launch_file_starts_mooring_node_with_a_params_file_argument():
    tree = ast.parse(LAUNCH_FILE.read_text())
    functions = {node.name for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)}
    assert 'generate_launch_description' in functions
    strings = {node.value for node in ast.walk(tree)
               if isinstance(node, ast.Constant) and isinstance(node.value, str)}
    assert {'params_file', 'mooring_node', 'buoy_mooring', 'default.yaml', 'config'} <= strings
    assert {'namespace', 'rviz', 'use_sim_time', 'publish_clock', 'rviz2',
            'buoy_mooring.rviz'} <= strings
    assert 'mooring_node = buoy_mooring_ros.ros.node:main' in (REPO / 'setup.py').read_text()


@pytest.mark.skipif(not launch_available(),
                    reason='launch and launch_ros are not installed (ROS 2 from apt has them)')
def test_launch_description_builds(monkeypatch):
    from launch import LaunchDescription
    from launch.actions import DeclareLaunchArgument

    monkeypatch.setenv('AMENT_PREFIX_PATH', os.pathsep.join(
        filter(None, [sys.prefix, os.environ.get('AMENT_PREFIX_PATH')])))
    spec = importlib.util.spec_from_file_location('buoy_mooring_launch', LAUNCH_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    description = module.generate_launch_description()
    assert isinstance(description, LaunchDescription)
    arguments = {a.name: a for a in description.entities if isinstance(a, DeclareLaunchArgument)}
    assert set(arguments) == {'params_file', 'namespace', 'rviz', 'use_sim_time'}
    defaults = {name: ''.join(part.perform(None) for part in argument.default_value)
                for name, argument in arguments.items()}
    assert (defaults['rviz'], defaults['use_sim_time'], defaults['namespace']) == (
        'false', 'false', '')
    assert defaults['params_file'].endswith(os.path.join('config', 'default.yaml'))


@pytest.mark.skipif(not launch_available(),
                    reason='launch and launch_ros are not installed (ROS 2 from apt has them)')
def test_launch_with_use_sim_time_starts_the_node_with_clock_in_the_namespace(monkeypatch):
    """Run the launch file (rviz:=false) and see the node's /clock and namespaced topics."""
    import asyncio
    import threading

    from geometry_msgs.msg import PoseStamped
    from launch import LaunchService
    from launch.actions import IncludeLaunchDescription
    from launch.launch_description_sources import PythonLaunchDescriptionSource
    from rosgraph_msgs.msg import Clock

    from buoy_mooring_ros.testing import clean_env
    from buoy_mooring_ros.testing import ros_context
    from buoy_mooring_ros.testing import START_TIMEOUT
    from buoy_mooring_ros.testing import wait_for_message

    for name, value in clean_env().items():
        monkeypatch.setenv(name, value)
    service = LaunchService()
    service.include_launch_description(IncludeLaunchDescription(
        PythonLaunchDescriptionSource(str(LAUNCH_FILE)),
        launch_arguments={'namespace': 'buoy2', 'use_sim_time': 'true',
                          'rviz': 'false'}.items()))
    runner = threading.Thread(target=lambda: asyncio.run(service.run_async()))
    runner.start()
    try:
        with ros_context() as probe:
            pose = wait_for_message(probe, PoseStamped, '/buoy2/buoy/pose', START_TIMEOUT)
            clock = wait_for_message(probe, Clock, '/clock', 10.0)
            # publish_clock: the stamps are the simulated time from 0, on /clock too.
            assert pose.header.stamp.sec < 1_000_000 and clock.clock.sec < 1_000_000
    finally:
        service.shutdown()
        runner.join(timeout=30.0)


@pytest.mark.skipif(sys.prefix == sys.base_prefix, reason='the venv route only (make test)')
def test_launch_and_rviz_files_are_installed_in_the_share_directory():
    share = Path(sys.prefix) / 'share' / PACKAGE
    assert (share / 'launch' / LAUNCH_FILE.name).is_file()
    assert (share / 'rviz' / RVIZ_FILE.name).is_file()
    assert (share / 'config' / 'default.yaml').is_file()


def test_rviz_config_shows_the_markers_in_the_world_frame():
    manager = yaml.safe_load(RVIZ_FILE.read_text())['Visualization Manager']
    assert manager['Global Options']['Fixed Frame'] == 'world'
    markers = [d for d in manager['Displays'] if d['Class'] == 'rviz_default_plugins/MarkerArray']
    # One display per marker topic, with that topic's durability.
    assert {d['Topic']['Value']: d['Topic']['Durability Policy'] for d in markers} == {
        'markers': 'Volatile', 'markers/fixed': 'Transient Local'}
    # Relative names, so that RViz started in a namespace (rviz:=true namespace:=...)
    # follows the node there.
    topics = [d['Topic']['Value'] for d in manager['Displays'] if 'Topic' in d]
    assert topics and not [topic for topic in topics if topic.startswith('/')], topics
