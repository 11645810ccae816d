"""
Blend between two sea states, C^1 in time, for changes at run time, (W6)-(W7).

The blend's weights and its compiled form are in the docstring of :mod:`.wave_kernels`.
"""

from typing import Optional, Tuple

import numpy as np

from buoy_mooring_ros.model.fluid_field import _error
from buoy_mooring_ros.model.fluid_field import _finite
from buoy_mooring_ros.model.wave_kernels import _elevation
from buoy_mooring_ros.model.wave_kernels import _kinematics
from buoy_mooring_ros.model.wave_kernels import _ramp_weight
from buoy_mooring_ros.model.wave_kernels import _sea
from buoy_mooring_ros.model.wave_kernels import Field
from buoy_mooring_ros.model.wave_kernels import Sea


class RampedField:
    """
    Blend from one sea state to another over a time window, C^1 in time.

    With the weight r(t) = (1 - cos(pi s)) / 2, s = (t - t_start) / duration clipped to
    [0, 1] (r and dr/dt continuous, dr/dt = 0 at both ends), the blended field is
    u = (1 - r) u_old + r u_new (and likewise the elevation and the velocity gradient),
    and its local derivative carries the term dr/dt (u_new - u_old), so that the
    material acceleration (8.1) is that of the blended velocity.  Before ``t_start`` it
    is exactly ``old``; from ``t_start + duration`` on exactly ``new`` (the caller may
    then replace the ramp by ``new``).  ``old`` may itself be a ramp (a change arriving
    during a ramp).  A point between the two surfaces gets the share of the field whose
    surface is above it.  Evaluated by the kernels through :attr:`sea`, the fields of
    ``old`` and ``new`` with their blends, (W6)-(W7).

    Parameters
    ----------
    old, new : Field
        Fields before and after, same water depth.
    t_start : float
        Start of the blend [s].
    duration : float
        Length of the blend [s], >= 0; 0 is a step at ``t_start``.

    Raises
    ------
    ValueError
        Non-finite times, negative duration (``waves.ramp_time``) or different depths
        (``water.depth``).

    """

    def __init__(self, old: Field, new: Field, t_start: float, duration: float) -> None:
        self._t_start = _finite(t_start, 'ramp.t_start')
        self._duration = _finite(duration, 'waves.ramp_time')
        if self._duration < 0.0:
            raise _error('waves.ramp_time', f'must be >= 0 s (got {self._duration:g})')
        if old.depth != new.depth:
            raise _error('water.depth', f'cannot change during a ramp (from {old.depth:g} '
                                        f'to {new.depth:g} m)')
        self._old = old
        self._new = new
        # Fields of old, then of new; their ramps, then this one: factor -1 on the
        # fields of old, +1 on those of new (W6).
        first, second = old.sea, new.sea
        n_old, n_new = len(first.current), len(second.current)
        factors = np.zeros((n_old + n_new, len(first.ramps) + len(second.ramps) + 1),
                           dtype=np.int64)
        factors[:n_old, :len(first.ramps)] = first.factors
        factors[n_old:, len(first.ramps):-1] = second.factors
        factors[:n_old, -1] = -1
        factors[n_old:, -1] = 1
        self._sea = _sea(np.concatenate([first.terms, second.terms]),
                         np.concatenate([first.field_start,
                                         second.field_start[1:] + len(first.terms)]),
                         np.concatenate([first.current, second.current]),
                         np.concatenate([first.ramps, second.ramps,
                                         [[self._t_start, self._duration]]]),
                         factors, new.depth)

    @property
    def old(self) -> Field:
        """Field before ``t_start``."""
        return self._old

    @property
    def new(self) -> Field:
        """Field from ``t_end`` on."""
        return self._new

    @property
    def t_end(self) -> float:
        """End of the blend [s]; from then on the field is exactly ``new``."""
        return self._t_start + self._duration

    @property
    def depth(self) -> float:
        """Water depth h [m]; the SWL is at z = h in the world frame."""
        return self._new.depth

    @property
    def is_calm(self) -> bool:
        """Return True when both fields are calm."""
        return self._old.is_calm and self._new.is_calm

    @property
    def sea(self) -> Sea:
        """Compiled form (fields of old and new, blends (W6)), built at construction."""
        return self._sea

    def current_at(self, t: float) -> np.ndarray:
        """Return the blended current (1 - r) U_old + r U_new [m/s], shape (3,), at t [s]."""
        r, _ = self.weight(t)
        return (1.0 - r) * self._old.current_at(t) + r * self._new.current_at(t)

    def weight(self, t: float) -> Tuple[float, float]:
        """Return the blend weight r(t) [-] of ``new`` and its rate dr/dt [1/s]."""
        r, dr_dt = _ramp_weight(self._t_start, self._duration, float(t))
        return float(r), float(dr_dt)

    def _settled(self, t: float) -> Optional[Field]:
        """Return the field in force at t outside the blend window, else None."""
        if t < self._t_start:
            return self._old
        if t >= self.t_end:
            return self._new
        return None

    def elevation(self, xy: np.ndarray, t: float) -> np.ndarray:
        """Return the blended elevation above the SWL [m], shape (n,), (W7); see FluidField."""
        return _elevation(self._sea, xy, t)

    def kinematics(self, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """Return blended velocity [m/s] and its material acceleration [m/s^2], (n, 3), (W7)."""
        return _kinematics(self._sea, x, t)

    def velocity_derivatives(
            self, x: np.ndarray, t: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        Return blended u (n, 3), du/dt (n, 3) with the dr/dt term, grad u (n, 3, 3).

        The numpy composition of the two fields' :meth:`velocity_derivatives`, kept as
        the independent check of the kernel :func:`kinematics` (tests): with
        :func:`material_acceleration` it gives the acceleration (W7) to rounding.
        """
        field = self._settled(t)
        if field is not None:
            return field.velocity_derivatives(x, t)
        r, dr_dt = self.weight(t)
        u_old, dt_old, grad_old = self._old.velocity_derivatives(x, t)
        u_new, dt_new, grad_new = self._new.velocity_derivatives(x, t)
        return ((1.0 - r) * u_old + r * u_new,
                (1.0 - r) * dt_old + r * dt_new + dr_dt * (u_new - u_old),
                (1.0 - r) * grad_old + r * grad_new)
