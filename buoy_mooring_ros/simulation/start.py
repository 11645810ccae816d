"""
The state a run starts from: the parameters' pose, or the static equilibrium.

``initial_state`` (docs/interface.md): ``as_given`` starts with the lines straight and
unstretched from the given buoy pose, ``equilibrium`` from the static solve
(:func:`~buoy_mooring_ros.model.equilibrium.solve`, lines on the seabed from their
catenaries with touchdown).  A solve that fails is a bad start-up parameter for both
front ends.  Units SI, world frame.
"""

from typing import Tuple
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


def static_solution(model: assembly.MooringModel) -> equilibrium.Equilibrium:
    """
    Return the static equilibrium of ``model`` (no waves) with the solve's report.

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
            return equilibrium.solve(model, hold_buoy=held)
    except equilibrium.EquilibriumError:
        raise
    except STATIC_SOLVE_FAILURES as error:
        text = ' '.join(str(error).split()) or type(error).__name__
        raise equilibrium.EquilibriumError(f'static solve failed: {text}') from None


def static_state(model: assembly.MooringModel) -> np.ndarray:
    """Return the static equilibrium state of ``model`` (:func:`static_solution`)."""
    return static_solution(model).state


def start_state(model: assembly.MooringModel) -> Tuple[np.ndarray, str]:
    """
    Return the state that the parameters ask to start from (``initial_state``) and a note.

    ``as_given``: the lines straight and unstretched from the given buoy pose;
    ``equilibrium``: :func:`static_solution`.  The note is '' or says how the static
    solve found its rest where that took the dynamics (:func:`relaxation_note`).  A
    static solve that fails is a bad start-up parameter, for the node and the offline
    command alike: raises :class:`StartupError` naming ``initial_state``, in one line.
    """
    if model.config.initial_state != 'equilibrium':
        return model.initial_state(), ''
    try:
        solution = static_solution(model)
    except equilibrium.EquilibriumError as error:
        raise StartupError('initial_state', str(error)) from None
    return solution.state, relaxation_note(solution)


def relaxation_note(solution: equilibrium.Equilibrium) -> str:
    """Return '' or the sentence on the dynamics that brought ``solution`` to rest."""
    if not solution.relaxed:
        return ''
    return (f'the rest state in the current was reached by {solution.relaxed:g} s of the '
            f'dynamics (largest force residual {solution.residual:.3g} N; docs/model.md, '
            f'"A slack chain in a current")')
