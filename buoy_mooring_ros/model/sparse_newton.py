"""
Newton's method on a sparse residual with kinks: the static solve's (:mod:`equilibrium`).

The Jacobian is a grouped forward difference on a known sparsity pattern (Curtis,
Powell & Reid 1974: :func:`column_groups`, :func:`jacobian`), each step a sparse LU
solve (:func:`scipy.sparse.linalg.splu`), so that a step costs O(unknowns) for the
banded pattern of lumped lines.  Two things make it hold up on moorings with slack
lines and heaps (docs/model.md, "Slack lines and heaps"):

* kinks: the residual is continuous but not smooth where a segment goes taut or slack
  and where a mass lands on the seabed, and the Jacobian sees one side of each only.  A
  caller gives the quantities that change sign there (``kinks``), and a step stops just
  past the first one it crosses (:func:`_to_first_kink`);
* damping: a step whose line search fails is tried again damped, (J - lambda d I) p =
  -f (:func:`_line_search`), towards a step along the forces.

scipy's root finders do neither, and its least squares (the static solve's fallback)
needs a dense Jacobian for exact steps, so this is written here; the Jacobian, the
factorization and the colouring's idea are scipy's and the literature's.
"""

import numpy as np
from scipy import sparse
from scipy.sparse import linalg as sparse_linalg

NEWTON_ITERATIONS = 150
"""Newton steps tried (from each start of the static solve, before its next start or least
squares).
The files of config/ and bench/cases/ converge in 1 to 18; nearly slack lines, whose line
searches halve every step, took 31 to 150 (bench/slack_starts.py: 1.5 and 2 kN,
docs/model.md)."""

NEWTON_TARGET = 1e-12
"""Newton stops when the largest residual, relative to the force scale, is below this."""

NEWTON_ACCEPTED = 1e-9
"""Newton's result is taken when its largest relative residual is below this, also when
a step can no longer reduce it (round-off of the residual near NEWTON_TARGET with many
masses); above it :func:`solve` returns None."""

REGULARIZATION = 1e-10
"""Added to the diagonal of Newton's Jacobian, relative to its largest diagonal entry:
the directions in which nothing holds a mass (slack segments on the seabed) get a step of
zero, since their residual is zero; the others change by a relative 1e-10."""

KINK_OVERSHOOT = 1e-2
"""How far past a kink a Newton step stops (:func:`_to_first_kink`), as a share of the
largest residual: the tension or the seabed's push there, so small an error that the step
still reduces the residual, and for a chain with the residual of a heap's start (45 N) a
strain of 2.6e-8, beyond the finite differences' (sqrt(eps) of the unknowns: 1.5e-8 on a
1.5 m segment 1.4 m up), so that they see one side only."""

DAMPING = (1e-8, 1.0)
"""The least and the largest damping of Newton's steps, relative to the Jacobian's largest
diagonal entry (:func:`_line_search`): none until a line search fails, then from the
least, ten times more at each failure, a tenth at each step taken without halving (whole,
or up to its first kink); the iteration gives up beyond the largest."""

LINE_SEARCH_HALVINGS = 10
"""Tries of a Newton step's line search, each half the one before (the last 1/512 of the
fraction it started from), after which it fails."""

KINK_SECANTS = 4
"""Secant corrections of the linearly interpolated crossing of a kink."""


def column_groups(pattern: sparse.spmatrix) -> list:
    """
    Return groups of columns of ``pattern`` no two of which share a nonzero row.

    Greedy colouring: one finite difference per group gives all its columns (Curtis,
    Powell & Reid 1974).
    """
    columns = sparse.csc_matrix(pattern)
    used_by_row = [set() for _ in range(columns.shape[0])]
    groups = []
    for column in range(columns.shape[1]):
        rows = columns.indices[columns.indptr[column]:columns.indptr[column + 1]]
        taken = set().union(*(used_by_row[r] for r in rows))
        group = next(g for g in range(len(groups) + 1) if g not in taken)
        if group == len(groups):
            groups.append([])
        groups[group].append(column)
        for r in rows:
            used_by_row[r].add(group)
    return [np.array(g) for g in groups]


def jacobian(fun, x: np.ndarray, f0: np.ndarray, pattern: sparse.csc_matrix,
             groups: list) -> sparse.csc_matrix:
    """Return the sparse forward-difference Jacobian of ``fun`` at ``x`` (f0 = fun(x))."""
    steps = np.sqrt(np.finfo(float).eps) * np.maximum(1.0, np.abs(x))
    data = np.empty(pattern.nnz)
    for group in groups:
        shifted = x.copy()
        shifted[group] += steps[group]
        change = fun(shifted) - f0
        for column in group:
            span = slice(pattern.indptr[column], pattern.indptr[column + 1])
            data[span] = change[pattern.indices[span]] / steps[column]
    return sparse.csc_matrix((data, pattern.indices, pattern.indptr), shape=pattern.shape)


def differences(pattern: sparse.spmatrix) -> tuple:
    """Return the pattern (CSC, sorted) and its :func:`column_groups`, for :func:`jacobian`."""
    columns = sparse.csc_matrix(pattern)
    columns.sort_indices()
    return columns, column_groups(columns)


def solve(fun, x0: np.ndarray, pattern_groups: tuple, kinks=None):
    """
    Return (x, evaluations) from Newton's method with a backtracking line search.

    The Jacobian is a grouped finite difference on the sparsity pattern
    (``pattern_groups``, from :func:`differences`) and each step a sparse LU solve, so a
    step costs O(number of masses); its diagonal is shifted by :data:`REGULARIZATION`
    (singular directions: slack segments on the seabed).  ``kinks(x)``, where given,
    returns the quantities at whose zeros the residual has a kink
    (:func:`equilibrium._kinks`); a step stops just past the first kink it crosses
    (:func:`_to_first_kink`), where the next Jacobian sees the other side.
    Iterates to :data:`NEWTON_TARGET`; when a step cannot reduce the residual (a singular
    Jacobian, e.g. slack lines, or round-off near the target), the point reached is
    returned if its residual is within :data:`NEWTON_ACCEPTED`, else None (the static
    solve then tries its next start, then least squares).
    """
    pattern, groups = pattern_groups
    x, f = x0.copy(), fun(x0)
    evaluations, damping = 1, 0.0

    def reached():
        return (x, evaluations) if np.abs(f).max(initial=0.0) < NEWTON_ACCEPTED else None

    for _ in range(NEWTON_ITERATIONS):
        if np.abs(f).max(initial=0.0) < NEWTON_TARGET:    # also no unknowns at all
            return x, evaluations
        jac = jacobian(fun, x, f, pattern, groups)
        evaluations += len(groups)
        while True:
            taken = _line_search(fun, x, f, jac, damping, kinks)
            if taken is None:
                return reached()
            trial, f_trial, halvings, spent = taken
            evaluations += spent
            if trial is not None:
                break
            damping = max(10.0 * damping, DAMPING[0])
            if damping > DAMPING[1] or reached() is not None:     # or round-off at the end
                return reached()
        x, f = trial, f_trial
        if halvings == 0:
            damping = 0.0 if damping <= DAMPING[0] else 0.1 * damping
    return reached()


def _line_search(fun, x: np.ndarray, f: np.ndarray, jac: sparse.csc_matrix, damping: float,
                 kinks) -> tuple:
    """
    Return (x, fun(x), halvings, evaluations) after one damped Newton step, or None.

    The step solves (J + (r - damping) d I) p = -f, d the largest diagonal entry of the
    Jacobian ``jac`` in magnitude, r :data:`REGULARIZATION`; the forces' Jacobian is
    negative definite at a stable rest state, so the damping stiffens every direction
    (towards a step along the forces, as a dynamic relaxation's).  From the fraction
    that ends just past the step's first kink (:func:`_to_first_kink`, with ``kinks``)
    it is halved until the residual's norm decreases (Armijo); x and fun(x) are None
    when it does not within :data:`LINE_SEARCH_HALVINGS`, and the result is None when
    the matrix is singular.
    """
    diagonal = max(float(np.abs(jac.diagonal()).max()), 1e-300)
    identity = sparse.identity(x.size, format='csc')
    try:
        step = sparse_linalg.splu(jac + (REGULARIZATION - damping) * diagonal * identity
                                  ).solve(-f)
    except RuntimeError:
        return None
    if not np.isfinite(step).all():     # singular in floating point (a lone neutral buoy)
        return None
    norm = np.linalg.norm(f)
    fraction = 1.0 if kinks is None else _to_first_kink(
        kinks, x, step, KINK_OVERSHOOT * np.abs(f).max())
    for halvings in range(LINE_SEARCH_HALVINGS):
        trial = x + fraction * step
        f_trial = fun(trial)
        if np.linalg.norm(f_trial) < (1.0 - 1e-4 * fraction) * norm:
            return trial, f_trial, halvings, halvings + 1
        fraction *= 0.5
    return None, None, LINE_SEARCH_HALVINGS, LINE_SEARCH_HALVINGS


def _to_first_kink(kinks, x: np.ndarray, step: np.ndarray, overshoot: float) -> float:
    """
    Return the fraction of the Newton ``step`` from ``x`` that ends just past its first kink.

    The Jacobian at ``x`` knows one side of each kink only: a slack segment has no
    stiffness in it, a mass above the seabed no seabed spring, so a step that takes a
    segment taut or a mass into the seabed (or the reverse) follows a linear model that
    no longer holds beyond (at a heap's touchdown, a slack segment stretched by a quarter
    of its length).  The step therefore stops where the first of the ``kinks(x)``
    changes sign, at :data:`KINK_OVERSHOOT` past it, so that the next Jacobian's
    finite differences see the side it went to; 1.0 when it crosses none.  The crossing
    is interpolated linearly between both ends of the step, then corrected by secants on
    that kink's own value.
    """
    before, after = kinks(x), kinks(x + step)
    crossed = np.flatnonzero((np.sign(before) * np.sign(after) < 0.0)
                             & (np.abs(after) > overshoot / KINK_OVERSHOOT))
    if crossed.size == 0:
        return 1.0
    target = np.sign(after[crossed]) * overshoot
    fractions = (before[crossed] - target) / (before[crossed] - after[crossed])
    first = int(np.argmin(fractions))
    kink, goal = crossed[first], target[first]
    previous, fraction = (0.0, before[kink]), float(fractions[first])
    for _ in range(KINK_SECANTS):
        value = kinks(x + fraction * step)[kink]
        if abs(value - goal) <= 0.1 * overshoot or value == previous[1]:
            break
        previous, fraction = (fraction, value), fraction + (goal - value) * (
            fraction - previous[0]) / (value - previous[1])
        fraction = min(max(fraction, 0.0), 1.0)
    return max(fraction, 1e-9)
