"""The shells' clock: the wall clock, or a timeline that runs `factor` times faster, shared by processes.

The autopilot shell and the plant process read time and wait for deadlines only through a `Clock`.
On the boat it is the wall clock (factor 1). `seaslug sitl --speedup N` picks one epoch (a second of
the system-wide monotonic clock) and hands `--speedup N --clock-epoch E` to its children, so the plant,
the control loop, every timer the core and the MAVLink services run on and the telemetry rates all see
the same simulated time, N times faster than the wall clock. The link layer's peer bookkeeping stays on
the wall clock: ground stations send at wall-clock rates whatever the boat's speed.

`sleep_until` wakes on time: the event loop's timeout has millisecond resolution (epoll rounds it up),
so it sleeps in the event loop until shortly before the deadline and sleeps the rest with the kernel's
nanosecond timer.
"""
from __future__ import annotations

import asyncio
import math
import time
from dataclasses import dataclass, field

# The event loop's wake-up is late by up to one millisecond of timeout rounding plus scheduling; the
# last stretch before a deadline is slept outside it.
EVENT_LOOP_MARGIN_S = 0.002
MAX_SPEEDUP = 100.0


def check_speedup(factor: float) -> float:
    """The speed-up factor, or ValueError saying what is allowed."""
    if not math.isfinite(factor) or not 0 < factor <= MAX_SPEEDUP:
        raise ValueError(f"speed-up must be more than 0 and at most {MAX_SPEEDUP:g}, got {factor:g}")
    return float(factor)


@dataclass(frozen=True)
class Clock:
    """Seconds on a monotonic timeline that advances `factor` times as fast as the wall clock.

    The timeline equals `time.monotonic()` at `epoch`; processes that share `factor` and `epoch`
    share the timeline, because the monotonic clock is the same for every process on a machine.
    """

    factor: float = 1.0
    epoch: float = field(default_factory=time.monotonic)

    def __post_init__(self) -> None:
        check_speedup(self.factor)

    def now(self) -> float:
        return self.epoch + (time.monotonic() - self.epoch) * self.factor

    def unix(self) -> float:
        """Unix time on this timeline: the wall clock's at the epoch, advancing `factor` times as fast."""
        unix_at_epoch = time.time() - (time.monotonic() - self.epoch)
        return unix_at_epoch + (self.now() - self.epoch)

    def wall_seconds(self, timeline_seconds: float) -> float:
        """How long a span of this timeline lasts on the wall clock."""
        return timeline_seconds / self.factor

    async def sleep_until(self, deadline: float) -> None:
        """Return at timeline time `deadline` (at once if it has passed), letting other tasks run first."""
        remaining = self.wall_seconds(deadline - self.now())
        if remaining > EVENT_LOOP_MARGIN_S:
            await asyncio.sleep(remaining - EVENT_LOOP_MARGIN_S)
        else:
            await asyncio.sleep(0)
        remaining = self.wall_seconds(deadline - self.now())
        if remaining > 0:
            time.sleep(remaining)


def add_clock_arguments(parser) -> None:
    """`--speedup` and `--clock-epoch`, for the commands that run on a clock (`sim`, `autopilot`)."""
    parser.add_argument("--speedup", type=float, default=1.0, metavar="N",
                        help="run N times faster than the wall clock, for SITL only (default %(default)s: "
                             "real time)")
    parser.add_argument("--clock-epoch", type=float, default=None, metavar="SECONDS",
                        help="second of the system monotonic clock at which the sped-up timeline starts; "
                             "`seaslug sitl` passes its own so every process shares one timeline "
                             "(default: when this process starts)")


def clock_from_args(args) -> Clock:
    """The clock `add_clock_arguments` describes (ValueError for a speed-up out of range)."""
    factor = check_speedup(args.speedup)
    return Clock(factor) if args.clock_epoch is None else Clock(factor, args.clock_epoch)
