"""
Configuration of the buoy and mooring-line system, from a flat parameter dictionary.

The node and the offline command read the same parameter files (the ROS 2 layout
``buoy_mooring: ros__parameters: ...``).  Nested YAML keys flatten to dotted names
(``water.depth``), which are also the ROS parameter names.  This module

* lists every parameter once, with its type, default, unit, range and meaning
  (:data:`GLOBAL_PARAMETERS` and :data:`LINE_PARAMETERS`; the node builds its parameter
  descriptors from them),
* validates a flat dictionary against that schema (:func:`from_params`), raising
  :class:`ConfigError` naming the parameter and the reason, with one validator per kind
  of input and physical limits that are named constants with their reasons
  (:func:`line_names`, :func:`check_buoy_position`, :func:`check_end_point`,
  :func:`wave_table`, :func:`check_current`, :func:`check_external_load`); run-time
  parameter updates go through the same :func:`from_params`,
* reads parameter files as ROS 2 does (:func:`load_parameter_file`; with ``ros_rules``
  refusing, in one line, what rcl's parser refuses),
* and builds the frozen dataclasses that the model is made from (:class:`SystemConfig`).

Units are SI.  The world frame N has its origin O on the seabed and z up; the still water
level is at ``z = water.depth``.  The buoy frame B is fixed to the buoy at its centre of
mass G along its principal axes.  Line properties are given per line as a scalar (all
segments) or as a list of ``masses + 1`` values, one per segment S_1..S_{n+1}, index 0 at
the buoy.

Where the paper (Raman-Nair & Baddour 2002) gives no value, the defaults below are
documented choices, never hidden constants.
"""

from dataclasses import dataclass
from dataclasses import field
import math
from pathlib import Path
import re
from typing import Any, Mapping, Optional, Sequence

import numpy as np

from buoy_mooring_ros.model import spectrum as spectra
from buoy_mooring_ros.model.events import EventThresholds
from buoy_mooring_ros.model.waves import wave_number

# Physical and practical limits of the inputs, each with its reason.  The parameter
# descriptions below quote them; the validators (one per kind of input, after the schema)
# apply them to the parameter file, to run-time parameter updates (both through
# from_params) and to whatever else calls them.

MAX_DEPTH = 11000.0
"""m: deepest water (the Challenger Deep is 10 935 m)."""

MAX_GRAVITY = 30.0
"""m/s^2: above the surface gravity of any planet (Jupiter 24.8; the Earth 9.78-9.83)."""

MAX_LINES = 16
"""Mooring spreads have 3 to 16 lines.  The static solve (initial_state: equilibrium,
~/settle) couples every line through the buoy and grows with their number: measured on
a 2-core machine, 16 lines of 10 masses 1.7 s, 32 lines 3.6 s, 50 lines 6.7 s, 100 lines
19 s; 16 lines of 100 masses 2.9 s."""

MAX_MASSES = 100
"""Lumped masses per line.  Measured on the shipped and bench cases (2-core machine):
static solve 0.1-2 s and first steps < 0.4 s at 100 per line on every case; at 200 per
line the static solve's Newton iteration stops at round-off on §10.3 (its 1e-12 test)
and the fallback solver takes 9 s, at 333 per line on default.yaml over a minute, at
5000 per line longer still; 100000 (the former maximum) never started."""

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

SPECTRUM_PEAK_PERIOD_RANGE = (4.0, 150.0)
"""s: peak periods of a spectral sea.  Its components span 0.5-4 omega_p (model/spectrum.py)
and must have periods within :data:`WAVE_PERIOD_RANGE`: the shortest, Tp / 4, at least
1 s, the longest, 2 Tp, at most 300 s."""

SPECTRUM_COMPONENTS = (20, 1000)
"""Linear components of a spectral sea.  Below 20 the bins of the band 0.5-4 omega_p are
wider (0.175 omega_p) than the JONSWAP peak (sigma = 0.07 omega_p), which then is not
resolved; above 1000 the right-hand side costs as much as 1000 explicit components."""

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


class ConfigError(ValueError):
    """
    A parameter is missing, malformed or out of range.

    ``str(error)`` is the one-line message ``"<parameter>: <reason>"`` that the node and
    the offline command print.
    """

    def __init__(self, parameter: str, reason: str) -> None:
        super().__init__(f'{parameter}: {reason}')
        self.parameter = parameter
        self.reason = reason


@dataclass(frozen=True)
class ParameterSpec:
    """
    Schema entry of one parameter.

    ``kind`` is one of ``double``, ``int``, ``bool``, ``string``, ``string[]``,
    ``vector`` (a list of ``size`` doubles), ``double[]`` (any length, used for flat
    tables such as wave components) and ``segment`` (a double, or a list of one double
    per segment).  ``default`` is ``None`` for a required parameter.
    """

    name: str
    kind: str
    default: Any
    unit: str
    description: str
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    exclusive_minimum: bool = False
    choices: tuple = ()
    size: int = 0
    runtime: bool = False


def _spec(name, kind, default, unit, description, **kw) -> ParameterSpec:
    return ParameterSpec(name, kind, default, unit, description, **kw)


GLOBAL_PARAMETERS: tuple = (
    _spec('initial_state', 'string', 'as_given', '',
          'start state: as_given (lines straight and unstretched from the given buoy pose, '
          'the start of the paper) or equilibrium (static solve under the loads, no waves)',
          choices=('as_given', 'equilibrium')),
    _spec('real_time_factor', 'double', 1.0, '',
          'simulated seconds per wall-clock second; 0 runs as fast as possible',
          minimum=0.0, runtime=True),
    _spec('publish_rate', 'double', 50.0, 'Hz', 'rate of the publish tick',
          minimum=0.0, maximum=1000.0, exclusive_minimum=True),
    _spec('publish_clock', 'bool', False, '',
          'publish /clock with the simulated time (stamps then start at 0)'),
    _spec('world_frame', 'string', 'world', '', 'frame id of the world frame N'),
    _spec('buoy_frame', 'string', 'buoy', '', 'frame id of the buoy frame B'),
    _spec('orientation_coordinates', 'string', 'quaternion', '',
          'buoy orientation coordinates integrated: quaternion (Euler parameters, no '
          'singularity) or angles (the space-three 1-2-3 angles, eq. (3.1), '
          'singular at theta2 = +-90 deg)', choices=('quaternion', 'angles')),
    _spec('water.density', 'double', 1025.0, 'kg/m^3', 'sea water density rho_f',
          minimum=0.0, exclusive_minimum=True),
    _spec('water.depth', 'double', None, 'm',
          'water depth; still water level at z = depth (at most 11 000 m: the deepest sea, '
          'the Challenger Deep, is 10 935 m)',
          minimum=0.0, maximum=MAX_DEPTH, exclusive_minimum=True),
    _spec('water.gravity', 'double', 9.81, 'm/s^2',
          "gravitational acceleration g (at most 30 m/s^2, above any planet's: Jupiter 24.8)",
          minimum=0.0, maximum=MAX_GRAVITY, exclusive_minimum=True),
    _spec('seabed.stiffness', 'double', 1.0e4, 'N/m',
          'seabed stiffness k_E of eq. (5.3) per lumped mass (paper: not given)',
          minimum=0.0),
    _spec('buoy.radius', 'double', None, 'm',
          'typical radial dimension R_B (eq. (7.8)); sphere radius for the defaults below; '
          'at most water.depth / 2, so that the buoy fits in the water column',
          minimum=0.0, exclusive_minimum=True),
    _spec('buoy.mass', 'double', None, 'kg',
          'buoy mass M_0; its average density M_0 / V_0 must lie within 5-20 000 kg/m^3 (the '
          'lightest submerged floats, fabric lift bags, have ~10; tungsten ballast 19 300)',
          minimum=0.0, exclusive_minimum=True),
    _spec('buoy.volume', 'double', -1.0, 'm^3',
          'displaced volume V_0; -1 means a sphere of buoy.radius', minimum=-1.0),
    _spec('buoy.inertia', 'vector', [-1.0, -1.0, -1.0], 'kg m^2',
          'principal moments of inertia I_1, I_2, I_3 about b_1, b_2, b_3; -1 means a '
          'solid sphere (2/5 M_0 R_B^2)', size=3),
    _spec('buoy.added_mass', 'vector', [-1.0, -1.0, -1.0], 'kg',
          'added masses A_11, A_22, A_33 along b_1, b_2, b_3 (eq. (8.12)); -1 means a '
          'sphere (half the displaced mass of water)', size=3),
    _spec('buoy.drag_coefficient', 'vector', [0.5, 0.5, 0.5], '',
          'translational drag coefficients C_D^(i) along b_i (eq. (7.11))', size=3),
    _spec('buoy.drag_area', 'vector', [-1.0, -1.0, -1.0], 'm^2',
          'projected areas A_B^(i) normal to b_i (eq. (7.11)); -1 means pi R_B^2', size=3),
    _spec('buoy.surface_area', 'double', -1.0, 'm^2',
          'surface area A_B of eq. (7.8); -1 means 4 pi R_B^2', minimum=-1.0),
    _spec('buoy.rotational_drag_coefficient', 'double', 0.0, '',
          'rotational damping coefficient C_omega of eq. (7.8) (paper: not given)',
          minimum=0.0),
    _spec('buoy.drag_model', 'string', 'axes', '',
          'translational drag: axes (eq. (7.11) of the paper, axis by axis in B) or '
          'isotropic (|V_R| V_R with C_D^(1) and A_B^(1))', choices=('axes', 'isotropic')),
    _spec('buoy.position', 'vector', None, 'm',
          'initial position of G in the world frame, in the water column: 0 < z < '
          'water.depth (above the seabed, below the still water level)', size=3),
    _spec('buoy.orientation', 'vector', [0.0, 0.0, 0.0, 1.0], '',
          'initial orientation of B in the world frame, quaternion [x, y, z, w]', size=4),
    _spec('lines', 'string[]', None, '', 'names of the mooring lines, at most 16 (the '
          'static solve couples them all: 1.7 s for 16, 3.6 s for 32); each is part of the '
          'topic names lines/<line>/..., so letters, digits and underscores, not starting '
          'with a digit, at most 64 characters'),
    _spec('waves.theory', 'string', 'stokes2', '',
          'stokes2: one component is a Stokes second-order wave, several are superposed '
          'linear components; airy: all components linear', choices=('stokes2', 'airy'),
          runtime=True),
    _spec('waves.components', 'double[]', [], 'm, s, rad, rad',
          'rows of [height H (crest to trough), period T, direction (propagation, from +x '
          'toward +y), phase], flattened.  T within 1-300 s: from short wind sea (20 steps a '
          "period at the node's coarsest step floor, 0.05 s) to infragravity waves.  H at "
          'most the breaking limit of the depth: H <= 0.142 L tanh(k h) (Miche 1944: L / 7 '
          'in deep water) and H <= 0.78 h (McCowan 1894, shallow water), L and k from the '
          'linear dispersion relation.  A single stokes2 wave also within Stokes theory: '
          'Ursell number H L^2 / h^3 <= 8 pi^2 / 3 ~ 26', runtime=True),
    _spec('waves.ramp_time', 'double', 10.0, 's',
          'time over which a new sea state is blended in at run time', minimum=0.0,
          runtime=True),
    _spec('waves.spectrum.type', 'string', 'none', '',
          'sea state as a spectrum, added to waves.components: none, jonswap or '
          'pierson_moskowitz (DNV-RP-C205 3.5.5), discretised into waves.spectrum.components '
          'linear components (docs/model.md, "Spectral sea")', choices=spectra.TYPES,
          runtime=True),
    _spec('waves.spectrum.hs', 'double', 0.0, 'm',
          'significant wave height Hs = 4 sqrt(m0); at most the breaking limit of a wave of '
          'period Tp in the depth (as for waves.components)', minimum=0.0, runtime=True),
    _spec('waves.spectrum.tp', 'double', 10.0, 's',
          'peak period Tp, 4-150 s: the components span 0.5-4 times the peak frequency, '
          'whose periods must lie within 1-300 s (as those of waves.components)',
          minimum=SPECTRUM_PEAK_PERIOD_RANGE[0], maximum=SPECTRUM_PEAK_PERIOD_RANGE[1],
          runtime=True),
    _spec('waves.spectrum.gamma', 'double', 3.3, '',
          'JONSWAP peak enhancement factor, 1-20 (1: Pierson-Moskowitz; 3.3 the mean of '
          'the JONSWAP data; DNV-RP-C205 quotes 1-7)', minimum=1.0, maximum=20.0,
          runtime=True),
    _spec('waves.spectrum.direction', 'double', 0.0, 'rad',
          'mean direction of propagation, from +x toward +y', runtime=True),
    _spec('waves.spectrum.spreading', 'double', 0.0, '',
          'exponent s of the cos-2s directional spreading cos^(2s)((beta - beta_0) / 2); '
          '0: long-crested (all components along the mean direction)', minimum=0.0,
          runtime=True),
    _spec('waves.spectrum.components', 'int', 100, '',
          'number of linear components, 20-1000: fewer leave bins wider than the JONSWAP '
          'peak (0.175 omega_p against its width 0.07 omega_p); each costs as much as an '
          'explicit component in every right-hand side', minimum=SPECTRUM_COMPONENTS[0],
          maximum=SPECTRUM_COMPONENTS[1], runtime=True),
    _spec('waves.spectrum.seed', 'int', 0, '',
          "seed of numpy's PCG64 generator for the components' frequencies, phases and "
          'directions: same seed, same sea', minimum=0.0, runtime=True),
    _spec('events.slack_tension', 'double', 0.0, 'N',
          'a segment is slack at or below this tension (events, docs/interface.md); 0: the '
          'segments are tension-only springs, exactly 0 N while slack (eq. (6.1))',
          minimum=0.0, runtime=True),
    _spec('events.snap_tension', 'double', 0.0, 'N',
          'least peak tension after a slack episode reported as a snap; 0: every '
          're-tautening is reported with its peak', minimum=0.0, runtime=True),
    _spec('events.snap_window', 'double', 0.5, 's',
          'how long after a slack end the snap peak is looked for (or until slack again), '
          '0-1 s: at most the shortest wave period the model follows (1 s), so that the '
          "next wave's load is not taken for the snap", minimum=0.0,
          maximum=WAVE_PERIOD_RANGE[0], runtime=True),
    _spec('current', 'vector', [0.0, 0.0, 0.0], 'm/s',
          'uniform current velocity, world frame; speed at most 12 m/s (the fastest tidal '
          'current, Saltstraumen, reaches about 11 m/s)', size=3, runtime=True),
    _spec('external.force', 'vector', [0.0, 0.0, 0.0], 'N',
          'external force F^0 on the buoy through G (eq. (8.42)); |F^0| at most what the '
          'moorings can hold: the sum over the lines of E A max_strain (weakest segment) '
          'plus the net buoyancy |rho_f V_0 - M_0| g; a larger steady force would stretch '
          'the lines beyond max_strain', size=3, runtime=True),
    _spec('external.torque', 'vector', [0.0, 0.0, 0.0], 'N m',
          'external torque T^0 on the buoy (eq. (8.43)); |T^0| at most the force limit of '
          'external.force times the largest of R_B and the attachment arms |p^alpha|',
          size=3, runtime=True),
    _spec('external.frame', 'string', 'world', '',
          'frame of external.force and external.torque', choices=('world', 'buoy'),
          runtime=True),
    _spec('integrator.method', 'string', 'auto', '',
          'time integrator: auto (ROS34PW2), ROS34PW2 or ROS2 (linearly implicit '
          'Rosenbrock-W, orders 3 and 2, compiled) or a scipy.integrate solver name',
          choices=('auto', 'ROS2', 'ROS34PW2', 'RK45', 'RK23', 'DOP853', 'Radau', 'BDF',
                   'LSODA')),
    _spec('integrator.rtol', 'double', 5.0e-5, '', 'relative tolerance',
          minimum=0.0, exclusive_minimum=True),
    _spec('integrator.atol', 'double', 5.0e-5, '', 'absolute tolerance (m, m/s, rad)',
          minimum=0.0, exclusive_minimum=True),
    _spec('integrator.max_step', 'double', 0.0, 's',
          'largest integrator step; 0 means unlimited', minimum=0.0),
    _spec('integrator.min_step', 'double', 0.0, 's',
          'bounded cost (ROS2, ROS34PW2): no step is shorter, and a step at this floor is '
          'accepted whatever its error estimate; 0 means none (the node then sets the floor '
          'from integrator.realtime_budget while it paces against the wall clock)',
          minimum=0.0),
    _spec('integrator.realtime_budget', 'double', 0.5, '',
          'share of the wall-clock time that the integrator may take while the node paces '
          'against the wall clock (real_time_factor > 0): the step floor is set from the '
          'measured cost of a step so that this share is kept',
          minimum=0.0, maximum=1.0, exclusive_minimum=True),
)

LINE_PARAMETERS: tuple = (
    _spec('attachment', 'vector', [0.0, 0.0, 0.0], 'm',
          'attachment point P_0 relative to G, buoy frame (p^alpha of eq. (2.6))', size=3),
    _spec('end_point', 'vector', None, 'm',
          'initial position of the end point P_{n+1} (anchor or towing point), world frame, '
          'in the water column: 0 <= z <= water.depth (on the seabed up to the still water '
          'level)', size=3),
    _spec('length', 'double', None, 'm', 'total unstretched length of the line',
          minimum=0.0, exclusive_minimum=True),
    _spec('masses', 'int', 10, '',
          'number n of lumped masses (n + 1 segments); at most 100, so that the node and '
          'the offline command start in seconds (static solve 0.1-2 s at 100 on the shipped '
          'cases; at 200 it takes 9 s on §10.3, at 333 over a minute on default.yaml)',
          minimum=1, maximum=MAX_MASSES),
    _spec('diameter', 'segment', None, 'm', 'segment diameter d',
          minimum=0.0, exclusive_minimum=True),
    _spec('youngs_modulus', 'segment', None, 'Pa', 'modulus of elasticity E',
          minimum=0.0, exclusive_minimum=True),
    _spec('mass_per_length', 'segment', None, 'kg/m', 'line mass per unit length, in air',
          minimum=0.0, exclusive_minimum=True),
    _spec('damping', 'segment', 0.0, 'N s/m',
          'structural damping coefficient C^S of each segment (eq. (7.5); paper: not given)',
          minimum=0.0),
    _spec('drag_normal', 'segment', 1.2, '',
          'normal drag coefficient C_DN (eq. (7.16); paper: not given)', minimum=0.0),
    _spec('drag_tangential', 'segment', 0.01, '',
          'tangential drag coefficient C_DT on the area pi d l (eq. (7.16); paper: not '
          'given)', minimum=0.0),
    _spec('added_mass_normal', 'segment', 1.0, '',
          'normal added-mass coefficient (1 for a cylinder, eq. (8.14))', minimum=0.0),
    _spec('added_mass_tangential', 'segment', 0.0, '',
          'tangential added-mass coefficient (0 in eq. (8.14))', minimum=0.0),
    _spec('lumping', 'string', 'half', '',
          'where segment mass and loads go: half (each segment half on each end, the outer '
          'halves of the end segments on the buoy and the end point) or paper (segments 1 and '
          'n+1 wholly on P_1 and P_n, eqs. (7.17), (8.19)-(8.23))',
          choices=('half', 'paper')),
    _spec('end_point_max_speed', 'double', 2.0, 'm/s',
          'speed bound of the end point when it is driven by samples on the '
          'lines/<line>/end_point topic (towing point)',
          minimum=0.0, exclusive_minimum=True),
    _spec('max_strain', 'double', 1.0, '',
          'largest strain with which the line may reach its end point at start-up',
          minimum=0.0, exclusive_minimum=True),
)

_FLOAT = re.compile(r"""^[-+]?(?:[0-9][0-9_]*\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[0-9][0-9_]*[eE][-+]?[0-9]+
    |\.(?:inf|Inf|INF)|[-+]\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X)

IGNORED_PREFIXES = ('qos_overrides.', 'use_sim_time', 'start_type_description_service')


@dataclass(frozen=True)
class WaterConfig:
    """Fluid and gravity: density (kg/m^3), depth (m), gravity (m/s^2)."""

    density: float
    depth: float
    gravity: float


@dataclass(frozen=True)
class BuoyConfig:
    """
    Rigid buoy B (eqs. (4.1)-(4.4), (5.1), (7.8)-(7.12), (8.2)-(8.12)).

    Vectors are in the buoy frame unless said otherwise.
    """

    mass: float                      # M_0, kg
    volume: float                    # V_0, m^3
    radius: float                    # R_B, m
    inertia: np.ndarray              # (3,) I_1..I_3, kg m^2
    added_mass: np.ndarray           # (3,) A_11..A_33, kg
    drag_coefficient: np.ndarray     # (3,) C_D^(i)
    drag_area: np.ndarray            # (3,) A_B^(i), m^2
    surface_area: float              # A_B, m^2
    rotational_drag_coefficient: float  # C_omega
    drag_model: str                  # 'axes' | 'isotropic'
    position: np.ndarray             # (3,) initial G, world frame, m
    orientation: np.ndarray          # (4,) initial quaternion [x, y, z, w], world frame


@dataclass(frozen=True)
class LineConfig:
    """One mooring line: n lumped masses, n + 1 segments; arrays have shape (n + 1,)."""

    name: str
    attachment: np.ndarray           # (3,) p^alpha, buoy frame, m
    end_point: np.ndarray            # (3,) initial P_{n+1}, world frame, m
    masses: int                      # n
    segment_length: np.ndarray       # l_k, m
    diameter: np.ndarray             # d_k, m
    youngs_modulus: np.ndarray       # E_k, Pa
    mass_per_length: np.ndarray      # kg/m, in air
    damping: np.ndarray              # C^S_k, N s/m
    drag_normal: np.ndarray          # C_DN
    drag_tangential: np.ndarray      # C_DT
    added_mass_normal: np.ndarray
    added_mass_tangential: np.ndarray
    lumping: str                     # 'half' | 'paper'
    end_point_max_speed: float       # m/s, for a sampled towing point
    max_strain: float


@dataclass(frozen=True)
class WavesConfig:
    """
    Sea state: ``components`` has shape (k, 4), rows of [H m, T s, direction rad, phase rad].

    ``spectral`` holds the linear components of ``spectrum`` (same layout, added to
    ``components``); :attr:`sea_components` is the whole table.
    """

    theory: str
    components: np.ndarray
    ramp_time: float
    spectrum: spectra.Spectrum = spectra.Spectrum()
    spectral: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))

    @property
    def sea_components(self) -> np.ndarray:
        """Return the explicit components followed by the spectral ones, (k + N, 4)."""
        return np.concatenate([np.reshape(self.components, (-1, 4)), self.spectral])


@dataclass(frozen=True)
class ExternalLoadConfig:
    """External force (N) and torque (N m) on the buoy at G, in ``frame``."""

    force: np.ndarray
    torque: np.ndarray
    frame: str


@dataclass(frozen=True)
class IntegratorConfig:
    """Time integration settings (scipy.integrate solver name and tolerances)."""

    method: str
    rtol: float
    atol: float
    max_step: float
    min_step: float          # s, bounded-cost floor; 0: none
    realtime_budget: float   # share of wall time for integration while paced


@dataclass(frozen=True)
class RuntimeConfig:
    """Settings of the node's loop; the offline command reads but does not need them."""

    real_time_factor: float
    publish_rate: float
    publish_clock: bool
    world_frame: str
    buoy_frame: str


@dataclass(frozen=True)
class SystemConfig:
    """The whole system: what :class:`buoy_mooring_ros.model.MooringModel` is made from."""

    water: WaterConfig
    seabed_stiffness: float
    buoy: BuoyConfig
    lines: tuple
    waves: WavesConfig
    current: np.ndarray
    external: ExternalLoadConfig
    integrator: IntegratorConfig
    runtime: RuntimeConfig
    initial_state: str = 'as_given'
    orientation_coordinates: str = 'quaternion'
    params: dict = field(default_factory=dict, compare=False, repr=False)
    events: EventThresholds = EventThresholds()


def catenary_properties(line: LineConfig, water: WaterConfig) -> tuple:
    """
    Return (L0 m, EA N, w N/m) of a line for Irvine's catenary, segments averaged.

    w is the submerged weight per length, (mass_per_length - rho_f pi d^2 / 4) g.
    """
    area = math.pi / 4.0 * line.diameter**2
    return (float(line.segment_length.sum()), float(np.mean(line.youngs_modulus * area)),
            float(np.mean(line.mass_per_length - water.density * area) * water.gravity))


def line_parameter_name(line: str, key: str) -> str:
    """Return the flat parameter name of property ``key`` of line ``line``."""
    return f'line.{line}.{key}'


def flatten(tree: Mapping[str, Any], prefix: str = '') -> dict:
    """Flatten nested mappings to dotted keys (``{'a': {'b': 1}}`` -> ``{'a.b': 1}``)."""
    flat = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            flat.update(flatten(value, name + '.'))
        else:
            flat[name] = value
    return flat


def yaml_loader():
    """
    Return a PyYAML safe loader class that reads numbers as the ROS 2 parser does.

    YAML 1.1 reads ``1.0e4`` and ``1e4`` (no sign in the exponent) as strings; the ROS 2
    parameter parser reads them as doubles, and so does this loader.
    """
    import yaml

    class Loader(yaml.SafeLoader):
        """Safe loader that reads ``1.0e4`` as a float."""

    Loader.add_implicit_resolver('tag:yaml.org,2002:float', _FLOAT, list('-+0123456789.'))
    return Loader


def read_yaml_value(text: str) -> Any:
    """Return ``text`` read as a YAML value (``--set key=value``), numbers as ROS 2 reads them."""
    import yaml

    return yaml.load(text, Loader=yaml_loader())


class MissingSectionError(ConfigError):
    """
    A parameter file holds no parameters for the node (empty, or other nodes' only).

    Harmless for one of several files (rcl reads each for every node); an error when
    no file has the node's section (:func:`load_parameter_files`).
    """


NO_VALUE = 'has no value (give one, or leave the key out for the default)'
"""Reason of a key without a value (YAML ``key:``); rcl refuses it too ("No value")."""


def _one_line(error: Exception) -> str:
    return ' '.join(str(error).split())


def load_parameter_file(path, node_name: str = 'buoy_mooring',
                        ros_rules: bool = False) -> dict:
    """
    Read a ROS 2 parameter file and return its parameters as a flat dict.

    The file has the standard layout ``<node>: ros__parameters: {...}``; the node key may
    also be ``/**`` or carry a namespace (``/ns/buoy_mooring``), and several matching
    sections are merged in file order, later values winning, as rcl does.  Raises
    :class:`ConfigError` naming the file when it cannot be read, is not YAML or has a
    section for the node without parameters under it; :class:`MissingSectionError` when
    it has no section for the node (empty file, misspelt node name); ConfigError naming
    the parameter for a key without a value.

    ``ros_rules``: also refuse what rcl's parameter-file parser refuses although it is
    YAML (:func:`check_ros_rules`, anchors and aliases), with one line naming the
    parameter; rcl would refuse such a file with two lines of its own.
    """
    import yaml

    path = Path(path)
    try:
        text = path.read_text()
        document = yaml.load(text, Loader=yaml_loader())
    except OSError as error:
        raise ConfigError(str(path), f'cannot read parameter file ({error.strerror})')
    except UnicodeDecodeError:
        raise ConfigError(str(path), 'not a parameter file (not UTF-8 text)') from None
    except yaml.YAMLError as error:
        raise ConfigError(str(path), f'not a valid YAML file ({_one_line(error)})') from None
    except RecursionError:
        raise ConfigError(str(path), 'not a parameter file (nested too deeply)') from None
    expected = f'expected "{node_name}: ros__parameters: {{...}}"'
    if document is None:
        raise MissingSectionError(str(path), f'empty file ({expected})')
    if not isinstance(document, Mapping):
        raise MissingSectionError(str(path), f'not a ROS 2 parameter file (no mapping at top '
                                             f'level; {expected})')
    sections = [key for key in document if str(key).split('/')[-1] in (node_name, '**')]
    merged = {}
    for key in sections:
        section = document[key]
        params = section.get('ros__parameters') if isinstance(section, Mapping) else None
        if not isinstance(params, Mapping):
            raise ConfigError(str(path), f'section "{key}" holds no parameters ({expected})')
        merged.update(flatten(params))     # in file order, as rcl merges them
    if ros_rules:
        _check_no_aliases(path, text)
        check_ros_rules(document)
    if not sections:
        found = ', '.join(str(key) for key in list(document)[:5])
        raise MissingSectionError(str(path), f'no "{node_name}: ros__parameters:" section '
                                             f'(sections: {found})')
    for name, value in merged.items():
        if value is None:
            raise ConfigError(name, NO_VALUE)
    return merged


def load_parameter_files(paths: Sequence, node_name: str = 'buoy_mooring',
                         ros_rules: bool = True) -> dict:
    """
    Return the node's parameters from several files, merged in order as rcl merges them.

    Files for other nodes only are skipped (a launch may pass one file to many nodes),
    but when no file has a section for ``node_name``, the first file's reason is raised
    (:class:`MissingSectionError`: empty file, misspelt node name), as the offline
    command reports it for its one file.  Other errors are raised as they are.  No
    ``paths``: an empty dict.
    """
    merged, found, missing = {}, False, None
    for path in paths:
        try:
            merged.update(load_parameter_file(path, node_name, ros_rules))
            found = True
        except MissingSectionError as error:
            missing = missing or error
    if missing is not None and not found:
        raise missing
    return merged


def _check_no_aliases(path: Path, text: str) -> None:
    """Raise ConfigError for YAML anchors or aliases (rcl: "Will not support aliasing")."""
    import yaml

    for event in yaml.parse(text, Loader=yaml_loader()):
        if isinstance(event, yaml.AliasEvent) or getattr(event, 'anchor', None):
            raise ConfigError(str(path), f'YAML anchors and aliases (& and *) are not read in '
                                         f'ROS 2 parameter files (line '
                                         f'{event.start_mark.line + 1})')


def check_ros_rules(tree: Mapping, where: str = '', parameters: bool = False) -> None:
    """
    Raise ConfigError for what rcl's parameter-file parser refuses in a YAML mapping.

    Those are (rcl_yaml_param_parser, Jazzy): a value above ``ros__parameters`` (a node
    key without parameters under it), a key without a value, a list of lists or of
    mappings, and a list mixing types (``[0.0, 0.0, 16]`` mixes double and integer).
    The message names the key: the dotted parameter name below ``ros__parameters``, the
    node's key above it.  ``where`` and ``parameters`` are for the recursion.
    """
    for key, value in tree.items():
        name = f'{where}.{key}' if where else str(key)
        if isinstance(value, Mapping):
            if not parameters and key == 'ros__parameters':
                check_ros_rules(value, '', True)
            else:
                check_ros_rules(value, name, parameters)
        elif not parameters:
            raise ConfigError(name, 'a value above "ros__parameters:" (ROS 2 parameter files '
                                    'have "<node>: ros__parameters: {...}")')
        elif value is None:
            raise ConfigError(name, NO_VALUE)
        elif isinstance(value, list):
            kinds = sorted({_ros_type(item) for item in value})
            if 'list' in kinds or 'mapping' in kinds:
                raise ConfigError(name, 'a list of lists or mappings (ROS 2 parameters are '
                                        'flat lists of one type)')
            if kinds == ['double', 'integer']:
                raise ConfigError(name, f'a list mixing integers and doubles ({value}): ROS 2 '
                                        f'refuses it; write every number with a decimal '
                                        f'point (16.0, not 16)')
            if len(kinds) > 1:
                raise ConfigError(name, f'a list mixing {" and ".join(kinds)} values: ROS 2 '
                                        f'parameters are lists of one type')


def _ros_type(value) -> str:
    """Return the ROS parameter type of one YAML value as rcl sees it (lists: 'list')."""
    for kind, types in (('bool', bool), ('integer', int), ('double', float), ('string', str),
                        ('list', list), ('mapping', Mapping)):
        if isinstance(value, types):
            return kind
    return type(value).__name__


def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, bool)


def _check_range(spec: ParameterSpec, name: str, values: np.ndarray) -> None:
    if not np.all(np.isfinite(values)):
        raise ConfigError(name, 'must be finite (got NaN or infinity)')
    if spec.minimum is not None:
        low = values <= spec.minimum if spec.exclusive_minimum else values < spec.minimum
        if np.any(low):
            relation = '>' if spec.exclusive_minimum else '>='
            raise ConfigError(name, f'must be {relation} {spec.minimum:g} '
                                    f'(got {_show(values)})')
    if spec.maximum is not None and np.any(values > spec.maximum):
        raise ConfigError(name, f'must be <= {spec.maximum:g} (got {_show(values)})')


def _show(values: np.ndarray) -> str:
    flat = np.ravel(values)
    return f'{flat[0]:g}' if flat.size == 1 else '[' + ', '.join(f'{v:g}' for v in flat) + ']'


def check_value(spec: ParameterSpec, name: str, value: Any, segments: int = 0) -> Any:
    """
    Validate one value against its spec and return it converted.

    Returns a float, int, bool, str, list of str, or an ndarray (vectors, tables and
    per-segment values, the latter of shape ``(segments,)``).  Raises
    :class:`ConfigError` naming ``name`` and the reason.
    """
    kind = spec.kind
    if kind == 'string':
        if not isinstance(value, str):
            raise ConfigError(name, f'must be a string (got {value!r})')
        if spec.choices and value not in spec.choices:
            raise ConfigError(name, f'unknown value "{value}" (expected one of: '
                                    f'{", ".join(spec.choices)})')
        return value
    if kind == 'bool':
        if not isinstance(value, bool):
            raise ConfigError(name, f'must be true or false (got {value!r})')
        return value
    if kind == 'string[]':
        if (not isinstance(value, (list, tuple)) or not value
                or not all(isinstance(v, str) and v for v in value)):
            raise ConfigError(name, 'must be a non-empty list of names')
        if len(set(value)) != len(value):
            raise ConfigError(name, 'names must be unique')
        return list(value)
    if kind == 'int':
        if not isinstance(value, (int, np.integer)) or isinstance(value, bool):
            raise ConfigError(name, f'must be an integer (got {value!r})')
        _check_range(spec, name, np.array([float(value)]))
        return int(value)
    if kind == 'double':
        if not _is_number(value):
            raise ConfigError(name, f'must be a number (got {value!r})')
        _check_range(spec, name, np.array([float(value)]))
        return float(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        if not all(_is_number(v) for v in value):
            raise ConfigError(name, 'must be a list of numbers')
        array = np.array(value, dtype=float)
    elif _is_number(value) and kind == 'segment':
        array = np.full(segments, float(value))
    else:
        raise ConfigError(name, f'must be a list of numbers (got {value!r})')
    if kind == 'vector' and array.shape != (spec.size,):
        raise ConfigError(name, f'must have {spec.size} values (got {array.size})')
    if kind == 'segment' and array.shape != (segments,):
        raise ConfigError(name, f'must be one number or {segments} values, one per segment '
                                f'(got {array.size})')
    _check_range(spec, name, array)
    return array


_GLOBAL = {spec.name: spec for spec in GLOBAL_PARAMETERS}
_LINE = {spec.name: spec for spec in LINE_PARAMETERS}


def _get(params: Mapping[str, Any], spec: ParameterSpec, name: str, segments: int = 0):
    value = params.get(name, spec.default)
    if value is None:
        raise ConfigError(name, 'required parameter is missing')
    return check_value(spec, name, value, segments)


def _check_names(params: Mapping[str, Any], lines: Sequence[str]) -> None:
    for name in params:
        if name in _GLOBAL or name.startswith(IGNORED_PREFIXES):
            continue
        parts = name.split('.')
        if parts[0] == 'line' and len(parts) == 3:
            if parts[1] not in lines:
                raise ConfigError(name, f'unknown line "{parts[1]}" (lines: '
                                        f'{", ".join(lines)})')
            if parts[2] in _LINE:
                continue
        raise ConfigError(name, 'unknown parameter')


# ---------------------------------------------------------------- validators
# One per kind of input.  from_params applies them to a parameter file and to run-time
# parameter updates; they take plain values, so that the other front ends of an input
# kind (the node's topics) can call the same ones.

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


def _vector(name: str, values, size: int = 3) -> np.ndarray:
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
    point at the surface).
    """
    point = _vector(name, point)
    if point[2] < 0.0:
        raise ConfigError(name, f'below the seabed (z = {point[2]:g} m)')
    if point[2] > depth:
        raise ConfigError(name, f'above the still water level (z = {point[2]:g} m, water '
                                f'depth {depth:g} m)')
    return point


def check_buoy_position(name: str, position, depth: float) -> np.ndarray:
    """Return the buoy's centre G (3,) m, world frame, checked: 0 < z < ``depth``."""
    position = _vector(name, position)
    if not 0.0 < position[2] < depth:
        raise ConfigError(name, f'G must be between the seabed (z = 0) and the still water '
                                f'level (z = {depth:g} m), got z = {position[2]:g} m')
    return position


def check_current(name: str, current) -> np.ndarray:
    """Return a uniform current (3,) m/s, checked: finite, speed <= :data:`MAX_CURRENT`."""
    current = _vector(name, current)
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
    plus the buoy's net buoyancy |rho_f V_0 - M_0| g.  ``torque`` (N m): ``force`` times
    the longest lever, the largest of R_B and the attachment arms |p^alpha|.
    """

    force: float
    torque: float


def load_limits(water: WaterConfig, buoy: BuoyConfig, lines: Sequence[LineConfig]
                ) -> LoadLimits:
    """Return the :class:`LoadLimits` of a buoy on its lines."""
    held = sum(float(np.min(line.youngs_modulus * math.pi / 4.0 * line.diameter**2))
               * line.max_strain for line in lines)
    force = held + abs(water.density * buoy.volume - buoy.mass) * water.gravity
    arm = max([buoy.radius] + [math.hypot(*line.attachment) for line in lines])
    return LoadLimits(force, force * arm)


def check_external_load(force, torque, limits: LoadLimits,
                        names: Sequence[str] = ('external.force', 'external.torque')
                        ) -> tuple:
    """
    Return (force (3,) N, torque (3,) N m), checked: finite and within ``limits``.

    ``names`` name the force and the torque in the messages.
    """
    force, torque = _vector(names[0], force), _vector(names[1], torque)
    for name, value, limit, unit, what in (
            (names[0], force, limits.force, 'N', 'what the lines hold at their max_strain '
                                                 'plus the net buoyancy'),
            (names[1], torque, limits.torque, 'N m', 'the force limit times the longest '
                                                     'lever arm')):
        size = math.hypot(*value)
        if size > limit:
            raise ConfigError(name, f'magnitude {size:.3g} {unit} is above {limit:.3g} '
                                    f'{unit}, {what}')
    return force, torque


# ------------------------------------------------------------- the system
def _buoy(params: Mapping[str, Any], water: WaterConfig) -> BuoyConfig:
    value = {spec.name[5:]: _get(params, spec, spec.name)
             for spec in GLOBAL_PARAMETERS if spec.name.startswith('buoy.')}
    radius = value['radius']
    if radius > 0.5 * water.depth:
        raise ConfigError('buoy.radius', f'{radius:g} m does not fit in {water.depth:g} m of '
                                         f'water (at most half the depth)')
    volume = value['volume'] if value['volume'] != -1.0 else 4.0 / 3.0 * math.pi * radius**3
    if volume <= 0.0 or not math.isfinite(volume):
        raise ConfigError('buoy.volume', f'must be > 0 or -1 (got {volume:g})')
    density = value['mass'] / volume
    low, high = BUOY_DENSITY_RANGE
    if not low <= density <= high:
        raise ConfigError('buoy.mass', f'average density M_0 / V_0 = {density:.3g} kg/m^3 '
                                       f'(V_0 = {volume:.3g} m^3) is outside {low:g}-{high:g} '
                                       f'kg/m^3, the densities of buoys')

    def defaulted(key: str, default: float) -> np.ndarray:
        array = value[key]
        if np.any((array < 0.0) & (array != -1.0)):
            raise ConfigError(f'buoy.{key}', f'must be >= 0 or -1 (got {_show(array)})')
        return np.where(array == -1.0, default, array)

    inertia = defaulted('inertia', 0.4 * value['mass'] * radius**2)
    if np.any(inertia <= 0.0):
        raise ConfigError('buoy.inertia', f'must be > 0 (got {_show(inertia)})')
    orientation = value['orientation']
    norm = np.linalg.norm(orientation)
    if not 0.9 < norm < 1.1:
        raise ConfigError('buoy.orientation', f'must be a unit quaternion [x, y, z, w] '
                                              f'(norm {norm:g})')
    position = check_buoy_position('buoy.position', value['position'], water.depth)
    surface = value['surface_area']
    if surface != -1.0 and surface < 0.0:
        raise ConfigError('buoy.surface_area', f'must be >= 0 or -1 (got {surface:g})')
    return BuoyConfig(
        mass=value['mass'], volume=volume, radius=radius, inertia=inertia,
        added_mass=defaulted('added_mass', 0.5 * water.density * volume),
        drag_coefficient=defaulted('drag_coefficient', 0.5),
        drag_area=defaulted('drag_area', math.pi * radius**2),
        surface_area=surface if surface != -1.0 else 4.0 * math.pi * radius**2,
        rotational_drag_coefficient=value['rotational_drag_coefficient'],
        drag_model=value['drag_model'], position=position,
        orientation=orientation / norm)


def _line(params: Mapping[str, Any], name: str, buoy: BuoyConfig,
          water: WaterConfig) -> LineConfig:
    def get(key: str, segments: int = 0):
        return _get(params, _LINE[key], line_parameter_name(name, key), segments)

    masses = get('masses')
    segments = masses + 1
    length = get('length')
    value = {key: get(key, segments) for key in _LINE
             if _LINE[key].kind == 'segment'}
    end_point = check_end_point(line_parameter_name(name, 'end_point'), get('end_point'),
                                water.depth)
    line = LineConfig(
        name=name, attachment=get('attachment'), end_point=end_point, masses=masses,
        segment_length=np.full(segments, length / segments), lumping=get('lumping'),
        end_point_max_speed=get('end_point_max_speed'), max_strain=get('max_strain'),
        **value)
    _check_reach(line, buoy)
    return line


def _check_reach(line: LineConfig, buoy: BuoyConfig) -> None:
    """Reject a line that cannot reach its end point from the initial buoy pose."""
    x, y, z, w = buoy.orientation
    rotation = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    attachment = buoy.position + rotation @ line.attachment
    chord = math.hypot(*(line.end_point - attachment))     # no overflow for huge values
    length = float(line.segment_length.sum())
    if chord > length * (1.0 + line.max_strain):
        raise ConfigError(line_parameter_name(line.name, 'length'),
                          f'line of {length:g} m cannot reach its end point {chord:g} m from '
                          f'the attachment (more than {line.max_strain:g} strain)')


def _spectrum(get, water: WaterConfig) -> spectra.Spectrum:
    """Return the ``waves.spectrum.*`` parameters, Hs checked against breaking at Tp."""
    value = spectra.Spectrum(*(get(f'waves.spectrum.{key}') for key in (
        'type', 'hs', 'tp', 'gamma', 'direction', 'spreading', 'components', 'seed')))
    if value.active:
        _check_wave_height('waves.spectrum.hs', value.hs, value.tp, water.depth,
                           water.gravity, False)
    return value


def from_params(params: Mapping[str, Any]) -> SystemConfig:
    """
    Build and validate the system from a flat parameter dictionary.

    ``params`` maps dotted parameter names (see :data:`GLOBAL_PARAMETERS` and
    :data:`LINE_PARAMETERS`) to values; missing optional parameters take their
    defaults.  Raises :class:`ConfigError` naming the first bad parameter.
    """
    lines = line_names('lines', _get(params, _GLOBAL['lines'], 'lines'))
    _check_names(params, lines)

    def get(name: str):
        return _get(params, _GLOBAL[name], name)

    water = WaterConfig(get('water.density'), get('water.depth'), get('water.gravity'))
    buoy = _buoy(params, water)
    theory = get('waves.theory')
    sea_spectrum = _spectrum(get, water)
    waves = WavesConfig(theory, wave_table('waves.components', get('waves.components'),
                                           water.depth, water.gravity, theory),
                        get('waves.ramp_time'), sea_spectrum,
                        spectra.components(sea_spectrum))
    runtime = RuntimeConfig(get('real_time_factor'), get('publish_rate'),
                            get('publish_clock'), get('world_frame'), get('buoy_frame'))
    for frame in ('world_frame', 'buoy_frame'):
        if not getattr(runtime, frame):
            raise ConfigError(frame, 'must not be empty')
    line_configs = tuple(_line(params, name, buoy, water) for name in lines)
    current = check_current('current', get('current'))
    force, torque = check_external_load(get('external.force'), get('external.torque'),
                                        load_limits(water, buoy, line_configs))
    return SystemConfig(
        water=water, seabed_stiffness=get('seabed.stiffness'), buoy=buoy,
        lines=line_configs, waves=waves, current=current,
        external=ExternalLoadConfig(force, torque, get('external.frame')),
        integrator=IntegratorConfig(get('integrator.method'), get('integrator.rtol'),
                                    get('integrator.atol'), get('integrator.max_step'),
                                    get('integrator.min_step'),
                                    get('integrator.realtime_budget')),
        runtime=runtime, initial_state=get('initial_state'),
        orientation_coordinates=get('orientation_coordinates'), params=dict(params),
        events=EventThresholds(get('events.slack_tension'), get('events.snap_tension'),
                               get('events.snap_window')))


def load_system(path, overrides: Optional[Mapping[str, Any]] = None,
                ros_rules: bool = False) -> SystemConfig:
    """
    Read a parameter file, apply ``overrides`` (flat names) and build the system.

    ``ros_rules``: refuse what ROS 2 refuses in a parameter file too
    (:func:`load_parameter_file`); the offline command does, so that it accepts the files
    that the node accepts.
    """
    params = load_parameter_file(path, ros_rules=ros_rules)
    params.update(overrides or {})
    return from_params(params)
