"""
Gravity, buoyancy and seabed touchdown: eqs. (5.1)-(5.5).

The net weight of the buoy is ``(M_0 - rho_f V_0) g`` and that of lumped mass m_j is
``(m_j - rho_f V_j) g``, both along -N_3.  A lumped mass below the seabed (height
``h_j = N_3 . OP_j < 0``, eq. (5.2)) is pushed up by ``k_E |h_j|`` (5.3).  The buoy does
not touch down.  Vectors are in whichever frame ``up`` (N_3) is given in: ``C[2]`` in the
buoy frame, ``(0, 0, 1)`` in the world frame.
"""

import numpy as np

from buoy_mooring_ros.model.compiled import helper


@helper(counted=False)
def point_forces(point_weight: np.ndarray, mass_index: np.ndarray, points: np.ndarray,
                 up: np.ndarray, seabed_stiffness: float, forces: np.ndarray) -> None:
    """
    Write chi_j N_3 of eq. (5.3) on every point into ``forces`` (P, 3), N.

    Lumped masses get net weight and seabed reaction; the attachment points P_0 get the
    net weight of the line mass lumped there (``half`` lumping), which acts on the buoy;
    the end points, whose motion is prescribed, get their share too but it is unused.
    ``point_weight`` (P,) the layout's net weights (m_j - rho_f V_j) g, N, and
    ``mass_index`` (M,) its points of the lumped masses; ``points`` (P, 3) in m; ``up``
    (3,) is N_3 in the frame of ``points``; ``seabed_stiffness`` k_E in N/m.
    """
    for p in range(points.shape[0]):
        chi = -point_weight[p]
        for d in range(3):
            forces[p, d] = chi * up[d]
    for p in mass_index:
        height = points[p, 0] * up[0] + points[p, 1] * up[1] + points[p, 2] * up[2]
        if height < 0.0:
            push = -seabed_stiffness * height
            for d in range(3):
                forces[p, d] += push * up[d]
