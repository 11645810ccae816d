"""Packaging of buoy_mooring_ros for colcon (ament_python) and for pip (a venv)."""
from glob import glob
import sys

from setuptools import find_packages
from setuptools import setup

PACKAGE = 'buoy_mooring_ros'
SHARE = f'share/{PACKAGE}'
EXECUTABLES = ['mooring_node', 'buoy-mooring-sim']

# Where `ros2 run` looks for executables: <prefix>/lib/<package>/. colcon runs
# `setup.py install` or `setup.py develop`, and setup.cfg sends the console scripts there.
# A wheel (`pip install .` into a venv) always puts console scripts into bin/, so the
# wheel also carries small copies of them in lib/<package>/ (scripts/, mode 755). colcon
# builds leave the copies out: both would land on the same path, and which one is kept
# would depend on the order of setuptools' install steps (today the console script wins,
# with and without --symlink-install). An editable install (`pip install -e .`) installs
# no data files at all, so it is no ROS prefix: `make` installs non-editably.
WHEEL_COMMANDS = {'bdist_wheel'}
ROS_RUN_COPIES = [(f'lib/{PACKAGE}', [f'scripts/{name}' for name in EXECUTABLES])]

data_files = [
    ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
    (SHARE, ['package.xml']),
    (f'{SHARE}/config', sorted(glob('config/*.yaml') + glob('config/*.csv'))),
    (f'{SHARE}/launch', sorted(glob('launch/*.launch.py'))),
    (f'{SHARE}/rviz', sorted(glob('rviz/*.rviz'))),
]
if WHEEL_COMMANDS.intersection(sys.argv):
    data_files += ROS_RUN_COPIES

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=data_files,
    python_requires='>=3.11',
    install_requires=['numpy', 'scipy', 'numba', 'PyYAML'],
    # sweep: `buoy-mooring-sim sweep` (offline/sweep.py, the only module importing dask).
    extras_require={'plot': ['matplotlib'], 'bag': ['rosbags>=0.11,<0.12'],
                    'sweep': ['dask[distributed]', 'pyarrow'], 'test': ['pytest']},
    zip_safe=False,
    maintainer='buoy_mooring_ros maintainers',
    maintainer_email='maintainers@users.noreply.buoymooringros.example',
    description='Submerged buoy on lumped-mass mooring lines in waves, as a ROS 2 node.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'mooring_node = buoy_mooring_ros.ros.node:main',
            'buoy-mooring-sim = buoy_mooring_ros.offline.cli:main',
        ],
        # Fixtures for tests that start the node (README.md, "Testing with the node").
        'pytest11': ['buoy_mooring_ros.testing = buoy_mooring_ros.testing'],
    },
)
