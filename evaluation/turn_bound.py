"""The best crosstrack figures any boat with the SeaSlug's turn limit could reach on a mission.

An IDEAL boat (kinematic bicycle model, thesis eq. 3.6/3.7: psi_dot = -v tan(delta) / L, constant
speed, perfect position) still has to turn at each corner with curvature at most 1/R,
R = L / tan(45 deg). Measured as the thesis does (`evaluation.crosstrack`: the error against the leg
being steered, which jumps at the waypoint switch), every corner costs a least integral of e^2 dt;
the straight parts cost nothing. This module finds that least cost per corner, with the switch
point free, for two boats, and turns it into the least mission std and mean:
- instant rudder: curvature changes at once, so the optimal manoeuvres are max-curvature arcs joined
  by straights, and the figures do not depend on the speed;
- the real rudder (thesis Fig. 3.4, `sim.rudder`): the angle slews at 25.78 deg/s within +-45 deg, so
  the manoeuvres are rudder-rate plans (full-rate ramps and holds) and the speed matters.

    python -m evaluation.turn_bound                      # the thesis missions at 1.0, 1.45 and 1.9 m/s
    python -m evaluation.turn_bound --mission bowtie --speed 1.45

Corner frame used throughout: the corner is at the origin, the old leg arrives along +x (its line is
y = 0), the new leg leaves at angle `turn` (positive = left, counter-clockwise), and the error is
positive left of the leg, as in `evaluation.crosstrack`. Pure numpy; no wall clock.
"""
from __future__ import annotations

import argparse
import functools
import itertools
import math
import sys
from dataclasses import dataclass

import numpy as np

from evaluation.runner import EvaluationError, resolve_mission
from sim.rudder import RUDDER_LIMIT_RAD, SLEW_RATE_RPS
from sim.vessel import WHEELBASE_M
from survey.thesis_missions import THESIS_MISSION_NAMES

MIN_TURN_RADIUS_M = WHEELBASE_M / math.tan(RUDDER_LIMIT_RAD)   # eq. 3.6 at full rudder: 5.88 m
CRUISE_MPS = 1.45            # the thesis missions' cruise speed (the plateau of the speed trapezoid)
PERIOD_S = 0.01              # the 100 Hz loop samples the error at this period
REPORT_SPEEDS_MPS = (1.0, 1.45, 1.9)
TARGET_STD_M = 0.3           # the thesis missions' calm-water crosstrack target
TARGET_MEAN_M = 0.1
STRAIGHT_TURN_RAD = 1e-9     # below this the legs are one line: the corner costs nothing
LEAD_IN_RADII = 3.0          # the window starts this far before both the corner and the departure
# Search grid of the manoeuvre family: arc, straight, arc, straight, arc (arc angles are free).
# Arc angles (deg) of the grid: dense near 0, where the small counter-steering arcs of the best
# manoeuvres lie.
ARC_GRID_DEG = (0, 2.5, 5, 10, 15, 20, 30, 45, 60, 80, 100, 120, 140, 160, 180, 210, 240, 270, 300, 330)
STRAIGHT_GRID_RADII = (0.0, 0.5)
STRAIGHT_MAX_RADII = 3.0     # the refinement's bound on each straight
SEARCH_SAMPLES = 160         # samples per candidate window in the coarse search
REFINED_PATTERNS = 3         # sign patterns refined after the grid
# Compass search stages: (samples per window, first step, last step); steps in rad and radii. The
# coarse stage walks the basin, the fine one settles where the switch sample no longer moves.
REFINE_STAGES = ((400, 0.1, 1e-3), (1000, 3e-3, 2e-4))


class TurnBoundError(ValueError):
    """A corner or mission this bound does not handle; says why."""


@dataclass(frozen=True)
class CornerFigures:
    """What one manoeuvre at one corner costs, evaluated at the loop period."""

    turn_rad: float
    i2: float                      # integral of e^2 dt over the window, m^2 s
    i1: float                      # integral of e dt, m s
    max_error_m: float             # largest |e| against the active leg
    time_change_s: float           # window time minus the time along the legs between its ends
    switch_before_corner_m: float  # along the old leg from the switch point to the corner (< 0: after)
    departure_before_corner_m: float  # where the boat leaves the old line (< 0: past the corner)
    landing_after_corner_m: float  # where it settles on the new line (< 0: before the corner)

    @property
    def turn_deg(self) -> float:
        return math.degrees(self.turn_rad)


@dataclass(frozen=True)
class CornerBound(CornerFigures):
    """An instant-curvature manoeuvre: constant-curvature segments."""

    segments: tuple[tuple[float, float], ...]  # (curvature 1/m, length m) between departure and landing


@dataclass(frozen=True)
class MissionFigures:
    """Crosstrack statistics of a mission flown with one kind of manoeuvre at every corner."""

    time_s: float     # after acquisition: the path at constant speed plus each manoeuvre's time change
    mean_m: float
    std_m: float      # population std of the samples, from the corners' integrals


def _mission_figures(path_m: float, speed_mps: float, corners) -> MissionFigures:
    """Figures from per-corner (i2, i1, time change); the straights cost nothing."""
    corners = list(corners)
    time_s = path_m / speed_mps + sum(time_change for _, _, time_change in corners)
    i2, i1 = sum(c[0] for c in corners), sum(c[1] for c in corners)
    return MissionFigures(time_s, i1 / time_s, _population_std(i2, i1, time_s))


def _costs(corners) -> list[tuple[float, float, float]]:
    return [(c.i2, c.i1, c.time_change_s) for c in corners]


@dataclass(frozen=True)
class MissionBound:
    mission: str
    speed_mps: float
    path_m: float                  # planned path after waypoint 0 (the approach is acquisition)
    corners: tuple[CornerBound, ...]                       # instant-curvature optimum per corner
    tangent_arc: tuple[tuple[float, float, float], ...]    # closed-form (i2, i1, time change) per corner
    rudder_corners: tuple[RudderCornerBound, ...]          # rate-limited rudder optimum per corner
    rudder_tangent_arcs: tuple[RudderCornerBound, ...]     # the textbook turn with the real rudder

    @property
    def instant(self) -> MissionFigures:
        return _mission_figures(self.path_m, self.speed_mps, _costs(self.corners))

    @property
    def tangent(self) -> MissionFigures:
        return _mission_figures(self.path_m, self.speed_mps, self.tangent_arc)

    @property
    def rudder(self) -> MissionFigures:
        return _mission_figures(self.path_m, self.speed_mps, _costs(self.rudder_corners))

    @property
    def rudder_tangent(self) -> MissionFigures:
        return _mission_figures(self.path_m, self.speed_mps, _costs(self.rudder_tangent_arcs))


def _population_std(i2: float, i1: float, time_s: float) -> float:
    """Population std of the error samples from their integrals (samples every period over time_s)."""
    return math.sqrt(max(i2 / time_s - (i1 / time_s) ** 2, 0.0))


def tangent_arc_closed_form(turn_rad: float, speed_mps: float = CRUISE_MPS,
                            radius_m: float = MIN_TURN_RADIUS_M) -> tuple[float, float, float]:
    """(i2, i1, time change) of the textbook manoeuvre: switch R tan(D/2) before the corner, one arc.

    Against the new leg the error on the arc is e(phi) = R (1 - cos phi), phi the heading still to
    turn, from D to 0, at phi_dot = V / R; the arc is shorter than the two tangent lengths it replaces.
    """
    d = abs(turn_rad)
    sign = math.copysign(1.0, turn_rad)
    i2 = radius_m ** 3 / speed_mps * (1.5 * d - 2.0 * math.sin(d) + math.sin(2.0 * d) / 4.0)
    i1 = sign * radius_m ** 2 / speed_mps * (d - math.sin(d))
    time_change = radius_m * (d - 2.0 * math.tan(d / 2.0)) / speed_mps
    return i2, i1, time_change


# --- geometry of candidate windows, vectorised over candidates (rows) ---------------------------

def _advance(x, y, heading, curvature, s):
    """Pose after arc length s on a constant-curvature segment (curvature 0 = straight)."""
    straight = curvature == 0.0
    k = np.where(straight, 1.0, curvature)
    turned = heading + curvature * s
    x_new = x + np.where(straight, s * np.cos(heading), (np.sin(turned) - np.sin(heading)) / k)
    y_new = y + np.where(straight, s * np.sin(heading), (np.cos(heading) - np.cos(turned)) / k)
    return x_new, y_new, turned


@dataclass(frozen=True)
class _Windows:
    """Candidate windows: a lead-in on the old line, then the manoeuvre, each as a segment table."""

    start_x: np.ndarray    # (C, S + 1) segment start poses in the corner frame
    start_y: np.ndarray
    start_h: np.ndarray
    curvature: np.ndarray  # (C, S + 1); segment 0 is the lead-in
    length: np.ndarray
    departure_x: np.ndarray   # (C,) where the boat leaves the old line
    landing: np.ndarray       # (C, 2) where it reaches the new line

    @property
    def total_length(self) -> np.ndarray:
        return self.length.sum(axis=1)


def _windows(turn_rad: float, curvature: np.ndarray, length: np.ndarray, radius_m: float) -> _Windows:
    """Place each manoeuvre (rows of segments) so that it ends on the new line.

    The manoeuvre starts steady on the old line; sliding it along that line moves its end across the
    new line, so exactly one departure point makes it land (the turn is not 0 or 180 deg).
    """
    rows = curvature.shape[0]
    x, y, h = np.zeros(rows), np.zeros(rows), np.zeros(rows)
    xs, ys, hs = [], [], []
    for j in range(curvature.shape[1]):
        xs.append(x), ys.append(y), hs.append(h)
        x, y, h = _advance(x, y, h, curvature[:, j], length[:, j])
    departure = y * math.cos(turn_rad) / math.sin(turn_rad) - x
    lead_start = np.minimum(departure, 0.0) - LEAD_IN_RADII * radius_m
    zeros = np.zeros((rows, 1))
    return _Windows(
        start_x=np.hstack([lead_start[:, None], departure[:, None] + np.stack(xs, axis=1)]),
        start_y=np.hstack([zeros, np.stack(ys, axis=1)]),
        start_h=np.hstack([zeros, np.stack(hs, axis=1)]),
        curvature=np.hstack([zeros, curvature]),
        length=np.hstack([(departure - lead_start)[:, None], length]),
        departure_x=departure,
        landing=np.stack([departure + x, y], axis=1),
    )


def _errors(turn_rad: float, windows: _Windows, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Errors against the old and the new line at arc lengths s (C, M) along each window."""
    ends = np.cumsum(windows.length, axis=1)
    segment = np.minimum((s[:, :, None] >= ends[:, None, :]).sum(axis=2), windows.length.shape[1] - 1)
    begins = ends - windows.length

    def pick(table):
        return np.take_along_axis(table, segment, axis=1)

    x, y, _ = _advance(pick(windows.start_x), pick(windows.start_y), pick(windows.start_h),
                       pick(windows.curvature), s - pick(begins))
    return y, -x * math.sin(turn_rad) + y * math.cos(turn_rad)


def _best_switch(old: np.ndarray, new: np.ndarray, weight: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(i2, i1, first sample on the new leg) of the best single switch from the old line to the new one."""
    zero = np.zeros((old.shape[0], 1))
    old_before = np.hstack([zero, np.cumsum(old ** 2 * weight, axis=1)])
    new_before = np.hstack([zero, np.cumsum(new ** 2 * weight, axis=1)])
    # switching before sample k: old error on samples < k, new error on samples >= k
    cost = old_before + (new_before[:, -1:] - new_before)
    switch = np.argmin(cost, axis=1)
    rows = np.arange(old.shape[0])
    old_sum = np.hstack([zero, np.cumsum(old * weight, axis=1)])
    new_sum = np.hstack([zero, np.cumsum(new * weight, axis=1)])
    i1 = old_sum[rows, switch] + new_sum[rows, -1] - new_sum[rows, switch]
    return cost[rows, switch], i1, switch


def _midpoint_cost(turn_rad: float, curvature: np.ndarray, length: np.ndarray, speed_mps: float,
                   radius_m: float, samples: int) -> np.ndarray:
    """Least i2 of each candidate (midpoint rule, `samples` per window): the search's objective."""
    windows = _windows(turn_rad, curvature, length, radius_m)
    step = windows.total_length / samples
    s = (np.arange(samples) + 0.5)[None, :] * step[:, None]
    old, new = _errors(turn_rad, windows, s)
    i2, _, _ = _best_switch(old, new, (step / speed_mps)[:, None])
    return i2


def evaluate_corner(turn_rad: float, segments: tuple[tuple[float, float], ...], speed_mps: float = CRUISE_MPS,
                    radius_m: float = MIN_TURN_RADIUS_M, period_s: float = PERIOD_S,
                    switch_at_departure: bool = False) -> CornerBound:
    """One manoeuvre sampled like the loop (every period): its integrals, switch and time change.

    The switch is the best one at the sampling resolution, or at the departure from the old line
    when `switch_at_departure` (the textbook tangent-arc rule).
    """
    _check_turn(turn_rad)
    if abs(turn_rad) < STRAIGHT_TURN_RAD:
        raise TurnBoundError("no corner to evaluate: the legs are one line")
    curvature = np.array([[k for k, _ in segments]], dtype=float)
    length = np.array([[s for _, s in segments]], dtype=float)
    if not (np.all(np.isfinite(curvature)) and np.all(np.isfinite(length))) or np.any(length < 0) \
            or np.any(np.abs(curvature) > 1.0 / radius_m + 1e-12):
        raise TurnBoundError("segments need finite lengths >= 0 and curvatures within the turn limit")
    windows = _windows(turn_rad, curvature, length, radius_m)
    ds = speed_mps * period_s
    s = (np.arange(int(windows.total_length[0] / ds) + 1) * ds)[None, :]
    old, new = _errors(turn_rad, windows, s)
    departure_sample = int(np.searchsorted(s[0], windows.length[0, 0]))
    i2, i1, max_error, switch_x = _switch_figures(turn_rad, old[0], new[0], period_s, departure_sample,
                                                  switch_at_departure)
    landing_along = windows.landing[0, 0] * math.cos(turn_rad) + windows.landing[0, 1] * math.sin(turn_rad)
    along_legs = -windows.start_x[0, 0] + landing_along
    return CornerBound(
        turn_rad=turn_rad, i2=i2, i1=i1, max_error_m=max_error,
        time_change_s=float((windows.total_length[0] - along_legs) / speed_mps),
        switch_before_corner_m=-switch_x,
        departure_before_corner_m=float(-windows.departure_x[0]),
        landing_after_corner_m=float(landing_along),
        segments=tuple((float(k), float(s_)) for k, s_ in zip(curvature[0], length[0])),
    )


def _switch_figures(turn_rad: float, old: np.ndarray, new: np.ndarray, period_s: float, departure_sample: int,
                    switch_at_departure: bool) -> tuple[float, float, float, float]:
    """(i2, i1, largest |e|, switch point's x) of one window sampled every period.

    The switch is the best one at the sampling resolution, or at the departure sample (the
    textbook rule) when `switch_at_departure`.
    """
    if switch_at_departure:
        switch = departure_sample
        i2 = float(period_s * (np.sum(old[:switch] ** 2) + np.sum(new[switch:] ** 2)))
        i1 = float(period_s * (np.sum(old[:switch]) + np.sum(new[switch:])))
    else:
        i2_rows, i1_rows, switch_rows = _best_switch(old[None, :], new[None, :], np.full((1, 1), period_s))
        i2, i1, switch = float(i2_rows[0]), float(i1_rows[0]), int(switch_rows[0])
        if switch == 0:   # the best switch may lie before the window: its figures would not be the least
            raise TurnBoundError(f"the best switch is at the start of the {LEAD_IN_RADII} R lead-in; lengthen it")
    active = np.concatenate([old[:switch], new[switch:]])
    at = min(switch, len(old) - 1)
    # the corner frame's x from the errors against both lines (y is the old line's error)
    switch_x = (old[at] * math.cos(turn_rad) - new[at]) / math.sin(turn_rad)
    return i2, i1, float(np.abs(active).max()), float(switch_x)


def tangent_arc(turn_rad: float, speed_mps: float = CRUISE_MPS, radius_m: float = MIN_TURN_RADIUS_M,
                period_s: float = PERIOD_S) -> CornerBound:
    """The tangent-arc manoeuvre sampled like the loop (the closed form's numerical twin)."""
    arc = ((math.copysign(1.0 / radius_m, turn_rad), radius_m * abs(turn_rad)),)
    return evaluate_corner(turn_rad, arc, speed_mps, radius_m, period_s, switch_at_departure=True)


# --- the search ---------------------------------------------------------------------------------

def _family(turn_rad: float, signs: tuple[int, int, int], params: np.ndarray, radius_m: float):
    """Segment tables (arc, straight, arc, straight, arc) from rows of (a1, a2, s1, s2) in rad and radii.

    The last arc turns whatever heading is left, so every candidate ends parallel to the new leg.
    """
    a1, a2, s1, s2 = params.T
    a3 = np.mod(signs[2] * (turn_rad - signs[0] * a1 - signs[1] * a2), 2.0 * math.pi)
    k = 1.0 / radius_m
    curvature = np.broadcast_to(np.array([signs[0] * k, 0.0, signs[1] * k, 0.0, signs[2] * k]), (len(a1), 5))
    length = np.stack([a1 * radius_m, s1 * radius_m, a2 * radius_m, s2 * radius_m, a3 * radius_m], axis=1)
    return np.ascontiguousarray(curvature), length


def _compass_search(stages, start: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Compass search: try +-step on each parameter, halve the step when none helps.

    `stages` are (cost of parameter rows, first step, last step); each stage starts where the last
    one ended, so a cheap coarse cost walks the basin and a finer one settles in it.
    """
    best = start.copy()
    directions = np.vstack([np.eye(len(start)), -np.eye(len(start))])
    for cost, first_step, last_step in stages:
        best_cost = cost(best[None, :])[0]
        step = first_step
        while step > last_step:
            trials = np.clip(best + step * directions, lower, upper)
            costs = cost(trials)
            if costs.min() < best_cost - 1e-12:
                best, best_cost = trials[np.argmin(costs)], float(costs.min())
                step = min(2.0 * step, first_step)   # a success: stride out again along the valley
            else:
                step /= 2.0
    return best


def _refine(turn_rad: float, signs, start: np.ndarray, radius_m: float) -> np.ndarray:
    """Compass search of the arc family from a grid point."""
    def stage(samples, first_step, last_step):
        def cost(params):
            return _midpoint_cost(turn_rad, *_family(turn_rad, signs, params, radius_m), 1.0, radius_m, samples)
        return cost, first_step, last_step

    upper = np.array([2.0 * math.pi, 2.0 * math.pi, STRAIGHT_MAX_RADII, STRAIGHT_MAX_RADII])
    return _compass_search([stage(*spec) for spec in REFINE_STAGES], start, np.zeros(4), upper)


def _check_turn(turn_rad: float) -> None:
    if not math.isfinite(turn_rad) or abs(turn_rad) > math.radians(179.0):
        raise TurnBoundError(f"turn of {turn_rad!r} rad: the bound handles finite turns up to 179 deg either way")


def _check_speed(speed_mps: float) -> None:
    if not (math.isfinite(speed_mps) and speed_mps > 0):
        raise TurnBoundError(f"speed {speed_mps!r} m/s must be positive")


def best_corner(turn_rad: float, speed_mps: float = CRUISE_MPS, radius_m: float = MIN_TURN_RADIUS_M,
                period_s: float = PERIOD_S) -> CornerBound:
    """The least-i2 manoeuvre found for a corner of `turn_rad` (positive left), sampled like the loop."""
    _check_turn(turn_rad)
    _check_speed(speed_mps)
    if not (math.isfinite(radius_m) and radius_m > 0):
        raise TurnBoundError(f"radius {radius_m!r} m must be positive")
    if abs(turn_rad) < STRAIGHT_TURN_RAD:
        return CornerBound(turn_rad, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ())
    found = []
    for signs, params in _best_manoeuvres(_search_key(turn_rad), radius_m):
        # the last arc is re-solved for this very turn, so the manoeuvre ends exactly parallel to it
        curvature, length = _family(turn_rad, signs, params[None, :], radius_m)
        segments = tuple((float(k), float(s)) for k, s in zip(curvature[0], length[0]) if s > 0.0)
        found.append(evaluate_corner(turn_rad, segments, speed_mps, radius_m, period_s))
    found.append(tangent_arc(turn_rad, speed_mps, radius_m, period_s))
    return min(found, key=lambda corner: corner.i2)


def _search_key(turn_rad: float) -> float:
    """Turns within 0.01 deg (a mission's "90 deg" corners, bent by the map projection) share one search."""
    return math.radians(round(math.degrees(turn_rad), 2))


@functools.lru_cache(maxsize=64)
def _best_manoeuvres(turn_rad: float, radius_m: float) -> tuple[tuple[tuple[int, int, int], np.ndarray], ...]:
    """(arc signs, refined (a1, a2, s1, s2)) of the family's most promising sign patterns.

    Grid over every sign pattern of three arcs, their angles and the two straights' lengths (the
    switch point chosen optimally for each), then a compass search from the best grid point of the
    best patterns. At constant speed every integral is path geometry / V, so one search at 1 m/s
    serves every speed.
    """
    angles = np.radians(ARC_GRID_DEG)
    grid = np.array(list(itertools.product(angles, angles, STRAIGHT_GRID_RADII, STRAIGHT_GRID_RADII)))
    starts = []
    for signs in itertools.product((1, -1), repeat=3):
        costs = _midpoint_cost(turn_rad, *_family(turn_rad, signs, grid, radius_m), 1.0, radius_m, SEARCH_SAMPLES)
        starts.append((float(costs.min()), signs, grid[np.argmin(costs)]))
    best_starts = sorted(starts, key=lambda found: found[0])[:REFINED_PATTERNS]
    return tuple((signs, _refine(turn_rad, signs, start, radius_m)) for _cost, signs, start in best_starts)


# --- the real rudder: its angle slews at a limited rate -----------------------------------------
#
# The curvature is tan(delta) / L (eq. 3.3) and the blade moves at most 25.78 deg/s within +-45 deg
# (thesis Fig. 3.4, `sim.rudder`), so the manoeuvre is a rudder-rate plan: pieces of (rate, duration)
# with the rate in {-r, 0, +r} (bang-bang with singular holds: the optimal structure for a
# rate-limited actuator), starting and ending at delta = 0, steady on the old and the new line. The
# actuator's 0.08 s transport delay does not shrink what the blade can do: ordering every piece
# 0.08 s early flies the same plan, so the bound leaves the delay out (the tests replay plans that
# way through `sim.rudder.RudderActuator`). A rate limit is in time, not in path length: unlike
# the instant case, the figures depend on the speed.

RUDDER_RATE_RPS = SLEW_RATE_RPS
# The search's plans ramp at full rate to each plateau angle and hold it for a while; two plateaus
# make 5 pieces, three make 7. One plateau's hold is solved so that the heading ends on the new leg.
RUDDER_PATTERNS = ((2, 0), (2, 1), (3, 0), (3, 1), (3, 2))   # (plateaus, which one closes the heading)
PLATEAU_GRID_DEG = (-45.0, -30.0, -20.0, -12.0, -6.0, 0.0, 6.0, 12.0, 20.0, 30.0, 45.0)
CLOSING_PLATEAU_GRID_DEG = (45.0, 30.0)      # toward the turn: the hard-over that turns most of it
HOLD_GRID_S = (0.0, 0.5, 1.5)
HOLD_MAX_S = 10.0             # the refinement's bound on each free hold
RUDDER_GRID_SAMPLES = (30, 120)               # (lead-in, manoeuvre) samples per candidate in the grid
RUDDER_REFINED_PATTERNS = 3
# Compass stages: (lead-in samples, manoeuvre samples, first step, last step); steps in rad and s.
# The best plans lie in a flat valley: a finer stage moved i2 by 0.15 % at four times the cost.
RUDDER_REFINE_STAGES = ((40, 400, 0.05, 1e-3),)
END_ANGLE_TOLERANCE_RAD = 1e-9
END_HEADING_TOLERANCE_RAD = 1e-6


@dataclass(frozen=True)
class RudderCornerBound(CornerFigures):
    """A manoeuvre of the rate-limited rudder."""

    pieces: tuple[tuple[float, float], ...]   # (rudder rate rad/s, duration s) from the departure

    @property
    def plateaus(self) -> tuple[tuple[float, float], ...]:
        """(angle rad, hold s) the rudder ramps to at full rate and holds, in order; it ends back at 0."""
        start, rate, duration = _clipped_pieces(self.pieces)
        found: list[tuple[float, float]] = []
        previous_rate = 0.0
        for angle, piece_rate, piece_duration in zip(start, rate, duration):
            if piece_rate == 0.0:
                found.append((float(angle), float(piece_duration)))
            elif previous_rate * piece_rate < 0.0:
                found.append((float(angle), 0.0))   # a reversal without a hold
            previous_rate = piece_rate
        return tuple(found)


def _tan_integral(start_angle: np.ndarray, rate: np.ndarray, elapsed: np.ndarray) -> np.ndarray:
    """Integral of tan(delta) dt over `elapsed` seconds of a piece starting at `start_angle`."""
    moving = rate != 0.0
    ramp = (np.log(np.cos(start_angle)) - np.log(np.cos(start_angle + rate * elapsed))) / np.where(moving, rate, 1.0)
    return np.where(moving, ramp, np.tan(start_angle) * elapsed)


def _clipped_pieces(pieces: tuple[tuple[float, float], ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(start angle, rate, duration) per piece, a ramp that reaches +-45 deg split into ramp and hold there."""
    start, rate, duration = [], [], []
    angle = 0.0
    for piece_rate, piece_duration in pieces:
        if piece_rate != 0.0:
            to_limit = (math.copysign(RUDDER_LIMIT_RAD, piece_rate) - angle) / piece_rate
            if to_limit < piece_duration:
                start.append(angle), rate.append(piece_rate), duration.append(max(to_limit, 0.0))
                angle = math.copysign(RUDDER_LIMIT_RAD, piece_rate)
                piece_rate, piece_duration = 0.0, piece_duration - max(to_limit, 0.0)
        start.append(angle), rate.append(piece_rate), duration.append(piece_duration)
        angle += piece_rate * piece_duration
    return np.array(start), np.array(rate), np.array(duration)


def _plateau_plans(turn_rad: float, plateaus: int, closing: int, params: np.ndarray, speed_mps: float):
    """Piece tables (C, 2 plateaus + 1) of start angle, rate and duration, and which rows are feasible.

    Rows of `params`: the plateau angles (rad), then the holds (s) of every plateau but the closing
    one, whose hold is solved so the heading ends on the new leg (infeasible where it would be
    negative or undefined). Pieces: ramp to plateau 0, hold it, ramp to plateau 1, ..., ramp to 0.
    """
    rows = params.shape[0]
    angles = params[:, :plateaus]
    zero = np.zeros((rows, 1))
    ramp_from, ramp_to = np.hstack([zero, angles]), np.hstack([angles, zero])
    ramp_rate = np.sign(ramp_to - ramp_from) * RUDDER_RATE_RPS
    ramp_time = np.abs(ramp_to - ramp_from) / RUDDER_RATE_RPS
    holds = np.insert(params[:, plateaus:], closing, 0.0, axis=1)
    gain = speed_mps / WHEELBASE_M
    turned = gain * (_tan_integral(ramp_from, ramp_rate, ramp_time).sum(axis=1) + (np.tan(angles) * holds).sum(axis=1))
    with np.errstate(divide="ignore", invalid="ignore"):
        closing_hold = (turn_rad - turned) / (gain * np.tan(angles[:, closing]))
    feasible = np.isfinite(closing_hold) & (closing_hold >= 0.0)
    holds[:, closing] = np.where(feasible, closing_hold, 0.0)
    start, rate, duration = (np.empty((rows, 2 * plateaus + 1)) for _ in range(3))
    start[:, 0::2], start[:, 1::2] = ramp_from, angles
    rate[:, 0::2], rate[:, 1::2] = ramp_rate, 0.0
    duration[:, 0::2], duration[:, 1::2] = ramp_time, holds
    return start, rate, duration, feasible


def _rudder_track(start: np.ndarray, rate: np.ndarray, duration: np.ndarray, speed_mps: float,
                  step_s: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Positions (C, steps + 1) every step from the departure (origin, heading +x), eq. 3.7 kinematics.

    The heading is exact at each mid-step (the rudder angle is piecewise linear), the position
    follows by the midpoint rule; after the last piece the rudder stays at 0.
    """
    rows = start.shape[0]
    zero = np.zeros((rows, 1))
    gain = speed_mps / WHEELBASE_M
    ends = np.cumsum(duration, axis=1)
    heading_at_begin = gain * np.hstack([zero, np.cumsum(_tan_integral(start, rate, duration), axis=1)])
    begins = np.hstack([ends - duration, ends[:, -1:]])
    start, rate = np.hstack([start, zero]), np.hstack([rate, zero])   # the steady piece after the plan
    mid = (np.arange(steps) + 0.5)[None, :] * step_s[:, None]
    piece = (mid[:, :, None] >= ends[:, None, :]).sum(axis=2)

    def pick(table):
        return np.take_along_axis(table, piece, axis=1)

    heading = pick(heading_at_begin) + gain * _tan_integral(pick(start), pick(rate), mid - pick(begins))
    travel = speed_mps * step_s[:, None]
    return (np.hstack([zero, np.cumsum(travel * np.cos(heading), axis=1)]),
            np.hstack([zero, np.cumsum(travel * np.sin(heading), axis=1)]))


def _rudder_window(turn_rad: float, x: np.ndarray, y: np.ndarray, step_s: np.ndarray, speed_mps: float,
                   lead_steps: int | None = None, lead_step_s: float | None = None):
    """(old errors, new errors, time before each sample s, departure x, lead-in samples) of each window.

    The manoeuvre's track is slid along the old line so it ends on the new one; the lead-in on the
    old line before it gets `lead_steps` samples spread over it, or (one row) samples every
    `lead_step_s` in phase with the manoeuvre's.
    """
    departure = y[:, -1] * math.cos(turn_rad) / math.sin(turn_rad) - x[:, -1]
    lead_length = departure - (np.minimum(departure, 0.0) - LEAD_IN_RADII * MIN_TURN_RADIUS_M)
    if lead_step_s is None:
        lead_step = lead_length / (speed_mps * lead_steps)
    else:
        lead_steps = int(math.ceil(lead_length[0] / (speed_mps * lead_step_s)))
        lead_step = np.full(1, lead_step_s)
    lead_x = departure[:, None] - speed_mps * lead_step[:, None] * np.arange(lead_steps, 0, -1)[None, :]
    all_x = np.hstack([lead_x, departure[:, None] + x])
    all_y = np.hstack([np.zeros_like(lead_x), y])
    # the first lead-in sample's time before it is a lead-in step too: it only weighs a sample on the old line
    before = np.hstack([np.broadcast_to(lead_step[:, None], lead_x.shape), np.broadcast_to(step_s[:, None], x.shape)])
    before[:, lead_steps] = lead_step
    return all_y, -all_x * math.sin(turn_rad) + all_y * math.cos(turn_rad), before, departure, lead_steps


def _rudder_cost(turn_rad: float, plateaus: int, closing: int, params: np.ndarray, speed_mps: float,
                 lead_samples: int, samples: int) -> np.ndarray:
    """Least i2 of each plateau plan (inf where infeasible): the search's objective."""
    start, rate, duration, feasible = _plateau_plans(turn_rad, plateaus, closing, params, speed_mps)
    step = duration.sum(axis=1) / samples
    x, y = _rudder_track(start, rate, duration, speed_mps, step, samples)
    old, new, width, _, _ = _rudder_window(turn_rad, x, y, step, speed_mps, lead_steps=lead_samples)
    return np.where(feasible, _least_switch_cost(old, new, width[:, 1:]), np.inf)


def _least_switch_cost(old: np.ndarray, new: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Least i2 over a switch anywhere (not only at a sample), the squared errors linear between samples.

    A switch pinned to samples makes the cost jump as candidates change their sampling, which
    strands a compass search; the free switch lies where both squared errors are equal.
    """
    a0, a1, b0, b1 = old[:, :-1] ** 2, old[:, 1:] ** 2, new[:, :-1] ** 2, new[:, 1:] ** 2
    zero = np.zeros((old.shape[0], 1))
    old_before = np.hstack([zero, np.cumsum(width * (a0 + a1) / 2.0, axis=1)])[:, :-1]
    new_total = np.cumsum((width * (b0 + b1) / 2.0)[:, ::-1], axis=1)[:, ::-1]
    new_after = np.hstack([new_total[:, 1:], zero])
    with np.errstate(divide="ignore", invalid="ignore"):
        crossing = np.clip(np.nan_to_num((b0 - a0) / ((a1 - a0) - (b1 - b0)), nan=0.0), 0.0, 1.0)

    def inside(f):   # the interval's cost with the switch a fraction f into it
        return width * (a0 * f + (a1 - a0) * f ** 2 / 2.0 + b0 * (1.0 - f) + (b1 - b0) * (1.0 - f ** 2) / 2.0)

    # the crossing is the interval's best switch where the old error overtakes the new one, else an end is
    least_inside = np.minimum(np.minimum(inside(0.0), inside(1.0)), inside(crossing))
    return (old_before + least_inside + new_after).min(axis=1)


def evaluate_rudder_corner(turn_rad: float, pieces: tuple[tuple[float, float], ...], speed_mps: float = CRUISE_MPS,
                           period_s: float = PERIOD_S, switch_at_departure: bool = False) -> RudderCornerBound:
    """A rudder-rate plan sampled like the loop: its integrals, switch and time change.

    `pieces` are (rate rad/s, duration s) from the departure off the old line; the angle is clipped
    at +-45 deg, it must end at 0 with the heading on the new leg.
    """
    _check_turn(turn_rad)
    _check_speed(speed_mps)
    if abs(turn_rad) < STRAIGHT_TURN_RAD:
        raise TurnBoundError("no corner to evaluate: the legs are one line")
    try:
        table = np.array(pieces, dtype=float).reshape(-1, 2)
    except (TypeError, ValueError):
        table = np.full((1, 2), np.nan)
    if not np.all(np.isfinite(table)) or np.any(table[:, 1] < 0) \
            or np.any(np.abs(table[:, 0]) > RUDDER_RATE_RPS * (1.0 + 1e-12)):
        raise TurnBoundError(f"pieces need to be (rate, duration) pairs, finite durations >= 0 and rates within "
                             f"+-{math.degrees(RUDDER_RATE_RPS)} deg/s")
    start, rate, duration = (column[None, :] for column in _clipped_pieces(tuple(map(tuple, table))))
    end_angle = float(start[0, -1] + rate[0, -1] * duration[0, -1]) if len(pieces) else 0.0
    if abs(end_angle) > END_ANGLE_TOLERANCE_RAD:
        raise TurnBoundError(f"the plan ends at rudder {math.degrees(end_angle):+.3f} deg, not 0: it would keep turning")
    end_heading = speed_mps / WHEELBASE_M * float(_tan_integral(start, rate, duration).sum())
    if abs(end_heading - turn_rad) > END_HEADING_TOLERANCE_RAD:
        raise TurnBoundError(f"the plan turns {math.degrees(end_heading):+.3f} deg, the corner "
                             f"{math.degrees(turn_rad):+.3f} deg: it would not end along the new leg")
    step = np.full(1, period_s)
    x, y = _rudder_track(start, rate, duration, speed_mps, step, int(math.ceil(duration.sum() / period_s)))
    old, new, _, departure, lead_steps = _rudder_window(turn_rad, x, y, step, speed_mps, lead_step_s=period_s)
    i2, i1, max_error, switch_x = _switch_figures(turn_rad, old[0], new[0], period_s, lead_steps, switch_at_departure)
    landing_along = (departure[0] + x[0, -1]) * math.cos(turn_rad) + y[0, -1] * math.sin(turn_rad)
    window_s = lead_steps * period_s + (x.shape[1] - 1) * period_s
    along_legs = speed_mps * lead_steps * period_s - departure[0] + landing_along
    return RudderCornerBound(
        turn_rad=turn_rad, i2=i2, i1=i1, max_error_m=max_error,
        time_change_s=float(window_s - along_legs / speed_mps),
        switch_before_corner_m=-switch_x,
        departure_before_corner_m=float(-departure[0]),
        landing_after_corner_m=float(landing_along),
        pieces=tuple((float(r), float(d)) for r, d in table),
    )


def rudder_tangent_arc(turn_rad: float, speed_mps: float = CRUISE_MPS, period_s: float = PERIOD_S) -> RudderCornerBound:
    """The textbook turn flown with the real rudder: switch at the departure, ramp toward the turn at
    full rate, hold full rudder, ramp back (a turn too small for two full ramps peaks lower)."""
    _check_turn(turn_rad)
    _check_speed(speed_mps)
    gain = speed_mps / WHEELBASE_M
    turn = abs(turn_rad)
    full_ramps_turn = 2.0 * gain * -math.log(math.cos(RUDDER_LIMIT_RAD)) / RUDDER_RATE_RPS
    if turn <= full_ramps_turn:
        peak, hold = math.acos(math.exp(-turn * RUDDER_RATE_RPS / (2.0 * gain))), 0.0
    else:
        peak, hold = RUDDER_LIMIT_RAD, (turn - full_ramps_turn) / (gain * math.tan(RUDDER_LIMIT_RAD))
    rate = math.copysign(RUDDER_RATE_RPS, turn_rad)
    pieces = ((rate, peak / RUDDER_RATE_RPS), (0.0, hold), (-rate, peak / RUDDER_RATE_RPS))
    return evaluate_rudder_corner(turn_rad, pieces, speed_mps, period_s, switch_at_departure=True)


def best_rudder_corner(turn_rad: float, speed_mps: float = CRUISE_MPS, period_s: float = PERIOD_S) -> RudderCornerBound:
    """The least-i2 rudder-rate plan found for a corner of `turn_rad` (positive left) at `speed_mps`."""
    _check_turn(turn_rad)
    _check_speed(speed_mps)
    if abs(turn_rad) < STRAIGHT_TURN_RAD:
        return RudderCornerBound(turn_rad, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ())
    # the problem mirrors: search the left turn, fly its plan with the rates' signs flipped for a right one
    sign = math.copysign(1.0, turn_rad)
    found = [rudder_tangent_arc(turn_rad, speed_mps, period_s)]
    for plateaus, closing, params in _best_rudder_plans(abs(_search_key(turn_rad)), speed_mps):
        # the closing hold is re-solved for this very turn, so the plan ends exactly along it
        _, rate, duration, feasible = _plateau_plans(abs(turn_rad), plateaus, closing, params[None, :], speed_mps)
        if feasible[0]:
            pieces = tuple((sign * float(r), float(d)) for r, d in zip(rate[0], duration[0]) if d > 0.0)
            found.append(evaluate_rudder_corner(turn_rad, pieces, speed_mps, period_s))
    return min(found, key=lambda corner: corner.i2)


@functools.lru_cache(maxsize=64)
def _best_rudder_plans(turn_rad: float, speed_mps: float) -> tuple[tuple[int, int, np.ndarray], ...]:
    """(plateaus, closing plateau, refined parameters) of the most promising patterns for a left turn.

    Grid over the plateau angles and the free holds of every pattern (the switch chosen optimally
    for each candidate), then a compass search from the best grid point of the best patterns.
    """
    others, closing_angles = np.radians(PLATEAU_GRID_DEG), np.radians(CLOSING_PLATEAU_GRID_DEG)
    starts = []
    for plateaus, closing in RUDDER_PATTERNS:
        axes = [closing_angles if k == closing else others for k in range(plateaus)] + [HOLD_GRID_S] * (plateaus - 1)
        grid = np.array(list(itertools.product(*axes)))
        costs = _rudder_cost(turn_rad, plateaus, closing, grid, speed_mps, *RUDDER_GRID_SAMPLES)
        if np.isfinite(costs.min()):
            starts.append((float(costs.min()), plateaus, closing, grid[np.argmin(costs)]))
    refined = []
    for _cost, plateaus, closing, start in sorted(starts, key=lambda found: found[0])[:RUDDER_REFINED_PATTERNS]:
        def stage(lead_samples, samples, first_step, last_step, plateaus=plateaus, closing=closing):
            def cost(params):
                return _rudder_cost(turn_rad, plateaus, closing, params, speed_mps, lead_samples, samples)
            return cost, first_step, last_step

        lower = np.array([-RUDDER_LIMIT_RAD] * plateaus + [0.0] * (plateaus - 1))
        upper = np.array([RUDDER_LIMIT_RAD] * plateaus + [HOLD_MAX_S] * (plateaus - 1))
        params = _compass_search([stage(*spec) for spec in RUDDER_REFINE_STAGES], start, lower, upper)
        refined.append((plateaus, closing, params))
    return tuple(refined)


# --- missions -----------------------------------------------------------------------------------

def mission_geometry(name_or_path: str) -> tuple[list[float], list[float]]:
    """(turns at the corners after waypoint 0, positive left; lengths of the legs after waypoint 0).

    Local north/east about the start pose, as the evaluation converts them (`Mission.relative_to`).
    """
    _name, mission, start = resolve_mission(name_or_path)
    local = mission.relative_to(start.lat, start.lon).positions
    points = np.array([(p.x, p.y) for p in local])          # (north, east) metres
    legs = np.diff(points, axis=0)
    lengths = np.hypot(legs[:, 0], legs[:, 1])
    if np.any(lengths == 0.0):
        raise TurnBoundError(f"{name_or_path}: two consecutive waypoints coincide; the leg between has no direction")
    headings = np.arctan2(legs[:, 1], legs[:, 0])             # clockwise from north
    turns = [float(math.remainder(a - b, 2.0 * math.pi)) for a, b in zip(headings[:-1], headings[1:])]
    return turns, [float(length) for length in lengths]


def mission_bound(name_or_path: str, speed_mps: float = CRUISE_MPS, radius_m: float = MIN_TURN_RADIUS_M,
                  period_s: float = PERIOD_S) -> MissionBound:
    """Least mission crosstrack figures: each corner's best manoeuvre, the straights at zero error.

    Both bounds: instant curvature changes within radius_m, and the real rudder (its rate limit, the
    turn radius of its +-45 deg). The corner windows are independent because each fits within its
    legs (checked); the corner at waypoint 0 (from the approach) is left out, which only lowers the bound.
    """
    turns, leg_lengths = mission_geometry(name_or_path)
    if not turns and sum(leg_lengths) == 0.0:
        raise TurnBoundError(f"{name_or_path}: no path after waypoint 0 to measure")

    def per_corner(solve):
        # corners whose turns agree to 0.01 deg (the projection bends a pattern's 90 deg) share one result
        distinct = {}
        for turn in turns:
            if _search_key(turn) not in distinct:
                distinct[_search_key(turn)] = solve(turn)
        found = tuple(distinct[_search_key(turn)] for turn in turns)
        for k, corner in enumerate(found):
            reach_before = max(corner.departure_before_corner_m, corner.switch_before_corner_m, 0.0)
            reach_after = max(corner.landing_after_corner_m, 0.0)
            if reach_before > leg_lengths[k] / 2 or reach_after > leg_lengths[k + 1] / 2:
                raise TurnBoundError(f"{name_or_path}: the manoeuvre at waypoint {k + 1} reaches past half its"
                                     " legs; corners are not independent there")
        return found

    return MissionBound(
        str(name_or_path), speed_mps, sum(leg_lengths),
        corners=per_corner(lambda turn: best_corner(turn, speed_mps, radius_m, period_s)),
        tangent_arc=tuple(tangent_arc_closed_form(turn, speed_mps, radius_m) for turn in turns),
        rudder_corners=per_corner(lambda turn: best_rudder_corner(turn, speed_mps, period_s)),
        rudder_tangent_arcs=per_corner(lambda turn: rudder_tangent_arc(turn, speed_mps, period_s)),
    )


def _plateau_text(corner: RudderCornerBound) -> str:
    return " ".join(f"{math.degrees(angle):+.1f}/{hold:.2f}" for angle, hold in corner.plateaus)


def format_report(bounds: list[MissionBound]) -> str:
    """Per-corner tables (equal turns of a mission on one row) for both bounds, then the mission table."""
    lines = [f"Ideal boat: R = L / tan(45 deg) = {MIN_TURN_RADIUS_M:.3f} m, error sampled every {PERIOD_S} s; "
             f"target |mean| <= {TARGET_MEAN_M} m, std <= {TARGET_STD_M} m", "",
             "instant curvature, per corner (best manoeuvre found; switch = distance of the switch point before "
             "the corner):",
             f"{'mission':<16}{'V m/s':>6}{'turn deg':>9}{'count':>6}{'switch m':>9}{'I2 m2s':>9}{'I1 ms':>8}"
             f"{'dT s':>7}{'max|e| m':>9}{'tangent I2':>11}  arcs (deg, + left) |straights m|"]
    for bound in bounds:
        for corner, tangent, count in _distinct_rows(bound.corners, [i2 for i2, _, _ in bound.tangent_arc]):
            shape = " ".join(f"{math.degrees(s * k):+.1f}" if k else f"|{s:.2f}|" for k, s in corner.segments)
            lines.append(_corner_row(bound, corner, count, tangent) + f"  {shape}")
    lines += ["", f"real rudder ({math.degrees(RUDDER_RATE_RPS):.2f} deg/s, +-45 deg; the 0.08 s delay only shifts "
              "the plan), per corner: plateaus = rudder angle deg / hold s, full-rate ramps from 0, between, back to 0",
              f"{'mission':<16}{'V m/s':>6}{'turn deg':>9}{'count':>6}{'switch m':>9}{'I2 m2s':>9}{'I1 ms':>8}"
              f"{'dT s':>7}{'max|e| m':>9}{'tangent I2':>11}  plateaus"]
    for bound in bounds:
        tangents = [c.i2 for c in bound.rudder_tangent_arcs]
        for corner, tangent, count in _distinct_rows(bound.rudder_corners, tangents):
            lines.append(_corner_row(bound, corner, count, tangent) + f"  {_plateau_text(corner)}")
    lines += ["", "mission bound (population std over the samples after acquisition; mean of the rudder optimum):",
              f"{'mission':<16}{'V m/s':>6}{'corners':>8}{'T s':>8}{'mean m':>8}{'std m: tangent':>15}"
              f"{'instant opt':>12}{'rudder tangent':>15}{'rudder opt':>11}{'target':>7}"]
    for bound in bounds:
        rudder = bound.rudder
        lines.append(f"{bound.mission:<16}{bound.speed_mps:>6.2f}{len(bound.corners):>8}{rudder.time_s:>8.0f}"
                     f"{rudder.mean_m:>+8.4f}{bound.tangent.std_m:>15.3f}{bound.instant.std_m:>12.3f}"
                     f"{bound.rudder_tangent.std_m:>15.3f}{rudder.std_m:>11.3f}{TARGET_STD_M:>7.2f}")
    return "\n".join(lines)


def _distinct_rows(corners, tangent_i2s):
    """(corner, its tangent manoeuvre's i2, how many) per distinct turn of a mission, in order of first use."""
    rows: dict[float, list] = {}
    for corner, tangent_i2 in zip(corners, tangent_i2s):
        rows.setdefault(round(corner.turn_deg, 2), [corner, tangent_i2, 0])[2] += 1
    return [tuple(row) for row in rows.values()]


def _corner_row(bound: MissionBound, corner: CornerFigures, count: int, tangent_i2: float) -> str:
    return (f"{bound.mission:<16}{bound.speed_mps:>6.2f}{corner.turn_deg:>9.2f}{count:>6}"
            f"{corner.switch_before_corner_m:>9.2f}{corner.i2:>9.2f}{corner.i1:>8.2f}"
            f"{corner.time_change_s:>7.2f}{corner.max_error_m:>9.2f}{tangent_i2:>11.2f}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m evaluation.turn_bound", description=__doc__.splitlines()[0])
    parser.add_argument("--mission", action="append", default=None,
                        help="thesis mission name or mission file "
                             f"(repeatable; default: {', '.join(THESIS_MISSION_NAMES)})")
    parser.add_argument("--speed", action="append", type=float, default=None,
                        help=f"boat speed m/s (repeatable; default: {', '.join(map(str, REPORT_SPEEDS_MPS))})")
    args = parser.parse_args(argv)
    try:
        bounds = [mission_bound(name, speed) for name in (args.mission or THESIS_MISSION_NAMES)
                  for speed in (args.speed or REPORT_SPEEDS_MPS)]
    except (ValueError, EvaluationError) as error:   # TurnBoundError and the survey's MissionError included
        print(f"turn_bound: {error}", file=sys.stderr)
        return 2
    print(format_report(bounds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
