"""
Dynamics against MoorDyn itself: two exported files driven by the same prescribed surge.

Cases (:data:`CASES`): ``taut``, config/default.yaml (three taut 20 m lines; the buoy made
prescribed at its free static equilibrium) and ``seabed``, config/chain_catenary_vessel.yaml
(three 410 m chains, about 60 % on the seabed, hung from a prescribed vessel).  Both in a
calm sea (waves and current off): the one disturbance is the buoy's prescribed surge
x_0 + A (1 - cos(2 pi t / T)) (``buoy.prescribed.amplitude`` and ``period``, set per case),
which both codes take the same way: a kinematic fairlead motion, no fluid model involved
at the buoy.  Per case and per factor of the masses per line (``line.<l>.masses`` and
every ``section.<s>.segments`` multiplied):

1. ours: :class:`buoy_mooring_ros.simulation.Simulation` of the file (its static solve
   with the buoy held, then the harmonic motion from the parameters), recorded every
   ``--tick`` (0.02 s);
2. MoorDyn 2.7.2: the same system exported (the package's ``write_moordyn``, reached
   from :mod:`buoy_mooring_ros.moordyn`) with the buoy a Coupled body, MoorDyn's IC of
   ``moordyn_statics.IC_OPTIONS`` (dynamic relaxation with the body held at our G), then
   ``moordyn.Step`` one tick at a time with the body at the motion's position at the start
   of the tick and the chord velocity over the tick (MoorDyn moves a Coupled body
   linearly from the given position at the given velocity, so it is on the motion at
   every tick), tScheme RK2 at dtM :data:`DT_FRACTION` of the linear RK2 limit
   (:func:`moordyn_runs.step_estimate`, as the statics);
3. per line the tension of the segment at the buoy end (ours: the first segment's,
   ``outputs.snapshot``; MoorDyn: ``GetLineFairTen`` of the line's top piece), the
   history at a few times and the RMS difference over the run, of T and of the change
   T - T(0) (which takes out the static offset of the two ICs), both relative to the
   range of our T over the run.  The largest distance of each code's buoy from the
   motion at the ticks is printed as a check of the coupling.

Ours damps slack segments as MoorDyn does (``moordyn_cases.MATCHED``; ``--paper-damping``:
taut ones only, the paper's (7.5) and the files' own).

Run: ``PYTHONPATH=$PWD .venv/bin/python bench/moordyn_dynamics.py [--cases taut seabed]
[--factors 1 2 4]`` (default factors per case, :data:`CASES`).  Prints Markdown.
"""
import argparse
import math
from pathlib import Path
import sys
import tempfile
import time

import moordyn_cases
import moordyn_runs
import moordyn_statics
import numpy as np
import report

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros import simulation  # noqa: E402
from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.interface import parameters  # noqa: E402
from buoy_mooring_ros.model import equilibrium, outputs, prescribed  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402
from buoy_mooring_ros.model.system import SystemConfig  # noqa: E402
from buoy_mooring_ros.moordyn import pieces, write_moordyn  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CALM = {'waves.components': [], 'current': [0.0, 0.0, 0.0]}
CASES = {
    'taut': {'file': ROOT / 'config' / 'default.yaml', 'free_start': True,
             'set': {**CALM, 'buoy.motion': 'prescribed',
                     'buoy.prescribed.amplitude': [0.1, 0.0, 0.0],
                     'buoy.prescribed.period': 2.5},
             'seconds': 20.0, 'factors': (1, 2, 4)},
    'seabed': {'file': ROOT / 'config' / 'chain_catenary_vessel.yaml', 'free_start': False,
               'set': {**CALM, 'buoy.prescribed.amplitude': [1.0, 0.0, 0.0],
                       'buoy.prescribed.period': 20.0},
               'seconds': 30.0, 'factors': (0.5, 1, 2)},
}
"""The two cases: file, overrides, simulated seconds and mass factors.  ``taut``: 0.1 m
surge amplitude (0.2 m peak to peak) at 2.5 s keeps every line taut (static 811 N, E A
50 kN on 20 m: about +-130 N per 0.1 m of stretch); ``seabed``: 1 m at 20 s, the vessel at
up to 0.31 m/s.  The seabed factors stop at 2 (80 masses): MoorDyn's IC of 160 masses
would take about 3 min (16 x the 11 s of 40)."""
DT_FRACTION = 0.25      # of the RK2 estimate, as moordyn_statics (0.5 ends in a limit cycle)
SHOWN = 7               # history rows printed per case


def flat_params(case: dict, factor: float, matched: bool = True) -> dict:
    """
    Return the flat parameters of ``case`` with the masses per line times ``factor``.

    ``matched``: every line with ``moordyn_cases.MATCHED`` (MoorDyn's damping of slack
    segments), else the file's own (the paper's convention).
    """
    flat = parameter_files.load_parameter_files([case['file']], 'buoy_mooring',
                                                ros_rules=True)
    flat.update(case['set'])
    if matched:
        flat.update(moordyn_cases.matched(flat['lines']))
    for key in list(flat):
        if key.startswith('line.') and key.endswith(('.masses', '.segments')):
            scaled = flat[key] * factor
            if scaled != int(scaled):
                raise ValueError(f'{key}: {flat[key]} x {factor} is not a whole number')
            flat[key] = int(scaled)
    if case['free_start']:          # hold the buoy where it rests when free
        free = MooringModel(parameters.from_params({**flat, 'buoy.motion': 'free'}))
        position = outputs.snapshot(free, 0.0, equilibrium.solve(free).state).position
        flat['buoy.position'] = [float(v) for v in position]
    return flat


def run_ours(system: SystemConfig, ticks: np.ndarray) -> dict:
    """Return our buoy-end tensions (N, tick x line) and buoy positions (m) at ``ticks``."""
    start = time.perf_counter()
    sim = simulation.Simulation(system)
    pose = sim.buoy_pose()
    snaps = [sim.snapshot()] + [sim.advance(float(t)) for t in ticks[1:]]
    return {'tensions': np.array([[line.tensions[0] for line in snap.lines.values()]
                                  for snap in snaps]),
            'positions': np.array([snap.position for snap in snaps]),
            'start': pose, 'wall': time.perf_counter() - start}


def run_moordyn(system: SystemConfig, motion: prescribed.HarmonicMotion,
                ticks: np.ndarray, dt: float) -> dict:
    """
    Return MoorDyn's buoy-end tensions (N) and body positions (m, our frame) at ``ticks``.

    The system exported with the body Coupled at the motion's start, MoorDyn's IC
    (:data:`moordyn_statics.IC_OPTIONS`) there, then one ``Step`` per tick.
    """
    import moordyn
    shift = np.array([0.0, 0.0, system.water.depth])

    def dofs(t):
        return [*(motion.sample(t).position - shift).tolist(), 0.0, 0.0, 0.0]

    start = time.perf_counter()
    text = write_moordyn(system, motion.start.position, 'moordyn_dynamics', [
        *moordyn_statics.IC_OPTIONS, ('dtM', float(dt)), ('tScheme', 'RK2')])
    with tempfile.TemporaryDirectory(prefix='moordyn_') as folder:
        path = Path(folder) / 'lines.txt'
        path.write_text(text)
        with moordyn_cases.quiet_stdout():
            md = moordyn.Create(str(path))
            try:
                moordyn.Init(md, dofs(0.0), [0.0] * 6)
                top, lines = 0, []
                for line in system.lines:
                    top += len(pieces(line))
                    lines.append(moordyn.GetLine(md, top))
                body = moordyn.GetBody(md, 1)
                tensions = [[moordyn.GetLineFairTen(line) for line in lines]]
                positions = [moordyn.GetBodyState(body)[0][:3]]
                for t0, t1 in zip(ticks[:-1], ticks[1:]):
                    x0, x1 = dofs(float(t0)), dofs(float(t1))
                    velocity = [(b - a) / (t1 - t0) for a, b in zip(x0, x1)]
                    moordyn.Step(md, x0, velocity, float(t0), float(t1 - t0))
                    tensions.append([moordyn.GetLineFairTen(line) for line in lines])
                    positions.append(moordyn.GetBodyState(body)[0][:3])
            finally:
                moordyn.Close(md)
    return {'tensions': np.array(tensions), 'positions': np.add(positions, shift),
            'wall': time.perf_counter() - start}


def compare(name: str, factor: float, tick: float, matched: bool = True) -> dict:
    """Run case ``name`` with the masses times ``factor`` in both codes; return the figures."""
    case = CASES[name]
    system = parameters.from_params(flat_params(case, factor, matched))
    ticks = np.round(np.arange(0.0, case['seconds'] + 0.5 * tick, tick), 9)
    ours = run_ours(system, ticks)
    motion = prescribed.HarmonicMotion(ours['start'], system.prescribed.amplitude,
                                       system.prescribed.period)
    dt = min(moordyn_statics.DT_MAX,
             DT_FRACTION * moordyn_runs.step_estimate(MooringModel(system), 'rk2'))
    theirs = run_moordyn(system, motion, ticks, dt)
    exact = np.array([motion.sample(float(t)).position for t in ticks])
    a, b = ours['tensions'], theirs['tensions']
    span = np.ptp(a, axis=0)
    return {'name': name, 'factor': factor, 'masses': system.lines[0].masses,
            'ticks': ticks, 'ours': a, 'moordyn': b, 'dt': dt,
            'rms': np.sqrt(np.mean((b - a) ** 2, axis=0)) / span,
            'rms_change': np.sqrt(np.mean(((b - b[0]) - (a - a[0])) ** 2, axis=0)) / span,
            'span': span, 'offset': (b[0] - a[0]) / a[0],
            'gap': [float(np.max(np.linalg.norm(run['positions'] - exact, axis=1)))
                    for run in (ours, theirs)],
            'walls': (ours['wall'], theirs['wall']),
            'lines': [line.name for line in system.lines]}


def history_table(result: dict) -> str:
    """Return the Markdown table of the tension history of one run at :data:`SHOWN` times."""
    ticks = result['ticks']
    rows = []
    for k in np.linspace(0, len(ticks) - 1, SHOWN).round().astype(int):
        rows.append([f'{ticks[k]:.1f}'] + [
            f'{result["ours"][k, j]:.6g} / {result["moordyn"][k, j]:.6g}'
            for j in range(len(result['lines']))])
    head = ['t (s)'] + [f'{line} ours / MoorDyn (N)' for line in result['lines']]
    return (f'{result["name"]}, {result["masses"]} masses per line\n\n'
            + report.table(head, rows))


def summary_row(result: dict) -> list:
    """Return the summary table row of one run (line figures as min-max over the lines)."""
    def spread(values, fmt):
        low, high = float(np.min(values)), float(np.max(values))
        return fmt.format(low) if math.isclose(low, high, rel_tol=1e-3) else \
            f'{fmt.format(low)} to {fmt.format(high)}'
    return [result['name'], str(result['masses']), spread(result['span'], '{:.4g}'),
            spread(result['offset'], '{:+.2e}'), spread(result['rms'], '{:.3g}'),
            spread(result['rms_change'], '{:.3g}'),
            '{:.2g} / {:.2g}'.format(*result['gap']),
            f'{result["dt"]:.3g}', f'{result["walls"][0]:.1f} / {result["walls"][1]:.1f}']


def plot(results: list, path: Path) -> None:
    """Save the tension histories of the first line of every run, one panel per case."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    names = list(dict.fromkeys(r['name'] for r in results))
    figure, axes = plt.subplots(len(names), 1, figsize=(8, 3.2 * len(names)), squeeze=False)
    for axis, name in zip(axes[:, 0], names):
        for r in (r for r in results if r['name'] == name):
            line, = axis.plot(r['ticks'], r['ours'][:, 0] / 1e3,
                              label=f'ours, {r["masses"]} masses')
            axis.plot(r['ticks'], r['moordyn'][:, 0] / 1e3, '--', color=line.get_color(),
                      label=f'MoorDyn, {r["masses"]} masses')
        axis.set_title(f'{name}: buoy-end tension of line {r["lines"][0]}')
        axis.set_xlabel('t (s)')
        axis.set_ylabel('T (kN)')
        axis.legend(fontsize=7, ncol=2)
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def main(argv: list = None) -> int:
    """Print the history tables and the summary of the cases named."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--cases', nargs='*', default=list(CASES), choices=list(CASES))
    parser.add_argument('--factors', nargs='*', type=float,
                        help='mass factors for every case (default: per case)')
    parser.add_argument('--tick', type=float, default=0.02, help='coupling and record step (s)')
    parser.add_argument('--plot', type=Path, help='PNG of the histories')
    parser.add_argument('--paper-damping', action='store_true',
                        help="ours damps taut segments only, as the paper's (7.5) (default: "
                             'slack ones too, as MoorDyn: moordyn_cases.MATCHED)')
    args = parser.parse_args(argv)
    print(report.header('MoorDyn dynamics (bench/moordyn_dynamics.py)', [sys.argv[0], *(
        argv if argv is not None else sys.argv[1:])]))
    results = []
    for name in args.cases:
        for factor in args.factors or CASES[name]['factors']:
            results.append(compare(name, factor, args.tick, not args.paper_damping))
            print(f'# {name} x {factor:g} done', file=sys.stderr, flush=True)
            print(history_table(results[-1]) + '\n', flush=True)
    head = ['case', 'masses per line', 'range of T (N)', 'T_MD(0) / T(0) - 1',
            'RMS(T_MD - T) / range', 'RMS of the changes / range',
            'max G error ours / MoorDyn (m)',
            'dtM (s)', 'wall ours / MoorDyn (s)']
    print(report.table(head, [summary_row(r) for r in results]))
    if args.plot:
        plot(results, args.plot)
    return 0


if __name__ == '__main__':
    sys.exit(main())
