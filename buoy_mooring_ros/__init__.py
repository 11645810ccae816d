"""
ROS 2 simulation of a submerged buoy on lumped-mass mooring lines.

On import, numba's on-disk cache of the model's kernels is dropped when the model's
source has changed since it was written (:func:`drop_stale_kernel_cache`).
"""

import hashlib
import os
from pathlib import Path

MODEL = Path(__file__).resolve().parent / 'model'
STAMP = MODEL / '__pycache__' / 'kernels.sha256'
"""Hash of the model's source that the cached kernels in model/__pycache__ were built from."""


def source_digest(model: Path = MODEL) -> str:
    """Return the SHA-256 (hex) of every module of ``model``, names and contents."""
    digest = hashlib.sha256()
    for path in sorted(model.glob('*.py')):
        digest.update(path.name.encode() + b'\0' + path.read_bytes())
    return digest.hexdigest()


def drop_stale_kernel_cache(model: Path = MODEL, stamp: Path = STAMP) -> bool:
    """
    Delete numba's cache files of the model when its source differs from ``stamp``.

    numba keys each cached kernel by the time stamp and size of its own file only, but a
    kernel carries the code of every kernel it calls (the integrator's step loop holds
    the right-hand side and the Jacobian): after a change in a callee's file, or an
    install that keeps the files' times, the caller's cache would load the old physics.
    So the cache is kept only for the exact source it was built from: the SHA-256 of
    every model module.  Returns whether files were dropped.  Does nothing when the
    cache directory cannot be written (numba then caches elsewhere) or under
    ``NUMBA_DISABLE_JIT=1``.
    """
    if os.environ.get('NUMBA_DISABLE_JIT', '0') not in ('', '0'):
        return False
    current = source_digest(model)
    try:
        if stamp.read_text() == current:
            return False
    except OSError:
        pass
    try:
        stamp.parent.mkdir(exist_ok=True)
        for cached in list(stamp.parent.glob('*.nbi')) + list(stamp.parent.glob('*.nbc')):
            cached.unlink(missing_ok=True)
        stamp.write_text(current)
    except OSError:
        return False
    return True


drop_stale_kernel_cache()
