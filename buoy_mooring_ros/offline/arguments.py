"""
The command line of ``buoy-mooring-sim``: its subcommands, options and ``--set`` overrides.

:func:`build_parser` declares every subcommand and option once (the usage in
:mod:`buoy_mooring_ros.offline.cli`'s docstring); the parsed ``args.command`` names the
subcommand that :func:`buoy_mooring_ros.offline.cli.main` runs.  A bad command line
raises :class:`UsageError` (exit status 2) instead of printing argparse's usage.
"""

import argparse
from typing import Optional, Sequence

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.offline import bag as bags
from buoy_mooring_ros.offline import plots

PROGRAM = 'buoy-mooring-sim'
DEFAULT_OUTPUT_STEP = 0.1
"""Default time between two output rows (s)."""


class UsageError(Exception):
    """A bad command line; ``str(error)`` is the one-line message."""


class _Parser(argparse.ArgumentParser):
    """Argument parser that raises :class:`UsageError` instead of printing usage."""

    def error(self, message: str):
        raise UsageError(message)


def parse_overrides(items: Optional[Sequence[str]]) -> dict:
    """
    Return the ``--set key=value`` items as a flat parameter dict.

    Raises :class:`schema.ConfigError` for an item without ``=`` or a value that is not
    YAML; unknown keys are rejected later by :func:`parameters.from_params`.
    """
    overrides = {}
    for item in items or ():
        key, equals, text = item.partition('=')
        key = key.strip()
        if not equals or not key:
            raise schema.ConfigError('--set', f'expected key=value (got {item!r})')
        overrides[key] = parameter_files.read_yaml_value(text, key)
    return overrides


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of the command line."""
    parser = _Parser(prog=PROGRAM, description='Simulate a buoy, submerged or afloat, on '
                     "lumped-mass mooring lines offline, from the node's parameter file.")
    commands = parser.add_subparsers(dest='command', required=True, parser_class=_Parser)
    overrides = {'action': 'append', 'metavar': 'KEY=VALUE',
                 'help': 'override a parameter (flat name as in the file, value as YAML); '
                         'repeatable'}

    eq = commands.add_parser('equilibrium', help='print the static equilibrium (no waves) '
                             'as a JSON snapshot')
    eq.add_argument('params', metavar='PARAMS.yaml', help='parameter file of the node')
    eq.add_argument('--set', **overrides)

    run = commands.add_parser('run', help='integrate from the initial state and write the '
                              'time series')
    run.add_argument('params', metavar='PARAMS.yaml', help='parameter file of the node')
    run.add_argument('--duration', type=float, required=True, metavar='S',
                     help='simulated time (s)')
    run.add_argument('--output-step', type=float, metavar='S',
                     help=f'time between outputs (s, default {DEFAULT_OUTPUT_STEP:g}; '
                          f"for --bag the node's tick, 1 / publish_rate)")
    run.add_argument('--csv', metavar='FILE', help='write one row per output time')
    run.add_argument('--json', metavar='FILE', help='write the list of snapshots')
    run.add_argument('--events', metavar='FILE.csv',
                     help='write the slack, snap and part events (t, line, segment, kind, '
                          'tension)')
    run.add_argument('--plot', metavar='FILE.png', help='draw a figure (needs matplotlib)')
    run.add_argument('--figure', choices=plots.KINDS, default='auto',
                     help='figure of --plot (default: auto, from the data)')
    run.add_argument('--profile-times', type=float, nargs='+', metavar='T',
                     help='times (s) of the line profiles (default: the last output)')
    run.add_argument('--bag', metavar='NAME',
                     help='write the rosbag2 directory NAME, as `ros2 bag record -o NAME` '
                          "would, with the node's topics (needs rosbags)")
    run.add_argument('--bag-storage', choices=bags.STORAGES, default='mcap',
                     help='storage of --bag (default: mcap)')
    run.add_argument('--set', **overrides)
    run.add_argument('--quiet', action='store_true', help='no progress bar on stderr')

    cmp = commands.add_parser('compare', help='differences of a run CSV against a '
                              'reference CSV')
    cmp.add_argument('run', metavar='RUN.csv')
    cmp.add_argument('reference', metavar='REFERENCE.csv')
    cmp.add_argument('--columns', nargs='+', metavar='PATTERN',
                     help='compare only the columns matching these shell patterns '
                          '(e.g. "lines.*.tensions.0")')
    cmp.add_argument('--json', action='store_true', help='print JSON instead of a table')
    cmp.add_argument('--tolerance', type=float, metavar='X',
                     help='exit with status 1 when an RMS difference exceeds X')

    imp = commands.add_parser('import-moordyn', help='write the parameter file of a MoorDyn '
                              'v2 input file')
    imp.add_argument('file', metavar='FILE', help='MoorDyn v2 input file')
    imp.add_argument('-o', '--output', metavar='PARAMS.yaml',
                     help='parameter file to write (default: stdout)')
    imp.add_argument('--ignore-bending', action='store_true',
                     help="drop the line types' bending stiffness EI instead of refusing it")

    exp = commands.add_parser('export-moordyn', help='write the MoorDyn v2 input file of a '
                              'parameter file')
    exp.add_argument('params', metavar='PARAMS.yaml', help='parameter file of the node')
    exp.add_argument('-o', '--output', metavar='FILE',
                     help='MoorDyn input file to write (default: stdout)')
    exp.add_argument('--set', **overrides)
    _add_sweep(commands, overrides)
    return parser


def _add_sweep(commands, overrides: dict) -> None:
    """Add the subcommand ``sweep`` to the parser's ``commands``."""
    swp = commands.add_parser('sweep', help='runs of a grid of parameters and seeds on Dask, '
                              'with a results table')
    swp.add_argument('params', metavar='PARAMS.yaml', help='parameter file of the node')
    swp.add_argument('--grid', action='append', metavar='KEY=V1,V2,...',
                     help='values of a parameter (flat name, values as YAML); the sweep is '
                          'the product of the grids; repeatable')
    swp.add_argument('--seeds', type=int, default=1, metavar='N',
                     help="seeds per grid point: waves.spectrum.seed = the file's, +1, ... "
                          '(default 1)')
    swp.add_argument('--duration', type=float, required=True, metavar='S',
                     help='simulated time of each run (s)')
    swp.add_argument('--output-step', type=float, default=DEFAULT_OUTPUT_STEP, metavar='S',
                     help=f'time between outputs (s, default {DEFAULT_OUTPUT_STEP:g})')
    swp.add_argument('--out', required=True, metavar='DIR',
                     help='directory of the tables (made if missing; resumed if it holds '
                          'this sweep)')
    swp.add_argument('--scheduler', metavar='ADDRESS',
                     help='an existing dask.distributed scheduler (default: a local '
                          "cluster on this machine's cores)")
    swp.add_argument('--workers', type=int, metavar='N',
                     help='worker processes of the local cluster (default: the cores)')
    swp.add_argument('--plot', action='store_true',
                     help='draw DIR/max_tension.png: the largest tension against Hs, one '
                          'curve per Tp (needs matplotlib)')
    swp.add_argument('--csv-runs', action='store_true',
                     help="write each run's CSV (as run --csv) to DIR/csv/<run_id>.csv")
    swp.add_argument('--bags', action='store_true',
                     help="write each run's bag (as run --bag) to DIR/bags/<run_id>/")
    swp.add_argument('--set', **overrides)
    swp.add_argument('--quiet', action='store_true', help='no progress on stderr')
