"""Transmit schedules on the plant's 100 Hz tick counter: integer arithmetic, so rates never drift."""
from __future__ import annotations

TICKS_PER_SECOND = 100


class RateSchedule:
    """Due on the ticks where floor((tick + phase) * rate / 100) steps up: exact for any whole rate in
    1..100 Hz. The pattern repeats every second, so it is computed once and looked up per tick.

    `phase_ticks` staggers nodes so that their frames do not all leave on the same tick.
    """

    __slots__ = ("rate_hz", "phase_ticks", "pattern")

    def __init__(self, rate_hz: int, phase_ticks: int = 0) -> None:
        self.phase_ticks = phase_ticks
        self.rate_hz = 0
        self.pattern: tuple[bool, ...] = ()
        self.set_rate(rate_hz)

    def set_rate(self, rate_hz: int) -> None:
        if rate_hz != int(rate_hz) or not 1 <= rate_hz <= TICKS_PER_SECOND:
            raise ValueError(f"rate must be a whole number of Hz in 1..{TICKS_PER_SECOND}, got {rate_hz!r}")
        self.rate_hz = int(rate_hz)
        self.pattern = tuple(
            ((n + self.phase_ticks) * self.rate_hz) // TICKS_PER_SECOND
            != ((n + self.phase_ticks - 1) * self.rate_hz) // TICKS_PER_SECOND
            for n in range(TICKS_PER_SECOND)
        )

    def due(self, tick: int) -> bool:
        return self.pattern[tick % TICKS_PER_SECOND]


def busy_pattern(*schedules: RateSchedule) -> tuple[bool, ...]:
    """Ticks (mod 100) on which any of the schedules is due: a node is skipped on all the others."""
    return tuple(any(s.pattern[n] for s in schedules) for n in range(TICKS_PER_SECOND))
