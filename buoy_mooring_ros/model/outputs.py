"""
World-frame outputs of a state: buoy pose and twist, line nodes, tensions, line forces.

What the node publishes and the offline command writes, from one evaluation of the
model.  The generalized coordinates are buoy-frame components (eqs. (2.5), (2.8)); here
everything is converted with C = [N C B] (eq. (2.10)) to the world frame N.  Node and
segment order is the topics' order: P_0 (attachment), P_1..P_n, P_{n+1} (end point) and
S_1..S_{n+1}, index 0 at the buoy.
"""

from dataclasses import dataclass

import numpy as np

from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model import vector
from buoy_mooring_ros.model.assembly import MooringModel


@dataclass(frozen=True)
class LineOutput:
    """One line at one instant, world frame."""

    nodes: np.ndarray            # (n + 2, 3) P_0..P_{n+1}, m
    tensions: np.ndarray         # (n + 1,) B_k of S_1..S_{n+1}, N
    fairlead_force: np.ndarray   # (3,) force of the line on the buoy at P_0, N
    moment: np.ndarray           # (3,) moment of that force about G, N m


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

    def is_finite(self) -> bool:
        """Return True when every number of the snapshot is finite."""
        arrays = [self.position, self.orientation, self.velocity, self.angular_velocity,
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


def snapshot(model: MooringModel, t: float, y: np.ndarray) -> Snapshot:
    """Evaluate ``model`` at (``t`` s, ``y``) and return the world-frame :class:`Snapshot`."""
    _, loads = model.evaluate(t, y)
    layout = model.layout
    c = loads.rotation
    _, og, _, u_b, _ = model.split(y)
    nodes = loads.points @ c.T
    line_forces = loads.point_forces[layout.attachment_index] @ c.T
    arms = layout.attachment @ c.T
    moments = vector.cross(arms, line_forces)
    lines = {}
    for i, name in enumerate(model.line_names):
        rows = layout.segment_rows(i)
        lines[name] = LineOutput(nodes[rows.start:rows.stop + 1], loads.tension[rows].copy(),
                                 line_forces[i], moments[i])
    slack = loads.length[layout.is_segment] <= layout.length[layout.is_segment]
    return Snapshot(
        t=float(t), position=c @ og, orientation=rotation.quaternion_from_matrix(c),
        velocity=c @ u_b[3:], angular_velocity=c @ u_b[:3],
        angular_velocity_body=u_b[:3].copy(), velocity_body=u_b[3:].copy(),
        angles=rotation.angles_from_matrix(c), lines=lines,
        mooring_force=line_forces.sum(0), mooring_moment=moments.sum(0),
        slack_segments=int(slack.sum()))
