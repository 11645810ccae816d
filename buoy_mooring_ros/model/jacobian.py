"""
Sparse approximate Jacobian d(rhs)/dy of the stiff part of the equations of motion.

What makes the system stiff is the axial stiffness and structural damping of the
segments (eqs. (6.1)-(7.7)): their frequencies are hundreds of times those of the buoy
and the waves.  The linearly implicit integrator (:mod:`rosenbrock`) needs the Jacobian
of exactly that part, plus the kinematic rows (3.2)-(3.3) and the Euler-parameter rates,
which are exact here; drag, fluid inertia, gravity, seabed and the gyroscopic terms are
left out, and so is the turning of the damping force with its segment (a W-method keeps
its order with an approximate Jacobian, and these terms are not stiff).

For a taut segment S_k with tangent t, length L and unstretched length l, the force on
its start point changes by ``K dZ + D dV`` (Z the segment vector, V the velocity of its end
relative to its start)::

    K = k ((1 - l / L) [I] + (l / L) t t^T),      D = C^S t t^T;

a slack segment contributes nothing.  Lumped mass j sits between the rows S_j (before it)
and S_{j+1} (after it), so its force changes by ``K_j dY_{j-1} - (K_j + K_{j+1}) dY_j +
K_{j+1} dY_{j+1}`` (and likewise with D for the velocities); that is divided by its 3x3
mass block (9.25).  Points depend on the state as in (2.13) and (7.2): a mass at
``OG + p + q_j`` moving with ``u_j``, the attachment at ``OG + p`` moving with
``v + omega x p``, the end point fixed in N, hence turning in B against the buoy:
``dY_end = Y_end x dphi`` for a small rotation dphi of B.  The force at an attachment
moves the buoy through its translational mass and, by its moment ``p x F``, its inertia.

All index arrays are built once; a call computes the 3x3 blocks for all masses and
lines at once and hands them to one sparse matrix.
"""

import numpy as np
from scipy import linalg
from scipy import sparse
from scipy.linalg import lapack

from buoy_mooring_ros.model import fluid_inertia
from buoy_mooring_ros.model import tension
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.model.vector import skew

EYE = np.eye(3)
BAND = 5
"""Half bandwidth of the masses' speed system: a mass's 3 speeds and its neighbours'."""


def inverse_blocks(blocks: np.ndarray) -> np.ndarray:
    """Return the inverses (M, 3, 3) of symmetric 3x3 blocks (M, 3, 3), by cofactors."""
    a, b, c = blocks[:, 0, 0], blocks[:, 0, 1], blocks[:, 0, 2]
    d, e, f = blocks[:, 1, 1], blocks[:, 1, 2], blocks[:, 2, 2]
    co = np.empty_like(blocks)
    co[:, 0, 0], co[:, 0, 1], co[:, 0, 2] = d * f - e * e, c * e - b * f, b * e - c * d
    co[:, 1, 1], co[:, 1, 2], co[:, 2, 2] = a * f - c * c, b * c - a * e, a * d - b * b
    co[:, 1, 0], co[:, 2, 0], co[:, 2, 1] = co[:, 0, 1], co[:, 0, 2], co[:, 1, 2]
    det = a * co[:, 0, 0] + b * co[:, 0, 1] + c * co[:, 0, 2]
    return co / det[:, None, None]


def _block_indices(row: np.ndarray, col: np.ndarray, shape: tuple) -> tuple:
    """Return COO row and column indices of blocks of ``shape`` at corners (row, col)."""
    a, b = shape
    r = np.asarray(row)[:, None, None] + np.arange(a)[None, :, None]
    c = np.asarray(col)[:, None, None] + np.arange(b)[None, None, :]
    full = (len(row), a, b)
    return np.broadcast_to(r, full).ravel(), np.broadcast_to(c, full).ravel()


class StiffJacobian:
    """Callable ``jac(t, y)`` returning the approximate Jacobian (size, size) as CSC."""

    def __init__(self, model: MooringModel) -> None:
        self.model = model
        layout = model.layout
        k, n_q, n = model.n_orientation, model.n_q, model.n_masses
        self.i_og, self.i_omega, self.i_v = k, n_q, n_q + 3
        self.q = k + 3 + 3 * np.arange(n)
        self.u = n_q + 6 + 3 * np.arange(n)
        point = layout.mass_index
        self.before, self.after = point - 1, point      # rows S_j and S_{j+1} of mass j
        self.has_previous = np.isin(point - 1, layout.mass_index)
        self.has_next = np.isin(point + 1, layout.mass_index)
        self.first = np.flatnonzero(~self.has_previous)  # mass 1 of each line
        self.last = np.flatnonzero(~self.has_next)        # mass n of each line
        self.first_row = layout.attachment_index          # S_1 of each line
        self.end_row = layout.end_index - 1               # S_{n+1} of each line
        self.arm_skew = skew(layout.attachment)                  # [p]x of each line
        self.buoy_translation = 1.0 / model.buoy_translational_mass
        self.buoy_rotation = self.arm_skew / model.buoy_inertia[None, :, None]
        self._layout_blocks()

    def _layout_blocks(self) -> None:
        """Fix the order of all blocks and their COO indices."""
        n, nu = self.model.n_masses, len(self.first_row)
        i_og, i_omega, i_v = self.i_og, self.i_omega, self.i_v
        prev, nxt = np.flatnonzero(self.has_previous), np.flatnonzero(self.has_next)
        # (rows, cols, block shape) in the order in which __call__ computes the data.
        spec = [
            ([i_og], [i_v]), ([i_og], [i_omega]), ([i_og], [i_og]),        # (3.2)
            (self.q, self.u), (self.q, np.full(n, i_v)),                    # (3.3)
            (self.q, np.full(n, i_omega)), (self.q, self.q),
            (self.u, self.q), (self.u[prev], self.q[prev - 1]),             # masses, K
            (self.u[nxt], self.q[nxt + 1]), (self.u[self.last], np.full(nu, i_og)),
            (self.u, self.u), (self.u[prev], self.u[prev - 1]),             # masses, D
            (self.u[nxt], self.u[nxt + 1]),
            (self.u[self.first], np.full(nu, i_v)),
            (self.u[self.first], np.full(nu, i_omega)),
        ]
        for buoy_row in (i_v, i_omega):                                     # buoy rows
            spec += [(np.full(nu, buoy_row), self.q[self.first]),
                     (np.full(nu, buoy_row), self.u[self.first]),
                     (np.full(nu, buoy_row), np.full(nu, i_v)),
                     (np.full(nu, buoy_row), np.full(nu, i_omega))]
        rows, cols = zip(*(_block_indices(r, c, (3, 3)) for r, c in spec))
        rows, cols = list(rows), list(cols)
        if not self.model.angles:
            # Euler parameters: rates vs omega (4x3) and vs themselves (4x4); the last
            # masses vs the Euler parameters through the end point (3x4).
            for r, c, shape in (([0], [i_omega], (4, 3)), ([0], [0], (4, 4)),
                                (self.u[self.last], np.zeros(nu, int), (3, 4))):
                block_rows, block_cols = _block_indices(r, c, shape)
                rows.append(block_rows)
                cols.append(block_cols)
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        # Sort the entries into CSC order once; a call then sums duplicates by reduceat.
        size = self.model.size
        key = cols.astype(np.int64) * size + rows
        self._order = np.argsort(key, kind='stable')
        unique, self._starts = np.unique(key[self._order], return_index=True)
        self._indices = (unique % size).astype(np.int32)
        self._indptr = np.searchsorted(unique // size, np.arange(size + 1)).astype(np.int32)

    def __call__(self, t: float, y: np.ndarray) -> sparse.csc_matrix:
        """Return the approximate Jacobian of ``model.rhs`` at (``t`` s, ``y``)."""
        return self.linearization(t, y).matrix()

    def linearization(self, t: float, y: np.ndarray) -> 'Linearization':
        """Return the Jacobian's blocks at (``t`` s, ``y``): a matrix or a fast W solve."""
        model = self.model
        layout = model.layout
        orientation, og, q_lines, u_b, _ = model.split(y)
        omega = u_b[:3]
        c = model.rotation_matrix(y)
        points = model.positions(og, q_lines, model.end_points(t)[0], c)
        _, length, tangent = tension.segment_geometry(points)
        taut = length > layout.length
        ratio = np.where(taut, layout.length / np.where(length > 0.0, length, 1.0), 0.0)
        outer = tangent[:, :, None] * tangent[:, None, :]
        stiff = (np.where(taut, layout.stiffness, 0.0)[:, None, None]
                 * ((1.0 - ratio)[:, None, None] * EYE + ratio[:, None, None] * outer))
        damp = np.where(taut, layout.damping, 0.0)[:, None, None] * outer
        inverse = inverse_blocks(fluid_inertia.mass_matrices(model.mass_blocks, tangent))
        blocks = Linearization(self)
        blocks.og, blocks.omega = og, omega
        blocks.arms = layout.attachment[layout.mass_line] + q_lines
        blocks.k_before, blocks.k_after = inverse @ stiff[self.before], inverse @ stiff[self.after]
        blocks.d_before, blocks.d_after = inverse @ damp[self.before], inverse @ damp[self.after]
        blocks.k1, blocks.d1 = stiff[self.first_row], damp[self.first_row]
        blocks.end_turn = blocks.rate = blocks.self_rate = None
        if not model.angles:
            x, yq, z, w = orientation / np.sqrt(orientation @ orientation)
            p, r, s = omega
            blocks.rate = 0.5 * np.array([[w, -z, yq], [z, w, -x], [-yq, x, w],
                                          [-x, -yq, -z]])
            blocks.self_rate = 0.5 * np.array([[0.0, s, -r, p], [-s, 0.0, p, r],
                                               [r, -p, 0.0, s], [-p, -r, -s, 0.0]])
            # dphi = E dq for a small rotation of B (E = 2 (w I - [v]x | -v)).
            turn = 2.0 * np.hstack([w * EYE - skew(np.array([x, yq, z])),
                                    -np.array([[x], [yq], [z]])])
            blocks.end_turn = skew(points[layout.end_index]) @ turn
        return blocks


class Linearization:
    """
    The blocks of the stiff Jacobian at one state (see :class:`StiffJacobian`).

    :meth:`matrix` assembles them; :meth:`factor` solves ``(I - c J) x = b`` without
    assembling: the kinematic rows give ``q_j`` (and OG, the Euler parameters) in terms
    of the speeds, which leaves, per line, a block-tridiagonal system in the masses'
    ``u_j`` (3x3 blocks) bordered by the buoy's six speeds.  That is factored with
    LAPACK's banded LU and a 6x6 Schur complement: O(number of masses).
    """

    def __init__(self, jacobian: StiffJacobian) -> None:
        self.jacobian = jacobian

    def matrix(self) -> sparse.csc_matrix:
        """Return the Jacobian (size, size) as a CSC matrix."""
        jac = self.jacobian
        model = jac.model
        n, nu = model.n_masses, len(jac.first_row)
        eye = np.broadcast_to(EYE, (n, 3, 3))
        k_before, k_after, d_before, d_after = (self.k_before, self.k_after, self.d_before,
                                                self.d_after)
        prev, nxt, first, last = jac.has_previous, jac.has_next, jac.first, jac.last
        arm_skew = jac.arm_skew
        blocks = [
            EYE[None], skew(self.og)[None], -skew(self.omega)[None],
            eye, -eye, skew(self.arms), np.broadcast_to(-skew(self.omega), (n, 3, 3)),
            -(k_before + k_after), k_before[prev], k_after[nxt], -k_after[last],
            -(d_before + d_after), d_before[prev], d_after[nxt],
            d_before[first], d_before[first] @ -arm_skew,
        ]
        for pre in (np.broadcast_to(np.diag(jac.buoy_translation), (nu, 3, 3)),
                    jac.buoy_rotation):
            blocks += [pre @ self.k1, pre @ self.d1, -(pre @ self.d1),
                       pre @ self.d1 @ arm_skew]
        data = [b.ravel() for b in blocks]
        if self.end_turn is not None:
            data += [self.rate.ravel(), self.self_rate.ravel(),
                     (k_after[last] @ self.end_turn).ravel()]
        values = np.add.reduceat(np.concatenate(data)[jac._order], jac._starts)
        return sparse.csc_matrix((values, jac._indices, jac._indptr),
                                 shape=(model.size, model.size))

    def factor(self, c: float) -> 'BandedFactorization':
        """Return a factorization of ``I - c J`` with a ``solve(b)`` method."""
        return BandedFactorization(self, c)


class BandedFactorization:
    """``(I - c J)`` factored through the masses' speeds (see :class:`Linearization`)."""

    def __init__(self, lin: Linearization, c: float) -> None:
        jac = lin.jacobian
        model = jac.model
        n = model.n_masses
        self.lin, self.c = lin, c
        first, last, prev, nxt = jac.first, jac.last, jac.has_previous, jac.has_next
        # Kinematic rows: x_q = R (b_q + c x_u - c x_v + c S x_w), R = (I + c [omega]x)^-1.
        self.r = np.linalg.inv(EYE + c * skew(lin.omega))
        self.s = skew(lin.arms)                                    # (M, 3, 3)
        k = model.n_orientation
        self.p = (np.linalg.inv(np.eye(4) - c * lin.self_rate) if lin.end_turn is not None
                  else np.eye(k))
        kq_diag = -(lin.k_before + lin.k_after)
        ku_diag = -(lin.d_before + lin.d_after)
        c2 = c * c
        r = self.r
        # Block-tridiagonal A in x_u: delta I - c J_uu - c^2 J_uq R.
        diag = EYE - c * ku_diag - c2 * kq_diag @ r
        lower = -c * lin.d_before - c2 * lin.k_before @ r         # block (j, j - 1)
        upper = -c * lin.d_after - c2 * lin.k_after @ r           # block (j, j + 1)
        size = 3 * n
        band = np.zeros((3 * BAND + 1, size))
        rows = 3 * np.arange(n)[:, None, None] + np.arange(3)[None, :, None]
        cols = 3 * np.arange(n)[:, None, None] + np.arange(3)[None, None, :]
        for block, shift, mask in ((diag, 0, np.ones(n, bool)), (lower, -1, prev),
                                   (upper, 1, nxt)):
            rr = np.broadcast_to(rows[mask], block[mask].shape)
            cc = np.broadcast_to(cols[mask] + 3 * shift, block[mask].shape)
            band[2 * BAND + rr - cc, cc] = block[mask]
        self.lu, self.pivots, info = lapack.dgbtrf(band, BAND, BAND)
        if info != 0:
            raise np.linalg.LinAlgError(f'banded LU failed (info {info})')
        # Border: the buoy's speeds x_B = (omega, v), columns of A's system.
        border = np.zeros((n, 3, 6))
        rs = np.einsum('ij,mjk->mik', r, self.s)                   # R S_k
        coupling = kq_diag @ rs                                    # J_jj R S_j
        coupling[prev] += lin.k_before[prev] @ rs[np.flatnonzero(prev) - 1]
        coupling[nxt] += lin.k_after[nxt] @ rs[np.flatnonzero(nxt) + 1]
        border[:, :, :3] = -c2 * coupling
        arm_skew = jac.arm_skew
        border[first, :, :3] += -c * (lin.d_before[first] @ -arm_skew)
        border[first, :, 3:] += -c * lin.d_before[first] - c2 * lin.k_before[first] @ r
        g = skew(lin.og)
        border[last, :, :3] += -c2 * (-lin.k_after[last]) @ r @ g
        if lin.end_turn is not None:
            border[last, :, :3] += -c2 * lin.k_after[last] @ lin.end_turn @ self.p @ lin.rate
        self.x_border = self._band_solve(border.reshape(size, 6))
        # Buoy rows: I - c J_BB - c^2 sum K_q R [S_f | -I] ... and C on the first masses.
        pre = np.concatenate([jac.buoy_rotation,
                              np.broadcast_to(np.diag(jac.buoy_translation),
                                              jac.buoy_rotation.shape)], axis=1)
        kq = pre @ lin.k1                                          # (nu, 6, 3)
        ku = pre @ lin.d1
        self.kq = kq
        self.c_rows = -c * ku - c2 * kq @ r                        # (nu, 6, 3) on x_u_first
        d = np.eye(6)
        d[:, :3] -= (c * pre @ lin.d1 @ arm_skew + c2 * kq @ rs[first]).sum(0)
        d[:, 3:] += (c * pre @ lin.d1 + c2 * kq @ r).sum(0)
        self.first = first
        schur = d - np.einsum('aij,ajk->ik', self.c_rows,
                              self.x_border.reshape(n, 3, 6)[first])
        self.schur = linalg.lu_factor(schur)

    def _band_solve(self, b: np.ndarray) -> np.ndarray:
        x, info = lapack.dgbtrs(self.lu, BAND, BAND, b, self.pivots)
        if info != 0:
            raise np.linalg.LinAlgError(f'banded solve failed (info {info})')
        return x

    def solve(self, b: np.ndarray) -> np.ndarray:
        """Return x with (I - c J) x = b, for b of shape (size,)."""
        lin, c = self.lin, self.c
        jac = lin.jacobian
        model = jac.model
        k, n_q, n = model.n_orientation, model.n_q, model.n_masses
        b_o, b_g = b[:k], b[k:k + 3]
        b_q = b[k + 3:n_q].reshape(n, 3)
        b_w, b_v = b[n_q:n_q + 3], b[n_q + 3:n_q + 6]
        b_u = b[n_q + 6:].reshape(n, 3)
        r = self.r
        rb_q = b_q @ r.T                                           # R b_q
        rhs = b_u + c * np.einsum('mij,mj->mi', -(lin.k_before + lin.k_after), rb_q)
        prev, nxt, last = jac.has_previous, jac.has_next, jac.last
        rhs[prev] += c * np.einsum('mij,mj->mi', lin.k_before[prev],
                                   rb_q[np.flatnonzero(prev) - 1])
        rhs[nxt] += c * np.einsum('mij,mj->mi', lin.k_after[nxt],
                                  rb_q[np.flatnonzero(nxt) + 1])
        rhs[last] += c * (-lin.k_after[last]) @ (r @ b_g)
        if lin.end_turn is not None:
            rhs[last] += c * lin.k_after[last] @ lin.end_turn @ (self.p @ b_o)
        y = self._band_solve(rhs.reshape(-1))
        r_b = np.concatenate([b_w, b_v]) + c * np.einsum('aij,aj->i', self.kq,
                                                         rb_q[self.first])
        r_b -= np.einsum('aij,aj->i', self.c_rows, y.reshape(n, 3)[self.first])
        x_b = linalg.lu_solve(self.schur, r_b)
        x_u = (y - self.x_border @ x_b).reshape(n, 3)
        x_w, x_v = x_b[:3], x_b[3:]
        x_q = (b_q + c * x_u - c * x_v + c * np.einsum('mij,j->mi', self.s, x_w)) @ r.T
        x_g = r @ (b_g + c * x_v + c * skew(lin.og) @ x_w)
        x_o = (self.p @ (b_o + c * lin.rate @ x_w) if lin.end_turn is not None else b_o)
        return np.concatenate([x_o, x_g, x_q.ravel(), x_w, x_v, x_u.ravel()])
