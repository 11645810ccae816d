"""
The motion file of ``buoy.prescribed.file``, read above the model, and the system built with it.

A motion file is a CSV table of the host's motion, one sample a row (docs/interface.md,
"Host-driven buoy")::

    # a vessel's heave and pitch
    t, x, y, z, roll, pitch, yaw
    0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0
    0.1, 0.0, 0.0, 20.0012, 0.0, 0.0004, 0.0

The header row names the columns :data:`COLUMNS`, in any order, with whitespace
around the names allowed; lines starting with ``#`` and blank lines are skipped.  Units
s, m, rad; world frame; (x, y, z) is G; the orientation of B is C = Rz(yaw) Ry(pitch)
Rx(roll).  :func:`read_motion` checks the file and returns its
:class:`~buoy_mooring_ros.model.system.MotionTable`, or raises the one-line
:class:`~buoy_mooring_ros.interface.schema.ConfigError` naming ``buoy.prescribed.file``, the
file and the line.  :func:`system_from_params` is the one way from flat parameters to the
system for both front ends: the model reads no files, so the table is read here and
handed to :func:`~buoy_mooring_ros.interface.parameters.from_params`.

It sits in the interface layer with :mod:`buoy_mooring_ros.interface.parameter_files`
(which makes a relative path relative to the parameter file that sets it).
"""

import math
from pathlib import Path
from typing import Any, List, Mapping, Optional

import numpy as np

from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model.system import MotionTable, SystemConfig

PARAMETER = 'buoy.prescribed.file'
"""The parameter that names a motion file."""

COLUMNS = ('t', 'x', 'y', 'z', 'roll', 'pitch', 'yaw')
"""The columns of a motion file: time (s), G (m), roll, pitch and yaw (rad)."""


def _error(path, reason: str, line: Optional[int] = None) -> schema.ConfigError:
    where = str(path) if line is None else f'{path} line {line}'
    return schema.ConfigError(PARAMETER, f'{where}: {reason}')


def _header(path, names: List[str], line: int) -> List[int]:
    """Return the column index of each of :data:`COLUMNS` in the header ``names``."""
    if all(is_number(name) for name in names):
        raise _error(path, f'no header row before the numbers (expected the names '
                           f'{", ".join(COLUMNS)})', line)
    unknown = [name for name in names if name not in COLUMNS]
    if unknown:
        raise _error(path, f'unknown column{"s" * (len(unknown) > 1)} '
                           f'{", ".join(repr(name) for name in unknown)} (the columns are '
                           f'{", ".join(COLUMNS)})', line)
    twice = sorted({name for name in names if names.count(name) > 1})
    if twice:
        raise _error(path, f'column {", ".join(twice)} given twice', line)
    missing = [name for name in COLUMNS if name not in names]
    if missing:
        raise _error(path, f'missing column{"s" * (len(missing) > 1)} {", ".join(missing)} '
                           f'(the header row names t, x, y, z, roll, pitch, yaw)', line)
    return [names.index(name) for name in COLUMNS]


def is_number(text: str) -> bool:
    """Return whether ``text`` reads as a float (a number field of a text file)."""
    try:
        float(text)
    except ValueError:
        return False
    return True


def _row(path, fields: List[str], order: List[int], line: int) -> List[float]:
    """Return the row ``fields`` as numbers in the order of :data:`COLUMNS`."""
    if len(fields) != len(order):
        raise _error(path, f'{len(fields)} values for {len(order)} columns', line)
    values = []
    for name, index in zip(COLUMNS, order):
        text = fields[index]
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise _error(path, f'{name} = {text!r} is not a finite number', line)
        values.append(value)
    return values


def read_motion(path) -> MotionTable:
    """
    Read the motion file ``path`` and return its samples, checked.

    Raises ConfigError naming :data:`PARAMETER` and the file (and the line where there is
    one) when the file cannot be read or is not UTF-8 text, when its header row is missing,
    lacks a column or names an unknown one, when a value is not a finite number, when the
    times do not strictly increase, or when it has fewer than two samples.
    """
    try:
        text = Path(path).read_text()
    except OSError as error:
        raise _error(path, f'cannot read the motion file ({error.strerror})') from None
    except UnicodeDecodeError:
        raise _error(path, 'not a motion file (not UTF-8 text)') from None
    order, rows, lines = None, [], []
    for number, content in enumerate(text.splitlines(), start=1):
        stripped = content.strip()
        if not stripped or stripped.startswith('#'):
            continue
        fields = [field.strip() for field in stripped.split(',')]
        if order is None:
            order = _header(path, fields, number)
            continue
        row = _row(path, fields, order, number)
        if rows and not row[0] > rows[-1][0]:
            raise _error(path, f't = {row[0]:g} s is not after the time of the row before '
                               f'(t = {rows[-1][0]:g} s, line {lines[-1]}): times must '
                               f'strictly increase', number)
        rows.append(row)
        lines.append(number)
    if order is None:
        raise _error(path, f'no header row (expected {", ".join(COLUMNS)})')
    if len(rows) < 2:
        raise _error(path, f'{len(rows)} sample{"s" * (len(rows) != 1)}: a motion needs at '
                           f'least two rows')
    table = np.array(rows)
    return MotionTable(table[:, 0], table[:, 1:4], table[:, 4:7])


def system_from_params(params: Mapping[str, Any],
                       motion: Optional[MotionTable] = None) -> SystemConfig:
    """
    Return the system of the flat parameters ``params``, with the motion file read.

    The one way from parameters to the system for the node and the offline command: the
    file of ``buoy.prescribed.file`` (if not '') is read by :func:`read_motion` and given
    to :func:`parameters.from_params`.  ``motion``: that file's table already read (the node's
    checks of run-time changes pass the one of its start: the parameter is read-only),
    then the file is not read again.  Raises ConfigError (:func:`parameters.from_params`,
    :func:`read_motion`).
    """
    path = params.get(PARAMETER, '')
    if motion is None and isinstance(path, str) and path:
        motion = read_motion(path)
    return parameters.from_params(params, motion)
