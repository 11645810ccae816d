"""
The figure of a sweep (``buoy-mooring-sim sweep ... --plot``), drawn with matplotlib.

The largest buoy-end tension of a run (the maximum over its lines of
``lines.<line>.tension_max``, N) against ``waves.spectrum.hs`` (m), one curve per value
of the other grid parameters (``waves.spectrum.tp`` typically: one curve per Tp): the
mean over the grid point's seeds that finished, with a bar from the smallest to the
largest of them (the seeds' spread), and each seed as a small dot.  matplotlib is
imported inside :func:`draw` with the Agg backend, as in :mod:`.plots`.
"""

from pathlib import Path
from typing import Any, Dict, List, Mapping, Sequence, Tuple

import numpy as np

HS = 'waves.spectrum.hs'
"""The abscissa's parameter."""
FIGURE_SIZE = (8.0, 5.5)
"""Figure size (in)."""
DPI = 100
"""Resolution (dots per inch) of the PNG file."""


def curves(rows: Sequence[Mapping[str, Any]], grid_names: Sequence[str],
           lines: Sequence[str]) -> Dict[Tuple, Dict[float, List[float]]]:
    """
    Return {values of the other grid parameters: {Hs (m): [largest tension (N), ...]}}.

    Over the runs with status ``ok``; the key is a tuple of (name, value) pairs.
    """
    others = [name for name in grid_names if name != HS]
    found: Dict[Tuple, Dict[float, List[float]]] = {}
    for row in rows:
        if row['status'] != 'ok':
            continue
        key = tuple((name, row[name]) for name in others)
        peak = max(row[f'lines.{name}.tension_max'] for name in lines)
        found.setdefault(key, {}).setdefault(float(row[HS]), []).append(peak)
    return found


def draw(path: Path, rows: Sequence[Mapping[str, Any]], grid_names: Sequence[str],
         lines: Sequence[str], title: str = '') -> None:
    """Draw the figure of the runs table ``rows`` into the PNG ``path`` (module docstring)."""
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot

    figure = pyplot.figure(figsize=FIGURE_SIZE, dpi=DPI)
    axes = figure.add_subplot()
    for key, points in sorted(curves(rows, grid_names, lines).items(), key=str):
        hs = np.array(sorted(points))
        peaks = [np.array(points[h]) for h in hs]
        mean = np.array([p.mean() for p in peaks])
        spread = np.array([[m - p.min() for m, p in zip(mean, peaks)],
                           [p.max() - m for m, p in zip(mean, peaks)]])
        label = ', '.join(f'{name.split(".")[-1]} = {value}' for name, value in key) or \
            'all runs'
        drawn = axes.errorbar(hs, mean, yerr=spread, marker='o', capsize=4, label=label)
        for h, p in zip(hs, peaks):
            axes.plot(np.full(len(p), h), p, '.', color=drawn[0].get_color(), alpha=0.4)
    axes.set_xlabel('significant wave height Hs (m)')
    axes.set_ylabel('largest buoy-end tension of a run (N)')
    axes.grid(True, alpha=0.3)
    if axes.get_legend_handles_labels()[0]:
        axes.legend(title='mean over the seeds, bar: their range')
    if title:
        axes.set_title(title)
    figure.tight_layout()
    figure.savefig(path, dpi=DPI, pil_kwargs={'optimize': True})
    pyplot.close(figure)
