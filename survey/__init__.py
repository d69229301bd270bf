"""Scripted missions for the SeaSlug: plan, check, upload and watch surveys (thesis §2.6, §5.3).

The `seaslug mission` command is built on exactly this API, so a notebook can do what the shell does:

    from survey import *
    mission = lawnmower_rectangle(1000, 1000, spacing_for("dense"), heading_deg=90)   # relative
    save_mission(mission.anchored(36.944, -121.990), "bloom.plan")                    # or keep it relative
    print(preview_mission(load_mission("bloom.plan"), water_speed_mps=flown_water_speed_mps()).to_json())
    plot_mission(mission, "bloom.png")

    async with connect("udpin://0.0.0.0:14540") as boat:   # MAVSDK connection URL
        await boat.upload(mission, verify=True)             # mission_raw; relative = LOCAL_OFFSET_NED
        await boat.start()
        final = await watch_mission(boat, flown_water_speed_mps(), lambda status: print(status.line()))

Data model (`survey.model`): `Mission` (ordered `Waypoint` items) and `Waypoint` (one MAVLink
mission item: `Waypoint.at(lat, lon)`, `Waypoint.offset(north_m, east_m)`); `MissionError` carries
one sentence for every refusal. Files (`survey.formats`): `load_mission` / `save_mission` for
QGroundControl `.plan`, QGC WPL 110 `.waypoints` and `lat,lon` CSV. Patterns (`survey.patterns`):
`lawnmower_rectangle`, `lawnmower_polygon`, `lawnmower_over`, `triangle_dispersion`,
`out_and_back`; thesis missions (`survey.thesis_missions`): `thesis_mission`, `thesis_pattern`,
`thesis_start_pose`, `thesis_facts`. Preview (`survey.preview`): `preview_mission`,
`plot_mission`, `flown_water_speed_mps`. Live boat (`survey.vehicle`, MAVSDK): `connect` -> `Boat` with `upload`,
`download`, `clear`, `start`. Watching (`survey.watch`): `watch_mission`, `MissionWatch`, `Outcome`.
"""
from survey.formats import SUPPORTED_EXTENSIONS, csv_text, load_mission, parse_csv, parse_plan, parse_wpl, plan_text, save_mission, wpl_text
from survey.model import Mission, MissionError, Waypoint, check_capacity, mission_from_offsets, mission_from_positions
from survey.patterns import (
    DENSITY_SPACING_M,
    lawnmower_over,
    lawnmower_polygon,
    lawnmower_rectangle,
    out_and_back,
    spacing_for,
    triangle_dispersion,
)
from survey.preview import DEFAULT_SWITCH_RADIUS_M, MissionPreview, flown_water_speed_mps, plot_mission, preview_mission
from survey.thesis_missions import THESIS_MISSION_NAMES, StartPose, ThesisFacts, thesis_facts, thesis_mission, thesis_pattern, thesis_start_pose
from survey.vehicle import DEFAULT_URL, Boat, VehicleError, connect
from survey.watch import MissionWatch, Outcome, WatchStatus, follow, watch_mission

__all__ = [
    "DEFAULT_SWITCH_RADIUS_M", "DEFAULT_URL", "DENSITY_SPACING_M", "SUPPORTED_EXTENSIONS", "THESIS_MISSION_NAMES",
    "Boat", "Mission", "MissionError", "MissionPreview", "MissionWatch", "Outcome", "StartPose", "ThesisFacts",
    "VehicleError", "WatchStatus", "Waypoint",
    "check_capacity", "connect", "csv_text", "flown_water_speed_mps", "follow", "lawnmower_over", "lawnmower_polygon", "lawnmower_rectangle",
    "load_mission", "mission_from_offsets", "mission_from_positions", "out_and_back", "parse_csv", "parse_plan",
    "parse_wpl", "plan_text", "plot_mission", "preview_mission", "save_mission", "spacing_for", "thesis_facts",
    "thesis_mission", "thesis_pattern", "thesis_start_pose", "triangle_dispersion", "watch_mission", "wpl_text",
]
