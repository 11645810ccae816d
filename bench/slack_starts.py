"""
Which start of the static solve converges on slack lines and heaps.

config/seabed_friction.yaml in still water, pushed by ``--pushes`` (N, towards -x: a2
and a3 go slack, heaps from about 2 kN on), with each number of ``--masses`` a line.
For each case: whether Newton's method converges from the first start (the buoy's pose
on the lines' continuous catenaries), from the second (on the lumped lines'
catenaries), or from neither, where :func:`equilibrium.solve` hands over to least
squares (not run here: it takes up to minutes where it fails), and the seconds the
starts took.  docs/model.md, "Slack lines and heaps", has the table.
"""

import argparse
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

FILE = Path(__file__).resolve().parents[1] / 'config' / 'seabed_friction.yaml'


def model_of(push: float, masses: int) -> MooringModel:
    """Return the file's model pushed ``push`` N towards -x, ``masses`` a line, still water."""
    lines = parameter_files.load_parameter_file(FILE)['lines']
    return MooringModel(parameter_files.load_system(FILE, {
        'waves.components': [], 'current': [0.0, 0.0, 0.0],
        'external.force': [-push, 0.0, 0.0],
        **{f'line.{line}.masses': masses for line in lines}}))


def converges(model: MooringModel) -> str:
    """Return 'first', 'second' or 'neither': the start from which Newton's method converges."""
    starts = equilibrium._starts(model, model.initial_state(), 0.0, False)
    for name, start in zip(('first', 'second'), starts):
        if equilibrium._by_newton(model, *start, 0.0) is not None:
            return name
    return 'neither'


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--pushes', type=float, nargs='+',
                        default=[1500.0, 2000.0, 2500.0, 3000.0, 4500.0])
    parser.add_argument('--masses', type=int, nargs='+',
                        default=[5, 8, 12, 16, 20, 25, 30, 35, 40, 50])
    args = parser.parse_args()
    print('push_N masses start seconds')
    for push in args.pushes:
        for masses in args.masses:
            model = model_of(push, masses)
            began = time.perf_counter()
            start = converges(model)
            print(f'{push:g} {masses} {start} {time.perf_counter() - began:.2f}', flush=True)


if __name__ == '__main__':
    main()
