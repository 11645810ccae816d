"""
Wave spectra and their discretisation into linear wave components.

A sea state given as engineers give it (significant wave height Hs, peak period Tp, peak
enhancement gamma, mean direction, directional spreading, a seed) becomes a table of
linear (Airy) components, rows ``[H, T, direction, phase]`` as ``waves.components``,
that :class:`buoy_mooring_ros.model.waves.FluidField` superposes.

Spectra (one-sided, in angular frequency omega [rad/s], S [m^2 s/rad])
-----------------------------------------------------------------------
omega_p = 2 pi / Tp.  DNV-RP-C205 (2010), sec. 3.5.5:

* Pierson-Moskowitz                                                                 (S1)
  S_PM(omega) = (5/16) Hs^2 omega_p^4 omega^-5 exp(-(5/4) (omega / omega_p)^-4),
  whose zeroth moment is exactly Hs^2 / 16;
* JONSWAP                                                                           (S2)
  S_J(omega) = A S_PM(omega) gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)),
  sigma = 0.07 for omega <= omega_p, 0.09 above.  DNV-RP-C205 gives the normalising
  factor A = 1 - 0.287 ln(gamma), an approximation (within 1.8 % for 1 <= gamma <= 7);
  here A is computed by quadrature so that m0 = Hs^2 / 16 exactly, i.e. Hs is the
  significant wave height 4 sqrt(m0) that was asked for.  gamma = 1 is S_PM;
* directional spreading, cos-2s (Longuet-Higgins et al. 1963; DNV-RP-C205 3.5.8.5)   (S3)
  D(beta) = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)) cos^(2 s)((beta - beta_0) / 2),
  |beta - beta_0| <= pi; s = 0 here means long-crested (all components along beta_0),
  not the uniform spreading that the formula gives for s = 0.

Spectral moments m_n = integral of omega^n S(omega) d omega.

Discretisation (reproducible: :func:`components`)
------------------------------------------------
The band [omega_lo, omega_hi] = [0.5, 4] omega_p (it holds all but 0.5 % of m0 of S_PM,
less of a JONSWAP spectrum's: the tail above omega is 1 - exp(-(5/4)(omega_p/omega)^4)
of m0 for S_PM) is cut into N equal bins of width d omega.  A numpy ``Generator`` (PCG64)
seeded with ``seed`` draws one array ``u = rng.random((N, 3))`` of uniforms in [0, 1):
component i has

* frequency omega_i = omega_lo + (i + u_i0) d omega (a random point of its bin, so that
  the sea does not repeat after 2 pi / d omega),
* energy E_i = integral of S over bin i (Simpson's rule, 16 panels), height
  H_i = 2 sqrt(2 E_i): the components' m0 is that of S over the band,
* phase 2 pi u_i1,
* direction beta_0 + the inverse of the cumulative distribution of (S3) at u_i2 (one
  direction per frequency, which keeps the elevation's statistics Gaussian; none for
  s = 0).

``Generator.random`` of PCG64 gives the same doubles on every platform (numpy's bit
generators are portable); numpy does not promise the stream across versions of its
distributions, and this method uses only the uniform draws, whose algorithm has not
changed since ``Generator`` came (numpy 1.17).  Same seed, same sea.
"""

from dataclasses import dataclass
import math
from typing import Tuple

import numpy as np

TYPES = ('none', 'jonswap', 'pierson_moskowitz')
"""Accepted values of ``waves.spectrum.type``."""

BAND = (0.5, 4.0)
"""Band of the components, in multiples of omega_p (see the module docstring)."""

SIGMA = (0.07, 0.09)
"""JONSWAP peak widths sigma below and above omega_p (DNV-RP-C205 3.5.5.1)."""

_PANELS = 16            # Simpson panels per bin (even)
_SPREAD_GRID = 2049     # points of the tabulated spreading distribution on [-pi, pi]


@dataclass(frozen=True)
class Spectrum:
    """
    A sea state as a spectrum: the ``waves.spectrum.*`` parameters.

    Attributes
    ----------
    kind : str
        ``waves.spectrum.type``: ``'none'``, ``'jonswap'`` or ``'pierson_moskowitz'``.
    hs : float
        Significant wave height Hs = 4 sqrt(m0) [m].
    tp : float
        Peak period Tp [s].
    gamma : float
        JONSWAP peak enhancement factor [-], >= 1 (not used by Pierson-Moskowitz).
    direction : float
        Mean direction of propagation beta_0, from +x toward +y [rad].
    spreading : float
        Exponent s of the cos-2s spreading (S3) [-]; 0 is long-crested.
    components : int
        Number N of linear components.
    seed : int
        Seed of the random frequencies, phases and directions.

    """

    kind: str = 'none'
    hs: float = 0.0
    tp: float = 10.0
    gamma: float = 3.3
    direction: float = 0.0
    spreading: float = 0.0
    components: int = 100
    seed: int = 0

    @property
    def active(self) -> bool:
        """Return True when the spectrum gives waves (a type other than none, Hs > 0)."""
        return self.kind != 'none' and self.hs > 0.0


def pierson_moskowitz(omega: np.ndarray, hs: float, tp: float) -> np.ndarray:
    """
    Return the Pierson-Moskowitz spectrum (S1) [m^2 s/rad] at omega [rad/s] (> 0).

    Hs [m], Tp [s]; its zeroth moment is Hs^2 / 16.
    """
    omega = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    ratio = wp / omega
    return 5.0 / 16.0 * hs ** 2 / wp * ratio ** 5 * np.exp(-1.25 * ratio ** 4)


def _peak_enhancement(omega: np.ndarray, tp: float, gamma: float) -> np.ndarray:
    """Return gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)) of (S2)."""
    wp = 2.0 * math.pi / tp
    sigma = np.where(omega <= wp, SIGMA[0], SIGMA[1])
    return gamma ** np.exp(-0.5 * ((omega - wp) / (sigma * wp)) ** 2)


def jonswap_normalisation(gamma: float) -> float:
    """
    Return the factor A of (S2) that makes m0 = Hs^2 / 16 (by quadrature) [-].

    Integrated over omega / omega_p in [0.2, 20] with Simpson's rule on 8000 panels: the
    enhancement is 1 outside the peak, where S_PM leaves out 8e-6 of m0 (the tail above
    20, 1 - exp(-(5/4) 20^-4); below 0.2, exp(-(5/4) 625)) in both integrals alike.
    """
    x = np.linspace(0.2, 20.0, 8001)
    weights = _simpson_weights(len(x)) * (x[1] - x[0])
    # S_PM and the enhancement in units omega_p = 1, Hs = 4 (m0 of S_PM = 1).
    base = 5.0 * x ** -5 * np.exp(-1.25 * x ** -4)
    sigma = np.where(x <= 1.0, SIGMA[0], SIGMA[1])
    enhanced = base * gamma ** np.exp(-0.5 * ((x - 1.0) / sigma) ** 2)
    return float(np.dot(weights, base) / np.dot(weights, enhanced))


def density(spectrum: Spectrum, omega: np.ndarray) -> np.ndarray:
    """
    Return S(omega) [m^2 s/rad] of ``spectrum`` at omega [rad/s] (> 0), (S1) or (S2).

    Zero for type ``'none'``.
    """
    omega = np.asarray(omega, dtype=float)
    if spectrum.kind == 'none':
        return np.zeros_like(omega)
    s = pierson_moskowitz(omega, spectrum.hs, spectrum.tp)
    if spectrum.kind == 'jonswap':
        s = (jonswap_normalisation(spectrum.gamma) * s
             * _peak_enhancement(omega, spectrum.tp, spectrum.gamma))
    return s


def band(spectrum: Spectrum) -> Tuple[float, float]:
    """Return the band [omega_lo, omega_hi] [rad/s] of the components (:data:`BAND`)."""
    wp = 2.0 * math.pi / spectrum.tp
    return BAND[0] * wp, BAND[1] * wp


def bin_energies(spectrum: Spectrum) -> np.ndarray:
    """Return E_i, the integral of S over each of the N bins of the band [m^2], (N,)."""
    low, high = band(spectrum)
    n = spectrum.components
    edges = np.linspace(low, high, n + 1)
    width = (high - low) / n
    x = edges[:-1, None] + width / _PANELS * np.arange(_PANELS + 1)
    weights = _simpson_weights(_PANELS + 1) * (width / _PANELS)
    return density(spectrum, x) @ weights


def spreading_directions(spreading: float, u: np.ndarray) -> np.ndarray:
    """
    Return offsets from beta_0 [rad] of the cos-2s distribution (S3) at uniforms u.

    The inverse of the cumulative distribution, tabulated on [-pi, pi] (trapezoids on
    2049 points) and interpolated linearly; all zero for ``spreading`` 0 (long-crested).
    """
    u = np.asarray(u, dtype=float)
    if spreading == 0.0:
        return np.zeros_like(u)
    beta = np.linspace(-math.pi, math.pi, _SPREAD_GRID)
    pdf = np.cos(0.5 * beta) ** (2.0 * spreading)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (pdf[1:] + pdf[:-1]))])
    return np.interp(u, cdf / cdf[-1], beta)


def components(spectrum: Spectrum) -> np.ndarray:
    """
    Return the linear components of ``spectrum``, (N, 4) rows [H m, T s, beta rad, psi rad].

    The reproducible method of the module docstring; (0, 4) when not :attr:`active`.
    """
    if not spectrum.active:
        return np.zeros((0, 4))
    n = spectrum.components
    u = np.random.Generator(np.random.PCG64(spectrum.seed)).random((n, 3))
    low, high = band(spectrum)
    omega = low + (np.arange(n) + u[:, 0]) * ((high - low) / n)
    heights = 2.0 * np.sqrt(2.0 * bin_energies(spectrum))
    directions = spectrum.direction + spreading_directions(spectrum.spreading, u[:, 2])
    return np.column_stack([heights, 2.0 * math.pi / omega, directions,
                            2.0 * math.pi * u[:, 1]])


def moment(spectrum: Spectrum, order: int, low: float, high: float,
           panels: int = 20000) -> float:
    """Return the integral of omega^order S(omega) over [low, high] rad/s (Simpson)."""
    x = np.linspace(low, high, panels + 1)
    weights = _simpson_weights(panels + 1) * ((high - low) / panels)
    return float(np.dot(weights, x ** order * density(spectrum, x)))


def _simpson_weights(points: int) -> np.ndarray:
    """Return Simpson's weights (1, 4, 2, ..., 4, 1) / 3 for an odd number of points."""
    weights = np.full(points, 2.0)
    weights[1::2] = 4.0
    weights[0] = weights[-1] = 1.0
    return weights / 3.0
