"""
Linearly implicit Rosenbrock-W integrators with step control: ROS2 and ROS34PW2.

The axial springs of the lines make the equations stiff: explicit Runge-Kutta steps are
limited to a few milliseconds by stability, while the motion that matters moves at the
wave period.  A Rosenbrock-W method takes steps at the time scale of accuracy with one
LU factorization per step (dense up to DENSE_SIZE unknowns, sparse or banded above).
In the transformed form of Hairer & Wanner (1996, Sec. IV.7, eqs. (7.25)-(7.26)), with
W = I/(gamma h) - J::

    W u_i = f(t + alpha_i h, y + sum_j a_ij u_j) + sum_j (c_ij / h) u_j,   i = 1..s
    y_new = y + sum_i m_i u_i,        error estimate  sum_i (m_i - mhat_i) u_i

* ROS2 (Verwer, Spee, Blom & Hundsdorfer 1999, SIAM J. Sci. Comput. 20): two stages,
  second order, L-stable, gamma = 1 + 1/sqrt(2); embedded first order.
* ROS34PW2 (Rang & Angermann 2005, BIT 45): four stages, third order, L-stable,
  gamma = 0.4358665215; embedded second order.

Both are W-methods: their order holds for ANY matrix J, so the approximate Jacobian of
:mod:`jacobian` (stiff axial terms and kinematics only) costs no accuracy, and neither
does keeping a Jacobian for a few steps: it is renewed every JACOBIAN_AGE steps and
whenever a step fails with an old one, and the factorization of W is kept as long as
the step size is (a step that could grow by less than KEEP_STEP is kept).  After an
accepted step the next one is chosen by the PI controller of Gustafsson (1991), as in
Hairer, Norsett & Wanner (1993, Sec. II.4): ``h err^(-0.7/k) err_previous^(0.4/k)`` with
k the order of the error estimate, which rejects fewer steps than scipy's
``err^(-1/k)`` where the error oscillates (measured on §11 over 20 s at rtol 1e-3: RMS
tension error 1.6 N against 10.8 N for the same work); a rejected step shrinks by
``err^(-1/k)``.  ``f(t + h, y_new)`` is evaluated once per accepted step:
it starts the next step and gives a cubic Hermite dense output.

The classes are :class:`scipy.integrate.OdeSolver` s, so they work with
``solve_ivp(..., method=ROS2)`` and with :class:`buoy_mooring_ros.model.integrate.Stepper`.
"""

import numpy as np
from scipy import linalg
from scipy.integrate import DenseOutput
from scipy.integrate import OdeSolver
from scipy.sparse import identity
from scipy.sparse.linalg import splu

SAFETY = 0.9            # scipy's safety factor on the optimal step
PI_GAIN = (0.7, 0.4)    # exponents (x 1/k) of the present and the previous error
PREVIOUS_ERROR_FLOOR = 1e-4     # the previous error in the PI controller is at least this
MIN_FACTOR = 0.2        # smallest step reduction after a rejected step
MAX_FACTOR = 5.0        # largest step increase after an accepted step
MIN_STEP = 1e-10        # s: a step rejected below this fails (a blown-up state crawls)
JACOBIAN_AGE = 4        # steps a Jacobian is kept (a W-method allows an old one)
DENSE_SIZE = 160        # unknowns up to which W is factored dense (see _factor)
KEEP_STEP = 1.3         # the step is kept while the controller asks for 1x to 1.3x it


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x * x)))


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


class RosenbrockW(OdeSolver):
    """
    Rosenbrock-W method for stiff problems with a sparse approximate Jacobian.

    Subclasses set GAMMA, ORDER (of the embedded error estimate's leading term) and the
    transformed tableau A, C, M, M_HAT, ALPHA (see the module docstring).

    Parameters are those of scipy's OdeSolver plus ``jac``: a callable ``jac(t, y)``
    returning a sparse (n, n) matrix, or an object whose ``factor(c)`` returns a
    factorization of ``I - c J`` with ``solve(b)`` (for a matrix: LAPACK's dense LU up
    to DENSE_SIZE unknowns, scipy's splu above);
    ``rtol``, ``atol``, ``max_step`` and ``first_step`` as in scipy.  Counters: ``nfev``,
    ``njev``, ``nlu``.
    """

    def __init__(self, fun, t0, y0, t_bound, jac, rtol=1e-3, atol=1e-6,
                 max_step=np.inf, first_step=None, vectorized=False, **extraneous):
        super().__init__(fun, t0, y0, t_bound, vectorized)
        self.jac_function = jac
        self.rtol, self.atol = rtol, atol
        self.max_step = max_step
        self.f = self.fun(self.t, self.y)
        self.h = first_step if first_step is not None else self._initial_step()
        self.njev = 0
        self.nlu = 0
        self._eye = identity(self.n, format='csc')
        self._previous = None
        self._jac, self._lu, self._lu_h = None, None, None
        self._age = JACOBIAN_AGE
        self._error_previous = 1.0

    def _initial_step(self) -> float:
        scale = self.atol + np.abs(self.y) * self.rtol
        d0, d1 = _rms(self.y / scale), _rms(self.f / scale)
        h = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        h = max(h, 10.0 * MIN_STEP) if np.isfinite(h) else 10.0 * MIN_STEP
        return float(min(h, self.max_step, abs(self.t_bound - self.t)))

    def _stages(self, t: float, y: np.ndarray, f: np.ndarray, h: float) -> tuple:
        """Return (y_new, error vector) of one step of size ``h`` from (t, y)."""
        c_gamma = self.GAMMA * h
        stages = []
        for i in range(len(self.M)):
            if i == 0:
                rhs = f
            else:
                point = y + sum(self.A[i, j] * stages[j] for j in range(i))
                rhs = self.fun(t + self.ALPHA[i] * h, point) + sum(
                    (self.C[i, j] / h) * stages[j] for j in range(i))
            stages.append(c_gamma * self._lu.solve(rhs))    # W^-1 = c (I - c J)^-1
        y_new = y + sum(m * u for m, u in zip(self.M, stages))
        error = sum((m - m_hat) * u for m, m_hat, u in zip(self.M, self.M_HAT, stages))
        return y_new, error

    def _step_impl(self):
        t, y, f = self.t, self.y, self.f
        h = min(self.h, self.max_step, self.t_bound - t)
        if self._age >= JACOBIAN_AGE:
            self._update_jacobian(t, y)
        exponent = -1.0 / self.ORDER
        rejected = False
        while True:
            if self._lu is None or h != self._lu_h:
                self._lu = self._factor(self.GAMMA * h)
                self._lu_h = h
                self.nlu += 1
            y_new, error_vector = self._stages(t, y, f, h)
            scale = self.atol + np.maximum(np.abs(y), np.abs(y_new)) * self.rtol
            error = _rms(error_vector / scale)
            finite = np.all(np.isfinite(y_new))
            if finite and error <= 1.0:
                error = max(error, 1e-10)
                factor = min(MAX_FACTOR, SAFETY * error ** (PI_GAIN[0] * exponent)
                             * self._error_previous ** (-PI_GAIN[1] * exponent))
                # As in DOPRI5 (Hairer et al.): the previous error is floored, so that a
                # tiny one does not shrink the next step; no growth right after a rejection.
                factor = max(MIN_FACTOR, min(1.0, factor) if rejected else factor)
                self._error_previous = max(error, PREVIOUS_ERROR_FLOOR)
                break
            if self._age > 0:
                # An old Jacobian may be what failed: renew it before shortening the step.
                self._update_jacobian(t, y)
                continue
            if h <= max(MIN_STEP, 10.0 * np.abs(np.nextafter(t, np.inf) - t)):
                return False, self.TOO_SMALL_STEP
            h *= max(MIN_FACTOR, SAFETY * error ** exponent) if finite else MIN_FACTOR
            rejected = True
        f_new = self.fun(t + h, y_new)
        self._previous = (t, y, f)
        self.t, self.y, self.f = t + h, y_new, f_new
        self._age += 1
        # Keep the step (and with it the factorization) unless it should change by more
        # than the hysteresis band.
        self.h = h if 1.0 <= factor <= KEEP_STEP else h * factor
        return True, None

    def _factor(self, c: float):
        """
        Return a factorization of ``I - c J`` with a ``solve(b)`` method.

        A dense LU beats SuperLU's overhead on small systems (measured on §10.3's system
        with 10 to 30 masses: 43 against 128 us at 73 unknowns, 275 against 305 us at 163,
        equal at 193; W built included); the Jacobian is then held dense.
        """
        if hasattr(self._jac, 'factor'):
            return self._jac.factor(c)
        if isinstance(self._jac, np.ndarray):
            return DenseLU(np.eye(self.n) - c * self._jac)
        return splu((self._eye - c * self._jac).tocsc())

    def _update_jacobian(self, t: float, y: np.ndarray) -> None:
        self._jac = self.jac_function(t, y)
        if self.n <= DENSE_SIZE and hasattr(self._jac, 'toarray'):
            self._jac = self._jac.toarray()
        self.njev += 1
        self._age = 0
        self._lu = None

    def _dense_output_impl(self):
        t_old, y_old, f_old = self._previous
        return HermiteOutput(t_old, self.t, y_old, self.y, f_old, self.f)


class ROS2(RosenbrockW):
    """ROS2 of Verwer et al. (1999): 2 stages, order 2, L-stable (see the module)."""

    GAMMA = 1.0 + 1.0 / np.sqrt(2.0)
    ORDER = 2
    A = np.array([[0.0, 0.0], [1.0 / GAMMA, 0.0]])
    C = np.array([[0.0, 0.0], [-2.0 / GAMMA, 0.0]])
    M = np.array([1.5 / GAMMA, 0.5 / GAMMA])
    M_HAT = np.array([1.0 / GAMMA, 0.0])
    ALPHA = np.array([0.0, 1.0])


class ROS34PW2(RosenbrockW):
    """ROS34PW2 of Rang & Angermann (2005): 4 stages, order 3, L-stable (see the module)."""

    GAMMA = 4.3586652150845900e-01
    ORDER = 3
    A, C, M, M_HAT, ALPHA = transformed(
        GAMMA,
        np.array([[0.0, 0.0, 0.0, 0.0],
                  [8.7173304301691801e-01, 0.0, 0.0, 0.0],
                  [8.4457060015369423e-01, -1.1299064236484185e-01, 0.0, 0.0],
                  [0.0, 0.0, 1.0, 0.0]]),
        np.array([[GAMMA, 0.0, 0.0, 0.0],
                  [-8.7173304301691801e-01, GAMMA, 0.0, 0.0],
                  [-9.0338057013044082e-01, 5.4180672388095326e-02, GAMMA, 0.0],
                  [2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01,
                   GAMMA]]),
        np.array([2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00,
                  4.3586652150845900e-01]),
        np.array([3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01,
                  2.1793326075422950e-01]))


class DenseLU:
    """LU factorization of a dense matrix (LAPACK getrf) with ``solve(b)`` like splu's."""

    def __init__(self, matrix: np.ndarray) -> None:
        self._factors = linalg.lu_factor(matrix, check_finite=False)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """Return x with A x = b."""
        return linalg.lu_solve(self._factors, b, check_finite=False)


class HermiteOutput(DenseOutput):
    """Cubic Hermite interpolation on one step from the end values and slopes."""

    def __init__(self, t_old, t, y_old, y, f_old, f):
        super().__init__(t_old, t)
        self.h = t - t_old
        self.y_old, self.y, self.f_old, self.f = y_old, y, f_old, f

    def _call_impl(self, t):
        s = (np.asarray(t) - self.t_old) / self.h
        h00 = 2 * s**3 - 3 * s**2 + 1
        h10 = s**3 - 2 * s**2 + s
        h01 = -2 * s**3 + 3 * s**2
        h11 = s**3 - s**2
        if np.ndim(s) == 0:
            return (h00 * self.y_old + h10 * self.h * self.f_old + h01 * self.y
                    + h11 * self.h * self.f)
        return (np.outer(self.y_old, h00) + np.outer(self.f_old, h10 * self.h)
                + np.outer(self.y, h01) + np.outer(self.f, h11 * self.h))
