"""
MoorDyn v2 driven from Python as a ROS node would drive it, and tuned as a user would.

* :class:`MoorDynRun`: one MoorDyn instance of a case (input written by
  :func:`moordyn_cases.write_moordyn_input`), started from a saved static state, stepped
  by ``moordyn.Step`` one coupling step (tick) at a time, the buoy state and every
  fairlead tension read back after each tick.  With ``WaveKin 1`` each tick first reads
  the points where MoorDyn wants kinematics (line, rod and point nodes, bodies; MoorDyn's
  frame, z = 0 at the still water level), evaluates our fluid field there
  (``model.fluid.kinematics``: velocity and material acceleration, at the middle of the
  tick) and sets them (``ext_wave_coords`` / ``ext_wave_set`` of the ``cmoordyn``
  extension: the flat-list calls under ``moordyn.ExternalWaveKinSet``); MoorDyn holds
  them over the tick.  That work is inside the timed tick, as it would be in a node.
* the time schemes of the installed MoorDyn (:func:`expand_schemes`, :func:`check_scheme`):
  the ``tScheme`` names of MoorDyn 2.7 (:data:`EXPLICIT`, and :data:`IMPLICIT` with the
  number of inner iterations as a suffix, ``midpoint5``).  MoorDyn 2.7 falls back to RK2
  on a name it does not know, with only a log line, so every name is checked against the
  scheme the instance reports (``cmoordyn.get_tscheme``): a name that does not give its
  own scheme is reported unknown, and one that gives the scheme of an earlier name (the
  ``lab`` names are built as plain Adams-Bashforth in 2.7.2) an alias.
* the largest stable dtM of a scheme (:func:`stable_dt`): short trials (the ticks given,
  2 s in the benchmark) from the tick (implicit schemes) or twice a linear estimate
  (:func:`step_estimate`, explicit ones) down by factors of 2, then refined by factors of
  2^(1/4); a trial is stable while every tension stays within ``tolerance`` of our
  reference.  The search gives up below :data:`FLOOR` times the explicit-Euler estimate,
  or once a trial runs slower than ``slowest`` simulated seconds per wall second (the
  benchmark passes a tenth of the best stable trial so far: such a scheme could not be
  MoorDyn's fastest);
* MoorDyn's static solution (:func:`static_state`), solved once per input and cached.

dtM is always written as a Python float: ``repr`` of a numpy float is
``np.float64(...)``, which MoorDyn does not parse as a number (its steps then never end).

Used by ``bench/compare_moordyn.py``; not a script.
"""
import hashlib
import math
from pathlib import Path
import tempfile
import time

import moordyn_cases
import numpy as np

from buoy_mooring_ros.model.assembly import MooringModel

EXPLICIT = ('rk4', 'rk2', 'heun', 'euler', 'leuler', 'ab2', 'ab3', 'ab4', 'lab2', 'lab3',
            'lab4')
"""MoorDyn 2.7's explicit schemes (``rk3`` and ``ab5``, named in its documentation, are
not built in 2.7.2: they fall back to RK2)."""
IMPLICIT = ('midpoint', 'aca', 'beuler', 'wilson')
"""MoorDyn 2.7's semi-implicit schemes, named with their inner iterations (``aca5``):
midpoint, average constant acceleration (Newmark), backward Euler, Wilson-theta."""
ITERATIONS = (2, 5, 10)
FALLBACK = '2nd order Runge-Kutta'   # what MoorDyn 2.7 reports for an unknown name
FLOOR = 0.25            # the search stops below this fraction of the explicit-Euler estimate


class UnknownScheme(ValueError):
    """MoorDyn did not build the time scheme of a name (it fell back to RK2)."""


def expand_schemes(names: list, iterations: list) -> list:
    """Return ``names`` with each bare implicit name once per number of ``iterations``."""
    out = []
    for name in names:
        if name.lower() in IMPLICIT:
            out += [f'{name.lower()}{n}' for n in iterations]
        else:
            out.append(name.lower())
    return out


def is_implicit(scheme: str) -> bool:
    """Return True for a semi-implicit scheme name (``midpoint5``)."""
    return scheme.rstrip('0123456789') in IMPLICIT


def check_scheme(model: MooringModel, scheme: str) -> str:
    """
    Return the name MoorDyn reports for ``scheme`` (``'4th order Runge-Kutta'``).

    Raises :class:`UnknownScheme` when the instance runs RK2 for another name.
    """
    import cmoordyn
    import moordyn
    with tempfile.TemporaryDirectory(prefix='moordyn_') as folder:
        path = moordyn_cases.write_moordyn_input(model, model_position(model), Path(folder),
                                                 1e-3, scheme, 'scheme check')
        with moordyn_cases.quiet_output():
            system = moordyn.Create(str(path))
            reported = cmoordyn.get_tscheme(system)
            moordyn.Close(system)
    if reported == FALLBACK and scheme != 'rk2':
        raise UnknownScheme(f'MoorDyn does not know tScheme {scheme!r} (runs RK2)')
    return reported


def model_position(model: MooringModel) -> np.ndarray:
    """Return the buoy position of the parameter file (m), for inputs never run."""
    return np.asarray(model.config.buoy.position, dtype=float)


def fit_dt(dt: float, tick: float) -> float:
    """Return the largest dtM <= ``dt`` that divides the tick (MoorDyn's substeps are equal)."""
    return float(tick) / math.ceil(tick / dt - 1e-9)


def step_estimate(model: MooringModel, scheme: str) -> float:
    """
    Return a linear estimate (s) of the largest stable explicit step on the model's lines.

    The stiffest mode is the axial zig-zag of a chain of lumped masses m = mu l joined by
    springs k = EA / l with dampers C^S: omega = 2 sqrt(k / m).  Explicit Euler is stable
    for h < C^S / k on it (lightly damped), RK4 for h < 2.8 / omega.
    """
    estimates = []
    for line in model.config.lines:
        length = float(line.segment_length.min())
        k = float(line.youngs_modulus[0]) * math.pi * float(line.diameter[0])**2 / 4 / length
        m = float(line.mass_per_length[0]) * length
        if scheme.lower() in ('euler', 'leuler'):
            estimates.append(float(line.damping[0]) / k)
        else:
            estimates.append(2.8 / (2.0 * math.sqrt(k / m)))
    return min(estimates)


STATIC_DT = 1e-4        # s: dtM of the instance that makes MoorDyn's static solve


def static_state(model: MooringModel, position: np.ndarray, folder: Path, name: str) -> Path:
    """
    Return a file of MoorDyn's static solution from the buoy ``position`` (m), cached.

    MoorDyn's own static solve (waves off; an instance at :data:`STATIC_DT`, explicit
    Euler); every run then starts from it (``LoadState``) with no static solve of its
    own.  The solve can take minutes on the 8 x 100 cases, so the state is kept in
    ``folder``, keyed by the MoorDyn input it was solved for and MoorDyn's version.
    """
    from importlib import metadata
    import moordyn
    with tempfile.TemporaryDirectory(prefix='moordyn_') as scratch:
        text = moordyn_cases.write_moordyn_input(model, position, Path(scratch), STATIC_DT,
                                                 'euler', 'static solve').read_text()
    digest = hashlib.sha256(text.encode())
    digest.update(metadata.version('moordyn').encode())
    path = Path(folder) / f'{name}_{digest.hexdigest()[:16]}.state'
    if path.exists():
        return path
    start = time.perf_counter()
    run = MoorDynRun(model, position, STATIC_DT, 'euler', 7, title='static solve')
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with moordyn_cases.quiet_stdout():
            moordyn.SaveState(run.system, str(path))
    finally:
        run.close()
    print(f'# {name}: MoorDyn static solve {time.perf_counter() - start:.1f} s wall',
          flush=True)
    return path


class MoorDynRun:
    """
    A MoorDyn instance of one case, written to a temporary folder and initialised.

    ``wave_kin`` is 1 (our field pushed each tick) or 7 (MoorDyn's own).  With ``state``
    (a file of :func:`static_state`) it starts from that state with no static solve
    of its own; otherwise MoorDyn solves its statics from the buoy ``position`` (m).
    """

    def __init__(self, model: MooringModel, position: np.ndarray, dt: float, scheme: str,
                 wave_kin: int, state: Path = None, title: str = '') -> None:
        import cmoordyn
        import moordyn
        self.md, self.cmd = moordyn, cmoordyn
        self.model = model
        self.wave_kin = wave_kin
        self.depth = model.config.water.depth
        self.folder = tempfile.TemporaryDirectory(prefix='moordyn_')
        path = moordyn_cases.write_moordyn_input(model, position, Path(self.folder.name), dt,
                                                 scheme, title, wave_kin)
        with moordyn_cases.quiet_stdout():
            self.system = moordyn.Create(str(path))
            if state is None:
                moordyn.Init(self.system, [], [])
            else:
                moordyn.Init_NoIC(self.system, [], [])
                moordyn.LoadState(self.system, str(state))
            if wave_kin == 1:
                cmoordyn.ext_wave_init(self.system)
        self.body = moordyn.GetBody(self.system, 1)
        self.lines = [moordyn.GetLine(self.system, k + 1) for k in range(len(model.config.lines))]
        self.dt = dt

    def close(self) -> None:
        """Release the MoorDyn instance and its folder."""
        with moordyn_cases.quiet_stdout():
            self.md.Close(self.system)
        self.folder.cleanup()

    def push_waves(self, t0: float, t1: float) -> None:
        """Set our fluid field at MoorDyn's kinematics points, at the middle of [t0, t1]."""
        points = np.reshape(self.cmd.ext_wave_coords(self.system), (-1, 3))
        u, a = self.model.fluid.kinematics(points + [0.0, 0.0, self.depth], 0.5 * (t0 + t1))
        self.cmd.ext_wave_set(self.system, u.ravel().tolist(), a.ravel().tolist(), t0)

    def run(self, ticks: np.ndarray, limit: float = math.inf, reference: np.ndarray = None,
            tolerance: float = math.inf) -> dict:
        """
        Step through ``ticks`` (s, from the start state), timing every tick.

        Returns ``wall`` (s), ``simulated`` (s), ``stable`` and ``tensions`` (N, one row
        per tick after the first, a column per line).  Stops at ``limit`` wall seconds; with
        a ``reference`` (tensions at ``ticks``, N) it stops, ``stable`` False, once a
        tension leaves it by more than ``tolerance`` (N), or when a step fails: an explicit
        step past its limit on these lines mostly ends in a bounded slack-taut limit cycle,
        not in a non-finite state.
        """
        md, system, body, lines = self.md, self.system, self.body, self.lines
        rows, wall, stable = [], 0.0, True
        for k in range(1, len(ticks)):
            start = time.perf_counter()
            try:
                if self.wave_kin == 1:
                    self.push_waves(ticks[k - 1], ticks[k])
                md.Step(system, [], [], ticks[k - 1], ticks[k] - ticks[k - 1])
            except Exception:  # noqa: B902 (MoorDyn raises a bare error on NaN states)
                stable = False
                break
            md.GetBodyState(body)
            row = [md.GetLineFairTen(line) for line in lines]
            wall += time.perf_counter() - start
            rows.append(row)
            if not all(math.isfinite(v) for v in row) or (
                    reference is not None
                    and np.max(np.abs(np.subtract(row, reference[k]))) > tolerance):
                stable = False
                break
            if wall > limit:
                break
        return {'wall': wall, 'simulated': len(rows) * (ticks[1] - ticks[0]),
                'stable': stable, 'tensions': np.array(rows).reshape(-1, len(lines))}


def trial(model, position, dt, scheme, wave_kin, state, ticks, reference, tolerance) -> dict:
    """Return the figures of one quiet run of the dtM search (see :func:`stable_dt`)."""
    run = MoorDynRun(model, position, dt, scheme, wave_kin, state, 'dtM search')
    try:
        with moordyn_cases.quiet_output():
            return run.run(ticks, reference=reference, tolerance=tolerance)
    finally:
        run.close()


def stable_dt(model: MooringModel, position: np.ndarray, scheme: str, wave_kin: int,
              state: Path, ticks: np.ndarray, reference: np.ndarray, tolerance: float,
              start: float = None, slowest: float = 0.0) -> dict:
    """
    Search the largest dtM (s) of ``scheme`` that follows ``reference`` over ``ticks``.

    Tries dtM from ``start`` (default: the tick for implicit schemes, twice
    :func:`step_estimate` for explicit ones) down by factors of 2 until a run stays within
    ``tolerance`` (N) of the ``reference`` tensions, then the three steps of 2^(1/4)
    above the stable one, from the top: the limit is within 19 % above the value found.
    Returns ``dt`` (None if none was found), ``throughput`` of the stable trial
    (simulated s per wall s), ``trials`` and ``note`` (why it stopped).
    """
    tick = float(ticks[1] - ticks[0])
    if start is None:
        start = tick if is_implicit(scheme) else 2.0 * step_estimate(model, scheme)
    dt = min(tick, start)
    floor = FLOOR * step_estimate(model, 'euler')
    trials = 0

    def attempt(dt):
        nonlocal trials
        trials += 1
        run = trial(model, position, dt, scheme, wave_kin, state, ticks, reference, tolerance)
        return run['stable'], (run['simulated'] / run['wall'] if run['wall'] > 0.0
                               else math.inf)

    while dt >= floor:
        stable, speed = attempt(dt)
        if stable:
            break
        if speed < slowest:
            return {'dt': None, 'throughput': speed, 'trials': trials,
                    'note': f'none stable down to {dt:.3g} s, where it runs {speed:.3g} '
                            f'sim s/wall s (search stopped: slower than {slowest:.3g})'}
        dt /= 2.0
    else:
        return {'dt': None, 'throughput': math.nan, 'trials': trials,
                'note': f'none stable down to {floor:.3g} s ({FLOOR:g} x the Euler estimate)'}
    if dt < min(tick, start):
        for power in (0.75, 0.5, 0.25):
            finer, finer_speed = attempt(dt * 2.0 ** power)
            if finer:
                return {'dt': dt * 2.0 ** power, 'throughput': finer_speed,
                        'trials': trials, 'note': ''}
    return {'dt': dt, 'throughput': speed, 'trials': trials, 'note': ''}
