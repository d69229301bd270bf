"""Mission files: QGroundControl `.plan` (JSON), QGC WPL 110 (`.waypoints`, MAVProxy / Mission
Planner) and a plain CSV of `lat,lon` (or `north_m,east_m` for relative missions).

`load_mission(path)` / `save_mission(mission, path)` pick the format from the file extension. Every
problem is a `MissionError` naming the file and the item or line; nothing is half read.

Numbers are written with Python's shortest round-trip repr, so writing and re-reading a mission
gives the identical mission.

Home follows ArduPilot, whose mission item 0 is home: row 0 of a WPL file is the home position, not a
waypoint (Mission Planner and MAVProxy write it there, and QGroundControl reads a WPL 110 file's row 0
as the planned home), and `wpl_text` writes home in row 0 so those tools keep every waypoint. A
`.plan` carries it as `plannedHomePosition`. Where a mission knows no home (`Mission.home`), the
planned home is its first waypoint, or for a relative mission (offsets from wherever the boat starts)
the SITL boat's default start: the spot `seaslug sitl` and `seaslug evaluate` put a relative
mission's origin, so QGC shows the mission where that boat is rather than off 0,0.
"""
from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from mavlink_dialect.enums import MAV_CMD_NAV_WAYPOINT
from sim.config import DEFAULT_START_LAT, DEFAULT_START_LON
from survey.model import (
    FRAME_GLOBAL,
    FRAME_GLOBAL_RELATIVE_ALT,
    FRAME_LOCAL_OFFSET_NED,
    Mission,
    MissionError,
    Waypoint,
)
from survey.preview import flown_water_speed_mps

WPL_HEADER = "QGC WPL 110"
QGC_VEHICLE_TYPE_SURFACE_BOAT = 11  # MAV_TYPE_SURFACE_BOAT
QGC_FIRMWARE_GENERIC = 0  # MAV_AUTOPILOT_GENERIC
CSV_GLOBAL_HEADER = ("lat", "lon")
CSV_RELATIVE_HEADER = ("north_m", "east_m")


def planned_home(mission: Mission) -> tuple[float, float]:
    """Where the boat starts the mission: its recorded home, else its first global waypoint, else
    (relative or empty missions) the SITL boat's default start position."""
    if mission.home is not None:
        return mission.home
    first = next((p for p in mission.positions if not p.is_relative), None)
    return (first.x, first.y) if first is not None else (DEFAULT_START_LAT, DEFAULT_START_LON)


def _num(value: float) -> str:
    return repr(float(value))


# --- QGroundControl .plan ------------------------------------------------------------------------


def plan_text(mission: Mission) -> str:
    """The mission as a QGroundControl plan (JSON, version 1 / mission version 2)."""
    items = []
    for seq, item in enumerate(mission.items):
        params = [None if math.isnan(p) else p for p in (item.param1, item.param2, item.param3, item.param4, item.x, item.y, item.z)]
        items.append(
            {
                "autoContinue": item.autocontinue,
                "command": item.command,
                "doJumpId": seq + 1,
                "frame": item.frame,
                "params": params,
                "type": "SimpleItem",
            }
        )
    home = [*planned_home(mission), 0.0]
    plan = {
        "fileType": "Plan",
        "geoFence": {"circles": [], "polygons": [], "version": 2},
        "groundStation": "seaslug",
        "mission": {
            "cruiseSpeed": flown_water_speed_mps(),
            "firmwareType": QGC_FIRMWARE_GENERIC,
            "globalPlanAltitudeMode": 1,
            "hoverSpeed": flown_water_speed_mps(),
            "items": items,
            "plannedHomePosition": home,
            "vehicleType": QGC_VEHICLE_TYPE_SURFACE_BOAT,
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }
    if mission.name:
        plan["seaslugMissionName"] = mission.name
    return json.dumps(plan, indent=4) + "\n"


def _param(value: Any, where: str) -> float:
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MissionError(f"{where}: parameter {value!r} is not a number")
    return float(value)


def parse_plan(text: str, source: str = "plan") -> Mission:
    try:
        plan = json.loads(text)
    except json.JSONDecodeError as exc:
        raise MissionError(f"{source} is not valid JSON ({exc.msg} at line {exc.lineno})") from exc
    if not isinstance(plan, dict) or plan.get("fileType") != "Plan" or not isinstance(plan.get("mission"), dict):
        raise MissionError(f"{source} is not a QGroundControl plan (no fileType 'Plan' with a mission)")
    raw_items = plan["mission"].get("items")
    if not isinstance(raw_items, list):
        raise MissionError(f"{source} has no list of mission items")
    items = []
    for index, raw in enumerate(raw_items):
        where = f"{source} item {index + 1}"
        if not isinstance(raw, dict):
            raise MissionError(f"{where} is not a JSON object")
        if raw.get("type") != "SimpleItem":
            raise MissionError(
                f"{where} is a QGroundControl {raw.get('complexItemType', raw.get('type'))!r} item; "
                "only simple waypoint items are supported, so convert it to waypoints in QGroundControl first"
            )
        params = raw.get("params")
        if not isinstance(params, list) or len(params) != 7:
            raise MissionError(f"{where} needs 7 params, got {params!r}")
        values = [_param(p, where) for p in params]
        try:
            items.append(
                Waypoint(
                    x=values[4], y=values[5], z=0.0 if math.isnan(values[6]) else values[6],
                    frame=_int(raw.get("frame"), where, "frame"), command=_int(raw.get("command"), where, "command"),
                    param1=values[0], param2=values[1], param3=values[2], param4=values[3],
                    autocontinue=bool(raw.get("autoContinue", True)),
                )
            )
        except MissionError as exc:
            raise MissionError(f"{where}: {exc}") from None
    return Mission(items, str(plan.get("seaslugMissionName", "")), _plan_home(plan["mission"].get("plannedHomePosition"), source))


def _plan_home(value: Any, source: str) -> tuple[float, float] | None:
    """QGC's plannedHomePosition [lat, lon, alt]; a missing one (or QGC's 0,0 placeholder) is no home."""
    if value is None:
        return None
    if not isinstance(value, list) or len(value) != 3:
        raise MissionError(f"{source}: plannedHomePosition {value!r} is not [latitude, longitude, altitude]")
    lat, lon = (_param(v, f"{source} plannedHomePosition") for v in value[:2])
    if math.isnan(lat) or math.isnan(lon) or (lat == 0.0 and lon == 0.0):
        return None
    try:
        return Mission([], home=(lat, lon)).home
    except MissionError as exc:
        raise MissionError(f"{source}: plannedHomePosition: {exc}") from None


def _int(value: Any, where: str, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise MissionError(f"{where}: {what} {value!r} is not an integer")
    return value


# --- QGC WPL 110 -----------------------------------------------------------------------------------


def wpl_text(mission: Mission) -> str:
    """QGC WPL 110: INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 X Y Z AUTOCONTINUE, tab separated; row 0
    is home (as Mission Planner writes it), the mission's items follow from row 1."""
    lat, lon = planned_home(mission)
    # Mission Planner's home row: current, absolute-altitude frame, a waypoint at home
    home = ["0", "1", str(FRAME_GLOBAL), str(MAV_CMD_NAV_WAYPOINT), "0.0", "0.0", "0.0", "0.0", _num(lat), _num(lon), "0.0", "1"]
    lines = [WPL_HEADER, "\t".join(home)]
    for seq, item in enumerate(mission.items, start=1):
        fields = [str(seq), "0", str(item.frame), str(item.command)]
        fields += [_num(v) for v in (item.param1, item.param2, item.param3, item.param4, item.x, item.y, item.z)]
        fields.append("1" if item.autocontinue else "0")
        lines.append("\t".join(fields))
    return "\n".join(lines) + "\n"


def parse_wpl(text: str, source: str = "waypoints") -> Mission:
    lines = text.splitlines()
    if not lines or not lines[0].strip().startswith("QGC WPL"):
        raise MissionError(f"{source} does not start with the 'QGC WPL 110' header")
    version = lines[0].split()[-1]
    if version != "110":
        raise MissionError(f"{source} is QGC WPL version {version}; only version 110 is supported")
    items = []
    seen_home, home = False, None
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        where = f"{source} line {number}"
        fields = line.split()
        if len(fields) != 12:
            raise MissionError(f"{where} has {len(fields)} fields; QGC WPL 110 rows have 12")
        try:
            index, _current, frame, command = (int(f) for f in fields[:4])
            p1, p2, p3, p4, x, y, z = (float(f) for f in fields[4:11])
            autocontinue = int(fields[11])
        except ValueError:
            raise MissionError(f"{where} has a field that is not a number") from None
        expected = len(items) + seen_home
        if index != expected:
            raise MissionError(f"{where} has index {index}, expected {expected}")
        try:
            if not seen_home:  # row 0: home, never a waypoint (0,0: a tool that knew no home)
                seen_home = True
                home = None if x == 0.0 and y == 0.0 else Mission([], home=(x, y)).home
            else:
                items.append(Waypoint(x, y, z, frame, command, p1, p2, p3, p4, bool(autocontinue)))
        except MissionError as exc:
            raise MissionError(f"{where}: {exc}") from None
    return Mission(items, home=home)


# --- CSV -------------------------------------------------------------------------------------------


def csv_text(mission: Mission) -> str:
    """`lat,lon` rows (or `north_m,east_m` for a relative mission); only plain waypoints fit in it."""
    relative = mission.is_relative
    default_frame = FRAME_LOCAL_OFFSET_NED if relative else FRAME_GLOBAL_RELATIVE_ALT
    plain = Waypoint(0.0, 0.0, frame=default_frame)
    for seq, item in enumerate(mission.items):
        if (item.frame, item.command, item.z, item.param1, item.param2, item.param3, item.autocontinue) != (
            default_frame, MAV_CMD_NAV_WAYPOINT, plain.z, plain.param1, plain.param2, plain.param3, plain.autocontinue
        ) or not math.isnan(item.param4):
            raise MissionError(
                f"item {seq + 1} carries more than a position (frame {item.frame}, command {item.command}); "
                "CSV holds plain waypoints only, so save it as .plan or .waypoints"
            )
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_RELATIVE_HEADER if relative else CSV_GLOBAL_HEADER)
    for item in mission.items:
        writer.writerow([_num(item.x), _num(item.y)])
    return out.getvalue()


def parse_csv(text: str, source: str = "csv") -> Mission:
    try:
        rows = [row for row in csv.reader(io.StringIO(text)) if row and any(cell.strip() for cell in row)]
    except csv.Error as exc:  # e.g. a stray carriage return inside a field
        raise MissionError(f"{source} is not readable CSV ({exc})") from None
    if not rows:
        raise MissionError(f"{source} has no waypoints")
    header = tuple(cell.strip().lower() for cell in rows[0])
    make = Waypoint.at
    if header[:2] == CSV_RELATIVE_HEADER:
        make, rows = Waypoint.offset, rows[1:]
    elif header[:2] in (CSV_GLOBAL_HEADER, ("latitude", "longitude")):
        rows = rows[1:]
    items = []
    for number, row in enumerate(rows, start=1):
        where = f"{source} waypoint {number}"
        if len(row) != 2:
            raise MissionError(f"{where} has {len(row)} columns; expected 2 (lat,lon or north_m,east_m)")
        try:
            a, b = float(row[0]), float(row[1])
        except ValueError:
            raise MissionError(f"{where} has a value that is not a number: {','.join(row)}") from None
        try:
            items.append(make(a, b))
        except MissionError as exc:
            raise MissionError(f"{where}: {exc}") from None
    return Mission(items)


# --- dispatch by extension -------------------------------------------------------------------------

_READERS = {".plan": parse_plan, ".waypoints": parse_wpl, ".txt": parse_wpl, ".csv": parse_csv}
_WRITERS = {".plan": plan_text, ".waypoints": wpl_text, ".txt": wpl_text, ".csv": csv_text}
SUPPORTED_EXTENSIONS = tuple(_READERS)


def _format_of(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in _READERS:
        raise MissionError(f"{path} has an unknown extension; use one of {', '.join(SUPPORTED_EXTENSIONS)}")
    return suffix


def load_mission(path: str | Path) -> Mission:
    """Read a mission file (.plan, .waypoints/.txt, .csv)."""
    path = Path(path)
    suffix = _format_of(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise MissionError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise MissionError(f"{path} is not a text file") from None
    mission = _READERS[suffix](text, str(path))
    return mission if mission.name else replace(mission, name=path.stem)


def save_mission(mission: Mission, path: str | Path) -> None:
    """Write a mission file; the format follows the extension. The file is complete or untouched."""
    path = Path(path)
    text = _WRITERS[_format_of(path)](mission)
    temporary = path.with_name(path.name + ".partial")
    try:
        temporary.write_text(text, encoding="utf-8")
        temporary.replace(path)
    except OSError as exc:
        temporary.unlink(missing_ok=True)
        raise MissionError(f"cannot write {path}: {exc.strerror or exc}") from None
