"""Mission data model and file formats: validation, MAVLink resolution, lossless round trips."""
import json
import math
import tempfile
from dataclasses import replace

import pytest

from sim.config import DEFAULT_START_LAT, DEFAULT_START_LON
from survey.formats import (
    csv_text, load_mission, parse_csv, parse_plan, parse_wpl, plan_text, planned_home, save_mission, wpl_text,
)
from survey.model import (
    FRAME_GLOBAL,
    FRAME_LOCAL_NED,
    FRAME_MISSION,
    Mission,
    MissionError,
    Waypoint,
    check_capacity,
    mission_from_offsets,
    mission_from_positions,
)
from survey.patterns import lawnmower_rectangle, triangle_dispersion
from survey.thesis_missions import THESIS_MISSION_NAMES, thesis_mission, thesis_pattern, thesis_start_pose

RICH = Mission(
    [
        Waypoint.at(36.9637650, -122.0019100),
        Waypoint(0.0, 0.0, frame=FRAME_MISSION, command=178, param1=1.0, param2=1.4, param3=-1.0),  # DO_CHANGE_SPEED
        Waypoint.at(36.9650001, -122.0030002, z=1.5, param1=30.0, param2=12.0, param4=90.0, autocontinue=False),
        Waypoint(36.97, -122.01, frame=FRAME_GLOBAL, command=19, param1=60.0),  # LOITER_TIME
    ],
    "rich",
)
EXAMPLES = [RICH, lawnmower_rectangle(400.0, 300.0, 50.0, heading_deg=33.0), triangle_dispersion(800.0, 40.0, 5, 250.0, True)] + [
    thesis_mission(name) for name in THESIS_MISSION_NAMES
]


def test_positions_are_held_at_mission_item_int_resolution():
    wp = Waypoint.at(36.12345678912, -122.98765432198)
    assert wp.x == 361234568 / 1e7 and wp.y == -1229876543 / 1e7
    local = Waypoint.offset(12.345678, -0.00004)
    assert local.x == 12.3457 and local.y == 0.0
    assert Waypoint.at(1.0, 2.0, param2=0.1).param2 == pytest.approx(0.1, rel=1e-7)


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: Waypoint.at(95.0, 10.0), "latitude 95.0 is not within -90..90"),
        (lambda: Waypoint.at(10.0, -181.0), "longitude -181.0 is not within -180..180"),
        (lambda: Waypoint.at(math.nan, 10.0), "must be finite"),
        (lambda: Waypoint.offset(1e6, 0.0), "exceed MAVLink's \\+-214748 in frame 7"),
        (lambda: Waypoint(math.inf, 0.0, frame=FRAME_MISSION, command=178), "must be finite"),
        (lambda: Waypoint(1.0, 2.0, frame=40), "not a MAV_FRAME"),
        (lambda: Waypoint(1.0, 2.0, command=-1), "not a MAV_CMD"),
        (lambda: Waypoint.at(1.0, 2.0, param1=math.inf), "param1 must be finite"),
    ],
)
def test_bad_waypoints_are_refused_with_one_sentence(build, message):
    with pytest.raises(MissionError, match=message):
        build()


def test_commands_without_position_carry_integer_x_y():
    speed = Waypoint(math.nan, math.nan, frame=FRAME_MISSION, command=178, param2=1.5)
    assert (speed.x, speed.y) == (0.0, 0.0)  # QGC writes null for unused params 5/6
    assert Waypoint(2.4, 0.0, frame=FRAME_MISSION, command=177).x == 2.0


def test_nan_params_compare_equal_and_name_is_not_identity():
    a = Mission([Waypoint.at(1.0, 2.0)], "a")
    b = Mission([Waypoint.at(1.0, 2.0)], "b")
    assert a == b and hash(a) == hash(b)
    assert a != Mission([Waypoint.at(1.0, 2.0, param4=0.0)])


def test_relative_and_anchored_missions_convert_both_ways():
    relative = mission_from_offsets([(0.0, 0.0), (100.0, 0.0), (100.0, 250.0)])
    assert relative.is_relative
    anchored = relative.anchored(36.95, -122.0)
    assert not anchored.is_relative
    back = anchored.relative_to(36.95, -122.0)
    for original, restored in zip(relative.items, back.items):
        assert restored.x == pytest.approx(original.x, abs=0.02) and restored.y == pytest.approx(original.y, abs=0.02)
    assert anchored.items[1].x > 36.95 and anchored.items[2].y > -122.0


def test_mixed_frames_are_refused_for_geometry():
    mixed = Mission([Waypoint.at(36.9, -122.0), Waypoint.offset(10.0, 0.0)])
    with pytest.raises(MissionError, match="mixes global and relative"):
        mixed.check_single_frame()
    with pytest.raises(MissionError, match="LOCAL_NED"):
        Mission([Waypoint(10.0, 0.0, frame=FRAME_LOCAL_NED)]).check_single_frame()


def test_capacity_is_checked_before_anything_is_sent():
    mission = mission_from_positions([(36.9, -122.0 + i * 1e-3) for i in range(33)])
    with pytest.raises(MissionError, match="has 33 items but the boat holds at most 32"):
        check_capacity(mission, 32)
    with pytest.raises(MissionError, match="no items"):
        check_capacity(Mission([]), 32)
    check_capacity(mission, 33)


@pytest.mark.parametrize("mission", EXAMPLES, ids=lambda m: m.name or "mission")
@pytest.mark.parametrize("write, read", [(plan_text, parse_plan), (wpl_text, parse_wpl)], ids=["plan", "wpl"])
def test_plan_and_wpl_round_trip_unchanged(mission, write, read):
    again = read(write(mission))
    assert again == mission and again.home == planned_home(mission)


@pytest.mark.parametrize("mission", EXAMPLES[1:], ids=lambda m: m.name or "mission")
def test_csv_round_trips_plain_waypoint_missions(mission):
    text = csv_text(mission)
    assert text.splitlines()[0] == ("north_m,east_m" if mission.is_relative else "lat,lon")
    assert parse_csv(text) == mission


def test_csv_refuses_items_it_cannot_hold():
    with pytest.raises(MissionError, match="item 2 carries more than a position.*save it as .plan"):
        csv_text(RICH)


@pytest.mark.parametrize("suffix", [".plan", ".waypoints", ".csv"])
def test_files_round_trip_through_disk(tmp_path, suffix):
    mission = thesis_mission("bowtie")
    path = tmp_path / f"bowtie{suffix}"
    save_mission(mission, path)
    loaded = load_mission(path)
    assert loaded == mission and loaded.name == "bowtie"
    assert not list(tmp_path.glob("*.partial"))


def test_plan_file_is_what_qgroundcontrol_reads():
    plan = json.loads(plan_text(RICH))
    assert plan["fileType"] == "Plan" and plan["version"] == 1 and plan["mission"]["version"] == 2
    item = plan["mission"]["items"][0]
    assert item["type"] == "SimpleItem" and item["command"] == 16 and item["frame"] == 3
    assert item["params"][3] is None and item["params"][4:6] == [36.963765, -122.00191]
    assert plan["mission"]["plannedHomePosition"] == [36.963765, -122.00191, 0.0]


# As Mission Planner saves a mission (ArduPilot's convention): row 0 is home, waypoints from row 1.
MISSION_PLANNER_FILE = (
    "QGC WPL 110\n"
    "0\t1\t0\t16\t0\t0\t0\t0\t36.963765\t-122.001910\t12.340000\t1\n"
    "1\t0\t3\t16\t0.00000000\t0.00000000\t0.00000000\t0.00000000\t36.96500000\t-122.00300000\t0.000000\t1\n"
    "2\t0\t3\t16\t0.00000000\t0.00000000\t0.00000000\t0.00000000\t36.96600000\t-122.00300000\t0.000000\t1\n"
)


def test_a_mission_planner_files_home_row_is_home_not_a_waypoint():
    mission = parse_wpl(MISSION_PLANNER_FILE)
    assert [(w.frame, w.x, w.y, w.param4) for w in mission.items] == [(3, 36.965, -122.003, 0.0), (3, 36.966, -122.003, 0.0)]
    assert mission.home == (36.963765, -122.00191)
    assert parse_wpl("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t0\t0\t0\t1\n").home is None  # a tool that knew no home


@pytest.mark.parametrize("mission", EXAMPLES, ids=lambda m: m.name or "mission")
def test_wpl_we_write_has_home_in_row_0_so_pymavlink_keeps_every_waypoint(mission):
    from pymavlink import mavwp

    text = wpl_text(mission)
    rows = [line.split("\t") for line in text.splitlines()[1:]]
    assert [int(row[0]) for row in rows] == list(range(len(mission) + 1))
    assert rows[0][1:4] == ["1", "0", "16"]  # current, MAV_FRAME_GLOBAL, NAV_WAYPOINT: Mission Planner's home row
    assert (float(rows[0][8]), float(rows[0][9])) == planned_home(mission)
    loader = mavwp.MAVWPLoader()  # what MAVProxy's `wp load` reads; for ArduPilot it sends row 0 as home
    with tempfile.NamedTemporaryFile("w", suffix=".waypoints") as file:
        file.write(text)
        file.flush()
        assert loader.load(file.name) == len(mission) + 1
    assert [(loader.wp(k + 1).command, loader.wp(k + 1).x, loader.wp(k + 1).y) for k in range(len(mission))] == \
        [(w.command, pytest.approx(w.x), pytest.approx(w.y)) for w in mission.items]


def test_planned_home_is_where_the_boat_starts():
    relative = thesis_pattern("bowtie")
    assert relative.home is None and planned_home(relative) == (DEFAULT_START_LAT, DEFAULT_START_LON)  # the SITL boat
    assert planned_home(replace(relative, home=(36.95, -122.01))) == (36.95, -122.01)
    assert planned_home(relative.anchored(36.95, -122.01)) == (36.95, -122.01)
    start = thesis_start_pose("bowtie")
    assert planned_home(thesis_mission("bowtie")) == (start.lat, start.lon)  # the thesis' start, 134 m off WP 1
    assert planned_home(mission_from_positions([(36.9, -122.0), (36.91, -122.0)])) == (36.9, -122.0)


def test_a_relative_plan_carries_a_planned_home_where_the_boat_is():
    plan = json.loads(plan_text(thesis_pattern("trapezoid")))
    assert plan["mission"]["plannedHomePosition"] == [DEFAULT_START_LAT, DEFAULT_START_LON, 0.0]
    with_home = replace(thesis_pattern("trapezoid"), home=(36.95, -122.01))
    assert parse_plan(plan_text(with_home)).home == (36.95, -122.01)
    assert parse_wpl(wpl_text(with_home)).home == (36.95, -122.01)


def test_a_plan_without_planned_home_or_at_0_0_has_no_home():
    plan = json.loads(plan_text(RICH))
    plan["mission"]["plannedHomePosition"] = [0, 0, 0]
    assert parse_plan(json.dumps(plan)).home is None
    del plan["mission"]["plannedHomePosition"]
    assert parse_plan(json.dumps(plan)).home is None
    plan["mission"]["plannedHomePosition"] = [95.0, 0.0, 0.0]
    with pytest.raises(MissionError, match="plannedHomePosition: home .*not a position"):
        parse_plan(json.dumps(plan))


@pytest.mark.parametrize(
    "suffix, text, message",
    [
        (".plan", "{not json", "is not valid JSON"),
        (".plan", '{"fileType": "Plan", "mission": {"items": [{"type": "ComplexItem", "complexItemType": "survey"}]}}',
         "item 1 is a QGroundControl 'survey' item"),
        (".plan", '{"fileType": "Plan", "mission": {"items": [{"type": "SimpleItem", "command": 16, "frame": 3, '
                  '"params": [0, 0, 0, null, 95.0, 1.0, 0]}]}}', "item 1: latitude 95.0"),
        (".plan", '{"fileType": "Plan", "mission": {"items": [{"type": "SimpleItem", "command": 16, "frame": 3, '
                  '"params": [0, 0, 0]}]}}', "needs 7 params"),
        (".waypoints", "hello\n", "does not start with the 'QGC WPL 110' header"),
        (".waypoints", "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t36.9\n", "line 2 has 9 fields"),
        (".waypoints", "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\tabc\t1\t0\t1\n", "line 2 has a field that is not a number"),
        (".waypoints", "QGC WPL 110\n3\t1\t0\t16\t0\t0\t0\t0\t36.9\t1\t0\t1\n", "line 2 has index 3, expected 0"),
        (".csv", "lat,lon\n36.9,-122.0\n91.0,-122.0\n", "waypoint 2: latitude 91.0"),
        (".csv", "lat,lon\n36.9\n", "waypoint 1 has 1 columns"),
        (".csv", "lat,lon\n36.9,east\n", "not a number"),
        (".csv", "", "has no waypoints"),
        (".kml", "", "unknown extension"),
    ],
)
def test_bad_files_are_refused_naming_file_and_item(tmp_path, suffix, text, message):
    path = tmp_path / f"bad{suffix}"
    path.write_text(text)
    with pytest.raises(MissionError, match=message):
        load_mission(path)


def test_unreadable_file_is_one_sentence(tmp_path):
    with pytest.raises(MissionError, match="cannot read .*missing.plan: No such file"):
        load_mission(tmp_path / "missing.plan")
    binary = tmp_path / "binary.csv"
    binary.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(MissionError, match="is not a text file"):
        load_mission(binary)


def test_headerless_csv_is_lat_lon():
    assert parse_csv("36.9,-122.0\n36.91,-122.01\n") == mission_from_positions([(36.9, -122.0), (36.91, -122.01)])
