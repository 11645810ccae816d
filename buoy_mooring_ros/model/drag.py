"""
Viscous (Morison) drag on the buoy and the line segments: eqs. (7.8)-(7.22).

Buoy: rotational damping torque ``-1/2 rho_f A_B C_omega R_B^3 |omega| omega`` (7.8) and
translational drag on the velocity relative to the fluid at G (7.9), either axis by axis
in the buoy frame as the paper writes it, ``-1/2 rho_f A^(i) C_D^(i) |V_i| V_i b_i``
(7.10)-(7.12), or isotropic, ``-1/2 rho_f A^(1) C_D^(1) |V| V``.

Segments: each segment moves with the velocity of its midpoint (7.13), relative to the
fluid there (7.15).  The drag is the usual Morison split into the part along the segment,
``-1/2 rho_f (pi d l) C_DT |V.t| (V.t) t``, and the part normal to it,
``-1/2 rho_f (d l) C_DN |V_n| V_n`` (7.16) with ``V_n = V - (V.t) t``.  The paper builds
the normal directions h, s from the origin O (2.17)-(2.18), which makes its (7.16) depend
on where O is and undefined for a segment in line with O; the split used here is the
physical one it approximates (docs/model.md).  The segment drag is lumped on the
segment's end points by :mod:`buoy_mooring_ros.model.layout`'s weights (7.17).
"""

import math

import numpy as np

from buoy_mooring_ros.model.compiled import helper


@helper(counted=False)
def add_segment_drag(drag_tangential: np.ndarray, drag_normal: np.ndarray,
                     tangent: np.ndarray, relative_velocity: np.ndarray,
                     distributed: np.ndarray) -> None:
    """
    Add the drag force F_D of eq. (7.16) of every row to ``distributed`` (P - 1, 3), N.

    ``drag_tangential``, ``drag_normal`` (P - 1,) the layout's 1/2 rho_f A_T C_DT and
    1/2 rho_f A_N C_DN, kg/m; ``tangent`` (P - 1, 3) unit tangents;
    ``relative_velocity`` (P - 1, 3) midpoint velocity minus fluid velocity, m/s
    (7.25)-(7.28).
    """
    for r in range(tangent.shape[0]):
        t0, t1, t2 = tangent[r, 0], tangent[r, 1], tangent[r, 2]
        v0, v1, v2 = relative_velocity[r, 0], relative_velocity[r, 1], relative_velocity[r, 2]
        along = v0 * t0 + v1 * t1 + v2 * t2
        n0, n1, n2 = v0 - along * t0, v1 - along * t1, v2 - along * t2
        normal = drag_normal[r] * math.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        tangential = drag_tangential[r] * abs(along) * along
        distributed[r, 0] -= tangential * t0 + normal * n0
        distributed[r, 1] -= tangential * t1 + normal * n1
        distributed[r, 2] -= tangential * t2 + normal * n2


@helper(counted=False)
def buoy_drag(relative_velocity: np.ndarray, omega: np.ndarray, coefficient: np.ndarray,
              rotational_coefficient: float, isotropic: bool, torque: np.ndarray,
              force: np.ndarray) -> None:
    """
    Write the buoy's drag torque and force, each (3,), buoy frame: eq. (7.12).

    ``relative_velocity`` (3,) v^G - U_F^G (7.9), m/s; ``omega`` (3,) rad/s;
    ``coefficient`` (3,) 1/2 rho_f A^(i) C_D^(i), kg/m; ``rotational_coefficient``
    1/2 rho_f A_B C_omega R_B^3, kg m^2.
    """
    spin = math.sqrt(omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2])
    speed = math.sqrt(relative_velocity[0] ** 2 + relative_velocity[1] ** 2
                      + relative_velocity[2] ** 2)
    for d in range(3):
        torque[d] = -rotational_coefficient * spin * omega[d]
        if isotropic:
            force[d] = -coefficient[0] * speed * relative_velocity[d]
        else:
            force[d] = -coefficient[d] * abs(relative_velocity[d]) * relative_velocity[d]
