"""
Compile the model's kernels ahead of the first start: ``python -m buoy_mooring_ros.warm_up``.

numba compiles each kernel the first time it runs and caches the machine code next to
the installed modules (``__pycache__/*.nbi``, ``*.nbc``), so only the first run after an
install pays for it (docs/benchmarks.md, "Start-up").  ``make run`` and ``make test``
call this module right after installing the package, so that the node, the offline
command and the processes a test starts load the cache instead of compiling; the test
suite's session fixture calls :func:`compile_kernels` too (a no-op once cached).  One
tick of one parameter file is enough: the kernels are typed by the arrays they take,
which have the same types for every file.

An installation made otherwise (``colcon build``, ``pip install``) compiles on its first
start instead; the node logs "preparing the compiled model" while it does.
"""

import argparse
from pathlib import Path
import sys
import time
from typing import Optional, Sequence

from buoy_mooring_ros import parameter_files
from buoy_mooring_ros.model import config
from buoy_mooring_ros.simulation import Simulation

TICK = 0.02
"""Simulated seconds of the warm-up run (s): one publish tick, every kernel once."""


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
    except (OSError, config.ConfigError) as error:
        print(f'{parser.prog}: {error}', file=sys.stderr)
        return 2
    print(f'model kernels compiled (or loaded from the cache) in {seconds:.1f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
