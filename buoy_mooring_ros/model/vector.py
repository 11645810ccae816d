"""Small vector helpers for arrays of 3-vectors (cheaper than numpy's general versions)."""

import numpy as np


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
