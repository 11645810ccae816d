"""
The static solve with touchdown against the elastic catenary on the seabed in closed form.

Closed form (written here, solved with scipy, independent of model/seabed_catenary.py):
the elastic catenary with seabed contact and friction of Jonkman (2007), NREL/TP-500-41958,
eqs. (2-1)-(2-2) and (2-5)-(2-7), as MAP++ and MoorPy write it.  A line of unstretched
length L, submerged weight per length w and axial stiffness EA, anchored on the seabed,
its top (fairlead) held at (x, z) from the anchor by the forces (H, V); the length on the
seabed L_B = L - V / w, C_B the seabed friction coefficient and x_0 = L_B - H / (C_B w)::

    x = L_B + (H / w) asinh(V / H) + H L / EA
          + (C_B w / (2 EA)) (-L_B^2 + x_0 max(x_0, 0)),                    (J1)
    z = (H / w) (sqrt(1 + (V / H)^2) - 1) + V^2 / (2 EA w),                  (J2)
    H_A = max(H - C_B w L_B, 0)                                              (J3)

(H_A the horizontal force on the anchor).  A line in pieces (chain-polyester-chain, a
clump weight at a joint) with its touchdown in the bottom piece: (J1)-(J2) for the
grounded share of the bottom piece and, above it, each piece's elastic catenary (Irvine
1981) with u_b and u_t the vertical force at its bottom and top (u_t = u_b + w l, and a
point weight P adds P to u across its joint)::

    dx = H l / EA + (H / w) (asinh(u_t / H) - asinh(u_b / H)),               (P1)
    dz = (sqrt(H^2 + u_t^2) - sqrt(H^2 + u_b^2)) / w + (u_t^2 - u_b^2) / (2 EA w).  (P2)

The standard case: 410 m of 140 mm studless chain (the catalogue's 390 kg/m, E A
1.674e9 N, volume-equivalent diameter 0.252 m, so w = 3324.8 N/m in water of 1025
kg/m^3; config/chain_catenary_vessel.yaml's line), the anchor 400 m out from the fairlead
and 50 m below it.  The lumped-mass solve (model/equilibrium.py, the buoy held at the
fairlead) converges to it as O(1/n^2) in the number n of masses, with a coefficient that
changes sign with where the touchdown falls between two masses (docs/model.md, "Static
solve with touchdown"; ``bench/touchdown_convergence.py`` prints the table).
"""
import math

import numpy as np
import pytest
from scipy import optimize

from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import seabed_catenary
from buoy_mooring_ros.model.assembly import MooringModel

pytestmark = pytest.mark.model

DEPTH, SPAN, LENGTH = 50.0, 400.0, 410.0      # m: the standard case
# The seabed spring: a grounded mass of weight W sinks W / k_E.  At 1e8 N/m the 125 kN of a
# 37 m mass (n = 10) sinks 1.2 mm; the fairlead forces then differ from those at 1e9 N/m
# by 40 N at n = 10 and 5 N at n = 80 (measured), below 3 % of the discretisation error
# bounded below.  Stiffer is not better: at 1e10 N/m the static solve fails for some n
# (11, 12, 14, 22, ... of 8..40: the finite-difference Jacobian straddles the contact).
SEABED = 1.0e8                                 # N/m
# The lumped solve's error on the fairlead forces, |dH| / H <= C_H / n^2 and
# |dV| / V <= C_V / n^2: largest measured |dH| n^2 / H over n = 10..320 (20 values, with
# and without friction) 2.67, |dV| n^2 / V 1.69; least-squares slopes of log |dH|, log |dV|
# on log n -1.97, -2.23 (C_B = 0) and -2.01, -1.93 (C_B = 1).  From
# `python bench/touchdown_convergence.py --masses 10 12 14 16 20 24 28 32 40 48 56 64 80
# 96 112 128 160 200 240 320`; the bounds add 10 %.
C_H, C_V = 2.9, 1.9
MASSES = (10, 20, 40, 80)


def jonkman_span(forces, length: float, weight: float, stiffness: float,
                 friction: float) -> np.ndarray:
    """Return the fairlead's (x, z) (m) by (J1)-(J2), forces (H, V) in N."""
    h, v = forces
    grounded = length - v / weight
    x = grounded + h / weight * math.asinh(v / h) + h * length / stiffness
    if friction > 0.0:
        x0 = grounded - h / (friction * weight)
        x += friction * weight / (2.0 * stiffness) * (-grounded**2 + x0 * max(x0, 0.0))
    z = h / weight * (math.sqrt(1.0 + (v / h)**2) - 1.0) + v**2 / (2.0 * stiffness * weight)
    return np.array([x, z])


def closed_form(span_function, target, guess) -> tuple:
    """
    Return (H, V) N solving span_function((H, V)) = target (m), and the force bound (2,) N.

    The bound maps a span error of SPAN_RTOL L (the tolerance of seabed_catenary.solve)
    through the inverse Jacobian of the closed form: what the model's solver may leave
    in (H, V); fsolve's own residual, mapped the same way, is added.
    """
    scale = np.array(guess, dtype=float)

    def residual(q):
        return span_function(q * scale) - target

    q = optimize.fsolve(residual, np.ones(2), xtol=1e-13)
    forces = q * scale
    step = 1e-7 * forces
    jac = np.column_stack([(span_function(forces + step[i] * np.eye(2)[i])
                            - span_function(forces - step[i] * np.eye(2)[i])) / (2 * step[i])
                           for i in range(2)])
    inverse = np.abs(np.linalg.inv(jac))
    tolerance = seabed_catenary.SPAN_RTOL * LENGTH + np.abs(residual(q)).max()
    return forces, inverse.sum(axis=1) * tolerance


def chain_params(masses: int, friction: float = 0.0) -> dict:
    """Return the standard case's flat parameters: one line, the buoy held at the fairlead."""
    params = {
        'initial_state': 'equilibrium', 'water.depth': DEPTH, 'water.density': 1025.0,
        'water.gravity': 9.81, 'seabed.stiffness': SEABED, 'buoy.motion': 'prescribed',
        'buoy.radius': 5.0, 'buoy.mass': 3.0e5, 'buoy.position': [0.0, 0.0, DEPTH],
        'lines': ['c1'], 'line.c1.type': 'studless_chain', 'line.c1.nominal_diameter': 0.14,
        'line.c1.end_point': [SPAN, 0.0, 0.0], 'line.c1.length': LENGTH,
        'line.c1.masses': masses}
    if friction:
        params.update({'seabed.friction.axial': friction,
                       'seabed.friction.in_equilibrium': True})
    return params


def held_forces(model: MooringModel) -> np.ndarray:
    """Return the fairlead's (H, V) N of line 0 from the lumped static solve, buoy held."""
    state = equilibrium.solve(model, hold_buoy=True).state
    force = outputs.snapshot(model, 0.0, state).mooring_force
    direction = np.asarray(model.config.lines[0].end_point, dtype=float)
    direction[2] = 0.0
    return np.array([force @ direction / np.linalg.norm(direction), -force[2]])


@pytest.fixture(scope='module')
def chain() -> seabed_catenary.Line:
    """Return the standard case's line as the static solve sees it (w, EA from the model)."""
    return equilibrium.catenary_line(MooringModel(parameters.from_params(chain_params(10))), 0)


def test_the_standard_chain_has_the_catalogue_weight_and_stiffness(chain):
    """The chain has w = (390.04 - 1025 pi 0.252^2 / 4) 9.81 = 3324.8 N/m, EA = 1.674e9 N."""
    area = math.pi / 4.0 * (1.80 * 0.14)**2
    assert chain.weight[0] == pytest.approx((19.9e3 * 0.14**2 - 1025.0 * area) * 9.81,
                                            rel=1e-12)
    assert chain.weight[0] == pytest.approx(3324.78, abs=0.01)
    assert chain.stiffness[0] == pytest.approx(1.674e9, rel=1e-3)


# Closed-form (J1)-(J3) values of the standard case, to the digits given: they pin the
# closed form of this file (H, V in N, L_B and H_A as below).
STANDARD = {0.0: (836.0e3, 552.6e3, 243.79, 836.0e3), 1.0: (845.8e3, 555.6e3, 242.90, 38.17e3)}


@pytest.mark.parametrize('friction', [0.0, 1.0])
def test_seabed_catenary_solves_the_closed_form_with_friction(chain, friction):
    """seabed_catenary.solve gives (J1)-(J3)'s H, V, L_B and H_A to its span tolerance."""
    w, ea = float(chain.weight[0]), float(chain.stiffness[0])
    (h, v), bound = closed_form(
        lambda f: jonkman_span(f, LENGTH, w, ea, friction), np.array([SPAN, DEPTH]),
        (8e5, 5e5))
    grounded = LENGTH - v / w
    anchor = max(h - friction * w * grounded, 0.0)
    expected = STANDARD[friction]
    assert (h, v) == pytest.approx(expected[:2], abs=0.05e3)
    assert grounded == pytest.approx(expected[2], abs=0.005)
    assert anchor == pytest.approx(expected[3], abs=0.005e3 if friction else 0.05e3)

    line = seabed_catenary.uniform(LENGTH, w, ea, friction)
    got = seabed_catenary.solve(line, SPAN, DEPTH, True)
    assert got.grounded_anchor and not got.heap
    assert abs(got.horizontal - h) <= bound[0], (got.horizontal, h, bound)
    assert abs(got.vertical - v) <= bound[1], (got.vertical, v, bound)
    # L_B = L - V / w and H_A = H - C_B w L_B: errors dV / w and dH + C_B dV.
    assert abs(got.grounded - grounded) <= bound[1] / w
    assert abs(got.anchor_horizontal - anchor) <= bound[0] + friction * bound[1]
    assert got.anchor_vertical == 0.0


@pytest.mark.parametrize('friction', [0.0, 1.0])
def test_lumped_solve_converges_to_the_closed_form_as_one_over_n_squared(chain, friction):
    """The held-fairlead lumped solve's H and V err by at most C_H / n^2, C_V / n^2."""
    w, ea = float(chain.weight[0]), float(chain.stiffness[0])
    (h, v), _ = closed_form(lambda f: jonkman_span(f, LENGTH, w, ea, friction),
                            np.array([SPAN, DEPTH]), (8e5, 5e5))
    errors = []
    for n in MASSES:
        model = MooringModel(parameters.from_params(chain_params(n, friction)))
        got = held_forces(model)
        errors.append((got - (h, v)) / (h, v))
    errors = np.array(errors)
    n = np.array(MASSES, dtype=float)
    assert np.all(np.abs(errors[:, 0]) * n**2 <= C_H), (errors, n)
    assert np.all(np.abs(errors[:, 1]) * n**2 <= C_V), (errors, n)
    # The rate: from n = 10 to 80 the errors fall by 29 to 81 (measured); O(1/n) would
    # give 8, O(1/n^2) 64 with the touchdown's phase in a segment moving the coefficient.
    assert np.all(np.abs(errors[0]) >= 16.0 * np.abs(errors[-1])), errors


# --- a line in pieces: chain-polyester-chain with a clump weight ---------------------
# config/chain_polyester_chain_clump.yaml's line (from the buoy: 20 m of 76 mm chain,
# 200 m of 128 mm polyester, 200 m of 76 mm chain, a 4 t clump of 0.5 m^3 230 m from the
# buoy), its fairlead held 88 m above the anchor and 405 m out: the touchdown lies 140.5 m
# from the anchor, 50 m below the clump, which hangs.
PIECE_DEPTH, PIECE_HEIGHT, PIECE_SPAN = 100.0, 88.0, 405.0
SECTIONS = (('top_chain', 20.0, 2, 'studless_chain', 0.076),
            ('polyester', 200.0, 10, 'polyester', 0.128),
            ('bottom_chain', 200.0, 20, 'studless_chain', 0.076))
CLUMP_ARCLENGTH = 230.0           # m from the buoy
CLUMP_MASS, CLUMP_VOLUME = 4000.0, 0.5


def pieces_params(refine: int, friction: float = 0.0) -> dict:
    """Return the flat parameters of the pieced line, each section's segments x ``refine``."""
    params = {
        'initial_state': 'equilibrium', 'water.depth': PIECE_DEPTH, 'water.density': 1025.0,
        'water.gravity': 9.81, 'seabed.stiffness': SEABED, 'buoy.motion': 'prescribed',
        'buoy.radius': 2.0, 'buoy.mass': 24600.0, 'buoy.position': [0.0, 0.0, PIECE_HEIGHT],
        'lines': ['m1'], 'line.m1.end_point': [PIECE_SPAN, 0.0, 0.0],
        'line.m1.sections': [s[0] for s in SECTIONS], 'line.m1.bodies': ['clump'],
        'line.m1.body.clump.arclength': CLUMP_ARCLENGTH,
        'line.m1.body.clump.mass': CLUMP_MASS, 'line.m1.body.clump.volume': CLUMP_VOLUME}
    for name, length, segments, kind, diameter in SECTIONS:
        prefix = f'line.m1.section.{name}.'
        params.update({prefix + 'length': length, prefix + 'segments': segments * refine,
                       prefix + 'type': kind, prefix + 'nominal_diameter': diameter})
    if friction:
        params.update({'seabed.friction.axial': friction,
                       'seabed.friction.in_equilibrium': True})
    return params


def piecewise_span(forces, line: seabed_catenary.Line) -> np.ndarray:
    """
    Return the fairlead's (x, z) (m) of ``line`` by (J1)-(J2) and (P1)-(P2).

    The touchdown in the bottom piece (asserted); ``line`` gives only the data (pieces
    from the anchor up, w, EA, point weights, C_B).
    """
    h, v = forces
    k = line.length.size
    u_top = np.empty(k)                        # u just below each piece's top, from (C1)
    u = v
    for i in range(k - 1, -1, -1):
        u_top[i] = u
        u -= line.weight[i] * line.length[i] + (line.point_weight[i - 1] if i else 0.0)
    w, ea, l1 = line.weight[0], line.stiffness[0], line.length[0]
    grounded = l1 - u_top[0] / w
    assert 0.0 < grounded < l1, grounded
    # The bottom piece: (J1)-(J2) of a line of length l1 whose top carries (H, u_top[0]).
    x, z = jonkman_span((h, u_top[0]), l1, w, ea, line.friction)
    for i in range(1, k):
        wi, ei, li = line.weight[i], line.stiffness[i], line.length[i]
        ut = u_top[i]
        ub = ut - wi * li
        x += h * li / ei + h / wi * (math.asinh(ut / h) - math.asinh(ub / h))
        z += ((math.hypot(h, ut) - math.hypot(h, ub)) / wi + (ut**2 - ub**2)
              / (2.0 * ei * wi))
    return np.array([x, z])


@pytest.fixture(scope='module')
def pieces() -> seabed_catenary.Line:
    """Return the pieced line as the static solve sees it (without friction)."""
    return equilibrium.catenary_line(MooringModel(parameters.from_params(pieces_params(1))), 0)


def test_the_pieced_line_is_chain_polyester_chain_with_the_clump(pieces):
    """Pieces from the anchor: 190 m chain, the clump's 34.2 kN, 10 m chain, polyester, chain."""
    np.testing.assert_allclose(pieces.length, [190.0, 10.0, 200.0, 20.0], rtol=1e-12)
    assert pieces.point_weight[0] == pytest.approx((CLUMP_MASS - 1025.0 * CLUMP_VOLUME)
                                                   * 9.81, rel=1e-12)
    np.testing.assert_array_equal(pieces.point_weight[1:], 0.0)
    assert pieces.weight[0] == pieces.weight[1] == pieces.weight[3] > 30 * pieces.weight[2]


@pytest.mark.parametrize('friction', [0.0, 1.0])
def test_seabed_catenary_solves_the_piecewise_closed_form(pieces, friction):
    """seabed_catenary.solve equals (J1)-(J3), (P1)-(P2) to its span tolerance."""
    line = seabed_catenary.Line(pieces.length, pieces.weight, pieces.stiffness,
                                pieces.point_weight, friction)
    (h, v), bound = closed_form(lambda f: piecewise_span(f, line),
                                np.array([PIECE_SPAN, PIECE_HEIGHT]), (2.5e5, 1.2e5))
    below_clump = v - float(np.dot(line.weight[1:], line.length[1:])) - line.point_weight[0]
    grounded = line.length[0] - below_clump / line.weight[0]
    got = seabed_catenary.solve(line, PIECE_SPAN, PIECE_HEIGHT, True)
    assert abs(got.horizontal - h) <= bound[0], (got.horizontal, h, bound)
    assert abs(got.vertical - v) <= bound[1], (got.vertical, v, bound)
    assert abs(got.grounded - grounded) <= bound[1] / line.weight[0]
    anchor = max(h - friction * line.weight[0] * grounded, 0.0)
    assert abs(got.anchor_horizontal - anchor) <= bound[0] + friction * bound[1]


# The lumped solve of the pieced line: |dH| n^2 / H measured at most 1.43 and
# |dV| n^2 / V 1.27 (n = 31..511 masses, sections refined 1..16 times, with and without
# friction: `python bench/touchdown_convergence.py --pieces --refine 1 2 3 4 6 8 12 16`);
# the bounds add 10 %.
PIECES_C_H, PIECES_C_V = 1.6, 1.4
REFINE = (1, 2, 4, 8)             # 31, 63, 127, 255 masses


@pytest.mark.parametrize('friction', [0.0, 1.0])
def test_lumped_pieced_solve_converges_to_the_piecewise_closed_form(pieces, friction):
    """The held-fairlead lumped solve of the pieced line errs by <= C / n^2 on H and V."""
    line = seabed_catenary.Line(pieces.length, pieces.weight, pieces.stiffness,
                                pieces.point_weight, friction)
    (h, v), _ = closed_form(lambda f: piecewise_span(f, line),
                            np.array([PIECE_SPAN, PIECE_HEIGHT]), (2.5e5, 1.2e5))
    for refine in REFINE:
        model = MooringModel(parameters.from_params(pieces_params(refine, friction)))
        n = model.config.lines[0].masses
        error = (held_forces(model) - (h, v)) / (h, v)
        assert abs(error[0]) * n**2 <= PIECES_C_H, (refine, n, error)
        assert abs(error[1]) * n**2 <= PIECES_C_V, (refine, n, error)


def test_the_catenary_kinks_at_the_clump_by_its_weight_over_h(pieces):
    """
    The profile's slope dz/dx jumps by P / H at the clump, H the same on both sides.

    Slopes from chords over DELTA on either side: each is the slope DELTA / 2 away from
    the clump, off by w DELTA / (2 H) (dz/dx changes by w / H per metre of line, to first
    order), so the jump is P / H to w DELTA / H.
    """
    delta = 1e-3                                   # m
    got = seabed_catenary.solve(pieces, PIECE_SPAN, PIECE_HEIGHT, True)
    clump = float(pieces.length[0])                # arclength from the anchor, m
    assert got.grounded < clump - 10.0             # the clump hangs
    x, z = seabed_catenary.profile(pieces, got, np.array([clump - delta, clump,
                                                          clump + delta]))
    below = (z[1] - z[0]) / (x[1] - x[0])
    above = (z[2] - z[1]) / (x[2] - x[1])
    w, h = float(pieces.weight[0]), got.horizontal
    assert above - below == pytest.approx(pieces.point_weight[0] / h, abs=w * delta / h)
    # Both slopes are u / H of (C1): u just below the clump and that plus P.
    u_below = got.vertical - float(np.dot(pieces.weight[1:], pieces.length[1:]))
    assert above == pytest.approx(u_below / h, abs=w * delta / h)
    assert below == pytest.approx((u_below - pieces.point_weight[0]) / h, abs=w * delta / h)


@pytest.mark.parametrize('refine', [1, 8])
def test_lumped_segments_at_the_clump_meet_at_the_catenaries_angles(pieces, refine):
    """
    The two segments at the clump have the catenary's angles at their midpoints.

    With half lumping a segment carries the weight hung above its midpoint, so its angle
    is atan(u(s_mid) / H) of the continuous line at the solve's (H, V): the lumped angles
    differ from the catenary's only through the error of (H, V), which the convergence
    test bounds; the angle change across the clump is that of the catenary between the
    midpoints, which tends to its kink P / H.  H is the same in both segments (their
    horizontal tensions differ by at most the solve's force residual), and their vertical
    tensions by the clump's net weight and the chain lumped at it, w l.
    """
    model = MooringModel(parameters.from_params(pieces_params(refine)))
    state = equilibrium.solve(model, hold_buoy=True)
    line = outputs.snapshot(model, 0.0, state.state).lines['m1']
    clump = 13 * refine                            # P_13r: 230 m from the buoy
    segment = 10.0 / refine                        # bottom chain segments, m
    above, below = (line.nodes[clump - 1] - line.nodes[clump],
                    line.nodes[clump] - line.nodes[clump + 1])
    t_above = line.tensions[clump - 1] * above / np.linalg.norm(above)
    t_below = line.tensions[clump] * below / np.linalg.norm(below)
    # x of the plane points to the anchor: the line pulls the upper end that way.
    assert abs(t_above[0] - t_below[0]) <= state.residual
    w = float(pieces.weight[0])
    assert t_above[2] - t_below[2] == pytest.approx(pieces.point_weight[0] + w * segment,
                                                    abs=state.residual)
    got = seabed_catenary.solve(pieces, PIECE_SPAN, PIECE_HEIGHT, True)
    h = got.horizontal
    u_below = got.vertical - float(np.dot(pieces.weight[1:], pieces.length[1:]))
    u_mid = np.array([u_below + w * segment / 2.0,
                      u_below - pieces.point_weight[0] - w * segment / 2.0])
    angles = np.arctan2([above[2], below[2]], [-above[0], -below[0]])
    n = model.config.lines[0].masses
    dh, dv = PIECES_C_H * h / n**2, PIECES_C_V * got.vertical / n**2
    bound = (h * dv + np.abs(u_mid) * dh) / (h**2 + u_mid**2)   # d atan(u / H)
    np.testing.assert_array_less(np.abs(angles - np.arctan2(u_mid, h)), bound)
    kink = np.arctan(u_mid[0] / h) - np.arctan(u_mid[1] / h)
    assert abs((angles[0] - angles[1]) - kink) <= bound.sum()


def test_grounded_masses_start_at_their_rest_depth_in_the_seabed(pieces):
    """
    The static solve's start sinks every grounded mass W / k_E into the seabed spring.

    Refined 4 times the lumped catenary lays the grounded masses at z = 1.4e-14 m (the
    rounding of its walk down 88 m from the fairlead); kept there, above the seabed, the
    forward-difference Jacobian did not see the spring, Newton failed and the dense
    trust-region solve took tens of seconds (as it did for the chain with k_E = 1e10 N/m
    at n = 11, 12, 14, ...).  The bottom chain's masses weigh w l, l = 10 m / 4.
    """
    model = MooringModel(parameters.from_params(pieces_params(4)))
    y = model.initial_state()
    c = model.rotation_matrix(y)
    points = equilibrium.catenary_guess(model, c @ model.split(y)[1], c)
    grounded = seabed_catenary.solve(pieces, PIECE_SPAN, PIECE_HEIGHT, True).grounded
    from_anchor = np.arange(model.config.lines[0].masses, 0, -1) * 2.5   # m, bottom chain
    on_ground = from_anchor < grounded - 2.5
    assert on_ground.sum() >= 50
    np.testing.assert_allclose(points[on_ground, 2], -pieces.weight[0] * 2.5 / SEABED,
                               rtol=1e-12)
