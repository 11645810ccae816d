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
from buoy_mooring_ros.offline import arguments
from buoy_mooring_ros.offline import bag as bags
from buoy_mooring_ros.offline import compare as comparison
from buoy_mooring_ros.offline import plots
from buoy_mooring_ros.offline import series
from buoy_mooring_ros.offline.arguments import DEFAULT_OUTPUT_STEP
from buoy_mooring_ros.offline.arguments import parse_overrides
from buoy_mooring_ros.offline.arguments import PROGRAM
from buoy_mooring_ros.offline.progress import Progress

EXIT_FAILED, EXIT_USAGE, EXIT_INTERRUPTED = 1, 2, 130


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
    host feels with the buoy held; the buoy's wetted part (``"afloat"``,
    :func:`equilibrium.afloat`): a surface buoy's draft and displacement; and the solve's
    report (``"solve": {"residual", "relaxed"}``: the largest force residual, N, and the
    simulated s of dynamics that brought it to rest, 0 where it did not take any).
    """
    model = assembly.MooringModel(_system(args))
    solution = simulation.static_solution(model)
    state = solution.state
    force, moment = equilibrium.mooring_wrench(model, state)
    print(json.dumps({**outputs.snapshot(model, 0.0, state).to_dict(), 'mooring': {
        'force': force.tolist(), 'moment': moment.tolist()},
        'afloat': equilibrium.afloat(model, state),
        'solve': {'residual': solution.residual, 'relaxed': solution.relaxed}}))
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


COMMANDS = {'equilibrium': cmd_equilibrium, 'run': cmd_run, 'compare': cmd_compare,
            'import-moordyn': cmd_import_moordyn, 'export-moordyn': cmd_export_moordyn,
            'sweep': cmd_sweep}
"""The subcommands of :func:`arguments.build_parser` and the functions that run them."""


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run the command line ``argv`` (default: sys.argv) and return the exit status."""
    try:
        args = arguments.build_parser().parse_args(argv)
        return COMMANDS[args.command](args)
    except (arguments.UsageError, schema.ConfigError) as error:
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
