"""
Physics of the buoy and its mooring lines, and the dataclasses it is made from.

numpy, scipy, numba and the standard library only.  No ROS, no plotting, no YAML, and
nothing of the package outside model/ (test/test_library_imports.py checks the imports).
The parameters (their schema, limits and ``from_params``, which builds the frozen
dataclasses of :mod:`~buoy_mooring_ros.model.system` from them) and the parameter files
are the interface layer's (:mod:`buoy_mooring_ros.interface`).
"""
