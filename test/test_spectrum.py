"""
Spectral sea (issue 15): spectra, their reproducible discretisation, and the elevation.

The long-run checks evaluate the model's elevation kernel (the one that gives the offline
CSV's ``sea.elevation``) of config/spectral_sea.yaml at the buoy's start position, for an
hour of sea; test_cli-style process runs check the column itself.
"""
import math
from pathlib import Path
import subprocess

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model import spectrum
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.offline import series
from buoy_mooring_ros.simulation import Simulation
from buoy_mooring_ros.testing import offline_command

pytestmark = [pytest.mark.simulation, pytest.mark.usefixtures('compiled_model')]

CONFIG = Path(__file__).resolve().parents[1] / 'config'
SPECTRAL = CONFIG / 'spectral_sea.yaml'
CORPUS = Path(__file__).resolve().parent / 'bad_parameter_files'
DURATION = 3600.0
"""s: one hour of sea, the usual length of a sea-state record (DNV-RP-C205 3.5.1)."""
SAMPLE = 0.25
"""s: sampling step; Nyquist pi / 0.25 = 12.6 rad/s, three times the top of the band
(4 omega_p = 4.2 rad/s for Tp = 6 s)."""
SIGMAS = 3.0
"""Bounds of three standard deviations: a check fails by chance with probability < 0.3 %."""


def sea(**overrides):
    """Return (system, fluid field) of config/spectral_sea.yaml with ``overrides``."""
    system = parameter_files.load_system(SPECTRAL, overrides)
    field = system.sea.changed(current=np.zeros(3)).field(system.water)
    return system, field


def elevation_series(system, field, times, shift=0.0):
    """Return eta (m) at the buoy's start position at ``times`` + ``shift`` (s)."""
    xy = np.array(system.buoy.position[None, :2])
    return np.array([field.elevation(xy, t + shift)[0] for t in times])


@pytest.fixture(scope='module')
def record():
    """One hour of elevation of the shipped spectral sea, and its rate of change."""
    system, field = sea()
    times = np.arange(0.0, DURATION, SAMPLE)
    eta = elevation_series(system, field, times)
    # d eta / dt by central differences over 1e-4 s: truncation (omega d)^2 / 6 < 3e-8
    # at the band's top, rounding 1e-16 m / 1e-4 s; m2 is its variance.
    step = 1e-4
    rate = (elevation_series(system, field, times, step)
            - elevation_series(system, field, times, -step)) / (2.0 * step)
    return system.waves.spectrum, eta, rate


def gaussian_sigma(sea_spectrum, order):
    """
    Return the standard deviation of the estimate of m_order from one record [SI].

    For a Gaussian sea of one-sided spectrum S, an estimate of a spectral moment from a
    record of length T has the variance (2 pi / T) times the integral of omega^(2 n) S^2
    (the periodogram's ordinates, 2 pi / T apart, are exponential with variance S^2;
    for n = 0 it is the variance of the sample variance, (2 / T) times the integral of
    R(tau)^2).  A sea of components with fixed amplitudes and random phases varies less
    (only its phases are random), so the bound is conservative.
    """
    low, high = spectrum.band(sea_spectrum)
    x = np.linspace(low, high, 20001)
    s = spectrum.density(sea_spectrum, x)
    return math.sqrt(2.0 * math.pi / DURATION * np.trapezoid(x ** (2 * order) * s ** 2, x))


def discretisation(sea_spectrum, order):
    """
    Return (bias, sigma) of the components' sum of E_i omega_i^order against m_order.

    omega_i is uniform in its bin [a, b]: the mean of omega^n there is
    (b^(n+1) - a^(n+1)) / ((n + 1)(b - a)), its variance (n omega^(n-1))^2 (b - a)^2 / 12
    to first order; the bias is the sum with the means minus the integral of omega^n S.
    """
    low, high = spectrum.band(sea_spectrum)
    n = sea_spectrum.components
    edges = np.linspace(low, high, n + 1)
    a, b = edges[:-1], edges[1:]
    energy = spectrum.bin_energies(sea_spectrum)
    mean = (b ** (order + 1) - a ** (order + 1)) / ((order + 1) * (b - a))
    bias = np.dot(energy, mean) - spectrum.moment(sea_spectrum, order, low, high)
    spread = order * (0.5 * (a + b)) ** max(order - 1, 0) * (b - a) / math.sqrt(12.0)
    return bias, math.sqrt(np.sum((energy * spread) ** 2))


def test_pierson_moskowitz_and_jonswap_have_the_requested_hs():
    # m0 of (S1) is Hs^2 / 16 analytically, and (S2) is normalised to it; Simpson's rule on
    # 20000 panels of [0.2, 20] omega_p leaves out 8e-6 of m0 (the tail, see spectrum.py),
    # so 1e-4 is the bound.
    for kind, gamma in (('pierson_moskowitz', 1.0), ('jonswap', 3.3), ('jonswap', 7.0)):
        sea_spectrum = spectrum.Spectrum(kind, 2.5, 9.0, gamma)
        wp = 2.0 * math.pi / 9.0
        m0 = spectrum.moment(sea_spectrum, 0, 0.2 * wp, 20.0 * wp)
        assert m0 == pytest.approx(2.5 ** 2 / 16.0, rel=1e-4), kind
    # DNV-RP-C205's approximate factor 1 - 0.287 ln(gamma) within 2 % of the exact one
    # for its range 1 <= gamma <= 7 (the docstring's claim).
    for gamma in (1.0, 2.0, 3.3, 5.0, 7.0):
        exact = spectrum.jonswap_normalisation(gamma)
        assert abs((1.0 - 0.287 * math.log(gamma)) / exact - 1.0) < 0.02


def test_the_components_carry_the_energy_of_the_band():
    sea_spectrum = spectrum.Spectrum('jonswap', 1.0, 6.0, 3.3, components=100, seed=1)
    table = spectrum.components(sea_spectrum)
    low, high = spectrum.band(sea_spectrum)
    omega = 2.0 * math.pi / table[:, 1]
    assert table.shape == (100, 4) and np.all((omega >= low) & (omega < high))
    # sum (H_i / 2)^2 / 2 = sum E_i = m0 of the band (Simpson per bin, 16 panels: rounding
    # and quadrature below 1e-6 of the smooth integrand), which holds all but 0.5 % of
    # Hs^2 / 16 (the tail of S_PM above 4 omega_p, 1 - exp(-5/4 / 4^4) = 0.49 %).
    m0 = np.sum((table[:, 0] / 2.0) ** 2 / 2.0)
    assert m0 == pytest.approx(spectrum.moment(sea_spectrum, 0, low, high), rel=1e-6)
    assert 0.995 * 1.0 / 16.0 < m0 <= 1.0 / 16.0


def test_same_seed_same_table_on_every_machine():
    # PCG64 seeded with 1 gives these uniforms on every platform (numpy's bit generators
    # are portable): the first component's frequency offset, phase and the sea they make.
    sea_spectrum = spectrum.Spectrum('jonswap', 1.0, 6.0, 3.3, components=100, seed=1)
    first = np.random.Generator(np.random.PCG64(1)).random(3)
    table = spectrum.components(sea_spectrum)
    low, high = spectrum.band(sea_spectrum)
    omega = low + first[0] * (high - low) / 100
    assert 2.0 * math.pi / table[0, 1] == pytest.approx(omega, rel=1e-15)
    assert table[0, 3] == pytest.approx(2.0 * math.pi * first[1], rel=1e-15)
    np.testing.assert_array_equal(table, spectrum.components(sea_spectrum))
    other = spectrum.components(spectrum.Spectrum('jonswap', 1.0, 6.0, 3.3, seed=2))
    assert not np.array_equal(table[:, 3], other[:, 3])


def test_cos_2s_spreading_has_its_mean_resultant():
    # For D ~ cos^(2s)((beta - beta_0) / 2) the mean of cos(beta - beta_0) is s / (s + 1)
    # (Longuet-Higgins et al. 1963); 1000 draws: standard error sqrt(var / 1000), var <=
    # 1 - (s / (s + 1))^2; 3 sigma.
    s = 10.0
    sea_spectrum = spectrum.Spectrum('jonswap', 1.0, 6.0, 3.3, 0.5, s, 1000, 7)
    offsets = spectrum.components(sea_spectrum)[:, 2] - 0.5
    mean = s / (s + 1.0)
    assert abs(np.mean(np.cos(offsets)) - mean) < SIGMAS * math.sqrt((1.0 - mean ** 2) / 1000)
    assert abs(np.mean(np.sin(offsets))) < SIGMAS * math.sqrt(1.0 / 1000)
    long_crested = spectrum.components(spectrum.Spectrum('jonswap', 1.0, 6.0, 3.3, 0.5))
    assert np.all(long_crested[:, 2] == 0.5)


def test_an_hour_of_elevation_has_the_spectrum_hs_and_moments(record):
    sea_spectrum, eta, rate = record
    low, high = spectrum.band(sea_spectrum)
    # m0 and m2 from the variances of eta and d eta / dt; m1 from the one-sided
    # periodogram of the Hann-windowed record (its leakage falls as 1 / n^6 in power, so
    # the weight omega does not pick up the far side lobes).  The window shortens the
    # record's effective length to 0.514 T ((mean w^2)^2 / mean w^4 = (3/8)^2 / (35/128)),
    # which widens m1's bound by 1 / sqrt(0.514).
    window = np.hanning(len(eta))
    spectrum_estimate = (2.0 / len(eta) / np.sum(window ** 2)
                         * np.abs(np.fft.rfft((eta - eta.mean()) * window)) ** 2)
    omega = 2.0 * math.pi * np.fft.rfftfreq(len(eta), SAMPLE)
    estimates = (np.var(eta), np.dot(omega, spectrum_estimate), np.var(rate))
    widen = (1.0, 1.0 / math.sqrt((3.0 / 8.0) ** 2 / (35.0 / 128.0)), 1.0)
    for order in range(3):
        expected = spectrum.moment(sea_spectrum, order, low, high)
        bias, jitter = discretisation(sea_spectrum, order)
        bound = abs(bias) + SIGMAS * math.hypot(widen[order] * gaussian_sigma(
            sea_spectrum, order), jitter)
        assert abs(estimates[order] - expected) < bound, (order, estimates[order], expected)
    # Hs = 4 sqrt(m0): the relative bound of m0 halves (for Hs = 1 m, Tp = 6 s and an hour:
    # about 7 %, i.e. +-3.6 % on Hs).  Against the requested Hs the band's missing tail
    # (0.32 % of m0 for this JONSWAP) adds.
    hs = 4.0 * math.sqrt(estimates[0])
    relative = SIGMAS * gaussian_sigma(sea_spectrum, 0) / spectrum.moment(
        sea_spectrum, 0, low, high)
    assert abs(hs / sea_spectrum.hs - 1.0) < 0.5 * relative + 0.5 * 0.005
    # Tp at the peak: the periodogram smoothed by a Gaussian kernel of 2 d omega (the
    # components are d omega = 0.035 omega_p apart, each at a random point of its bin)
    # peaks within that width of omega_p.
    d_omega = (high - low) / sea_spectrum.components
    inside = (omega > 0.5 * low) & (omega < 1.5 * high)
    kernel = np.exp(-0.5 * ((omega[inside, None] - omega[None, inside]) / (2 * d_omega)) ** 2)
    peak = omega[inside][np.argmax(kernel @ spectrum_estimate[inside])]
    assert abs(peak - 2.0 * math.pi / sea_spectrum.tp) < 2.0 * d_omega


def test_same_seed_same_series_other_seed_another():
    times = np.arange(0.0, 60.0, 0.5)
    first = elevation_series(*sea(), times)
    np.testing.assert_array_equal(first, elevation_series(*sea(), times))
    other = elevation_series(*sea(**{'waves.spectrum.seed': 2}), times)
    # Two independent seas of m0 = Hs^2 / 16 differ by a variance 2 m0 = 0.125 m^2; an
    # RMS difference under 0.1 m (a variance of 0.01 m^2) would mean the same sea.
    assert math.sqrt(np.mean((first - other) ** 2)) > 0.1


def test_explicit_components_add_to_the_spectrum():
    system, field = sea(**{'waves.components': [0.3, 6.0, 0.0, 0.0]})
    assert len(field.components) == 101
    spectral_only = sea()[1]
    swell = waves.FluidField([[0.3, 6.0, 0.0, 0.0]], 'airy', 25.0)
    xy = np.array([[3.0, -2.0]])
    for t in (0.0, 7.3, 41.0):
        assert field.elevation(xy, t)[0] == pytest.approx(
            spectral_only.elevation(xy, t)[0] + swell.elevation(xy, t)[0], abs=1e-12)


def test_a_spectrum_changed_at_run_time_is_ramped_in():
    overrides = {'line.a1.masses': 2, 'line.a2.masses': 2, 'line.a3.masses': 2,
                 'waves.ramp_time': 5.0}
    system = parameter_files.load_system(SPECTRAL, overrides)
    sim = Simulation(system)
    sim.advance(0.5)
    before = sim.model.fluid
    changed = parameter_files.load_system(SPECTRAL, dict(overrides, **{'waves.spectrum.hs': 1.5}))
    sim.apply_runtime(changed, ['waves.spectrum.hs'])
    ramp = sim.model.fluid
    assert isinstance(ramp, waves.RampedField) and ramp.old is before
    new = np.array([component.height for component in ramp.new.components])
    np.testing.assert_allclose(new, 1.5 * system.waves.spectral[:, 0], rtol=1e-12)
    off = parameter_files.load_system(SPECTRAL, dict(overrides, **{'waves.spectrum.type': 'none'}))
    sim.apply_runtime(off, ['waves.spectrum.type'])
    assert len(sim.model.fluid.new.components) == 0


BAD = [('waves.spectrum.hs', -1.0, 'must be >= 0'),
       ('waves.spectrum.tp', -6.0, 'must be >= 4'),
       ('waves.spectrum.gamma', 0.5, 'must be >= 1'),
       ('waves.spectrum.components', 5, 'must be >= 20'),
       ('waves.spectrum.type', 'bretschneider', 'unknown value'),
       ('waves.spectrum.hs', 30.0, 'breaking limit')]


@pytest.mark.parametrize('name, value, reason', BAD, ids=[f'{n}={v}' for n, v, _ in BAD])
def test_bad_spectrum_parameters_are_refused_by_name(name, value, reason):
    with pytest.raises(schema.ConfigError) as error:
        parameter_files.load_system(SPECTRAL, {name: value})
    assert error.value.parameter == name and reason in error.value.reason, str(error.value)


def test_offline_csv_has_the_elevation_and_set_changes_the_seed(tmp_path):
    small = ['--set', 'line.a1.masses=2', '--set', 'line.a2.masses=2', '--set',
             'line.a3.masses=2']
    files = []
    for seed in (1, 2):
        path = tmp_path / f'seed{seed}.csv'
        arguments = ['run', str(SPECTRAL), '--duration', '1.0', '--output-step', '0.25',
                     '--csv', str(path), '--quiet', '--set', f'waves.spectrum.seed={seed}']
        done = subprocess.run(offline_command() + arguments + small, capture_output=True,
                              text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        names, values = series.read_csv(path)
        assert names[-1] == 'sea.elevation'
        files.append(values)
    system, field = sea()
    # The column is the elevation kernel's value, written with repr: equal to the bit.
    expected = elevation_series(system, field, files[0][:, 0])
    np.testing.assert_array_equal(files[0][:, -1], expected)
    assert not np.array_equal(files[0][:, -1], files[1][:, -1])


def test_offline_refuses_a_bad_spectrum_with_one_line():
    path = CORPUS / 'waves_spectrum_unknown_type.yaml'
    done = subprocess.run(offline_command() + ['run', str(path), '--duration', '0.1', '--quiet'],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 2 and done.stdout == ''
    assert done.stderr.splitlines() == [done.stderr.strip()]
    assert done.stderr.startswith('waves.spectrum.type: unknown value "bretschneider"')
