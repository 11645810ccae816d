"""
Former place of :mod:`buoy_mooring_ros.simulation`, kept as a re-export.

The ROS-free simulation layer moved above ``ros/`` (it is shared by both front ends).
``bench/node_speed.py`` still imports it from here; new code imports
:mod:`buoy_mooring_ros.simulation`.
"""

from buoy_mooring_ros.simulation import FLOOR_LIMIT  # noqa: F401
from buoy_mooring_ros.simulation import is_finite  # noqa: F401
from buoy_mooring_ros.simulation import Simulation  # noqa: F401
from buoy_mooring_ros.simulation import StartupError  # noqa: F401
