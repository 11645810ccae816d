"""
The node's winch topics: ``lines/<line>/length_target`` in, ``lines/<line>/length`` out.

docs/interface.md, "Winches".  A target (std_msgs/Float64, m) is checked in the executor
thread (finite, else rejected and counted like any bad message,
:class:`~buoy_mooring_ros.ros.inputs.Rejections`) and handed to the simulation thread
as a latched input (:data:`KIND`): the latest target of each line is applied once per
tick, with the tick's other inputs.  There
:meth:`~buoy_mooring_ros.simulation.Simulation.set_length_target` replans the winch from
the present length, clamping a target beyond the winch limits with a warning (at most
one per :data:`~buoy_mooring_ros.ros.inputs.WARNING_THROTTLE` per line).
:class:`LengthPublisher` publishes the unstretched length out at every tick, after the
state topics of :class:`~buoy_mooring_ros.ros.publishing.StatePublisher`.  Units m.
"""

import math
import time
from typing import Any, Callable, Dict, Sequence

from std_msgs.msg import Float64

from buoy_mooring_ros.interface import topics
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.ros.inputs import InputError
from buoy_mooring_ros.ros.inputs import WARNING_THROTTLE
from buoy_mooring_ros.ros.publishing import render
from buoy_mooring_ros.simulation import Simulation


LENGTH = topics.BY_KEY['length']
"""The declared ``lines/<line>/length``."""


def length_target(message: Float64) -> float:
    """Return the target length (m) of a ``lines/<line>/length_target`` message."""
    value = float(message.data)
    if not math.isfinite(value):
        raise InputError(f'data: length target must be finite (got {value})')
    return value


class LengthPublisher:
    """
    A :class:`~buoy_mooring_ros.ros.publishing.StatePublisher` that adds the line lengths.

    ``lengths`` are the publishers of ``lines/<line>/length``, in the order of the lines;
    every other method is the wrapped publisher's.
    """

    def __init__(self, state_publisher, sim: Simulation, lengths: Sequence[Any]) -> None:
        self._inner, self._sim, self._lengths = state_publisher, sim, list(lengths)

    def __getattr__(self, name: str) -> Any:
        """Return the wrapped publisher's attribute ``name``."""
        return getattr(self._inner, name)

    def start(self, snap: outputs.Snapshot, system) -> None:
        """Publish the first state (as the wrapped publisher does) and the lengths."""
        self._inner.start(snap, system)
        self._publish(snap, ())

    def state(self, snap: outputs.Snapshot, moved) -> None:
        """Publish one tick's state and the lengths at its time."""
        self._inner.state(snap, moved)
        self._publish(snap, moved)

    def _publish(self, snap: outputs.Snapshot, moved) -> None:
        names = list(snap.lines)
        tick = self._inner.tick(snap, moved, self._inner.header(snap.t),
                                dict(zip(names, self._sim.model.line_lengths(snap.t))))
        for publisher, name in zip(self._lengths, names):
            publisher.publish(render(LENGTH, tick, name))


KIND = 'length_target'
"""Kind of the latched winch targets (ros/loop.py, ``SimulationLoop.on_input``)."""


class WinchTargets:
    """
    The winch targets: latched by the subscription callbacks, applied on the simulation thread.

    ``latch(kind, part, value)`` is the loop's :meth:`SimulationLoop.latch`;
    ``warn(text)`` logs a warning; ``clock`` is the steady clock (s) of the warnings'
    throttle.
    """

    def __init__(self, sim: Simulation, latch: Callable, warn: Callable[[str], None],
                 clock: Callable[[], float] = time.monotonic) -> None:
        self._sim, self._latch, self._warn, self._clock = sim, latch, warn, clock
        self._warned: Dict[int, float] = {}

    def accept(self, index: int, target: float) -> None:
        """Send line ``index``'s winch to ``target`` (m) from the next tick on."""
        self._latch(KIND, index, target)

    def apply(self, targets: Dict[int, float]) -> None:
        """On the simulation thread: the latest target (m) of each line that got one."""
        for index, target in targets.items():
            warning = self._sim.set_length_target(index, target)
            now = self._clock()
            if warning and now - self._warned.get(index, -math.inf) >= WARNING_THROTTLE:
                self._warned[index] = now
                self._warn(f'lines/{self._sim.line_names[index]}/length_target: {warning}')
