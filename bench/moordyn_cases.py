"""
The benchmark cases of issue #6, for our model and as MoorDyn v2 input built from the same files.

Cases are parameter files (:data:`CASES`): the paper's §10.3 and §11 files in ``config/``
and the scaling series in ``bench/cases/`` ("fine": the 20 m §11 lines cut into 3 x 50 and
8 x 100 masses; "long": the paper's 1.82 m segments on proportionally longer lines, anchor
radius and height scaled).  Every run starts from our static equilibrium
(:func:`start_state`) with the waves on at t = 0.

:func:`write_moordyn_input` writes the MoorDyn v2 input file of a case and its
``wave_frequencies.txt``.  The mapping of our parameters, with the units checked:

=====================  =============================================================
ours                   MoorDyn v2
=====================  =============================================================
world frame, seabed    z shifted by -depth: MoorDyn's z = 0 is the still water level
at z = 0, SWL at depth
buoy mass, inertia     Body ``Mass`` (kg), ``I`` (kg m^2), CG at the reference point
buoy volume V0 and     three massless rigid Rods fixed to the Body (``Body1``), along
added mass A           its x, y and z axes, each of volume V0 / 2 and normal added-mass
                       coefficient Ca = A / (rho V0): a Rod gets the Froude-Krylov and
                       added-mass force ``rho (1 + Ca) V a_n`` normal to its axis only,
                       so each direction gets ``(rho V0 + A) a`` from the two Rods normal
                       to it, as the sphere of eqs. (8.2)-(8.12).  The Rods' 1.5 V0 of
                       buoyancy is brought back to V0 by a Body ``Volume`` of -V0 / 2
                       (a Body gets no fluid inertia, so that volume only weighs)
buoy drag (7.10)       Body ``CdA`` = C_D^(i) A^(i) (m^2) per body axis; rotational
                       ``CdA`` = C_omega A_B R_B^3 (m^5; 0 in these cases)
line d, mass/length    LineType ``Diam`` (m), ``Mass/m`` (kg/m), ``EA`` = E pi d^2 / 4 (N)
damping C^S (N s/m     ``BA`` (N s) = C^S l: MoorDyn's damping force is BA times the
per segment, (7.5))    strain rate (1/s), ours C^S times the stretch rate (m/s)
C_DN, C_DT             ``Cd`` (on d l), ``CdAx`` (on pi d l): the same areas as (7.16)
C_a,n, C_a,t           ``Ca``, ``CaAx``: fluid inertia rho V ((1 + Ca) a_n + (1 + CaAx) a_t)
                       and added mass, as (8.13)-(8.25)
seabed k_E (N/m per    ``kBot`` = k_E / (d l) (Pa/m), on the d l of each node;
lumped mass)           ``cBot`` = 0 (we have no seabed damping)
Stokes 2nd-order wave  ``WaveKin 7``: one linear (Airy) component from
H, T, direction, psi   ``wave_frequencies.txt``, ``|c| sin(omega t - k d + arg c)`` with
                       |c| = H / 2 and arg c = pi / 2 - psi (so that eta = H/2 cos theta);
                       or ``WaveKin 1``: our own field pushed through the API each
                       coupling step (``bench/moordyn_runs.py``)
=====================  =============================================================

What differs and cannot be matched: with ``WaveKin 7`` MoorDyn's waves are linear and its
fluid acceleration is du/dt without the convective term of our material derivative (8.1)
(it sums the components at the nodes at every derivative evaluation); with ``WaveKin 1``
it gets our Stokes field and material acceleration, but held over each coupling step and
with a flat free surface (the external kinematics carry no elevation); its line drag and
fluid inertia act at the nodes with the node's velocity (ours at the segment midpoints,
lumped half and half); the Rods put their added mass and fluid forces at their two end
nodes, a rotational added inertia that our buoy does not have (made small by short Rods);
its structural damping also acts on slack segments (ours only while taut, as the paper's
(7.5): no difference on the taut scaling series, a difference on §11, whose line a1
goes slack).
"""
import contextlib
import math
import os
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros import parameter_files  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASES = {
    'paper_10_3': ROOT / 'config' / 'paper_10_3_sphere_in_waves.yaml',
    'paper_11': ROOT / 'config' / 'paper_11_three_lines_in_waves.yaml',
    'fine_3x50': ROOT / 'bench' / 'cases' / 'fine_3x50.yaml',
    'fine_8x100': ROOT / 'bench' / 'cases' / 'fine_8x100.yaml',
    'long_3x50': ROOT / 'bench' / 'cases' / 'long_3x50.yaml',
    'long_8x100': ROOT / 'bench' / 'cases' / 'long_8x100.yaml',
}
CACHE = ROOT / 'build' / 'bench'
WAVE_KINDS = {1: 'pushed (WaveKin 1)', 7: 'internal (WaveKin 7)'}
"""The ``WaveKin`` options used, with the names the tables give them."""
ROD_LENGTH = 0.2     # m, the buoy's volume-carrying Rods (short: little rotational inertia)
ROD_SEGMENTS = 1


def load_case(name: str) -> MooringModel:
    """Return our model of case ``name`` (a key of :data:`CASES`)."""
    return MooringModel(parameter_files.load_system(CASES[name]))


def start_state(name: str, model: MooringModel) -> np.ndarray:
    """
    Return our static equilibrium of case ``name`` (:func:`equilibrium.solve`).

    Prints the solve's wall time (0.1-0.3 s on these cases) and the largest entry of our
    rhs there at t = 0 (with the waves on: their loads, not a residual of the solve).
    """
    start = time.perf_counter()
    result = equilibrium.solve(model)      # raises EquilibriumError if it fails
    rate = np.max(np.abs(model.rhs(0.0, result.state)))
    print(f'# {name}: static solve {time.perf_counter() - start:.2f} s (force residual '
          f'{result.residual:.2g} N), largest |dy/dt| at t = 0 with the waves on '
          f'{rate:.2g} (SI)', flush=True)
    return result.state


@contextlib.contextmanager
def quiet_stdout():
    """Silence the C library's prints on file descriptor 1 (MoorDyn's start-up log)."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, 'w') as devnull:
        os.dup2(devnull.fileno(), 1)
    try:
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


@contextlib.contextmanager
def quiet_output():
    """
    Silence file descriptors 1 and 2 (MoorDyn's log and its error reports).

    For the trials meant to fail (the dtM search, unknown scheme names), whose NaN
    reports would flood the terminal; Python exceptions still propagate.
    """
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with open(os.devnull, 'w') as devnull:
        os.dup2(devnull.fileno(), 1)
        os.dup2(devnull.fileno(), 2)
    try:
        yield
    finally:
        for fd, copy in zip((1, 2), saved):
            os.dup2(copy, fd)
            os.close(copy)


def _table(rows: list) -> str:
    return '\n'.join(' '.join(str(item) for item in row) for row in rows)


def write_moordyn_input(model: MooringModel, position: np.ndarray, folder: Path,
                        dt: float, scheme: str = 'Euler', title: str = '',
                        wave_kin: int = 7) -> Path:
    """
    Write the MoorDyn v2 input of ``model`` into ``folder``; return the input file's path.

    ``position`` (3,) is the buoy centre G in our world frame (m, e.g. our static
    equilibrium); MoorDyn computes its own static initial state from there.  ``dt`` is
    MoorDyn's time step dtM (s), ``scheme`` its time scheme (``tScheme``) and
    ``wave_kin`` its ``WaveKin`` option: 7, the components of ``wave_frequencies.txt``
    (always written) summed inside MoorDyn, or 1, kinematics set through the API.  Only
    unrotated starts and uniform line properties are supported (all cases here).
    """
    if wave_kin not in WAVE_KINDS:
        raise ValueError(f'WaveKin {wave_kin}: only {sorted(WAVE_KINDS)} are mapped')
    cfg = model.config
    water, buoy = cfg.water, cfg.buoy
    rho, depth = water.density, water.depth
    folder.mkdir(parents=True, exist_ok=True)
    line_types, points, lines = [], [], []
    for k, line in enumerate(cfg.lines, start=1):
        for values in (line.segment_length, line.diameter, line.youngs_modulus,
                       line.mass_per_length, line.damping, line.drag_normal,
                       line.drag_tangential, line.added_mass_normal,
                       line.added_mass_tangential):
            if np.ptp(values) != 0.0:
                raise ValueError(f'line {line.name}: MoorDyn input needs uniform properties')
        length, d = float(line.segment_length[0]), float(line.diameter[0])
        ea = float(line.youngs_modulus[0]) * math.pi * d * d / 4.0
        line_types.append([f'type{k}', repr(d), repr(float(line.mass_per_length[0])),
                           repr(ea), repr(float(line.damping[0]) * length), 0.0,
                           repr(float(line.drag_normal[0])),
                           repr(float(line.added_mass_normal[0])),
                           repr(float(line.drag_tangential[0])),
                           repr(float(line.added_mass_tangential[0]))])
        anchor = np.asarray(line.end_point, dtype=float) - [0.0, 0.0, depth]
        points.append([2 * k - 1, 'Fixed', *map(repr, anchor.tolist()), 0, 0, 0, 0])
        points.append([2 * k, 'Body1', *map(repr, np.asarray(line.attachment).tolist()),
                       0, 0, 0, 0])
        lines.append([k, f'type{k}', 2 * k - 1, 2 * k,
                      repr(float(line.segment_length.sum())), line.masses + 1, '-'])
    if np.any(np.asarray(buoy.orientation)[:3] != 0.0):
        raise ValueError('MoorDyn input: only an unrotated initial buoy is supported')
    ca = float(np.mean(buoy.added_mass)) / (rho * buoy.volume)
    rod_diameter = math.sqrt(4.0 * 0.5 * buoy.volume / (math.pi * ROD_LENGTH))
    half = ROD_LENGTH / 2.0
    rods = []
    for k, axis in enumerate(np.eye(3), start=1):
        rods.append([k, 'buoyrod', 'Body1', *map(repr, (-half * axis).tolist()),
                     *map(repr, (half * axis).tolist()), ROD_SEGMENTS, '-'])
    cda = np.asarray(buoy.drag_coefficient) * np.asarray(buoy.drag_area)
    rot_cda = buoy.rotational_drag_coefficient * buoy.surface_area * buoy.radius**3
    cda_text = '|'.join(repr(float(v)) for v in (*cda, rot_cda, rot_cda, rot_cda))
    g0 = np.asarray(position, dtype=float) - [0.0, 0.0, depth]
    inertia = '|'.join(repr(float(v)) for v in buoy.inertia)
    body = [1, 'Free', *map(repr, g0.tolist()), 0, 0, 0, repr(buoy.mass), 0, inertia,
            repr(-0.5 * buoy.volume), cda_text, 0]
    d_seg = float(cfg.lines[0].diameter[0]) * float(cfg.lines[0].segment_length[0])
    text = '\n'.join([
        '--------------------- MoorDyn Input File ------------------------------------',
        f'{title} (written by bench/moordyn_cases.py)',
        '---------------------- LINE TYPES -------------------------------------------',
        'TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx',
        '(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)',
        _table(line_types),
        '---------------------- ROD TYPES ------------------------------------',
        'TypeName Diam Mass/m Cd Ca CdEnd CaEnd',
        '(name) (m) (kg/m) (-) (-) (-) (-)',
        f'buoyrod {rod_diameter!r} 0.0 0.0 {ca!r} 0.0 0.0',
        '---------------------- BODIES ---------------------------------------',
        'ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG* I* Volume CdA* Ca*',
        '(#) (word) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)',
        _table([body]),
        '---------------------- RODS ----------------------------------------',
        'ID RodType Attachment Xa Ya Za Xb Yb Zb NumSegs RodOutputs',
        '(#) (name) (word/ID) (m) (m) (m) (m) (m) (m) (-) (-)',
        _table(rods),
        '---------------------- POINTS ---------------------------------------',
        'ID Attachment X Y Z Mass Volume CdA Ca',
        '(#) (word/ID) (m) (m) (m) (kg) (m^3) (m^2) (-)',
        _table(points),
        '---------------------- LINES ----------------------------------------',
        'ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs',
        '(#) (name) (ID) (ID) (m) (-) (-)',
        _table(lines),
        '---------------------- OPTIONS -----------------------------------------',
        '0 writeLog',
        f'{float(dt)!r} dtM',
        f'{scheme} tScheme',
        f'{water.gravity!r} g',
        f'{rho!r} rho',
        f'{depth!r} WtrDpth',
        f'{cfg.seabed_stiffness / d_seg!r} kBot',
        '0.0 cBot',
        f'{wave_kin} WaveKin',
        '0 Currents',
        '1 disableOutput',
        '1 disableOutTime',
        '---------------------- OUTPUTS -----------------------------------------',
        'END',
        '------------------------- need this line -------------------------------------',
        ''])
    path = folder / 'lines.txt'
    path.write_text(text)
    (folder / 'wave_frequencies.txt').write_text(wave_frequencies(model))
    return path


def wave_frequencies(model: MooringModel) -> str:
    """
    Return ``wave_frequencies.txt`` of the model's waves: rows omega (rad/s), Re, Im (m), beta.

    Each of our components [H, T, direction, psi] becomes the linear component
    ``(H/2) sin(omega t - k d + arg c)`` with ``arg c = pi/2 - psi``, whose elevation is our
    first-order ``(H/2) cos(k d - omega t + psi)``.  The first row is MoorDyn's omega = 0
    (a zero mean level).
    """
    rows = [[0.0, 0.0, 0.0, 0.0]]
    for height, period, direction, phase in np.asarray(model.config.waves.components):
        amplitude = complex(0.5 * height * math.cos(math.pi / 2 - phase),
                            0.5 * height * math.sin(math.pi / 2 - phase))
        rows.append([2.0 * math.pi / period, amplitude.real, amplitude.imag, direction])
    return _table([[repr(float(v)) for v in row] for row in rows]) + '\n'
