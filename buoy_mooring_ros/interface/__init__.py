"""
The contract of both front ends as plain values, ROS-free (docs/interface.md).

The parameters ("Parameters"): :mod:`~buoy_mooring_ros.interface.schema` declares every
parameter once (type, default, unit, range, meaning; the error ``ConfigError``),
:mod:`~buoy_mooring_ros.interface.limits` the physical limits of the inputs and their
validators, :mod:`~buoy_mooring_ros.interface.parameters` turns flat parameters into the
model's validated :class:`~buoy_mooring_ros.model.system.SystemConfig` (``from_params``,
a line's with :mod:`~buoy_mooring_ros.interface.line_parameters`);
:mod:`~buoy_mooring_ros.interface.parameter_files` reads the ROS 2 parameter files of
both front ends, :mod:`~buoy_mooring_ros.interface.motion_files` the motion file of
``buoy.prescribed.file``.

The published topics ("Published topics"): :mod:`~buoy_mooring_ros.interface.topics`
declares every one (name, type, QoS, rate and the function from a state to the
message's fields as nested dicts, lists, numbers and strings);
:mod:`~buoy_mooring_ros.interface.fields` and :mod:`~buoy_mooring_ros.interface.markers`
make those fields.  The node renders them with rclpy (:mod:`buoy_mooring_ros.ros.render`),
the offline bag with rosbags (:mod:`buoy_mooring_ros.offline.bag`).

Imports numpy, scipy, yaml and the model only.
"""
