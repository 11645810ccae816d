"""
The state a run starts from: the parameters' pose, or the static equilibrium.

``initial_state`` (docs/interface.md): ``as_given`` starts with the lines straight and
unstretched from the given buoy pose, ``equilibrium`` from the static solve
(:func:`~buoy_mooring_ros.model.equilibrium.solve`, lines on the seabed from their
catenaries with touchdown).  A solve that fails is a bad start-up parameter for both
front ends.  Units SI, world frame.
"""

import warnings

import numpy as np

from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import equilibrium


class StartupError(schema.ConfigError):
    """The initial state cannot be built (the static solve failed)."""


STATIC_SOLVE_FAILURES = (RuntimeError, ValueError, ArithmeticError)
"""What the static solve raises besides EquilibriumError: the catenary start guess
(RuntimeError "elastic catenary not solved", ValueError for a non-finite span), a sparse
factorization, an overflow."""


def static_state(model: assembly.MooringModel) -> np.ndarray:
    """
    Return the static equilibrium state of ``model`` (no waves).

    A prescribed buoy (``buoy.motion``) is held at its configured pose and only the lines
    are solved.  Raises :class:`~buoy_mooring_ros.model.equilibrium.EquilibriumError`
    with a one-line message for any failure of the solve, its catenary start guess
    included; numpy's floating-point warnings are not printed (a failure is reported by
    the exception).
    """
    held = model.config.prescribed.motion == 'prescribed'
    try:
        with np.errstate(all='ignore'), warnings.catch_warnings():
            warnings.simplefilter('ignore', RuntimeWarning)
            return equilibrium.solve(model, hold_buoy=held).state
    except equilibrium.EquilibriumError:
        raise
    except STATIC_SOLVE_FAILURES as error:
        text = ' '.join(str(error).split()) or type(error).__name__
        raise equilibrium.EquilibriumError(f'static solve failed: {text}') from None


def start_state(model: assembly.MooringModel) -> np.ndarray:
    """
    Return the state that the parameters ask to start from (``initial_state``).

    ``as_given``: the lines straight and unstretched from the given buoy pose;
    ``equilibrium``: :func:`static_state`.  A static solve that fails is a bad start-up
    parameter, for the node and the offline command alike: raises :class:`StartupError`
    naming ``initial_state``, in one line.
    """
    if model.config.initial_state != 'equilibrium':
        return model.initial_state()
    try:
        return static_state(model)
    except equilibrium.EquilibriumError as error:
        raise StartupError('initial_state', str(error)) from None
