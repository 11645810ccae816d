"""
Numba options of the compiled kernels, in one place.

Every kernel is cached on disk (``cache=True``), so numba compiles it once, on the first
start after an install; these options keep that first compilation short:

* ``error_model='numpy'``: a division by zero gives inf or nan (which the integrator
  reports as a non-finite state) instead of raising ZeroDivisionError, so there is no
  exception branch per division;
* ``no_cfunc_wrapper``: no kernel is used as a first-class (C-callable) function;
* ``nogil``: a kernel releases Python's GIL while it runs (it touches no Python object),
  so that the node's executor threads take messages and answer services while the
  simulation thread integrates; holding it, as fast as possible (real_time_factor 0) the
  node took inputs seconds of simulated time late;
* :func:`helper` functions, called only from other kernels, get no CPython wrapper either
  (unboxing a named tuple of twenty arrays is a large piece of code).  Numba cannot call
  such a function from Python: the call crashes the interpreter.  Call helpers from
  kernels only (or run them as Python under ``NUMBA_DISABLE_JIT=1``).

How much a kernel costs to compile grows with its size and with the arrays it passes on:
numba hands every array of a named tuple to a callee as seven to eleven separate values
(and counts a reference to each), and it optimizes and generates the machine code of
every callee again inside each kernel that calls it.  So the code here passes whole
tuples only to the kernels that need them, gives the small helpers arrays of one fixed
layout (each layout of each argument is one more compilation), and inlines the step of
the integrator into its loop (:func:`~buoy_mooring_ros.model.rosenbrock.step`).

Reference counts.  Numba counts the references to every array a compiled function
holds: on entry it increments the count of every array of its arguments (each array of
a named tuple too) and decrements them on exit, and a view taken in a loop costs a pair
per pass, each an atomic operation.  Its pruning removes the pairs of small functions
only: a right-hand side of §11 (30 masses) spent about 5 of its 13.5 us in them, most of
its fixed cost (docs/benchmarks.md, "Reference counts off the hot path").  A
function that only reads and writes the arrays it is given needs none of them: the
caller holds its arguments alive throughout.  Such functions are compiled with
``counted=False`` (numba's ``_nrt=False``): no counting in them at all.  They must not
allocate (numba refuses to compile ``np.empty`` there, so that is checked), and must
not return an array or take one returned by a callee (its count would go unbalanced:
that is not checked, so they all return None or a scalar); a counted callee they call
counts its own arguments, in pairs.  Every other function sets ``_nrt=True`` itself, so
that it does not inherit the caller's ``False`` (numba's flags pass from caller to
callee unless set).

Under ``NUMBA_DISABLE_JIT=1`` both decorators return the plain Python function.

Both decorators first run :func:`fresh_cache`, the check that a stale or foreign cache
is never used (:mod:`~buoy_mooring_ros.model.kernel_cache`).
"""

import functools

import numba

from buoy_mooring_ros.model import kernel_cache

_OPTIONS = {'cache': True, 'no_cfunc_wrapper': True, 'error_model': 'numpy', 'nogil': True}


@functools.lru_cache(maxsize=None)
def fresh_cache() -> bool:
    """
    Drop numba's cache of the model if its source changed (once a process); return whether.

    :func:`~buoy_mooring_ros.model.kernel_cache.drop_stale_kernel_cache`.  It runs here
    because these decorators are the only way to numba in the package, and the first
    one to run comes before any kernel is compiled or loaded from the cache (a
    :func:`helper` with a signature compiles, or loads, as it is declared, at the import
    of its module): so every use is covered, the node, the offline command, the warm-up
    and a plain ``from buoy_mooring_ros.model import assembly``, while importing the
    package itself, or a module that declares and imports no kernel, touches no file.
    """
    return kernel_cache.drop_stale_kernel_cache()


def kernel(function=None, counted: bool = True, **options):
    """
    Compile ``function``, an entry point called from Python (and maybe from kernels).

    Use as ``@kernel`` or ``@kernel(inline='always', ...)`` with extra numba options;
    ``counted=False``: no reference counting (see the module docstring).
    """
    fresh_cache()
    decorate = numba.njit(**_OPTIONS, _nrt=counted, **options)
    return decorate if function is None else decorate(function)


def helper(signature=None, counted: bool = True, **options):
    """
    Compile a function that only kernels call: no CPython wrapper.

    Use as ``@helper``, or ``@helper('void(f8[:, :], ...)')`` to compile it once, eagerly,
    for that signature (arrays of other layouts are converted to it at the call);
    ``counted=False``: no reference counting (see the module docstring).
    """
    fresh_cache()
    options = {**_OPTIONS, 'no_cpython_wrapper': True, '_nrt': counted, **options}
    if callable(signature):
        return numba.njit(**options)(signature)
    if signature is None:
        return numba.njit(**options)
    return numba.njit(signature, **options)


def entry_point(function, args: tuple):
    """
    Return the compiled code of kernel ``function`` for the types of ``args``.

    Calling it skips numba's dispatch, which works out the type of every argument on
    every call: for the kernels that take the model's named tuples (about a hundred
    arrays) that is most of the cost of a call from Python, once per publish tick.  The
    caller must then pass arguments of exactly these types (the same named tuples, or
    ones built alike); it compiles, or loads from the cache, if needed.  Under
    ``NUMBA_DISABLE_JIT=1`` it returns ``function`` itself.
    """
    if not isinstance(function, numba.core.registry.CPUDispatcher):
        return function
    return function.compile(tuple(numba.typeof(value) for value in args))
