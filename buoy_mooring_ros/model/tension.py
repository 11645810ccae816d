"""
Tension-only springs and structural damping of the segments: eqs. (2.14)-(2.19), (6.1)-(7.7).

Segment S_k joins P_{k-1} and P_k.  Its tension is ``B_k = k_k Z_9,k`` with the
elongation ``Z_9,k = max(0, |P_{k-1}P_k| - l_k)`` (6.1), so a slack segment carries
nothing; its structural damping force ``g_k t_k`` on P_k (and ``-g_k t_k`` on P_{k-1}),
with ``g_k = -C^S_k ((v^{P_k} - v^{P_{k-1}}) . t_k)``, acts only while the segment is
taut (7.4)-(7.5); on a line with ``slack_damping`` (MoorDyn's convention, not the
paper's) it acts at any length, so that it does not jump where the segment goes taut.
The generalized forces (6.2)-(6.6), (7.6)-(7.7) are these point forces projected on the
partial velocities, which for the paper's generalized speeds (absolute velocities of P_j
and G in B components) is the force itself on each lumped mass and the force and moment
at P_0 on the buoy; :mod:`buoy_mooring_ros.model.assembly` does that.

All arrays are in one frame (the buoy frame B in the equations of motion, the world frame
N in the static solver): the functions do not care which.
"""

import math

import numpy as np

from buoy_mooring_ros.model.compiled import helper


@helper(counted=False)
def segment_geometry(points: np.ndarray, length: np.ndarray, tangent: np.ndarray) -> None:
    """
    Write the lengths Z_4,k (2.15), m, and unit tangents t_k (2.16) of every row.

    ``points`` (P, 3), m; ``length`` (P - 1,) and ``tangent`` (P - 1, 3) are written;
    a row of zero length gets a zero tangent.
    """
    for r in range(points.shape[0] - 1):
        c0 = points[r + 1, 0] - points[r, 0]
        c1 = points[r + 1, 1] - points[r, 1]
        c2 = points[r + 1, 2] - points[r, 2]
        size = math.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
        scale = size if size > 0.0 else 1.0
        length[r] = size
        tangent[r, 0], tangent[r, 1], tangent[r, 2] = c0 / scale, c1 / scale, c2 / scale


@helper(counted=False)
def axial_forces(unstretched: np.ndarray, stiffness: np.ndarray, damping: np.ndarray,
                 slack_damping: np.ndarray, velocities: np.ndarray, length: np.ndarray,
                 tangent: np.ndarray, tension: np.ndarray, on_start: np.ndarray) -> None:
    """
    Write the tension and the axial force of every row: eqs. (6.1)-(7.5).

    Parameters
    ----------
    unstretched, stiffness, damping, slack_damping : ndarray, shape (P - 1,)
        Line properties per row (the layout's ``length``, ``stiffness``, ``damping`` and
        ``slack_damping``): unstretched length l_k (m), k_k (N/m), C^S_k (N s/m) and the
        C^S_k that acts while the segment is slack (0 as in (7.5), N s/m).
    velocities : ndarray, shape (P, 3)
        Velocities of all points (xi of eq. (7.1)), m/s.
    length, tangent : ndarray, shapes (P - 1,) and (P - 1, 3)
        From :func:`segment_geometry`, m.
    tension : ndarray, shape (P - 1,)
        Out: B_k = k_k Z_9,k (6.1), N; zero on slack segments and non-segment rows.
    on_start : ndarray, shape (P - 1, 3)
        Out: force of segment S_k on P_{k-1}, ``(B_k - g_k) t_k`` with the damping force
        g_k of eq. (7.5) (while slack, that of ``slack_damping``), N; the force on P_k
        is its negative (eqs. (6.4)-(6.6), (7.4)).

    """
    for r in range(length.size):
        t0, t1, t2 = tangent[r, 0], tangent[r, 1], tangent[r, 2]
        elongation = max(length[r] - unstretched[r], 0.0)
        pull = stiffness[r] * elongation
        tension[r] = pull
        damping_force = 0.0
        coefficient = damping[r] if elongation > 0.0 else slack_damping[r]
        if coefficient != 0.0:
            rate = ((velocities[r + 1, 0] - velocities[r, 0]) * t0
                    + (velocities[r + 1, 1] - velocities[r, 1]) * t1
                    + (velocities[r + 1, 2] - velocities[r, 2]) * t2)
            damping_force = -coefficient * rate
        axial = pull - damping_force
        on_start[r, 0], on_start[r, 1], on_start[r, 2] = axial * t0, axial * t1, axial * t2
