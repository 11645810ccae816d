"""
The simulation layer: one run above the model, without any ROS.

The layer between the physics (:mod:`buoy_mooring_ros.model`) and the front ends
(:mod:`buoy_mooring_ros.ros`, :mod:`buoy_mooring_ros.offline`): it imports the model only,
and neither front end is imported by it (test/test_library_imports.py).

* :mod:`~buoy_mooring_ros.simulation.run`: :class:`Simulation`, the coordinator of a run:
  stepping, the failure rules, the inputs, reset and settle;
* :mod:`~buoy_mooring_ros.simulation.start`: the state it starts from
  (``initial_state``);
* :mod:`~buoy_mooring_ros.simulation.step_floor`: the step floor of the bounded-cost
  mode, from the measured cost of a step;
* :mod:`~buoy_mooring_ros.simulation.host_buoy`: the host-driven buoy (``buoy.motion``);
* :mod:`~buoy_mooring_ros.simulation.failures`: when lines part (failure times, the
  checks of their tensions).
"""

from buoy_mooring_ros.simulation.host_buoy import MOTION_SAMPLE_PERIOD
from buoy_mooring_ros.simulation.run import is_finite
from buoy_mooring_ros.simulation.run import Simulation
from buoy_mooring_ros.simulation.start import start_state
from buoy_mooring_ros.simulation.start import StartupError
from buoy_mooring_ros.simulation.start import static_solution
from buoy_mooring_ros.simulation.start import static_state
from buoy_mooring_ros.simulation.step_floor import FLOOR_LIMIT

__all__ = ['FLOOR_LIMIT', 'MOTION_SAMPLE_PERIOD', 'Simulation', 'StartupError',
           'is_finite', 'start_state', 'static_solution', 'static_state']
