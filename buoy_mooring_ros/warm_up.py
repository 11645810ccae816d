"""
Compile the model's kernels ahead of the first start: ``python -m buoy_mooring_ros.warm_up``.

numba compiles each kernel the first time it runs and caches the machine code next to
the installed modules (``__pycache__/*.nbi``, ``*.nbc``), so only the first run pays for
it (docs/benchmarks.md, "Start-up").  The package's build runs this module on the built
tree (setup.py's ``build_py``), so that ``colcon build`` and ``pip install .`` install the
cache with the modules; ``make run`` and ``make test`` build without it and call this
module right after installing instead, which keeps the installed cache while the model is
unchanged.  The node, the offline command and the processes a test starts then load the
cache instead of compiling; the test suite's session fixture calls
:func:`compile_kernels` too (a no-op once cached).  One tick of one parameter file is
enough: the kernels are typed by the arrays they take, which have the same types for
every file.

A build that could not compile (numba not importable by the building Python, e.g. a
``pip install .`` into a venv without the requirements yet) leaves it to the node's first
start; the node says which of the two it is doing (:func:`start_message`).
"""

import argparse
import os
from pathlib import Path
import sys
import time
from typing import Optional, Sequence

from buoy_mooring_ros import model
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.simulation import Simulation

TICK = 0.02
"""Simulated seconds of the warm-up run (s): one publish tick, every kernel once."""

COMPILE_TIME = '1-2 minutes'
"""Wall time of a compilation of every kernel on one core (docs/benchmarks.md, "First start
where the package is built": 51-75 s at load 2-4, 131 s with another job on the core)."""

MODEL_CACHE = Path(model.__file__).parent / '__pycache__'
"""numba's cache of the model's kernels when next to the modules (with the source hash)."""


def start_message(cache: Path = MODEL_CACHE) -> str:
    """
    Return what the first simulation of a process does with the kernels, and how long.

    The compiled kernels are loaded from ``cache`` when it holds them and numba may use it
    (writable, no ``NUMBA_CACHE_DIR``), else compiled; numba compiles a cached kernel
    again when it was built for another CPU, numba or model source.
    """
    if os.environ.get('NUMBA_CACHE_DIR'):
        return (f'loading the compiled model from NUMBA_CACHE_DIR, or compiling it if not '
                f'there ({COMPILE_TIME}, once)')
    if not any(cache.glob('*.nbi')):
        return (f'compiling the model: {cache} holds no compiled kernels (this install was '
                f'built without them); {COMPILE_TIME}, once, then numba caches them there')
    if not os.access(cache, os.W_OK):
        return (f'compiling the model: numba does not use {cache} (not writable) and caches '
                f'in its user directory instead; {COMPILE_TIME}, once')
    return (f'loading the compiled model from {cache} (it compiles again, {COMPILE_TIME}, '
            'if the cache was built for another CPU or numba version)')


def compile_kernels(params_file) -> float:
    """Run ``params_file`` for one tick from its start state; return the wall time (s)."""
    start = time.monotonic()
    Simulation(parameter_files.load_system(Path(params_file))).advance(TICK)
    return time.monotonic() - start


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Compile the kernels with the parameter file given (default: the shipped default)."""
    parser = argparse.ArgumentParser(prog='python -m buoy_mooring_ros.warm_up',
                                     description=__doc__.split('\n')[1])
    parser.add_argument('params_file', nargs='?', type=Path,
                        default=Path('config') / 'default.yaml',
                        help='parameter file to run for one tick (default: %(default)s)')
    args = parser.parse_args(argv)
    try:
        seconds = compile_kernels(args.params_file)
    except (OSError, schema.ConfigError) as error:
        print(f'{parser.prog}: {error}', file=sys.stderr)
        return 2
    print(f'model kernels compiled (or loaded from the cache) in {seconds:.1f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
