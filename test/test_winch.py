"""
Winches (model/winch.py): a line's unstretched length changed at run time.

Checks: a winch-scaled line is the same model as a line configured at that length; the
line's mass is length out x mass per length at all times; paying out at rest moves the
equilibrium onto Irvine's elastic catenary of the new length (§10.1's case and
tolerances, test_paper_10_1.py); hauling in slowly follows the quasi-static tensions;
the limits clamp and a non-finite target is refused.
"""
import math
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model import catenary
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import winch
from buoy_mooring_ros.model.assembly import MooringModel

pytestmark = pytest.mark.model

CONFIG = Path(__file__).resolve().parents[1] / 'config'
PAPER_10_1 = CONFIG / 'paper_10_1_catenary.yaml'
DEFAULT = CONFIG / 'default.yaml'


def build(path: Path = PAPER_10_1, **overrides) -> MooringModel:
    """Return the model of a parameter file with flat-name overrides."""
    return MooringModel(parameter_files.load_system(path, overrides))


def pay_out(model: MooringModel, line: int, new_length: float, speed: float) -> float:
    """Ramp ``line`` from its configured length to ``new_length`` from t = 0; return t_b (s)."""
    length = float(model.layout.line_length[line])
    duration = abs(new_length - length) / speed
    model.set_winch(line, [length, 0.0, math.copysign(speed, new_length - length), duration])
    return duration


def test_scaled_line_is_the_line_configured_at_that_length():
    """
    A line winched from 13 m to 14 m is the line configured at 14 m.

    At the same state it gives the same derivative: the same physics (springs, weights,
    drag, fluid inertia, mass blocks, buoy masses), so to rounding (1e-12 of the largest
    rate).
    """
    wound = build(**{'waves.components': [0.5, 6.0, 0.0, 0.0], 'current': [0.2, 0.1, 0.0]})
    t_b = pay_out(wound, 0, 14.0, 0.5)
    direct = build(**{'line.a1.length': 14.0, 'waves.components': [0.5, 6.0, 0.0, 0.0],
                      'current': [0.2, 0.1, 0.0]})
    rng = np.random.default_rng(3)
    y = direct.initial_state()
    y[direct.n_q:] = rng.normal(0.0, 0.3, direct.n_u)        # moving buoy and line
    y[wound.n_orientation + 3:direct.n_q] *= 1.02             # stretched segments
    expected = direct.rhs(t_b + 1.0, y)
    got = wound.rhs(t_b + 1.0, y)
    np.testing.assert_allclose(got, expected, rtol=0.0, atol=1e-12 * np.abs(expected).max())


@pytest.mark.parametrize('lumping', ['half', 'paper'])
def test_line_mass_is_length_out_times_mass_per_length(lumping):
    """
    The line's mass is L(t) x 50 kg/m at all times.

    The lumped masses of the line (buoy share, masses, end share) sum to it at every
    time of a pay-out, and the buoy's translational mass carries the share at P_0: both
    exact up to rounding (1e-12).
    """
    model = build(**{'line.a1.lumping': lumping})
    t_b = pay_out(model, 0, 16.0, 0.4)
    base_buoy = model.buoy.translational_mass[0] - model.layout.point_mass[0]
    for t in np.linspace(-1.0, t_b + 1.0, 9):
        length = model.line_lengths(t)[0]
        layout = model.layout_at(t)
        assert length == pytest.approx(min(max(13.0 + 0.4 * t, 13.0), 16.0), rel=1e-12)
        assert layout.point_mass.sum() == pytest.approx(50.0 * length, rel=1e-12)
        assert model.work.scaled.buoy_mass[6] == pytest.approx(
            base_buoy + layout.point_mass[0], rel=1e-12)


def test_paying_out_moves_the_equilibrium_onto_irvine_for_the_new_length():
    """
    §10.1's line paid out from 13 m to 15 m rests on Irvine's catenary of 15 m.

    Tolerances of test_paper_10_1.py: with half lumping each segment tension is
    Irvine's at its midpoint (exact; 0.01 % for the solve's residual) and the buoy sits
    at the catenary's span to 1 cm (10 masses).
    """
    model = build()
    t_b = pay_out(model, 0, 15.0, 0.5)
    rest = equilibrium.solve(model, t=t_b)
    snap = outputs.snapshot(model, t_b, rest.state)
    line = model.config.lines[0]
    cfg = model.config
    w = catenary.submerged_weight_per_length(line.mass_per_length[0], line.diameter[0],
                                             cfg.water.density, cfg.water.gravity)
    ea = line.youngs_modulus[0] * math.pi / 4.0 * line.diameter[0] ** 2
    buoyancy = (cfg.water.density * cfg.buoy.volume - cfg.buoy.mass) * cfg.water.gravity
    s = 15.0 - (np.arange(11) + 0.5) * 15.0 / 11
    np.testing.assert_allclose(snap.lines['a1'].tensions,
                               catenary.tension(s, 1000.0, buoyancy, 15.0, w), rtol=1e-4)
    a, b = catenary.span(1000.0, buoyancy, 15.0, ea, w)
    assert snap.position[0] == pytest.approx(a, abs=0.01)
    assert snap.position[2] == pytest.approx(b, abs=0.01)


@pytest.mark.needs_jit
def test_hauling_in_follows_the_quasi_static_tensions():
    """
    default.yaml in calm water: line a1 hauled in from 20 m to 19.7 m at 2 mm/s.

    The top tension of a1 rises along the quasi-static curve (static solves at L(t)).
    Tolerance from the dynamics it leaves out.  The ramp's start is a velocity step: the
    quasi-static buoy starts surging at v_x = 2.1 mm/s, which rings the surge mode
    (period 8.5 s, omega = 0.74 rad/s, weakly damped) with a force amplitude of about
    m omega v_x = 2518 kg x 0.74 x 2.1e-3 = 4 N (m with the added mass; measured 50 N
    at 10 times this speed); the damping C^S = 5 N s/m of segments shortening at v / 11
    adds 1e-3 N.  So 1 % of the 810-850 N tensions (8 N), while the tension rises by
    more than 4 % (the check has teeth).
    """
    model = build(DEFAULT, **{'waves.components': [], 'current': [0.0, 0.0, 0.0]})
    y0 = equilibrium.solve(model).state
    t_b = pay_out(model, 0, 19.7, 0.002)
    times = np.linspace(0.0, t_b, 6)[1:]
    result = integrate.simulate(model, t_b, y0, t_eval=times)
    assert result.status == 0, result.message
    top = [outputs.snapshot(model, 0.0, y0).lines['a1'].tensions[0]]
    for t, y in zip(times, result.y.T):
        quasi = outputs.snapshot(model, t, equilibrium.solve(model, y_guess=y, t=t).state)
        dynamic = outputs.snapshot(model, t, y)
        top.append(quasi.lines['a1'].tensions[0])
        assert dynamic.lines['a1'].tensions[0] == pytest.approx(top[-1], rel=0.01)
    assert np.all(np.diff(top) > 0.0)
    assert top[-1] - top[0] > 0.04 * top[0]


def test_winch_limits_clamp_and_non_finite_targets_are_refused():
    """A target beyond the limits is clamped with a warning; NaN and inf change nothing."""
    w = winch.Winch(13.0, winch.WinchLimits(speed=0.5, min_length=10.0, max_length=20.0))
    target, warning = w.set_target(0.0, 25.0)
    assert target == 20.0 and 'outside the winch limits' in warning
    assert w.length(10.0) == pytest.approx(18.0) and w.length(100.0) == pytest.approx(20.0)
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(ValueError, match='finite'):
            w.set_target(30.0, bad)
    assert w.length(100.0) == pytest.approx(20.0)
    target, warning = w.set_target(100.0, 1.0)
    assert target == 10.0 and warning
    assert w.length(100.0 + 20.0) == pytest.approx(10.0)
    assert np.all(np.isfinite(w.ramp))


def test_winch_target_in_the_parameter_file():
    """
    line.<name>.winch_target heads from length for the target from t = 0.

    The offline command's ``--set`` and the node read it the same way; a target beyond
    the limits, or limits that exclude the initial length, are refused naming the
    parameter.
    """
    model = build(**{'line.a1.winch_target': 14.0, 'line.a1.winch_speed': 0.5})
    assert model.line_lengths(0.0)[0] == 13.0
    assert model.line_lengths(1.0)[0] == pytest.approx(13.5, rel=1e-12)
    assert model.line_lengths(10.0)[0] == pytest.approx(14.0, rel=1e-12)
    assert build().line_lengths(10.0)[0] == 13.0
    with pytest.raises(schema.ConfigError, match=r'line\.a1\.winch_target: must be within'):
        build(**{'line.a1.winch_target': 30.0})
    with pytest.raises(schema.ConfigError, match=r'line\.a1\.winch_min_length'):
        build(**{'line.a1.winch_min_length': 14.0})
    with pytest.raises(schema.ConfigError, match=r'line\.a1\.winch_max_length'):
        build(**{'line.a1.winch_max_length': 12.0})
