"""
The MoorDyn v2 file model: its sections, column headers and rows, and the tables of the mapping.

:func:`parse` splits a file into the rows of its sections (:class:`Parsed`);
:class:`Source` builds the one-line errors naming the file, the line and the field, and
reads a row's fields as numbers and ``|`` vectors.  The constants are shared by the
reader (:mod:`buoy_mooring_ros.moordyn.read`) and the writer
(:mod:`buoy_mooring_ros.moordyn.write`); the format and the mapping are described in
:mod:`buoy_mooring_ros.moordyn`.
"""

from dataclasses import dataclass, field
import math
import re
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from buoy_mooring_ros.interface import schema

SECTIONS = (
    ('line_types', ('LINE TYPES', 'LINE DICTIONARY')),
    ('rod_types', ('ROD TYPES', 'ROD DICTIONARY')),
    ('v1', ('CONNECTION PROPERTIES', 'NODE PROPERTIES', 'LINE PROPERTIES')),
    ('bodies', ('BODIES', 'BODY LIST', 'BODY PROPERTIES')),
    ('rods', ('RODS', 'ROD LIST', 'ROD PROPERTIES')),
    ('points', ('POINTS', 'POINT LIST', 'POINT PROPERTIES')),
    ('lines', ('LINES', 'LINE LIST')),
    ('failure', ('FAILURE',)),
    ('options', ('OPTIONS', 'SOLVER OPTIONS')),
    ('outputs', ('OUTPUTS', 'OUTPUT')),
)
"""Section kinds and the keywords of their header lines (MoorDyn v2 names and synonyms)."""

TABLES = ('line_types', 'rod_types', 'bodies', 'rods', 'points', 'lines', 'failure')
"""Sections with two header lines (column names, units) before their rows."""

REFUSED_SECTIONS = {'rod_types': 'rod types', 'rods': 'rods'}

SOLVER_OPTIONS = ('writeLog', 'dtM', 'tScheme', 'CFL', 'dtIC', 'TmaxIC', 'threshIC',
                  'ICthresh', 'CdScaleIC', 'ICDfac', 'ICgenDynamic', 'dtOut', 'Echo',
                  'WriteUnits', 'disableOutput', 'disableOutTime', 'disableConsoleOutput',
                  'inertialF', 'inertialF_rampTime', 'dtWave', 'UnifyCurrentGrid')
"""Options that tune MoorDyn's own solver and output: reported as not used."""

DEFAULTS = {'g': 9.8, 'rho': 1025.0, 'kBot': 3.0e6, 'cBot': 3.0e5,
            'FrictionCoefficient': 0.0, 'FricDamp': 200.0, 'StatDynFricScale': 1.0}
"""MoorDyn's values of the options that a file leaves out (m/s^2, kg/m^3, Pa/m, Pa s/m)."""

OPTION_NAMES = {'WtrDpth': 'WtrDpth', 'depth': 'WtrDpth', 'WtrDnsty': 'rho', 'rho': 'rho',
                'rhoW': 'rho', 'rhow': 'rho', 'g': 'g', 'gravity': 'g', 'kBot': 'kBot',
                'kbot': 'kBot', 'cBot': 'cBot', 'cbot': 'cBot',
                'FrictionCoefficient': 'FrictionCoefficient', 'MU_KT': 'MU_KT',
                'MU_KA': 'MU_KA', 'FricDamp': 'FricDamp', 'CV': 'FricDamp',
                'StatDynFricScale': 'StatDynFricScale', 'MC': 'StatDynFricScale',
                'WaveKin': 'WaveKin', 'Currents': 'Currents', 'SeafloorFile': 'SeafloorFile'}
"""Option names read (and their synonyms, MoorDyn-C's and MoorDyn-F's) -> the one used."""

CDA_NOTE = ('a Body CdA* of 3 or 6 values: MoorDyn 2.7.2 reads its first value as 0 (no drag '
            'along the body x axis; docs/benchmarks.md, "MoorDyn statics"); one value, or '
            'two (translational|rotational), is read as written')
"""The note on the Body CdA* forms that MoorDyn 2.7.2 misreads (import and export)."""

VESSEL_RADIUS = 1.0
"""m: radius of the prescribed buoy that stands for a file's Vessel points (no body)."""

POINT_KINDS = {'fixed': ('FIXED', 'FIX', 'ANCHOR'),
               'coupled': ('VESSEL', 'VES', 'COUPLED', 'CPLD', 'FAIRLEAD'),
               'free': ('FREE', 'POINT', 'CONNECT', 'CON')}
"""Point kind -> the Attachment words of POINTS that give it (MoorDyn names, upper case)."""

LINE_TYPE_COLUMNS = ('TypeName', 'Diam', 'Mass/m', 'EA', 'BA/-zeta', 'EI', 'Cd', 'Ca',
                     'CdAx', 'CaAx')
"""LINE TYPES columns, v2 (Diam m, Mass/m kg/m, EA N, BA N s or -zeta, EI N m^2, the rest -)."""

BODY_COLUMNS = ('ID', 'Attachment', 'X0', 'Y0', 'Z0', 'r0', 'p0', 'y0', 'Mass', 'CG*', 'I*',
                'Volume', 'CdA*', 'Ca*')
"""BODIES columns (m, deg, kg, m, kg m^2, m^3, m^2, -)."""

POINT_COLUMNS = ('ID', 'Attachment', 'X', 'Y', 'Z', 'Mass', 'Volume', 'CdA', 'Ca')
"""POINTS columns (m, kg, m^3, m^2, -)."""

POINT_FORCE_COLUMNS = ('ID', 'Attachment', 'X', 'Y', 'Z', 'Mass', 'Volume', 'Fx', 'Fy',
                       'Fz', 'CdA', 'Ca')
"""POINTS columns of a file with point forces (Fx Fy Fz in N)."""

FAILURE_COLUMNS = ('FailureID', 'Point', 'Line(s)', 'FailTime', 'FailTen')
"""The columns of a FAILURE row (MoorDyn-F)."""

LINE_COLUMNS = ('ID', 'LineType', 'AttachA', 'AttachB', 'UnstrLen', 'NumSegs',
                'LineOutputs')
"""LINES columns (UnstrLen m)."""

_COMMENT = re.compile(r'(^|\s)(#|--(?!-)).*$')


@dataclass
class Row:
    """One data row of a section: its line number in the file and its fields."""

    number: int
    fields: List[str]


@dataclass
class Parsed:
    """The rows of each section of a MoorDyn file (:func:`parse`)."""

    sections: Dict[str, List[Row]] = field(default_factory=dict)
    headers: Dict[str, Row] = field(default_factory=dict)   # column-name rows
    unknown: Dict[str, int] = field(default_factory=dict)   # section title -> its rows


@dataclass
class Point:
    """A MoorDyn point: kind fixed|coupled|body|free, position (MoorDyn's frame, m)."""

    ident: int
    kind: str
    position: np.ndarray
    mass: float
    volume: float
    drag_area: float
    added_mass_coefficient: float
    number: int
    lines: List[int] = field(default_factory=list)


@dataclass
class Line:
    """A MoorDyn line: its type, end point IDs A and B, length (m) and segments."""

    ident: int
    line_type: str
    ends: Tuple[int, int]
    length: float
    segments: int
    number: int


class Source:
    """The file being read: its path for the messages."""

    def __init__(self, path) -> None:
        self.path = str(path)

    def error(self, number: Optional[int], what: str, reason: str) -> schema.ConfigError:
        """Return the one-line error naming the file, the line ``number`` and ``what``."""
        where = f'line {number}: ' if number is not None else ''
        return schema.ConfigError(self.path, f'{where}{what}: {reason}')

    def field(self, row: Row, index: int, columns: Sequence[str], section: str) -> str:
        """Return field ``index`` of ``row``, or raise naming the missing column."""
        if index >= len(row.fields):
            raise self.error(row.number, f'{section} {columns[index]}',
                             f'missing ({len(row.fields)} values, expected at least '
                             f'{len(columns)}: {" ".join(columns)})')
        return row.fields[index]

    def number(self, row: Row, index: int, columns: Sequence[str], section: str) -> float:
        """Return field ``index`` of ``row`` as a finite number."""
        text = self.field(row, index, columns, section)
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise self.error(row.number, f'{section} {columns[index]}',
                             f'{text!r} is not a number')
        return value

    def vector(self, row: Row, index: int, columns: Sequence[str], section: str,
               sizes: Sequence[int]) -> np.ndarray:
        """Return field ``index`` as a ``|`` vector of one of ``sizes`` numbers."""
        text = self.field(row, index, columns, section)
        parts = text.split('|')
        if len(parts) not in sizes:
            raise self.error(row.number, f'{section} {columns[index]}',
                             f'{text!r} has {len(parts)} values (expected '
                             f'{" or ".join(map(str, sizes))})')
        return np.array([self.number(Row(row.number, parts), k, [columns[index]] * len(parts),
                                     section) for k in range(len(parts))])


# ------------------------------------------------------------------ parsing
def _section_kind(text: str) -> Optional[str]:
    title = text.upper()
    for kind, keywords in SECTIONS:
        if any(re.search(rf'\b{re.escape(word)}\b', title) for word in keywords):
            return kind
    return None


def parse(path, text: str) -> Parsed:
    """Return the rows of each section of the MoorDyn file ``text`` (module docstring)."""
    source = Source(path)
    parsed = Parsed()
    kind, headers_left = None, 0
    for number, raw in enumerate(text.splitlines(), start=1):
        if '---' in raw:
            kind = _section_kind(raw)
            if kind == 'v1':
                raise source.error(number, raw.strip('- \t'), 'a MoorDyn v1 section (its '
                                   'columns differ): write the file in the v2 format '
                                   '(POINTS, LINES)')
            title = ' '.join(raw.replace('-', ' ').split())
            if kind is None and parsed.sections and title:
                kind = '?' + title
            if kind is not None:
                if kind in parsed.sections:
                    raise source.error(number, raw.strip('- \t'), 'section given twice')
                parsed.sections[kind] = []
            headers_left = 2 if kind in TABLES else 0
            continue
        content = _COMMENT.sub('', raw).strip()
        if not content or kind is None:
            continue
        row = Row(number, content.split())
        if headers_left:
            if headers_left == 2:
                parsed.headers[kind] = row
            headers_left -= 1
            continue
        parsed.sections[kind].append(row)
    for kind in [kind for kind in parsed.sections if kind.startswith('?')]:
        rows = parsed.sections.pop(kind)
        if rows:
            parsed.unknown[kind[1:]] = rows[0].number
    if 'lines' not in parsed.sections:
        raise source.error(None, 'not a MoorDyn input file', 'no LINES section (a line '
                           'holding "---" and "LINES")')
    return parsed
