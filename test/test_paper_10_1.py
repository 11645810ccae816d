"""
§10.1 of the paper: the elastic catenary, from config/paper_10_1_catenary.yaml.

A sphere of density 800 kg/m^3 (net buoyancy V = (rho_f - rho_0) V_0 g = 9245.7 N) on a
13 m line, pulled sideways by H = 1000 N.  At rest the line is Irvine's elastic catenary
(10.1)-(10.5) with the top forces (H, V).  The submerged weight per length that makes the
paper's analytic column come out is w = (50 - rho_f pi d^2 / 4) g = 480.83 N/m with
rho_f = 1025 kg/m^3 and g = 9.81 m/s^2: the 50 kg/m of the paper is the mass in air (see
test_catenary.py for the readings that do not reproduce it).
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

PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'paper_10_1_catenary.yaml'
# The paper's table, segments 1 (at the buoy) to 11 (at the anchor), N.
PAPER_LUMPED = np.array([9285.0, 8437.3, 7873.1, 7308.8, 6748.1, 6190.1, 5634.0, 5078.3,
                         4523.3, 3971.3, 3152.5])
PAPER_ANALYTIC = np.array([9017.2, 8452.7, 7888.7, 7325.4, 6762.9, 6201.5, 5641.4, 5083.2,
                           4527.4, 3975.2, 3428.2])


def build(**overrides) -> MooringModel:
    """Return the model of the §10.1 parameter file with flat-name overrides."""
    return MooringModel(parameter_files.load_system(PARAMS, overrides))


def irvine(model: MooringModel) -> dict:
    """Return Irvine's line: L0, EA, w, H, V and the span (a, b) of the §10.1 case."""
    cfg = model.config
    line = cfg.lines[0]
    area = math.pi / 4.0 * line.diameter[0] ** 2
    rho, g = cfg.water.density, cfg.water.gravity
    w = catenary.submerged_weight_per_length(line.mass_per_length[0], line.diameter[0],
                                             rho, g)
    buoyancy = (rho * cfg.buoy.volume - cfg.buoy.mass) * g
    length, ea = float(line.segment_length.sum()), float(line.youngs_modulus[0] * area)
    a, b = catenary.span(1000.0, buoyancy, length, ea, w)
    return {'L0': length, 'EA': ea, 'w': w, 'H': 1000.0, 'V': buoyancy, 'a': a, 'b': b}


def midpoint_tensions(line: dict, segments: int) -> np.ndarray:
    """Return Irvine's tension (10.5) at the segment midpoints, segment 1 at the buoy, N."""
    s = line['L0'] - (np.arange(segments) + 0.5) * line['L0'] / segments
    return catenary.tension(s, line['H'], line['V'], line['L0'], line['w'])


def static(model: MooringModel) -> outputs.Snapshot:
    """Return the static equilibrium snapshot of ``model``."""
    return outputs.snapshot(model, 0.0, equilibrium.solve(model).state)


def test_submerged_weight_reproduces_the_analytic_column():
    """The paper's analytic column is Irvine with w = 480.83 N/m: to its printed 0.1 N."""
    line = irvine(build())
    assert line['w'] == pytest.approx(480.83, abs=0.01)
    np.testing.assert_allclose(midpoint_tensions(line, 11), PAPER_ANALYTIC, atol=0.06)


@pytest.mark.parametrize('masses', [4, 10, 25])
def test_half_lumping_tensions_equal_irvine_at_segment_midpoints(masses):
    """
    With half lumping every segment's tension is Irvine's at its midpoint (0.01 %).

    Why it is exact: at rest, a segment's tension balances the loads on everything above
    it.  Its horizontal component is H (no horizontal load acts between the buoy and the
    anchor), its vertical one is V minus the weight hung above it.  With half lumping the
    masses above the midpoint of S_k carry exactly the line weight between the buoy and
    that midpoint, (k - 1/2) l w: the buoy itself carries the outer half of S_1.  So the
    tension is sqrt(H^2 + (V - w (L0 - s_mid))^2) = T(s_mid) of (10.5) whatever the number
    of masses and however the segments stretch; only the shape is discretised.  0.01 %
    leaves room for the static solve's residual (1e-6 of the loads) only.
    """
    model = build(**{'line.a1.masses': masses})
    snap = static(model)
    expected = midpoint_tensions(irvine(model), masses + 1)
    np.testing.assert_allclose(snap.lines['a1'].tensions, expected, rtol=1e-4)


def test_paper_lumping_reproduces_the_lumped_column():
    """
    With the paper's lumping (end masses of 1.5 segments) the lumped column comes out.

    Segment 1 comes out 3 % above and segment 11 8 % below the analytic values, as the
    paper reports.  Its interior values lie 0.2 % below the analytic ones where ours are
    exact (the paper: "at most 0.2 per cent"), so 0.3 % is the agreement its table allows.
    """
    tensions = static(build(**{'line.a1.lumping': 'paper'})).lines['a1'].tensions
    np.testing.assert_allclose(tensions, PAPER_LUMPED, rtol=3e-3)
    assert tensions[0] / PAPER_ANALYTIC[0] - 1.0 == pytest.approx(0.03, abs=0.005)
    assert tensions[-1] / PAPER_ANALYTIC[-1] - 1.0 == pytest.approx(-0.08, abs=0.005)


def profile_error(masses: int) -> float:
    """Return the largest distance (m) of the static nodes from Irvine's profile."""
    model = build(**{'line.a1.masses': masses})
    snap = static(model)
    line = irvine(model)
    nodes = snap.lines['a1'].nodes[::-1]            # anchor first
    s = np.linspace(0.0, line['L0'], masses + 2)
    x, z = catenary.profile(s, line['H'], line['V'], line['L0'], line['EA'], line['w'])
    return float(np.max(np.hypot(nodes[:, 0] - x, nodes[:, 2] - z)))


def test_node_positions_converge_to_irvine_at_second_order():
    """
    The nodes approach Irvine's profile with an error that shrinks like 1/n^2.

    Doubling the number of segments must divide the error by about 4: a ratio between
    3.5 and 4.5 shows second order (the third term of the series changes it by O(1/n)).
    """
    errors = [profile_error(n) for n in (9, 19, 39)]      # 10, 20 and 40 segments
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert errors[0] < 0.05, errors
    for ratio in ratios:
        assert 3.5 < ratio < 4.5, f'errors {errors}, ratios {ratios}'


def test_buoy_rests_at_the_top_of_irvines_catenary():
    """The static buoy position is the catenary span (a, b) to 1 cm at 10 masses."""
    model = build()
    line = irvine(model)
    snap = static(model)
    assert snap.position[0] == pytest.approx(line['a'], abs=0.01)
    assert snap.position[2] == pytest.approx(line['b'], abs=0.01)
    assert snap.position[1] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.slow
def test_dynamic_settle_from_the_unstretched_line_reaches_the_static_state():
    """
    Released straight and unstretched, the line is on the static solution at t = 400 s.

    As the paper did: 400 s of the coupled dynamics from the as-given start (line
    vertical, the sphere 13 m above the anchor).  Heave is damped by the structural
    damping within 100 s; the sway of the sphere on its line, damped by quadratic drag
    only, still swings by about 0.1 m at 400 s.  The paper compares visually (Fig. 4,
    "no noticeable difference"): 0.2 m, 1 % of the 21 m line, is below what that figure
    resolves; the tensions are within 0.5 % (the sway changes the line angle by 0.5 deg).
    """
    model = build()
    result = integrate.simulate(model, 400.0, model.initial_state(), t_eval=[400.0])
    assert result.status == 0, result.message
    settled = outputs.snapshot(model, 400.0, result.y[:, -1])
    rest = static(model)
    np.testing.assert_allclose(settled.lines['a1'].tensions, rest.lines['a1'].tensions,
                               rtol=5e-3)
    assert np.linalg.norm(settled.position - rest.position) < 0.2
