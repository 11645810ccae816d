"""
When the lines of a run part: their failure times and the checks of their tensions.

:class:`FailureSchedule` is :class:`~buoy_mooring_ros.simulation.Simulation`'s plan of
the breaks that are not made by a command (docs/interface.md, "Lines that part"): the
armed ``line.<line>.failure.time`` of each line, each of which fires once, and the grid
of simulated time on which the tensions are checked against the breaking loads
(:data:`BREAK_CHECK_PERIOD`).  The breaks themselves are the model's
(:mod:`~buoy_mooring_ros.model.parting`) and the tension test is
:func:`~buoy_mooring_ros.model.bounds.breaks`.  Units s.
"""

import math
from typing import Collection, Dict, List, Sequence, Tuple

from buoy_mooring_ros.interface.schema import line_parameter_name
from buoy_mooring_ros.model.system import SystemConfig

BREAK_CHECK_PERIOD = 0.02
"""s (simulated): tensions are checked against the breaking loads of the lines that part
there on the grid t = k BREAK_CHECK_PERIOD, and at the end of every
:meth:`Simulation.advance`: 50 Hz, the node's default publish rate, so that the node and
the offline command check at the same times whatever their ticks.  A snap's peak lasts
some 0.1 s (§11: the re-tautening of a slack segment); the grid's points are
interpolated from the integrator's steps (dense output), not steps of their own."""


class FailureSchedule:
    """The armed failure times of the lines and the break-check grid; see the module."""

    def __init__(self) -> None:
        self.times: Dict[int, float] = {}
        """Armed ``failure.time`` of the lines: {line index: s}."""

    def update(self, system: SystemConfig, names: Sequence[str],
               parted: Collection[int]) -> List[int]:
        """
        Arm or disarm the lines whose ``failure.time`` is among the parameter ``names``.

        Lines in ``parted`` (indices) are not armed.  Returns the lines to part now: those
        whose ``parted`` is among ``names`` and true (a command).
        """
        commanded = []
        for index, line in enumerate(system.lines):
            if line_parameter_name(line.name, 'failure.time') in names:
                if line.failure.time >= 0.0 and index not in parted:
                    self.times[index] = line.failure.time
                else:
                    self.times.pop(index, None)
            if line_parameter_name(line.name, 'parted') in names and line.failure.parted:
                commanded.append(index)
        return commanded

    def spend(self, index: int) -> None:
        """Disarm line ``index``'s failure time (it has parted)."""
        self.times.pop(index, None)

    def next_time(self, t: float) -> Tuple[float, int]:
        """Return the earliest armed failure time (s) up to ``t`` and its line, or (inf, -1)."""
        due = [(when, index) for index, when in self.times.items() if when <= t]
        return min(due) if due else (math.inf, -1)


def next_check(now: float, t: float, system: SystemConfig,
               parted: Collection[int]) -> float:
    """
    Return the next break check after ``now``, at most ``t`` (s).

    ``t`` itself when no line can part by its tension: none is rated with
    ``on_break: part`` but those in ``parted`` (indices).
    """
    if not any(line.failure.on_break == 'part' and line.rated.any() and index not in parted
               for index, line in enumerate(system.lines)):
        return t
    check = (math.floor(now / BREAK_CHECK_PERIOD) + 1) * BREAK_CHECK_PERIOD
    if check <= now:     # k P rounded down to the present time
        check += BREAK_CHECK_PERIOD
    return min(t, check)


def all_failure_parameters(system: SystemConfig) -> List[str]:
    """Return the names of every line's ``failure.time`` and ``parted`` (at start-up)."""
    return [line_parameter_name(line.name, key) for line in system.lines
            for key in ('failure.time', 'parted')]
