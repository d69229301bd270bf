"""MISSION_CURRENT and MISSION_ITEM_REACHED as MAVSDK and QGC read them, from the real core flying a
short mission in lockstep: state NOT_STARTED -> ACTIVE -> COMPLETE, seq counting home as item 0 in
the rover profile (QGC's and ArduPilot's numbering), total without home, and after the last item the
seq stays there (MAVSDK's is_mission_finished() wants COMPLETE; a seq back at the first item read
as 2/3 -> 1/3)."""
import pytest

from autopilot.api import MissionFrame, Mode
from autopilot.mavlink import MavlinkServices
from mavlink_dialect import mavlink
from reliability.sitl import booted_lockstep

m = mavlink()
NOT_STARTED, ACTIVE, PAUSED, COMPLETE = (m.MISSION_STATE_NOT_STARTED, m.MISSION_STATE_ACTIVE,
                                         m.MISSION_STATE_PAUSED, m.MISSION_STATE_COMPLETE)


def fly(profile: str, seconds: float = 90.0, stop_when_complete: bool = True):
    """Boot, upload, arm, start; step plant, core and services together, as the shell does."""
    lockstep = booted_lockstep()
    services = MavlinkServices(lockstep.core, profile=profile)
    # two waypoints 25 m ahead and 25 m to the right of that (local metres from home)
    assert lockstep.upload_waypoints([(25.0, 0.0), (25.0, 25.0)], MissionFrame.LOCAL_NED).result.name == "ACCEPTED"
    current, reached = [], []

    def step():
        t = lockstep.t = lockstep.tick * lockstep.dt
        lockstep.core.note_gcs_heartbeat(t)
        lockstep.to_plant = lockstep.core.step(t, lockstep.plant.step(t, lockstep.to_plant))
        for out in services.tick(t):
            kind = out.msg.get_type()
            if kind == "MISSION_CURRENT":
                current.append((out.msg.seq, out.msg.total, out.msg.mission_state, out.msg.mission_mode))
            elif kind == "MISSION_ITEM_REACHED":
                reached.append(out.msg.seq)
        lockstep.tick += 1

    for _ in range(200):
        step()
    assert lockstep.core.set_actuators_enabled(lockstep.t, True).accepted
    assert lockstep.start_mission().accepted
    end = lockstep.tick + round(seconds / lockstep.dt)
    while lockstep.tick < end and not (stop_when_complete and len(current) >= 3 and current[-3][2] == COMPLETE):
        step()
    return lockstep, services, current, reached


@pytest.mark.parametrize("profile, first", [("rover", 1), ("generic", 0)])
def test_mission_current_runs_not_started_active_complete_and_stays_on_the_last_item(profile, first):
    lockstep, _, current, reached = fly(profile)
    assert lockstep.core.snapshot().mode is Mode.HOLD
    states = [state for _, _, state, _ in current]
    assert states[0] == NOT_STARTED and current[0][:2] == (first, 2)
    assert set(states) == {NOT_STARTED, ACTIVE, COMPLETE}
    started = states.index(ACTIVE)
    assert all(state == NOT_STARTED for state in states[:started])
    done = states.index(COMPLETE)
    assert all(state == ACTIVE for state in states[started:done])
    assert sorted({seq for seq, _, state, _ in current if state == ACTIVE}) == [first, first + 1]
    assert {entry for entry in current[done:]} == {(first + 1, 2, COMPLETE, 2)}   # suspended: in Hold
    assert {mode for _, _, state, mode in current if state == ACTIVE} == {1}     # in mission mode
    assert reached == [first, first + 1]


def test_a_new_upload_is_not_started_and_leaving_auto_pauses():
    lockstep, services, _, _ = fly("rover", seconds=5.0, stop_when_complete=False)
    assert lockstep.request_mode(Mode.HOLD).accepted
    paused = services.telemetry.mission_current(lockstep.core.snapshot())
    assert (paused.seq, paused.mission_state, paused.mission_mode) == (1, PAUSED, 2)
    assert lockstep.upload_waypoints([(60.0, 0.0)], MissionFrame.LOCAL_NED).result.name == "ACCEPTED"
    fresh = services.telemetry.mission_current(lockstep.core.snapshot())
    assert (fresh.seq, fresh.total, fresh.mission_state) == (1, 1, NOT_STARTED)
    lockstep.upload([])
    empty = services.telemetry.mission_current(lockstep.core.snapshot())
    assert (empty.seq, empty.total, empty.mission_state) == (0, 65535, m.MISSION_STATE_NO_MISSION)
