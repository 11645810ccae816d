"""
Irvine's elastic catenary (buoy_mooring_ros.model.catenary) against the paper and itself.

The paper's numbers (§10.1 tension table, §10.2 H = 685.15 N) pin down the submerged
weight per length it used; the rest checks the invariants: the profile solves the cable
equations, the solvers invert (10.3)-(10.4), EA -> inf is the classical catenary, and
node_positions spans its two ends.
"""
import math

import numpy as np
import pytest

from buoy_mooring_ros.model import catenary

pytestmark = pytest.mark.model

G = 9.81                                   # gravity (m/s^2) that reproduces the paper
SEA_WATER = 1025.0                         # rho_f (kg/m^3) that reproduces the paper
LINE_DIAMETER = 0.035                      # d_0 (m), §10.1 and §10.2
LINE_AREA = math.pi * LINE_DIAMETER ** 2 / 4.0
LINE_LENGTH = 13.0                         # L_0 (m)
LINE_MASS = 50.0                           # mass per unit length (kg/m), in air
SPHERE_VOLUME = 4.0 / 3.0 * math.pi        # V_0 (m^3) of the 1 m radius sphere
# §10.1, analytic column, segment 11 (at the anchor) first, segment 1 (at the buoy) last (N).
TABLE_10_1 = [3428.2, 3975.2, 4527.4, 5083.2, 5641.4, 6201.5, 6762.9, 7325.4, 7888.7,
              8452.7, 9017.2]
H_10_2 = 685.15                            # §10.2 (N)


def table_10_1_tensions(fluid_density, w, gravity=G):
    """Return (10.5) at the 11 segment centres of §10.1, anchor first (N)."""
    n_segments = 11
    # Segment k (from the buoy) spans s in [L0 - k L0/11, L0 - (k-1) L0/11], so the centres,
    # segment 11 (at the anchor) first, are at s = (j + 1/2) L0/11, j = 0..10.
    centres = (np.arange(n_segments) + 0.5) * LINE_LENGTH / n_segments
    net_buoyancy = abs((800.0 - fluid_density) * SPHERE_VOLUME * gravity)   # (10.7)
    return catenary.tension(centres, 1000.0, net_buoyancy, LINE_LENGTH, w)


def horizontal_force_10_2(fluid_density, w, gravity=G):
    """Return H (N) solving (10.3) with the data of §10.2."""
    vertical = abs((500.0 - fluid_density) * SPHERE_VOLUME * gravity) / 3.0
    return catenary.solve_horizontal_force(12.0, vertical, LINE_LENGTH, 1e6 * LINE_AREA, w)


def test_table_10_1_is_reproduced_by_the_buoyant_line_in_sea_water():
    """
    The §10.1 analytic tensions come from w = (50 kg/m - ρ_f π d²/4) g, ρ_f = 1025.

    That is w = 480.83 N/m (the line's weight in air less the buoyancy of its own
    volume) and V = |(ρ_0 - ρ_f) V_0 g| = 9245.71 N with M_0 = ρ_0 V_0 (docs/model.md,
    "Printed errors").
    Computed: 3428.19, 3975.18, 4527.41, 5083.18, 5641.43, 6201.50, 6762.93, 7325.41,
    7888.72, 8452.70, 9017.20 N against the printed 3428.2 ... 9017.2 N: all within
    0.030 N. Tolerance 0.05 N: the table prints 0.1 N, so a value that rounds to the
    printed one is at most half a unit away.
    """
    w = catenary.submerged_weight_per_length(LINE_MASS, LINE_DIAMETER, SEA_WATER, G)
    np.testing.assert_allclose(table_10_1_tensions(SEA_WATER, w), TABLE_10_1, rtol=0, atol=0.05)


def test_horizontal_force_10_2_is_reproduced_by_the_same_line():
    """
    §10.2's H = 685.15 N comes from the same w = 480.83 N/m and ρ_f = 1025 kg/m^3.

    With V = |(ρ_0 - ρ_f) V_0 g| / 3 = 7191.11 N (ρ_0 = 500), E = 1e6 Pa, a = 12 m:
    computed H = 685.1518 N. Tolerance 0.005 N: half the printed 0.01 N.
    """
    w = catenary.submerged_weight_per_length(LINE_MASS, LINE_DIAMETER, SEA_WATER, G)
    assert horizontal_force_10_2(SEA_WATER, w) == pytest.approx(H_10_2, abs=0.005)


@pytest.mark.parametrize('fluid_density, buoyant_line, gravity', [
    (1000.0, True, G),          # fresh water: table off by 1020 N, H = 661.68 N
    (SEA_WATER, False, G),      # 50 kg/m taken as submerged: 115 N, H = 679.12 N
    (1000.0, False, G),         # both: 1088 N, H = 653.91 N
    (SEA_WATER, True, 9.80665),  # standard gravity: 3.0 N, H = 685.10 N
])
def test_other_readings_of_the_line_weight_miss_the_paper(fluid_density, buoyant_line, gravity):
    """Every other reading of ρ_f, w or g misses the table by > 10 and H by > 4 printed units."""
    if buoyant_line:
        w = catenary.submerged_weight_per_length(LINE_MASS, LINE_DIAMETER, fluid_density, gravity)
    else:
        w = LINE_MASS * gravity
    table_miss = np.max(np.abs(table_10_1_tensions(fluid_density, w, gravity) - TABLE_10_1))
    h_miss = abs(horizontal_force_10_2(fluid_density, w, gravity) - H_10_2)
    assert table_miss > 1.0 and h_miss > 0.04, (table_miss, h_miss)


# (H / (w L0), V / (w L0), EA / (w L0)): slack, taut, stiff, soft, top below the anchor.
FORCE_CASES = [
    (0.15, 0.7, 1e3),       # slack, dips below the anchor (V < w L0)
    (1e-3, 0.5, 1e2),       # almost vertical and folded: a << L0
    (0.3, 1.6, 1e3),        # all in tension, nearly taut
    (5.0, 8.0, 30.0),       # taut: the chord is longer than L0
    (2.0, -0.4, 1e3),       # top below the anchor
    (1e3, 500.0, 1e8),      # very taut and very stiff
    (0.5, 0.5, 0.1),        # very soft: stretches tenfold under its own weight
]


def printed_span(H, V, L0, EA, w):
    """Return (a, b) of eqs. (10.3)-(10.4) exactly as the paper prints them (m)."""
    a = H * L0 / EA + H / w * (math.asinh(V / H) - math.asinh((V - w * L0) / H))
    b = (L0 / EA * (V - 0.5 * w * L0)
         + H / w * (math.sqrt(1 + (V / H) ** 2) - math.sqrt(1 + ((V - w * L0) / H) ** 2)))
    return a, b


@pytest.mark.parametrize('h, v, stiffness', FORCE_CASES)
def test_span_equals_the_printed_equations(h, v, stiffness):
    """
    span() evaluates (10.3)-(10.4); it rearranges them to avoid cancellation.

    Tolerance 1e-12 L0: the printed form loses about eps * H/w to rounding (3e-13 L0 in
    the very taut case, H = 1e3 w L0), the rearranged one does not.
    """
    L0, w = LINE_LENGTH, 480.0
    args = (h * w * L0, v * w * L0, L0, stiffness * w * L0, w)
    np.testing.assert_allclose(catenary.span(*args), printed_span(*args), rtol=0,
                               atol=1e-12 * L0)


@pytest.mark.parametrize('h, v, stiffness', FORCE_CASES)
def test_profile_runs_from_the_anchor_to_the_span(h, v, stiffness):
    """profile() is (0, 0) at s = 0 and (a, b) of span() at s = L0 (to rounding)."""
    L0, w = LINE_LENGTH, 480.0
    H, V, EA = h * w * L0, v * w * L0, stiffness * w * L0
    x, z = catenary.profile(np.array([0.0, L0]), H, V, L0, EA, w)
    a, b = catenary.span(H, V, L0, EA, w)
    assert (x[0], z[0]) == (0.0, 0.0)
    np.testing.assert_allclose([x[1], z[1]], [a, b], rtol=1e-14, atol=1e-14 * L0)


@pytest.mark.parametrize('h, v, stiffness', FORCE_CASES)
def test_profile_stretches_along_the_tension(h, v, stiffness):
    """
    d(x, z)/ds = (1 + T/EA) (H, u) / T, u = V - w L0 + w s: Hooke's law along the force.

    Central differences with step 1e-6 L0: the truncation error (step^2/6) |x'''|, with
    |x'''| <= (1 + T/EA) (w/H)^2 <= 1e6 / L0^2 (at the fold of the almost vertical case,
    H = 1e-3 w L0, sampled at s = L0/2), is below 2e-7 (1 + T/EA); the rounding error
    eps L0 / step is 2e-10. Tolerance 1e-6 (1 + T/EA).
    """
    L0, w = LINE_LENGTH, 480.0
    H, V, EA = h * w * L0, v * w * L0, stiffness * w * L0
    step = 1e-6 * L0
    s = np.linspace(0.05, 0.95, 19) * L0
    x_plus, z_plus = catenary.profile(s + step, H, V, L0, EA, w)
    x_minus, z_minus = catenary.profile(s - step, H, V, L0, EA, w)
    tangent = np.stack([x_plus - x_minus, z_plus - z_minus], axis=1) / (2 * step)
    tension = catenary.tension(s, H, V, L0, w)
    force = np.stack([np.full_like(s, H), V - w * L0 + w * s], axis=1)
    expected = (1 + tension / EA)[:, None] * force / tension[:, None]
    np.testing.assert_allclose(tangent, expected, rtol=0, atol=1e-6 * np.max(1 + tension / EA))


@pytest.mark.parametrize('h, v, stiffness', FORCE_CASES)
def test_solve_end_forces_inverts_span(h, v, stiffness):
    """
    solve_end_forces(span(H, V)) gives back (H, V) over slack and taut lines.

    The solver converges to the rounding of the span, a few eps L0; a taut line turns a
    span error into a force error through its stiffness EA / L0, so the forces agree to a
    few eps EA (observed 3e-9 w L0 for EA = 1e8 w L0, 1e-12 |F| and below elsewhere).
    Tolerance 1e-10 |F| + 1e-10 w L0 + 100 eps EA.
    """
    L0, w = LINE_LENGTH, 480.0
    H, V, EA = h * w * L0, v * w * L0, stiffness * w * L0
    a, b = catenary.span(H, V, L0, EA, w)
    np.testing.assert_allclose(catenary.solve_end_forces(a, b, L0, EA, w), [H, V], rtol=1e-10,
                               atol=1e-10 * w * L0 + 100 * np.finfo(float).eps * EA)


# (a / L0, b / L0, EA / (w L0)): spans given directly, including the knee between slack and
# taut of near-vertical lines as long as their chord, where the scipy.optimize.root path
# stalls and solve_end_forces falls back on its nested brentq solution.
SPAN_CASES = [
    (0.08, 0.02, 1e3),      # very slack: L0 is 12 times the chord
    (1e-9, 0.5, 1e3),       # almost vertical, folded
    (1e-3, 1.0, 1e5),       # almost vertical, chord = L0, stiff (knee)
    (1e-6, -1.0, 1e9),      # almost vertical, top below, chord = L0, very stiff (knee)
    (1e-6, 1.3, 1.0),       # almost vertical, soft, stretched by its weight
    (1.2, 0.4, 1e2),        # taut, chord 1.26 L0
    (5.0, 3.0, 1e-2),       # very soft, chord 5.8 L0
]


@pytest.mark.parametrize('ra, rb, stiffness', SPAN_CASES)
def test_solve_end_forces_reaches_the_span(ra, rb, stiffness):
    """solve_end_forces meets (a, b) to SPAN_RTOL * L0, its documented accuracy."""
    L0, w = LINE_LENGTH, 480.0
    a, b, EA = ra * L0, rb * L0, stiffness * w * L0
    H, V = catenary.solve_end_forces(a, b, L0, EA, w)
    assert H > 0
    np.testing.assert_allclose(catenary.span(H, V, L0, EA, w), [a, b], rtol=0,
                               atol=catenary.SPAN_RTOL * L0)


@pytest.mark.parametrize('h, v, stiffness', FORCE_CASES[:5] + [(0.5, 0.5, math.inf)])
def test_solve_horizontal_force_inverts_the_horizontal_span(h, v, stiffness):
    """solve_horizontal_force(a(H, V), V) gives back H (brentq on ln H, rtol 1e-14 -> 1e-12)."""
    L0, w = LINE_LENGTH, 480.0
    H, V, EA = h * w * L0, v * w * L0, stiffness * w * L0
    a, _ = catenary.span(H, V, L0, EA, w)
    assert catenary.solve_horizontal_force(a, V, L0, EA, w) == pytest.approx(H, rel=1e-12)


def test_inextensible_limit_is_the_classical_catenary():
    """
    With EA = inf the profile is z = c (cosh((x + x0)/c) - cosh(x0/c)), c = H/w.

    x0 is the anchor's abscissa from the vertex, sinh(x0/c) = (V - w L0)/H; the span
    obeys sqrt(L0^2 - b^2) = 2 c sinh(a / (2c)). Both are closed forms evaluated to
    rounding: tolerance 1e-12 L0.
    """
    L0, w, H, V = LINE_LENGTH, 480.0, 900.0, 3000.0     # dips below the anchor
    c = H / w
    x0 = c * math.asinh((V - w * L0) / H)
    x, z = catenary.profile(np.linspace(0, L0, 27), H, V, L0, math.inf, w)
    np.testing.assert_allclose(z, c * (np.cosh((x + x0) / c) - math.cosh(x0 / c)),
                               rtol=0, atol=1e-12 * L0)
    a, b = catenary.span(H, V, L0, math.inf, w)
    assert math.sqrt(L0 ** 2 - b ** 2) == pytest.approx(2 * c * math.sinh(a / (2 * c)),
                                                        abs=1e-12 * L0)


def test_elastic_profile_tends_to_the_inextensible_one():
    """
    As EA grows the profile approaches the EA = inf one like L0 T_max / EA.

    The stretch of the whole line is at most L0 T_max / EA, which bounds how far any
    point can move; checked for EA = 1e3 and 1e6 times T_max.
    """
    L0, w, H, V = LINE_LENGTH, 480.0, 900.0, 3000.0
    s = np.linspace(0, L0, 27)
    rigid = np.stack(catenary.profile(s, H, V, L0, math.inf, w))
    t_max = np.max(catenary.tension(s, H, V, L0, w))
    for ratio in (1e3, 1e6):
        elastic = np.stack(catenary.profile(s, H, V, L0, ratio * t_max, w))
        deviation = np.max(np.abs(elastic - rigid))
        assert 0 < deviation <= L0 / ratio, (ratio, deviation)


def test_inextensible_line_cannot_reach_beyond_its_length():
    """EA = inf and a chord >= L0 have no catenary: a clear ValueError."""
    with pytest.raises(ValueError, match='inextensible'):
        catenary.solve_end_forces(10.0, 9.0, LINE_LENGTH, math.inf, 480.0)
    with pytest.raises(ValueError, match='inextensible'):
        catenary.solve_horizontal_force(LINE_LENGTH, 1000.0, LINE_LENGTH, math.inf, 480.0)


def test_node_positions_join_anchor_and_top_in_their_vertical_plane():
    """
    The points lie on profile() in the vertical plane through the ends, from anchor to top.

    s = 0 is the anchor exactly; s = L0 meets the top to the solver's SPAN_RTOL * L0.
    """
    L0, EA, w = 20.0, 1e6, 300.0
    anchor, top = np.array([4.0, -3.0, -30.0]), np.array([-5.0, 9.0, -16.0])
    s = np.linspace(0, L0, 11)
    points = catenary.node_positions(anchor, top, L0, EA, w, s)
    assert points.shape == (11, 3)
    np.testing.assert_array_equal(points[0], anchor)
    np.testing.assert_allclose(points[-1], top, rtol=0, atol=catenary.SPAN_RTOL * L0)
    a = math.hypot(*(top - anchor)[:2])
    H, V = catenary.solve_end_forces(a, top[2] - anchor[2], L0, EA, w)
    x, z = catenary.profile(s, H, V, L0, EA, w)
    horizontal = (top - anchor)[:2] / a
    np.testing.assert_allclose(points[:, :2], anchor[:2] + np.outer(x, horizontal), atol=1e-12)
    np.testing.assert_allclose(points[:, 2], anchor[2] + z, atol=1e-12)


@pytest.mark.parametrize('height', [26.0, 8.0])
def test_node_positions_on_a_vertical_chord_hang_straight(height):
    """
    A vertical chord gives H = 0: a straight vertical line stretched by its weight and V.

    Top 26 m above (taut, all in tension): z(s) = s + s (u0 + w s / 2) / EA, the integral
    of 1 + T/EA. Top 8 m above a 20 m line: the line folds at s* = L0 - V/w, whose lowest
    point hangs -s* (1 + w s* / (2 EA)) below the anchor. Closed forms: tolerance 1e-12 m.
    """
    L0, EA, w = 20.0, 5e4, 300.0
    anchor = np.array([1.0, 2.0, -30.0])
    top = anchor + [0.0, 0.0, height]
    s = np.linspace(0, L0, 201)
    points = catenary.node_positions(anchor, top, L0, EA, w, s)
    np.testing.assert_array_equal(points[:, :2], np.broadcast_to(anchor[:2], (201, 2)))
    np.testing.assert_allclose(points[-1], top, rtol=0, atol=1e-12)
    H, V = catenary.solve_end_forces(0.0, height, L0, EA, w)
    assert H == 0.0
    u0 = V - w * L0
    if u0 >= 0:
        np.testing.assert_allclose(points[:, 2] - anchor[2], s + s * (u0 + w * s / 2) / EA,
                                   rtol=0, atol=1e-12)
    else:
        fold = L0 - V / w
        lowest = -fold * (1 + w * fold / (2 * EA))
        assert np.min(points[:, 2] - anchor[2]) >= lowest - 1e-12
        low = catenary.node_positions(anchor, top, L0, EA, w, [fold])
        assert low[0, 2] - anchor[2] == pytest.approx(lowest, abs=1e-12)


def test_node_positions_near_a_vertical_chord_approach_the_vertical_line():
    """
    A chord 1e-9 m off vertical gives the vertical line's points to within 1e-9 m.

    No point moves farther than the top does (observed 1e-9 m, horizontally at the top;
    the heights change by far less): solve_end_forces is continuous at H -> 0.
    Tolerance 1e-8 m.
    """
    L0, EA, w = 20.0, 5e4, 300.0
    anchor = np.array([0.0, 0.0, -30.0])
    s = np.linspace(0, L0, 21)
    vertical = catenary.node_positions(anchor, anchor + [0.0, 0.0, 8.0], L0, EA, w, s)
    tilted = catenary.node_positions(anchor, anchor + [1e-9, 0.0, 8.0], L0, EA, w, s)
    np.testing.assert_allclose(tilted, vertical, rtol=0, atol=1e-8)


@pytest.mark.parametrize('call, match', [
    (lambda: catenary.profile([0.0, 5.0], 1e3, 1e3, -1.0, 1e6, 480.0), 'L0'),
    (lambda: catenary.profile([0.0, 5.0], 1e3, 1e3, 13.0, 0.0, 480.0), 'EA'),
    (lambda: catenary.profile([0.0, 5.0], 1e3, 1e3, 13.0, math.nan, 480.0), 'EA'),
    (lambda: catenary.profile([0.0, 14.0], 1e3, 1e3, 13.0, 1e6, 480.0), 's must lie'),
    (lambda: catenary.profile([0.0], -1.0, 1e3, 13.0, 1e6, 480.0), 'H must be >= 0'),
    (lambda: catenary.tension([0.0], 1e3, math.inf, 13.0, 480.0), 'V must be finite'),
    (lambda: catenary.span(1e3, 1e3, 13.0, 1e6, 0.0), 'w must be positive'),
    (lambda: catenary.span(1e3, 1e3, 13.0, 1e6, -480.0), 'w must be positive'),
    (lambda: catenary.solve_end_forces(math.nan, 1.0, 13.0, 1e6, 480.0), 'a must be finite'),
    (lambda: catenary.solve_end_forces(-1.0, 1.0, 13.0, 1e6, 480.0), 'a must be >= 0'),
    (lambda: catenary.solve_end_forces(1.0, math.inf, 13.0, 1e6, 480.0), 'b must be finite'),
    (lambda: catenary.solve_horizontal_force(-1.0, 1e3, 13.0, 1e6, 480.0), 'a must be >= 0'),
    (lambda: catenary.node_positions([0, 0], [0, 0, 5], 13.0, 1e6, 480.0, [0.0]), 'anchor'),
    (lambda: catenary.node_positions([0, 0, 0], [0, math.nan, 5], 13.0, 1e6, 480.0, [0.0]),
     'top'),
])
def test_bad_inputs_raise_value_error_naming_the_argument(call, match):
    """Non-finite, non-positive or out-of-range inputs raise ValueError naming the input."""
    with pytest.raises(ValueError, match=match):
        call()
