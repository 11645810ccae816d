"""
Node parameters: a bad file stops start-up with one message; descriptors; run-time updates.

The bad-file cases run the installed node without talking to it (it must exit by itself);
the others share one node on §10.1's file (four masses, as fast as possible), and those of a
line's sections and point bodies a second one, on config/chain_polyester_chain_clump.yaml in
calm water (namespace /clump).  The flat names of sections and bodies map to their specs
(``parameters.spec_of``) without a node.
"""
import math
from pathlib import Path
import re
import subprocess
import time

import numpy as np
import pytest
import yaml

from buoy_mooring_ros.testing import call
from buoy_mooring_ros.testing import clean_env
from buoy_mooring_ros.testing import installed_executable
from buoy_mooring_ros.testing import Recorder
from buoy_mooring_ros.testing import REMOVE
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import ros_domain_id
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import set_parameters
from buoy_mooring_ros.testing import stamp_seconds
from buoy_mooring_ros.testing import START_TIMEOUT
from buoy_mooring_ros.testing import write_params

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / 'config'
BASE = 'paper_10_1_catenary.yaml'
EXIT_TIMEOUT = 60.0  # s: imports and start-up, no simulation
STARTED = {}  # wall time (s, 'wall') just before the module's node was started

BAD_FILES = {
    # case: (changes to BASE, parameter named in the message, words of the reason)
    'missing length': ({'line.a1.length': REMOVE}, 'line.a1.length', 'missing'),
    'negative length': ({'line.a1.length': -13.0}, 'line.a1.length', 'must be > 0'),
    'unknown line name': ({'line.a9.length': 13.0}, 'line.a9.length', 'unknown line'),
    'NaN': ({'water.depth': math.nan}, 'water.depth', 'finite'),
    'line cannot reach': ({'line.a1.end_point': [80.0, 0.0, 0.0]}, 'line.a1.length',
                          'cannot reach'),
    'unknown wave theory': ({'waves.theory': 'cnoidal'}, 'waves.theory', 'unknown value'),
    'unknown parameter': ({'buoy.colour': 'red'}, 'buoy.colour', 'unknown parameter'),
    'wrong vector size': ({'buoy.position': [0.0, 13.0]}, 'buoy.position', '3 values'),
    'negative masses': ({'line.a1.masses': -2}, 'line.a1.masses', 'must be >= 1'),
    'buoy above the surface': ({'buoy.position': [0.0, 0.0, 500.0]}, 'buoy.position',
                               'still water level'),
    'bad wave period': ({'waves.components': [1.0, 0.0, 0.0, 0.0]}, 'waves.components[0]',
                        'period'),
}


def run_to_exit(params, *ros_args):
    """Run the node until it exits by itself; return (exit status, output)."""
    command = [str(installed_executable('mooring_node')), '--ros-args', '--params-file',
               str(params), *ros_args]
    result = subprocess.run(command, env=clean_env(), stdin=subprocess.DEVNULL,
                            capture_output=True, text=True, timeout=EXIT_TIMEOUT)
    return result.returncode, (result.stdout + result.stderr).strip()


@pytest.mark.parametrize('case', sorted(BAD_FILES))
def test_bad_parameter_file_exits_nonzero_with_one_message(case, tmp_path):
    changes, parameter, reason = BAD_FILES[case]
    status, output = run_to_exit(write_params(tmp_path, CONFIG / BASE, changes))
    assert status != 0, f'{case}: exit status 0\n{output}'
    lines = output.splitlines()
    assert len(lines) == 1, f'{case}: expected one message, got:\n{output}'
    assert f'{parameter}: ' in lines[0] and reason in lines[0], lines[0]
    assert 'Traceback' not in output


def test_bad_override_on_the_command_line_is_rejected_like_the_file():
    status, output = run_to_exit(CONFIG / BASE, '-p', 'line.a1.length:=-1.0')
    assert status != 0
    assert output.count('\n') == 0 and 'line.a1.length: must be > 0' in output, output


def test_unparsable_file_exits_nonzero_with_one_message(tmp_path):
    path = tmp_path / 'broken.yaml'
    path.write_text('buoy_mooring:\n  ros__parameters:\n    lines: [a1\n')
    status, output = run_to_exit(path)
    assert status != 0
    assert len(output.splitlines()) == 1 and 'Traceback' not in output, output


def test_rclpy_gives_a_node_its_overrides_where_the_node_reads_them(tmp_path):
    """
    Pin the one private rclpy attribute that the node reads, ``Node._parameter_overrides``.

    rclpy has no public accessor for the values given to a node (parameter files and
    ``-p``) before they are declared, and the node must read them first to know which
    lines, sections and bodies to declare (ros/node.py, ``parameters.given``).  Checked on
    the installed rclpy: the overrides' names and values, from a file and from ``-p``,
    reach the attribute.
    """
    import rclpy
    from rclpy.context import Context

    from buoy_mooring_ros.ros import parameters

    path = tmp_path / 'params.yaml'
    path.write_text('buoy_mooring:\n  ros__parameters:\n    buoy.mass: 20.5\n')
    context = Context()
    rclpy.init(context=context, domain_id=ros_domain_id(), args=[
        '--ros-args', '--params-file', str(path), '-p', 'water.depth:=35.0'])
    try:
        node = rclpy.create_node('buoy_mooring', context=context)
        overrides = node._parameter_overrides
        assert overrides['buoy.mass'].value == 20.5
        assert overrides['water.depth'].value == 35.0
        assert parameters.given(overrides) == {'buoy.mass': 20.5, 'water.depth': 35.0}
        node.destroy_node()
    finally:
        context.try_shutdown()


def test_the_interface_parameter_table_is_the_schema():
    """docs/interface.md's table is what ``markdown_table()`` makes of the schema, row by row."""
    from buoy_mooring_ros.ros.parameters import markdown_table

    document = (REPO / 'docs' / 'interface.md').read_text()
    begin, end = '<!-- parameter table: begin -->\n', '<!-- parameter table: end -->'
    table = document[document.index(begin) + len(begin):document.index(end)].strip()
    assert table.splitlines() == markdown_table().strip().splitlines(), (
        'docs/interface.md parameter table is out of date: regenerate it with '
        'markdown_table()')


SPEC_OF = {
    # flat name: (the schema table it comes from, the key), or None: not a parameter
    'line.m1.length': ('LINE_PARAMETERS', 'length'),
    'line.m1.sections': ('LINE_PARAMETERS', 'sections'),
    'line.m1.section.polyester.length': ('SECTION_PARAMETERS', 'length'),
    'line.m1.section.polyester.nominal_diameter': ('SECTION_PARAMETERS', 'nominal_diameter'),
    'line.m1.section.length.length': ('SECTION_PARAMETERS', 'length'),
    'line.section.section.body.segments': ('SECTION_PARAMETERS', 'segments'),
    'line.m1.body.clump.mass': ('BODY_PARAMETERS', 'mass'),
    'line.m1.body.clump.arclength': ('BODY_PARAMETERS', 'arclength'),
    'line.body.body.body.added_mass': ('BODY_PARAMETERS', 'added_mass'),
    'line.m1.section.polyester.masses': None,     # a plain line's key, not a section's
    'line.m1.section.polyester.attachment': None,
    'line.m1.body.clump.length': None,            # a section's key, not a body's
    'line.m1.body.clump.colour': None,
    'line.m1.bodies.clump.mass': None,            # the list's name, not the body's prefix
    'line.m1.section.polyester': None,
    'line.m1.section.polyester.length.x': None,
    'buoy.m1.section.polyester.length': None,
}


@pytest.mark.parametrize('name', sorted(SPEC_OF))
def test_spec_of_maps_section_and_body_names_to_their_specs(name):
    from buoy_mooring_ros.interface import schema
    from buoy_mooring_ros.ros.parameters import spec_of

    if SPEC_OF[name] is None:
        assert spec_of(name) is None, name
        return
    table, key = SPEC_OF[name]
    spec = spec_of(name)
    assert spec is not None and spec.name == key, (name, spec)
    assert any(spec is other for other in getattr(schema, table)), (name, table)


# ------------------------------------------------------------------ one running node
FILE_WAVES = [0.2, 6.0, 0.0, 0.0]   # a sea in the file that ``-p waves.components:=[]`` calms


@pytest.fixture(scope='module')
def node(tmp_path_factory):
    """
    Start §10.1 with four masses, as fast as possible; yield (process, probe, recorder).

    The file has a sea (FILE_WAVES) and the command line makes it calm with ``[]``.
    """
    from geometry_msgs.msg import PoseStamped

    params = write_params(tmp_path_factory.mktemp('params'), CONFIG / BASE,
                          {'waves.components': FILE_WAVES})
    STARTED['wall'] = time.time()
    with ros_context() as probe, running_node(
            params, '-p', 'line.a1.masses:=4', '-p', 'real_time_factor:=0.0',
            '-p', 'waves.components:=[]') as process:
        from diagnostic_msgs.msg import DiagnosticArray

        recorder = Recorder(probe, {'buoy/pose': PoseStamped, '/diagnostics': DiagnosticArray})
        recorder.wait_count('buoy/pose', 1, START_TIMEOUT, process)
        yield process, probe, recorder
        recorder.close()


def test_without_clock_stamps_are_the_start_wall_time_plus_simulated_time(node):
    process, probe, recorder = node
    recorder.wait(lambda: recorder.messages['/diagnostics'], 10.0, process, 'diagnostics')
    message = recorder.messages['/diagnostics'][-1]
    simulated = float({v.key: v.value for v in message.status[0].values}['simulated time (s)'])
    start = stamp_seconds(message.header) - simulated
    assert STARTED['wall'] <= start <= time.time(), (start, STARTED['wall'])


def describe(probe, recorder, names):
    from rcl_interfaces.srv import DescribeParameters

    request = DescribeParameters.Request(names=names)
    return call(probe, DescribeParameters, '/buoy_mooring/describe_parameters', request,
                recorder=recorder).descriptors


def test_every_schema_parameter_is_declared_with_unit_and_range(node):
    from buoy_mooring_ros.interface import schema
    from rcl_interfaces.msg import ParameterType

    process, probe, recorder = node
    global_names = [spec.name for spec in schema.GLOBAL_PARAMETERS]
    line_names = [f'line.a1.{spec.name}' for spec in schema.LINE_PARAMETERS]
    descriptors = describe(probe, recorder, global_names + line_names)
    specs = list(schema.GLOBAL_PARAMETERS) + list(schema.LINE_PARAMETERS)
    assert len(descriptors) == len(specs)
    for spec, descriptor in zip(specs, descriptors):
        # Read-only ones are refused by the node, which lets a dump load back (see below).
        assert not descriptor.read_only, descriptor.name
        assert descriptor.additional_constraints.startswith('read-only') == (
            not spec.runtime), descriptor.name
        assert spec.description in descriptor.description
        if spec.unit:
            assert f'[{spec.unit}]' in descriptor.description
        if spec.kind in ('segment', 'double[]'):
            assert descriptor.dynamic_typing
        if spec.kind == 'double' and spec.minimum is not None:
            assert descriptor.floating_point_range[0].from_value == spec.minimum
        if spec.kind == 'int' and spec.maximum is not None:
            assert descriptor.integer_range[0].to_value == spec.maximum
    assert descriptors[global_names.index('lines')].type == (
        ParameterType.PARAMETER_STRING_ARRAY)


def test_undeclared_line_parameters_are_not_there(node):
    process, probe, recorder = node
    from rcl_interfaces.srv import ListParameters

    names = call(probe, ListParameters, '/buoy_mooring/list_parameters',
                 ListParameters.Request(), recorder=recorder).result.names
    assert 'line.a1.length' in names
    assert not [name for name in names if re.match(r'line\.(?!a1\.)', name)]


def test_a_plain_line_declares_empty_typed_sections_and_bodies(node):
    """
    A line without sections or bodies: ``sections`` and ``bodies`` are ``[]``, string[].

    Checked before the dump is loaded back (below): ros2cli's ``[]`` is a bool array,
    which rclpy then stores as their type (the node accepts it as no change).
    """
    from rcl_interfaces.msg import ParameterType

    process, probe, recorder = node
    names = ['line.a1.sections', 'line.a1.bodies']
    for value in get_values(probe, recorder, names):
        assert value.type == ParameterType.PARAMETER_STRING_ARRAY, value
        assert list(value.string_array_value) == []
    for descriptor in describe(probe, recorder, names):
        assert descriptor.dynamic_typing, descriptor.name


def test_runtime_parameters_are_accepted_and_checked_like_the_file(node):
    process, probe, recorder = node
    results = set_parameters(probe, '/buoy_mooring', {
        'real_time_factor': 0.0, 'current': [0.1, 0.0, 0.0]}, recorder)
    assert all(result.successful for result in results), results
    bad = set_parameters(probe, '/buoy_mooring', {'current': [math.nan, 0.0, 0.0]}, recorder)
    assert not bad[0].successful and bad[0].reason.startswith('current: must be finite')
    bad = set_parameters(probe, '/buoy_mooring', {'waves.components': [1.0, 5.0, 0.0]},
                         recorder)
    assert not bad[0].successful and 'waves.components: must hold rows of 4' in bad[0].reason
    bad = set_parameters(probe, '/buoy_mooring', {'real_time_factor': -1.0}, recorder)
    assert not bad[0].successful
    assert process.running()


def test_real_time_factor_set_at_run_time_paces_the_simulation(node):
    process, probe, recorder = node

    def target():
        diagnostics = recorder.messages['/diagnostics']
        values = {v.key: v.value for v in diagnostics[-1].status[0].values} if diagnostics else {}
        return values.get('real-time factor target')

    (result,) = set_parameters(probe, '/buoy_mooring', {'real_time_factor': 0.5}, recorder)
    assert result.successful, result.reason
    recorder.wait(lambda: target() == '0.5', 10.0, process, 'target 0.5 on /diagnostics')
    # Paced: simulated time never runs ahead of half the wall-clock time (one tick slack),
    # however fast the machine is.
    poses = recorder.messages['buoy/pose']
    start_wall, start_sim = time.monotonic(), stamp_seconds(poses[-1].header)
    recorder.spin(2.0)
    elapsed_wall = time.monotonic() - start_wall
    elapsed_sim = stamp_seconds(poses[-1].header) - start_sim
    assert 0.0 < elapsed_sim <= 0.5 * elapsed_wall + 0.05, (elapsed_sim, elapsed_wall)
    (result,) = set_parameters(probe, '/buoy_mooring', {'real_time_factor': 0.0}, recorder)
    assert result.successful, result.reason
    recorder.wait(lambda: target() == '0', 10.0, process, 'target 0 on /diagnostics')


def test_other_parameters_are_read_only(node):
    process, probe, recorder = node
    for name, value in (('lines', ['a1', 'a2']), ('line.a1.length', 20.0),
                        ('publish_rate', 10.0)):
        result = set_parameters(probe, '/buoy_mooring', {name: value}, recorder)[0]
        assert not result.successful and 'read-only' in result.reason, (name, result.reason)


# ------------------------------------------------- calm water with the ROS tools' types
def get_values(probe, recorder, names):
    from rcl_interfaces.srv import GetParameters

    return call(probe, GetParameters, '/buoy_mooring/get_parameters',
                GetParameters.Request(names=names), recorder=recorder).values


def cli_set(probe, recorder, values):
    """Set ``values`` {name: YAML text} as ``ros2 param set`` does; return the results."""
    from rcl_interfaces.msg import Parameter as ParameterMessage
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import get_parameter_value   # ros2cli's guess of the type

    # ros2cli types a list by its items: an empty one is a bool array.
    request = SetParameters.Request(parameters=[
        ParameterMessage(name=name, value=get_parameter_value(text))
        for name, text in values.items()])
    return call(probe, SetParameters, '/buoy_mooring/set_parameters', request,
                recorder=recorder).results


def waves_value(probe, recorder):
    from rclpy.parameter import parameter_value_to_python

    (value,) = get_values(probe, recorder, ['waves.components'])
    return list(parameter_value_to_python(value))


def test_an_empty_list_on_the_command_line_makes_the_file_s_sea_calm(node):
    process, probe, recorder = node
    assert waves_value(probe, recorder) == []


def test_the_sea_is_switched_on_and_off_at_run_time_with_the_cli_s_types(node):
    process, probe, recorder = node
    # '[1, 6, 0, 0]' is an integer array for ros2cli, '[]' a bool array: both mean it.
    (result,) = cli_set(probe, recorder, {'waves.components': '[1, 6, 0, 0]'})
    assert result.successful, result.reason
    assert waves_value(probe, recorder) == [1.0, 6.0, 0.0, 0.0]
    (result,) = cli_set(probe, recorder, {'waves.components': '[]'})
    assert result.successful, result.reason
    assert waves_value(probe, recorder) == []
    for text, words in (('[true]', 'expected a list of numbers'),
                        ('calm', 'expected a list of numbers'),
                        ('[1.0, 6.0, 0.0]', 'must hold rows of 4')):
        (result,) = cli_set(probe, recorder, {'waves.components': text})
        assert not result.successful and result.reason.startswith('waves.components: '), text
        assert words in result.reason, (text, result.reason)
    assert waves_value(probe, recorder) == []
    assert process.running()


def test_a_dump_loads_back_quietly_except_rclpy_s_own_read_only_parameters(node):
    """What ``ros2 param dump`` writes, set again as ``ros2 param load`` does."""
    from rcl_interfaces.srv import ListParameters
    from rclpy.parameter import parameter_value_to_python

    process, probe, recorder = node
    names = call(probe, ListParameters, '/buoy_mooring/list_parameters',
                 ListParameters.Request(), recorder=recorder).result.names
    values = get_values(probe, recorder, list(names))
    dump = {name: yaml.safe_dump(parameter_value_to_python(value))
            for name, value in zip(names, values)}
    results = cli_set(probe, recorder, dump)
    refused = {name: result.reason for name, result in zip(names, results)
               if not result.successful}
    # rclpy declares its own as read-only (QoS overrides, the type description service):
    # the node cannot accept those; every parameter of the model loads.
    assert all(name.startswith(('qos_overrides.', 'start_type_description_service'))
               for name in refused), refused
    assert len(refused) < len(names) and 'line.a1.length' in dump
    assert process.running()


# ------------------------------------------- a line in sections with a clump weight
CLUMP = 'chain_polyester_chain_clump.yaml'
CLUMP_NAMESPACE = '/clump'
"""The clump node runs beside the node above (module fixtures live until the module ends)."""
CLUMP_NODE = f'{CLUMP_NAMESPACE}/buoy_mooring'
CLUMP_NODES = f'{CLUMP_NAMESPACE}/lines/m1/nodes'
CLUMP_CALM = {'waves.components': []}
"""The file's sea made calm, so that the node stays at the static state it starts from."""


@pytest.fixture(scope='module')
def clump_node():
    """
    Start the chain-polyester-chain file (three lines with a clump), calm; yield as ``node``.

    Paced at the file's real-time factor 1, so that simulated time never runs ahead of the
    wall-clock time since the start.  Its first lines/m1/nodes message has come in (a
    service is called only then, as above: a request sent while the node starts may be
    lost).
    """
    from geometry_msgs.msg import PoseArray

    with ros_context() as probe, running_node(
            CONFIG / CLUMP, '-r', f'__ns:={CLUMP_NAMESPACE}',
            '-p', 'waves.components:=[]') as process:
        recorder = Recorder(probe, {CLUMP_NODES: PoseArray})
        recorder.wait_count(CLUMP_NODES, 1, START_TIMEOUT, process)
        yield process, probe, recorder
        recorder.close()


def clump_values(clump_node, names):
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python

    process, probe, recorder = clump_node
    values = call(probe, GetParameters, f'{CLUMP_NODE}/get_parameters',
                  GetParameters.Request(names=names), recorder=recorder).values
    return values, [parameter_value_to_python(value) for value in values]


def test_sections_and_bodies_are_declared_with_the_file_s_values(clump_node):
    from buoy_mooring_ros.interface import parameter_files
    from buoy_mooring_ros.interface import line_parameters
    from rcl_interfaces.msg import ParameterType
    from rcl_interfaces.srv import DescribeParameters

    process, probe, recorder = clump_node
    expected = {
        'line.m1.sections': ['top_chain', 'polyester', 'bottom_chain'],
        'line.m1.bodies': ['clump'],
        'line.m1.section.polyester.length': 200.0,
        'line.m1.section.polyester.segments': 10,
        'line.m1.section.polyester.type': 'polyester',
        'line.m1.section.bottom_chain.nominal_diameter': 0.076,
        'line.m3.section.top_chain.damping': 2.0e4,
        'line.m1.body.clump.mass': 4000.0,
        'line.m1.body.clump.arclength': 230.0,
        'line.m2.body.clump.volume': 0.5,
        'line.m1.body.clump.added_mass': -1.0,      # not in the file: the schema's default
    }
    # Given by the catalogue type (76 mm studless chain), not by the file: its value.
    flat = parameter_files.load_parameter_files([CONFIG / CLUMP], 'buoy_mooring',
                                                ros_rules=True)
    catalogue = line_parameters.catalogue_values(flat, 'm1')
    for key in ('mass_per_length', 'diameter', 'breaking_load'):
        expected[f'line.m1.section.top_chain.{key}'] = catalogue[
            f'line.m1.section.top_chain.{key}']
    assert expected['line.m1.section.top_chain.mass_per_length'] == pytest.approx(114.9424)
    messages, values = clump_values(clump_node, list(expected))
    assert dict(zip(expected, values)) == expected
    assert messages[0].type == ParameterType.PARAMETER_STRING_ARRAY
    assert messages[2].type == ParameterType.PARAMETER_DOUBLE
    assert messages[3].type == ParameterType.PARAMETER_INTEGER
    request = DescribeParameters.Request(names=['line.m1.section.polyester.length',
                                                'line.m1.body.clump.mass'])
    length, mass = call(probe, DescribeParameters, f'{CLUMP_NODE}/describe_parameters',
                        request, recorder=recorder).descriptors
    assert '[m]' in length.description and '[kg]' in mass.description
    assert length.floating_point_range[0].from_value == 0.0
    assert length.additional_constraints.startswith('read-only')


def test_a_line_in_sections_declares_no_length_of_its_own(clump_node):
    from rcl_interfaces.srv import ListParameters

    process, probe, recorder = clump_node
    names = set(call(probe, ListParameters, f'{CLUMP_NODE}/list_parameters',
                     ListParameters.Request(), recorder=recorder).result.names)
    assert {'line.m1.section.top_chain.length', 'line.m1.body.clump.drag_area',
            'line.m1.end_point'} <= names
    # The keys that sections take are the sections' (line_parameters.flat_names).
    assert not names & {'line.m1.length', 'line.m1.masses', 'line.m1.type',
                        'line.m1.nominal_diameter', 'line.m1.diameter'}
    assert not [name for name in names if name.startswith('line.m1.section.')
                and name.split('.')[3] not in ('top_chain', 'polyester', 'bottom_chain')]


def test_the_clump_s_lumped_mass_is_published_among_the_line_s_nodes(clump_node):
    """
    lines/m1/nodes has P_0..P_{n+1}; the clump's node P_13 is where the static solve has it.

    The clump sits 230 m from the buoy, 10 m into the bottom chain: the 2 + 10 segments
    above it and one of the bottom chain's 20 put it on P_13 of 31 masses.  Calm, the node
    stays at its static start: offline, a calm run from the static state drifts by at most
    4.6e-4 m in 60 s of simulated time (measured, growing as t^2 from 1.1e-7 m at 1 s), and
    paced at real-time factor 1 the first message comes within START_TIMEOUT (60 s) of the
    start; 1e-3 m is that bound with room.
    """
    from buoy_mooring_ros.interface import parameter_files
    from buoy_mooring_ros.simulation import Simulation

    process, probe, recorder = clump_node
    message = recorder.messages[CLUMP_NODES][0]   # the fixture waited for it
    system = parameter_files.load_system(CONFIG / CLUMP, CLUMP_CALM, ros_rules=True)
    (clump,) = system.lines[0].bodies
    assert (clump.name, clump.node, system.lines[0].masses) == ('clump', 13, 31)
    expected = Simulation(system).snapshot().lines['m1'].nodes
    published = np.array([[p.position.x, p.position.y, p.position.z] for p in message.poses])
    assert published.shape == (31 + 2, 3)
    np.testing.assert_allclose(published[clump.node], expected[clump.node], atol=1e-3)
    np.testing.assert_allclose(published, expected, atol=1e-3)
    assert published[clump.node][2] < 0.0, 'the clump rests on the seabed at the start'
