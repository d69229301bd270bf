"""The shells' clock: the wall clock or one timeline, sped up, that several processes share."""
from __future__ import annotations

import argparse
import asyncio
import time

import pytest

import seaslug.clock as clock_module
from seaslug.clock import Clock, add_clock_arguments, check_speedup, clock_from_args


class FakeMonotonic:
    def __init__(self, now: float) -> None:
        self.now = now

    def __call__(self) -> float:
        return self.now


def test_a_sped_up_timeline_advances_factor_times_the_wall_clock(monkeypatch):
    wall = FakeMonotonic(1000.0)
    monkeypatch.setattr(clock_module.time, "monotonic", wall)
    clock = Clock(10.0, epoch=1000.0)
    assert clock.now() == 1000.0
    wall.now = 1002.5
    assert clock.now() == pytest.approx(1025.0)
    assert clock.wall_seconds(0.01) == pytest.approx(0.001)   # a 100 Hz tick is 1 ms of wall time


def test_processes_with_one_epoch_share_the_timeline(monkeypatch):
    wall = FakeMonotonic(50.0)
    monkeypatch.setattr(clock_module.time, "monotonic", wall)
    parser = argparse.ArgumentParser()
    add_clock_arguments(parser)
    launcher = Clock(5.0, epoch=20.0)
    child = clock_from_args(parser.parse_args(["--speedup", "5", "--clock-epoch", "20.0"]))
    assert child.now() == launcher.now() == pytest.approx(20.0 + 30.0 * 5)


def test_the_default_is_the_wall_clock():
    parser = argparse.ArgumentParser()
    add_clock_arguments(parser)
    clock = clock_from_args(parser.parse_args([]))
    before = time.monotonic()
    assert before <= clock.now() <= time.monotonic()
    assert clock.unix() == pytest.approx(time.time(), abs=0.05)


def test_unix_time_runs_fast_too(monkeypatch):
    wall = FakeMonotonic(100.0)
    monkeypatch.setattr(clock_module.time, "monotonic", wall)
    monkeypatch.setattr(clock_module.time, "time", lambda: 1.7e9 + wall.now)
    clock = Clock(4.0, epoch=100.0)
    wall.now = 110.0
    assert clock.unix() == pytest.approx(1.7e9 + 100.0 + 40.0)


@pytest.mark.parametrize("factor", [0, -1, float("nan"), float("inf"), 101])
def test_impossible_speedups_are_refused(factor):
    with pytest.raises(ValueError, match="speed-up must be"):
        check_speedup(factor)


async def test_sleep_until_returns_at_the_deadline_not_before_it():
    clock = Clock(20.0)
    for _ in range(5):
        deadline = clock.now() + 0.2          # 10 ms of wall time at 20x
        await clock.sleep_until(deadline)
        assert clock.now() >= deadline


async def test_sleep_until_lets_other_tasks_run_even_when_the_deadline_has_passed():
    ran = []

    async def other() -> None:
        ran.append(True)

    task = asyncio.get_running_loop().create_task(other())
    await Clock().sleep_until(0.0)
    assert ran == [True]
    await task
