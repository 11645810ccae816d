"""
Physical bounds of a simulated state: beyond them the run has failed (docs/interface.md).

Checked by the simulation layer after every integration
(:meth:`buoy_mooring_ros.simulation.Simulation.advance`) on the world-frame
:class:`~buoy_mooring_ros.model.outputs.Snapshot` that would be published: speeds of the
buoy, tensions against each segment's ``breaking_load``, positions in the water column;
and where lines part at their breaking load (:func:`breaks`).  Units SI, world frame.
"""

from typing import Dict, List, Optional, Tuple

import numpy as np

from buoy_mooring_ros.model import layout
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import parting
from buoy_mooring_ros.model.system import SystemConfig

MAX_SPEED = 100.0
"""m/s: no moored buoy moves this fast (currents are at most
:data:`buoy_mooring_ros.interface.limits.MAX_CURRENT`, 12 m/s, and the orbital speeds of
the waves that the parameters admit are of that order): the buoy's speed, or the speed of
its surface |omega| R_B, beyond it is a runaway."""

IMPACT_SPEED = 20.0
"""m/s: faster than any lumped mass reaches the seabed.  Chain falls through water at its
terminal speed sqrt(2 w / (rho_f C_D d)), 2-4 m/s for mooring chain (C_D 2.4 on d); a clump
weight of 10 t with 1 m^2 of drag area at 12 m/s; a towed line's masses at their end
point's speed (at most a few m/s)."""

END_POINT_ROUNDING = 1e-6
"""m: how far below the seabed an end point on it may be found.  An anchor at z = 0 comes
back from the state's arithmetic at z = -1.8e-15 m (config/chain_polyester_chain_clump.yaml,
0.5 s in); rounding of coordinates up to 1000 km from the origin (2.2e-16 of them, 2e-10 m)
stays far below this bound, and a run away would pass it at once."""


def seabed_limits(system: SystemConfig) -> List[np.ndarray]:
    """
    Return, per line, the lowest heights (n + 2,) m that its points P_0..P_{n+1} may reach.

    A lumped mass of net weight w and inertia m (with its added mass) on the seabed spring
    k_E (5.3) rests delta = w / k_E deep; arriving at a speed v it sinks to at most
    delta + sqrt(delta^2 + m v^2 / k_E) <= 2 delta + v sqrt(m / k_E).  The bound is that at
    v = :data:`IMPACT_SPEED`: deeper, the mass cannot have got there by falling, and the
    integration has run away.  Without a seabed (k_E = 0) nothing stops a mass but the
    water depth below z = 0.  P_0 is on the buoy, whose centre may not sink below the
    seabed by more than its radius (the buoy has no seabed contact); the end points are
    prescribed and never below the seabed but by rounding (:data:`END_POINT_ROUNDING`).
    The buoy's reach is the largest distance from G to a point of its shape.
    """
    stiffness, water = system.seabed_stiffness, system.water
    limits = []
    for line in system.lines:
        weight, inertia = layout.mass_weights(line, water.density, water.gravity)
        if stiffness > 0.0:
            depth = (2.0 * np.maximum(weight, 0.0) / stiffness
                     + IMPACT_SPEED * np.sqrt(inertia / stiffness))
        else:
            depth = np.full(weight.size, water.depth)
        limits.append(np.concatenate([[-system.buoy.reach], -depth,
                                      [-END_POINT_ROUNDING]]))
    return limits


def out_of_bounds(snap: outputs.Snapshot, system: SystemConfig, sea: np.ndarray,
                  limits: Optional[List[np.ndarray]] = None) -> Optional[str]:
    """
    Return why ``snap`` is outside the physical bounds, or None (docs/interface.md).

    Bounds: the buoy's speed and the speed of its surface |omega| R_B at most
    :data:`MAX_SPEED`; every segment's tension at most its ``breaking_load`` (N), but for
    the rated segments of a line that parts there and has not parted yet (:func:`breaks`);
    G and every point of the lines in the water column: above the seabed by the margins of
    :func:`seabed_limits` (``limits``, computed if not given) and up to the highest crest
    of the sea state ``sea`` (k, 4) (the sum of the heights above the still water level)
    plus the buoy's reach (:attr:`BuoyConfig.reach`).  A prescribed buoy is where its host
    puts it, a vessel maybe above the surface: G is not checked, and the lines may reach
    up to its attachments.
    """
    limits = seabed_limits(system) if limits is None else limits
    radius = system.buoy.radius
    speed = float(np.linalg.norm(snap.velocity))
    spin = float(np.linalg.norm(snap.angular_velocity)) * radius
    if max(speed, spin) > MAX_SPEED:
        what = 'speed' if speed >= spin else 'surface speed |omega| R_B'
        return f'buoy {what} {max(speed, spin):.3g} m/s above {MAX_SPEED:g} m/s'
    reach = system.buoy.reach
    top = system.water.depth + float(np.sum(sea[:, 0])) + reach
    if system.prescribed.motion == 'prescribed':
        top = max([top] + [out.nodes[0, 2] for out in snap.lines.values()])
    elif not -reach <= snap.position[2] <= top:
        return (f'buoy at z = {snap.position[2]:.4g} m, outside the water column '
                f'({-reach:g} to {top:.4g} m)')
    for line, lowest in zip(system.lines, limits):
        out = snap.lines[line.name]
        z = out.nodes[:, 2]
        below = z < lowest
        if np.any(below) or z.max() > top:
            k = int(np.argmax(below)) if np.any(below) else int(np.argmax(z))
            where = (f'below {lowest[k]:.3g} m, deeper than a mass falling onto the '
                     f'seabed at {IMPACT_SPEED:g} m/s sinks' if np.any(below)
                     else f'above the water column (up to {top:.4g} m)')
            return f'line {line.name}: P_{k} at z = {z[k]:.4g} m, {where}'
        over = out.tensions > line.breaking_load
        if line.failure.on_break == 'part' and out.parted is None:
            over &= ~line.rated     # rated segments part there instead (:func:`breaks`)
        if np.any(over):
            k = int(np.argmax(out.tensions - line.breaking_load))
            return (f'line {line.name}: tension {out.tensions[k]:.4g} N of segment {k} above '
                    f'its breaking load {line.breaking_load[k]:.4g} N '
                    f'(line.{line.name}.breaking_load)')
    return None


def breaks(snap: outputs.Snapshot, system: SystemConfig) -> Dict[int, Tuple[int, float]]:
    """
    Return the lines of ``snap`` that part at their breaking load: {line index: (segment, N)}.

    A line parts (:mod:`~buoy_mooring_ros.model.parting`) where a rated segment's tension
    has reached its breaking load, if its ``on_break`` is ``part`` and it has not parted
    yet: at the segment most above its load (by ratio), with that segment's tension.
    """
    found = {}
    for index, line in enumerate(system.lines):
        out = snap.lines[line.name]
        if line.failure.on_break != 'part' or out.parted is not None:
            continue
        k = parting.overloaded(out.tensions, line.breaking_load, line.rated)
        if k is not None:
            found[index] = (k, float(out.tensions[k]))
    return found
