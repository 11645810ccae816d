"""
Static equilibrium of the buoy and its lines under steady loads (no waves).

At rest every generalized speed is zero and (9.24) reduces to ``F^S = 0``: the line loads
on each lumped mass (tension (6.4), gravity, buoyancy and seabed (5.3), current drag
(7.16), the point bodies' weight and drag) vanish, and so do the total force and moment
on the buoy (tension at P_0 (6.2), (5.1), current drag (7.12), external wrench (8.45)).
The solve is done in world coordinates (G, a rotation vector of B relative to a
reference orientation, and the mass positions), where the Jacobian is sparse: each mass
touches its neighbours and the buoy touches the first mass of each line.

The start: each line's elastic catenary with seabed contact (:mod:`seabed_catenary`: its
sections, clump weights and floats, the length on the seabed, a heap), first as six
unknowns of the buoy alone (:func:`catenary_pose`, solved by
:func:`scipy.optimize.least_squares`), then the masses on those catenaries
(:func:`catenary_guess`, :mod:`lumped_catenary`; a heap's hanging part plumb,
:func:`_plumb`).  From there Newton's method (:func:`sparse_newton.solve`: a grouped
finite-difference Jacobian on the sparsity pattern, each step a sparse LU solve,
:func:`scipy.sparse.linalg.splu`) solves the buoy and the lumped masses together.  The
residual has kinks where a segment goes taut or slack and where a mass lands on the
seabed (:func:`_kinks`); a step stops just past the first one it crosses, and a step
whose line search fails is damped (:mod:`sparse_newton`).  Where Newton's method
stalls all the same, it starts again from the buoy's pose on the lumped lines'
catenaries (``catenary_pose(lumped=True)``), on which the masses of the start rest;
then :func:`scipy.optimize.least_squares` takes over (trust-region reflective: exact
steps on the dense Jacobian up to :data:`DENSE_LIMIT` unknowns, from the same grouped
differences as Newton's, LSMR on the sparse one beyond).  Last, where the current is why
(the same solve converges without it, :func:`_current_blamed`), the dynamics from that
rest with the current ramped in (:mod:`relaxation`), until a state reached is at rest or
Newton's method converges from it (:func:`_rest_from`).  docs/model.md, "Static solve
with touchdown" and "A slack chain in a current", has the cases each of these is for.
Slack segments on the seabed (a heap, or the far end of a line held by friction) carry
nothing and hold their masses nowhere: their directions are singular, and the Newton
steps are regularised there (they stay where the start put them, which is an
equilibrium).

A prescribed buoy (a vessel, ``buoy.motion: prescribed``) is held where it is: only the
lines are solved (``hold_buoy``), and the mooring wrench is what the host then feels.

Friction: the dynamics' seabed friction vanishes at rest (:mod:`seabed`), so by default
the lines rest without it.  With ``seabed.friction.in_equilibrium`` the static solve holds
them by the axial friction at its limit instead, as the quasi-static catenary of MAP++ and
MoorPy does (:func:`seabed.add_static_friction`), and the catenary start takes the same
friction.
"""

from dataclasses import dataclass
import itertools
from typing import Optional

import numpy as np
from scipy import optimize
from scipy import sparse

from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import hydrostatics
from buoy_mooring_ros.model import lumped_catenary
from buoy_mooring_ros.model import relaxation
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model import seabed
from buoy_mooring_ros.model import seabed_catenary
from buoy_mooring_ros.model import sparse_newton
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model.assembly import MooringModel

TOLERANCE = 1e-12
"""Relative tolerance on the unknowns and the residual handed to least_squares."""

DENSE_LIMIT = 1500
"""Up to this many unknowns the trust-region steps are exact (dense Jacobian); beyond,
iterative (LSMR) on the sparse Jacobian, which converges more slowly."""

MAX_EVALUATIONS = 2000
"""Residual evaluations after which the solve is given up."""

GROUNDED = 1e-6
"""An end point within this share of the depth of the seabed is an anchor on it."""

HANG_STRETCH = 1e-6
"""Strain of the segments of a parted piece hanging straight down in the start of the solve:
taut, so that Newton's first step sees their stiffness (the weight below then stretches
them to their own strain, of the same order for mooring lines at rest)."""

HEAP_SLACK = 0.9
"""A heap is laid out in a zigzag whose segments are this share of their length: slack,
so that they carry nothing, as the heap's catenary says."""


class EquilibriumError(RuntimeError):
    """The static solve did not converge; the message names the worst line."""


@dataclass(frozen=True)
class Equilibrium:
    """Result of :func:`solve`: the state at rest and the solver's report."""

    state: np.ndarray           # model state with all speeds zero
    residual: float             # largest force residual, N
    iterations: int             # residual evaluations
    relaxed: float = 0.0        # s of dynamics before it (:mod:`relaxation`), 0: none


@dataclass(frozen=True)
class _Unknowns:
    """
    How the unknowns x map to the system: [G (3), rotation vector (3), masses (3M)].

    ``hold``: the buoy stays at ``position`` with orientation ``reference`` and x holds
    the masses only; ``turns`` False: no load can turn the buoy, so no rotation vector
    (and no moment rows).
    """

    reference: np.ndarray       # (3, 3) C of the rotation vector 0
    position: np.ndarray        # (3,) G of a held buoy, m
    hold: bool
    turns: bool

    @property
    def buoy(self) -> int:
        """Return the number of the buoy's unknowns (and rows)."""
        return 0 if self.hold else 6 if self.turns else 3

    def unpack(self, x: np.ndarray) -> tuple:
        """Return G (3,), C (3, 3) and the mass positions (M, 3) of the unknowns ``x``."""
        if self.hold:
            return self.position, self.reference, x.reshape(-1, 3)
        if not self.turns:
            return x[:3], self.reference, x[3:].reshape(-1, 3)
        return (x[:3], rotation.rotation_vector_matrix(x[3:6]) @ self.reference,
                x[6:].reshape(-1, 3))


UP = np.array([0.0, 0.0, 1.0])
"""N_3, the world's vertical."""


def _wet(model: MooringModel, c: np.ndarray, g_pos: np.ndarray) -> np.ndarray:
    """Return the wetted part in still water of the buoy at G ``g_pos`` (3,) m, pose ``c``."""
    buoy, wet = model.buoy, np.zeros(hydrostatics.WET_SIZE)
    c = np.ascontiguousarray(c)
    hydrostatics.submerged(buoy.shape, buoy.radius, buoy.half_height, buoy.shape_offset, c,
                           c.T @ g_pos, buoy.still_level, wet)
    return wet


def _buoy_loads(model: MooringModel, g_pos: np.ndarray, c: np.ndarray, t: float) -> tuple:
    """
    Return the buoy's own force and torque at rest (3,) each, world frame, N and N m.

    G at ``g_pos`` (3,) m, world, in still water (the buoy's wetted part below the still
    water level, :func:`assembly.buoy_loads`).
    """
    current = model.fluid.current_at(t)     # the present current, set at run time too
    scratch = np.zeros(6 + assembly.LOAD_SCRATCH)
    force, torque = scratch[:3], scratch[3:6]
    c = np.ascontiguousarray(c)             # one compiled signature of buoy_loads
    wet = _wet(model, c, g_pos)
    assembly.buoy_loads(model.buoy, model.inputs, c, -current @ c, np.zeros(3), np.zeros(3),
                        wet, force, torque, scratch[6:])
    return c @ force, c @ torque


def _static_friction(model: MooringModel) -> float:
    """Return the axial coefficient with which the static solve holds the lines, or 0."""
    settings = model.config.seabed_friction
    return settings.axial if settings.in_equilibrium else 0.0


def _points(model: MooringModel, layout, x: np.ndarray, unknowns: _Unknowns, t: float,
            points: np.ndarray) -> np.ndarray:
    """
    Write the line points (P, 3) m of the unknowns ``x`` at ``t`` (s) into ``points``.

    ``layout``: the model's at ``t`` (``model.layout_at(t)``, which the caller holds).
    """
    g_pos, c, masses = unknowns.unpack(x)
    points[layout.attachment_index] = g_pos + layout.attachment @ c.T
    points[layout.mass_index] = masses
    points[layout.end_index] = model.end_points(t)[0]
    return points


def _kinks(model: MooringModel, x: np.ndarray, unknowns: _Unknowns, t: float,
           scale: float) -> np.ndarray:
    """
    Return where the residual at ``x`` is not smooth, as forces over ``scale`` (N).

    Each changes sign at a kink of the residual: a segment goes taut or slack at zero
    strain, its elastic tension (6.1) k (chord - l); a mass lands on the seabed or leaves
    it at zero height, the seabed spring's push (5.3) at that height, k_E z.
    """
    layout = model.layout_at(t)
    points = _points(model, layout, x, unknowns, t, np.empty((layout.n_points, 3)))
    segment = layout.is_segment
    chords = np.linalg.norm(np.diff(points, axis=0)[segment], axis=1)
    tension = layout.stiffness[segment] * (chords - layout.length[segment])
    push = model.buoy.seabed_stiffness * (points[layout.mass_index] @ UP)
    return np.concatenate([tension, push]) / scale


def _residual(model: MooringModel, x: np.ndarray, unknowns: _Unknowns,
              t: float) -> np.ndarray:
    """
    Return the force (3,) and moment (3,) on the buoy, then the net forces (3M,) on the masses.

    In the order of the unknowns (:class:`_Unknowns`: the buoy, then the masses), so that
    each unknown's own equation is on the Jacobian's diagonal, where Newton's
    regularization goes (:data:`sparse_newton.REGULARIZATION`).

    The line loads of :func:`assembly.line_loads` at rest in the world frame (current
    drag, no fluid acceleration), the static friction where it is asked for, and the
    buoy's own loads (N, N m).  The buoy's rows are left out for a held buoy, its moment
    where nothing turns it (``unknowns``).
    """
    layout, work = model.layout_at(t), model.work     # at the winches' present lengths
    g_pos, c, _ = unknowns.unpack(x)
    points = _points(model, layout, x, unknowns, t, work.points)
    arms = layout.attachment @ c.T
    work.velocities[:] = 0.0
    current = model.fluid.current_at(t)
    work.fluid_velocity[:] = current
    work.fluid_accel[:] = 0.0
    work.body_fluid[:, :3] = current
    work.body_fluid[:, 3:] = 0.0
    buoy = model.buoy
    assembly.line_loads(layout, points, work.velocities, UP, arms, buoy.density,
                        buoy.seabed_stiffness, buoy.seabed_friction, buoy.seabed_damping,
                        work)
    seabed.add_static_friction(layout.mass_index, points, work.tension, UP,
                               buoy.seabed_stiffness, _static_friction(model), work.forces)
    lines = work.forces[layout.mass_index].ravel()
    if unknowns.hold:
        return lines.copy()
    force, moment = _buoy_loads(model, g_pos, c, t)
    return np.concatenate([work.wrench[:3] + force,
                           work.wrench[3:] + moment if unknowns.turns else [], lines])


def afloat(model: MooringModel, state: np.ndarray) -> dict:
    """
    Return the buoy's wetted part in still water at ``state`` (:mod:`hydrostatics`).

    ``submerged_fraction`` f, ``displaced_volume`` f V_0 (m^3), ``centre_of_buoyancy``
    (3,) world (m) and ``draft``, the depth (m) of the shape's lowest point below the
    still water level (0: out of the water; a fully submerged buoy's is deeper than its
    height).
    """
    buoy, c, og = model.buoy, model.rotation_matrix(state), model.split(state)[1]
    wet = _wet(model, c, c @ og)
    up = c[2]                       # N_3 in B
    lowest = float(up @ (og + buoy.shape_offset)) - hydrostatics.half_extent(
        buoy.shape, buoy.radius, buoy.half_height, abs(float(up[2])))
    return {'submerged_fraction': float(wet[0]),
            'displaced_volume': float(wet[0] * model.config.buoy.volume),
            'centre_of_buoyancy': (c @ (og + wet[1:4])).tolist(),
            'draft': max(buoy.still_level - lowest, 0.0)}


def mooring_wrench(model: MooringModel, state: np.ndarray, t: float = 0.0) -> tuple:
    """
    Return the lines' force (3,) N and moment about G (3,) N m on the buoy at rest.

    World frame, with the loads of the static solve (:func:`_residual`): the lines in
    ``state`` at rest in the present current at ``t`` (s), without waves and without the
    buoy's speed.  This is the wrench that a static state stands for; a snapshot of the
    same state (:func:`outputs.snapshot`) adds the present waves' drag and any speed of a
    moving (prescribed) buoy.
    """
    c, position, masses = _world(model, state, t)
    _residual(model, masses.ravel(), _Unknowns(c, position, True, False), t)   # held
    return model.work.wrench[:3].copy(), model.work.wrench[3:].copy()


def _world(model: MooringModel, state: np.ndarray, t: float) -> tuple:
    """Return C (3, 3), G (3,) m and the masses (M, 3) m of ``state``, world frame."""
    c = model.rotation_matrix(state)
    _, position_b, relative, _, _ = model.split(state)
    position = c @ position_b
    layout = model.layout_at(t)
    attachment = position + layout.attachment @ c.T
    return c, position, attachment[layout.mass_line] + relative @ c.T


def _sparsity(model: MooringModel, unknowns: _Unknowns) -> sparse.csr_matrix:
    """Return the Jacobian pattern of :func:`_residual` (rows and columns: buoy, masses)."""
    layout = model.layout
    n = model.n_masses
    b = unknowns.buoy
    pattern = sparse.lil_matrix((b + 3 * n, b + 3 * n))
    line = layout.mass_line
    for j in range(n):
        rows = slice(b + 3 * j, b + 3 * j + 3)
        for k in (j - 1, j, j + 1):
            if 0 <= k < n and line[k] == line[j]:
                pattern[rows, b + 3 * k:b + 3 + 3 * k] = 1.0
    if b:
        first = np.cumsum(layout.masses_per_line) - layout.masses_per_line
        for j in first:
            pattern[b + 3 * j:b + 3 * j + 3, :b] = 1.0
            pattern[:b, b + 3 * j:b + 3 + 3 * j] = 1.0
        pattern[:b, :b] = 1.0
    return pattern.tocsr()


def catenary_line(model: MooringModel, line: int, t: float = 0.0) -> seabed_catenary.Line:
    """
    Return ``line`` of ``model`` at ``t`` (s) as a :class:`seabed_catenary.Line`.

    From the end point up: its segments merged into pieces of one weight per length and
    stiffness (the sections), the point bodies' net weights at their joints, at the
    winch's present length (uniform scaling keeps w and EA), with the static friction.
    """
    config, water = model.config.lines[line], model.config.water
    scale = float(model.line_lengths(t)[line]) / float(config.segment_length.sum())
    area = np.pi / 4.0 * config.diameter**2
    weight = (config.mass_per_length - water.density * area) * water.gravity
    stiffness = config.youngs_modulus * area
    bodies = np.zeros(config.masses + 2)
    for body in config.bodies:
        bodies[body.node] += body.net_weight(water.density, water.gravity)
    # Segment k joins P_{k-1} and P_k; from the end point up, segment n + 1 first.
    lengths, weights, stiffnesses, joints = [], [], [], []
    for k in range(config.masses, -1, -1):
        joint = bodies[k + 1] if k < config.masses else 0.0
        if lengths and joint == 0.0 and weights[-1] == weight[k] \
                and stiffnesses[-1] == stiffness[k]:
            lengths[-1] += scale * config.segment_length[k]
            continue
        if lengths:
            joints.append(joint)
        lengths.append(scale * config.segment_length[k])
        weights.append(weight[k])
        stiffnesses.append(stiffness[k])
    return seabed_catenary.Line(np.array(lengths), np.array(weights), np.array(stiffnesses),
                                np.array(joints), _static_friction(model))


def _arclengths(model: MooringModel, line: int, t: float) -> np.ndarray:
    """Return the unstretched arclengths (n,) m of the masses of ``line`` from the end point."""
    config = model.config.lines[line]
    scale = float(model.line_lengths(t)[line]) / float(config.segment_length.sum())
    from_buoy = scale * np.cumsum(config.segment_length)[:-1]
    return scale * float(config.segment_length.sum()) - from_buoy


def _plane(top: np.ndarray, end: np.ndarray) -> tuple:
    """Return (x m, z m, horizontal unit vector (3,)) of the top seen from the end point."""
    chord = top - end
    x = float(np.hypot(chord[0], chord[1]))
    direction = np.array([chord[0] / x, chord[1] / x, 0.0]) if x > 0.0 else np.zeros(3)
    return x, float(chord[2]), direction


def _solve_line(model: MooringModel, line: int, top: np.ndarray, t: float,
                start=None) -> tuple:
    """Return (Solution, seabed_catenary.Line, end point (3,)) of ``line`` held at ``top``."""
    end = model.end_points(t)[0][line]
    shape = catenary_line(model, line, t)
    x, z, _ = _plane(top, end)
    grounded = end[2] <= GROUNDED * model.config.water.depth
    return seabed_catenary.solve(shape, x, z, grounded, start), shape, end


def catenary_guess(model: MooringModel, position: np.ndarray, c: np.ndarray,
                   t: float = 0.0) -> np.ndarray:
    """
    Return mass positions (M, 3), world, on each line's catenary with seabed contact.

    Each line hangs from its attachment on the buoy at ``position`` (m) with orientation
    ``c`` to its end point (:mod:`seabed_catenary`), in the vertical plane through both;
    its masses where the lumped line puts them at rest in that plane
    (:mod:`lumped_catenary`, started from the catenary's forces), or on the catenary.
    A heap is laid out in a zigzag across that plane, its segments slack
    (:data:`HEAP_SLACK`); where the catenary cannot be solved, the masses start on the
    chord.  A mass on the seabed (within :data:`GROUNDED` of the depth of it: the lumped
    catenary lays its grounded masses at the touchdown's height, zero up to the rounding
    of its walk down from the top) starts as deep in it as its net weight sinks it into
    the seabed spring (5.3), where it rests, so that Newton's first step sees the spring.
    """
    layout = model.layout_at(t)
    weights = _mass_weights(layout)
    rest = _rest_heights(model, weights)
    guesses = [np.zeros((0, 3))]      # a buoy without lines has no masses
    for i, line in enumerate(model.config.lines):
        top = position + c @ line.attachment
        if i in model.parts:
            first, last = layout.attachment_index[i], layout.end_index[i]
            guesses.append(_parted_guess(top, model.end_points(t)[0][i],
                                         layout.length[first:last],
                                         rest[_line_masses(layout, i)],
                                         model.parts[i].segment))
            continue
        s = _arclengths(model, i, t)
        try:
            solution, shape, end = _solve_line(model, i, top, t)
        except (ValueError, RuntimeError):
            end = model.end_points(t)[0][i]
            fraction = s / model.line_lengths(t)[i]
            guesses.append(end + fraction[:, None] * (top - end))
            continue
        span, height, direction = _plane(top, end)
        masses = _line_masses(layout, i)
        lumped = _lumped_line(model, layout, i, weights[masses])
        forces = None if solution.heap else _lumped_forces(layout, lumped, i, solution,
                                                           (span, height))
        plumb = _heap_plumb(model, i, lumped, span, height, t) if solution.heap else None
        if plumb is not None:
            z, touchdown = plumb
            on_ground, grounded = np.arange(s.size) >= touchdown, float(s[touchdown])
        elif forces is not None:
            plane = lumped_catenary.nodes(lumped, *forces, (span, height),
                                          solution.grounded_anchor)[1:-1]
            x, z = plane[:, 0], plane[:, 1]
        else:       # a heap here: the lumped one would not reach its anchor, the catenary's
            x, z = seabed_catenary.profile(shape, solution, s)
            on_ground, grounded = s <= solution.grounded, solution.grounded
        if solution.heap:   # the grounded part spread evenly over the span, the rest above
            x = np.where(on_ground, s * span / grounded, span)
        points = end + np.outer(x, direction) + np.outer(z, UP)
        if solution.heap:
            points = _zigzag(points, s, on_ground, grounded, span, direction)
        guesses.append(points)
    points = np.concatenate(guesses)
    on_seabed = points[:, 2] <= GROUNDED * model.config.water.depth
    points[:, 2] = np.where(on_seabed, rest, points[:, 2])
    return points


def _mass_weights(layout) -> np.ndarray:
    """Return the net weights (M,) N of the lumped masses, the point bodies' included."""
    weights = layout.point_weight[layout.mass_index].copy()
    np.add.at(weights, np.searchsorted(layout.mass_index, layout.body_point),
              layout.body_weight)
    return weights


def _rest_heights(model: MooringModel, weights: np.ndarray) -> np.ndarray:
    """Return the heights (m) at which masses of net ``weights`` (N) rest on the seabed (5.3)."""
    stiffness = model.buoy.seabed_stiffness
    return (-np.maximum(weights, 0.0) / stiffness if stiffness > 0.0
            else np.zeros(weights.size))


def _line_masses(layout, line: int) -> slice:
    """Return the slice of ``line``'s masses among all masses (M,) of ``layout``."""
    return slice(layout.attachment_index[line] - 2 * line, layout.end_index[line] - 2 * line - 1)


def _lumped_line(model: MooringModel, layout, line: int,
                 weights: np.ndarray) -> lumped_catenary.LumpedLine:
    """Return ``line`` of ``layout`` as a lumped line, its masses' net ``weights`` (N)."""
    rows = slice(layout.attachment_index[line], layout.end_index[line])
    return lumped_catenary.LumpedLine(layout.length[rows],
                                      layout.stiffness[rows] * layout.length[rows], weights,
                                      _static_friction(model))


def _lumped_forces(layout, lumped: lumped_catenary.LumpedLine, line: int,
                   solution: seabed_catenary.Solution, top: tuple):
    """
    Return (H, V_1) N of the lumped ``line`` with its top at ``top`` (x, z) m, or None.

    :func:`lumped_catenary.solve` started from the continuous catenary's ``solution``,
    whose vertical force at the top includes the line mass lumped at P_0 (it rests on
    the buoy, so V_1 is that much less); None where it does not reach the end point.
    ``layout`` the model's at the time of the solve.
    """
    weight = layout.point_weight[layout.attachment_index[line]]
    return lumped_catenary.solve(lumped, top, solution.grounded_anchor,
                                 (solution.horizontal, solution.vertical - weight))


def _heap_plumb(model: MooringModel, line: int, lumped: lumped_catenary.LumpedLine,
                span: float, height: float, t: float):
    """
    Return the heap ``line`` laid plumb (:func:`_plumb`), or None where it cannot be.

    ``lumped`` the line (:func:`_lumped_line`), its top ``span`` and ``height`` (m) from
    the end point.  None where no mass reaches the seabed, or where the masses from the
    touchdown on would not reach over the span to the end point (near the onset of a
    heap the lumped touchdown lies up to a segment higher up the line than the
    catenary's: the grounded part would be stretched taut, by 2-3 %): then the start
    takes the continuous catenary's heap.
    """
    heights, touchdown = _plumb(lumped, height, _rest_heights(model, lumped.weight))
    s = _arclengths(model, line, t)
    if touchdown == s.size or s[touchdown] < span:
        return None
    return heights, touchdown


def _plumb(line: lumped_catenary.LumpedLine, height: float, rest: np.ndarray) -> tuple:
    """
    Return the heights (n,) m of a heap's masses and the index of its touchdown mass.

    The hanging part of a heap (H = 0) hangs plumb from the top at ``height`` (m, above
    the end point), each segment stretched by the weight it carries, (6.1) and (D1) of
    :mod:`lumped_catenary` with H = 0, down to the first mass that would sink below its
    ``rest`` height (m, on the seabed spring): that one is the touchdown, the masses from it
    on lie on the seabed (height 0), the segment up to it slack where it is shorter.  The
    continuous catenary's touchdown is not the lumped one's: by it the last hanging mass
    hung up to a segment's length above the seabed, carried the weight of the arclength
    below it, and the touchdown mass lay beside it, not below it (a pendulum whose string
    is slack, from which Newton's method failed with 20 and 30 masses a line).  The
    touchdown is n where every mass hangs.
    """
    n = line.weight.size
    touchdown = n
    while True:
        carried = np.cumsum(line.weight[:touchdown][::-1])[::-1]       # below each segment
        stretched = line.length[:touchdown] * (1.0 + np.maximum(carried, 0.0) / line.stiffness[
            :touchdown])
        z = height - np.cumsum(stretched)
        below = np.flatnonzero(z < rest[:touchdown])
        if below.size == 0:
            break
        touchdown = int(below[0])
    return np.concatenate([z, np.zeros(n - touchdown)]), touchdown


def _parted_guess(top: np.ndarray, end: np.ndarray, lengths: np.ndarray, rest: np.ndarray,
                  segment: int) -> np.ndarray:
    """
    Return mass positions (n, 3) of a line parted at ``segment``: two hanging pieces.

    The piece on the buoy hangs from its attachment ``top`` and the other from the end
    point ``end`` (:func:`_hang`), each lying on towards the other where it reaches the
    seabed; ``lengths`` (n + 1,) m are the segments' unstretched lengths and ``rest``
    (n,) m the heights at which the masses rest on the seabed.
    """
    _, _, direction = _plane(top, end)
    upper = _hang(top, lengths[:segment], rest[:segment], direction)
    lower = _hang(end, lengths[segment + 1:][::-1], rest[segment:][::-1], -direction)
    return np.concatenate([upper, lower[::-1]])


def _hang(held: np.ndarray, lengths: np.ndarray, rest: np.ndarray,
          direction: np.ndarray) -> np.ndarray:
    """
    Return the masses (len(rest), 3) of a piece of line hanging from ``held`` (3,), m.

    Straight down, each segment of ``lengths`` (m) stretched by :data:`HANG_STRETCH` so
    that Newton's first step sees it taut; a mass that would sink below its ``rest``
    height (m) lies there instead, and the rest of the piece on along ``direction``
    (horizontal unit vector), its segments slack (:data:`HEAP_SLACK`).
    """
    points, point = [], np.asarray(held, dtype=float)
    for length, floor in zip(lengths, rest):
        below = point[2] - (1.0 + HANG_STRETCH) * length
        if below >= floor:
            point = point - np.array([0.0, 0.0, point[2] - below])
        else:
            drop = max(point[2] - floor, 0.0)
            step = np.sqrt(max((HEAP_SLACK * length)**2 - drop**2, 0.0))
            point = point + step * direction - np.array([0.0, 0.0, drop])
        points.append(point)
    return np.array(points).reshape(-1, 3)


def _zigzag(points: np.ndarray, s: np.ndarray, on_ground: np.ndarray, grounded: float,
            span: float, direction: np.ndarray) -> np.ndarray:
    """
    Return ``points`` with the grounded ones (``on_ground``, (n,) bool) in a slack zigzag.

    A heap's grounded part of length ``grounded`` lies over the horizontal ``span`` (m):
    the masses alternate across the line's plane by what makes each segment
    :data:`HEAP_SLACK` of its unstretched length (``s`` the masses' arclengths from the
    end point, in the order of the masses: from the buoy), but the one at the touchdown,
    which stays in the plane so that its segment up to the hanging part is not stretched.
    """
    on_ground = np.flatnonzero(on_ground)
    if on_ground.size == 0 or grounded <= 0.0:
        return points
    across = (np.array([-direction[1], direction[0], 0.0]) if span > 0.0
              else np.array([0.0, 1.0, 0.0]))
    squeeze = span / grounded
    order = on_ground[np.argsort(s[on_ground])]          # from the end point on
    spacing = np.diff(np.concatenate([[0.0], s[order]]))
    offset = 0.5 * spacing * np.sqrt(max(HEAP_SLACK**2 - squeeze**2, 0.0))
    offset[-1] = 0.0    # at the touchdown: the segment up to the hanging part stays slack
    sign = np.where(np.arange(offset.size) % 2 == 0, 1.0, -1.0)
    points = points.copy()
    points[order] += np.outer(sign * offset, across)
    return points


def _catenary_force(model: MooringModel, line: int, top: np.ndarray, t: float,
                    starts: dict, lumped: bool = False) -> np.ndarray:
    """
    Return the force (3,) N of ``line`` on its attachment at ``top`` (world), catenary.

    ``lumped``: the lumped line's (:func:`_lumped_forces`, with the line mass lumped at
    P_0, or a heap's hanging masses, :func:`_heap_plumb`) where there is one, else the
    continuous one's.
    """
    if line in model.parts:     # the weight of the piece on the buoy, hanging from it
        layout = model.layout_at(t)
        first = layout.attachment_index[line]
        piece = layout.point_weight[first + 1:first + 1 + model.parts[line].segment]
        return -float(np.maximum(piece, 0.0).sum()) * UP
    try:
        solution, _, end = _solve_line(model, line, top, t, starts.get(line))
    except (ValueError, RuntimeError):
        end = model.end_points(t)[0][line]
        chord = top - end
        distance = np.linalg.norm(chord)
        config = model.config.lines[line]
        ea = float(np.min(config.youngs_modulus * np.pi / 4.0 * config.diameter**2))
        length = float(model.line_lengths(t)[line])
        return -ea * max(distance / length - 1.0, 0.0) * chord / max(distance, 1e-300)
    starts[line] = (solution.horizontal, solution.vertical)
    span, height, direction = _plane(top, end)
    if lumped:
        layout = model.layout_at(t)
        shape = _lumped_line(model, layout, line,
                             _mass_weights(layout)[_line_masses(layout, line)])
        top_weight = layout.point_weight[layout.attachment_index[line]]
        if solution.heap:       # hanging plumb: the weight of the hanging masses
            plumb = _heap_plumb(model, line, shape, span, height, t)
            if plumb is not None:
                return -(top_weight + shape.weight[:plumb[1]].sum()) * UP
        else:
            forces = _lumped_forces(layout, shape, line, solution, (span, height))
            if forces is not None:
                return -forces[0] * direction - (forces[1] + top_weight) * UP
    return -solution.horizontal * direction - solution.vertical * UP


def catenary_pose(model: MooringModel, position: np.ndarray, c: np.ndarray, scale: float,
                  t: float = 0.0, lumped: bool = False) -> tuple:
    """
    Return the buoy pose (G (3,) m, C (3, 3)) in equilibrium with catenary lines.

    Each line is replaced by its catenary with seabed contact between its attachment and
    its end point (the force of the whole line on the buoy), so that only the six
    coordinates of the buoy are solved for: the start of the full lumped-mass solve.
    ``lumped``: the lumped lines' catenaries (:func:`_catenary_force`), on which the
    masses of :func:`catenary_guess` rest, the second start of :func:`solve`.
    """
    turns = _rotates(model, position, c)
    starts: dict = {}

    def fun(x):
        g_pos = x[:3]
        rot = rotation.rotation_vector_matrix(x[3:]) @ c if turns else c
        force, moment = _buoy_loads(model, g_pos, rot, t)
        for line, arm in enumerate(model.layout.attachment @ rot.T):
            pull = _catenary_force(model, line, g_pos + arm, t, starts, lumped)
            force = force + pull
            moment = moment + np.cross(arm, pull)
        return np.concatenate([force, moment if turns else []]) / scale

    # Scaled by the Jacobian's columns where lines hold the buoy; without lines nothing
    # holds it across or in yaw (zero columns), and scaling by them sent G 800 km away.
    result = optimize.least_squares(fun, np.concatenate([position, np.zeros(3 if turns else 0)]),
                                    method='trf', x_scale='jac' if model.line_names else 1.0)
    if not turns:
        return result.x[:3], c
    return result.x[:3], rotation.rotation_vector_matrix(result.x[3:]) @ c


def _floating_height(model: MooringModel, position: np.ndarray, c: np.ndarray,
                     t: float) -> np.ndarray:
    """
    Return G (3,) m at the height where a buoy without lines floats, at pose ``c``.

    Archimedes' principle by bisection (Brent) on the vertical load: the pose solve that
    follows finds no slope where the buoy is wholly under water (its buoyancy is the
    same at every depth) or out of it.  A buoy no lighter than the water it displaces
    fully submerged stays at ``position``.
    """
    buoy = model.buoy

    def lift(z: float) -> float:
        return _buoy_loads(model, np.array([position[0], position[1], z]), c, t)[0][2]

    low = buoy.still_level - model.config.buoy.reach      # wholly under water
    high = buoy.still_level + model.config.buoy.reach     # wholly out of it
    if not lift(low) > 0.0:
        return position
    if lift(high) >= 0.0:
        raise EquilibriumError(f'static solve: the external load lifts the buoy out of the '
                               f'water ({lift(high):.4g} N up on it there): external.force '
                               f'is more than it weighs')
    return np.array([position[0], position[1],
                     optimize.brentq(lift, low, high, xtol=1e-12, rtol=1e-15)])


def _rotates(model: MooringModel, position: np.ndarray, c: np.ndarray) -> bool:
    """
    Return False when no load turns the buoy with G at ``position`` (3,) m, pose ``c``.

    That is when no line is attached off G and the fluid's loads act at G
    (:mod:`hydrostatics`): a shape centred at G, a sphere, or a cylinder wholly under
    water (or out of it).  Its rotation is then no unknown: nothing would fix it.
    """
    buoy = model.buoy
    if np.any(model.layout.attachment != 0.0) or np.any(buoy.shape_offset != 0.0):
        return True
    return buoy.shape != hydrostatics.SPHERE and 0.0 < _wet(model, c, position)[0] < 1.0


def _start(model: MooringModel, y_guess: np.ndarray, t: float, hold_buoy: bool,
           lumped: bool = False) -> tuple:
    """
    Return the unknowns, their start x0, the residual function of x and its force scale.

    The start of :func:`solve`: the buoy's pose with the lines' catenaries
    (:func:`catenary_pose`, from ``y_guess``, ``lumped`` or not), the masses on them
    (:func:`catenary_guess`); the residual is :func:`_residual` over the force scale.
    """
    c0 = model.rotation_matrix(y_guess)
    scale = _force_scale(model)
    position = c0 @ model.split(y_guess)[1]
    if not hold_buoy and not model.line_names:
        position = _floating_height(model, position, c0, t)
    if not hold_buoy:
        position, c0 = catenary_pose(model, position, c0, scale, t, lumped)
    unknowns, x0, fun = _problem(model, c0, position,
                                 catenary_guess(model, position, c0, t).ravel(), hold_buoy,
                                 scale, t)
    return unknowns, x0, fun, scale


def _problem(model: MooringModel, c: np.ndarray, position: np.ndarray, masses: np.ndarray,
             hold_buoy: bool, scale: float, t: float) -> tuple:
    """
    Return (unknowns, x, fun) of the static equations at a pose and the masses (3 M,) m.

    ``x`` holds G, the rotation (zero: about ``c``, where the buoy turns) and the masses,
    or the masses alone for a held buoy; ``fun`` is :func:`_residual` over ``scale`` (N).
    """
    unknowns = _Unknowns(c, position, hold_buoy, _rotates(model, position, c))
    x = masses if hold_buoy else np.concatenate(
        [position, np.zeros(3 if unknowns.turns else 0), masses])

    def fun(x):
        return _residual(model, x, unknowns, t) / scale

    return unknowns, x, fun


def solve(model: MooringModel, y_guess: np.ndarray = None, t: float = 0.0,
          hold_buoy: bool = False) -> Equilibrium:
    """
    Return the static equilibrium under the model's present steady loads.

    ``y_guess`` gives the buoy pose to start from (default: the configured initial
    pose); the lines start on their catenaries.  ``hold_buoy``: the buoy stays at that
    pose and only the lines are solved (a prescribed buoy).  Waves are ignored; current,
    external wrench and end-point positions at time ``t`` (s) are those set on the model.
    Raises :class:`EquilibriumError` if the residual does not fall below 1e-6 of the
    largest load (in a current, after the dynamics' relaxation: :mod:`relaxation`).
    """
    if y_guess is None:
        y_guess = model.initial_state()
    starts = _starts(model, y_guess, t, hold_buoy)
    first = next(starts)
    for start in itertools.chain([first], starts):
        solved = _by_newton(model, *start, t)
        if solved is not None:
            return solved
    unknowns, x0, fun, scale = first
    pattern = _sparsity(model, unknowns)
    differences = sparse_newton.differences(pattern)
    if x0.size <= DENSE_LIMIT:
        def jacobian(x):    # the grouped differences of Newton's, not one per column
            return sparse_newton.jacobian(fun, x, fun(x), *differences).toarray()

        options = {'tr_solver': 'exact', 'jac': jacobian}
    else:
        options = {'jac_sparsity': pattern, 'tr_solver': 'lsmr',
                   'tr_options': {'atol': 1e-14, 'btol': 1e-14}}
    result = optimize.least_squares(fun, x0, method='trf', x_scale='jac', ftol=TOLERANCE,
                                    xtol=TOLERANCE, gtol=TOLERANCE, max_nfev=MAX_EVALUATIONS,
                                    **options)
    residual = np.abs(result.fun).max() * scale
    if result.status <= 0 or not residual <= 1e-6 * scale:       # NaN fails too
        alone = '' if model.line_names else (
            '; a buoy without lines rests only where its own loads cancel: in no current, '
            'under no external load, at a height where its buoyancy equals its weight')
        blamed = _current_blamed(model, y_guess, t, hold_buoy, x0)
        advice = ''
        if blamed is not None:
            names, still = blamed
            outcome = relaxation.Outcome(None, 0.0, 'not relaxed: a prescribed buoy') \
                if hold_buoy else relaxation.relax(
                    model, still.state, t, lambda state: _rest_from(model, state, t, scale))
            if outcome.rest is not None:
                return Equilibrium(outcome.rest.state, outcome.rest.residual,
                                   outcome.rest.iterations, outcome.seconds)
            advice = _current_advice(names, outcome.why)
        raise EquilibriumError(f'static solve did not converge (largest force residual '
                               f'{residual:.3g} N; {result.message}){alone}{advice}')
    g_pos, c, masses = unknowns.unpack(result.x)
    _check_rest(model, g_pos, c, hold_buoy)
    return Equilibrium(model.pack(c, g_pos, masses), float(residual), int(result.nfev))


def _starts(model: MooringModel, y_guess: np.ndarray, t: float, hold_buoy: bool):
    """
    Yield the starts of :func:`solve` (:func:`_start`), the next one when asked for.

    First the buoy's pose on the lines' continuous catenaries; then, for a free buoy with
    lines, on the lumped lines' catenaries, on which the masses of the start rest.
    """
    yield _start(model, y_guess, t, hold_buoy)
    if model.line_names and not hold_buoy:
        yield _start(model, y_guess, t, hold_buoy, lumped=True)


def _by_newton(model: MooringModel, unknowns: _Unknowns, x0: np.ndarray, fun, scale: float,
               t: float):
    """
    Return the :class:`Equilibrium` that Newton's method reaches from ``x0``, or None.

    A start of :func:`_starts`: ``unknowns``, ``x0``, the residual ``fun`` over the force
    ``scale`` (N); raises :class:`EquilibriumError` for a rest state out of place
    (:func:`_check_rest`).
    """
    newton = sparse_newton.solve(fun, x0, sparse_newton.differences(_sparsity(model, unknowns)),
                                 lambda x: _kinks(model, x, unknowns, t, scale))
    if newton is None:
        return None
    x, evaluations = newton
    g_pos, c, masses = unknowns.unpack(x)
    residual = float(np.abs(fun(x)).max(initial=0.0) * scale)
    _check_rest(model, g_pos, c, unknowns.hold)
    return Equilibrium(model.pack(c, g_pos, masses), residual, evaluations)


def _current_blamed(model: MooringModel, y_guess: np.ndarray, t: float, hold_buoy: bool,
                    x0: np.ndarray) -> Optional[tuple]:
    """
    Return (names of the lines on the seabed, rest in still water) when the current is why.

    That is when the same solve converges without the current (Newton's method from its
    starts, in still water), and lines lie on the seabed at the start ``x0`` (the
    unknowns of the failed solve); else None.  At rest only a line's tension holds the
    current's drag on the part of it on the seabed: the dynamics' friction vanishes with
    the speed, and ``seabed.friction.in_equilibrium`` acts along the line, towards its
    end point.  A slack line (much of it on the seabed, hanging nearly straight down
    from the buoy) then has hardly a rest state in a current that Newton's method can
    reach: it sweeps the grounded part along, past the anchor even (docs/model.md, "A
    slack chain in a current").
    """
    masses = x0[x0.size - 3 * model.n_masses:].reshape(-1, 3)
    lines = np.unique(model.layout.mass_line[masses[:, 2] <= 0.0])
    if not np.any(model.fluid.current_at(t)) or lines.size == 0:
        return None
    fluid = model.fluid
    model.set_fluid(waves.steady(model.config.water))
    try:
        still = next((solved for solved in (_by_newton(model, *start, t) for start
                                            in _starts(model, y_guess, t, hold_buoy))
                      if solved is not None), None)
    except EquilibriumError:      # a rest out of the water or below the seabed: none
        return None
    finally:
        model.set_fluid(fluid)
    if still is None:
        return None
    return ', '.join(model.line_names[line] for line in lines), still


def _current_advice(names: str, why: str) -> str:
    """
    Return the end of the refusal when the current is why (:func:`_current_blamed`).

    ``names`` of the lines on the seabed; ``why`` the relaxation found no rest
    (:class:`relaxation.Outcome`).
    """
    return (f'; without the current it converges: the current drags lines that lie on '
            f'the seabed ({names}), and at rest only their tension holds them there, so a '
            f'slack line may have no rest state in a current; {why}. In the node, start '
            f'with current [0, 0, 0] and set the current once running (parameter or '
            f'topic): it ramps in over waves.ramp_time, and the dynamics take the lines '
            f'where it puts them')


def _rest_from(model: MooringModel, state: np.ndarray, t: float,
               scale: float) -> Optional[Equilibrium]:
    """
    Return the rest state at ``state`` (speeds zero) or Newton's from it, or None.

    A free buoy's state reached by the dynamics (:mod:`relaxation`): at rest when the
    static residual there is within the solve's tolerance (1e-6 of the force ``scale``,
    N), else where Newton's method converges from it (:func:`_by_newton`).
    """
    c, position, points = _world(model, state, t)
    unknowns, x, fun = _problem(model, c, position, points.ravel(), False, scale, t)
    residual = float(np.abs(fun(x)).max(initial=0.0) * scale)
    if residual <= 1e-6 * scale:
        _check_rest(model, position, c, False)
        return Equilibrium(model.pack(c, position, points), residual, 1)
    return _by_newton(model, unknowns, x, fun, scale, t)


def _check_rest(model: MooringModel, position: np.ndarray, c: np.ndarray,
                held: bool) -> None:
    """
    Raise EquilibriumError if a free buoy, G at ``position`` (3,) m, rests out of place.

    Out of the water or below the seabed.  With no wetted part (:mod:`hydrostatics`)
    nothing holds its weight up but its lines, a rest state that is an equilibrium of the
    equations (a line hanging it from a point above) but not one the solve should start a
    buoy from.  Below the seabed (z = 0; G deeper than the buoy's reach), which the
    buoy does not touch in the model, a buoy heavier than its water hangs from its lines'
    first masses pressed into the seabed spring: an equilibrium of the equations too, but
    not of a buoy on a seabed (a buoy at the seabed, as a line's end lying on it, may sink
    into the spring with them).
    """
    if held:
        return
    wet = _wet(model, c, position)
    if wet[0] <= 0.0:
        raise EquilibriumError(
            f'static solve: the buoy rests out of the water, G at z = {position[2]:.4g} m '
            f'(still water level z = {model.buoy.still_level:g} m): only its lines hold it')
    if position @ UP < -model.config.buoy.reach:
        raise EquilibriumError(
            f'static solve: the buoy rests below the seabed, G at z = {position[2]:.4g} m: '
            f'its buoyancy and its lines cannot hold up its net weight of '
            f'{model.buoy.net_weight:.4g} N')


def _force_scale(model: MooringModel) -> float:
    """Return a typical force (N): the largest of net weights and external loads."""
    external = np.linalg.norm(model.external_load(np.eye(3))[0])
    weights = np.abs(model.layout.point_weight).sum() + np.abs(model.layout.body_weight).sum()
    return float(max(abs(model.buoy.net_weight), external, weights, 1.0))
