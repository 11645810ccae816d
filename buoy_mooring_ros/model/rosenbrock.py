"""
Linearly implicit Rosenbrock-W integrators with step control: ROS2, ROS34PW2, ROS3PW, compiled.

The axial springs of the lines make the equations stiff: explicit Runge-Kutta steps are
limited to a few milliseconds by stability, while the motion that matters moves at the
wave period.  A Rosenbrock-W method takes steps at the time scale of accuracy with one
factorization of W per step (:mod:`jacobian`: block-tridiagonal through the masses,
the buoy as an arrow).  In the transformed form of Hairer & Wanner (1996, Sec. IV.7,
eqs. (7.25)-(7.26)), with W = I/(gamma h) - J::

    W u_i = f(t + alpha_i h, y + sum_j a_ij u_j) + sum_j (c_ij / h) u_j,   i = 1..s
    y_new = y + sum_i m_i u_i,        error estimate  sum_i (m_i - mhat_i) u_i

* ROS2 (Verwer, Spee, Blom & Hundsdorfer 1999, SIAM J. Sci. Comput. 20): two stages,
  second order, L-stable, gamma = 1 + 1/sqrt(2); embedded first order.
* ROS34PW2 (Rang & Angermann 2005, BIT 45): four stages, third order, L-stable,
  gamma = 0.4358665215; embedded second order.
* ROS3PW (Rang & Angermann 2005): three stages, gamma = 0.7886751346, third order with
  the exact Jacobian but second order as a W-method (with any matrix J), its embedded
  estimate second and first order; A-stable but not L-stable: R(infinity) = 1 - sqrt(3)
  = -0.73 (:func:`stiff_limit`), for the embedded method too, so a stiff component it
  cannot resolve alternates in sign, decays by only 0.73 a step, and is not seen by the
  error estimate.  Three right-hand sides a step instead of four: for offline runs of
  taut and soft moorings (docs/model.md, "Time integration"); a floor (``min_step``)
  steps with :data:`STIFF_METHOD` instead (:func:`tableau`).

(About 470 lines: the three tableaus, the stages and the step control are one compiled
loop.)

ROS2 and ROS34PW2 are W-methods of their full order: it holds for ANY matrix J, so the
approximate Jacobian of :mod:`jacobian` (stiff axial terms and kinematics only) costs no
accuracy, and neither does keeping a Jacobian for a few steps (ROS3PW keeps its second
order with them, and its error estimate is taken as of that order, k = 2 below).  The
Jacobian is renewed after the method's ``jacobian_age`` steps (16 for the L-stable ROS2
and ROS34PW2, 4 for ROS3PW, whose steps shorten with an older one, except at a floor,
where it steps as ROS34PW2: docs/benchmarks.md, "How long a Jacobian is kept") and
whenever a step fails with an old one.  The factorization of W is kept while the step
stays within a factor KEEP_FACTOR of the step it was made for: a step h on the
factorization made at h_W is the W-method's step with the matrix (h_W / h) J, of full
order too (W = I - gamma h (h_W / h) J = I - gamma h_W J), and with h_W / h in
[1/1.3, 1.3] the three methods stay A-stable, the L-stable two multiplying the stiffest
components by at most 0.46 a step (:func:`stiff_limit` with the ratio; from a step about
1.63 times h_W's on, ROS34PW2 amplifies them, by 6.5 at twice).  A step at the floor (bounded
cost, below) is factored at its own size, so that the floor's steps are L-stable with
the Jacobian they take.  After an accepted step the next one is chosen by the PI
controller of Gustafsson (1991), as in Hairer, Norsett & Wanner (1993, Sec. II.4):
``h err^(-0.7/k) err_previous^(0.4/k)`` with k the order of the error estimate; a
rejected step shrinks by ``err^(-1/k)``.
``f(t + h, y_new)`` is evaluated once per accepted step: it starts the next step and
gives a cubic Hermite dense output.

Bounded cost (``min_step`` > 0, what the node uses when it paces against the wall
clock): no step is shorter than ``min_step`` unless its error says so.  A step at that
floor is accepted with an error estimate of up to FLOOR_ERROR_LIMIT (100) times the
tolerance (after a renewed Jacobian), so while that holds a simulated second costs at
most 1 / min_step steps (and twice as many Jacobians and factorizations).  The methods
are L-stable and the Jacobian then treats slack segments as taut, so that what the
floor cannot resolve (the axial ringing right after a snap, periods of a few ms) is
damped, not amplified, also in segments that snap taut within a step.  But L-stability
holds for the exact Jacobian only, and this one leaves out drag and fluid inertia and
is wrong by construction where segments go slack and taut within the step: on a line
held straight at zero tension (a taut-slack mooring) the floor's steps can be unstable,
and their error estimates grow by 2-3x a step to a blow-up.  Beyond the limit the floor
therefore yields: the step is retried shorter, as the adaptive control would, and the
steps after it are chosen by the controller aiming at the limit (not the tolerance),
until they have grown back to the floor.  Steps at the
floor above the tolerance are counted (``floor_steps``) with their largest error
estimate, and steps below the floor (``sub_floor_steps``), so that what the floor costs
in accuracy, and what the limit costs in steps, is reported (docs/model.md, "Real
time").

The whole step loop is one numba kernel, :func:`advance`, over the arrays of
:class:`Tableau`, :class:`Controls` and :class:`SolverState`; Python enters it once per
publish tick.  :func:`step` is inlined into it (numba links the code of every kernel
a kernel calls into its own and optimizes it again, so a separately compiled step would
carry the right-hand side and the Jacobian's kernels twice), and it calls each of
:func:`jacobian.linearize`, :func:`jacobian.factor` and :func:`jacobian.solve` at one
place.  :class:`Rosenbrock` is the same integrator as a scipy ``OdeSolver``, for
``solve_ivp``.
"""

import math
from typing import NamedTuple, Optional

import numpy as np
from scipy.integrate import DenseOutput
from scipy.integrate import OdeSolver

from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import jacobian
from buoy_mooring_ros.model.assembly import BuoyData
from buoy_mooring_ros.model.assembly import Inputs
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.model.assembly import Workspace
from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel
from buoy_mooring_ros.model.fluid_inertia import MassBlocks
from buoy_mooring_ros.model.jacobian import Factorization
from buoy_mooring_ros.model.jacobian import Linearization
from buoy_mooring_ros.model.jacobian import Structure
from buoy_mooring_ros.model.layout import LineLayout

SAFETY = 0.9            # scipy's safety factor on the optimal step
PI_GAIN = (0.7, 0.4)    # exponents (x 1/k) of the present and the previous error
PREVIOUS_ERROR_FLOOR = 1e-4     # the previous error in the PI controller is at least this
MIN_FACTOR = 0.2        # smallest step reduction after a rejected step
MAX_FACTOR = 5.0        # largest step increase after an accepted step
MIN_STEP = 1e-10        # s: a step rejected below this fails (a blown-up state crawls)
KEEP_FACTOR = 1.3
"""W's factorization serves steps within this factor of the one it was made for.

So the step follows the controller at every step.  Holding the step itself instead, for
the factorization's sake, held the accepted error estimates at 0.12 of the tolerance on
§11 rather than the controller's 0.33, for 1.5 times the steps (docs/benchmarks.md, "W's
factorization kept for steps within 1.3x")."""
FLOOR_ERROR_LIMIT = 100.0
"""Largest error estimate (x the tolerance) of a step accepted at the floor.

Beyond it the floor yields: the step is retried shorter (see the module docstring).  On
the shipped files, runs that stay bounded at floors of 10 and 50 ms accept errors of at
most 61-213, 99 % of them below 80 (spectral_sea at 10 ms: 145); the runs that blew up
at 50 ms accepted errors of 300-900 for several steps before they grew by 2-3x a step
to the divergence (docs/benchmarks.md, "A floor that yields")."""

DIVERGED = 1e9
"""A state entry beyond this (m, m/s, rad/s) means the integration has blown up."""

# Status codes of :func:`advance` and :func:`step`.
REACHED, STEP_LIMIT, TOO_SMALL_STEP, NOT_FINITE, BLOWN_UP = 0, 1, 2, 3, 4
MESSAGES = {STEP_LIMIT: 'step limit of the call reached',
            TOO_SMALL_STEP: 'required step size is less than spacing between numbers',
            NOT_FINITE: 'state is not finite',
            BLOWN_UP: f'state diverged (an entry beyond {DIVERGED:g})'}

# Entries of SolverState.scalars.
(T, H, T_OLD, ERROR_PREVIOUS, AGE, LU_H, NFEV, NJEV, NLU, STEPS, REJECTED, FLOOR_STEPS,
 FLOOR_ERROR, HAVE_JACOBIAN, SUB_FLOOR_STEPS, YIELDED) = range(16)
N_SCALARS = 16


class Tableau(NamedTuple):
    """A Rosenbrock-W method in transformed form (see the module docstring)."""

    gamma: float
    order: int              # of the embedded error estimate's leading term
    a: np.ndarray           # (s, s)
    c: np.ndarray           # (s, s)
    m: np.ndarray           # (s,)
    m_hat: np.ndarray       # (s,)
    alpha: np.ndarray       # (s,)
    jacobian_age: int       # steps a Jacobian is kept (a W-method allows an old one)


class Controls(NamedTuple):
    """Tolerances and step bounds of a run."""

    rtol: float
    atol: float
    max_step: float         # s
    min_step: float         # s; > 0: bounded cost (see the module docstring)


class SolverState(NamedTuple):
    """Everything the integrator carries from step to step (and its scratch)."""

    scalars: np.ndarray     # (N_SCALARS,) t, h, counters: see the T, H, ... indices
    y: np.ndarray           # (n,) state at scalars[T]
    f: np.ndarray           # (n,) its derivative
    y_old: np.ndarray       # (n,) state at the start of the last step (dense output)
    f_old: np.ndarray       # (n,)
    y_new: np.ndarray       # (n,) scratch
    error: np.ndarray       # (n,) scratch
    point: np.ndarray       # (n,) scratch
    rhs: np.ndarray         # (n,) scratch
    stages: np.ndarray      # (MAX_STAGES, n): the first s rows are the method's stages
    lin: Linearization
    fac: Factorization
    structure: Structure


def transformed(gamma: float, alpha: np.ndarray, gammas: np.ndarray, b: np.ndarray,
                b_hat: np.ndarray) -> tuple:
    """
    Return (a, c, m, m_hat, alpha_i) of the transformed form from a standard tableau.

    Standard form: (I - gamma h J) k_i = h f(y + sum alpha_ij k_j) + h J sum gamma_ij k_j,
    y_new = y + sum b_i k_i; ``gammas`` is the full lower-triangular Gamma (diagonal
    gamma).  Hairer & Wanner (1996), eq. (7.27): a = alpha Gamma^-1,
    c = diag(1/gamma) - Gamma^-1, m = b Gamma^-1.
    """
    inverse = np.linalg.inv(gammas)
    return (alpha @ inverse, np.diag(np.diag(inverse)) - inverse, b @ inverse,
            b_hat @ inverse, alpha.sum(axis=1))


def _ros2() -> Tableau:
    gamma = 1.0 + 1.0 / np.sqrt(2.0)
    return Tableau(gamma, 2, np.array([[0.0, 0.0], [1.0 / gamma, 0.0]]),
                   np.array([[0.0, 0.0], [-2.0 / gamma, 0.0]]),
                   np.array([1.5 / gamma, 0.5 / gamma]), np.array([1.0 / gamma, 0.0]),
                   np.array([0.0, 1.0]), 16)


def _ros34pw2() -> Tableau:
    gamma = 4.3586652150845900e-01
    a, c, m, m_hat, alpha = transformed(
        gamma,
        np.array([[0.0, 0.0, 0.0, 0.0],
                  [8.7173304301691801e-01, 0.0, 0.0, 0.0],
                  [8.4457060015369423e-01, -1.1299064236484185e-01, 0.0, 0.0],
                  [0.0, 0.0, 1.0, 0.0]]),
        np.array([[gamma, 0.0, 0.0, 0.0],
                  [-8.7173304301691801e-01, gamma, 0.0, 0.0],
                  [-9.0338057013044082e-01, 5.4180672388095326e-02, gamma, 0.0],
                  [2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01,
                   gamma]]),
        np.array([2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00,
                  4.3586652150845900e-01]),
        np.array([3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01,
                  2.1793326075422950e-01]))
    return Tableau(gamma, 3, a, c, m, m_hat, alpha, 16)


def _ros3pw() -> Tableau:
    gamma = 7.8867513459481287e-01
    a, c, m, m_hat, alpha = transformed(
        gamma,
        np.array([[0.0, 0.0, 0.0],
                  [1.5773502691896257e+00, 0.0, 0.0],
                  [0.5, 0.0, 0.0]]),
        np.array([[gamma, 0.0, 0.0],
                  [-1.5773502691896257e+00, gamma, 0.0],
                  [-6.7075317547305480e-01, -1.7075317547305482e-01, gamma]]),
        np.array([1.0566243270259355e-01, 4.9038105676657971e-02, 8.4529946162074843e-01]),
        np.array([-1.7863279495408180e-01, 1.0 / 3.0, 8.4529946162074843e-01]))
    return Tableau(gamma, 2, a, c, m, m_hat, alpha, 4)  # k = 2: its estimate is O(h^2)


METHODS = {'ROS2': _ros2(), 'ROS34PW2': _ros34pw2(), 'ROS3PW': _ros3pw()}
"""ROS2 (Verwer et al. 1999), ROS34PW2 and ROS3PW (Rang & Angermann 2005), see the module."""
MAX_STAGES = max(method.m.size for method in METHODS.values())
STIFF_METHOD = 'ROS34PW2'
"""The L-stable third-order method: what a floor steps with (:func:`tableau`)."""


def stiff_limit(tab: Tableau, ratio: float = 1.0) -> float:
    """
    Return R(infinity) of a method: what a step does to a component far too stiff for it.

    R(z) = 1 + z b (I - z B)^-1 1 with B = alpha + Gamma (Hairer & Wanner 1996, Sec.
    IV.7) tends to 1 - b B^-1 1, in the transformed form 1 - m (I + a)^-1 1.  A step h
    on W factored at h_W (``ratio`` = h_W / h, :data:`KEEP_FACTOR`) is the step with the
    matrix ratio J: its stages solve (1/gamma - ratio z) U_i = z (1 + sum a_ij U_j) +
    sum c_ij U_j, and R tends to 1 - m (ratio I + a)^-1 1.
    """
    ones = np.ones(tab.m.size)
    return float(1.0 - tab.m @ np.linalg.solve(ratio * np.eye(tab.m.size) + tab.a, ones))


L_STABLE = tuple(name for name, tab in METHODS.items() if abs(stiff_limit(tab)) < 1e-12)
"""The methods whose stability function vanishes at infinity (what a floor needs)."""


def tableau(scheme: str, min_step: float) -> Tableau:
    """
    Return the tableau that steps ``scheme`` with the floor ``min_step`` (s, 0: none).

    With a floor the steps must damp what they cannot resolve (the module docstring,
    bounded cost): a scheme that is not L-stable (ROS3PW) then steps with
    :data:`STIFF_METHOD`.
    """
    if min_step > 0.0 and scheme not in L_STABLE:
        return METHODS[STIFF_METHOD]
    return METHODS[scheme]


# -------------------------------------------------------------------- kernels
@helper
def _copy(source: np.ndarray, target: np.ndarray) -> None:
    """Write ``target[:] = source`` (both (n,))."""
    for i in range(target.size):
        target[i] = source[i]


@helper
def _add_scaled(factor: float, x: np.ndarray, out: np.ndarray) -> None:
    """Add ``factor * x`` to ``out`` (both (n,))."""
    for i in range(out.size):
        out[i] += factor * x[i]


@kernel(inline='always', counted=False)
def step(t_bound: float, tab: Tableau, ctl: Controls, layout: LineLayout,
         blocks: MassBlocks, buoy: BuoyData, inputs: Inputs, work: Workspace,
         s: SolverState) -> int:
    """
    Take one accepted step, with the rejected tries before it, towards ``t_bound`` (s).

    Returns REACHED, TOO_SMALL_STEP or NOT_FINITE; on success ``s`` holds the new state,
    the previous one (for dense output) and the next step size.
    """
    sc = s.scalars
    t, y, f = sc[T], s.y, s.f
    n = y.size
    h = min(sc[H], ctl.max_step, t_bound - t)
    # below the floor only while the steps since it yielded grow back to it
    below_floor = sc[YIELDED] == 1 and h < ctl.min_step
    if ctl.min_step > 0.0 and h < ctl.min_step and t_bound - t > ctl.min_step \
            and not below_floor:
        h = ctl.min_step
    renew = sc[AGE] >= tab.jacobian_age or sc[HAVE_JACOBIAN] == 0     # the Jacobian
    exponent = -1.0 / tab.order
    rejected = False
    n_stages = tab.m.size
    factor_next = 1.0
    while True:
        if renew:   # at the present state; bounded cost: slack segments as taut
            jacobian.linearize(t, y, layout, blocks, buoy, inputs, s.structure,
                               ctl.min_step > 0.0, s.lin, work)
            sc[NJEV] += 1
            sc[AGE] = 0
            sc[HAVE_JACOBIAN] = 1
            sc[LU_H] = -1.0
            renew = False
        lu_h = sc[LU_H]
        if lu_h <= 0.0 or h > KEEP_FACTOR * lu_h or h * KEEP_FACTOR < lu_h or (
                h != lu_h and ctl.min_step > 0.0 and h <= ctl.min_step):
            jacobian.factor(s.lin, s.structure, tab.gamma * h, buoy.angles, s.fac)
            sc[LU_H] = h
            sc[NLU] += 1
        point, rhs, stages, y_new, error_vector = s.point, s.rhs, s.stages, s.y_new, s.error
        for i in range(n_stages):
            if i == 0:
                _copy(f, rhs)
            else:
                _copy(y, point)
                for j in range(i):
                    if tab.a[i, j] != 0.0:
                        _add_scaled(tab.a[i, j], stages[j], point)
                assembly.evaluate(t + tab.alpha[i] * h, point, layout, blocks, buoy, inputs,
                                  rhs, work)
                sc[NFEV] += 1
                for j in range(i):
                    if tab.c[i, j] != 0.0:
                        _add_scaled(tab.c[i, j] / h, stages[j], rhs)
            stage = stages[i]
            jacobian.solve(s.lin, s.structure, s.fac, buoy.angles, rhs, stage)
            c_w = tab.gamma * h     # W^-1 = c (I - c J~)^-1 with J~ = (h_W / h) J
            for k in range(n):
                stage[k] *= c_w
        _copy(y, y_new)
        error_vector[:] = 0.0
        for i in range(n_stages):
            _add_scaled(tab.m[i], stages[i], y_new)
            _add_scaled(tab.m[i] - tab.m_hat[i], stages[i], error_vector)
        total = 0.0
        finite = True
        for i in range(n):
            if not math.isfinite(y_new[i]):
                finite = False
                break
            scale = ctl.atol + max(abs(y[i]), abs(y_new[i])) * ctl.rtol
            total += (error_vector[i] / scale) ** 2
        error = math.sqrt(total / n) if finite else math.inf
        at_floor = ctl.min_step > 0.0 and h <= ctl.min_step
        limit = FLOOR_ERROR_LIMIT if at_floor else 1.0
        if finite and error > 1.0 and at_floor and sc[AGE] > 0:
            renew = True
            continue
        if finite and error <= limit:
            if error > 1.0:
                sc[FLOOR_STEPS] += 1
                sc[FLOOR_ERROR] = max(sc[FLOOR_ERROR], error)
            if below_floor:
                sc[SUB_FLOOR_STEPS] += 1
            # below the floor the controller aims at the limit, to grow back to the floor
            error = max(error / limit if below_floor else error, 1e-10)
            factor_next = min(MAX_FACTOR, SAFETY * error ** (PI_GAIN[0] * exponent)
                              * sc[ERROR_PREVIOUS] ** (-PI_GAIN[1] * exponent))
            # As in DOPRI5 (Hairer et al.): the previous error is floored, so that a
            # tiny one does not shrink the next step; no growth right after a rejection.
            factor_next = max(MIN_FACTOR, min(1.0, factor_next) if rejected else factor_next)
            sc[ERROR_PREVIOUS] = max(error, PREVIOUS_ERROR_FLOOR)
            sc[YIELDED] = 1.0 if below_floor else 0.0
            break
        sc[REJECTED] += 1
        if sc[AGE] > 0:
            # An old Jacobian may be what failed: renew it before shortening the step.
            renew = True
            continue
        if h <= max(MIN_STEP, 10.0 * abs(np.nextafter(t, np.inf) - t)):
            return TOO_SMALL_STEP if finite else NOT_FINITE
        h *= max(MIN_FACTOR, SAFETY * (error / limit) ** exponent) if finite else MIN_FACTOR
        if finite and not at_floor:
            h = max(h, ctl.min_step)    # down to the floor first (0 without one)
        below_floor = at_floor
        rejected = True
    _copy(y, s.y_old)
    _copy(f, s.f_old)
    sc[T_OLD] = t
    _copy(y_new, y)
    sc[T] = t + h
    assembly.evaluate(t + h, y, layout, blocks, buoy, inputs, f, work)
    sc[NFEV] += 1
    sc[AGE] += 1
    sc[STEPS] += 1
    sc[H] = h * factor_next
    return REACHED


@kernel(counted=False)
def advance(t_target: float, max_steps: int, tab: Tableau, ctl: Controls,
            layout: LineLayout, blocks: MassBlocks, buoy: BuoyData, inputs: Inputs,
            work: Workspace, s: SolverState, out: np.ndarray) -> int:
    """
    Step until the solver's time reaches ``t_target`` (s) or ``max_steps`` steps are taken.

    Returns REACHED, having written the state at ``t_target`` into ``out`` (the dense
    output of the last step, or its end), or STEP_LIMIT, TOO_SMALL_STEP, NOT_FINITE or
    BLOWN_UP (an entry of the state beyond DIVERGED).
    """
    taken = 0
    sc = s.scalars
    while sc[T] < t_target:
        if taken >= max_steps:
            return STEP_LIMIT
        status = step(np.inf, tab, ctl, layout, blocks, buoy, inputs, work, s)
        if status != REACHED:
            return status
        for i in range(s.y.size):
            if not abs(s.y[i]) < DIVERGED:
                return NOT_FINITE if not math.isfinite(s.y[i]) else BLOWN_UP
        taken += 1
    if sc[T] == t_target or sc[T] == sc[T_OLD]:
        _copy(s.y, out)
    else:
        hermite(t_target, sc[T_OLD], sc[T], s.y_old, s.f_old, s.y, s.f, out)
    return REACHED


@kernel
def hermite(t: float, t_old: float, t_new: float, y_old: np.ndarray, f_old: np.ndarray,
            y: np.ndarray, f: np.ndarray, out: np.ndarray) -> None:
    """Write the cubic Hermite interpolant of a step (t_old, t_new) at ``t`` (s) into ``out``."""
    h = t_new - t_old
    x = (t - t_old) / h
    h00 = 2.0 * x ** 3 - 3.0 * x ** 2 + 1.0
    h10 = x ** 3 - 2.0 * x ** 2 + x
    h01 = -2.0 * x ** 3 + 3.0 * x ** 2
    h11 = x ** 3 - x ** 2
    for i in range(out.size):
        out[i] = h00 * y_old[i] + h10 * h * f_old[i] + h01 * y[i] + h11 * h * f[i]


# --------------------------------------------------------------- Python side
def initial_step(y: np.ndarray, f: np.ndarray, rtol: float, atol: float,
                 max_step: float) -> float:
    """Return a first step (s) from the scales of ``y`` and ``f`` (Hairer et al.'s rule)."""
    scale = atol + np.abs(y) * rtol
    d0 = np.sqrt(np.mean((y / scale) ** 2))
    d1 = np.sqrt(np.mean((f / scale) ** 2))
    h = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h = max(h, 10.0 * MIN_STEP) if np.isfinite(h) else 10.0 * MIN_STEP
    return float(min(h, max_step))


def solver_state(model: MooringModel, t: float, y: np.ndarray, ctl: Controls,
                 structure: Optional[Structure] = None) -> SolverState:
    """
    Return a fresh :class:`SolverState` of ``model`` at (``t`` s, ``y``).

    ``structure``: the model's :func:`jacobian.structure`, if already computed.  Room for
    the stages of every method (:data:`MAX_STAGES`), so that a floor set or lifted during
    a run may change the tableau (:func:`tableau`).
    """
    n = model.size
    y = np.array(y, dtype=float)
    f = model.rhs(t, y)
    scalars = np.zeros(N_SCALARS)
    scalars[T], scalars[T_OLD] = t, t
    scalars[H] = initial_step(y, f, ctl.rtol, ctl.atol, ctl.max_step)
    scalars[ERROR_PREVIOUS] = 1.0
    scalars[NFEV] = 1
    scalars[LU_H] = -1.0
    return SolverState(scalars=scalars, y=y, f=f, y_old=y.copy(), f_old=f.copy(),
                       y_new=np.zeros(n), error=np.zeros(n), point=np.zeros(n),
                       rhs=np.zeros(n), stages=np.zeros((MAX_STAGES, n)),
                       lin=jacobian.empty_linearization(model),
                       fac=jacobian.empty_factorization(model),
                       structure=jacobian.structure(model) if structure is None
                       else structure)


def restart(model: MooringModel, s: SolverState, t: float, y: np.ndarray) -> None:
    """
    Restart ``s`` at (``t`` s, ``y``) after an input change, keeping what still holds.

    The state, its derivative under the new inputs and the dense output's start are
    those at (t, y); the step size that the controller proposed, the Jacobian and its
    factorization, and the counters stay.  A W-method keeps its order with any matrix
    in place of the Jacobian (ROS3PW its second: module docstring), so one linearized
    before the change costs no accuracy, and the step control rejects a step it would
    spoil; the first step is the one that the dynamics asked for, not Hairer's guess
    from scratch, which starts small and takes several steps to grow back (a restart
    per tick of an input stream cost 4x the steps and 12x the right-hand sides of a run
    without one, docs/benchmarks.md).  Where the equations themselves change (a line
    parts, the buoy is handed to its host), clear ``scalars[HAVE_JACOBIAN]`` too.
    """
    sc = s.scalars
    s.y[:] = y
    s.y_old[:] = y
    s.f[:] = model.rhs(t, y)
    s.f_old[:] = s.f
    sc[T] = sc[T_OLD] = t
    sc[NFEV] += 1


class Rosenbrock(OdeSolver):
    """
    The compiled Rosenbrock-W integrator of a :class:`MooringModel` as a scipy OdeSolver.

    ``fun`` must be ``model.rhs``; ``scheme`` is a key of :data:`METHODS`; ``rtol``,
    ``atol``, ``max_step`` and ``first_step`` as in scipy, ``min_step`` (s) the floor of
    the bounded-cost mode (0: none).  Counters ``nfev``, ``njev``, ``nlu``.
    """

    def __init__(self, fun, t0, y0, t_bound, model: MooringModel = None, scheme='ROS34PW2',
                 rtol=1e-3, atol=1e-6, max_step=np.inf, first_step=None, min_step=0.0,
                 vectorized=False, **extraneous):
        super().__init__(fun, t0, y0, t_bound, vectorized)
        self.model = model
        self.tableau = tableau(scheme, float(min_step))
        self.controls = Controls(float(rtol), float(atol), float(max_step), float(min_step))
        self.state = solver_state(model, t0, self.y, self.controls)
        if first_step is not None:
            self.state.scalars[H] = first_step
        self.y = self.state.y
        self.nfev, self.njev, self.nlu = 1, 0, 0

    def _step_impl(self):
        model, s = self.model, self.state
        status = step(self.t_bound, self.tableau, self.controls, model.layout,
                      model.mass_blocks, model.buoy, model.inputs, model.work, s)
        self.nfev, self.njev, self.nlu = (int(s.scalars[NFEV]), int(s.scalars[NJEV]),
                                          int(s.scalars[NLU]))
        if status != REACHED:
            return False, MESSAGES[status]
        self.t = float(s.scalars[T])
        self.y = s.y.copy()   # solve_ivp keeps each step's y (no t_eval): not a view
        return True, None

    def _dense_output_impl(self):
        s = self.state
        return _Hermite(float(s.scalars[T_OLD]), float(s.scalars[T]), s.y_old.copy(),
                        s.y.copy(), s.f_old.copy(), s.f.copy())


class _Hermite(DenseOutput):
    """Cubic Hermite interpolation on one step (for solve_ivp's t_eval)."""

    def __init__(self, t_old, t, y_old, y, f_old, f):
        super().__init__(t_old, t)
        self.y_old, self.y, self.f_old, self.f = y_old, y, f_old, f

    def _call_impl(self, t):
        times = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty((self.y.size, times.size))
        row = np.empty(self.y.size)
        for i, time in enumerate(times):
            hermite(time, self.t_old, self.t, self.y_old, self.f_old, self.y, self.f, row)
            out[:, i] = row
        return out[:, 0] if np.ndim(t) == 0 else out
