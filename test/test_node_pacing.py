"""Pacing of the node's ticks against the steady clock (buoy_mooring_ros.ros.pacing)."""
import pytest

from buoy_mooring_ros.ros.pacing import MAX_LAG
from buoy_mooring_ros.ros.pacing import Pacer

pytestmark = pytest.mark.node


def test_real_time_ticks_are_due_one_period_apart_and_advance_rtf_times_the_period():
    pacer = Pacer(50.0, 2.0, wall=100.0, t=3.0)
    ticks = [pacer.next_tick() for _ in range(3)]
    assert ticks == [pytest.approx((3.0 + 0.04 * k, 100.0 + 0.02 * k)) for k in (1, 2, 3)]


def test_as_fast_as_possible_ticks_are_due_at_once_and_advance_one_publish_period():
    pacer = Pacer(50.0, 0.0, wall=100.0, t=0.0)
    t, due = pacer.next_tick()
    assert (t, due) == (pytest.approx(0.02), 100.0)
    assert not pacer.finished(wall=1e6)     # never an overrun
    assert pacer.overruns == 0


def test_simulated_times_are_exact_multiples_of_the_step():
    pacer = Pacer(50.0, 0.0, wall=0.0, t=0.0)
    times = [pacer.next_tick()[0] for _ in range(1000)]
    assert times[-1] == 1000 * 0.02 and times[499] == 500 * 0.02


def test_a_late_tick_is_an_overrun_and_a_large_lag_drops_the_debt():
    pacer = Pacer(50.0, 1.0, wall=0.0, t=0.0)
    pacer.next_tick()
    assert not pacer.finished(wall=0.035)           # before the next tick is due (0.04)
    pacer.next_tick()
    assert pacer.finished(wall=0.07)                # the next tick was due at 0.06
    assert pacer.overruns == 1
    generation = pacer.generation
    t, _ = pacer.next_tick()
    assert pacer.finished(wall=0.08 + MAX_LAG + 0.1)   # far behind: new anchor
    assert pacer.generation == generation + 1
    t_next, due = pacer.next_tick()
    assert t_next == pytest.approx(t + 0.02)        # no gap in simulated time
    assert due == pytest.approx(0.08 + MAX_LAG + 0.1 + 0.02)


def test_changing_the_real_time_factor_restarts_from_the_present():
    pacer = Pacer(10.0, 1.0, wall=0.0, t=0.0)
    pacer.next_tick()
    pacer.set_real_time_factor(0.5, wall=5.0, t=0.1)
    assert pacer.next_tick() == (pytest.approx(0.15), pytest.approx(5.1))
