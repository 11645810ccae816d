"""
Start the buoy mooring node, and RViz with the package's view if asked.

    ros2 launch buoy_mooring_ros buoy_mooring.launch.py
    ros2 launch buoy_mooring_ros buoy_mooring.launch.py \
        params_file:=config/paper_11_three_lines_in_waves.yaml namespace:=buoy2 \
        rviz:=true use_sim_time:=true

Arguments (docs/interface.md, "Starting the node"): ``params_file`` (default: the
installed default.yaml), ``namespace`` (default empty: the root), ``rviz`` (default
false: start rviz2 with rviz/buoy_mooring.rviz in the same namespace, whose relative
topic names then resolve to the node's) and ``use_sim_time`` (default false: true sets
``publish_clock`` on the node, so stamps are the simulated time on /clock, and
``use_sim_time`` on RViz).
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

PACKAGE = 'buoy_mooring_ros'


def generate_launch_description():
    """Return the launch description: the arguments, the node and (with rviz) RViz."""
    share = get_package_share_directory(PACKAGE)
    namespace = LaunchConfiguration('namespace')
    sim_time = ParameterValue(LaunchConfiguration('use_sim_time'), value_type=bool)
    return LaunchDescription([
        DeclareLaunchArgument('params_file',
                              default_value=os.path.join(share, 'config', 'default.yaml'),
                              description='parameter file of the node (buoy_mooring: '
                                          'ros__parameters: layout)'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of the node, its topics and RViz'),
        DeclareLaunchArgument('rviz', default_value='false', choices=['true', 'false'],
                              description='start rviz2 with the view of the package'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              choices=['true', 'false'],
                              description='the node publishes /clock (publish_clock) and '
                                          'RViz follows it (use_sim_time)'),
        Node(package=PACKAGE, executable='mooring_node', name='buoy_mooring',
             namespace=namespace,
             parameters=[LaunchConfiguration('params_file'), {'publish_clock': sim_time}],
             output='screen', emulate_tty=True),
        Node(package='rviz2', executable='rviz2', name='rviz2', namespace=namespace,
             arguments=['-d', os.path.join(share, 'rviz', 'buoy_mooring.rviz')],
             parameters=[{'use_sim_time': sim_time}], output='screen',
             condition=IfCondition(LaunchConfiguration('rviz'))),
    ])
