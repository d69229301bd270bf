"""The missions of thesis ch. 5, as waypoint lists with the start pose the thesis used.

    from survey.thesis_missions import thesis_mission, thesis_start_pose
    mission = thesis_mission("trapezoid")          # global waypoints at the reconstructed site
    start = thesis_start_pose("trapezoid")          # where the boat started, and its heading
    relative = mission.relative_to(start.lat, start.lon)   # the same path as offsets from the start

The thesis gives no coordinates (neither does the firmware's `missions.m`, whose test missions are
harbour lines and a figure eight), so the shapes are **reconstructed** from what ch. 5 states:
- trapezoid (§5.2.1): four waypoints, 2.3 km, only left turns; start 150 m west of the first
  waypoint heading east. Rebuilt as 1000 m east, 500 m to the north-west, 800 m west.
- bowtie (§5.2.2): four waypoints, 1.3 km, long transits crossing, highly acute turns, a north-east
  and a final north-west transit; start 120 m west and 60 m north of the first waypoint facing SSE.
  Rebuilt as 500 m north-east, 300 m south, 500 m north-west.
- Algal Bloom (§5.3.1): a dense boustrophedon over a 1.0 km patch, 10.9 km, east-west lines moving
  south, ending on a western leg. Rebuilt as ten 1000 m lines 100 m apart (10 x 1000 + 9 x 100 m).
- Front Detection (§5.3.2): about 1.5 km transits about 0.5 km apart, 10.0 km, north-west transits
  with south-west legs between. Rebuilt as five 1.5 km transits (NW, SE, NW, SE, NW), each
  preceded by a 0.5 km south-west leg (5 x 1500 + 5 x 500 m), which also matches the stated timing
  of the last two north-west transits.
The sites are approximate positions off Santa Cruz (trapezoid, bowtie; Fig. 5.7) and Soquel Point
(Algal Bloom west of Front Detection; Fig. 5.12b). Where no start pose is stated, the boat starts on
the first waypoint heading along the first leg.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from survey import geodesy
from survey.model import Mission, MissionError, mission_from_offsets
from survey.patterns import lawnmower_rectangle

THESIS_MISSION_NAMES = ("trapezoid", "bowtie", "algal_bloom", "front_detection")


@dataclass(frozen=True)
class StartPose:
    """Where the boat began: metres north/east of the first waypoint, its heading, and lat/lon."""

    north_m: float
    east_m: float
    heading_deg: float
    lat: float
    lon: float


@dataclass(frozen=True)
class ThesisFacts:
    """What the thesis states about the run (planned path length, mean ground speed, duration)."""

    planned_length_m: float
    ground_speed_mps: float
    duration_s: float
    section: str


def _steps(*legs: tuple[float, float]) -> list[tuple[float, float]]:
    """Cumulative (north, east) points from (0, 0) for legs given as (heading deg, length m)."""
    points = [(0.0, 0.0)]
    for heading, length in legs:
        n, e = points[-1]
        h = math.radians(heading)
        points.append((n + length * math.cos(h), e + length * math.sin(h)))
    return points


_NW_LEG = 500.0
_SHAPES = {
    "trapezoid": lambda: mission_from_offsets(
        _steps((90.0, 1000.0), (360.0 - math.degrees(math.atan2(300.0, 400.0)), _NW_LEG), (270.0, 800.0)), "trapezoid"
    ),
    "bowtie": lambda: mission_from_offsets([(0.0, 0.0), (300.0, 400.0), (0.0, 400.0), (300.0, 0.0)], "bowtie"),
    "algal_bloom": lambda: Mission(
        lawnmower_rectangle(1000.0, 1000.0, 100.0, heading_deg=90.0, origin_ne=(50.0, 0.0)).items, "algal_bloom"
    ),
    "front_detection": lambda: mission_from_offsets(
        _steps(*[leg for heading in (315.0, 135.0, 315.0, 135.0, 315.0) for leg in ((225.0, 500.0), (heading, 1500.0))]),
        "front_detection",
    ),
}

# Approximate position of each mission's first waypoint (see the module docstring).
_SITES = {
    "trapezoid": (36.9490, -122.0060),
    "bowtie": (36.9470, -122.0150),
    "algal_bloom": (36.9440, -121.9900),
    "front_detection": (36.9420, -121.9560),
}

# Start offsets from the first waypoint and headings the thesis states; None = not stated.
_STATED_STARTS = {
    "trapezoid": (0.0, -150.0, 90.0),
    "bowtie": (60.0, -120.0, 157.5),
    "algal_bloom": None,
    "front_detection": None,
}

_FACTS = {
    "trapezoid": ThesisFacts(2300.0, 1.6, 26 * 60 + 37, "5.2.1"),
    "bowtie": ThesisFacts(1300.0, 1.6, 16 * 60 + 35, "5.2.2"),
    "algal_bloom": ThesisFacts(10900.0, 1.4, 2 * 3600 + 12 * 60, "5.3.1"),
    # §5.3.2 says "2 hours and 33 seconds"; 10.5 km at the stated 1.1 m/s is 2 h 39 min, so minutes are meant.
    "front_detection": ThesisFacts(10000.0, 1.1, 2 * 3600 + 33 * 60, "5.3.2"),
}


def _check(name: str) -> None:
    if name not in _SHAPES:
        raise MissionError(f"unknown thesis mission {name!r}; choose one of {', '.join(THESIS_MISSION_NAMES)}")


def thesis_pattern(name: str) -> Mission:
    """The mission as a relative pattern: metres north/east of its first waypoint."""
    _check(name)
    return _SHAPES[name]()


def thesis_mission(name: str) -> Mission:
    """The mission as global waypoints at its reconstructed site; its home is the thesis' start."""
    _check(name)
    lat, lon = _SITES[name]
    start = thesis_start_pose(name)
    return replace(thesis_pattern(name).anchored(lat, lon), home=(start.lat, start.lon))


def thesis_start_pose(name: str) -> StartPose:
    """The start pose the thesis reports (or, where it reports none, the first waypoint and leg)."""
    _check(name)
    stated = _STATED_STARTS[name]
    if stated is None:
        first, second = thesis_pattern(name).positions[:2]
        north, east = 0.0, 0.0
        heading = math.degrees(math.atan2(second.y - first.y, second.x - first.x)) % 360.0
    else:
        north, east, heading = stated
    site_lat, site_lon = _SITES[name]
    lat, lon = geodesy.offset_position(site_lat, site_lon, north, east)
    return StartPose(north, east, heading, lat, lon)


def thesis_facts(name: str) -> ThesisFacts:
    _check(name)
    return _FACTS[name]
