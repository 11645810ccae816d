"""
A one-line progress bar of a run on stderr.

Shows simulated time against the duration, wall time, throughput (simulated seconds per
wall-clock second) and the estimated wall time left::

    t 12.3/100.0 s [#####...............] 12%  wall 7.2 s  1.71 sim-s/s  left 51 s

It appears only once a run has taken longer than :data:`DELAY` of wall time, is redrawn at
most every :data:`INTERVAL`, and stays silent when the stream is not a terminal.
"""

import sys
import time
from typing import Optional, TextIO

DELAY = 1.0
"""Wall time (s) before the bar first appears: short runs print nothing."""
INTERVAL = 0.1
"""Shortest wall time (s) between two redraws."""
WIDTH = 20
"""Characters of the bar itself."""


class Progress:
    """Progress of a run from t = 0 to ``duration`` (s, simulated)."""

    def __init__(self, duration: float, stream: Optional[TextIO] = None,
                 enabled: bool = True) -> None:
        self.duration = duration
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled and self.stream.isatty()
        self.start = time.perf_counter()
        self._last_draw = -float('inf')
        self._drawn = False

    def update(self, t: float) -> None:
        """Report that simulated time ``t`` (s) has been reached."""
        if not self.enabled:
            return
        now = time.perf_counter()
        wall = now - self.start
        if wall < DELAY or now - self._last_draw < INTERVAL:
            return
        self._last_draw = now
        self._drawn = True
        self.stream.write('\r' + self.line(t, wall) + '\033[K')
        self.stream.flush()

    def line(self, t: float, wall: float) -> str:
        """Return the text of the bar at simulated time ``t`` and wall time ``wall`` (s)."""
        fraction = min(max(t / self.duration, 0.0), 1.0) if self.duration > 0 else 1.0
        filled = int(round(fraction * WIDTH))
        rate = t / wall if wall > 0 else 0.0
        left = (self.duration - t) / rate if rate > 0 else float('inf')
        return (f't {t:.1f}/{self.duration:.1f} s [{"#" * filled}{"." * (WIDTH - filled)}] '
                f'{100 * fraction:3.0f}%  wall {wall:.1f} s  {rate:.3g} sim-s/s  '
                f'left {_duration(left)}')

    def close(self) -> None:
        """End the bar's line (if it was drawn)."""
        if self._drawn:
            self.stream.write('\n')
            self.stream.flush()
            self._drawn = False


class RunsProgress(Progress):
    """
    Progress of a sweep of ``total`` runs, ``done`` of them before it started (resumed).

    :meth:`update` takes the number of runs done; the line shows runs done and left,
    the failed ones and the expected wall time left, from the rate of this session::

        runs 12/100 [##..................] 12%  failed 1  wall 7.2 s  left 51 s
    """

    def __init__(self, total: int, done: int = 0, stream: Optional[TextIO] = None,
                 enabled: bool = True) -> None:
        super().__init__(float(total), stream, enabled)
        self.first = done
        self.failed = 0

    def line(self, t: float, wall: float) -> str:
        """Return the text of the bar with ``t`` runs done at wall time ``wall`` (s)."""
        total = int(self.duration)
        fraction = t / total if total else 1.0
        filled = int(round(fraction * WIDTH))
        rate = (t - self.first) / wall if wall > 0 else 0.0
        left = (total - t) / rate if rate > 0 else float('inf')
        return (f'runs {int(t)}/{total} [{"#" * filled}{"." * (WIDTH - filled)}] '
                f'{100 * fraction:3.0f}%  failed {self.failed}  wall {wall:.1f} s  '
                f'left {_duration(left)}')


def _duration(seconds: float) -> str:
    """Return a wall time (s) as ``42 s``, ``3 min 05 s`` or ``?``."""
    if seconds != seconds or seconds == float('inf'):
        return '?'
    seconds = int(round(seconds))
    if seconds < 60:
        return f'{seconds} s'
    return f'{seconds // 60} min {seconds % 60:02d} s'
