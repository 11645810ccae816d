"""
The parameter-file reader of both front ends (buoy_mooring_ros/interface/parameter_files.py).

Files are read as rcl reads them (sections, numbers, merging in order); with ROS 2's
rules, what rcl refuses is refused in one line naming the file or the parameter.
"""
from pathlib import Path

import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import schema

pytestmark = pytest.mark.simulation

CONFIG = Path(__file__).resolve().parents[1] / 'config'


def test_sections_merge_in_file_order_and_numbers_read_as_ros_does(tmp_path):
    """``/**`` and ``buoy_mooring`` sections merge, later winning; ``1e4`` is a float."""
    path = tmp_path / 'p.yaml'
    path.write_text('/**:\n  ros__parameters:\n    water: {depth: 30.0, density: 1000.0}\n'
                    'buoy_mooring:\n  ros__parameters:\n    water: {density: 1.025e3}\n'
                    '    seabed: {stiffness: 1e4}\n')
    flat = parameter_files.load_parameter_file(path)
    assert flat == {'water.depth': 30.0, 'water.density': 1025.0, 'seabed.stiffness': 1e4}
    assert parameter_files.read_yaml_value('[1e4, 2]') == [1e4, 2]


def test_a_value_that_is_not_yaml_names_its_parameter():
    with pytest.raises(schema.ConfigError) as error:
        parameter_files.read_yaml_value('[1e4, 2', 'water.depth')
    assert error.value.parameter == 'water.depth' and 'is not YAML' in error.value.reason


def test_rclpy_parameters_are_left_out(tmp_path):
    """use_sim_time and qos_overrides.* are rclpy's: accepted, never given to the model."""
    path = write(tmp_path, 'p.yaml', 'use_sim_time: true\nqos_overrides:\n'
                 '  /buoy/pose:\n    publisher: {depth: 5}\nwater: {depth: 30.0}')
    assert parameter_files.load_parameter_file(path, ros_rules=True) == {'water.depth': 30.0}
    assert all(parameter_files.is_reserved(name) for name in (
        'use_sim_time', 'qos_overrides./buoy/pose.publisher.depth'))
    assert not parameter_files.is_reserved('water.depth')


def test_unreadable_files_name_the_file(tmp_path):
    """A missing file, bad YAML or a file without the node's section: the file is named."""
    missing = tmp_path / 'missing.yaml'
    with pytest.raises(schema.ConfigError, match='cannot read parameter file'):
        parameter_files.load_parameter_file(missing)
    broken = tmp_path / 'broken.yaml'
    broken.write_text('a: [1, 2\n')
    with pytest.raises(schema.ConfigError, match='not a valid YAML file'):
        parameter_files.load_parameter_file(broken)
    other = tmp_path / 'other.yaml'
    other.write_text('other_node:\n  ros__parameters: {a: 1}\n')
    with pytest.raises(schema.ConfigError, match='no "buoy_mooring: ros__parameters:"'):
        parameter_files.load_parameter_file(other)


def write(tmp_path, name: str, body: str, node: str = 'buoy_mooring') -> Path:
    """Write a parameter file ``name`` with ``body`` (indented under ros__parameters)."""
    path = tmp_path / name
    path.write_text(f'{node}:\n  ros__parameters:\n' + ''.join(
        f'    {line}\n' for line in body.splitlines()))
    return path


@pytest.mark.parametrize('body, parameter, reason', [
    ('a: [0.0, 0.0, 16]', 'a', 'mixing integers and doubles'),
    ('a: [a1, 2]', 'a', 'mixing integer and string'),
    ('a: [true, x]', 'a', 'mixing bool and string'),
    ('a: [[1.0, 2.0]]', 'a', 'list of lists'),
    ('b: {a: }', 'b.a', 'has no value'),
])
def test_ros_rules_refuse_what_rcl_refuses(tmp_path, body, parameter, reason):
    path = write(tmp_path, 'p.yaml', body)
    with pytest.raises(schema.ConfigError) as error:
        parameter_files.load_parameter_file(path, ros_rules=True)
    assert error.value.parameter == parameter and reason in error.value.reason


def test_without_ros_rules_mixed_lists_are_read_as_yaml(tmp_path):
    """The library (bench/) reads [0.0, 0.0, 16] as numbers; a key without value never."""
    path = write(tmp_path, 'p.yaml', 'a: [0.0, 0.0, 16]')
    assert parameter_files.load_parameter_file(path) == {'a': [0.0, 0.0, 16]}
    path = write(tmp_path, 'q.yaml', 'a:')
    with pytest.raises(schema.ConfigError, match='^a: has no value'):
        parameter_files.load_parameter_file(path)


def test_anchors_empty_files_and_misspelt_sections_name_the_file(tmp_path):
    anchors = write(tmp_path, 'anchors.yaml', 'a: &x 1.0\nb: *x')
    assert parameter_files.load_parameter_file(anchors) == {'a': 1.0, 'b': 1.0}
    with pytest.raises(schema.ConfigError, match='anchors and aliases'):
        parameter_files.load_parameter_file(anchors, ros_rules=True)
    empty = tmp_path / 'empty.yaml'
    empty.write_text('# nothing\n')
    with pytest.raises(parameter_files.MissingSectionError, match=f'^{empty}: empty file'):
        parameter_files.load_parameter_file(empty)
    misspelt = write(tmp_path, 'misspelt.yaml', 'a: 1.0', node='buoy_moring')
    with pytest.raises(parameter_files.MissingSectionError, match=r'\(sections: buoy_moring\)'):
        parameter_files.load_parameter_file(misspelt)
    hollow = tmp_path / 'hollow.yaml'
    hollow.write_text('buoy_mooring:\n  ros__parameter:\n    a: 1.0\n')
    with pytest.raises(schema.ConfigError, match='section "buoy_mooring" holds no param'):
        parameter_files.load_parameter_file(hollow)
    binary = tmp_path / 'binary.yaml'
    binary.write_bytes(b'\xff\xfe\x00')
    with pytest.raises(schema.ConfigError, match='not UTF-8'):
        parameter_files.load_parameter_file(binary)


def test_several_files_as_the_node_reads_them(tmp_path):
    """Other nodes' files are skipped; no file for the node gives the first one's reason."""
    other = write(tmp_path, 'other.yaml', 'x: 1.0', node='other_node')
    ours = write(tmp_path, 'ours.yaml', 'water: {depth: 30.0}')
    assert parameter_files.load_parameter_files([other, ours]) == {'water.depth': 30.0}
    assert parameter_files.load_parameter_files([]) == {}
    empty = tmp_path / 'empty.yaml'
    empty.write_text('')
    with pytest.raises(parameter_files.MissingSectionError, match=f'^{empty}: empty file'):
        parameter_files.load_parameter_files([empty, other])
    broken = tmp_path / 'broken.yaml'
    broken.write_text('a: [1, 2\n')
    with pytest.raises(schema.ConfigError, match='not a valid YAML file'):
        parameter_files.load_parameter_files([ours, broken])


RCL_CASES = {
    # case: (YAML under ros__parameters, rcl reads it, config reads it with ros_rules)
    'mixed numbers': ('a: [1, 2.5]', False, False),
    'mixed names': ('a: [a1, 2]', False, False),
    'lists of lists': ('a: [[1, 2], [3, 4]]', False, False),
    'no value': ('a:', False, False),
    'alias': ('a: &x 1\nb: *x', False, False),
    'empty list': ('a: []', True, True),
    'plain': ('a: [1.0, 2.5]\nb: {c: text}', True, True),
    'integer list': ('a: [1, 2]', True, True),
    # Stricter than rcl, whose readings are quirks: [[1, 2]] is read as [1, 2] and
    # [{b: 1}] as a parameter a.b = [1]; config refuses both.
    'one list in a list': ('a: [[1, 2]]', True, False),
    'mapping in a list': ('a: [{b: 1}]', True, False),
}


@pytest.mark.parametrize('case', sorted(RCL_CASES))
def test_ros_rules_refuse_all_that_rcl_refuses(tmp_path, case):
    """
    Where rclpy is importable: what rcl refuses, ros_rules refuses (and a little more).

    So the node, checking its files with the same rules before rcl reads them, reports
    what the offline command reports.
    """
    rclpy = pytest.importorskip('rclpy')
    from rclpy.context import Context

    text, rcl_reads, config_reads = RCL_CASES[case]
    path = write(tmp_path, 'p.yaml', text)
    try:
        parameter_files.load_parameter_file(path, ros_rules=True)
        ours = True
    except schema.ConfigError:
        ours = False
    context = Context()
    try:
        rclpy.init(args=['node', '--ros-args', '--params-file', str(path)], context=context)
        theirs = True
        rclpy.shutdown(context=context)
    except Exception:  # rclpy's RCLError, from its C extension
        theirs = False
    assert (theirs, ours) == (rcl_reads, config_reads), case
