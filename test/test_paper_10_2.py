"""
§10.2 of the paper: a sphere and three mooring lines, from config/paper_10_2_three_lines.yaml.

A sphere of density 500 kg/m^3 on three symmetric 13 m lines anchored 12 m from the axis.
At rest each line is Irvine's elastic catenary with V = (rho_f V_0 - M_0) g / 3 at the
top and the horizontal force H that makes the span 12 m: H = 685.15 N (paper).  With
E = 1e6 Pa the lines stretch to about six times their length, so the discretisation
shows in H; it converges at second order in the number of masses.
"""
import math
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import catenary
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.assembly import MooringModel

pytestmark = pytest.mark.model

PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'paper_10_2_three_lines.yaml'
LINES = ('a1', 'a2', 'a3')
PAPER_H = 685.15   # N


def build(masses: int = 10, lumping: str = 'half') -> MooringModel:
    """Return the §10.2 model with ``masses`` per line and the given lumping."""
    overrides = {}
    for name in LINES:
        overrides[f'line.{name}.masses'] = masses
        overrides[f'line.{name}.lumping'] = lumping
    return MooringModel(parameter_files.load_system(PARAMS, overrides))


def irvine(model: MooringModel) -> dict:
    """Return L0, EA, w, V and Irvine's H for one line of the §10.2 case."""
    cfg = model.config
    line = cfg.lines[0]
    rho, g = cfg.water.density, cfg.water.gravity
    w = catenary.submerged_weight_per_length(line.mass_per_length[0], line.diameter[0],
                                             rho, g)
    ea = float(line.youngs_modulus[0] * math.pi / 4.0 * line.diameter[0] ** 2)
    length = float(line.segment_length.sum())
    v = (rho * cfg.buoy.volume - cfg.buoy.mass) * g / 3.0
    return {'L0': length, 'EA': ea, 'w': w, 'V': v,
            'H': catenary.solve_horizontal_force(12.0, v, length, ea, w)}


def static(model: MooringModel) -> outputs.Snapshot:
    """Return the static equilibrium snapshot of ``model``."""
    return outputs.snapshot(model, 0.0, equilibrium.solve(model).state)


def horizontal_forces(snap: outputs.Snapshot) -> np.ndarray:
    """Return the horizontal force H of each line on the buoy, N."""
    return np.array([np.hypot(*snap.lines[name].fairlead_force[:2]) for name in LINES])


def test_irvine_gives_the_papers_h():
    """Irvine's H for a 12 m span is the paper's 685.15 N (to its printed 0.01 N)."""
    assert irvine(build())['H'] == pytest.approx(PAPER_H, abs=0.005)


def test_h_within_0_2_percent_at_10_masses_and_second_order():
    """
    With half lumping H is within 0.2 % of 685.15 N at 10 masses and converges at 2nd order.

    The error against Irvine's H must fall by about 4 for each doubling of the masses;
    between 3 and 5 (the leading term dominates from 10 masses on).
    """
    exact = irvine(build())['H']
    values = {n: horizontal_forces(static(build(n))) for n in (10, 20, 40)}
    assert abs(values[10][0] / PAPER_H - 1.0) < 2e-3, values[10]
    errors = [abs(values[n][0] - exact) for n in (10, 20, 40)]
    for coarse, fine in zip(errors, errors[1:]):
        assert 3.0 < coarse / fine < 5.0, f'H errors {errors} N'


def test_paper_lumping_gives_a_lower_h():
    """
    With the paper's lumping (end masses of 1.5 segments) H is lower: by 0.9 % at 10 masses.

    Measured here: 679.13 N, 6.0 N below Irvine, against 0.64 N above with half lumping.
    The test pins the sign and the size (0.5 % to 1.5 %) of that difference.
    """
    paper = horizontal_forces(static(build(lumping='paper')))[0]
    half = horizontal_forces(static(build()))[0]
    assert paper < half
    assert 5e-3 < 1.0 - paper / PAPER_H < 1.5e-2, paper


def test_three_lines_identical_and_buoy_on_the_axis():
    """
    At rest the three lines are the same line turned by 120 deg, and G is on the axis.

    To the convergence of the static solve (its 1e-12 tolerances on steps and residuals
    leave about 1e-9 relative on the tensions; 1e-8 allows for the conditioning).
    """
    snap = static(build())
    tensions = np.array([snap.lines[name].tensions for name in LINES])
    np.testing.assert_allclose(tensions[1:], tensions[[0, 0]], rtol=1e-8)
    assert np.hypot(*snap.position[:2]) < 1e-6
    np.testing.assert_allclose(horizontal_forces(snap), horizontal_forces(snap)[0],
                               rtol=1e-8)


def test_profiles_lie_on_the_elastic_catenary():
    """
    Each line's nodes lie on Irvine's profile for (H, V) of the lumped model: within 2 cm.

    The discretisation error of the node positions at 10 masses on these 80 m lines,
    second order like §10.1's (see test_paper_10_1.py); 2 cm is 0.03 % of the length.
    """
    model = build()
    snap = static(model)
    line = irvine(model)
    h = horizontal_forces(snap)[0]
    s = np.linspace(0.0, line['L0'], 12)
    x, z = catenary.profile(s, h, line['V'], line['L0'], line['EA'], line['w'])
    for name, end in zip(LINES, model.config.lines):
        nodes = snap.lines[name].nodes[::-1]
        radial = np.hypot(*(nodes[:, :2] - end.end_point[:2]).T)
        assert np.max(np.hypot(radial - x, nodes[:, 2] - z)) < 0.02


@pytest.mark.needs_jit
def test_released_sphere_rises_vertically_with_identical_lines():
    """
    Released from rest with the lines unstretched, the sphere rises on the axis.

    Over the first 20 s, while G rises by more than 20 m: G stays on the vertical axis and
    the three lines carry the same tensions.  Nothing breaks the symmetry but round-off,
    which the adaptive steps of a violent release amplify to about 1e-7 m at 5 s; 1e-5 m
    (1e-6 of the rise) and 1e-5 relative on the tensions bound that with room.
    """
    model = build()
    result = integrate.simulate(model, 20.0, model.initial_state(), t_eval=[5.0, 20.0])
    assert result.status == 0, result.message
    for k, t in enumerate(result.t):
        snap = outputs.snapshot(model, t, result.y[:, k])
        assert np.hypot(*snap.position[:2]) < 1e-5, (t, snap.position)
        tensions = np.array([snap.lines[name].tensions for name in LINES])
        np.testing.assert_allclose(tensions[1:], tensions[[0, 0]], rtol=1e-5, atol=1e-3)
    assert snap.position[2] > 5.5
