"""
Our systems written as MoorDyn v2 input files (:func:`write_moordyn`, :func:`export_notes`).

The inverse of :func:`buoy_mooring_ros.moordyn.read.read_moordyn` (the mapping of
:mod:`buoy_mooring_ros.moordyn`): one MoorDyn line per uniform piece of each of our
lines (:func:`pieces`), z shifted by the depth, SI units.
"""

import math
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model.system import BuoyConfig, LineConfig, SystemConfig
from buoy_mooring_ros.moordyn.format import (
    BODY_COLUMNS, CDA_NOTE, LINE_COLUMNS, LINE_TYPE_COLUMNS, POINT_COLUMNS)

ROD_LENGTH = 0.2     # m, the buoy's volume-carrying Rods of buoy_rods (short: little inertia)
ROD_SEGMENTS = 1


def _system(system: Union[SystemConfig, Mapping[str, Any]]) -> SystemConfig:
    if isinstance(system, SystemConfig):
        return system
    return motion_files.system_from_params(system)


PROPERTY_NAMES = ('segment_length', 'diameter', 'youngs_modulus', 'mass_per_length',
                  'damping', 'drag_normal', 'drag_tangential', 'added_mass_normal',
                  'added_mass_tangential')


def pieces(line: LineConfig) -> List[Tuple[int, int]]:
    """
    Return the MoorDyn lines of our ``line``: [(first segment, segment count)], buoy first.

    A piece ends at a point body's node and wherever a property or the segment length
    changes (a section joint), so that each is uniform, as a MoorDyn line is.
    """
    arrays = np.array([getattr(line, key) for key in PROPERTY_NAMES])
    cuts = {body.node for body in line.bodies}
    cuts.update(int(k) for k in np.nonzero(np.any(arrays[:, 1:] != arrays[:, :-1],
                                                  axis=0))[0] + 1)
    bounds = [0] + sorted(cuts) + [line.masses + 1]
    return [(start, stop - start) for start, stop in zip(bounds, bounds[1:])]


def _table(rows: Sequence[Sequence[Any]]) -> str:
    return '\n'.join(' '.join(str(item) for item in row) for row in rows)


def _vector(values) -> str:
    return '|'.join(repr(float(v)) for v in values)


def export_notes(system: SystemConfig) -> List[str]:
    """Return one line on each part of ``system`` that a MoorDyn file does not carry."""
    notes = []
    if system.sea.rows.size:
        notes.append('waves not written (MoorDyn reads them from its own wave files)')
    if np.any(np.asarray(system.current) != 0.0):
        notes.append('current not written (MoorDyn reads it from its own current file)')
    if np.any(system.external.force != 0.0) or np.any(system.external.torque != 0.0):
        notes.append('external.force and external.torque not written')
    prescribed = system.prescribed
    if prescribed.motion == 'prescribed' and (prescribed.harmonic or prescribed.file):
        notes.append('the prescribed motion is not written: a Coupled body is driven by '
                     'its coupling')
    if system.seabed_friction.transverse != system.seabed_friction.axial:
        notes.append('seabed friction written as MoorDyn-F MU_KT and MU_KA (MoorDyn-C has '
                     'one FrictionCoefficient and ignores them)')
    if system.seabed_friction.in_equilibrium:
        notes.append('seabed.friction.in_equilibrium is ours (MoorDyn computes its own '
                     'initial state)')
    cda = _buoy_drag(system.buoy)[0]
    if np.any(cda != cda[0]):
        notes.append(f'buoy drag written as six Body CdA* values: {CDA_NOTE}')
    if any(line.lumping != 'half' for line in system.lines):
        notes.append('lumping: paper is ours; MoorDyn lumps each segment half on each end')
    taut_only = [line.name for line in system.lines
                 if not line.slack_damping and np.any(line.damping > 0.0)]
    if taut_only:
        notes.append(f'structural damping of {", ".join(taut_only)}: MoorDyn damps slack '
                     f'segments too (line.<l>.slack_damping true), ours only taut ones')
    failing = [line.name for line in system.lines if line.failure.time >= 0.0
               or line.failure.parted or (line.failure.on_break == 'part' and line.rated.any())]
    if failing:
        notes.append(f'line failures of {", ".join(failing)} not written (failure.time, '
                     f'parted, the breaking loads at which they part): MoorDyn-C has no '
                     f'FAILURE section')
    return notes


def write_moordyn(system: Union[SystemConfig, Mapping[str, Any]],
                  position: Optional[np.ndarray] = None, title: str = '',
                  options: Sequence[Tuple[str, Any]] = (), buoy_rods: bool = False) -> str:
    """
    Return the MoorDyn v2 input file of ``system`` (a SystemConfig or flat parameters).

    The inverse of :func:`read_moordyn` (module docstring): one Body for the buoy (Free
    or Coupled as ``buoy.motion``) with its attachments as Body points, one MoorDyn line
    for each uniform piece of each line (:func:`pieces`), Free points at the joints (a
    point body's mass, volume, drag and added mass there), Fixed points at the end points.
    ``position`` (3,): the buoy's G in our world frame (m; default ``buoy.position``), e.g.
    our static equilibrium, from where MoorDyn computes its own initial state.
    ``options``: more (name, value) rows for OPTIONS (MoorDyn's solver options: dtM,
    tScheme, ...).  ``buoy_rods``: carry the buoy's volume and added mass on three
    massless Rods along the body axes, each of volume V0 / 2 and Ca = A / (rho V0), with
    a body Volume of -V0 / 2 (bench/moordyn_cases.py: MoorDyn's Body has no fluid
    inertia; a file with rods is not read back).  Raises :class:`schema.ConfigError`
    naming the parameter that MoorDyn cannot take: a rotated initial buoy, isotropic
    buoy drag.
    """
    system = _system(system)
    water, buoy = system.water, system.buoy
    rho, depth = water.density, water.depth
    shift = np.array([0.0, 0.0, depth])
    if np.any(np.asarray(buoy.orientation)[:3] != 0.0):
        raise schema.ConfigError('buoy.orientation', 'MoorDyn input is written for an '
                                                     'unrotated initial buoy only')
    if buoy.drag_model != 'axes':
        raise schema.ConfigError('buoy.drag_model', 'only axes is written (a MoorDyn Body has '
                                                    'drag per axis)')
    types: Dict[tuple, str] = {}
    type_rows, points, lines = [], [], []
    for line in system.lines:
        body_at = {body.node: body for body in line.bodies}
        pieces_of = pieces(line)
        ids = []
        for start, count in reversed(pieces_of):        # from the end point up
            values = tuple(float(getattr(line, key)[start]) for key in PROPERTY_NAMES)
            length, d, e, mass, damping, cd, cdax, ca, caax = values
            row = (repr(d), repr(mass), repr(e * math.pi * d * d / 4.0), repr(damping * length),
                   '0.0', repr(cd), repr(ca), repr(cdax), repr(caax))
            if row not in types:
                types[row] = f'type{len(types) + 1}'
                type_rows.append([types[row], *row])
            ids.append((types[row], float(line.segment_length[start:start + count].sum()),
                        count, start))
        anchor = np.asarray(line.end_point, dtype=float) - shift
        points.append([len(points) + 1, 'Fixed', *map(repr, anchor.tolist()), 0.0, 0.0, 0.0,
                       0.0])
        below = len(points)
        for type_name, length, count, start in ids:
            if start == 0:
                points.append([len(points) + 1, 'Body1',
                               *map(repr, np.asarray(line.attachment, float).tolist()),
                               0.0, 0.0, 0.0, 0.0])
            else:
                body = body_at.get(start)
                mass, volume, drag, ca = ((body.mass, body.volume, body.drag_area,
                                           body.added_mass / (rho * body.volume)
                                           if body.volume > 0.0 else 0.0)
                                          if body else (0.0, 0.0, 0.0, 0.0))
                points.append([len(points) + 1, 'Free', 0.0, 0.0, 0.0, repr(float(mass)),
                               repr(float(volume)), repr(float(drag)), repr(float(ca))])
            lines.append([len(lines) + 1, type_name, below, len(points), repr(length),
                          count, '-'])
            below = len(points)
        _place_joints(points, line, pieces_of, anchor, buoy, shift, position)
    g0 = (np.asarray(buoy.position if position is None else position, float) - shift)
    body_type = 'Free' if system.prescribed.motion == 'free' else 'Coupled'
    volume = -0.5 * buoy.volume if buoy_rods else buoy.volume
    ca = ('0.0' if buoy_rods else
          _vector(np.asarray(buoy.added_mass) / (rho * buoy.volume)))
    body = [1, body_type, *map(repr, g0.tolist()), 0.0, 0.0, 0.0, repr(float(buoy.mass)),
            0.0, _vector(buoy.inertia), repr(float(volume)),
            _body_cda(buoy), ca]
    friction = system.seabed_friction
    first = system.lines[0]
    d_l = float(first.diameter[-1] * first.segment_length[-1])
    rows = [('g', water.gravity), ('rho', rho), ('WtrDpth', depth),
            ('kBot', system.seabed_stiffness / d_l), ('cBot', system.seabed_damping / d_l)]
    if friction.transverse == friction.axial:
        rows.append(('FrictionCoefficient', friction.transverse))
    else:
        rows += [('MU_KT', friction.transverse), ('MU_KA', friction.axial)]
    rows += [('FricDamp', friction.damping), ('StatDynFricScale', friction.static_scale)]
    option_rows = [f'{value!r} {name}' if isinstance(value, float) else f'{value} {name}'
                   for name, value in list(rows) + list(options)]
    parts = [
        '--------------------- MoorDyn Input File ------------------------------------',
        f'{title} (written by buoy_mooring_ros.moordyn)'.strip(),
        '---------------------- LINE TYPES -------------------------------------------',
        ' '.join(LINE_TYPE_COLUMNS),
        '(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)',
        _table(type_rows)]
    if buoy_rods:
        parts += _rod_sections(buoy, rho)[:4]
    parts += [
        '---------------------- BODIES ---------------------------------------',
        ' '.join(BODY_COLUMNS),
        '(#) (word) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)',
        _table([body])]
    if buoy_rods:
        parts += _rod_sections(buoy, rho)[4:]
    parts += [
        '---------------------- POINTS ---------------------------------------',
        ' '.join(POINT_COLUMNS),
        '(#) (word/ID) (m) (m) (m) (kg) (m^3) (m^2) (-)',
        _table(points),
        '---------------------- LINES ----------------------------------------',
        ' '.join(LINE_COLUMNS),
        '(#) (name) (ID) (ID) (m) (-) (-)',
        _table(lines),
        '---------------------- OPTIONS -----------------------------------------',
        *option_rows,
        '---------------------- OUTPUTS -----------------------------------------',
        '------------------------- need this line -------------------------------------',
        '']
    return '\n'.join(parts)


def _buoy_drag(buoy: BuoyConfig) -> Tuple[np.ndarray, float]:
    """Return the buoy's CdA per body axis (m^2, shape (3,)) and rotational CdA (m^5)."""
    cda = np.asarray(buoy.drag_coefficient, float) * np.asarray(buoy.drag_area, float)
    return cda, float(buoy.rotational_drag_coefficient * buoy.surface_area * buoy.radius**3)


def _body_cda(buoy: BuoyConfig) -> str:
    """
    Return the Body CdA* field of ``buoy``: one value, two, or six.

    The forms of the reader (:func:`buoy_mooring_ros.moordyn.tables._body_drag`).
    One value when all six agree, two (translational|rotational) when the three axes
    agree: MoorDyn 2.7.2 reads the first value of the 3 and 6 value forms as 0
    (:data:`CDA_NOTE`), so these are written only for a buoy whose axes differ.
    """
    cda, rot = _buoy_drag(buoy)
    if np.all(cda == cda[0]):
        return _vector([cda[0]]) if rot == cda[0] else _vector([cda[0], rot])
    return _vector([*cda, rot, rot, rot])


def _place_joints(points: list, line: LineConfig, pieces_of, anchor: np.ndarray,
                  buoy: BuoyConfig, shift: np.ndarray, position) -> None:
    """Put the Free joint points of ``line`` on the chord from its anchor to its fairlead."""
    g = np.asarray(buoy.position if position is None else position, float) - shift
    fairlead = g + np.asarray(line.attachment, float)
    total = float(line.segment_length.sum())
    joints = [row for row in points[-len(pieces_of):] if row[1] == 'Free']
    arclengths = [float(line.segment_length[:start].sum()) for start, _ in pieces_of[1:]]
    for row, s in zip(joints, reversed(arclengths)):
        where = fairlead + (anchor - fairlead) * (s / total)
        row[2:5] = map(repr, where.tolist())


def _rod_sections(buoy: BuoyConfig, rho: float) -> List[str]:
    """Return the ROD TYPES and RODS sections of ``buoy_rods`` (write_moordyn)."""
    ca = float(np.mean(buoy.added_mass)) / (rho * buoy.volume)
    diameter = math.sqrt(4.0 * 0.5 * buoy.volume / (math.pi * ROD_LENGTH))
    half = ROD_LENGTH / 2.0
    rods = [[k, 'buoyrod', 'Body1', *map(repr, (-half * axis).tolist()),
             *map(repr, (half * axis).tolist()), ROD_SEGMENTS, '-']
            for k, axis in enumerate(np.eye(3), start=1)]
    return ['---------------------- ROD TYPES ------------------------------------',
            'TypeName Diam Mass/m Cd Ca CdEnd CaEnd',
            '(name) (m) (kg/m) (-) (-) (-) (-)',
            f'buoyrod {diameter!r} 0.0 0.0 {ca!r} 0.0 0.0',
            '---------------------- RODS ----------------------------------------',
            'ID RodType Attachment Xa Ya Za Xb Yb Zb NumSegs RodOutputs',
            '(#) (name) (word/ID) (m) (m) (m) (m) (m) (m) (-) (-)',
            _table(rods)]
