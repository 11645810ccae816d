"""
Statics against MoorDyn itself: every shipped file exported, MoorDyn's initial condition read.

For each case (``config/*.yaml``, ``bench/cases/*.yaml`` and ``bench/cases/standard/*.yaml``
when present):

1. the file is exported with the package's exporter
   (:func:`buoy_mooring_ros.moordyn.write_moordyn`, docs/interface.md, "MoorDyn input
   files") with the IC options :data:`IC_OPTIONS` and a dtM of a quarter of the linear RK2 limit
   (:func:`moordyn_runs.step_estimate`, at most :data:`DT_MAX`);
2. ours: the export read back (:func:`read_moordyn`), so that both codes see the same
   system (what a MoorDyn file carries: no external force, current or waves), solved by
   :func:`buoy_mooring_ros.simulation.static_state` (a prescribed buoy held);
3. MoorDyn: ``moordyn.Create`` and ``moordyn.Init``, its dynamic-relaxation IC
   (``ICgenDynamic 1``): a Free body goes where the IC takes it; a Coupled one is held at
   our position (six DOFs: G in MoorDyn's frame, angles 0);
4. per line, the tension of the top segment at the buoy end (ours: the first segment's,
   ``outputs.snapshot``; MoorDyn's: ``GetLineNodeTen`` at end B of the line's top piece,
   the segment tension there, as ``GetLineFairTen``), split in H (horizontal) and V
   (vertical), and the buoy position.

MoorDyn's log (on file descriptor 1) is read for the IC's last "Remaining error" (the
largest relative change of a fairlead tension over dtIC, in %) and the body speed at the
end of the IC is reported: a Free body still moving means the IC stopped before rest.

Run: ``PYTHONPATH=$PWD .venv/bin/python bench/moordyn_statics.py [--cases NAME ...]``
(a case is a file stem; default all).  Prints a Markdown table.
"""
import argparse
import math
import os
from pathlib import Path
import re
import sys
import tempfile
import time

import moordyn_runs
import numpy as np
import report

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros import simulation  # noqa: E402
from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.interface import parameters  # noqa: E402
from buoy_mooring_ros.model import outputs  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402
from buoy_mooring_ros.moordyn import pieces, read_moordyn, write_moordyn  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
IC_OPTIONS = [('writeLog', 0), ('ICgenDynamic', 1), ('TmaxIC', 2000.0), ('threshIC', 1e-6),
              ('dtIC', 5.0)]
"""MoorDyn's IC: dynamic relaxation (5 x drag), up to 2000 s, until no fairlead tension
changes by more than 1e-6 (relative) over dtIC = 5 s (longer than the heave periods of
these buoys, 2-17 s, so that a slow oscillation is not taken for rest)."""
DT_MAX = 0.01           # s: dtM ceiling (the IC's convergence checks need several steps)
DT_FRACTION = 0.25      # of the RK2 estimate: at 0.5 default.yaml's IC ends in a limit cycle


def cases() -> list:
    """Return the shipped parameter files, config/ first."""
    folders = [ROOT / 'config', ROOT / 'bench' / 'cases', ROOT / 'bench' / 'cases' / 'standard']
    return [path for folder in folders for path in sorted(folder.glob('*.yaml'))]


def ours(flat: dict) -> tuple:
    """Return (model, snapshot) of our static solve of the flat parameters ``flat``."""
    model = MooringModel(parameters.from_params(flat))
    state = simulation.static_state(model)      # a prescribed buoy (a vessel) held
    return model, outputs.snapshot(model, 0.0, state)


def h_v(vector: np.ndarray) -> tuple:
    """Return (H, V) (N) of a pull on the buoy's line end: horizontal size, vertical part."""
    return float(math.hypot(vector[0], vector[1])), float(abs(vector[2]))


def read_log(path: Path) -> str:
    """Return the last IC "Remaining error" of MoorDyn's log, e.g. ``'0.02% (2000 s)'``."""
    found = re.findall(r'Remaining error after ([0-9.e+-]+) s = ([0-9.e+-]+)%',
                       path.read_text(errors='replace'))
    return f'{float(found[-1][1]):.2g} % ({float(found[-1][0]):.0f} s)' if found else '?'


def moordyn_statics(model: MooringModel, text: str, position: np.ndarray) -> dict:
    """
    Return MoorDyn's IC of the input ``text``: tensions (N, shape (n_lines, 3)), G, log.

    ``position`` (3,): our G (our world frame, m), where a Coupled body is held.
    """
    import moordyn
    depth = model.config.water.depth
    with tempfile.TemporaryDirectory(prefix='moordyn_') as folder:
        path = Path(folder) / 'lines.txt'
        path.write_text(text)
        log = Path(folder) / 'log.txt'
        sys.stdout.flush()
        saved = os.dup(1)
        with open(log, 'w') as sink:
            os.dup2(sink.fileno(), 1)
        start = time.perf_counter()
        try:
            system = moordyn.Create(str(path))
            dofs = moordyn.NCoupledDOF(system)
            x = ([*(np.asarray(position) - [0.0, 0.0, depth]).tolist(), 0.0, 0.0, 0.0]
                 if dofs else [])
            moordyn.Init(system, x, [0.0] * dofs)
            wall = time.perf_counter() - start
            top, tensions = 0, []
            for line in model.config.lines:
                top += len(pieces(line))
                handle = moordyn.GetLine(system, top)
                tensions.append(moordyn.GetLineNodeTen(handle, moordyn.GetLineN(handle)))
            body = moordyn.GetBodyState(moordyn.GetBody(system, 1))
            moordyn.Close(system)
        finally:
            sys.stdout.flush()
            os.dup2(saved, 1)
            os.close(saved)
        remaining = read_log(log)
    return {'tensions': np.array(tensions), 'position': np.add(body[0][:3], [0.0, 0.0, depth]),
            'speed': float(np.linalg.norm(body[1][:3])), 'remaining': remaining,
            'wall': wall, 'coupled': bool(dofs)}


def compare(path: Path) -> list:
    """Return the table rows (one per line) of case ``path``."""
    flat = parameter_files.load_parameter_files([path], 'buoy_mooring', ros_rules=True)
    first = MooringModel(parameters.from_params(flat))
    dt = min(DT_MAX, DT_FRACTION * moordyn_runs.step_estimate(first, 'rk2'))
    with tempfile.TemporaryDirectory(prefix='export_') as folder:
        exported = Path(folder) / 'lines.txt'
        exported.write_text(write_moordyn(first.config, title=path.name))
        back, _ = read_moordyn(exported)
    model, snap = ours(back)
    text = write_moordyn(model.config, snap.position, path.name,
                         [*IC_OPTIONS, ('dtM', float(dt))])
    theirs = moordyn_statics(model, text, snap.position)
    offset = float(np.linalg.norm(theirs['position'] - snap.position))
    rows = []
    for k, name in enumerate(snap.lines):
        line = snap.lines[name]
        pull = line.tensions[0] * (line.nodes[1] - line.nodes[0]) / np.linalg.norm(
            line.nodes[1] - line.nodes[0])
        h0, v0 = h_v(pull)
        h1, v1 = h_v(theirs['tensions'][k])
        t0, t1 = float(line.tensions[0]), float(np.linalg.norm(theirs['tensions'][k]))
        rows.append([path.name if k == 0 else '', name,
                     f'{h0:.6g} / {v0:.6g}', f'{h1:.6g} / {v1:.6g}', f'{t0:.6g}', f'{t1:.6g}',
                     f'{(t1 - t0) / t0:+.2e}',
                     ('held' if theirs['coupled'] else f'{offset:.3g}') if k == 0 else '',
                     f'{theirs["speed"]:.2g}' if k == 0 else '',
                     theirs['remaining'] if k == 0 else '',
                     f'{dt:.3g} / {theirs["wall"]:.1f}' if k == 0 else ''])
    return rows


def main(argv: list = None) -> int:
    """Print the Markdown table of the cases named (default all)."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--cases', nargs='*', help='file stems (default: all shipped files)')
    args = parser.parse_args(argv)
    chosen = [p for p in cases() if not args.cases or p.stem in args.cases]
    print(report.header('MoorDyn statics (bench/moordyn_statics.py)', [sys.argv[0], *(
        argv if argv is not None else sys.argv[1:])]))
    head = ['file', 'line', 'ours H / V (N)', 'MoorDyn H / V (N)', 'ours T (N)',
            'MoorDyn T (N)', '(T_MD - T) / T', '|G_MD - G| (m)', 'body speed (m/s)',
            'IC remaining', 'dtM (s) / wall (s)']
    rows = []
    for path in chosen:
        rows += compare(path)
        print(f'# {path.name} done', file=sys.stderr, flush=True)
    print(report.table(head, rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
