"""
The RViz markers of docs/interface.md, "Published topics" (``markers``, ``markers/fixed``).

Plain fields of visualization_msgs/msg/MarkerArray (:mod:`buoy_mooring_ros.interface.fields`'
conventions) and the tension colours.  ``markers``: the buoy as its shape (a sphere or a
cylinder, :class:`BuoyShape`), each line as a
``LINE_STRIP`` coloured by tension (a parted segment in :data:`PARTED_COLOR`), the end
points that follow ``lines/<line>/end_point``; ``markers/fixed``: the seabed and
still-water patches and the anchors.  Units m, N.
"""

import functools
from typing import Dict, Iterable, List, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from buoy_mooring_ros.interface.fields import Fields
from buoy_mooring_ros.interface.fields import IDENTITY
from buoy_mooring_ros.interface.fields import pose
from buoy_mooring_ros.interface.fields import xyz
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model.outputs import Snapshot
from buoy_mooring_ros.model.system import BuoyConfig
from buoy_mooring_ros.model.system import SystemConfig

CUBE, SPHERE, CYLINDER, LINE_STRIP = 1, 2, 3, 4
"""visualization_msgs/msg/Marker types."""
ADD, DELETEALL = 0, 3
"""visualization_msgs/msg/Marker actions."""

LINE_WIDTH = 0.05
"""Width (m) of the line strips in RViz (the real diameters are a few mm)."""

SEABED_SIZE = 1.5
"""The seabed and surface patches extend this factor beyond the anchors."""

BUOY_COLOR = (1.0, 0.55, 0.0, 1.0)
ANCHOR_COLOR = (0.3, 0.3, 0.3, 1.0)
TOWING_COLOR = (0.9, 0.1, 0.9, 1.0)
SEABED_COLOR = (0.55, 0.45, 0.3, 0.6)
SURFACE_COLOR = (0.2, 0.5, 0.9, 0.15)
SLACK_COLOR = (0.6, 0.6, 0.6, 1.0)
PARTED_COLOR = (1.0, 1.0, 0.0, 1.0)
"""The two vertices of a parted segment (model/parting.py): yellow, off the tension scale."""
WHITE = (1.0, 1.0, 1.0, 1.0)


def color(rgba: Sequence[float]) -> Fields:
    """Return a ColorRGBA of ``rgba`` (4,), each in [0, 1]."""
    return {'r': float(rgba[0]), 'g': float(rgba[1]), 'b': float(rgba[2]), 'a': float(rgba[3])}


def tension_rgba(tensions: np.ndarray, reference: float) -> np.ndarray:
    """Return RGBA (k, 4) of ``tensions`` (k,) N: grey if slack, blue to red to ``reference``."""
    tensions = np.asarray(tensions, dtype=float)
    share = np.minimum(np.maximum(tensions / reference, 0.0), 1.0)
    rgba = np.empty((share.size, 4))
    rgba[:, 0] = share
    rgba[:, 1] = 0.2
    rgba[:, 2] = 1.0 - share
    rgba[:, 3] = 1.0
    rgba[tensions <= 0.0] = SLACK_COLOR
    return rgba


def vertex_tensions(tensions: np.ndarray) -> np.ndarray:
    """
    Return the tensions (N) at a line's n + 2 vertices from those of its n + 1 segments.

    Inner vertices average the two segments meeting there; the ends take their segment's.
    """
    t = np.asarray(tensions, dtype=float)
    before, after, _ = _vertex_segments((t.size,))
    return 0.5 * (t[before] + t[after])


def vertex_rgba(tensions: Sequence[np.ndarray], reference: float) -> List[np.ndarray]:
    """
    Return :func:`tension_rgba` of :func:`vertex_tensions` of each line, (n_i + 2, 4) each.

    ``tensions``: the segment tensions (n_i + 1,) N of every line; computed for all lines
    together, a few array operations per tick whatever the number of lines.
    """
    if not tensions:        # a buoy without lines
        return []
    before, after, splits = _vertex_segments(tuple(len(t) for t in tensions))
    segments = np.concatenate(tensions)
    return np.split(tension_rgba(0.5 * (segments[before] + segments[after]), reference),
                    splits)


def line_rgba(snap: Snapshot, reference: float) -> List[np.ndarray]:
    """
    Return the vertex colours (n_i + 2, 4) of every line of ``snap``: :func:`vertex_rgba`.

    The two vertices of a parted segment are :data:`PARTED_COLOR`, so that RViz draws that
    segment in it.
    """
    lines = list(snap.lines.values())
    colours = vertex_rgba([line.tensions for line in lines], reference)
    for line, rgba in zip(lines, colours):
        if line.parted is not None:
            rgba[line.parted.segment:line.parted.segment + 2] = PARTED_COLOR
    return colours


@functools.lru_cache(maxsize=64)
def _vertex_segments(segments: Tuple[int, ...]) -> Tuple[np.ndarray, np.ndarray, List[int]]:
    """
    Return the two segments meeting at each vertex of lines of ``segments`` segments each.

    Indices into the lines' segments concatenated: vertex j of a line lies between its
    segments j - 1 and j, the end vertices on their own segment twice; and the indices
    at which the vertices of the next line start (for ``np.split``).
    """
    before, after, splits, start = [], [], [], 0
    for n in segments:
        inner = np.arange(start, start + n)
        before.append(np.concatenate(([start], inner)))
        after.append(np.concatenate((inner, [start + n - 1])))
        start += n
        splits.append(start + len(splits) + 1)
    return np.concatenate(before), np.concatenate(after), splits[:-1]


def tension_reference(snap: Snapshot) -> float:
    """Return the tension (N) at the red end of the colour scale: twice the largest of ``snap``."""
    return max(1.0, 2.0 * max((float(np.max(line.tensions)) for line in snap.lines.values()),
                              default=0.0))


def marker(stamped: Fields, namespace: str, index: int, kind: int,
           position: Sequence[float] = (0.0, 0.0, 0.0),
           orientation: Sequence[float] = IDENTITY,
           scale: Optional[Sequence[float]] = None,
           rgba: Optional[Sequence[float]] = None) -> Fields:
    """Return an ADD Marker ``namespace``/``index`` of ``kind``, placed and coloured."""
    fields = {'header': stamped, 'ns': namespace, 'id': index, 'type': kind, 'action': ADD,
              'pose': pose(position, orientation)}
    if scale is not None:
        fields['scale'] = xyz(scale)
    if rgba is not None:
        fields['color'] = color(rgba)
    return fields


class BuoyShape(NamedTuple):
    """The buoy's marker: its Marker type, scale (3,) m and centre from G in B (3,) m."""

    kind: int
    scale: Tuple[float, float, float]
    offset: Tuple[float, float, float]

    def pose(self, snap: Snapshot) -> np.ndarray:
        """Return the marker's place at ``snap`` (7,): its centre (m), B's quaternion."""
        q = np.asarray(snap.orientation, float)
        centre = snap.position + rotation.matrix_from_quaternion(q) @ np.asarray(self.offset)
        return np.concatenate((centre, q))


def buoy_shape(buoy: BuoyConfig) -> BuoyShape:
    """Return the marker of ``buoy``'s shape (``buoy.shape``: model/hydrostatics.py)."""
    diameter = 2.0 * float(buoy.radius)
    if buoy.shape == 'cylinder':
        kind, scale = CYLINDER, (diameter, diameter, float(buoy.height))
    else:
        kind, scale = SPHERE, (diameter,) * 3
    return BuoyShape(kind, scale, tuple(float(v) for v in buoy.shape_offset))


def state_markers(snap: Snapshot, stamped: Fields, shape: BuoyShape,
                  reference: float, moved: Iterable[str]) -> Fields:
    """
    Return ``markers``: the buoy's ``shape``, lines coloured by tension, moved end points.

    Vertex colours average the tensions of the segments meeting there, up to
    ``reference`` (N); ``moved`` names the lines whose end point follows
    ``lines/<line>/end_point``.
    """
    placed = shape.pose(snap)
    markers = [marker(stamped, 'buoy', 0, shape.kind, placed[:3], placed[3:], shape.scale,
                      BUOY_COLOR)]
    moved = set(moved)
    colours = line_rgba(snap, reference)
    for index, ((name, line), rgba) in enumerate(zip(snap.lines.items(), colours)):
        strip = marker(stamped, f'lines/{name}', 0, LINE_STRIP, scale=(LINE_WIDTH, 0.0, 0.0),
                       rgba=WHITE)
        strip['points'] = [xyz(p) for p in line.nodes.tolist()]
        strip['colors'] = [color(c) for c in rgba.tolist()]
        markers.append(strip)
        if name in moved:
            markers.append(marker(stamped, 'end_points', index, SPHERE, line.nodes[-1],
                                  scale=(0.3, 0.3, 0.3), rgba=TOWING_COLOR))
    return {'markers': markers}


def anchors(system: SystemConfig, moved: Iterable[str]) -> Dict[str, np.ndarray]:
    """Return the end points (3,) m at rest: {line: position} of the lines not in ``moved``."""
    moved = set(moved)
    return {line.name: line.end_point for line in system.lines if line.name not in moved}


def extent(system: SystemConfig) -> float:
    """Return the half-width (m) of the seabed and surface patches of ``system``."""
    reach = [np.hypot(*point[:2]) for point in
             [line.end_point for line in system.lines] + [system.buoy.position]]
    return max(5.0, SEABED_SIZE * max(reach))


def fixed_markers(stamped: Fields, points: Dict[str, np.ndarray], depth: float,
                  half_width: float, delete_first: bool) -> Fields:
    """
    Return ``markers/fixed``: seabed and still-water patches and the anchors.

    ``points`` maps line names to end points (3,) m that do not move; ``half_width`` (m)
    is that of the patches, ``depth`` (m) the water's; ``delete_first`` starts with
    DELETEALL (after a reset).
    """
    markers = [delete_all(stamped)['markers'][0]] if delete_first else []
    for namespace, z, thickness, rgba in (('seabed', 0.0, 0.05, SEABED_COLOR),
                                          ('surface', depth, 0.01, SURFACE_COLOR)):
        height = z - 0.5 * thickness if namespace == 'seabed' else z
        markers.append(marker(stamped, namespace, 0, CUBE, (0.0, 0.0, height),
                              scale=(2.0 * half_width, 2.0 * half_width, thickness),
                              rgba=rgba))
    for index, (name, position) in enumerate(points.items()):
        anchor = marker(stamped, 'anchors', index, CUBE, position, scale=(0.4, 0.4, 0.4),
                        rgba=ANCHOR_COLOR)
        anchor['text'] = name
        markers.append(anchor)
    return {'markers': markers}


def delete_all(stamped: Fields) -> Fields:
    """Return a MarkerArray that clears every marker of the display (DELETEALL)."""
    return {'markers': [{'header': stamped, 'action': DELETEALL}]}
