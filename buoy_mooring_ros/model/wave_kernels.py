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
_SUMS = 15          # per point: u, then A, X, Y, Z of _add_term (three components each)
_POINT_ARRAYS = 7   # per point: z, theta, cos, sin, up, down, whether under the surface
CHUNK = 64
"""Points the kinematics take at a time: their 37 arrays of a value per point, 19 kB."""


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

    terms: np.ndarray        # (n_terms, 11) float64, columns as above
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
    return (2 * sea.current.shape[0] + 2 * sea.ramps.shape[0]
            + (_POINT_ARRAYS + 2 * _SUMS) * CHUNK)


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
def _field_elevation(terms: np.ndarray, paired: np.ndarray, start: int, stop: int,
                     x0: float, x1: float, t: float) -> float:
    """
    Return eta [m] of terms[start:stop] at (x0, x1) [m], t [s], (W2)-(W3).

    eta the elevation above the SWL of those terms, with theta = kappa . x - Omega t + Psi
    (the table's kappa_z is 0); a second harmonic (``paired``, :func:`_pairs`) by the
    double-angle formula from its first term's theta.
    """
    eta = 0.0
    j = start
    while j < stop:
        theta = (x0 * terms[j, _KX] + x1 * terms[j, _KY]) + (
            terms[j, _PSI] - terms[j, _OMEGA] * t)
        c = math.cos(theta)
        eta = eta + c * terms[j, _ETA]
        if paired[j]:
            s = math.sin(theta)
            eta = eta + ((c - s) * (c + s)) * terms[j + 1, _ETA]
            j += 2
        else:
            j += 1
    return eta


@helper(counted=False)
def _add_term(terms: np.ndarray, j: int, harmonic: bool, trig: np.ndarray,
              sums: np.ndarray, n: int) -> None:
    """
    Add term j's velocity and rates at the first n points to ``sums`` (15, >= n), (W4)-(W5).

    ``trig`` (4, n) holds cos theta, sin theta, exp(K z - K h) and exp(-K z - K h) of the
    term (of the first term of a Stokes pair for its ``harmonic``, whose cos, sin and
    exponentials are their double angle and squares).  With p = up + down and
    q = up - down (cosh(K z)/cosh(K h) and sinh(K z)/cosh(K h) times 1 + exp(-2 K h),
    which the weights b of the table divide out), the velocity is (b kappa p cos theta,
    b K q sin theta) and (W5) advected by a velocity U is A - U_x X - U_y Y + U_z Z:
    D(p cos)/Dt = (Omega - kappa . U_h) p sin + K U_z q cos and D(q sin)/Dt =
    -(Omega - kappa . U_h) q cos + K U_z p sin, the parts in U kept apart because U is
    known only once every field is summed.
    """
    bkx = terms[j, _BKX]
    bky = terms[j, _BKY]
    bk = terms[j, _BK]
    omega = terms[j, _OMEGA]
    kx = terms[j, _KX]
    ky = terms[j, _KY]
    k = terms[j, _K]
    for i in range(n):
        c, s, up, down = trig[0, i], trig[1, i], trig[2, i], trig[3, i]
        if harmonic:
            c, s = (c - s) * (c + s), 2.0 * s * c
            up = up * up
            down = down * down
        p = up + down
        q = up - down
        ps = p * s
        qc = q * c
        along0, along1, along2 = ps * bkx, ps * bky, -qc * bk
        lift0, lift1, lift2 = qc * bkx, qc * bky, ps * bk
        sums[0, i] += p * c * bkx
        sums[1, i] += p * c * bky
        sums[2, i] += q * s * bk
        sums[3, i] += omega * along0
        sums[4, i] += omega * along1
        sums[5, i] += omega * along2
        sums[6, i] += kx * along0
        sums[7, i] += kx * along1
        sums[8, i] += kx * along2
        sums[9, i] += ky * along0
        sums[10, i] += ky * along1
        sums[11, i] += ky * along2
        sums[12, i] += k * lift0
        sums[13, i] += k * lift1
        sums[14, i] += k * lift2


@helper(counted=False)
def _field_sums(terms: np.ndarray, paired: np.ndarray, start: int, stop: int,
                x: np.ndarray, z: np.ndarray, t: float, theta: np.ndarray,
                trig: np.ndarray, sums: np.ndarray) -> None:
    """
    Write the 15 sums of :func:`_add_term` of terms[start:stop] at the points (15, >= n).

    ``x`` (n, 3) the points [m], ``z`` (>= n,) their heights clipped to the seabed [m],
    t [s]; ``theta`` (>= n,) and ``trig`` (4, >= n) are scratch.  Term by term over the
    points, so that the arithmetic runs over contiguous arrays (vectorized) apart from
    the sine, cosine and exponential.
    """
    n = x.shape[0]
    for m in range(_SUMS):
        for i in range(n):
            sums[m, i] = 0.0
    j = start
    while j < stop:
        kx, ky, k, kh = terms[j, _KX], terms[j, _KY], terms[j, _K], terms[j, _KH]
        phase = terms[j, _PSI] - terms[j, _OMEGA] * t
        decay = math.exp(-2.0 * kh)
        for i in range(n):
            theta[i] = (x[i, 0] * kx + x[i, 1] * ky) + phase
        for i in range(n):
            trig[0, i] = math.cos(theta[i])
            trig[1, i] = math.sin(theta[i])
            trig[2, i] = math.exp(z[i] * k - kh)
        if decay > 0.0:     # exp(-K z - K h) as exp(-2 K h) / exp(K z - K h)
            for i in range(n):
                trig[3, i] = decay / trig[2, i]
        else:               # where exp(-2 K h) underflows
            for i in range(n):
                trig[3, i] = math.exp(-z[i] * k - kh)
        _add_term(terms, j, False, trig, sums, n)
        if paired[j]:       # theta, K and K h doubled: from term j's, (W3)
            _add_term(terms, j + 1, True, trig, sums, n)
            j += 2
        else:
            j += 1


@kernel
def kinematics(sea: Sea, x: np.ndarray, t: float, u: np.ndarray, a: np.ndarray) -> None:
    """
    Write fluid velocity u [m/s] and material acceleration a [m/s^2] at points x [m].

    :func:`write_kinematics` with a scratch array of its own.
    """
    write_kinematics(sea, x, t, u, a, np.empty(scratch_size(sea)))


@kernel(counted=False)
def write_kinematics(sea: Sea, x: np.ndarray, t: float, u: np.ndarray, a: np.ndarray,
                     scratch: np.ndarray) -> None:
    """
    Write fluid velocity u [m/s] and material acceleration a [m/s^2] at points x [m].

    (W4)-(W7) and eq. (8.1), world frame, time ``t`` [s]: the blended velocity, waves plus
    current, and its material acceleration with the blended velocity advecting; each
    field's share is zero above that field's surface (a point below the seabed sees
    z = 0).  :func:`_chunk_kinematics` on :data:`CHUNK` points at a time, so that its
    arrays of a value per point stay in the fastest cache.  ``x``, ``u`` and ``a``
    float64, shape (n, 3); ``u`` and ``a`` are written, not read.  ``scratch`` float64
    (:func:`scratch_size`,) is overwritten.
    """
    n = x.shape[0]
    if sea.calm:
        for i in range(n):
            for d in range(3):
                u[i, d] = 0.0
                a[i, d] = 0.0
        return
    n_fields = sea.current.shape[0]
    n_ramps = sea.ramps.shape[0]
    weight = scratch[:n_fields]
    rate = scratch[n_fields:2 * n_fields]
    at = 2 * n_fields
    _field_weights(sea, t, weight, rate, scratch[at:at + n_ramps],
                   scratch[at + n_ramps:at + 2 * n_ramps])
    points = scratch[at + 2 * n_ramps:]
    for start in range(0, n, CHUNK):
        stop = min(n, start + CHUNK)
        _chunk_kinematics(sea, x[start:stop], t, scratch, points, u[start:stop],
                          a[start:stop])


@helper(counted=False)
def _chunk_kinematics(sea: Sea, x: np.ndarray, t: float, scratch: np.ndarray,
                      points: np.ndarray, u: np.ndarray, a: np.ndarray) -> None:
    """
    Write u [m/s] and a [m/s^2] (n, 3) at n <= :data:`CHUNK` points x (n, 3) [m], t [s].

    Field by field, the terms are summed over the points (:func:`_field_sums`); a point
    at or below the field's lowest possible surface (:attr:`Sea.lowest`) is under it
    whatever the phases, above it the field's elevation there decides (:func:`_field_elevation`).
    The blend (W7) is linear in the fields' sums: U is the weighted sum of the
    velocities, and the acceleration A - U_x X - U_y Y + U_z Z of the weighted sums of A,
    X, Y, Z (the rate terms dw_f/dt u_f added to A).  ``scratch`` holds the fields'
    weights and rates (:func:`_field_weights`); ``points`` the arrays of a value per
    point.
    """
    n = x.shape[0]
    terms = sea.terms
    n_fields = sea.current.shape[0]
    weight = scratch[:n_fields]
    rate = scratch[n_fields:2 * n_fields]
    z = points[:CHUNK]
    theta = points[CHUNK:2 * CHUNK]
    trig = points[2 * CHUNK:6 * CHUNK].reshape((4, CHUNK))
    wet = points[6 * CHUNK:7 * CHUNK]           # 1: the point is under the field's surface
    field = points[7 * CHUNK:(7 + _SUMS) * CHUNK].reshape((_SUMS, CHUNK))
    total = points[(7 + _SUMS) * CHUNK:(7 + 2 * _SUMS) * CHUNK].reshape((_SUMS, CHUNK))
    for i in range(n):
        z[i] = max(x[i, 2], 0.0)
    for m in range(_SUMS):
        for i in range(n):
            total[m, i] = 0.0
    for f in range(n_fields):
        w, dw = weight[f], rate[f]
        if w == 0.0 and dw == 0.0:
            continue
        start, stop = sea.field_start[f], sea.field_start[f + 1]
        for i in range(n):
            x2 = x[i, 2]
            if x2 <= sea.lowest[f]:
                wet[i] = 1.0
            elif x2 <= sea.depth + _field_elevation(terms, sea.paired, start, stop,
                                                    x[i, 0], x[i, 1], t):
                wet[i] = 1.0
            else:                       # above this field's surface (or not a number)
                wet[i] = 0.0
        _field_sums(terms, sea.paired, start, stop, x, z, t, theta, trig, field)
        current = sea.current[f]
        for i in range(n):
            if wet[i] == 0.0:
                continue
            for d in range(3):
                velocity = field[d, i] + current[d]
                total[d, i] += w * velocity
                total[3 + d, i] += w * field[3 + d, i] + dw * velocity
            for m in range(6, _SUMS):
                total[m, i] += w * field[m, i]
    for i in range(n):
        big_u0, big_u1, big_u2 = total[0, i], total[1, i], total[2, i]
        for d in range(3):
            u[i, d] = total[d, i]
            a[i, d] = (total[3 + d, i] - big_u0 * total[6 + d, i] - big_u1 * total[9 + d, i]
                       + big_u2 * total[12 + d, i])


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
    n_ramps = sea.ramps.shape[0]
    weight = scratch[:n_fields]
    rate = scratch[n_fields:2 * n_fields]
    at = 2 * n_fields
    _field_weights(sea, t, weight, rate, scratch[at:at + n_ramps],
                   scratch[at + n_ramps:at + 2 * n_ramps])
    for i in range(x.shape[0]):
        eta = 0.0
        for f in range(n_fields):
            if weight[f] == 0.0:
                continue
            eta = eta + weight[f] * _field_elevation(sea.terms, sea.paired,
                                                     sea.field_start[f],
                                                     sea.field_start[f + 1], x[i, 0],
                                                     x[i, 1], t)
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
