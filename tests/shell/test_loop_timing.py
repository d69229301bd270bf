import pytest

from autopilot.shell.loop_timing import DeadlineSchedule, TimingStats


def test_deadlines_do_not_drift_when_steps_finish_late():
    schedule = DeadlineSchedule(period=0.01, start=100.0)
    for k in range(1, 1001):
        # every step ends 3 ms after its deadline: the next deadline is still on the grid
        schedule.advance(now=schedule.due() + 0.003)
    assert schedule.tick == 1000
    assert schedule.due() == pytest.approx(100.0 + 10.0)
    assert schedule.skipped == 0


def test_a_stall_skips_the_missed_ticks_instead_of_bursting():
    schedule = DeadlineSchedule(period=0.01, start=0.0)
    schedule.advance(now=0.0355)  # the step due at 0.00 ended at 35.5 ms
    assert schedule.skipped == 2   # ticks due at 0.01 and 0.02 are dropped
    assert schedule.due() == pytest.approx(0.03)


def test_percentiles_and_ring_capacity():
    stats = TimingStats(capacity=100)
    for i in range(250):
        stats.record(compute_s=i * 1e-6, lateness_s=0.0)
    assert stats.steps == 250
    assert len(stats.compute_s) == 100
    # the ring holds steps 150..249
    assert min(stats.compute_s) == pytest.approx(150e-6)
    assert stats.summary()["compute_p99_ms"] == pytest.approx(248e-3)
