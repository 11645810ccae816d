"""
The kernels compiled without reference counts (model/compiled.py, "Reference counts").

A function compiled with ``counted=False`` (numba's ``_nrt=False``) takes no reference to
the arrays it is given, so it must not hand one back: its caller would release a
reference that was never taken (a double free, not an error message).  numba refuses an
allocation in such a function at compile time but does not check what it returns; this
test does, for every such function of the model, on the signatures that this process
holds after the warm-up of the default parameter file (the node's and the offline
command's).  Which those are depends on numba's cache: compiling afresh (the first run
after a change of the model) gives every function its signatures, callees included;
loading the cache gives them to the entry points called from Python only (a callee is
linked into its caller's cached code), among them the right-hand side and the
integrator's loop, which are checked in every run.
"""

import importlib
import pkgutil

import numba
from numba.core import types
import pytest

from buoy_mooring_ros import model

pytestmark = [pytest.mark.model, pytest.mark.needs_jit]


def uncounted() -> dict:
    """Return {module.name: dispatcher} of the model's functions compiled with _nrt False."""
    found = {}
    for info in pkgutil.iter_modules(model.__path__):
        module = importlib.import_module(f'{model.__name__}.{info.name}')
        for name, value in vars(module).items():
            if (isinstance(value, numba.core.registry.CPUDispatcher)
                    and value.__module__ == module.__name__
                    and value.targetoptions.get('_nrt') is False):
                found[f'{info.name}.{name}'] = value
    return found


def holds_array(kind) -> bool:
    """Return True when a numba type is an array or a tuple with one in it."""
    if isinstance(kind, types.Array):
        return True
    return isinstance(kind, types.BaseTuple) and any(holds_array(item) for item in kind.types)


def test_no_function_without_reference_counts_returns_an_array(compiled_model):
    found = uncounted()
    # Not vacuous: the right-hand side and the integrator's loop, entry points called
    # from Python, hold their signatures however the kernels were loaded.
    for name in ('assembly.evaluate', 'rosenbrock.advance'):
        assert name in found and found[name].nopython_signatures, name
    for name in ('jacobian.factor', 'jacobian.solve', 'tension.axial_forces'):
        assert name in found, name
    for name, dispatcher in found.items():
        for signature in dispatcher.nopython_signatures:
            assert not holds_array(signature.return_type), (name, signature)


def test_the_reference_counted_functions_say_so():
    """Every other kernel sets _nrt True itself, so that no caller's False passes to it."""
    for info in pkgutil.iter_modules(model.__path__):
        module = importlib.import_module(f'{model.__name__}.{info.name}')
        for name, value in vars(module).items():
            if (isinstance(value, numba.core.registry.CPUDispatcher)
                    and value.__module__ == module.__name__):
                assert value.targetoptions.get('_nrt') in (True, False), (info.name, name)
