"""Mission store validation and sequencing (switching, DO_CHANGE_SPEED, RTL, end action, initial point)."""
import math

import pytest

from autopilot.api import MissionFrame, MissionItem, MissionResult
from autopilot.mission.sequencer import ActionKind, MissionSequencer
from autopilot.mission.store import Mission

LAT, LON = 36.95, -122.0
DEG_PER_100M = 100.0 / 110977.0


def wp(seq, x, y, frame=MissionFrame.GLOBAL, command=16, **kw):
    return MissionItem(seq=seq, frame=int(frame), command=command, x=x, y=y, **kw)


def good_global():
    return [wp(0, LAT, LON), wp(1, LAT + DEG_PER_100M, LON), wp(2, LAT + 2 * DEG_PER_100M, LON)]


def test_accepts_and_swaps_atomically():
    store = Mission(capacity=10)
    assert store.replace(good_global()).result is MissionResult.ACCEPTED
    assert len(store.items()) == 3
    bad = good_global()[:2] + [wp(2, 95.0, LON)]
    change = store.replace(bad)
    assert change.result is MissionResult.INVALID_PARAM5_X
    assert change.item == 2 and "latitude 95.0 out of range" in change.reason
    assert store.items() == tuple(good_global())  # untouched


@pytest.mark.parametrize("item, result, fragment", [
    (wp(1, LAT, 200.0), MissionResult.INVALID_PARAM6_Y, "longitude 200.0 out of range"),
    (wp(1, math.nan, LON), MissionResult.INVALID_PARAM5_X, "not a number"),
    (wp(1, LAT, math.inf), MissionResult.INVALID_PARAM6_Y, "not a number"),
    (wp(1, 0.0, 0.0), MissionResult.INVALID_PARAM5_X, "not a plausible waypoint"),
    (wp(1, LAT, LON, frame=2), MissionResult.UNSUPPORTED_FRAME, "frame 2"),
    (wp(1, LAT, LON, command=21), MissionResult.UNSUPPORTED, "command 21"),
    (wp(5, LAT + DEG_PER_100M, LON), MissionResult.INVALID_SEQUENCE, "carries seq 5"),
    (wp(1, LAT + DEG_PER_100M / 50, LON), MissionResult.INVALID, "closer than the waypoint switch distance"),
    (wp(1, LAT + 2.0, LON), MissionResult.INVALID, "more than 100 km"),
    (wp(1, 200_000.0, 0.0, frame=MissionFrame.LOCAL_NED), MissionResult.INVALID_PARAM5_X, "beyond"),
    (wp(1, 0, 0, command=178, param1=0, param2=9.0, param3=-1), MissionResult.INVALID_PARAM2, "speed 9.0"),
    (wp(1, 0, 0, command=178, param1=2, param2=1.0, param3=-1), MissionResult.INVALID_PARAM1, "speed type"),
    (wp(1, 0, 0, command=178, param1=0, param2=math.nan, param3=-1), MissionResult.INVALID_PARAM2, "speed nan"),
])
def test_refusals_are_precise(item, result, fragment):
    change = Mission(capacity=10).replace([wp(0, LAT, LON), item])
    assert change.result is result
    assert fragment in change.reason


def test_capacity_and_guard():
    store = Mission(capacity=2)
    change = store.replace(good_global())
    assert change.result is MissionResult.NO_SPACE and "capacity of 2" in change.reason
    locked = Mission(capacity=10, guard=lambda: "the mission cannot change in auto mode")
    change = locked.replace(good_global())
    assert change.result is MissionResult.DENIED and "auto" in change.reason
    assert locked.clear().result is MissionResult.DENIED


def test_local_frames_and_speed_items_accepted():
    items = [wp(0, 0.0, 0.0, MissionFrame.LOCAL_OFFSET_NED), wp(1, 0, 0, command=178, param1=1, param2=1.2, param3=-1),
             wp(2, 100.0, 0.0, MissionFrame.LOCAL_OFFSET_NED), wp(3, 0, 0, command=20)]
    assert Mission().replace(items).result is MissionResult.ACCEPTED
    assert Mission().clear().result is MissionResult.ACCEPTED


def sequence(items, points, loop=False, ip=0.0, first=0):
    seq = MissionSequencer()
    actions = seq.start(tuple(items), points, (0.0, -50.0), first, loop, ip)
    return seq, actions


def test_sequencer_switches_within_distance_and_emits_events():
    items = [wp(i, 0, 0) for i in range(3)]
    seq, actions = sequence(items, [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0)])
    assert [a.kind for a in actions] == [ActionKind.CURRENT] and seq.current_seq == 0
    assert seq.leg() == (0.0, -50.0, 0.0, 0.0)  # first leg from where the boat is
    assert seq.update(0.0, -10.5, 10.0, False) == []
    actions = seq.update(0.0, -9.9, 10.0, False)
    assert [(a.kind, a.seq) for a in actions] == [(ActionKind.REACHED, 0), (ActionKind.CURRENT, 1)]
    assert seq.leg() == (0.0, 0.0, 100.0, 0.0)
    seq.update(95.0, 0.0, 10.0, False)
    actions = seq.update(100.0, 95.0, 10.0, False)
    assert [a.kind for a in actions] == [ActionKind.REACHED, ActionKind.COMPLETE]
    assert not actions[-1].loop and not seq.active and seq.current_seq == -1


def test_sequencer_loops_when_asked():
    items = [wp(i, 0, 0) for i in range(2)]
    seq, _ = sequence(items, [(0.0, 0.0), (100.0, 0.0)], loop=True, first=1)
    assert seq.leg() == (0.0, 0.0, 100.0, 0.0)  # starting at item 1: the leg from item 0
    actions = seq.update(100.0, 0.0, 10.0, True)
    assert [a.kind for a in actions] == [ActionKind.REACHED, ActionKind.COMPLETE, ActionKind.CURRENT]
    assert actions[1].loop and seq.current_seq == 0 and seq.leg() == (100.0, 0.0, 0.0, 0.0)


def test_speed_item_acts_at_its_place_and_rtl_ends():
    items = [wp(0, 0, 0), wp(1, 0, 0, command=178, param1=0, param2=1.0, param3=-1), wp(2, 0, 0), wp(3, 0, 0, command=20)]
    seq, actions = sequence(items, [(0.0, 0.0), None, (100.0, 0.0), None])
    assert [a.kind for a in actions] == [ActionKind.CURRENT]
    actions = seq.update(0.0, 0.0, 10.0, False)
    assert [(a.kind, a.seq) for a in actions] == [(ActionKind.REACHED, 0), (ActionKind.SPEED, 1), (ActionKind.CURRENT, 2)]
    assert actions[1].item.param2 == 1.0
    actions = seq.update(100.0, 0.0, 10.0, False)
    assert [(a.kind, a.seq) for a in actions] == [(ActionKind.REACHED, 2), (ActionKind.RETURN, 3)]


def test_initial_point_before_first_waypoint_on_the_first_leg_line():
    items = [wp(0, 0, 0), wp(1, 0, 0)]
    seq, _ = sequence(items, [(0.0, 0.0), (100.0, 0.0)], ip=30.0)
    assert seq.leg() == (0.0, -50.0, -30.0, 0.0)
    assert seq.update(-30.0, 0.0, 10.0, False) == []   # the initial point is not a mission item
    assert seq.leg() == (-30.0, 0.0, 0.0, 0.0) and seq.current_seq == 0


def test_following_waypoint_is_where_the_next_leg_ends():
    items = [wp(0, 0, 0), wp(1, 0, 0, command=178, param1=0, param2=1.0, param3=-1), wp(2, 0, 0), wp(3, 0, 0, command=20)]
    seq, _ = sequence(items, [(0.0, 0.0), None, (100.0, 0.0), None])
    assert seq.following_waypoint() == (100.0, 0.0)   # the speed item in between is passed over
    seq.update(0.0, 0.0, 10.0, False)
    assert seq.following_waypoint() is None           # an RTL comes next: no leg to turn onto
    last, _ = sequence([wp(0, 0, 0), wp(1, 0, 0)], [(0.0, 0.0), (100.0, 0.0)], first=1)
    assert last.following_waypoint() is None          # the last waypoint


def test_no_following_waypoint_while_heading_for_the_initial_point():
    seq, _ = sequence([wp(0, 0, 0), wp(1, 0, 0)], [(0.0, 0.0), (100.0, 0.0)], ip=30.0)
    assert seq.following_waypoint() is None           # the initial point lies on the first leg's line
    seq.update(-30.0, 0.0, 10.0, False)
    assert seq.following_waypoint() == (100.0, 0.0)
