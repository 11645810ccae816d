"""Small vector helpers for arrays of 3-vectors (cheaper than numpy's general versions)."""

import numpy as np


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Return a x b for arrays of shape (..., 3) that broadcast against each other."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def cross_matrix(a: np.ndarray) -> np.ndarray:
    """
    Return the transposed cross-product matrix of one vector ``a`` (3,).

    ``r @ cross_matrix(a)`` is ``a x r`` for every row of ``r`` (n, 3): one matrix product
    instead of six elementwise ones.
    """
    a0, a1, a2 = a
    return np.array([[0.0, a2, -a1], [-a2, 0.0, a0], [a1, -a0, 0.0]])
