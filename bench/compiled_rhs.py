"""
A compiled (numba) right-hand side of the model: a prototype measurement for issue #6.

Not used by the package: nothing in ``buoy_mooring_ros/`` imports numba or this file.  It
answers the question of issue #6, "what would reach >= 200 simulated seconds per wall
second on the §11 case", by measuring what a compiled ``MooringModel.rhs`` gives:

* :func:`compile_rhs` builds ``rhs(t, y) -> dy/dt`` from a built :class:`MooringModel`
  (any parameter file): one ``@numba.njit`` loop over the points, rows and masses doing
  exactly what :meth:`MooringModel.evaluate` computes (positions (2.12)-(2.13), tension
  and damping (6.1)-(7.7), segment drag (7.16) and fluid inertia (8.16), the fluid field
  of :class:`~buoy_mooring_ros.model.waves.FluidField` (``stokes2`` or ``airy``, with a
  current), gravity and seabed (5.3), the mass blocks (9.25) by Sherman-Morrison, the
  buoy (4.2)-(4.4), (3.5), (7.12), (8.11), (8.45), the kinematics (3.1)-(3.3)), for the
  quaternion and the angle coordinates and both buoy drag models.  Fixed end points only
  (no ``set_end_point`` motions) and a plain FluidField (no ramp); the fluid and the
  external load are taken from the model again whenever the model's objects change.
* a check: the compiled rhs against ``model.rhs`` on states of a short run of §11 with
  its waves (and on variants: angles, isotropic drag, airy waves with a current, an
  external load in both frames); the script exits with status 1 if the largest
  difference relative to the largest value exceeds 1e-10;
* measurements, as Markdown tables: rhs cost (numpy, compiled; per lumped mass);
  throughput of ``integrate.Stepper(model, y0, 'ROS34PW2', rtol=r, atol=r)`` advanced in
  0.01 s ticks over 1 s of warm-up and 5 s timed, for r = 1e-5 and 1e-4, with the numpy
  and with the compiled rhs (:class:`SwappedRhs`: assigned to ``model.rhs`` on the
  instance, which the Stepper hands to its solver; the Jacobian
  (:class:`jacobian.StiffJacobian`) never calls the rhs; the count of compiled calls is
  checked against nfev), with the RMS of the buoy-end tensions against the DOP853
  reference of ``compare_moordyn.reference``; the cProfile of the compiled run on §11
  at 1e-4.

Run from the repository root::

    .venv/bin/python -m pip install numba
    .venv/bin/python bench/compiled_rhs.py            # --help for options

The first call compiles (cached in ``__pycache__``, numba's ``cache=True``); the compile
time is printed on its own and no timing includes it.

Measurements
------------

Measured with the PI step controller of commit 2ac5e7c (``rosenbrock.PI_GAIN``; the
model's code as in ff22c2f).  2 cores shared with other jobs, load average 1.5-1.8
during the runs; two full runs, ranges are over both (numba 0.68.1, numpy 2.4.6,
OpenBLAS 0.3.31).  Compile time of the kernel (first call, no cache): 6.0 s; from
numba's cache: 0.25 s.

Check: max |compiled - numpy| / max |numpy| = 0 on the §11 states (bit for bit: the
compiled sums follow numpy's order, OpenBLAS's fused chains where numpy uses ``@``) and
<= 2e-20 on the variants; numpy against itself with the state rounded differently moves
by up to 1.9e-8 there (the accelerations near equilibrium are differences of tension
terms 1e4-1e5 times larger), so a compiled rhs summing in any other order would sit at
~1e-10, the check's limit.

=========== ====== ============ =============== ================ ===================
case        masses numpy rhs us compiled rhs us  us/mass numpy   us/mass compiled
=========== ====== ============ =============== ================ ===================
paper_11        30    203-297         8.0-10.1     6.8-9.9          0.27-0.34
paper_10_3      10    197-250         4.7-4.9     20-25             0.47-0.49
fine_8x100     800    651-916         136-143      0.81-1.15        0.17-0.18
=========== ====== ============ =============== ================ ===================

Throughput, ROS34PW2 (sim s / wall s over 5 s after 1 s of warm-up, 0.01 s ticks; RMS
of the buoy-end tensions against DOP853 at 1e-9, N):

=========== ===== ============= ================ ========== =============
case        rtol  numpy         compiled         RMS numpy  RMS compiled
=========== ===== ============= ================ ========== =============
paper_11    1e-5    3.4-3.7      12.5-13.1        0.0135     0.0155
paper_11    1e-4   10.2-11.1     27.9-31.3        0.058      0.055
paper_10_3  1e-5   30-35         90-134           0.0082     0.0082
paper_10_3  1e-4   78-131       244-347           0.197      0.197
fine_8x100  1e-5    6.7-6.8      11.3-11.4        0.0040     0.0040
fine_8x100  1e-4   17-24         28-37            0.333      0.333
=========== ===== ============= ================ ========== =============

(Same steps with both right-hand sides except on §11, where the step sequences part at
rounding level, most likely through numpy's vectorised ``exp``, which differs from libm's
in the last bit for ~5 % of arguments on this machine: 650 / 631 steps at 1e-5,
253 / 249 at 1e-4.)  Where the time goes then (cProfile, §11, 1e-4, compiled rhs, 6 s
simulated, 262 steps): compiled rhs 7 % (13 us a call with the profiler), Jacobian 16-17 %
(470-770 us a call, 12 a simulated second), splu of W 22-24 % (270-380 us, 31 a
simulated second), SuperLU solves 8-9 %, and 44-45 % the integrator's own Python (350-550
us a step: the stages, I - c J in scipy.sparse, error norm, step control, dense output).
At 50 steps per simulated second, 200 sim s / wall s leaves 100 us a step for everything:
compiling the rhs alone cannot get there.
"""
import argparse
import cProfile
import io
import math
import os
from pathlib import Path
import pstats
import sys
import time
import timeit
from typing import Callable

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import compare_moordyn  # noqa: E402
from llvmlite import ir  # noqa: E402
import moordyn_cases  # noqa: E402
import numba  # noqa: E402
from numba import types  # noqa: E402
from numba.core import cgutils  # noqa: E402
from numba.extending import intrinsic  # noqa: E402
import numpy as np  # noqa: E402

from buoy_mooring_ros.model import config  # noqa: E402
from buoy_mooring_ros.model import integrate  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402
from buoy_mooring_ros.model.waves import FluidField  # noqa: E402

CASES = ('paper_11', 'paper_10_3', 'fine_8x100')
TOLERANCES = (1e-5, 1e-4)
CHECK_LIMIT = 1e-10
"""Largest accepted max |compiled - numpy| / max |numpy| of the check."""

# Columns of the per-row property table (P - 1, 11) handed to the kernel.
R_LENGTH, R_STIFFNESS, R_DAMPING, R_VOLUME, R_DRAG_T, R_DRAG_N = range(6)
R_INERTIA_N, R_INERTIA_T, R_TO_LEFT, R_TO_RIGHT, R_SEGMENT = range(6, 11)
# Entries of the buoy/global parameter vector.
(B_NET_WEIGHT, B_ROT_DRAG, B_ISOTROPIC, B_SEABED, B_RHO, B_ANGLES, B_CALM, B_DEPTH,
 B_WORLD_LOAD) = range(9)
B_INERTIA, B_GYRO, B_DRAG, B_FORCE, B_TORQUE, B_CURRENT = 9, 12, 15, 18, 21, 24
B_MASS, B_FLUID_INERTIA = 27, 30      # (3,) each: translational mass, rho V_0 + [A]
B_SIZE = 33
# Columns of the wave-term table (n_terms, 13): wave vector (3), K, K h, Omega, Psi, eta
# amplitude, then the weight rows w_horizontal (3) and w_vertical (3) of FluidField.
W_VECTOR, W_K, W_KH, W_OMEGA, W_PSI, W_ETA, W_HORIZONTAL, W_VERTICAL = 0, 3, 4, 5, 6, 7, 8, 11
W_SIZE = 14


@intrinsic
def fma(typingctx, a, b, c):
    """Return a * b + c with one rounding (LLVM's llvm.fma.f64), as OpenBLAS computes."""
    signature = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, sig, args):
        double = ir.DoubleType()
        function = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(double, [double, double, double]), 'llvm.fma.f64')
        return builder.call(function, args)

    return signature, codegen


@numba.njit(cache=True, inline='always')
def _blas3(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> float:
    """
    Return a . b summed as numpy's ``@`` (OpenBLAS) does for 3-vectors.

    A chain of fused multiply-adds from the first component on; matching it (and
    einsum's order, (a0 b0 + a2 b2) + a1 b1, where numpy uses einsum) keeps the compiled
    rhs equal to the numpy one to the last bit in most entries.  Any order is as
    accurate; the segment tensions (k ~ 3e4 N/m against masses of 0.2 kg) amplify a
    one-ulp difference in a position to ~1e-10 m/s^2 in the accelerations.
    """
    return fma(a2, b2, fma(a1, b1, a0 * b0))


@numba.njit(cache=True, inline='always')
def _turn(turn: np.ndarray, r0: float, r1: float, r2: float, d: int) -> float:
    """
    Return component ``d`` of omega x r as numpy's ``r @ vector.skew(omega).T``.

    ``turn`` (3, 3) is that matrix, ``[[0, w2, -w1], [-w2, 0, w0], [w1, -w0, 0]]``; the
    zeros take part in the fused chain as they do in OpenBLAS.
    """
    return _blas3(r0, r1, r2, turn[0, d], turn[1, d], turn[2, d])


@numba.njit(cache=True)
def _kinematics(x: np.ndarray, t: float, terms: np.ndarray, current: np.ndarray,
                depth: float, u: np.ndarray, a: np.ndarray) -> None:
    """
    Write the fluid velocity (m/s) and material acceleration (m/s^2) at x (m) into u, a.

    ``x`` (n, 3) world frame, ``t`` s; FluidField.kinematics term by term (W4)-(W5):
    zero above the surface, z clipped to [0, h + eta].  ``terms`` (n_terms, 13).
    """
    n_terms = terms.shape[0]
    cos = np.empty(n_terms)
    sin = np.empty(n_terms)
    p = np.empty(n_terms)
    q = np.empty(n_terms)
    horizontal = np.empty(3)
    vertical = np.empty(3)
    for i in range(x.shape[0]):
        x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
        surface = 0.0
        for j in range(n_terms):
            theta = _blas3(x0, x1, x2, terms[j, 0], terms[j, 1], terms[j, 2]) \
                + (terms[j, W_PSI] - terms[j, W_OMEGA] * t)
            cos[j] = math.cos(theta)
            sin[j] = math.sin(theta)
            if j == 0:
                surface = cos[j] * terms[j, W_ETA]
            else:
                surface = fma(cos[j], terms[j, W_ETA], surface)
        surface += depth
        if not x2 <= surface:
            for d in range(3):
                u[i, d] = 0.0
                a[i, d] = 0.0
            continue
        z = min(max(x2, 0.0), surface)
        for j in range(n_terms):
            kz = z * terms[j, W_K]
            up = math.exp(kz - terms[j, W_KH])
            down = math.exp(-kz - terms[j, W_KH])
            p[j] = up + down
            q[j] = up - down
        for d in range(3):
            s = p[0] * cos[0] * terms[0, W_HORIZONTAL + d]
            r = q[0] * sin[0] * terms[0, W_VERTICAL + d]
            for j in range(1, n_terms):
                s = fma(p[j] * cos[j], terms[j, W_HORIZONTAL + d], s)
                r = fma(q[j] * sin[j], terms[j, W_VERTICAL + d], r)
            u[i, d] = s + r + current[d]
        for j in range(n_terms):
            rate = terms[j, W_OMEGA] - _blas3(u[i, 0], u[i, 1], u[i, 2],
                                              terms[j, 0], terms[j, 1], terms[j, 2])
            lift = u[i, 2] * terms[j, W_K]
            ps, qc = p[j] * sin[j], q[j] * cos[j]
            along_h = rate * ps + lift * qc
            along_v = lift * ps - rate * qc
            for d in range(3):
                if j == 0:
                    horizontal[d] = along_h * terms[j, W_HORIZONTAL + d]
                    vertical[d] = along_v * terms[j, W_VERTICAL + d]
                else:
                    horizontal[d] = fma(along_h, terms[j, W_HORIZONTAL + d], horizontal[d])
                    vertical[d] = fma(along_v, terms[j, W_VERTICAL + d], vertical[d])
        for d in range(3):
            a[i, d] = horizontal[d] + vertical[d]


@numba.njit(cache=True)
def _rhs(t: float, y: np.ndarray, rows: np.ndarray, point_mass: np.ndarray,
         point_weight: np.ndarray, lines: np.ndarray, attachment: np.ndarray,
         ends: np.ndarray, buoy: np.ndarray, terms: np.ndarray) -> np.ndarray:
    """
    Return dy/dt of MooringModel.evaluate at ``t`` (s), state ``y``, in one pass.

    ``rows`` (P - 1, 11) per-row properties (see R_*); ``point_mass`` (P,) kg,
    ``point_weight`` (P,) N; ``lines`` (nu, 2) first point and number of masses of each
    line; ``attachment`` (nu, 3) m, buoy frame; ``ends`` (nu, 6) end point position (m)
    and velocity (m/s), world frame; ``buoy`` (33,) see B_*; ``terms`` the wave terms.
    Tension and damping as tension.py: k max(|chord| - l, 0) (6.1), damping only in the
    segments longer than unstretched.
    """
    n_rows = rows.shape[0]
    n_points = n_rows + 1
    nu = lines.shape[0]
    angles = buoy[B_ANGLES] != 0.0
    k = 3 if angles else 4
    n_masses = 0
    for line in range(nu):
        n_masses += lines[line, 1]
    n_q = k + 3 + 3 * n_masses
    ydot = np.empty(y.size)

    # Direction cosines C = [N C B] (rotation.py).
    c = np.empty((3, 3))
    if angles:
        s1, s2, s3 = math.sin(y[0]), math.sin(y[1]), math.sin(y[2])
        c1, c2, c3 = math.cos(y[0]), math.cos(y[1]), math.cos(y[2])
        c[0, 0], c[0, 1], c[0, 2] = c2 * c3, s1 * s2 * c3 - s3 * c1, c1 * s2 * c3 + s3 * s1
        c[1, 0], c[1, 1], c[1, 2] = c2 * s3, s1 * s2 * s3 + c3 * c1, c1 * s2 * s3 - c3 * s1
        c[2, 0], c[2, 1], c[2, 2] = -s2, s1 * c2, c1 * c2
    else:
        norm = math.sqrt(fma(y[3], y[3], _blas3(y[0], y[1], y[2], y[0], y[1], y[2])))
        qx, qy, qz, qw = y[0] / norm, y[1] / norm, y[2] / norm, y[3] / norm
        c[0, 0] = 1.0 - 2.0 * (qy * qy + qz * qz)
        c[0, 1] = 2.0 * (qx * qy - qz * qw)
        c[0, 2] = 2.0 * (qx * qz + qy * qw)
        c[1, 0] = 2.0 * (qx * qy + qz * qw)
        c[1, 1] = 1.0 - 2.0 * (qx * qx + qz * qz)
        c[1, 2] = 2.0 * (qy * qz - qx * qw)
        c[2, 0] = 2.0 * (qx * qz - qy * qw)
        c[2, 1] = 2.0 * (qy * qz + qx * qw)
        c[2, 2] = 1.0 - 2.0 * (qx * qx + qy * qy)
    up = c[2]
    om0, om1, om2 = y[n_q], y[n_q + 1], y[n_q + 2]
    v0, v1, v2 = y[n_q + 3], y[n_q + 4], y[n_q + 5]
    turn = np.array([[0.0, om2, -om1], [-om2, 0.0, om0], [om1, -om0, 0.0]])

    # Positions (2.12)-(2.13) and velocities (7.1)-(7.3) of all points, buoy frame.
    points = np.empty((n_points, 3))
    velocities = np.empty((n_points, 3))
    mass_point = np.empty(n_masses, np.int64)
    mass_line = np.empty(n_masses, np.int64)
    j = 0
    for line in range(nu):
        start, count = lines[line, 0], lines[line, 1]
        p0, p1, p2 = attachment[line, 0], attachment[line, 1], attachment[line, 2]
        a0, a1, a2 = y[k] + p0, y[k + 1] + p1, y[k + 2] + p2
        points[start, 0], points[start, 1], points[start, 2] = a0, a1, a2
        velocities[start, 0] = v0 + _turn(turn, p0, p1, p2, 0)
        velocities[start, 1] = v1 + _turn(turn, p0, p1, p2, 1)
        velocities[start, 2] = v2 + _turn(turn, p0, p1, p2, 2)
        for i in range(count):
            point = start + 1 + i
            mass_point[j], mass_line[j] = point, line
            iq, iu = k + 3 + 3 * j, n_q + 6 + 3 * j
            points[point, 0] = a0 + y[iq]
            points[point, 1] = a1 + y[iq + 1]
            points[point, 2] = a2 + y[iq + 2]
            velocities[point, 0] = y[iu]
            velocities[point, 1] = y[iu + 1]
            velocities[point, 2] = y[iu + 2]
            j += 1
        end = start + count + 1
        for d in range(3):
            points[end, d] = _blas3(ends[line, 0], ends[line, 1], ends[line, 2],
                                    c[0, d], c[1, d], c[2, d])
            velocities[end, d] = _blas3(ends[line, 3], ends[line, 4], ends[line, 5],
                                        c[0, d], c[1, d], c[2, d])

    # Segment geometry, tension and damping (tension.py), relative velocity at the
    # midpoints (7.13)-(7.15).
    tangent = np.empty((n_rows, 3))
    on_start = np.empty((n_rows, 3))
    relative = np.empty((n_rows, 3))
    for r in range(n_rows):
        ch0 = points[r + 1, 0] - points[r, 0]
        ch1 = points[r + 1, 1] - points[r, 1]
        ch2 = points[r + 1, 2] - points[r, 2]
        length = math.sqrt((ch0 * ch0 + ch2 * ch2) + ch1 * ch1)
        scale = length if length > 0.0 else 1.0
        t0, t1, t2 = ch0 / scale, ch1 / scale, ch2 / scale
        tangent[r, 0], tangent[r, 1], tangent[r, 2] = t0, t1, t2
        elongation = max(length - rows[r, R_LENGTH], 0.0)
        tension = rows[r, R_STIFFNESS] * elongation
        rate = (((velocities[r + 1, 0] - velocities[r, 0]) * t0
                 + (velocities[r + 1, 2] - velocities[r, 2]) * t2)
                + (velocities[r + 1, 1] - velocities[r, 1]) * t1)
        damping = -rows[r, R_DAMPING] * rate if elongation > 0.0 else 0.0
        axial = tension - damping
        on_start[r, 0], on_start[r, 1], on_start[r, 2] = axial * t0, axial * t1, axial * t2
        for d in range(3):
            relative[r, d] = 0.5 * (velocities[r + 1, d] + velocities[r, d])

    # Fluid velocity and acceleration at the segment midpoints and at G, world frame
    # (waves.py), used in the buoy frame; segment fluid inertia (8.16).
    distributed = np.zeros((n_rows, 3))
    fluid_g = np.zeros(3)
    accel_g = np.zeros(3)
    rho = buoy[B_RHO]
    if buoy[B_CALM] == 0.0:
        n_segments = 0
        for r in range(n_rows):
            if rows[r, R_SEGMENT] != 0.0:
                n_segments += 1
        world = np.empty((n_segments + 1, 3))
        segment = np.empty(n_segments, np.int64)
        s = 0
        for r in range(n_rows):
            if rows[r, R_SEGMENT] != 0.0:
                segment[s] = r
                m0 = 0.5 * (points[r, 0] + points[r + 1, 0])
                m1 = 0.5 * (points[r, 1] + points[r + 1, 1])
                m2 = 0.5 * (points[r, 2] + points[r + 1, 2])
                for d in range(3):
                    world[s, d] = _blas3(m0, m1, m2, c[d, 0], c[d, 1], c[d, 2])
                s += 1
        for d in range(3):
            world[n_segments, d] = _blas3(y[k], y[k + 1], y[k + 2], c[d, 0], c[d, 1], c[d, 2])
        u_world = np.empty((n_segments + 1, 3))
        a_world = np.empty((n_segments + 1, 3))
        _kinematics(world, t, terms, buoy[B_CURRENT:B_CURRENT + 3], buoy[B_DEPTH],
                    u_world, a_world)
        u_body = np.empty(3)
        a_body = np.empty(3)
        for s in range(n_segments + 1):
            for d in range(3):
                u_body[d] = _blas3(u_world[s, 0], u_world[s, 1], u_world[s, 2],
                                   c[0, d], c[1, d], c[2, d])
                a_body[d] = _blas3(a_world[s, 0], a_world[s, 1], a_world[s, 2],
                                   c[0, d], c[1, d], c[2, d])
            if s == n_segments:
                for d in range(3):
                    fluid_g[d], accel_g[d] = u_body[d], a_body[d]
                continue
            r = segment[s]
            for d in range(3):
                relative[r, d] -= u_body[d]
            along = ((a_body[0] * tangent[r, 0] + a_body[2] * tangent[r, 2])
                     + a_body[1] * tangent[r, 1])
            isotropic = rho * rows[r, R_VOLUME] + rows[r, R_INERTIA_N]
            axial = rows[r, R_INERTIA_T] - rows[r, R_INERTIA_N]
            for d in range(3):
                distributed[r, d] = isotropic * a_body[d] + axial * (along * tangent[r, d])

    # Segment drag (7.16) and line loads on every point (6.4), (7.7), (7.17), (5.3).
    forces = np.empty((n_points, 3))
    for point in range(n_points):
        chi = -point_weight[point]
        for d in range(3):
            forces[point, d] = chi * up[d]
    seabed = buoy[B_SEABED]
    for j in range(n_masses):
        point = mass_point[j]
        height = _blas3(points[point, 0], points[point, 1], points[point, 2],
                        up[0], up[1], up[2])
        chi = -point_weight[point] + seabed * max(-height, 0.0)
        for d in range(3):
            forces[point, d] = chi * up[d]
    for r in range(n_rows):
        t0, t1, t2 = tangent[r, 0], tangent[r, 1], tangent[r, 2]
        along = (relative[r, 0] * t0 + relative[r, 2] * t2) + relative[r, 1] * t1
        n0 = relative[r, 0] - along * t0
        n1 = relative[r, 1] - along * t1
        n2 = relative[r, 2] - along * t2
        normal_speed = math.sqrt((n0 * n0 + n2 * n2) + n1 * n1)
        tangential = rows[r, R_DRAG_T] * abs(along) * along
        normal = rows[r, R_DRAG_N] * normal_speed
        distributed[r, 0] += -(tangential * t0 + normal * n0)
        distributed[r, 1] += -(tangential * t1 + normal * n1)
        distributed[r, 2] += -(tangential * t2 + normal * n2)
        to_left = rows[r, R_TO_LEFT]
        for d in range(3):
            forces[r, d] += on_start[r, d] + to_left * distributed[r, d]
    for r in range(n_rows):
        to_right = rows[r, R_TO_RIGHT]
        for d in range(3):
            forces[r + 1, d] += to_right * distributed[r, d] - on_start[r, d]

    # Kinematics of the lines (3.3) and the mass blocks (9.25) by two Sherman-Morrison
    # updates (fluid_inertia.solve_masses).
    for j in range(n_masses):
        point, line = mass_point[j], mass_line[j]
        iq, iu = k + 3 + 3 * j, n_q + 6 + 3 * j
        attach = lines[line, 0]
        qx, qy, qz = y[iq], y[iq + 1], y[iq + 2]
        ydot[iq] = y[iu] - velocities[attach, 0] - _turn(turn, qx, qy, qz, 0)
        ydot[iq + 1] = y[iu + 1] - velocities[attach, 1] - _turn(turn, qx, qy, qz, 1)
        ydot[iq + 2] = y[iu + 2] - velocities[attach, 2] - _turn(turn, qx, qy, qz, 2)
        left, right = point - 1, point
        w_left, w_right = rows[left, R_TO_RIGHT], rows[right, R_TO_LEFT]
        a = (point_mass[point] + w_left * rows[left, R_INERTIA_N]
             + w_right * rows[right, R_INERTIA_N])
        b1 = w_left * (rows[left, R_INERTIA_T] - rows[left, R_INERTIA_N])
        b2 = w_right * (rows[right, R_INERTIA_T] - rows[right, R_INERTIA_N])
        f0, f1, f2 = forces[point, 0], forces[point, 1], forces[point, 2]
        l0, l1, l2 = tangent[left, 0], tangent[left, 1], tangent[left, 2]
        r0, r1, r2 = tangent[right, 0], tangent[right, 1], tangent[right, 2]
        ratio = b1 / (a + b1)
        dx = ratio * ((l0 * f0 + l2 * f2) + l1 * f1)
        x0, x1, x2 = (f0 - dx * l0) / a, (f1 - dx * l1) / a, (f2 - dx * l2) / a
        dz = ratio * ((l0 * r0 + l2 * r2) + l1 * r1)
        z0, z1, z2 = (r0 - dz * l0) / a, (r1 - dz * l1) / a, (r2 - dz * l2) / a
        factor = (b2 * ((r0 * x0 + r2 * x2) + r1 * x1)
                  / (1.0 + b2 * ((r0 * z0 + r2 * z2) + r1 * z1)))
        u0, u1, u2 = y[iu], y[iu + 1], y[iu + 2]
        ydot[iu] = (x0 - factor * z0) - _turn(turn, u0, u1, u2, 0)
        ydot[iu + 1] = (x1 - factor * z1) - _turn(turn, u0, u1, u2, 1)
        ydot[iu + 2] = (x2 - factor * z2) - _turn(turn, u0, u1, u2, 2)

    # Buoy (4.2)-(4.4), (3.5), (5.1), (7.12), (8.10)-(8.11), (8.45)-(8.47).
    force = np.empty(3)
    torque = np.empty(3)
    if buoy[B_WORLD_LOAD] != 0.0:
        for d in range(3):
            force[d] = _blas3(buoy[B_FORCE], buoy[B_FORCE + 1], buoy[B_FORCE + 2],
                              c[0, d], c[1, d], c[2, d])
            torque[d] = _blas3(buoy[B_TORQUE], buoy[B_TORQUE + 1], buoy[B_TORQUE + 2],
                               c[0, d], c[1, d], c[2, d])
    else:
        for d in range(3):
            force[d], torque[d] = buoy[B_FORCE + d], buoy[B_TORQUE + d]
    line_force = np.zeros(3)
    line_torque = np.zeros(3)
    for line in range(nu):
        start = lines[line, 0]
        g0, g1, g2 = forces[start, 0], forces[start, 1], forces[start, 2]
        p0, p1, p2 = attachment[line, 0], attachment[line, 1], attachment[line, 2]
        line_force[0] += g0
        line_force[1] += g1
        line_force[2] += g2
        line_torque[0] += p1 * g2 - p2 * g1
        line_torque[1] += p2 * g0 - p0 * g2
        line_torque[2] += p0 * g1 - p1 * g0
    spin = math.sqrt(_blas3(om0, om1, om2, om0, om1, om2))
    rv0, rv1, rv2 = v0 - fluid_g[0], v1 - fluid_g[1], v2 - fluid_g[2]
    drag_force = np.empty(3)
    if buoy[B_ISOTROPIC] != 0.0:
        speed = math.sqrt(_blas3(rv0, rv1, rv2, rv0, rv1, rv2))
        drag_force[0] = -buoy[B_DRAG] * speed * rv0
        drag_force[1] = -buoy[B_DRAG] * speed * rv1
        drag_force[2] = -buoy[B_DRAG] * speed * rv2
    else:
        drag_force[0] = -buoy[B_DRAG] * abs(rv0) * rv0
        drag_force[1] = -buoy[B_DRAG + 1] * abs(rv1) * rv1
        drag_force[2] = -buoy[B_DRAG + 2] * abs(rv2) * rv2
    omega = (om0, om1, om2)
    gyro = (om1 * om2, om2 * om0, om0 * om1)
    turning_v = (_turn(turn, v0, v1, v2, 0), _turn(turn, v0, v1, v2, 1),
                 _turn(turn, v0, v1, v2, 2))
    for d in range(3):
        total = (force[d] + line_force[d] - buoy[B_NET_WEIGHT] * up[d] + drag_force[d]
                 + buoy[B_FLUID_INERTIA + d] * accel_g[d])
        moment = torque[d] + line_torque[d] + (-buoy[B_ROT_DRAG] * spin * omega[d])
        ydot[n_q + d] = (moment - buoy[B_GYRO + d] * gyro[d]) / buoy[B_INERTIA + d]
        ydot[n_q + 3 + d] = total / buoy[B_MASS + d] - turning_v[d]

    # Orientation (3.1) and OG (3.2).
    if angles:
        sa, sb = math.sin(y[0]), math.sin(y[1])
        ca, cb = math.cos(y[0]), math.cos(y[1])
        lateral = (om1 * sa + om2 * ca) / cb
        ydot[0] = om0 + sb * lateral
        ydot[1] = om1 * ca - om2 * sa
        ydot[2] = lateral
    else:
        x, yy, z, w = y[0], y[1], y[2], y[3]
        ydot[0] = 0.5 * (w * om0 + yy * om2 - z * om1)
        ydot[1] = 0.5 * (w * om1 + z * om0 - x * om2)
        ydot[2] = 0.5 * (w * om2 + x * om1 - yy * om0)
        ydot[3] = 0.5 * (-x * om0 - yy * om1 - z * om2)
    g0, g1, g2 = y[k], y[k + 1], y[k + 2]
    ydot[k] = v0 - _turn(turn, g0, g1, g2, 0)
    ydot[k + 1] = v1 - _turn(turn, g0, g1, g2, 1)
    ydot[k + 2] = v2 - _turn(turn, g0, g1, g2, 2)
    return ydot


def _inputs(model: MooringModel) -> tuple:
    """
    Return the kernel's arrays for ``model``: everything but t and y (see :func:`_rhs`).

    Raises ValueError for what the prototype does not cover (end-point motions, a ramped
    fluid field).
    """
    layout = model.layout
    if any(model._end_motions):
        raise ValueError('compiled rhs: end-point motions are not supported')
    fluid = model.fluid
    calm = bool(getattr(fluid, 'is_calm', False))
    if not calm and type(fluid) is not FluidField:
        raise ValueError(f'compiled rhs: fluid {type(fluid).__name__} is not supported')
    rows = np.column_stack([
        layout.length, layout.stiffness, layout.damping, layout.volume,
        layout.drag_tangential, layout.drag_normal, layout.inertia_normal,
        layout.inertia_tangential, layout.to_left, layout.to_right,
        layout.is_segment.astype(float)])
    lines = np.column_stack([layout.attachment_index, layout.masses_per_line]).astype(np.int64)
    if not np.array_equal(layout.mass_index, np.concatenate(
            [start + 1 + np.arange(n) for start, n in lines])):
        raise ValueError('compiled rhs: unexpected point layout')
    positions, velocities = model.end_points(0.0)
    ends = np.ascontiguousarray(np.column_stack([positions, velocities]), float)
    force, torque, frame = model._external
    buoy = np.zeros(B_SIZE)
    buoy[B_MASS:B_MASS + 3] = model.buoy_translational_mass
    buoy[B_NET_WEIGHT] = model.buoy_net_weight
    buoy[B_FLUID_INERTIA:B_FLUID_INERTIA + 3] = model.buoy_fluid_inertia
    buoy[B_ROT_DRAG] = model.buoy_rotational_drag
    buoy[B_ISOTROPIC] = float(model.buoy_isotropic_drag)
    buoy[B_SEABED] = model.config.seabed_stiffness
    buoy[B_RHO] = model.config.water.density
    buoy[B_ANGLES] = float(model.angles)
    buoy[B_CALM] = float(calm)
    buoy[B_DEPTH] = fluid.depth
    buoy[B_WORLD_LOAD] = float(frame == 'world')
    buoy[B_INERTIA:B_INERTIA + 3] = model.buoy_inertia
    buoy[B_GYRO:B_GYRO + 3] = model.buoy_gyroscopic
    buoy[B_DRAG:B_DRAG + 3] = model.buoy_drag_coefficient
    buoy[B_FORCE:B_FORCE + 3] = force
    buoy[B_TORQUE:B_TORQUE + 3] = torque
    terms = np.zeros((0, W_SIZE))
    if not calm:
        buoy[B_CURRENT:B_CURRENT + 3] = fluid.current
        n = fluid._n_terms
        terms = np.zeros((n, W_SIZE))
        if n:
            terms[:, W_VECTOR:W_VECTOR + 3] = fluid._wave_vectors.T
            terms[:, W_K], terms[:, W_KH] = fluid._k, fluid._kh
            terms[:, W_OMEGA], terms[:, W_PSI] = fluid._omega, fluid._psi
            terms[:, W_ETA] = fluid._eta_amp
            terms[:, W_HORIZONTAL:W_HORIZONTAL + 3] = fluid._w_horizontal
            terms[:, W_VERTICAL:W_VERTICAL + 3] = fluid._w_vertical
        else:
            # No wave terms, only a current: FluidField._still, i.e. the current up to
            # the SWL.  One term of zero weight gives exactly that.
            terms = np.zeros((1, W_SIZE))
    return (np.ascontiguousarray(rows), layout.point_mass.copy(),
            layout.point_weight.copy(), lines, np.ascontiguousarray(layout.attachment, float),
            ends, buoy, np.ascontiguousarray(terms))


class CompiledRhs:
    """
    ``rhs(t, y) -> dy/dt`` of a model, compiled; equal to ``model.rhs``.

    ``t`` in s, ``y`` the SI state (size,).  The layout and buoy constants are read from
    the model when built; the fluid field and the external load again whenever
    ``model.fluid`` or the model's external-load tuple is replaced (one identity test per
    call).  ``calls`` counts the evaluations.
    """

    def __init__(self, model: MooringModel) -> None:
        self.model = model
        self.calls = 0
        self._fluid, self._external = model.fluid, model._external
        self._inputs = _inputs(model)

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        """Return dy/dt (size,) at ``t`` (s) for state ``y``."""
        model = self.model
        if model.fluid is not self._fluid or model._external is not self._external:
            self._fluid, self._external = model.fluid, model._external
            self._inputs = _inputs(model)
        self.calls += 1
        return _rhs(float(t), y, *self._inputs)


def compile_rhs(model: MooringModel) -> CompiledRhs:
    """Return the compiled right-hand side of ``model`` (see :class:`CompiledRhs`)."""
    return CompiledRhs(model)


# ------------------------------------------------------------------------------ check
VARIANTS = {
    'angles': {'orientation_coordinates': 'angles'},
    'isotropic drag, rotational drag, buoy-frame load': {
        'buoy.drag_model': 'isotropic', 'buoy.rotational_drag_coefficient': 0.5,
        'external.force': [100.0, -50.0, 200.0], 'external.torque': [10.0, 20.0, -5.0],
        'external.frame': 'buoy'},
    'airy, 2 components, current, world load, paper lumping': {
        'waves.theory': 'airy', 'waves.components': [0.5, 5.0, 0.0, 0.0, 0.3, 3.0, 0.7, 1.0],
        'current': [0.3, 0.1, 0.0], 'external.force': [100.0, 50.0, 200.0],
        'external.torque': [10.0, 20.0, 5.0], 'line.a1.lumping': 'paper'},
    'current only': {'waves.components': [], 'current': [0.4, -0.2, 0.0]},
    'calm': {'waves.components': []},
}
"""Parameter overrides of the §11 file checked besides §11 itself."""


def relative_difference(compiled: CompiledRhs, model: MooringModel, t: float,
                        y: np.ndarray) -> float:
    """Return max |compiled - numpy| / max |numpy| at (``t`` s, ``y``); numpy: model.rhs."""
    expected = MooringModel.rhs(model, t, y)
    return float(np.max(np.abs(compiled(t, y) - expected)) / np.max(np.abs(expected)))


def rounding_floor(model: MooringModel, t: float, y: np.ndarray) -> float:
    """
    Return max |numpy(y') - numpy(y)| / max |numpy(y)| for y' = y with 1-ulp noise.

    What a different rounding of the state alone does to ``model.rhs``: near the static
    equilibrium the accelerations (~0.1 m/s^2) are differences of tension terms of ~1e4
    m/s^2, so this is ~1e-8 there, and a compiled rhs that sums in another order than
    numpy differs from it by a fraction of that.
    """
    noise = np.random.default_rng(0).choice([-1.0, 1.0], y.size) * np.finfo(float).eps
    expected = MooringModel.rhs(model, t, y)
    return float(np.max(np.abs(MooringModel.rhs(model, t, y * (1.0 + noise)) - expected))
                 / np.max(np.abs(expected)))


def check_states(model: MooringModel, y0: np.ndarray, times: tuple) -> list:
    """
    Return (t, y) pairs of a short run from ``y0`` and a state lifted out of the water.

    The run is the model's default integrator, as configured; the lifted state is the
    last one with G raised 9.5 m (so the buoy and its upper segments are dry).
    """
    stepper = integrate.Stepper(model, y0)
    pairs = [(t, stepper.advance_to(t).copy()) for t in times]
    t, y = pairs[-1]
    lifted = y.copy()
    lifted[model.n_orientation:model.n_orientation + 3] += 9.5 * model.rotation_matrix(y)[2]
    pairs.append((t, lifted))
    return pairs


def check(verbose: bool = True) -> float:
    """
    Compare the compiled rhs with ``model.rhs`` on §11 and its variants; return the worst.

    §11 from its static equilibrium with the waves on; the variants from the paper's
    straight unstretched lines.  Prints one line per model.
    """
    worst = 0.0
    model = moordyn_cases.load_case('paper_11')
    y0 = moordyn_cases.start_state('paper_11', model)
    models = [('paper_11', model, y0, (0.0, 0.5, 1.0, 2.0))]
    for name, overrides in VARIANTS.items():
        variant = MooringModel(config.load_system(moordyn_cases.CASES['paper_11'], overrides))
        models.append((name, variant, variant.initial_state(), (0.0, 0.2, 0.5)))
    for name, model, y0, times in models:
        compiled = compile_rhs(model)
        errors, floors = [], []
        for t, y in check_states(model, y0, times):
            errors.append(relative_difference(compiled, model, t, y))
            floors.append(rounding_floor(model, t, y))
        worst = max(worst, max(errors))
        if verbose:
            print(f'check {name}: max |compiled - numpy| / max |numpy| over {len(errors)} '
                  f'states = {max(errors):.2e} (numpy against itself with y rounded '
                  f'differently: up to {max(floors):.1e})', flush=True)
    return worst


# ------------------------------------------------------------------------ measurements
def rhs_cost(rhs: Callable, y: np.ndarray) -> float:
    """Return the wall time of one ``rhs(0, y)`` (s): timeit, best of 3 batches of >= 0.2 s."""
    timer = timeit.Timer(lambda: rhs(0.0, y))
    number, _ = timer.autorange()
    number = max(number, int(number * 0.2 / max(timer.timeit(number), 1e-9)))
    return min(timer.repeat(3, number)) / number


def ticks_of(warmup: float, seconds: float, tick: float) -> np.ndarray:
    """Return the tick times (s) 0, tick, ..., warmup + seconds, as compare_moordyn does."""
    return np.round(np.arange(0.0, warmup + seconds + 0.5 * tick, tick), 9)


def run(model: MooringModel, y0: np.ndarray, rtol: float, ticks: np.ndarray,
        warmup: int) -> dict:
    """
    Advance a ROS34PW2 Stepper (rtol = atol = ``rtol``) through ``ticks`` (s).

    Times the ``advance_to`` calls after index ``warmup``; returns the wall time (s), the
    simulated time timed (s), the states at all ticks, and steps, nfev and njev in the
    timed part (``nfev_all``: of the whole run).  Uses whatever ``model.rhs`` is.
    """
    stepper = integrate.Stepper(model, y0, method='ROS34PW2', rtol=rtol, atol=rtol)
    states = [y0]
    wall = 0.0
    counted = (0, 0, 0)
    for k, t in enumerate(ticks[1:], start=1):
        start = time.perf_counter()
        states.append(stepper.advance_to(t))
        if k > warmup:
            wall += time.perf_counter() - start
        elif k == warmup:
            counted = (stepper.n_steps, stepper.nfev, stepper.njev)
    return {'wall': wall, 'simulated': ticks[-1] - ticks[warmup], 'states': np.array(states),
            'steps': stepper.n_steps - counted[0], 'nfev': stepper.nfev - counted[1],
            'njev': stepper.njev - counted[2], 'nfev_all': stepper.nfev}


class SwappedRhs:
    """
    Context manager: the integrator evaluates ``compiled`` instead of the numpy rhs.

    ``model.rhs`` is set on the instance (what the Stepper hands to its solver) and
    removed again on exit.  :meth:`verify` raises RuntimeError if the compiled rhs was not
    what the integrator called.
    """

    def __init__(self, model: MooringModel, compiled: CompiledRhs) -> None:
        self.model = model
        self.compiled = compiled
        self._calls = 0

    def __enter__(self) -> 'SwappedRhs':
        self.model.rhs = self.compiled
        self._calls = self.compiled.calls
        return self

    def __exit__(self, *exc) -> None:
        del self.model.rhs

    def verify(self, nfev: int) -> None:
        """Raise RuntimeError unless the compiled rhs made the ``nfev`` evaluations."""
        made = self.compiled.calls - self._calls
        if made < nfev:
            raise RuntimeError(f'the integrator made {nfev} rhs evaluations but only {made} '
                               f'were of the compiled rhs: the swap missed its path')


def bench_case(name: str, args: argparse.Namespace) -> dict:
    """Measure rhs cost and throughput of case ``name`` with both right-hand sides."""
    model = moordyn_cases.load_case(name)
    y0 = moordyn_cases.start_state(name, model)
    compiled = compile_rhs(model)
    start = time.perf_counter()
    compiled(0.0, y0)
    first_call = time.perf_counter() - start
    ticks = ticks_of(args.warmup, args.seconds, args.tick)
    warmup = int(round(args.warmup / args.tick))
    reference = compare_moordyn.reference(name, model, y0, ticks)[warmup:]
    result = {'case': name, 'masses': model.n_masses, 'states': model.size,
              'first_call': first_call, 'rhs_numpy': rhs_cost(model.rhs, y0),
              'rhs_compiled': rhs_cost(compiled, y0),
              'check': max(relative_difference(compiled, model, 0.5, y0), 0.0), 'runs': []}
    for rtol in TOLERANCES:
        for label in ('numpy', 'compiled'):
            best = None
            for _ in range(args.repeats):
                if label == 'compiled':
                    with SwappedRhs(model, compiled) as swap:
                        outcome = run(model, y0, rtol, ticks, warmup)
                    swap.verify(outcome['nfev_all'])
                else:
                    outcome = run(model, y0, rtol, ticks, warmup)
                if best is None or outcome['wall'] < best['wall']:
                    best = outcome
            tensions = compare_moordyn.buoy_tensions(model, ticks[warmup:],
                                                     best['states'][warmup:])
            entry = {'rtol': rtol, 'rhs': label, 'rate': best['simulated'] / best['wall'],
                     'steps': best['steps'], 'nfev': best['nfev'], 'njev': best['njev'],
                     'rms': compare_moordyn.rms(tensions, reference),
                     'wall_per_step': best['wall'] / max(best['steps'], 1)}
            result['runs'].append(entry)
            print(f'# {name} rtol {rtol:g} {label}: {entry["rate"]:.1f} sim s/wall s, '
                  f'rms {entry["rms"]:.3g} N', flush=True)
    return result


def cost_table(results: list) -> str:
    """Return the Markdown table of rhs costs."""
    lines = ['| case | masses | states | numpy rhs (us) | compiled rhs (us) | speed-up '
             '| numpy (us/mass) | compiled (us/mass) |',
             '|---|---:|---:|---:|---:|---:|---:|---:|']
    for r in results:
        n, c = r['rhs_numpy'] * 1e6, r['rhs_compiled'] * 1e6
        lines.append(f'| {r["case"]} | {r["masses"]} | {r["states"]} | {n:.1f} | {c:.2f} '
                     f'| {n / c:.0f}x | {n / r["masses"]:.2f} | {c / r["masses"]:.3f} |')
    return '\n'.join(lines)


def throughput_table(results: list, args: argparse.Namespace) -> str:
    """Return the Markdown table of throughput and accuracy."""
    lines = ['| case | rtol = atol | rhs | sim s / wall s | steps | nfev | njev '
             '| wall per step (ms) | tension RMS (N) |',
             '|---|---:|---|---:|---:|---:|---:|---:|---:|']
    for r in results:
        for e in r['runs']:
            lines.append(f'| {r["case"]} | {e["rtol"]:g} | {e["rhs"]} | {e["rate"]:.1f} '
                         f'| {e["steps"]} | {e["nfev"]} | {e["njev"]} '
                         f'| {e["wall_per_step"] * 1e3:.3f} | {e["rms"]:.3g} |')
    lines.append(f'\nAll columns: the {args.seconds:g} s timed after {args.warmup:g} s of '
                 f'warm-up; RMS over the timed ticks and the lines against DOP853 at '
                 f'rtol 1e-9.')
    return '\n'.join(lines)


PROFILE_GROUPS = (
    ('compiled rhs (numba kernel + Python wrapper)', ('compiled_rhs.py', '__call__')),
    ('Jacobian (StiffJacobian: blocks + CSC matrix)', ('jacobian.py', '__call__')),
    ('splu of W (scipy.sparse.linalg.splu)', ('_dsolve/linsolve.py', 'splu')),
    ('triangular solves (SuperLU.solve)', ('~', "<method 'solve' of 'SuperLU' objects>")),
)
"""(label, (file suffix, function name)) of the profile entries summarised by cumtime."""


def profile(args: argparse.Namespace, rtol: float = 1e-4) -> str:
    """Return the cProfile summary and top entries of the compiled run on §11."""
    model = moordyn_cases.load_case('paper_11')
    y0 = moordyn_cases.start_state('paper_11', model)
    compiled = compile_rhs(model)
    compiled(0.0, y0)
    ticks = ticks_of(args.warmup, args.seconds, args.tick)
    profiler = cProfile.Profile()
    with SwappedRhs(model, compiled) as swap:
        profiler.enable()
        outcome = run(model, y0, rtol, ticks, 0)
        profiler.disable()
    swap.verify(outcome['nfev_all'])
    stats = pstats.Stats(profiler)
    total = stats.total_tt
    lines = [f'cProfile of paper_11, ROS34PW2 rtol = atol = {rtol:g}, compiled rhs, '
             f'{ticks[-1]:g} s simulated from the start (steps {outcome["steps"]}, nfev '
             f'{outcome["nfev"]}, njev {outcome["njev"]}); {total:.3f} s profiled '
             f'({ticks[-1] / total:.0f} sim s / wall s under the profiler)', '',
             '| part | calls | cumtime (s) | share | per call (us) |', '|---|---:|---:|---:|---:|']
    accounted = 0.0
    for label, (suffix, function) in PROFILE_GROUPS:
        hits = [(key, value) for key, value in stats.stats.items()
                if key[0].endswith(suffix) and key[2] == function]
        calls = sum(value[1] for _, value in hits)
        cumtime = sum(value[3] for _, value in hits)
        accounted += cumtime
        lines.append(f'| {label} | {calls} | {cumtime:.3f} | {cumtime / total:.0%} '
                     f'| {cumtime / max(calls, 1) * 1e6:.0f} |')
    rest = total - accounted
    lines.append(f'| the rest: integrator in Python (stages, error norm, step control, '
                 f'I - c J in scipy.sparse, dense output, Stepper) | {outcome["steps"]} steps '
                 f'| {rest:.3f} | {rest / total:.0%} | {rest / outcome["steps"] * 1e6:.0f} '
                 f'per step |')
    buffer = io.StringIO()
    pstats.Stats(profiler, stream=buffer).sort_stats('tottime').print_stats(12)
    top = buffer.getvalue()
    top = top[top.find('ncalls'):].rstrip()
    return '\n'.join(lines) + '\n\nTop 12 by tottime:\n\n```\n' + top + '\n```'


def parse(argv=None) -> argparse.Namespace:
    """Return the command-line options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--cases', nargs='+', default=list(CASES),
                        choices=list(moordyn_cases.CASES))
    parser.add_argument('--warmup', type=float, default=1.0, help='untimed seconds first')
    parser.add_argument('--seconds', type=float, default=5.0, help='timed simulated seconds')
    parser.add_argument('--tick', type=float, default=0.01, help='advance_to interval (s)')
    parser.add_argument('--repeats', type=int, default=3, help='runs per row; best counts')
    parser.add_argument('--check-only', action='store_true', help='only the check')
    return parser.parse_args(argv)


def main(argv=None) -> int:
    """Run the check, then the measurements; return the exit status."""
    args = parse(argv)
    load = ', '.join(f'{value:.2f}' for value in os.getloadavg())
    print(f'# numba {numba.__version__}, numpy {np.__version__}, {os.cpu_count()} CPUs, '
          f'load average {load}', flush=True)
    model = moordyn_cases.load_case('paper_11')
    start = time.perf_counter()
    compile_rhs(model)(0.0, model.initial_state())
    print(f'# first call of the compiled rhs (numba compile, or load from its cache): '
          f'{time.perf_counter() - start:.2f} s; cache hits {sum(_rhs.stats.cache_hits.values())}'
          f', misses {sum(_rhs.stats.cache_misses.values())}', flush=True)
    worst = check()
    if worst > CHECK_LIMIT:
        print(f'check FAILED: {worst:.2e} > {CHECK_LIMIT:g}')
        return 1
    print(f'check passed: worst {worst:.2e} <= {CHECK_LIMIT:g}', flush=True)
    if args.check_only:
        return 0
    results = [bench_case(name, args) for name in args.cases]
    print()
    print(cost_table(results))
    print()
    print(throughput_table(results, args))
    print()
    print(profile(args))
    load = ', '.join(f'{value:.2f}' for value in os.getloadavg())
    print(f'\n# load average at the end {load}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
