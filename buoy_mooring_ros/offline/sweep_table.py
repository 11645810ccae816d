"""
The tables of a sweep: one row per run (``runs``), one per grid point (``summary``).

Both are written as Parquet (pyarrow) and CSV (header row, numbers in ``repr``), as
``runs.parquet``/``runs.csv`` and ``summary.parquet``/``summary.csv`` in the sweep's
directory, each file replaced atomically (written beside it, then renamed), so that an
interrupted sweep leaves the last complete table, never a partial one.  The columns and
their units are in docs/interface.md ("Sweeps").

The runs table: ``run_id``, ``point``, the grid's parameters (one column each, named
as the parameter), ``seed``, the result columns of :func:`sweep_runs.statistics`,
``wall_time`` (s), ``status`` and ``message``, in the sweep's run order.

The summary of a grid point is over its seeds that finished (``status`` ok): ``runs``
and ``failed`` (counts), and per line, of the per-seed maxima of the buoy-end tension
X_1 .. X_m (N): ``tension_max_mean``, ``tension_max_std`` (sample standard deviation,
ddof 1), ``tension_max_min``, ``tension_max_max`` and ``tension_mpm``, the most probable
maximum: the mode of the Gumbel (type I largest extreme value) distribution fitted to
X_1 .. X_m by maximum likelihood (scipy.stats.gumbel_r.fit), which is its location
parameter mu (the density exp(-(x - mu)/beta - exp(-(x - mu)/beta)) / beta peaks at
x = mu).  It is the usual design value of a short-term extreme: the maximum of one run of
this duration most likely to occur.  It needs :data:`MIN_GUMBEL_SEEDS` maxima (NaN with
fewer); ``snaps_mean`` (mean count) too; and ``buoy.excursion_max_mean`` (m).
"""

import csv
import json
import math
import os
from pathlib import Path
from typing import Any, Dict, List, Mapping, Sequence

import numpy as np

RUNS, SUMMARY = 'runs', 'summary'
"""The tables' file names, without suffix."""
MIN_GUMBEL_SEEDS = 3
"""Fewest maxima that the Gumbel fit takes: two parameters fitted to two values would
reproduce them, not estimate a distribution."""
IDENTITY = ('run_id', 'point')
TRAILER = ('wall_time', 'status', 'message')


def result_columns(lines: Sequence[str]) -> List[str]:
    """Return the result columns of a run over the lines ``lines`` (sweep_runs.statistics)."""
    columns = []
    for name in lines:
        columns += [f'lines.{name}.{c}' for c in ('tension_max', 'tension_mean', 'tension_std',
                                                  'snaps', 'snap_max')]
    return columns + ['buoy.excursion_max']


def runs_columns(grid_names: Sequence[str], lines: Sequence[str]) -> List[str]:
    """Return the columns of the runs table."""
    return [*IDENTITY, *grid_names, 'seed', *result_columns(lines), *TRAILER]


def _schema(columns: Sequence[str], rows: Sequence[Mapping[str, Any]]):
    """Return the pyarrow schema: int64, float64 or string by column (strings: text)."""
    import pyarrow as pa

    fields = []
    for name in columns:
        values = [row.get(name) for row in rows if row.get(name) is not None]
        if name in ('run_id', 'status', 'message'):
            kind = pa.string()
        elif name.endswith('.snaps') or name in ('point', 'seed', 'runs', 'failed'):
            kind = pa.int64()
        elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            kind = pa.int64() if values and all(isinstance(v, int) for v in values) \
                else pa.float64()
        else:
            kind = pa.string()
        fields.append(pa.field(name, kind))
    return pa.schema(fields)


def cell(value: Any, text: bool) -> Any:
    """Return a table cell: in a text column, a value that is not a string as JSON."""
    if text and value is not None and not isinstance(value, str):
        return json.dumps(value)
    return value


def write(directory: Path, name: str, columns: Sequence[str],
          rows: Sequence[Mapping[str, Any]]) -> None:
    """Write the table ``name`` (``.parquet`` and ``.csv``) of ``rows`` atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    schema = _schema(columns, rows)
    texts = {f.name for f in schema if f.type == pa.string()}
    data = {c: [cell(row.get(c), c in texts) for row in rows] for c in columns}
    table = pa.table(data, schema=schema)
    _replace(directory / f'{name}.parquet', lambda path: pq.write_table(table, path))
    _replace(directory / f'{name}.csv', lambda path: _write_csv(path, columns, data))


def _write_csv(path: Path, columns: Sequence[str], data: Mapping[str, list]) -> None:
    with open(path, 'w', newline='') as stream:
        writer = csv.writer(stream)
        writer.writerow(columns)
        for row in zip(*(data[c] for c in columns)):
            writer.writerow(['' if v is None else repr(v) if isinstance(v, float) else v
                             for v in row])


def _replace(path: Path, write_to) -> None:
    """Write ``path`` through a temporary file beside it and an atomic rename."""
    partial = path.with_name(f'.{path.name}.partial')
    write_to(partial)
    os.replace(partial, path)


def read_table(directory: Path, name: str) -> List[Dict[str, Any]]:
    """Return the rows of the table ``name`` in ``directory`` ([] if there is none)."""
    import pyarrow.parquet as pq

    path = directory / f'{name}.parquet'
    return pq.read_table(path).to_pylist() if path.exists() else []


def read_runs(directory: Path) -> List[Dict[str, Any]]:
    """Return the rows of the runs table in ``directory`` ([] if there is none)."""
    return read_table(directory, RUNS)


def summary(rows: Sequence[Mapping[str, Any]], grid_names: Sequence[str],
            lines: Sequence[str]) -> List[Dict[str, Any]]:
    """Return the summary rows of the runs ``rows``, one per grid point in point order."""
    points: Dict[int, List[Mapping[str, Any]]] = {}
    for row in rows:
        points.setdefault(row['point'], []).append(row)
    table = []
    for point in sorted(points):
        runs = points[point]
        done = [r for r in runs if r['status'] == 'ok']
        entry: Dict[str, Any] = {'point': point, **{n: runs[0][n] for n in grid_names},
                                 'runs': len(done), 'failed': len(runs) - len(done)}
        for name in lines:
            entry.update(_maxima(f'lines.{name}', [r[f'lines.{name}.tension_max']
                                                   for r in done]))
            entry[f'lines.{name}.snaps_mean'] = _mean([r[f'lines.{name}.snaps'] for r in done])
        entry['buoy.excursion_max_mean'] = _mean([r['buoy.excursion_max'] for r in done])
        table.append(entry)
    return table


def summary_columns(grid_names: Sequence[str], lines: Sequence[str]) -> List[str]:
    """Return the columns of the summary table."""
    columns = ['point', *grid_names, 'runs', 'failed']
    for name in lines:
        columns += [f'lines.{name}.tension_max_{s}' for s in ('mean', 'std', 'min', 'max')]
        columns += [f'lines.{name}.tension_mpm', f'lines.{name}.snaps_mean']
    return columns + ['buoy.excursion_max_mean']


def _mean(values: Sequence[float]) -> float:
    return float(np.mean(values)) if len(values) else math.nan


def _maxima(prefix: str, maxima: Sequence[float]) -> Dict[str, float]:
    """Return the statistics of the per-seed maxima (N) and the Gumbel mode (docstring)."""
    values = np.asarray(maxima, dtype=float)
    return {f'{prefix}.tension_max_mean': _mean(values),
            f'{prefix}.tension_max_std': float(values.std(ddof=1)) if len(values) > 1
            else math.nan,
            f'{prefix}.tension_max_min': float(values.min()) if len(values) else math.nan,
            f'{prefix}.tension_max_max': float(values.max()) if len(values) else math.nan,
            f'{prefix}.tension_mpm': most_probable_maximum(values)}


def most_probable_maximum(maxima: Sequence[float]) -> float:
    """
    Return the mode (N) of the Gumbel distribution fitted to ``maxima`` (N).

    scipy.stats.gumbel_r.fit by maximum likelihood; the mode is the location mu.  NaN for
    fewer than :data:`MIN_GUMBEL_SEEDS` values; the values themselves when they are all
    equal (a sea without randomness: zero scale).
    """
    from scipy import stats

    values = np.asarray(maxima, dtype=float)
    if len(values) < MIN_GUMBEL_SEEDS:
        return math.nan
    if np.ptp(values) == 0.0:
        return float(values[0])
    location, _ = stats.gumbel_r.fit(values)
    return float(location)
