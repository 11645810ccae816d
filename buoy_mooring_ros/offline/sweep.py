"""
``buoy-mooring-sim sweep``: the runs of a design study on Dask, on this machine or a cluster.

::

    buoy-mooring-sim sweep PARAMS.yaml --grid KEY=V1,V2,... [--grid ...] [--seeds N]
        --duration T [--output-step S] --out DIR [--scheduler ADDRESS | --workers N]
        [--plot] [--csv-runs] [--bags] [--set KEY=VALUE ...] [--quiet]

The runs (:mod:`buoy_mooring_ros.offline.sweep_runs`: the product of the grids times
the seeds) go to a ``dask.distributed`` cluster as independent tasks: by default a
local one (:class:`distributed.LocalCluster`, one single-threaded worker process per
core, or ``--workers``), with ``--scheduler`` an existing scheduler (``dask scheduler``
and ``dask worker``, Kubernetes, HPC).  The workers need the package (and the parameter
file's motion file, if any, at the same path; per-run CSVs and bags are written by the
workers, so DIR must be shared with them).  Each worker runs a warm-up tick once, when
it joins (:class:`WarmUp`), so that numba's kernels are compiled or loaded from its
cache once per worker, not in any run's wall time.

The tables (:mod:`buoy_mooring_ros.offline.sweep_table`) in DIR are rewritten as results
come in (at most every :data:`WRITE_INTERVAL`, atomically) and at the end; Ctrl-C stops
the sweep with the results so far in them (status 130).  A sweep started again on the
same DIR resumes it: the runs found in its table (by their id) are not run again, except
those whose worker was lost.  Bad input (an unknown or refused parameter, an empty grid,
a bad option, an unreachable scheduler, a DIR holding another sweep's runs) is one line
naming it and status 2, with nothing written.  Status 1 when a run failed (recorded with
its message; the others are made), 0 otherwise.

This is the one module of the package that imports dask.
"""

import importlib.util
import logging
import math
import os
from pathlib import Path
import signal
import sys
import threading
import time
from typing import Any, Dict, List, Optional, Sequence

from distributed import as_completed
from distributed import Client
from distributed import LocalCluster
from distributed import WorkerPlugin

from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.offline import arguments
from buoy_mooring_ros.offline import cli
from buoy_mooring_ros.offline import sweep_runs
from buoy_mooring_ros.offline import sweep_table
from buoy_mooring_ros.offline.progress import RunsProgress

CONNECT_TIMEOUT = 10.0
"""Wall time (s) to reach the scheduler of ``--scheduler`` before it counts unreachable."""
WRITE_INTERVAL = 1.0
"""Shortest wall time (s) between two rewrites of the runs table while results come in."""
LOST = 'lost'
"""``status`` of a run whose worker was lost (or whose task failed outside the run): it is
run again when the sweep is resumed."""
PLOT = 'max_tension.png'
"""File name of the ``--plot`` figure in DIR."""
PLUGIN = 'buoy_mooring_ros-warm-up'


class WarmUp(WorkerPlugin):
    """
    Run one tick of the sweep's first run in every worker when it starts (module docstring).

    ``local``: the worker is one of the sweep's own local cluster; it then ignores
    SIGINT, which a Ctrl-C in the terminal sends to every process of the sweep: the
    sweep stops its workers itself, and a worker interrupted in a run would print a
    traceback.  Workers started by the user (``--scheduler``) keep their Ctrl-C.
    """

    def __init__(self, params: Dict[str, Any], local: bool = False) -> None:
        self.params = params
        self.local = local

    def setup(self, worker) -> None:
        """Compile or load the model's kernels in this worker's process."""
        if self.local and threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        sweep_runs.warm_up(self.params)


def check_options(args) -> None:
    """Raise ConfigError naming the first bad option of ``sweep`` (before anything runs)."""
    for name, value in (('--duration', args.duration), ('--output-step', args.output_step)):
        if not (math.isfinite(value) and value > 0.0):
            raise schema.ConfigError(name, f'must be a positive number of seconds (got '
                                           f'{value:g})')
    for name, value in (('--seeds', args.seeds), ('--workers', args.workers)):
        if value is not None and value < 1:
            raise schema.ConfigError(name, f'must be at least 1 (got {value})')
    if args.scheduler is not None and args.workers is not None:
        raise schema.ConfigError('--workers', 'only for the local cluster (not with '
                                              '--scheduler)')
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise schema.ConfigError('--out', f'{out} is not a directory')
    if not out.resolve().parent.is_dir():
        raise schema.ConfigError('--out', f'directory of {out} does not exist')
    if args.plot:
        if importlib.util.find_spec('matplotlib') is None:
            raise schema.ConfigError('--plot', 'needs matplotlib (pip install matplotlib)')
        if 'waves.spectrum.hs' not in args.grid_names:
            raise schema.ConfigError('--plot', 'needs --grid waves.spectrum.hs=... (the '
                                               'abscissa of the figure)')
    if args.bags and importlib.util.find_spec('rosbags') is None:
        raise schema.ConfigError('--bags', 'needs rosbags (pip install rosbags)')


def stored_results(out: Path, specs: Sequence[sweep_runs.RunSpec]) -> Dict[str, dict]:
    """
    Return the results in DIR's table of the runs of ``specs``, by run id (resume).

    Raises ConfigError naming ``--out`` when the table holds runs that are not in this
    sweep (another sweep's directory); leaves out the runs whose worker was lost.
    """
    stored = {row['run_id']: row for row in sweep_table.read_runs(out)}
    foreign = set(stored) - {spec.run_id for spec in specs}
    if foreign:
        raise schema.ConfigError('--out', f'{out} holds {len(foreign)} runs that are not in '
                                          f'this sweep (another grid, file, duration or '
                                          f'output step): give another directory')
    return {key: row for key, row in stored.items() if row['status'] != LOST}


def connect(args, specs: Sequence[sweep_runs.RunSpec]):
    """
    Return (client, cluster): to ``--scheduler``, or to a new local cluster (cluster None).

    The workers get the :class:`WarmUp` plugin.  Raises ConfigError naming
    ``--scheduler`` when it cannot be reached within :data:`CONNECT_TIMEOUT`.
    """
    cluster = None
    if args.scheduler is None:
        workers = args.workers or os.cpu_count() or 1
        cluster = LocalCluster(n_workers=min(workers, len(specs)) or 1, threads_per_worker=1,
                               processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
        client = Client(cluster)
    else:
        try:
            client = Client(args.scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError, TypeError) as error:
            text = ' '.join(str(error).split()) or type(error).__name__
            raise schema.ConfigError('--scheduler', f'cannot reach {args.scheduler} '
                                                    f'({text})') from None
    if specs:
        client.register_plugin(WarmUp(dict(specs[0].params), local=cluster is not None),
                               name=PLUGIN)
    return client, cluster


def full_row(spec: sweep_runs.RunSpec, results: Dict[str, Any]) -> Dict[str, Any]:
    """Return the runs table's row of ``spec`` with its ``results``."""
    return {'run_id': spec.run_id, 'point': spec.point, **dict(spec.values),
            'seed': spec.seed, **{k: v for k, v in results.items()
                                  if k not in ('run_id', 'point', 'seed')}}


class Tables:
    """The tables of a sweep in DIR, rewritten from the rows of the runs known so far."""

    def __init__(self, out: Path, specs: Sequence[sweep_runs.RunSpec],
                 grid_names: Sequence[str], lines: Sequence[str]) -> None:
        self.out = out
        self.order = {spec.run_id: index for index, spec in enumerate(specs)}
        self.grid_names = list(grid_names)
        self.lines = list(lines)
        self.rows: Dict[str, Dict[str, Any]] = {}
        self.written = -math.inf

    def add(self, row: Dict[str, Any]) -> None:
        """Keep the row of one run."""
        self.rows[row['run_id']] = row

    def sorted_rows(self) -> List[Dict[str, Any]]:
        """Return the rows in the sweep's run order."""
        return sorted(self.rows.values(), key=lambda row: self.order[row['run_id']])

    def write_runs(self, force: bool = False) -> None:
        """Rewrite the runs table (unless written less than WRITE_INTERVAL ago)."""
        now = time.monotonic()
        if force or now - self.written >= WRITE_INTERVAL:
            sweep_table.write(self.out, sweep_table.RUNS,
                              sweep_table.runs_columns(self.grid_names, self.lines),
                              self.sorted_rows())
            self.written = now

    def write_all(self) -> None:
        """Write the runs table and the summary."""
        self.write_runs(force=True)
        sweep_table.write(self.out, sweep_table.SUMMARY,
                          sweep_table.summary_columns(self.grid_names, self.lines),
                          sweep_table.summary(self.sorted_rows(), self.grid_names, self.lines))


def run_all(client, todo: Sequence[sweep_runs.RunSpec], tables: Tables,
            csv_dir: Optional[str], bag_dir: Optional[str], progress: RunsProgress,
            interrupt: cli.HeldInterrupt) -> None:
    """Make the runs ``todo`` on the client's cluster, keeping their rows in ``tables``."""
    futures = {client.submit(sweep_runs.execute, spec, csv_dir, bag_dir,
                             key=f'run-{spec.run_id}', pure=False): spec for spec in todo}
    done = len(tables.rows)
    try:
        for future in as_completed(futures):
            spec = futures[future]
            try:
                results = future.result()
            except Exception as error:  # the run's own failures are in its results
                text = ' '.join(str(error).split())
                results = {'status': LOST, 'message': f'{type(error).__name__}: {text}',
                           'wall_time': math.nan}
            with interrupt.held():
                tables.add(full_row(spec, results))
                tables.write_runs()
            done += 1
            progress.failed += results['status'] != sweep_runs.OK
            progress.update(done)
    finally:
        for future in futures:
            future.cancel()


def cmd_sweep(args) -> int:
    """Make the sweep of ``args`` (module docstring); return the exit status."""
    grid = sweep_runs.parse_grid(args.grid)
    args.grid_names = [name for name, _ in grid]
    check_options(args)
    specs = sweep_runs.plan(Path(args.params), arguments.parse_overrides(args.set), grid,
                            args.seeds, args.duration, args.output_step)
    out = Path(args.out)
    stored = stored_results(out, specs)
    lines = [line.name for line in motion_files.system_from_params(specs[0].params).lines]
    todo = [spec for spec in specs if spec.run_id not in stored]
    client, cluster = connect(args, todo) if todo else (None, None)
    interrupt = cli.HeldInterrupt()
    progress = RunsProgress(len(specs), len(specs) - len(todo), enabled=not args.quiet)
    tables = Tables(out, specs, args.grid_names, lines)
    for spec in specs:
        if spec.run_id in stored:
            tables.add(full_row(spec, stored[spec.run_id]))
    status = 0
    try:
        out.mkdir(exist_ok=True)
        csv_dir = _run_dir(out, 'csv') if args.csv_runs else None
        bag_dir = _run_dir(out, 'bags') if args.bags else None
        if not args.quiet:
            print(f'sweep: {len(specs)} runs, {len(specs) - len(todo)} in {out} already, '
                  f'{len(todo)} to run', file=sys.stderr)
        with interrupt.installed():
            if todo:
                run_all(client, todo, tables, csv_dir, bag_dir, progress, interrupt)
    except KeyboardInterrupt:
        status = cli.EXIT_INTERRUPTED
        print('interrupted; the tables hold the runs finished', file=sys.stderr)
    finally:
        progress.close()
        tables.write_all()   # before the cluster's shutdown, which a second Ctrl-C may cut
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    failures = sum(row['status'] != sweep_runs.OK for row in tables.rows.values())
    if args.plot:
        from buoy_mooring_ros.offline import sweep_plot

        sweep_plot.draw(out / PLOT, tables.sorted_rows(), args.grid_names, lines,
                        f'{Path(args.params).name}, {args.duration:g} s per run')
    if not args.quiet:
        print(f'sweep: {len(tables.rows)} runs in {out / "runs.parquet"}, {failures} failed',
              file=sys.stderr)
    return status or (cli.EXIT_FAILED if failures else 0)


def _run_dir(out: Path, name: str) -> str:
    """Make DIR/<name>/ for the per-run files and return its absolute path."""
    path = (out / name).resolve()
    path.mkdir(exist_ok=True)
    return str(path)
