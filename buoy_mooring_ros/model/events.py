"""
Slack and snap events of the mooring lines, found in the tensions tick by tick.

A segment S_k of a line is *slack* while its tension is at most ``slack_tension`` (N);
the model's segments are tension-only springs (eq. (6.1), Z_9 = max(0, stretch)), so
their tension is exactly 0 while slack and the default threshold is 0 N.  Per line and
segment, from the tensions of successive ticks (times t_j, the node's publish ticks or
the offline command's output times), :class:`EventDetector` reports

* ``slack_start`` at the first tick of a slack episode (its tension),
* ``slack_end`` at the first tick taut again (its tension),
* ``snap`` when the snap window after a slack end closes: the largest tension of the
  episode's re-tautening and its time, the window running from the slack end for
  ``snap_window`` seconds or until the segment goes slack again, whichever comes first.
  Only peaks of at least ``snap_tension`` (N) are reported; with the default 0 N every
  episode ends in a reported snap, its largest tension.

* ``part`` when a line has parted (:mod:`~buoy_mooring_ros.model.parting`): the time of
  the break, its segment and the tension there at the break; the parted segment then
  reports nothing more (its tension is 0 from then on, not a slack episode).

A segment already slack at the first tick starts an episode there.  Events come out in
the order found; a ``snap`` carries the time of its peak, which is before the tick that
closes its window.  The defaults and their reasons are in docs/interface.md
("Events").  Plain numpy over the tension arrays of the lines; no ROS.

The events are plain data; the messages of the topic ``mooring_events`` made of them are
the interface's (:func:`buoy_mooring_ros.interface.fields.events`), and the rows of the
offline command's ``--events`` CSV are :meth:`Event.row`.
"""

from dataclasses import dataclass
import math
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

KINDS = ('slack_start', 'slack_end', 'snap', 'part')
"""The kinds of event: those of a slack episode in its order, and a line's break."""


@dataclass(frozen=True)
class EventThresholds:
    """
    Thresholds of :class:`EventDetector` (the ``events.*`` parameters).

    ``slack_tension`` (N): a segment is slack at or below it.  ``snap_tension`` (N): the
    least peak reported as a snap.  ``snap_window`` (s): how long after a slack end the
    peak is looked for.
    """

    slack_tension: float = 0.0
    snap_tension: float = 0.0
    snap_window: float = 0.5


@dataclass(frozen=True)
class Event:
    """One event: time t (s), line name, segment index (0 at the buoy), kind, tension (N)."""

    t: float
    line: str
    segment: int
    kind: str
    tension: float

    def row(self) -> list:
        """Return the CSV row ``[t, line, segment, kind, tension]``."""
        return [repr(self.t), self.line, self.segment, self.kind, repr(self.tension)]


class EventDetector:
    """
    Detect slack starts, slack ends and snaps per line and segment (module docstring).

    Parameters
    ----------
    lines : sequence of str
        Line names, in the order of the tension arrays given to :meth:`update`.
    segments : sequence of int
        Number of segments of each line (masses + 1).
    thresholds : EventThresholds
        Slack threshold, snap threshold and window.

    The per-segment state (slack flags, open snap windows, their peaks) is kept in flat
    arrays over the segments of all lines, line after line, so that a tick costs the same
    few array operations whatever the number of lines.

    """

    def __init__(self, lines: Sequence[str], segments: Sequence[int],
                 thresholds: EventThresholds = EventThresholds()) -> None:
        self.lines = list(lines)
        self.thresholds = thresholds
        self._offsets = np.concatenate([[0], np.cumsum(segments, dtype=int)])
        n = int(self._offsets[-1])
        self._slack = np.zeros(n, dtype=bool)
        self._window = np.zeros(n, dtype=bool)
        self._window_end = np.zeros(n)
        self._peak = np.zeros(n)
        self._peak_t = np.zeros(n)
        self._started = False
        self._cut = np.zeros(n, dtype=bool)
        self.parts: Dict[str, Any] = {}
        """The breaks reported so far: {line: its Part}; give those of a detector that
        this one follows (after a jump) so that they are not reported again."""
        self.counts: Dict[str, int] = dict.fromkeys(KINDS, 0)
        """Events found so far, per kind."""

    def observe(self, snap: Any) -> List[Event]:
        """:meth:`update` with the tensions and breaks of a Snapshot (model/outputs.py)."""
        lines = snap.lines.values()
        return self.update(snap.t, [line.tensions for line in lines],
                           [line.parted for line in lines])

    def update(self, t: float, tensions: Sequence[np.ndarray],
               parted: Optional[Sequence[Any]] = None) -> List[Event]:
        """
        Take the segment tensions (N) of every line at tick time t (s); return new events.

        ``tensions[i]`` has the shape (segments of line i,), index 0 at the buoy;
        ``parted[i]`` is line i's :class:`~buoy_mooring_ros.model.parting.Part` or None.
        Times must increase from call to call.
        """
        limits = self.thresholds
        values = np.concatenate([np.zeros(0)] + [np.asarray(v, dtype=float) for v in tensions])
        breaks = self._breaks(parted or [None] * len(self.lines))
        slack = (values <= limits.slack_tension) & ~self._cut
        start = slack & ~self._slack if self._started else slack
        end = ~slack & self._slack
        higher = self._window & ~slack & (values > self._peak)
        self._peak[higher] = values[higher]
        self._peak_t[higher] = t
        # A window closes at its end time or when the segment goes slack again.
        close = self._window & ((t >= self._window_end) | slack)
        snaps = close & (self._peak >= limits.snap_tension)
        found = breaks + (self._events(t, values, snaps, start, end)
                          if (snaps | start | end).any() else [])
        self._window &= ~close
        self._window |= end
        self._window_end[end] = t + limits.snap_window
        self._peak[end] = values[end]
        self._peak_t[end] = t
        self._slack = slack
        self._started = True
        return found

    def _breaks(self, parted: Sequence[Any]) -> List[Event]:
        """Return the ``part`` events of the breaks not reported yet; stop their segments."""
        found = []
        for name, first, last, part in zip(self.lines, self._offsets[:-1], self._offsets[1:],
                                           parted):
            if part is None:
                if self.parts.pop(name, None) is not None:    # re-rigged
                    self._cut[first:last] = False
                continue
            cut = first + part.segment
            if not self._cut[cut]:
                self._cut[cut] = True
                self._slack[cut] = self._window[cut] = False
            if self.parts.get(name) != part:
                self.parts[name] = part
                found.append(Event(float(part.t), name, int(part.segment), 'part',
                                   float(part.tension)))
                self.counts['part'] += 1
        return found

    def finish(self) -> List[Event]:
        """Close the snap windows still open (end of a run); return their snaps."""
        snaps = self._window & (self._peak >= self.thresholds.snap_tension)
        none = np.zeros_like(snaps)
        found = self._events(math.nan, self._peak, snaps, none, none) if snaps.any() else []
        self._window[:] = False
        return found

    def _events(self, t: float, values: np.ndarray, snaps: np.ndarray, start: np.ndarray,
                end: np.ndarray) -> List[Event]:
        """
        Return the events of the flat masks, line by line: snaps, slack starts, slack ends.

        A snap carries its peak and the peak's time; a start or an end ``t`` and
        ``values`` at it.  Counts them in :attr:`counts`.
        """
        found: List[Event] = []
        for name, a, b in zip(self.lines, self._offsets[:-1], self._offsets[1:]):
            for k in np.flatnonzero(snaps[a:b]):
                found.append(Event(float(self._peak_t[a + k]), name, int(k), 'snap',
                                   float(self._peak[a + k])))
            for kind, mask in (('slack_start', start), ('slack_end', end)):
                for k in np.flatnonzero(mask[a:b]):
                    found.append(Event(float(t), name, int(k), kind, float(values[a + k])))
        for event in found:
            self.counts[event.kind] += 1
        return found
