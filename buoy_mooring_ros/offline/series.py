"""
Time series of snapshots: flat column names, the CSV and JSON files of a run.

A snapshot is the JSON object of docs/interface.md ("The offline command"), world frame, SI::

    {"t": s, "buoy": {"position": [x, y, z], "orientation": [x, y, z, w],
                      "velocity": [..], "angular_velocity": [..]},
     "lines": {"<line>": {"nodes": [[x, y, z], ...], "tensions": [...]}}}

The CSV has one row per output time and one column per scalar of the snapshot, in the
snapshot's order, named by the path of keys and list indices joined with dots: ``t``,
``buoy.position.0`` .. ``buoy.angular_velocity.2``, then per line ``lines.<line>.nodes.<i>.<j>``
(node P_i, i = 0 at the attachment, n + 1 at the end point; j = 0, 1, 2 for x, y, z) and
``lines.<line>.tensions.<k>`` (segment S_{k+1}, k = 0 at the buoy), and last
``sea.elevation``: the free-surface elevation eta (m) above the still water level at the
buoy's start position (x, y of ``buoy.position``), so that a run can be checked against
its spectrum.  The JSON file is a list of snapshots in time order.
"""

import csv
import json
from pathlib import Path
from typing import Any, Iterator, List, Sequence, TextIO, Tuple

import numpy as np

from buoy_mooring_ros.model.events import EventDetector


def flatten(snapshot: Any, prefix: str = '') -> Iterator[Tuple[str, float]]:
    """Yield ``(column name, value)`` for every scalar of a snapshot dict, in order."""
    if isinstance(snapshot, dict):
        for key, value in snapshot.items():
            yield from flatten(value, f'{prefix}{key}.')
    elif isinstance(snapshot, (list, tuple)):
        for index, value in enumerate(snapshot):
            yield from flatten(value, f'{prefix}{index}.')
    else:
        yield prefix[:-1], float(snapshot)


def columns(snapshot: dict) -> List[str]:
    """Return the CSV column names of a snapshot dict."""
    return [name for name, _ in flatten(snapshot)]


def csv_row(snapshot: Any, model: Any) -> dict:
    """
    Return the CSV row of one snapshot: its dict and ``sea.elevation`` (m).

    ``model`` is the run's :class:`~buoy_mooring_ros.model.assembly.MooringModel`; the
    elevation is that of its fluid field at the buoy's start position and the
    snapshot's time, above the still water level.
    """
    row = snapshot.to_dict()
    start = np.asarray(model.config.buoy.position, dtype=float)[None, :2]
    row['sea'] = {'elevation': float(model.fluid.elevation(start, snapshot.t)[0])}
    return row


class CsvWriter:
    """
    Write snapshots to a CSV file row by row, flushed after each row.

    The file holds every row written so far even if the run is interrupted.  Values are
    written with ``repr`` precision, so a file read back gives the same floats.
    """

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self._file: TextIO = open(self.path, 'w', newline='')
        self._writer = csv.writer(self._file)
        self._columns: List[str] = []
        self.rows = 0

    def write(self, snapshot: dict) -> None:
        """Append the row of one snapshot dict (the header first, from the first one)."""
        names, values = zip(*flatten(snapshot))
        if not self._columns:
            self._columns = list(names)
            self._writer.writerow(self._columns)
        self._writer.writerow([repr(v) for v in values])
        self._file.flush()
        self.rows += 1

    def close(self) -> None:
        """Close the file."""
        self._file.close()


def event_detector(model: Any) -> EventDetector:
    """Return a fresh detector over the lines of ``model`` with its ``events.*`` thresholds."""
    lines = model.config.lines
    return EventDetector([line.name for line in lines], [line.masses + 1 for line in lines],
                         model.config.events)


class EventWriter:
    """
    Write the slack, snap and part events of a run to a CSV file, flushed after each tick.

    Columns ``t, line, segment, kind, tension`` (s, name, index from 0 at the buoy,
    ``slack_start`` | ``slack_end`` | ``snap`` | ``part``, N), one row per event in the order
    found (:mod:`buoy_mooring_ros.model.events`).  The detector is fed the tensions of
    every output time.
    """

    COLUMNS = ('t', 'line', 'segment', 'kind', 'tension')

    def __init__(self, path: Path, model: Any) -> None:
        self._detector = event_detector(model)
        self._file: TextIO = open(Path(path), 'w', newline='')
        self._writer = csv.writer(self._file)
        self._writer.writerow(self.COLUMNS)
        self.rows = 0

    def write(self, snapshot: Any) -> None:
        """Feed one snapshot's tensions to the detector and write the events it finds."""
        self._rows(self._detector.observe(snapshot))

    def close(self) -> None:
        """Write the snaps whose window is still open, and close the file."""
        self._rows(self._detector.finish())
        self._file.close()

    def _rows(self, events) -> None:
        for event in events:
            self._writer.writerow(event.row())
        self._file.flush()
        self.rows += len(events)


def write_json(path: Path, snapshots: Sequence[dict]) -> None:
    """Write the list of snapshot dicts to ``path`` as one JSON array."""
    with open(path, 'w') as stream:
        json.dump(list(snapshots), stream)
        stream.write('\n')


def read_csv(path: Path) -> Tuple[List[str], np.ndarray]:
    """
    Read a CSV of numbers with a header row; return (names, values (rows, columns)).

    Raises ``ValueError`` with a one-line reason for a file that is not such a table.
    """
    with open(path, newline='') as stream:
        rows = list(csv.reader(stream))
    rows = [row for row in rows if row]
    if not rows:
        raise ValueError('empty file (expected a header row of column names)')
    names = [name.strip() for name in rows[0]]
    if len(set(names)) != len(names):
        raise ValueError('duplicate column names in the header')
    values = np.empty((len(rows) - 1, len(names)))
    for number, row in enumerate(rows[1:], start=2):
        if len(row) != len(names):
            raise ValueError(f'line {number}: {len(row)} values for {len(names)} columns')
        try:
            values[number - 2] = [float(v) for v in row]
        except ValueError:
            raise ValueError(f'line {number}: not a number in {",".join(row)[:60]!r}')
    return names, values


class Series:
    """
    Arrays of a run's snapshots for plotting, world frame, SI; k output times.

    ``t`` (k,) s; ``position`` (k, 3) of G, m; ``velocity`` (k, 3) of G, m/s; ``angles``
    (k, 3) space-three 1-2-3 angles of B, rad, unwrapped in time; ``nodes`` maps each
    line to (k, n + 2, 3) node positions P_0..P_{n+1}, m; ``tensions`` maps each line to
    (k, n + 1) segment tensions, N, index 0 at the buoy; ``fairlead_force`` maps each line
    to (k, 3) forces of the line on the buoy at P_0, N; ``parts`` maps each line that
    parted in the run to its break (:class:`~buoy_mooring_ros.model.parting.Part`: segment,
    time s, tension N, cause).
    """

    def __init__(self, snapshots: Sequence[Any]) -> None:
        if not snapshots:
            raise ValueError('no snapshots')
        self.t = np.array([s.t for s in snapshots])
        self.position = np.array([s.position for s in snapshots])
        self.velocity = np.array([s.velocity for s in snapshots])
        self.angles = np.unwrap(np.array([s.angles for s in snapshots]), axis=0)
        names = list(snapshots[0].lines)
        self.nodes = {n: np.array([s.lines[n].nodes for s in snapshots]) for n in names}
        self.tensions = {n: np.array([s.lines[n].tensions for s in snapshots])
                         for n in names}
        self.fairlead_force = {n: np.array([s.lines[n].fairlead_force for s in snapshots])
                               for n in names}
        self.parts = {n: s.lines[n].parted for s in snapshots for n in names
                      if s.lines[n].parted is not None}
