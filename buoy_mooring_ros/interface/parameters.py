"""
Flat parameters to the validated system (:func:`from_params`) and the front ends' settings.

``from_params`` takes the flat dictionary of a parameter file (read by
:mod:`buoy_mooring_ros.interface.parameter_files`), of ``--set`` overrides or of the node's
parameters after a run-time update, checks every value against the schema
(:mod:`buoy_mooring_ros.interface.schema`) and the physical limits
(:mod:`buoy_mooring_ros.interface.limits`), fills in the documented defaults (a solid sphere
for the buoy's unset properties) and returns the frozen
:class:`~buoy_mooring_ros.model.system.SystemConfig`.  A bad value raises
:class:`~buoy_mooring_ros.interface.schema.ConfigError` ``"<parameter>: <reason>"``, the
one line that both front ends print.  A line's parameters become its ``LineConfig`` in
:mod:`buoy_mooring_ros.interface.line_parameters`.
"""

from dataclasses import replace
import math
from typing import Any, Mapping, Optional, Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from buoy_mooring_ros.interface import line_parameters
from buoy_mooring_ros.interface.limits import _check_wave_height as check_wave_height
from buoy_mooring_ros.interface.limits import (
    BUOY_DENSITY_RANGE, check_buoy_position, check_current, check_external_load, check_seabed,
    check_vector, line_names, load_limits, wave_table)
from buoy_mooring_ros.interface.line_parameters import flat_names
from buoy_mooring_ros.interface.schema import (
    check_value, ConfigError, format_values, GLOBAL_PARAMETERS, line_parameter_name,
    LINE_PARAMETERS, ParameterSpec)
from buoy_mooring_ros.model import hydrostatics
from buoy_mooring_ros.model import layout
from buoy_mooring_ros.model import rosenbrock
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model import spectrum as spectra
from buoy_mooring_ros.model.events import EventThresholds
from buoy_mooring_ros.model.system import (
    BuoyConfig, ExternalLoadConfig, IntegratorConfig, MotionTable, PrescribedConfig,
    SeabedFrictionConfig, SystemConfig, WaterConfig, WavesConfig)

_GLOBAL = {spec.name: spec for spec in GLOBAL_PARAMETERS}
FRONT_END_PARAMETERS = ('real_time_factor', 'publish_rate', 'publish_clock', 'publish_tf',
                        'publish_tf_static', 'world_frame', 'buoy_frame')
"""Settings of the front ends (pacing, outputs, frame ids): checked here with the rest,
read by them with :func:`parameter`, not part of the SystemConfig."""
_LINE = {spec.name: spec for spec in LINE_PARAMETERS}


def _get(params: Mapping[str, Any], spec: ParameterSpec, name: str, segments: int = 0):
    value = params.get(name, spec.default)
    if value is None:
        raise ConfigError(name, 'required parameter is missing')
    return check_value(spec, name, value, segments)


def parameter(params: Mapping[str, Any], name: str):
    """
    Return the checked value of global parameter ``name`` in ``params``, or its default.

    For the front ends' own settings (``publish_rate``, the frame ids, ...), which are
    checked by :func:`from_params` with the rest but are not part of the system.
    """
    return _get(params, _GLOBAL[name], name)


def _check_names(params: Mapping[str, Any], lines: Sequence[str]) -> None:
    known = set(_GLOBAL)
    for line in lines:
        known.update(flat_names(params, line))
    for name in params:
        if name in known:
            continue
        parts = name.split('.')
        if parts[0] == 'line' and len(parts) >= 3 and parts[1] not in lines:
            raise ConfigError(name, f'unknown line "{parts[1]}" (lines: '
                                    f'{", ".join(lines)})')
        if parts[0] == 'line' and len(parts) == 5 and parts[2] in ('section', 'body'):
            group = 'sections' if parts[2] == 'section' else 'bodies'
            listed = params.get(line_parameter_name(parts[1], group)) or []
            if parts[3] not in listed:
                raise ConfigError(name, f'unknown {parts[2]} "{parts[3]}" of line '
                                        f'{parts[1]} (line.{parts[1]}.{group}: '
                                        f'{", ".join(listed) or "none"})')
            if parts[2] == 'section' and line_parameter_name(parts[1], parts[4]) in known:
                raise ConfigError(name, 'a key of the line, not of its sections: set '
                                        f'{line_parameter_name(parts[1], parts[4])}')
        if (parts[0] == 'line' and len(parts) == 3 and parts[2] in _LINE
                and params.get(line_parameter_name(parts[1], 'sections'))):
            raise ConfigError(name, f'given per section (line.{parts[1]}.sections is set)')
        raise ConfigError(name, 'unknown parameter')


def _buoy(params: Mapping[str, Any], water: WaterConfig, prescribed: bool) -> BuoyConfig:
    value = {spec.name[5:]: _get(params, spec, spec.name)
             for spec in GLOBAL_PARAMETERS if spec.name.startswith('buoy.')}
    radius, shape, height = value['radius'], value['shape'], value['height']
    if radius > 0.5 * water.depth:
        raise ConfigError('buoy.radius', f'{radius:g} m does not fit in {water.depth:g} m of '
                                         f'water (at most half the depth)')
    cylinder = shape == 'cylinder'
    if cylinder and height <= 0.0:
        raise ConfigError('buoy.height', f'a cylinder needs a height > 0 (got {height:g})')
    if not cylinder and height != -1.0:
        raise ConfigError('buoy.height', f'is for a cylinder; buoy.shape is {shape} '
                                         f'(got {height:g}, leave it -1)')
    if height > water.depth:
        raise ConfigError('buoy.height', f'{height:g} m does not fit in {water.depth:g} m of '
                                         f'water')
    height = max(height, 0.0)
    geometric = math.pi * radius**2 * height if cylinder else 4.0 / 3.0 * math.pi * radius**3
    volume = value['volume'] if value['volume'] != -1.0 else geometric
    if volume <= 0.0 or not math.isfinite(volume):
        raise ConfigError('buoy.volume', f'must be > 0 or -1 (got {volume:g})')
    density = value['mass'] / volume
    low, high = BUOY_DENSITY_RANGE
    if not low <= density <= high:
        raise ConfigError('buoy.mass', f'average density M_0 / V_0 = {density:.3g} kg/m^3 '
                                       f'(V_0 = {volume:.3g} m^3) is outside {low:g}-{high:g} '
                                       f'kg/m^3, the densities of buoys')

    def defaulted(key: str, default) -> np.ndarray:
        array = value[key]
        if np.any((array < 0.0) & (array != -1.0)):
            raise ConfigError(f'buoy.{key}', f'must be >= 0 or -1 (got {format_values(array)})')
        return np.where(array == -1.0, default, array)

    mass, rho = value['mass'], water.density
    if cylinder:
        across = mass * (3.0 * radius**2 + height**2) / 12.0
        solid = [across, across, 0.5 * mass * radius**2]
        added = [rho * math.pi * radius**2 * height] * 2 + [8.0 / 3.0 * rho * radius**3]
        areas = [2.0 * radius * height] * 2 + [math.pi * radius**2]
        surface_default = 2.0 * math.pi * radius * (radius + height)
    else:
        solid, added = 0.4 * mass * radius**2, 0.5 * rho * volume
        areas, surface_default = math.pi * radius**2, 4.0 * math.pi * radius**2
    inertia = defaulted('inertia', solid)
    if np.any(inertia <= 0.0):
        raise ConfigError('buoy.inertia', f'must be > 0 (got {format_values(inertia)})')
    orientation = value['orientation']
    norm = np.linalg.norm(orientation)
    if not 0.9 < norm < 1.1:
        raise ConfigError('buoy.orientation', f'must be a unit quaternion [x, y, z, w] '
                                              f'(norm {norm:g})')
    surface = value['surface_area']
    if surface != -1.0 and surface < 0.0:
        raise ConfigError('buoy.surface_area', f'must be >= 0 or -1 (got {surface:g})')
    buoy = BuoyConfig(
        mass=mass, volume=volume, radius=radius, inertia=inertia,
        added_mass=defaulted('added_mass', added),
        drag_coefficient=defaulted('drag_coefficient', 0.5),
        drag_area=defaulted('drag_area', areas),
        surface_area=surface if surface != -1.0 else surface_default,
        rotational_drag_coefficient=value['rotational_drag_coefficient'],
        drag_model=value['drag_model'], position=value['position'],
        orientation=orientation / norm, shape=shape, height=height,
        shape_offset=check_vector('buoy.shape_offset', value['shape_offset']))
    check_buoy_position('buoy.position', buoy.position, water.depth, prescribed,
                        _lowest_point(buoy))
    return buoy


def _lowest_point(buoy: BuoyConfig) -> float:
    """Return how far (m) the lowest point of ``buoy``'s shape lies below G, at its pose."""
    x, y, z, w = buoy.orientation
    c = Rotation.from_quat([x, y, z, w]).as_matrix()
    half = hydrostatics.half_extent(hydrostatics.SHAPES[buoy.shape], buoy.radius,
                                    0.5 * buoy.height, abs(float(c[2, 2])))
    return half - float(c[2] @ buoy.shape_offset)


def _spectrum(get, water: WaterConfig) -> spectra.Spectrum:
    """Return the ``waves.spectrum.*`` parameters, Hs checked against breaking at Tp."""
    value = spectra.Spectrum(*(get(f'waves.spectrum.{key}') for key in (
        'type', 'hs', 'tp', 'gamma', 'direction', 'spreading', 'components', 'seed')))
    if value.active:
        check_wave_height('waves.spectrum.hs', value.hs, value.tp, water.depth,
                          water.gravity, False)
    return value


def _prescribed(get, table: Optional[MotionTable]) -> PrescribedConfig:
    """
    Return the host-driven buoy's parameters, with ``table`` the motion file's samples.

    Raises ValueError when ``table`` is not given with a ``buoy.prescribed.file`` or given
    without one: the model reads no files, the simulation layer reads it
    (``motion_files.system_from_params``).
    """
    file = get('buoy.prescribed.file')
    if bool(file) != (table is not None):
        raise ValueError(f'buoy.prescribed.file {file!r} without its motion table, or a table '
                         f'without the file: motion_files.system_from_params reads it')
    amplitude = np.asarray(get('buoy.prescribed.amplitude'), float)
    if file and np.any(amplitude != 0.0):
        raise ConfigError('buoy.prescribed.file', 'and buoy.prescribed.amplitude both give the '
                                                  'prescribed motion: set one of them')
    return PrescribedConfig(get('buoy.motion'), get('buoy.prescribed.max_speed'),
                            get('buoy.prescribed.max_rate'), get('buoy.prescribed.timeout'),
                            amplitude, get('buoy.prescribed.period'), file, table)


def _start_on_file(buoy: BuoyConfig, prescribed: PrescribedConfig,
                   water: WaterConfig) -> BuoyConfig:
    """
    Return ``buoy`` with the first pose of the motion file when it starts prescribed.

    A buoy that starts on the motion of ``buoy.prescribed.file`` starts where it does,
    not at ``buoy.position`` and ``buoy.orientation``: no transient at the start.
    """
    table = prescribed.table
    if table is None or prescribed.motion != 'prescribed':
        return buoy
    try:
        position = check_buoy_position('buoy.prescribed.file', table.positions[0],
                                       water.depth, prescribed=True)
    except ConfigError as error:
        raise ConfigError('buoy.prescribed.file', f'{prescribed.file}: the first sample: '
                                                  f'{error.reason}') from None
    c = Rotation.from_euler('xyz', table.angles[0]).as_matrix()    # C = Rz Ry Rx
    return replace(buoy, position=position, orientation=rotation.quaternion_from_matrix(c))


def from_params(params: Mapping[str, Any], motion: Optional[MotionTable] = None
                ) -> SystemConfig:
    """
    Build and validate the system from a flat parameter dictionary.

    ``params`` maps dotted parameter names (see :data:`GLOBAL_PARAMETERS` and
    :data:`LINE_PARAMETERS`) to values; missing optional parameters take their
    defaults.  ``motion``: the samples of ``buoy.prescribed.file``, read above the model
    (given exactly when that parameter is not ''; ``motion_files.system_from_params``).
    Raises :class:`ConfigError` naming the first bad parameter.
    """
    lines = line_names('lines', _get(params, _GLOBAL['lines'], 'lines'))
    _check_names(params, lines)

    def get(name: str):
        return _get(params, _GLOBAL[name], name)

    water = WaterConfig(get('water.density'), get('water.depth'), get('water.gravity'))
    prescribed = _prescribed(get, motion)
    buoy = _start_on_file(_buoy(params, water, prescribed.motion == 'prescribed'),
                          prescribed, water)
    displaced = water.density * buoy.volume
    if not lines and prescribed.motion == 'free' and buoy.mass > displaced:
        raise ConfigError('buoy.mass', f'{buoy.mass:.6g} kg is more than the {displaced:.6g} '
                                       f'kg of water the buoy displaces fully submerged: '
                                       f'without lines it would sink')
    theory = get('waves.theory')
    sea_spectrum = _spectrum(get, water)
    waves = WavesConfig(theory, wave_table('waves.components', get('waves.components'),
                                           water.depth, water.gravity, theory),
                        get('waves.ramp_time'), sea_spectrum,
                        spectra.components(sea_spectrum))
    line_configs = tuple(line_parameters.line_config(params, name, buoy, water)
                         for name in lines)
    check_seabed(get('seabed.stiffness'), water.depth, line_configs,
                 [layout.mass_weights(line, water.density, water.gravity)[0]
                  for line in line_configs])
    current = check_current('current', get('current'))
    force, torque = check_external_load(get('external.force'), get('external.torque'),
                                        load_limits(water, buoy, line_configs))
    method = get('integrator.method')
    if method in rosenbrock.METHODS and method not in rosenbrock.L_STABLE and (
            get('seabed.friction.transverse') > 0.0 or get('seabed.friction.axial') > 0.0):
        raise ConfigError('integrator.method', f'{method} is not '
                          'L-stable and cannot step the stick regime of seabed friction '
                          '(seabed.friction.transverse or axial > 0): use auto (ROS34PW2)')
    for name in FRONT_END_PARAMETERS:
        get(name)
    for name in ('world_frame', 'buoy_frame'):
        if not get(name):
            raise ConfigError(name, 'must not be empty')
    return SystemConfig(
        water=water, seabed_stiffness=get('seabed.stiffness'), buoy=buoy,
        lines=line_configs, waves=waves, current=current,
        external=ExternalLoadConfig(force, torque, get('external.frame')),
        integrator=IntegratorConfig(get('integrator.method'), get('integrator.rtol'),
                                    get('integrator.atol'), get('integrator.max_step'),
                                    get('integrator.min_step'),
                                    get('integrator.realtime_budget')),
        initial_state=get('initial_state'),
        orientation_coordinates=get('orientation_coordinates'), params=dict(params),
        events=EventThresholds(get('events.slack_tension'), get('events.snap_tension'),
                               get('events.snap_window')),
        seabed_friction=SeabedFrictionConfig(*(get(f'seabed.friction.{key}') for key in (
            'transverse', 'axial', 'damping', 'static_scale', 'in_equilibrium'))),
        seabed_damping=get('seabed.damping'),
        prescribed=prescribed)
