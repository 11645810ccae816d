"""
Figures of a run (``buoy-mooring-sim run ... --plot FILE.png``), drawn with matplotlib.

Figure kinds (``--figure``):

``profiles``
    Each line in its own vertical plane (abscissa: horizontal distance from the end
    point P_{n+1} towards the attachment P_0; ordinate: height above the seabed) at the
    chosen times: the lumped-mass nodes as markers; at the last of them Irvine's elastic
    catenary (:mod:`buoy_mooring_ros.model.catenary`) as a curve, found as in the paper's
    §10.2: V is the vertical force the line puts on the buoy, H solves (10.3) for the
    horizontal span from the end point to the attachment, with the line's submerged
    weight w = (mass_per_length - rho_f pi d^2 / 4) g and EA = E pi d^2 / 4 (segment
    values averaged).  The curve ends at the height where Irvine puts the top, so it
    checks the height of the buoy as well as the shape.  Also drawn: the buoy (a circle
    at G), the seabed and the still-water level.  Colours are times, markers lines.  The
    paper's Figs. 4 (§10.1) and 6 (§10.2).  A buoy without lines (``lines: []``) is
    drawn at the horizontal distance of G from its first output.
``tension``
    The tension at the buoy (segment S_1) of each line against time: the paper's Fig. 8.
``normalised-tension``
    The same divided by the static tension of a single vertical line, the net buoyancy
    of the buoy |(M_0 - rho_f V_0) g|: the paper's Fig. 7 (§10.3).
``overview``
    Profiles at the chosen times, the buoy's position (displacement from the first output)
    and orientation (1-2-3 angles) against time, and the tension at the buoy of each line.
``excursion``
    The buoy's displacement from the first output and the tension at the buoy of each line
    against time: what a line that parts does to the buoy and to the other lines.
``auto``
    Chosen from the data by :func:`choose`: ``excursion`` for a run in which a line parts,
    else ``profiles`` for a run without waves that ends at rest, ``normalised-tension`` for
    one line in waves, ``tension`` for several lines in waves, ``overview`` otherwise.

Every panel against time marks the breaks of the lines (model/parting.py) with a dotted
vertical line, and a profile drawn after a line's break has no catenary for that line.

matplotlib is imported inside :func:`draw` with the Agg backend, so that the rest of the
command never needs it.
"""

from pathlib import Path
from typing import List, Optional, Sequence, Tuple

import numpy as np

from buoy_mooring_ros.model import catenary
from buoy_mooring_ros.model.system import LineConfig, SystemConfig
from buoy_mooring_ros.offline.series import Series

KINDS = ('auto', 'profiles', 'tension', 'normalised-tension', 'overview', 'excursion')
REST_SPEED = 1e-3
"""Largest speed (m/s) of the buoy and of any node at the last output for 'at rest'."""
FIGURE_SIZE = (8.0, 5.5)
"""Figure size (in) of a single-panel figure."""
OVERVIEW_SIZE = (10.0, 6.6)
"""Figure size (in) of the overview."""
DPI = 100
"""Resolution (dots per inch) of the PNG files."""
CATENARY_POINTS = 200
"""Points along each analytic catenary curve."""
MIN_SPAN = {'displacement': 0.01, 'angles': 0.1}
"""Smallest ordinate range of the overview's buoy panels (m, deg), so that a buoy at rest
(or one that does not turn) shows flat lines instead of round-off magnified."""


def choose(series: Series, config: SystemConfig) -> str:
    """Return the figure kind that ``auto`` stands for, from the run's data."""
    if series.parts:
        return 'excursion'
    waves = config.sea.rows
    has_waves = bool(len(waves)) and bool(np.any(waves[:, 0] > 0.0))
    if has_waves:
        return 'normalised-tension' if len(config.lines) == 1 else 'tension'
    if at_rest(series):
        return 'profiles'
    return 'overview'


def at_rest(series: Series) -> bool:
    """Return True when the buoy and all nodes move slower than REST_SPEED at the end."""
    if np.linalg.norm(series.velocity[-1]) >= REST_SPEED:
        return False
    if len(series.t) < 2:
        return True
    step = series.t[-1] - series.t[-2]
    return all(np.linalg.norm(nodes[-1] - nodes[-2], axis=-1).max() < REST_SPEED * step
               for nodes in series.nodes.values())


def profile_indices(series: Series, times: Optional[Sequence[float]]) -> list:
    """Return the output indices nearest to ``times`` (s); the last output by default."""
    if not times:
        return [len(series.t) - 1]
    return sorted({int(np.argmin(np.abs(series.t - t))) for t in times})


def break_marks(series: Series) -> List[Tuple[float, str]]:
    """Return (time s, label) of each line's break in ``series``, in time order."""
    return sorted((part.t, f'line {name} parts at S_{part.segment + 1}, t = {part.t:g} s')
                  for name, part in series.parts.items())


def static_tension(config: SystemConfig) -> float:
    """Return the net buoyancy |(M_0 - rho_f V_0) g| of the buoy (N)."""
    water, buoy = config.water, config.buoy
    return abs((buoy.mass - water.density * buoy.volume) * water.gravity)


def analytic_profile(nodes: np.ndarray, force: np.ndarray, line: LineConfig,
                     config: SystemConfig):
    """
    Return Irvine's catenary of a line, found as in the paper's §10.2.

    ``nodes`` (n + 2, 3), world, m; ``force`` (3,), world, N: the force of the line on the
    buoy at P_0.  V is the vertical force that holds the line's top, -force . z; H is the
    horizontal force that gives the horizontal span a from the end point to P_0 with that
    V, solving (10.3).  Returns (x (k,), z (k,), H N, V N) from the end point to the
    analytic top, x the horizontal distance from the end point and z the height above the
    seabed, or None when the line does not sink (w <= 0) or (10.3) has no solution.
    """
    length, ea, w = catenary.line_properties(line, config.water)
    if w <= 0.0:
        return None
    a = float(in_plane(nodes, nodes[0])[0][0])
    v = float(-force[2])
    try:
        h = catenary.solve_horizontal_force(a, v, length, ea, w)
        x, z = catenary.profile(np.linspace(0.0, length, CATENARY_POINTS), h, v, length,
                                ea, w)
    except (ValueError, RuntimeError):
        return None
    return x, nodes[-1, 2] + z, h, v


def _plane_direction(nodes: np.ndarray) -> np.ndarray:
    """Return the horizontal unit vector (2,) from a line's end point to its attachment."""
    chord = nodes[0, :2] - nodes[-1, :2]
    norm = np.linalg.norm(chord)
    return chord / norm if norm > 0.0 else np.array([1.0, 0.0])


def in_plane(nodes: np.ndarray, points: Optional[np.ndarray] = None) -> tuple:
    """
    Return (x, z) of ``points`` (k, 3) in the vertical plane of a line (see profiles).

    The plane holds the line's end point and attachment, ``nodes[-1]`` and ``nodes[0]``
    ((n + 2, 3), world, m); ``points`` defaults to the nodes themselves.
    """
    points = nodes if points is None else np.atleast_2d(points)
    return (points[:, :2] - nodes[-1, :2]) @ _plane_direction(nodes), points[:, 2]


def draw(path: Path, kind: str, series: Series, config: SystemConfig,
         profile_times: Optional[Sequence[float]] = None, title: str = '') -> str:
    """
    Draw the figure ``kind`` (one of KINDS) of ``series`` into the PNG ``path``.

    Returns the kind drawn (``auto`` resolved).
    """
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot

    if kind == 'auto':
        kind = choose(series, config)
    indices = profile_indices(series, profile_times)
    if kind == 'overview':
        figure = pyplot.figure(figsize=OVERVIEW_SIZE, dpi=DPI)
        grid = figure.add_gridspec(3, 2, width_ratios=(1.0, 1.2))
        _profiles(figure.add_subplot(grid[:, 0]), series, config, indices)
        position = figure.add_subplot(grid[0, 1])
        angles = figure.add_subplot(grid[1, 1], sharex=position)
        tension = figure.add_subplot(grid[2, 1], sharex=position)
        _position(position, series)
        _angles(angles, series)
        _tension(tension, series, None)
    elif kind == 'excursion':
        figure = pyplot.figure(figsize=FIGURE_SIZE, dpi=DPI)
        position = figure.add_subplot(2, 1, 1)
        _position(position, series)
        _tension(figure.add_subplot(2, 1, 2, sharex=position), series, None)
    else:
        figure = pyplot.figure(figsize=FIGURE_SIZE, dpi=DPI)
        axes = figure.add_subplot()
        if kind == 'profiles':
            _profiles(axes, series, config, indices)
        elif kind == 'tension':
            _tension(axes, series, None)
        else:
            _tension(axes, series, static_tension(config))
    if title:
        figure.suptitle(title)
    figure.tight_layout()
    figure.savefig(path, dpi=DPI, pil_kwargs={'optimize': True})
    pyplot.close(figure)
    return kind


def _profiles(axes, series: Series, config: SystemConfig, indices: Sequence[int]) -> None:
    """Draw the line profiles at the outputs ``indices`` with the analytic catenaries."""
    last = max(indices)
    markers = 'osD^v<>ph*'
    depth = config.water.depth
    x_all = [0.0]
    for number, line in enumerate(config.lines):
        marker = markers[number % len(markers)]
        for order, index in enumerate(indices):
            nodes = series.nodes[line.name][index]
            x, z = in_plane(nodes)
            x_all.extend(x)
            colour = f'C{order % 10}'
            labelled = number == 0 or index == last
            axes.plot(x, z, linestyle='none', marker=marker, markersize=5,
                      markerfacecolor='none', color=colour,
                      label=f'{line.name}, t = {series.t[index]:g} s' if labelled else None)
            if number == 0:
                gx, gz = in_plane(nodes, series.position[index])
                axes.plot(gx, gz, marker='o', markersize=14, markerfacecolor='none',
                          color='0.4', linestyle='none',
                          label='buoy' if order == 0 else None)
            part = series.parts.get(line.name)
            if index != last or (part is not None and part.t <= series.t[index]):
                continue   # the catenary of the last profile, of an unbroken line
            curve = analytic_profile(nodes, series.fairlead_force[line.name][index], line,
                                     config)
            if curve is not None:
                cx, cz, h, v = curve
                axes.plot(cx, cz, '-', linewidth=1.0, color=colour,
                          label=f'{line.name}: Irvine catenary, H = {h:.2f} N, '
                                f'V = {v:.1f} N')
    if not config.lines:
        for order, index in enumerate(indices):
            drift = np.linalg.norm(series.position[index, :2] - series.position[0, :2])
            x_all.append(drift)
            axes.plot([drift], [series.position[index, 2]], marker='o', markersize=14,
                      markerfacecolor='none', color=f'C{order % 10}', linestyle='none',
                      label=f'buoy, t = {series.t[index]:g} s')
    axes.axhline(0.0, color='saddlebrown', linewidth=2.0, label='seabed')
    axes.axhline(depth, color='tab:blue', linestyle='--', linewidth=1.0,
                 label='still-water level')
    axes.set_xlabel('horizontal distance from the end point (m)' if config.lines
                    else 'horizontal distance of G from its first output (m)')
    axes.set_ylabel('height above the seabed z (m)')
    margin = 0.1 * (max(x_all) - min(x_all)) + config.buoy.radius
    axes.set_xlim(min(x_all) - margin, max(x_all) + margin)
    axes.set_ylim(-0.03 * depth, 1.05 * depth)
    axes.grid(True, linewidth=0.3)
    _legend(axes, fontsize='x-small', loc='upper left')


def _position(axes, series: Series) -> None:
    """Draw the displacement of G from its first output against time."""
    for i, name in enumerate('xyz'):
        start = series.position[0, i]
        axes.plot(series.t, series.position[:, i] - start, linewidth=1.0,
                  label=f'{name} - {start:.3f} m')
    _breaks(axes, series)
    axes.set_ylabel('buoy displacement (m)')
    _at_least(axes, MIN_SPAN['displacement'])
    axes.grid(True, linewidth=0.3)
    _legend(axes, fontsize='x-small', loc='best')


def _angles(axes, series: Series) -> None:
    """Draw the space-three 1-2-3 angles of the buoy (deg) against time."""
    for i in range(3):
        axes.plot(series.t, np.degrees(series.angles[:, i]), linewidth=1.0,
                  label=f'theta{i + 1}')
    _breaks(axes, series)
    axes.set_ylabel('1-2-3 angles (deg)')
    _at_least(axes, MIN_SPAN['angles'])
    axes.grid(True, linewidth=0.3)
    _legend(axes, fontsize='x-small', loc='best')


def _at_least(axes, span: float) -> None:
    """Widen the ordinate range of ``axes`` about its middle to at least ``span``."""
    low, high = axes.get_ylim()
    if high - low < span:
        middle = 0.5 * (low + high)
        axes.set_ylim(middle - 0.5 * span, middle + 0.5 * span)
    axes.ticklabel_format(axis='y', useOffset=False)


def _tension(axes, series: Series, normaliser: Optional[float]) -> None:
    """Draw the tension at the buoy (segment 1) of each line, optionally normalised."""
    for name, tensions in series.tensions.items():
        values = tensions[:, 0] if normaliser is None else tensions[:, 0] / normaliser
        axes.plot(series.t, values, linewidth=1.0, label=f'line {name}, segment 1')
    _breaks(axes, series)
    if normaliser is None:
        axes.set_ylabel('tension at buoy (N)')
    else:
        axes.axhline(1.0, color='0.5', linewidth=0.5)
        axes.set_ylabel(f'tension at buoy / {normaliser:.1f} N')
    axes.set_xlabel('time t (s)')
    axes.grid(True, linewidth=0.3)
    if not series.tensions:
        axes.text(0.5, 0.5, 'no mooring lines', transform=axes.transAxes, ha='center')
    _legend(axes, fontsize='small', loc='best')


def _legend(axes, **options) -> None:
    """Draw the legend of ``axes`` if it has labelled artists (a buoy without lines may not)."""
    if axes.get_legend_handles_labels()[0]:
        axes.legend(**options)


def _breaks(axes, series: Series) -> None:
    """Mark the breaks of the lines (:func:`break_marks`) on ``axes``, a panel against time."""
    for t, label in break_marks(series):
        axes.axvline(t, color='0.3', linestyle=':', linewidth=1.2, label=label)
