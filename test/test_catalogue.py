"""
Line catalogue (model/catalogue.py): line properties from a type and a nominal diameter.

Checks: the catalogue's values against its sources' formulas, written out here, at two
nominal diameters of every type; the drag coefficients give the published drag force on
the model's areas; the errors for an unknown type and a diameter outside a type's range
name the value and the range or the types; physical sanity (the stiffness of fibre ropes
within MoorPy's published K_rs ranges, chain stiffness against a second published fit,
steel lines no stiffer than steel, the densities the volume-equivalent diameters imply,
chain heavier than any rope of its nominal diameter, breaking loads growing with d).

Every tolerance of a formula is round-off: the catalogue and the formulas here evaluate
the same published expressions in a few floating-point operations each (error a few
1e-16), so 1e-12 relative fails only on a different formula or constant.
"""
import math

import pytest

from buoy_mooring_ros.model import catalogue
from buoy_mooring_ros.model.catalogue import line_properties

pytestmark = pytest.mark.model

ROUND_OFF = 1e-12
"""Relative tolerance of a value against its formula (module docstring)."""

STEEL_DENSITY = 7850.0
"""kg/m^3: the steel density from which Orcina derives the chains' d_v (OrcaFlex help,
Chain: outer diameter) and MoorPy its chain d_v / d."""

STEEL_YOUNGS_MODULUS = 210e9
"""Pa: Young's modulus of structural steel (EN 1993-1-1); a chain or wire rope is less
stiff than its steel (links bend, wires are helical)."""

TWO_DIAMETERS = {
    'studless_chain': (0.050, 0.120),
    'studlink_chain': (0.050, 0.120),
    'wire_rope': (0.050, 0.127),
    'polyester': (0.080, 0.200),
    'nylon': (0.080, 0.200),
    'hmpe': (0.080, 0.200),
}
"""m: nominal diameters inside each type's range at which the formulas are checked."""


def approx(value):
    """Return ``value`` for a comparison to round-off (:data:`ROUND_OFF`)."""
    return pytest.approx(value, rel=ROUND_OFF, abs=0.0)


def published(line_type: str, d: float) -> dict:
    """
    Return the sources' values at nominal diameter ``d`` (m), in their own form.

    Keys: mass (kg/m), d_vol (m), EA (N), MBL (N), the drag coefficients with the area
    they refer to (normal on ``normal_area`` per length, axial on ``axial_area``), Ca
    and Ca_axial (on the displaced volume).
    """
    millimetres = 1000.0 * d
    if line_type in ('studless_chain', 'studlink_chain'):
        # Orcina, OrcaFlex help "Chain" (line type wizard), d in m: mass 19.9 d^2 /
        # 21.9 d^2 te/m, OD 1.80 d / 1.89 d, axial stiffness 0.854e8 d^2 / 1.01e8 d^2 kN,
        # normal drag 2.4 / 2.6 on diameter d, axial drag 1.15 / 1.4 on axial drag
        # diameter d / pi (area pi (d / pi) l = d l), added mass 1.0 normal, 0.5 axial.
        # MBL, grade R3 (DNV-OS-E302), d in mm: 0.0223 d^2 (44 - 0.08 d) kN.
        studless = line_type == 'studless_chain'
        return {
            'mass': (19.9 if studless else 21.9) * d**2 * 1000.0,
            'd_vol': (1.80 if studless else 1.89) * d,
            'EA': (0.854e8 if studless else 1.01e8) * d**2 * 1000.0,
            'MBL': 0.0223 * millimetres**2 * (44.0 - 0.08 * millimetres) * 1000.0,
            'Cd': 2.4 if studless else 2.6, 'normal_area': d,
            'Cd_axial': 1.15 if studless else 1.4, 'axial_area': math.pi * (d / math.pi),
            'Ca': 1.0, 'Ca_axial': 0.5,
        }
    if line_type == 'wire_rope':
        # MoorPy moorpy/library/MoorProps_default.yaml (commit 0046627), wire, d in m:
        # mass_d2 5293, dvol_dnom 1.18, MBL_d2 1022e6, EA_d2 97.1e9, Cd 1.021 on d_vol,
        # Cd_ax neglected; no added mass given: a cylinder's 1 and 0 (model eq. (8.14)).
        d_vol = 1.18 * d
        return {'mass': 5293.0 * d**2, 'd_vol': d_vol, 'EA': 97.1e9 * d**2,
                'MBL': 1022e6 * d**2, 'Cd': 1.021, 'normal_area': d_vol,
                'Cd_axial': 0.0, 'axial_area': math.pi * d_vol, 'Ca': 1.0, 'Ca_axial': 0.0}
    # MoorPy, the same file: mass_d2, density, MBL_d2, MBL_d3, EA_MBL, Cd on d_vol, Ca,
    # Ca_ax; d_vol / d = sqrt(mass_d2 / density * 4 / pi) (moorpy/helpers.py loadLineProps).
    mass_d2, density, mbl_d2, mbl_d3, ea_mbl, cd = {
        'polyester': (679.0, 1380.0, 308e6, 0.0, 14.0, 2.021),
        'nylon': (585.0, 1140.0, 207e6, 230e6, 5.0, 1.979),
        'hmpe': (496.0, 975.0, 580e6, 651e6, 56.0, 1.988),
    }[line_type]
    mbl = mbl_d2 * d**2 + mbl_d3 * d**3
    d_vol = math.sqrt(mass_d2 / density * 4.0 / math.pi) * d
    return {'mass': mass_d2 * d**2, 'd_vol': d_vol, 'EA': ea_mbl * mbl, 'MBL': mbl,
            'Cd': cd, 'normal_area': d_vol, 'Cd_axial': 0.0, 'axial_area': math.pi * d_vol,
            'Ca': 1.1, 'Ca_axial': 0.15}


CASES = [(line_type, d) for line_type, pair in TWO_DIAMETERS.items() for d in pair]


def test_the_types_and_their_ranges():
    """The six types, in order, each with a range inside which both test diameters lie."""
    assert catalogue.LINE_TYPES == ('studless_chain', 'studlink_chain', 'wire_rope',
                                    'polyester', 'nylon', 'hmpe')
    assert tuple(catalogue.NOMINAL_DIAMETER_RANGES) == catalogue.LINE_TYPES
    for line_type, (low, high) in catalogue.NOMINAL_DIAMETER_RANGES.items():
        assert 0.0 < low < high
        assert all(low <= d <= high for d in TWO_DIAMETERS[line_type])


@pytest.mark.parametrize('line_type, d', CASES)
def test_values_against_the_published_formulas(line_type, d):
    """Catalogue values against the catalogue's own formulas at two diameters."""
    properties = line_properties(line_type, d)
    source = published(line_type, d)
    assert properties.mass_per_length == approx(source['mass'])
    assert properties.diameter == approx(source['d_vol'])
    assert properties.axial_stiffness == approx(source['EA'])
    assert properties.youngs_modulus == approx(source['EA'] / (math.pi / 4.0
                                                               * source['d_vol']**2))
    assert properties.breaking_load == approx(source['MBL'])
    assert properties.added_mass_normal == approx(source['Ca'])
    assert properties.added_mass_tangential == approx(source['Ca_axial'])


@pytest.mark.parametrize('line_type, d', CASES)
def test_drag_is_the_published_force_on_the_models_areas(line_type, d):
    """
    C_DN d_v l and C_DT pi d_v l (model/drag.py) equal the published C times its area.

    So the model's drag force per length, 1/2 rho C A |v| v, is the published one.
    """
    properties = line_properties(line_type, d)
    source = published(line_type, d)
    assert properties.drag_normal * properties.diameter == approx(
        source['Cd'] * source['normal_area'])
    assert properties.drag_tangential * math.pi * properties.diameter == approx(
        source['Cd_axial'] * source['axial_area'])


def test_a_76_mm_studless_chain():
    """The numbers of docs/line_catalogue.md's example, rounded as printed there."""
    chain = line_properties('studless_chain', 0.076)
    assert round(chain.mass_per_length, 1) == 114.9
    assert round(chain.diameter, 4) == 0.1368
    assert round(chain.breaking_load / 1e3) == 4884
    assert round(chain.axial_stiffness / 1e6, 1) == 493.3
    assert round(chain.drag_normal, 4) == 1.3333
    assert round(chain.drag_tangential, 4) == 0.2034


def test_an_unknown_type_names_itself_and_the_types():
    """The reason names the unknown type and every known one."""
    with pytest.raises(ValueError) as error:
        line_properties('chain', 0.076)
    message = str(error.value)
    assert '"chain"' in message
    assert all(line_type in message for line_type in catalogue.LINE_TYPES)


@pytest.mark.parametrize('line_type', catalogue.LINE_TYPES)
def test_a_diameter_outside_the_range_names_it_and_the_range(line_type):
    """Below, above and NaN are refused with the value, the range and the type."""
    low, high = catalogue.NOMINAL_DIAMETER_RANGES[line_type]
    for d in (0.5 * low, 2.0 * high, math.nan):
        with pytest.raises(ValueError) as error:
            line_properties(line_type, d)
        message = str(error.value)
        assert f'[{low:g}, {high:g}] m' in message
        assert f'(got {d:g})' in message
        assert line_type in message
    line_properties(line_type, low)
    line_properties(line_type, high)


@pytest.mark.parametrize('line_type, low, high', [
    ('polyester', 13.0, 15.0), ('nylon', 1.0, 10.0), ('hmpe', 56.0, 56.0)])
def test_fibre_rope_stiffness_within_the_published_ratios(line_type, low, high):
    """EA / MBL within MoorPy's published quasi-static K_rs (library/readme.md)."""
    for d in TWO_DIAMETERS[line_type]:
        rope = line_properties(line_type, d)
        ratio = rope.axial_stiffness / rope.breaking_load
        assert low * (1.0 - ROUND_OFF) <= ratio <= high * (1.0 + ROUND_OFF)


def test_chain_stiffness_agrees_with_moorpys_dnv_fit():
    """
    Studless EA against MoorPy's DNV-OS-E301 fit, 85.6e9 d^2 - 3.93e7 d^3 N (R4).

    Two sources: Orcina's 0.854e8 d^2 kN differs from MoorPy's d^2 term by 0.23 %, its
    d^3 term is 7e-5 of the d^2 term at 0.162 m; 1 % bounds both with a margin.
    """
    low, high = catalogue.NOMINAL_DIAMETER_RANGES['studless_chain']
    for d in (low, 0.076, high):
        moorpy = 85.6e9 * d**2 - 3.93e7 * d**3
        assert line_properties('studless_chain', d).axial_stiffness == pytest.approx(
            moorpy, rel=0.01)


@pytest.mark.parametrize('line_type, steel_area', [
    ('studless_chain', 2.0), ('studlink_chain', 2.0), ('wire_rope', 1.0)])
def test_steel_lines_are_no_stiffer_than_steel(line_type, steel_area):
    """
    EA over the steel section is below steel's Young's modulus.

    A chain link's section is two bars, 2 pi d^2 / 4; a wire rope's steel is at most the
    disc pi d^2 / 4 of its nominal diameter.
    """
    for d in TWO_DIAMETERS[line_type]:
        line = line_properties(line_type, d)
        assert line.axial_stiffness / (steel_area * math.pi / 4.0 * d**2) \
            < STEEL_YOUNGS_MODULUS


@pytest.mark.parametrize('line_type, density, spread', [
    ('studless_chain', STEEL_DENSITY, 0.01), ('studlink_chain', STEEL_DENSITY, 0.01),
    ('wire_rope', 4875.5, 0.01)])
def test_steel_lines_displace_their_material(line_type, density, spread):
    """
    The mass per displaced volume is the density the sources derive d_v from.

    The ratios d_v / d are published to three figures (1.80, 1.89, 1.18): their rounding
    moves the density by up to 2 x 0.005 / 1.18 = 0.85 %, within 1 %.
    """
    for d in TWO_DIAMETERS[line_type]:
        line = line_properties(line_type, d)
        implied = line.mass_per_length / (math.pi / 4.0 * line.diameter**2)
        assert implied == pytest.approx(density, rel=spread)


@pytest.mark.parametrize('line_type, density', [
    ('polyester', 1380.0), ('nylon', 1140.0), ('hmpe', 975.0)])
def test_fibre_ropes_displace_their_fibre(line_type, density):
    """A fibre rope's d_v makes mass / displaced volume its fibre's density (MoorPy)."""
    for d in TWO_DIAMETERS[line_type]:
        rope = line_properties(line_type, d)
        assert rope.mass_per_length / (math.pi / 4.0 * rope.diameter**2) == approx(density)


def test_chain_is_bulky_and_heavy():
    """d_v / d > 1 for chain; chain is heavier than every rope of its nominal diameter."""
    ropes = ('wire_rope', 'polyester', 'nylon', 'hmpe')
    for chain_type in ('studless_chain', 'studlink_chain'):
        for d in (0.040, 0.076, 0.160):
            chain = line_properties(chain_type, d)
            assert chain.diameter / d > 1.0
            assert all(chain.mass_per_length > line_properties(rope, d).mass_per_length
                       for rope in ropes)


@pytest.mark.parametrize('line_type', catalogue.LINE_TYPES)
def test_breaking_load_grows_with_diameter(line_type):
    """Over each range (the R3 formula peaks at d = 367 mm, outside the chain's range)."""
    low, high = catalogue.NOMINAL_DIAMETER_RANGES[line_type]
    sizes = [low + (high - low) * k / 50 for k in range(51)]
    loads = [line_properties(line_type, d).breaking_load for d in sizes]
    assert all(a < b for a, b in zip(loads, loads[1:]))
