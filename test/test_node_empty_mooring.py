"""
A buoy without mooring lines in the node (issue 27): ``lines: []``, docs/interface.md.

rcl reads an empty YAML list as a parameter without a value, and rclpy hands it to the
node as not set (rcl_yaml_param_parser adds no value on a sequence without items): checked
here on rclpy itself, for a parameter file and for ``-p lines:=[]``, and that the node
takes it as the empty list, as the offline command reads the file.  Then the installed node
started on such a file: it publishes the buoy's pose, markers of the buoy alone and
diagnostics, and has no ``lines/<line>/...`` topics at all.
"""
import math

import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import ros_domain_id
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import wait_for_message

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

NODE = 'buoy_mooring'
VOLUME = 4.0 / 3.0 * math.pi * 0.5**3
FILE = f"""\
buoy_mooring:
  ros__parameters:
    real_time_factor: 1.0
    water: {{density: 1025.0, depth: 25.0, gravity: 9.81}}
    buoy:
      radius: 0.5
      mass: {1025.0 * VOLUME!r}
      position: [0.0, 0.0, 10.0]
    lines: []
    current: [0.3, 0.0, 0.0]
"""
"""A neutrally buoyant sphere without lines, drifting in a current (test_empty_mooring.py)."""


def overrides_of(arguments) -> dict:
    """Return rclpy's parameter overrides of a node named ``buoy_mooring`` for ``arguments``."""
    import rclpy

    context = rclpy.context.Context()
    rclpy.init(args=['probe', '--ros-args', *arguments], context=context,
               domain_id=ros_domain_id())
    try:
        node = rclpy.create_node(NODE, context=context)
        overrides = dict(node._parameter_overrides)
        node.destroy_node()
    finally:
        context.try_shutdown()
    return overrides


def test_rclpy_gets_an_empty_list_as_not_set_and_the_node_takes_it_as_no_lines(tmp_path):
    from rclpy.parameter import Parameter

    from buoy_mooring_ros.ros import parameters

    path = tmp_path / 'drifting.yaml'
    path.write_text(FILE)
    for arguments in (['--params-file', str(path)], ['-p', 'lines:=[]']):
        given = overrides_of(arguments)
        assert given['lines'].type_ == Parameter.Type.NOT_SET, arguments
        assert parameters.given(given)['lines'] == [], arguments
    assert parameter_files.load_parameter_files([path], ros_rules=True)['lines'] == []


def test_the_node_without_lines_publishes_the_buoy_and_no_line_topics(tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from visualization_msgs.msg import MarkerArray

    path = tmp_path / 'drifting.yaml'
    path.write_text(FILE)
    with running_node(path) as process, ros_context() as probe:
        pose = wait_for_message(probe, PoseStamped, '/buoy/pose', process=process)
        assert pose.pose.position.z == pytest.approx(10.0, abs=1e-9)
        markers = wait_for_message(probe, MarkerArray, '/markers', process=process)
        assert [marker.ns for marker in markers.markers] == ['buoy']
        diagnostics = wait_for_message(probe, DiagnosticArray, '/diagnostics',
                                       process=process)
        assert diagnostics.status, process.output()
        published = dict(probe.get_publisher_names_and_types_by_node(NODE, '/'))
        subscribed = dict(probe.get_subscriber_names_and_types_by_node(NODE, '/'))
        assert '/buoy/pose' in published and '/buoy/mooring_wrench' in published
        assert [t for t in [*published, *subscribed] if t.startswith('/lines/')] == []
        assert 'without lines (drifting)' in process.output()
        assert process.stop() == 0, process.output()
