"""
Side-by-side benchmark of our model against MoorDyn v2 on the same problems (issue #6).

For each case of :data:`moordyn_cases.CASES` both codes start from the same static
equilibrium (ours, :func:`moordyn_cases.start_state`; MoorDyn's own static solve from our
buoy position, which lands within 1e-4 N of our tension) with the waves on at t = 0, and
run ``--warmup`` + the case's window (:data:`WINDOW`: 20 s on the paper's cases, 5 s on
the scaling series, or ``--seconds``) driven at a ``--tick`` of 0.01 s from Python.  Only
the ticks after the warm-up are timed and compared:

* ours: an ``integrate.Stepper`` per ``integrator.method`` (``--methods``) and tolerance
  (``--rtols``, rtol = atol; the first is the default of the parameter schema), advanced
  tick by tick as the node does; throughput = simulated s / wall s of the ``advance_to``
  calls, best of ``--repeats`` runs (a run that passes ``--limit`` wall seconds stops
  there and counts what it reached);
* MoorDyn: ``moordyn.Step`` by one tick, then the buoy state and every fairlead tension
  read back, as a node driving it would; per time scheme (``--schemes``) the largest
  stable ``dtM`` is searched on 2 s runs (from twice a linear estimate down by 2^(1/4),
  stable = within 5 % of the static tension of our reference) and the run made at
  ``--safety`` (0.8) times it, best of ``--repeats`` (cut by 0.8 again, up to RETRIES
  times, if it leaves the reference by more than DIVERGENCE = 50 % of the static
  tension);
* accuracy: the RMS over ticks and lines of the tension at the buoy against a reference
  run of our model (DOP853, rtol = atol = 1e-9); for MoorDyn also against MoorDyn itself
  at dtM / 4 (its discretisation error alone: against our model its figure includes the
  differences of physics listed in moordyn_cases.py, linear waves first).

The second table gives, per case, MoorDyn's fastest stable scheme and our fastest run at
an equal or smaller RMS error (:func:`equal_accuracy`), and their ratio: the figure the
issue's targets are about.  Also printed: the cost per lumped mass of one
``MooringModel.rhs`` evaluation, the median
and 90th percentile of our wall time per tick, and (``--plot``) a log-log plot of wall time
per simulated second against the number of masses with the slopes over the scaling
series; ``--profile CASE`` prints the cProfile of our default integrator on that case.

Run from the repository root with ``moordyn`` installed: ``make bench``, or
``python bench/compare_moordyn.py --help``.
"""
import argparse
import cProfile
import hashlib
import json
import math
import os
from pathlib import Path
import pstats
import sys
import tempfile
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import moordyn_cases  # noqa: E402
import numpy as np  # noqa: E402
from throughput import rhs_cost  # noqa: E402

from buoy_mooring_ros.model import integrate  # noqa: E402
from buoy_mooring_ros.model import outputs  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

REFERENCE = {'method': 'DOP853', 'rtol': 1e-9, 'atol': 1e-9}
SCALING = ('fine_3x50', 'fine_8x100', 'long_3x50', 'long_8x100')
STABILITY_SECONDS = 2.0     # s simulated per bisection trial
# A MoorDyn trial of the dtM search that leaves our reference tension by more than this
# fraction of the static tension is unstable.
DEVIATION = 0.05
DIVERGENCE = 0.5
"""Over a timed run, MoorDyn is unstable where a tension leaves our reference by more than
this fraction of the static tension: looser than the search's DEVIATION because over
§11's 20 s the slack episodes part two stable codes by 5-10 % at the snap peaks (as
they part two tight runs of our own, see WINDOW), while an explicit step past its limit
rings at the order of the tension itself."""
WINDOW = {'paper_10_3': 20.0, 'paper_11': 20.0}
"""Timed simulated seconds per case unless ``--seconds`` is given; other cases 5 s.  On §11
the slack episodes of line a1 (one per wave period or two, growing with the period
doubling) cost most of the steps of an adaptive method, and a 5 s window holds only the
first and mildest: measured over 5 s ROS34PW2 at rtol 1e-4 ran 10 sim-s/s, over 20 s 2.2."""
DEFAULT_WINDOW = 5.0        # s: taut lines in steady waves (the scaling series)
RETRIES = 3                 # times dtM is cut by --safety when the full run is unstable


def buoy_tensions(model: MooringModel, times: np.ndarray, states: np.ndarray) -> np.ndarray:
    """Return the tension (N) of the first segment of every line, shape (len(times), lines)."""
    return np.array([[line.tensions[0] for line in outputs.snapshot(model, t, y).lines.values()]
                     for t, y in zip(times, states)])


def rms(a: np.ndarray, b: np.ndarray) -> float:
    """Return the RMS of a - b over the rows both have (N)."""
    n = min(len(a), len(b))
    return float(np.sqrt(np.mean((a[:n] - b[:n]) ** 2))) if n else math.nan


def reference(name: str, model: MooringModel, y0: np.ndarray, times: np.ndarray) -> np.ndarray:
    """
    Return the reference tensions at ``times`` (DOP853, rtol 1e-9), cached in build/bench.

    The cache is keyed by the case file's text, the start state and the times.
    """
    digest = hashlib.sha256(moordyn_cases.CASES[name].read_bytes())
    digest.update(np.ascontiguousarray(y0, dtype=float).tobytes())
    digest.update(np.ascontiguousarray(times, dtype=float).tobytes())
    path = moordyn_cases.CACHE / f'reference_{name}_{digest.hexdigest()[:16]}.npy'
    if path.exists():
        return np.load(path)
    start = time.perf_counter()
    result = integrate.simulate(model, times[-1], y0, t_eval=times, **REFERENCE)
    if result.status != 0:
        raise RuntimeError(f'{name}: reference run failed: {result.message}')
    tensions = buoy_tensions(model, result.t, result.y.T)
    moordyn_cases.CACHE.mkdir(parents=True, exist_ok=True)
    np.save(path, tensions)
    print(f'# {name}: reference run {time.perf_counter() - start:.1f} s wall', flush=True)
    return tensions


def run_ours(model: MooringModel, y0: np.ndarray, method: str, ticks: np.ndarray,
             warmup: int, limit: float, rtol: float = None) -> dict:
    """
    Advance a Stepper through ``ticks`` (s); time the ticks after index ``warmup``.

    ``rtol`` (= atol) defaults to the model's.  Stops once the timed part passes ``limit``
    wall seconds.  Returns wall time (s),
    simulated seconds timed, the per-tick wall times (s), the states reached, nfev, steps.
    """
    stepper = integrate.Stepper(model, y0, method=method, rtol=rtol, atol=rtol)
    states, tick_walls = [y0], []
    wall = 0.0
    for k, t in enumerate(ticks[1:], start=1):
        start = time.perf_counter()
        states.append(stepper.advance_to(t))
        elapsed = time.perf_counter() - start
        if k > warmup:
            wall += elapsed
            tick_walls.append(elapsed)
            if wall > limit:
                break
    return {'wall': wall, 'simulated': len(tick_walls) * (ticks[1] - ticks[0]),
            'tick_walls': tick_walls, 'states': np.array(states), 'nfev': stepper.nfev,
            'steps': stepper.n_steps}


class MoorDynRun:
    """
    A MoorDyn instance of one case, written to a temporary folder and initialised.

    With ``state`` (a file of ``moordyn.SaveState``) it starts from that state with no
    static solve of its own (MoorDyn's static solve can take minutes at some dtM);
    otherwise MoorDyn solves its statics from the buoy ``position`` (m, our world frame).
    """

    def __init__(self, model: MooringModel, position: np.ndarray, dt: float, scheme: str,
                 title: str, state: Path = None) -> None:
        import moordyn
        self.md = moordyn
        self.folder = tempfile.TemporaryDirectory(prefix='moordyn_')
        path = moordyn_cases.write_moordyn_input(model, position, Path(self.folder.name), dt,
                                                 scheme, title)
        with moordyn_cases.quiet_stdout():
            self.system = moordyn.Create(str(path))
            if state is None:
                moordyn.Init(self.system, [], [])
            else:
                moordyn.Init_NoIC(self.system, [], [])
                moordyn.LoadState(self.system, str(state))
        self.body = moordyn.GetBody(self.system, 1)
        self.lines = [moordyn.GetLine(self.system, k + 1) for k in range(len(model.config.lines))]
        self.dt = dt

    def close(self) -> None:
        """Release the MoorDyn instance and its folder."""
        with moordyn_cases.quiet_stdout():
            self.md.Close(self.system)
        self.folder.cleanup()

    def run(self, ticks: np.ndarray, warmup: int, limit: float = math.inf,
            reference: np.ndarray = None, tolerance: float = math.inf) -> dict:
        """
        Step through ``ticks`` (s), reading the buoy state and the fairlead tensions each tick.

        Times the ticks after index ``warmup`` and stops at ``limit`` wall seconds.  With a
        ``reference`` (tensions at ``ticks``, N) the run stops, ``stable`` False, once a
        tension leaves it by more than ``tolerance`` (N), or when the step fails: an
        explicit step past its limit on these lines mostly ends in a bounded slack-taut
        limit cycle, not in a non-finite state.
        """
        md, system, body, lines = self.md, self.system, self.body, self.lines
        tensions = [[md.GetLineFairTen(line) for line in lines]]
        wall, stable, timed = 0.0, True, 0
        for k in range(1, len(ticks)):
            start = time.perf_counter()
            try:
                md.Step(system, [], [], ticks[k - 1], ticks[k] - ticks[k - 1])
            except Exception:  # noqa: B902 (MoorDyn raises a bare error on NaN states)
                stable = False
                break
            md.GetBodyState(body)
            row = [md.GetLineFairTen(line) for line in lines]
            elapsed = time.perf_counter() - start
            tensions.append(row)
            if not all(math.isfinite(v) for v in row) or (
                    reference is not None
                    and np.max(np.abs(np.subtract(row, reference[k]))) > tolerance):
                stable = False
                break
            if k > warmup:
                wall += elapsed
                timed += 1
                if wall > limit:
                    break
        return {'wall': wall, 'simulated': timed * (ticks[1] - ticks[0]), 'stable': stable,
                'tensions': np.array(tensions)}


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
        if scheme == 'Euler':
            estimates.append(float(line.damping[0]) / k)
        else:
            estimates.append(2.8 / (2.0 * math.sqrt(k / m)))
    return min(estimates)


def stable_dt(model, position, scheme, name, ticks, reference, tolerance, state) -> float:
    """
    Return the largest dtM (s) of ``scheme`` that follows ``reference`` over ``ticks``.

    Tries dtM from twice :func:`step_estimate` down by factors of 2^(1/4) until a run
    stays within ``tolerance`` (N) of the ``reference`` tensions (so the limit is within
    19 % above the value returned); starting near the limit keeps the failing trials
    from diverging to non-finite states, on which a MoorDyn step can hang.
    """
    dt = min(ticks[1] - ticks[0], 2.0 * step_estimate(model, scheme))
    while dt > 1e-7:
        run = MoorDynRun(model, position, dt, scheme, name, state)
        try:
            with moordyn_cases.quiet_stdout():
                stable = run.run(ticks, 0, reference=reference, tolerance=tolerance)['stable']
        finally:
            run.close()
        if stable:
            return dt
        dt /= 2.0 ** 0.25
    raise RuntimeError(f'{name}: MoorDyn {scheme} unstable down to 1e-7 s')


def window(name: str, args) -> float:
    """Return the timed simulated seconds of case ``name``."""
    return args.seconds if args.seconds is not None else WINDOW.get(name, DEFAULT_WINDOW)


def bench_case(name: str, args) -> dict:
    """Measure one case: our methods, MoorDyn's schemes, accuracy; return the results."""
    model = moordyn_cases.load_case(name)
    y0 = moordyn_cases.start_state(name, model)
    position = outputs.snapshot(model, 0.0, y0).position
    seconds = window(name, args)
    ticks = np.round(np.arange(0.0, args.warmup + seconds + 0.5 * args.tick, args.tick), 9)
    warmup = int(round(args.warmup / args.tick))
    full_ref = reference(name, model, y0, ticks)
    ref = full_ref[warmup:]
    static = float(np.max(full_ref[0]))
    result = {'case': name, 'seconds': seconds, 'masses': model.n_masses,
              'lines': len(model.config.lines),
              'rhs_per_mass': rhs_cost(model, y0) / model.n_masses, 'ours': {}, 'moordyn': {}}
    for method in args.methods:
        for rtol in args.rtols:
            best = None
            for _ in range(args.repeats):
                run = run_ours(model, y0, method, ticks, warmup, args.limit, rtol)
                if best is None or (run['simulated'] / run['wall']
                                    > best['simulated'] / best['wall']):
                    best = run
                if run['simulated'] < seconds - 1e-9:
                    break
            n = len(best['states'])
            tensions = buoy_tensions(model, ticks[warmup:n], best['states'][warmup:])
            walls = np.array(best['tick_walls'])
            figures = {
                'method': method, 'rtol': rtol,
                'throughput': best['simulated'] / best['wall'],
                'simulated': best['simulated'], 'rms': rms(tensions, ref),
                'nfev': best['nfev'], 'steps': best['steps'],
                'tick_median': float(np.median(walls)),
                'tick_p90': float(np.percentile(walls, 90))}
            result['ours'][f'{method} {rtol:g}'] = figures
            print(f'# {name} ours {method} rtol {rtol:g}: {figures["throughput"]:.3g} s/s, '
                  f'rms {figures["rms"]:.3g} N', flush=True)
    tolerance = DEVIATION * static
    trial_ticks = ticks[:int(round(STABILITY_SECONDS / args.tick)) + 1]
    # MoorDyn's static solve once (at a small dtM); every MoorDyn run starts from it.
    static_run = MoorDynRun(model, position, 1e-4, 'Euler', name)
    state = Path(static_run.folder.name) / 'static.state'
    with moordyn_cases.quiet_stdout():
        static_run.md.SaveState(static_run.system, str(state))
    for scheme in args.schemes:
        limit_dt = stable_dt(model, position, scheme, name, trial_ticks, full_ref, tolerance,
                             state)
        dt = args.safety * limit_dt
        for _ in range(RETRIES):
            # MoorDyn cuts each coupling step into equal steps no longer than dtM.
            dt = args.tick / math.ceil(args.tick / dt - 1e-9)
            best = None
            for _ in range(args.repeats):
                md = MoorDynRun(model, position, dt, scheme, name, state)
                run = md.run(ticks, warmup, args.limit, full_ref, DIVERGENCE * static)
                md.close()
                if best is None or (run['simulated'] / max(run['wall'], 1e-12)
                                    > best['simulated'] / max(best['wall'], 1e-12)):
                    best = run
                if not run['stable'] or run['simulated'] < seconds - 1e-9:
                    break
            if best['stable']:
                break
            dt *= args.safety
        best['dt'] = dt
        fine = MoorDynRun(model, position, best['dt'] / 4.0, scheme, name, state)
        self_ref = fine.run(ticks, warmup, 4.0 * args.limit)['tensions'][warmup:]
        fine.close()
        tensions = best['tensions'][warmup:]
        result['moordyn'][scheme] = {
            'throughput': best['simulated'] / best['wall'] if best['wall'] else math.nan,
            'simulated': best['simulated'], 'stable': best['stable'], 'dt_limit': limit_dt,
            'dt': best['dt'], 'rms': rms(tensions, ref), 'rms_self': rms(tensions, self_ref)}
        print(f'# {name} MoorDyn {scheme}: dtM {best["dt"]:.3g} s (limit {limit_dt:.3g}), '
              f'{result["moordyn"][scheme]["throughput"]:.3g} s/s, '
              f'rms {result["moordyn"][scheme]["rms"]:.3g} N, '
              f'self {result["moordyn"][scheme]["rms_self"]:.3g} N', flush=True)
    static_run.close()
    return result


def fastest_moordyn(result: dict) -> tuple:
    """Return (scheme, figures) of MoorDyn's fastest stable scheme on a case."""
    runs = [(s, r) for s, r in result['moordyn'].items() if r['stable']]
    return max(runs, key=lambda item: item[1]['throughput']) if runs else (None, None)


def equal_accuracy(result: dict) -> tuple:
    """
    Return (key, figures) of our fastest run at least as accurate as MoorDyn's fastest.

    Accuracy is the RMS tension error against our reference; (None, None) when no run of
    ours is that accurate or MoorDyn has no stable run.
    """
    _, md = fastest_moordyn(result)
    if md is None:
        return None, None
    runs = [(k, r) for k, r in result['ours'].items()
            if r['rms'] <= md['rms'] and r['simulated'] >= 0.999 * result['seconds']]
    return max(runs, key=lambda item: item[1]['throughput']) if runs else (None, None)


def table(results: list) -> str:
    """Return the results as Markdown tables."""
    head = ('| case | masses | code | integrator | rtol or dt (s) | sim s / wall s '
            '| ours / MoorDyn | RMS vs reference (N) | RMS vs self at dt/4 (N) '
            '| tick median / p90 (ms) |')
    rows = [head, '|' + '---|' * 10]
    for res in results:
        scheme, md = fastest_moordyn(res)
        for ours in res['ours'].values():
            ratio = ours['throughput'] / md['throughput'] if md else math.nan
            partial = '' if ours['simulated'] >= 0.999 * res['seconds'] else \
                f' ({ours["simulated"]:.2g} s)'
            rows.append(f'| {res["case"]} | {res["masses"]} | ours | {ours["method"]} '
                        f'| {ours["rtol"]:g} | {ours["throughput"]:.3g}{partial} '
                        f'| {ratio:.2f} | {ours["rms"]:.3g} | '
                        f'| {1e3 * ours["tick_median"]:.2f} / {1e3 * ours["tick_p90"]:.2f} |')
        for name, run in res['moordyn'].items():
            mark = ' (fastest)' if name == scheme else ''
            rows.append(f'| {res["case"]} | {res["masses"]} | MoorDyn | {name}{mark} '
                        f'| {run["dt"]:.3g} (limit {run["dt_limit"]:.3g}) '
                        f'| {run["throughput"]:.3g} | | {run["rms"]:.3g} '
                        f'| {run["rms_self"]:.3g} | |')
    rows += ['', '| case | timed s | MoorDyn fastest: sim s / wall s, RMS (N) '
                 '| ours fastest at equal or better RMS | sim s / wall s, RMS (N) '
                 '| ours / MoorDyn | rhs per lumped mass (µs) |',
             '|' + '---|' * 7]
    for res in results:
        scheme, md = fastest_moordyn(res)
        key, ours = equal_accuracy(res)
        theirs = f'{scheme} {md["throughput"]:.3g}, {md["rms"]:.3g}' if md else 'none stable'
        mine = (f'| {key} | {ours["throughput"]:.3g}, {ours["rms"]:.3g} '
                f'| {ours["throughput"] / md["throughput"]:.2f}' if ours else '| none | | ')
        rows.append(f'| {res["case"]} | {res["seconds"]:g} | {theirs} {mine} '
                    f'| {1e6 * res["rhs_per_mass"]:.2f} |')
    return '\n'.join(rows)


def slope(results: list, figure) -> float:
    """Return the log-log slope of wall per simulated second vs masses over SCALING."""
    points = [(r['masses'], figure(r)) for r in results if r['case'] in SCALING]
    points = [(m, f) for m, f in points if f and math.isfinite(f) and f > 0]
    if len(points) < 2:
        return math.nan
    m, f = np.log(np.array(points)).T
    return float(np.polyfit(m, -f, 1)[0])


def plot(results: list, path: Path, method: str) -> str:
    """Write the log-log scaling plot of our run ``method`` ('ROS34PW2 5e-05'); return slopes."""
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot

    def ours(r):
        return r['ours'].get(method, {}).get('throughput')

    def theirs(r):
        return (fastest_moordyn(r)[1] or {}).get('throughput')

    figure, axes = pyplot.subplots(figsize=(6.4, 4.4))
    for label, getter, marker in ((f'ours ({method})', ours, 'o'),
                                  ('MoorDyn (fastest scheme)', theirs, 's')):
        pts = sorted((r['masses'], 1.0 / getter(r)) for r in results if getter(r))
        k = slope(results, getter)
        axes.loglog(*zip(*pts), marker=marker, linestyle='', label=f'{label}, slope {k:.2f}')
    for r in results:
        axes.annotate(r['case'], (r['masses'], 1.0 / (ours(r) or 1.0)), fontsize=7,
                      xytext=(3, 3), textcoords='offset points')
    axes.set_xlabel('number of lumped masses')
    axes.set_ylabel('wall time per simulated second (s)')
    axes.set_title('Cost against size (slopes over the fine and long series)')
    axes.grid(True, which='both', alpha=0.3)
    axes.legend()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    return (f'slope ours ({method}) {slope(results, ours):.2f}, '
            f'MoorDyn {slope(results, theirs):.2f}; plot {path}')


def profile(name: str, method: str, seconds: float, tick: float) -> None:
    """Print the cProfile top entries of our ``method`` on case ``name``."""
    model = moordyn_cases.load_case(name)
    y0 = moordyn_cases.start_state(name, model)
    ticks = np.arange(0.0, seconds + 0.5 * tick, tick)
    profiler = cProfile.Profile()
    profiler.enable()
    run_ours(model, y0, method, ticks, 0, math.inf)
    profiler.disable()
    pstats.Stats(profiler).sort_stats('tottime').print_stats(15)


def parse(argv=None):
    """Return the command-line options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--cases', nargs='+', default=list(moordyn_cases.CASES),
                        choices=list(moordyn_cases.CASES))
    parser.add_argument('--methods', nargs='+', default=['ROS34PW2', 'ROS2', 'RK45'],
                        choices=list(integrate.SOLVERS))
    parser.add_argument('--schemes', nargs='+', default=['Euler', 'RK4'],
                        help='MoorDyn time schemes (tScheme)')
    parser.add_argument('--warmup', type=float, default=1.0, help='untimed seconds first')
    parser.add_argument('--rtols', nargs='+', type=float, default=[5e-5, 1e-5, 5e-4],
                        help='our rtol (= atol) values; the first one is plotted')
    parser.add_argument('--seconds', type=float, default=None,
                        help='timed simulated seconds (default: 20 on the paper cases, 5)')
    parser.add_argument('--tick', type=float, default=0.01, help='coupling step (s)')
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--limit', type=float, default=15.0, help='wall seconds per run')
    parser.add_argument('--safety', type=float, default=0.8, help='dtM / stable limit')
    parser.add_argument('--plot', type=Path, default=None, help='PNG of the scaling')
    parser.add_argument('--json', type=Path, default=moordyn_cases.CACHE / 'compare.json')
    parser.add_argument('--profile', default=None, choices=list(moordyn_cases.CASES),
                        help='print the cProfile of the first method on this case, over '
                             'its whole window')
    return parser.parse_args(argv)


def main(argv=None) -> None:
    """Run the benchmark and print its table."""
    args = parse(argv)
    print(f'# load average {os.getloadavg()}, {os.cpu_count()} cores', flush=True)
    results = [bench_case(name, args) for name in args.cases]
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(results, indent=1, default=float))
    print(table(results))
    if args.plot:
        print(plot(results, args.plot, f'{args.methods[0]} {args.rtols[0]:g}'))
    if args.profile:
        profile(args.profile, args.methods[0], args.warmup + window(args.profile, args),
                args.tick)


if __name__ == '__main__':
    main()
