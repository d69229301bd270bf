"""The best crosstrack figures any boat with the SeaSlug's turn limit could reach on a mission.

An IDEAL boat (kinematic bicycle model, thesis eq. 3.6/3.7: psi_dot = -v tan(delta) / L, constant
speed, instant rudder, perfect position) still has to turn at each corner with curvature at most
1/R, R = L / tan(45 deg), whatever its speed. Measured as the thesis does (`evaluation.crosstrack`:
the error against the leg being steered, which jumps at the waypoint switch), every corner costs a
least integral of e^2 dt; the straight parts cost nothing. This module finds that least cost per
corner over the manoeuvres optimal control allows (max-curvature arcs joined by straights, with the
switch point free) and turns it into the least mission std and mean.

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
from sim.rudder import RUDDER_LIMIT_RAD
from sim.vessel import WHEELBASE_M
from survey.thesis_missions import THESIS_MISSION_NAMES

MIN_TURN_RADIUS_M = WHEELBASE_M / math.tan(RUDDER_LIMIT_RAD)   # eq. 3.6 at full rudder: 5.88 m
CRUISE_MPS = 1.45            # issue 6's cruise speed (the plateau of the speed trapezoid)
PERIOD_S = 0.01              # the 100 Hz loop samples the error at this period
REPORT_SPEEDS_MPS = (1.0, 1.45, 1.9)
TARGET_STD_M = 0.3           # issue 6's calm-water target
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
class CornerBound:
    """The least-cost manoeuvre found for one corner, evaluated at the loop period."""

    turn_rad: float
    i2: float                      # integral of e^2 dt over the window, m^2 s
    i1: float                      # integral of e dt, m s
    max_error_m: float             # largest |e| against the active leg
    time_change_s: float           # window time minus the time along the legs between its ends
    switch_before_corner_m: float  # along the old leg from the switch point to the corner (< 0: after)
    departure_before_corner_m: float  # where the boat leaves the old line (< 0: past the corner)
    landing_after_corner_m: float  # where it settles on the new line (< 0: before the corner)
    segments: tuple[tuple[float, float], ...]  # (curvature 1/m, length m) between departure and landing

    @property
    def turn_deg(self) -> float:
        return math.degrees(self.turn_rad)


@dataclass(frozen=True)
class MissionBound:
    mission: str
    speed_mps: float
    path_m: float                  # planned path after waypoint 0 (the approach is acquisition)
    corners: tuple[CornerBound, ...]
    tangent_arc: tuple[tuple[float, float, float], ...]  # closed-form (i2, i1, time change) per corner

    @property
    def time_s(self) -> float:
        """Mission time after acquisition: the path at constant speed plus each manoeuvre's time change."""
        return self.path_m / self.speed_mps + sum(c.time_change_s for c in self.corners)

    @property
    def mean_m(self) -> float:
        return sum(c.i1 for c in self.corners) / self.time_s

    @property
    def std_m(self) -> float:
        return _population_std(sum(c.i2 for c in self.corners), sum(c.i1 for c in self.corners), self.time_s)

    @property
    def tangent_arc_time_s(self) -> float:
        return self.path_m / self.speed_mps + sum(t for _, _, t in self.tangent_arc)

    @property
    def tangent_arc_std_m(self) -> float:
        return _population_std(sum(i2 for i2, _, _ in self.tangent_arc), sum(i1 for _, i1, _ in self.tangent_arc),
                               self.tangent_arc_time_s)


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
    if switch_at_departure:
        lead_in = windows.length[0, 0]
        first_new = int(np.searchsorted(s[0], lead_in))
        i2 = float(period_s * (np.sum(old[0, :first_new] ** 2) + np.sum(new[0, first_new:] ** 2)))
        i1 = float(period_s * (np.sum(old[0, :first_new]) + np.sum(new[0, first_new:])))
        switch = first_new
    else:
        i2_rows, i1_rows, switch_rows = _best_switch(old, new, np.full((1, 1), period_s))
        i2, i1, switch = float(i2_rows[0]), float(i1_rows[0]), int(switch_rows[0])
        if switch == 0:   # the best switch may lie before the window: its figures would not be the least
            raise TurnBoundError(f"the best switch is at the start of the {LEAD_IN_RADII} R lead-in; lengthen it")
    active = np.concatenate([old[0, :switch], new[0, switch:]])
    switch_s = s[0, min(switch, s.shape[1] - 1)]
    ends = np.cumsum(windows.length[0])
    segment = min(int(np.searchsorted(ends, switch_s, side="right")), len(ends) - 1)
    switch_x, _, _ = _advance(windows.start_x[0, segment], windows.start_y[0, segment], windows.start_h[0, segment],
                              windows.curvature[0, segment], switch_s - (ends[segment] - windows.length[0, segment]))
    landing_along = windows.landing[0, 0] * math.cos(turn_rad) + windows.landing[0, 1] * math.sin(turn_rad)
    along_legs = -windows.start_x[0, 0] + landing_along
    return CornerBound(
        turn_rad=turn_rad, i2=i2, i1=i1, max_error_m=float(np.abs(active).max()),
        time_change_s=float((windows.total_length[0] - along_legs) / speed_mps),
        switch_before_corner_m=float(-switch_x),
        departure_before_corner_m=float(-windows.departure_x[0]),
        landing_after_corner_m=float(landing_along),
        segments=tuple((float(k), float(s_)) for k, s_ in zip(curvature[0], length[0])),
    )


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


def _refine(turn_rad: float, signs, start: np.ndarray, radius_m: float) -> np.ndarray:
    """Compass search from a grid point: try +-step on each parameter, halve the step when none helps."""
    upper = np.array([2.0 * math.pi, 2.0 * math.pi, STRAIGHT_MAX_RADII, STRAIGHT_MAX_RADII])
    best = start.copy()
    for samples, first_step, last_step in REFINE_STAGES:
        def cost(params):
            return _midpoint_cost(turn_rad, *_family(turn_rad, signs, params, radius_m), 1.0, radius_m, samples)
        best_cost = cost(best[None, :])[0]
        step = first_step
        while step > last_step:
            trials = np.clip(best + step * np.vstack([np.eye(4), -np.eye(4)]), 0.0, upper)
            costs = cost(trials)
            if costs.min() < best_cost - 1e-12:
                best, best_cost = trials[np.argmin(costs)], float(costs.min())
                step = min(2.0 * step, first_step)   # a success: stride out again along the valley
            else:
                step /= 2.0
    return best


def _check_turn(turn_rad: float) -> None:
    if not math.isfinite(turn_rad) or abs(turn_rad) > math.radians(179.0):
        raise TurnBoundError(f"turn of {turn_rad!r} rad: the bound handles finite turns up to 179 deg either way")


def best_corner(turn_rad: float, speed_mps: float = CRUISE_MPS, radius_m: float = MIN_TURN_RADIUS_M,
                period_s: float = PERIOD_S) -> CornerBound:
    """The least-i2 manoeuvre found for a corner of `turn_rad` (positive left), sampled like the loop."""
    _check_turn(turn_rad)
    if not (math.isfinite(speed_mps) and speed_mps > 0 and math.isfinite(radius_m) and radius_m > 0):
        raise TurnBoundError(f"speed {speed_mps!r} m/s and radius {radius_m!r} m must be positive")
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

    The corner windows are independent because each fits within its legs (checked); the corner at
    waypoint 0 (from the approach) is left out, which only lowers the bound.
    """
    turns, leg_lengths = mission_geometry(name_or_path)
    if not turns and sum(leg_lengths) == 0.0:
        raise TurnBoundError(f"{name_or_path}: no path after waypoint 0 to measure")
    # corners whose turns agree to 0.01 deg (the projection bends a pattern's 90 deg) share one result
    distinct: dict[float, CornerBound] = {}
    for turn in turns:
        if _search_key(turn) not in distinct:
            distinct[_search_key(turn)] = best_corner(turn, speed_mps, radius_m, period_s)
    corners = tuple(distinct[_search_key(turn)] for turn in turns)
    for k, corner in enumerate(corners):
        reach_before = max(corner.departure_before_corner_m, corner.switch_before_corner_m, 0.0)
        reach_after = max(corner.landing_after_corner_m, 0.0)
        if reach_before > leg_lengths[k] / 2 or reach_after > leg_lengths[k + 1] / 2:
            raise TurnBoundError(f"{name_or_path}: the manoeuvre at waypoint {k + 1} reaches past half its legs;"
                                 " corners are not independent there")
    tangent = tuple(tangent_arc_closed_form(turn, speed_mps, radius_m) for turn in turns)
    return MissionBound(str(name_or_path), speed_mps, sum(leg_lengths), corners, tangent)


def format_report(bounds: list[MissionBound]) -> str:
    """The per-corner table (equal turns of a mission on one row) and the mission bound table."""
    lines = [f"Ideal boat: R = L / tan(45 deg) = {MIN_TURN_RADIUS_M:.3f} m, instant rudder, error sampled every "
             f"{PERIOD_S} s; target |mean| <= {TARGET_MEAN_M} m, std <= {TARGET_STD_M} m", "",
             "per corner (best manoeuvre found; switch = distance of the switch point before the corner):",
             f"{'mission':<16}{'V m/s':>6}{'turn deg':>9}{'count':>6}{'switch m':>9}{'I2 m2s':>9}{'I1 ms':>8}"
             f"{'dT s':>7}{'max|e| m':>9}{'tangent I2':>11}  arcs (deg, + left) |straights m|"]
    for bound in bounds:
        rows: dict[float, list] = {}
        for corner, (tangent_i2, _, _) in zip(bound.corners, bound.tangent_arc):
            rows.setdefault(round(corner.turn_deg, 2), [corner, tangent_i2, 0])[2] += 1
        for turn_deg, (corner, tangent_i2, count) in rows.items():
            shape = " ".join(f"{math.degrees(s * k):+.1f}" if k else f"|{s:.2f}|" for k, s in corner.segments)
            lines.append(f"{bound.mission:<16}{bound.speed_mps:>6.2f}{turn_deg:>9.2f}{count:>6}"
                         f"{corner.switch_before_corner_m:>9.2f}{corner.i2:>9.2f}{corner.i1:>8.2f}"
                         f"{corner.time_change_s:>7.2f}{corner.max_error_m:>9.2f}{tangent_i2:>11.2f}  {shape}")
    lines += ["", "mission bound (population std and mean over the samples after acquisition):",
              f"{'mission':<16}{'V m/s':>6}{'corners':>8}{'T s':>8}{'mean m':>8}{'std m':>7}"
              f"{'tangent std':>12}{'target std':>11}"]
    for bound in bounds:
        lines.append(f"{bound.mission:<16}{bound.speed_mps:>6.2f}{len(bound.corners):>8}{bound.time_s:>8.0f}"
                     f"{bound.mean_m:>+8.4f}{bound.std_m:>7.3f}{bound.tangent_arc_std_m:>12.3f}{TARGET_STD_M:>11.2f}")
    return "\n".join(lines)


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
