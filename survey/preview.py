"""Mission preview: path length, turns, time and energy at a water speed, and warnings the boat's
geometry implies, plus a PNG map. Energy comes from the thesis ch. 6 power model (`sim.power`).

Turns: the autopilot flies a corner by a planned rudder schedule (`autopilot.guidance.corner_plan`)
when the turn is in its table and both legs have room for the plan. Otherwise the boat starts the
turn at the switch radius r: the rudder's 45 degrees on the bicycle model's fitted wheelbase (thesis
§3.2.1, L = 5.8789 m) give a minimum turn radius R = L / tan(45 deg), so a deflection theta needs
R * tan(theta / 2) <= r to be flown without overshooting the next leg; sharper turns get a warning.
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

from autopilot.guidance.corner_plan import corner_plan
from autopilot.guidance.turns import min_turn_radius
from autopilot.params import PARAMETERS
from sim.config import PlantConfig
from sim.power import PowerConfig, mission_energy_budget
from sim.vessel import SPEED_CURVES
from survey import geodesy
from survey.model import Mission, MissionError

WHEELBASE_M = 5.8789  # thesis §3.2.1, least-squares fit
MAX_RUDDER_DEG = 45.0  # thesis §2.2
MIN_TURN_RADIUS_M = min_turn_radius(WHEELBASE_M, math.radians(MAX_RUDDER_DEG))
DEFAULT_SWITCH_RADIUS_M = 10.0  # L2+_SwitchDist default (firmware parameter table)
TURN_THRESHOLD_DEG = 1.0  # heading changes below this are a straight line, not a turn


@dataclass(frozen=True)
class Leg:
    start_index: int  # index into mission.positions (-1: the boat's start position)
    length_m: float
    initial_bearing_deg: float
    final_bearing_deg: float


@dataclass(frozen=True)
class MissionPreview:
    waypoints: int
    total_length_m: float
    turns: int
    water_speed_mps: float
    duration_s: float
    electronics_wh: float
    actuator_wh: float
    solar_wh: float
    total_wh: float
    electronics_soc_after: float
    actuator_soc_after: float
    shortest_leg_m: float
    sharpest_turn_deg: float
    warnings: tuple[str, ...] = field(default_factory=tuple)

    def to_json(self) -> str:
        data = asdict(self)
        data["warnings"] = list(self.warnings)
        return json.dumps(data, indent=2)


def flown_water_speed_mps(throttle: float | None = None) -> float:
    """The SITL boat's water speed at the throttle it flies a mission at: `throttle`, by default the
    autopilot's MIS_THROTTLE default, through the plant's throttle-to-speed curve (thesis eq. 3.4:
    1.9 m/s at full throttle)."""
    if throttle is None:
        throttle = next(spec.default for spec in PARAMETERS if spec.name == "MIS_THROTTLE")
    if not (math.isfinite(throttle) and 0.0 < throttle <= 1.0):
        raise MissionError(f"the throttle must be above 0 and at most 1, got {throttle!r}")
    return SPEED_CURVES[PlantConfig().speed_curve](throttle)


def path_legs(mission: Mission, start: tuple[float, float] | None = None) -> list[Leg]:
    """Legs between consecutive positioned items. A relative mission starts from the boat's
    position (its origin); a global one from `start` (lat, lon) when given, else its first waypoint."""
    mission.check_single_frame()
    positions = mission.positions
    if not positions:
        raise MissionError("the mission has no waypoints with a position")
    legs: list[Leg] = []
    if mission.is_relative:
        points = [(0.0, 0.0)] + [(p.x, p.y) for p in positions]
        for i, ((n1, e1), (n2, e2)) in enumerate(zip(points, points[1:])):
            length = math.hypot(n2 - n1, e2 - e1)
            if length == 0.0:
                continue
            bearing = math.degrees(math.atan2(e2 - e1, n2 - n1)) % 360.0
            legs.append(Leg(i - 1, length, bearing, bearing))
        return legs
    points = ([start] if start else []) + [(p.x, p.y) for p in positions]
    offset = -1 if start else 0
    for i, ((lat1, lon1), (lat2, lon2)) in enumerate(zip(points, points[1:])):
        length, initial, final = geodesy.geodesic(lat1, lon1, lat2, lon2)
        if length == 0.0:
            continue
        legs.append(Leg(i + offset, length, initial % 360.0, final % 360.0))
    return legs


def _deflection(incoming: Leg, outgoing: Leg) -> float:
    return abs((outgoing.initial_bearing_deg - incoming.final_bearing_deg + 180.0) % 360.0 - 180.0)


def max_turn_deg(switch_radius_m: float) -> float:
    """The sharpest deflection the boat flies from the switch circle without overshooting."""
    return 2.0 * math.degrees(math.atan(switch_radius_m / MIN_TURN_RADIUS_M))


def preview_mission(
    mission: Mission,
    water_speed_mps: float,
    solar_w: float = 0.0,
    power_config: PowerConfig | None = None,
    switch_radius_m: float = DEFAULT_SWITCH_RADIUS_M,
    start: tuple[float, float] | None = None,
) -> MissionPreview:
    """Length, turns, time, energy per bank and warnings for `mission` at a steady water speed."""
    if not (math.isfinite(water_speed_mps) and water_speed_mps > 0.0):
        raise MissionError(f"the water speed must be a positive number of m/s, got {water_speed_mps!r}")
    if not (math.isfinite(switch_radius_m) and switch_radius_m > 0.0):
        raise MissionError(f"the switch radius must be a positive number of metres, got {switch_radius_m!r}")
    legs = path_legs(mission, start)
    numbers = mission.position_numbers
    warnings: list[str] = []
    limit_deg = max_turn_deg(switch_radius_m)
    for leg in legs:
        if leg.length_m < switch_radius_m:
            warnings.append(
                f"leg {_leg_name(leg, numbers)} is {leg.length_m:.1f} m, shorter than the {switch_radius_m:g} m switch radius: "
                "the boat will switch past its end at once"
            )
    deflections = []
    for incoming, outgoing in zip(legs, legs[1:]):
        turn = _deflection(incoming, outgoing)
        deflections.append(turn)
        plan = corner_plan(math.radians(turn), water_speed_mps, WHEELBASE_M)
        if plan is not None and plan.fits(incoming.length_m, outgoing.length_m):
            continue   # flown by a planned corner
        if turn > limit_deg:
            warnings.append(
                f"the turn at waypoint {numbers[outgoing.start_index]} is {turn:.0f} deg, sharper than the {limit_deg:.0f} deg "
                f"the boat makes from a {switch_radius_m:g} m switch radius (minimum turn radius {MIN_TURN_RADIUS_M:.1f} m): "
                "expect an overshoot"
            )
    total = sum(leg.length_m for leg in legs)
    try:
        energy = mission_energy_budget(total, water_speed_mps, solar_w, power_config)
    except ValueError as exc:
        raise MissionError(str(exc)) from None
    for bank, soc in (("electronics", energy.electronics_soc_after), ("actuator", energy.actuator_soc_after)):
        if soc <= 0.0:
            warnings.append(f"the {bank} battery bank runs flat before the mission ends")
    return MissionPreview(
        waypoints=len(mission.positions),
        total_length_m=total,
        turns=sum(1 for d in deflections if d >= TURN_THRESHOLD_DEG),
        water_speed_mps=water_speed_mps,
        duration_s=energy.duration_s,
        electronics_wh=energy.electronics_wh,
        actuator_wh=energy.actuator_wh,
        solar_wh=energy.solar_wh,
        total_wh=energy.total_wh,
        electronics_soc_after=energy.electronics_soc_after,
        actuator_soc_after=energy.actuator_soc_after,
        shortest_leg_m=min((leg.length_m for leg in legs), default=0.0),
        sharpest_turn_deg=max(deflections, default=0.0),
        warnings=tuple(warnings),
    )


def _leg_name(leg: Leg, numbers: tuple[int, ...]) -> str:
    """The leg by its end waypoints' numbers (QGC's), e.g. "2->3"."""
    if leg.start_index < 0:
        return f"start->{numbers[0]}"
    return f"{numbers[leg.start_index]}->{numbers[leg.start_index + 1]}"


def plot_mission(mission: Mission, path: str | Path, title: str | None = None) -> None:
    """Write a PNG map of the planned path in metres north/east (of the first waypoint, or of the
    boat's start for a relative mission), marked like the thesis' figures: start green triangle,
    end red square, waypoints numbered as QGroundControl numbers them (WP 1 is the first item)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    mission.check_single_frame()
    positions = mission.positions
    if not positions:
        raise MissionError("the mission has no waypoints with a position to plot")
    if mission.is_relative:
        points = [(0.0, 0.0)] + [(p.x, p.y) for p in positions]
    else:
        lat0, lon0 = positions[0].x, positions[0].y
        points = [geodesy.local_ne(lat0, lon0, p.x, p.y) for p in positions]
    north = [n for n, _ in points]
    east = [e for _, e in points]
    figure = Figure(figsize=(7, 7), dpi=100)
    axes = figure.add_subplot()
    axes.plot(east, north, "k--", linewidth=1.0, label="planned path")
    axes.plot(east[0], north[0], "g^", markersize=10, label="start")
    axes.plot(east[-1], north[-1], "rs", markersize=9, label="end")
    first_label = 1 if mission.is_relative else 0
    for number, (n, e) in zip(mission.position_numbers, points[first_label:]):
        axes.annotate(f"WP {number}", (e, n), textcoords="offset points", xytext=(4, 4), fontsize=8)
    axes.set_xlabel("east (m)")
    axes.set_ylabel("north (m)")
    axes.set_aspect("equal", adjustable="datalim")
    axes.grid(True, linewidth=0.3)
    axes.legend(loc="best", fontsize=8)
    axes.set_title(title or mission.name or "mission")
    try:
        figure.savefig(path, format="png")
    except OSError as exc:
        raise MissionError(f"cannot write {path}: {exc.strerror or exc}") from None
