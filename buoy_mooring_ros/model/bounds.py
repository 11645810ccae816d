"""
Physical bounds of a simulated state: beyond them the run has failed (docs/interface.md).

Checked by the simulation layer after every integration
(:meth:`buoy_mooring_ros.simulation.Simulation.advance`) on the world-frame
:class:`~buoy_mooring_ros.model.outputs.Snapshot` that would be published: speeds of the
buoy, tensions against each line's ``breaking_load``, positions in the water column.
Units SI, world frame.
"""

from typing import Optional

import numpy as np

from buoy_mooring_ros.model import config
from buoy_mooring_ros.model import outputs

MAX_SPEED = 100.0
"""m/s: no moored buoy moves this fast (currents are at most :data:`config.MAX_CURRENT`,
12 m/s, and the orbital speeds of the waves that config admits are of that order): the
buoy's speed, or the speed of its surface |omega| R_B, beyond it is a runaway."""

SEABED_MARGIN = 1.0
"""m: a point deeper than this below the seabed (z < -1 m) is outside the water column.
The seabed is a spring (``seabed.stiffness``, 1e4 N/m by default), so a line lying on it
sinks in by its weight over the stiffness: millimetres for the shipped lines."""


def out_of_bounds(snap: outputs.Snapshot, system: config.SystemConfig,
                  sea: np.ndarray) -> Optional[str]:
    """
    Return why ``snap`` is outside the physical bounds, or None (docs/interface.md).

    Bounds: the buoy's speed and the speed of its surface |omega| R_B at most
    :data:`MAX_SPEED`; every segment's tension at most its line's ``breaking_load`` (N);
    G and every point of the lines in the water column, from :data:`SEABED_MARGIN` below
    the seabed up to the highest crest of the sea state ``sea`` (k, 4) (the sum of the
    heights above the still water level) plus the buoy's radius.
    """
    radius = system.buoy.radius
    speed = float(np.linalg.norm(snap.velocity))
    spin = float(np.linalg.norm(snap.angular_velocity)) * radius
    if max(speed, spin) > MAX_SPEED:
        what = 'speed' if speed >= spin else 'surface speed |omega| R_B'
        return f'buoy {what} {max(speed, spin):.3g} m/s above {MAX_SPEED:g} m/s'
    top = system.water.depth + float(np.sum(sea[:, 0])) + radius
    if not -SEABED_MARGIN <= snap.position[2] <= top:
        return (f'buoy at z = {snap.position[2]:.4g} m, outside the water column '
                f'({-SEABED_MARGIN:g} to {top:.4g} m)')
    for line in system.lines:
        out = snap.lines[line.name]
        z = out.nodes[:, 2]
        if z.min() < -SEABED_MARGIN or z.max() > top:
            deepest = z.min() if z.min() < -SEABED_MARGIN else z.max()
            return (f'line {line.name}: a point at z = {deepest:.4g} m, outside the water '
                    f'column ({-SEABED_MARGIN:g} to {top:.4g} m)')
        tension = float(out.tensions.max())
        if tension > line.breaking_load:
            return (f'line {line.name}: tension {tension:.4g} N above its breaking load '
                    f'{line.breaking_load:.4g} N (line.{line.name}.breaking_load)')
    return None
