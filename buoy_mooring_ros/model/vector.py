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


def skew(r: np.ndarray) -> np.ndarray:
    """
    Return the cross-product matrices (..., 3, 3) of vectors r (..., 3): [r]x w = r x w.

    For rows ``w`` (n, 3), ``w @ skew(r).T`` is ``r x w`` in one matrix product.
    """
    out = np.zeros(r.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -r[..., 2], r[..., 1]
    out[..., 1, 0], out[..., 1, 2] = r[..., 2], -r[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -r[..., 1], r[..., 0]
    return out
