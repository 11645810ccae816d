"""
The model's equations of motion against a second formulation written in the world frame.

The model (:mod:`buoy_mooring_ros.model.assembly`) follows the paper: Kane's equations in
body-frame generalized coordinates, ``q = (orientation, OG . b_i, P_0 P_j . b_i)`` and
``u = (omega . b_i, v^G . b_i, v^{P_j} . b_i)`` (2.5), (2.8), (2.11).  This file writes
the same physics a second, plainer way, in the world frame N (:func:`world_accelerations`):

* buoy: Newton for G with the mass matrix ``(M_0 + m_0) [I] + C diag(A) C^T`` (the
  translational added mass of (8.12)) and Euler for the angular momentum
  ``I_N omega_N`` with ``I_N = C diag(I + m_0 (|p|^2 - p_i^2)) C^T``;
* each lumped mass: Newton with the block ``m_j [I] + Q_j``,
  ``Q_j = sum of lumped rho_f V (C_a,n ([I] - t t^T) + C_a,t t t^T)``;
* tension-only springs ``k max(0, L - l)`` with damping ``C^S (dv . t)`` while taut,
  gravity and buoyancy, the seabed spring, its friction and damping, point bodies
  (clump weights, floats: mass, added mass, net weight, drag, fluid inertia on their
  masses), the buoy's loads on its wetted part (a surface buoy: buoyancy at the centre
  of buoyancy, drag on the velocity of the point P of hydrostatics.submerged and fluid
  inertia there, and their moments about G), Morison drag on the buoy
  (axis by axis in B or isotropic) and on the segments (tangential and normal parts of
  the midpoint velocity relative to the fluid), fluid inertia ``(rho_f V [I] + [A])
  a_F``, the external wrench;
* lumping ``half``: the segment halves next to the buoy act on the buoy at P_0 (their
  weight, their mass m_0 as above, their drag and fluid inertia as forces at P_0) and the
  halves next to the end point on the end point (lost); ``paper``: S_1 wholly on P_1 and
  S_{n+1} wholly on P_n (7.17), (8.19)-(8.25).

On random states (buoy pose and twist, lumped masses scattered about the straight lines
with slack and taut segments and masses pressed into the seabed, waves, current, external
wrench, moving end points, offset attachments, lines of different sizes and lumpings) the
model's ``rhs`` converted to world accelerations, ``a = C (du/dt + omega x u)`` and
``alpha = C d omega_B / dt``, agrees with :func:`world_accelerations` to round-off, on all
the parameter files of ``config/``, with quaternions and with the paper's angles.  The
kinematic half of the rhs, dq/dt, is checked against central differences of the world
positions: moving q along dq/dt must move every point with its world velocity.
"""
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import hydrostatics
from buoy_mooring_ros.model import trajectory
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model.system import LineConfig, SystemConfig

pytestmark = pytest.mark.model

CONFIG = Path(__file__).resolve().parents[1] / 'config'
CASES = sorted(path.name for path in CONFIG.glob('*.yaml'))
UP = np.array([0.0, 0.0, 1.0])
# Round-off tolerance of the accelerations, relative to the scale of the forces that make
# them (see _check): both formulations take a few hundred floating-point operations on
# positions of order 10 m, so differences of order 1e-15 of the force scale are expected;
# 1e-9 leaves six orders of magnitude of margin and still catches any term that is wrong.
RTOL = 1e-9
# Central differences of the world positions: truncation (h^2 / 6) |x'''| and round-off
# eps |x| / h are both below 1e-9 of the velocity scale with h = 1e-5 s.
FD_STEP = 1e-5
FD_RTOL = 1e-7


# ------------------------------------------------------------------ world formulation
def _cross_matrix(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _lumping_weights(line: LineConfig) -> tuple:
    """Return weights (n + 1,) of each segment onto its upper and lower end point."""
    upper = np.full(line.masses + 1, 0.5)
    lower = np.full(line.masses + 1, 0.5)
    if line.lumping == 'paper':
        upper[0], lower[0] = 0.0, 1.0
        upper[-1], lower[-1] = 1.0, 0.0
    return upper, lower


def world_accelerations(cfg: SystemConfig, fluid, t: float, state: dict,
                        external: tuple) -> dict:
    """
    Return world-frame accelerations of the buoy and the lumped masses, and force scales.

    ``state``: ``c`` (3, 3) rotation B -> N, ``x`` (3,) G, ``v`` (3,) v^G, ``w`` (3,)
    omega, ``r`` / ``rv`` lists of (n, 3) mass positions / velocities per line,
    ``end`` / ``end_v`` (nu, 3) end points; all world frame, SI.  ``external``:
    ``(force, torque, frame)``.  Returns ``a_g``, ``alpha`` (3,), ``a`` list of (n, 3),
    and the force scales ``scale_g`` (N), ``scale_torque`` (N m), ``scale`` list of (n,)
    (N) used by the tolerance.
    """
    rho, g = cfg.water.density, cfg.water.gravity
    buoy = cfg.buoy
    c, x_g, v_g, omega = state['c'], state['x'], state['v'], state['w']
    force_buoy = np.zeros(3)
    torque_buoy = np.zeros(3)
    scale_g = 0.0
    scale_torque = 0.0
    extra_mass = 0.0
    extra_inertia = np.zeros(3)
    accelerations, scales, masses = [], [], []
    for i, line in enumerate(cfg.lines):
        n = line.masses
        arm = c @ line.attachment
        points = np.vstack([x_g + arm, state['r'][i], state['end'][i]])
        speeds = np.vstack([v_g + np.cross(omega, arm), state['rv'][i], state['end_v'][i]])
        upper, lower = _lumping_weights(line)
        length = line.segment_length
        area = np.pi / 4.0 * line.diameter**2
        volume = area * length
        segment_mass = line.mass_per_length * length
        stiffness = line.youngs_modulus * area / length
        forces = np.zeros((n + 2, 3))
        scale = np.zeros(n + 2)
        added = np.zeros((n + 2, 3, 3))
        for k in range(n + 1):
            chord = points[k + 1] - points[k]
            span = np.linalg.norm(chord)
            tangent = chord / span
            stretch = span - length[k]
            # Tension and structural damping: only while the segment is taut.
            axial = 0.0
            if stretch > 0.0:
                rate = (speeds[k + 1] - speeds[k]) @ tangent
                axial = stiffness[k] * stretch + line.damping[k] * rate
            forces[k] += axial * tangent
            forces[k + 1] -= axial * tangent
            # The round-off of a tension is of order eps k |chord|, not eps k stretch.
            size = stiffness[k] * span + abs(axial)
            # Drag on the midpoint velocity relative to the fluid, Morison split.
            midpoint = 0.5 * (points[k] + points[k + 1])
            u_fluid, a_fluid = fluid.kinematics(midpoint[None], t)
            relative = 0.5 * (speeds[k] + speeds[k + 1]) - u_fluid[0]
            along = relative @ tangent
            normal = relative - along * tangent
            drag = (-0.5 * rho * np.pi * line.diameter[k] * length[k]
                    * line.drag_tangential[k] * abs(along) * along * tangent
                    - 0.5 * rho * line.diameter[k] * length[k] * line.drag_normal[k]
                    * np.linalg.norm(normal) * normal)
            # Fluid inertia (rho V [I] + [A]) a_F and added mass [A] of the segment.
            projector = np.outer(tangent, tangent)
            added_mass = rho * volume[k] * (line.added_mass_normal[k] * (np.eye(3) - projector)
                                            + line.added_mass_tangential[k] * projector)
            inertia = rho * volume[k] * a_fluid[0] + added_mass @ a_fluid[0]
            distributed = drag + inertia
            forces[k] += upper[k] * distributed
            forces[k + 1] += lower[k] * distributed
            added[k] += upper[k] * added_mass
            added[k + 1] += lower[k] * added_mass
            # Weight and buoyancy of the segment, lumped the same way.
            weight = -(segment_mass[k] - rho * volume[k]) * g * UP
            forces[k] += upper[k] * weight
            forces[k + 1] += lower[k] * weight
            size += np.linalg.norm(distributed) + np.linalg.norm(weight)
            scale[k] += size
            scale[k + 1] += size
        mass = np.concatenate([[0.0], segment_mass[1:] * upper[1:] + segment_mass[:-1]
                               * lower[:-1], [0.0]])
        # Point bodies (clump weights, floats) on their masses: mass and isotropic added
        # mass A, net weight, drag -1/2 rho C_D A |V| V and fluid inertia (rho V + A) a_F.
        for body in line.bodies:
            k = body.node
            u_fluid, a_fluid = (v[0] for v in fluid.kinematics(points[k][None], t))
            relative = speeds[k] - u_fluid
            load = (-(body.mass - rho * body.volume) * g * UP
                    - 0.5 * rho * body.drag_area * np.linalg.norm(relative) * relative
                    + (rho * body.volume + body.added_mass) * a_fluid)
            forces[k] += load
            scale[k] += np.linalg.norm(load)
            mass[k] += body.mass
            added[k] += body.added_mass * np.eye(3)
        # Seabed spring on the lumped masses (not on P_0 or the end point), and the
        # seabed's dashpot -c_E (v . N_3) N_3 on those in contact.
        depth = np.maximum(-points[1:-1, 2], 0.0)
        forces[1:-1, 2] += cfg.seabed_stiffness * depth
        scale[1:-1] += cfg.seabed_stiffness * depth
        dashpot = np.where(depth > 0.0, -cfg.seabed_damping * speeds[1:-1, 2], 0.0)
        forces[1:-1, 2] += dashpot
        scale[1:-1] += np.abs(dashpot)
        # Seabed friction (MoorDyn v2, docs/model.md): the horizontal velocity split along
        # the horizontal chord P_{j-1} P_{j+1} and across it, each part -mu c_v V up to
        # s mu F_n, then -mu F_n V / |V|.
        mu_t, mu_a, c_v, static = cfg.seabed_friction.coefficients
        for j in np.flatnonzero((depth > 0.0) & (mu_t + mu_a > 0.0)):
            normal_force = cfg.seabed_stiffness * depth[j]
            chord = (points[j + 2] - points[j]) * [1.0, 1.0, 0.0]
            axis = chord / np.linalg.norm(chord)
            flat = speeds[j + 1] * [1.0, 1.0, 0.0]
            along = (flat @ axis) * axis
            for mu, part in ((mu_a, along), (mu_t, flat - along)):
                size = np.linalg.norm(part)
                slides = mu * c_v * size > static * mu * normal_force
                friction = -mu * (normal_force / size if slides else c_v) * part
                forces[j + 1] += friction
                scale[j + 1] += np.linalg.norm(friction)
        accel = np.array([np.linalg.solve(mass[j] * np.eye(3) + added[j], forces[j])
                          for j in range(1, n + 1)])
        accelerations.append(accel)
        scales.append(scale[1:-1])
        masses.append(mass[1:-1])
        # P_0: the line's pull and the shares lumped there act on the buoy.
        share = upper[0] * segment_mass[0]
        extra_mass += share
        extra_inertia += share * (line.attachment @ line.attachment - line.attachment**2)
        force_buoy += forces[0]
        torque_buoy += np.cross(arm, forces[0])
        scale_g += scale[0]
        scale_torque += np.linalg.norm(arm) * scale[0]
    force, torque, frame = np.asarray(external[0], float), np.asarray(external[1], float), \
        external[2]
    if frame == 'buoy':
        force, torque = c @ force, c @ torque
    # The wetted part (fraction f, centre of buoyancy, drag shares) below the surface at
    # the elevation above G: its geometry from hydrostatics.submerged, checked against
    # quadrature in test_hydrostatics; the loads on it are assembled here in N.
    fraction, arm, shares, point = _wetted(cfg, c, x_g, cfg.water.depth
                                           + fluid.elevation(x_g[None, :2], t)[0])
    u_g, a_g = (v[0] for v in fluid.kinematics((x_g + arm)[None], t))
    relative = v_g + np.cross(omega, point) - u_g       # at P, where drag and inertia act
    drag_area = 0.5 * rho * buoy.drag_area * buoy.drag_coefficient * shares
    if buoy.drag_model == 'isotropic':
        drag = -drag_area[0] * np.linalg.norm(relative) * relative
    else:
        along = c.T @ relative
        drag = c @ (-drag_area * np.abs(along) * along)
    added_mass = fraction * c @ np.diag(buoy.added_mass) @ c.T
    weight = -buoy.mass * g * UP
    buoyancy = fraction * rho * buoy.volume * g * UP
    inertia_force = fraction * rho * buoy.volume * a_g + added_mass @ a_g
    total = force_buoy + force + weight + buoyancy + drag + inertia_force
    scale_g += sum(np.linalg.norm(f) for f in (force, weight, buoyancy, drag, inertia_force))
    a_gravity = np.linalg.solve((buoy.mass + extra_mass) * np.eye(3) + added_mass, total)
    rotational = (0.5 * rho * buoy.surface_area * buoy.rotational_drag_coefficient
                  * buoy.radius**3) * fraction
    torque_drag = -rotational * np.linalg.norm(omega) * omega
    righting = np.cross(arm, buoyancy) + np.cross(point, drag + inertia_force)
    inertia = c @ np.diag(buoy.inertia + extra_inertia) @ c.T
    momentum = inertia @ omega
    gyroscopic = np.cross(omega, momentum)
    torque_total = torque_buoy + torque + torque_drag + righting - gyroscopic
    scale_torque += sum(np.linalg.norm(f) for f in (torque, torque_drag, righting, gyroscopic))
    return {'a_g': a_gravity, 'alpha': np.linalg.solve(inertia, torque_total),
            'a': accelerations, 'scale_g': scale_g, 'scale_torque': scale_torque,
            'scale': scales, 'mass': masses, 'mass_g': buoy.mass + extra_mass,
            'inertia_min': float(np.min(buoy.inertia + extra_inertia))}


def _wetted(cfg: SystemConfig, c: np.ndarray, x_g: np.ndarray, level: float) -> tuple:
    """Return f, C_B - G (3,) in N (m), the drag shares (3,), P - G in N below ``level``."""
    buoy, out = cfg.buoy, np.zeros(hydrostatics.WET_SIZE)
    hydrostatics.submerged(hydrostatics.SHAPES[buoy.shape], buoy.radius, 0.5 * buoy.height,
                           np.asarray(buoy.shape_offset, float), np.ascontiguousarray(c),
                           c.T @ x_g, level, out)
    return out[0], c @ out[1:4], out[4:7], c @ out[7:10]


# ------------------------------------------------------------------ states and cases
def _case(name: str, rng: np.random.Generator, drag_model: str, coordinates: str,
          swap_lumping: bool) -> SystemConfig:
    """
    Return the system of parameter file ``name`` with random overrides.

    Lines of 1 to 7 masses, alternating lumpings, per-segment diameters on the first line,
    offset attachments, an anisotropic buoy, waves, current and an external wrench.
    """
    params = parameter_files.load_parameter_file(CONFIG / name)
    base = parameters.from_params(params)
    if base.prescribed.motion == 'prescribed':
        # A vessel's file: its buoy set free (the free buoy's equations are compared),
        # G moved into the water column, below its surface by its radius.
        params['buoy.motion'] = 'free'
        params.pop('buoy.prescribed.amplitude', None)
        params['buoy.position'] = list(base.buoy.position[:2]) + [
            base.water.depth - 2.0 * base.buoy.radius]
    params.update({
        'orientation_coordinates': coordinates,
        'buoy.inertia': list(rng.uniform(0.5, 1.5, 3) * 400.0),
        'buoy.added_mass': list(rng.uniform(600.0, 1200.0, 3)),
        'buoy.drag_coefficient': list(rng.uniform(0.1, 0.6, 3)),
        'buoy.drag_area': list(rng.uniform(1.0, 3.0, 3)),
        'buoy.rotational_drag_coefficient': 0.3,
        'buoy.drag_model': drag_model,
        'waves.theory': 'stokes2' if rng.random() < 0.5 else 'airy',
        'current': list(rng.normal(0.0, 0.3, 3) * [1.0, 1.0, 0.1]),
        'external.force': list(rng.normal(0.0, 500.0, 3)),
        'external.torque': list(rng.normal(0.0, 200.0, 3)),
        'external.frame': 'buoy' if rng.random() < 0.5 else 'world',
    })
    height, period = rng.uniform(0.2, 1.5), rng.uniform(4.0, 9.0)
    rows = [[height, period, rng.uniform(-np.pi, np.pi), rng.uniform(0.0, 2 * np.pi)]]
    if params['waves.theory'] == 'airy':
        rows.append([0.5 * height, 0.7 * period, rng.uniform(-np.pi, np.pi), 1.0])
    params['waves.components'] = [v for row in rows for v in row]
    for index, line in enumerate(params['lines']):
        # Few masses, but not so few that one outweighs the seabed's check (heavy chain).
        masses = max([3, 1, 7, 5][index % 4] if index else 4, base.lines[index].masses // 8)
        prefix = f'line.{line}.'
        params[prefix + 'attachment'] = list(rng.uniform(-0.5, 0.5, 3))
        params[prefix + 'lumping'] = ('paper' if (index % 2 == 0) != swap_lumping else 'half')
        sections = params.get(prefix + 'sections', [])
        if sections:    # pieces of their own properties (and bodies): as they are given
            for section in sections:
                params[f'{prefix}section.{section}.added_mass_tangential'] = 0.2
                params[f'{prefix}section.{section}.damping'] = 50.0
            continue
        params[prefix + 'masses'] = masses
        params[prefix + 'added_mass_tangential'] = 0.2
        params[prefix + 'damping'] = 50.0
        if index == 0:
            diameter = float(np.mean(base.lines[index].diameter))
            params[prefix + 'diameter'] = list(diameter * rng.uniform(0.8, 1.2, masses + 1))
    return parameters.from_params(params)


def _random_state(cfg: SystemConfig, rng: np.random.Generator) -> dict:
    """
    Return a random world-frame state near the configured pose with straight lines.

    The masses sit on the chords from P_0 to the end points, sagged and scattered by a few
    per cent of a segment so that some segments are slack and others stretched; the
    lowest mass of each line whose end point is on the seabed is pressed 2 cm into it.
    """
    rotation = Rotation.from_rotvec(rng.normal(0.0, 0.3, 3))
    c = rotation.as_matrix()
    x_g = cfg.buoy.position + rng.normal(0.0, 0.1, 3)
    state = {'rotation': rotation, 'c': c, 'x': x_g, 'v': rng.normal(0.0, 0.5, 3),
             'w': rng.normal(0.0, 0.4, 3), 'r': [], 'rv': [],
             'end': np.array([line.end_point for line in cfg.lines], float),
             'end_v': rng.normal(0.0, 0.2, (len(cfg.lines), 3))}
    for line, end in zip(cfg.lines, state['end']):
        top = x_g + c @ line.attachment
        fraction = np.cumsum(line.segment_length)[:-1] / line.segment_length.sum()
        points = top + fraction[:, None] * (end - top)
        points[:, 2] -= 0.3 * np.sin(np.pi * fraction)
        points += rng.normal(0.0, 0.03, points.shape) * line.segment_length[0]
        if end[2] < 1e-9:
            points[-1, 2] = -0.02
        state['r'].append(points)
        state['rv'].append(rng.normal(0.0, 0.5, points.shape))
    return state


def _pack(model: assembly.MooringModel, state: dict) -> np.ndarray:
    """Return the model's state vector (2.5), (2.8), (2.11) of a world-frame ``state``."""
    c = state['c']
    if model.angles:
        orientation = state['rotation'].as_euler('xyz')     # space-three 1-2-3 angles
    else:
        orientation = state['rotation'].as_quat()           # [x, y, z, w]
        orientation *= np.sign(orientation[3]) or 1.0       # w >= 0, as MooringModel.pack
    q_lines, u_lines = [], []
    for line, points, speeds in zip(model.config.lines, state['r'], state['rv']):
        top = state['x'] + c @ line.attachment
        q_lines.append((points - top) @ c)
        u_lines.append(speeds @ c)
    return np.concatenate([orientation, c.T @ state['x'], np.concatenate(q_lines).ravel(),
                           c.T @ state['w'], c.T @ state['v'],
                           np.concatenate(u_lines).ravel()])


def _model(cfg: SystemConfig, state: dict, t: float) -> assembly.MooringModel:
    """Return the model of ``cfg`` with end points moving through ``state``'s at ``t``."""
    model = assembly.MooringModel(cfg)
    for i, (position, velocity) in enumerate(zip(state['end'], state['end_v'])):
        # p + v (time - t): one knot at t, constant velocity before and after it.
        motion = trajectory.Trajectory(np.array(position, float), np.array([t]),
                                       np.array([velocity], float))
        model.set_end_point(i, motion=motion)
    return model


def _fluid(cfg: SystemConfig) -> waves.FluidField:
    return cfg.sea.field(cfg.water)


def _model_world_accelerations(model: assembly.MooringModel, y: np.ndarray,
                               ydot: np.ndarray, c: np.ndarray) -> tuple:
    """Return (a_G, alpha, a_masses (M, 3)) in the world frame from the model's du/dt."""
    _, _, _, u_b, u_lines = model.split(y)
    _, _, _, du_b, du_lines = model.split(ydot)
    omega = u_b[:3]
    a_g = c @ (du_b[3:] + np.cross(omega, u_b[3:]))          # (3.5)
    alpha = c @ du_b[:3]                                       # (3.4)
    a_masses = (du_lines + np.cross(omega, u_lines)) @ c.T     # (3.6)
    return a_g, alpha, a_masses


def _check(quantity: str, expected: np.ndarray, computed: np.ndarray, scale: np.ndarray,
           context: str) -> None:
    """Assert |computed - expected| <= RTOL scale row by row; print all three if not."""
    expected, computed = np.atleast_2d(expected), np.atleast_2d(computed)
    error = np.linalg.norm(computed - expected, axis=1)
    bad = error > RTOL * np.atleast_1d(scale)
    if np.any(bad):
        rows = '\n'.join(f'  {quantity}[{j}]: expected {expected[j]}, computed '
                         f'{computed[j]}, error {error[j]:.3g} > {RTOL * scale[j]:.3g}'
                         for j in np.flatnonzero(bad)[:5])
        pytest.fail(f'{context}: {quantity} differs from the world-frame formulation\n{rows}')


def _compare(cfg: SystemConfig, state: dict, t: float, context: str) -> float:
    """Compare model and world formulation at one state; return the worst relative error."""
    model = _model(cfg, state, t)
    y = _pack(model, state)
    ydot = model.rhs(t, y)
    external = (cfg.external.force, cfg.external.torque, cfg.external.frame)
    reference = world_accelerations(cfg, _fluid(cfg), t, state, external)
    a_g, alpha, a_masses = _model_world_accelerations(model, y, ydot, state['c'])
    scale_a = np.array([reference['scale_g'] / reference['mass_g']])
    scale_alpha = np.array([reference['scale_torque'] / reference['inertia_min']])
    _check('a_G (m/s^2)', reference['a_g'], a_g, scale_a, context)
    _check('alpha (rad/s^2)', reference['alpha'], alpha, scale_alpha, context)
    expected = np.concatenate(reference['a'])
    # Each mass's acceleration scale: its force scale over its mass (without added mass).
    scale = np.concatenate(reference['scale']) / np.concatenate(reference['mass'])
    _check('a_j (m/s^2)', expected, a_masses, scale, context)
    errors = [np.linalg.norm(a_g - reference['a_g']) / scale_a[0],
              np.linalg.norm(alpha - reference['alpha']) / scale_alpha[0],
              np.max(np.linalg.norm(a_masses - expected, axis=1) / scale)]
    return max(errors)


def _regimes(cfg: SystemConfig, state: dict) -> dict:
    """Count slack and taut segments and masses in the seabed of a world state."""
    slack = taut = seabed = 0
    for line, points, end in zip(cfg.lines, state['r'], state['end']):
        top = state['x'] + state['c'] @ line.attachment
        chain = np.vstack([top, points, end])
        stretch = np.linalg.norm(np.diff(chain, axis=0), axis=1) - line.segment_length
        slack += int(np.sum(stretch < 0.0))
        taut += int(np.sum(stretch > 0.0))
        seabed += int(np.sum(points[:, 2] < 0.0))
    return {'slack': slack, 'taut': taut, 'seabed': seabed}


# ------------------------------------------------------------------ tests
@pytest.mark.parametrize('coordinates', ['quaternion', 'angles'])
@pytest.mark.parametrize('drag_model', ['axes', 'isotropic'])
@pytest.mark.parametrize('name', CASES)
def test_rhs_matches_world_frame_newton_euler(name, drag_model, coordinates):
    """
    On random states of every parameter file, the model's accelerations are the world ones.

    Four random states per case and both assignments of the lumpings to the lines; the
    worst error found is 5.5e-15 of the force scale (tolerance RTOL = 1e-9).
    """
    rng = np.random.default_rng([CASES.index(name), len(drag_model), len(coordinates)])
    regimes = {'slack': 0, 'taut': 0, 'seabed': 0}
    for trial in range(4):
        cfg = _case(name, rng, drag_model, coordinates, swap_lumping=bool(trial % 2))
        state = _random_state(cfg, rng)
        for key, count in _regimes(cfg, state).items():
            regimes[key] += count
        _compare(cfg, state, t=rng.uniform(0.0, 10.0),
                 context=f'{name}, {drag_model} drag, {coordinates}, trial {trial}')
    assert regimes['slack'] > 0 and regimes['taut'] > 0, (
        f'{name}: the random states should have slack and taut segments, got {regimes}')
    assert regimes['seabed'] > 0, f'{name}: no mass was pressed into the seabed ({regimes})'


@pytest.mark.parametrize('current', [[0.0, 0.0, 0.0], [0.4, -0.2, 0.0]])
def test_still_water_and_current_alone_are_the_same_for_both_formulations(current):
    """No waves and no wrench, with or without a current (calm water skips the fluid)."""
    rng = np.random.default_rng(7)
    params = parameter_files.load_parameter_file(CONFIG / 'paper_11_three_lines_in_waves.yaml')
    params.update({'waves.components': [], 'current': current,
                   'line.a1.attachment': [0.5, 0.0, 0.0],
                   'line.a2.attachment': [0.0, 0.5, 0.2], 'line.a2.lumping': 'paper',
                   'line.a3.masses': 3})
    cfg = parameters.from_params(params)
    state = _random_state(cfg, rng)
    _compare(cfg, state, t=1.0, context=f'§11 without waves, current {current}')


def _world_positions(model: assembly.MooringModel, y: np.ndarray) -> tuple:
    """Return C (3, 3), G (3,) and the lumped masses (M, 3), world, from the state alone."""
    if model.angles:
        rotation = Rotation.from_euler('xyz', y[:3])
    else:
        rotation = Rotation.from_quat(y[:4])
    c = rotation.as_matrix()
    _, og, q_lines, _, _ = model.split(y)
    attachment = model.layout.attachment[model.layout.mass_line]
    return c, c @ og, (og + attachment + q_lines) @ c.T


@pytest.mark.parametrize('coordinates', ['quaternion', 'angles'])
@pytest.mark.parametrize('name', CASES)
def test_kinematics_move_points_with_their_world_velocities(name, coordinates):
    """
    dq/dt of (3.1)-(3.3) moves G, the masses and B with v^G, v^{P_j} and omega.

    Central differences of the world positions along q + h dq/dt (h = 1e-5 s) against the
    world velocities of the state; for B, (C(q + h q') - C(q - h q')) / 2h = [omega] C.
    """
    rng = np.random.default_rng([CASES.index(name), len(coordinates), 3])
    cfg = _case(name, rng, 'axes', coordinates, swap_lumping=False)
    state = _random_state(cfg, rng)
    model = _model(cfg, state, 0.3)
    y = _pack(model, state)
    q_dot = model.rhs(0.3, y)[:model.n_q]
    step = np.zeros_like(y)
    step[:model.n_q] = FD_STEP * q_dot
    c_plus, g_plus, r_plus = _world_positions(model, y + step)
    c_minus, g_minus, r_minus = _world_positions(model, y - step)
    reach = max(np.abs(state['x']).max(), 1.0) + 25.0
    speed = np.linalg.norm(state['w']) * reach + np.linalg.norm(state['v'])
    context = f'{name}, {coordinates}'
    for quantity, expected, computed, size in (
            ('v^G (m/s)', state['v'], (g_plus - g_minus) / (2 * FD_STEP), speed),
            ('v^P (m/s)', np.concatenate(state['rv']), (r_plus - r_minus) / (2 * FD_STEP),
             speed + np.abs(np.concatenate(state['rv'])).max()),
            ('dC/dt (1/s)', _cross_matrix(state['w']) @ state['c'],
             (c_plus - c_minus) / (2 * FD_STEP), np.linalg.norm(state['w']))):
        error = np.abs(np.atleast_2d(computed) - np.atleast_2d(expected)).max()
        assert error <= FD_RTOL * size, (
            f'{context}: {quantity}: expected {expected}, computed {computed}, error '
            f'{error:.3g} > {FD_RTOL * size:.3g}')


def test_pack_builds_the_same_state_as_the_world_formulation():
    """``MooringModel.pack`` of a world state is the state built here (2.5), (2.8), (2.11)."""
    rng = np.random.default_rng(11)
    for coordinates in ('quaternion', 'angles'):
        cfg = _case('paper_11_three_lines_in_waves.yaml', rng, 'axes', coordinates, False)
        state = _random_state(cfg, rng)
        model = _model(cfg, state, 0.0)
        expected = _pack(model, state)
        computed = model.pack(state['c'], state['x'], np.concatenate(state['r']),
                              state['v'], state['w'], np.concatenate(state['rv']))
        np.testing.assert_allclose(computed, expected, rtol=0, atol=1e-12,
                                   err_msg=f'packed state ({coordinates})')
