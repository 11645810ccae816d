"""
Compiled form of a fluid field and its kernels: velocity, acceleration, elevation.

The theory, with its labels (W1)-(W5), is in the docstring of :mod:`.waves`.

Compiled form
-------------
The physics is written once, in two cached numba kernels (:mod:`.compiled`; plain Python
under numba's ``NUMBA_DISABLE_JIT=1``): :func:`write_kinematics` (velocity and material
acceleration; :func:`kinematics` gives it a scratch array) and :func:`write_elevation`
(:func:`elevation` likewise). A compiled right-hand side calls them directly;
``kinematics`` and ``elevation`` of :class:`FluidField` and :class:`RampedField` only
allocate the outputs and call them. They take a :class:`Sea`, a field flattened into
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

import math
from typing import NamedTuple, Protocol, Tuple

import numpy as np

from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel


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
    crest: float             # bound of |eta|, m: the sum of the terms' eta amplitudes
    harmonic: np.ndarray     # (n_terms,) int64: the term of which this one is the second
    #                          harmonic (see _harmonics), or -1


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
    crest = float(np.abs(terms[:, _ETA]).sum())     # the blend's weights are in [0, 1]
    harmonic = _harmonics(terms, field_start)
    harmonic.setflags(write=False)
    return Sea(terms, field_start, current, ramps, factors, float(depth), bool(calm), crest,
               harmonic)


def _harmonics(terms: np.ndarray, field_start: np.ndarray) -> np.ndarray:
    """
    Return, per term, the earlier term of its field of which it is the second harmonic.

    A term whose kappa, K, K h, Omega and Psi are all exactly twice those of an earlier
    term of the same field (Stokes's second-order term: :class:`.FluidField` builds it
    by multiplying by 2, which is exact) has theta_2 = 2 theta_1 to the last bit, so the
    kernels take cos and sin of 2 theta_1 and exp(2 a) as the products of the first
    term's (one sincos and two exp fewer per point: a Stokes wave's kinematics cost
    about half).  -1 for every other term; shape (n_terms,) int64.
    """
    columns = [_KX, _KY, _K, _KH, _OMEGA, _PSI]
    harmonic = np.full(len(terms), -1, dtype=np.int64)
    for f in range(len(field_start) - 1):
        for j in range(field_start[f], field_start[f + 1]):
            for b in range(field_start[f], j):
                if harmonic[b] < 0 and np.all(terms[j, columns] == 2.0 * terms[b, columns]):
                    harmonic[j] = b
                    break
    return harmonic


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


@kernel
def scratch_size(sea: Sea) -> int:
    """Return the scratch length of :func:`write_kinematics` and :func:`write_elevation`."""
    return 7 * sea.terms.shape[0] + 6 * sea.current.shape[0] + 2 * sea.ramps.shape[0]


@helper
def _field_weights(sea: Sea, t: float, weight: np.ndarray, rate: np.ndarray,
                   blend: np.ndarray, blend_rate: np.ndarray) -> None:
    """
    Write w_f [-] and dw_f/dt [1/s] of every field (F,) at time t [s], (W6).

    ``blend`` and ``blend_rate`` (R,) are scratch: r_r(t) and its rate.
    """
    n_ramps = sea.ramps.shape[0]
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


@helper(inline='always')
def _phases(terms: np.ndarray, harmonic: np.ndarray, start: int, stop: int, x0: float,
            x1: float, t: float, cos: np.ndarray, sin: np.ndarray) -> float:
    """
    Write cos and sin of theta of terms[start:stop] at (x0, x1) [m], t [s]; return eta [m].

    theta = kappa . x - Omega t + Psi (the table's kappa_z is 0), eta the elevation above
    the SWL of those terms, (W2)-(W3); a second harmonic (``harmonic``, :func:`_harmonics`)
    by the double-angle formulas from its first term's.
    """
    eta = 0.0
    for j in range(start, stop):
        b = harmonic[j]
        if b >= 0:
            c, s = cos[b], sin[b]
            cos[j] = (c - s) * (c + s)
            sin[j] = 2.0 * s * c
        else:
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

    :func:`write_kinematics` with a scratch array of its own.
    """
    write_kinematics(sea, x, t, u, a, np.empty(scratch_size(sea)))


@kernel
def write_kinematics(sea: Sea, x: np.ndarray, t: float, u: np.ndarray, a: np.ndarray,
                     scratch: np.ndarray) -> None:
    """
    Write fluid velocity u [m/s] and material acceleration a [m/s^2] at points x [m].

    (W4)-(W7) and eq. (8.1), world frame, time ``t`` [s]: the blended velocity, waves plus
    current, and its material acceleration with the blended velocity advecting; each
    field's share is zero above that field's surface and z is clipped to [0, h + eta_f]
    (a point below the seabed sees z = 0).  ``x``, ``u`` and ``a`` float64, shape (n, 3);
    ``u`` and ``a`` are written, not read.  ``scratch`` float64 (:func:`scratch_size`,)
    is overwritten (allocating its dozen arrays cost about 0.8 us a call, a fifth of the
    kinematics of §11's 36 points).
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
    n_ramps = sea.ramps.shape[0]
    weight = scratch[:n_fields]
    rate = scratch[n_fields:2 * n_fields]
    wet = scratch[2 * n_fields:3 * n_fields]        # 1: the point is below field f's surface
    u_field = scratch[3 * n_fields:6 * n_fields]    # (F, 3) flattened
    at = 6 * n_fields
    cos = scratch[at:at + n_terms]
    sin = scratch[at + n_terms:at + 2 * n_terms]
    p = scratch[at + 2 * n_terms:at + 3 * n_terms]
    q = scratch[at + 3 * n_terms:at + 4 * n_terms]
    ups = scratch[at + 4 * n_terms:at + 5 * n_terms]
    downs = scratch[at + 5 * n_terms:at + 6 * n_terms]
    decay = scratch[at + 6 * n_terms:at + 7 * n_terms]  # exp(-2 K h): see the depth loop
    at += 7 * n_terms
    _field_weights(sea, t, weight, rate, scratch[at:at + n_ramps],
                   scratch[at + n_ramps:at + 2 * n_ramps])
    harmonic = sea.harmonic
    for j in range(n_terms):
        decay[j] = math.exp(-2.0 * terms[j, _KH])
    for i in range(n):
        x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
        big_u0 = 0.0
        big_u1 = 0.0
        big_u2 = 0.0
        for f in range(n_fields):
            wet[f] = 0.0
            if weight[f] == 0.0 and rate[f] == 0.0:
                continue
            start, stop = start_of[f], start_of[f + 1]
            surface = _phases(terms, harmonic, start, stop, x0, x1, t, cos, sin) + sea.depth
            if not x2 <= surface:       # above this field's surface (or not a number)
                continue
            wet[f] = 1.0
            z = min(max(x2, 0.0), surface)
            # p, q: cosh(K z)/cosh(K h) and sinh(K z)/cosh(K h) times 1 + exp(-2 K h);
            # exp(2 a) of a second harmonic as exp(a)^2 of its first term's, and
            # exp(-K z - K h) as exp(-2 K h) / exp(K z - K h) where that does not underflow.
            h0 = h1 = h2 = v0 = v1 = v2 = 0.0
            for j in range(start, stop):
                b = harmonic[j]
                if b >= 0:
                    up = ups[b] * ups[b]
                    down = downs[b] * downs[b]
                else:
                    kz = z * terms[j, _K]
                    up = math.exp(kz - terms[j, _KH])
                    if decay[j] > 0.0:
                        down = decay[j] / up
                    else:
                        down = math.exp(-kz - terms[j, _KH])
                ups[j] = up
                downs[j] = down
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
            u_field[3 * f] = (h0 + v0) + sea.current[f, 0]
            u_field[3 * f + 1] = (h1 + v1) + sea.current[f, 1]
            u_field[3 * f + 2] = (h2 + v2) + sea.current[f, 2]
            big_u0 = big_u0 + weight[f] * u_field[3 * f]
            big_u1 = big_u1 + weight[f] * u_field[3 * f + 1]
            big_u2 = big_u2 + weight[f] * u_field[3 * f + 2]
        a0 = a1 = a2 = 0.0
        for f in range(n_fields):
            if wet[f] == 0.0:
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
            a0 = a0 + (weight[f] * f0 + rate[f] * u_field[3 * f])
            a1 = a1 + (weight[f] * f1 + rate[f] * u_field[3 * f + 1])
            a2 = a2 + (weight[f] * f2 + rate[f] * u_field[3 * f + 2])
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

    :func:`write_elevation` with a scratch array of its own.
    """
    write_elevation(sea, x, t, out, np.empty(scratch_size(sea)))


@kernel(counted=False)
def write_elevation(sea: Sea, x: np.ndarray, t: float, out: np.ndarray,
                    scratch: np.ndarray) -> None:
    """
    Write the blended free-surface elevation above the SWL [m] into out (n,).

    eta = sum_f w_f eta_f, (W2)-(W3) and (W7), at horizontal positions ``x`` (n, >= 2)
    [m], world frame (columns beyond the second are ignored), time ``t`` [s]; the surface
    is at z = depth + eta.  ``x`` and ``out`` float64; ``scratch`` float64
    (:func:`scratch_size`,), as :func:`write_kinematics`'s, is overwritten.
    """
    n_fields = sea.current.shape[0]
    n_terms = sea.terms.shape[0]
    n_ramps = sea.ramps.shape[0]
    weight = scratch[:n_fields]
    rate = scratch[n_fields:2 * n_fields]
    cos = scratch[2 * n_fields:2 * n_fields + n_terms]
    sin = scratch[2 * n_fields + n_terms:2 * n_fields + 2 * n_terms]
    at = 2 * n_fields + 2 * n_terms
    _field_weights(sea, t, weight, rate, scratch[at:at + n_ramps],
                   scratch[at + n_ramps:at + 2 * n_ramps])
    for i in range(x.shape[0]):
        eta = 0.0
        for f in range(n_fields):
            if weight[f] == 0.0:
                continue
            eta = eta + weight[f] * _phases(sea.terms, sea.harmonic, sea.field_start[f],
                                            sea.field_start[f + 1], x[i, 0], x[i, 1], t,
                                            cos, sin)
        out[i] = eta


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
