"""MissionWatch in lockstep: explicit time, hand-fed messages, no sockets."""
import math

import pytest

from survey import Mission, MissionWatch, Outcome, Waypoint, mission_from_offsets
from survey.model import FRAME_MISSION

AUTO = (1 | 4, 10)  # base_mode CUSTOM|AUTO, Rover custom_mode AUTO
HOLD = (1, 4)
ACTIVE, CRITICAL = 4, 5

# 0 -> 100 m north -> 100 m east -> back 100 m north: legs of 100 m each from the first waypoint
SQUARE = mission_from_offsets([(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)])


def watch(mission=SQUARE, offset=0, speed=2.0):
    w = MissionWatch(mission, speed, offset, link_timeout_s=5.0, left_auto_grace_s=2.0)
    w.begin(0.0)
    w.heartbeat(0.0, *AUTO, ACTIVE)
    return w


def test_progress_distance_to_go_and_eta():
    w = watch()
    assert w.status(0.0).current == 0 and math.isnan(w.status(0.0).distance_to_go_m)
    w.mission_current(1.0, 1)
    w.nav_output(1.0, crosstrack_m=-1.5, wp_dist_m=40.0)
    status = w.status(1.0)
    assert (status.current, status.total, status.crosstrack_m) == (2, 4, -1.5)
    assert status.distance_to_go_m == pytest.approx(40.0 + 200.0)  # to item 2, then two 100 m legs
    assert status.eta_s == pytest.approx(240.0 / 2.0)  # planned speed until a ground speed is measured
    w.groundspeed(1.0, 1.2)
    assert w.status(1.0).eta_s == pytest.approx(240.0 / 1.2)
    w.groundspeed(1.0, 0.1)  # drifting: the planned speed is the better guess
    assert w.status(1.0).eta_s == pytest.approx(120.0)
    assert w.status(1.0).outcome is Outcome.RUNNING
    assert w.status(1.0).line() == "wp 2/4 xtrack -1.5 m to go 240 m ETA 2.0 min battery ?"


def test_progress_is_distance_along_the_mission_not_the_waypoint_index():
    w = watch()
    assert w.status(0.0).path_m == pytest.approx(300.0) and w.status(0.0).done_m == 0.0
    w.mission_current(1.0, 0)
    w.nav_output(1.0, 0.0, 35.0)  # still on the way to the first waypoint: nothing of the mission done
    assert w.status(1.0).done_m == 0.0
    w.mission_current(2.0, 1)
    w.nav_output(2.0, 0.0, 40.0)  # 60 m along the first 100 m leg
    assert w.status(2.0).done_m == pytest.approx(60.0)
    w.mission_current(3.0, 3)
    w.nav_output(3.0, 0.0, 90.0)  # the last leg just begun: 2 of 4 items passed, but 210 of 300 m done
    assert w.status(3.0).done_m == pytest.approx(210.0)
    w.item_reached(4.0, 3)
    assert w.status(4.0).done_m == pytest.approx(300.0) and w.status(4.0).outcome is Outcome.COMPLETE


def test_completion_on_the_last_item_reached_even_when_hold_follows():
    w = watch()
    for seq in range(4):
        w.mission_current(seq + 1.0, seq)
        w.item_reached(seq + 1.5, seq)
    w.heartbeat(6.0, *HOLD, ACTIVE)
    status = w.status(20.0)
    assert status.outcome is Outcome.COMPLETE and status.current == 4 and status.distance_to_go_m == 0.0


def test_a_mission_that_finished_before_watching_began_is_complete():
    # `mission start`, a pause longer than the mission, then `mission watch`: the boat is in Hold,
    # its MISSION_CURRENT says COMPLETE (5) at the last item
    w = MissionWatch(SQUARE, 2.0, 1, link_timeout_s=5.0, left_auto_grace_s=2.0)
    w.begin(0.0)
    w.heartbeat(0.0, *HOLD, ACTIVE)
    w.mission_current(0.5, 4, mission_state=5)
    status = w.status(1.0)
    assert status.outcome is Outcome.COMPLETE and status.current == 4


def test_home_first_numbering_is_shifted():
    w = watch(offset=1)
    w.mission_current(1.0, 1)  # MAVLink item 1 = our first item
    assert w.status(1.0).current == 1
    w.item_reached(2.0, 3)
    assert w.status(2.0).outcome is Outcome.RUNNING
    w.item_reached(3.0, 4)
    assert w.status(3.0).outcome is Outcome.COMPLETE


def test_fault_is_reported_with_the_last_status_text():
    w = watch()
    w.mission_current(1.0, 1)
    w.status_text(2.0, "Fault: GPS lost")
    w.heartbeat(2.0, *HOLD, CRITICAL)
    status = w.status(2.0)
    assert status.outcome is Outcome.FAULT and status.reason == "the boat entered Fault mode (last message: Fault: GPS lost)"


def test_leaving_auto_fails_only_after_the_grace_period():
    w = watch()
    w.mission_current(1.0, 2)
    w.heartbeat(3.0, *HOLD, ACTIVE)
    assert w.status(4.9).outcome is Outcome.RUNNING
    status = w.status(5.1)
    assert status.outcome is Outcome.LEFT_AUTO and "before finishing item 3 of 4" in status.reason
    w.heartbeat(5.2, *AUTO, ACTIVE)  # back in Auto: running again
    assert w.status(5.3).outcome is Outcome.RUNNING


def test_link_loss_after_heartbeat_silence():
    w = watch()
    w.heartbeat(10.0, *AUTO, ACTIVE)
    assert w.status(15.0).outcome is Outcome.RUNNING
    status = w.status(15.5)
    assert status.outcome is Outcome.LINK_LOST and "no heartbeat from the boat for 6 s" in status.reason


def test_silence_from_the_start_is_link_loss():
    w = MissionWatch(SQUARE, 1.0, link_timeout_s=3.0)
    w.begin(100.0)
    assert w.status(102.0).outcome is Outcome.RUNNING and w.status(103.5).outcome is Outcome.LINK_LOST


def test_battery_shows_charge_where_known_and_voltage_otherwise():
    w = watch()
    w.battery(1.0, 0, -1.0, 12.71)  # charge unknown
    w.battery(1.0, 1, 88.0, 25.3)
    w.battery(1.0, 2, math.nan, math.nan)  # nothing usable
    status = w.status(1.0)
    assert status.battery_percent == {1: 88.0} and status.battery_voltage_v == {0: 12.71, 1: 25.3}
    assert status.line().endswith("bank0 12.71 V bank1 88%")


def test_items_without_position_are_counted_but_add_no_distance():
    mission = Mission([*SQUARE.items[:2], Waypoint(0, 0, frame=FRAME_MISSION, command=178, param2=1.0), *SQUARE.items[2:]])
    w = watch(mission)
    w.mission_current(1.0, 2)  # the speed change, then item 3 (100 m east leg) and item 4
    w.nav_output(1.0, 0.0, 10.0)
    status = w.status(1.0)
    assert status.total == 5 and status.distance_to_go_m == pytest.approx(10.0 + 200.0)
