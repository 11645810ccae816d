"""
Winches: a line's unstretched length changed at run time (not in the paper).

As in MoorDyn v2, a winch scales all segments of its line uniformly: with
``s = L(t) / L_0`` (``L_0`` the configured length ``line.<name>.length``) every segment's
unstretched length l_k, volume, drag and added-mass coefficients (7.19)-(7.21), (8.14) and
lumped masses and weights (5.1), (8.23) are ``s`` times their configured values, and the
axial stiffness k_k = E A / l_k (6.1) is divided by ``s``.  The line's mass is then always
``L(t)`` times its mass per length, on any lumping (the lumping weights of each segment
sum to 1).  The structural damping C^S (7.5) is a per-segment coefficient (N s/m) and
stays.  The buoy's translational mass and inertia carry the line mass lumped at P_0
(``half`` lumping, :class:`~buoy_mooring_ros.model.assembly.BuoyData`), which follows too.
Mass paid out or hauled in joins or leaves a lumped mass at that mass's velocity (no
momentum flux, as in MoorDyn).  Point bodies (clump weights, floats) keep their mass and
loads: they are not line.

The length is a function of time inside the right-hand side: a ramp ``(L_a, t_a, rate,
t_b)``, the length ``L_a`` at ``t_a`` (m, s), changing at ``rate`` (m/s, signed, at most
the pay-out speed) until ``t_b``, constant afterwards.  The integrator thus sees a
continuous change (the forces are continuous in t; their time derivative jumps at t_a
and t_b) and no restart per tick; a new target only replans the ramp from the present
length (:class:`Winch`).

:func:`scale_lines` writes the present layout, mass blocks and buoy masses into scratch
copies of the configured ones (:class:`Scaled`); :mod:`assembly`, :mod:`jacobian`,
:mod:`outputs` and :mod:`equilibrium` use those.  It runs at every right-hand side, so a
line is written again only when its scale has changed since the last call (for a line
without a moving winch: once); whatever changes the configured arrays in place (a line
parting, re-rigging) marks every line as to be written again (:func:`rescale_all`).
Units SI.
"""

from dataclasses import dataclass
import math
from typing import List, NamedTuple, Sequence, Tuple

import numpy as np

from buoy_mooring_ros.model.compiled import helper
from buoy_mooring_ros.model.compiled import kernel
from buoy_mooring_ros.model.fluid_inertia import MassBlocks
from buoy_mooring_ros.model.layout import LineLayout
from buoy_mooring_ros.model.system import LineConfig


class Scaled(NamedTuple):
    """The layout, mass blocks and buoy masses at the present line lengths (scratch)."""

    layout: LineLayout      # shares the arrays that do not depend on the lengths
    blocks: MassBlocks      # the same
    buoy_mass: np.ndarray   # (9,) inertia I_1..I_3, gyroscopic terms of (4.3), kg m^2,
    #                         and translational mass (3,), kg, with the attached line mass
    scale: np.ndarray       # (nu,) s at which each line's arrays were written (NaN: not yet)


def scratch(layout: LineLayout, blocks: MassBlocks) -> Scaled:
    """Return scratch copies of the length-dependent arrays of ``layout`` and ``blocks``."""
    varying = ('length', 'stiffness', 'volume', 'drag_tangential', 'drag_normal',
               'inertia_normal', 'inertia_tangential', 'point_mass', 'point_weight')
    return Scaled(
        layout=layout._replace(**{key: getattr(layout, key).copy() for key in varying}),
        blocks=blocks._replace(a=blocks.a.copy(), b1=blocks.b1.copy(), b2=blocks.b2.copy(),
                               shrink=blocks.shrink.copy()),
        buoy_mass=np.zeros(9), scale=np.full(layout.attachment_index.size, np.nan))


def rescale_all(scaled: Scaled) -> None:
    """Have :func:`scale_lines` write every line again (the configured arrays changed)."""
    scaled.scale[:] = np.nan


@kernel(counted=False)
def length_at(ramp: np.ndarray, t: float) -> float:
    """Return the unstretched length (m) at ``t`` (s) of ``ramp`` (4,) = (L_a, t_a, rate, t_b)."""
    return ramp[0] + ramp[2] * (min(max(t, ramp[1]), ramp[3]) - ramp[1])


@kernel
def lengths_at(ramps: np.ndarray, t: float) -> np.ndarray:
    """Return the unstretched lengths (nu,) m at ``t`` (s) of every line's ramp, (nu, 4)."""
    out = np.empty(ramps.shape[0])
    for line in range(ramps.shape[0]):
        out[line] = length_at(ramps[line], t)
    return out


@helper(counted=False)
def scale_lines(base: LineLayout, base_blocks: MassBlocks, translational_mass: np.ndarray,
                inertia: np.ndarray, ramps: np.ndarray, t: float, out: Scaled) -> None:
    """
    Write the layout, blocks and buoy masses at the lengths of ``ramps`` (nu, 4) at ``t``.

    ``base`` and ``base_blocks`` at the configured lengths ``base.line_length`` (nu,) m;
    ``translational_mass`` (3,) kg and ``inertia`` (3,) kg m^2 the buoy's with the line
    mass lumped at P_0 at those lengths.  See the module docstring.
    """
    layout, blocks, buoy_mass = out.layout, out.blocks, out.buoy_mass
    for d in range(3):
        buoy_mass[d] = inertia[d]
        buoy_mass[6 + d] = translational_mass[d]
    first_mass = 0
    for line in range(base.attachment_index.size):
        s = length_at(ramps[line], t) / base.line_length[line]
        first, last = base.attachment_index[line], base.end_index[line]
        masses = base.masses_per_line[line]
        if s != out.scale[line]:    # written at another scale (or not yet)
            for r in range(first, last):
                layout.length[r] = s * base.length[r]
                layout.stiffness[r] = base.stiffness[r] / s
                layout.volume[r] = s * base.volume[r]
                layout.drag_tangential[r] = s * base.drag_tangential[r]
                layout.drag_normal[r] = s * base.drag_normal[r]
                layout.inertia_normal[r] = s * base.inertia_normal[r]
                layout.inertia_tangential[r] = s * base.inertia_tangential[r]
            for p in range(first, last + 1):
                layout.point_mass[p] = s * base.point_mass[p]
                layout.point_weight[p] = s * base.point_weight[p]
            for j in range(first_mass, first_mass + masses):
                body = base_blocks.body[j]              # a point body's mass is not line mass
                blocks.a[j] = s * (base_blocks.a[j] - body) + body
                blocks.b1[j] = s * base_blocks.b1[j]
                blocks.b2[j] = s * base_blocks.b2[j]
                blocks.shrink[j] = blocks.b1[j] / (blocks.a[j] + blocks.b1[j])
            out.scale[line] = s
        first_mass += masses
        extra = (s - 1.0) * base.point_mass[first]      # line mass lumped at P_0
        arm = base.attachment[line]
        arm2 = arm[0] * arm[0] + arm[1] * arm[1] + arm[2] * arm[2]
        for d in range(3):
            buoy_mass[6 + d] += extra
            buoy_mass[d] += extra * (arm2 - arm[d] * arm[d])
    buoy_mass[3] = buoy_mass[2] - buoy_mass[1]
    buoy_mass[4] = buoy_mass[0] - buoy_mass[2]
    buoy_mass[5] = buoy_mass[1] - buoy_mass[0]


@kernel
def scale(base: LineLayout, base_blocks: MassBlocks, translational_mass: np.ndarray,
          inertia: np.ndarray, ramps: np.ndarray, t: float, out: Scaled) -> None:
    """Call :func:`scale_lines` from Python (same arguments)."""
    scale_lines(base, base_blocks, translational_mass, inertia, ramps, t, out)


@dataclass(frozen=True)
class WinchLimits:
    """A winch's pay-out speed (m/s, > 0) and its length limits (m, 0 < min <= max)."""

    speed: float
    min_length: float
    max_length: float


class Winch:
    """
    The length ramp of one line's winch, replanned at each new target.

    Parameters
    ----------
    length : float
        Initial unstretched length (m), within the limits.
    limits : WinchLimits
        Pay-out speed and length limits.

    """

    def __init__(self, length: float, limits: WinchLimits) -> None:
        self.limits = limits
        self.ramp = np.array([float(length), 0.0, 0.0, 0.0])
        self.target = float(length)

    def length(self, t: float) -> float:
        """Return the unstretched length out (m) at ``t`` (s)."""
        return float(length_at(self.ramp, float(t)))

    def set_target(self, t: float, target: float) -> Tuple[float, str]:
        """
        Head from the length at ``t`` (s) for ``target`` (m) at the pay-out speed.

        Returns the target used and a warning ('' if none): a target outside the limits
        is clamped to them.  Raises ValueError for a non-finite target (nothing changes).
        """
        target = float(target)
        if not math.isfinite(target):
            raise ValueError(f'length target must be finite (got {target})')
        limits = self.limits
        warning = ''
        if not limits.min_length <= target <= limits.max_length:
            clamped = min(max(target, limits.min_length), limits.max_length)
            warning = (f'length target {target:g} m is outside the winch limits '
                       f'[{limits.min_length:g}, {limits.max_length:g}] m; using {clamped:g} m')
            target = clamped
        start = self.length(t)
        duration = abs(target - start) / limits.speed
        rate = math.copysign(limits.speed, target - start) if duration > 0.0 else 0.0
        self.ramp = np.array([start, float(t), rate, float(t) + duration])
        self.target = target
        return target, warning


def start(lines: Sequence[LineConfig], t: float = 0.0) -> List[Winch]:
    """Return the winches of ``lines`` at their lengths, heading from ``t`` (s) for the target."""
    winches = []
    for line in lines:
        unit = Winch(float(line.segment_length.sum()), WinchLimits(*line.winch))
        unit.set_target(t, line.winch_target)
        winches.append(unit)
    return winches
