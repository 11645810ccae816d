"""
Physical limits of the inputs, each with its reason, and one validator per input kind.

The validators take plain values and raise :class:`~buoy_mooring_ros.interface.schema.ConfigError`
naming the input: :func:`line_names`, :func:`check_buoy_position`, :func:`check_end_point`,
:func:`wave_table`, :func:`check_current`, :func:`check_external_load`
(:func:`load_limits`).  The parameter file and run-time parameter updates reach them
through :func:`buoy_mooring_ros.interface.parameters.from_params`; the node's topics call the
same ones (:mod:`buoy_mooring_ros.ros.inputs`).  The parameter descriptions of the schema
(:mod:`buoy_mooring_ros.interface.schema`) quote these limits.  Units SI, world frame.
"""

from dataclasses import dataclass
import math
import re
from typing import Optional, Sequence

import numpy as np

from buoy_mooring_ros.interface.schema import ConfigError
from buoy_mooring_ros.model.system import BuoyConfig, LineConfig, WaterConfig
from buoy_mooring_ros.model.waves import wave_number

MAX_LINES = 16
"""Mooring spreads have 3 to 16 lines.  The static solve (initial_state: equilibrium,
~/settle) couples every line through the buoy and its cost grows with their number
(docs/benchmarks.md, "Start-up with many masses per line")."""


WAVE_PERIOD_RANGE = (1.0, 300.0)
"""s: from short wind sea to infragravity waves.  At 1 s the node's coarsest step floor
(simulation.FLOOR_LIMIT, 0.05 s) still takes 20 steps a period; shorter waves are ripples whose
motion has decayed to 2 % one metre below the surface (exp(-k z), k = 4 rad/m).  Swell
has up to ~30 s; beyond 300 s (tides, tsunamis) a wave is not a sea state of this model,
and with a Stokes wave its second-order terms blow up (sinh(kh)^-4 as kh -> 0)."""

MICHE_STEEPNESS = 0.142
"""Miche (1944) breaking limit H / L <= 0.142 tanh(k h): 1/7 in deep water."""

MCCOWAN_RATIO = 0.78
"""McCowan (1894) solitary-wave breaking limit H <= 0.78 h in shallow water."""

URSELL_LIMIT = 8.0 * math.pi**2 / 3.0
"""Stokes second order holds for Ursell numbers H L^2 / h^3 below 8 pi^2 / 3 ~ 26: there
the second harmonic of the elevation reaches 1/4 of the first and a secondary crest
appears in the trough (waves.py, "Validity")."""

MAX_HORIZONTAL = 1.0e6
"""m: largest |x| or |y| of an end point (1000 km: days of towing at any end_point_max_speed
that a line survives; it keeps sums of squares of coordinates far from overflow)."""

BREAKING_STRAIN = 10.0
"""Default ``line.<name>.breaking_load`` in units of E A of the weakest segment: no line
survives 1000 % strain (steel breaks near 2 %, fibre ropes below 30 %), so only a runaway
integration passes it, while the very elastic line of the paper's §10.1 reaches E A
(strain 1) at its equilibrium."""

MAX_FREEBOARD = 100.0
"""m: a prescribed buoy stands for a vessel, whose centre and fairleads may lie above the
still water level: up to this high (the decks of the tallest semi-submersibles are some
40 m up; 100 m keeps a mistyped depth or position out)."""

SEABED_PENETRATION = 0.01
"""Share of the water depth that a lumped mass may sink into the seabed spring at rest.
The seabed is at z = 0 for the catenary start and the anchors; a mass resting delta below
it lengthens the suspended line by about delta, which changes the fairlead tension by about
delta / depth: at most 1 %."""

MAX_CURRENT = 12.0
"""m/s: above any current at sea (the fastest tidal current, Saltstraumen, reaches about
11 m/s; ocean currents such as the Gulf Stream 2.5 m/s)."""

BUOY_DENSITY_RANGE = (5.0, 20000.0)
"""kg/m^3: average density M_0 / V_0 of a buoy.  The lightest submerged floats, lift bags
of coated fabric, weigh ~10 kg per m^3 they hold (air-filled steel spheres and syntactic
foam 300-700); the densest ballast, tungsten, is 19 300."""

LINE_NAME = re.compile(r'[A-Za-z_][A-Za-z0-9_]*')
"""A line's name is a token of ROS topic names (lines/<line>/end_point): letters, digits
and underscores, not starting with a digit (the rule of rcl's topic-name validation;
also no '.', which separates parameter names, and no '/')."""

MAX_LINE_NAME = 64
"""Characters of a line name: a full topic name may have 247 (rmw: 255 - 8), and
/<namespace>/lines/<line>/fairlead_force then leaves 160 for the namespace."""


def line_names(name: str, names: Sequence[str]) -> list:
    """
    Return the line names ``names`` (parameter ``name``) checked against the topic rules.

    At most :data:`MAX_LINES`; each name is a ROS topic-name token (:data:`LINE_NAME`,
    at most :data:`MAX_LINE_NAME` characters), since the node's topics are
    ``lines/<line>/...`` and its parameters ``line.<line>.<key>``.
    """
    if len(names) > MAX_LINES:
        raise ConfigError(name, f'at most {MAX_LINES} lines (got {len(names)}): the static '
                                'solve couples every line through the buoy and would not '
                                'start in seconds')
    for line in names:
        if LINE_NAME.fullmatch(line) is None:
            raise ConfigError(name, f'line name {line!r} cannot be part of a ROS topic name '
                                    f'(lines/<line>/...): use letters, digits and '
                                    f'underscores, not starting with a digit')
        if len(line) > MAX_LINE_NAME:
            raise ConfigError(name, f'line name of {len(line)} characters is too long for '
                                    f'topic names (at most {MAX_LINE_NAME})')
    return list(names)


def check_vector(name: str, values, size: int = 3) -> np.ndarray:
    """Return parameter ``name`` as a finite float vector of ``size`` values."""
    array = np.asarray(values, dtype=float)
    if array.shape != (size,):
        raise ConfigError(name, f'must have {size} values (got shape {array.shape})')
    if not np.all(np.isfinite(array)):
        raise ConfigError(name, 'must be finite (got NaN or infinity)')
    return array


def check_end_point(name: str, point, depth: float) -> np.ndarray:
    """
    Return an end point (3,) m, world frame, checked to lie in the water column.

    0 <= z <= ``depth``: on the seabed (an anchor) up to the still water level (a towing
    point at the surface); |x|, |y| <= :data:`MAX_HORIZONTAL`.
    """
    point = check_vector(name, point)
    reach = float(np.max(np.abs(point[:2])))
    if reach > MAX_HORIZONTAL:
        raise ConfigError(name, f'{reach:.3g} m from the origin is beyond any mooring '
                                f'(|x|, |y| at most {MAX_HORIZONTAL:g} m)')
    if point[2] < 0.0:
        raise ConfigError(name, f'below the seabed (z = {point[2]:g} m)')
    if point[2] > depth:
        raise ConfigError(name, f'above the still water level (z = {point[2]:g} m, water '
                                f'depth {depth:g} m)')
    return point


def check_buoy_position(name: str, position, depth: float, prescribed: bool = False,
                        below: float = 0.0) -> np.ndarray:
    """
    Return the buoy's centre G (3,) m, world frame, checked: above the seabed, in the water.

    A free buoy: z > 0, and its lowest point, ``below`` (m) under G, below the still water
    level ``depth`` (above it, the buoy floats).  A ``prescribed`` buoy stands for a
    vessel: 0 < z <= ``depth`` + :data:`MAX_FREEBOARD`.
    """
    position = check_vector(name, position)
    if prescribed:
        if not 0.0 < position[2] <= depth + MAX_FREEBOARD:
            raise ConfigError(name, f'G of a prescribed buoy must be above the seabed (z = 0) '
                                    f'and at most {MAX_FREEBOARD:g} m above the still water '
                                    f'level (z = {depth:g} m), got z = {position[2]:g} m')
        return position
    if not position[2] > 0.0:
        raise ConfigError(name, f'G must be above the seabed (z = 0), got z = '
                                f'{position[2]:g} m')
    if not position[2] - below < depth:
        raise ConfigError(name, f'the buoy is out of the water: its lowest point, z = '
                                f'{position[2] - below:g} m, is above the still water level '
                                f'(z = {depth:g} m)')
    return position


def check_seabed(stiffness: float, depth: float, lines: Sequence[LineConfig],
                 weights: Sequence[np.ndarray]) -> None:
    """
    Refuse a seabed too soft for the heaviest lumped mass (parameter ``seabed.stiffness``).

    ``weights`` (n,) N per line: the net weights of the lumped masses.  A mass of net
    weight w rests w / k_E deep in the seabed spring (5.3); deeper than
    :data:`SEABED_PENETRATION` of the water depth, the line no longer lies where the seabed
    is.  ``stiffness`` 0 is no seabed, and is not checked.
    """
    if stiffness == 0.0:
        return
    limit = SEABED_PENETRATION * depth
    for line, weight in zip(lines, weights):
        heaviest = float(np.max(weight, initial=0.0))
        if heaviest / stiffness <= limit:
            continue
        node = int(np.argmax(weight)) + 1
        body = next((b for b in line.bodies if b.node == node), None)
        if body is None:
            what = f'the heaviest lumped mass of line {line.name} ({heaviest:.4g} N in water)'
            remedy = 'more masses a line'
        else:   # more masses a line do not make a clump weight lighter
            what = (f'body {body.name} of line {line.name} (line.{line.name}.body.{body.name}'
                    f'.mass = {body.mass:g} kg; {heaviest:.4g} N in water with its node)')
            remedy = 'a lighter body'
        raise ConfigError('seabed.stiffness', f'{stiffness:g} N/m lets {what} sink '
                                              f'{heaviest / stiffness:.3g} m into the seabed, '
                                              f'more than {SEABED_PENETRATION:g} of the '
                                              f'depth; give at least {heaviest / limit:.3g} '
                                              f'N/m (or {remedy})')


def check_current(name: str, current) -> np.ndarray:
    """Return a uniform current (3,) m/s, checked: finite, speed <= :data:`MAX_CURRENT`."""
    current = check_vector(name, current)
    speed = math.hypot(*current)
    if speed > MAX_CURRENT:
        raise ConfigError(name, f'speed {speed:.3g} m/s is above any current at sea (at most '
                                f'{MAX_CURRENT:g} m/s)')
    return current


def wave_table(name: str, values, depth: Optional[float] = None, gravity: float = 9.81,
               theory: str = 'airy') -> np.ndarray:
    """
    Return a flat list of wave components as a (k, 4) array, validated.

    Rows are [height H >= 0 m, period T s, direction rad, phase rad], T within
    :data:`WAVE_PERIOD_RANGE`; used for the parameter ``waves.components`` and the
    ``waves`` topic alike.  Given the water ``depth`` (m) and ``gravity`` (m/s^2), each
    height is also checked against the breaking limit of the depth,
    H <= min(0.142 L tanh(k h), 0.78 h) (Miche 1944; McCowan 1894), and with ``theory``
    ``'stokes2'`` a single component against the validity of Stokes's second order,
    H L^2 / h^3 <= :data:`URSELL_LIMIT`.  L = 2 pi / k from the linear dispersion
    relation (:func:`buoy_mooring_ros.model.waves.wave_number`).  Errors name the row,
    ``<name>[<row>]``.
    """
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(name, 'must be a list of numbers') from None
    if array.ndim != 1 or array.size % 4:
        raise ConfigError(name, f'must hold rows of 4 values [H, T, direction, phase] '
                                f'(got {array.size} values)')
    table = array.reshape(-1, 4)
    if not np.all(np.isfinite(table)):
        raise ConfigError(name, 'must be finite (got NaN or infinity)')
    low, high = WAVE_PERIOD_RANGE
    for row, (height, period, _, _) in enumerate(table):
        where = f'{name}[{row}]'
        if height < 0.0:
            raise ConfigError(where, f'height must be >= 0 (got {height:g} m)')
        if period <= 0.0:
            raise ConfigError(where, f'period must be > 0 (got {period:g} s)')
        if not low <= period <= high:
            raise ConfigError(where, f'period {period:g} s is outside {low:g}-{high:g} s, '
                                     f'the periods of sea waves that the model follows')
        if depth is not None and height > 0.0:
            _check_wave_height(where, height, period, depth, gravity,
                               theory == 'stokes2' and len(table) == 1)
    return table


def _check_wave_height(name: str, height: float, period: float, depth: float,
                       gravity: float, stokes: bool) -> None:
    """Raise ConfigError if H (m) of period T (s) breaks in ``depth`` (m), or is not Stokes."""
    try:
        k = wave_number(period, depth, gravity)
    except (ValueError, RuntimeError, ArithmeticError):   # brentq on extreme g or h
        raise ConfigError(name, f'no wave length for a {period:g} s wave in {depth:g} m of '
                                f'water under g = {gravity:g} m/s^2') from None
    length = 2.0 * math.pi / k
    limit = min(MICHE_STEEPNESS * length * math.tanh(k * depth), MCCOWAN_RATIO * depth)
    if height > limit:
        raise ConfigError(name, f'height {height:g} m is beyond the breaking limit '
                                f'{limit:.3g} m of a {period:g} s wave in {depth:g} m of '
                                f'water (L = {length:.3g} m; Miche: H <= 0.142 L tanh(k h), '
                                f'McCowan: H <= 0.78 h)')
    ursell = height * length**2 / depth**3
    if stokes and ursell > URSELL_LIMIT:
        raise ConfigError(name, f'a Stokes second-order wave of {height:g} m and {period:g} '
                                f's in {depth:g} m of water is outside Stokes theory: Ursell '
                                f'number H L^2 / h^3 = {ursell:.3g} > {URSELL_LIMIT:.3g} '
                                f'(use waves.theory: airy, or a lower or shorter wave)')


@dataclass(frozen=True)
class LoadLimits:
    """
    Largest external load on the buoy that the moorings hold (:func:`load_limits`).

    ``force`` (N): the sum over the lines of E A max_strain of their weakest segment,
    plus the buoy's net buoyancy |rho_f V_0 - M_0| g, plus its largest drag in the
    fastest current admitted, rho_f max_i(C_D^(i) A_B^(i)) U^2 / 2 with U =
    :data:`MAX_CURRENT` (the drag of eqs. (7.10)-(7.12), largest along the axis of the
    largest C_D A; with ``drag_model`` isotropic C_D^(1) A_B^(1) in every direction;
    without it a neutral buoy without lines could not be pushed at all).  ``torque``
    (N m): ``force`` times the longest lever, the largest of R_B and the attachment arms
    |p^alpha|.
    """

    force: float
    torque: float


def load_limits(water: WaterConfig, buoy: BuoyConfig, lines: Sequence[LineConfig]
                ) -> LoadLimits:
    """Return the :class:`LoadLimits` of a buoy on its lines."""
    held = sum(float(np.min(line.youngs_modulus * math.pi / 4.0 * line.diameter**2))
               * line.max_strain for line in lines)
    areas = buoy.drag_coefficient * buoy.drag_area
    largest = areas[0] if buoy.drag_model == 'isotropic' else np.max(areas)
    drag = 0.5 * water.density * float(largest) * MAX_CURRENT**2
    force = held + abs(water.density * buoy.volume - buoy.mass) * water.gravity + drag
    arm = max([buoy.radius] + [math.hypot(*line.attachment) for line in lines])
    return LoadLimits(force, force * arm)


def check_external_load(force, torque, limits: LoadLimits,
                        names: Sequence[str] = ('external.force', 'external.torque')
                        ) -> tuple:
    """
    Return (force (3,) N, torque (3,) N m), checked: finite and within ``limits``.

    ``names`` name the force and the torque in the messages.
    """
    force, torque = check_vector(names[0], force), check_vector(names[1], torque)
    for name, value, limit, unit, what in (
            (names[0], force, limits.force, 'N', 'what the lines hold at their max_strain '
                                                 'plus the net buoyancy and the drag in '
                                                 'the fastest current'),
            (names[1], torque, limits.torque, 'N m', 'the force limit times the longest '
                                                     'lever arm')):
        size = math.hypot(*value)
        if size > limit:
            raise ConfigError(name, f'magnitude {size:.3g} {unit} is above {limit:.3g} '
                                    f'{unit}, {what}')
    return force, torque
