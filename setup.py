"""Packaging of buoy_mooring_ros for colcon (ament_python) and for pip (a venv)."""
from glob import glob
import os
from pathlib import Path
import subprocess
import sys
import tempfile

from setuptools import find_packages
from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.command.develop import develop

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

# The model's kernels are compiled where the package is built (docs/interface.md, "First
# start"): build_py runs `python -m buoy_mooring_ros.warm_up` on the built tree, so numba's
# cache (model/__pycache__/*.nbi, *.nbc, and the source hash kernels.sha256) is in build/lib
# and the install copies it with the modules: colcon's `setup.py install`, and the wheel of
# `pip install .`. `colcon build --symlink-install` runs `setup.py develop` instead, in a
# directory whose package is a link to the source: develop compiles there (the source
# tree's model/__pycache__, which the source's test runs use too). numba keys each cached
# kernel by its source file's SHA-256 (numba 0.68; older releases: its mtime and size,
# which `setup.py install` keeps and a wheel does not), the Python version and the CPU, so
# a cache from another source or machine is not used; model/kernel_cache.py drops the
# whole cache when any model file differs from the one it was built from (before the first
# kernel is declared).
COMPILE_SWITCH = 'BUOY_MOORING_ROS_COMPILE'
"""0 builds without the kernels (the Makefile does: it compiles after installing)."""
WARM_UP_FILE = Path(__file__).resolve().parent / 'config' / 'default.yaml'
RUN_TIME_MODULES = 'import numba, numpy, scipy, yaml'


def kernel_env(build_lib: Path) -> dict:
    """
    Return the environment of the warm-up: the built tree first on the path.

    pip builds a wheel in an isolated environment (a PYTHONPATH entry under a
    pip-build-env-* directory that hides the site-packages); the warm-up leaves it out, so
    that it compiles with the numba, numpy and scipy that the installed node will run
    with. numba's switches that would send the cache elsewhere or skip it are dropped.
    """
    env = {name: value for name, value in os.environ.items()
           if name not in ('NUMBA_CACHE_DIR', 'NUMBA_DISABLE_JIT')}
    paths = [path for path in env.get('PYTHONPATH', '').split(os.pathsep)
             if path and 'pip-build-env-' not in path]
    env['PYTHONPATH'] = os.pathsep.join([str(build_lib), *paths])
    return env


def compile_kernels(build_lib: Path) -> None:
    """Compile the model's kernels into ``build_lib``'s package, or say why not."""
    env = kernel_env(build_lib)
    run = {'env': env, 'cwd': tempfile.gettempdir(), 'stdin': subprocess.DEVNULL}
    found = subprocess.run([sys.executable, '-P', '-c', RUN_TIME_MODULES],
                           capture_output=True, **run)
    reason = (f'{sys.executable} cannot import numba, numpy, scipy and PyYAML'
              if found.returncode else None if WARM_UP_FILE.is_file() else
              f'no {WARM_UP_FILE} to run')
    if reason:
        print(f'{PACKAGE}: the model is not compiled at build time ({reason}); the node'
              ' compiles it on its first start', flush=True)
        return
    print(f'{PACKAGE}: compiling the model into {build_lib / PACKAGE / "model"}/__pycache__'
          ' (1-2 minutes of one core, once)', flush=True)
    done = subprocess.run([sys.executable, '-P', '-m', f'{PACKAGE}.warm_up', str(WARM_UP_FILE)],
                          **run)
    if done.returncode:
        print(f'{PACKAGE}: warning: the warm-up failed (status {done.returncode}); the node'
              ' compiles the model on its first start', flush=True)


class BuildPyWithKernels(build_py):
    """build_py, then the model's kernels compiled into the built package."""

    def run(self) -> None:
        """Copy the modules, then compile (not for an editable install, nor when switched off)."""
        super().run()
        if (self.dry_run or getattr(self, 'editable_mode', False)
                or os.environ.get(COMPILE_SWITCH, '1') == '0'):
            return
        compile_kernels(Path(self.build_lib).resolve())

    def get_outputs(self, include_bytecode: bool = True) -> list:
        """Return the built files with the cache, so that the install's record lists it."""
        cache = Path(self.build_lib) / PACKAGE / 'model' / '__pycache__'
        kernels = [*cache.glob('*.nbi'), *cache.glob('*.nbc'), *cache.glob('kernels.sha256')]
        return super().get_outputs(include_bytecode) + sorted(str(path) for path in kernels)


class DevelopWithKernels(develop):
    """develop, then the model's kernels compiled where the package is linked from."""

    def run(self) -> None:
        """Link the package, then compile (not when uninstalling, nor when switched off)."""
        super().run()
        if self.dry_run or self.uninstall or os.environ.get(COMPILE_SWITCH, '1') == '0':
            return
        compile_kernels(Path(__file__).absolute().parent)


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
    description='A buoy, submerged or afloat, on lumped-mass mooring lines in waves, as a '
                'ROS 2 node.',
    license='Apache-2.0',
    cmdclass={'build_py': BuildPyWithKernels, 'develop': DevelopWithKernels},
    entry_points={
        'console_scripts': [
            'mooring_node = buoy_mooring_ros.ros.node:main',
            'buoy-mooring-sim = buoy_mooring_ros.offline.cli:main',
        ],
        # Fixtures for tests that start the node (README.md, "Testing with the node").
        'pytest11': ['buoy_mooring_ros.testing = buoy_mooring_ros.testing'],
    },
)
