"""
MoorDyn v2 input files read into our flat parameters (:func:`read_moordyn`).

The tables read by :mod:`buoy_mooring_ros.moordyn.tables` are joined into our lines
(chains of MoorDyn lines from the buoy to an end point), our buoy and the environment,
with the mapping of :mod:`buoy_mooring_ros.moordyn` (z shifted by the depth; SI units).
"""

import math
from pathlib import Path
import re
from typing import Any, Dict, List, Mapping, Optional, Tuple

import numpy as np

from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.moordyn.format import (
    CDA_NOTE, DEFAULTS, FAILURE_COLUMNS, Line, parse, Point, REFUSED_SECTIONS, Source,
    VESSEL_RADIUS)
from buoy_mooring_ros.moordyn.tables import (
    LineTypes, read_body, read_line_types, read_lines, read_options, read_points)


def _chains(source: Source, points: Dict[int, Point], lines: Dict[int, Line],
            buoy_kinds: Tuple[str, ...]) -> List[List[Tuple[Line, int]]]:
    """
    Return our lines: chains [(MoorDyn line, its end point ID away from the buoy)].

    Each starts at a buoy point (kinds ``buoy_kinds``) and goes through free points that
    join two lines to an end point (fixed, or coupled when a body is the buoy).
    """
    for point in points.values():
        if point.kind == 'free' and len(point.lines) != 2:
            raise source.error(point.number, f'POINTS point {point.ident}',
                               f'a free point on {len(point.lines)} lines: free points '
                               f'join two lines of one of our lines (buoy to end point)')
    chains, used = [], set()
    for point in points.values():
        if point.kind not in buoy_kinds:
            continue
        for first in point.lines:
            chain, here, line = [], point.ident, lines[first]
            while True:
                used.add(line.ident)
                there = line.ends[1] if line.ends[0] == here else line.ends[0]
                chain.append((line, there))
                end = points[there]
                if end.kind in buoy_kinds:
                    raise source.error(line.number, f'LINES line {line.ident}', 'joins the '
                                       'buoy to itself: a line runs from the buoy to an end '
                                       'point')
                if end.kind != 'free':
                    break
                line = lines[next(k for k in end.lines if k != line.ident)]
                here = there
            chains.append(chain)
    for line in lines.values():
        if line.ident not in used:
            raise source.error(line.number, f'LINES line {line.ident}', 'is not on a chain '
                               'from the buoy to an end point (e.g. between two free points '
                               'or two anchors): not in the model')
    if not chains:
        raise source.error(None, 'POINTS', 'no point on the buoy (a Body point, or Vessel '
                           'points without a body)')
    return chains


def _type_values(types: LineTypes, line: Line, notes: List[str], source: Source
                 ) -> Dict[str, float]:
    """Return our properties of MoorDyn line ``line`` from its type (module docstring)."""
    row, value = types.rows[line.line_type]
    d, mass, ea, ba = value['Diam'], value['Mass/m'], value['EA'], value['BA/-zeta']
    segment = line.length / line.segments
    if ba < 0.0:
        damping = -ba * math.sqrt(ea * mass)
        notes.append(f'{source.path} line {row.number}: line type {line.line_type}: BA = '
                     f'{ba:g} is -zeta: damping C^S = zeta sqrt(EA Mass/m) = {damping:.6g} '
                     f'N s/m')
    else:
        damping = ba / segment
    return {'diameter': d, 'mass_per_length': mass,
            'youngs_modulus': ea / (math.pi * d * d / 4.0), 'damping': damping,
            'drag_normal': value['Cd'], 'added_mass_normal': value['Ca'],
            'drag_tangential': value['CdAx'], 'added_mass_tangential': value['CaAx']}


def _line_params(name: str, chain: List[Tuple[Line, int]], points: Dict[int, Point],
                 types: LineTypes, rho: float, shift: np.ndarray, source: Source,
                 notes: List[str]) -> Dict[str, Any]:
    """Return the flat parameters of our line ``name`` but its attachment."""
    prefix = f'line.{name}.'
    flat = {prefix + 'end_point': _floats(points[chain[-1][1]].position + shift),
            prefix + 'slack_damping': True}     # MoorDyn's damping acts while slack too
    if len(chain) == 1:
        line = chain[0][0]
        if line.segments < 2:
            raise source.error(line.number, 'LINES NumSegs', 'a line needs at least two '
                               'segments (one lumped mass)')
        flat[prefix + 'length'] = line.length
        flat[prefix + 'masses'] = line.segments - 1
        flat.update({prefix + key: v for key, v in
                     _type_values(types, line, notes, source).items()})
        return flat
    flat[prefix + 'sections'] = [f's{line.ident}' for line, _ in chain]
    bodies, arclength = [], 0.0
    for index, (line, joint) in enumerate(chain):
        section = f'{prefix}section.s{line.ident}.'
        flat[section + 'length'] = line.length
        flat[section + 'segments'] = line.segments
        flat.update({section + key: v for key, v in
                     _type_values(types, line, notes, source).items()})
        arclength += line.length
        point = points[joint]
        if index < len(chain) - 1 and (point.mass or point.volume or point.drag_area):
            body = f'{prefix}body.p{point.ident}.'
            bodies.append(f'p{point.ident}')
            flat.update({body + 'arclength': arclength, body + 'mass': point.mass,
                         body + 'volume': point.volume, body + 'drag_area': point.drag_area,
                         body + 'added_mass': point.added_mass_coefficient * rho
                         * point.volume})
    if bodies:
        flat[prefix + 'bodies'] = bodies
    return flat


def _failures(source: Source, parsed, points: Dict[int, Point], chains, names: List[str],
              notes: List[str]) -> Dict[str, Any]:
    """
    Return the failure parameters of the FAILURE rows (MoorDyn-F; module docstring).

    A row frees one MoorDyn line from a point at its end: our line parts at the segment
    of that line at the point, at FailTime (s, > 0) or at FailTen (N, > 0), whichever
    comes first (MoorDyn-F's rule).
    """
    flat: Dict[str, Any] = {}
    section = 'FAILURE'
    for row in parsed.sections.get('failure', []):
        text = source.field(row, 1, FAILURE_COLUMNS, section)
        match = re.fullmatch(r'(?i)(?:P|C|CON|POINT)?(\d+)', text)
        if match is None or int(match.group(1)) not in points:
            what = 'rods are not in the model' if re.fullmatch(r'(?i)(R|ROD)\d+[AB]?', text) \
                else 'names no point of POINTS'
            raise source.error(row.number, f'{section} Point', f'{text}: {what}')
        point = int(match.group(1))
        listed = source.field(row, 2, FAILURE_COLUMNS, section).split(',')
        if len(listed) != 1 or not listed[0].isdigit():
            raise source.error(row.number, f'{section} Line(s)', f'{",".join(listed)}: '
                               f'several lines freed together (MoorDyn keeps them joined at a '
                               f'free point) are not in the model: one line per row')
        ident = int(listed[0])
        fail_time = source.number(row, 3, FAILURE_COLUMNS, section)
        fail_tension = source.number(row, 4, FAILURE_COLUMNS, section)
        name, segment, key = _failure_segment(source, row, chains, names, ident, point)
        prefix = f'line.{name}.'
        if prefix + 'failure.segment' in flat:
            raise source.error(row.number, f'{section} Line(s)', f'line {ident}: a second '
                               f'failure of our line {name} (a line parts once)')
        flat[prefix + 'failure.segment'] = segment
        if fail_time > 0.0:
            flat[prefix + 'failure.time'] = fail_time
        if fail_tension > 0.0:
            flat[key] = fail_tension
            notes.append(f'{source.path} line {row.number}: FailTen {fail_tension:g} N of '
                         f'line {ident} at point {point} is {key}: every segment of it parts '
                         f'at that tension here, where it is reached first (MoorDyn-F: the '
                         f'tension at the point)')
        if fail_time <= 0.0 and fail_tension <= 0.0:
            notes.append(f'{source.path} line {row.number}: FAILURE {row.fields[0]} has '
                         f'neither a time nor a tension: the line never parts')
    return flat


def _failure_segment(source: Source, row, chains, names: List[str], ident: int,
                     point: int) -> Tuple[str, int, str]:
    """Return (our line, its segment at ``point``, its breaking-load key) of line ``ident``."""
    for name, chain in zip(names, chains):
        offset = 0
        for line, there in chain:
            if line.ident == ident:
                near = line.ends[0] if line.ends[1] == there else line.ends[1]
                if point not in (near, there):
                    raise source.error(row.number, 'FAILURE Point', f'line {ident} is not '
                                       f'attached to point {point}')
                segment = offset if point == near else offset + line.segments - 1
                key = (f'line.{name}.breaking_load' if len(chain) == 1
                       else f'line.{name}.section.s{ident}.breaking_load')
                return name, segment, key
            offset += line.segments
    raise source.error(row.number, 'FAILURE Line(s)', f'line {ident} is not in LINES')


def _floats(values) -> List[float]:
    return [float(v) for v in values]


def _buoy(body: Optional[Dict[str, Any]], fairleads: np.ndarray, rho: float,
          shift: np.ndarray, notes: List[str], source: Source) -> Dict[str, Any]:
    """Return the buoy's flat parameters (module docstring)."""
    if body is None:
        volume = 4.0 / 3.0 * math.pi * VESSEL_RADIUS**3
        notes.append(f'{source.path}: no body: a prescribed buoy at the centroid of the '
                     f'Vessel points, radius {VESSEL_RADIUS:g} m and neutrally buoyant (its '
                     f'size and mass do not act while prescribed)')
        return {'buoy.motion': 'prescribed', 'buoy.radius': VESSEL_RADIUS,
                'buoy.mass': rho * volume, 'buoy.volume': volume,
                'buoy.position': _floats(fairleads.mean(axis=0) + shift)}
    volume, mass = body['volume'], body['mass']
    if body['motion'] == 'prescribed' and (volume <= 0.0 or mass <= 0.0):
        volume = volume if volume > 0.0 else 4.0 / 3.0 * math.pi * VESSEL_RADIUS**3
        mass = mass if mass > 0.0 else rho * volume
        notes.append(f'{source.path}: the Coupled body without mass or volume: a neutrally '
                     f'buoyant prescribed buoy of {volume:.4g} m^3')
    radius = (3.0 * volume / (4.0 * math.pi)) ** (1.0 / 3.0) if volume > 0.0 else 0.0
    area = 4.0 * math.pi * radius**2
    return {
        'buoy.motion': body['motion'], 'buoy.radius': radius, 'buoy.mass': mass,
        'buoy.volume': volume, 'buoy.inertia': _floats(body['inertia']),
        'buoy.added_mass': _floats(body['added_mass_coefficient'] * rho * volume),
        'buoy.drag_coefficient': [1.0, 1.0, 1.0],
        'buoy.drag_area': _floats(body['drag_area']), 'buoy.surface_area': area,
        'buoy.rotational_drag_coefficient': (body['rotational'] / (area * radius**3)
                                             if radius > 0.0 else 0.0),
        'buoy.position': _floats(body['position'] + body['cg'] + shift)}


def _environment(options: Dict[str, Tuple[float, int]], lowest: float, seabed_dl: float,
                 notes: List[str], source: Source) -> Dict:
    """Return water.*, seabed.* parameters from the options (module docstring)."""
    def get(key):
        return options[key][0] if key in options else DEFAULTS[key]

    if 'WtrDpth' in options:
        depth = options['WtrDpth'][0]
    else:
        depth = lowest
        notes.append(f'{source.path}: no WtrDpth: the depth of the lowest point, '
                     f'{depth:g} m (as MoorDyn)')
    mu = get('FrictionCoefficient')
    return {'water.depth': depth, 'water.density': get('rho'), 'water.gravity': get('g'),
            'seabed.stiffness': get('kBot') * seabed_dl,
            'seabed.damping': get('cBot') * seabed_dl,
            'seabed.friction.transverse': options.get('MU_KT', (mu,))[0],
            'seabed.friction.axial': options.get('MU_KA', (mu,))[0],
            'seabed.friction.damping': get('FricDamp'),
            'seabed.friction.static_scale': get('StatDynFricScale')}


def read_moordyn(path, ignore_bending: bool = False) -> Tuple[Dict[str, Any], List[str]]:
    """
    Read the MoorDyn v2 input file ``path``; return (flat parameters, notes).

    The parameters are those of :func:`buoy_mooring_ros.interface.parameters.from_params` (the
    mapping of the module docstring), with ``initial_state: equilibrium`` (MoorDyn also
    starts from a computed rest state; positions in the file are the solve's guess).
    ``notes``: one line each on what was not used or was converted with a stated choice.
    ``ignore_bending``: drop a line type's EI instead of refusing it.  Raises
    :class:`schema.ConfigError` naming the file, the line and the field (module
    docstring), also when the parameters it gives are refused by ``from_params``.
    """
    source = Source(path)
    try:
        text = Path(path).read_text()
    except OSError as error:
        raise source.error(None, 'MoorDyn file', f'cannot read it ({error.strerror})') from None
    except UnicodeDecodeError:
        raise source.error(None, 'not a MoorDyn input file', 'not UTF-8 text') from None
    parsed = parse(path, text)
    notes = [f'{source.path} line {number}: section "{title}" not read'
             for title, number in parsed.unknown.items()]
    for kind, what in REFUSED_SECTIONS.items():
        if parsed.sections.get(kind):
            row = parsed.sections[kind][0]
            if kind == 'rod_types':
                notes.append(f'{source.path} line {row.number}: ROD TYPES not used')
                continue
            raise source.error(row.number, what.upper(), f'{what} are not in the model')
    types = read_line_types(source, parsed, ignore_bending, notes)
    options = read_options(source, parsed, notes)
    found = read_body(source, parsed)
    body = found[1] if found else None
    if body and body['cda_values'] in (3, 6):
        notes.append(f'{source.path} line {found[0].number}: {CDA_NOTE}')
    points = read_points(source, parsed, body['id'] if body else None, notes)
    lines = read_lines(source, parsed, points, types, notes)
    buoy_kinds = ('body',) if body else ('coupled',)
    chains = _chains(source, points, lines, buoy_kinds)
    bottom = chains[0][-1][0]
    d_l = types.rows[bottom.line_type][1]['Diam'] * bottom.length / bottom.segments
    lowest = -min(float(p.position[2]) for p in points.values())
    flat = _environment(options, lowest, d_l, notes, source)
    _note_seabed_area(chains, types, d_l, notes, source)
    shift = np.array([0.0, 0.0, flat['water.depth']])
    rho = flat['water.density']
    fairleads = np.array([points[chain[0][0].ends[0]].position
                          if points[chain[0][0].ends[0]].kind in buoy_kinds
                          else points[chain[0][0].ends[1]].position for chain in chains])
    flat.update(_buoy(body, fairleads, rho, shift, notes, source))
    reference = body['cg'] if body else fairleads.mean(axis=0)   # body points: body frame
    names = []
    for chain, fairlead in zip(chains, fairleads):
        name = f'l{chain[0][0].ident}'
        names.append(name)
        flat[f'line.{name}.attachment'] = _floats(fairlead - reference)
        flat.update(_line_params(name, chain, points, types, rho, shift, source, notes))
        if points[chain[-1][1]].kind == 'coupled':
            notes.append(f'{source.path} line {points[chain[-1][1]].number}: Coupled point '
                         f'{chain[-1][1]} is the end point of line {name}: drive it on '
                         f'lines/{name}/end_point')
    flat.update(_failures(source, parsed, points, chains, names, notes))
    flat = {'initial_state': 'equilibrium', 'lines': names, **flat}
    _check(source, flat)
    return flat, notes


def _note_seabed_area(chains, types: LineTypes, d_l: float, notes: List[str],
                      source: Source) -> None:
    """Note that kBot and cBot were converted with the first line's d l only."""
    others = {types.rows[chain[-1][0].line_type][1]['Diam'] * chain[-1][0].length
              / chain[-1][0].segments for chain in chains}
    if any(abs(value - d_l) > 1e-12 * d_l for value in others):
        notes.append(f'{source.path}: kBot and cBot converted with d l = {d_l:.6g} m^2 of the '
                     f'first line at its end point; the other lines have d l = '
                     f'{", ".join(f"{v:.6g}" for v in sorted(others))} m^2 there (one '
                     f'seabed.stiffness for all here)')


def _check(source: Source, flat: Mapping[str, Any]) -> None:
    try:
        parameters.from_params(flat)
    except schema.ConfigError as error:
        raise source.error(None, 'imported parameters', str(error)) from None
