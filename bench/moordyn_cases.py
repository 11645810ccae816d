"""
The benchmark cases of issue #6, for our model and as MoorDyn v2 input built from the same files.

Cases are parameter files (:data:`CASES`): the paper's §10.3 and §11 files in ``config/``
and the scaling series in ``bench/cases/`` ("fine": the 20 m §11 lines cut into 3 x 50 and
8 x 100 masses; "long": the paper's 1.82 m segments on proportionally longer lines, anchor
radius and height scaled).  Every run starts from our static equilibrium
(:func:`start_state`) with the waves on at t = 0.

:func:`write_moordyn_input` writes the MoorDyn v2 input file of a case (with the package's
exporter, :mod:`buoy_mooring_ros.moordyn`) and its ``wave_frequencies.txt``.  The
mapping of our parameters, with the units checked:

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
seabed k_E, c_E (per   ``kBot`` = k_E / (d l) (Pa/m), ``cBot`` = c_E / (d l) (Pa s/m), on
lumped mass)           the d l of each node (0 in these cases)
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
nodes, a rotational added inertia that our buoy does not have (made small by short Rods).
Its structural damping also acts on slack segments: ours does so too here
(:data:`MATCHED`, ``line.<l>.slack_damping``), while the paper's (7.5) damps taut
segments only.
"""
import contextlib
import math
import os
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402
from buoy_mooring_ros.moordyn import write_moordyn  # noqa: E402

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


MATCHED = {'slack_damping': True}
"""Line parameters that make every case the problem MoorDyn solves (:func:`overrides`).

MoorDyn's structural damping acts on slack segments too; ours only while taut, as the
paper's (7.5), unless ``line.<l>.slack_damping`` (since 2026-12-24: until then the
comparison had ours on the paper's convention, docs/benchmarks.md)."""


def matched(lines: list) -> dict:
    """Return the flat overrides of :data:`MATCHED` for every one of the ``lines`` (names)."""
    return {f'line.{line}.{key}': value for line in lines for key, value in MATCHED.items()}


def overrides(name: str) -> dict:
    """Return the flat overrides of :data:`MATCHED` for every line of case ``name``."""
    return matched(parameter_files.load_parameter_file(CASES[name])['lines'])


def load_case(name: str) -> MooringModel:
    """Return our model of case ``name`` (a key of :data:`CASES`), matched (:data:`MATCHED`)."""
    return MooringModel(parameter_files.load_system(CASES[name], overrides(name)))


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


def write_moordyn_input(model: MooringModel, position: np.ndarray, folder: Path,
                        dt: float, scheme: str = 'Euler', title: str = '',
                        wave_kin: int = 7) -> Path:
    """
    Write the MoorDyn v2 input of ``model`` into ``folder``; return the input file's path.

    The package's exporter (:func:`buoy_mooring_ros.moordyn.write_moordyn`, the
    mapping of docs/interface.md, "MoorDyn input files") with the buoy's volume and added
    mass on three Rods (``buoy_rods``, the table above) and the solver options of a run:
    ``dt`` is MoorDyn's time step dtM (s), ``scheme`` its time scheme (``tScheme``) and
    ``wave_kin`` its ``WaveKin`` option: 7, the components of ``wave_frequencies.txt``
    (always written) summed inside MoorDyn, or 1, kinematics set through the API.
    ``position`` (3,) is the buoy centre G in our world frame (m, e.g. our static
    equilibrium); MoorDyn computes its own static initial state from there.  Only
    unrotated starts (all cases here).
    """
    if wave_kin not in WAVE_KINDS:
        raise ValueError(f'WaveKin {wave_kin}: only {sorted(WAVE_KINDS)} are mapped')
    folder.mkdir(parents=True, exist_ok=True)
    options = [('writeLog', 0), ('dtM', float(dt)), ('tScheme', scheme),
               ('WaveKin', wave_kin), ('Currents', 0), ('disableOutput', 1),
               ('disableOutTime', 1)]
    text = write_moordyn(model.config, position, title, options, buoy_rods=True)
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
    return ''.join(' '.join(repr(float(v)) for v in row) + '\n' for row in rows)
