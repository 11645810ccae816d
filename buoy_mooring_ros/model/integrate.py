"""
Time integration of eq. (9.27): an offline run and a stepping interface for the node.

* :func:`simulate` integrates over an interval with :func:`scipy.integrate.solve_ivp`
  (the paper used MATLAB's ode45, i.e. the Dormand-Prince pair of ``RK45``).
* :class:`Stepper` advances the state from its present time to any later time.  With
  the Rosenbrock-W methods (the default) the whole step loop is compiled
  (:func:`rosenbrock.advance`) and Python is entered once per call; scipy's own solvers
  run step by step on the compiled right-hand side.  A requested time inside a step is
  reached by the step's dense output, never by extrapolation, so a published state is
  always one the integrator has reached.

Implicit scipy methods (``Radau``, ``BDF``, ``LSODA``) get the Jacobian's sparsity pattern
(:func:`jacobian_sparsity`): each lumped mass couples to its neighbours, and the buoy's
coordinates to everything, so finite-difference Jacobians cost a few dozen evaluations.
"""

import time
from typing import Optional, Sequence

import numpy as np
from scipy import integrate
from scipy import sparse

from buoy_mooring_ros.model import compiled
from buoy_mooring_ros.model import jacobian
from buoy_mooring_ros.model import rosenbrock
from buoy_mooring_ros.model.assembly import MooringModel

SOLVERS = {'RK45': integrate.RK45, 'RK23': integrate.RK23, 'DOP853': integrate.DOP853,
           'Radau': integrate.Radau, 'BDF': integrate.BDF, 'LSODA': integrate.LSODA,
           'ROS2': rosenbrock.Rosenbrock, 'ROS34PW2': rosenbrock.Rosenbrock,
           'ROS3PW': rosenbrock.Rosenbrock}


def jacobian_sparsity(model: MooringModel) -> sparse.csr_matrix:
    """
    Return the nonzero pattern (size, size) of d rhs / d y for ``model``.

    Nodes are the buoy (its orientation, OG . b, omega, v) and each lumped mass (its q and
    u).  A mass depends on itself, its neighbours on the line and the buoy; the buoy on
    itself and the first mass of each line.  Buoy-frame coordinates make every mass depend
    on the buoy's orientation, so the buoy columns are dense.
    """
    layout = model.layout
    n_mass = model.n_masses
    k = model.n_orientation
    # Column indices of each node's states.
    buoy_cols = np.concatenate([np.arange(k + 3), model.n_q + np.arange(6)])
    mass_cols = np.stack([k + 3 + 3 * np.arange(n_mass)[:, None] + np.arange(3),
                          model.n_q + 6 + 3 * np.arange(n_mass)[:, None] + np.arange(3)],
                         axis=1).reshape(n_mass, 6)
    rows, cols = [], []

    def couple(row_idx, col_idx):
        r, c = np.meshgrid(row_idx, col_idx, indexing='ij')
        rows.append(r.ravel())
        cols.append(c.ravel())

    everything = np.arange(model.size)
    couple(everything, buoy_cols)
    line = layout.mass_line
    for offset in (-1, 0, 1):
        j = np.arange(n_mass)
        neighbour = j + offset
        ok = (neighbour >= 0) & (neighbour < n_mass)
        ok[ok] &= line[j[ok]] == line[neighbour[ok]]
        couple_pairs = zip(mass_cols[j[ok]], mass_cols[neighbour[ok]])
        for r, c in couple_pairs:
            couple(r, c)
    for j in np.cumsum(layout.masses_per_line) - layout.masses_per_line:   # first masses
        couple(buoy_cols, mass_cols[j])
    data = np.ones(sum(r.size for r in rows))
    pattern = sparse.coo_matrix((data, (np.concatenate(rows), np.concatenate(cols))),
                                shape=(model.size, model.size)).tocsr()
    pattern.data[:] = 1.0
    return pattern


def resolve_method(model: MooringModel, method: Optional[str] = None) -> str:
    """
    Return the solver name for ``method`` (default: the model's ``integrator.method``).

    ``auto`` is ``ROS34PW2``: compiled, L-stable and third order, it takes steps at the
    time scale of accuracy on stiff and soft lines alike.
    """
    method = method or model.config.integrator.method
    return 'ROS34PW2' if method == 'auto' else method


def _options(model: MooringModel, method: str, rtol: float, atol: float,
             max_step: float, min_step: float) -> dict:
    options = {'rtol': rtol, 'atol': atol}
    if max_step > 0.0:
        options['max_step'] = max_step
    if method in ('Radau', 'BDF'):
        options['jac_sparsity'] = jacobian_sparsity(model)
    if method in rosenbrock.METHODS:
        options.update(model=model, scheme=method, min_step=min_step)
    return options


def simulate(model: MooringModel, t_end: float, y0: np.ndarray, t0: float = 0.0,
             t_eval: Optional[Sequence[float]] = None, method: Optional[str] = None,
             rtol: Optional[float] = None, atol: Optional[float] = None,
             max_step: Optional[float] = None, dense_output: bool = False):
    """
    Integrate from ``t0`` to ``t_end`` (s) with :func:`scipy.integrate.solve_ivp`.

    Method and tolerances default to the model's ``integrator.*`` parameters.  Returns
    solve_ivp's result (``t``, ``y`` of shape (size, len(t)), ``nfev``, ``status``; with
    ``dense_output``, ``sol``: the state at any time of the run).  Without ``t_eval`` the
    result holds the state at every step's end.
    """
    settings = model.config.integrator
    method = resolve_method(model, method)
    options = _options(model, method, rtol or settings.rtol, atol or settings.atol,
                       settings.max_step if max_step is None else max_step,
                       settings.min_step)
    return integrate.solve_ivp(model.rhs, (t0, t_end), y0, method=SOLVERS[method],
                               t_eval=t_eval, dense_output=dense_output, **options)


DIVERGED = rosenbrock.DIVERGED
"""A state entry beyond this (m, m/s, rad/s) means the integration has blown up."""

MAX_STEPS = 20_000
"""Most integrator steps in one :meth:`Stepper.advance_to` before it gives up."""

CHUNK_STEPS = 500
"""Most steps of one call of the compiled loop (between them the Stepper checks its limits)."""

CHUNK_WALL = 0.01
"""s: with a deadline, one call of the compiled loop is sized to take about this long.

The deadline is checked between calls only, so this is about how far past it a call can
run.  The compiled loop releases Python's global lock while it runs (``nogil``,
:mod:`~buoy_mooring_ros.model.compiled`): the node's other threads (services,
parameters, subscriptions) run beside it, not after it (under ``NUMBA_DISABLE_JIT=1``
the loop is Python and holds the lock)."""

FIRST_CHUNK = 20
"""Steps of the first call with a deadline, before the Stepper has measured a step."""
LOOP_TUPLES = 7
"""Named tuples of arrays that the compiled loop takes (:meth:`Stepper._loop`)."""


def _type_key(value) -> tuple:
    """
    Return what numba's type of ``value`` depends on: classes, dtypes, dimensions, layouts.

    For the loop's arguments (floats, ints, bools, arrays and named tuples of them) two
    values with equal keys have the same numba type, so a restart (new named tuples
    built alike) keeps the compiled entry point without typing a hundred arrays again.
    """
    if isinstance(value, np.ndarray):
        flags = value.flags
        return (value.dtype.str, value.ndim, flags.c_contiguous, flags.f_contiguous,
                flags.writeable, flags.aligned)
    if isinstance(value, tuple):
        return (type(value),) + tuple(_type_key(item) for item in value)
    return (type(value),)


class Stepper:
    """
    Advance a :class:`MooringModel` in time, shaped like scipy's ``OdeSolver``.

    Attributes: ``t`` (s) and ``y``, the last time requested and its state; ``status``
    (``'running'`` or ``'failed'``) and ``message``; counters ``n_steps``, ``nfev`` and
    ``njev`` since construction, ``floor_steps`` (steps accepted at ``min_step`` above
    the tolerance), ``sub_floor_steps`` (steps shorter than ``min_step``: the floor
    yielded to an error estimate above rosenbrock.FLOOR_ERROR_LIMIT x the tolerance),
    ``last_floor_error`` (the largest error estimate at the floor in the last
    :meth:`advance_to`, in units of the tolerance), ``last_steps`` (its steps),
    ``last_wall_time`` (s) and ``step_wall_time`` (s, the wall time of one step in
    the last call of the compiled loop, 0 before one).  ``min_step`` (s, default
    ``integrator.min_step``) > 0 bounds the cost of a simulated second (Rosenbrock-W
    methods only; see :mod:`rosenbrock`).
    """

    def __init__(self, model: MooringModel, y0: np.ndarray, t0: float = 0.0,
                 method: Optional[str] = None, rtol: Optional[float] = None,
                 atol: Optional[float] = None, max_step: Optional[float] = None,
                 min_step: Optional[float] = None) -> None:
        settings = model.config.integrator
        self.model = model
        self.method = resolve_method(model, method)
        self.compiled = self.method in rosenbrock.METHODS
        self.min_step = float(settings.min_step if min_step is None else min_step)
        self._options = _options(model, self.method, rtol or settings.rtol,
                                 atol or settings.atol,
                                 settings.max_step if max_step is None else max_step,
                                 self.min_step)
        self.n_steps = self.nfev = self.njev = self.floor_steps = self.sub_floor_steps = 0
        self.last_floor_error = 0.0
        self.last_steps = 0
        self.last_wall_time = 0.0
        self.step_wall_time = 0.0
        # what a restart keeps: the Jacobian's index structure (the model's layout and
        # buoy, fixed), and the compiled loop with the type keys of its arguments
        self._structure = jacobian.structure(model) if self.compiled else None
        self._entry_for, self._entry_key = None, None
        self._keys = (None,) * LOOP_TUPLES
        self.reset(y0, t0)

    def reset(self, y: Optional[np.ndarray] = None, t: Optional[float] = None) -> None:
        """
        Restart the solver from (``t``, ``y``), by default the present time and state.

        Call it after an input changes abruptly (a new external load, a jump of the
        state) so that no step straddles the change.  At the present time and state the
        compiled integrator goes on with its step size and Jacobian
        (:func:`rosenbrock.restart`; :meth:`renew_jacobian` where the equations
        changed); a jump, or a restart after a failure, starts afresh.
        """
        warm = y is None and t is None and self.compiled and self.status == 'running'
        self.t = self.t if t is None else float(t)
        self.y = (self.y if y is None else np.array(y, dtype=float))
        self.status = 'running'
        self.message = ''
        if warm:
            rosenbrock.restart(self.model, self._state, self.t, self.y)
        else:
            self._start_solver()
        self._restarted = warm

    def renew_jacobian(self) -> None:
        """Linearize afresh at the next step: the equations have changed (a line parted)."""
        if self.compiled:
            self._state.scalars[rosenbrock.HAVE_JACOBIAN] = 0.0

    def set_min_step(self, min_step: float) -> None:
        """
        Set the bounded-cost floor ``min_step`` (s, 0 for none) from the next step on.

        A method that is not L-stable (ROS3PW) steps with ROS34PW2 while a floor is set
        (:func:`rosenbrock.tableau`); the factorization of W, which depends on the
        method's gamma, is then made again.  Setting a floor where there was none, or
        lifting it, renews the Jacobian at the next step: with a floor it takes slack
        segments as taut (:func:`jacobian.linearize`), which the floor's stability needs.
        """
        floored = self.min_step > 0.0
        self.min_step = float(min_step)
        if self.compiled:
            if floored != (self.min_step > 0.0):
                self.renew_jacobian()
            self._controls = self._controls._replace(min_step=self.min_step)
            tableau = rosenbrock.tableau(self.method, self.min_step)
            if tableau is not self._tableau:
                self._tableau = tableau
                self._state.scalars[rosenbrock.LU_H] = -1.0

    def _start_solver(self) -> None:
        if self.compiled:
            options = self._options
            self._tableau = rosenbrock.tableau(self.method, self.min_step)
            self._controls = rosenbrock.Controls(
                float(options['rtol']), float(options['atol']),
                float(options.get('max_step', np.inf)), self.min_step)
            self._state = rosenbrock.solver_state(self.model, self.t, self.y, self._controls,
                                                  self._structure)
            self._counted = (0, 0, 0, 0)
            self._compile()
        else:
            self._solver = SOLVERS[self.method](self.model.rhs, self.t, self.y, np.inf,
                                                **self._options)
            self._counted = (0, 0)

    def _compile(self) -> None:
        """Make sure the compiled loop is compiled (or loaded from numba's cache)."""
        self._loop(self.t, 0, np.empty_like(self._state.y))

    def _loop(self, t: float, max_steps: int, out: np.ndarray) -> int:
        """
        Call the compiled loop :func:`rosenbrock.advance` up to ``t`` (s); return its status.

        Its compiled code is looked up once (:func:`compiled.entry_point`) and again only
        when the types of its arguments change.  Those are checked when one of the named
        tuples of arrays it takes is a new object (a new model input, a restart's
        SolverState), and only that tuple's type key is computed again (typing the
        hundred arrays of them all cost about a millisecond a restart); the Controls are
        floats only and keep their types when replaced.
        """
        model, s = self.model, self._state
        arrays = (self._tableau, model.layout, model.mass_blocks, model.buoy, model.inputs,
                  model.work, s)
        args = (float(t), max_steps, self._tableau, self._controls, model.layout,
                model.mass_blocks, model.buoy, model.inputs, model.work, s, out)
        if self._entry_for is None or any(a is not b for a, b in zip(arrays, self._entry_for)):
            previous = self._entry_for or (None,) * LOOP_TUPLES
            self._keys = tuple(key if a is b else _type_key(a)
                               for a, b, key in zip(arrays, previous, self._keys))
            key = self._keys + (_type_key(self._controls), _type_key(out))
            if key != self._entry_key:
                self._entry = compiled.entry_point(rosenbrock.advance, args)
                self._entry_key = key
            self._entry_for = arrays
        return self._entry(*args)

    def advance_to(self, t: float, deadline: Optional[float] = None) -> np.ndarray:
        """
        Integrate up to ``t`` (s, >= present time) and return the state there.

        With a ``deadline`` (s, :func:`time.monotonic`) the integration stops at the end of
        the first step after it (calls of the compiled loop are sized to about
        :data:`CHUNK_WALL`), and ``self.t`` is then the time reached, earlier than ``t``:
        the caller calls again to go on.  At least one step is taken per call.
        """
        if self.status != 'running':
            raise RuntimeError(f'integration failed: {self.message}')
        start = time.perf_counter()
        if self.compiled:
            steps, reached = self._advance_compiled(t, deadline)
        else:
            steps, reached = self._advance_scipy(t, deadline)
        self.n_steps += steps
        self.last_steps = steps
        self.t = float(reached)
        self.last_wall_time = time.perf_counter() - start
        return self.y

    def _chunk(self, deadline: Optional[float]) -> int:
        """Return the steps of the next call of the compiled loop (0: the deadline passed)."""
        if deadline is None:
            return CHUNK_STEPS
        remaining = deadline - time.monotonic()
        if remaining <= 0.0:
            return 0
        if self.step_wall_time <= 0.0:
            return FIRST_CHUNK
        return int(max(1.0, min(CHUNK_STEPS, min(remaining, CHUNK_WALL)
                                / self.step_wall_time)))

    def _advance_compiled(self, t: float, deadline: Optional[float]) -> tuple:
        s = self._state
        sc = s.scalars
        if self._restarted and 0.0 < t - self.t < sc[rosenbrock.H]:
            # After an input change the first step ends at the next stop at the latest: the
            # next input may come there (a stream, one per tick), and the rest of a longer
            # step would be thrown away by its restart.
            sc[rosenbrock.H] = t - self.t
        self._restarted = False
        steps_before = sc[rosenbrock.STEPS]
        sc[rosenbrock.FLOOR_ERROR] = 0.0
        y = np.empty_like(s.y)
        reached = float(t)
        while True:
            chunk = self._chunk(deadline)
            if chunk == 0 and sc[rosenbrock.STEPS] > steps_before:
                reached = float(sc[rosenbrock.T])   # cut at a step's end: its own state
                y[:] = s.y
                break
            chunk_start, chunk_steps = time.perf_counter(), sc[rosenbrock.STEPS]
            status = self._loop(t, max(chunk, 1), y)
            taken = sc[rosenbrock.STEPS] - chunk_steps
            if taken > 0:
                self.step_wall_time = (time.perf_counter() - chunk_start) / taken
            steps = int(sc[rosenbrock.STEPS] - steps_before)
            if status == rosenbrock.REACHED:
                break
            if status != rosenbrock.STEP_LIMIT:
                self._fail(rosenbrock.MESSAGES[status], float(sc[rosenbrock.T]))
            if steps > MAX_STEPS:
                self._fail(f'more than {MAX_STEPS} steps for {t - self.t:.6g} s',
                           float(sc[rosenbrock.T]))
        self.y = y
        counts = (int(sc[rosenbrock.NFEV]), int(sc[rosenbrock.NJEV]),
                  int(sc[rosenbrock.FLOOR_STEPS]), int(sc[rosenbrock.SUB_FLOOR_STEPS]))
        self.nfev += counts[0] - self._counted[0]
        self.njev += counts[1] - self._counted[1]
        self.floor_steps += counts[2] - self._counted[2]
        self.sub_floor_steps += counts[3] - self._counted[3]
        self.last_floor_error = float(sc[rosenbrock.FLOOR_ERROR])
        self._counted = counts
        return int(sc[rosenbrock.STEPS] - steps_before), reached

    def _advance_scipy(self, t: float, deadline: Optional[float]) -> tuple:
        solver = self._solver
        steps = 0
        reached = float(t)
        while solver.t < t:
            if steps and deadline is not None and time.monotonic() > deadline:
                reached = float(solver.t)
                break
            message = solver.step()
            steps += 1
            if solver.status == 'failed':
                self._fail(message or 'step failed', solver.t)
            self._check(solver.y, solver.t)
            if steps > MAX_STEPS:
                self._fail(f'more than {MAX_STEPS} steps for {t - self.t:.6g} s', solver.t)
        if solver.t == reached:
            self.y = solver.y.copy()
        elif steps > 0 or t != self.t:
            self.y = solver.dense_output()(reached)
        nfev, njev = solver.nfev, getattr(solver, 'njev', 0)
        self.nfev += nfev - self._counted[0]
        self.njev += njev - self._counted[1]
        self._counted = (nfev, njev)
        return steps, reached

    def _check(self, y: np.ndarray, t: float) -> None:
        """Fail when the state is not finite or has blown up."""
        if not np.all(np.abs(y) < DIVERGED):
            self._fail('state is not finite' if not np.all(np.isfinite(y))
                       else f'state diverged (an entry beyond {DIVERGED:g})', t)

    def _fail(self, message: str, t: float) -> None:
        """Mark the stepper failed and raise RuntimeError with ``message``."""
        self.status = 'failed'
        self.message = message
        raise RuntimeError(f'integration failed at t = {t:.6g} s: {message}')
