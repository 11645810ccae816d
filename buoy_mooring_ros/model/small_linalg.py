"""
Dense linear algebra of small blocks (3x3 to 6x6), compiled, for the kernels.

The stiff Jacobian and its factorization (:mod:`jacobian`) work on 3x3 blocks per lumped
mass, the 4x4 block of the Euler parameters and the buoy's 6x6 Schur complement: sizes at
which a call of LAPACK through numpy costs more than the arithmetic, and which the
kernels cannot hand to numpy without leaving compiled code.  So these are written out:

* :func:`matmul`: ``out (+)= scale a @ b``;
* :func:`cross_matrix`: the cross-product matrix [r]x of a 3-vector;
* :func:`inverse3`: the inverse of a 3x3 matrix by its cofactors;
* :func:`lu`, :func:`lu_solve`: LU with partial pivoting and its solve (as LAPACK's
  getrf and getrs);
* :func:`inverse`: the inverse of a small square matrix by :func:`lu`.

All are helpers (:func:`~buoy_mooring_ros.model.compiled.helper`): called from kernels
only.  Each is compiled once, eagerly, for 2-D arrays of any layout ('A'): the blocks
passed are whole C-contiguous blocks and strided slices of scratch arrays, and every
combination of layouts (and of a literal ``accumulate``) would otherwise be one more
compilation.  None of them checks its shapes or a zero pivot: a singular matrix gives
inf or nan (``error_model='numpy'``), which the integrator reports as a non-finite state.
"""

import numpy as np

from buoy_mooring_ros.model.compiled import helper


@helper('void(f8[:, :], f8[:, :], f8[:, :], f8, b1)')
def matmul(a: np.ndarray, b: np.ndarray, out: np.ndarray, scale: float,
           accumulate: bool) -> None:
    """``out (+)= scale a @ b`` for small matrices (out must not alias a or b)."""
    for i in range(a.shape[0]):
        for j in range(b.shape[1]):
            s = 0.0
            for m in range(a.shape[1]):
                s += a[i, m] * b[m, j]
            out[i, j] = out[i, j] + scale * s if accumulate else scale * s


@helper('void(f8[:], f8[:, :])')
def cross_matrix(r: np.ndarray, out: np.ndarray) -> None:
    """Write the cross-product matrix [r]x (3, 3) of r (3,) into ``out``: [r]x w = r x w."""
    out[0, 0], out[0, 1], out[0, 2] = 0.0, -r[2], r[1]
    out[1, 0], out[1, 1], out[1, 2] = r[2], 0.0, -r[0]
    out[2, 0], out[2, 1], out[2, 2] = -r[1], r[0], 0.0


@helper('void(f8[:, :], f8[:, :])')
def inverse3(a: np.ndarray, out: np.ndarray) -> None:
    """Write the inverse of a 3x3 matrix (cofactors) into ``out``."""
    c00 = a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]
    c01 = a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]
    c02 = a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]
    det = a[0, 0] * c00 + a[0, 1] * c01 + a[0, 2] * c02
    out[0, 0] = c00 / det
    out[1, 0] = c01 / det
    out[2, 0] = c02 / det
    out[0, 1] = (a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]) / det
    out[1, 1] = (a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]) / det
    out[2, 1] = (a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]) / det
    out[0, 2] = (a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]) / det
    out[1, 2] = (a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]) / det
    out[2, 2] = (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]) / det


@helper('void(f8[:, :], i8[:])')
def lu(a: np.ndarray, pivots: np.ndarray) -> None:
    """Factor a small square matrix in place, LU with partial pivoting (as LAPACK getrf)."""
    n = a.shape[0]
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(a[i, k]) > abs(a[p, k]):
                p = i
        pivots[k] = p
        if p != k:
            for j in range(n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
        for i in range(k + 1, n):
            a[i, k] /= a[k, k]
            for j in range(k + 1, n):
                a[i, j] -= a[i, k] * a[k, j]


@helper('void(f8[:, :], i8[:], f8[:])')
def lu_solve(factors: np.ndarray, pivots: np.ndarray, b: np.ndarray) -> None:
    """Solve in place ``A x = b`` (b (n,)) with the factors of :func:`lu`."""
    n = factors.shape[0]
    for k in range(n):
        p = pivots[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for i in range(n):
        for j in range(i):
            b[i] -= factors[i, j] * b[j]
    for i in range(n - 1, -1, -1):
        for j in range(i + 1, n):
            b[i] -= factors[i, j] * b[j]
        b[i] /= factors[i, i]


@helper('void(f8[:, :], f8[:, :], f8[:, :])')
def inverse(a: np.ndarray, out: np.ndarray, scratch: np.ndarray) -> None:
    """Write the inverse of a small square matrix into ``out`` (``scratch`` like ``a``)."""
    n = a.shape[0]
    for i in range(n):
        for j in range(n):
            scratch[i, j] = a[i, j]
    pivots = np.empty(n, np.int64)
    lu(scratch, pivots)
    column = np.empty(n)
    for j in range(n):
        for i in range(n):
            column[i] = 0.0
        column[j] = 1.0
        lu_solve(scratch, pivots, column)
        for i in range(n):
            out[i, j] = column[i]
