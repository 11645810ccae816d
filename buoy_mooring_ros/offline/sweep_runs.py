"""
The runs of a design study (``buoy-mooring-sim sweep``): the plan, and one run's results.

A sweep is the product of its grids (``--grid KEY=V1,V2,...``: flat parameter names of
the file, values read as YAML as by ``--set``), each *grid point* run with N seeds of
the spectral sea: ``waves.spectrum.seed`` = s0, s0 + 1, ..., s0 + N - 1, s0 the file's
seed, so that ``--seeds 1`` is the file's own sea.  Every run is an offline run of the
file with the point's values and its seed as overrides, exactly as ``buoy-mooring-sim
run PARAMS.yaml --set KEY=VALUE ... --duration T --output-step S`` makes it (same
parameters, same start state, same output times), so its results are those of that
command.

A run is named by :func:`run_id`, a hash of its flat parameters (the file's, resolved,
with the overrides), its duration and output step: a resumed sweep finds in its table
the runs already made, and an edited parameter file makes new runs.

:func:`execute` runs one :class:`RunSpec` and returns its results (one row of the table,
docs/interface.md, "Sweeps"): per line the buoy-end tension (segment S_1) over the output
times, its maximum, mean and standard deviation (N), the snaps found in the tensions of
every segment by the events detector of ``run --events``
(:mod:`buoy_mooring_ros.model.events`, the file's ``events.*`` thresholds), their count
and the largest (N), and the buoy's largest excursion: the largest distance of G from
its position at t = 0 (m).  It never raises: a run whose start-up fails (``initial_state``)
or whose integration stops (ERROR and hold: the state out of bounds, a line broken) is a
row with ``status`` ``failed``, its one-line message and no results (empty cells).  No dask here:
the module runs in the sweep's workers and in-process alike.
"""

from dataclasses import dataclass
import hashlib
import itertools
import json
import math
from pathlib import Path
import shutil
import time
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from buoy_mooring_ros import simulation
from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.offline import bag as bags
from buoy_mooring_ros.offline import series

SEED = 'waves.spectrum.seed'
"""The parameter that ``--seeds`` varies."""
ID_LENGTH = 16
"""Hex digits of a run's id (64 bits of SHA-256: no collision among millions of runs)."""
OK, FAILED = 'ok', 'failed'
"""``status`` of a run that reached its duration, and of one that did not."""
WARM_UP_TICK = 0.02
"""Simulated seconds (s) of a worker's warm-up run: every kernel once, as warm_up.TICK."""

Grid = List[Tuple[str, List[Any]]]
"""The grids of a sweep: (flat parameter name, its values) in command-line order."""


@dataclass(frozen=True)
class RunSpec:
    """
    One run of a sweep.

    ``point``: index of its grid point (0, 1, ... in the order of the product of the
    grids, the last grid varying fastest); ``values``: the point's (name, value) pairs;
    ``seed``: its ``waves.spectrum.seed``; ``params``: the flat parameters of the run;
    ``duration``, ``output_step``: simulated time and time between outputs (s).
    """

    run_id: str
    point: int
    values: Tuple[Tuple[str, Any], ...]
    seed: int
    params: Mapping[str, Any]
    duration: float
    output_step: float


def split_values(text: str) -> List[str]:
    """
    Split ``V1,V2,...`` at the commas outside brackets and quotes.

    So that YAML lists and strings are values too: ``[0,0.1,0],[0,0.2,0]`` is two values.
    """
    parts, depth, quote, start = [], 0, '', 0
    for index, char in enumerate(text):
        if quote:
            quote = '' if char == quote else quote
        elif char in '\'"':
            quote = char
        elif char in '[{':
            depth += 1
        elif char in ']}':
            depth -= 1
        elif char == ',' and depth == 0:
            parts.append(text[start:index])
            start = index + 1
    parts.append(text[start:])
    return [part.strip() for part in parts]


def parse_grid(items: Optional[Sequence[str]]) -> Grid:
    """
    Return the ``--grid KEY=V1,V2,...`` items as (name, values) pairs.

    Raises ConfigError ``--grid: <reason>`` for an item without ``=``, an empty value
    list or a repeated key, and ``<KEY>: <reason>`` for a value that is not YAML; the
    names and values are checked against the schema by :func:`plan`.
    """
    grid: Grid = []
    for item in items or ():
        key, equals, text = item.partition('=')
        key = key.strip()
        if not equals or not key:
            raise schema.ConfigError('--grid', f'expected KEY=V1,V2,... (got {item!r})')
        texts = split_values(text)
        if any(not value for value in texts):
            raise schema.ConfigError('--grid', f'{key}: empty value in {text!r} (expected '
                                               f'KEY=V1,V2,...)')
        if key in (name for name, _ in grid):
            raise schema.ConfigError('--grid', f'{key} given twice (give its values in '
                                               f'one --grid)')
        grid.append((key, [parameter_files.read_yaml_value(v, key) for v in texts]))
    return grid


def run_id(params: Mapping[str, Any], duration: float, output_step: float) -> str:
    """Return the id of a run: a hash of its flat parameters, duration and output step."""
    text = json.dumps({'params': dict(params), 'duration': duration,
                       'output_step': output_step}, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:ID_LENGTH]


def plan(params_file: Path, overrides: Mapping[str, Any], grid: Grid, seeds: int,
         duration: float, output_step: float) -> List[RunSpec]:
    """
    Return the runs of a sweep, grid point by grid point and seed by seed.

    ``overrides``: the ``--set`` parameters, under every point.  Every grid point's
    parameters are checked as ``run`` checks them (:func:`motion_files.system_from_params`,
    the schema), so that a refused name or value stops the sweep before any run with
    the ConfigError naming it.  The seeds s0 + k of a valid s0 are valid.
    """
    base = parameter_files.load_parameter_file(params_file, ros_rules=True)
    base.update({name: parameter_files.resolve_path(value, Path.cwd())
                 if name in parameter_files.PATH_PARAMETERS else value
                 for name, value in overrides.items()})
    names = [name for name, _ in grid]
    if SEED in names and seeds != 1:
        raise schema.ConfigError('--seeds', f'{SEED} is a --grid key already')
    first = base.get(SEED, 0)
    runs = []
    for point, values in enumerate(itertools.product(*(v for _, v in grid))):
        pairs = tuple(zip(names, values))
        point_params = {**base, **dict(pairs)}
        motion_files.system_from_params(point_params)
        for seed in (range(first, first + seeds) if SEED not in names
                     else [point_params[SEED]]):
            params = {**point_params, SEED: seed}
            runs.append(RunSpec(run_id(params, duration, output_step), point, pairs, seed,
                                params, duration, output_step))
    return runs


def warm_up(params: Mapping[str, Any]) -> float:
    """
    Run ``params`` for one tick, so that this process has its kernels; return wall (s).

    numba compiles them, or loads them from its cache, once per process; a sweep's
    worker calls this once when it starts, so that no run's wall time includes it.  A
    system that fails to start is not an error here (its runs say so): 0 is returned.
    """
    start = time.perf_counter()
    try:
        with np.errstate(all='ignore'):
            simulation.Simulation(motion_files.system_from_params(params)).advance(
                WARM_UP_TICK)
    except (schema.ConfigError, RuntimeError):
        return 0.0
    return time.perf_counter() - start


def execute(spec: RunSpec, csv_dir: Optional[str] = None,
            bag_dir: Optional[str] = None) -> Dict[str, Any]:
    """
    Make the run ``spec`` and return its results (the table's result columns).

    ``csv_dir``: also write the run's CSV (``run --csv``) there as ``<run_id>.csv``;
    ``bag_dir``: its bag (``run --bag``) as ``<run_id>/``.  Never raises for a run
    that fails: see the module docstring.  ``wall_time``: wall time of the run (s).
    """
    from buoy_mooring_ros.offline.cli import output_times

    start = time.perf_counter()
    snapshots: List[Any] = []
    sinks: List[Any] = []
    events: List[Any] = []
    try:
        with np.errstate(all='ignore'):
            run = simulation.Simulation(motion_files.system_from_params(spec.params))
            detector = series.event_detector(run.model)
            sinks = _sinks(run, spec.run_id, csv_dir, bag_dir)
            for t in output_times(spec.duration, spec.output_step):
                snapshot = run.advance(t)
                snapshots.append(snapshot)
                events += detector.observe(snapshot)
                for sink in sinks:
                    sink(snapshot)
        events += detector.finish()
        status, message = OK, ''
    except (schema.ConfigError, RuntimeError) as error:
        status, message = FAILED, ' '.join(str(error).split())
    except Exception as error:  # a sweep records any failure of one run and goes on
        status = FAILED
        message = f'internal error ({type(error).__name__}: {" ".join(str(error).split())})'
    finally:
        for sink in sinks:
            sink(None)
    row = {'status': status, 'message': message}
    if status == OK:
        row.update(statistics(snapshots, events))
    row['wall_time'] = time.perf_counter() - start
    return row


def statistics(snapshots: Sequence[Any], events: Sequence[Any]) -> Dict[str, Any]:
    """
    Return the result columns of a run from its snapshots and events (module docstring).

    Column names: per line ``lines.<line>.tension_max``, ``.tension_mean``,
    ``.tension_std`` (N, over the output times, numpy's population standard deviation),
    ``.snaps`` (count), ``.snap_max`` (N, NaN without snaps); ``buoy.excursion_max`` (m).
    """
    row: Dict[str, Any] = {}
    for name in snapshots[0].lines:
        tension = np.array([s.lines[name].tensions[0] for s in snapshots])
        snaps = [e.tension for e in events if e.line == name and e.kind == 'snap']
        row[f'lines.{name}.tension_max'] = float(tension.max())
        row[f'lines.{name}.tension_mean'] = float(tension.mean())
        row[f'lines.{name}.tension_std'] = float(tension.std())
        row[f'lines.{name}.snaps'] = len(snaps)
        row[f'lines.{name}.snap_max'] = float(max(snaps)) if snaps else math.nan
    position = np.array([s.position for s in snapshots])
    row['buoy.excursion_max'] = float(np.linalg.norm(position - position[0], axis=1).max())
    return row


def _sinks(run: simulation.Simulation, name: str, csv_dir: Optional[str],
           bag_dir: Optional[str]) -> list:
    """
    Return the per-run writers asked for, as callables (a snapshot; None closes).

    A run not in the table has no files but those of an interrupted attempt: replaced.
    """
    sinks = []
    if csv_dir is not None:
        writer = series.CsvWriter(Path(csv_dir) / f'{name}.csv')
        sinks.append(lambda s: writer.close() if s is None else
                     writer.write(series.csv_row(s, run.model)))
    if bag_dir is not None:
        params = run.system.params
        shutil.rmtree(Path(bag_dir) / name, ignore_errors=True)   # of an interrupted run
        bag = bags.BagWriter(str(Path(bag_dir) / name), [line.name for line in run.system.lines],
                             parameters.parameter(params, 'world_frame'),
                             parameters.parameter(params, 'buoy_frame'), 'mcap',
                             series.event_detector(run.model))
        sinks.append(lambda s: bag.close() if s is None else bag.write(s))
    return sinks
