"""
The node's outgoing contract as plain values, ROS-free (docs/interface.md, "Published topics").

:mod:`~buoy_mooring_ros.interface.topics` declares every published topic (name, type,
QoS, rate and the function from a state to the message's fields as nested dicts, lists,
numbers and strings); :mod:`~buoy_mooring_ros.interface.fields` and
:mod:`~buoy_mooring_ros.interface.markers` make those fields.  The node renders them
with rclpy (:mod:`buoy_mooring_ros.ros.render`), the offline bag with rosbags
(:mod:`buoy_mooring_ros.offline.bag`).  Imports numpy and the model only.
"""
