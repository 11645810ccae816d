"""
The assembled equations of motion of the buoy and its lines: eqs. (2.12)-(3.6), (9.1)-(9.27).

State vector ``y = [q, u]`` (9.26) with, in this order,

* ``q_B``: the buoy's orientation coordinates (4 Euler parameters ``[x, y, z, w]``, or the
  paper's 3 angles, eq. (2.5)) and ``OG . b_i`` (3), m;
* ``q_alpha``: ``P_0 P_j . b_i`` for every lumped mass of every line (2.8), m, shape
  (M, 3) flattened line after line;
* ``u_B``: ``omega . b_i`` (3), rad/s, and ``v^G . b_i`` (3), m/s (2.11);
* ``u_alpha``: ``v^{P_j} . b_i`` for every lumped mass (2.11), m/s, (M, 3) flattened.

Everything is in buoy-frame components, as in the paper; :mod:`outputs` converts to the
world frame.  The generalized speeds are absolute velocities, so the mass matrix [A^S]
(9.21) is block diagonal: a diagonal 6x6 block for the buoy (4.3), (8.12) and a 3x3 block
per lumped mass (4.6), (8.36), and (9.25) is solved block by block.  ``rhs`` is pure:
inputs (end-point motion, fluid field, external wrench) are set between calls.
"""

from dataclasses import dataclass
from typing import Callable, Optional, Sequence

import numpy as np

from buoy_mooring_ros.model import drag
from buoy_mooring_ros.model import fluid_inertia
from buoy_mooring_ros.model import gravity
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model import tension
from buoy_mooring_ros.model import vector
from buoy_mooring_ros.model.config import SystemConfig
from buoy_mooring_ros.model.layout import build_layout
from buoy_mooring_ros.model.waves import FluidField, WaveComponent

EndPointMotion = Callable[[float], tuple]
"""Prescribed motion of an end point: ``t (s) -> (position (3,), velocity (3,))``, world."""


@dataclass(frozen=True)
class LoadState:
    """
    Intermediate results of one evaluation, in the buoy frame (what outputs need).

    Shapes: P points, P - 1 rows, nu lines.
    """

    rotation: np.ndarray          # (3, 3) C = [N C B]
    points: np.ndarray            # (P, 3) OP . b_i, m (2.12)
    velocities: np.ndarray        # (P, 3) xi, m/s (7.1)
    tension: np.ndarray           # (P - 1,) B_k, N
    length: np.ndarray            # (P - 1,) Z_4,k, m
    point_forces: np.ndarray      # (P, 3) line loads on every point, N
    accelerations: np.ndarray     # (m,) du/dt of all generalized speeds


class MooringModel:
    """
    Buoy B and its lines as a first-order system ``dy/dt = rhs(t, y)``.

    Built from a :class:`~buoy_mooring_ros.model.config.SystemConfig`.  Inputs that may
    change during a run: :meth:`set_fluid`, :meth:`set_external_load`,
    :meth:`set_end_point`.
    """

    def __init__(self, config: SystemConfig) -> None:
        self.config = config
        self.layout = build_layout(config)
        water, buoy = config.water, config.buoy
        layout = self.layout
        self.angles = config.orientation_coordinates == 'angles'
        self.n_orientation = 3 if self.angles else 4
        self.n_masses = layout.n_masses
        self.n_q = self.n_orientation + 3 + 3 * self.n_masses
        self.n_u = 6 + 3 * self.n_masses
        self.size = self.n_q + self.n_u
        rho = water.density
        attachment_mass = layout.point_mass[layout.attachment_index]
        attachment = layout.attachment
        self.buoy_mass = buoy.mass + attachment_mass.sum()
        self.buoy_inertia = buoy.inertia + (
            attachment_mass[:, None] * ((attachment**2).sum(1)[:, None] - attachment**2)
        ).sum(0)
        self.buoy_translational_mass = self.buoy_mass + buoy.added_mass
        inertia = self.buoy_inertia
        self.buoy_gyroscopic = np.array([inertia[2] - inertia[1], inertia[0] - inertia[2],
                                         inertia[1] - inertia[0]])   # W_11..W_33 of (4.3)
        self.buoy_net_weight = (buoy.mass - rho * buoy.volume) * water.gravity
        self.buoy_fluid_inertia = rho * buoy.volume + buoy.added_mass
        self.buoy_drag_coefficient = 0.5 * rho * buoy.drag_area * buoy.drag_coefficient
        self.buoy_rotational_drag = (0.5 * rho * buoy.surface_area
                                     * buoy.rotational_drag_coefficient * buoy.radius**3)
        self.buoy_isotropic_drag = buoy.drag_model == 'isotropic'
        self.mass_blocks = fluid_inertia.mass_blocks(layout)
        self.mass_attachment = layout.attachment_index[layout.mass_line]
        self.fluid = FluidField.calm(water.depth, water.gravity)
        self.set_fluid(_fluid_from_config(config))
        self.set_external_load(config.external.force, config.external.torque,
                               config.external.frame)
        self._end_positions = np.array([line.end_point for line in config.lines], float)
        self._end_velocities = np.zeros_like(self._end_positions)
        self._end_motions: list = [None] * len(config.lines)

    # ----------------------------------------------------------------- inputs
    def set_fluid(self, fluid) -> None:
        """Set the fluid field (waves and current), an object like :class:`FluidField`."""
        self.fluid = fluid
        self._calm = getattr(fluid, 'is_calm', False)

    def set_external_load(self, force: Sequence[float], torque: Sequence[float],
                          frame: str = 'world') -> None:
        """Set F^0 (N) and T^0 (N m) at G, eqs. (8.42)-(8.47); ``frame`` world or buoy."""
        self._external = (np.array(force, float), np.array(torque, float), frame)

    def set_end_point(self, line: int, motion: Optional[EndPointMotion] = None,
                      position: Optional[Sequence[float]] = None) -> None:
        """Prescribe P_{n+1} of ``line``: a fixed ``position`` (m, world) or a ``motion``."""
        self._end_motions[line] = motion
        if position is not None:
            self._end_positions[line] = position
            self._end_velocities[line] = 0.0

    def end_points(self, t: float) -> tuple:
        """Return positions and velocities (nu, 3) of all end points at ``t``, world."""
        if not any(self._end_motions):
            return self._end_positions, self._end_velocities
        positions = self._end_positions.copy()
        velocities = self._end_velocities.copy()
        for i, motion in enumerate(self._end_motions):
            if motion is not None:
                positions[i], velocities[i] = motion(t)
        return positions, velocities

    # ------------------------------------------------------------ state layout
    def rotation_matrix(self, y: np.ndarray) -> np.ndarray:
        """Return C = [N C B] (3, 3) of state ``y``."""
        if self.angles:
            return rotation.matrix_from_angles(y[:3])
        return rotation.matrix_from_quaternion(y[:4])

    def split(self, y: np.ndarray) -> tuple:
        """Return views (q_orientation, OG_b (3,), q_lines (M, 3), u_B (6,), u_lines (M, 3))."""
        k, n_q = self.n_orientation, self.n_q
        return (y[:k], y[k:k + 3], y[k + 3:n_q].reshape(-1, 3), y[n_q:n_q + 6],
                y[n_q + 6:].reshape(-1, 3))

    def pack(self, rotation_matrix: np.ndarray, position: np.ndarray,
             points: np.ndarray, velocity: np.ndarray = None,
             angular_velocity: np.ndarray = None, velocities: np.ndarray = None
             ) -> np.ndarray:
        """
        Build a state from world-frame quantities.

        ``rotation_matrix`` (3, 3) C; ``position`` (3,) of G, m; ``points`` (M, 3) lumped
        mass positions, m; optional ``velocity`` (3,) of G, ``angular_velocity`` (3,)
        rad/s and ``velocities`` (M, 3) of the masses, all world frame.
        """
        c = rotation_matrix
        orientation = (rotation.angles_from_matrix(c) if self.angles
                       else rotation.quaternion_from_matrix(c))
        layout = self.layout
        attachment = position + layout.attachment @ c.T
        relative = (points - attachment[layout.mass_line]) @ c
        zero = np.zeros(3)
        u_b = np.concatenate([
            c.T @ (zero if angular_velocity is None else angular_velocity),
            c.T @ (zero if velocity is None else velocity)])
        u_lines = (np.zeros_like(points) if velocities is None else velocities @ c)
        return np.concatenate([orientation, c.T @ position, relative.ravel(), u_b,
                               u_lines.ravel()])

    def positions(self, og: np.ndarray, q_lines: np.ndarray, end_positions: np.ndarray,
                  c: np.ndarray) -> np.ndarray:
        """
        Return OP . b_i of all points (P, 3), m: eqs. (2.12)-(2.13).

        ``og`` (3,) and ``q_lines`` (M, 3) from :meth:`split`; ``end_positions`` (nu, 3)
        world frame; ``c`` (3, 3) the direction cosines.
        """
        layout = self.layout
        points = np.empty((layout.n_points, 3))
        attach = og + layout.attachment
        points[layout.attachment_index] = attach
        points[layout.mass_index] = attach[layout.mass_line] + q_lines
        points[layout.end_index] = end_positions @ c
        return points

    def initial_state(self) -> np.ndarray:
        """
        Return the paper's start: lines straight and unstretched from the buoy pose.

        The masses sit on the chord from each attachment P_0 to the end point, spaced in
        proportion to the unstretched segment lengths; everything at rest.
        """
        buoy = self.config.buoy
        c = rotation.matrix_from_quaternion(buoy.orientation)
        masses = []
        for i, line in enumerate(self.config.lines):
            start = buoy.position + c @ line.attachment
            fraction = np.cumsum(line.segment_length)[:-1] / line.segment_length.sum()
            masses.append(start + fraction[:, None] * (self._end_positions[i] - start))
        return self.pack(c, buoy.position, np.concatenate(masses))

    # ------------------------------------------------------------ evaluation
    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """Return dy/dt (size,) at time ``t`` (s): eqs. (3.1)-(3.3) and (9.25)."""
        return self.evaluate(t, y)[0]

    def evaluate(self, t: float, y: np.ndarray) -> tuple:
        """Return ``(dy/dt, LoadState)`` at time ``t`` (s) for state ``y``."""
        layout = self.layout
        c = self.rotation_matrix(y)
        orientation, og, q_lines, u_b, u_lines = self.split(y)
        omega, v = u_b[:3], u_b[3:]
        turn = vector.skew(omega).T             # r @ turn = omega x r
        up = c[2]

        # Positions (2.12)-(2.13) and velocities (7.1)-(7.3) of all points, buoy frame.
        end_positions, end_velocities = self.end_points(t)
        points = self.positions(og, q_lines, end_positions, c)
        velocities = np.empty_like(points)
        velocities[layout.attachment_index] = v + layout.attachment @ turn
        velocities[layout.mass_index] = u_lines
        velocities[layout.end_index] = end_velocities @ c

        chord, length, tangent = tension.segment_geometry(points)
        tensions, _, on_start = tension.axial_forces(layout, length, tangent, velocities)

        # Fluid velocity and acceleration at the segment midpoints and at G (7.23)-(7.28),
        # (8.9), (8.18): evaluated in the world frame, used in the buoy frame.  (Rows that
        # are not segments get them too; their coefficients are zero.)
        relative = 0.5 * (velocities[1:] + velocities[:-1])
        fluid_g = accel_g = np.zeros(3)
        if self._calm:
            distributed = np.zeros_like(relative)
        else:
            world = np.vstack([0.5 * (points[1:] + points[:-1]), og]) @ c.T
            u_world, a_world = self.fluid.kinematics(world, t)
            u_body, a_body = u_world @ c, a_world @ c
            relative -= u_body[:-1]
            fluid_g, accel_g = u_body[-1], a_body[-1]
            distributed = fluid_inertia.segment_fluid_inertia(
                layout, self.config.water.density, tangent, a_body[:-1])
        distributed += drag.segment_drag(layout, tangent, relative)

        # Line loads on every point: axial (6.4), (7.7); lumped distributed loads (7.17),
        # (8.19)-(8.21); gravity, buoyancy and seabed (5.3).
        forces = gravity.point_forces(layout, points, up, self.config.seabed_stiffness)
        forces[:-1] += on_start + layout.to_left[:, None] * distributed
        forces[1:] += layout.to_right[:, None] * distributed - on_start

        # Lumped masses: (m_j [I] + [Q]) (du/dt + omega x u) = F, (4.6), (8.41), (9.25).
        # omega x (OG, q_j) and omega x (v, u_j), one product each: these are contiguous
        # in the state (see :meth:`split`).
        turning_q = y[self.n_orientation:self.n_q].reshape(-1, 3) @ turn
        turning_u = y[self.n_q + 3:].reshape(-1, 3) @ turn
        u_lines_dot = (fluid_inertia.solve_masses(self.mass_blocks, tangent,
                                                  forces[layout.mass_index])
                       - turning_u[1:])

        # Buoy: line loads at P_0 (6.2), (7.6); (5.1); (7.12); (8.10); (8.45).
        at_attachment = forces[layout.attachment_index]
        force, torque = self.external_load(c)
        drag_torque, drag_force = drag.buoy_drag(
            v - fluid_g, omega, self.buoy_drag_coefficient, self.buoy_rotational_drag,
            self.buoy_isotropic_drag)
        force = (force + at_attachment.sum(0) + gravity.buoy_force(self.buoy_net_weight, up)
                 + drag_force + self.buoy_fluid_inertia * accel_g)
        torque = torque + vector.cross(layout.attachment, at_attachment).sum(0) + drag_torque
        omega_dot = (torque - self.buoy_gyroscopic
                     * np.array([omega[1] * omega[2], omega[2] * omega[0],
                                 omega[0] * omega[1]])) / self.buoy_inertia   # (4.2)-(4.4)
        v_dot = force / self.buoy_translational_mass - turning_u[0]     # (3.5), (8.11)

        # Kinematics (3.1)-(3.3).
        orientation_dot = (rotation.angle_rates(orientation, omega) if self.angles
                           else rotation.quaternion_rate(orientation, omega))
        og_dot = v - turning_q[0]
        q_lines_dot = u_lines - velocities[self.mass_attachment] - turning_q[1:]
        accelerations = np.concatenate([omega_dot, v_dot, u_lines_dot.ravel()])
        ydot = np.concatenate([orientation_dot, og_dot, q_lines_dot.ravel(), accelerations])
        return ydot, LoadState(c, points, velocities, tensions, length, forces, accelerations)

    def external_load(self, c: np.ndarray) -> tuple:
        """Return F^0 and T^0 (3,) in buoy components for orientation ``c`` (8.46)-(8.47)."""
        force, torque, frame = self._external
        if frame == 'world':
            return force @ c, torque @ c           # (8.46)-(8.47)
        return force, torque


def _fluid_from_config(config: SystemConfig):
    waves = config.waves
    return FluidField([WaveComponent(*row) for row in waves.components], waves.theory,
                      config.water.depth, config.water.gravity, config.current)


def degrees_of_freedom(model: MooringModel) -> int:
    """Return m = 6 + 3 sum(n_alpha), eq. (2.2)."""
    return 6 + 3 * model.n_masses
