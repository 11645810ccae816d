"""
Approximate Jacobian d(rhs)/dy of the stiff part of the equations of motion, and W.

What makes the system stiff is the axial stiffness and structural damping of the
segments (eqs. (6.1)-(7.7)): their frequencies are hundreds of times those of the buoy
and the waves.  The linearly implicit integrator (:mod:`rosenbrock`) needs the Jacobian
of exactly that part, plus the kinematic rows (3.2)-(3.3) and the Euler-parameter rates,
which are exact here; drag, fluid inertia, gravity and the gyroscopic terms are
left out, and so is the turning of the damping force with its segment (a W-method keeps
its order with an approximate Jacobian, and these terms are not stiff).

The seabed is stiff too where a mass touches it: the spring k_E of (5.3) (10^4 N/m by
default, 10^6-10^7 under chain) on a lumped mass of a fraction of a kilogram, the damper
c_E (``seabed.damping``) and the friction in its stick regime (``mu c_v``, 200 N s/m by
default) have rates of hundreds to thousands per second.  So a mass in contact gets its
own blocks: ``-M_j^-1 k_E N_3 N_3^T`` on its position and ``-M_j^-1 (D_f + c_E N_3 N_3^T)``
on its speed (:func:`seabed.friction_damping`), added to the diagonal blocks of the
masses' system.  They couple nothing else: the spring's dependence on the buoy's pose
(the mass's height is measured in N) is left out, as the W-method allows.

For a taut segment S_k with tangent t, length L and unstretched length l, the force on
its start point changes by ``K dZ + D dV`` (Z the segment vector, V the velocity of its end
relative to its start)::

    K = k ((1 - l / L) [I] + (l / L) t t^T),      D = C^S t t^T;

a slack segment contributes nothing (only D, on a line with ``slack_damping``: MoorDyn's
damping at any length, :mod:`tension`).  Lumped mass j sits between the rows S_j (before
it) and S_{j+1} (after it), so its force changes by ``K_j dY_{j-1} - (K_j + K_{j+1}) dY_j +
K_{j+1} dY_{j+1}`` (and likewise with D for the velocities); that is divided by its 3x3
mass block (9.25).  Points depend on the state as in (2.13) and (7.2): a mass at
``OG + p + q_j`` moving with ``u_j``, the attachment at ``OG + p`` moving with
``v + omega x p``, the end point fixed in N, hence turning in B against the buoy:
``dY_end = Y_end x dphi`` for a small rotation dphi of B.  The force at an attachment
moves the buoy through its translational mass and, by its moment ``p x F``, its inertia;
not a prescribed buoy (:mod:`prescribed`), whose rows have no stiff part (``lin.free``).

Compiled form: :func:`linearize` writes these blocks into a :class:`Linearization`;
:func:`factor` factors ``W = I - c J`` into a :class:`Factorization` without forming it:
the kinematic rows give ``q_j`` (and OG, the Euler parameters) in terms of the speeds,
which leaves, per line, a block-tridiagonal system in the masses' ``u_j`` (3x3 blocks),
eliminated by block LU (block Thomas), bordered by the buoy's six speeds, which are
solved through their 6x6 Schur complement (an arrow): O(number of masses) work and memory,
no matrix of the whole system.  :func:`solve` applies it.  :func:`matrix` assembles the
Jacobian as a sparse matrix, for checks.  The generic algebra of the small blocks
(products, 3x3 inverses, the LU of the 6x6 Schur complement) is :mod:`small_linalg`.

(About 670 lines in one module: the blocks of J, the factorization of W and its solve
read and write the same block layout, spelled out entry by entry in the kernels that run
every step; kept together, a change of the layout is made in one place.)
"""

from typing import NamedTuple

import numpy as np
from scipy import sparse

from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import fluid_inertia
from buoy_mooring_ros.model import prescribed
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model import seabed
from buoy_mooring_ros.model import tension
from buoy_mooring_ros.model.assembly import BuoyData
from buoy_mooring_ros.model.assembly import Inputs
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.model.assembly import Workspace
from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel
from buoy_mooring_ros.model.fluid_inertia import MassBlocks
from buoy_mooring_ros.model.layout import LineLayout
from buoy_mooring_ros.model.small_linalg import cross_matrix
from buoy_mooring_ros.model.small_linalg import inverse
from buoy_mooring_ros.model.small_linalg import inverse3
from buoy_mooring_ros.model.small_linalg import lu
from buoy_mooring_ros.model.small_linalg import lu_solve
from buoy_mooring_ros.model.small_linalg import matmul
from buoy_mooring_ros.model.vector import skew


class Structure(NamedTuple):
    """Index structure of the Jacobian (depends on the layout only)."""

    has_previous: np.ndarray    # (M,) bool: mass j has a mass before it on its line
    has_next: np.ndarray        # (M,) bool: and one after it
    first: np.ndarray           # (nu,) mass 1 of each line
    last: np.ndarray            # (nu,) mass n of each line
    first_row: np.ndarray       # (nu,) row of S_1 of each line
    arm_skew: np.ndarray        # (nu, 3, 3) [p]x of each attachment, m
    buoy_translation: np.ndarray  # (3,) 1 / translational mass, 1/kg
    buoy_rotation: np.ndarray   # (nu, 3, 3) [p]x divided row-wise by the inertia, 1/(kg m)


class Linearization(NamedTuple):
    """The blocks of the stiff Jacobian at one state (see the module docstring)."""

    k_before: np.ndarray        # (M, 3, 3) mass block^-1 K of S_j, 1/s^2
    k_after: np.ndarray         # (M, 3, 3) mass block^-1 K of S_{j+1}, 1/s^2
    d_before: np.ndarray        # (M, 3, 3) mass block^-1 D of S_j, 1/s
    d_after: np.ndarray         # (M, 3, 3) mass block^-1 D of S_{j+1}, 1/s
    seabed_damping: np.ndarray  # (M, 3, 3) mass block^-1 (D_f + c_E N_3 N_3^T), 1/s
    seabed_stiffness: np.ndarray  # (M, 3, 3) mass block^-1 k_E N_3 N_3^T, 1/s^2
    seabed_on: np.ndarray       # (1,) bool: some mass touches the seabed
    k1: np.ndarray              # (nu, 3, 3) K of S_1 of each line, N/m
    d1: np.ndarray              # (nu, 3, 3) D of S_1 of each line, N s/m
    rate: np.ndarray            # (4, 3) d(dq/dt)/d omega of the Euler parameters
    self_rate: np.ndarray       # (4, 4) d(dq/dt)/dq
    end_turn: np.ndarray        # (nu, 3, 4) dY_end/dq of each end point, m
    og: np.ndarray              # (3,) OG . b, m
    omega: np.ndarray           # (3,) rad/s
    arms: np.ndarray            # (M, 3) p + q_j of each mass, m
    scratch: np.ndarray         # (4, 3, 3)
    free: np.ndarray            # (1,) 1 for a free buoy, 0 for a prescribed one (no buoy rows)


class Factorization(NamedTuple):
    """``I - c J`` factored (see :func:`factor`); ``c`` (s) is its first entry."""

    c: np.ndarray               # (1,) the factor c = gamma h, s
    r: np.ndarray               # (3, 3) (I + c [omega]x)^-1
    p: np.ndarray               # (4, 4) (I - c dq'/dq)^-1 (Euler parameters)
    rs: np.ndarray              # (M, 3, 3) R [arm_j]x
    lower: np.ndarray           # (M, 3, 3) block (j, j - 1) of the speeds' system
    upper: np.ndarray           # (M, 3, 3) U_j D_j^-1-eliminated: D_j'^-1 (block (j, j + 1))
    pivot_inverse: np.ndarray   # (M, 3, 3) inverses of the eliminated diagonal blocks
    x_border: np.ndarray        # (M, 3, 6) A^-1 of the buoy's columns
    kq: np.ndarray              # (nu, 6, 3) buoy rows: pre K_1
    c_rows: np.ndarray          # (nu, 6, 3) buoy rows on the first masses' speeds
    schur: np.ndarray           # (6, 6) LU of the buoy's Schur complement
    pivots: np.ndarray          # (6,) its row pivots
    y: np.ndarray               # (M, 3) scratch of solve
    rbq: np.ndarray             # (M, 3) scratch of solve
    small: np.ndarray           # (8, 6, 6) scratch


# ------------------------------------------------------------------ the blocks
def structure(model: MooringModel) -> Structure:
    """Return the index structure of the Jacobian of ``model``."""
    layout = model.layout
    point = layout.mass_index
    has_previous = np.isin(point - 1, point)
    has_next = np.isin(point + 1, point)
    arm_skew = skew(layout.attachment)
    return Structure(
        has_previous=has_previous, has_next=has_next,
        first=np.flatnonzero(~has_previous).astype(np.int64),
        last=np.flatnonzero(~has_next).astype(np.int64),
        first_row=layout.attachment_index.copy(), arm_skew=arm_skew,
        buoy_translation=1.0 / model.buoy.translational_mass,
        buoy_rotation=arm_skew / model.buoy.inertia[None, :, None])


def empty_linearization(model: MooringModel) -> Linearization:
    """Return zeroed arrays of a :class:`Linearization` of ``model``."""
    n, nu = model.n_masses, len(model.line_names)
    return Linearization(
        k_before=np.zeros((n, 3, 3)), k_after=np.zeros((n, 3, 3)),
        d_before=np.zeros((n, 3, 3)), d_after=np.zeros((n, 3, 3)),
        seabed_damping=np.zeros((n, 3, 3)), seabed_stiffness=np.zeros((n, 3, 3)),
        seabed_on=np.zeros(1, np.bool_),
        k1=np.zeros((nu, 3, 3)), d1=np.zeros((nu, 3, 3)), rate=np.zeros((4, 3)),
        self_rate=np.zeros((4, 4)), end_turn=np.zeros((nu, 3, 4)), og=np.zeros(3),
        omega=np.zeros(3), arms=np.zeros((n, 3)), scratch=np.zeros((4, 3, 3)),
        free=np.ones(1))


def empty_factorization(model: MooringModel) -> Factorization:
    """Return zeroed arrays of a :class:`Factorization` of ``model``."""
    n, nu = model.n_masses, len(model.line_names)
    return Factorization(
        c=np.zeros(1), r=np.zeros((3, 3)), p=np.eye(4), rs=np.zeros((n, 3, 3)),
        lower=np.zeros((n, 3, 3)), upper=np.zeros((n, 3, 3)),
        pivot_inverse=np.zeros((n, 3, 3)), x_border=np.zeros((n, 3, 6)),
        kq=np.zeros((nu, 6, 3)), c_rows=np.zeros((nu, 6, 3)), schur=np.zeros((6, 6)),
        pivots=np.zeros(6, np.int64), y=np.zeros((n, 3)), rbq=np.zeros((n, 3)),
        small=np.zeros((8, 6, 6)))


@helper
def _segment_blocks(unstretched: np.ndarray, stiffness: np.ndarray, damping: np.ndarray,
                    slack_damping: np.ndarray, length: np.ndarray, tangent: np.ndarray,
                    row: int, slack_as_taut: bool, stiff: np.ndarray,
                    damp: np.ndarray) -> None:
    """
    Write K and D (3, 3) of ``row``, see the module docstring.

    ``unstretched``, ``stiffness``, ``damping``, ``slack_damping`` (P - 1,) are the
    layout's ``length``, ``stiffness``, ``damping`` and ``slack_damping``; ``length``
    (P - 1,) and ``tangent`` (P - 1, 3) the present lengths and unit tangents.

    A slack segment has the damping block of ``slack_damping`` only, unless
    ``slack_as_taut``: then it gets the axial blocks
    ``k t t^T`` and ``C^S t t^T`` of a segment just taut, so that W stays implicit in
    the segments that snap taut within a step (what keeps steps far longer than the
    axial period stable; the W-method's order does not depend on the choice).
    """
    taut = length[row] > unstretched[row]
    t = tangent[row]
    on = taut or slack_as_taut
    ratio = unstretched[row] / length[row] if taut else 1.0
    k = stiffness[row] if on else 0.0
    cs = damping[row] if on else slack_damping[row]
    for i in range(3):
        for j in range(3):
            outer = t[i] * t[j]
            stiff[i, j] = k * ratio * outer
            damp[i, j] = cs * outer
        stiff[i, i] += k * (1.0 - ratio)


@kernel
def linearize(t: float, y: np.ndarray, base_layout: LineLayout, base_blocks: MassBlocks,
              buoy: BuoyData, inputs: Inputs, st: Structure, slack_as_taut: bool,
              lin: Linearization, work: Workspace) -> None:
    """
    Write the blocks of the stiff Jacobian at (``t`` s, ``y``) into ``lin``.

    ``slack_as_taut``: slack segments get the blocks of a taut one (:func:`_segment_blocks`).
    The springs and mass blocks are those at the winches' lengths at ``t``
    (:func:`assembly.present_lengths`); the buoy rows keep the configured buoy masses
    of ``st`` (an approximation the W-method tolerates).
    """
    y = prescribed.on_motion(inputs.buoy_motion, t, y, buoy.angles)   # host-driven buoy
    assembly.present_lengths(base_layout, base_blocks, buoy, inputs, t, work)
    layout, blocks = work.scaled.layout, work.scaled.blocks
    k = 3 if buoy.angles else 4
    n_masses = layout.mass_index.size
    n_q = k + 3 + 3 * n_masses
    c = rotation.orientation_matrix(y[:k], buoy.angles)
    assembly.end_points(inputs, t, work.ends)
    assembly.point_positions(y, layout, c, k, work.ends, work.points)
    tension.segment_geometry(work.points, work.length, work.tangent)
    for d in range(3):
        lin.og[d] = y[k + d]
        lin.omega[d] = y[n_q + d]
    lin.free[0] = 0.0 if inputs.buoy_motion.active else 1.0   # prescribed.py
    stiff, damp, mass = lin.scratch[0], lin.scratch[1], lin.scratch[2]
    mass_inverse = lin.scratch[3]
    unstretched, stiffness, damping = layout.length, layout.stiffness, layout.damping
    slack_damping = layout.slack_damping
    length, tangent = work.length, work.tangent
    friction = buoy.seabed_friction
    up = c[2]
    lin.seabed_on[0] = False
    for j in range(n_masses):
        fluid_inertia.mass_matrix(blocks, tangent, j, mass)
        inverse3(mass, mass_inverse)
        point = layout.mass_index[j]
        height = (work.points[point, 0] * up[0] + work.points[point, 1] * up[1]
                  + work.points[point, 2] * up[2])
        if height < 0.0:
            lin.seabed_on[0] = True
            iu = n_q + 6 + 3 * j
            seabed.friction_damping(work.points, point, up, y[iu:iu + 3],
                                    buoy.seabed_stiffness, friction, damp)
            for i in range(3):
                for m in range(3):
                    damp[i, m] += buoy.seabed_damping * up[i] * up[m]
                    stiff[i, m] = buoy.seabed_stiffness * up[i] * up[m]
            matmul(mass_inverse, damp, lin.seabed_damping[j], 1.0, False)
            matmul(mass_inverse, stiff, lin.seabed_stiffness[j], 1.0, False)
        else:
            lin.seabed_damping[j, :, :] = 0.0
            lin.seabed_stiffness[j, :, :] = 0.0
        _segment_blocks(unstretched, stiffness, damping, slack_damping, length, tangent,
                        blocks.before[j], slack_as_taut, stiff, damp)
        matmul(mass_inverse, stiff, lin.k_before[j], 1.0, False)
        matmul(mass_inverse, damp, lin.d_before[j], 1.0, False)
        _segment_blocks(unstretched, stiffness, damping, slack_damping, length, tangent,
                        blocks.after[j], slack_as_taut, stiff, damp)
        matmul(mass_inverse, stiff, lin.k_after[j], 1.0, False)
        matmul(mass_inverse, damp, lin.d_after[j], 1.0, False)
        p = layout.attachment[layout.mass_line[j]]
        for d in range(3):
            lin.arms[j, d] = p[d] + y[k + 3 + 3 * j + d]
    for line in range(st.first_row.size):
        _segment_blocks(unstretched, stiffness, damping, slack_damping, length, tangent,
                        st.first_row[line], slack_as_taut, lin.k1[line], lin.d1[line])
    if not buoy.angles:
        q = y[:4]
        norm = np.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
        x, yq, z, w = q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm
        p, r, s = lin.omega[0], lin.omega[1], lin.omega[2]
        rate, self_rate = lin.rate, lin.self_rate
        rate[0, 0], rate[0, 1], rate[0, 2] = 0.5 * w, -0.5 * z, 0.5 * yq
        rate[1, 0], rate[1, 1], rate[1, 2] = 0.5 * z, 0.5 * w, -0.5 * x
        rate[2, 0], rate[2, 1], rate[2, 2] = -0.5 * yq, 0.5 * x, 0.5 * w
        rate[3, 0], rate[3, 1], rate[3, 2] = -0.5 * x, -0.5 * yq, -0.5 * z
        self_rate[0, 0], self_rate[0, 1], self_rate[0, 2], self_rate[0, 3] = 0.0, s, -r, p
        self_rate[1, 0], self_rate[1, 1], self_rate[1, 2], self_rate[1, 3] = -s, 0.0, p, r
        self_rate[2, 0], self_rate[2, 1], self_rate[2, 2], self_rate[2, 3] = r, -p, 0.0, s
        self_rate[3, 0], self_rate[3, 1], self_rate[3, 2], self_rate[3, 3] = -p, -r, -s, 0.0
        for i in range(4):
            for m in range(4):
                self_rate[i, m] *= 0.5
        # dphi = E dq for a small rotation of B (E = 2 (w I - [v]x | -v)).
        turn = np.empty((3, 4))
        turn[0, 0], turn[0, 1], turn[0, 2], turn[0, 3] = 2.0 * w, 2.0 * z, -2.0 * yq, -2.0 * x
        turn[1, 0], turn[1, 1], turn[1, 2], turn[1, 3] = -2.0 * z, 2.0 * w, 2.0 * x, -2.0 * yq
        turn[2, 0], turn[2, 1], turn[2, 2], turn[2, 3] = 2.0 * yq, -2.0 * x, 2.0 * w, -2.0 * z
        for line in range(st.first_row.size):
            cross_matrix(work.points[layout.end_index[line]], stiff)
            matmul(stiff, turn, lin.end_turn[line], 1.0, False)


# --------------------------------------------------------------- factorization
@helper(counted=False)
def _thomas_solve(has_previous: np.ndarray, has_next: np.ndarray, lower: np.ndarray,
                  upper: np.ndarray, pivot_inverse: np.ndarray, b: np.ndarray) -> None:
    """
    Solve in place the masses' speed system A x = b, b (M, 3, w), by its block LU.

    ``has_previous``, ``has_next`` of the :class:`Structure`; ``lower``, ``upper`` and
    ``pivot_inverse`` of the :class:`Factorization`.
    """
    n, width = b.shape[0], b.shape[2]
    for j in range(n):                 # forward: z_j = D_j'^-1 (b_j - L_j z_{j-1})
        if has_previous[j]:
            for w in range(width):
                for i in range(3):
                    s = 0.0
                    for m in range(3):
                        s += lower[j, i, m] * b[j - 1, m, w]
                    b[j, i, w] -= s
        for w in range(width):
            b0, b1, b2 = b[j, 0, w], b[j, 1, w], b[j, 2, w]
            for i in range(3):
                b[j, i, w] = (pivot_inverse[j, i, 0] * b0 + pivot_inverse[j, i, 1] * b1
                              + pivot_inverse[j, i, 2] * b2)
    for j in range(n - 2, -1, -1):     # backward: x_j = z_j - (D_j'^-1 U_j) x_{j+1}
        if has_next[j]:
            for w in range(width):
                for i in range(3):
                    s = 0.0
                    for m in range(3):
                        s += upper[j, i, m] * b[j + 1, m, w]
                    b[j, i, w] -= s


@kernel(counted=False)
def factor(lin: Linearization, st: Structure, c: float, angles: bool,
           fac: Factorization) -> None:
    """Factor ``I - c J`` (``c`` s) into ``fac``: see the module docstring."""
    n = lin.k_before.shape[0]
    c2 = c * c
    fac.c[0] = c
    a3, b3, d3 = fac.small[0, :3, :3], fac.small[1, :3, :3], fac.small[2, :3, :3]
    # Kinematic rows: x_q = R (b_q + c x_u - c x_v + c S x_w), R = (I + c [omega]x)^-1.
    cross_matrix(lin.omega, a3)
    for i in range(3):
        for j in range(3):
            a3[i, j] *= c
        a3[i, i] += 1.0
    inverse3(a3, fac.r)
    if not angles:
        a4 = fac.small[4, :4, :4]
        for i in range(4):
            for j in range(4):
                a4[i, j] = -c * lin.self_rate[i, j]
            a4[i, i] += 1.0
        inverse(a4, fac.p, fac.small[5, :4, :4])
    r = fac.r
    kb, ka, db, da = lin.k_before, lin.k_after, lin.d_before, lin.d_after
    # Block-tridiagonal A in x_u: I - c J_uu - c^2 J_uq R, eliminated line by line
    # (written out over the 3x3 blocks: this is the O(masses) part of every factorization).
    for j in range(n):
        previous, following = st.has_previous[j], st.has_next[j]
        for i in range(3):
            for m in range(3):
                kr = 0.0
                for q in range(3):
                    kr += (kb[j, i, q] + ka[j, i, q]) * r[q, m]
                a3[i, m] = c * (db[j, i, m] + da[j, i, m]) + c2 * kr
            a3[i, i] += 1.0
        if lin.seabed_on[0]:
            for i in range(3):
                for m in range(3):
                    kr = 0.0
                    for q in range(3):
                        kr += lin.seabed_stiffness[j, i, q] * r[q, m]
                    a3[i, m] += c * lin.seabed_damping[j, i, m] + c2 * kr
        if previous:
            lower, upper = fac.lower[j], fac.upper[j - 1]
            for i in range(3):
                for m in range(3):
                    kr = 0.0
                    for q in range(3):
                        kr += kb[j, i, q] * r[q, m]
                    lower[i, m] = -c * db[j, i, m] - c2 * kr
            for i in range(3):
                for m in range(3):
                    a3[i, m] -= (lower[i, 0] * upper[0, m] + lower[i, 1] * upper[1, m]
                                 + lower[i, 2] * upper[2, m])
        pivot = fac.pivot_inverse[j]
        inverse3(a3, pivot)
        if following:
            for i in range(3):
                for m in range(3):
                    kr = 0.0
                    for q in range(3):
                        kr += ka[j, i, q] * r[q, m]
                    d3[i, m] = -c * da[j, i, m] - c2 * kr
            upper = fac.upper[j]
            for i in range(3):
                for m in range(3):
                    upper[i, m] = (pivot[i, 0] * d3[0, m] + pivot[i, 1] * d3[1, m]
                                   + pivot[i, 2] * d3[2, m])
    # Border: the buoy's speeds x_B = (omega, v), columns of A's system.
    for j in range(n):              # R [arm_j]x
        rs, arm = fac.rs[j], lin.arms[j]
        for i in range(3):
            rs[i, 0] = r[i, 1] * arm[2] - r[i, 2] * arm[1]
            rs[i, 1] = r[i, 2] * arm[0] - r[i, 0] * arm[2]
            rs[i, 2] = r[i, 0] * arm[1] - r[i, 1] * arm[0]
    border = fac.x_border
    for j in range(n):
        previous, following = st.has_previous[j], st.has_next[j]
        for i in range(3):
            for m in range(3):
                s = 0.0
                for q in range(3):
                    s += (kb[j, i, q] + ka[j, i, q]) * fac.rs[j, q, m]
                    if previous:
                        s -= kb[j, i, q] * fac.rs[j - 1, q, m]
                    if following:
                        s -= ka[j, i, q] * fac.rs[j + 1, q, m]
                border[j, i, m] = c2 * s
                border[j, i, 3 + m] = 0.0
        if lin.seabed_on[0]:        # the seabed spring on q_j alone: q_j moves with G too
            matmul(lin.seabed_stiffness[j], fac.rs[j], border[j, :, :3], c2, True)
            matmul(lin.seabed_stiffness[j], r, border[j, :, 3:], -c2, True)
    for line in range(st.first.size):
        j = st.first[line]
        matmul(lin.d_before[j], st.arm_skew[line], border[j, :, :3], c, True)
        for i in range(3):
            for m in range(3):
                border[j, i, 3 + m] -= c * lin.d_before[j, i, m]
        matmul(lin.k_before[j], r, border[j, :, 3:], -c2, True)
        j = st.last[line]
        cross_matrix(lin.og, a3)
        matmul(r, a3, b3, 1.0, False)
        matmul(lin.k_after[j], b3, border[j, :, :3], c2, True)
        if not angles:
            e34 = fac.small[6, :3, :4]
            f34 = fac.small[7, :3, :4]
            matmul(lin.k_after[j], lin.end_turn[line], e34, 1.0, False)
            matmul(e34, fac.p, f34, 1.0, False)
            matmul(f34, lin.rate, border[j, :, :3], -c2, True)
    _thomas_solve(st.has_previous, st.has_next, fac.lower, fac.upper, fac.pivot_inverse,
                  border)
    # Buoy rows: I - c J_BB - c^2 sum K_q R [S_f | -I] ... and C on the first masses.
    schur = fac.schur
    schur[:, :] = 0.0
    for i in range(6):
        schur[i, i] = 1.0
    pre = fac.small[4, :6, :3]
    ku = fac.small[5, :6, :3]
    for line in range(st.first.size):
        j = st.first[line]
        pre[:, :] = 0.0
        for i in range(3):      # (a prescribed buoy: no line loads in its rows)
            for m in range(3):
                pre[i, m] = st.buoy_rotation[line, i, m] * lin.free[0]
            pre[3 + i, i] = st.buoy_translation[i] * lin.free[0]
        matmul(pre, lin.k1[line], fac.kq[line], 1.0, False)
        matmul(pre, lin.d1[line], ku, 1.0, False)
        c_rows = fac.c_rows[line]
        for i in range(6):
            for m in range(3):
                c_rows[i, m] = -c * ku[i, m]
        matmul(fac.kq[line], r, c_rows, -c2, True)
        matmul(ku, st.arm_skew[line], schur[:, :3], -c, True)
        matmul(fac.kq[line], fac.rs[j], schur[:, :3], -c2, True)
        for i in range(6):
            for m in range(3):
                schur[i, 3 + m] += c * ku[i, m]
        matmul(fac.kq[line], r, schur[:, 3:], c2, True)
        for i in range(6):
            for m in range(6):
                s = 0.0
                for q in range(3):
                    s += c_rows[i, q] * border[j, q, m]
                schur[i, m] -= s
    lu(schur, fac.pivots)


@kernel(counted=False)
def solve(lin: Linearization, st: Structure, fac: Factorization, angles: bool,
          b: np.ndarray, x: np.ndarray) -> None:
    """
    Write x with (I - c J) x = b (both (size,)), from the factors of :func:`factor`.

    The order of :func:`factor`: the kinematic rows give R b_q, the masses' speeds are
    eliminated by the block LU (:func:`_thomas_solve`), the buoy's speeds solved by the
    Schur complement, and the positions follow from the speeds.  Written out over the
    3-vectors (no slices of ``b`` or ``x``): this runs once per stage of every step.
    """
    c = fac.c[0]
    k = 3 if angles else 4
    n = lin.k_before.shape[0]
    n_q = k + 3 + 3 * n
    r, rbq, y = fac.r, fac.rbq, fac.y
    kb, ka = lin.k_before, lin.k_after
    contact = lin.seabed_on[0]
    for j in range(n):                      # R b_q of every mass
        iq = k + 3 + 3 * j
        for i in range(3):
            rbq[j, i] = r[i, 0] * b[iq] + r[i, 1] * b[iq + 1] + r[i, 2] * b[iq + 2]
    for j in range(n):                      # right-hand side of the speeds' system
        iu = n_q + 6 + 3 * j
        previous, following = st.has_previous[j], st.has_next[j]
        ks = lin.seabed_stiffness[j]
        for i in range(3):
            s = b[iu + i]
            for m in range(3):
                s -= c * (kb[j, i, m] + ka[j, i, m]) * rbq[j, m]
                if contact:
                    s -= c * ks[i, m] * rbq[j, m]
                if previous:
                    s += c * kb[j, i, m] * rbq[j - 1, m]
                if following:
                    s += c * ka[j, i, m] * rbq[j + 1, m]
            y[j, i] = s
    v3 = fac.small[0, 0, :3]
    w3 = fac.small[0, 1, :3]
    for i in range(3):
        v3[i] = r[i, 0] * b[k] + r[i, 1] * b[k + 1] + r[i, 2] * b[k + 2]
    for line in range(st.last.size):        # the end points, fixed in N
        j = st.last[line]
        if not angles:
            p_b = fac.small[1, 0, :4]
            for i in range(4):
                p_b[i] = (fac.p[i, 0] * b[0] + fac.p[i, 1] * b[1] + fac.p[i, 2] * b[2]
                          + fac.p[i, 3] * b[3])
            for i in range(3):
                w3[i] = v3[i] - (lin.end_turn[line, i, 0] * p_b[0]
                                 + lin.end_turn[line, i, 1] * p_b[1]
                                 + lin.end_turn[line, i, 2] * p_b[2]
                                 + lin.end_turn[line, i, 3] * p_b[3])
        else:
            for i in range(3):
                w3[i] = v3[i]
        for i in range(3):
            y[j, i] -= c * (ka[j, i, 0] * w3[0] + ka[j, i, 1] * w3[1] + ka[j, i, 2] * w3[2])
    _thomas_solve(st.has_previous, st.has_next, fac.lower, fac.upper, fac.pivot_inverse,
                  y.reshape((n, 3, 1)))
    x_b = fac.small[2, 0, :6]
    for i in range(6):
        x_b[i] = b[n_q + i]
    for line in range(st.first.size):       # the buoy's rows on the first masses
        j = st.first[line]
        kq, c_rows = fac.kq[line], fac.c_rows[line]
        for i in range(6):
            x_b[i] += (c * (kq[i, 0] * rbq[j, 0] + kq[i, 1] * rbq[j, 1] + kq[i, 2] * rbq[j, 2])
                       - (c_rows[i, 0] * y[j, 0] + c_rows[i, 1] * y[j, 1]
                          + c_rows[i, 2] * y[j, 2]))
    lu_solve(fac.schur, fac.pivots, x_b)
    for j in range(n):                      # speeds, then positions, of the masses
        iu, iq = n_q + 6 + 3 * j, k + 3 + 3 * j
        border, rs = fac.x_border[j], fac.rs[j]
        for i in range(3):
            s = y[j, i]
            for m in range(6):
                s -= border[i, m] * x_b[m]
            x[iu + i] = s
        for i in range(3):
            w3[i] = b[iq + i] + c * x[iu + i] - c * x_b[3 + i]
        for i in range(3):
            x[iq + i] = (c * (rs[i, 0] * x_b[0] + rs[i, 1] * x_b[1] + rs[i, 2] * x_b[2])
                         + r[i, 0] * w3[0] + r[i, 1] * w3[1] + r[i, 2] * w3[2])
    og = lin.og                             # OG: b + c v + c [OG]x omega
    w3[0] = b[k] + c * x_b[3] + c * (og[1] * x_b[2] - og[2] * x_b[1])
    w3[1] = b[k + 1] + c * x_b[4] + c * (og[2] * x_b[0] - og[0] * x_b[2])
    w3[2] = b[k + 2] + c * x_b[5] + c * (og[0] * x_b[1] - og[1] * x_b[0])
    for i in range(3):
        x[k + i] = r[i, 0] * w3[0] + r[i, 1] * w3[1] + r[i, 2] * w3[2]
    if angles:
        for i in range(3):
            x[i] = b[i]
    else:
        p_b = fac.small[1, 0, :4]
        for i in range(4):
            p_b[i] = b[i] + c * (lin.rate[i, 0] * x_b[0] + lin.rate[i, 1] * x_b[1]
                                 + lin.rate[i, 2] * x_b[2])
        for i in range(4):
            x[i] = (fac.p[i, 0] * p_b[0] + fac.p[i, 1] * p_b[1] + fac.p[i, 2] * p_b[2]
                    + fac.p[i, 3] * p_b[3])
    for i in range(6):
        x[n_q + i] = x_b[i]


# ------------------------------------------------------------------ for checks
def matrix(model: MooringModel, lin: Linearization) -> sparse.csc_matrix:
    """Return the Jacobian (size, size) of the blocks ``lin`` as a sparse matrix."""
    st = structure(model)
    k, n_q, n = model.n_orientation, model.n_q, model.n_masses
    i_og, i_omega, i_v = k, n_q, n_q + 3
    q = k + 3 + 3 * np.arange(n)
    u = n_q + 6 + 3 * np.arange(n)
    jac = sparse.lil_matrix((model.size, model.size))
    eye = np.eye(3)

    def add(row, col, block):
        rows, cols = block.shape
        jac[row:row + rows, col:col + cols] = jac[row:row + rows, col:col + cols].toarray() \
            + block

    add(i_og, i_v, eye)                                   # (3.2)
    add(i_og, i_omega, skew(lin.og))
    add(i_og, i_og, -skew(lin.omega))
    for j in range(n):                                    # (3.3) and the masses
        add(q[j], u[j], eye)
        add(q[j], i_v, -eye)
        add(q[j], i_omega, skew(lin.arms[j]))
        add(q[j], q[j], -skew(lin.omega))
        add(u[j], q[j], -(lin.k_before[j] + lin.k_after[j]))
        add(u[j], u[j], -(lin.d_before[j] + lin.d_after[j] + lin.seabed_damping[j]))
        add(u[j], q[j], -lin.seabed_stiffness[j])
        if st.has_previous[j]:
            add(u[j], q[j - 1], lin.k_before[j])
            add(u[j], u[j - 1], lin.d_before[j])
        if st.has_next[j]:
            add(u[j], q[j + 1], lin.k_after[j])
            add(u[j], u[j + 1], lin.d_after[j])
    for line, (j, last) in enumerate(zip(st.first, st.last)):
        add(u[last], i_og, -lin.k_after[last])
        add(u[j], i_v, lin.d_before[j])
        add(u[j], i_omega, lin.d_before[j] @ -st.arm_skew[line])
        for row, pre in ((i_v, lin.free[0] * np.diag(st.buoy_translation)),
                         (i_omega, lin.free[0] * st.buoy_rotation[line])):
            add(row, q[j], pre @ lin.k1[line])
            add(row, u[j], pre @ lin.d1[line])
            add(row, i_v, -(pre @ lin.d1[line]))
            add(row, i_omega, pre @ lin.d1[line] @ st.arm_skew[line])
        if not model.angles:
            add(u[last], 0, lin.k_after[last] @ lin.end_turn[line])
    if not model.angles:
        add(0, i_omega, lin.rate)
        add(0, 0, lin.self_rate)
    return jac.tocsc()


class StiffJacobian:
    """The stiff Jacobian of a model from Python: ``jac(t, y)`` is the sparse matrix."""

    def __init__(self, model: MooringModel) -> None:
        self.model = model
        self.structure = structure(model)

    def linearization(self, t: float, y: np.ndarray) -> Linearization:
        """Return the blocks at (``t`` s, ``y``)."""
        model = self.model
        lin = empty_linearization(model)
        linearize(float(t), np.ascontiguousarray(y, float), model.layout, model.mass_blocks,
                  model.buoy, model.inputs, self.structure, False, lin, model.work)
        return lin

    def __call__(self, t: float, y: np.ndarray) -> sparse.csc_matrix:
        """Return the approximate Jacobian of ``model.rhs`` at (``t`` s, ``y``)."""
        return matrix(self.model, self.linearization(t, y))

    def solve(self, lin: Linearization, c: float, b: np.ndarray) -> np.ndarray:
        """Return x with (I - c J) x = b for the blocks ``lin`` (b (size,))."""
        fac = empty_factorization(self.model)
        factor(lin, self.structure, float(c), self.model.angles, fac)
        x = np.empty(self.model.size)
        solve(lin, self.structure, fac, self.model.angles, np.ascontiguousarray(b, float), x)
        return x
