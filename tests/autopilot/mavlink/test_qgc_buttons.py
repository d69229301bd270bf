"""Every Fly-view button of stock QGC 4.4.5 against the real core and the plant, as QGC's ArduRover
plugin sends it (`qgc_ardurover.py`), so CI keeps them working without QGC."""
from __future__ import annotations

import math

import pytest

from autopilot.api import Mode
from autopilot.estimation.local_frame import LocalFrame
from qgc_ardurover import QgcSession
from services_harness import mavlink


@pytest.fixture(scope="module")
def mission_run():
    """Connect, upload four waypoints, disarm from the toolbar, then Start Mission from disarmed, Pause
    (Hold), Continue, "Go to location", Return and Disarm, in the order an operator presses them."""
    s = QgcSession()
    s.run(6.0)
    start = s.core.snapshot()
    frame = LocalFrame(start.lat_deg, start.lon_deg)
    points = [frame.to_global(n, e) for n, e in ((80.0, 0.0), (80.0, 80.0), (160.0, 80.0), (160.0, 0.0))]
    record = {"frame": frame, "points": points, "start": start}
    record["upload"] = s.upload_mission(points)
    record["at_dock"] = (s.vehicle.armed, s.vehicle.flying)
    record["disarm_at_dock"] = s.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0).result
    s.run(1.5)
    record["disarmed"] = (s.vehicle.armed, s.vehicle.flying)
    record["start_message"] = s.start_mission()
    s.run(0.5)
    record["after_start"] = (s.core.snapshot().mode, s.vehicle.flight_mode, s.vehicle.armed, s.vehicle.flying)
    s.run_until(lambda: s.core.snapshot().mission_current >= 2, 120.0)
    record["pause"] = s.set_flight_mode_and_validate("Hold")
    s.run(3.0)
    record["paused"] = (s.core.snapshot().mode, s.vehicle.flying, s.core.snapshot().mission_current)
    # Continue is offered to a flying vehicle; Hold is not flying, so QGC offers Start Mission again
    # and its slider goes straight to MAV_CMD_MISSION_START (armed already).
    record["continue_message"] = s.start_mission()
    s.run(1.0)
    record["continued"] = (s.core.snapshot().mode, s.core.snapshot().mission_current)
    goto = frame.to_global(60.0, 40.0)
    record["goto_ack"] = s.go_to_location(*goto).result
    s.run(0.1)
    record["goto_mode"] = s.vehicle.flight_mode
    s.run_until(lambda: math.hypot(s.plant.truth.north_m - 60.0, s.plant.truth.east_m - 40.0) < 10.0, 150.0)
    s.run(2.0)
    record["at_goto"] = (math.hypot(s.plant.truth.north_m - 60.0, s.plant.truth.east_m - 40.0),
                         s.core.snapshot().mode)
    # Guided is flying: QGC offers Continue Mission, which sets Auto
    record["flying_in_guided"] = s.vehicle.flying
    record["continue_from_guided"] = s.start_mission()
    s.run(1.0)
    record["continued_from_guided"] = (s.core.snapshot().mode, s.core.snapshot().mission_current)
    record["rtl"] = s.set_flight_mode_and_validate("RTL")
    s.run_until(lambda: s.core.snapshot().mode is Mode.HOLD, 150.0)
    record["home_distance"] = math.hypot(s.plant.truth.north_m, s.plant.truth.east_m)
    s.run(2.0)
    record["after_rtl_flying"] = s.vehicle.flying
    record["disarm"] = s.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0).result
    s.run(1.5)
    record["end"] = (s.vehicle.armed, s.vehicle.flying)
    record["session"] = s
    return record


def test_mission_uploads_and_the_boat_waits_at_the_dock(mission_run):
    assert mission_run["upload"] == mavlink.MAV_MISSION_ACCEPTED
    assert mission_run["at_dock"] == (True, False)     # "Armed", not "Flying": Disarm and Start Mission shown
    assert mission_run["disarm_at_dock"] == mavlink.MAV_RESULT_ACCEPTED
    assert mission_run["disarmed"] == (False, False)


def test_start_mission_from_disarmed_goes_through_guided_and_arms(mission_run):
    assert mission_run["start_message"] == ""
    assert mission_run["after_start"] == (Mode.AUTO, "Auto", True, True)
    sent = [(m.command, m.param1, m.param2) for m in mission_run["session"].sent if m.get_type() == "COMMAND_LONG"]
    start = sent.index((mavlink.MAV_CMD_DO_SET_MODE, 1.0, 15.0))
    assert sent[start + 1:start + 3] == [(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0, 0.0),
                                         (mavlink.MAV_CMD_MISSION_START, 0.0, 0.0)]


def test_pause_holds_and_start_mission_continues_at_the_current_waypoint(mission_run):
    assert mission_run["pause"]
    mode, flying, current = mission_run["paused"]
    assert mode is Mode.HOLD and not flying and current >= 2
    assert mission_run["continue_message"] == ""
    assert mission_run["continued"] == (Mode.AUTO, current)


def test_go_to_location_takes_the_boat_there_in_guided(mission_run):
    assert mission_run["goto_ack"] == mavlink.MAV_RESULT_ACCEPTED
    assert mission_run["goto_mode"] == "Guided"
    distance, mode = mission_run["at_goto"]
    assert distance < 12.0 and mode is Mode.GUIDED


def test_continue_mission_from_guided_resumes_the_mission(mission_run):
    assert mission_run["flying_in_guided"]
    assert mission_run["continue_from_guided"] == ""
    assert mission_run["continued_from_guided"] == (Mode.AUTO, mission_run["continued"][1])


def test_return_brings_the_boat_home_then_disarm_works(mission_run):
    assert mission_run["rtl"]
    assert mission_run["home_distance"] < 25.0
    assert not mission_run["after_rtl_flying"]
    assert mission_run["disarm"] == mavlink.MAV_RESULT_ACCEPTED
    assert mission_run["end"] == (False, False)


def test_the_toolbar_never_flickers(mission_run):
    """Each flying change is a real one: none reverts within 2 s (QGC's Disarm prompt vanished in 0.2 s)."""
    changes = mission_run["session"].vehicle.flying_changes
    gaps = [later[0] - earlier[0] for earlier, later in zip(changes, changes[1:])]
    assert changes and min(gaps) > 2.0


def test_no_warning_reaches_the_message_panel(mission_run):
    assert mission_run["session"].warnings() == []


def test_waypoint_texts_count_as_qgc_does(mission_run):
    texts = mission_run["session"].texts()
    heading = [t for t in texts if t.startswith("Heading to waypoint")]
    assert heading[0] == "Heading to waypoint 1"     # QGC's Plan view numbers the first waypoint 1
