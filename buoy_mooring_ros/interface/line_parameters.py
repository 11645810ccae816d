"""
One line's flat parameters to its :class:`~buoy_mooring_ros.model.system.LineConfig`.

A line is given in one of two ways (docs/interface.md, "Parameters"):

* **plain**: ``line.<line>.length`` and ``.masses`` (n lumped masses, n + 1 equal
  segments) with its properties, each one value for the whole line or one per segment;
* **in sections** (chain-polyester-chain): ``line.<line>.sections`` names them from the
  buoy to the end point, and each section ``line.<line>.section.<section>.*`` has its
  length, its number of segments and its properties; the joints are lumped masses.

Either way a catalogue type (``type`` with ``nominal_diameter``,
:mod:`buoy_mooring_ros.model.catalogue`) gives the properties that are not given
explicitly.  Point bodies (``line.<line>.bodies``, clump weights and floats,
``line.<line>.body.<body>.*``) each get a lumped mass of their own at their arclength:
the line's segments are shared out over the stretches between the section joints and the
bodies, in proportion to their lengths (at least one each), so that a node sits exactly
on each.  A line without sections or bodies has the equal
segments of the paper.  Units SI; arclength from P_0 (the attachment), as the segments
S_1..S_{n+1} are numbered.
"""

from dataclasses import replace
import math
from typing import Any, Dict, List, Mapping, Sequence, Tuple

import numpy as np

from buoy_mooring_ros.interface.limits import BREAKING_STRAIN, check_end_point, LINE_NAME
from buoy_mooring_ros.interface.schema import (
    body_parameter_name, BODY_PARAMETERS, check_value, ConfigError, line_parameter_name,
    LINE_PARAMETERS, MAX_MASSES, SECTION_KEYS, section_parameter_name, SECTION_PARAMETERS)
from buoy_mooring_ros.model import catalogue
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model.system import BuoyConfig, LineConfig, LineFailure
from buoy_mooring_ros.model.system import PointBodyConfig
from buoy_mooring_ros.model.system import WaterConfig

LINE = {spec.name: spec for spec in LINE_PARAMETERS}
SECTION = {spec.name: spec for spec in SECTION_PARAMETERS}
BODY = {spec.name: spec for spec in BODY_PARAMETERS}

PROPERTIES = ('diameter', 'youngs_modulus', 'mass_per_length', 'damping', 'drag_normal',
              'drag_tangential', 'added_mass_normal', 'added_mass_tangential')
"""The per-segment properties of a line (the ``segment`` parameters)."""

CATALOGUE_KEYS = ('diameter', 'youngs_modulus', 'mass_per_length', 'drag_normal',
                  'drag_tangential', 'added_mass_normal', 'added_mass_tangential',
                  'breaking_load')
"""The parameters a catalogue type gives (:class:`catalogue.LineProperties` fields)."""

JOINT_TOLERANCE = 1e-9
"""A body within this share of the line's length of a section joint sits on the joint."""


def _value(params: Mapping[str, Any], spec, name: str, segments: int = 0,
           default: Any = None) -> Any:
    """Return the checked value of ``name``: given, else ``default``, else the spec's."""
    value = params.get(name)
    if value is None:
        value = spec.default if default is None else default
    if value is None:
        raise ConfigError(name, 'required parameter is missing')
    return check_value(spec, name, value, segments)


def names(params: Mapping[str, Any], name: str) -> List[str]:
    """Return the section or body names of parameter ``name``, checked as tokens."""
    values = _value(params, LINE[name.rsplit('.', 1)[1]], name)
    for value in values:
        if LINE_NAME.fullmatch(value) is None:
            raise ConfigError(name, f'name {value!r} is not a parameter name token: use '
                                    f'letters, digits and underscores, not starting with a '
                                    f'digit')
    return values


def _catalogue(params: Mapping[str, Any], type_name: str, diameter_name: str) -> Dict:
    """Return the catalogue's values of the type named by ``type_name``, or {} for none."""
    line_type = _value(params, LINE['type'], type_name)
    if line_type == 'none':
        if params.get(diameter_name):
            raise ConfigError(diameter_name, f'needs a catalogue type ({type_name})')
        return {}
    diameter = _value(params, LINE['nominal_diameter'], diameter_name)
    if diameter == 0.0:
        raise ConfigError(diameter_name, f'required with {type_name}: {line_type}')
    try:
        values = catalogue.line_properties(line_type, diameter)
    except ValueError as error:
        raise ConfigError(diameter_name, str(error)) from None
    return {key: getattr(values, key) for key in CATALOGUE_KEYS}


def _properties(params: Mapping[str, Any], name_of, segments: int, kind: str,
                specs: Mapping[str, Any], type_names: Tuple[str, str]) -> Dict:
    """
    Return the properties (segments,) and breaking load (N) of a line or of one section.

    ``name_of(key)`` is the flat name of a key; explicit values win over the catalogue's,
    the catalogue's over the schema's defaults.  ``kind`` 'segment' (a plain line: one
    value or one per segment) or 'double' (a section: one value).
    """
    known = _catalogue(params, *type_names)
    out = {}
    for key in PROPERTIES:
        value = _value(params, specs[key], name_of(key), segments, known.get(key))
        out[key] = np.full(segments, float(value)) if kind == 'double' else value
    given = _value(params, specs['breaking_load'], name_of('breaking_load'))
    weakest = float(np.min(out['youngs_modulus'] * math.pi / 4.0 * out['diameter']**2))
    default = known.get('breaking_load', BREAKING_STRAIN * weakest)
    out['breaking_load'] = np.full(segments, given or default)
    out['rated'] = np.full(segments, bool(given) or 'breaking_load' in known)
    return out


def _sections(params: Mapping[str, Any], line: str,
              sections: Sequence[str]) -> Tuple[List[Tuple[float, int]], Dict]:
    """Return [(length m, segments)] and the properties of a line in ``sections``."""
    for key in ('length', 'masses') + SECTION_KEYS:
        if line_parameter_name(line, key) in params:
            raise ConfigError(line_parameter_name(line, key),
                              f'given per section (line.{line}.sections is set)')
    spans, parts = [], []
    for section in sections:
        def name_of(key, section=section):
            return section_parameter_name(line, section, key)
        segments = _value(params, SECTION['segments'], name_of('segments'))
        spans.append((_value(params, SECTION['length'], name_of('length')), segments))
        parts.append(_properties(params, name_of, segments, 'double', SECTION,
                                 (name_of('type'), name_of('nominal_diameter'))))
    total = sum(count for _, count in spans)
    if total - 1 > MAX_MASSES:
        raise ConfigError(section_parameter_name(line, sections[-1], 'segments'),
                          f'{total - 1} masses in all, more than {MAX_MASSES} a line')
    if total < 2:
        raise ConfigError(section_parameter_name(line, sections[-1], 'segments'),
                          'a line needs at least two segments (one lumped mass)')
    merged = {key: np.concatenate([part[key] for part in parts]) for key in parts[0]}
    return spans, merged


def _plain(params: Mapping[str, Any], line: str) -> Tuple[List[Tuple[float, int]], Dict]:
    """Return [(length m, segments)] and the properties of a plain line."""
    def name_of(key):
        return line_parameter_name(line, key)
    segments = _value(params, LINE['masses'], name_of('masses')) + 1
    spans = [(_value(params, LINE['length'], name_of('length')), segments)]
    return spans, _properties(params, name_of, segments, 'segment', LINE,
                              (name_of('type'), name_of('nominal_diameter')))


def share_out(length: float, segments: int, cuts: Sequence[float]) -> np.ndarray:
    """
    Return the segment lengths (segments,) m of a stretch of ``length`` cut at ``cuts``.

    ``cuts`` (m, strictly inside, increasing) must fall on joints: the stretches between
    them get their share of the segments in proportion to their lengths (at least one
    each, the rest to the stretches whose segments would be longest), equal within each.
    Without cuts: ``segments`` equal segments.
    """
    bounds = np.concatenate([[0.0], cuts, [length]])
    pieces = np.diff(bounds)
    if segments < pieces.size:
        raise ValueError(f'{segments} segments cannot put a joint at each of the '
                         f'{pieces.size - 1} bodies (at least {pieces.size})')
    counts = np.maximum(1, np.floor(segments * pieces / length).astype(int))
    while counts.sum() < segments:
        counts[np.argmax(pieces / counts)] += 1
    while counts.sum() > segments:
        shrinkable = np.where(counts > 1, pieces / counts, np.inf)
        counts[np.argmin(shrinkable)] -= 1
    if pieces.size == 1:
        return np.full(segments, length / segments)
    return np.concatenate([np.full(count, piece / count) for piece, count in
                           zip(pieces, counts)])


def _bodies(params: Mapping[str, Any], line: str, water: WaterConfig,
            spans: List[Tuple[float, int]], count_name: str
            ) -> Tuple[np.ndarray, Tuple[PointBodyConfig, ...]]:
    """Return the segment lengths (n + 1,) m and the bodies on their nodes."""
    total = sum(length for length, _ in spans)
    joints = np.cumsum([length for length, _ in spans])[:-1]
    found = []
    for body in names(params, line_parameter_name(line, 'bodies')):
        def get(key, body=body):
            return _value(params, BODY[key], body_parameter_name(line, body, key))
        where = get('arclength')
        if not where < total:
            raise ConfigError(body_parameter_name(line, body, 'arclength'),
                              f'{where:g} m is not on the line: between 0 and its length '
                              f'{total:g} m (its ends excluded)')
        near = np.abs(joints - where) <= JOINT_TOLERANCE * total
        if np.any(near):
            where = float(joints[np.argmax(near)])
        added = get('added_mass')
        found.append((where, body, get('mass'), get('volume'), get('drag_area'),
                      0.5 * water.density * get('volume') if added == -1.0 else added))
    found.sort()
    for first, second in zip(found, found[1:]):
        if second[0] - first[0] <= JOINT_TOLERANCE * total:
            raise ConfigError(body_parameter_name(line, second[1], 'arclength'),
                              f'on the node of body {first[1]} ({first[0]:g} m)')
    lengths, start = [], 0.0
    for length, segments in spans:
        cuts = [where - start for where, *_ in found if start < where < start + length]
        try:
            lengths.append(share_out(length, segments, cuts))
        except ValueError as error:
            raise ConfigError(count_name, str(error)) from None
        start += length
    segment_length = np.concatenate(lengths)
    nodes = np.concatenate([[0.0], np.cumsum(segment_length)])
    bodies = tuple(PointBodyConfig(
        name=body, arclength=where, node=int(np.argmin(np.abs(nodes - where))), mass=mass,
        volume=volume, drag_area=drag_area, added_mass=added)
        for where, body, mass, volume, drag_area, added in found)
    return segment_length, bodies


def line_config(params: Mapping[str, Any], name: str, buoy: BuoyConfig,
                water: WaterConfig) -> LineConfig:
    """
    Return the validated :class:`LineConfig` of line ``name`` from flat ``params``.

    Raises :class:`ConfigError` naming the first bad parameter (module docstring).
    """
    def get(key: str):
        return _value(params, LINE[key], line_parameter_name(name, key))

    sections = names(params, line_parameter_name(name, 'sections'))
    if sections:
        spans, values = _sections(params, name, sections)
        count_name = section_parameter_name(name, sections[-1], 'segments')
    else:
        spans, values = _plain(params, name)
        count_name = line_parameter_name(name, 'masses')
    segment_length, bodies = _bodies(params, name, water, spans, count_name)
    length = float(sum(length for length, _ in spans))
    end_point = check_end_point(line_parameter_name(name, 'end_point'), get('end_point'),
                                water.depth)
    line = LineConfig(
        name=name, attachment=get('attachment'), end_point=end_point,
        masses=segment_length.size - 1, segment_length=segment_length,
        lumping=get('lumping'), end_point_max_speed=get('end_point_max_speed'),
        max_strain=get('max_strain'), winch=_winch_limits(name, length, get),
        winch_target=get('winch_target'), bodies=bodies,
        slack_damping=get('slack_damping'),
        failure=_failure(name, segment_length.size, get), **values)
    _check_reach(line, buoy)
    return _check_winch_target(line)


def _failure(name: str, segments: int, get) -> LineFailure:
    """Return how line ``name`` of ``segments`` segments parts (its ``failure.*`` keys)."""
    segment = get('failure.segment')
    if segment >= segments:
        raise ConfigError(line_parameter_name(name, 'failure.segment'),
                          f'segment {segment} is not on the line: it has {segments} '
                          f'segments, 0 (at the buoy) to {segments - 1}')
    return LineFailure(on_break=get('on_break'), time=get('failure.time'), segment=segment,
                       parted=get('parted'))


def _winch_limits(name: str, length: float, get) -> tuple:
    """Return (speed m/s, min m, max m) of line ``name``'s winch; -1 limits defaulted."""
    low, high = get('winch_min_length'), get('winch_max_length')
    low = 0.5 * length if low == -1.0 else low
    high = 2.0 * length if high == -1.0 else high
    if not 0.0 < low <= length:
        raise ConfigError(line_parameter_name(name, 'winch_min_length'),
                          f'must be > 0 and <= length {length:g} m (got {low:g})')
    if not high >= length:
        raise ConfigError(line_parameter_name(name, 'winch_max_length'),
                          f'must be >= length {length:g} m (got {high:g})')
    return (get('winch_speed'), low, high)


def _check_winch_target(line: LineConfig) -> LineConfig:
    """Return ``line`` with its winch target (-1: its length) checked against the limits."""
    target = line.winch_target
    if target == -1.0:
        return replace(line, winch_target=float(line.segment_length.sum()))
    _, low, high = line.winch
    if not low <= target <= high:
        raise ConfigError(line_parameter_name(line.name, 'winch_target'),
                          f'must be within the winch limits [{low:g}, {high:g}] m '
                          f'(got {target:g})')
    return line


def _check_reach(line: LineConfig, buoy: BuoyConfig) -> None:
    """Reject a line that cannot reach its end point from the initial buoy pose."""
    rotation_matrix = rotation.matrix_from_quaternion(buoy.orientation)
    attachment = buoy.position + rotation_matrix @ line.attachment
    chord = math.hypot(*(line.end_point - attachment))     # no overflow for huge values
    length = float(line.segment_length.sum())
    if chord > length * (1.0 + line.max_strain):
        raise ConfigError(line_parameter_name(line.name, 'length'),
                          f'line of {length:g} m cannot reach its end point {chord:g} m from '
                          f'the attachment (more than {line.max_strain:g} strain)')


def flat_names(params: Mapping[str, Any], line: str) -> List[str]:
    """
    Return the flat names of every parameter of ``line`` (for checks and declaration).

    Plain lines: ``line.<line>.<key>``; with sections, without the keys that sections
    take, and with ``line.<line>.section.<section>.<key>``; and the bodies' parameters.
    """
    sections = names(params, line_parameter_name(line, 'sections'))
    per_section = ('length', 'masses') + SECTION_KEYS
    result = [line_parameter_name(line, spec.name) for spec in LINE_PARAMETERS
              if not (sections and spec.name in per_section)]
    for section in sections:
        result += [section_parameter_name(line, section, spec.name)
                   for spec in SECTION_PARAMETERS]
    for body in names(params, line_parameter_name(line, 'bodies')):
        result += [body_parameter_name(line, body, spec.name) for spec in BODY_PARAMETERS]
    return result


def catalogue_values(params: Mapping[str, Any], line: str) -> Dict[str, Any]:
    """
    Return {flat name: value} of the properties of ``line`` that its catalogue type gives.

    For the line (plain) or each of its sections with a ``type``, the catalogue's value
    of each of :data:`CATALOGUE_KEYS` that ``params`` does not give (SI units): what the
    model uses for it, as a declared parameter shows it.  ``params`` must be valid.
    """
    sections = names(params, line_parameter_name(line, 'sections'))
    if sections:
        name_ofs = [lambda key, s=section: section_parameter_name(line, s, key)
                    for section in sections]
    else:
        name_ofs = [lambda key: line_parameter_name(line, key)]
    result = {}
    for name_of in name_ofs:
        known = _catalogue(params, name_of('type'), name_of('nominal_diameter'))
        result.update({name_of(key): value for key, value in known.items()
                       if name_of(key) not in params})
    return result
