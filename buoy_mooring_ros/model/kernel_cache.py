"""
numba's on-disk cache of the model's kernels, kept only for the source it was built from.

numba keys each cached kernel by its own file only (its SHA-256 in numba 0.68, its time
stamp and size before), but a kernel carries the code of every kernel it calls (the
integrator's step loop holds the right-hand side and the Jacobian): after a change in a
callee's file, or an install that keeps the files' times, the caller's cache would load
the old physics.  So the cache in ``model/__pycache__`` is kept only with a stamp
(``kernels.sha256``) of the exact source it was built from: the SHA-256 of every model
module, names and contents (:func:`drop_stale_kernel_cache`).

:func:`buoy_mooring_ros.model.compiled.fresh_cache` runs the check once a process, right
before the first kernel is declared (docs/interface.md, "First start").
"""

import hashlib
import os
from pathlib import Path

MODEL = Path(__file__).resolve().parent
"""The model's modules (the kernels' source) and their ``__pycache__``."""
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
    Delete numba's cache files of ``model`` when its source differs from ``stamp``.

    Writes the stamp of the present source then.  Returns whether files were dropped
    (True also when there was no stamp: a cache of unknown source).  Does nothing when
    the cache directory cannot be written (numba then caches elsewhere) or under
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
