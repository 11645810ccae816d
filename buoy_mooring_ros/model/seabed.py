"""
Seabed friction and damping on the lumped masses lying on the seabed (not in the paper).

Damping (``seabed.damping``, 0 by default): a mass in contact moving at u gets
``-c_E (u . N_3) N_3``, the dashpot beside the seabed spring k_E of (5.3), so that a line
landing on the seabed comes to rest instead of bouncing on the spring.  c_E is per lumped
mass (N s/m), as k_E is; MoorDyn's cBot (Pa s/m) acts on the contact area d l of a node,
c_E = cBot d l.  :func:`add_damping`.

Friction, as MoorDyn v2 models it.

The paper's seabed (eq. (5.3)) pushes a lumped mass below it up by ``k_E |h_j|`` and
has no friction; this is an addition, off by default (``seabed.friction.transverse`` and
``.axial`` 0), taken from MoorDyn v2 (MoorDyn-F, ``Line_GetStateDeriv`` in
MoorDyn_Line.f90 of OpenFAST; docs/model.md, "Seabed friction").  On a lumped mass in
contact (``h_j < 0``), with normal force ``F_n = k_E |h_j|`` (5.3):

* the velocity along the seabed ``V_s = u_j - (u_j . N_3) N_3`` is split into an axial
  part ``V_a = (V_s . a) a`` and a transverse part ``V_t = V_s - V_a``, ``a`` the unit
  line direction at the mass: the chord ``P_{j-1} P_{j+1}`` projected on the seabed
  (MoorDyn takes the chord itself; the same for a line lying on the seabed, and the
  friction then stays in the seabed's plane);
* each part gets ``F = -mu c_v V`` while ``mu c_v |V| <= s mu F_n`` (the stick regime, a
  steep linear damper, MoorDyn's CV) and ``F = -mu F_n V / |V|`` (Coulomb, kinetic
  coefficient mu) beyond, with ``mu = mu_T`` or ``mu_A`` and ``s`` MoorDyn's MC, the
  ratio of static to kinetic friction.

The force opposes the velocity, so its power ``F . u_j`` is never positive: it only
dissipates, and it vanishes with the velocity.  Vectors are in the frame of ``points``
(``up`` is N_3 there, as in :mod:`gravity`).  :func:`friction_damping` is its derivative
with respect to the mass's velocity, for the integrator's Jacobian (:mod:`jacobian`).

``friction`` is the (4,) array ``[mu_T, mu_A, c_v N s/m, s]`` of the configuration.

At rest the friction vanishes.  The static solve may instead hold the lines by the axial
friction at its limit, as the quasi-static catenary does (``seabed.friction.in_equilibrium``,
:func:`add_static_friction`).
"""

import numpy as np

from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel


@helper
def _contact(points: np.ndarray, p: int, up: np.ndarray, velocity: np.ndarray,
             seabed_stiffness: float, axial: np.ndarray, along: np.ndarray) -> float:
    """
    Return F_n (N) of point ``p``, 0 off the seabed; write ``a`` into ``axial`` (3,).

    ``along`` (3,) gets V_s, the velocity (3,) m/s along the seabed.  ``a`` is zero when
    the chord P_{p-1} P_{p+1} is vertical (no axial direction: all friction transverse).
    """
    height = points[p, 0] * up[0] + points[p, 1] * up[1] + points[p, 2] * up[2]
    if height >= 0.0:
        return 0.0
    normal_speed = velocity[0] * up[0] + velocity[1] * up[1] + velocity[2] * up[2]
    for d in range(3):
        along[d] = velocity[d] - normal_speed * up[d]
        axial[d] = points[p + 1, d] - points[p - 1, d]
    rise = axial[0] * up[0] + axial[1] * up[1] + axial[2] * up[2]
    norm = 0.0
    for d in range(3):
        axial[d] -= rise * up[d]
        norm += axial[d] * axial[d]
    norm = np.sqrt(norm)
    for d in range(3):
        axial[d] = axial[d] / norm if norm > 0.0 else 0.0
    return -seabed_stiffness * height


@helper
def _regime(mu: float, damping: float, static_scale: float, normal: float,
            speed: float) -> float:
    """Return the friction force per unit velocity, N s/m, of one component at ``speed``."""
    if mu * damping * speed > static_scale * mu * normal:
        return mu * normal / speed          # Coulomb: mu F_n along -V / |V|
    return mu * damping                     # stick regime: the linear damper


@helper
def add_friction(mass_index: np.ndarray, points: np.ndarray, velocities: np.ndarray,
                 up: np.ndarray, seabed_stiffness: float, friction: np.ndarray,
                 forces: np.ndarray) -> None:
    """
    Add the friction (N) on the lumped masses in contact to ``forces`` (P, 3).

    ``mass_index`` (M,) the points of the lumped masses; ``points`` (P, 3) m and
    ``velocities`` (P, 3) m/s in one frame, ``up`` (3,) N_3 in it; ``seabed_stiffness``
    k_E N/m; ``friction`` (4,) as in the module docstring.  Does nothing when both
    coefficients are 0.
    """
    mu_t, mu_a, damping, static_scale = friction[0], friction[1], friction[2], friction[3]
    if mu_t == 0.0 and mu_a == 0.0:
        return
    axial, along = np.empty(3), np.empty(3)
    for p in mass_index:
        normal = _contact(points, p, up, velocities[p], seabed_stiffness, axial, along)
        if normal == 0.0:
            continue
        va = along[0] * axial[0] + along[1] * axial[1] + along[2] * axial[2]
        t0, t1, t2 = along[0] - va * axial[0], along[1] - va * axial[1], along[2] - va * axial[2]
        vt = np.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
        ct = _regime(mu_t, damping, static_scale, normal, vt)
        ca = _regime(mu_a, damping, static_scale, normal, abs(va))
        forces[p, 0] -= ct * t0 + ca * va * axial[0]
        forces[p, 1] -= ct * t1 + ca * va * axial[1]
        forces[p, 2] -= ct * t2 + ca * va * axial[2]


@helper
def friction_damping(points: np.ndarray, p: int, up: np.ndarray, velocity: np.ndarray,
                     seabed_stiffness: float, friction: np.ndarray, out: np.ndarray) -> None:
    """
    Write -dF/du (3, 3), N s/m, of the friction on point ``p`` moving at ``velocity``.

    Stick regime: ``mu c_v P`` (P the projector on the axial or transverse direction);
    Coulomb: ``(mu F_n / |V|) (P - e e^T)``, e = V / |V| (the force turns with V, its
    size does not change).  The normal force's dependence on the position is left out,
    as the seabed spring is (:mod:`jacobian`).  Zero off the seabed and without friction.
    """
    for i in range(3):
        for m in range(3):
            out[i, m] = 0.0
    mu_t, mu_a, damping, static_scale = friction[0], friction[1], friction[2], friction[3]
    if mu_t == 0.0 and mu_a == 0.0:
        return
    axial, along = np.empty(3), np.empty(3)
    normal = _contact(points, p, up, velocity, seabed_stiffness, axial, along)
    if normal == 0.0:
        return
    va = along[0] * axial[0] + along[1] * axial[1] + along[2] * axial[2]
    transverse = np.empty(3)
    for d in range(3):
        transverse[d] = along[d] - va * axial[d]
    vt = np.sqrt(transverse[0] ** 2 + transverse[1] ** 2 + transverse[2] ** 2)
    ca = _regime(mu_a, damping, static_scale, normal, abs(va))
    ct = _regime(mu_t, damping, static_scale, normal, vt)
    # The Coulomb part of a component has no derivative along its own velocity; the
    # axial direction has one dimension, so a sliding axial part contributes nothing.
    axial_slip = mu_a * damping * abs(va) > static_scale * mu_a * normal
    transverse_slip = mu_t * damping * vt > static_scale * mu_t * normal
    for i in range(3):
        for m in range(3):
            plane = (1.0 if i == m else 0.0) - up[i] * up[m]
            along_axis = axial[i] * axial[m]
            across = plane - along_axis
            if transverse_slip:
                across -= transverse[i] * transverse[m] / (vt * vt)
            out[i, m] = ct * across + (0.0 if axial_slip else ca * along_axis)


@helper(counted=False)
def add_damping(mass_index: np.ndarray, points: np.ndarray, velocities: np.ndarray,
                up: np.ndarray, damping: float, forces: np.ndarray) -> None:
    """
    Add the seabed damping -c_E (u . N_3) N_3 (N) on the masses in contact to ``forces``.

    ``mass_index`` (M,), ``points`` (P, 3) m, ``velocities`` (P, 3) m/s, ``up`` (3,) N_3,
    all in one frame; ``damping`` c_E N s/m (0: nothing to do).
    """
    if damping == 0.0:
        return
    for p in mass_index:
        height = points[p, 0] * up[0] + points[p, 1] * up[1] + points[p, 2] * up[2]
        if height >= 0.0:
            continue
        rate = damping * (velocities[p, 0] * up[0] + velocities[p, 1] * up[1]
                          + velocities[p, 2] * up[2])
        for d in range(3):
            forces[p, d] -= rate * up[d]


@kernel
def add_static_friction(mass_index: np.ndarray, points: np.ndarray, tension: np.ndarray,
                        up: np.ndarray, seabed_stiffness: float, mu: float,
                        forces: np.ndarray) -> None:
    """
    Add the axial friction at its limit (N) on the masses in contact, for the static solve.

    The quasi-static catenary's friction (:mod:`seabed_catenary`, (C4)): the line on the
    seabed is at the verge of sliding towards the buoy, so on mass j the friction points
    along the line towards the end point (the unit chord a of the module docstring, from
    P_{j-1} to P_{j+1} on the seabed) with the size min(mu F_n, T_j): the normal force's
    share, but never more than the pull T_j (N) of the segment on the buoy's side, so that
    the tension falls towards the end point down to zero and not below.  ``tension``
    (P - 1,) the segments' tensions, ``mu`` the axial coefficient; frames as
    :func:`add_friction`.
    """
    if mu == 0.0:
        return
    axial, along = np.empty(3), np.empty(3)
    still = np.zeros(3)
    for p in mass_index:
        normal = _contact(points, p, up, still, seabed_stiffness, axial, along)
        if normal == 0.0:
            continue
        size = min(mu * normal, tension[p - 1])
        for d in range(3):
            forces[p, d] += size * axial[d]
