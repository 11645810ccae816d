"""
The standard moorings (bench/cases/standard/) against MoorPy's quasi-static solve.

For each case, our static solve (``equilibrium.solve``: the lumped-mass lines at rest)
gives each line's fairlead force (H, V) and its grounded length; the same lines, held at
the fairleads our solve found and at the anchors, are solved in MoorPy (a
``moorpy.System`` built here: one MoorPy line per section, free points at the section
joints and at the clump weights and floats with their mass and volume, seabed friction
off).  Between them, our continuous elastic catenary with touchdown
(``model/seabed_catenary.py``, the start of our static solve) separates the two errors:
ours continuous vs MoorPy is the agreement of two solvers of the same equations (to
their tolerances); lumped vs continuous is the lumped-mass discretisation error, which
the lumped vs MoorPy difference should not exceed.

Grounded length of the lumped line: the unstretched arclength from the anchor of the
last mass from the anchor on that rests on the seabed (z < 0, in the seabed spring); it
lies within half a segment of the continuous touchdown (test/test_standard_moorings.py).

MoorPy is a benchmark dependency only (``make bench`` installs it).  Run from the
repository root (a few minutes: some cases' static solves fall back to the trust-region
solver, see docs/benchmarks.md)::

    .venv/bin/python bench/compare_moorpy.py
    .venv/bin/python bench/compare_moorpy.py --cases chain_50m_30 clump_weight_100m
"""
import argparse
from dataclasses import dataclass
import math
from pathlib import Path
import sys
import time
from typing import List, Sequence

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model import outputs  # noqa: E402
from buoy_mooring_ros.model import seabed_catenary  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

CASES = Path(__file__).resolve().parent / 'cases' / 'standard'
MOORPY_TOLERANCE = 1e-6
"""m: MoorPy's tolerance on the free points' positions."""


@dataclass(frozen=True)
class LineResult:
    """One line's fairlead force (N) and grounded length (m) by one method."""

    horizontal: float
    vertical: float
    grounded: float


def grounded_length(segment_length: np.ndarray, nodes: np.ndarray) -> float:
    """
    Return the lumped line's grounded length (m): see the module docstring.

    ``segment_length`` (n + 1,) S_1..S_{n+1} from the attachment, ``nodes`` (n + 2, 3)
    P_0..P_{n+1} (world, z up from the seabed).
    """
    from_anchor = segment_length.sum() - np.concatenate([[0.0], np.cumsum(segment_length)])
    k = nodes.shape[0] - 1                  # P_{n+1}, the anchor
    while k > 1 and nodes[k - 1, 2] < 0.0:
        k -= 1
    return float(from_anchor[k])


def ours(model: MooringModel) -> tuple:
    """Return (snapshot, Equilibrium, seconds) of our static solve of ``model``."""
    held = model.config.prescribed.motion == 'prescribed'
    start = time.perf_counter()
    result = equilibrium.solve(model, hold_buoy=held)
    seconds = time.perf_counter() - start
    return outputs.snapshot(model, 0.0, result.state), result, seconds


def lumped(model: MooringModel, snap) -> List[LineResult]:
    """Return each line's result from our lumped-mass solve."""
    found = []
    for line in model.config.lines:
        out = snap.lines[line.name]
        force = out.fairlead_force
        found.append(LineResult(math.hypot(force[0], force[1]), -force[2],
                                grounded_length(line.segment_length, out.nodes)))
    return found


def continuous(model: MooringModel, snap) -> List[LineResult]:
    """Return each line's elastic catenary with touchdown between the same ends."""
    found = []
    for i, line in enumerate(model.config.lines):
        nodes = snap.lines[line.name].nodes
        chord = nodes[0] - nodes[-1]
        solution = seabed_catenary.solve(equilibrium.catenary_line(model, i),
                                         math.hypot(chord[0], chord[1]), chord[2], True)
        found.append(LineResult(solution.horizontal, solution.vertical, solution.grounded))
    return found


def _pieces(line) -> list:
    """Return the line's pieces from the anchor up: (length m, m' kg/m, d_v m, EA N)."""
    pieces = []
    for k in range(line.segment_length.size - 1, -1, -1):
        props = (float(line.mass_per_length[k]), float(line.diameter[k]),
                 float(line.youngs_modulus[k] * math.pi / 4.0 * line.diameter[k]**2))
        if pieces and pieces[-1][1:] == props:
            pieces[-1] = (pieces[-1][0] + float(line.segment_length[k]),) + props
        else:
            pieces.append((float(line.segment_length[k]),) + props)
    return pieces


def _joint_arclengths(line) -> list:
    """Return the arclengths from the anchor (m) of the section joints and bodies."""
    total = float(line.segment_length.sum())
    nodes = np.concatenate([[0.0], np.cumsum(line.segment_length)])
    found = {round(total - float(nodes[body.node]), 9) for body in line.bodies}
    run = 0.0
    for length, *_ in _pieces(line)[:-1]:
        run += length
        found.add(round(run, 9))
    return sorted(found)


def moorpy(model: MooringModel, snap) -> List[LineResult]:
    """Return each line's result from MoorPy, held at our fairleads and anchors."""
    import moorpy as mp

    water = model.config.water
    depth = water.depth
    ms = mp.System(depth=depth, rho=water.density, g=water.gravity)
    types = {}
    tops = []
    for line in model.config.lines:
        nodes = snap.lines[line.name].nodes
        total = float(line.segment_length.sum())
        node_s = total - np.concatenate([[0.0], np.cumsum(line.segment_length)])
        pieces = _pieces(line)
        cuts = _joint_arclengths(line)
        bodies = {round(total - float(np.concatenate([[0.0], np.cumsum(
            line.segment_length)])[b.node]), 9): b for b in line.bodies}
        # MoorPy lines between consecutive cuts: the piece properties at each stretch
        edges = [0.0] + cuts + [total]
        point = ms.addPoint(1, nodes[-1] - [0.0, 0.0, depth])
        previous = point.number
        for a, b in zip(edges[:-1], edges[1:]):
            middle, run = 0.5 * (a + b), 0.0
            for length, mass, diameter, stiffness in pieces:
                run += length
                if middle < run:
                    break
            key = (mass, diameter, stiffness)
            if key not in types:
                name = f'type{len(types)}'
                types[key] = ms.setLineType(dnommm=1000 * diameter, name=name, mass=mass,
                                            d_vol=diameter, EA=stiffness)['name']
            if b < total:
                node = int(np.argmin(np.abs(node_s - b)))
                body = bodies.get(round(b, 9))
                new = ms.addPoint(0, nodes[node] - [0.0, 0.0, depth],
                                  m=body.mass if body else 0.0,
                                  v=body.volume if body else 0.0)
            else:
                new = ms.addPoint(1, nodes[0] - [0.0, 0.0, depth])
            ms.addLine(b - a, types[key], pointA=previous, pointB=new.number)
            previous = new.number
        tops.append(len(ms.lineList) - 1)
    ms.initialize()
    ms.solveEquilibrium(tol=MOORPY_TOLERANCE, maxIter=2000)
    found, first = [], 0
    for top in tops:
        lines = ms.lineList[first:top + 1]
        force = lines[-1].fB
        found.append(LineResult(math.hypot(force[0], force[1]), -force[2],
                                float(sum(max(piece.LBot, 0.0) for piece in lines))))
        first = top + 1
    return found


def _relative(a: float, b: float) -> float:
    return (a - b) / b if b != 0.0 else float('nan')


def compare(names: Sequence[str], scale: int = 1) -> List[dict]:
    """
    Return one row per case and line: ours, continuous, MoorPy, and the differences.

    ``scale``: each plain line's segments are cut into this many (a convergence check of
    the discretisation error: it falls as 1 / scale^2).
    """
    rows = []
    for name in names:
        path = CASES / f'{name}.yaml'
        flat = parameter_files.load_parameter_file(path)
        for line in flat['lines']:
            key = f'line.{line}.masses'
            if key in flat:
                flat[key] = scale * (flat[key] + 1) - 1
        model = MooringModel(parameter_files.load_system(path, flat))
        snap, result, seconds = ours(model)
        for line, a, c, m in zip(model.config.lines, lumped(model, snap),
                                 continuous(model, snap), moorpy(model, snap)):
            rows.append({'case': name, 'line': line.name, 'seconds': seconds,
                         'residual': result.residual, 'ours': a, 'continuous': c,
                         'moorpy': m, 'length': float(line.segment_length.sum()),
                         'segment': float(line.segment_length.max())})
    return rows


def table(rows: List[dict], first_line_only: bool = True) -> str:
    """Return the comparison as a Markdown table."""
    text = ['| case | line | H ours kN | H MoorPy kN | dH ours | dH catenary | V ours kN '
            '| V MoorPy kN | dV ours | dV catenary | grounded ours m | grounded MoorPy m '
            '| d grounded / segment | solve s |',
            '|' + ' --- |' * 14]
    for row in rows:
        if first_line_only and row['line'] != 'l1':
            continue
        a, c, m = row['ours'], row['continuous'], row['moorpy']
        case, line = row['case'], row['line']
        text.append(
            f'| {case} | {line} | {a.horizontal / 1e3:.2f} '
            f'| {m.horizontal / 1e3:.2f} | {_relative(a.horizontal, m.horizontal):+.2e} '
            f'| {_relative(c.horizontal, m.horizontal):+.1e} | {a.vertical / 1e3:.2f} '
            f'| {m.vertical / 1e3:.2f} | {_relative(a.vertical, m.vertical):+.2e} '
            f'| {_relative(c.vertical, m.vertical):+.1e} | {a.grounded:.1f} '
            f'| {m.grounded:.1f} | {(a.grounded - m.grounded) / row["segment"]:+.2f} '
            f'| {row["seconds"]:.2f} |')
    return '\n'.join(text)


def main() -> None:
    """Print the comparison table of the cases asked for (all by default)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--cases', nargs='*', default=None,
                        help='case names (bench/cases/standard/NAME.yaml); default all')
    parser.add_argument('--all-lines', action='store_true',
                        help='a row for every line (default: line l1 of each case)')
    parser.add_argument('--refine', type=int, default=1,
                        help='cut each segment of a plain line into this many (default 1)')
    args = parser.parse_args()
    names = args.cases or sorted(path.stem for path in CASES.glob('*.yaml'))
    print(table(compare(names, args.refine), not args.all_lines))


if __name__ == '__main__':
    main()
