"""
Every parameter once: its type, default, unit, range and meaning, and the check of a value.

:data:`GLOBAL_PARAMETERS` and :data:`LINE_PARAMETERS` are the schema of the parameter
files, of the node's parameters (it builds its descriptors from them, and docs/interface.md
its table) and of the offline command's ``--set``.  (About 440 lines, most of them the
one table: every parameter in one place is what makes it the schema.)  Nested YAML keys
flatten to the dotted names (``water.depth``); a line's parameters are
``line.<line>.<key>`` (:func:`line_parameter_name`).  :func:`check_value` checks one
value against its entry (type, shape, range); the limits that need more than one value
are in :mod:`buoy_mooring_ros.interface.limits`.

Units are SI, frames as in :mod:`buoy_mooring_ros.model.system`.  Line properties are
given per line as a scalar (all segments) or as a list of ``masses + 1`` values, one per
segment S_1..S_{n+1}, index 0 at the buoy.  Where the paper (Raman-Nair & Baddour 2002)
gives no value, the defaults below are documented choices, never hidden constants.
"""

from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from buoy_mooring_ros.model import catalogue
from buoy_mooring_ros.model import spectrum as spectra

SPECTRUM_PEAK_PERIOD_RANGE = (4.0, 150.0)
"""s: peak periods of a spectral sea.  Its components span 0.5-4 omega_p (model/spectrum.py)
and must have periods within limits.WAVE_PERIOD_RANGE: the shortest, Tp / 4, at least
1 s, the longest, 2 Tp, at most 300 s."""

SPECTRUM_COMPONENTS = (20, 1000)
"""Linear components of a spectral sea.  Below 20 the bins of the band 0.5-4 omega_p are
wider (0.175 omega_p) than the JONSWAP peak (sigma = 0.07 omega_p), which then is not
resolved; above 1000 the right-hand side costs as much as 1000 explicit components."""

SNAP_WINDOW_LIMIT = 1.0
"""s: longest snap window, the shortest wave period the model follows
(limits.WAVE_PERIOD_RANGE[0])."""

MAX_DEPTH = 11000.0
"""m: deepest water (the Challenger Deep is 10 935 m)."""

MAX_GRAVITY = 30.0
"""m/s^2: above the surface gravity of any planet (Jupiter 24.8; the Earth 9.78-9.83)."""

MAX_MASSES = 1000
"""Lumped masses per line: up to this many, the static solve of the start
(initial_state: equilibrium) and the first steps take seconds on every shipped case
(docs/benchmarks.md, "Start-up with many masses per line"); 100000 (the first documented
maximum) never started."""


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

    ``kind`` is one of ``double``, ``int``, ``bool``, ``string``,
    ``vector`` (a list of ``size`` doubles), ``double[]`` (any length, used for flat
    tables such as wave components), ``names`` (a list of names, maybe empty) and
    ``segment`` (a double, or a list of one double per segment).  ``default`` is
    ``None`` for a required parameter.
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
    _spec('publish_tf', 'bool', True, '',
          'publish world_frame -> buoy_frame on /tf every tick (where tf2_msgs is installed)'),
    _spec('publish_tf_static', 'bool', True, '',
          'publish world_frame -> <line>_end_point, the end points at rest, on /tf_static '
          '(where tf2_msgs is installed)'),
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
    _spec('seabed.damping', 'double', 0.0, 'N s/m',
          'seabed damping c_E per lumped mass in contact: -c_E (u . N_3) N_3 on a mass '
          'below z = 0 moving at u (not in the paper; MoorDyn cBot, Pa s/m on the contact '
          'area d l of a node, is c_E = cBot d l); 0: none', minimum=0.0),
    _spec('seabed.friction.transverse', 'double', 0.0, '',
          'kinetic friction coefficient mu_T across the line on a lumped mass lying on the '
          'seabed, on its normal force k_E |h| (MoorDyn v2 MU_KT; not in the paper, '
          'docs/model.md "Seabed friction"); 0: none', minimum=0.0),
    _spec('seabed.friction.axial', 'double', 0.0, '',
          'kinetic friction coefficient mu_A along the line (MoorDyn v2 MU_KA); 0: none',
          minimum=0.0),
    _spec('seabed.friction.damping', 'double', 200.0, 'N s/m',
          'c_v of the stick regime (MoorDyn v2 CV, its default): below the speed '
          'static_scale k_E |h| / c_v the friction is the damper mu c_v V, above it mu k_E '
          '|h| against the motion', minimum=0.0, exclusive_minimum=True),
    _spec('seabed.friction.static_scale', 'double', 1.0, '',
          'ratio of static to kinetic friction, at least 1 (MoorDyn v2 MC, its default): '
          'the stick regime holds up to this times the kinetic force', minimum=1.0),
    _spec('seabed.friction.in_equilibrium', 'bool', False, '',
          'the static solve (initial_state: equilibrium, ~/settle, buoy-mooring-sim '
          'equilibrium) holds the lines on the seabed by the axial friction at its limit, as '
          'the quasi-static catenary of MAP++ and MoorPy does: the tension falls by mu_A '
          'times the weight on the seabed towards the end point; false: no friction at '
          'rest, the rest state of the dynamics (whose friction vanishes with the speed)'),
    _spec('buoy.shape', 'string', 'sphere', '',
          'the shape the free surface cuts (docs/model.md, "Surface buoys"): sphere of '
          'buoy.radius, or cylinder of buoy.radius and buoy.height about b_3 (a spar or a '
          'discus buoy); the defaults below are those of the shape',
          choices=('sphere', 'cylinder')),
    _spec('buoy.radius', 'double', None, 'm',
          'typical radial dimension R_B (eq. (7.8)); the radius of buoy.shape; at most '
          'water.depth / 2, so that the buoy fits in the water column',
          minimum=0.0, exclusive_minimum=True),
    _spec('buoy.height', 'double', -1.0, 'm',
          'height H of a cylinder (buoy.shape cylinder; -1 with a sphere), at most '
          'water.depth', minimum=-1.0),
    _spec('buoy.shape_offset', 'vector', [0.0, 0.0, 0.0], 'm',
          "the shape's centre relative to G in the buoy frame: [0, 0, 0.3] puts G 0.3 m "
          'below it, as ballast does; the buoyancy acts at the centroid of the wetted part',
          size=3),
    _spec('buoy.mass', 'double', None, 'kg',
          'buoy mass M_0; its average density M_0 / V_0 must lie within 5-20 000 kg/m^3 (the '
          'lightest submerged floats, fabric lift bags, have ~10; tungsten ballast 19 300)',
          minimum=0.0, exclusive_minimum=True),
    _spec('buoy.volume', 'double', -1.0, 'm^3',
          'displaced volume V_0 fully submerged; -1 means that of buoy.shape (a sphere: '
          '4/3 pi R_B^3, a cylinder: pi R_B^2 H); the wetted part displaces its share of it',
          minimum=-1.0),
    _spec('buoy.inertia', 'vector', [-1.0, -1.0, -1.0], 'kg m^2',
          'principal moments of inertia I_1, I_2, I_3 about b_1, b_2, b_3; -1 means the '
          'solid shape (a sphere: 2/5 M_0 R_B^2; a cylinder: M_0 (3 R_B^2 + H^2) / 12 and '
          'M_0 R_B^2 / 2 about b_3)', size=3),
    _spec('buoy.added_mass', 'vector', [-1.0, -1.0, -1.0], 'kg',
          'added masses A_11, A_22, A_33 along b_1, b_2, b_3 fully submerged (eq. (8.12)); '
          "-1 means the shape's: a sphere, half the displaced mass of water; a cylinder, "
          "rho_f pi R_B^2 H across its axis (a circle's) and 8/3 rho_f R_B^3 along it (a "
          "disc's); the wetted part has its share of them", size=3),
    _spec('buoy.drag_coefficient', 'vector', [0.5, 0.5, 0.5], '',
          'translational drag coefficients C_D^(i) along b_i (eq. (7.11))', size=3),
    _spec('buoy.drag_area', 'vector', [-1.0, -1.0, -1.0], 'm^2',
          "projected areas A_B^(i) normal to b_i (eq. (7.11)); -1 means the shape's: pi "
          'R_B^2 for a sphere; 2 R_B H across a cylinder and pi R_B^2 along it', size=3),
    _spec('buoy.surface_area', 'double', -1.0, 'm^2',
          "surface area A_B of eq. (7.8); -1 means the shape's: 4 pi R_B^2, or 2 pi R_B "
          '(R_B + H)', minimum=-1.0),
    _spec('buoy.rotational_drag_coefficient', 'double', 0.0, '',
          'rotational damping coefficient C_omega of eq. (7.8) (paper: not given)',
          minimum=0.0),
    _spec('buoy.drag_model', 'string', 'axes', '',
          'translational drag: axes (eq. (7.11) of the paper, axis by axis in B) or '
          'isotropic (|V_R| V_R with C_D^(1) and A_B^(1))', choices=('axes', 'isotropic')),
    _spec('buoy.position', 'vector', None, 'm',
          'initial position of G in the world frame: above the seabed (z > 0), with the '
          'buoy reaching into the water (its lowest point below the still water level, '
          'z = water.depth; above it the buoy floats, docs/model.md); a prescribed buoy '
          '(buoy.motion) stands for a vessel and may lie up to 100 m above the still water '
          'level', size=3),
    _spec('buoy.orientation', 'vector', [0.0, 0.0, 0.0, 1.0], '',
          'initial orientation of B in the world frame, quaternion [x, y, z, w]', size=4),
    _spec('buoy.motion', 'string', 'free', '',
          'free: the buoy obeys its own equations of motion; prescribed: it follows the '
          'host (buoy/prescribed_odom, or the harmonic buoy.prescribed.amplitude) and '
          'buoy/mooring_wrench is the force the host applies. A change at run time hands '
          'over at the present pose and twist', choices=('free', 'prescribed'), runtime=True),
    _spec('buoy.prescribed.max_speed', 'double', 2.0, 'm/s',
          'speed bound of G on the prescribed motion (also bounds the acceleration: '
          '4 max_speed / sample period)', minimum=0.0, exclusive_minimum=True),
    _spec('buoy.prescribed.max_rate', 'double', 1.0, 'rad/s',
          'bound of the angular speed on the prescribed motion',
          minimum=0.0, exclusive_minimum=True),
    _spec('buoy.prescribed.timeout', 'double', 1.0, 's',
          'wall time without a buoy/prescribed_odom sample, while prescribed, after which '
          'the node warns (the buoy holds its last pose)', minimum=0.0,
          exclusive_minimum=True),
    _spec('buoy.prescribed.amplitude', 'vector', [0.0, 0.0, 0.0], 'm',
          'prescribed motion from the parameters: G at its start position + amplitude '
          '(1 - cos(2 pi t / period)), world frame, t from the hand-over; 0: hold '
          '(samples on buoy/prescribed_odom replace it)', size=3),
    _spec('buoy.prescribed.period', 'double', 10.0, 's',
          'period of that harmonic motion', minimum=0.0, exclusive_minimum=True),
    _spec('buoy.prescribed.file', 'string', '', '',
          "prescribed motion from a CSV file, '' for none: a header row t, x, y, z, roll, "
          'pitch, yaw (s, m, rad; world frame; x, y, z is G; C = Rz(yaw) Ry(pitch) '
          'Rx(roll)), one sample a row, times strictly increasing; t from the moment the '
          "buoy becomes prescribed, the first pose held before the file's first time and "
          'the last after its last; started prescribed, the run starts at the first pose. '
          'A relative path is relative to the directory of the parameter file that sets it '
          '(to the working directory for --set and -p). Not with buoy.prescribed.amplitude'),
    _spec('lines', 'names', None, '', 'names of the mooring lines, at most 16 (the '
          'static solve couples them all through the buoy); [] for none, a drifting buoy; '
          'each is part of the '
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
          maximum=SNAP_WINDOW_LIMIT, runtime=True),
    _spec('current', 'vector', [0.0, 0.0, 0.0], 'm/s',
          'uniform current velocity, world frame; speed at most 12 m/s (the fastest tidal '
          'current, Saltstraumen, reaches about 11 m/s)', size=3, runtime=True),
    _spec('external.force', 'vector', [0.0, 0.0, 0.0], 'N',
          'external force F^0 on the buoy through G (eq. (8.42)); |F^0| at most what the '
          'moorings can hold: the sum over the lines of E A max_strain (weakest segment) '
          "plus the net buoyancy |rho_f V_0 - M_0| g, plus the buoy's largest drag in a "
          '12 m/s current, rho_f max_i(C_D^(i) A_B^(i)) 12^2 / 2 (isotropic drag: axis 1); '
          'a larger steady force would stretch the lines beyond max_strain, or push a buoy '
          'without lines faster than the fastest current', size=3, runtime=True),
    _spec('external.torque', 'vector', [0.0, 0.0, 0.0], 'N m',
          'external torque T^0 on the buoy (eq. (8.43)); |T^0| at most the force limit of '
          'external.force times the largest of R_B and the attachment arms |p^alpha|',
          size=3, runtime=True),
    _spec('external.frame', 'string', 'world', '',
          'frame of external.force and external.torque', choices=('world', 'buoy'),
          runtime=True),
    _spec('integrator.method', 'string', 'auto', '',
          'time integrator: auto (ROS34PW2), ROS34PW2 or ROS2 (linearly implicit '
          'Rosenbrock-W, orders 3 and 2, L-stable, compiled), ROS3PW (order 3, three '
          'stages, not L-stable: for offline runs of taut and soft lines; refused with '
          "seabed friction, and steps at a floor are ROS34PW2's) or a scipy.integrate "
          'solver name',
          choices=('auto', 'ROS2', 'ROS34PW2', 'ROS3PW', 'RK45', 'RK23', 'DOP853', 'Radau',
                   'BDF', 'LSODA')),
    _spec('integrator.rtol', 'double', 5.0e-5, '', 'relative tolerance',
          minimum=0.0, exclusive_minimum=True),
    _spec('integrator.atol', 'double', 5.0e-5, '', 'absolute tolerance (m, m/s, rad)',
          minimum=0.0, exclusive_minimum=True),
    _spec('integrator.max_step', 'double', 0.0, 's',
          'largest integrator step; 0 means unlimited', minimum=0.0),
    _spec('integrator.min_step', 'double', 0.0, 's',
          'bounded cost (ROS2, ROS34PW2; ROS3PW steps with ROS34PW2 then): a step at this '
          'floor is accepted with an error estimate up to 100 x the tolerance, and no step '
          'is shorter unless that limit '
          'makes the floor yield (steps counted on /diagnostics); 0 means none (the node '
          'then sets the floor from integrator.realtime_budget while it paces against the '
          'wall clock)',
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
    _spec('length', 'double', None, 'm', 'total unstretched length of the line (not with '
          'sections)', minimum=0.0, exclusive_minimum=True),
    _spec('type', 'string', 'none', '',
          'line type of the catalogue (docs/line_catalogue.md): with nominal_diameter it '
          'gives diameter, youngs_modulus, mass_per_length, the drag and added-mass '
          'coefficients and breaking_load, each overridden by its explicit parameter; none: '
          'give them', choices=('none',) + catalogue.LINE_TYPES),
    _spec('nominal_diameter', 'double', 0.0, 'm',
          'nominal diameter of the catalogue type (chain: bar diameter), within the '
          "catalogue's range of the type", minimum=0.0),
    _spec('sections', 'names', [], '',
          'names of the sections of a multi-segment line (chain-polyester-chain), from the '
          'buoy to the end point, each given by line.<name>.section.<section>.*; then the '
          "line's length, masses, type, nominal_diameter and per-segment properties are "
          'given per section; empty: one section, the keys of the line itself'),
    _spec('bodies', 'names', [], '',
          'names of the point bodies on the line (clump weights and floats), each given by '
          'line.<name>.body.<body>.*; each sits on a lumped mass of its own, at its '
          'arclength'),
    _spec('masses', 'int', 10, '',
          'number n of lumped masses (n + 1 segments); at most 1000, so that the node and '
          'the offline command start in seconds (static solve and first steps, measured in '
          'docs/benchmarks.md)',
          minimum=1, maximum=MAX_MASSES),
    _spec('diameter', 'segment', None, 'm',
          'segment diameter d, the volume-equivalent one (displaced volume pi d^2 / 4 per '
          'metre; also the drag and added-mass diameter); required unless type gives it',
          minimum=0.0, exclusive_minimum=True),
    _spec('youngs_modulus', 'segment', None, 'Pa',
          'modulus of elasticity E on the area pi d^2 / 4 (E A the axial stiffness); '
          'required unless type gives it', minimum=0.0, exclusive_minimum=True),
    _spec('mass_per_length', 'segment', None, 'kg/m',
          'line mass per unit length, in air; required unless type gives it',
          minimum=0.0, exclusive_minimum=True),
    _spec('damping', 'segment', 0.0, 'N s/m',
          'structural damping coefficient C^S of each segment (eq. (7.5); paper: not given)',
          minimum=0.0),
    _spec('slack_damping', 'bool', False, '',
          "structural damping also while a segment is slack, as MoorDyn's (C^S times the "
          'stretch rate at any length; what import-moordyn sets): false acts only while '
          'taut, as eq. (7.5). True removes the jump of the damping force where a segment '
          'goes taut (docs/model.md, "Structural damping on slack segments")'),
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
    _spec('winch_speed', 'double', 0.2, 'm/s',
          "pay-out and haul-in speed of the line's winch (lines/<line>/length_target, "
          'winch_target)', minimum=0.0, exclusive_minimum=True),
    _spec('winch_min_length', 'double', -1.0, 'm',
          'shortest unstretched length the winch reaches; -1: half of length',
          minimum=-1.0),
    _spec('winch_max_length', 'double', -1.0, 'm',
          'longest unstretched length the winch reaches; -1: twice length', minimum=-1.0),
    _spec('winch_target', 'double', -1.0, 'm',
          'unstretched length the winch heads for from length at winch_speed (within the '
          'winch limits); -1: length (no motion). Changing it at run time replans from the '
          'present length', minimum=-1.0, runtime=True),
    _spec('breaking_load', 'double', 0.0, 'N',
          'minimum breaking load: a segment whose tension reaches it parts (on_break: part) '
          'or stops the run with ERROR (on_break: hold); 0 means the catalogue breaking '
          'load of type, or without a type no breaking load of its own: then 10 E A of the '
          'weakest segment, the tension of a linear-elastic line stretched to 11 times its '
          'length (the elastic line of §10.1 in the paper reaches E A at rest), which only '
          'a run-away integration reaches, stops the run with ERROR and never parts the '
          'line', minimum=0.0),
    _spec('on_break', 'string', 'part', '',
          'what a segment does when its tension reaches the breaking load that the line '
          'has of its own (breaking_load or the catalogue): part (it carries nothing from '
          'then on, both pieces go on) or hold (the run stops with ERROR and holds, as for '
          'a divergence)', choices=('part', 'hold'), runtime=True),
    _spec('failure.time', 'double', -1.0, 's',
          'simulated time at which the line parts at failure.segment; -1 (any value < 0): '
          'never. A time already passed when it is set parts the line at once',
          runtime=True),
    _spec('failure.segment', 'int', 0, '',
          'segment at which failure.time and parted part the line, 0 at the buoy '
          '(S_1) to masses (S_{n+1}, at the end point)', minimum=0, runtime=True),
    _spec('parted', 'bool', False, '',
          'true parts the line at failure.segment now (a command); the node sets it true '
          'when the line parts for any reason. Only ~/reset re-rigs a parted line (and sets '
          'it false)', runtime=True),
)

SECTION_KEYS = ('type', 'nominal_diameter', 'diameter', 'youngs_modulus', 'mass_per_length',
                'damping', 'drag_normal', 'drag_tangential', 'added_mass_normal',
                'added_mass_tangential', 'breaking_load')
"""Keys of LINE_PARAMETERS that a section of a multi-segment line takes, one value each."""

SECTION_PARAMETERS: tuple = (
    _spec('length', 'double', None, 'm', 'unstretched length of the section',
          minimum=0.0, exclusive_minimum=True),
    _spec('segments', 'int', 1, '',
          'number of segments of the section (the joints between sections and the point '
          'bodies are lumped masses; masses = all segments - 1, at most 1000 a line)',
          minimum=1, maximum=MAX_MASSES + 1),
) + tuple(_spec(spec.name, 'double' if spec.kind == 'segment' else spec.kind, spec.default,
                spec.unit, spec.description, minimum=spec.minimum, maximum=spec.maximum,
                exclusive_minimum=spec.exclusive_minimum, choices=spec.choices)
          for spec in LINE_PARAMETERS if spec.name in SECTION_KEYS)
"""Parameters ``line.<line>.section.<section>.<key>`` of a section (section_parameter_name)."""

BODY_PARAMETERS: tuple = (
    _spec('arclength', 'double', None, 'm',
          'unstretched length of line between the attachment P_0 and the body (strictly '
          'between 0 and the line length); a lumped mass is put there',
          minimum=0.0, exclusive_minimum=True),
    _spec('mass', 'double', 0.0, 'kg', 'mass of the body, in air', minimum=0.0),
    _spec('volume', 'double', 0.0, 'm^3',
          'displaced volume: the body weighs (mass - rho_f volume) g in water (a float: '
          'less than zero)', minimum=0.0),
    _spec('drag_area', 'double', 0.0, 'm^2',
          'drag coefficient times its area, C_D A: isotropic drag -1/2 rho_f C_D A |V| V on '
          'the velocity relative to the fluid (MoorDyn CdA)', minimum=0.0),
    _spec('added_mass', 'double', -1.0, 'kg',
          "added mass, isotropic; -1 means half the displaced mass, a sphere's (MoorDyn "
          'Ca rho_f V)', minimum=-1.0),
)
"""Parameters ``line.<line>.body.<body>.<key>`` of a point body (body_parameter_name)."""


def line_parameter_name(line: str, key: str) -> str:
    """Return the flat parameter name of property ``key`` of line ``line``."""
    return f'line.{line}.{key}'


def section_parameter_name(line: str, section: str, key: str) -> str:
    """Return the flat parameter name of property ``key`` of a section of line ``line``."""
    return f'line.{line}.section.{section}.{key}'


def body_parameter_name(line: str, body: str, key: str) -> str:
    """Return the flat parameter name of property ``key`` of a point body of ``line``."""
    return f'line.{line}.body.{body}.{key}'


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
                                    f'(got {format_values(values)})')
    if spec.maximum is not None and np.any(values > spec.maximum):
        raise ConfigError(name, f'must be <= {spec.maximum:g} (got {format_values(values)})')


def format_values(values: np.ndarray) -> str:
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
    if kind == 'names':
        if not isinstance(value, (list, tuple)) or not all(
                isinstance(v, str) and v for v in value):
            raise ConfigError(name, f'must be a list of names (got {value!r})')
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
