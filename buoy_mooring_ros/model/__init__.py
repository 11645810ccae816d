"""
Physics of the buoy and its mooring lines: numpy, scipy, numba and the standard library.

No ROS, no plotting, no YAML (no parameter files: the layers above read them), and
nothing of the package outside model/ (test/test_library_imports.py checks the imports).
"""
