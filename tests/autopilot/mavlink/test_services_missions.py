"""Mission protocol through MAVLink bytes: transfers with loss, atomicity, every refusal code."""
from __future__ import annotations

import math
import random

import pytest

from autopilot.api import CommandResult, MissionFrame, Refusal
from autopilot.mavlink import MavlinkServices
from services_fake_core import FakeCore
from services_gcs_clients import download, upload, waypoint
from services_harness import GroundStation, Harness, mavlink


def make(profile="rover", capacity=200, *stations):
    core = FakeCore()
    core.mission.capacity = capacity
    return core, Harness(MavlinkServices(core, profile=profile), *stations)


def plan(gs, n, offset=1, frame=6):
    """QGC-style plan: item 0 = home when offset is 1, then n waypoints."""
    items = [waypoint(gs, 0, 36.9, -122.0, frame=0)] if offset else []
    items += [waypoint(gs, i + offset, 36.96 + i * 1e-4, -122.0 + i * 1e-4, frame=frame) for i in range(n)]
    return items


def test_hundred_waypoints_up_and_down_with_ten_percent_loss_each_way():
    gs = GroundStation("qgc", rng=random.Random(20261213), drop_up=0.1, drop_down=0.1)
    core, h = make("rover", 200, gs)
    result, resends = upload(h, plan(gs, 100))
    assert result == mavlink.MAV_MISSION_ACCEPTED
    stored = core.mission.items()
    assert len(stored) == 100 and core.mission.replacements == 1
    assert [item.seq for item in stored] == list(range(100))
    assert stored[42].x == pytest.approx(36.96 + 42e-4) and stored[42].y == pytest.approx(-122.0 + 42e-4)
    assert stored[42].frame == MissionFrame.GLOBAL_RELATIVE_ALT_INT
    items, rerequests = download(h)
    assert items is not None and len(items) == 101
    assert (items[0].x, items[0].y) == (369640000, -1220020000)   # item 0 is the actual home
    assert [(m.x, m.y) for m in items[1:]] == [(round((36.96 + i * 1e-4) * 1e7), round((-122.0 + i * 1e-4) * 1e7))
                                               for i in range(100)]
    assert gs.dropped > 10 and resends + rerequests > 0      # the loss really happened and was recovered


def test_generic_profile_has_no_home_item():
    core, h = make("generic")
    result, _ = upload(h, plan(h.gcs, 3, offset=0))
    assert result == mavlink.MAV_MISSION_ACCEPTED and len(core.mission.items()) == 3
    items, _ = download(h)
    assert [m.seq for m in items] == [0, 1, 2] and items[0].x == round(36.96 * 1e7)


def test_vehicle_retries_requests_every_250_ms_then_cancels_and_keeps_old_mission():
    core, h = make()
    core.load_waypoints(2)
    before = core.mission.items()
    h.send(h.gcs.mav.mission_count_encode(1, 1, 4, 0))
    h.run(3.0)   # the ground station never answers
    requests = h.gcs.received("MISSION_REQUEST_INT")
    assert [r.seq for r in requests] == [0] * 6       # first request + 5 retries
    acks = h.gcs.received("MISSION_ACK")
    assert [a.type for a in acks] == [mavlink.MAV_MISSION_OPERATION_CANCELLED]
    assert core.mission.items() == before


def test_failed_upload_leaves_old_mission_untouched_with_precise_code():
    core, h = make()
    core.load_waypoints(2)
    before = core.mission.items()
    items = plan(h.gcs, 3)
    items[2] = waypoint(h.gcs, 2, 95.0, -122.0, frame=0)    # latitude out of range
    result, _ = upload(h, items)
    assert result == mavlink.MAV_MISSION_INVALID_PARAM5_X
    assert core.mission.items() == before


def test_refusal_reason_is_announced():
    core, h = make()
    items = plan(h.gcs, 2)
    items[1] = waypoint(h.gcs, 1, 36.9, -122.0, command=31000)   # a command the store refuses
    h.send(h.gcs.mav.mission_count_encode(1, 1, len(items), 0))
    for item in items:
        h.send(item)
    acks = h.gcs.received("MISSION_ACK")
    assert acks[-1].type == mavlink.MAV_MISSION_UNSUPPORTED
    assert "item 1" in h.gcs.texts()[-1]


def test_unsupported_frame_is_refused():
    core, h = make()
    items = plan(h.gcs, 2)
    items[2] = waypoint(h.gcs, 2, 36.9, -122.0, frame=mavlink.MAV_FRAME_BODY_FRD)
    result, _ = upload(h, items)
    assert result == mavlink.MAV_MISSION_UNSUPPORTED_FRAME and core.mission.items() == ()


def test_too_many_items_is_no_space():
    core, h = make(capacity=10)
    h.send(h.gcs.mav.mission_count_encode(1, 1, 12, 0))    # home + 11
    assert h.gcs.received("MISSION_ACK")[0].type == mavlink.MAV_MISSION_NO_SPACE
    assert h.gcs.received("MISSION_REQUEST_INT") == []


@pytest.mark.parametrize("mission_type", [mavlink.MAV_MISSION_TYPE_FENCE, mavlink.MAV_MISSION_TYPE_RALLY])
def test_fence_and_rally_are_unsupported(mission_type):
    core, h = make()
    h.send(h.gcs.mav.mission_count_encode(1, 1, 3, mission_type))
    h.send(h.gcs.mav.mission_request_list_encode(1, 1, mission_type))
    h.send(h.gcs.mav.mission_clear_all_encode(1, 1, mission_type))
    acks = h.gcs.received("MISSION_ACK")
    assert [(a.type, a.mission_type) for a in acks] == [(mavlink.MAV_MISSION_UNSUPPORTED, mission_type)] * 3


def test_second_ground_station_cannot_take_over_an_upload():
    qgc, other = GroundStation("qgc"), GroundStation("other", sysid=200, compid=190)
    core, h = make("rover", 200, qgc, other)
    h.send(qgc.mav.mission_count_encode(1, 1, 3, 0), "qgc")
    h.send(other.mav.mission_count_encode(1, 1, 2, 0), "other")
    h.send(other.mav.mission_request_list_encode(1, 1, 0), "other")
    h.send(other.mav.mission_clear_all_encode(1, 1, 0), "other")
    h.send(waypoint(other, 0, 36.9, -122.0), "other")
    assert [a.type for a in other.received("MISSION_ACK")] == [mavlink.MAV_MISSION_DENIED] * 4
    assert all(a.target_system == 200 for a in other.received("MISSION_ACK"))
    # the first one is unaffected and completes
    for item in plan(qgc, 2):
        h.send(item, "qgc")
    assert qgc.received("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ACCEPTED
    assert len(core.mission.items()) == 2


def test_download_request_out_of_range_is_invalid_sequence():
    core, h = make()
    core.load_waypoints(2)
    h.send(h.gcs.mav.mission_request_list_encode(1, 1, 0))
    assert h.gcs.received("MISSION_COUNT")[0].count == 3
    h.send(h.gcs.mav.mission_request_int_encode(1, 1, 7, 0))
    assert h.gcs.received("MISSION_ACK")[0].type == mavlink.MAV_MISSION_INVALID_SEQUENCE


def test_download_count_is_resent_every_1500_ms():
    core, h = make()
    h.send(h.gcs.mav.mission_request_list_encode(1, 1, 0))
    h.run(4.0)
    assert len(h.gcs.received("MISSION_COUNT")) == 3     # t = 0, 1.5, 3.0


def test_legacy_mission_item_and_request_are_answered_with_int_forms():
    core, h = make("generic")
    h.send(h.gcs.mav.mission_count_encode(1, 1, 1, 0))
    h.send(h.gcs.mav.mission_item_encode(1, 1, 0, 3, 16, 0, 1, 0, 0, 0, math.nan, 36.97, -122.01, 0.0, 0))
    assert h.gcs.received("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ACCEPTED
    assert core.mission.items()[0].x == pytest.approx(36.97)
    h.send(h.gcs.mav.mission_request_list_encode(1, 1, 0))
    h.send(h.gcs.mav.mission_request_encode(1, 1, 0, 0))
    item = h.gcs.received("MISSION_ITEM_INT")[0]
    # float32 in the legacy message carries latitude to about 4e-6 degrees
    assert item.frame == 3 and abs(item.x - 369700000) < 50 and abs(item.y + 1220100000) < 50


def test_local_frames_and_do_change_speed_items_survive_the_round_trip():
    core, h = make("generic")
    gs = h.gcs
    items = [
        gs.mav.mission_item_int_encode(1, 1, 0, mavlink.MAV_FRAME_LOCAL_NED, 16, 0, 1, 0, 0, 0, math.nan,
                                       1_250_000, -500_000, 0.0, 0),     # 125 m north, 50 m west
        gs.mav.mission_item_int_encode(1, 1, 1, mavlink.MAV_FRAME_MISSION, 178, 0, 1, 1, 1.5, -1, 0, 0, 0,
                                       math.nan, 0),                     # MAVSDK's speed item
        waypoint(gs, 2, 36.96, -122.0, frame=3),
    ]
    result, _ = upload(h, items)
    assert result == mavlink.MAV_MISSION_ACCEPTED
    stored = core.mission.items()
    assert (stored[0].x, stored[0].y) == (125.0, -50.0)
    assert (stored[1].command, stored[1].param2) == (178, 1.5)
    got, _ = download(h)
    assert (got[0].x, got[0].y, got[0].frame) == (1_250_000, -500_000, mavlink.MAV_FRAME_LOCAL_NED)
    assert (got[1].command, got[1].param2, got[1].frame) == (178, 1.5, mavlink.MAV_FRAME_MISSION)


def test_lost_final_ack_is_repeated_when_the_last_item_comes_again():
    core, h = make()
    items = plan(h.gcs, 1)
    h.send(h.gcs.mav.mission_count_encode(1, 1, 2, 0))
    for item in items:
        h.send(item)
    h.send(items[-1])
    acks = h.gcs.received("MISSION_ACK")
    assert [a.type for a in acks] == [mavlink.MAV_MISSION_ACCEPTED] * 2 and core.mission.replacements == 1


def test_clear_and_empty_upload():
    core, h = make()
    core.load_waypoints(3)
    h.send(h.gcs.mav.mission_clear_all_encode(1, 1, 0))
    assert h.gcs.received("MISSION_ACK")[0].type == mavlink.MAV_MISSION_ACCEPTED and core.mission.items() == ()
    core.load_waypoints(3)
    h.gcs.take()
    result, _ = upload(h, plan(h.gcs, 0))          # QGC's empty plan: home only
    assert result == mavlink.MAV_MISSION_ACCEPTED and core.mission.items() == ()


def test_set_current_by_message_and_command():
    core, h = make()
    core.load_waypoints(4)
    h.send(h.gcs.mav.mission_set_current_encode(1, 1, 3))
    assert core.called("set_current_waypoint") == [(0.0, 2)]
    assert h.gcs.received("MISSION_CURRENT")[-1].seq == 3
    h.send(h.gcs.mav.command_long_encode(1, 1, mavlink.MAV_CMD_DO_SET_MISSION_CURRENT, 0, 2, 0, 0, 0, 0, 0, 0))
    assert h.gcs.received("COMMAND_ACK")[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert h.gcs.received("MISSION_CURRENT")[-1].seq == 2
    h.send(h.gcs.mav.command_long_encode(1, 1, mavlink.MAV_CMD_DO_SET_MISSION_CURRENT, 0, 9, 0, 0, 0, 0, 0, 0))
    assert h.gcs.received("COMMAND_ACK")[-1].result == mavlink.MAV_RESULT_DENIED
    assert "no mission item" in h.gcs.texts()[-1]


def test_messages_for_another_system_are_ignored():
    core, h = make()
    h.send(h.gcs.mav.mission_count_encode(7, 1, 3, 0))
    h.send(h.gcs.mav.mission_request_list_encode(7, 1, 0))
    assert h.gcs.inbox == []



def test_guided_goto_item_repositions():
    core, h = make()
    goto = h.gcs.mav.mission_item_int_encode(1, 1, 0, 0, 16, 2, 1, 0, 0, 0, math.nan, 369700000, -1220100000, 0.0, 0)
    h.send(goto)
    assert h.gcs.received("MISSION_ACK")[0].type == mavlink.MAV_MISSION_ACCEPTED
    assert core.called("reposition") == [(0.0, pytest.approx(36.97), pytest.approx(-122.01))]
    assert core.mission.replacements == 0


def test_guided_goto_refusals():
    core, h = make()
    local = h.gcs.mav.mission_item_int_encode(1, 1, 0, mavlink.MAV_FRAME_LOCAL_NED, 16, 2, 1, 0, 0, 0, 0, 10, 10, 0, 0)
    h.send(local)
    core.refusals["reposition"] = CommandResult.refused(Refusal.TEMPORARILY_REJECTED, "no position fix")
    h.send(h.gcs.mav.mission_item_int_encode(1, 1, 0, 0, 16, 2, 1, 0, 0, 0, 0, 369700000, -1220100000, 0, 0))
    assert [a.type for a in h.gcs.received("MISSION_ACK")] == [mavlink.MAV_MISSION_UNSUPPORTED_FRAME,
                                                               mavlink.MAV_MISSION_ERROR]
    assert h.gcs.texts()[-1] == "Go-to refused: no position fix"


def test_clear_and_upload_refused_while_the_store_is_locked():
    core, h = make()
    core.load_waypoints(2)
    before = core.mission.items()
    core.mission.locked_reason = "the mission cannot change while in Auto"
    h.send(h.gcs.mav.mission_clear_all_encode(1, 1, 0))
    assert h.gcs.received("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_DENIED
    assert h.gcs.texts()[-1] == "Mission not cleared: the mission cannot change while in Auto"
    result, _ = upload(h, plan(h.gcs, 2))
    assert result == mavlink.MAV_MISSION_DENIED and core.mission.items() == before


def test_mission_set_current_message_refusal():
    core, h = make()
    core.load_waypoints(2)
    h.send(h.gcs.mav.mission_set_current_encode(1, 1, 5))
    assert h.gcs.received("MISSION_CURRENT") == []
    assert h.gcs.texts() == ["Mission current refused: no mission item 4"]


def test_a_download_whose_final_ack_was_lost_does_not_block_another_station():
    qgc, other = GroundStation("qgc"), GroundStation("other", sysid=200, compid=190)
    core, h = make("rover", 200, qgc, other)
    core.load_waypoints(1)
    h.send(qgc.mav.mission_request_list_encode(1, 1, 0), "qgc")
    h.send(qgc.mav.mission_request_int_encode(1, 1, 0, 0), "qgc")
    h.send(qgc.mav.mission_request_int_encode(1, 1, 1, 0), "qgc")   # last item; its MISSION_ACK never comes
    assert [m.seq for m in qgc.received("MISSION_ITEM_INT")] == [0, 1]
    result, _ = upload(h, plan(other, 2), station="other")
    assert result == mavlink.MAV_MISSION_ACCEPTED and len(core.mission.items()) == 2


def test_legacy_item_that_cannot_download_as_int_is_refused():
    core, h = make("generic")
    h.send(h.gcs.mav.mission_count_encode(1, 1, 1, 0))
    h.send(h.gcs.mav.mission_item_encode(1, 1, 0, mavlink.MAV_FRAME_LOCAL_NED, 16, 0, 1, 0, 0, 0, 0,
                                         1e30, 0.0, 0.0, 0))
    assert h.gcs.received("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_INVALID_PARAM5_X
    assert "cannot be represented" in h.gcs.texts()[-1] and core.mission.items() == ()


def test_home_only_plan_is_requested_then_clears_the_mission():
    core, h = make()
    core.load_waypoints(2)
    h.send(h.gcs.mav.mission_count_encode(1, 1, 1, 0))
    assert [r.seq for r in h.gcs.received("MISSION_REQUEST_INT")] == [0]
    h.send(waypoint(h.gcs, 0, 36.9, -122.0, frame=0))
    assert h.gcs.received("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ACCEPTED and core.mission.items() == ()


def test_an_upload_without_a_home_item_keeps_its_first_waypoint_in_the_rover_profile():
    """MAVSDK's mission plugin numbers from the first waypoint (relative altitude), unlike QGC."""
    gs = GroundStation("mavsdk", sysid=245, compid=190)
    core, h = make("rover", 200, gs)
    result, _ = upload(h, [waypoint(gs, i, 36.96 + i * 1e-4, -122.0, frame=3) for i in range(4)])
    assert result == mavlink.MAV_MISSION_ACCEPTED
    assert [item.x for item in core.mission.items()] == pytest.approx([36.96 + i * 1e-4 for i in range(4)])
    items, _ = download(h)
    assert len(items) == 4 and items[0].x == round((36.96) * 1e7)      # no home item for this station
    result, _ = upload(h, plan(gs, 2))                                   # a home item again: dropped
    assert result == mavlink.MAV_MISSION_ACCEPTED and len(core.mission.items()) == 2
    items, _ = download(h)
    assert len(items) == 3 and items[0].frame == mavlink.MAV_FRAME_GLOBAL


def test_mavsdk_clear_mission_home_only_plan_at_zero_zero_clears():
    gs = GroundStation("mavsdk", sysid=245, compid=190)
    core, h = make("rover", 200, gs)
    assert upload(h, plan(gs, 3))[0] == mavlink.MAV_MISSION_ACCEPTED
    result, _ = upload(h, [waypoint(gs, 0, 0.0, 0.0, frame=3)])
    assert result == mavlink.MAV_MISSION_ACCEPTED and core.mission.items() == ()

