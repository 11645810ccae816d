"""
Orientation of the buoy frame B in the world frame N: eqs. (2.3)-(2.4) and (3.1).

The direction-cosine matrix ``C = [N C B]`` maps buoy-frame components to world-frame
components, ``v_N = C v_B`` (eq. (2.10)); its row ``C[2]`` is N_3 in buoy components.

Two sets of orientation coordinates are offered:

* Euler parameters (a unit quaternion ``[x, y, z, w]``, scalar last as in ROS and
  scipy), integrated with ``dq/dt = 1/2 q (x) (omega_B, 0)``: no singularity;
* the paper's space-three 1-2-3 angles ``theta_1..3`` (eq. (2.4)) with the rates (3.1),
  which divide by ``cos theta_2`` and are singular at ``theta_2 = +-90 deg``.
"""

import math

import numpy as np

from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel


@helper(counted=False)
def write_matrix_from_quaternion(q: np.ndarray, c: np.ndarray) -> None:
    """Write C (3, 3) of a quaternion ``[x, y, z, w]`` into ``c``; ``q`` need not be normalised."""
    norm = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    x, y, z, w = q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm
    c[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    c[0, 1] = 2.0 * (x * y - z * w)
    c[0, 2] = 2.0 * (x * z + y * w)
    c[1, 0] = 2.0 * (x * y + z * w)
    c[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    c[1, 2] = 2.0 * (y * z - x * w)
    c[2, 0] = 2.0 * (x * z - y * w)
    c[2, 1] = 2.0 * (y * z + x * w)
    c[2, 2] = 1.0 - 2.0 * (x * x + y * y)


@kernel
def matrix_from_quaternion(q: np.ndarray) -> np.ndarray:
    """Return C (3, 3) of a quaternion ``[x, y, z, w]``; ``q`` need not be normalised."""
    c = np.empty((3, 3))
    write_matrix_from_quaternion(q, c)
    return c


@helper(counted=False)
def quaternion_rate(q: np.ndarray, omega_b: np.ndarray, out: np.ndarray) -> None:
    """Write dq/dt (4,) into ``out`` for angular velocity ``omega_b`` (rad/s, buoy frame)."""
    x, y, z, w = q[0], q[1], q[2], q[3]
    p, r, s = omega_b[0], omega_b[1], omega_b[2]
    out[0] = 0.5 * (w * p + y * s - z * r)
    out[1] = 0.5 * (w * r + z * p - x * s)
    out[2] = 0.5 * (w * s + x * r - y * p)
    out[3] = 0.5 * (-x * p - y * r - z * s)


@helper(counted=False)
def write_matrix_from_angles(theta: np.ndarray, c: np.ndarray) -> None:
    """Write C (3, 3) of the space-three 1-2-3 angles ``theta`` (rad) into ``c``, eq. (2.4)."""
    s1, s2, s3 = math.sin(theta[0]), math.sin(theta[1]), math.sin(theta[2])
    c1, c2, c3 = math.cos(theta[0]), math.cos(theta[1]), math.cos(theta[2])
    c[0, 0], c[0, 1], c[0, 2] = c2 * c3, s1 * s2 * c3 - s3 * c1, c1 * s2 * c3 + s3 * s1
    c[1, 0], c[1, 1], c[1, 2] = c2 * s3, s1 * s2 * s3 + c3 * c1, c1 * s2 * s3 - c3 * s1
    c[2, 0], c[2, 1], c[2, 2] = -s2, s1 * c2, c1 * c2


@helper(counted=False)
def angle_rates(theta: np.ndarray, omega_b: np.ndarray, out: np.ndarray) -> None:
    """Write d theta / dt (3,) of the 1-2-3 angles into ``out``, eq. (3.1); singular at c2 = 0."""
    s1, s2 = math.sin(theta[0]), math.sin(theta[1])
    c1, c2 = math.cos(theta[0]), math.cos(theta[1])
    u1, u2, u3 = omega_b[0], omega_b[1], omega_b[2]
    lateral = (u2 * s1 + u3 * c1) / c2
    out[0] = u1 + s2 * lateral
    out[1] = u2 * c1 - u3 * s1
    out[2] = lateral


@helper(counted=False)
def write_orientation_matrix(orientation: np.ndarray, angles: bool, c: np.ndarray) -> None:
    """Write C (3, 3) of the orientation coordinates (1-2-3 angles (3,) or a quaternion (4,))."""
    if angles:
        write_matrix_from_angles(orientation, c)
    else:
        write_matrix_from_quaternion(orientation, c)


@kernel
def orientation_matrix(orientation: np.ndarray, angles: bool) -> np.ndarray:
    """Return C (3, 3) of the orientation coordinates: 1-2-3 angles (3,) or a quaternion (4,)."""
    c = np.empty((3, 3))
    write_orientation_matrix(orientation, angles, c)
    return c


@kernel
def quaternion_from_matrix(c: np.ndarray) -> np.ndarray:
    """Return the unit quaternion ``[x, y, z, w]`` (w >= 0) of a rotation matrix."""
    trace = c[0, 0] + c[1, 1] + c[2, 2]
    q = np.empty(4)
    i = 3
    largest = trace
    for m in range(3):
        if c[m, m] > largest:
            i, largest = m, c[m, m]
    if i == 3:
        w = 0.5 * math.sqrt(1.0 + trace)
        q[0] = (c[2, 1] - c[1, 2]) / (4.0 * w)
        q[1] = (c[0, 2] - c[2, 0]) / (4.0 * w)
        q[2] = (c[1, 0] - c[0, 1]) / (4.0 * w)
        q[3] = w
    else:
        j, k = (i + 1) % 3, (i + 2) % 3
        q[i] = 0.5 * math.sqrt(1.0 + c[i, i] - c[j, j] - c[k, k])
        q[j] = (c[j, i] + c[i, j]) / (4.0 * q[i])
        q[k] = (c[k, i] + c[i, k]) / (4.0 * q[i])
        q[3] = (c[k, j] - c[j, k]) / (4.0 * q[i])
    if q[3] < 0.0:
        q *= -1.0
    return q


@kernel
def angles_from_matrix(c: np.ndarray) -> np.ndarray:
    """Return the space-three 1-2-3 angles (rad) of C, inverting eq. (2.4)."""
    theta = np.empty(3)
    theta[1] = -math.asin(min(max(c[2, 0], -1.0), 1.0))
    theta[0] = math.atan2(c[2, 1], c[2, 2])
    theta[2] = math.atan2(c[1, 0], c[0, 0])
    return theta


@kernel
def matrix_from_rotation_vector(phi: np.ndarray, out: np.ndarray) -> None:
    """Write the rotation matrix (3, 3) of a rotation vector ``phi`` (3,) rad (Rodrigues)."""
    angle = math.sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2])
    if angle < 1e-8:        # series to second order (the rounding of the closed form)
        a, b = 1.0, 0.5
    else:
        a, b = math.sin(angle) / angle, (1.0 - math.cos(angle)) / (angle * angle)
    x, y, z = phi[0], phi[1], phi[2]
    out[0, 0] = 1.0 - b * (y * y + z * z)
    out[1, 1] = 1.0 - b * (x * x + z * z)
    out[2, 2] = 1.0 - b * (x * x + y * y)
    out[0, 1], out[1, 0] = -a * z + b * x * y, a * z + b * x * y
    out[0, 2], out[2, 0] = a * y + b * x * z, -a * y + b * x * z
    out[1, 2], out[2, 1] = -a * x + b * y * z, a * x + b * y * z


def rotation_vector_matrix(phi: np.ndarray) -> np.ndarray:
    """Return the rotation matrix (3, 3) of a rotation vector ``phi`` (rad), Rodrigues."""
    out = np.empty((3, 3))
    matrix_from_rotation_vector(np.ascontiguousarray(phi, dtype=float), out)
    return out
