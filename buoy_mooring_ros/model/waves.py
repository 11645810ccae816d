"""
Undisturbed fluid field of surface waves and a uniform current.

The model needs the fluid velocity U_F and the fluid acceleration a_F = DU_F/Dt of
eq. (8.1) at the buoy centre G (7.9), (8.4) and at the segment mid-points (7.23)-(7.28),
in the world frame N, at many points per right-hand-side call.  The paper takes them from
Stokes's second-order theory as given by Chakrabarti (its reference 9); this module writes
that theory out, adds superposed linear (Airy) components and a uniform current, and a
smooth blend between two sea states for run-time changes.

Frame and symbols
-----------------
World frame N: origin O on the seabed, z up, still water level (SWL) at ``z = h``.
Heights ``z`` are measured from the seabed (Dean & Dalrymple write ``h + z`` with their z
from the SWL).  Units are SI.

======  ================================================================================
h       water depth [m]; g gravitational acceleration [m/s^2]
H       wave height, crest to trough [m]; T period [s]; omega = 2 pi / T [rad/s]
beta    direction of propagation, measured from +x toward +y [rad]
psi     phase [rad]
k       wave number [rad/m], root of the linear dispersion relation
        omega^2 = g k tanh(k h)                                                    (W1)
L       wave length 2 pi / k [m]
theta   phase function theta = k (x cos beta + y sin beta) - omega t + psi [rad]
eta     free-surface elevation above the SWL [m]; the surface is at z = h + eta
======  ================================================================================

Phase convention: at first order eta = (H/2) cos(psi - omega t) at the origin, so
``psi = 0`` puts a crest at O at t = 0 and a crest passes O at t = psi / omega (mod T).

Theory (Chakrabarti 1987, sec. 3; Dean & Dalrymple 1991), velocity potential phi with
u = grad phi:

* linear (Airy) component                                                          (W2)
  phi_1 = (H/2) (g/omega) cosh(k z)/cosh(k h) sin theta,   eta_1 = (H/2) cos theta;
* Stokes second order adds                                                         (W3)
  phi_2 = (3/32) H^2 omega cosh(2 k z)/sinh^4(k h) sin 2 theta,
  eta_2 = (pi H^2 / (8 L)) cosh(k h) (2 + cosh 2kh)/sinh^3(k h) cos 2 theta,
  with k, omega from (W1) (the dispersion relation has no second-order correction);
* velocity u = grad phi, e.g. the horizontal speed along beta                     (W4)
  (H/2) (g k/omega) cosh(k z)/cosh(k h) cos theta
  + (3/16) H^2 omega k cosh(2 k z)/sinh^4(k h) cos 2 theta;
* material acceleration of (8.1), with U = u + current the total velocity         (W5)
  a = du/dt + (U . grad) u, where grad u is the Hessian of phi (analytic, symmetric and
  trace-free because phi is harmonic).  The kernel :func:`kinematics` evaluates it
  term by term as the rate of change along U (phase rate Omega - kappa . U, depth rate
  K U_z), which is the same sum without forming grad u; being linear in U, those rates
  are summed over the terms first and applied to U once per point.

Every term of phi has the form B cosh(K z)/cosh(K h) sin(kappa . x - Omega t + Psi) with
|kappa| = K: one term per linear component, two for a Stokes wave (the second with
K = 2k, Omega = 2 omega, Psi = 2 psi).  The terms are stacked into a table
(:attr:`Sea.terms`) evaluated term by term over a few dozen points at a time; the depth
ratios are computed from exponentials so that they stay finite for k h >> 1.

Which theory applies (the ``waves`` topic of docs/interface.md, "Subscribed topics"): with
``theory='stokes2'`` one component is a Stokes second-order wave and several components
are superposed linear ones; ``theory='airy'`` makes every component linear.  Velocity and
elevation of superposed components add; the acceleration does not, through its convective
term.

Validity: Stokes's expansion is in the steepness k H / 2 << 1 (waves break near
H / L = 1/7 in deep water, earlier in shallow water).  In shallow water the
ratio of the second to the first harmonic of eta tends to 3 Ur / (32 pi^2), with the
Ursell number Ur = H L^2 / h^3; it reaches 1/4 (a secondary crest appears in the trough
and the expansion fails; cnoidal theory applies) at Ur = 8 pi^2 / 3 ~ 26.  This is not
enforced; :attr:`FluidField.ursell_number` reports it.  The paper's case (T = 5 s,
h = 25 m) has k h ~ 4.0 and Ur ~ 0.1 H/m, well inside.

Not modelled, by choice:

* the kinematics between the SWL and the crest are the formulas extrapolated up to
  z = h + eta (no Wheeler stretching); above the instantaneous surface there is no fluid:
  velocity and acceleration are zero there, the current included;
* below the seabed (a lumped mass pressed into the seabed spring) velocity, acceleration
  and gradient are those at z = 0, so the bottom condition w = 0 holds there too;
* wave-current interaction: the current is not Doppler-shifting the waves (T is the
  period seen in N and k comes from (W1)); being uniform, the current enters the
  acceleration only by advecting the wave field.

Modules
-------
The field is split by job: :mod:`.fluid_field` (the components, the dispersion relation
(W1) and the term tables of (W2)-(W5), :class:`FluidField`), :mod:`.wave_kernels` (the
compiled form of a field and the kernels :func:`kinematics` and :func:`elevation`,
(W6)-(W7)), :mod:`.ramped_field` (the blend between two sea states,
:class:`RampedField`) and :mod:`.spectrum` (sea states given as spectra, turned into
components).  This module holds the theory above and gives the names the rest of the
model uses.
"""

from typing import Sequence, TYPE_CHECKING

import numpy as np

from buoy_mooring_ros.model.fluid_field import FluidField
from buoy_mooring_ros.model.fluid_field import THEORIES
from buoy_mooring_ros.model.fluid_field import wave_number
from buoy_mooring_ros.model.fluid_field import WaveComponent
from buoy_mooring_ros.model.ramped_field import RampedField
from buoy_mooring_ros.model.wave_kernels import elevation
from buoy_mooring_ros.model.wave_kernels import Field
from buoy_mooring_ros.model.wave_kernels import kinematics
from buoy_mooring_ros.model.wave_kernels import scratch_size
from buoy_mooring_ros.model.wave_kernels import Sea
from buoy_mooring_ros.model.wave_kernels import TERM_COLUMNS
from buoy_mooring_ros.model.wave_kernels import write_elevation
from buoy_mooring_ros.model.wave_kernels import write_kinematics

if TYPE_CHECKING:      # system.py imports this module
    from buoy_mooring_ros.model.system import WaterConfig

__all__ = ['elevation', 'Field', 'FluidField', 'kinematics', 'material_acceleration',
           'RampedField', 'scratch_size', 'Sea', 'steady', 'TERM_COLUMNS', 'THEORIES',
           'wave_number', 'WaveComponent', 'write_elevation', 'write_kinematics']


def steady(water: 'WaterConfig', current: Sequence[float] = (0.0, 0.0, 0.0)) -> FluidField:
    """Return the field of ``current`` (m/s, world) alone in ``water`` (depth, gravity)."""
    return FluidField((), 'airy', water.depth, water.gravity, current=current)


def material_acceleration(u: np.ndarray, du_dt: np.ndarray, grad_u: np.ndarray) -> np.ndarray:
    """
    Return the material acceleration Du/Dt = du/dt + (u . grad) u of eq. (8.1).

    Parameters
    ----------
    u : ndarray, shape (n, 3)
        Total fluid velocity (waves and current) [m/s], world frame.
    du_dt : ndarray, shape (n, 3)
        Local time derivative du/dt [m/s^2], world frame.
    grad_u : ndarray, shape (n, 3, 3)
        Velocity gradient, ``grad_u[p, i, j] = d u_i / d x_j`` [1/s], world frame.

    Returns
    -------
    ndarray, shape (n, 3)
        Material acceleration [m/s^2], world frame.

    """
    return du_dt + np.einsum('pij,pj->pi', grad_u, u)
