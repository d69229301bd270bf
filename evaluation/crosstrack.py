"""Crosstrack error of a recorded track against its mission legs, and the thesis' statistics (ch. 5).

Signs follow thesis Fig. 5.2: positive when the boat is left of the desired path (a left-hand turn
switched early leaves the boat left of the new leg). Statistics ignore the initial line acquisition:
everything before the error first falls below `ACQUIRED_BELOW_M` after the mission starts (NaN
samples, e.g. the approach to the first waypoint, never count as acquired).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ACQUIRED_BELOW_M = 2.0   # thesis §5.2.1: acquisition ends when |e| first falls below 2.0 m
WITHIN_M = 2.0           # the thesis' claim: path following within 2.0 m


@dataclass(frozen=True)
class Leg:
    """A straight path segment from `start` to `end`, both (north, east) metres."""

    start: tuple[float, float]
    end: tuple[float, float]

    @property
    def length(self) -> float:
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])


def mission_legs(start_ne: tuple[float, float], waypoints_ne: list[tuple[float, float]]) -> list[Leg]:
    """Leg k ends at waypoint k; leg 0 runs from where the boat stood when the mission started."""
    points = [start_ne, *waypoints_ne]
    return [Leg(points[k], points[k + 1]) for k in range(len(waypoints_ne))]


def signed_crosstrack(leg: Leg, north: np.ndarray, east: np.ndarray) -> np.ndarray:
    """Distance of each point from the leg's line, positive to the left of its direction.

    A degenerate leg (start == end) has no direction: its crosstrack is NaN.
    """
    length = leg.length
    if length == 0.0:
        return np.full(np.shape(north), np.nan)
    tn = (leg.end[0] - leg.start[0]) / length
    te = (leg.end[1] - leg.start[1]) / length
    # left normal of (tn, te) in north-east axes is (te, -tn)
    return (np.asarray(north) - leg.start[0]) * te - (np.asarray(east) - leg.start[1]) * tn


def track_crosstrack(legs: list[Leg], leg_index: np.ndarray, north: np.ndarray, east: np.ndarray) -> np.ndarray:
    """Crosstrack of each sample against the leg being steered at that sample (NaN where none)."""
    leg_index = np.asarray(leg_index)
    errors = np.full(leg_index.shape, np.nan)
    for k, leg in enumerate(legs):
        on_leg = leg_index == k
        if on_leg.any():
            errors[on_leg] = signed_crosstrack(leg, np.asarray(north)[on_leg], np.asarray(east)[on_leg])
    return errors


def distance_along(legs: list[Leg], leg_index: int, north: float, east: float) -> float:
    """Metres of the mission covered by a boat at (north, east) steering leg `leg_index`: the legs
    before it in full, plus its position projected onto that leg (clamped to the leg)."""
    if not 0 <= leg_index < len(legs):
        return 0.0
    leg = legs[leg_index]
    done = sum(earlier.length for earlier in legs[:leg_index])
    length = leg.length
    if length == 0.0:
        return done
    along = ((north - leg.start[0]) * (leg.end[0] - leg.start[0]) + (east - leg.start[1]) * (leg.end[1] - leg.start[1])) / length
    return done + min(max(along, 0.0), length)


def acquisition_index(errors: np.ndarray) -> int | None:
    """Index of the first sample whose |error| is below `ACQUIRED_BELOW_M`; None if never."""
    below = np.flatnonzero(np.abs(np.nan_to_num(errors, nan=np.inf)) < ACQUIRED_BELOW_M)
    return int(below[0]) if below.size else None


@dataclass(frozen=True)
class CrosstrackStats:
    mean: float
    std: float
    p95: float          # of |error|
    max: float          # of |error|
    within_2m: float    # fraction of samples with |error| <= 2.0 m
    samples: int

    def as_dict(self) -> dict[str, float]:
        return {"mean": self.mean, "std": self.std, "p95": self.p95, "max": self.max,
                "within_2m": self.within_2m, "samples": self.samples}


def crosstrack_stats(errors: np.ndarray) -> CrosstrackStats:
    """Statistics of the acquired part of a crosstrack record (NaN samples, e.g. no leg, are left out).

    A record that never acquires the line has no statistics: every figure is NaN and samples is 0.
    """
    errors = np.asarray(errors, dtype=float)
    start = acquisition_index(errors)
    acquired = errors[start:] if start is not None else errors[:0]
    acquired = acquired[np.isfinite(acquired)]
    if acquired.size == 0:
        return CrosstrackStats(math.nan, math.nan, math.nan, math.nan, math.nan, 0)
    magnitude = np.abs(acquired)
    return CrosstrackStats(
        mean=float(acquired.mean()),
        std=float(acquired.std()),
        p95=float(np.percentile(magnitude, 95)),
        max=float(magnitude.max()),
        within_2m=float(np.mean(magnitude <= WITHIN_M)),
        samples=int(acquired.size),
    )
