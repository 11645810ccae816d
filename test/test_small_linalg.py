"""
The small dense linear algebra of the kernels (model/small_linalg.py) against numpy.linalg.

The helpers are called from kernels only (no CPython wrapper), so each is called here
through a small compiled wrapper (plain Python under ``NUMBA_DISABLE_JIT=1``).  Every
tolerance is a rounding-error bound of the algorithm (u the unit roundoff, 2^-53;
gamma_k = k u / (1 - k u); Higham, Accuracy and Stability of Numerical Algorithms, 2nd
ed., 2002), evaluated for the matrix at hand, for the two results compared: ours and
numpy's (LAPACK: the same algorithms at these sizes) are each within it of the exact one.
The matrices are random (seeded) with set condition numbers, up to 10^8, and a few with
zero or tiny leading entries that need the pivoting.
"""
import numba
import numpy as np
import pytest
import scipy.linalg

from buoy_mooring_ros.model import small_linalg
from buoy_mooring_ros.model import vector

pytestmark = pytest.mark.model

U = np.finfo(float).eps / 2.0
"""The unit roundoff of doubles."""


def gamma(k: int) -> float:
    """Return gamma_k = k u / (1 - k u), the bound of k roundings (Higham, Lemma 3.1)."""
    return k * U / (1.0 - k * U)


@numba.njit
def _matmul(a, b, out, scale, accumulate):
    small_linalg.matmul(a, b, out, scale, accumulate)


@numba.njit
def _cross_matrix(r, out):
    small_linalg.cross_matrix(r, out)


@numba.njit
def _inverse3(a, out):
    small_linalg.inverse3(a, out)


@numba.njit
def _solve(a, b):
    factors = a.copy()
    pivots = np.empty(a.shape[0], np.int64)
    small_linalg.lu(factors, pivots)
    small_linalg.lu_solve(factors, pivots, b)


@numba.njit
def _inverse(a, out, scratch):
    small_linalg.inverse(a, out, scratch)


def matrix(n: int, condition: float, seed: int) -> np.ndarray:
    """Return a random n x n matrix with 2-norm condition number ``condition``."""
    rng = np.random.default_rng(seed)
    left, _ = np.linalg.qr(rng.standard_normal((n, n)))
    right, _ = np.linalg.qr(rng.standard_normal((n, n)))
    return left @ np.diag(np.logspace(0.0, -np.log10(condition), n)) @ right.T


CASES = [(n, condition, seed) for n in (3, 4, 6) for condition in (1.0, 1e2, 1e5, 1e8)
         for seed in range(3)]
PIVOTING = [np.array([[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]]),
            np.array([[1e-20, 1.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0],
                      [0.0, 0.0, 1.0, 0.0]])]


def lu_bound(a: np.ndarray) -> float:
    """
    Return the bound of the relative forward error (inf-norm) of an LU solve with ``a``.

    Gaussian elimination with partial pivoting solves (A + dA) x = b with
    |dA| <= gamma_3n |L||U| (Higham, Thm. 9.4), so ||x - x*|| / ||x*|| <=
    kappa(A) gamma_3n || |L||U| || / ||A|| (to first order; Thm. 7.2), all in the
    inf-norm; L and U are those of the same pivoting (scipy's getrf).
    """
    n = a.shape[0]
    _, lower, upper = scipy.linalg.lu(a)
    growth = (np.linalg.norm(np.abs(lower) @ np.abs(upper), np.inf)
              / np.linalg.norm(a, np.inf))
    return np.linalg.cond(a, np.inf) * gamma(3 * n) * growth


@pytest.mark.parametrize('n, condition, seed', CASES)
def test_the_lu_solve_equals_numpys_within_the_bound_of_gaussian_elimination(n, condition,
                                                                             seed):
    a = matrix(n, condition, seed)
    b = np.random.default_rng(seed + 100).standard_normal(n)
    x = b.copy()
    _solve(a, x)
    expected = np.linalg.solve(a, b)
    error = np.linalg.norm(x - expected, np.inf) / np.linalg.norm(expected, np.inf)
    assert error <= 2.0 * lu_bound(a), (n, condition, seed, error, lu_bound(a))


@pytest.mark.parametrize('a', PIVOTING, ids=['zero_pivot', 'tiny_pivot'])
def test_the_lu_pivots_where_the_leading_entry_is_zero_or_tiny(a):
    """Without pivoting the first fails (0 / 0) and the second loses all digits (1e20)."""
    b = np.arange(1.0, a.shape[0] + 1.0)
    x = b.copy()
    _solve(a, x)
    expected = np.linalg.solve(a, b)
    error = np.linalg.norm(x - expected, np.inf) / np.linalg.norm(expected, np.inf)
    assert error <= 2.0 * lu_bound(a), (a, x, expected)


@pytest.mark.parametrize('n, condition, seed', CASES)
def test_the_inverse_equals_numpys_within_the_bound_of_gaussian_elimination(n, condition,
                                                                            seed):
    """Each column is an LU solve of a column of I, as numpy's solve of I: the LU bound."""
    a = matrix(n, condition, seed)
    out, scratch = np.empty((n, n)), np.empty((n, n))
    _inverse(a, out, scratch)
    expected = np.linalg.solve(a, np.eye(n))
    error = np.abs(out - expected).max(0) / np.abs(expected).max(0)
    assert error.max() <= 2.0 * lu_bound(a), (n, condition, seed, error, lu_bound(a))


@pytest.mark.parametrize('condition, seed', [(c, s) for c in (1.0, 10.0, 1e2)
                                             for s in range(5)])
def test_the_cofactor_inverse_equals_numpys_within_its_bound(condition, seed):
    """
    inverse3 is within (1 + 7 kappa + 12 kappa^2) u ||A^-1||_2 of A^-1 in every entry.

    With singular values s1 >= s2 >= s3 (kappa = s1 / s3): a cofactor, a 2x2 minor
    a b - c d with |minor| <= s1 s2, is off by at most gamma_2 (|a b| + |c d|) <=
    2 gamma_2 s1^2, which the division by det = s1 s2 s3 makes 2 gamma_2 (s1 / s2)
    ||A^-1||; the determinant, three products of an entry and a computed cofactor summed,
    is off by at most gamma_3 3 s1 s1 s2 + 3 s1 2 gamma_2 s1^2, relatively 3 gamma_3 kappa
    + 6 gamma_2 kappa s1 / s2; the division adds u (to first order, s1 / s2 <= kappa).
    Quadratic in kappa: Cramer's rule is not forward stable beyond n = 2 (Higham,
    §1.10.1), so it is checked for the conditions of the blocks that the kernels invert
    with it (mass blocks, I + c [omega]x, the pivots of the masses' system), up to 10^2.
    The comparison is with numpy's LU solve of the identity (the bound of that added).
    """
    a = matrix(3, condition, seed)
    out = np.empty((3, 3))
    _inverse3(a, out)
    expected = np.linalg.solve(a, np.eye(3))
    kappa = np.linalg.cond(a, 2)
    bound = ((1.0 + 7.0 * kappa + 12.0 * kappa**2) * U + lu_bound(a)) * np.linalg.norm(
        expected, 2)
    assert np.abs(out - expected).max() <= bound, (condition, seed, out - expected, bound)


@pytest.mark.parametrize('shape', [(3, 3, 3), (6, 3, 3), (3, 4, 4), (6, 3, 6)])
@pytest.mark.parametrize('scale, accumulate', [(1.0, False), (-0.25, True), (1e-3, True)])
def test_the_product_equals_numpys_within_the_bound_of_a_dot_product(shape, scale,
                                                                     accumulate):
    """
    The product is within 2 gamma_(n + 2) (|out| + |scale| |a||b|) of numpy's, entry by entry.

    |fl(a b) - a b| <= gamma_n |a||b| (Higham, (3.13)); scaling and adding to ``out`` are
    two roundings more; numpy's product has the same bound.
    """
    rows, inner, columns = shape
    rng = np.random.default_rng(rows * 100 + inner * 10 + columns)
    a, b = rng.standard_normal((rows, inner)), rng.standard_normal((inner, columns))
    start = rng.standard_normal((rows, columns))
    out = start.copy()
    _matmul(a, b, out, scale, accumulate)
    expected = scale * (a @ b) + (start if accumulate else 0.0)
    size = abs(scale) * (np.abs(a) @ np.abs(b)) + (np.abs(start) if accumulate else 0.0)
    assert np.all(np.abs(out - expected) <= 2.0 * gamma(inner + 2) * size)


def test_the_product_takes_strided_blocks():
    """The blocks of the kernels are slices of scratch arrays ('A' layout): the same result."""
    rng = np.random.default_rng(7)
    scratch = rng.standard_normal((4, 6, 6))
    a, b, out = scratch[0, :3, :4], scratch[1, :4, ::2], scratch[2, 1:4, :3]
    expected = a @ b
    _matmul(a, b, out, 1.0, False)
    assert np.all(np.abs(scratch[2, 1:4, :3] - expected)
                  <= 2.0 * gamma(4) * (np.abs(a) @ np.abs(b)))


def test_the_cross_matrix_is_the_cross_product():
    """[r]x is exact (entries are r's, signed), and [r]x w equals r x w."""
    r = np.array([0.3, -1.7, 2.9])
    out = np.empty((3, 3))
    _cross_matrix(r, out)
    assert np.array_equal(out, vector.skew(r))
    w = np.array([-4.0, 0.5, 1.25])
    assert np.allclose(out @ w, np.cross(r, w), rtol=0.0,
                       atol=2.0 * gamma(2) * (np.abs(out) @ np.abs(w)).max())
