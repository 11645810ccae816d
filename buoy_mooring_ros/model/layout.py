"""
Packed arrays of all mooring lines: points, segments and lumped masses.

All lines are stored back to back in one array of points so that every load is computed
for every line at once.  Line alpha with n_alpha lumped masses contributes the points
P_0 (attachment on the buoy), P_1..P_n (lumped masses) and P_{n+1} (end point)::

    points:    P0  P1  P2 ... Pn  Pn+1 | P0  P1 ... (next line)
    rows:        S1  S2  ...  Sn+1   x    S1 ...

A "row" r joins point r and point r + 1; the rows that join the end point of one line to
the attachment of the next are not segments (``is_segment`` is False and every segment
property there is zero), so segment forces reach the points with two slice operations
(``F[:-1] += f``, ``F[1:] -= f``) and no scatter.

Lumping (how a segment's mass and distributed loads reach its end points) is a pair of
weights per segment, ``to_left`` (onto P_{k-1}) and ``to_right`` (onto P_k):

* ``half``: every segment half and half; the outer halves of S_1 and S_{n+1} go to the
  buoy (at P_0) and to the prescribed end point (where they do nothing);
* ``paper``: S_1 wholly on P_1 and S_{n+1} wholly on P_n, interior segments half and
  half (eqs. (7.17), (8.19)-(8.21), (8.23)); end masses then carry 1.5 segments.

Point bodies (clump weights and floats, :class:`~buoy_mooring_ros.model.system.PointBodyConfig`)
sit on lumped masses: ``body_point`` are their points, with their net weight, drag and
fluid inertia coefficients; their masses and added masses are in the mass blocks
(:mod:`~buoy_mooring_ros.model.fluid_inertia`).  They are not lumped line mass, so a winch
does not scale them.

The layout is built at the configured line lengths; a winch scales its length-dependent
arrays at run time (:mod:`~buoy_mooring_ros.model.winch`).
"""

import math
from typing import NamedTuple

import numpy as np

from buoy_mooring_ros.model.system import LineConfig, SystemConfig


class LineLayout(NamedTuple):
    """
    Index maps and per-row / per-point properties of all lines.

    Shapes: P points (sum of n_alpha + 2), P - 1 rows, M = sum of n_alpha masses,
    nu lines.  Per-row arrays are zero on rows that are not segments.  A named tuple of
    arrays only, so that the compiled kernels take it as it is.
    """

    masses_per_line: np.ndarray      # (nu,) n_alpha
    attachment_index: np.ndarray     # (nu,) point index of P_0 of each line
    end_index: np.ndarray            # (nu,) point index of P_{n+1}
    mass_index: np.ndarray           # (M,) point index of each lumped mass
    mass_line: np.ndarray            # (M,) line of each lumped mass
    is_segment: np.ndarray           # (P - 1,) bool
    attachment: np.ndarray           # (nu, 3) p^alpha, buoy frame, m
    length: np.ndarray               # (P - 1,) unstretched l_k, m
    stiffness: np.ndarray            # (P - 1,) k = E A_0 / l, N/m (eq. (6.1))
    damping: np.ndarray              # (P - 1,) C^S, N s/m (eq. (7.5))
    slack_damping: np.ndarray        # (P - 1,) C^S while slack (slack_damping), else 0, N s/m
    volume: np.ndarray               # (P - 1,) pi/4 d^2 l, m^3 (eq. (8.14))
    drag_tangential: np.ndarray      # (P - 1,) 1/2 rho_f A_T C_DT, kg/m (eq. (7.19))
    drag_normal: np.ndarray          # (P - 1,) 1/2 rho_f A_N C_DN, kg/m (eqs. (7.20)-(7.21))
    inertia_normal: np.ndarray       # (P - 1,) rho_f V C_a,n, kg (eq. (8.14))
    inertia_tangential: np.ndarray   # (P - 1,) rho_f V C_a,t, kg
    to_left: np.ndarray              # (P - 1,) lumping weight onto P_{k-1}
    to_right: np.ndarray             # (P - 1,) lumping weight onto P_k
    point_mass: np.ndarray           # (P,) lumped line mass m_j, kg
    point_weight: np.ndarray         # (P,) net weight (m_j - rho_f V_j) g, N
    line_length: np.ndarray          # (nu,) unstretched length of each line, m
    body_point: np.ndarray           # (B,) point index of each point body
    body_weight: np.ndarray          # (B,) net weight (m_b - rho_f V_b) g, N
    body_drag: np.ndarray            # (B,) 1/2 rho_f C_D A, kg/m
    body_inertia: np.ndarray         # (B,) rho_f V_b + A_b, the fluid inertia, kg
    body_mass: np.ndarray            # (B,) m_b + A_b, in the mass blocks, kg

    @property
    def n_points(self) -> int:
        """Return the number of points P."""
        return self.point_mass.size

    @property
    def n_masses(self) -> int:
        """Return the number of lumped masses M."""
        return self.mass_index.size

    @property
    def n_segments(self) -> int:
        """Return the number of segments, sum of n_alpha + 1."""
        return int(self.is_segment.sum())

    def segment_rows(self, line: int) -> slice:
        """Return the slice of the n + 1 rows (segments S_1..S_{n+1}) of ``line``."""
        start = int(self.attachment_index[line])
        return slice(start, start + int(self.masses_per_line[line]) + 1)


def _line_rows(line: LineConfig, density: float) -> dict:
    """Return the per-row arrays (n + 1,) of one line's segments (the layout's fields)."""
    length = line.segment_length
    area = math.pi / 4.0 * line.diameter**2
    volume = area * length
    left = np.full(line.masses + 1, 0.5)
    right = np.full(line.masses + 1, 0.5)
    if line.lumping == 'paper':
        left[0], right[0] = 0.0, 1.0
        left[-1], right[-1] = 1.0, 0.0
    return {
        'length': length,
        'stiffness': line.youngs_modulus * area / length,
        'damping': line.damping,
        'slack_damping': line.damping if line.slack_damping else 0.0,
        'volume': volume,
        'drag_tangential': 0.5 * density * math.pi * line.diameter * length
        * line.drag_tangential,
        'drag_normal': 0.5 * density * line.diameter * length * line.drag_normal,
        'inertia_normal': density * volume * line.added_mass_normal,
        'inertia_tangential': density * volume * line.added_mass_tangential,
        'to_left': left, 'to_right': right,
        'mass': line.mass_per_length * length,
    }


def mass_weights(line: LineConfig, density: float, gravity: float) -> tuple:
    """
    Return the net weights (n,) N and inertias (n,) kg of the lumped masses of ``line``.

    Bodies included; the inertia is the mass with the line's normal added mass and the
    bodies' added mass (the isotropic part of the mass blocks).
    """
    rows = _line_rows(line, density)
    mass = _lump(rows['mass'], rows['to_left'], rows['to_right'])
    volume = _lump(rows['volume'], rows['to_left'], rows['to_right'])
    added = _lump(rows['inertia_normal'], rows['to_left'], rows['to_right'])
    weight = (mass - density * volume)[1:-1] * gravity
    inertia = (mass + added)[1:-1]
    for body in line.bodies:
        weight[body.node - 1] += body.net_weight(density, gravity)
        inertia[body.node - 1] += body.mass + body.added_mass
    return weight, inertia


def build_layout(config: SystemConfig) -> LineLayout:
    """Pack the lines of ``config`` into one :class:`LineLayout`."""
    rho, g = config.water.density, config.water.gravity
    counts = np.array([line.masses for line in config.lines], dtype=np.int64)
    starts = np.cumsum(counts + 2) - (counts + 2)
    n_points = int((counts + 2).sum())
    rows = max(n_points - 1, 0)      # a buoy without lines: no points and no rows
    per_row = {key: np.zeros(rows) for key in (
        'length', 'stiffness', 'damping', 'slack_damping', 'volume', 'drag_tangential',
        'drag_normal', 'inertia_normal', 'inertia_tangential', 'to_left', 'to_right', 'mass')}
    is_segment = np.zeros(rows, dtype=bool)
    for line, start in zip(config.lines, starts):
        span = slice(start, start + line.masses + 1)
        is_segment[span] = True
        for key, value in _line_rows(line, rho).items():
            per_row[key][span] = value
    point_mass = _lump(per_row['mass'], per_row['to_left'], per_row['to_right'])[:n_points]
    point_volume = _lump(per_row['volume'], per_row['to_left'], per_row['to_right'])[:n_points]
    mass_index = np.concatenate([np.zeros(0, dtype=np.int64)] + [
        start + 1 + np.arange(n) for start, n in zip(starts, counts)])
    mass_line = np.repeat(np.arange(counts.size), counts)
    del per_row['mass']
    bodies = [(start + body.node, body) for line, start in zip(config.lines, starts)
              for body in line.bodies]
    return LineLayout(
        masses_per_line=counts.astype(np.int64), attachment_index=starts.astype(np.int64),
        end_index=(starts + counts + 1).astype(np.int64), mass_index=mass_index.astype(np.int64),
        mass_line=mass_line.astype(np.int64), is_segment=is_segment,
        attachment=np.array([line.attachment for line in config.lines],
                            dtype=float).reshape(-1, 3),
        point_mass=point_mass, point_weight=(point_mass - rho * point_volume) * g,
        line_length=np.array([line.segment_length.sum() for line in config.lines], float),
        body_point=np.array([point for point, _ in bodies], dtype=np.int64),
        body_weight=np.array([b.net_weight(rho, g) for _, b in bodies], float),
        body_drag=np.array([0.5 * rho * b.drag_area for _, b in bodies], float),
        body_inertia=np.array([rho * b.volume + b.added_mass for _, b in bodies], float),
        body_mass=np.array([b.mass + b.added_mass for _, b in bodies], float),
        **per_row)


def _lump(per_row: np.ndarray, to_left: np.ndarray, to_right: np.ndarray) -> np.ndarray:
    """Distribute a per-row quantity (P - 1,) onto the points (P,) with the lumping weights."""
    points = np.zeros(per_row.size + 1)
    points[:-1] += to_left * per_row
    points[1:] += to_right * per_row
    return points
