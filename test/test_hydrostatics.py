"""
The buoy's wetted part (model/hydrostatics.py; docs/model.md, "Surface buoys").

The geometry against adaptive quadrature of the same integrals at random poses, and the
fully submerged buoy, whose wetted part must be exactly the whole (the paper's model).
"""

import math

import numpy as np
import pytest
from scipy import integrate
from scipy.spatial.transform import Rotation

from buoy_mooring_ros.model import hydrostatics

pytestmark = pytest.mark.model

RADIUS, HALF_HEIGHT = 1.5, 1.0
OFFSET = np.array([0.1, -0.2, 0.3])

# scipy's quad at epsabs 1e-13 on integrands of order 1-10 over lengths of order 1, so
# the reference is good to ~1e-12 after the division by the volume; the 16-point
# Gauss-Legendre rule's own error bound is below 1e-19 of R^2 (module docstring).  1e-10
# is what the 10-point rule missed at a few poses of 300 (4e-10 m at worst).
QUADRATURE = 1e-10


def _segment(a: float) -> tuple:
    """Area and first moment along the chord's normal of {rho . e <= a} in the disc."""
    a = min(max(a, -RADIUS), RADIUS)
    area = RADIUS**2 * (math.pi - math.acos(a / RADIUS)) + a * math.sqrt(RADIUS**2 - a * a)
    return area, -2.0 / 3.0 * (RADIUS**2 - a * a) ** 1.5


def _cylinder_reference(up: np.ndarray, depth: float) -> tuple:
    """Return f and the centroid (3,) from the centre in B, by adaptive quadrature in s."""
    across = math.hypot(up[0], up[1])

    def chord(s):
        return (depth - s * up[2]) / across

    breaks = sorted(np.clip([(depth - RADIUS * across) / up[2],
                             (depth + RADIUS * across) / up[2]], -HALF_HEIGHT, HALF_HEIGHT))

    def quad(fun):
        return integrate.quad(fun, -HALF_HEIGHT, HALF_HEIGHT, points=breaks, epsabs=1e-13,
                              epsrel=1e-13, limit=200)[0]

    volume = quad(lambda s: _segment(chord(s))[0])
    along = quad(lambda s: s * _segment(chord(s))[0])
    moment = quad(lambda s: _segment(chord(s))[1])
    centroid = np.array([up[0] / across * moment, up[1] / across * moment, along]) / volume
    return volume / (2.0 * HALF_HEIGHT * math.pi * RADIUS**2), centroid


def _wet(shape: int, c: np.ndarray, og: np.ndarray, level: float) -> np.ndarray:
    out = np.zeros(hydrostatics.WET_SIZE)
    hydrostatics.submerged(shape, RADIUS, HALF_HEIGHT, OFFSET, np.ascontiguousarray(c), og,
                           level, out)
    return out


def _poses(count: int):
    rng = np.random.default_rng(7)
    for rotation in Rotation.random(count, random_state=3):
        c = rotation.as_matrix()
        centre = np.array([0.3, -0.4, 20.0])                # world, m
        og = c.T @ centre - OFFSET
        yield c, og, centre, rng.uniform(-1.4, 1.4)


def test_the_cylinder_is_the_integral_of_its_sections():
    for c, og, centre, depth in _poses(60):
        wet = _wet(hydrostatics.CYLINDER, c, og, centre[2] + depth)
        fraction, centroid = _cylinder_reference(c[2], depth)
        assert wet[0] == pytest.approx(fraction, abs=QUADRATURE)
        np.testing.assert_allclose(wet[1:4], OFFSET + centroid, rtol=0, atol=QUADRATURE)


def test_the_sphere_is_its_cap():
    for c, og, centre, depth in _poses(6):
        wet = _wet(hydrostatics.SPHERE, c, og, centre[2] + depth)
        volume = integrate.quad(lambda z: math.pi * (RADIUS**2 - z * z), -RADIUS, depth,
                                epsabs=1e-13)[0]
        moment = integrate.quad(lambda z: z * math.pi * (RADIUS**2 - z * z), -RADIUS, depth,
                                epsabs=1e-13)[0]
        assert wet[0] == pytest.approx(volume / (4.0 / 3.0 * math.pi * RADIUS**3),
                                       abs=QUADRATURE)
        # the centroid lies on the vertical through the centre, at the cap's height
        np.testing.assert_allclose(wet[1:4], OFFSET + moment / volume * c[2], atol=QUADRATURE)
        np.testing.assert_array_equal(wet[7:], OFFSET)     # drag and inertia: the centre


def test_an_upright_cylinder_is_wet_to_its_draft():
    """Upright, the sections are whole discs: f is the wetted length over H, exactly."""
    c = np.eye(3)
    for draft in (0.0, 0.3, 1.0, 1.7, 2.0):
        wet = _wet(hydrostatics.CYLINDER, c, -OFFSET, -HALF_HEIGHT + draft)
        assert wet[0] == pytest.approx(draft / (2.0 * HALF_HEIGHT), abs=1e-15)
        if draft > 0.0:
            assert wet[3] == pytest.approx(OFFSET[2] - HALF_HEIGHT + 0.5 * draft, abs=1e-15)
            np.testing.assert_array_equal(wet[4:7], [wet[0], wet[0], 1.0])
            np.testing.assert_array_equal(wet[7:], wet[1:4])    # P is C_B, on the axis


@pytest.mark.parametrize('shape', [hydrostatics.SPHERE, hydrostatics.CYLINDER])
def test_a_submerged_buoy_is_wet_whole_exactly(shape):
    """The paper's buoy: f = w_i = 1 and C_B at the shape's centre, to the bit."""
    for c, og, centre, _ in _poses(5):
        wet = _wet(shape, c, og, centre[2] + 2.0 * RADIUS)
        np.testing.assert_array_equal(wet, np.concatenate([[1.0], OFFSET, np.ones(3), OFFSET]))
        dry = _wet(shape, c, og, centre[2] - 2.0 * RADIUS)
        assert dry[0] == 0.0 and np.all(dry[4:7] == 0.0)


def test_the_wetted_part_is_continuous_through_the_surface():
    """The fraction f rises with the level, from 0 to 1 at the shape's extremes, without jumps."""
    for shape in (hydrostatics.SPHERE, hydrostatics.CYLINDER):
        c = Rotation.from_euler('x', 0.3).as_matrix()
        og = c.T @ np.array([0.0, 0.0, 20.0]) - OFFSET
        levels = 20.0 + np.linspace(-2.5, 2.5, 2001)
        fractions = np.array([_wet(shape, c, og, level)[0] for level in levels])
        assert np.all(np.diff(fractions) >= 0.0)
        assert fractions[0] == 0.0 and fractions[-1] == 1.0
        # no jump: the steps are at most the largest slope df/dd, the largest waterplane
        # area over the volume, times the level step; the waterplane is at most pi R^2
        # (the sphere's equator) or pi R^2 / cos(0.3) (the tilted cylinder's ellipse)
        waterplane = math.pi * RADIUS**2 / math.cos(0.3)
        volume = (4.0 / 3.0 * RADIUS if shape == hydrostatics.SPHERE
                  else 2.0 * HALF_HEIGHT) * math.pi * RADIUS**2
        assert np.diff(fractions).max() <= waterplane / volume * (levels[1] - levels[0]) * (
            1.0 + 1e-9)
