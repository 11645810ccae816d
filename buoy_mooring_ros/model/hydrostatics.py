"""
The buoy's wetted part: partial submergence of its shape (not in the paper).

The paper's buoy is always fully submerged: its buoyancy is rho_f V_0 g at G (5.1), its
fluid inertia (rho_f V_0 + [A]) a_F (8.10) and its drag on the areas A_B^(i) (7.11).  A
surface buoy pierces the free surface, and each of these loads then acts on its wetted
part only (docs/model.md, "Surface buoys").  The free surface is taken as the horizontal
plane through the elevation z = h + eta(x_G, y_G, t) above G (its slope over the buoy is
left out: the waves the model admits are long against a buoy).  Below that plane lies a
fraction f of the shape's volume, whose centroid, the centre of buoyancy C_B, is where
the buoyancy acts; f scales V_0 in the buoyancy and the fluid inertia, the added mass
[A], and the rotational drag.  The drag and the fluid inertia act through a point P, on
the velocity of P: the sphere's centre (pressure on a sphere passes through it), the
cylinder's C_B (on its axis when upright).  The translational drag along b_i is scaled
by the wetted share of the projected areas, blended between the horizontal share w_h
and the vertical share w_v by the direction of b_i: w_i = (b_i . N_3)^2 w_v
+ (1 - (b_i . N_3)^2) w_h (exact for an upright buoy).  A fully submerged shape gives
f = w_i = 1 exactly and C_B at the shape's centre: with the centre at G, the paper's
model bit for bit.

Shapes (``buoy.shape``), each centred at ``buoy.shape_offset`` from G in B:

* :data:`SPHERE` of radius R: the spherical cap below the plane at height d above the
  centre, cap height k = R + d, volume pi k^2 (3 R - k) / 3, centroid
  3 (2 R - k)^2 / (4 (3 R - k)) below the centre (closed forms);
* :data:`CYLINDER` of radius R and height H about b_3: each cross-section s along b_3
  (|s| <= H / 2) is a disc cut by a chord, a circular segment of area
  R^2 (pi - theta + sin theta cos theta) with first moment -(2/3) R^3 sin^3 theta across
  the chord, where R cos theta is the chord's distance from the disc's centre.  Where
  the plane cuts the side wall the chord's distance is linear in s; the integrals over s
  are taken in theta, where the integrands are smooth (no square-root end points), by
  :data:`GAUSS_POINTS`-point Gauss-Legendre quadrature.  Its error bound,
  (b - a)^(2n+1) (n!)^4 / ((2n + 1) ((2n)!)^3) max|f^(2n)|, is 8e-39 max|f^(32)| on a
  theta interval of pi, and the fastest term of the integrands, sin^4(theta), has
  derivatives up to 4^32 / 8 ~ 2e18: below 1e-19 of R^2.  (At 10 points the same bound
  is 2e-9, and the error measured on the centre of buoyancy was 4e-10 m.)  Whole discs
  (fully wet or dry) are closed forms; a cylinder within :data:`_FLAT` of lying flat has
  every section cut alike, to first order in its tilt.

The waterplane restoring in heave, roll and pitch is not a separate term: it is the
change of f and C_B with the pose.
"""

import math

import numpy as np

from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel

SPHERE = 0
"""``buoy.shape`` sphere."""
CYLINDER = 1
"""``buoy.shape`` cylinder: a vertical cylinder about b_3 (a spar or a discus)."""
SHAPES = {'sphere': SPHERE, 'cylinder': CYLINDER}

WET_SIZE = 10
"""Length of :func:`submerged`'s output: f, C_B - G (3,), w_1..w_3, P - G (3,), in B."""

GAUSS_POINTS = 16
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(GAUSS_POINTS)

_UPRIGHT = 1e-9
"""Below this |b_3 x N_3| the cylinder is upright: its sections are whole discs."""
_FLAT = 1e-6
"""Below this |b_3 . N_3| the cylinder lies flat: its sections are cut alike, to first
order in |b_3 . N_3| (the second-order terms are 1e-12 of the volume; above it the
quadrature's theta interval, of width ~ H |b_3 . N_3| / R, loses at most 1e-10 of it
to round-off)."""


@kernel(counted=False)
def half_extent(shape: int, radius: float, half_height: float, axial: float) -> float:
    """
    Return how far (m) the shape reaches below (and above) its centre along N_3.

    ``axial`` = |N_3 . b_3|: the cylinder's half height times it plus its radius times
    the sine of its tilt; the sphere's radius.
    """
    if shape == SPHERE:
        return radius
    return half_height * axial + radius * math.sqrt(max(1.0 - axial * axial, 0.0))


@kernel(counted=False)
def submerged(shape: int, radius: float, half_height: float, offset: np.ndarray,
              c: np.ndarray, og: np.ndarray, level: float, out: np.ndarray) -> None:
    """
    Write the wetted part of the buoy into ``out`` (:data:`WET_SIZE`,).

    ``shape`` :data:`SPHERE` or :data:`CYLINDER`, ``radius`` R (m), ``half_height`` H / 2
    (m, cylinder), ``offset`` (3,) the shape's centre from G in B (m), ``c`` (3, 3)
    [N C B], ``og`` (3,) OG . b_i (m), ``level`` the height of the free surface above the
    seabed (m).  ``out``: the submerged fraction f of the volume, C_B - G (3,) in B (m),
    the wetted shares w_1..w_3 of the drag areas along b_1..b_3, and P - G (3,) in B (m),
    the point through which the drag and the fluid inertia act: a sphere's centre (the
    pressure on a sphere acts through it), a cylinder's C_B (on its axis when upright).
    """
    up = c[2]
    centre_z = 0.0
    for d in range(3):
        centre_z += up[d] * (og[d] + offset[d])
    depth = level - centre_z        # the plane's height above the shape's centre, m
    for d in range(3):
        out[1 + d] = offset[d]
    if shape == SPHERE:
        fraction, drop, horizontal, vertical = _sphere(radius, depth)
        for d in range(3):
            out[1 + d] -= drop * up[d]
    else:
        fraction, horizontal, vertical = _cylinder(radius, half_height, up, depth, out)
    out[0] = fraction
    for d in range(3):
        share = up[d] * up[d]
        out[4 + d] = share * vertical + (1.0 - share) * horizontal
        out[7 + d] = offset[d] if shape == SPHERE else out[1 + d]


@helper
def _sphere(radius: float, depth: float) -> tuple:
    """
    Return f, the centroid's drop below the centre (m), and the wetted shares w_h, w_v.

    The plane lies ``depth`` (m) above the centre of a sphere of ``radius`` R (m).
    """
    if depth >= radius:
        return 1.0, 0.0, 1.0, 1.0
    if depth <= -radius:
        return 0.0, 0.0, 0.0, 0.0
    k = radius + depth              # cap height
    fraction = k * k * (3.0 * radius - k) / (4.0 * radius ** 3)
    drop = 3.0 * (2.0 * radius - k) ** 2 / (4.0 * (3.0 * radius - k))
    half_angle = math.acos(-depth / radius)
    horizontal = (half_angle - (-depth / radius) * math.sqrt(1.0 - (depth / radius) ** 2)
                  ) / math.pi
    vertical = 1.0 if depth >= 0.0 else 1.0 - (depth / radius) ** 2
    return fraction, drop, horizontal, vertical


@helper
def _cylinder(radius: float, half_height: float, up: np.ndarray, depth: float,
              out: np.ndarray) -> tuple:
    """
    Return f and the wetted shares w_h, w_v of a cylinder; add C_B - centre to ``out[1:4]``.

    The cylinder of ``radius`` R and ``half_height`` H / 2 (m) has its axis along b_3;
    ``up`` (3,) is N_3 in B, the plane lies ``depth`` (m) above the centre.
    """
    axial = abs(up[2])              # slices along s' = sign(N_3 . b_3) s
    sign = 1.0 if up[2] >= 0.0 else -1.0
    across = math.sqrt(up[0] * up[0] + up[1] * up[1])
    reach = half_extent(CYLINDER, radius, half_height, axial)
    if depth >= reach:
        return 1.0, 1.0, 1.0
    if depth <= -reach:
        return 0.0, 0.0, 0.0
    disc = math.pi * radius * radius
    volume = 0.0                    # m^3, and first moments (m^4) along s' and across
    along = 0.0
    moment = 0.0
    if across < _UPRIGHT:           # upright: whole discs up to s' = depth / |N_3 . b_3|
        top = min(max(depth / axial, -half_height), half_height)
        volume = disc * (top + half_height)
        along = 0.5 * disc * (top * top - half_height * half_height)
    elif axial < _FLAT:             # lying flat: every section cut at the middle one's chord
        a = min(max(depth / across, -radius), radius)
        angle = math.acos(a / radius)
        volume = 2.0 * half_height * radius * radius * (
            math.pi - angle + math.sin(angle) * math.cos(angle))
        moment = -2.0 * half_height * 2.0 / 3.0 * radius ** 3 * math.sin(angle) ** 3
        # the chord a(s') = (depth - s' |N_3 . b_3|) / |N_3 x b_3| moves along the axis,
        # and dA/da = 2 R sin(theta): to first order in the tilt the first moment along
        # it is int s' A ds' = -(|N_3 . b_3| / |N_3 x b_3|) dA/da (2/3) (H/2)^3
        along = (-axial / across * 2.0 * radius * math.sin(angle)
                 * 2.0 / 3.0 * half_height ** 3)
    else:
        # Sections below s1 are wet, above s2 dry; the chord is at R cos(theta) with
        # s'(theta) = (depth - R |N_3 x b_3| cos(theta)) / |N_3 . b_3|.
        s1 = min(max((depth - radius * across) / axial, -half_height), half_height)
        s2 = min(max((depth + radius * across) / axial, -half_height), half_height)
        volume = disc * (s1 + half_height)
        along = 0.5 * disc * (s1 * s1 - half_height * half_height)
        if s2 > s1:
            lo = math.acos(min(max((depth - s1 * axial) / (radius * across), -1.0), 1.0))
            hi = math.acos(min(max((depth - s2 * axial) / (radius * across), -1.0), 1.0))
            half, mid = 0.5 * (hi - lo), 0.5 * (hi + lo)
            for i in range(GAUSS_POINTS):
                angle = mid + half * _NODES[i]
                sine, cosine = math.sin(angle), math.cos(angle)
                weight = half * _WEIGHTS[i] * radius * across * sine / axial   # ds'/dtheta
                area = radius * radius * (math.pi - angle + sine * cosine)
                volume += weight * area
                along += weight * area * (depth - radius * across * cosine) / axial
                moment -= weight * 2.0 / 3.0 * radius ** 3 * sine ** 3
    fraction = min(max(volume / (2.0 * half_height * disc), 0.0), 1.0)
    if volume > 0.0:
        out[3] += sign * along / volume
        if across >= _UPRIGHT:      # across the chords: against N_3's part across b_3
            out[1] += up[0] / across * moment / volume
            out[2] += up[1] / across * moment / volume
    # w_h: the volume fraction, the wetted length over H when upright
    return fraction, fraction, 1.0 if volume > 0.0 else 0.0
