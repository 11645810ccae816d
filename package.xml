<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>buoy_mooring_ros</name>
  <version>0.1.0</version>
  <description>
    Simulates a buoy, submerged or afloat, held by elastic mooring lines (lumped masses, drag,
    added mass, seabed contact) in waves and current, and publishes its state as a ROS 2 node.
  </description>
  <maintainer email="maintainers@users.noreply.buoymooringros.example">buoy_mooring_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- What the code imports (test_packaging.py checks the list against the imports). -->
  <!-- The node (buoy_mooring_ros/ros/). -->
  <!-- rclpy.experimental.EventsExecutor (ros/node.py) came to Jazzy in rclpy 7.1.4 -->
  <exec_depend version_gte="7.1.4">rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <!-- /tf and /tf_static (buoy_mooring_ros/ros/frames.py); the venv has no wheel of it, and
       the node publishes no TF where it is missing. -->
  <exec_depend>tf2_msgs</exec_depend>
  <!-- The launch file, and the pytest plugin (buoy_mooring_ros/testing.py) in a colcon install. -->
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <!-- The model and the parameter files. -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- Optional: imported only when `buoy-mooring-sim run` draws a figure (offline/plots.py); the
       node and the rest of the offline command run without it. Listed so that rosdep
       installs it with the package (pip: the extra `buoy_mooring_ros[plot]`). -->
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- Optional: imported only when `buoy-mooring-sim run` writes a bag (offline/bag.py);
       pip: the extra `buoy_mooring_ros[bag]`, and requirements.txt for the venv. -->
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- Optional: imported only by `buoy-mooring-sim sweep` (offline/sweep.py, the one module
       importing dask; offline/sweep_table.py for Parquet); the node and the other
       subcommands run without them. pip: the extra `buoy_mooring_ros[sweep]`
       (dask[distributed], pyarrow). The keys are those of the Debian packages. -->
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-pyarrow</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <!-- The tests, and the users of the pytest plugin buoy_mooring_ros.testing. -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
