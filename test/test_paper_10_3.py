"""
§10.3 of the paper: single-point mooring of a sphere in waves (paper_10_3_sphere_in_waves.yaml).

A sphere (diameter 1.5 m, 1611 kg, added mass 907 kg) on one vertical 20 m line
(EA = 5.0e4 N) in 25 m of water, under a Stokes wave of period 5 s and amplitude 0.1 m.
The paper shows the tension at the buoy as "regular (non-chaotic)" with a "beating
pattern" (Fig. 7, after Tjavaras et al. 1998, Fig. 9) and gives no numbers.  Here the run
starts in still-water static equilibrium with the waves on at t = 0, and the beating is
read as what that start makes of a linear heave oscillator driven above its resonance:

* static tension: the net buoyancy B = (rho_f V_0 - M_0) g = 1965.2 N; Fig. 7's
  "normalised" tension is T / B (docs/model.md, "Where the paper is ambiguous");
* natural heave period T_n = 2 pi sqrt(M / k) = 6.307 s with k = EA / L_0 (the segment
  springs in series) and M = M_0 + A_33 + the line's share; the wave period T = 5 s;
* the forced heave follows the vertical fluid acceleration at G; started at rest, the
  free oscillation at T_n starts with the same amplitude and opposite sign, so the two
  beat with the period 1 / (1/T - 1/T_n) = 24.1 s, the envelope growing from zero at
  t = 0 to twice the forced amplitude half a beat later.

Measured (10 masses, RK45 at rtol 1e-6): T / B between 0.644 (t = 12.5 s) and 1.340
(t = 9.75 s) over 60 s, the same extremes as over 120 s (the free part decays with
sigma = 0.011 1/s); fitted periods 5.02 s and 6.29 s over 25 s, where a 120 s FFT showed
peaks at 5.00 s and 6.32 s.  The run here uses the configured method (auto: ROS34PW2)
at rtol = atol = 1e-5, tighter than the default 5e-5.  The figures below were measured
with ROS2 at 1e-5, whose tension is within 0.07 % rms of RK45's at 1e-6 and whose every
fitted number agrees with RK45's to 0.2 %; ROS34PW2 is closer to RK45 still
(test_rosenbrock.py).  ROS2 at 1e-4 errs by 0.6 % rms, which moves the fitted forced
amplitude by 1.8 %, to 3.8 % above the linear one (bound: 5 %).
"""
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import optimize

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model.assembly import MooringModel

pytestmark = pytest.mark.model

PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'paper_10_3_sphere_in_waves.yaml'
# Simulated time of the dynamic run, s: one beat period (24.1 s), so that the relative
# phase of the two components goes once round and the first, largest beat is included.
RUN_TIME = 25.0
SAMPLE = 0.05       # s, output interval (a hundred samples per wave period)
TOLERANCE = 1e-5    # rtol and atol of the dynamic run (see the module docstring)


def build() -> MooringModel:
    """Return the model of the §10.3 parameter file."""
    return MooringModel(parameter_files.load_system(PARAMS))


def net_buoyancy(model: MooringModel) -> float:
    """Return the buoy's net buoyancy (rho_f V_0 - M_0) g, N."""
    cfg = model.config
    return (cfg.water.density * cfg.buoy.volume - cfg.buoy.mass) * cfg.water.gravity


def heave_oscillator(model: MooringModel, snap: outputs.Snapshot) -> dict:
    """
    Return the linear heave oscillator of the static state ``snap``.

    ``k`` (N/m): the segment springs E A_0 / l_k in series, i.e. EA / L_0, the heave
    stiffness of a vertical taut line.  ``mass`` (kg): the buoy's translational mass along
    b_3 (M_0, the line mass lumped at P_0 and A_33) plus each lumped mass weighted by the
    square of its share of the buoy's displacement, z_j / z_G (a uniformly stretching
    line; Rayleigh's m_line / 3, 0.6 kg).  The line has no axial added mass (C_a,t = 0).
    ``period`` (s): 2 pi sqrt(mass / k).
    """
    layout = model.layout
    k = 1.0 / np.sum(1.0 / layout.stiffness[layout.is_segment])
    heights = snap.lines['a1'].nodes[1:-1, 2]
    share = heights / snap.position[2]
    mass = model.buoy.translational_mass[2] + np.sum(
        layout.point_mass[layout.mass_index] * share**2)
    return {'k': k, 'mass': mass, 'period': 2.0 * math.pi * math.sqrt(mass / k)}


def forced_amplitude(model: MooringModel, snap: outputs.Snapshot, heave: dict) -> float:
    """
    Return the linear wave-frequency amplitude of T / B at the buoy.

    The vertical fluid acceleration at G, (H/2) omega^2 sinh(k z_G) / sinh(k h) of the
    linear wave, drives the buoy through its fluid inertia (rho_f V_0 + A_33) (8.10); the
    heave amplitude is that force over |k_line - M omega^2| and the tension amplitude k_line
    times it.  Drag and the second-order wave terms are left out.
    """
    cfg = model.config
    height, period = cfg.waves.components[0][:2]
    omega = 2.0 * math.pi / period
    depth = cfg.water.depth
    wave_number = waves.wave_number(period, depth, cfg.water.gravity)
    acceleration = (0.5 * height * omega**2 * math.sinh(wave_number * snap.position[2])
                    / math.sinh(wave_number * depth))
    force = model.buoy.fluid_inertia[2] * acceleration
    heave_amplitude = force / abs(heave['k'] - heave['mass'] * omega**2)
    return heave['k'] * heave_amplitude / net_buoyancy(model)


def beating(t, c, a_w, b_w, omega_w, a_n, b_n, omega_n, sigma):
    """Return c + the wave-frequency sinusoid + the decaying free sinusoid at ``t`` (s)."""
    return (c + a_w * np.cos(omega_w * t) + b_w * np.sin(omega_w * t)
            + np.exp(-sigma * t) * (a_n * np.cos(omega_n * t) + b_n * np.sin(omega_n * t)))


def fit_beating(t: np.ndarray, y: np.ndarray, wave_period: float,
                natural_period: float) -> dict:
    """
    Fit :func:`beating` to ``y(t)`` by least squares, both frequencies free.

    The periods only seed the fit.  Returns both periods (s), both amplitudes (the free
    one at t = 0), the cosine coefficients, the decay rate sigma (1/s), the mean and the
    rms and largest residuals.
    """
    start = [1.0, 0.0, 0.0, 2.0 * math.pi / wave_period, 0.0, 0.0,
             2.0 * math.pi / natural_period, 0.0]
    p, _ = optimize.curve_fit(beating, t, y, p0=start)
    residual = y - beating(t, *p)
    c, a_w, b_w, omega_w, a_n, b_n, omega_n, sigma = p
    return {'wave_period': 2.0 * math.pi / omega_w, 'natural_period': 2.0 * math.pi / omega_n,
            'wave_amplitude': math.hypot(a_w, b_w), 'natural_amplitude': math.hypot(a_n, b_n),
            'wave_cos': a_w, 'natural_cos': a_n, 'sigma': sigma, 'mean': c,
            'rms': float(residual.std()), 'worst': float(np.abs(residual).max())}


def static(model: MooringModel) -> tuple:
    """Return the static equilibrium (state, residual) and its snapshot."""
    solution = equilibrium.solve(model)
    return solution, outputs.snapshot(model, 0.0, solution.state)


@pytest.fixture(scope='module')
def response() -> dict:
    """
    Run RUN_TIME s from the static state with the waves on at t = 0; return T / B.

    About 15 s of wall time on a loaded 2-core machine with ROS2 (RK45: 20 s).
    """
    model = build()
    solution, snap = static(model)
    times = np.arange(0.0, RUN_TIME + 0.5 * SAMPLE, SAMPLE)
    result = integrate.simulate(model, RUN_TIME, solution.state, t_eval=times,
                                rtol=TOLERANCE, atol=TOLERANCE)
    assert result.status == 0, result.message
    tension = np.array([outputs.snapshot(model, t, result.y[:, k]).lines['a1'].tensions[0]
                        for k, t in enumerate(result.t)])
    heave = heave_oscillator(model, snap)
    return {'t': result.t, 'T': tension / net_buoyancy(model), 'heave': heave,
            'forced': forced_amplitude(model, snap, heave),
            'fit': fit_beating(result.t, tension / net_buoyancy(model), 5.0,
                               heave['period'])}


def test_static_tension_is_the_net_buoyancy():
    """
    At rest the line carries the net buoyancy less the line weight above each segment.

    Segment k (1 at the buoy) holds B - w l (k - 1/2): with half lumping the buoy carries
    the outer half of S_1.  B = 1965.19 N and T_1 = 1965.10 N (w l / 2 = 0.08 N, 4e-5 of
    B).  The balance at every point holds to the solve's force residual (4e-11 N measured),
    so the tensions may differ from these by 11 residuals and a 1e-12 relative round-off.
    """
    model = build()
    solution, snap = static(model)
    buoyancy = net_buoyancy(model)
    assert buoyancy == pytest.approx(1965.19, abs=0.01)
    cfg = model.config
    line = cfg.lines[0]
    w = (line.mass_per_length[0] - cfg.water.density * math.pi / 4.0 * line.diameter[0]**2
         ) * cfg.water.gravity
    length = line.segment_length[0]
    expected = buoyancy - w * length * (np.arange(line.masses + 1) + 0.5)
    tolerance = (line.masses + 1) * solution.residual + 1e-12 * buoyancy
    np.testing.assert_allclose(snap.lines['a1'].tensions, expected, rtol=0.0, atol=tolerance)
    assert snap.lines['a1'].tensions[0] / buoyancy == pytest.approx(1.0, abs=5e-5)


def test_natural_heave_period_of_the_line():
    """
    The heave oscillator is k = EA / L_0 = 2500 N/m and M = 2518.6 kg: T_n = 6.307 s.

    A check of the numbers the dynamic tests compare with (EA = 49 997 N, M_0 + A_33 =
    2518 kg, 0.08 kg of line at P_0, 0.52 kg for the moving lumped masses), to 0.1 %.
    """
    model = build()
    _, snap = static(model)
    heave = heave_oscillator(model, snap)
    assert heave['k'] == pytest.approx(2500.0, rel=1e-3)
    assert heave['mass'] == pytest.approx(2518.6, rel=1e-3)
    assert heave['period'] == pytest.approx(6.307, rel=1e-3)


def test_tension_holds_the_wave_and_the_natural_heave_periods(response):
    """
    Over one beat (25 s) T / B is two sinusoids at 5 s and at the natural heave period.

    Least squares with both frequencies free (a sinusoid, and a decaying one for the free
    oscillation) leaves an rms residual of 1 % of the amplitude (measured 1.8e-3): the
    response is regular.  Fitted: 5.023 s and 6.289 s (predicted 6.307 s), sigma 0.011 1/s.
    The fitted periods move by up to 0.5 % with the window (5.014 to 5.023 s and 6.26 to
    6.32 s over 0-15 ... 0-60 s), because the response is not exactly that: quadratic drag
    damps it by an amount that depends on the phase of the beat, and the buoy's slow surge
    (+-0.35 m, a 30 s pendulum) shifts the wave phase at G by up to 0.06 rad.  1 % bounds
    that and is 25 times finer than the 26 % between the periods.
    """
    fit = response['fit']
    assert fit['wave_period'] == pytest.approx(5.0, rel=0.01), fit
    assert fit['natural_period'] == pytest.approx(response['heave']['period'], rel=0.01), fit
    assert fit['rms'] < 0.025 * fit['wave_amplitude'], fit
    assert 0.0 < fit['sigma'] < 0.05, fit


def test_forced_tension_is_the_linear_heave_response(response):
    """
    The wave-frequency part of T / B has the amplitude of linear heave theory: 0.187.

    The fit gives 0.191 (+2.2 %).  Its cosine coefficient carries it (a crest over G at
    t = 0 with the heave above resonance, in phase with the crest).  5 % allows for drag
    and the second-order wave, both left out of the prediction.
    """
    fit = response['fit']
    assert fit['wave_amplitude'] == pytest.approx(response['forced'], rel=0.05), fit
    assert fit['wave_cos'] > 0.95 * fit['wave_amplitude'], fit


def test_beating_from_rest_and_its_extremes(response):
    """
    The free oscillation starts equal and opposite to the forced one: the beat is full.

    Started at rest in equilibrium, T / B = 1 + A (cos(omega t) - cos(omega_n t)) to first
    order; fitted: the free amplitude at t = 0 within 1.2 % of the forced one (allowed:
    10 %) and of opposite sign.  So T / B swings least near t = 0 (by 0.27 over the first
    5 s) and most half a beat later (12 s): between 1 -+ A (1 + exp(-sigma 12 s)) = 0.650
    and 1.350 with the linear A and the fitted sigma; simulated 0.644 and 1.340, the
    extremes of the whole 120 s record.  0.03 allows for the 2 % in A and the drag's
    nonlinearity.
    """
    fit = response['fit']
    t, tension = response['t'], response['T']
    assert fit['natural_amplitude'] == pytest.approx(fit['wave_amplitude'], rel=0.1), fit
    assert fit['natural_cos'] < -0.9 * fit['natural_amplitude'], fit
    half_beat = 0.5 / (1.0 / fit['wave_period'] - 1.0 / fit['natural_period'])
    swing = response['forced'] * (1.0 + math.exp(-fit['sigma'] * half_beat))
    assert tension.max() == pytest.approx(1.0 + swing, abs=0.03), (t[tension.argmax()], swing)
    assert tension.min() == pytest.approx(1.0 - swing, abs=0.03), (t[tension.argmin()], swing)
    first = t < 5.0
    assert np.ptp(tension[first]) < 0.5 * np.ptp(tension), np.ptp(tension[first])
