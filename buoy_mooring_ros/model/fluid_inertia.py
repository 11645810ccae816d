"""
Fluid inertia and added mass of the buoy and the line segments: eqs. (8.1)-(8.41).

Buoy: the fluid-inertia force ``[E] a_F`` with ``[E] = rho_f V_0 [I] + [A]`` (8.2)-(8.10),
where a_F is the material acceleration Du/Dt of the undisturbed fluid at G (8.1), and the
added-mass inertia ``-[A] a^G`` (8.5), (8.11)-(8.12), which enters the buoy's mass matrix
(translational only; the paper neglects the rotational added inertia).

Segments: ``[E^S] a_F`` at the midpoint with ``[E^S] = rho_f V^S ([I] + C_a,n ([I] - t t^T)
+ C_a,t t t^T)`` (8.13)-(8.17) (the paper: C_a,n = 1, C_a,t = 0), lumped on the end points
like the drag (8.19)-(8.22); the segment added mass ``[A^S] = rho_f V^S (C_a,n ([I] - t t^T)
+ C_a,t t t^T)`` lumped on the masses (8.23)-(8.25), giving each mass a 3x3 block
``[Q^{P_k}]`` of the block-diagonal added-mass matrix (8.36).
"""

from dataclasses import dataclass

import numpy as np

from buoy_mooring_ros.model.layout import LineLayout


def segment_fluid_inertia(layout: LineLayout, fluid_density: float, tangent: np.ndarray,
                          fluid_acceleration: np.ndarray) -> np.ndarray:
    """
    Return ``[E^S] a_F`` of eq. (8.16) on every row, shape (P - 1, 3), N.

    ``tangent`` (P - 1, 3); ``fluid_acceleration`` (P - 1, 3) Du/Dt at the midpoints, m/s^2.
    """
    along = np.einsum('ij,ij->i', fluid_acceleration, tangent)[:, None] * tangent
    return ((fluid_density * layout.volume + layout.inertia_normal)[:, None]
            * fluid_acceleration
            + (layout.inertia_tangential - layout.inertia_normal)[:, None] * along)


@dataclass(frozen=True)
class MassBlocks:
    """
    The 3x3 mass blocks ``m_j [I] + [Q^{P_j}]`` of the lumped masses, (4.6), (8.25), (8.36).

    Each is ``a [I] + b_1 t_1 t_1^T + b_2 t_2 t_2^T`` with t_1, t_2 the tangents of the
    segments before and after P_j (rows ``before`` and ``after``); a, b_1, b_2 (M, 1), kg,
    depend on the layout only and are computed once by :func:`mass_blocks`.
    """

    before: np.ndarray      # (M,) row of S_j
    after: np.ndarray       # (M,) row of S_{j+1}
    a: np.ndarray           # (M, 1) m_j + the lumped normal added masses, kg
    b1: np.ndarray          # (M, 1) lumped (C_a,t - C_a,n) rho_f V of S_j, kg
    b2: np.ndarray          # (M, 1) the same of S_{j+1}, kg
    shrink: np.ndarray      # (M, 1) b_1 / (a + b_1), of the first Sherman-Morrison update


def mass_blocks(layout: LineLayout) -> MassBlocks:
    """Return the tangent-independent coefficients of the lumped masses' blocks."""
    mass = layout.mass_index
    before, after = mass - 1, mass
    w_before, w_after = layout.to_right[before], layout.to_left[after]
    axial = layout.inertia_tangential - layout.inertia_normal
    a = (layout.point_mass[mass] + w_before * layout.inertia_normal[before]
         + w_after * layout.inertia_normal[after])[:, None]
    b1 = (w_before * axial[before])[:, None]
    return MassBlocks(before=before, after=after, a=a, b1=b1,
                      b2=(w_after * axial[after])[:, None], shrink=b1 / (a + b1))


def mass_matrices(blocks: MassBlocks, tangent: np.ndarray) -> np.ndarray:
    """
    Return the 3x3 mass blocks ``m_j [I] + [Q^{P_j}]`` of every lumped mass, (M, 3, 3), kg.

    The blocks of [A^S] = [V^S] + [M^A] (9.21) for the lines: (4.6) and (8.25), (8.36);
    ``tangent`` (P - 1, 3) unit tangents of all rows.
    """
    t1, t2 = tangent[blocks.before], tangent[blocks.after]
    out = (blocks.b1[:, :, None] * t1[:, :, None] * t1[:, None, :]
           + blocks.b2[:, :, None] * t2[:, :, None] * t2[:, None, :])
    out[:, [0, 1, 2], [0, 1, 2]] += blocks.a
    return out


def solve_masses(blocks: MassBlocks, tangent: np.ndarray, force: np.ndarray) -> np.ndarray:
    """
    Return ``(m_j [I] + [Q^{P_j}])^-1 F_j`` for every lumped mass, (M, 3): (9.25).

    The blocks of :func:`mass_matrices`, solved without forming them: two Sherman-Morrison
    updates of ``a [I]`` (``force`` (M, 3) in N, ``tangent`` (P - 1, 3) unit tangents).
    """
    a, b2, shrink = blocks.a, blocks.b2, blocks.shrink
    t1, t2 = tangent[blocks.before], tangent[blocks.after]

    def first(x):
        """Apply (a I + b1 t1 t1^T)^-1 to x (M, 3)."""
        return (x - shrink * np.einsum('ij,ij->i', t1, x)[:, None] * t1) / a

    x, z = first(force), first(t2)
    return x - (b2 * np.einsum('ij,ij->i', t2, x)[:, None]
                / (1.0 + b2 * np.einsum('ij,ij->i', t2, z)[:, None])) * z
