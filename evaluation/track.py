"""What one evaluation run leaves behind (the boat's true track per tick) and the figures reported from it."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from evaluation.crosstrack import acquisition_index, crosstrack_stats, mission_legs, track_crosstrack

NO_LEG = -1


@dataclass
class TrackRecorder:
    """Collects one sample per control tick; `finish` turns them into a `TrackRecord`."""

    mission: str
    start_ne: tuple[float, float]
    waypoints_ne: list[tuple[float, float]]
    _t: list[float] = field(default_factory=list)
    _north: list[float] = field(default_factory=list)
    _east: list[float] = field(default_factory=list)
    _leg: list[int] = field(default_factory=list)
    _switches: list[tuple[float, float, float]] = field(default_factory=list)

    def sample(self, t: float, north: float, east: float, leg: int) -> None:
        """True position at t and the leg being steered (the waypoint index; NO_LEG when not navigating)."""
        self._t.append(t)
        self._north.append(north)
        self._east.append(east)
        self._leg.append(leg if 0 <= leg < len(self.waypoints_ne) else NO_LEG)

    def waypoint_reached(self, t: float, north: float, east: float) -> None:
        self._switches.append((t, north, east))

    def finish(self, energy_wh: float, completed: bool, wall_s: float) -> "TrackRecord":
        north = np.asarray(self._north)
        east = np.asarray(self._east)
        legs = np.asarray(self._leg, dtype=int)
        errors = track_crosstrack(mission_legs(self.start_ne, self.waypoints_ne), legs, north, east)
        return TrackRecord(self.mission, np.asarray(self._t), north, east, legs, errors, self.start_ne,
                           list(self.waypoints_ne), list(self._switches), energy_wh, completed, wall_s)


@dataclass(frozen=True)
class TrackRecord:
    mission: str
    t: np.ndarray                 # s since the mission started
    north: np.ndarray             # true position, local metres
    east: np.ndarray
    leg: np.ndarray               # waypoint index being steered to, NO_LEG when none
    crosstrack: np.ndarray        # against that leg, positive left; NaN when no leg
    start_ne: tuple[float, float]
    waypoints_ne: list[tuple[float, float]]
    switches: list[tuple[float, float, float]]  # (t, north, east) where each waypoint was reached
    energy_wh: float              # drawn from the batteries during the run
    completed: bool               # the mission reported complete (else the horizon ended it)
    wall_s: float                 # wall-clock time the run took

    @property
    def duration_s(self) -> float:
        return float(self.t[-1] - self.t[0]) if self.t.size else 0.0

    @property
    def distance_m(self) -> float:
        return float(np.sum(np.hypot(np.diff(self.north), np.diff(self.east))))

    def summary(self) -> dict[str, float | int | str | bool]:
        """The figures `seaslug evaluate --json` writes, under the issue's key names."""
        stats = crosstrack_stats(self.crosstrack)
        acquired = acquisition_index(self.crosstrack)
        return {
            "mission": self.mission,
            "crosstrack.mean": stats.mean,
            "crosstrack.std": stats.std,
            "crosstrack.p95": stats.p95,
            "crosstrack.max": stats.max,
            "crosstrack.within_2m": stats.within_2m,
            "acquired_s": float(self.t[acquired] - self.t[0]) if acquired is not None else math.nan,
            "duration_s": self.duration_s,
            "distance_m": self.distance_m,
            "energy_wh": self.energy_wh,
            "waypoints_reached": len(self.switches),
            "waypoints_total": len(self.waypoints_ne),
            "completed": self.completed,
            "speedup": self.duration_s / self.wall_s if self.wall_s > 0 else math.nan,
        }
