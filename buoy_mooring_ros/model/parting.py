"""
Lines that part: a segment that carries nothing from its break on (not in the paper).

A line parts at one segment S_k (``segment`` k - 1, counted from the buoy as on the
topics and in the events).  From then on that segment's tension-only spring and its
structural damping are gone: k_k = 0 in eq. (6.1) and C^S_k = 0 in eq. (7.5), in the
right-hand side, the Jacobian, the outputs and the static solve alike, since all of them
read the layout's rows (:data:`PARTED_ROWS`).  So are the segment's own drag
(7.16)-(7.21) and added mass (8.14): reckoned on the chord between its two loose ends,
they would tie the pieces together through the fluid (a pull of about 1 N on the §11
buoy from a line parted at it, more than that light line's weight).  The segment's mass,
weight and buoyancy (5.1) stay on its two end masses, and every other segment keeps its
loads: the two pieces go on being simulated, the piece P_0..P_{k-1} hanging from the
buoy and the piece P_k..P_{n+1} held by the end point (the anchor's falls to the
seabed).  The strain energy ``1/2 k_k Z_9,k^2`` that the segment held is released at the
break: it leaves the mechanical energy there, with the kinetic energy of the segment's
added mass, the only losses of the break (test/test_parting.py).

A break is made between two integrator steps, which the simulation layer restarts after
it: by a segment's tension reaching its breaking load (checked on a grid of simulated
time, simulation/failures.py), at a set time, or by a command (docs/interface.md, "Lines
that part").  Units SI.
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from buoy_mooring_ros.model.layout import LineLayout

CAUSES = ('tension', 'time', 'command')
"""What made a line part: its breaking load, ``failure.time``, or ``parted`` set."""


@dataclass(frozen=True)
class Part:
    """A line's break: ``segment`` (0 at the buoy), time ``t`` (s), ``tension`` then (N)."""

    segment: int
    t: float
    tension: float
    cause: str


PARTED_ROWS = ('stiffness', 'damping', 'slack_damping', 'drag_normal', 'drag_tangential',
               'inertia_normal', 'inertia_tangential')
"""The per-row arrays of the layout that a parted segment has no more (all set to 0)."""


def part_segment(layout: LineLayout, line: int, segment: int) -> None:
    """
    Take ``segment`` of ``line`` out of ``layout`` (in place): :data:`PARTED_ROWS` = 0.

    On a model's layout call :meth:`MooringModel.part` instead, which also renews the mass
    blocks and the winches' scaled copies (:func:`winch.rescale_all`).
    """
    row = layout.segment_rows(line).start + segment
    for name in PARTED_ROWS:
        getattr(layout, name)[row] = 0.0


def overloaded(tensions: np.ndarray, breaking_load: np.ndarray,
               rated: np.ndarray) -> Optional[int]:
    """
    Return the segment of a line whose tension most exceeds its breaking load, or None.

    ``tensions``, ``breaking_load`` (N) and ``rated`` (bool: the load is the line's own,
    from its parameters or the catalogue) have one entry per segment.  Only rated
    segments break; "most" is by the ratio of tension to breaking load.
    """
    ratio = np.where(rated, tensions / breaking_load, 0.0)
    k = int(np.argmax(ratio))
    return k if ratio[k] >= 1.0 else None
