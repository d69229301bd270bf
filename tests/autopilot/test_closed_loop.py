"""Closed loop with the plant in lockstep: line acquisition, the 180 deg turn, fault triggers, RC
override and refused Auto (thesis ch. 4-5); the thesis missions are in
test_thesis_missions.py."""
import math

import pytest

from autopilot.api import EventKind, MissionFrame, Mode
from autopilot.core import AutopilotCore
from autopilot.shell.lockstep import Lockstep
from sim.config import EMULATED_NODES, PlantConfig
from sim.plant import Plant
from tests.autopilot.lockstep_setup import crosstrack_of, make



def test_line_acquisition_from_150_m_off_the_path():
    # Thesis §5.2.1: 150 m west of the line, heading east under full throttle.
    lockstep, plant, frame = make(heading_deg=90.0)
    wp0, wp1 = (-300.0, 150.0), (900.0, 150.0)
    assert lockstep.upload_waypoints([frame.to_global(*wp0), frame.to_global(*wp1)]).result.name == "ACCEPTED"
    assert lockstep.start_mission(1).accepted
    track = []
    lockstep.run_for(240.0, lambda ls, t: track.append((t, crosstrack_of(plant, wp0, wp1))))
    first_within_2m = next(t for t, e in track if abs(e) < 2.0)
    overshoot = max(e for t, e in track if t >= first_within_2m)  # boat came from the left (-)
    settled = [abs(e) for t, e in track if t > first_within_2m + 60.0]
    assert first_within_2m < 150.0
    assert overshoot < 5.0
    assert max(settled) < 0.5
    assert lockstep.core.snapshot().mode is Mode.AUTO


def test_180_degree_turn_reacquires_without_sustained_oscillation():
    # Fig. 4.14: on a two-waypoint line but heading the other way; the rudder saturates, then settles.
    lockstep, plant, frame = make(heading_deg=180.0)
    wp0, wp1 = (-50.0, 0.0), (800.0, 0.0)
    lockstep.upload_waypoints([frame.to_global(*wp0), frame.to_global(*wp1)])
    assert lockstep.start_mission(1).accepted
    track, rudder = [], []

    def record(ls, t):
        track.append((t, crosstrack_of(plant, wp0, wp1)))
        rudder.append((t, plant.truth.rudder_angle_rad))

    lockstep.run_for(200.0, record)
    saturated = [t for t, r in rudder if abs(r) > math.radians(44.0)]
    assert saturated, "the turn should saturate the rudder"
    exit_t = saturated[-1]
    after = [e for t, e in track if t > exit_t]
    crossings = sum(1 for a, b in zip(after, after[1:]) if a * b < 0.0 and abs(a - b) > 0.02)
    assert crossings <= 3                      # at most a damped overshoot, no sustained oscillation
    assert max(abs(e) for e in after[-6000:]) < 0.5   # last 60 s on the line
    assert max(abs(r) for t, r in rudder[-6000:]) < math.radians(2.0)


def running_mission():
    lockstep, plant, frame = make()
    lockstep.upload_waypoints([frame.to_global(0.0, 0.0), frame.to_global(2000.0, 0.0)])
    assert lockstep.start_mission(1).accepted
    lockstep.run_for(10.0)
    assert plant.truth.throttle > 0.9
    return lockstep, plant


# trigger -> (plant fault or None, expected trigger name, seconds allowed: documented threshold + margin)
FAULTS = {
    "gps_outage": ("gps_outage", "gps bad", 10.0 + 0.5),  # dead-reckoned through shorter outages
    "gps_no_fix": ("gps_no_fix", "gps bad", 10.0 + 0.5),
    "imu_outage": ("imu_outage", "imu lost", 1.25 + 0.2),
    "dst800_outage": ("dst800_outage", "dst800 lost", 1.25 + 1.2),   # DST800 sends at 1 Hz
    "rudder_node_outage": ("rudder_node_outage", "rudder lost", 1.25 + 0.2),
    "acs300_outage": ("acs300_outage", "prop lost", 1.25 + 0.2),
    "rudder_stall": ("rudder_stall", "rudder stalled", 0.5 + 0.5 + 0.2),  # node check 0.5 s, STATUS 2 Hz
    "prop_stall": ("prop_stall", "prop stalled", 5.0 + 0.5),
}


@pytest.mark.parametrize("case", sorted(FAULTS))
def test_fault_trigger_centres_rudder_and_stops_propeller(case):
    fault, trigger, allowed = FAULTS[case]
    lockstep, plant = running_mission()
    t_fault = lockstep.t
    plant.inject(fault)
    if case == "rudder_stall":  # a jammed blade only shows when it is asked to move: turn back
        assert lockstep.core.set_current_waypoint(lockstep.t, 0).accepted
    assert lockstep.run_until_true(lambda: lockstep.core.snapshot().mode is Mode.FAULT, timeout=allowed)
    snap = lockstep.core.snapshot()
    assert trigger in snap.fault_reasons and not snap.actuators_enabled
    assert snap.throttle_command == 0.0
    fired = [e for e in lockstep.events_of(EventKind.FAULT_TRIGGERED) if e.data["trigger"] == trigger]
    assert fired and fired[0].t - t_fault <= allowed
    lockstep.run_for(0.05)
    if case not in ("acs300_outage", "prop_stall"):   # a silent or latched drive takes no orders
        assert plant.truth.throttle == 0.0
    if case not in ("rudder_node_outage", "rudder_stall"):  # a dead or jammed rudder cannot move
        assert plant.truth.rudder_order_rad == 0.0
        lockstep.run_for(2.0)                          # 45 deg at 0.45 rad/s takes 1.75 s
        assert abs(plant.truth.rudder_angle_rad) < 0.03
    plant.clear(fault)
    assert lockstep.core.request_mode(lockstep.t, Mode.AUTO).accepted is False


def test_ground_station_silence_faults_after_30_s_with_the_2015_firmware_action():
    lockstep, plant = running_mission()
    assert lockstep.set_param("GCS_LOSS_ACTION", 1).accepted
    lockstep.gcs_heartbeat_period = None
    last_heartbeat = lockstep.core.gcs_last_t
    assert lockstep.run_until_true(lambda: lockstep.core.snapshot().mode is Mode.FAULT, timeout=31.0)
    assert 30.0 < lockstep.t - last_heartbeat <= 30.0 + 0.05 + 0.01  # threshold + health period
    assert lockstep.core.snapshot().fault_reasons == ("gcs silent",)
    lockstep.run_for(0.05)
    assert plant.truth.throttle == 0.0 and plant.truth.rudder_order_rad == 0.0


def test_by_default_the_mission_carries_on_when_the_ground_station_falls_silent():
    lockstep, plant = running_mission()
    lockstep.gcs_heartbeat_period = None
    lockstep.run_for(40.0)
    snap = lockstep.core.snapshot()
    assert snap.mode is Mode.AUTO and snap.active_faults == ("gcs silent",) and plant.truth.throttle > 0.9
    texts = [e.text for e in lockstep.events if e.kind is EventKind.FAULT_TRIGGERED]
    assert texts == ["Ground station silent 30 s: carrying on in auto"]
    lockstep.gcs_heartbeat_period = 1.0
    lockstep.run_for(1.0)
    assert lockstep.core.snapshot().active_faults == ()
    assert lockstep.events_of(EventKind.FAULT_CLEARED)[-1].text == "Ground station heard again"


@pytest.mark.parametrize("action, mode, text", [(2, Mode.HOLD, "Ground station lost: holding"),
                                                (3, Mode.RETURN, "Ground station lost: returning home")])
def test_link_loss_action_hold_or_return(action, mode, text):
    lockstep, plant = running_mission()
    assert lockstep.set_param("GCS_LOSS_ACTION", action).accepted
    lockstep.gcs_heartbeat_period = None
    assert lockstep.run_until_true(lambda: lockstep.core.snapshot().mode is mode, timeout=31.0)
    assert lockstep.events_of(EventKind.MODE_CHANGED)[-1].text == text
    lockstep.gcs_heartbeat_period = 1.0
    lockstep.run_for(2.0)
    assert lockstep.core.snapshot().mode is mode   # the operator, now heard again, decides what next


def _left_alone(**plant_config):
    """A boat booted with no ground station at all."""
    return Lockstep(Plant(PlantConfig(rudder_calibrated=True, **plant_config), seed=3), AutopilotCore(),
                    gcs_heartbeat_period=None)


def test_a_boat_that_never_heard_a_ground_station_has_no_link_to_lose():
    lockstep = _left_alone(gps_startup_s=2.0)
    assert lockstep.set_param("GCS_LOSS_ACTION", 1).accepted
    lockstep.core.set_actuators_enabled(lockstep.t, True)
    lockstep.run_for(60.0)
    snap = lockstep.core.snapshot()
    assert snap.active_faults == () and snap.not_ready == ""
    assert [e for e in lockstep.events if e.kind is EventKind.FAULT_TRIGGERED] == []


def test_before_the_first_fix_the_boat_is_waiting_for_gps_not_faulted():
    lockstep = _left_alone(gps_startup_s=40.0)
    lockstep.run_for(30.0)   # three times GPS_BAD_TIMEOUT without a fix
    snap = lockstep.core.snapshot()
    assert snap.mode is Mode.MANUAL and snap.active_faults == () and snap.not_ready == "waiting for GPS"
    assert [e.text for e in lockstep.events if e.severity <= 4] == []   # nothing at warning or worse
    lockstep.core.set_actuators_enabled(lockstep.t, True)
    refused = lockstep.request_mode(Mode.AUTO)
    assert not refused.accepted and refused.reason == "waiting for GPS"
    assert lockstep.run_until_true(lambda: lockstep.core.snapshot().position_fix, timeout=30.0)
    assert lockstep.core.snapshot().not_ready == ""


def test_emergency_stop_and_recovery_through_manual():
    lockstep, plant = running_mission()
    assert lockstep.core.emergency_stop(lockstep.t).accepted
    lockstep.run_for(0.05)
    assert plant.truth.throttle == 0.0
    cleared_later = lockstep.core.request_mode(lockstep.t, Mode.AUTO)
    assert not cleared_later.accepted and "Manual" in cleared_later.reason
    assert lockstep.request_mode(Mode.MANUAL).accepted
    lockstep.run_for(1.0)
    assert lockstep.request_mode(Mode.AUTO).accepted
    lockstep.run_for(5.0)
    assert plant.truth.throttle > 0.9


def test_rc_override_takes_over_within_one_control_period():
    lockstep, plant = running_mission()
    plant.transmitter.set(on=True, manual=True, rudder=0.0, throttle=0.2)
    outputs = []

    def watch(ls, t):
        outputs.append((ls.core.snapshot().rc_override, ls.to_plant))
        return ls.core.snapshot().rc_override

    lockstep.run_for(1.0, watch)
    assert outputs[-1][0], "the RC node's STATUS should report manual"
    assert outputs[-1][1] == []               # the step that saw it sent nothing
    lockstep.run_for(3.0, lambda ls, t: outputs.append((True, ls.to_plant)))
    assert all(frames == [] for _, frames in outputs[-300:])
    assert plant.truth.throttle == pytest.approx(0.2 * 1.0, abs=0.05)  # the RC node drives
    assert lockstep.events_of(EventKind.RC_OVERRIDE)[-1].data == {"active": True}
    plant.transmitter.set(manual=False)
    assert lockstep.run_until_true(lambda: not lockstep.core.snapshot().rc_override, timeout=2.0)
    assert lockstep.to_plant != []            # our orders are resent at once
    lockstep.run_for(2.0)
    assert plant.truth.throttle > 0.9 and lockstep.core.snapshot().mode is Mode.AUTO


def test_auto_refused_while_a_core_subsystem_is_missing():
    lockstep, plant, frame = make(emulate=frozenset(EMULATED_NODES) - {"dst800"})
    lockstep.upload_waypoints([frame.to_global(0.0, 0.0), frame.to_global(500.0, 0.0)])
    result = lockstep.start_mission(0)
    assert not result.accepted and "dst800" in result.reason
    uncalibrated, _, frame = make(rudder_calibrated=False)
    uncalibrated.upload_waypoints([frame.to_global(0.0, 0.0), frame.to_global(500.0, 0.0)])
    result = uncalibrated.start_mission(0)
    assert not result.accepted and "rudder" in result.reason
    assert uncalibrated.core.start_rudder_calibration(uncalibrated.t).accepted
    assert uncalibrated.run_until_true(lambda: uncalibrated.core.snapshot().health["rudder"].active, timeout=30.0)
    assert uncalibrated.start_mission(0).accepted


def test_relative_pattern_with_speed_item_and_rtl_over_the_wire():
    """A LOCAL_OFFSET_NED pattern run from wherever the boat is, a DO_CHANGE_SPEED item at its place,
    then RTL: the boat comes home and holds. Frames pass as rebuilt python-can Messages."""
    from autopilot.api import MissionItem
    lockstep, plant, frame = make(heading_deg=90.0)
    lockstep.wire = True
    lockstep.run_for(30.0, lambda ls, t: ls.manual(0.0, 0.6) and None)  # motor off east under manual
    assert plant.truth.east_m > 20.0                   # the pattern starts here, not at home
    start_east = plant.truth.east_m
    offset = int(MissionFrame.LOCAL_OFFSET_NED)
    items = [MissionItem(0, offset, 16, 0.0, 60.0),
             MissionItem(1, offset, 178, 0.0, 0.0, param1=0.0, param2=1.0, param3=-1.0),
             MissionItem(2, offset, 16, 80.0, 60.0),
             MissionItem(3, int(MissionFrame.GLOBAL), 20, 0.0, 0.0)]
    assert lockstep.upload(items).result.name == "ACCEPTED"
    assert lockstep.start_mission(0).accepted
    reached = lambda seq: any(e.kind is EventKind.WAYPOINT_REACHED and e.data["seq"] == seq  # noqa: E731
                              for e in lockstep.events[-6:])
    assert lockstep.run_until_true(lambda: reached(0), timeout=120.0)
    assert abs(plant.truth.east_m - (start_east + 60.0)) < 11.0
    lockstep.run_for(30.0)
    assert lockstep.core.snapshot().speed_setpoint_mps == 1.0
    assert plant.truth.water_speed_mps == pytest.approx(1.0, abs=0.05)  # closed-loop water speed
    assert lockstep.run_until_true(lambda: lockstep.core.snapshot().mode is Mode.RETURN, timeout=200.0)
    assert lockstep.run_until_true(lambda: lockstep.core.snapshot().mode is Mode.HOLD, timeout=400.0)
    home_n, home_e = frame.to_local(*lockstep.core.snapshot().home)
    assert math.hypot(plant.truth.north_m - home_n, plant.truth.east_m - home_e) < 15.0
    lockstep.run_for(5.0)
    assert plant.truth.throttle == 0.0


def test_garbage_on_the_bus_and_zero_fixes_are_refused_without_harm():
    lockstep, plant = running_mission()
    plant.inject("can_garbage")
    lockstep.run_for(20.0)
    assert lockstep.core.snapshot().mode is Mode.AUTO
    assert sum(lockstep.core.decoder.rejected.values()) > 100
    plant.inject("gps_jump_zero")
    t0 = lockstep.t
    assert lockstep.run_until_true(lambda: lockstep.core.snapshot().mode is Mode.FAULT, timeout=11.0)
    assert lockstep.core.snapshot().fault_reasons == ("gps bad",)
    assert lockstep.t - t0 == pytest.approx(10.0, abs=0.5)
    outliers = [e for e in lockstep.events if e.data.get("verdict") == "zero"]
    assert len(outliers) == 1  # one report per episode
    assert abs(lockstep.core.snapshot().lat_deg) > 1.0  # the estimate never jumped to (0, 0)
