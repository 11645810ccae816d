"""
Every integrator of ``integrate.simulate`` through one solve_ivp harness, as in scipy.

scipy's own test_ivp runs each solver without ``t_eval``, with an array of times and with
dense output; so does this, on §10.3 (a sphere on one line in waves, 73 unknowns) from
its static equilibrium, 1 s at rtol = atol = 1e-6.  The three outputs of one method come
from the same steps, so they agree to round-off; each is checked against a DOP853 run at
1e-12.  It fails on the Rosenbrock solver that wrote its step into the array that
solve_ivp keeps (``simulate`` without ``t_eval`` then returned a constant trajectory).
"""
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import assembly
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import integrate

pytestmark = pytest.mark.model

CASE = Path(__file__).resolve().parents[1] / 'config' / 'paper_10_3_sphere_in_waves.yaml'
DURATION = 1.0
"""s: about 100-1700 steps, depending on the method."""
TIMES = [0.25, 0.5, DURATION]
TOLERANCE = 1e-6
"""rtol = atol of the runs."""
ROUND_OFF = 1e-12
"""m, m/s, rad: the outputs of one run are one interpolant, or its steps' ends, read at the
same times (measured: at most 1.8e-15 apart, on states of at most 15 m)."""
GLOBAL_ERROR = 50.0
"""Largest RMS over the state of |y - reference| / (rtol |y| + atol) at a step's end.
A solver controls the local error in that norm; over the run the errors add up: measured
0.07 (DOP853) to 13 (ROS2, second order) at 1 s, at most 19 anywhere (every 0.1 s).  A
state that is not its step's (the bug above: every column the last step's) is thousands
of times the tolerance off."""
INTERPOLATED_ERROR = 200.0
"""The same between step ends, read off a step's interpolant, which no solver controls:
measured up to 60 (DOP853 at 0.25 s, whose 134 steps are long and whose interpolant is
less accurate than its steps' ends); the others at most 19."""


@pytest.fixture(scope='module')
def case():
    """Return (model, start state, the reference run's dense output)."""
    model = assembly.MooringModel(parameter_files.load_system(CASE))
    y0 = equilibrium.solve(model).state
    reference = integrate.simulate(model, DURATION, y0, method='DOP853', rtol=1e-12,
                                   atol=1e-12, dense_output=True)
    assert reference.success, reference.message
    return model, y0, reference.sol


def error_ratio(y, reference):
    """Return the RMS of |y - reference| / (rtol |reference| + atol), per column."""
    scale = TOLERANCE * np.abs(reference) + TOLERANCE
    return np.sqrt(np.mean(((y - reference) / scale)**2, axis=0))


@pytest.mark.needs_jit
@pytest.mark.parametrize('method', sorted(integrate.SOLVERS))
def test_every_method_gives_one_trajectory_with_and_without_t_eval(case, method):
    model, y0, reference = case
    options = {'method': method, 'rtol': TOLERANCE, 'atol': TOLERANCE}
    steps = integrate.simulate(model, DURATION, y0, **options)
    sampled = integrate.simulate(model, DURATION, y0, t_eval=TIMES, **options)
    dense = integrate.simulate(model, DURATION, y0, dense_output=True, **options)
    for result in (steps, sampled, dense):
        assert result.success, (method, result.message)
    assert steps.t[0] == 0.0 and steps.t[-1] == DURATION and np.all(np.diff(steps.t) > 0)
    np.testing.assert_array_equal(sampled.t, TIMES)
    np.testing.assert_allclose(steps.y[:, -1], sampled.y[:, -1], rtol=0, atol=ROUND_OFF)
    np.testing.assert_allclose(dense.sol(TIMES), sampled.y, rtol=0, atol=ROUND_OFF)
    np.testing.assert_allclose(dense.y, steps.y, rtol=0, atol=ROUND_OFF)
    at_steps = error_ratio(steps.y, reference(steps.t))
    assert np.all(at_steps <= GLOBAL_ERROR), (method, at_steps.max(), at_steps.argmax())
    ratios = error_ratio(sampled.y, reference(TIMES))
    assert np.all(ratios <= INTERPOLATED_ERROR), (method, ratios)
