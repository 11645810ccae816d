"""
The tables of a MoorDyn v2 file read: line types, options, the body, points and lines.

Each ``read_*`` function takes the :class:`~buoy_mooring_ros.moordyn.format.Parsed`
rows of its section, checks them (refusing, with file and line, what the model does not
have: :mod:`buoy_mooring_ros.moordyn`) and returns them as numbers in MoorDyn's frame
and units (SI); :mod:`buoy_mooring_ros.moordyn.read` maps them to our parameters.
"""

from dataclasses import dataclass, field
import re
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.moordyn.format import (
    BODY_COLUMNS, Line, LINE_COLUMNS, LINE_TYPE_COLUMNS, OPTION_NAMES, Parsed, Point,
    POINT_COLUMNS, POINT_FORCE_COLUMNS, POINT_KINDS, Row, SOLVER_OPTIONS, Source)


@dataclass
class LineTypes:
    """The line types: name -> (row, values of :data:`LINE_TYPE_COLUMNS` from Diam)."""

    rows: Dict[str, Tuple[Row, Dict[str, float]]] = field(default_factory=dict)


def read_line_types(source: Source, parsed: Parsed, ignore_bending: bool,
                    notes: List[str]) -> LineTypes:
    """Return the LINE TYPES (refusing v1 columns, nonlinear EA or BA, VIV, EI != 0)."""
    header = parsed.headers.get('line_types')
    if header is not None and {'Can', 'Cdn'} & set(header.fields):
        raise source.error(header.number, 'LINE TYPES', 'MoorDyn v1 columns (Can, Cat, Cdn, '
                           'Cdt): write the v2 columns ' + ' '.join(LINE_TYPE_COLUMNS))
    types = LineTypes()
    section = 'LINE TYPES'
    for row in parsed.sections.get('line_types', []):
        name = row.fields[0]
        if name in types.rows:
            raise source.error(row.number, f'{section} TypeName', f'type {name!r} defined '
                               f'twice')
        values = {}
        for index, column in enumerate(LINE_TYPE_COLUMNS[1:], start=1):
            text = source.field(row, index, LINE_TYPE_COLUMNS, section)
            if column in ('EA', 'BA/-zeta') and not motion_files.is_number(text):
                kind = 'EA' if column == 'EA' else 'damping BA'
                if '|' in text:
                    raise source.error(row.number, f'{section} {column}',
                                       f'{text!r}: several {kind} values (viscoelastic '
                                       f'or nonlinear {kind}) are not in the model')
                if re.search(r'[a-df-zA-DF-Z_/\\]', text):
                    raise source.error(row.number, f'{section} {column}',
                                       f'nonlinear {kind} table (the file {text!r}) is '
                                       f'not in the model: give one number')
            values[column] = source.number(row, index, LINE_TYPE_COLUMNS, section)
        if (len(row.fields) > 10 and motion_files.is_number(row.fields[10])
                and float(row.fields[10])):
            raise source.error(row.number, f'{section} Cl', f'VIV (Cl = {row.fields[10]}) '
                               f'is not in the model')
        if values['EI'] != 0.0:
            if not ignore_bending:
                raise source.error(row.number, f'{section} EI', f'bending stiffness EI = '
                                   f'{values["EI"]:g} N m^2 is not in the model (pass '
                                   f'--ignore-bending to drop it)')
            notes.append(f'{source.path} line {row.number}: line type {name}: EI = '
                         f'{values["EI"]:g} N m^2 dropped (--ignore-bending)')
        for column in ('Diam', 'Mass/m', 'EA'):
            if values[column] <= 0.0:
                raise source.error(row.number, f'{section} {column}', 'must be > 0')
        types.rows[name] = (row, values)
    return types


def read_options(source: Source, parsed: Parsed, notes: List[str]) -> Dict[str, Tuple[float, int]]:
    """Return the read options (the names of :data:`OPTION_NAMES`) -> (value, line)."""
    found, solver, unknown = {}, [], []
    for row in parsed.sections.get('options', []):
        if len(row.fields) < 2:
            raise source.error(row.number, 'OPTIONS', f'{row.fields[0]!r}: expected '
                               f'"value name"')
        name = row.fields[1]
        if name in SOLVER_OPTIONS:
            solver.append(name)
            continue
        if name not in OPTION_NAMES:
            unknown.append(f'{name} (line {row.number})')
            continue
        key = OPTION_NAMES[name]
        if key == 'SeafloorFile':
            raise source.error(row.number, f'OPTIONS {name}', 'a bathymetry file: the model '
                               'has a flat seabed')
        number = source.number(row, 0, [f'{name} value'], 'OPTIONS')
        found[key] = (number, row.number)
    if solver:
        notes.append(f'{source.path}: not used (MoorDyn solver options): {", ".join(solver)}')
    if unknown:
        notes.append(f'{source.path}: unknown options not used: {", ".join(unknown)}')
    for key in ('WaveKin', 'Currents'):
        if key in found and found[key][0] != 0:
            notes.append(f'{source.path} line {found[key][1]}: {key} {found[key][0]:g} not '
                         f'imported (set waves.* or current yourself)')
    outputs = [word for row in parsed.sections.get('outputs', []) for word in row.fields
               if word.upper() != 'END']
    if outputs:
        notes.append(f'{source.path}: OUTPUTS not used ({len(outputs)} channels; the node '
                     f'publishes every state)')
    return found


def read_body(source: Source, parsed: Parsed) -> Optional[Tuple[Row, Dict[str, Any]]]:
    """
    Return the one Body (its row, its values in MoorDyn's frame, SI), or None.

    The values: id, motion (free|prescribed), position (m), mass (kg), cg (m, (3,)),
    inertia (kg m^2, (3,)), volume (m^3), drag_area (m^2, (3,)), rotational (CdA, m^5),
    added_mass_coefficient (-, (3,)) and cda_values (how many CdA* values the file gave).
    """
    rows = parsed.sections.get('bodies', [])
    if not rows:
        return None
    if len(rows) > 1:
        raise source.error(rows[1].number, 'BODIES', 'several bodies: the model has one '
                           'buoy')
    row, section = rows[0], 'BODIES'

    def number(index):
        return source.number(row, index, BODY_COLUMNS, section)

    kind = source.field(row, 1, BODY_COLUMNS, section).upper()
    if kind not in ('FREE', 'COUPLED', 'VESSEL', 'CPLD', 'VES'):
        raise source.error(row.number, f'{section} Attachment', f'a {row.fields[1]} body is '
                           f'not in the model (Free: a free buoy, Coupled: a prescribed one)')
    angles = [number(k) for k in (5, 6, 7)]
    if any(angles):
        raise source.error(row.number, f'{section} r0 p0 y0', 'a rotated initial body is not '
                           'read: give 0 0 0 and the attachments in that frame')
    cg = source.vector(row, 9, BODY_COLUMNS, section, (1, 3))
    cg = np.array([0.0, 0.0, cg[0]]) if cg.size == 1 else cg
    inertia = source.vector(row, 10, BODY_COLUMNS, section, (1, 3))
    cda = source.vector(row, 12, BODY_COLUMNS, section, (1, 2, 3, 6))
    ca = source.vector(row, 13, BODY_COLUMNS, section, (1, 3, 6))
    translational, rotational = _body_drag(cda)
    if np.ptp(rotational) != 0.0:
        raise source.error(row.number, f'{section} CdA*', 'rotational CdA differ by axis: the '
                           'model has one rotational drag coefficient')
    if ca.size == 6 and np.any(ca[3:] != 0.0):
        raise source.error(row.number, f'{section} Ca*', 'rotational added mass is not in the '
                           'model')
    return row, {
        'id': int(number(0)), 'motion': 'free' if kind == 'FREE' else 'prescribed',
        'position': np.array([number(k) for k in (2, 3, 4)]), 'mass': number(8), 'cg': cg,
        'inertia': np.resize(inertia, 3), 'volume': number(11),
        'drag_area': translational, 'rotational': float(rotational[0]),
        'added_mass_coefficient': np.resize(ca[:3], 3), 'cda_values': cda.size}


def _body_drag(cda: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """
    Return a Body's translational (m^2) and rotational (m^5) CdA, each shape (3,).

    As MoorDyn 2.7 reads the column: one value for all six, two values (translational,
    rotational), three translational values (each axis' rotational the same as its
    translational one in MoorDyn; none here: the model's rotational drag is one
    coefficient, and MoorDyn 2.7.2 loses that form's first entries, see
    :data:`CDA_NOTE`), or six.
    """
    if cda.size == 1:
        return np.full(3, cda[0]), np.full(3, cda[0])
    if cda.size == 2:
        return np.full(3, cda[0]), np.full(3, cda[1])
    return cda[:3].copy(), (cda[3:] if cda.size == 6 else np.zeros(3))


def read_points(source: Source, parsed: Parsed, body_id: Optional[int],
                notes: List[str]) -> Dict[int, Point]:
    """Return the POINTS by ID (positions in MoorDyn's frame, m; a Body point: body frame)."""
    points, section = {}, 'POINTS'
    for row in parsed.sections.get('points', []):
        ident = _ident(source, row, section)
        if ident in points:
            raise source.error(row.number, f'{section} ID', f'point {ident} given twice')
        word = source.field(row, 1, POINT_COLUMNS, section).upper()
        match = re.fullmatch(r'BODY(\d+)', word)
        if match:
            if body_id is None or int(match.group(1)) not in (body_id, 1):
                raise source.error(row.number, f'{section} Attachment', f'{row.fields[1]}: no '
                                   f'such body in BODIES')
            kind = 'body'
        else:
            kind = next((k for k, words in POINT_KINDS.items() if word in words), None)
            if kind is None:
                raise source.error(row.number, f'{section} Attachment', f'unknown point type '
                                   f'{row.fields[1]!r} (Fixed, Vessel, Coupled, Free, Body1)')
        columns = POINT_FORCE_COLUMNS if len(row.fields) >= 12 else POINT_COLUMNS
        values = {name: source.number(row, k, columns, section)
                  for k, name in enumerate(columns) if k >= 2}
        if any(values.get(name, 0.0) for name in ('Fx', 'Fy', 'Fz')):
            raise source.error(row.number, f'{section} Fx Fy Fz', 'a force on a point is not '
                               'in the model')
        points[ident] = Point(ident, kind, np.array([values[k] for k in 'XYZ']),
                              values['Mass'], values['Volume'], values['CdA'], values['Ca'],
                              row.number)
    if list(points) != list(range(1, len(points) + 1)):
        notes.append(f'{source.path}: POINTS IDs are not 1, 2, ... in order: read by ID '
                     f'(MoorDyn itself takes a number as the row position)')
    return points


def _ident(source: Source, row: Row, section: str) -> int:
    text = row.fields[0]
    if not text.isdigit() or int(text) == 0:
        raise source.error(row.number, f'{section} ID', f'{text!r} is not an ID (1, 2, ...)')
    return int(text)


def read_lines(source: Source, parsed: Parsed, points: Dict[int, Point], types: LineTypes,
               notes: List[str]) -> Dict[int, Line]:
    """Return the LINES by ID, each added to the ``lines`` of its end points."""
    lines, section = {}, 'LINES'
    for row in parsed.sections['lines']:
        ident = _ident(source, row, section)
        if ident in lines:
            raise source.error(row.number, f'{section} ID', f'line {ident} given twice')
        name = source.field(row, 1, LINE_COLUMNS, section)
        if name not in types.rows:
            raise source.error(row.number, f'{section} LineType', f'type {name!r} is not '
                               f'defined in LINE TYPES')
        ends = tuple(_end(source, row, k, points) for k in (2, 3))
        length = source.number(row, 4, LINE_COLUMNS, section)
        if length <= 0.0:
            raise source.error(row.number, f'{section} UnstrLen', f'{length:g}: a length '
                               f'relative to the ends (negative) is not read; give metres')
        segments = source.field(row, 5, LINE_COLUMNS, section)
        if not segments.isdigit() or int(segments) == 0:
            raise source.error(row.number, f'{section} NumSegs', f'{segments!r} is not a '
                               f'number of segments')
        lines[ident] = Line(ident, name, ends, length, int(segments), row.number)
        for end in ends:
            points[end].lines.append(ident)
    if list(lines) != list(range(1, len(lines) + 1)):
        notes.append(f'{source.path}: LINES IDs are not 1, 2, ... in order: read by ID')
    if not lines:
        raise source.error(None, 'LINES', 'no lines')
    return lines


def _end(source: Source, row: Row, index: int, points: Dict[int, Point]) -> int:
    column = LINE_COLUMNS[index]
    text = source.field(row, index, LINE_COLUMNS, 'LINES')
    if re.fullmatch(r'(?i)(R|ROD)\d+[AB]?', text):
        raise source.error(row.number, f'LINES {column}', f'{text}: rods are not in the model')
    match = re.fullmatch(r'(?i)(?:P|C|CON|POINT)?(\d+)', text)
    if match is None:
        raise source.error(row.number, f'LINES {column}', f'{text!r} names no point (3, P3)')
    ident = int(match.group(1))
    if ident not in points:
        raise source.error(row.number, f'LINES {column}', f'point {ident} is not in POINTS')
    return ident
