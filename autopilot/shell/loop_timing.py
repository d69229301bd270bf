"""Deadline schedule and timing statistics for the real-time control loop.

Pure bookkeeping (times are passed in), so the no-drift and missed-deadline rules are unit-tested
without a clock.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass
class DeadlineSchedule:
    """Tick k is due at start + k * period: lateness never accumulates into drift.

    When the loop falls more than one whole period behind, the missed ticks are skipped (counted),
    not run back to back, so a stall is followed by one late step rather than a burst.
    """

    period: float
    start: float
    tick: int = 0
    skipped: int = 0

    def due(self) -> float:
        return self.start + self.tick * self.period

    def advance(self, now: float) -> None:
        """Mark the current tick done at time `now` and move to the next one still in the future."""
        self.tick += 1
        behind = math.floor((now - self.due()) / self.period)
        if behind > 0:
            self.tick += behind
            self.skipped += behind


@dataclass
class TimingStats:
    """Compute time and lateness of each step, kept in a bounded ring for percentiles."""

    capacity: int = 60_000  # 10 minutes at 100 Hz
    compute_s: list[float] = field(default_factory=list)
    lateness_s: list[float] = field(default_factory=list)
    steps: int = 0

    def record(self, compute_s: float, lateness_s: float) -> None:
        if len(self.compute_s) >= self.capacity:
            slot = self.steps % self.capacity
            self.compute_s[slot] = compute_s
            self.lateness_s[slot] = lateness_s
        else:
            self.compute_s.append(compute_s)
            self.lateness_s.append(lateness_s)
        self.steps += 1

    @staticmethod
    def percentile(values: list[float], q: float) -> float:
        if not values:
            return math.nan
        ordered = sorted(values)
        index = min(len(ordered) - 1, max(0, math.ceil(q / 100.0 * len(ordered)) - 1))
        return ordered[index]

    def summary(self) -> dict[str, float]:
        return {
            "steps": float(self.steps),
            "compute_median_ms": self.percentile(self.compute_s, 50) * 1e3,
            "compute_p99_ms": self.percentile(self.compute_s, 99) * 1e3,
            "lateness_median_ms": self.percentile(self.lateness_s, 50) * 1e3,
            "lateness_p99_ms": self.percentile(self.lateness_s, 99) * 1e3,
        }
