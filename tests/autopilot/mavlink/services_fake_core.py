"""A small in-test `VehicleCore`: real parameter table, validating mission store, recorded calls.

It behaves like the contract says (atomic validated mission replace, refusals with reasons) so
the MAVLink services can be tested before and independently of `autopilot.core`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Sequence

from autopilot.api import (BatteryState, CommandResult, Event, EventKind, MissionChange, MissionFrame,
                           MissionItem, MissionResult, MissionState, Mode, Refusal, SubsystemHealth, VehicleSnapshot)
from autopilot.params import ParameterStore

NAV_COMMANDS = {16, 20}          # NAV_WAYPOINT, NAV_RETURN_TO_LAUNCH
DO_CHANGE_SPEED = 178
MAV_FRAME_MISSION = 2


class FakeMissionStore:
    def __init__(self, capacity: int = 200) -> None:
        self.capacity = capacity
        self._items: tuple[MissionItem, ...] = ()
        self.replacements = 0
        self.locked_reason = ""   # like the real store's guard: non-empty refuses every change

    def items(self) -> tuple[MissionItem, ...]:
        return self._items

    def _check(self, item: MissionItem) -> MissionChange | None:
        if item.command == DO_CHANGE_SPEED:
            if item.frame != MAV_FRAME_MISSION and item.frame not in set(MissionFrame):
                return MissionChange(MissionResult.UNSUPPORTED_FRAME, f"item {item.seq}: frame {item.frame}", item.seq)
            if not math.isfinite(item.param2) or item.param2 <= 0:
                return MissionChange(MissionResult.INVALID_PARAM2, f"item {item.seq}: speed {item.param2}", item.seq)
            return None
        if item.command not in NAV_COMMANDS:
            return MissionChange(MissionResult.UNSUPPORTED, f"item {item.seq}: command {item.command}", item.seq)
        if item.frame not in set(MissionFrame):
            return MissionChange(MissionResult.UNSUPPORTED_FRAME, f"item {item.seq}: frame {item.frame}", item.seq)
        if item.frame in (MissionFrame.LOCAL_NED, MissionFrame.LOCAL_OFFSET_NED):
            return None
        if not (math.isfinite(item.x) and abs(item.x) <= 90):
            return MissionChange(MissionResult.INVALID_PARAM5_X, f"item {item.seq}: latitude {item.x} out of range", item.seq)
        if not (math.isfinite(item.y) and abs(item.y) <= 180):
            return MissionChange(MissionResult.INVALID_PARAM6_Y, f"item {item.seq}: longitude {item.y} out of range", item.seq)
        return None

    def replace(self, items: Sequence[MissionItem]) -> MissionChange:
        if self.locked_reason:
            return MissionChange(MissionResult.DENIED, self.locked_reason)
        if len(items) > self.capacity:
            return MissionChange(MissionResult.NO_SPACE, f"{len(items)} items, room for {self.capacity}")
        for i, item in enumerate(items):
            if item.seq != i:
                return MissionChange(MissionResult.INVALID_SEQUENCE, f"item {i} has seq {item.seq}", i)
            problem = self._check(item)
            if problem:
                return problem
        self._items = tuple(items)
        self.replacements += 1
        return MissionChange(MissionResult.ACCEPTED)

    def clear(self) -> MissionChange:
        return self.replace(())


def default_snapshot() -> VehicleSnapshot:
    healthy = SubsystemHealth(True, True)
    return VehicleSnapshot(
        t=0.0, mode=Mode.HOLD, actuators_enabled=False, fault_reasons=(), rc_override=False,
        lat_deg=36.9639, lon_deg=-122.0022, north_m=0.0, east_m=0.0, position_fix=True, gps_fix_type=3,
        satellites=9, hdop=0.9, heading_rad=math.radians(90), roll_rad=0.01, pitch_rad=-0.02,
        yaw_rate_rps=0.0, body_rates_rps=(0.0, 0.0, 0.0), course_rad=math.radians(90), ground_speed_mps=1.5,
        water_speed_mps=1.4, rudder_angle_rad=0.0, rudder_command_rad=0.0, throttle_command=0.5,
        prop_rpm=600.0, home=(36.9640, -122.0020), mission_current=-1, mission_count=0,
        crosstrack_m=math.nan, distance_to_waypoint_m=math.nan, target_bearing_rad=math.nan,
        aim_point_ne=(math.nan, math.nan), lateral_accel_cmd=0.0, speed_setpoint_mps=math.nan,
        health={key: healthy for key in ("gps", "imu", "dst800", "rudder", "prop", "power", "wso100")},
        batteries=(BatteryState("electronics", 12.6, 2.0, 0.8), BatteryState("actuators", 24.1, 15.0, 0.6)),
        wind_speed_mps=3.0, wind_direction_rad=1.0, water_depth_m=12.0, water_temp_c=14.5)


@dataclass
class FakeCore:
    params: ParameterStore = field(default_factory=ParameterStore)
    mission: FakeMissionStore = field(default_factory=FakeMissionStore)
    state: VehicleSnapshot = field(default_factory=default_snapshot)
    calls: list[tuple] = field(default_factory=list)
    refusals: dict[str, CommandResult] = field(default_factory=dict)   # method name -> forced refusal
    events: list[Event] = field(default_factory=list)

    def _record(self, name: str, *args) -> CommandResult:
        self.calls.append((name, *args))
        return self.refusals.get(name, CommandResult.ok())

    def update(self, **changes) -> None:
        self.state = replace(self.state, **changes)

    # --- VehicleCore ---
    def step(self, t, frames):
        return []

    def snapshot(self) -> VehicleSnapshot:
        """The fake has one notion of where the mission is: `mission_current` (and the state it is given)."""
        state = self.state.mission_state
        if not self.mission.items():
            state = MissionState.NO_MISSION
        elif state is MissionState.NO_MISSION:
            state = MissionState.NOT_STARTED
        return replace(self.state, mission_count=len(self.mission.items()), mission_state=state,
                       mission_seq=self.state.mission_current)

    def drain_events(self) -> list[Event]:
        events, self.events = self.events, []
        return events

    def set_manual_input(self, t, rudder, throttle):
        if not (math.isfinite(rudder) and math.isfinite(throttle) and abs(rudder) <= 1 and abs(throttle) <= 1):
            return CommandResult.refused(Refusal.INVALID, "manual input out of range")
        return self._record("set_manual_input", t, rudder, throttle)

    def note_gcs_heartbeat(self, t):
        self.calls.append(("note_gcs_heartbeat", t))

    def request_mode(self, t, mode):
        result = self._record("request_mode", t, mode)
        if result.accepted and mode is not self.state.mode:
            self.update(mode=mode)
            self.events.append(Event(t, EventKind.MODE_CHANGED, f"Mode {mode.value}"))
        return result

    def set_actuators_enabled(self, t, enabled):
        result = self._record("set_actuators_enabled", t, enabled)
        if result.accepted:
            self.update(actuators_enabled=enabled)
        return result

    def emergency_stop(self, t):
        return self._record("emergency_stop", t)

    def start_mission(self, t, first_seq=0, resume=False):
        return self._record("start_mission", t, first_seq)

    def set_current_waypoint(self, t, seq):
        if not 0 <= seq < len(self.mission.items()):
            return CommandResult.refused(Refusal.INVALID, f"no mission item {seq}")
        result = self._record("set_current_waypoint", t, seq)
        if result.accepted:
            self.update(mission_current=seq)
        return result

    def set_speed(self, t, speed_mps, ground=False):
        return self._record("set_speed", t, speed_mps, ground)

    def set_home(self, t, lat_deg, lon_deg):
        return self._record("set_home", t, lat_deg, lon_deg)

    def reposition(self, t, lat_deg, lon_deg):
        return self._record("reposition", t, lat_deg, lon_deg)

    def start_rudder_calibration(self, t):
        return self._record("start_rudder_calibration", t)

    def load_waypoints(self, n: int) -> None:
        items = [MissionItem(seq=i, frame=MissionFrame.GLOBAL_RELATIVE_ALT, command=16, x=36.96 + i * 1e-3,
                             y=-122.0 - i * 1e-3) for i in range(n)]
        assert self.mission.replace(items).result is MissionResult.ACCEPTED

    def called(self, name: str) -> list[tuple]:
        return [call[1:] for call in self.calls if call[0] == name]
