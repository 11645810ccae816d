"""
The frozen dataclasses that the model is made from (:class:`SystemConfig`).

Built and validated from flat parameters by
:func:`buoy_mooring_ros.interface.parameters.from_params`; the model
(:class:`buoy_mooring_ros.model.assembly.MooringModel`) takes them as they are.

Units are SI.  The world frame N has its origin O on the seabed and z up; the still water
level is at ``z = water.depth``.  The buoy frame B is fixed to the buoy at its centre of
mass G along its principal axes.  Per-segment arrays have one value per segment
S_1..S_{n+1}, index 0 at the buoy.
"""

from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace
import math
from typing import Optional

import numpy as np

from buoy_mooring_ros.model import spectrum as spectra
from buoy_mooring_ros.model import waves
from buoy_mooring_ros.model.events import EventThresholds


@dataclass(frozen=True)
class SeabedFrictionConfig:
    """
    Seabed friction on the lumped masses in contact, MoorDyn v2's (not in the paper).

    Kinetic coefficients across and along the line (0: none), the stick regime's damping
    c_v (N s/m) and the ratio of static to kinetic friction (model/seabed.py).
    """

    transverse: float = 0.0
    axial: float = 0.0
    damping: float = 200.0
    static_scale: float = 1.0
    in_equilibrium: bool = False     # the static solve holds the lines by the axial friction

    @property
    def coefficients(self) -> tuple:
        """Return (mu_T, mu_A, c_v, static scale), the model's ``seabed_friction``."""
        return (self.transverse, self.axial, self.damping, self.static_scale)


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

    Vectors are in the buoy frame unless said otherwise.  ``shape``, ``height`` and
    ``shape_offset`` give the geometry that the free surface cuts (model/hydrostatics.py);
    ``volume``, ``added_mass`` and the drag areas are those of the fully submerged buoy.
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
    shape: str = 'sphere'            # 'sphere' | 'cylinder' (about b_3): model/hydrostatics.py
    height: float = 0.0              # H of the cylinder, m
    shape_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))  # (3,) centre - G, B

    @property
    def reach(self) -> float:
        """Return the largest distance (m) from G to a point of the buoy's shape."""
        half = math.hypot(self.radius, 0.5 * self.height) if self.shape == 'cylinder' \
            else self.radius
        return float(np.linalg.norm(self.shape_offset)) + half


@dataclass(frozen=True)
class MotionTable:
    """
    A motion history of the buoy, n >= 2 samples (``buoy.prescribed.file``, world frame).

    ``times`` (n,) s, strictly increasing, from the moment the buoy became prescribed;
    ``positions`` (n, 3) m, G; ``angles`` (n, 3) rad, roll, pitch and yaw of B: C =
    Rz(yaw) Ry(pitch) Rx(roll), the space-three 1-2-3 angles of eq. (2.4).
    """

    times: np.ndarray
    positions: np.ndarray
    angles: np.ndarray


@dataclass(frozen=True)
class PrescribedConfig:
    """The host-driven buoy (``buoy.motion``, ``buoy.prescribed.*``; model/prescribed.py)."""

    motion: str = 'free'             # 'free' | 'prescribed'
    max_speed: float = 2.0           # speed bound of G, m/s
    max_rate: float = 1.0            # angular speed bound, rad/s
    timeout: float = 1.0             # s (wall) without samples before a warning
    amplitude: np.ndarray = field(default_factory=lambda: np.zeros(3))  # (3,) m, world
    period: float = 10.0             # s, of the harmonic motion
    file: str = ''                   # the motion file's path ('': none)
    table: Optional[MotionTable] = None  # its samples, read above the model

    @property
    def harmonic(self) -> bool:
        """Return True when the parameters give a harmonic motion (amplitude not 0)."""
        return bool(np.any(self.amplitude != 0.0))


@dataclass(frozen=True)
class PointBodyConfig:
    """
    A point body on a line: a clump weight or a float, on lumped mass P_node.

    Isotropic: drag -1/2 rho_f C_D A |V| V on the velocity relative to the fluid, fluid
    inertia (rho_f V + A) a_F and added mass A (the Morison loads of a small body), net
    weight (mass - rho_f V) g.
    """

    name: str
    arclength: float                 # unstretched line length from P_0, m
    node: int                        # k of the lumped mass P_k it sits on (1..n)
    mass: float                      # kg
    volume: float                    # m^3
    drag_area: float                 # C_D A, m^2
    added_mass: float                # kg

    def net_weight(self, density: float, gravity: float) -> float:
        """Return the weight in water (m_b - rho_f V_b) g, N (as (5.1) for the buoy)."""
        return (self.mass - density * self.volume) * gravity


@dataclass(frozen=True)
class LineFailure:
    """
    How a line parts (model/parting.py; docs/interface.md, "Lines that part").

    ``on_break`` 'part' or 'hold': what a rated segment does at its breaking load (part,
    or stop the run with ERROR as a divergence); ``time`` s, when the line parts (< 0:
    never); ``segment`` where a time or a command parts it (0 at the buoy); ``parted``
    the command: the line parts as soon as it is True.
    """

    on_break: str = 'part'
    time: float = -1.0
    segment: int = 0
    parted: bool = False


@dataclass(frozen=True)
class LineConfig:
    """
    One mooring line: n lumped masses, n + 1 segments; arrays have shape (n + 1,).

    Segment lengths may differ: the joints of the sections of a multi-segment line and
    the point bodies are lumped masses (interface/line_parameters.py places them).
    """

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
    winch: tuple = (0.2, 0.0, math.inf)  # pay-out speed m/s, min and max length m
    winch_target: float = math.nan       # m, the length to head for (nan: stay)
    breaking_load: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (n + 1,) N
    rated: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    #                                 (n + 1,) breaking_load is the line's own
    failure: 'LineFailure' = field(default_factory=lambda: LineFailure())
    bodies: tuple = ()               # PointBodyConfig, in the order of their nodes
    slack_damping: bool = False      # C^S also while slack (MoorDyn's), else as (7.5)


@dataclass(frozen=True)
class WavesConfig:
    """
    Sea state: ``components`` has shape (k, 4), rows of [H m, T s, direction rad, phase rad].

    ``spectral`` holds the linear components of ``spectrum`` (same layout, added to
    ``components``); :attr:`SystemConfig.sea` is the whole sea state.
    """

    theory: str
    components: np.ndarray
    ramp_time: float
    spectrum: spectra.Spectrum = spectra.Spectrum()
    spectral: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))


@dataclass(frozen=True)
class SeaState:
    """
    The sea that the model is in: waves and a uniform current.

    ``components`` (k, 4) rows [H m, T s, direction rad, phase rad] (parameter
    ``waves.components`` or the ``waves`` topic), ``spectral`` (N, 4) the linear
    components of ``waves.spectrum``, added to them; ``current`` (3,) m/s; ``theory``
    'stokes2' or 'airy' (docs/interface.md, "Waves").
    """

    components: np.ndarray
    current: np.ndarray
    theory: str
    spectral: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))

    @classmethod
    def of(cls, system: 'SystemConfig') -> 'SeaState':
        """Return the sea state of the parameters of ``system``."""
        waves_config = system.waves
        return cls(np.reshape(waves_config.components, (-1, 4)),
                   np.asarray(system.current, dtype=float), waves_config.theory,
                   waves_config.spectral)

    def changed(self, components: Optional[np.ndarray] = None,
                current: Optional[np.ndarray] = None, theory: Optional[str] = None,
                spectral: Optional[np.ndarray] = None) -> 'SeaState':
        """Return this sea state with what is given replaced (the rest stays)."""
        given = {name: value for name, value in (
            ('components', None if components is None else np.reshape(components, (-1, 4))),
            ('current', None if current is None else np.asarray(current, dtype=float)),
            ('theory', theory), ('spectral', spectral)) if value is not None}
        return replace(self, **given)

    @property
    def rows(self) -> np.ndarray:
        """Return every component, the explicit ones then the spectral ones, (k + N, 4)."""
        return np.concatenate([self.components, self.spectral])

    def field(self, water: WaterConfig) -> waves.FluidField:
        """Return the fluid field of this sea in ``water`` (its depth and gravity)."""
        return waves.FluidField(self.rows, self.theory, water.depth, water.gravity,
                                self.current)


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
    initial_state: str = 'as_given'
    orientation_coordinates: str = 'quaternion'
    params: dict = field(default_factory=dict, compare=False, repr=False)
    events: EventThresholds = EventThresholds()
    seabed_friction: SeabedFrictionConfig = SeabedFrictionConfig()
    seabed_damping: float = 0.0      # c_E, N s/m per lumped mass in contact
    prescribed: PrescribedConfig = field(default_factory=PrescribedConfig)

    @property
    def sea(self) -> SeaState:
        """Return the sea state of the parameters (waves, spectrum, current)."""
        return SeaState.of(self)
