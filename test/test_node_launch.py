"""
Launch file and RViz configuration shipped with the node.

``launch`` and ``launch_ros`` come with a ROS 2 installation, not with the venv's
wheels: the launch description is built only where they can be imported; the checks of
the file's text run everywhere.
"""
import ast
import importlib.util
import os
from pathlib import Path
import sys

import pytest
import yaml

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
    assert 'params_file' in arguments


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
    assert {d['Topic']['Value'] for d in markers} == {'/markers'}
    # Both durabilities: the moving markers are volatile, the fixed ones transient-local.
    assert {d['Topic']['Durability Policy'] for d in markers} == {'Volatile', 'Transient Local'}
