"""
Every shipped parameter file is taken by both front ends, with ROS 2's rules.

The shipped files are those under config/ and bench/cases/ (recursively).  A parameter
file is a ``*.yaml`` file; the other shipped files are the motion tables that a parameter
file may name (``buoy.prescribed.file``, ``*.csv``), checked as such here: a file of any
other kind fails :func:`test_the_other_shipped_files_are_motion_tables`, so that this
rule is revisited when one is added.  The files meant to be refused are in
test/bad_parameter_files/ (test/test_bad_parameter_files.py), not here.

Each parameter file goes through the offline command's reader
(:func:`parameter_files.load_system` with ``ros_rules``: the file, then
:func:`motion_files.system_from_params`) and through what the node does with its
``--params-file`` before rclpy starts (``ros/node.py`` ``_check_parameter_files``) and
when it reads its sections (``ros/parameters.py`` ``from_files``), then the same
validation.  The other tests of the shipped files read them without ROS 2's rules, so a
list that rcl refuses (``[0.0, 0.0, 16]``, integers and doubles) would pass them and
stop the node.  No model is built and nothing is integrated: the system's configuration
is what both front ends refuse a file at.
"""
from pathlib import Path

import pytest

from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model.system import MotionTable

pytestmark = pytest.mark.simulation

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted(path for folder in (ROOT / 'config', ROOT / 'bench' / 'cases')
                 for path in folder.rglob('*') if path.is_file())
PARAMETER_FILES = [path for path in SHIPPED if path.suffix == '.yaml']
OTHER_FILES = [path for path in SHIPPED if path.suffix != '.yaml']
NODE_NAME = 'buoy_mooring'
"""The node's name, the section of the shipped files (``ros/node.py`` NODE_NAME)."""


def cases(paths) -> list:
    """Return pytest params of ``paths``, named by their path in the repository."""
    return [pytest.param(path, id=str(path.relative_to(ROOT))) for path in paths]


def test_there_are_shipped_parameter_files():
    """The globs find the files (a moved folder would make the tests below vacuous)."""
    assert (ROOT / 'config' / 'default.yaml') in PARAMETER_FILES
    assert any('standard' in path.parts for path in PARAMETER_FILES)


@pytest.mark.parametrize('path', cases(PARAMETER_FILES))
def test_the_offline_reader_builds_every_shipped_file(path):
    """The offline command's way (``offline/cli.py``): ROS 2's rules, then the validation."""
    system = parameter_files.load_system(path, ros_rules=True)
    flat = parameter_files.load_parameter_files([str(path)], NODE_NAME, ros_rules=True)
    assert [line.name for line in system.lines] == flat['lines']


@pytest.mark.parametrize('path', cases(PARAMETER_FILES))
def test_the_node_takes_every_shipped_file(path):
    """The node's file check, its reading of its sections, the same validation."""
    from buoy_mooring_ros.ros import node
    from buoy_mooring_ros.ros import parameters

    assert node.NODE_NAME == NODE_NAME
    node._check_parameter_files([str(path)])
    flat = parameters.from_files([str(path)], node.NODE_NAME)
    assert flat == parameter_files.load_parameter_files([str(path)], NODE_NAME,
                                                        ros_rules=True)
    motion_files.system_from_params(flat)


@pytest.mark.parametrize('path', cases(OTHER_FILES))
def test_the_other_shipped_files_are_motion_tables(path):
    """A shipped file that is not a parameter file is a motion table that a buoy follows."""
    assert path.suffix == '.csv', f'{path}: neither a parameter file nor a motion table'
    flat = parameter_files.load_parameter_files([str(ROOT / 'config' / 'default.yaml')],
                                                NODE_NAME, ros_rules=True)
    flat.update({'buoy.motion': 'prescribed', motion_files.PARAMETER: str(path)})
    system = motion_files.system_from_params(flat)
    assert system.prescribed.motion == 'prescribed'
    assert isinstance(system.prescribed.table, MotionTable)
