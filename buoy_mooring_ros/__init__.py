"""
ROS 2 simulation of a submerged buoy on lumped-mass mooring lines.

Importing the package does nothing but define it; numba's cache of the model's kernels
is checked where the kernels are declared (:mod:`buoy_mooring_ros.model.kernel_cache`).
"""
