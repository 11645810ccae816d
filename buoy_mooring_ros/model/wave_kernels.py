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
_KX, _KY, _KZ, _K, _KH, _OMEGA, _PSI, _ETA, _BKX, _BKY, _BK = range(11)
TERM_COLUMNS = 11
"""Number of columns of :attr:`Sea.terms`."""


class Sea(NamedTuple):
    """
    Compiled form of a fluid field (see the module docstring, (W6)-(W7)).

    A named tuple of arrays and scalars only, so that the kernels :func:`kinematics` and
    :func:`elevation` take it as it is.  Get it from :attr:`FluidField.sea` or
    :attr:`RampedField.sea`; the arrays are C-contiguous and read-only.  F fields, R ramps.
    Columns of ``terms``, per potential term B cosh(K z)/cosh(K h) sin(kappa.x - Omega t
    + Psi): kappa_x, kappa_y, 0 [rad/m]; K [rad/m]; K h [-]; Omega [rad/s]; Psi [rad];
    eta amplitude [m]; b kappa_x, b kappa_y, b K [m/s], the velocity weights of
    :meth:`FluidField._build_terms` (b = B / (1 + exp(-2 K h)): the horizontal velocity
    is b kappa p cos theta, the vertical b K q sin theta, with p, q the depth functions
    of :func:`write_kinematics`).
    """

    terms: np.ndarray        # (n_terms, 14) float64, columns as above
    field_start: np.ndarray  # (F + 1,) int64: field f is terms[field_start[f]:field_start[f + 1]]
    current: np.ndarray      # (F, 3) float64, uniform current of each field, m/s, world frame
    ramps: np.ndarray        # (R, 2) float64: start time (s) and duration (s) of each blend
    factors: np.ndarray      # (F, R) int64: 0 no weight, +1 weight r_r(t), -1 weight 1 - r_r(t)
    depth: float             # water depth h, m (SWL at z = h)
    calm: bool               # every field without terms and current: kinematics is all zero
    crest: float             # bound of |eta|, m: the sum of the terms' eta amplitudes
    paired: np.ndarray       # (n_terms,) bool: the next term is this one's second harmonic
    #                          (see _pairs)
    lowest: np.ndarray       # (F,) float64, m: depth minus field f's sum of eta amplitudes,
    #                          at or below which a point is under that field's surface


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
    paired = _pairs(terms, field_start)
    lowest = np.array([depth - np.abs(terms[field_start[f]:field_start[f + 1], _ETA]).sum()
                       for f in range(len(current))], dtype=np.float64)
    for array in (paired, lowest):
        array.setflags(write=False)
    return Sea(terms, field_start, current, ramps, factors, float(depth), bool(calm), crest,
               paired, lowest)


def _pairs(terms: np.ndarray, field_start: np.ndarray) -> np.ndarray:
    """
    Return, per term, whether the next term of its field is its second harmonic.

    A term whose kappa, K, K h, Omega and Psi are all exactly twice those of the term
    before it in the same field (Stokes's second-order term: :class:`.FluidField` builds
    it right after the first, multiplying by 2, which is exact) has theta_2 = 2 theta_1
    to the last bit, so the kernels take cos and sin of 2 theta_1 and exp(2 a) as the
    products of the first term's (one sincos and two exp fewer per point: a Stokes
    wave's kinematics cost about half).  Shape (n_terms,) bool; a harmonic's own entry is
    False, so that no term is the first of two pairs.
    """
    columns = [_KX, _KY, _K, _KH, _OMEGA, _PSI]
    paired = np.zeros(len(terms), dtype=np.bool_)
    for f in range(len(field_start) - 1):
        j = field_start[f]
        while j + 1 < field_start[f + 1]:
            paired[j] = np.all(terms[j + 1, columns] == 2.0 * terms[j, columns])
            j += 2 if paired[j] else 1
    return paired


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
    return 3 * sea.terms.shape[0] + 18 * sea.current.shape[0] + 2 * sea.ramps.shape[0]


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
def _phases(terms: np.ndarray, paired: np.ndarray, start: int, stop: int, x0: float,
            x1: float, t: float, cos: np.ndarray, sin: np.ndarray) -> float:
    """
    Return eta [m] of terms[start:stop] at (x0, x1) [m], t [s]; write cos and sin of theta.

    theta = kappa . x - Omega t + Psi (the table's kappa_z is 0), eta the elevation above
    the SWL of those terms, (W2)-(W3); cos and sin are written for the terms that are not
    a second harmonic (``paired``, :func:`_pairs`), whose own are those of twice the
    first term's theta, by the double-angle formulas.
    """
    eta = 0.0
    j = start
    while j < stop:
        theta = (x0 * terms[j, _KX] + x1 * terms[j, _KY]) + (
            terms[j, _PSI] - terms[j, _OMEGA] * t)
        c = math.cos(theta)
        s = math.sin(theta)
        cos[j] = c
        sin[j] = s
        eta = eta + c * terms[j, _ETA]
        if paired[j]:
            eta = eta + ((c - s) * (c + s)) * terms[j + 1, _ETA]
            j += 2
        else:
            j += 1
    return eta


@helper(inline='always')
def _term(terms: np.ndarray, j: int, c: float, s: float, up: float, down: float) -> Tuple:
    """
    Return the 15 sums of :func:`_field_sums` of term j alone, at cos, sin theta = c, s.

    ``up`` = exp(K z - K h) and ``down`` = exp(-K z - K h), so that p = up + down and
    q = up - down are cosh(K z)/cosh(K h) and sinh(K z)/cosh(K h) times 1 + exp(-2 K h),
    which the weights b of the table divide out.
    """
    p = up + down
    q = up - down
    ps = p * s
    qc = q * c
    bkx = terms[j, _BKX]
    bky = terms[j, _BKY]
    bk = terms[j, _BK]
    # (W5) along U: D(p cos)/Dt = (Omega - kappa . U_h) p sin + K U_z q cos and
    # D(q sin)/Dt = -(Omega - kappa . U_h) q cos + K U_z p sin, with the weights b kappa
    # (horizontal) and b K (vertical); the parts of kappa . U_h and U_z kept apart.
    along = (ps * bkx, ps * bky, -qc * bk)
    lift = (qc * bkx, qc * bky, ps * bk)
    omega = terms[j, _OMEGA]
    kx = terms[j, _KX]
    ky = terms[j, _KY]
    k = terms[j, _K]
    return (p * c * bkx, p * c * bky, q * s * bk,
            omega * along[0], omega * along[1], omega * along[2],
            kx * along[0], kx * along[1], kx * along[2],
            ky * along[0], ky * along[1], ky * along[2],
            k * lift[0], k * lift[1], k * lift[2])


@helper(inline='always')
def _field_sums(terms: np.ndarray, paired: np.ndarray, decay: np.ndarray, start: int,
                stop: int, x0: float, x1: float, z: float, t: float, phased: bool,
                cos: np.ndarray, sin: np.ndarray) -> Tuple:
    """
    Return the wave velocity of terms[start:stop] and its rates, 15 sums, at one point.

    At (x0, x1) [m] and height z [m] (already clipped), time t [s]: the velocity u (3,)
    [m/s] of (W4) and the three-vectors A, X, Y, Z [m/s^2, m/s] such that the
    terms' (W5) advected by a velocity U is A - U_x X - U_y Y + U_z Z (the phase rate
    Omega - kappa . U_h and the depth rate K U_z are linear in U, which is not known
    until every field is summed).  ``phased``: cos and sin of the terms' theta are
    already in ``cos`` and ``sin`` (:func:`_phases`); ``decay`` holds exp(-2 K h), 0
    where it underflows.
    """
    u0 = u1 = u2 = a0 = a1 = a2 = x_0 = x_1 = x_2 = y0 = y1 = y2 = z0 = z1 = z2 = 0.0
    j = start
    while j < stop:
        if phased:
            c = cos[j]
            s = sin[j]
        else:
            theta = (x0 * terms[j, _KX] + x1 * terms[j, _KY]) + (
                terms[j, _PSI] - terms[j, _OMEGA] * t)
            c = math.cos(theta)
            s = math.sin(theta)
        # exp(-K z - K h) as exp(-2 K h) / exp(K z - K h) where that does not underflow.
        up = math.exp(z * terms[j, _K] - terms[j, _KH])
        if decay[j] > 0.0:
            down = decay[j] / up
        else:
            down = math.exp(-z * terms[j, _K] - terms[j, _KH])
        d = _term(terms, j, c, s, up, down)
        if paired[j]:       # theta, K and K h doubled: cos, sin and the exp from term j's
            e = _term(terms, j + 1, (c - s) * (c + s), 2.0 * s * c, up * up, down * down)
            d = (d[0] + e[0], d[1] + e[1], d[2] + e[2], d[3] + e[3], d[4] + e[4],
                 d[5] + e[5], d[6] + e[6], d[7] + e[7], d[8] + e[8], d[9] + e[9],
                 d[10] + e[10], d[11] + e[11], d[12] + e[12], d[13] + e[13], d[14] + e[14])
            j += 2
        else:
            j += 1
        u0, u1, u2 = u0 + d[0], u1 + d[1], u2 + d[2]
        a0, a1, a2 = a0 + d[3], a1 + d[4], a2 + d[5]
        x_0, x_1, x_2 = x_0 + d[6], x_1 + d[7], x_2 + d[8]
        y0, y1, y2 = y0 + d[9], y1 + d[10], y2 + d[11]
        z0, z1, z2 = z0 + d[12], z1 + d[13], z2 + d[14]
    return (u0, u1, u2, a0, a1, a2, x_0, x_1, x_2, y0, y1, y2, z0, z1, z2)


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
    (a point below the seabed sees z = 0).  A point at or below a field's lowest
    possible surface (:attr:`Sea.lowest`) needs no elevation, so its terms are summed in
    one pass (:func:`_field_sums`); above it the phases come first (:func:`_phases`).
    ``x``, ``u`` and ``a`` float64, shape (n, 3); ``u`` and ``a`` are written, not read.
    ``scratch`` float64 (:func:`scratch_size`,) is overwritten (allocating its arrays
    cost about 0.8 us a call, a fifth of the kinematics of §11's 36 points).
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
    sums = scratch[3 * n_fields:18 * n_fields]      # (F, 15) of _field_sums, current added
    at = 18 * n_fields
    decay = scratch[at:at + n_terms]                # exp(-2 K h): see _field_sums
    cos = scratch[at + n_terms:at + 2 * n_terms]
    sin = scratch[at + 2 * n_terms:at + 3 * n_terms]
    at += 3 * n_terms
    _field_weights(sea, t, weight, rate, scratch[at:at + n_ramps],
                   scratch[at + n_ramps:at + 2 * n_ramps])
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
            phased = not x2 <= sea.lowest[f]        # near the surface (or not a number)
            if phased:
                surface = _phases(terms, sea.paired, start, stop, x0, x1, t, cos,
                                  sin) + sea.depth
                if not x2 <= surface:       # above this field's surface (or not a number)
                    continue
                z = min(max(x2, 0.0), surface)
            else:
                z = max(x2, 0.0)
            wet[f] = 1.0
            d = _field_sums(terms, sea.paired, decay, start, stop, x0, x1, z, t, phased,
                            cos, sin)
            row = 15 * f
            for k in range(15):
                sums[row + k] = d[k]
            for k in range(3):
                sums[row + k] += sea.current[f, k]
            big_u0 = big_u0 + weight[f] * sums[row]
            big_u1 = big_u1 + weight[f] * sums[row + 1]
            big_u2 = big_u2 + weight[f] * sums[row + 2]
        a0 = a1 = a2 = 0.0
        for f in range(n_fields):
            if wet[f] == 0.0:
                continue
            row = 15 * f
            f0 = (sums[row + 3] - big_u0 * sums[row + 6] - big_u1 * sums[row + 9]
                  + big_u2 * sums[row + 12])
            f1 = (sums[row + 4] - big_u0 * sums[row + 7] - big_u1 * sums[row + 10]
                  + big_u2 * sums[row + 13])
            f2 = (sums[row + 5] - big_u0 * sums[row + 8] - big_u1 * sums[row + 11]
                  + big_u2 * sums[row + 14])
            a0 = a0 + (weight[f] * f0 + rate[f] * sums[row])
            a1 = a1 + (weight[f] * f1 + rate[f] * sums[row + 1])
            a2 = a2 + (weight[f] * f2 + rate[f] * sums[row + 2])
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
            eta = eta + weight[f] * _phases(sea.terms, sea.paired, sea.field_start[f],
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
