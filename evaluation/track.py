"""What one evaluation run leaves behind (the boat's true track per tick) and the figures reported from it."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from evaluation.crosstrack import acquisition_index, crosstrack_stats, mission_legs, track_crosstrack

NO_LEG = -1
ENDED_COMPLETE = "mission complete"
ENDED_HORIZON = "horizon reached"


@dataclass(frozen=True)
class RunConditions:
    """The conditions a run was flown in, as its plots and their file names say them."""

    sea_state: str = "calm"
    current_ne: tuple[float, float] = (0.0, 0.0)  # m/s
    seed: int = 0

    def describe(self) -> str:
        north, east = self.current_ne
        return f"sea state {self.sea_state}, current {north:g} N {east:g} E m/s, seed {self.seed}"

    def file_tag(self) -> str:
        north, east = self.current_ne
        return f"{self.sea_state}_current{north:g}N{east:g}E_seed{self.seed}"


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
    ended: str                    # ENDED_COMPLETE, ENDED_HORIZON or "fault: <the core's reason>"
    wall_s: float                 # wall-clock time the run took
    simulated_s: float            # simulated time of the whole run, the wait for a fix included
    conditions: RunConditions = RunConditions()

    @property
    def path_crosstrack(self) -> np.ndarray:
        """Crosstrack on the planned path only: the approach from the start to waypoint 0 is NaN.

        The approach is not part of the mission as planned (thesis §5.2: the start position added
        200 m and 300 m to the planned lengths), so it counts as initial acquisition.
        """
        return np.where(self.leg >= 1, self.crosstrack, np.nan)

    @property
    def duration_s(self) -> float:
        return float(self.t[-1] - self.t[0]) if self.t.size else 0.0

    @property
    def distance_m(self) -> float:
        return float(np.sum(np.hypot(np.diff(self.north), np.diff(self.east))))

    def summary(self) -> dict[str, float | int | str | bool]:
        """The figures `seaslug evaluate --json` writes, under their published key names."""
        stats = crosstrack_stats(self.path_crosstrack)
        acquired = acquisition_index(self.path_crosstrack)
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
            "completed": self.ended == ENDED_COMPLETE,
            "ended": self.ended,
            "speedup": self.simulated_s / self.wall_s if self.wall_s > 0 else math.nan,
        }


def make_record(mission: str, t: Sequence[float], north: Sequence[float], east: Sequence[float],
                leg: Sequence[int], start_ne: tuple[float, float], waypoints_ne: list[tuple[float, float]],
                switches: list[tuple[float, float, float]], energy_wh: float, ended: str,
                wall_s: float, simulated_s: float, conditions: RunConditions = RunConditions()) -> TrackRecord:
    """A record from per-tick samples; `leg` is the waypoint index steered to (out of range = NO_LEG)."""
    legs = np.asarray(leg, dtype=int)
    legs = np.where((legs >= 0) & (legs < len(waypoints_ne)), legs, NO_LEG)
    north_a, east_a = np.asarray(north, dtype=float), np.asarray(east, dtype=float)
    errors = track_crosstrack(mission_legs(start_ne, waypoints_ne), legs, north_a, east_a)
    return TrackRecord(mission, np.asarray(t, dtype=float), north_a, east_a, legs, errors, start_ne,
                       list(waypoints_ne), list(switches), energy_wh, ended, wall_s, simulated_s, conditions)
