"""
World-frame outputs of a state: buoy pose and twist, line nodes, tensions, line forces.

What the node publishes and the offline command writes, from one evaluation of the
model.  The generalized coordinates are buoy-frame components (eqs. (2.5), (2.8)); here
everything is converted with C = [N C B] (eq. (2.10)) to the world frame N.  Node and
segment order is the topics' order: P_0 (attachment), P_1..P_n, P_{n+1} (end point) and
S_1..S_{n+1}, index 0 at the buoy.

:func:`world_outputs` computes all of it in one compiled pass into a flat array (layout
:func:`offsets`); :func:`snapshot` wraps views of that array in a :class:`Snapshot`.
"""

from dataclasses import dataclass
from dataclasses import field
from typing import Optional

import numpy as np

from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model.assembly import BuoyData
from buoy_mooring_ros.model.assembly import Inputs
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.model.assembly import Workspace
from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel
from buoy_mooring_ros.model.fluid_inertia import MassBlocks
from buoy_mooring_ros.model.layout import LineLayout
from buoy_mooring_ros.model.parting import Part

# Offsets of the flat output array (buoy part; the lines' parts follow, see offsets()).
POSITION, ORIENTATION, VELOCITY, ANGULAR_VELOCITY = 0, 3, 7, 10
ANGULAR_VELOCITY_BODY, VELOCITY_BODY, ANGLES = 13, 16, 19
MOORING_FORCE, MOORING_MOMENT, SLACK, NODES = 22, 25, 28, 29


@dataclass(frozen=True)
class LineOutput:
    """One line at one instant, world frame."""

    nodes: np.ndarray            # (n + 2, 3) P_0..P_{n+1}, m
    tensions: np.ndarray         # (n + 1,) B_k of S_1..S_{n+1}, N
    fairlead_force: np.ndarray   # (3,) force of the line on the buoy at P_0, N
    moment: np.ndarray           # (3,) moment of that force about G, N m
    parted: Optional[Part] = None  # the line's break, if it has parted (model/parting.py)


@dataclass(frozen=True)
class Snapshot:
    """The state of the whole system at time ``t`` (s), world frame, SI units."""

    t: float
    position: np.ndarray               # (3,) G, m
    orientation: np.ndarray            # (4,) quaternion [x, y, z, w] of B in N
    velocity: np.ndarray               # (3,) v^G, m/s
    angular_velocity: np.ndarray       # (3,) omega, rad/s
    angular_velocity_body: np.ndarray  # (3,) omega in buoy components, rad/s
    velocity_body: np.ndarray          # (3,) v^G in buoy components, m/s
    angles: np.ndarray                 # (3,) space-three 1-2-3 angles of eq. (2.4), rad
    lines: dict                        # line name -> LineOutput
    mooring_force: np.ndarray          # (3,) sum of all lines' forces on the buoy, N
    mooring_moment: np.ndarray         # (3,) their moment about G, N m
    slack_segments: int                # segments at or below their unstretched length
    values: Optional[np.ndarray] = field(default=None, repr=False, compare=False)
    """The flat array of :func:`world_outputs` that the fields are views of, if any."""

    def is_finite(self) -> bool:
        """Return True when every number of the snapshot is finite."""
        if self.values is not None:
            return bool(np.isfinite(self.t) and np.isfinite(self.values).all())
        arrays = [self.angular_velocity_body, self.velocity_body, self.position,
                  self.orientation, self.velocity, self.angular_velocity,
                  self.mooring_force, self.mooring_moment]
        arrays += [a for line in self.lines.values()
                   for a in (line.nodes, line.tensions, line.fairlead_force)]
        return bool(np.isfinite(self.t) and all(np.all(np.isfinite(a)) for a in arrays))

    def to_dict(self) -> dict:
        """Return the snapshot in the JSON layout of docs/interface.md (offline command)."""
        return {
            't': float(self.t),
            'buoy': {
                'position': self.position.tolist(),
                'orientation': self.orientation.tolist(),
                'velocity': self.velocity.tolist(),
                'angular_velocity': self.angular_velocity.tolist(),
            },
            'lines': {name: {'nodes': line.nodes.tolist(),
                             'tensions': line.tensions.tolist()}
                      for name, line in self.lines.items()},
        }


@kernel
def offsets(n_points: int, n_lines: int) -> tuple:
    """Return where nodes, tensions, fairlead forces and moments start, and the size."""
    tensions = NODES + 3 * n_points
    forces = tensions + max(n_points - 1, 0)    # no lines: no points, no rows
    moments = forces + 3 * n_lines
    return NODES, tensions, forces, moments, moments + 3 * n_lines


@helper
def _rotate(c: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    """Write C x (3,) into ``out``: buoy-frame components to world ones (2.10)."""
    for d in range(3):
        out[d] = c[d, 0] * x[0] + c[d, 1] * x[1] + c[d, 2] * x[2]


@kernel
def world_outputs(t: float, y: np.ndarray, layout: LineLayout, blocks: MassBlocks,
                  buoy: BuoyData, inputs: Inputs, ydot: np.ndarray, work: Workspace,
                  out: np.ndarray) -> None:
    """
    Write the world-frame outputs of state ``y`` at ``t`` (s) into the flat ``out``.

    One evaluation of the model (:func:`assembly.evaluate`, ``ydot`` and ``work`` are
    scratch), then the pose, twist, nodes, tensions, line forces and their moments
    about G in the layout of :func:`offsets`.
    """
    k = 3 if buoy.angles else 4
    n_q = k + 3 + 3 * layout.mass_index.size
    assembly.evaluate(t, y, layout, blocks, buoy, inputs, ydot, work)
    c = rotation.orientation_matrix(y[:k], buoy.angles)
    _rotate(c, y[k:k + 3], out[POSITION:POSITION + 3])
    q = rotation.quaternion_from_matrix(c)
    for d in range(4):
        out[ORIENTATION + d] = q[d]
    _rotate(c, y[n_q + 3:n_q + 6], out[VELOCITY:VELOCITY + 3])
    _rotate(c, y[n_q:n_q + 3], out[ANGULAR_VELOCITY:ANGULAR_VELOCITY + 3])
    theta = rotation.angles_from_matrix(c)
    for d in range(3):
        out[ANGULAR_VELOCITY_BODY + d] = y[n_q + d]
        out[VELOCITY_BODY + d] = y[n_q + 3 + d]
        out[ANGLES + d] = theta[d]
    n_points, n_lines = work.points.shape[0], layout.attachment_index.size
    nodes, tensions, forces, moments, _ = offsets(n_points, n_lines)
    for p in range(n_points):
        _rotate(c, work.points[p], out[nodes + 3 * p:nodes + 3 * p + 3])
    slack = 0
    for r in range(n_points - 1):
        out[tensions + r] = work.tension[r]
        if layout.is_segment[r] and work.length[r] <= work.scaled.layout.length[r]:
            slack += 1
    out[SLACK] = slack
    for d in range(MOORING_MOMENT + 3 - MOORING_FORCE):
        out[MOORING_FORCE + d] = 0.0
    arm = np.empty(3)
    for line in range(n_lines):
        f = out[forces + 3 * line:forces + 3 * line + 3]
        m = out[moments + 3 * line:moments + 3 * line + 3]
        _rotate(c, work.forces[layout.attachment_index[line]], f)
        _rotate(c, layout.attachment[line], arm)
        m[0] = arm[1] * f[2] - arm[2] * f[1]
        m[1] = arm[2] * f[0] - arm[0] * f[2]
        m[2] = arm[0] * f[1] - arm[1] * f[0]
        for d in range(3):
            out[MOORING_FORCE + d] += f[d]
            out[MOORING_MOMENT + d] += m[d]


def snapshot(model: MooringModel, t: float, y: np.ndarray) -> Snapshot:
    """Evaluate ``model`` at (``t`` s, ``y``) and return the world-frame :class:`Snapshot`."""
    layout = model.layout
    n_lines = len(model.line_names)
    nodes, tensions, forces, moments, size = offsets(layout.n_points, n_lines)
    out = np.empty(size)
    world_outputs(float(t), np.ascontiguousarray(y, dtype=float), layout, model.mass_blocks,
                  model.buoy, model.inputs, np.empty(model.size), model.work, out)
    points = out[nodes:tensions].reshape(-1, 3)
    lines = {}
    for i, name in enumerate(model.line_names):
        rows = layout.segment_rows(i)
        lines[name] = LineOutput(points[rows.start:rows.stop + 1], out[tensions:forces][rows],
                                 out[forces + 3 * i:forces + 3 * i + 3],
                                 out[moments + 3 * i:moments + 3 * i + 3],
                                 model.parts.get(i))
    return Snapshot(
        t=float(t), position=out[POSITION:POSITION + 3],
        orientation=out[ORIENTATION:ORIENTATION + 4], velocity=out[VELOCITY:VELOCITY + 3],
        angular_velocity=out[ANGULAR_VELOCITY:ANGULAR_VELOCITY + 3],
        angular_velocity_body=out[ANGULAR_VELOCITY_BODY:ANGULAR_VELOCITY_BODY + 3],
        velocity_body=out[VELOCITY_BODY:VELOCITY_BODY + 3], angles=out[ANGLES:ANGLES + 3],
        lines=lines, mooring_force=out[MOORING_FORCE:MOORING_FORCE + 3],
        mooring_moment=out[MOORING_MOMENT:MOORING_MOMENT + 3],
        slack_segments=int(out[SLACK]), values=out)
