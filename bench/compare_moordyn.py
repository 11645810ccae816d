"""
Side-by-side benchmark of our model against MoorDyn v2 on the same problems (issues #6, #10).

Cases (``--cases``, :data:`moordyn_cases.CASES`): §10.3, §11 and the scaling series of
``bench/cases`` (fine and long, 3 x 50 and 8 x 100 masses).  Both codes start from the
same static equilibrium (ours, :func:`moordyn_cases.start_state`; MoorDyn's own static
solve from our buoy position, :func:`moordyn_runs.static_state`, cached) with the waves at
full height from t = 0 (neither code ramps them in: ``waves.ramp_time`` only blends
changes made at run time, so every window below lies wholly after the ramp), and are
driven from Python in ``--tick`` (0.01 s) coupling steps over the case's window
(:data:`WINDOW`: §11 60 s, so every slack episode of the file's waves is in; 20 s on the
others; ``--seconds`` for all), every tick timed: ours ``integrate.Stepper.advance_to``
(the state it returns is what a node publishes from; the tensions are computed from it
afterwards), MoorDyn ``moordyn.Step`` then the buoy state and every fairlead tension read
back (with ``WaveKin 1`` also the kinematics pushed first).  Each method of ours first
makes an untimed ``--warmup`` run (compilation, caches).  Per case:

1. the reference: our model with DOP853 at rtol = atol = 1e-9 (:data:`REFERENCE`, cached
   in ``build/bench``), or for the scaling series our ROS34PW2 at rtol = atol = 1e-9
   (:data:`STIFF_REFERENCE`: DOP853's steps are held to the axial modes there, hours per
   case; ``bench/reference_check.py`` shows the two agree); accuracy is the RMS over
   ticks and lines of the tension at the buoy end of the lines against it (N), over the
   case's accuracy window (:data:`ACCURACY`: the first 10 s on §11, whose sensitivity
   amplifies any difference of the physics; the whole window on the others), with the
   RMS over the whole window reported beside it;
2. MoorDyn at its best, as a user tuning it would (:mod:`moordyn_runs`): every time
   scheme of ``--schemes`` (default: all of MoorDyn 2.7, the implicit ones with each of
   ``--iterations``; RK4 is always run) with each wave kinematics of ``--wave-kin``: 1,
   our fluid field pushed through the API every tick at MoorDyn's node positions (what a
   ROS node would do), and 7, MoorDyn's own linear waves.  Per configuration the largest
   stable dtM is searched (:func:`moordyn_runs.stable_dt` on :data:`STABILITY_SECONDS`
   trials, stable = within :data:`DEVIATION` of the static tension of our reference),
   then one run over the window is made at ``--safety`` times it, fitted to divide the
   tick, made again with dtM cut by ``--safety`` (:data:`RETRIES` runs in all) if it blows
   up (a tension :data:`DIVERGENCE` times the reference's largest away from it) or covers
   the window less accurately than step 3 asks, as a user tuning it would.  Those runs go by
   decreasing trial speed, and one whose trial ran slower than the fastest accurate
   configuration so far stops at ``--pruned-limit`` wall seconds (a partial window,
   marked; the others at ``--screen-limit``);
3. MoorDyn's own accuracy criterion: per wave kinematics, MoorDyn converged (RK4 at half
   the dtM of its window run) sets what MoorDyn can reach at all against our reference
   (the differences of physics listed in ``moordyn_cases.py``); a configuration is
   accurate when it covers the window and its RMS is within ``--margin`` (10 %) of that
   floor (and, over the whole window, within :data:`RINGING` times MoorDyn converged's).
   MoorDyn's fastest accurate configuration is the fastest of those (MoorDyn converged
   included);
4. ours: the default integrator (``integrator.method`` auto at the schema's default
   ``integrator.rtol`` and ``atol``), and the sweep ``--methods`` x ``--rtols``
   (rtol = atol), best of ``--repeats``, a run stopped at ``--limit`` wall seconds
   counting what it reached;
5. the protocol: ours (auto, default tolerances) and MoorDyn's fastest accurate run in
   turn, ABAB, ``--pairs`` pairs, a new Stepper or MoorDyn instance each run; reported:
   the median over pairs of the ratio of throughputs (ours / MoorDyn, simulated s per
   wall s) with its range, each code's median throughput, and the 1-minute load average
   sampled around every timed run of the case (:class:`report.LoadMonitor`);
6. ours at MoorDyn's accuracy: the fastest run of the sweep that covered the window at an
   RMS no larger than that of MoorDyn's fastest accurate configuration (issue 10: speed
   at an RMS tension error no worse than MoorDyn's), run against it ABAB in the same way
   (:func:`matched`; none where no sweep entry is both faster than the default and that
   accurate);
7. snap loads, where the reference has slack episodes (§11): per snap of the reference
   (a buoy-end tension rising from 0, :mod:`tension_events`) its peak and time of peak,
   and those of ours and of MoorDyn's fastest accurate and converged runs; per run, the
   peak and time errors over all snaps.

Also: the cost per lumped mass of one ``MooringModel.rhs``, the log-log slope of wall
time per simulated second against the number of masses over the scaling series for both
codes (``--plot``: the plot), the JSON of all figures (``--json``) and ``--profile CASE``
(cProfile of our default integrator on that case).  The tables go to stdout and, with
``--markdown PATH``, to that file (:func:`report.write_markdown`, under the run's header:
date, commit, command, cores, load).

Run from the repository root with ``moordyn`` installed: ``make bench`` (add
``BENCH_ARGS='--markdown docs/benchmarks.md'`` to update the docs), or
``python bench/compare_moordyn.py --help``.
"""
import argparse
import cProfile
import hashlib
import json
import math
from pathlib import Path
import pstats
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import moordyn_cases  # noqa: E402
import moordyn_runs  # noqa: E402
import numpy as np  # noqa: E402
import report  # noqa: E402
import tension_events  # noqa: E402
from throughput import rhs_cost  # noqa: E402

from buoy_mooring_ros.model import integrate  # noqa: E402
from buoy_mooring_ros.model import outputs  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

REFERENCE = {'method': 'DOP853', 'rtol': 1e-9, 'atol': 1e-9}
STIFF_REFERENCE = {'method': 'ROS34PW2', 'rtol': 1e-9, 'atol': 1e-9}
SCALING = ('fine_3x50', 'fine_8x100', 'long_3x50', 'long_8x100')
"""The scaling series; their reference is :data:`STIFF_REFERENCE`."""
WINDOW = {'paper_11': 60.0}
"""Simulated seconds per case unless ``--seconds`` is given (others :data:`DEFAULT_WINDOW`):
on §11 the slack episodes of line a1 (one per wave period or two, growing with the period
doubling) cost most of the steps of an adaptive method, so the whole 60 s counts."""
DEFAULT_WINDOW = 20.0
ACCURACY = {'paper_11': 10.0}
"""Simulated seconds from the start over which a run's RMS against the reference is taken
(others: the whole window; ``--accuracy-seconds`` for all).  §11 amplifies any difference
of the physics by about e^(0.12 t): a 0.1 % nudge of the buoy's drag coefficient moves our
converged run by 0.019 N RMS over 5-10 s but 0.48 N over 10-20 s, as much as the default
tolerances' own error there, and MoorDyn converged and ours part from 0.35 N over 0-5 s
to 635 N over 45-60 s (docs/benchmarks.md, "Where fine_8x100's steps go, the slope
remeasured, and §11's sensitivity").  Over 60 s the RMS measures that sensitivity, not
the integration's accuracy; over the first 10 s it measures the accuracy.  Speed is still
timed over the whole window, and every run must still cover it."""
MIN_WINDOW = 20.0       # s: the protocol's shortest window after the waves' ramp
STABILITY_SECONDS = 2.0     # s simulated per trial of the dtM search
DEVIATION = 0.05
"""A trial of the dtM search that leaves our reference tension by more than this fraction
of the static tension is unstable."""
DIVERGENCE = 10.0
"""Over a window run, MoorDyn has blown up where a tension leaves our reference by more
than this multiple of the reference's largest tension over the window; the run stops
there.  A run that did not blow up but rings (a slack-taut limit cycle at its stability
limit) is caught by its RMS (over the accuracy window, and over the whole window by
:data:`RINGING`) and made again at a shorter dtM (:func:`moordyn_window`).  Half
the static tension, the cut until 2026-12-24, decided by the timing of one snap on §11
whether MoorDyn had an accurate configuration at all (two stable codes part by more than
that at a snap: docs/benchmarks.md, "The kinematics' phases inlined")."""
RINGING = 1.5
"""A MoorDyn run is accurate only where its RMS against the reference over the whole window
is at most this multiple of MoorDyn converged's (same waves) as well: the accuracy window
(:data:`ACCURACY`) may end before a run at its stability limit starts to ring.  On §11 the
whole window's RMS is the case's sensitivity (MoorDyn converged 333 N), and the stable
configurations of the runs of 2026-12-24 lay at 0.95-1.15 times it (aca2 at 2 ms 318 N,
at 1.43 ms 384 N: docs/benchmarks.md, "§11 with MoorDyn's window runs cut only where they
blow up"); elsewhere the accuracy window is the whole window, and this is looser than
``--margin``."""
RETRIES = 3                 # window runs at most, dtM cut by --safety before each next one
CONVERGED_SCHEME = 'rk4'
CONVERGED_DIVISOR = 2.0     # MoorDyn converged: RK4 at its window dtM / this
SEARCH_PRUNE = 10.0         # the dtM search stops below best trial speed / this
WARMUP_LIMIT = 5.0          # wall seconds of a warm-up run at most


# --- our model ---------------------------------------------------------------------------

def buoy_tensions(model: MooringModel, times: np.ndarray, states: np.ndarray) -> np.ndarray:
    """Return the tension (N) of the buoy-end segment of every line, (len(times), lines)."""
    return np.array([[line.tensions[0] for line in outputs.snapshot(model, t, y).lines.values()]
                     for t, y in zip(times, states)]).reshape(len(times), -1)


def rms(a: np.ndarray, b: np.ndarray) -> float:
    """Return the RMS of a - b over the rows both have (N)."""
    n = min(len(a), len(b))
    return float(np.sqrt(np.mean((a[:n] - b[:n]) ** 2))) if n else math.nan


def error(case: dict, tensions: np.ndarray, against: np.ndarray = None) -> float:
    """
    Return the RMS (N) of a run's ``tensions`` (rows at ticks[1:]) over the accuracy window.

    Against the case's reference, or the rows of ``against`` (rows at ticks[1:] too).
    """
    rows = case['scored']
    other = case['ref'][1:] if against is None else against
    return rms(tensions[:rows], other[:rows])


def reference(name: str, model: MooringModel, y0: np.ndarray, times: np.ndarray) -> np.ndarray:
    """
    Return the reference tensions at ``times``, cached in build/bench.

    DOP853 at rtol 1e-9 (:data:`REFERENCE`), on the scaling series ROS34PW2 at 1e-9
    (:data:`STIFF_REFERENCE`, stepped tick by tick like every run of ours).  The cache is
    keyed by the method, the case file's text, the model's damping of slack segments
    (:data:`moordyn_cases.MATCHED`), the start state and the times.
    """
    settings = STIFF_REFERENCE if name in SCALING else REFERENCE
    digest = hashlib.sha256(moordyn_cases.CASES[name].read_bytes())
    digest.update(model.layout.slack_damping.tobytes())     # the damping convention
    if settings is STIFF_REFERENCE:
        digest.update(settings['method'].encode())
    digest.update(np.ascontiguousarray(y0, dtype=float).tobytes())
    digest.update(np.ascontiguousarray(times, dtype=float).tobytes())
    path = moordyn_cases.CACHE / f'reference_{name}_{digest.hexdigest()[:16]}.npy'
    if path.exists():
        return np.load(path)
    start = time.perf_counter()
    if settings is STIFF_REFERENCE:
        run = run_ours(model, y0, times, method=settings['method'], rtol=settings['rtol'])
        if run['note']:
            raise RuntimeError(f'{name}: reference run {run["note"]}')
        tensions = buoy_tensions(model, times, run['states'])
    else:
        result = integrate.simulate(model, times[-1], y0, t_eval=times, **settings)
        if result.status != 0:
            raise RuntimeError(f'{name}: reference run failed: {result.message}')
        tensions = buoy_tensions(model, result.t, result.y.T)
    moordyn_cases.CACHE.mkdir(parents=True, exist_ok=True)
    np.save(path, tensions)
    print(f'# {name}: reference run {time.perf_counter() - start:.1f} s wall', flush=True)
    return tensions


def run_ours(model: MooringModel, y0: np.ndarray, ticks: np.ndarray, limit: float = math.inf,
             method: str = None, rtol: float = None) -> dict:
    """
    Advance a new Stepper tick by tick through ``ticks`` (s), timing every ``advance_to``.

    ``method`` and ``rtol`` (= atol) default to the model's configuration.  Stops after
    ``limit`` wall seconds or when the integration fails (``note``).  Returns wall time
    (s), simulated seconds, the per-tick wall times (s), the states at the ticks reached
    (the first is ``y0``), nfev, steps and the resolved method.
    """
    stepper = integrate.Stepper(model, y0, method=method, rtol=rtol, atol=rtol)
    states, tick_walls, note, wall = [y0], [], '', 0.0
    for t in ticks[1:]:
        start = time.perf_counter()
        try:
            states.append(stepper.advance_to(t))
        except RuntimeError as error:
            note = f'failed at {stepper.t:.3g} s: {error}'
            break
        tick_walls.append(time.perf_counter() - start)
        wall += tick_walls[-1]
        if wall > limit:
            break
    return {'wall': wall, 'simulated': len(tick_walls) * (ticks[1] - ticks[0]),
            'tick_walls': tick_walls, 'states': np.array(states), 'nfev': stepper.nfev,
            'steps': stepper.n_steps, 'method': stepper.method, 'note': note}


def warm_up(model: MooringModel, y0: np.ndarray, args, method: str = None) -> None:
    """
    Run ``--warmup`` simulated seconds untimed (compilation and caches of a method).

    At most :data:`WARMUP_LIMIT` wall seconds: an explicit method on stiff lines is slow.
    """
    ticks = np.arange(0.0, args.warmup + 0.5 * args.tick, args.tick)
    if len(ticks) > 1:
        run_ours(model, y0, ticks, WARMUP_LIMIT, method=method)


def ours_figures(case: dict, run: dict, label: str, rtol) -> dict:
    """Return the figures of one run of ours (throughput, accuracy, ticks, snaps)."""
    model, ticks = case['model'], case['ticks']
    n = len(run['states'])
    tensions = buoy_tensions(model, ticks[1:n], run['states'][1:])
    walls = np.array(run['tick_walls']) if run['tick_walls'] else np.array([math.nan])
    return {'label': label, 'method': run['method'], 'rtol': rtol,
            'throughput': run['simulated'] / run['wall'] if run['wall'] else math.nan,
            'simulated': run['simulated'], 'rms': error(case, tensions),
            'rms_window': rms(tensions, case['ref'][1:]),
            'nfev': run['nfev'], 'steps': run['steps'], 'note': run['note'],
            'tick_median': float(np.median(walls)), 'tick_p90': float(np.percentile(walls, 90)),
            'full': run['simulated'] >= 0.999 * case['seconds'], 'tensions': tensions}


def sweep(case: dict, args) -> list:
    """Run our ``--methods`` x ``--rtols`` (best of ``--repeats``); return their figures."""
    out = []
    for method in args.methods:
        solver = None if method == 'auto' else method
        warm_up(case['model'], case['y0'], args, solver)
        for rtol in args.rtols:
            best = None
            for _ in range(args.repeats):
                case['load'].sample()
                run = run_ours(case['model'], case['y0'], case['ticks'], args.limit, solver, rtol)
                case['load'].sample()
                faster = best is None or (run['simulated'] * best['wall']
                                          > best['simulated'] * run['wall'])
                if faster:
                    best = run
                if run['simulated'] < case['seconds'] - 1e-9:
                    break
            figures = ours_figures(case, best, f'{method} {rtol:g}', rtol)
            out.append(figures)
            print(f'# {case["name"]} ours {method} ({figures["method"]}) rtol {rtol:g}: '
                  f'{figures["throughput"]:.3g} s/s over {figures["simulated"]:.3g} s, '
                  f'rms {figures["rms"]:.3g} N {figures["note"]}', flush=True)
    return out


# --- MoorDyn -----------------------------------------------------------------------------

def moordyn_configs(case: dict, args) -> list:
    """
    Check the scheme names and search the stable dtM of each (scheme, WaveKin).

    Returns one dict per configuration: ``scheme``, ``reported`` (MoorDyn's name),
    ``wave_kin``, ``limit`` (s, None if none was stable), ``trial_speed``, ``note``.
    """
    model, ticks = case['model'], case['ticks']
    names = moordyn_runs.expand_schemes(args.schemes, args.iterations)
    if CONVERGED_SCHEME not in names:
        names.insert(0, CONVERGED_SCHEME)
    names.sort(key=lambda name: name != CONVERGED_SCHEME)
    trial_ticks = ticks[:int(round(STABILITY_SECONDS / args.tick)) + 1]
    tolerance = DEVIATION * case['static_max']
    configs, seen, best = [], {}, 0.0
    for scheme in names:
        try:
            reported = moordyn_runs.check_scheme(model, scheme)
        except moordyn_runs.UnknownScheme as error:
            configs.append({'scheme': scheme, 'reported': 'unknown', 'wave_kin': None,
                            'limit': None, 'trial_speed': math.nan, 'note': str(error)})
            continue
        if reported in seen:
            configs.append({'scheme': scheme, 'reported': reported, 'wave_kin': None,
                            'limit': None, 'trial_speed': math.nan,
                            'note': f'the same scheme as {seen[reported]} in this MoorDyn'})
            continue
        seen[reported] = scheme
        previous = None
        for wave_kin in args.wave_kin:
            start = None if previous is None else 2.0 ** 0.5 * previous
            found = moordyn_runs.stable_dt(model, case['position'], scheme, wave_kin,
                                           case['state'], trial_ticks, case['ref'],
                                           tolerance, start, best / SEARCH_PRUNE)
            previous = found['dt'] or previous
            if found['dt'] is not None:
                best = max(best, found['throughput'])
            configs.append({'scheme': scheme, 'reported': reported, 'wave_kin': wave_kin,
                            'limit': found['dt'], 'trial_speed': found['throughput'],
                            'note': found['note']})
            print(f'# {case["name"]} MoorDyn {scheme} WaveKin {wave_kin}: stable dtM '
                  f'{found["dt"]} ({found["trials"]} trials, {found["throughput"]:.3g} '
                  f's/s) {found["note"]}', flush=True)
    return configs


def moordyn_window(case: dict, scheme: str, wave_kin: int, dt: float, limit: float,
                   retries: int = RETRIES, safety: float = 0.8,
                   ceiling: float = math.inf, window_ceiling: float = math.inf) -> dict:
    """
    Run MoorDyn over the case's window at dtM ``dt`` fitted to the tick, cut if it fails.

    A run fails when it blows up (:data:`DIVERGENCE`) or when it covers the window at an
    RMS against the reference above ``ceiling`` over the accuracy window or above
    ``window_ceiling`` over the whole window (N: a run at its stability limit that
    settles into a slack-taut limit cycle, or one too coarse to be accurate); then dtM is
    cut by ``safety`` and the run made again, ``retries`` runs in all.  A run stopped by
    the wall ``limit`` is not made again (a shorter dtM would only be slower).  Returns
    ``dt`` (s, that of the last run), ``wall``, ``simulated``, ``stable``,
    ``throughput`` and ``tensions`` (rows at ticks[1:]).
    """
    tick = float(case['ticks'][1] - case['ticks'][0])
    run = None
    for attempt in range(max(1, retries)):
        if attempt:
            dt *= safety
        dt = moordyn_runs.fit_dt(dt, tick)
        md = moordyn_runs.MoorDynRun(case['model'], case['position'], dt, scheme, wave_kin,
                                     case['state'], case['name'])
        case['load'].sample()
        try:
            with moordyn_cases.quiet_output():
                run = md.run(case['ticks'], limit, case['ref'],
                             DIVERGENCE * case['ref_max'])
        finally:
            md.close()
        case['load'].sample()
        if run['stable'] and not (covers(case, run) and (
                error(case, run['tensions']) > ceiling
                or rms(run['tensions'], case['ref'][1:]) > window_ceiling)):
            break
    run['dt'] = dt
    run['throughput'] = run['simulated'] / run['wall'] if run['wall'] else math.nan
    return run


def covers(case: dict, run: dict) -> bool:
    """Return True when MoorDyn's ``run`` reached the end of the case's window."""
    return run['simulated'] >= 0.999 * case['seconds']


def moordyn_figures(case: dict, config: dict, run: dict, converged: dict) -> dict:
    """Add a window run's figures (throughput, accuracy, snaps) to ``config``."""
    tensions = run['tensions']
    own = converged.get(config['wave_kin'])
    config.update(
        dt=run['dt'], throughput=run['throughput'], simulated=run['simulated'],
        stable=run['stable'], full=run['stable'] and covers(case, run),
        rms=error(case, tensions), rms_window=rms(tensions, case['ref'][1:]),
        rms_converged=error(case, tensions, own['tensions']) if own else math.nan,
        tensions=tensions)
    return config


def measure_moordyn(case: dict, args) -> dict:
    """
    Search, run and judge every MoorDyn configuration of the case.

    Returns ``configs`` (all, with their window figures where run), ``converged`` (per
    WaveKin: the RK4 run at half the dtM) and ``fastest`` (MoorDyn's fastest accurate
    configuration, or None).
    """
    configs = moordyn_configs(case, args)
    runnable = [c for c in configs if c['limit'] is not None]
    runnable.sort(key=lambda c: -c['trial_speed'])
    converged = {}
    for config in runnable:
        if config['scheme'] != CONVERGED_SCHEME or config['wave_kin'] in converged:
            continue
        dt = moordyn_runs.fit_dt(args.safety * config['limit'], args.tick) / CONVERGED_DIVISOR
        run = moordyn_window(case, CONVERGED_SCHEME, config['wave_kin'], dt, math.inf,
                             safety=args.safety)
        converged[config['wave_kin']] = dict(
            run, scheme=CONVERGED_SCHEME, reported=config['reported'],
            rms=error(case, run['tensions']),
            rms_window=rms(run['tensions'], case['ref'][1:]))
        print(f'# {case["name"]} MoorDyn converged (RK4, WaveKin {config["wave_kin"]}, dtM '
              f'{run["dt"]:.3g} s): rms {converged[config["wave_kin"]]["rms"]:.3g} N',
              flush=True)
    fastest = None
    for wave_kin, run in converged.items():
        config = {'scheme': CONVERGED_SCHEME, 'reported': run['reported'], 'wave_kin': wave_kin,
                  'limit': None, 'trial_speed': math.nan, 'converged': True,
                  'note': 'MoorDyn converged: sets the accuracy criterion'}
        moordyn_figures(case, config, run, converged)
        config['accurate'] = config['full']
        configs.append(config)
        if config['accurate'] and (fastest is None
                                   or config['throughput'] > fastest['throughput']):
            fastest = config
    for config in runnable:
        # a configuration whose trial (at its limit dtM) ran slower than the fastest
        # accurate one so far cannot become the fastest: a partial window is enough
        hopeful = fastest is None or config['trial_speed'] > fastest['throughput']
        limit = args.screen_limit if hopeful else args.pruned_limit
        own = converged.get(config['wave_kin'], {})
        floor = own.get('rms', math.nan)
        ceiling = (1.0 + args.margin) * floor if math.isfinite(floor) else math.inf
        window_ceiling = RINGING * own.get('rms_window', math.inf)
        run = moordyn_window(case, config['scheme'], config['wave_kin'],
                             args.safety * config['limit'], limit, safety=args.safety,
                             ceiling=ceiling, window_ceiling=window_ceiling)
        moordyn_figures(case, config, run, converged)
        config['accurate'] = bool(config['full'] and config['rms'] <= ceiling
                                  and config['rms_window'] <= window_ceiling)
        if config['accurate'] and (fastest is None
                                   or config['throughput'] > fastest['throughput']):
            fastest = config
        print(f'# {case["name"]} MoorDyn {config["scheme"]} WaveKin {config["wave_kin"]}: dtM '
              f'{config["dt"]:.3g} s, {config["throughput"]:.3g} s/s over '
              f'{config["simulated"]:.3g} s, rms {config["rms"]:.3g} N (floor {floor:.3g}), '
              f'{"accurate" if config["accurate"] else "not accurate"}', flush=True)
    return {'configs': configs, 'converged': converged, 'fastest': fastest}


# --- one case ----------------------------------------------------------------------------

def window(name: str, args) -> float:
    """Return the simulated seconds of case ``name``."""
    return args.seconds if args.seconds is not None else WINDOW.get(name, DEFAULT_WINDOW)


def add_case_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options that :func:`setup_case` reads: the window, its RMS part, the tick."""
    parser.add_argument('--seconds', type=float, default=None,
                        help='simulated seconds of every case (default: 60 on §11, 20)')
    parser.add_argument('--accuracy-seconds', type=float, default=None,
                        help='simulated seconds from the start over which the RMS against '
                             'the reference is taken (default: 10 on §11, the whole window)')
    parser.add_argument('--tick', type=float, default=0.01, help='coupling step (s)')


def setup_case(name: str, args) -> dict:
    """
    Load case ``name``: model, start state, ticks, reference, MoorDyn's static state.

    ``args`` has the options of :func:`add_case_arguments`.
    """
    model = moordyn_cases.load_case(name)
    y0 = moordyn_cases.start_state(name, model)
    seconds = window(name, args)
    if seconds < MIN_WINDOW:
        print(f"# {name}: window {seconds:g} s, shorter than the protocol's {MIN_WINDOW:g} s",
              flush=True)
    ticks = np.round(np.arange(0.0, seconds + 0.5 * args.tick, args.tick), 9)
    accuracy = min(seconds, args.accuracy_seconds if args.accuracy_seconds is not None
                   else ACCURACY.get(name, seconds))
    ref = reference(name, model, y0, ticks)
    position = outputs.snapshot(model, 0.0, y0).position
    state = moordyn_runs.static_state(model, position, moordyn_cases.CACHE / 'moordyn_state',
                                      name)
    return {'name': name, 'model': model, 'y0': y0, 'seconds': seconds, 'ticks': ticks,
            'accuracy': accuracy, 'scored': int(np.count_nonzero(ticks[1:] <= accuracy + 1e-9)),
            'ref': ref, 'static': ref[0], 'static_max': float(np.max(ref[0])),
            'ref_max': float(np.max(ref)),
            'position': position, 'state': state, 'load': report.LoadMonitor(),
            'lines': [line.name for line in model.config.lines]}


def pairs(case: dict, fastest: dict, args, method: str = None, rtol: float = None,
          label: str = 'auto (default tolerances)') -> dict:
    """
    Run ours and MoorDyn's ``fastest`` in turn, ``--pairs`` times.

    Ours: ``method`` at rtol = atol = ``rtol`` (default: the model's configuration, i.e.
    auto at the default tolerances).  Returns ``ours`` (figures of the first run,
    throughputs of all), ``moordyn`` (throughputs) and ``ratios`` (ours / MoorDyn per pair).
    """
    model, y0, ticks = case['model'], case['y0'], case['ticks']
    warm_up(model, y0, args, method)
    ours, theirs, first = [], [], None
    for _ in range(args.pairs):
        case['load'].sample()
        run = run_ours(model, y0, ticks, method=method, rtol=rtol)
        case['load'].sample()
        first = first or run
        ours.append(run['simulated'] / run['wall'] if run['wall'] else math.nan)
        if fastest is not None:
            md = moordyn_window(case, fastest['scheme'], fastest['wave_kin'], fastest['dt'],
                                math.inf, retries=1)
            theirs.append(md['throughput'])
        print(f'# {case["name"]} pair: ours {ours[-1]:.3g} s/s, MoorDyn '
              f'{theirs[-1] if theirs else math.nan:.3g} s/s', flush=True)
    figures = ours_figures(case, first, label, rtol)
    ratios = [a / b for a, b in zip(ours, theirs)]
    return {'ours': dict(figures, throughputs=ours), 'moordyn': theirs, 'ratios': ratios}


def matched(case: dict, result: dict, args) -> dict:
    """
    Run ours at MoorDyn's accuracy against MoorDyn's fastest accurate, ABAB (item 6).

    The run of ours is the fastest sweep entry that covered the whole window at an RMS over
    the accuracy window at most that of MoorDyn's fastest accurate configuration, if it
    ran faster than the default;
    returns :func:`pairs` of it with ``method`` and ``rtol``, or None.
    """
    fastest, default = result['fastest'], result['headline']['ours']
    if fastest is None:
        return None
    candidates = [f for f in result['sweep'] if f['full'] and f['rms'] <= fastest['rms']
                  and f['throughput'] > default['throughput']]
    if not candidates:
        return None
    best = max(candidates, key=lambda f: f['throughput'])
    method = best['label'].split()[0]
    solver = None if method == 'auto' else method
    out = pairs(case, fastest, args, solver, best['rtol'], best['label'])
    return dict(out, method=best['method'], rtol=best['rtol'])


def case_snaps(case: dict, result: dict) -> dict:
    """Return the reference's snaps and, per run that covered the window, its snaps."""
    times = case['ticks'][1:]
    ref = case['ref'][1:]

    def of(tensions):
        n = len(tensions)
        return tension_events.line_snaps(times[:n], tensions, case['static'], case['lines'])

    runs = {}
    for figures in [result['headline']['ours']] + result['sweep']:
        if figures['full']:
            runs[f'ours {figures["label"]}'] = of(figures['tensions'])
    for config in result['configs']:
        if config.get('full'):
            runs[moordyn_label(config)] = of(config['tensions'])
    return {'reference': of(ref), 'runs': runs}


def bench_case(name: str, args) -> dict:
    """Measure one case; return its results (see the module docstring)."""
    case = setup_case(name, args)
    model = case['model']
    result = {'case': name, 'seconds': case['seconds'], 'accuracy': case['accuracy'],
              'masses': model.n_masses,
              'lines': len(case['lines']), 'rhs_per_mass': rhs_cost(model, case['y0'])
              / model.n_masses, 'method': integrate.resolve_method(model)}
    result.update(measure_moordyn(case, args))
    result['headline'] = pairs(case, result['fastest'], args)
    result['sweep'] = sweep(case, args)
    result['matched'] = matched(case, result, args)
    result['snaps'] = case_snaps(case, result)
    result['load'] = case['load'].summary()
    return result


# --- tables ------------------------------------------------------------------------------

def fmt(value, digits: int = 3) -> str:
    """Return ``value`` with ``digits`` significant digits ('n/a' for None or NaN)."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return 'n/a'
    return f'{value:.{digits}g}'


def median(values: list) -> float:
    """Return the median of ``values`` (NaN if empty)."""
    return float(np.median(values)) if len(values) else math.nan


def moordyn_label(config: dict) -> str:
    """Return 'MoorDyn scheme[ converged], WaveKin k': a MoorDyn run's name in the snaps."""
    converged = ' converged' if config.get('converged') else ''
    return f'MoorDyn {config["scheme"]}{converged}, WaveKin {config["wave_kin"]}'


def config_label(config: dict) -> str:
    """Return 'scheme, WaveKin k, dtM x s' of a MoorDyn configuration."""
    if config is None:
        return 'none accurate'
    return (f'{config["scheme"]}, {moordyn_cases.WAVE_KINDS[config["wave_kin"]]}, dtM '
            f'{fmt(config["dt"])} s')


def headline_table(results: list) -> str:
    """Return the table of the protocol: ours (auto) against MoorDyn's fastest accurate."""
    head = ['case', 'masses', 'window (s)', 'ours: integrator, sim s / wall s (median)',
            'MoorDyn fastest accurate', 'MoorDyn sim s / wall s (median)',
            'ours / MoorDyn: median (range)', 'pairs', 'load average during the case',
            'accuracy window (s)', 'RMS over it (N): ours / MoorDyn / MoorDyn converged',
            'rhs per lumped mass (µs)']
    rows = []
    for res in results:
        line = res['headline']
        ratios = line['ratios']
        spread = f'{fmt(median(ratios))} ({fmt(min(ratios))}-{fmt(max(ratios))})' \
            if ratios else 'n/a'
        fastest = res['fastest']
        floor = res['converged'].get(fastest['wave_kin'], {}).get('rms') if fastest else None
        rows.append([
            res['case'], res['masses'], f'{res["seconds"]:g}',
            f'auto ({res["method"]}), {fmt(median(line["ours"]["throughputs"]))}'
            + ('' if line['ours']['full'] else f' ({fmt(line["ours"]["simulated"])} s)'),
            config_label(fastest), fmt(median(line['moordyn'])), spread, len(ratios) or
            len(line['ours']['throughputs']), res['load'], f'{res["accuracy"]:g}',
            f'{fmt(line["ours"]["rms"])} / {fmt(fastest["rms"]) if fastest else "n/a"} / '
            f'{fmt(floor)}', f'{1e6 * res["rhs_per_mass"]:.2f}'])
    return report.table(head, rows)


def matched_table(results: list) -> str:
    """Return the table of ours at MoorDyn's accuracy against MoorDyn's fastest accurate."""
    head = ['case', 'masses', "ours at MoorDyn's accuracy: integrator, rtol = atol",
            'ours sim s / wall s (median)', 'MoorDyn fastest accurate',
            'MoorDyn sim s / wall s (median)', 'ours / MoorDyn: median (range)', 'pairs',
            'RMS over the accuracy window (N): ours / MoorDyn']
    rows = []
    for res in results:
        line, fastest = res.get('matched'), res['fastest']
        if line is None:
            why = 'no MoorDyn configuration accurate' if fastest is None else \
                'none of the sweep faster than the default at that accuracy'
            rows.append([res['case'], res['masses'], why, '', config_label(fastest), '', '',
                         '', ''])
            continue
        ratios = line['ratios']
        rows.append([
            res['case'], res['masses'], f'{line["ours"]["label"]} ({line["method"]})',
            fmt(median(line['ours']['throughputs'])), config_label(fastest),
            fmt(median(line['moordyn'])),
            f'{fmt(median(ratios))} ({fmt(min(ratios))}-{fmt(max(ratios))})', len(ratios),
            f'{fmt(line["ours"]["rms"])} / {fmt(fastest["rms"])}'])
    return report.table(head, rows)


def moordyn_table(results: list) -> str:
    """Return the table of every MoorDyn configuration tried."""
    head = ['case', 'scheme (MoorDyn reports)', 'waves', 'stable dtM limit (s)', 'dtM run (s)',
            'trial sim s / wall s', 'window sim s / wall s',
            'RMS vs our reference over the accuracy window (N)',
            'RMS vs MoorDyn converged over it (N)', 'RMS vs our reference over the window (N)',
            'accurate', 'note']
    rows = []
    for res in results:
        fastest = res['fastest']
        for config in res['configs']:
            waves = moordyn_cases.WAVE_KINDS.get(config['wave_kin'], 'n/a')
            mark = ' **(fastest accurate)**' if config is fastest else ''
            mark += ' converged' if config.get('converged') else ''
            if 'dt' not in config:
                rows.append([res['case'], f'{config["scheme"]} ({config["reported"]})', waves,
                             fmt(config['limit']), '', fmt(config['trial_speed']), '', '', '',
                             '', 'no', config['note']])
                continue
            partial = '' if config['full'] else f' ({fmt(config["simulated"])} s)'
            rows.append([res['case'], f'{config["scheme"]}{mark} ({config["reported"]})', waves,
                         fmt(config['limit']), fmt(config['dt']), fmt(config['trial_speed']),
                         fmt(config['throughput']) + partial, fmt(config['rms']),
                         fmt(config['rms_converged']), fmt(config['rms_window']),
                         'yes' if config['accurate'] else 'no',
                         config['note'] or ('' if config['stable'] else 'unstable')])
    return report.table(head, rows)


def sweep_table(results: list) -> str:
    """Return the table of our runs: the default, then the sweep."""
    head = ['case', 'run', 'method', 'rtol = atol', 'sim s / wall s',
            'RMS vs reference over the accuracy window (N)',
            'RMS vs reference over the window (N)',
            'steps', 'rhs evaluations', 'tick median / p90 (ms)', 'note']
    rows = []
    for res in results:
        for figures in [res['headline']['ours']] + res['sweep']:
            partial = '' if figures['full'] else f' ({fmt(figures["simulated"])} s)'
            rows.append([res['case'], figures['label'], figures['method'],
                         'default' if figures['rtol'] is None else f'{figures["rtol"]:g}',
                         fmt(figures['throughput']) + partial, fmt(figures['rms']),
                         fmt(figures['rms_window']), figures['steps'], figures['nfev'],
                         f'{1e3 * figures["tick_median"]:.2f} / {1e3 * figures["tick_p90"]:.2f}',
                         figures['note']])
    return report.table(head, rows)


def snap_tables(res: dict) -> str:
    """Return the snap tables of one case (empty if its reference has no snap)."""
    snaps = res['snaps']
    if not snaps['reference']:
        return ''
    summary = []
    for label, run in snaps['runs'].items():
        e = tension_events.snap_errors(snaps['reference'], run)
        summary.append([label, e['snaps'], e['matched'], e['missed'], e['extra'],
                        f'{fmt(e["peak_mean"])} / {fmt(e["peak_max"])}',
                        f'{fmt(1e3 * e["shift_mean"])} / {fmt(1e3 * e["shift_max"])}'])
    fastest = res['fastest']
    shown = ['ours auto (default tolerances)']
    if fastest is not None:
        shown.append(moordyn_label(fastest))
    shown += [moordyn_label(c) for c in res['configs'] if c.get('converged')]
    shown = [label for k, label in enumerate(shown)
             if label in snaps['runs'] and label not in shown[:k]]
    matched = {label: tension_events.match_snaps(snaps['reference'], snaps['runs'][label])
               for label in shown}
    rows = []
    for k, ref in enumerate(snaps['reference']):
        row = [k + 1, ref['line'], f'{ref["rise"]:.2f}', f'{ref["peak"]:.1f} at {ref["at"]:.2f}']
        for label in shown:
            snap = matched[label][k]
            row.append('missed' if snap is None else f'{snap["peak"]:.1f} at {snap["at"]:.2f}')
        rows.append(row)
    return '\n\n'.join([
        f'{res["case"]}: {len(snaps["reference"])} snaps in the reference (a buoy-end '
        f'tension rising from at most {tension_events.SLACK_FRACTION:.0%} of its static '
        f'value to over {tension_events.RELEASE_FRACTION:.0%}; peak = the largest tick '
        f'sample of the taut spell that follows, at most {tension_events.SNAP_WINDOW:g} s; '
        f"snaps of a run matched to the reference's within "
        f'{tension_events.MATCH_TOLERANCE:g} s of the rise).',
        report.table(['run', 'snaps', 'matched', 'missed', 'extra',
                      'peak error mean / max (N)', 'time-of-peak error mean / max (ms)'],
                     summary),
        report.table(['snap', 'line', 'rise (s)', 'reference: peak (N) at (s)', *shown], rows)])


def slope(results: list, figure) -> float:
    """Return the log-log slope of wall per simulated second vs masses over SCALING."""
    points = [(r['masses'], figure(r)) for r in results if r['case'] in SCALING]
    points = [(m, f) for m, f in points if f and math.isfinite(f) and f > 0]
    if len({m for m, _ in points}) < 2:
        return math.nan
    m, f = np.log(np.array(points)).T
    return float(np.polyfit(m, -f, 1)[0])


def ours_speed(res: dict) -> float:
    """Return our median throughput (auto, default tolerances) on a case."""
    return median(res['headline']['ours']['throughputs'])


def moordyn_speed(res: dict) -> float:
    """Return the median throughput of MoorDyn's fastest accurate configuration."""
    return median(res['headline']['moordyn'])


def slopes_line(results: list) -> str:
    """Return the sentence with both codes' scaling slopes."""
    return (f'Log-log slope of wall time per simulated second against the number of masses '
            f'over the scaling series: ours (auto, default tolerances) '
            f'{fmt(slope(results, ours_speed))}, MoorDyn (fastest accurate) '
            f'{fmt(slope(results, moordyn_speed))}.')


def markdown(results: list, head: str, margin: float) -> str:
    """Return the whole report: ``head``, headline, slopes, MoorDyn, ours, snaps."""
    parts = [head,
             "### Ours (auto, default tolerances) against MoorDyn's fastest accurate "
             'configuration, ABAB pairs (ours / MoorDyn > 1: ours faster)',
             headline_table(results), slopes_line(results),
             "### Ours at MoorDyn's accuracy (the fastest of our sweep with an RMS no larger "
             "than MoorDyn's fastest accurate configuration's) against it, ABAB pairs",
             matched_table(results),
             f'### MoorDyn configurations (accurate: covers the whole window, RMS over the '
             f'accuracy window within {margin:.0%} of MoorDyn converged with the same waves, '
             f'and over the whole window within {RINGING:g} times its)',
             moordyn_table(results),
             '### Ours: default and rtol sweep', sweep_table(results)]
    snap_parts = [snap_tables(res) for res in results]
    if any(snap_parts):
        parts += ['### Snap loads'] + [part for part in snap_parts if part]
    return '\n\n'.join(parts) + '\n'


def plot(results: list, path: Path) -> str:
    """Write the log-log scaling plot of both codes; return the slopes sentence."""
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot

    figure, axes = pyplot.subplots(figsize=(6.4, 4.4))
    for label, getter, marker in (('ours (auto, default tolerances)', ours_speed, 'o'),
                                  ('MoorDyn (fastest accurate)', moordyn_speed, 's')):
        pts = sorted((r['masses'], 1.0 / getter(r)) for r in results
                     if getter(r) and math.isfinite(getter(r)))
        if pts:
            axes.loglog(*zip(*pts), marker=marker, linestyle='',
                        label=f'{label}, slope {fmt(slope(results, getter))}')
    for r in results:
        speed = ours_speed(r)
        if speed and math.isfinite(speed):
            axes.annotate(r['case'], (r['masses'], 1.0 / speed), fontsize=7, xytext=(3, 3),
                          textcoords='offset points')
    axes.set_xlabel('number of lumped masses')
    axes.set_ylabel('wall time per simulated second (s)')
    axes.set_title('Cost against size (slopes over the fine and long series)')
    axes.grid(True, which='both', alpha=0.3)
    axes.legend()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    return f'{slopes_line(results)} Plot: {path}'


def profile(name: str, args) -> None:
    """Print the cProfile top entries of our default integrator on case ``name``."""
    model = moordyn_cases.load_case(name)
    y0 = moordyn_cases.start_state(name, model)
    ticks = np.arange(0.0, window(name, args) + 0.5 * args.tick, args.tick)
    warm_up(model, y0, args)
    profiler = cProfile.Profile()
    profiler.enable()
    run_ours(model, y0, ticks)
    profiler.disable()
    pstats.Stats(profiler).sort_stats('tottime').print_stats(15)


def for_json(results: list) -> list:
    """Return the results without the tension series (for the JSON file)."""
    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items() if k not in ('tensions', 'states')}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value
    return strip(results)


def parse(argv=None):
    """Return the command-line options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--cases', nargs='+', default=list(moordyn_cases.CASES),
                        choices=list(moordyn_cases.CASES))
    parser.add_argument('--schemes', nargs='+',
                        default=list(moordyn_runs.EXPLICIT + moordyn_runs.IMPLICIT),
                        help='MoorDyn time schemes (tScheme); a bare implicit name is run '
                             'with each of --iterations; rk4 is always run')
    parser.add_argument('--iterations', nargs='+', type=int,
                        default=list(moordyn_runs.ITERATIONS),
                        help='inner iterations of the implicit schemes')
    parser.add_argument('--wave-kin', nargs='+', type=int, default=[1, 7],
                        choices=sorted(moordyn_cases.WAVE_KINDS),
                        help='MoorDyn wave kinematics: 1 ours pushed each tick, 7 its own')
    parser.add_argument('--methods', nargs='*', default=['ROS34PW2', 'ROS3PW', 'ROS2', 'RK45'],
                        choices=['auto', *integrate.SOLVERS],
                        help='our integrators of the rtol sweep (none: no sweep)')
    parser.add_argument('--rtols', nargs='+', type=float,
                        default=[1e-5, 5e-5, 5e-4, 1e-3, 1.5e-3, 2e-3],
                        help='our rtol (= atol) values of the sweep')
    add_case_arguments(parser)
    parser.add_argument('--warmup', type=float, default=0.5,
                        help='untimed simulated seconds before our first run of a method')
    parser.add_argument('--pairs', type=int, default=3,
                        help="ABAB pairs of ours (auto) and MoorDyn's fastest accurate")
    parser.add_argument('--repeats', type=int, default=1, help='runs per sweep entry')
    parser.add_argument('--limit', type=float, default=15.0,
                        help='wall seconds per run of our sweep')
    parser.add_argument('--screen-limit', type=float, default=600.0,
                        help='wall seconds per MoorDyn window run that may be the fastest')
    parser.add_argument('--pruned-limit', type=float, default=20.0,
                        help='wall seconds per MoorDyn window run that cannot be the fastest '
                             '(its trial slower than the fastest accurate so far)')
    parser.add_argument('--safety', type=float, default=0.8, help='dtM / stable limit')
    parser.add_argument('--margin', type=float, default=0.1,
                        help="accurate: RMS <= (1 + margin) x MoorDyn converged's")
    parser.add_argument('--plot', type=Path, default=None, help='PNG of the scaling')
    parser.add_argument('--markdown', type=Path, default=None,
                        help='also write the tables to this Markdown file')
    parser.add_argument('--json', type=Path, default=moordyn_cases.CACHE / 'compare.json')
    parser.add_argument('--profile', default=None, choices=list(moordyn_cases.CASES),
                        help='print the cProfile of our default integrator on this case')
    args = parser.parse_args(argv)
    if args.pairs < 1:
        parser.error('--pairs must be at least 1')
    if args.accuracy_seconds is not None and not args.accuracy_seconds > 0.0:
        parser.error('--accuracy-seconds must be > 0')
    return args


def main(argv=None) -> None:
    """Run the benchmark and print its tables."""
    args = parse(argv)
    argv = sys.argv[1:] if argv is None else argv
    head = report.header('MoorDyn comparison (bench/compare_moordyn.py)', [sys.argv[0], *argv])
    print(head, flush=True)
    results = []
    for name in args.cases:
        start = time.perf_counter()
        results.append(bench_case(name, args))
        print(f'# {name}: done in {time.perf_counter() - start:.0f} s', flush=True)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(for_json(results), indent=1, default=float))
    text = markdown(results, head, args.margin)
    print(text)
    if args.markdown:
        report.write_markdown(args.markdown, text, 'compare_moordyn.py')
        print(f'# tables written to {args.markdown}')
    if args.plot:
        print(plot(results, args.plot))
    if args.profile:
        profile(args.profile, args)


if __name__ == '__main__':
    main()
