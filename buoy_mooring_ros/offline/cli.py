"""
The offline command ``buoy-mooring-sim``: the node's model without ROS.

Reads the node's parameter files (``buoy_mooring: ros__parameters:``) with the node's
reader (:mod:`buoy_mooring_ros.interface.parameter_files`, ROS 2's rules), runs them on the node's
simulation layer (:class:`buoy_mooring_ros.simulation.Simulation`: the same start state)
and imports no ROS package::

    buoy-mooring-sim equilibrium PARAMS.yaml [--set key=value ...]
    buoy-mooring-sim run PARAMS.yaml --duration S [--output-step S] [--csv FILE] [--events FILE]
        [--json FILE] [--plot FILE.png] [--figure KIND] [--profile-times T ...]
        [--bag NAME [--bag-storage mcap|sqlite3]] [--set key=value ...] [--quiet]
    buoy-mooring-sim compare RUN.csv REFERENCE.csv [--columns PATTERN ...] [--json]
        [--tolerance X]
    buoy-mooring-sim import-moordyn FILE [-o PARAMS.yaml] [--ignore-bending]
    buoy-mooring-sim export-moordyn PARAMS.yaml [-o FILE] [--set key=value ...]
    buoy-mooring-sim sweep PARAMS.yaml --grid KEY=V1,V2,... [--grid ...] [--seeds N]
        --duration S [--output-step S] --out DIR [--scheduler ADDRESS | --workers N]
        [--plot] [--csv-runs] [--bags] [--set key=value ...] [--quiet]

``equilibrium`` prints the static equilibrium (no waves) as one JSON snapshot; ``run``
integrates from the file's initial state and writes the time series (layout in
:mod:`buoy_mooring_ros.offline.series`), printing the final snapshot; ``compare`` prints
the RMS and largest differences of a run against a reference CSV
(:mod:`buoy_mooring_ros.offline.compare`); ``import-moordyn`` writes the parameter
file of a MoorDyn v2 input file and ``export-moordyn`` the MoorDyn v2 file of a parameter
file (:mod:`buoy_mooring_ros.moordyn`), to stdout without ``-o``, with what they
did not carry on stderr; ``sweep`` makes many runs on Dask and writes their tables
(:mod:`buoy_mooring_ros.offline.sweep`, imported only for it: dask is an optional extra).
Exit status: 0 on success; 1 when the model
fails (the static solve of ``equilibrium`` does not converge, an integration stops) or a
compare tolerance is exceeded; 2 for a bad option or file, including a start-up static
solve of ``run`` that fails (``initial_state``), as for the node: one line
``<parameter>: <reason>`` on stderr, the node's messages; 130 after Ctrl-C (a run still
writes what it computed).  No input ends in a traceback: an unforeseen error is one line
``buoy-mooring-sim: internal error (...)`` and status 1.
"""

import argparse
import contextlib
import importlib.util
import json
import math
from pathlib import Path
import signal
import sys
import threading
from typing import List, Optional, Sequence

import numpy as np

from buoy_mooring_ros import moordyn
from buoy_mooring_ros import simulation
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.system import SystemConfig
from buoy_mooring_ros.offline import bag as bags
from buoy_mooring_ros.offline import compare as comparison
from buoy_mooring_ros.offline import plots
from buoy_mooring_ros.offline import series
from buoy_mooring_ros.offline.progress import Progress

PROGRAM = 'buoy-mooring-sim'
DEFAULT_OUTPUT_STEP = 0.1
"""Default time between two output rows (s)."""
EXIT_FAILED, EXIT_USAGE, EXIT_INTERRUPTED = 1, 2, 130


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


def _system(args) -> SystemConfig:
    """
    Return the system of the parameter file and ``--set`` overrides of ``args``.

    The file is read with ROS 2's rules (``ros_rules``), so that this command refuses
    what the node refuses, with the same message.
    """
    return parameter_files.load_system(args.params, parse_overrides(args.set),
                                       ros_rules=True)


def cmd_equilibrium(args) -> int:
    """
    Print the static equilibrium of the file as one JSON snapshot.

    The snapshot has the mooring wrench too (``"mooring": {"force", "moment"}``, the
    lines' force on the buoy at rest and its moment about G,
    :func:`equilibrium.mooring_wrench`): with a prescribed buoy (a vessel), the load the
    host feels with the buoy held; and the buoy's wetted part (``"afloat"``,
    :func:`equilibrium.afloat`): a surface buoy's draft and displacement.
    """
    model = assembly.MooringModel(_system(args))
    state = simulation.static_state(model)
    force, moment = equilibrium.mooring_wrench(model, state)
    print(json.dumps({**outputs.snapshot(model, 0.0, state).to_dict(), 'mooring': {
        'force': force.tolist(), 'moment': moment.tolist()},
        'afloat': equilibrium.afloat(model, state)}))
    return 0


def output_times(duration: float, step: float) -> np.ndarray:
    """Return the output times 0, step, 2 step, ... and ``duration`` (s)."""
    count = max(int(math.ceil(duration / step - 1e-9)), 1)
    times = np.round(np.arange(count + 1) * step, 12)
    times[-1] = duration
    return times


def _check_run_options(args) -> None:
    """Raise ConfigError for a bad duration, output step or output file of ``run``."""
    for name, value in (('--duration', args.duration), ('--output-step', args.output_step)):
        if value is not None and not (math.isfinite(value) and value > 0.0):
            raise schema.ConfigError(name, f'must be a positive number of seconds (got '
                                           f'{value:g})')
    for option in ('csv', 'json', 'plot', 'events'):
        path = getattr(args, option)
        if path is not None and not Path(path).resolve().parent.is_dir():
            raise schema.ConfigError(f'--{option}', f'directory of {path} does not exist')
    if args.plot is not None and importlib.util.find_spec('matplotlib') is None:
        raise schema.ConfigError('--plot', 'needs matplotlib (pip install matplotlib)')
    if args.bag is not None:
        if Path(args.bag).exists():
            raise schema.ConfigError('--bag', f'{args.bag} exists already (a bag is written '
                                              f'to a new directory)')
        if not Path(args.bag).resolve().parent.is_dir():
            raise schema.ConfigError('--bag', f'directory of {args.bag} does not exist')
        if importlib.util.find_spec('rosbags') is None:
            raise schema.ConfigError('--bag', 'needs rosbags (pip install rosbags)')
    if args.profile_times and args.plot is None:
        raise schema.ConfigError('--profile-times', 'only with --plot')
    for t in args.profile_times or ():
        if not 0.0 <= t <= args.duration:
            raise schema.ConfigError('--profile-times', f'{t:g} s is outside the run '
                                                        f'(0 to {args.duration:g} s)')


class HeldInterrupt:
    """
    SIGINT handling of a run: KeyboardInterrupt at once, but never inside :meth:`held`.

    Inside ``with self.held():`` (the bookkeeping of one output: snapshot, CSV row) a
    SIGINT is kept and raised at the end of the block, so that the list of snapshots
    and the rows of the CSV always hold the same outputs.
    """

    def __init__(self) -> None:
        self._holding = False
        self._pending = False

    def _handler(self, signum, frame) -> None:
        if self._holding:
            self._pending = True
        else:
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def installed(self):
        """Install the handler for the block (main thread only; elsewhere do nothing)."""
        if threading.current_thread() is not threading.main_thread():
            yield
            return
        previous = signal.signal(signal.SIGINT, self._handler)
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)

    @contextlib.contextmanager
    def held(self):
        """Keep a SIGINT that arrives in the block until its end."""
        self._holding = True
        try:
            yield
        finally:
            self._holding = False
        if self._pending:
            self._pending = False
            raise KeyboardInterrupt


def cmd_run(args) -> int:
    """Integrate the file's system and write the time series."""
    _check_run_options(args)
    with np.errstate(all='ignore'):   # a failure is an exception, not a warning line
        run = simulation.Simulation(_system(args))
    times = output_times(args.duration, args.output_step or DEFAULT_OUTPUT_STEP)
    snapshots: List[outputs.Snapshot] = []
    status, message = 0, ''
    writer = series.CsvWriter(args.csv) if args.csv else None
    bag, bag_times = None, np.empty(0)
    if args.bag:
        bag_times = output_times(args.duration, args.output_step or 1.0 / parameters.parameter(
            run.system.params, 'publish_rate'))
        bag = bags.BagWriter(args.bag, run.system, run.model.line_lengths, args.bag_storage,
                             series.event_detector(run.model))
    events = series.EventWriter(args.events, run.model) if args.events else None
    progress = Progress(args.duration, enabled=not args.quiet)
    interrupt = HeldInterrupt()
    try:
        with interrupt.installed(), np.errstate(all='ignore'):
            for t in np.union1d(times, bag_times):
                snapshot = run.advance(t)
                with interrupt.held():
                    if t in bag_times:
                        bag.write(snapshot)
                    if t not in times:
                        continue
                    snapshots.append(snapshot)
                    if writer is not None:
                        writer.write(series.csv_row(snapshot, run.model))
                    if events is not None:
                        events.write(snapshot)
                    progress.update(t)
    except KeyboardInterrupt:
        status, message = EXIT_INTERRUPTED, 'interrupted'
    except RuntimeError as error:
        status, message = EXIT_FAILED, str(error)
    finally:
        progress.close()
    if writer is not None:
        writer.close()
    if bag is not None:
        bag.close()
    if events is not None:
        events.close()
    if status:
        reached = f'; kept {len(snapshots)} outputs up to t = {snapshots[-1].t:g} s' \
            if snapshots else ''
        print(f'{message}{reached}', file=sys.stderr)
    if not snapshots:
        return status or EXIT_FAILED
    try:
        _write_outputs(args, run.model, snapshots)
    except KeyboardInterrupt:
        print('interrupted while writing the outputs', file=sys.stderr)
        return EXIT_INTERRUPTED
    print(json.dumps(snapshots[-1].to_dict()))
    return status


def _write_outputs(args, model: assembly.MooringModel,
                   snapshots: Sequence[outputs.Snapshot]) -> None:
    """Write the JSON list and the figure that ``args`` ask for."""
    if args.json:
        series.write_json(args.json, [s.to_dict() for s in snapshots])
    if args.plot:
        title = f'{Path(args.params).name}, t = 0 to {snapshots[-1].t:g} s'
        plots.draw(args.plot, args.figure, series.Series(snapshots), model.config,
                   args.profile_times, title)


def _read_table(path: str) -> tuple:
    """Read a CSV table, raising ConfigError naming the file."""
    try:
        return series.read_csv(Path(path))
    except OSError as error:
        raise schema.ConfigError(path, f'cannot read CSV file ({error.strerror})')
    except (ValueError, UnicodeDecodeError) as error:
        raise schema.ConfigError(path, f'not a CSV table of numbers ({error})')


def cmd_compare(args) -> int:
    """Print the differences of a run against a reference CSV."""
    run_names, run = _read_table(args.run)
    reference_names, reference = _read_table(args.reference)
    try:
        result = comparison.compare(run_names, run, reference_names, reference,
                                    args.columns)
    except ValueError as error:
        raise schema.ConfigError(args.reference, str(error))
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        print(comparison.table(result))
    if args.tolerance is not None:
        over = [c.name for c in result.columns if c.rms > args.tolerance]
        if over:
            print(f'{len(over)} of {len(result.columns)} columns exceed the RMS tolerance '
                  f'{args.tolerance:g} (first: {over[0]})', file=sys.stderr)
            return EXIT_FAILED
    return 0


def _emit(text: str, output: Optional[str]) -> None:
    """Write ``text`` to the file ``output``, or to stdout when it is None."""
    if output is None:
        sys.stdout.write(text)
    else:
        Path(output).write_text(text)


def cmd_import_moordyn(args) -> int:
    """Write the parameter file of a MoorDyn v2 input file; notes on stderr."""
    params, notes = moordyn.read_moordyn(args.file, ignore_bending=args.ignore_bending)
    for note in notes:
        print(note, file=sys.stderr)
    header = (f'Imported from the MoorDyn file {Path(args.file).name} by {PROGRAM} '
              f'import-moordyn\n(docs/interface.md, "MoorDyn input files").')
    _emit(parameter_files.dump_parameter_file(params, header=header), args.output)
    return 0


def cmd_export_moordyn(args) -> int:
    """Write the MoorDyn v2 input file of a parameter file; notes on stderr."""
    system = _system(args)
    text = moordyn.write_moordyn(system, title=Path(args.params).name)
    for note in moordyn.export_notes(system):
        print(f'{args.params}: {note}', file=sys.stderr)
    _emit(text, args.output)
    return 0


def cmd_sweep(args) -> int:
    """Make a sweep on Dask (:mod:`buoy_mooring_ros.offline.sweep`)."""
    missing = [name for name in ('distributed', 'pyarrow')
               if importlib.util.find_spec(name) is None]
    if missing:
        raise schema.ConfigError('sweep', f'needs {" and ".join(missing)} (pip install '
                                          f'"dask[distributed]" pyarrow, or the extra '
                                          f'buoy_mooring_ros[sweep])')
    from buoy_mooring_ros.offline import sweep

    return sweep.cmd_sweep(args)


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of the command line."""
    parser = _Parser(prog=PROGRAM, description='Simulate a submerged buoy on lumped-mass '
                     "mooring lines offline, from the node's parameter file.")
    commands = parser.add_subparsers(dest='command', required=True, parser_class=_Parser)
    overrides = {'action': 'append', 'metavar': 'KEY=VALUE',
                 'help': 'override a parameter (flat name as in the file, value as YAML); '
                         'repeatable'}

    eq = commands.add_parser('equilibrium', help='print the static equilibrium (no waves) '
                             'as a JSON snapshot')
    eq.add_argument('params', metavar='PARAMS.yaml', help='parameter file of the node')
    eq.add_argument('--set', **overrides)
    eq.set_defaults(handler=cmd_equilibrium)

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
    run.set_defaults(handler=cmd_run)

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
    cmp.set_defaults(handler=cmd_compare)

    imp = commands.add_parser('import-moordyn', help='write the parameter file of a MoorDyn '
                              'v2 input file')
    imp.add_argument('file', metavar='FILE', help='MoorDyn v2 input file')
    imp.add_argument('-o', '--output', metavar='PARAMS.yaml',
                     help='parameter file to write (default: stdout)')
    imp.add_argument('--ignore-bending', action='store_true',
                     help="drop the line types' bending stiffness EI instead of refusing it")
    imp.set_defaults(handler=cmd_import_moordyn)

    exp = commands.add_parser('export-moordyn', help='write the MoorDyn v2 input file of a '
                              'parameter file')
    exp.add_argument('params', metavar='PARAMS.yaml', help='parameter file of the node')
    exp.add_argument('-o', '--output', metavar='FILE',
                     help='MoorDyn input file to write (default: stdout)')
    exp.add_argument('--set', **overrides)
    exp.set_defaults(handler=cmd_export_moordyn)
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
    swp.set_defaults(handler=cmd_sweep)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run the command line ``argv`` (default: sys.argv) and return the exit status."""
    try:
        args = build_parser().parse_args(argv)
        return args.handler(args)
    except (UsageError, schema.ConfigError) as error:
        print(str(error), file=sys.stderr)
        return EXIT_USAGE
    except OSError as error:
        print(f'{error.filename}: {error.strerror}', file=sys.stderr)
        return EXIT_USAGE
    except equilibrium.EquilibriumError as error:
        print(str(error), file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        print('interrupted', file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as error:  # no traceback for any input: one line, status 1
        text = ' '.join(str(error).split())
        print(f'{PROGRAM}: internal error ({type(error).__name__}: {text})', file=sys.stderr)
        return EXIT_FAILED


if __name__ == '__main__':
    sys.exit(main())
