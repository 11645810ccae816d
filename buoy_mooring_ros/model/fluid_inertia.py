"""
Fluid inertia and added mass of the buoy and the line segments: eqs. (8.1)-(8.41).

Buoy: the fluid-inertia force ``[E] a_F`` with ``[E] = rho_f V_0 [I] + [A]`` (8.2)-(8.10),
where a_F is the material acceleration Du/Dt of the undisturbed fluid at G (8.1), and the
added-mass inertia ``-[A] a^G`` (8.5), (8.11)-(8.12), which enters the buoy's mass matrix
(translational only; the paper neglects the rotational added inertia).

Point bodies (clump weights, floats) add their mass and isotropic added mass to the
block of the mass they sit on (:attr:`MassBlocks.body`).

Segments: ``[E^S] a_F`` at the midpoint with ``[E^S] = rho_f V^S ([I] + C_a,n ([I] - t t^T)
+ C_a,t t t^T)`` (8.13)-(8.17) (the paper: C_a,n = 1, C_a,t = 0), lumped on the end points
like the drag (8.19)-(8.22); the segment added mass ``[A^S] = rho_f V^S (C_a,n ([I] - t t^T)
+ C_a,t t t^T)`` lumped on the masses (8.23)-(8.25), giving each mass a 3x3 block
``[Q^{P_k}]`` of the block-diagonal added-mass matrix (8.36).
"""

from typing import NamedTuple

import numpy as np

from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.layout import LineLayout


@helper(counted=False)
def add_segment_fluid_inertia(volume: np.ndarray, inertia_normal: np.ndarray,
                              inertia_tangential: np.ndarray, fluid_density: float,
                              tangent: np.ndarray, fluid_acceleration: np.ndarray,
                              distributed: np.ndarray) -> None:
    """
    Add ``[E^S] a_F`` of eq. (8.16) of every row to ``distributed`` (P - 1, 3), N.

    ``volume``, ``inertia_normal``, ``inertia_tangential`` (P - 1,) the layout's V^S (m^3),
    rho_f V C_a,n and rho_f V C_a,t (kg); ``tangent`` (P - 1, 3); ``fluid_acceleration``
    (P - 1, 3) Du/Dt at the midpoints, m/s^2; ``fluid_density`` rho_f, kg/m^3.
    """
    for r in range(tangent.shape[0]):
        isotropic = fluid_density * volume[r] + inertia_normal[r]
        axial = inertia_tangential[r] - inertia_normal[r]
        along = (fluid_acceleration[r, 0] * tangent[r, 0]
                 + fluid_acceleration[r, 1] * tangent[r, 1]
                 + fluid_acceleration[r, 2] * tangent[r, 2])
        for d in range(3):
            distributed[r, d] += (isotropic * fluid_acceleration[r, d]
                                  + axial * along * tangent[r, d])


class MassBlocks(NamedTuple):
    """
    The 3x3 mass blocks ``m_j [I] + [Q^{P_j}]`` of the lumped masses, (4.6), (8.25), (8.36).

    Each is ``a [I] + b_1 t_1 t_1^T + b_2 t_2 t_2^T`` with t_1, t_2 the tangents of the
    segments before and after P_j (rows ``before`` and ``after``); a, b_1, b_2 (M,), kg,
    depend on the layout only and are computed once by :func:`mass_blocks`.
    """

    before: np.ndarray      # (M,) row of S_j
    after: np.ndarray       # (M,) row of S_{j+1}
    a: np.ndarray           # (M,) m_j + the lumped normal added masses (+ a body's), kg
    b1: np.ndarray          # (M,) lumped (C_a,t - C_a,n) rho_f V of S_j, kg
    b2: np.ndarray          # (M,) the same of S_{j+1}, kg
    shrink: np.ndarray      # (M,) b_1 / (a + b_1), of the first Sherman-Morrison update
    body: np.ndarray        # (M,) mass and added mass of a point body on mass j, kg (in a)


def mass_blocks(layout: LineLayout) -> MassBlocks:
    """Return the tangent-independent coefficients of the lumped masses' blocks."""
    mass = layout.mass_index
    before, after = mass - 1, mass
    w_before, w_after = layout.to_right[before], layout.to_left[after]
    axial = layout.inertia_tangential - layout.inertia_normal
    body = np.zeros(mass.size)
    body[np.searchsorted(mass, layout.body_point)] = layout.body_mass
    a = (layout.point_mass[mass] + w_before * layout.inertia_normal[before]
         + w_after * layout.inertia_normal[after]) + body
    b1 = w_before * axial[before]
    return MassBlocks(before=before, after=after, a=a, b1=b1, b2=w_after * axial[after],
                      shrink=b1 / (a + b1), body=body)


@helper
def mass_matrix(blocks: MassBlocks, tangent: np.ndarray, j: int, out: np.ndarray) -> None:
    """
    Write the 3x3 mass block ``m_j [I] + [Q^{P_j}]`` of lumped mass ``j`` into ``out``, kg.

    The block of [A^S] = [V^S] + [M^A] (9.21) for the lines: (4.6) and (8.25), (8.36);
    ``tangent`` (P - 1, 3) unit tangents of all rows.
    """
    t1, t2 = tangent[blocks.before[j]], tangent[blocks.after[j]]
    b1, b2 = blocks.b1[j], blocks.b2[j]
    for r in range(3):
        for s in range(3):
            out[r, s] = b1 * t1[r] * t1[s] + b2 * t2[r] * t2[s]
        out[r, r] += blocks.a[j]


@helper(counted=False)
def solve_masses(blocks: MassBlocks, tangent: np.ndarray, forces: np.ndarray,
                 mass_index: np.ndarray, out: np.ndarray) -> None:
    """
    Write ``(m_j [I] + [Q^{P_j}])^-1 F_j`` of every lumped mass into ``out`` (M, 3): (9.25).

    ``forces`` (P, 3) N on all points, of which rows ``mass_index`` (M,) are the masses';
    ``tangent`` (P - 1, 3) unit tangents.  The blocks of :func:`mass_matrix`, solved
    without forming them: two Sherman-Morrison updates of ``a [I]``.
    """
    for j in range(mass_index.size):
        t1, t2 = tangent[blocks.before[j]], tangent[blocks.after[j]]
        f = forces[mass_index[j]]
        a, b2, shrink = blocks.a[j], blocks.b2[j], blocks.shrink[j]
        # (a I + b1 t1 t1^T)^-1 applied to F (x) and to t2 (z).
        tf = shrink * (t1[0] * f[0] + t1[1] * f[1] + t1[2] * f[2])
        tz = shrink * (t1[0] * t2[0] + t1[1] * t2[1] + t1[2] * t2[2])
        x0, x1, x2 = (f[0] - tf * t1[0]) / a, (f[1] - tf * t1[1]) / a, (f[2] - tf * t1[2]) / a
        z0, z1, z2 = ((t2[0] - tz * t1[0]) / a, (t2[1] - tz * t1[1]) / a,
                      (t2[2] - tz * t1[2]) / a)
        factor = (b2 * (t2[0] * x0 + t2[1] * x1 + t2[2] * x2)
                  / (1.0 + b2 * (t2[0] * z0 + t2[1] * z1 + t2[2] * z2)))
        out[j, 0] = x0 - factor * z0
        out[j, 1] = x1 - factor * z1
        out[j, 2] = x2 - factor * z2
