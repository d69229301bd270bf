"""Transmit schedules on the plant's 100 Hz tick counter: integer arithmetic, so rates never drift."""
from __future__ import annotations

TICKS_PER_SECOND = 100


class RateSchedule:
    """Due on the ticks where floor((tick + phase) * rate / 100) steps up: exact for any rate <= 100 Hz.

    `phase_ticks` staggers nodes so that their frames do not all leave on the same tick.
    """

    __slots__ = ("rate_hz", "phase_ticks")

    def __init__(self, rate_hz: float, phase_ticks: int = 0) -> None:
        self.phase_ticks = phase_ticks
        self.rate_hz = 0.0
        self.set_rate(rate_hz)

    def set_rate(self, rate_hz: float) -> None:
        if not 0.0 < rate_hz <= TICKS_PER_SECOND:
            raise ValueError(f"rate must be in (0, {TICKS_PER_SECOND}] Hz, got {rate_hz!r}")
        self.rate_hz = rate_hz

    def due(self, tick: int) -> bool:
        n = tick + self.phase_ticks
        rate = self.rate_hz
        return (n * rate) // TICKS_PER_SECOND != ((n - 1) * rate) // TICKS_PER_SECOND
