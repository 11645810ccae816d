"""
Real time for large moorings (issue 26): the node at real_time_factor 1 as lines and masses grow.

Writes the parameter files of a spread mooring of §11's buoy and lines
(config/paper_11_three_lines_in_waves.yaml: the 0.75 m sphere 16 m above the seabed in
25 m of water, 20 m lines anchored 12 m from the axis) with N lines evenly spaced in
azimuth (line l0 on +x) and n masses per line, started at the static equilibrium, in
two seas towards +x, both of period 5 s:

* ``small``: amplitude 0.1 m, the sea of the scaling series (bench/cases/fine_*.yaml),
  in which §11's three lines stay taut (more lines share the buoy's net buoyancy, and
  with 8 the troughs slacken them);
* ``section11``: §11's amplitude, 0.25 m, whose troughs slacken the lines and whose
  crests snap them taut.

Then it runs each file in the installed node at real_time_factor 1 for ``--seconds``
of wall time, as bench/node_speed.py does (it uses its measurement), and prints a
Markdown table: the real-time factor over 10 s windows (min / median), the steps at
the integrator's floor and the largest error estimate accepted there (the accuracy that
real time costs, docs/model.md "Real time"), statuses at ERROR, and the exit status.

Run from the repository root after ``make test`` (which installs the node in .venv)::

    .venv/bin/python bench/large_moorings.py --lines 3 8 16 --masses 10 50 100 --seconds 60

The files go to ``--out`` (default: a temporary directory, removed afterwards).
Measurements are in docs/benchmarks.md, "Real time for large moorings".
"""
import argparse
import math
import os
from pathlib import Path
import sys
import tempfile
from typing import List

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import node_speed  # noqa: E402

from buoy_mooring_ros.interface import parameter_files  # noqa: E402

PAPER_11 = node_speed.REPO / 'config' / 'paper_11_three_lines_in_waves.yaml'
ANCHOR_RADIUS = 12.0
"""m: the anchors' distance from the axis, §11's d."""
SEAS = {'small': 0.1, 'section11': 0.25}
"""Wave amplitude (m) of each sea, period 5 s."""
PERIOD = 5.0
"""s, §11's wave period."""
LINE_KEYS = ('length', 'diameter', 'youngs_modulus', 'mass_per_length', 'damping')
"""The properties of §11's line a1 that every line takes."""


def mooring(lines: int, masses: int, sea: str) -> dict:
    """Return the flat parameters of ``lines`` lines of ``masses`` masses in ``sea``."""
    paper = parameter_files.load_parameter_files([PAPER_11], node_speed.NODE_NAME)
    flat = {key: value for key, value in paper.items()
            if not key.startswith('line.') and key != 'lines'}
    names = [f'l{i}' for i in range(lines)]
    flat.update({'lines': names, 'initial_state': 'equilibrium',
                 'waves.components': [2.0 * SEAS[sea], PERIOD, 0.0, 0.0]})
    for i, name in enumerate(names):
        azimuth = 2.0 * math.pi * i / lines
        flat[f'line.{name}.end_point'] = [ANCHOR_RADIUS * math.cos(azimuth),
                                          ANCHOR_RADIUS * math.sin(azimuth), 0.0]
        flat[f'line.{name}.masses'] = masses
        for key in LINE_KEYS:
            flat[f'line.{name}.{key}'] = paper[f'line.a1.{key}']
    return flat


def write_files(folder: Path, lines: List[int], masses: List[int],
                seas: List[str]) -> List[tuple]:
    """Write one parameter file per (sea, lines, masses) into ``folder``; return them so."""
    files = []
    for sea in seas:
        for count in lines:
            for n in masses:
                path = folder / f'{sea}_{count}x{n}.yaml'
                header = (f"§11's buoy on {count} of its lines, {n} masses each, in the "
                          f'{sea} sea (bench/large_moorings.py)')
                path.write_text(parameter_files.dump_parameter_file(
                    mooring(count, n, sea), header=header))
                files.append((path, count, n))
    return files


def table(rows: List[tuple]) -> str:
    """Return the Markdown table of (file name, degrees of freedom, node result) rows."""
    out = ['| file | degrees of freedom | node r over 10 s windows: min / median (windows) '
           '| integrator steps | steps at the floor | largest error at the floor '
           '(x tolerance) | statuses at ERROR | simulated time (s) | exit |',
           '|---|---|---|---|---|---|---|---|---|']
    for name, dof, node in rows:
        floor = node['floor']
        steps = 'n/a' if floor is None else floor[2]
        share = 'n/a' if floor is None else f'{100.0 * floor[0] / max(floor[2], 1):.3g} %'
        error = 'n/a' if floor is None else f'{floor[3]:.3g}'
        sim_time = 'n/a' if node['sim_time'] is None else f'{float(node["sim_time"]):.1f}'
        out.append(f'| `{name}` | {dof} | {node_speed.window_summary(node["windows"])} '
                   f'| {steps} | {share} | {error} | {node["errors"]} | {sim_time} '
                   f'| {node["exit"]} |')
    return '\n'.join(out)


def parse_args(argv=None) -> argparse.Namespace:
    """Return the command line's options (``--help``)."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--lines', nargs='+', type=int, default=[3, 8, 16],
                        help='numbers of lines (default 3 8 16)')
    parser.add_argument('--masses', nargs='+', type=int, default=[10, 50, 100],
                        help='masses per line (default 10 50 100)')
    parser.add_argument('--seas', nargs='+', choices=sorted(SEAS), default=list(SEAS),
                        help='seas (default: small section11)')
    parser.add_argument('--seconds', type=float, default=60.0,
                        help='wall seconds of each node run after its first /diagnostics '
                             '(default 60)')
    parser.add_argument('--out', type=Path, help='folder of the parameter files (kept)')
    parser.add_argument('--domain', type=int, default=88,
                        help='ROS_DOMAIN_ID of this process and the nodes (default 88)')
    return parser.parse_args(argv)


def main(argv=None) -> int:
    """Write the files, run the node on each, print the table; 1 if a node exited badly."""
    args = parse_args(argv)
    speed = node_speed.parse_args(['--real-time-factor', '1', '--seconds', str(args.seconds),
                                   '--domain', str(args.domain), '--startup-timeout', '300'])
    rows = []
    with tempfile.TemporaryDirectory(prefix='large_moorings_') as tmp, \
            node_speed.probe_node('large_moorings_probe', args.domain) as probe:
        folder = args.out or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        for path, count, n in write_files(folder, args.lines, args.masses, args.seas):
            load = ', '.join(f'{value:.2f}' for value in os.getloadavg())
            node = node_speed.measure_node(path, probe, speed)
            rows.append((path.name, 6 + 3 * count * n, node))
            print(f'{path.name} (load at start {load}): r min / median '
                  f'{node_speed.window_summary(node["windows"])}, '
                  f'{node_speed.floor_summary(node["floor"])}, {node["errors"]} '
                  f'statuses at ERROR, exit {node["exit"]}'
                  + (f' ({node["note"]})' if node['note'] else ''), flush=True)
    print()
    print(table(rows))
    return 0 if all(node['exit'] == 0 for _, _, node in rows) else 1


if __name__ == '__main__':
    sys.exit(main())
