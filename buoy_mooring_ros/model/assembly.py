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
per lumped mass (4.6), (8.36), and (9.25) is solved block by block.

Compiled form.  :func:`evaluate` is the right-hand side, a numba kernel over plain
arrays: the layout (:class:`~buoy_mooring_ros.model.layout.LineLayout`), the mass blocks
(:class:`~buoy_mooring_ros.model.fluid_inertia.MassBlocks`), the buoy's constants
(:class:`BuoyData`), the inputs that change during a run (:class:`Inputs`: external
wrench, end-point motions, the sea) and a :class:`Workspace` of scratch arrays that it
overwrites.  :func:`line_loads` is the one place where the line loads on the points and
their wrench on the buoy are summed; the static solve (:mod:`equilibrium`) calls it too.
:class:`MooringModel` is the Python face of all this: it builds the arrays from a
configuration and keeps the inputs; ``rhs`` is pure (inputs are set between calls).

(About 550 lines: the assembly of eqs. (9.1)-(9.27) and the arrays it works on; the load
groups themselves live in their own modules.)
"""

from typing import Dict, NamedTuple, Optional, Sequence

import numpy as np

from buoy_mooring_ros.model import drag
from buoy_mooring_ros.model import fluid_inertia
from buoy_mooring_ros.model import gravity
from buoy_mooring_ros.model import hydrostatics
from buoy_mooring_ros.model import parting
from buoy_mooring_ros.model import prescribed
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model import seabed
from buoy_mooring_ros.model import tension
from buoy_mooring_ros.model import trajectory
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model import winch
from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel
from buoy_mooring_ros.model.fluid_inertia import MassBlocks
from buoy_mooring_ros.model.layout import build_layout
from buoy_mooring_ros.model.layout import LineLayout
from buoy_mooring_ros.model.system import SystemConfig


class BuoyData(NamedTuple):
    """Constants of the buoy B and of the water it moves in (buoy frame, SI units)."""

    translational_mass: np.ndarray  # (3,) M_0 + attached line mass + [A] diagonal, kg (8.11)
    inertia: np.ndarray             # (3,) principal moments about G with the attachments, kg m^2
    net_weight: float               # (M_0 - rho_f V_0) g, N (5.1), fully submerged
    fluid_inertia: np.ndarray       # (3,) rho_f V_0 + [A] diagonal, kg (8.10), fully submerged
    mass: float                     # M_0, kg
    displaced_mass: float           # rho_f V_0, kg
    added_mass: np.ndarray          # (3,) [A] diagonal, kg (8.12), fully submerged
    gravity: float                  # g, m/s^2
    still_level: float              # h: the still water level above the seabed, m
    shape: int                      # hydrostatics.SPHERE or CYLINDER
    radius: float                   # R of the shape, m
    half_height: float              # H / 2 of a cylinder, m
    shape_offset: np.ndarray        # (3,) the shape's centre from G, B, m
    drag_coefficient: np.ndarray    # (3,) 1/2 rho_f A^(i) C_D^(i), kg/m (7.12)
    rotational_drag: float          # 1/2 rho_f A_B C_omega R_B^3, kg m^2 (7.8)
    isotropic_drag: bool            # drag on |V| V instead of axis by axis
    angles: bool                    # orientation by the 1-2-3 angles, else Euler parameters
    seabed_stiffness: float         # k_E, N/m (5.3)
    seabed_friction: np.ndarray     # (4,) mu_T, mu_A, c_v N s/m, static scale (seabed.py)
    seabed_damping: float           # c_E, N s/m (seabed.py)
    density: float                  # rho_f, kg/m^3


class Inputs(NamedTuple):
    """Inputs of the right-hand side that may change between calls (world frame, SI)."""

    force: np.ndarray           # (3,) external force F^0 at G, N (8.42)
    torque: np.ndarray          # (3,) external torque T^0, N m (8.45)
    world_load: bool            # force and torque in world components (else buoy)
    end_position: np.ndarray    # (nu, 3) end point P_{n+1} at its first knot, m
    end_times: np.ndarray       # (nu, K) knot times of each end point's motion, s
    end_velocities: np.ndarray  # (nu, K, 3) knot velocities, m/s
    end_knots: np.ndarray       # (nu,) number of knots in use (>= 1)
    sea: waves.Sea              # waves and current
    winches: np.ndarray         # (nu, 4) length ramps (L_a m, t_a s, rate m/s, t_b s), winch.py
    buoy_motion: prescribed.Motion  # the host-driven buoy's motion (inactive: free buoy)
    wave_scratch: np.ndarray    # (waves.scratch_size(sea),) scratch of waves.write_kinematics


class Workspace(NamedTuple):
    """
    Scratch arrays of one model's evaluation (overwritten by every call).

    P points, R = P - 1 rows (none without lines, when P = 0), B point bodies.
    """

    points: np.ndarray          # (P, 3) OP . b_i, m (2.12)
    velocities: np.ndarray      # (P, 3) xi, m/s (7.1)
    length: np.ndarray          # (P - 1,) Z_4,k, m
    tangent: np.ndarray         # (P - 1, 3) t_k
    tension: np.ndarray         # (P - 1,) B_k, N
    on_start: np.ndarray        # (P - 1, 3) axial force of S_k on P_{k-1}, N
    fluid_velocity: np.ndarray  # (P - 1, 3) fluid velocity at the row midpoints, m/s
    fluid_accel: np.ndarray     # (P - 1, 3) fluid acceleration there, m/s^2
    relative: np.ndarray        # (P - 1, 3) midpoint velocity relative to the fluid, m/s
    distributed: np.ndarray     # (P - 1, 3) drag and fluid inertia of each row, N
    forces: np.ndarray          # (P, 3) line loads on every point, N
    world: np.ndarray           # (R + 1 + B, 3) the R row midpoints, G and the bodies, world, m
    world_velocity: np.ndarray  # (R + 1 + B, 3) fluid velocity there, m/s
    world_accel: np.ndarray     # (R + 1 + B, 3) fluid acceleration there, m/s^2
    body_fluid: np.ndarray      # (B, 6) fluid velocity (m/s) and acceleration (m/s^2) at
    #                             the point bodies, in the frame of the line loads
    ends: np.ndarray            # (nu, 6) end-point positions (m) and velocities (m/s), world
    mass_accel: np.ndarray      # (M, 3) (m_j I + Q_j)^-1 F_j, m/s^2
    wrench: np.ndarray          # (6,) lines' force and moment about G on the buoy, N, N m
    buoy: np.ndarray            # (BUOY_SIZE,) the buoy's loads and fluid at G (BUOY_*)
    scaled: winch.Scaled        # layout, mass blocks and buoy masses at the present lengths
    frame: np.ndarray           # (3, 3) C = [N C B] of the state (rotation.py)


# Offsets into Workspace.buoy, each of a 3-vector (buoy frame) but the last:
BUOY_FORCE = 0              # the buoy's own force at G (buoy_loads), N
BUOY_TORQUE = 3             # its own torque, N m
BUOY_FLUID_VELOCITY = 6     # the fluid velocity U_F at G, m/s
BUOY_FLUID_ACCEL = 9        # the fluid acceleration a_F at G, m/s^2
BUOY_RELATIVE = 12          # v^P - U_F, m/s (P: hydrostatics.submerged; G when submerged)
BUOY_WET = 15               # (hydrostatics.WET_SIZE,) the wetted part (hydrostatics.py)
BUOY_LEVEL = 25             # (1,) the free surface's elevation above G's foot, m
BUOY_SCRATCH = 26           # (9,) scratch of buoy_loads and prescribed.buoy_rows
BUOY_SIZE = 35
LOAD_SCRATCH = BUOY_SIZE - BUOY_SCRATCH     # 9: buoy_loads' scratch


@helper(counted=False)
def add_body_loads(layout: LineLayout, velocities: np.ndarray, up: np.ndarray,
                   fluid: np.ndarray, forces: np.ndarray) -> None:
    """
    Add the point bodies' loads to ``forces`` (P, 3), N: the Morison loads of a small body.

    Net weight -(m_b - rho_f V_b) g N_3 (as (5.1) for the buoy), isotropic drag
    -1/2 rho_f C_D A |V| V on the velocity relative to the fluid, and the fluid inertia
    (rho_f V_b + A_b) a_F (as (8.10)); its added mass is in the mass blocks.  ``fluid``
    (B, 6) the fluid velocity and acceleration at the bodies, ``velocities`` (P, 3) and
    ``up`` (N_3) in the same frame.
    """
    for b in range(layout.body_point.size):
        p = layout.body_point[b]
        r0 = velocities[p, 0] - fluid[b, 0]
        r1 = velocities[p, 1] - fluid[b, 1]
        r2 = velocities[p, 2] - fluid[b, 2]
        drag = layout.body_drag[b] * np.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
        inertia = layout.body_inertia[b]
        weight = layout.body_weight[b]
        forces[p, 0] += inertia * fluid[b, 3] - drag * r0 - weight * up[0]
        forces[p, 1] += inertia * fluid[b, 4] - drag * r1 - weight * up[1]
        forces[p, 2] += inertia * fluid[b, 5] - drag * r2 - weight * up[2]


@kernel(counted=False)
def line_loads(layout: LineLayout, points: np.ndarray, velocities: np.ndarray,
               up: np.ndarray, arms: np.ndarray, density: float, seabed_stiffness: float,
               seabed_friction: np.ndarray, seabed_damping: float, work: Workspace) -> None:
    """
    Sum the line loads on every point and their wrench on the buoy, in any one frame.

    Axial tension and damping (6.4), (7.7) (:func:`tension.axial_forces`); segment drag
    (7.16) on the midpoint velocity relative to ``work.fluid_velocity`` and fluid inertia
    (8.16) from ``work.fluid_accel``, lumped by the layout's weights (7.17), (8.19)-(8.21);
    gravity, buoyancy and seabed (5.3), seabed friction and damping (:mod:`seabed`, not
    in the paper); the point bodies' weight, drag and fluid inertia on the fluid of
    ``work.body_fluid`` (:func:`add_body_loads`).  Writes ``work.length``, ``tangent``,
    ``tension``, ``on_start``, ``distributed``, ``forces`` (P, 3) N, and ``work.wrench``
    (6,): the sum of the forces at the attachments P_0 (6.2), (7.6) and their moment about
    G (N m) with lever ``arms`` (nu, 3) m, G to P_0.

    ``points``, ``velocities`` (P, 3), ``up`` (N_3), ``arms`` and the fluid arrays in one
    frame; ``density`` rho_f kg/m^3, ``seabed_stiffness`` k_E N/m, ``seabed_friction``
    (4,) the friction's coefficients (:func:`seabed.add_friction`), ``seabed_damping``
    c_E N s/m.
    """
    tension.segment_geometry(points, work.length, work.tangent)
    tension.axial_forces(layout.length, layout.stiffness, layout.damping,
                         layout.slack_damping, velocities, work.length, work.tangent,
                         work.tension, work.on_start)
    distributed = work.distributed
    for r in range(distributed.shape[0]):
        for d in range(3):
            distributed[r, d] = 0.0
            work.relative[r, d] = (0.5 * (velocities[r + 1, d] + velocities[r, d])
                                   - work.fluid_velocity[r, d])
    fluid_inertia.add_segment_fluid_inertia(layout.volume, layout.inertia_normal,
                                            layout.inertia_tangential, density, work.tangent,
                                            work.fluid_accel, distributed)
    drag.add_segment_drag(layout.drag_tangential, layout.drag_normal, work.tangent,
                          work.relative, distributed)
    forces = work.forces
    gravity.point_forces(layout.point_weight, layout.mass_index, points, up, seabed_stiffness,
                         forces)
    seabed.add_friction(layout.mass_index, points, velocities, up, seabed_stiffness,
                        seabed_friction, forces)
    seabed.add_damping(layout.mass_index, points, velocities, up, seabed_damping, forces)
    add_body_loads(layout, velocities, up, work.body_fluid, forces)
    for r in range(distributed.shape[0]):
        left, right = layout.to_left[r], layout.to_right[r]
        for d in range(3):
            forces[r, d] += work.on_start[r, d] + left * distributed[r, d]
            forces[r + 1, d] += right * distributed[r, d] - work.on_start[r, d]
    wrench = work.wrench
    wrench[:] = 0.0
    for line in range(arms.shape[0]):
        f = forces[layout.attachment_index[line]]
        p = arms[line]
        for d in range(3):
            wrench[d] += f[d]
        wrench[3] += p[1] * f[2] - p[2] * f[1]
        wrench[4] += p[2] * f[0] - p[0] * f[2]
        wrench[5] += p[0] * f[1] - p[1] * f[0]


@kernel(counted=False)
def buoy_loads(buoy: BuoyData, inputs: Inputs, c: np.ndarray, relative_velocity: np.ndarray,
               omega: np.ndarray, fluid_accel: np.ndarray, wet: np.ndarray,
               force: np.ndarray, torque: np.ndarray, scratch: np.ndarray) -> None:
    """
    Write the buoy's own loads at G, buoy frame: force (3,) N and torque (3,) N m.

    External wrench (8.45)-(8.47), weight and buoyancy (5.1), drag (7.8)-(7.12) on
    ``relative_velocity`` v^G - U_F (3,) m/s and ``omega`` (3,) rad/s, fluid inertia
    ``(rho_f V_0 + [A]) a_F`` (8.10) of ``fluid_accel`` (3,) m/s^2; all in buoy components,
    ``c`` (3, 3) = [N C B].  Each acts on the wetted part ``wet`` of
    :func:`hydrostatics.submerged` (f = 1: the paper's loads): the buoyancy f rho_f V_0 g
    at the centre of buoyancy, the fluid inertia times f and the drag on the wetted areas
    at the point P (``relative_velocity`` is P's; the moments about G of both), the weight
    at G.  ``scratch``
    (:data:`LOAD_SCRATCH`,) is overwritten.
    """
    drag_torque, drag_force, coefficient = scratch[:3], scratch[3:6], scratch[6:9]
    fraction = wet[0]
    for d in range(3):
        coefficient[d] = buoy.drag_coefficient[d] * wet[4 + d]
    drag.buoy_drag(relative_velocity, omega, coefficient, buoy.rotational_drag * fraction,
                   buoy.isotropic_drag, drag_torque, drag_force)
    buoyancy = fraction * buoy.displaced_mass
    net_weight = (buoy.mass - buoyancy) * buoy.gravity
    for d in range(3):
        if inputs.world_load:       # (8.46)-(8.47): world components to buoy ones
            external_force = (inputs.force[0] * c[0, d] + inputs.force[1] * c[1, d]
                              + inputs.force[2] * c[2, d])
            external_torque = (inputs.torque[0] * c[0, d] + inputs.torque[1] * c[1, d]
                               + inputs.torque[2] * c[2, d])
        else:
            external_force, external_torque = inputs.force[d], inputs.torque[d]
        force[d] = (external_force - net_weight * c[2, d] + drag_force[d]
                    + fraction * buoy.fluid_inertia[d] * fluid_accel[d])
        torque[d] = external_torque + drag_torque[d]
    arm, point = wet[1:4], wet[7:10]    # C_B - G for the buoyancy, P - G for the rest
    if arm[0] != 0.0 or arm[1] != 0.0 or arm[2] != 0.0:
        lift = buoyancy * buoy.gravity
        torque[0] += lift * (arm[1] * c[2, 2] - arm[2] * c[2, 1])
        torque[1] += lift * (arm[2] * c[2, 0] - arm[0] * c[2, 2])
        torque[2] += lift * (arm[0] * c[2, 1] - arm[1] * c[2, 0])
    if point[0] != 0.0 or point[1] != 0.0 or point[2] != 0.0:
        fluid = scratch[6:9]        # drag and fluid inertia (the coefficients are done)
        for d in range(3):
            fluid[d] = drag_force[d] + fraction * buoy.fluid_inertia[d] * fluid_accel[d]
        torque[0] += point[1] * fluid[2] - point[2] * fluid[1]
        torque[1] += point[2] * fluid[0] - point[0] * fluid[2]
        torque[2] += point[0] * fluid[1] - point[1] * fluid[0]


@helper(counted=False)
def wetted_part(buoy: BuoyData, inputs: Inputs, c: np.ndarray, og: np.ndarray, t: float,
                foot: np.ndarray, elevation: np.ndarray, wet: np.ndarray) -> None:
    """
    Write the buoy's wetted part at ``t`` (s) into ``wet``: :func:`hydrostatics.submerged`.

    The free surface is the still water level plus the waves' elevation above G, which
    is evaluated only where the buoy's top may reach the lowest trough (``sea.crest``
    below the still water level): deeper, it is wholly wet under any wave, as at the
    still level.  ``foot`` (1, 3) and ``elevation`` (1,) are scratch (G in N, m; eta, m),
    and so is ``inputs.wave_scratch``, which the kinematics take after it.
    """
    level = buoy.still_level
    top = hydrostatics.half_extent(buoy.shape, buoy.radius, buoy.half_height, abs(c[2, 2]))
    for d in range(3):
        top += c[2, d] * (og[d] + buoy.shape_offset[d])
    if not inputs.sea.calm and top > level - inputs.sea.crest:
        for d in range(3):
            foot[0, d] = c[d, 0] * og[0] + c[d, 1] * og[1] + c[d, 2] * og[2]
        waves.write_elevation(inputs.sea, foot, t, elevation, inputs.wave_scratch)
        level += elevation[0]
    hydrostatics.submerged(buoy.shape, buoy.radius, buoy.half_height, buoy.shape_offset, c,
                           og, level, wet)


@kernel(counted=False)
def end_points(inputs: Inputs, t: float, ends: np.ndarray) -> None:
    """Write the end points' positions (m) and velocities (m/s) at ``t`` (s), (nu, 6), world."""
    for line in range(ends.shape[0]):
        trajectory.motion_at(inputs.end_position[line], inputs.end_times[line],
                             inputs.end_velocities[line], inputs.end_knots[line], t,
                             ends[line])


@helper(counted=False)
def point_positions(y: np.ndarray, layout: LineLayout, c: np.ndarray, k: int,
                    ends: np.ndarray, points: np.ndarray) -> None:
    """
    Write OP . b_i of all points into ``points`` (P, 3), m: eqs. (2.12)-(2.13).

    ``y`` the state (orientation coordinates of length ``k`` first), ``c`` (3, 3) its
    direction cosines, ``ends`` (nu, >= 3) the end points' world positions, m.
    """
    og = y[k:k + 3]
    j = 0
    for line in range(layout.attachment_index.size):
        start = layout.attachment_index[line]
        p = layout.attachment[line]
        for d in range(3):
            points[start, d] = og[d] + p[d]
        for i in range(layout.masses_per_line[line]):
            iq = k + 3 + 3 * j
            for d in range(3):
                points[start + 1 + i, d] = points[start, d] + y[iq + d]
            j += 1
        e = ends[line]
        end = layout.end_index[line]
        for d in range(3):          # world to buoy components: C^T x
            points[end, d] = e[0] * c[0, d] + e[1] * c[1, d] + e[2] * c[2, d]


@helper(counted=False)
def present_lengths(layout: LineLayout, blocks: MassBlocks, buoy: BuoyData, inputs: Inputs,
                    t: float, work: Workspace) -> None:
    """Write the layout, blocks and buoy masses at the winches' lengths at ``t`` (s)."""
    winch.scale_lines(layout, blocks, buoy.translational_mass, buoy.inertia, inputs.winches,
                      t, work.scaled)


@kernel(counted=False)
def evaluate(t: float, y: np.ndarray, base_layout: LineLayout, base_blocks: MassBlocks,
             buoy: BuoyData, inputs: Inputs, ydot: np.ndarray, work: Workspace) -> None:
    """
    Write dy/dt of state ``y`` at time ``t`` (s) into ``ydot``: eqs. (3.1)-(3.3), (9.25).

    ``base_layout`` and ``base_blocks`` are at the configured line lengths; the winches'
    present lengths are applied first (:mod:`winch`, ``work.scaled``).  Everything else
    it computes (points, tensions, line loads) is left in ``work``.  A prescribed buoy
    (``inputs.buoy_motion``, :mod:`prescribed`) is taken where its motion is at ``t``.
    """
    if inputs.buoy_motion.active:      # host-driven buoy
        prescribed.write_on_motion(inputs.buoy_motion, t, y, buoy.angles)
        y = inputs.buoy_motion.state
    present_lengths(base_layout, base_blocks, buoy, inputs, t, work)
    layout, blocks = work.scaled.layout, work.scaled.blocks
    buoy_mass = work.scaled.buoy_mass
    k = 3 if buoy.angles else 4
    n_masses = layout.mass_index.size
    n_q = k + 3 + 3 * n_masses
    c = work.frame
    rotation.write_orientation_matrix(y[:k], buoy.angles, c)
    up = c[2]
    omega, v = y[n_q:n_q + 3], y[n_q + 3:n_q + 6]
    og = y[k:k + 3]
    points, velocities = work.points, work.velocities

    # Positions (2.12)-(2.13) and velocities (7.1)-(7.3) of all points, buoy frame.
    end_points(inputs, t, work.ends)
    point_positions(y, layout, c, k, work.ends, points)
    for line in range(layout.attachment_index.size):
        start = layout.attachment_index[line]
        p = layout.attachment[line]
        velocities[start, 0] = v[0] + omega[1] * p[2] - omega[2] * p[1]
        velocities[start, 1] = v[1] + omega[2] * p[0] - omega[0] * p[2]
        velocities[start, 2] = v[2] + omega[0] * p[1] - omega[1] * p[0]
        e = work.ends[line]
        end = layout.end_index[line]
        for d in range(3):          # world to buoy components: C^T x
            velocities[end, d] = e[3] * c[0, d] + e[4] * c[1, d] + e[5] * c[2, d]
    for j in range(n_masses):
        iu = n_q + 6 + 3 * j
        for d in range(3):
            velocities[layout.mass_index[j], d] = y[iu + d]

    # Fluid velocity and acceleration at the row midpoints, at G and at the point bodies
    # (7.23)-(7.28), (8.9), (8.18): evaluated in the world frame, used in the buoy frame.
    # (Rows that are not segments get them too; their coefficients are zero.)
    n_rows = layout.length.size
    fluid_g = work.buoy[BUOY_FLUID_VELOCITY:BUOY_FLUID_VELOCITY + 3]
    accel_g = work.buoy[BUOY_FLUID_ACCEL:BUOY_FLUID_ACCEL + 3]
    wet = work.buoy[BUOY_WET:BUOY_WET + hydrostatics.WET_SIZE]
    wetted_part(buoy, inputs, c, og, t, work.world[n_rows:n_rows + 1],
                work.buoy[BUOY_LEVEL:BUOY_LEVEL + 1], wet)
    for d in range(3):              # the added mass of the wetted part only
        buoy_mass[6 + d] -= (1.0 - wet[0]) * buoy.added_mass[d]
    if inputs.sea.calm:
        work.fluid_velocity[:] = 0.0
        work.fluid_accel[:] = 0.0
        work.body_fluid[:] = 0.0
        fluid_g[:] = 0.0
        accel_g[:] = 0.0
    else:
        world = work.world
        for r in range(world.shape[0]):
            for d in range(3):
                if r < n_rows:
                    world[r, d] = 0.5 * (c[d, 0] * (points[r, 0] + points[r + 1, 0])
                                         + c[d, 1] * (points[r, 1] + points[r + 1, 1])
                                         + c[d, 2] * (points[r, 2] + points[r + 1, 2]))
                elif r == n_rows:   # the centre of buoyancy (G when fully submerged)
                    world[r, d] = (c[d, 0] * (og[0] + wet[1]) + c[d, 1] * (og[1] + wet[2])
                                   + c[d, 2] * (og[2] + wet[3]))
                else:
                    p = layout.body_point[r - n_rows - 1]
                    world[r, d] = (c[d, 0] * points[p, 0] + c[d, 1] * points[p, 1]
                                   + c[d, 2] * points[p, 2])
        waves.write_kinematics(inputs.sea, world, t, work.world_velocity,
                               work.world_accel, inputs.wave_scratch)
        wu, wa = work.world_velocity, work.world_accel
        for r in range(world.shape[0]):
            for d in range(3):
                u_b = wu[r, 0] * c[0, d] + wu[r, 1] * c[1, d] + wu[r, 2] * c[2, d]
                a_b = wa[r, 0] * c[0, d] + wa[r, 1] * c[1, d] + wa[r, 2] * c[2, d]
                if r < n_rows:
                    work.fluid_velocity[r, d], work.fluid_accel[r, d] = u_b, a_b
                elif r == n_rows:
                    fluid_g[d], accel_g[d] = u_b, a_b
                else:
                    work.body_fluid[r - n_rows - 1, d] = u_b
                    work.body_fluid[r - n_rows - 1, 3 + d] = a_b

    # Line loads on every point and on the buoy (6.2)-(8.21), (5.3).
    line_loads(layout, points, velocities, up, layout.attachment, buoy.density,
               buoy.seabed_stiffness, buoy.seabed_friction, buoy.seabed_damping, work)

    # Lumped masses: (m_j [I] + [Q]) (du/dt + omega x u) = F, (4.6), (8.41), (9.25), and
    # their kinematics dq_j/dt = u_j - v^{P_0} - omega x q_j (3.3).
    fluid_inertia.solve_masses(blocks, work.tangent, work.forces, layout.mass_index,
                               work.mass_accel)
    for j in range(n_masses):
        iq, iu = k + 3 + 3 * j, n_q + 6 + 3 * j
        attach = velocities[layout.attachment_index[layout.mass_line[j]]]
        q0, q1, q2 = y[iq], y[iq + 1], y[iq + 2]
        u0, u1, u2 = y[iu], y[iu + 1], y[iu + 2]
        ydot[iq] = u0 - attach[0] - (omega[1] * q2 - omega[2] * q1)
        ydot[iq + 1] = u1 - attach[1] - (omega[2] * q0 - omega[0] * q2)
        ydot[iq + 2] = u2 - attach[2] - (omega[0] * q1 - omega[1] * q0)
        ydot[iu] = work.mass_accel[j, 0] - (omega[1] * u2 - omega[2] * u1)
        ydot[iu + 1] = work.mass_accel[j, 1] - (omega[2] * u0 - omega[0] * u2)
        ydot[iu + 2] = work.mass_accel[j, 2] - (omega[0] * u1 - omega[1] * u0)

    # Buoy: line loads at P_0 (6.2), (7.6); (5.1); (7.12); (8.10); (8.45); Euler's
    # equations (4.2)-(4.4) and (3.5), (8.11).
    force = work.buoy[BUOY_FORCE:BUOY_FORCE + 3]
    torque = work.buoy[BUOY_TORQUE:BUOY_TORQUE + 3]
    relative = work.buoy[BUOY_RELATIVE:BUOY_RELATIVE + 3]
    scratch = work.buoy[BUOY_SCRATCH:BUOY_SIZE]
    point = wet[7:10]               # where drag and fluid inertia act (G when submerged)
    for d in range(3):
        relative[d] = v[d] - fluid_g[d]
    if point[0] != 0.0 or point[1] != 0.0 or point[2] != 0.0:     # v^P = v^G + omega x GP
        relative[0] += omega[1] * point[2] - omega[2] * point[1]
        relative[1] += omega[2] * point[0] - omega[0] * point[2]
        relative[2] += omega[0] * point[1] - omega[1] * point[0]
    buoy_loads(buoy, inputs, c, relative, omega, accel_g, wet, force, torque, scratch)
    gyro = (omega[1] * omega[2], omega[2] * omega[0], omega[0] * omega[1])
    turning = (omega[1] * v[2] - omega[2] * v[1], omega[2] * v[0] - omega[0] * v[2],
               omega[0] * v[1] - omega[1] * v[0])
    for d in range(3):
        ydot[n_q + d] = ((torque[d] + work.wrench[3 + d] - buoy_mass[3 + d] * gyro[d])
                         / buoy_mass[d])
        ydot[n_q + 3 + d] = (force[d] + work.wrench[d]) / buoy_mass[6 + d] - turning[d]
    if inputs.buoy_motion.active:   # host-driven buoy (3.5): prescribed.py
        prescribed.buoy_rows(inputs.buoy_motion, t, c, omega, v, ydot[n_q:n_q + 6],
                             scratch)

    # Kinematics of the buoy (3.1)-(3.2).
    if buoy.angles:
        rotation.angle_rates(y[:3], omega, ydot[:3])
    else:
        rotation.quaternion_rate(y[:4], omega, ydot[:4])
    ydot[k] = v[0] - (omega[1] * og[2] - omega[2] * og[1])
    ydot[k + 1] = v[1] - (omega[2] * og[0] - omega[0] * og[2])
    ydot[k + 2] = v[2] - (omega[0] * og[1] - omega[1] * og[0])


def workspace(layout: LineLayout, blocks: MassBlocks) -> Workspace:
    """Return fresh scratch arrays for a model of ``layout`` and mass ``blocks``."""
    n_points, n_lines = layout.n_points, layout.attachment_index.size
    n_bodies = layout.body_point.size
    rows = layout.length.size
    return Workspace(
        points=np.zeros((n_points, 3)), velocities=np.zeros((n_points, 3)),
        length=np.zeros(rows), tangent=np.zeros((rows, 3)), tension=np.zeros(rows),
        on_start=np.zeros((rows, 3)), fluid_velocity=np.zeros((rows, 3)),
        fluid_accel=np.zeros((rows, 3)), relative=np.zeros((rows, 3)),
        distributed=np.zeros((rows, 3)),
        forces=np.zeros((n_points, 3)), world=np.zeros((rows + 1 + n_bodies, 3)),
        world_velocity=np.zeros((rows + 1 + n_bodies, 3)),
        world_accel=np.zeros((rows + 1 + n_bodies, 3)), body_fluid=np.zeros((n_bodies, 6)),
        ends=np.zeros((n_lines, 6)), mass_accel=np.zeros((layout.n_masses, 3)),
        wrench=np.zeros(6), buoy=np.zeros(BUOY_SIZE), scaled=winch.scratch(layout, blocks),
        frame=np.zeros((3, 3)))


class MooringModel:
    """
    Buoy B and its lines as a first-order system ``dy/dt = rhs(t, y)``.

    Built from a :class:`~buoy_mooring_ros.model.system.SystemConfig`.  Inputs that may
    change during a run: :meth:`set_fluid`, :meth:`set_external_load`,
    :meth:`set_end_point`; :attr:`inputs` is their compiled form.
    """

    def __init__(self, config: SystemConfig) -> None:
        self.config = config
        self.layout = build_layout(config)
        self.line_names = tuple(line.name for line in config.lines)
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
        inertia = buoy.inertia + (
            attachment_mass[:, None] * ((attachment**2).sum(1)[:, None] - attachment**2)
        ).sum(0)
        self.buoy = BuoyData(
            translational_mass=np.broadcast_to(self.buoy_mass + buoy.added_mass, 3).astype(float),
            inertia=np.asarray(inertia, float),
            net_weight=float((buoy.mass - rho * buoy.volume) * water.gravity),
            fluid_inertia=np.broadcast_to(rho * buoy.volume + buoy.added_mass, 3).astype(float),
            mass=float(buoy.mass), displaced_mass=float(rho * buoy.volume),
            added_mass=np.broadcast_to(buoy.added_mass, 3).astype(float),
            gravity=float(water.gravity), still_level=float(water.depth),
            shape=hydrostatics.SHAPES[buoy.shape], radius=float(buoy.radius),
            half_height=0.5 * float(buoy.height),
            shape_offset=np.asarray(buoy.shape_offset, float).copy(),
            drag_coefficient=np.broadcast_to(
                0.5 * rho * buoy.drag_area * buoy.drag_coefficient, 3).astype(float),
            rotational_drag=float(0.5 * rho * buoy.surface_area
                                  * buoy.rotational_drag_coefficient * buoy.radius**3),
            isotropic_drag=buoy.drag_model == 'isotropic', angles=self.angles,
            seabed_stiffness=float(config.seabed_stiffness),
            seabed_friction=np.array(config.seabed_friction.coefficients, float),
            seabed_damping=float(config.seabed_damping),
            density=float(rho))
        self.mass_blocks = fluid_inertia.mass_blocks(layout)
        self.work = workspace(layout, self.mass_blocks)
        self._inputs: Optional[Inputs] = None
        self.fluid = None
        self.set_fluid(config.sea.field(water))
        self.set_external_load(config.external.force, config.external.torque,
                               config.external.frame)
        self._end_positions = np.array([line.end_point for line in config.lines],
                                       float).reshape(-1, 3)
        self._end_motions: list = [None] * len(config.lines)
        self._winch_ramps = np.array([unit.ramp for unit in winch.start(config.lines)],
                                     float).reshape(-1, 4)
        self._motion_scratch = prescribed.free(self.size)
        self._buoy_motion = self._motion_scratch
        self._rigged = {name: getattr(layout, name).copy() for name in parting.PARTED_ROWS}
        self.parts: Dict[int, parting.Part] = {}
        """The lines parted so far: {line index: :class:`~parting.Part`}."""

    # ----------------------------------------------------------------- inputs
    def set_fluid(self, fluid) -> None:
        """Set the fluid field (waves and current): an object with a ``sea`` (waves.Sea)."""
        self.fluid = fluid
        self._inputs = None

    def set_external_load(self, force: Sequence[float], torque: Sequence[float],
                          frame: str = 'world') -> None:
        """Set F^0 (N) and T^0 (N m) at G, eqs. (8.42)-(8.47); ``frame`` world or buoy."""
        self._external = (np.array(force, float), np.array(torque, float), frame)
        self._inputs = None

    def set_end_point(self, line: int, motion=None,
                      position: Optional[Sequence[float]] = None) -> None:
        """
        Prescribe P_{n+1} of ``line``: a fixed ``position`` (m, world) or a ``motion``.

        ``motion`` is a :class:`~buoy_mooring_ros.model.trajectory.Trajectory` or an
        object with one in its ``trajectory`` attribute (an ``EndPointTracker``, which
        the model reads again on every call of this method).
        """
        self._end_motions[line] = motion
        if position is not None:
            self._end_positions[line] = position
        self._inputs = None

    def set_winch(self, line: int, ramp: Sequence[float]) -> None:
        """Set the length ramp (L_a m, t_a s, rate m/s, t_b s) of ``line`` (:mod:`winch`)."""
        self._winch_ramps[line] = ramp
        self._inputs = None

    def set_buoy_motion(self, motion: Optional[prescribed.Motion] = None) -> None:
        """Prescribe the buoy's ``motion`` (:mod:`prescribed`); None: the buoy is free."""
        scratch = self._motion_scratch
        self._buoy_motion = scratch if motion is None else motion._replace(
            state=scratch.state, rates=scratch.rates, frames=scratch.frames)
        self._inputs = None

    def part(self, line: int, part: parting.Part) -> None:
        """Part ``line`` at ``part.segment`` (:mod:`parting`); a parted line stays as it is."""
        if line not in self.parts:
            parting.part_segment(self.layout, line, part.segment)
            self.parts[line] = part
            self._mass_blocks_again()

    def rig(self) -> None:
        """Re-rig every parted line: its segments as configured again."""
        for name, rigged in self._rigged.items():
            getattr(self.layout, name)[:] = rigged
        self.parts.clear()
        self._mass_blocks_again()

    def _mass_blocks_again(self) -> None:
        """
        Recompute the mass blocks of the present layout, in place (the kernels hold them).

        The configured arrays have changed: the winches' scaled copies of them
        (``work.scaled``) are marked to be written again (:func:`winch.rescale_all`).
        """
        for name, value in fluid_inertia.mass_blocks(self.layout)._asdict().items():
            getattr(self.mass_blocks, name)[:] = value
        winch.rescale_all(self.work.scaled)

    def line_lengths(self, t: float) -> np.ndarray:
        """Return the unstretched lengths (nu,) m of all lines at ``t`` (s)."""
        return winch.lengths_at(self._winch_ramps, float(t))

    def layout_at(self, t: float) -> LineLayout:
        """Return the layout at the lengths at ``t`` (s): arrays of ``work``, overwritten."""
        winch.scale(self.layout, self.mass_blocks, self.buoy.translational_mass,
                    self.buoy.inertia, self.inputs.winches, float(t), self.work.scaled)
        return self.work.scaled.layout

    @property
    def inputs(self) -> Inputs:
        """Return the compiled inputs, built again after any of the setters."""
        if self._inputs is None:
            self._inputs = self._build_inputs()
        return self._inputs

    def _build_inputs(self) -> Inputs:
        motions = [getattr(m, 'trajectory', m) if m is not None
                   else trajectory.Trajectory.rest(0.0, p)
                   for m, p in zip(self._end_motions, self._end_positions)]
        knots = np.array([m.times.size for m in motions], dtype=np.int64)
        size = max(knots, default=1)      # a buoy without lines: (0, 1) and (0, 1, 3)
        times = np.zeros((len(motions), size))
        velocities = np.zeros((len(motions), size, 3))
        for i, m in enumerate(motions):
            times[i, :knots[i]] = m.times
            times[i, knots[i]:] = m.times[-1]
            velocities[i, :knots[i]] = m.velocities
        force, torque, frame = self._external
        return Inputs(force=force, torque=torque, world_load=frame == 'world',
                      end_position=np.array([m.position for m in motions],
                                            dtype=float).reshape(-1, 3),
                      end_times=times, end_velocities=velocities, end_knots=knots,
                      sea=self.fluid.sea, winches=self._winch_ramps.copy(),
                      buoy_motion=self._buoy_motion,
                      wave_scratch=np.empty(waves.scratch_size(self.fluid.sea)))

    def end_points(self, t: float) -> tuple:
        """Return positions and velocities (nu, 3) of all end points at ``t``, world."""
        ends = np.empty((len(self._end_motions), 6))
        end_points(self.inputs, float(t), ends)
        return ends[:, :3], ends[:, 3:]

    # ------------------------------------------------------------ state layout
    def rotation_matrix(self, y: np.ndarray) -> np.ndarray:
        """Return C = [N C B] (3, 3) of state ``y``."""
        return rotation.orientation_matrix(np.ascontiguousarray(y[:self.n_orientation]),
                                           self.angles)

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

    def initial_state(self) -> np.ndarray:
        """
        Return the paper's start: lines straight and unstretched from the buoy pose.

        The masses sit on the chord from each attachment P_0 to the end point, spaced in
        proportion to the unstretched segment lengths; everything at rest.
        """
        buoy = self.config.buoy
        c = rotation.matrix_from_quaternion(np.asarray(buoy.orientation, float))
        ends = self.end_points(0.0)[0]
        masses = [np.zeros((0, 3))]
        for i, line in enumerate(self.config.lines):
            start = buoy.position + c @ line.attachment
            fraction = np.cumsum(line.segment_length)[:-1] / line.segment_length.sum()
            masses.append(start + fraction[:, None] * (ends[i] - start))
        return self.pack(c, buoy.position, np.concatenate(masses))

    # ------------------------------------------------------------ evaluation
    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """Return dy/dt (size,) at time ``t`` (s): eqs. (3.1)-(3.3) and (9.25)."""
        ydot = np.empty(self.size)
        evaluate(float(t), np.ascontiguousarray(y, dtype=float), self.layout,
                 self.mass_blocks, self.buoy, self.inputs, ydot, self.work)
        return ydot

    def external_load(self, c: np.ndarray) -> tuple:
        """Return F^0 and T^0 (3,) in buoy components for orientation ``c`` (8.46)-(8.47)."""
        force, torque, frame = self._external
        if frame == 'world':
            return force @ c, torque @ c           # (8.46)-(8.47)
        return force, torque


def degrees_of_freedom(model: MooringModel) -> int:
    """Return m = 6 + 3 sum(n_alpha), eq. (2.2)."""
    return 6 + 3 * model.n_masses
