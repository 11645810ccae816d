"""
The standard moorings (bench/cases/standard/, issue #21) and every shipped parameter file.

Each file started ``initial_state: equilibrium`` converges (the static solve's largest
force residual within its own tolerance), and :meth:`Simulation.settle` works on it.  On
the standard moorings, whose headers state the grounded share of each line (the elastic
catenary's, bench/standard_cases.py), the lumped-mass solve has that share on the seabed,
and no grounded mass rests deeper in the seabed spring than the files' 2 cm.  Their
fairlead forces are compared with MoorPy in bench/compare_moorpy.py (docs/benchmarks.md).
"""
import functools
from pathlib import Path
import re

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.simulation import Simulation

pytestmark = pytest.mark.simulation

ROOT = Path(__file__).resolve().parents[1]
STANDARD = sorted((ROOT / 'bench' / 'cases' / 'standard').glob('*.yaml'))
SHIPPED = sorted((ROOT / 'bench' / 'cases').glob('*.yaml')) + sorted(
    (ROOT / 'config').glob('*.yaml'))

SHARE = re.compile(r'Grounded share of each line at rest: ([0-9.]+)')

REST_DEPTH = 0.02
"""m: the standard files' seabed springs let the heaviest mass rest at most this deep
(bench/standard_cases.py: k_E rounded up from w l / REST_DEPTH)."""

FORCE_ERROR = 3e-3
"""Relative difference of the lumped line's fairlead force from the continuous
catenary's: the lumped-mass discretisation error, at most 2.4e-3 over the standard cases
(the 90 % cases; bench/compare_moorpy.py, docs/benchmarks.md); it moves the touchdown by
that share of the suspended length (V / w)."""


def cases(paths) -> list:
    """Return pytest params of ``paths``, named by their file."""
    return [pytest.param(path, id=path.stem) for path in paths]


@functools.lru_cache(maxsize=None)
def solved(path: Path) -> tuple:
    """Return (model, Equilibrium) of the static solve that the file starts from (once)."""
    model = MooringModel(parameter_files.load_system(path))
    held = model.config.prescribed.motion == 'prescribed'
    with np.errstate(all='ignore'):
        return model, equilibrium.solve(model, hold_buoy=held)


def last_grounded(segment_length: np.ndarray, nodes: np.ndarray) -> tuple:
    """
    Return the arclength (m) from the anchor of the last grounded mass, and its segment.

    The last mass on the seabed counted from the anchor (``nodes`` (n + 2, 3)
    P_0..P_{n+1}, z < 0: in the seabed spring) and the length (m) of the segment above
    it; (0, the last segment) when none is.
    """
    from_anchor = segment_length.sum() - np.concatenate([[0.0], np.cumsum(segment_length)])
    k = nodes.shape[0] - 1
    while k > 1 and nodes[k - 1, 2] < 0.0:
        k -= 1
    return float(from_anchor[k]), float(segment_length[k - 1])


@pytest.mark.parametrize('path', cases(STANDARD + SHIPPED))
def test_file_converges_started_at_equilibrium(path):
    """
    The static solve of the file reaches its residual tolerance.

    ``equilibrium.solve`` accepts Newton's result below NEWTON_ACCEPTED (1e-9) of the
    force scale and the trust-region result below 1e-6 of it: the looser bound is the
    solver's own promise.
    """
    model, result = solved(path)
    scale = equilibrium._force_scale(model)
    assert result.residual <= 1e-6 * scale, (path.name, result.residual, scale)
    assert np.all(np.isfinite(result.state))


@pytest.mark.parametrize('path', cases(STANDARD))
def test_grounded_share_is_the_headers(path):
    """
    Each line has the grounded share its header states, and rests at most 2 cm deep.

    The lumped line's last grounded mass lies within half a segment of the continuous
    touchdown: a mass on the seabed carries its own weight w l, and the segment above
    it lifts by V - w (L - s - l / 2) (the line above it, half segments lumped), which
    is below w l as long as s < L - V / w + l / 2, the continuous touchdown plus l / 2.
    To that come the header's rounding (5e-4 of L) and the difference of the lumped V
    from the continuous one (:data:`FORCE_ERROR` of the suspended length).
    """
    header = ' '.join(row.lstrip('#').strip() for row in path.read_text().splitlines()
                      if row.startswith('#'))
    share = float(SHARE.search(header).group(1))
    model, result = solved(path)
    snap = outputs.snapshot(model, 0.0, result.state)
    for line in model.config.lines:
        nodes = snap.lines[line.name].nodes
        length = float(line.segment_length.sum())
        grounded, segment = last_grounded(line.segment_length, nodes)
        bound = 0.5 * segment + 5e-4 * length + FORCE_ERROR * (1.0 - share) * length
        assert abs(grounded - share * length) <= bound, (
            path.name, line.name, 'grounded m', grounded, 'expected', share * length,
            'bound', bound)
        assert nodes[:, 2].min() >= -REST_DEPTH, (path.name, line.name, nodes[:, 2].min())


@pytest.mark.parametrize('path', cases(STANDARD + SHIPPED))
def test_settle_works(path):
    """A simulation started from the file settles (a prescribed buoy: the lines alone)."""
    sim = Simulation(parameter_files.load_system(path))
    ok, message = sim.settle()
    assert ok, (path.name, message)
    assert 'largest force residual' in message
