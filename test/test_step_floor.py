"""
The step floor of the bounded-cost mode keeps a slack mooring bounded (issue 26).

A floor step is accepted with an error estimate of up to rosenbrock.FLOOR_ERROR_LIMIT
times the tolerance; beyond it the floor yields to shorter steps (docs/model.md, "Real
time").  Before it could yield, the chain-polyester-chain mooring with clumps
(touchdown, seabed contact at 1e6 N/m, current and waves) blew up at t = 3.55 s with a
50 ms floor: its floor steps were accepted with errors of 300-900 x the tolerance
that grew by 2-3x a step (docs/benchmarks.md, "A floor that yields").
"""
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import rosenbrock
from buoy_mooring_ros.simulation import Simulation

pytestmark = pytest.mark.simulation

CONFIG = Path(__file__).resolve().parents[1] / 'config'
CASE = CONFIG / 'chain_polyester_chain_clump.yaml'
DURATION = 10.0
"""s: past the 3.55 s at which the run with a 50 ms floor diverged before the fix."""


@pytest.mark.needs_jit
def test_a_slack_mooring_with_a_50_ms_floor_stays_with_the_adaptive_run():
    """
    With a 50 ms floor the run stays bounded and within 5 cm of the run without floor.

    The buoy moves 0.65 m over the first 10 s (current and the waves' ramp); the floor
    run is measured 1.7 cm from the adaptive one at the file's tolerance (5e-5), at floors
    of 20 and 50 ms alike, so 5 cm (8 % of the excursion) is the bound of the accuracy
    the floor keeps, not a loose stability check.  Tensions are compared against the
    largest one of the adaptive run (41 kN, the clump lifting): measured within 350 N,
    asserted within 2 % (830 N).  The floor yielded (steps below it, counted), and no
    floor step was accepted beyond the limit.
    """
    floored = Simulation(parameter_files.load_system(CASE, {'integrator.min_step': 0.05}))
    free = Simulation(parameter_files.load_system(CASE))
    start = free.snapshot().position
    position_error = tension_error = excursion = peak = largest_floor_error = 0.0
    for t in np.arange(0.1, DURATION + 1e-9, 0.1):
        snap, reference = floored.advance(float(t)), free.advance(float(t))
        tensions = np.concatenate([line.tensions for line in snap.lines.values()])
        expected = np.concatenate([line.tensions for line in reference.lines.values()])
        assert np.all(np.isfinite(tensions)) and tensions.min() >= 0.0, t
        position_error = max(position_error, np.linalg.norm(snap.position - reference.position))
        tension_error = max(tension_error, np.abs(tensions - expected).max())
        excursion = max(excursion, np.linalg.norm(reference.position - start))
        peak = max(peak, expected.max())
        largest_floor_error = max(largest_floor_error, floored.stepper.last_floor_error)
    assert excursion > 0.5, excursion      # the comparison is over a real motion
    assert position_error < 0.05, (position_error, excursion)
    assert tension_error < 0.02 * peak, (tension_error, peak)
    assert floored.stepper.sub_floor_steps > 0
    assert floored.stepper.floor_steps > 0
    assert largest_floor_error <= rosenbrock.FLOOR_ERROR_LIMIT
    assert floored.stepper.n_steps < free.stepper.n_steps     # the floor still saves steps
