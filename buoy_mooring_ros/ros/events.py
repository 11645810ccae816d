"""
Slack and snap events on the topic ``mooring_events`` and their counts (issue 15).

docs/interface.md, "Published topics" (``mooring_events``) and "Events".
:class:`EventLog` keeps an :class:`~buoy_mooring_ros.model.events.EventDetector` over the
lines of the system and feeds it every state that the node publishes (the segment
tensions of ``lines/<line>/tensions``, the same arrays), so that the events on the topic
are what the detector finds in the published tension series.  It counts them per line
and kind since start-up, for ``/diagnostics``.  A jump of the state (``~/reset``,
``~/settle``) closes the snap windows still open, as the end of an offline run does
(their snaps are published with the peak so far), and starts a fresh detector at the new
state, so that a segment slack there starts an episode at once.  A change of the
``events.*`` parameters applies from the next tick; open snap windows keep their end.

:class:`EventPublisher` makes the messages: diagnostic_msgs/msg/DiagnosticArray, one per
event time among the events found in one tick (the header stamped with that time), one
DiagnosticStatus per event; their fields are the declared topic's
(:func:`buoy_mooring_ros.interface.fields.events`), which the offline bag renders too.
Both are used on the simulation thread only
(:class:`~buoy_mooring_ros.ros.loop.SimulationLoop`).
"""

from collections import Counter
import math
from typing import Any, Callable, Dict, Iterable, List, Sequence

from diagnostic_msgs.msg import DiagnosticArray
from std_msgs.msg import Header

from buoy_mooring_ros.interface import topics
from buoy_mooring_ros.model.events import Event
from buoy_mooring_ros.model.events import EventDetector
from buoy_mooring_ros.model.events import EventThresholds
from buoy_mooring_ros.model.events import KINDS
from buoy_mooring_ros.ros.render import plain_header
from buoy_mooring_ros.ros.render import to_message

EVENTS = topics.BY_KEY['mooring_events']
"""The declared topic (its name, relative: in the node's namespace, and its QoS)."""

EVENTS_DEPTH = EVENTS.qos.depth
"""Messages kept by the publisher (:data:`~buoy_mooring_ros.interface.topics.EVENTS_DEPTH`,
with its reasons): a subscriber that asks for transient-local durability gets the last
ones when it joins; a volatile one matches too and gets the new ones."""


def count_key(line: str, kind: str) -> str:
    """Return the ``/diagnostics`` key of the count of ``kind`` events on ``line``."""
    return f'events {line} {kind}'


class EventLog:
    """
    The detector over the published states, and the counts; see the module docstring.

    Parameters
    ----------
    lines : sequence
        The system's lines (``name``, ``masses``), in the order of a snapshot's lines.
    thresholds : EventThresholds
        The ``events.*`` parameters.
    publish : callable
        ``publish(events)`` sends the events found in one update (a list, maybe empty).

    """

    def __init__(self, lines: Sequence[Any], thresholds: EventThresholds,
                 publish: Callable[[List[Event]], None] = lambda events: None) -> None:
        self._names = [line.name for line in lines]
        self._segments = [line.masses + 1 for line in lines]
        self._publish = publish
        self._detector = EventDetector(self._names, self._segments, thresholds)
        self._counts: Counter = Counter()

    @property
    def thresholds(self) -> EventThresholds:
        """Return the thresholds in use."""
        return self._detector.thresholds

    def set_thresholds(self, thresholds: EventThresholds) -> None:
        """Use ``thresholds`` from the next update on (open windows keep their end)."""
        self._detector.thresholds = thresholds

    def update(self, snap: Any) -> List[Event]:
        """Feed the tensions (N) of the published state ``snap``; publish and return events."""
        found = self._detector.observe(snap)
        return self._send(found)

    def restart(self, snap: Any) -> List[Event]:
        """
        After a jump to ``snap``: close the open windows, start afresh at ``snap``.

        Returns the events published: the closed windows' snaps, then those of ``snap``.
        """
        closed = self._send(self._detector.finish())
        reported = self._detector.parts
        self._detector = EventDetector(self._names, self._segments, self.thresholds)
        self._detector.parts.update(reported)     # a settle does not break a line again
        return closed + self.update(snap)

    def counts(self) -> Dict[str, int]:
        """Return the events published since start-up: {:func:`count_key`: count}."""
        return {count_key(name, kind): self._counts[name, kind]
                for name in self._names for kind in KINDS}

    def _send(self, found: Iterable[Event]) -> List[Event]:
        """Publish and count the events whose time and tension are finite."""
        events = [event for event in found
                  if math.isfinite(event.t) and math.isfinite(event.tension)]
        if events:
            self._publish(events)
            self._counts.update((event.line, event.kind) for event in events)
        return events


def messages(events: Sequence[Event], header: Callable[[float], Header]) -> List[DiagnosticArray]:
    """
    Return the messages of ``events``: one DiagnosticArray per event time, in order found.

    The fields are :func:`buoy_mooring_ros.interface.fields.events`'; ``header(t)``
    gives the header of simulated time ``t`` (s): the stamp and frame of the state topics
    (:meth:`~buoy_mooring_ros.ros.publishing.StatePublisher.header`).
    """
    return [to_message(EVENTS.type, message)
            for message in EVENTS.fields(events, lambda t: plain_header(header(t)))]


class EventPublisher:
    """
    ``publish(events)`` for :class:`EventLog`: :func:`messages` to an rclpy publisher.

    ``publisher`` has ``publish(message)``; ``header(t)`` as in :func:`messages`.
    """

    def __init__(self, publisher: Any, header: Callable[[float], Header]) -> None:
        self._publisher, self._header = publisher, header

    def __call__(self, events: Sequence[Event]) -> None:
        """Publish the messages of ``events``."""
        for message in messages(events, self._header):
            self._publisher.publish(message)
