"""
The configuration: flat parameters to validated dataclasses (interface/parameters.py).

With the schema of interface/schema.py and the limits and validators of interface/limits.py.

Every bad value is rejected with ``<parameter>: <reason>`` naming the parameter; the
node and the offline command print exactly that line.
"""
import math
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import limits
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import schema

pytestmark = pytest.mark.simulation

CONFIG = Path(__file__).resolve().parents[1] / 'config'
FILES = sorted(CONFIG.glob('*.yaml'))


def params(name: str = 'paper_11_three_lines_in_waves') -> dict:
    """Return the flat parameters of config/<name>.yaml."""
    return parameter_files.load_parameter_file(CONFIG / f'{name}.yaml')


@pytest.mark.parametrize('path', FILES, ids=[p.stem for p in FILES])
def test_every_shipped_file_builds(path):
    """Each file of config/ builds a system: lines of masses + 1 segments, of their length."""
    flat = parameter_files.load_parameter_file(path)
    system = parameters.from_params(flat)
    for line in system.lines:
        assert line.segment_length.shape == (line.masses + 1,)
        sections = flat.get(f'line.{line.name}.sections', [])
        length = (sum(flat[f'line.{line.name}.section.{s}.length'] for s in sections)
                  if sections else flat[f'line.{line.name}.length'])
        assert math.isclose(line.segment_length.sum(), length)


@pytest.mark.parametrize('name, value, parameter, reason', [
    ('line.a1.length', -13.0, 'line.a1.length', 'must be > 0'),
    ('line.a1.length', float('nan'), 'line.a1.length', 'must be finite'),
    ('line.foo.length', 13.0, 'line.foo.length', 'unknown line "foo"'),
    ('waves.theory', 'cnoidal', 'waves.theory', 'unknown value "cnoidal"'),
    ('line.a1.end_point', [40.0, 0.0, 0.0], 'line.a1.length', 'cannot reach'),
    ('line.a1.diameter', [0.01, 0.01], 'line.a1.diameter', 'one per segment'),
    ('buoy.mass', 'heavy', 'buoy.mass', 'must be a number'),
    ('buoy.position', [0.0, 0.0, 30.0], 'buoy.position', 'still water level'),
    ('waves.components', [0.2, 0.0, 0.0, 0.0], 'waves.components[0]', 'period must be > 0'),
    ('waves.components', [0.2, 5.0, 0.0], 'waves.components', 'rows of 4'),
    ('buoy.mas', 1.0, 'buoy.mas', 'unknown parameter'),
    ('line.a1.masses', 2.5, 'line.a1.masses', 'must be an integer'),
])
def test_bad_values_name_the_parameter(name, value, parameter, reason):
    """A bad value raises ConfigError whose message starts with the parameter's name."""
    flat = params()
    flat[name] = value
    with pytest.raises(schema.ConfigError) as error:
        parameters.from_params(flat)
    assert error.value.parameter == parameter
    assert str(error.value).startswith(f'{parameter}: ')
    assert reason in str(error.value)


def test_missing_required_parameter():
    """A required parameter without a default is reported missing."""
    flat = params()
    del flat['water.depth']
    with pytest.raises(schema.ConfigError, match=r'^water\.depth: required parameter'):
        parameters.from_params(flat)


def test_sphere_defaults_and_per_segment_values():
    """
    Unset buoy properties default to a solid sphere; a list gives one value per segment.

    Sphere of radius R and mass M: V = 4/3 pi R^3, I = 2/5 M R^2, added mass rho V / 2,
    projected area pi R^2 (the §10.1/§10.2 buoys set only radius and mass).
    """
    flat = params('paper_10_1_catenary')
    flat['line.a1.masses'] = 2
    flat['line.a1.diameter'] = [0.035, 0.03, 0.025]
    system = parameters.from_params(flat)
    buoy = system.buoy
    assert buoy.volume == pytest.approx(4.0 / 3.0 * math.pi)
    np.testing.assert_allclose(buoy.inertia, 0.4 * buoy.mass)
    np.testing.assert_allclose(buoy.added_mass, 0.5 * 1025.0 * buoy.volume)
    np.testing.assert_allclose(buoy.drag_area, math.pi)
    np.testing.assert_allclose(system.lines[0].diameter, [0.035, 0.03, 0.025])
    np.testing.assert_allclose(system.lines[0].damping, 2000.0)


# ------------------------------------------------------------ physical limits
def with_waves(rows, theory='airy', depth=25.0) -> dict:
    """Return §11's flat parameters with sea state ``rows`` (flat list), ``depth`` m."""
    flat = params()
    flat.update({'waves.components': rows, 'waves.theory': theory, 'water.depth': depth})
    return flat


def refusal(flat: dict) -> schema.ConfigError:
    """Return the ConfigError that from_params raises for ``flat``."""
    with pytest.raises(schema.ConfigError) as error:
        parameters.from_params(flat)
    return error.value


def test_breaking_limit_is_miche_in_deep_water_and_mccowan_in_shallow_water():
    """
    H <= 0.142 L tanh(kh) (Miche 1944) and H <= 0.78 h (McCowan 1894).

    Deep water, T = 3 s in 25 m (kh = 11): L = g T^2 / (2 pi) = 14.05 m, so the limit is
    1.995 m (L / 7.04).  Shallow water, T = 60 s in 18 m (kh = 0.14): Miche's limit would
    be 0.89 h; McCowan's 0.78 h = 14.04 m applies.
    """
    deep = 0.142 * 9.81 * 3.0**2 / (2.0 * math.pi)
    parameters.from_params(with_waves([0.999 * deep, 3.0, 0.0, 0.0]))
    error = refusal(with_waves([1.001 * deep, 3.0, 0.0, 0.0]))
    assert error.parameter == 'waves.components[0]' and 'breaking limit 2 m' in error.reason
    parameters.from_params(with_waves([14.03, 60.0, 0.0, 0.0], depth=18.0))
    error = refusal(with_waves([14.05, 60.0, 0.0, 0.0], depth=18.0))
    assert 'breaking limit 14 m' in error.reason, error.reason


def test_stokes_second_order_within_its_ursell_number_only_for_a_single_wave():
    """Ur = H L^2 / h^3 <= 8 pi^2 / 3: checked for one stokes2 wave, not for airy or a sea."""
    wave = [3.0, 25.0, 0.0, 0.0]            # 25 m deep: L = 385 m, Ur = 28 (no breaking)
    error = refusal(with_waves(wave, 'stokes2'))
    assert error.parameter == 'waves.components[0]' and 'Ursell number' in error.reason
    parameters.from_params(with_waves(wave, 'airy'))
    parameters.from_params(with_waves(wave + [0.1, 6.0, 0.0, 0.0], 'stokes2'))
    parameters.from_params(with_waves([2.5, 25.0, 0.0, 0.0], 'stokes2'))     # Ur = 23


@pytest.mark.parametrize('period, accepted', [
    (0.99, False), (1.0, True), (300.0, True), (300.5, False), (1e9, False)])
def test_wave_periods_within_what_a_sea_has(period, accepted):
    flat = with_waves([0.01, period, 0.0, 0.0])
    if accepted:
        parameters.from_params(flat)
    else:
        assert 'outside 1-300 s' in refusal(flat).reason


def test_the_waves_topic_checks_rows_alone_or_with_the_depth():
    """wave_table without a depth (the topic's call) checks rows and periods only."""
    rows = limits.wave_table('waves', [50.0, 10.0, 0.0, 0.0])
    assert rows.shape == (1, 4)
    with pytest.raises(schema.ConfigError, match=r'^waves\[0\]: height 50 m is beyond'):
        limits.wave_table('waves', [50.0, 10.0, 0.0, 0.0], depth=25.0, gravity=9.81)


@pytest.mark.parametrize('z, parameter', [
    (0.0, None), (25.0, None), (25.01, 'line.a1.end_point'), (-0.01, 'line.a1.end_point')])
def test_end_points_in_the_water_column(z, parameter):
    flat = params()
    flat['water.depth'] = 25.0
    flat['line.a1.end_point'] = [12.0, 0.0, z]
    flat['buoy.position'] = [0.0, 0.0, 16.0]
    if parameter is None:
        parameters.from_params(flat)
    else:
        assert refusal(flat).parameter == parameter


@pytest.mark.parametrize('density, accepted', [
    (4.9, False), (5.0, True), (20000.0, True), (20001.0, False)])
def test_buoy_mass_within_the_densities_of_buoys(density, accepted):
    flat = params()
    volume = 4.0 / 3.0 * math.pi * flat['buoy.radius'] ** 3
    flat['buoy.mass'] = density * volume * (1.0 + 1e-9 if density < 10 else 1.0 - 1e-9)
    if accepted:
        parameters.from_params(flat)
    else:
        error = refusal(flat)
        assert error.parameter == 'buoy.mass' and 'average density' in error.reason


def test_external_load_within_what_the_moorings_hold():
    """
    |F^0| <= sum E A max_strain + |rho V - M| g + rho C_D A_B U^2 / 2; |T^0| <= that R.

    §11: three lines of E A = 6.369e8 Pa x pi (0.0099975 m)^2 / 4 = 49 997 N, strain 1,
    and a sphere of 0.75 m and 1611 kg (net buoyancy 1968 N) of C_D 0.2 on its projected
    area pi R^2, in the fastest current admitted, U = 12 m/s (26.1 kN); R = max(R_B, |p|),
    the attachments at G.
    """
    flat = params()
    ea = 6.369e8 * math.pi * 0.0099975**2 / 4.0
    buoyancy = abs(1025.0 * 4.0 / 3.0 * math.pi * 0.75**3 - 1611.0) * 9.81
    drag = 0.5 * 1025.0 * 0.2 * math.pi * 0.75**2 * 12.0**2
    force = 3.0 * ea + buoyancy + drag
    system = parameters.from_params(flat)
    largest = limits.load_limits(system.water, system.buoy, system.lines)
    assert largest.force == pytest.approx(force, rel=1e-12)
    assert largest.torque == pytest.approx(0.75 * force, rel=1e-12)
    for name, limit in (('external.force', force), ('external.torque', 0.75 * force)):
        within, beyond = dict(flat), dict(flat)
        within[name] = [0.0, 0.6 * limit, 0.8 * limit * 0.999]
        beyond[name] = [0.0, 0.6 * limit, 0.8 * limit * 1.001]
        parameters.from_params(within)
        assert refusal(beyond).parameter == name


@pytest.mark.parametrize('drag_model, coefficient', [('axes', 0.5), ('isotropic', 0.2)])
def test_external_load_limit_takes_the_drag_along_the_axis_of_most_drag(drag_model,
                                                                        coefficient):
    """
    §11's buoy with C_D (0.2, 0.5, 0.3) on pi R^2: the largest drag is along b_2 (0.5).

    With the isotropic drag model the drag is C_D^(1) A_B^(1) |V| V in every direction
    (0.2).  The limit of :func:`test_external_load_within_what_the_moorings_hold` with
    that coefficient, to 1e-12.
    """
    flat = params()
    flat['buoy.drag_coefficient'] = [0.2, 0.5, 0.3]
    flat['buoy.drag_model'] = drag_model
    ea = 6.369e8 * math.pi * 0.0099975**2 / 4.0
    buoyancy = abs(1025.0 * 4.0 / 3.0 * math.pi * 0.75**3 - 1611.0) * 9.81
    drag = 0.5 * 1025.0 * coefficient * math.pi * 0.75**2 * 12.0**2
    system = parameters.from_params(flat)
    largest = limits.load_limits(system.water, system.buoy, system.lines)
    assert largest.force == pytest.approx(3.0 * ea + buoyancy + drag, rel=1e-12)


def test_current_speed_at_most_any_at_sea():
    flat = params()
    flat['current'] = [0.0, 12.0, 0.0]
    parameters.from_params(flat)
    flat['current'] = [9.0, 8.0, 0.0]        # 12.04 m/s
    assert refusal(flat).parameter == 'current'


def test_number_of_lines_and_masses_within_what_starts_in_seconds():
    flat = params()
    flat['line.a2.masses'] = schema.MAX_MASSES
    parameters.from_params(flat)
    flat['line.a2.masses'] = schema.MAX_MASSES + 1
    assert refusal(flat).parameter == 'line.a2.masses'
    names = [f'l{i}' for i in range(limits.MAX_LINES + 1)]
    many = {'lines': names, 'water.depth': 25.0, 'buoy.radius': 0.75, 'buoy.mass': 1611.0,
            'buoy.position': [0.0, 0.0, 16.0]}
    for i, name in enumerate(names):
        many.update({f'line.{name}.{key}': value for key, value in (
            ('end_point', [12.0 * math.cos(i), 12.0 * math.sin(i), 0.0]), ('length', 20.0),
            ('diameter', 0.01), ('youngs_modulus', 6e8), ('mass_per_length', 0.09))})
    error = refusal(many)
    assert error.parameter == 'lines' and 'at most 16 lines' in error.reason
    del many['line.l16.end_point'], many['line.l16.length'], many['line.l16.diameter']
    del many['line.l16.youngs_modulus'], many['line.l16.mass_per_length']
    many['lines'] = names[:-1]
    assert len(parameters.from_params(many).lines) == limits.MAX_LINES


def test_limits_are_stated_in_the_parameter_descriptions():
    specs = {spec.name: spec for spec in schema.GLOBAL_PARAMETERS + schema.LINE_PARAMETERS}
    assert specs['masses'].maximum == schema.MAX_MASSES
    assert specs['water.depth'].maximum == schema.MAX_DEPTH
    assert specs['water.gravity'].maximum == schema.MAX_GRAVITY
    stated = {
        'masses': [f'{schema.MAX_MASSES}'],
        'lines': [f'{limits.MAX_LINES}', f'{limits.MAX_LINE_NAME}'],
        'current': [f'{limits.MAX_CURRENT:g} m/s'],
        'waves.components': ['1-300 s', 'Miche', 'McCowan', '0.142', '0.78', 'Ursell'],
        'buoy.mass': ['5-20 000 kg/m^3'], 'external.force': ['max_strain'],
        'end_point': ['0 <= z <= water.depth'],
        'buoy.position': ['z > 0', 'below the still water level']}
    for name, words in stated.items():
        for word in words:
            assert word in specs[name].description, f'{name}: "{word}" not in the description'
    assert limits.WAVE_PERIOD_RANGE == (1.0, 300.0)
    assert limits.BUOY_DENSITY_RANGE == (5.0, 20000.0)


# ---------------------------------------------------------------- line names
NAMES = ['a1', 'A_1', '_a', 'a__b', 'mooring_line_3', 'a 1', '1a', 'a-1', 'a.1', 'a/1',
         'ä', '~a', '{a}', '', 'a' * 64, 'a' * 65]


@pytest.mark.parametrize('name', NAMES)
def test_line_names_are_ros_topic_name_tokens(name):
    """
    The rule is rcl's for a name token, and no stricter than it where it need not be.

    Every name that config accepts is a valid topic lines/<name>/end_point for rclpy's
    own validator (when rclpy is importable); config also refuses '/', '{}' and '~',
    which rclpy reads as namespaces and substitutions, and '.', which separates
    parameter names.
    """
    accepted = bool(limits.LINE_NAME.fullmatch(name)) and len(name) <= limits.MAX_LINE_NAME
    flat = {key.replace('line.a1.', f'line.{name}.'): value for key, value in params().items()}
    flat['lines'] = [name, 'a2', 'a3']
    if accepted:
        assert parameters.from_params(flat).lines[0].name == name
    else:
        with pytest.raises(schema.ConfigError, match='^lines: '):
            parameters.from_params(flat)
    try:
        from rclpy.validate_topic_name import validate_topic_name
    except ImportError:
        return
    if accepted:
        assert validate_topic_name(f'lines/{name}/end_point')
