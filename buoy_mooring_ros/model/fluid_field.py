"""
Wave components and the fluid field they make with a uniform current, (W1)-(W5).

The theory (Airy components, Stokes's second order after Chakrabarti, the paper's
reference 9, and the material acceleration of eq. (8.1)) and its labels are in the
docstring of :mod:`.waves`; this module solves the dispersion relation (W1) and stacks
the potential terms of (W2)-(W3) into the table that the kernels of :mod:`.wave_kernels`
evaluate.  (About 420 lines: the field's one class, its checks and its numpy forms.)
"""

from dataclasses import dataclass
import math
from typing import Iterable, Sequence, Tuple, Union

import numpy as np
from scipy.optimize import brentq

from buoy_mooring_ros.model.wave_kernels import _elevation
from buoy_mooring_ros.model.wave_kernels import _kinematics
from buoy_mooring_ros.model.wave_kernels import _sea
from buoy_mooring_ros.model.wave_kernels import Sea

THEORIES = ('stokes2', 'airy')
"""Accepted values of ``waves.theory``."""


@dataclass(frozen=True)
class WaveComponent:
    """
    One regular wave component: a row ``[H, T, direction, phase]`` of ``waves``.

    Attributes
    ----------
    height : float
        Wave height H, crest to trough [m], >= 0.
    period : float
        Period T [s], > 0.
    direction : float
        Direction of propagation beta, from +x toward +y in the world frame [rad].
    phase : float
        Phase psi [rad]; a crest passes O at t = psi / omega (see the module docstring).

    """

    height: float
    period: float
    direction: float = 0.0
    phase: float = 0.0


def wave_number(period: float, depth: float, gravity: float = 9.81) -> float:
    """
    Return the wave number of the linear dispersion relation (W1).

    Solves omega^2 = g k tanh(k h) for k with omega = 2 pi / T.

    Parameters
    ----------
    period : float
        Wave period T [s], > 0.
    depth : float
        Water depth h [m], > 0.
    gravity : float
        Gravitational acceleration g [m/s^2], > 0.

    Returns
    -------
    float
        Wave number k [rad/m].

    """
    omega = 2.0 * math.pi / period
    y = omega ** 2 * depth / gravity
    # x tanh(x) = y for x = k h.  The root lies in [y, y + 1]: x tanh(x) < x, and
    # tanh(x) >= x / (1 + x) gives x tanh(x) >= (y + 1)^2 / (y + 2) > y at x = y + 1.
    kh = brentq(lambda x: x * math.tanh(x) - y, y, y + 1.0, xtol=1e-300)
    return kh / depth


def _error(field: str, reason: str) -> ValueError:
    return ValueError(f'{field}: {reason}')


def _finite(value: float, field: str) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise _error(field, f'must be finite (got {value})')
    return value


def _component(row: Union[WaveComponent, Sequence[float]], index: int) -> WaveComponent:
    name = f'waves.components[{index}]'
    if not isinstance(row, WaveComponent):
        values = np.asarray(row, dtype=float)
        if values.shape != (4,):
            raise _error(name, f'must be 4 values [H, T, direction, phase] (got shape '
                               f'{values.shape})')
        row = WaveComponent(*values)
    height = _finite(row.height, f'{name}.height')
    period = _finite(row.period, f'{name}.period')
    if height < 0.0:
        raise _error(f'{name}.height', f'must be >= 0 m (got {height:g})')
    if period <= 0.0:
        raise _error(f'{name}.period', f'must be > 0 s (got {period:g})')
    return WaveComponent(height, period, _finite(row.direction, f'{name}.direction'),
                         _finite(row.phase, f'{name}.phase'))


def _positive(value: float, field: str, unit: str) -> float:
    value = _finite(value, field)
    if value <= 0.0:
        raise _error(field, f'must be > 0 {unit} (got {value:g})')
    return value


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


def _in_order(values: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """
    Return values @ weights, (n, m) @ (m, k), summed over m in order from 0 as the kernels.

    Used where the numpy check formulation must match the kernel to the last bit (the
    velocity; ``@`` leaves the order and fused multiply-adds to BLAS).
    """
    total = np.zeros((len(values), weights.shape[1]))
    for j in range(weights.shape[0]):
        total = total + values[:, j:j + 1] * weights[j]
    return total


class FluidField:
    """
    Waves (Stokes second order or superposed Airy components) plus a uniform current.

    Evaluates (W1)-(W5) of the module docstring in the world frame N.  Immutable: a new
    sea state is a new object, blended in with :class:`RampedField`.

    Parameters
    ----------
    components : iterable of WaveComponent or of rows [H, T, direction, phase]
        Wave components (an array of shape (k, 4) works); empty for no waves.
    theory : str
        ``'stokes2'``: one component is a Stokes second-order wave, several are
        superposed linear components; ``'airy'``: all components linear.
    depth : float
        Water depth h [m]; the SWL is at z = h.
    gravity : float
        Gravitational acceleration g [m/s^2].
    current : array_like, shape (3,)
        Uniform current velocity [m/s], world frame; acts below the free surface only.

    Raises
    ------
    ValueError
        A value is not finite or out of range; the message starts with the parameter
        name (``waves.components[0].period: must be > 0 s (got 0)``).

    """

    def __init__(self, components: Iterable[Union[WaveComponent, Sequence[float]]],
                 theory: str, depth: float, gravity: float = 9.81,
                 current: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        if theory not in THEORIES:
            raise _error('waves.theory', f'must be one of {", ".join(THEORIES)} '
                                         f'(got {theory!r})')
        self._depth = _positive(depth, 'water.depth', 'm')
        self._gravity = _positive(gravity, 'water.gravity', 'm/s^2')
        current = np.asarray(current, dtype=float)
        if current.shape != (3,):
            raise _error('current', f'must be 3 values [ux, uy, uz] (got shape '
                                    f'{current.shape})')
        if not np.all(np.isfinite(current)):
            raise _error('current', f'must be finite (got {current.tolist()})')
        self._current = _frozen(current)
        rows = [] if components is None else list(components)
        self._components = tuple(_component(row, i) for i, row in enumerate(rows))
        self._theory = theory
        self._second_order = theory == 'stokes2' and len(self._components) == 1
        self._wave_numbers = _frozen(
            [wave_number(c.period, self._depth, self._gravity) for c in self._components])
        self._build_terms()

    @classmethod
    def calm(cls, depth: float, gravity: float = 9.81) -> 'FluidField':
        """Return still water: no waves and no current (``is_calm`` is True)."""
        return cls((), 'airy', depth, gravity)

    def _build_terms(self) -> None:
        """Stack the potential terms B cosh(K z)/cosh(K h) sin(kappa.x - Omega t + Psi)."""
        h, g = self._depth, self._gravity
        amp, kx, ky, big_k, omega, psi, eta_amp = ([] for _ in range(7))
        for comp, k in zip(self._components, self._wave_numbers):
            if comp.height == 0.0:
                continue
            w = 2.0 * math.pi / comp.period
            c, s = math.cos(comp.direction), math.sin(comp.direction)
            harmonics = [(1, 0.5 * comp.height * g / w, 0.5 * comp.height)]
            if self._second_order:
                q = math.exp(-2.0 * k * h)
                # cosh(2kh)/sinh^4(kh) and cosh(kh)(2 + cosh 2kh)/sinh^3(kh), written
                # with q = exp(-2kh) so that they stay finite for kh >> 1.
                ratio_phi = 8.0 * q * (1.0 + q * q) / (1.0 - q) ** 4
                ratio_eta = 2.0 * (1.0 + q) * (1.0 + 4.0 * q + q * q) / (1.0 - q) ** 3
                harmonics.append((2, 3.0 / 32.0 * comp.height ** 2 * w * ratio_phi,
                                  k * comp.height ** 2 / 16.0 * ratio_eta))
            for n, b, e in harmonics:
                amp.append(b)
                kx.append(n * k * c)
                ky.append(n * k * s)
                big_k.append(n * k)
                omega.append(n * w)
                psi.append(n * comp.phase)
                eta_amp.append(e)
        amp, kx, ky, big_k, omega = map(np.array, (amp, kx, ky, big_k, omega))
        # cosh(K z)/cosh(K h) = (exp(K (z - h)) + exp(-K (z + h))) / (1 + exp(-2 K h)),
        # sinh likewise with a minus sign: the denominator goes into the weights b.
        b = amp / (1.0 + np.exp(-2.0 * big_k * h))
        self._n_terms = len(amp)
        # Rows kappa_x, kappa_y, 0: x @ wave_vectors is kappa . x_h for x of shape (n, 3).
        self._wave_vectors = np.stack([kx, ky, np.zeros_like(kx)])
        self._k = big_k
        self._kh = big_k * h
        self._omega = omega
        self._psi = np.array(psi)
        self._eta_amp = np.array(eta_amp)
        zero = np.zeros_like(b)
        # Weights that turn the products of the depth functions p (cosh), q (sinh) and of
        # cos or sin theta into world-frame vectors, see _depth_and_phase:
        # u = (p cos) @ w_horizontal + (q sin) @ w_vertical.
        self._w_horizontal = np.stack([b * kx, b * ky, zero], axis=1)
        self._w_vertical = np.stack([zero, zero, b * big_k], axis=1)
        # [du/dt, grad u row by row] = (p sin) @ w_ps + (q cos) @ w_qc, shape (n, 12).
        self._w_ps = np.stack([b * kx * omega, b * ky * omega, zero,
                               -b * kx * kx, -b * kx * ky, zero,
                               -b * kx * ky, -b * ky * ky, zero,
                               zero, zero, b * big_k * big_k], axis=1)
        self._w_qc = np.stack([zero, zero, -b * big_k * omega,
                               zero, zero, b * kx * big_k,
                               zero, zero, b * ky * big_k,
                               b * kx * big_k, b * ky * big_k, zero], axis=1)
        # One field, no ramp: weight 1 at all times, (W6).
        terms = np.column_stack([self._wave_vectors.T, big_k, self._kh, omega, self._psi,
                                 self._eta_amp, b * kx, b * ky, b * big_k])
        self._sea = _sea(terms, [0, self._n_terms], self._current[None], np.zeros((0, 2)),
                         np.zeros((1, 0)), self._depth)

    @property
    def components(self) -> Tuple[WaveComponent, ...]:
        """Wave components as validated."""
        return self._components

    @property
    def theory(self) -> str:
        """``'stokes2'`` or ``'airy'`` as given."""
        return self._theory

    @property
    def second_order(self) -> bool:
        """Return True when the (single) component is a Stokes second-order wave."""
        return self._second_order

    @property
    def depth(self) -> float:
        """Water depth h [m]; the SWL is at z = h in the world frame."""
        return self._depth

    @property
    def gravity(self) -> float:
        """Gravitational acceleration g [m/s^2]."""
        return self._gravity

    @property
    def current(self) -> np.ndarray:
        """Uniform current [m/s], shape (3,), world frame (read-only)."""
        return self._current

    def current_at(self, t: float) -> np.ndarray:
        """Return :attr:`current` [m/s] (it does not change with time t [s])."""
        return self._current

    @property
    def wave_numbers(self) -> np.ndarray:
        """Wave number k of each component [rad/m], shape (n_components,), from (W1)."""
        return self._wave_numbers

    @property
    def ursell_number(self) -> float:
        """
        Largest Ursell number H L^2 / h^3 over the components [-] (0 without waves).

        Stokes second order is a fair approximation for Ur < 8 pi^2 / 3 ~ 26 (see the
        module docstring); this is reported, not enforced.
        """
        heights = np.array([c.height for c in self._components])
        if heights.size == 0:
            return 0.0
        lengths = 2.0 * np.pi / self._wave_numbers
        return float(np.max(heights * lengths ** 2) / self._depth ** 3)

    @property
    def is_calm(self) -> bool:
        """Return True without waves of non-zero height and with zero current."""
        return self._n_terms == 0 and not np.any(self._current)

    @property
    def sea(self) -> Sea:
        """Compiled form (one field, no ramp) for the kernels, built at construction."""
        return self._sea

    def elevation(self, xy: np.ndarray, t: float) -> np.ndarray:
        """
        Return the free-surface elevation eta above the SWL, (W2)-(W3); kernel :func:`elevation`.

        Parameters
        ----------
        xy : ndarray, shape (n, 2) or (n, 3)
            Horizontal positions [m], world frame (a third column is ignored).
        t : float
            Time [s].

        Returns
        -------
        ndarray, shape (n,)
            Elevation eta [m]; the surface is at z = depth + eta.

        """
        return _elevation(self._sea, xy, t)

    def kinematics(self, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """
        Return fluid velocity and material acceleration, (W4)-(W5), eq. (8.1); kernel.

        Parameters
        ----------
        x : ndarray, shape (n, 3)
            Positions [m], world frame (z above the seabed).
        t : float
            Time [s].

        Returns
        -------
        u : ndarray, shape (n, 3)
            Fluid velocity, waves plus current [m/s], world frame; zero above the surface.
        a : ndarray, shape (n, 3)
            Material acceleration Du/Dt with the total velocity advecting [m/s^2], world
            frame; zero above the surface.

        """
        return _kinematics(self._sea, x, t)

    def velocity_derivatives(
            self, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        Return the velocity and its local derivatives, all zero above the surface.

        The numpy formulation of (W4)-(W5) kept as the independent check of the kernel
        :func:`kinematics` (tests; :meth:`RampedField.velocity_derivatives`): with
        :func:`material_acceleration` it gives the same acceleration to rounding.

        Parameters
        ----------
        x : ndarray, shape (n, 3)
            Positions [m], world frame (z above the seabed).
        t : float
            Time [s].

        Returns
        -------
        u : ndarray, shape (n, 3)
            Fluid velocity, waves plus current [m/s], world frame.
        du_dt : ndarray, shape (n, 3)
            Local time derivative at fixed x [m/s^2], world frame.
        grad_u : ndarray, shape (n, 3, 3)
            Velocity gradient ``grad_u[p, i, j] = d u_i / d x_j`` [1/s], world frame.

        """
        x = np.asarray(x, dtype=float)
        n = len(x)
        if self._n_terms == 0:
            return self._still(x)[0], np.zeros((n, 3)), np.zeros((n, 3, 3))
        cos, sin, p, q, wet = self._depth_and_phase(x, t)
        u = (_in_order(p * cos, self._w_horizontal) + _in_order(q * sin, self._w_vertical)
             + self._current)
        derivatives = (p * sin) @ self._w_ps + (q * cos) @ self._w_qc
        if not wet.all():
            u[~wet] = 0.0
            derivatives[~wet] = 0.0
        return u, derivatives[:, :3], derivatives[:, 3:].reshape(n, 3, 3)

    def _still(self, x: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """Return u and a without waves: the current below the SWL, zero above."""
        u = np.where(x[:, 2:] <= self._depth, self._current, 0.0)
        return u, np.zeros_like(u)

    def _depth_and_phase(self, x: np.ndarray, t: float) -> Tuple[np.ndarray, ...]:
        """
        Return cos theta, sin theta, p, q (n, n_terms) and the wet mask (n,).

        p and q are cosh(K z)/cosh(K h) and sinh(K z)/cosh(K h) up to the factor
        1 / (1 + exp(-2 K h)) held in the weights, with z clipped to [0, h + eta].
        """
        theta = self._phase(x, t)
        cos, sin = np.cos(theta), np.sin(theta)
        surface = _in_order(cos, self._eta_amp[:, None])[:, 0] + self._depth
        z = x[:, 2]
        kz = np.minimum(np.maximum(z, 0.0), surface)[:, None] * self._k
        up = np.exp(kz - self._kh)
        down = np.exp(-kz - self._kh)
        return cos, sin, up + down, up - down, z <= surface

    def _phase(self, x: np.ndarray, t: float) -> np.ndarray:
        """Return theta of every term at every point, shape (n, n_terms), as the kernel."""
        kappa = self._wave_vectors
        return (x[:, :1] * kappa[0] + x[:, 1:2] * kappa[1]) + (self._psi - self._omega * t)
