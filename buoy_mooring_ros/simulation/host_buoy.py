"""
The host-driven buoy of a run: ``buoy.motion`` prescribed, its samples and its planner.

docs/interface.md, "Host-driven buoy".  While the buoy is prescribed its pose and twist
follow a motion planned from samples (:class:`~buoy_mooring_ros.model.prescribed.BuoyTracker`):
a host's (``buoy/prescribed_odom``), or the motion of the parameters (the harmonic one of
``buoy.prescribed.amplitude``, the file of ``buoy.prescribed.file``), sampled every
:data:`MOTION_SAMPLE_PERIOD` through the same planner.  :class:`HostBuoy` holds that
motion; the :class:`~buoy_mooring_ros.simulation.run.Simulation` hands it to the model
and restarts the integrator.  Units SI, world frame.
"""

from typing import Optional, Tuple

import numpy as np

from buoy_mooring_ros.model import prescribed
from buoy_mooring_ros.model.system import MotionTable, PrescribedConfig

MOTION_SAMPLE_PERIOD = 0.02
"""s: a motion from the parameters (the harmonic one of ``buoy.prescribed.amplitude``, the
file of ``buoy.prescribed.file``) is sampled this often (50 Hz, the rate of a host's
odometry), through the same planner as the host's samples."""


class HostBuoy:
    """
    The buoy's motion while it is prescribed; nothing while it is free.

    ``table`` is the motion file's samples (``buoy.prescribed.file``, read once), or None.
    """

    def __init__(self, table: Optional[MotionTable]) -> None:
        self.tracker: Optional[prescribed.BuoyTracker] = None
        self._recorded = (None if table is None else
                          prescribed.SampledMotion(table.times, table.positions, table.angles))
        self.source: Optional[Tuple[float, prescribed.MotionSource]] = None
        """The motion from the parameters being followed, with the time (s) it started."""

    @property
    def mode(self) -> str:
        """Return ``free`` or ``prescribed`` (parameter ``buoy.motion``)."""
        return 'free' if self.tracker is None else 'prescribed'

    def on_motion(self, motion, angles: bool, t: float, y: np.ndarray) -> np.ndarray:
        """Return ``y`` with a prescribed buoy on ``motion`` (the model's) at ``t`` (s)."""
        if self.tracker is None:
            return y
        return prescribed.on_motion(motion, float(t), y, angles).copy()

    def start(self, t: float, present: prescribed.Pose,
              settings: PrescribedConfig):
        """
        Prescribe the buoy from ``present`` at ``t`` (s); return the model's buoy motion.

        The motion comes to rest until samples arrive, or follows the motion of the
        parameters (``settings``) from now on.
        """
        self.tracker = prescribed.BuoyTracker(settings.max_speed, settings.max_rate)
        motion = self.tracker.start(t, present)
        source = self._motion_source(present, settings)
        self.source = None if source is None else (t, source)
        return motion

    def stop(self) -> None:
        """Set the buoy free."""
        self.tracker, self.source = None, None

    def sample(self, t: float, sample: prescribed.Pose, stamp: Optional[float] = None):
        """
        Take a host's sample at ``t`` (s); return the model's new buoy motion, or None.

        None when the sample is not newer than the last one.  The first sample stops the
        motion of the parameters.
        """
        self.source = None
        return self.tracker.motion if self.tracker.update(t, sample, stamp) else None

    def _motion_source(self, present: prescribed.Pose, settings: PrescribedConfig
                       ) -> Optional[prescribed.MotionSource]:
        """Return the motion of the parameters (a harmonic one starts at ``present``), or None."""
        if self._recorded is not None:
            return self._recorded
        if settings.harmonic:
            return prescribed.HarmonicMotion(present, settings.amplitude, settings.period)
        return None
