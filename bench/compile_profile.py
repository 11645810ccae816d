"""
Where a cold compile of the model goes: numba's compile time per kernel, one warm-up tick.

The package is copied to a temporary directory without its cache, and a child Python
(this script, ``--child``) imports it from there (``-P``, nothing else on the path) and runs
:func:`buoy_mooring_ros.warm_up.compile_kernels` on ``--params`` while a listener on
numba's ``numba:compile`` events times every compilation.  Per kernel: the seconds of its
own compilation (exclusive: without the compilations of callees that it triggered), the
seconds with them (inclusive), and how many times it compiled (each time is a signature).
Also the import (the helpers with a signature compile on import), the warm-up, and the
time inside compilations in all (the outermost ones).

A cold compile keeps one core busy for one to two minutes.  Run from the repository root:
``.venv/bin/python bench/compile_profile.py [--params config/default.yaml] [--top 20]``.
"""
import argparse
from collections import defaultdict
from pathlib import Path
import shutil
import subprocess
import sys
import tempfile
import time

REPO = Path(__file__).resolve().parents[1]
PACKAGE = 'buoy_mooring_ros'


def profile(params: Path, top: int) -> None:
    """Compile the kernels with ``params`` timing each compilation; print the table."""
    from numba.core import event

    records = []

    class Recorder(event.Listener):
        def on_start(self, ev):
            records.append((True, time.perf_counter(), ev.data['dispatcher'].py_func))

        def on_end(self, ev):
            records.append((False, time.perf_counter(), ev.data['dispatcher'].py_func))

    event.register('numba:compile', Recorder())
    start = time.perf_counter()
    from buoy_mooring_ros import warm_up
    imported = time.perf_counter()
    warm_up.compile_kernels(params)
    done = time.perf_counter()
    own, total, count, stack = defaultdict(float), defaultdict(float), defaultdict(int), []
    outermost = 0.0
    for starts, when, function in records:
        name = function.__module__.rsplit('.', 1)[-1] + '.' + function.__name__
        if starts:
            stack.append([name, when, 0.0])
            continue
        name, began, children = stack.pop()
        total[name] += when - began
        own[name] += when - began - children
        count[name] += 1
        if stack:
            stack[-1][2] += when - began
        else:
            outermost += when - began
    print(f'import {imported - start:.1f} s, warm-up {done - imported:.1f} s; '
          f'{sum(count.values())} compilations, {outermost:.1f} s in all')
    for name in sorted(own, key=own.get, reverse=True)[:top]:
        print(f'{own[name]:7.2f} s own {total[name]:7.2f} s with callees  '
              f'x{count[name]}  {name}')


def main(argv=None) -> int:
    """Copy the package without its cache, compile it cold in a child, print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--params', type=Path, default=REPO / 'config' / 'default.yaml')
    parser.add_argument('--top', type=int, default=20, help='kernels to list')
    parser.add_argument('--child', action='store_true', help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        profile(args.params, args.top)
        return 0
    with tempfile.TemporaryDirectory(prefix='compile_profile_') as tmp:
        shutil.copytree(REPO / PACKAGE, Path(tmp) / PACKAGE,
                        ignore=shutil.ignore_patterns('__pycache__'))
        # -P: the copy on PYTHONPATH only, not this script's directory or the repository.
        command = [sys.executable, '-P', str(Path(__file__).resolve()), '--child',
                   '--params', str(args.params.resolve()), '--top', str(args.top)]
        done = subprocess.run(command,
                              cwd=tmp, env={'PATH': '/usr/bin:/bin', 'PYTHONPATH': tmp},
                              stdin=subprocess.DEVNULL)
    return done.returncode


if __name__ == '__main__':
    sys.exit(main())
