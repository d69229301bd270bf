"""Restart safety: atomic mission and parameter files that survive kill -9 at any moment, tolerant
loading (missing or corrupt file = empty mission and a reason), and a restart that never resumes Auto."""
import json
import math
import os
import random
import signal
import subprocess
import sys

import pytest

from autopilot.api import MissionItem, Mode
from autopilot.core import AutopilotCore
from autopilot.params import ParameterStore
from autopilot.shell.persistence import MissionFile, MissionKeeper
from reliability.sitl import booted_lockstep, lawnmower

WRITER = r"""
import sys
from autopilot.api import Mode, MissionItem
from autopilot.params import ParameterStore
from autopilot.shell.persistence import MissionFile
mission_path, params_path = sys.argv[1], sys.argv[2]
store, missions = ParameterStore(), MissionFile(mission_path)
k = 0
while True:
    store.set("WP_SWITCH_DIST", 1 + k % 150, Mode.MANUAL)
    store.set("L2_TSTAR", 1 + k % 50, Mode.MANUAL)
    assert store.save(params_path).accepted
    items = [MissionItem(seq=i, frame=0, command=16, x=36.9 + k * 1e-6, y=-122.0 + i * 1e-4)
             for i in range(k % 200 + 2)]
    assert missions.save(items, k).accepted
    if k == 0:
        print("ready", flush=True)
    k += 1
"""


def _check_consistent(mission_path, params_path):
    items, current, problems = MissionFile(mission_path).load()
    assert problems == []
    assert len(items) == current % 200 + 2
    assert all(item.x == pytest.approx(36.9 + current * 1e-6, abs=1e-12) for item in items)
    store = ParameterStore()
    assert store.load(params_path) == []
    k = int(store.get("WP_SWITCH_DIST")) - 1
    assert store.get("L2_TSTAR") == 1 + k % 50
    return current


def test_kill_9_while_writing_leaves_old_or_new_content_never_torn(tmp_path):
    rng = random.Random(7)
    mission_path, params_path = tmp_path / "mission.json", tmp_path / "parameters.json"
    versions = []
    for _ in range(8):
        child = subprocess.Popen([sys.executable, "-c", WRITER, str(mission_path), str(params_path)],
                                 stdout=subprocess.PIPE, text=True)
        try:
            assert child.stdout.readline().strip() == "ready"
            # let it write for a random while (many saves), then kill it in the middle of whatever it does
            try:
                child.wait(timeout=rng.uniform(0.02, 0.3))
            except subprocess.TimeoutExpired:
                os.kill(child.pid, signal.SIGKILL)
        finally:
            child.kill()
            child.wait(timeout=10)
            child.stdout.close()
        assert child.returncode == -signal.SIGKILL
        versions.append(_check_consistent(mission_path, params_path))
    assert max(versions) > 0  # the writer really got through several versions before being killed


def _items(n=3):
    return tuple(MissionItem(seq=i, frame=0, command=16, x=36.97 + i * 1e-3, y=-122.0) for i in range(n))


def test_save_then_load_round_trips_items_and_current(tmp_path):
    storage = MissionFile(tmp_path / "sub" / "mission.json")
    assert storage.save(_items(), 2).accepted
    items, current, problems = storage.load()
    assert problems == [] and current == 2
    assert [(i.seq, i.x, i.y) for i in items] == [(i.seq, i.x, i.y) for i in _items()]
    assert math.isnan(items[0].param4)  # an unset param4 stays NaN, as MAVLink means it


@pytest.mark.parametrize("content, reason", [
    (None, "no mission file"),
    (b"", "unreadable"),
    (b'{"format": "seaslug-mission", "version": 1, "current": 0, "items": [{"seq": 0', "unreadable"),
    (b"\xff\xfe\x00garbage", "unreadable"),
    (b"[1, 2, 3]", "not a seaslug-mission document"),
    (b'{"format": "seaslug-mission", "version": 2, "current": 0, "items": []}', "version 2"),
    (b'{"format": "seaslug-mission", "version": 1, "current": "0", "items": []}', "current '0'"),
    (b'{"format": "seaslug-mission", "version": 1, "current": 0, "items": [{"seq": 0}]}', "item 0 does not"),
])
def test_missing_or_corrupt_file_gives_an_empty_mission_and_a_reason(tmp_path, content, reason):
    path = tmp_path / "mission.json"
    if content is not None:
        path.write_bytes(content)
    items, current, problems = MissionFile(path).load()
    assert (items, current) == ((), -1)
    assert len(problems) == 1 and reason in problems[0] and "empty mission" in problems[0]


def test_wrongly_typed_field_is_refused(tmp_path):
    path = tmp_path / "mission.json"
    assert MissionFile(path).save(_items(), 0).accepted
    document = json.loads(path.read_text())
    document["items"][1]["x"] = "north"
    path.write_text(json.dumps(document))
    items, _, problems = MissionFile(path).load()
    assert items == () and "item 1: x 'north' has the wrong type" in problems[0]


def test_a_stored_mission_the_core_refuses_is_not_loaded(tmp_path):
    storage = MissionFile(tmp_path / "mission.json")
    bad = (MissionItem(seq=0, frame=0, command=16, x=95.0, y=-122.0),)
    assert storage.save(bad, 0).accepted
    core = AutopilotCore()
    problems = MissionKeeper(core, storage).restore(0.0)
    assert core.mission.items() == ()
    assert any("latitude 95.0 out of range" in p for p in problems)


def test_unwritable_location_is_a_refusal_not_a_crash(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = MissionFile(blocker / "mission.json").save(_items(), 0)
    assert not result.accepted and "cannot save the mission" in result.reason


def test_restart_after_auto_comes_up_in_manual_disarmed_and_resumes_only_when_asked(tmp_path):
    storage = MissionFile(tmp_path / "mission.json")
    lockstep = booted_lockstep()
    keeper = MissionKeeper(lockstep.core, storage)
    assert keeper.restore(lockstep.t)[0].startswith("no mission file")
    assert lockstep.core.set_actuators_enabled(lockstep.t, True).accepted
    lockstep.upload_waypoints(lawnmower())
    assert lockstep.start_mission().accepted
    lockstep.run_until_true(lambda: (keeper.after_step(lockstep.t) or True)
                            and lockstep.core.snapshot().mission_current >= 2, timeout=600)
    assert lockstep.core.snapshot().mode is Mode.AUTO
    saved_items, saved_current, problems = storage.load()
    assert problems == [] and saved_current == 2 and repr(saved_items) == repr(lockstep.core.mission.items())

    # the process dies; a new one starts with the same plant still running
    restarted = AutopilotCore()
    assert MissionKeeper(restarted, storage).restore(lockstep.t) == []
    lockstep.core = restarted
    lockstep.run_for(20.0)
    snap = restarted.snapshot()
    assert snap.mode is Mode.MANUAL and not snap.actuators_enabled
    assert repr(restarted.mission.items()) == repr(saved_items)  # repr: NaN param4 equals itself
    truth = lockstep.plant.truth
    assert truth.throttle == 0.0 and abs(truth.prop_rpm) < 1.0  # the old core's full throttle is gone
    assert abs(truth.rudder_order_rad) < 0.01
    refused = restarted.request_mode(lockstep.t, Mode.AUTO)
    assert not refused.accepted and "disarmed" in refused.reason
    assert restarted.set_actuators_enabled(lockstep.t, True).accepted
    assert restarted.request_mode(lockstep.t, Mode.AUTO).accepted
    lockstep.run_for(1.0)
    assert restarted.snapshot().mission_current == 2  # resumes at the saved waypoint


def test_failed_save_is_reported_once_per_change_and_counted(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    core = AutopilotCore()
    keeper = MissionKeeper(core, MissionFile(blocker / "mission.json"))
    keeper.restore(0.0)
    assert core.mission.replace(_items()).result.name == "ACCEPTED"
    reasons = [keeper.after_step(0.01 * i) for i in range(1, 4)]
    assert reasons[0].startswith("cannot save the mission") and reasons[1:] == ["", ""]
    assert keeper.save_failures == 1
