"""
§11 of the paper: three lines in waves, from config/paper_11_three_lines_in_waves.yaml.

The sphere and lines of §10.3 on three 20 m lines, anchored 12 m from the axis at 120 deg
(a1 on +x), released from rest at h = 16 m with the lines straight and unstretched, in a
Stokes wave of period 5 s and amplitude 0.25 m travelling towards +x.  The paper (Fig. 8):
"From symmetry, the tensions in lines P_0A_2 and P_0A_3 are the same.  The tension in line
P_0A_1 which lies in the plane normal to the wave front is generally higher."

What is symmetric: the mirror y -> -y maps the anchors of a2 and a3 onto each other and
a1's onto itself, and leaves the wave (it depends on x, z and t only, with no y velocity)
and the start unchanged.  So the buoy stays in the x-z plane, a1 in that plane, and a3 is
a2 mirrored, for all time; the lines are attached at G and C_omega = 0, so nothing turns
the buoy.  The 120 deg symmetry is broken by the wave: a1 and a2 differ.

The response to this start locks into a state that repeats every two wave periods (a
subharmonic at 10 s beside the 5 s line: the linear surge period of the static state,
2 pi sqrt(M / (1.5 (k cos^2 + T / L sin^2 of the line angle))), is 8.6 s, near twice the
wave period), and another start may lock into another state; so line a1 is compared with
a2 by statistics of the tension at the buoy (segment 1) over 20-40 s, after the release
transient, not by their time series.  20 s is four wave periods and two periods of the
period-doubled state, so the DFT bins of that window fall on the harmonics of 10 s.
"""
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.assembly import MooringModel

pytestmark = pytest.mark.model

PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'paper_11_three_lines_in_waves.yaml'
LINES = ('a1', 'a2', 'a3')
WAVE_PERIOD = 5.0   # s
RUN_TIME = 40.0     # s simulated
SETTLE = 20.0       # s of release transient left out of the statistics
SAMPLE = 0.05       # s, output interval


def build() -> MooringModel:
    """Return the model of the §11 parameter file."""
    return MooringModel(parameter_files.load_system(PARAMS))


@pytest.fixture(scope='module')
def run() -> dict:
    """
    Release the sphere from the file's start and sample the run every SAMPLE s.

    With the file's integrator settings (auto: ROS34PW2, rtol 5e-5, about 10 s wall); the
    statistics below were measured with ROS2 at rtol 1e-4 and RK45 at 1e-6, which agree
    to 0.5 %.  Returns
    ``t`` (K,), ``tensions`` (K, 3, n + 1) N, ``nodes`` (K, 3, n + 2, 3) m, ``position``
    (K, 3) m and ``orientation`` (K, 4) of the buoy, world frame.
    """
    model = build()
    times = np.arange(0.0, RUN_TIME + 0.5 * SAMPLE, SAMPLE)
    result = integrate.simulate(model, RUN_TIME, model.initial_state(), t_eval=times)
    assert result.status == 0, result.message
    snaps = [outputs.snapshot(model, t, result.y[:, k]) for k, t in enumerate(result.t)]
    return {'t': result.t,
            'tensions': np.array([[s.lines[n].tensions for n in LINES] for s in snaps]),
            'nodes': np.array([[s.lines[n].nodes for n in LINES] for s in snaps]),
            'position': np.array([s.position for s in snaps]),
            'orientation': np.array([s.orientation for s in snaps])}


def window(run: dict, values: np.ndarray) -> np.ndarray:
    """Return the rows of ``values`` (K, ...) sampled in [SETTLE, RUN_TIME)."""
    inside = (run['t'] > SETTLE - 0.5 * SAMPLE) & (run['t'] < RUN_TIME - 0.5 * SAMPLE)
    return values[inside]


def at_buoy(run: dict) -> np.ndarray:
    """Return the tensions at the buoy (segment 1) over the window, (K', 3) N."""
    return window(run, run['tensions'])[:, :, 0]


def spectrum(tension: np.ndarray) -> tuple:
    """Return the frequencies (Hz) and amplitudes (N) of the DFT of each column."""
    amplitudes = np.abs(np.fft.rfft(tension - tension.mean(0), axis=0)) * 2.0 / len(tension)
    return np.fft.rfftfreq(len(tension), SAMPLE), amplitudes


@pytest.mark.slow
def test_lines_2_and_3_are_mirror_images(run):
    """
    a3 is a2 mirrored in the x-z plane, to round-off, through release, slack and waves.

    Measured over the 40 s with ROS2 at rtol 1e-4: |T_2 - T_3| at most 2e-10 N (1e-13 of
    the largest tension), nodes mirrored to 2e-14 m, the buoy off y = 0 by 2e-15 m and
    turned by 4e-16 rad (the implicit solves mix the coordinates).
    With RK45 at rtol 1e-6: 5e-9 N typically but 1.5e-5 N (8.5e-9 of the largest
    tension) at 39.9 s, when all of a1 is slack and snaps taut; at rtol 1e-8 1.4e-7 N.
    That is round-off amplified by the snaps, not integration error, which is mirror
    symmetric itself: from rtol 1e-6 to 1e-8 a2's tension moves by 1e-4 N and a1's by
    1.9 N at 40 s, while a2 - a3 stays near 1e-8 N.  The bounds are a hundred times RK45's
    worst: 1e-6 of the largest tension, 1e-8 m, 1e-12 m and rad; a real asymmetry would
    be of the size of the a1 - a2 differences, hundreds of N.  (A violent start breaks
    the bounds: with the wave phase shifted by 90 deg all three lines go slack together at
    20, 25 and 30 s, each snap multiplies a2 - a3 by 300 to 10 000, and RK45 at 1e-6
    reaches 2.3 N at 32 s.)
    """
    tensions, nodes = run['tensions'], run['nodes']
    worst = np.abs(tensions[:, 1] - tensions[:, 2]).max()
    assert worst < 1e-6 * tensions.max(), worst
    mirrored = nodes[:, 2] * np.array([1.0, -1.0, 1.0])
    assert np.abs(nodes[:, 1] - mirrored).max() < 1e-8
    assert np.abs(run['position'][:, 1]).max() < 1e-12
    assert np.abs(nodes[:, 0, :, 1]).max() < 1e-12
    assert np.abs(run['orientation'][:, :3]).max() < 1e-12


@pytest.mark.slow
def test_mean_tensions_are_the_static_share_less_the_drift(run):
    """
    On average each line carries about its static tension, 811.2 N; a1 a little less.

    The mean vertical forces balance the net buoyancy (the mean accelerations and fluid
    inertia vanish over whole wave periods), so the wave adds oscillation rather than
    mean tension.  The mean drift force pushes the buoy down-wave, towards A1 (mean x =
    +0.008 m over 20-40 s), which slackens a1 and stretches a2 and a3: 803 N (-1.0 %)
    against 821 N (+1.2 %).  The bound, 10 %, and the order a1 < a2 also hold from the
    90 deg shifted start, whose larger motion drifts by 0.14 m (a1 747 N, -8 %; a2 811 N).
    So the paper's "generally higher" for a1 is in its peaks and range, not its mean.
    """
    model = build()
    snap = outputs.snapshot(model, 0.0, equilibrium.solve(model).state)
    static = snap.lines['a1'].tensions[0]
    assert static == pytest.approx(811.2, abs=0.1)
    means = at_buoy(run).mean(0)
    np.testing.assert_allclose(means, static, rtol=0.1)
    assert means[0] < means[1], means
    assert window(run, run['position'])[:, 0].mean() > 0.0


@pytest.mark.slow
def test_line_1_in_the_wave_plane_has_the_larger_peaks_and_range(run):
    """
    Over 20-40 s a1's tension at the buoy peaks higher and swings wider than a2's and a3's.

    Measured: largest 1611 N against 1472 N (+9.4 %), range 1611 N against 1378 N
    (+17 %): a1 goes slack (0 N) where a2 and a3 keep 94 N.  a1 takes the surge force of
    the wave in its own plane, a2 and a3 at 60 deg to it.  From the 90 deg shifted start
    (another state): 2764 N against 2253 N, all lines slack at times (+23 % on both).  The
    bounds, +3 % and +5 %, leave room for other states while telling the lines apart.
    """
    tension = at_buoy(run)
    largest, swing = tension.max(0), np.ptp(tension, 0)
    assert largest[0] > 1.03 * largest[1:].max(), largest
    assert swing[0] > 1.05 * swing[1:].max(), swing


@pytest.mark.slow
def test_tension_spectra_peak_at_the_wave_period(run):
    """
    Every line's tension at the buoy has its largest DFT line at the wave period, 5 s.

    Over 20-40 s (bins of 0.05 Hz): 577 N on a1 and 546 N on a2 and a3 at 0.2 Hz; next
    come the 10 s subharmonic of the period-doubled state (165 N on a1, 73 N on a2) and
    the 6.7 s and 4 s lines between.  Which line has the larger 5 s amplitude depends on
    the state: from the 90 deg shifted start a2's (1012 N) beats a1's (927 N), a1's
    subharmonic growing to 556 N; so only the peak's place is tested.
    """
    frequencies, amplitudes = spectrum(at_buoy(run))
    peaks = frequencies[amplitudes.argmax(0)]
    np.testing.assert_allclose(peaks, 1.0 / WAVE_PERIOD, atol=1e-9)
