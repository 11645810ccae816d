"""
Undisturbed fluid field of surface waves and a uniform current.

The model needs the fluid velocity U_F and the fluid acceleration a_F = DU_F/Dt of
eq. (8.1) at the buoy centre G (7.9), (8.4) and at the segment mid-points (7.23)-(7.28),
in the world frame N, at many points per right-hand-side call.  The paper takes them from
Stokes's second-order theory as given by Chakrabarti (its reference 9); this module writes
that theory out, adds superposed linear (Airy) components and a uniform current, and a
smooth blend between two sea states for run-time changes.

Frame and symbols
-----------------
World frame N: origin O on the seabed, z up, still water level (SWL) at ``z = h``.
Heights ``z`` are measured from the seabed (Dean & Dalrymple write ``h + z`` with their z
from the SWL).  Units are SI.

======  ================================================================================
h       water depth [m]; g gravitational acceleration [m/s^2]
H       wave height, crest to trough [m]; T period [s]; omega = 2 pi / T [rad/s]
beta    direction of propagation, measured from +x toward +y [rad]
psi     phase [rad]
k       wave number [rad/m], root of the linear dispersion relation
        omega^2 = g k tanh(k h)                                                    (W1)
L       wave length 2 pi / k [m]
theta   phase function theta = k (x cos beta + y sin beta) - omega t + psi [rad]
eta     free-surface elevation above the SWL [m]; the surface is at z = h + eta
======  ================================================================================

Phase convention: at first order eta = (H/2) cos(psi - omega t) at the origin, so
``psi = 0`` puts a crest at O at t = 0 and a crest passes O at t = psi / omega (mod T).

Theory (Chakrabarti 1987, sec. 3; Dean & Dalrymple 1991), velocity potential phi with
u = grad phi:

* linear (Airy) component                                                          (W2)
  phi_1 = (H/2) (g/omega) cosh(k z)/cosh(k h) sin theta,   eta_1 = (H/2) cos theta;
* Stokes second order adds                                                         (W3)
  phi_2 = (3/32) H^2 omega cosh(2 k z)/sinh^4(k h) sin 2 theta,
  eta_2 = (pi H^2 / (8 L)) cosh(k h) (2 + cosh 2kh)/sinh^3(k h) cos 2 theta,
  with k, omega from (W1) (the dispersion relation has no second-order correction);
* velocity u = grad phi, e.g. the horizontal speed along beta                     (W4)
  (H/2) (g k/omega) cosh(k z)/cosh(k h) cos theta
  + (3/16) H^2 omega k cosh(2 k z)/sinh^4(k h) cos 2 theta;
* material acceleration of (8.1), with U = u + current the total velocity         (W5)
  a = du/dt + (U . grad) u, where grad u is the Hessian of phi (analytic, symmetric and
  trace-free because phi is harmonic).  The kernel :func:`kinematics` evaluates it
  term by term as the rate of change along U (phase rate Omega - kappa . U, depth rate
  K U_z), which is the same sum without forming grad u.

Every term of phi has the form B cosh(K z)/cosh(K h) sin(kappa . x - Omega t + Psi) with
|kappa| = K: one term per linear component, two for a Stokes wave (the second with
K = 2k, Omega = 2 omega, Psi = 2 psi).  The terms are stacked into a table
(:attr:`Sea.terms`) evaluated point by point and term by term; the depth ratios are
computed from exponentials so that they stay finite for k h >> 1.

Which theory applies (the ``waves`` topic of docs/interface.md, "Subscribed topics"): with
``theory='stokes2'`` one component is a Stokes second-order wave and several components
are superposed linear ones; ``theory='airy'`` makes every component linear.  Velocity and
elevation of superposed components add; the acceleration does not, through its convective
term.

Validity: Stokes's expansion is in the steepness k H / 2 << 1 (waves break near
H / L = 1/7 in deep water, earlier in shallow water).  In shallow water the
ratio of the second to the first harmonic of eta tends to 3 Ur / (32 pi^2), with the
Ursell number Ur = H L^2 / h^3; it reaches 1/4 (a secondary crest appears in the trough
and the expansion fails; cnoidal theory applies) at Ur = 8 pi^2 / 3 ~ 26.  This is not
enforced; :attr:`FluidField.ursell_number` reports it.  The paper's case (T = 5 s,
h = 25 m) has k h ~ 4.0 and Ur ~ 0.1 H/m, well inside.

Not modelled, by choice:

* the kinematics between the SWL and the crest are the formulas extrapolated up to
  z = h + eta (no Wheeler stretching); above the instantaneous surface there is no fluid:
  velocity and acceleration are zero there, the current included;
* below the seabed (a lumped mass pressed into the seabed spring) velocity, acceleration
  and gradient are those at z = 0, so the bottom condition w = 0 holds there too;
* wave-current interaction: the current is not Doppler-shifting the waves (T is the
  period seen in N and k comes from (W1)); being uniform, the current enters the
  acceleration only by advecting the wave field.

Compiled form
-------------
The physics is written once, in two cached numba kernels (:mod:`.compiled`; plain
Python under numba's ``NUMBA_DISABLE_JIT=1``): :func:`kinematics` (velocity and material
acceleration) and :func:`elevation`.  A compiled right-hand side calls them directly;
``kinematics`` and ``elevation`` of :class:`FluidField` and :class:`RampedField` only
allocate the outputs and call them.  They take a :class:`Sea`, a field flattened into
arrays: the term tables of its F constituent fields (a FluidField is one field; a
RampedField has the fields of ``old`` followed by those of ``new``), the current of each
field, and R blends (ramps), each of which weighs some fields by r_r(t) and others by
1 - r_r(t).  Field f weighs

* w_f(t) = prod over r of g_fr(t), with g_fr = 1, r_r(t) or 1 - r_r(t) for the factor  (W6)
  0, +1 or -1 of ramp r on field f, r_r(t) = (1 - cos(pi s)) / 2 and
  s = clip((t - t_r) / D_r, 0, 1) (a step at t_r for D_r = 0); dw_f/dt by the product
  rule.

With u_f the velocity of field f (its current included; zero above its own surface
h + eta_f, z clipped to [0, h + eta_f] in its depth functions) the blend is

* U = sum_f w_f u_f,   a = sum_f [w_f a_f(U) + (dw_f/dt) u_f],                      (W7)
  eta = sum_f w_f eta_f,

where a_f(U) = du_f/dt + (U . grad) u_f is (W5) of field f advected by the blended
velocity U (its phase rate Omega - kappa . U_h, depth rate K U_z), zero above its surface.
That is du/dt + (U . grad) u of the blended velocity, which
:meth:`RampedField.velocity_derivatives` with :func:`material_acceleration` computes as
the blend of du/dt and grad u (that numpy formulation is kept as the independent check
used by the tests).  A ramp whose ``old`` is itself a ramp (a change arriving during a
ramp) appends one more blend, with factor -1 on the fields of ``old`` and +1 on those of
``new``.  Fields with weight and rate both zero are skipped, so that before a blend starts
and from its end on the result is that of the field in force, bit for bit.
"""

from dataclasses import dataclass
import math
from typing import Iterable, NamedTuple, Optional, Protocol, Sequence, Tuple, Union

import numpy as np
from scipy.optimize import brentq

from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel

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


class Field(Protocol):
    """What the model evaluates: a :class:`FluidField` or a :class:`RampedField`."""

    @property
    def depth(self) -> float:
        """Water depth h [m]; the SWL is at z = h in the world frame."""

    @property
    def is_calm(self) -> bool:
        """Return True when the field is zero everywhere (evaluation can be skipped)."""

    @property
    def sea(self) -> 'Sea':
        """Compiled form of the field for the kernels :func:`kinematics`, :func:`elevation`."""

    def current_at(self, t: float) -> np.ndarray:
        """Return the uniform current [m/s], shape (3,), world frame, at time t [s]."""

    def elevation(self, xy: np.ndarray, t: float) -> np.ndarray:
        """Return the free-surface elevation above the SWL [m], shape (n,)."""

    def kinematics(self, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """Return fluid velocity [m/s] and material acceleration [m/s^2], (n, 3) each."""

    def velocity_derivatives(
            self, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return velocity, its local time derivative and its gradient."""


def material_acceleration(u: np.ndarray, du_dt: np.ndarray, grad_u: np.ndarray) -> np.ndarray:
    """
    Return the material acceleration Du/Dt = du/dt + (u . grad) u of eq. (8.1).

    Parameters
    ----------
    u : ndarray, shape (n, 3)
        Total fluid velocity (waves and current) [m/s], world frame.
    du_dt : ndarray, shape (n, 3)
        Local time derivative du/dt [m/s^2], world frame.
    grad_u : ndarray, shape (n, 3, 3)
        Velocity gradient, ``grad_u[p, i, j] = d u_i / d x_j`` [1/s], world frame.

    Returns
    -------
    ndarray, shape (n, 3)
        Material acceleration [m/s^2], world frame.

    """
    return du_dt + np.einsum('pij,pj->pi', grad_u, u)


# Columns of Sea.terms, one row per potential term (see _build_terms).
_KX, _KY, _KZ, _K, _KH, _OMEGA, _PSI, _ETA = range(8)
_HORIZONTAL = 8                         # w_horizontal, 3 columns
_VERTICAL = 11                          # w_vertical, 3 columns
TERM_COLUMNS = 14
"""Number of columns of :attr:`Sea.terms`."""


class Sea(NamedTuple):
    """
    Compiled form of a fluid field (see the module docstring, (W6)-(W7)).

    A named tuple of arrays and scalars only, so that the kernels :func:`kinematics` and
    :func:`elevation` take it as it is.  Get it from :attr:`FluidField.sea` or
    :attr:`RampedField.sea`; the arrays are C-contiguous and read-only.  F fields, R ramps.
    Columns of ``terms``, per potential term B cosh(K z)/cosh(K h) sin(kappa.x - Omega t
    + Psi): kappa_x, kappa_y, 0 [rad/m]; K [rad/m]; K h [-]; Omega [rad/s]; Psi [rad];
    eta amplitude [m]; w_horizontal (3) [m/s] and w_vertical (3) [m/s], the weights of
    :meth:`FluidField._build_terms` (b already divided by 1 + exp(-2 K h)).
    """

    terms: np.ndarray        # (n_terms, 14) float64, columns as above
    field_start: np.ndarray  # (F + 1,) int64: field f is terms[field_start[f]:field_start[f + 1]]
    current: np.ndarray      # (F, 3) float64, uniform current of each field, m/s, world frame
    ramps: np.ndarray        # (R, 2) float64: start time (s) and duration (s) of each blend
    factors: np.ndarray      # (F, R) int64: 0 no weight, +1 weight r_r(t), -1 weight 1 - r_r(t)
    depth: float             # water depth h, m (SWL at z = h)
    calm: bool               # every field without terms and current: kinematics is all zero


def _sea(terms: np.ndarray, field_start: np.ndarray, current: np.ndarray, ramps: np.ndarray,
         factors: np.ndarray, depth: float) -> Sea:
    """Return a :class:`Sea` of C-contiguous read-only arrays of the kernels' dtypes."""
    arrays = []
    for array, dtype, columns in ((terms, np.float64, TERM_COLUMNS),
                                  (field_start, np.int64, None), (current, np.float64, 3),
                                  (ramps, np.float64, 2), (factors, np.int64, None)):
        array = np.array(array, dtype=dtype, order='C')
        if columns is not None:
            array = array.reshape(-1, columns)
        array.setflags(write=False)
        arrays.append(array)
    terms, field_start, current, ramps, factors = arrays
    factors = factors.reshape(len(current), len(ramps))
    calm = len(terms) == 0 and not np.any(current)
    return Sea(terms, field_start, current, ramps, factors, float(depth), bool(calm))


@kernel
def _ramp_weight(t_start: float, duration: float, t: float) -> Tuple[float, float]:
    """
    Return the blend weight r(t) [-] and its rate dr/dt [1/s] of one ramp, (W6).

    r = (1 - cos(pi s)) / 2 with s = (t - t_start) / duration inside
    [t_start, t_start + duration) [s]; exactly 0 before and 1 from the end on (a step at
    ``t_start`` for ``duration`` 0 s).
    """
    if t < t_start:
        return 0.0, 0.0
    if t >= t_start + duration:
        return 1.0, 0.0
    s = math.pi * (t - t_start) / duration
    return 0.5 * (1.0 - math.cos(s)), 0.5 * math.pi / duration * math.sin(s)


@helper
def _field_weights(sea: Sea, t: float, weight: np.ndarray, rate: np.ndarray) -> None:
    """Write w_f [-] and dw_f/dt [1/s] of every field (F,) at time t [s], (W6)."""
    n_ramps = sea.ramps.shape[0]
    blend = np.empty(n_ramps)
    blend_rate = np.empty(n_ramps)
    for r in range(n_ramps):
        blend[r], blend_rate[r] = _ramp_weight(sea.ramps[r, 0], sea.ramps[r, 1], t)
    for f in range(sea.current.shape[0]):
        w = 1.0
        dw = 0.0
        for r in range(n_ramps):
            factor = sea.factors[f, r]
            if factor == 0:
                continue
            g = blend[r]
            dg = blend_rate[r]
            if factor < 0:
                g = 1.0 - g
                dg = -dg
            dw = dw * g + w * dg        # product rule
            w = w * g
        weight[f] = w
        rate[f] = dw


@helper
def _phases(terms: np.ndarray, start: int, stop: int, x0: float, x1: float, t: float,
            cos: np.ndarray, sin: np.ndarray) -> float:
    """
    Write cos and sin of theta of terms[start:stop] at (x0, x1) [m], t [s]; return eta [m].

    theta = kappa . x - Omega t + Psi (the table's kappa_z is 0), eta the elevation above
    the SWL of those terms, (W2)-(W3).
    """
    eta = 0.0
    for j in range(start, stop):
        along = x0 * terms[j, _KX] + x1 * terms[j, _KY]
        theta = along + (terms[j, _PSI] - terms[j, _OMEGA] * t)
        cos[j] = math.cos(theta)
        sin[j] = math.sin(theta)
        eta = eta + cos[j] * terms[j, _ETA]
    return eta


@kernel
def kinematics(sea: Sea, x: np.ndarray, t: float, u: np.ndarray, a: np.ndarray) -> None:
    """
    Write fluid velocity u [m/s] and material acceleration a [m/s^2] at points x [m].

    (W4)-(W7) and eq. (8.1), world frame, time ``t`` [s]: the blended velocity, waves plus
    current, and its material acceleration with the blended velocity advecting; each
    field's share is zero above that field's surface and z is clipped to [0, h + eta_f]
    (a point below the seabed sees z = 0).  ``x``, ``u`` and ``a`` float64, shape (n, 3);
    ``u`` and ``a`` are written, not read.
    """
    n = x.shape[0]
    if sea.calm:
        for i in range(n):
            for d in range(3):
                u[i, d] = 0.0
                a[i, d] = 0.0
        return
    terms = sea.terms
    start_of = sea.field_start
    n_fields = sea.current.shape[0]
    n_terms = terms.shape[0]
    weight = np.empty(n_fields)
    rate = np.empty(n_fields)
    _field_weights(sea, t, weight, rate)
    cos = np.empty(n_terms)
    sin = np.empty(n_terms)
    p = np.empty(n_terms)
    q = np.empty(n_terms)
    u_field = np.empty((n_fields, 3))
    wet = np.zeros(n_fields, dtype=np.bool_)
    for i in range(n):
        x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
        big_u0 = 0.0
        big_u1 = 0.0
        big_u2 = 0.0
        for f in range(n_fields):
            wet[f] = False
            if weight[f] == 0.0 and rate[f] == 0.0:
                continue
            start, stop = start_of[f], start_of[f + 1]
            surface = _phases(terms, start, stop, x0, x1, t, cos, sin) + sea.depth
            if not x2 <= surface:       # above this field's surface (or not a number)
                continue
            wet[f] = True
            z = min(max(x2, 0.0), surface)
            # p, q: cosh(K z)/cosh(K h) and sinh(K z)/cosh(K h) times 1 + exp(-2 K h).
            h0 = h1 = h2 = v0 = v1 = v2 = 0.0
            for j in range(start, stop):
                kz = z * terms[j, _K]
                up = math.exp(kz - terms[j, _KH])
                down = math.exp(-kz - terms[j, _KH])
                p[j] = up + down
                q[j] = up - down
                pc = p[j] * cos[j]
                qs = q[j] * sin[j]
                h0 = h0 + pc * terms[j, _HORIZONTAL]
                h1 = h1 + pc * terms[j, _HORIZONTAL + 1]
                h2 = h2 + pc * terms[j, _HORIZONTAL + 2]
                v0 = v0 + qs * terms[j, _VERTICAL]
                v1 = v1 + qs * terms[j, _VERTICAL + 1]
                v2 = v2 + qs * terms[j, _VERTICAL + 2]
            u_field[f, 0] = (h0 + v0) + sea.current[f, 0]
            u_field[f, 1] = (h1 + v1) + sea.current[f, 1]
            u_field[f, 2] = (h2 + v2) + sea.current[f, 2]
            big_u0 = big_u0 + weight[f] * u_field[f, 0]
            big_u1 = big_u1 + weight[f] * u_field[f, 1]
            big_u2 = big_u2 + weight[f] * u_field[f, 2]
        a0 = a1 = a2 = 0.0
        for f in range(n_fields):
            if not wet[f]:
                continue
            # Along U each term's phase changes at kappa . U_h - Omega and its depth
            # function at K U_z: D(p cos)/Dt = (Omega - kappa . U_h) p sin + K U_z q cos,
            # D(q sin)/Dt = -(Omega - kappa . U_h) q cos + K U_z p sin, (W5) and (W7).
            f0 = f1 = f2 = 0.0
            for j in range(start_of[f], start_of[f + 1]):
                phase_rate = terms[j, _OMEGA] - (big_u0 * terms[j, _KX]
                                                 + big_u1 * terms[j, _KY])
                lift = big_u2 * terms[j, _K]
                ps = p[j] * sin[j]
                qc = q[j] * cos[j]
                along_h = phase_rate * ps + lift * qc
                along_v = lift * ps - phase_rate * qc
                f0 = f0 + (along_h * terms[j, _HORIZONTAL] + along_v * terms[j, _VERTICAL])
                f1 = f1 + (along_h * terms[j, _HORIZONTAL + 1]
                           + along_v * terms[j, _VERTICAL + 1])
                f2 = f2 + (along_h * terms[j, _HORIZONTAL + 2]
                           + along_v * terms[j, _VERTICAL + 2])
            a0 = a0 + (weight[f] * f0 + rate[f] * u_field[f, 0])
            a1 = a1 + (weight[f] * f1 + rate[f] * u_field[f, 1])
            a2 = a2 + (weight[f] * f2 + rate[f] * u_field[f, 2])
        u[i, 0] = big_u0
        u[i, 1] = big_u1
        u[i, 2] = big_u2
        a[i, 0] = a0
        a[i, 1] = a1
        a[i, 2] = a2


@kernel
def elevation(sea: Sea, x: np.ndarray, t: float, out: np.ndarray) -> None:
    """
    Write the blended free-surface elevation above the SWL [m] into out (n,).

    eta = sum_f w_f eta_f, (W2)-(W3) and (W7), at horizontal positions ``x`` (n, >= 2)
    [m], world frame (columns beyond the second are ignored), time ``t`` [s]; the surface
    is at z = depth + eta.  ``x`` and ``out`` float64.
    """
    n_fields = sea.current.shape[0]
    n_terms = sea.terms.shape[0]
    weight = np.empty(n_fields)
    rate = np.empty(n_fields)
    _field_weights(sea, t, weight, rate)
    cos = np.empty(n_terms)
    sin = np.empty(n_terms)
    for i in range(x.shape[0]):
        eta = 0.0
        for f in range(n_fields):
            if weight[f] == 0.0:
                continue
            eta = eta + weight[f] * _phases(sea.terms, sea.field_start[f],
                                            sea.field_start[f + 1], x[i, 0], x[i, 1], t,
                                            cos, sin)
        out[i] = eta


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


def _kinematics(sea: Sea, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray]:
    """Return u [m/s], a [m/s^2] (n, 3) of :func:`kinematics` at x (n, 3) [m], t [s]."""
    x = np.require(x, np.float64, 'CW')      # one compiled signature: C, writable
    if x.ndim != 2 or x.shape[1] < 3:
        raise ValueError(f'x: must have shape (n, 3) (got {x.shape})')
    u = np.empty((len(x), 3))
    a = np.empty((len(x), 3))
    kinematics(sea, x, float(t), u, a)
    return u, a


def _elevation(sea: Sea, xy: np.ndarray, t: float) -> np.ndarray:
    """Return eta [m] (n,) of :func:`elevation` at xy (n, >= 2) [m], t [s]."""
    xy = np.require(xy, np.float64, 'CW')
    if xy.ndim != 2 or xy.shape[1] < 2:
        raise ValueError(f'xy: must have shape (n, 2) or (n, 3) (got {xy.shape})')
    out = np.empty(len(xy))
    elevation(sea, xy, float(t), out)
    return out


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
                                 self._eta_amp, self._w_horizontal, self._w_vertical])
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


class RampedField:
    """
    Blend from one sea state to another over a time window, C^1 in time.

    With the weight r(t) = (1 - cos(pi s)) / 2, s = (t - t_start) / duration clipped to
    [0, 1] (r and dr/dt continuous, dr/dt = 0 at both ends), the blended field is
    u = (1 - r) u_old + r u_new (and likewise the elevation and the velocity gradient),
    and its local derivative carries the term dr/dt (u_new - u_old), so that the
    material acceleration (8.1) is that of the blended velocity.  Before ``t_start`` it
    is exactly ``old``; from ``t_start + duration`` on exactly ``new`` (the caller may
    then replace the ramp by ``new``).  ``old`` may itself be a ramp (a change arriving
    during a ramp).  A point between the two surfaces gets the share of the field whose
    surface is above it.  Evaluated by the kernels through :attr:`sea`, the fields of
    ``old`` and ``new`` with their blends, (W6)-(W7).

    Parameters
    ----------
    old, new : Field
        Fields before and after, same water depth.
    t_start : float
        Start of the blend [s].
    duration : float
        Length of the blend [s], >= 0; 0 is a step at ``t_start``.

    Raises
    ------
    ValueError
        Non-finite times, negative duration (``waves.ramp_time``) or different depths
        (``water.depth``).

    """

    def __init__(self, old: Field, new: Field, t_start: float, duration: float) -> None:
        self._t_start = _finite(t_start, 'ramp.t_start')
        self._duration = _finite(duration, 'waves.ramp_time')
        if self._duration < 0.0:
            raise _error('waves.ramp_time', f'must be >= 0 s (got {self._duration:g})')
        if old.depth != new.depth:
            raise _error('water.depth', f'cannot change during a ramp (from {old.depth:g} '
                                        f'to {new.depth:g} m)')
        self._old = old
        self._new = new
        # Fields of old, then of new; their ramps, then this one: factor -1 on the
        # fields of old, +1 on those of new (W6).
        first, second = old.sea, new.sea
        n_old, n_new = len(first.current), len(second.current)
        factors = np.zeros((n_old + n_new, len(first.ramps) + len(second.ramps) + 1),
                           dtype=np.int64)
        factors[:n_old, :len(first.ramps)] = first.factors
        factors[n_old:, len(first.ramps):-1] = second.factors
        factors[:n_old, -1] = -1
        factors[n_old:, -1] = 1
        self._sea = _sea(np.concatenate([first.terms, second.terms]),
                         np.concatenate([first.field_start,
                                         second.field_start[1:] + len(first.terms)]),
                         np.concatenate([first.current, second.current]),
                         np.concatenate([first.ramps, second.ramps,
                                         [[self._t_start, self._duration]]]),
                         factors, new.depth)

    @property
    def old(self) -> Field:
        """Field before ``t_start``."""
        return self._old

    @property
    def new(self) -> Field:
        """Field from ``t_end`` on."""
        return self._new

    @property
    def t_end(self) -> float:
        """End of the blend [s]; from then on the field is exactly ``new``."""
        return self._t_start + self._duration

    @property
    def depth(self) -> float:
        """Water depth h [m]; the SWL is at z = h in the world frame."""
        return self._new.depth

    @property
    def is_calm(self) -> bool:
        """Return True when both fields are calm."""
        return self._old.is_calm and self._new.is_calm

    @property
    def sea(self) -> Sea:
        """Compiled form (fields of old and new, blends (W6)), built at construction."""
        return self._sea

    def current_at(self, t: float) -> np.ndarray:
        """Return the blended current (1 - r) U_old + r U_new [m/s], shape (3,), at t [s]."""
        r, _ = self.weight(t)
        return (1.0 - r) * self._old.current_at(t) + r * self._new.current_at(t)

    def weight(self, t: float) -> Tuple[float, float]:
        """Return the blend weight r(t) [-] of ``new`` and its rate dr/dt [1/s]."""
        r, dr_dt = _ramp_weight(self._t_start, self._duration, float(t))
        return float(r), float(dr_dt)

    def _settled(self, t: float) -> Optional[Field]:
        """Return the field in force at t outside the blend window, else None."""
        if t < self._t_start:
            return self._old
        if t >= self.t_end:
            return self._new
        return None

    def elevation(self, xy: np.ndarray, t: float) -> np.ndarray:
        """Return the blended elevation above the SWL [m], shape (n,), (W7); see FluidField."""
        return _elevation(self._sea, xy, t)

    def kinematics(self, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """Return blended velocity [m/s] and its material acceleration [m/s^2], (n, 3), (W7)."""
        return _kinematics(self._sea, x, t)

    def velocity_derivatives(
            self, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        Return blended u (n, 3), du/dt (n, 3) with the dr/dt term, grad u (n, 3, 3).

        The numpy composition of the two fields' :meth:`velocity_derivatives`, kept as
        the independent check of the kernel :func:`kinematics` (tests): with
        :func:`material_acceleration` it gives the acceleration (W7) to rounding.
        """
        field = self._settled(t)
        if field is not None:
            return field.velocity_derivatives(x, t)
        r, dr_dt = self.weight(t)
        u_old, dt_old, grad_old = self._old.velocity_derivatives(x, t)
        u_new, dt_new, grad_new = self._new.velocity_derivatives(x, t)
        return ((1.0 - r) * u_old + r * u_new,
                (1.0 - r) * dt_old + r * dt_new + dr_dt * (u_new - u_old),
                (1.0 - r) * grad_old + r * grad_new)
