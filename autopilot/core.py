"""The autopilot's functional core: `AutopilotCore` implements `autopilot.api.VehicleCore`.

One `step(t, frames)` per control period runs the stages one way: sensing (the CAN frames into the
sensor state, `SensorNews` out) -> estimation (`Estimate`, thesis §4.2-4.3) -> health (fault triggers,
link loss, RC override) -> the current mode's `update` (Auto, Return and Guided steer through the
guidance stage, `GuidanceState`, §4.4, and the throttle stage) -> the actuator frames. The core wires
the stages and answers the ground station's requests by handing them to the stage or mode that owns
them. No clock, no I/O.
"""
from __future__ import annotations

import math
from typing import Sequence

import can

from autopilot.actuators import ActuatorOutput, rudder_calibration_frame
from autopilot.api import CommandResult, Event, EventKind, Mode, ParameterTable, Refusal, VehicleSnapshot
from autopilot.estimation.estimator import Estimate, Estimator
from autopilot.guidance.navigator import Navigator
from autopilot.guidance.throttle import Throttle
from autopilot.health.supervisor import HealthSupervisor
from autopilot.mission.progress import MissionProgress
from autopilot.mission.store import DEFAULT_CAPACITY, Mission
from autopilot.modes.auto import AutoMode
from autopilot.modes.behaviours import NEUTRAL, Demand, FaultMode, HoldMode, ManualMode, ModeBehaviour
from autopilot.modes.guided import GuidedMode
from autopilot.modes.loiter import LoiterMode
from autopilot.modes.return_home import ReturnMode
from autopilot.params import ParameterStore
from autopilot.sensing.sensor_state import SensorState
from autopilot.settings import Settings
from autopilot.snapshot import vehicle_snapshot
from canbus.frames import BusDecoder
from mavlink_dialect.enums import MAV_SEVERITY_EMERGENCY, MAV_SEVERITY_INFO, MAV_SEVERITY_WARNING

NOMINAL_DT = 0.01
MAX_DT = 0.1        # a longer gap (a stalled shell) is integrated as this, not extrapolated blindly


class AutopilotCore:
    """SeaSlug onboard brain as a plain object stepped with explicit time."""

    def __init__(self, params: ParameterTable | None = None, *, mission_capacity: int = DEFAULT_CAPACITY) -> None:
        self.params: ParameterTable = params if params is not None else ParameterStore()
        self.events: list[Event] = []
        self.decoder = BusDecoder()
        self.sensors = SensorState()
        self.estimator = Estimator(self.event)
        self.health = HealthSupervisor()
        self.navigator = Navigator()
        self.throttle = Throttle()
        self.output = ActuatorOutput()
        self._settings_revision = None
        self._configure()
        self.mission = Mission(mission_capacity, min_spacing=lambda: self.params.get("WP_SWITCH_DIST"),
                               guard=self._mission_change_guard, max_speed=lambda: self.params.get("SPD_MAX"))
        self.progress = MissionProgress()
        self.auto, self.guided, self.loiter = AutoMode(self.progress), GuidedMode(), LoiterMode()
        self.modes: dict[Mode, ModeBehaviour] = {m.mode: m for m in (
            ManualMode(), HoldMode(), self.auto, ReturnMode(self.progress), self.guided, self.loiter, FaultMode())}
        self.mode: ModeBehaviour = self.modes[Mode.MANUAL]
        self.t = 0.0
        self._started = False
        self.manual_rudder = self.manual_throttle = 0.0
        self.manual_t = -math.inf
        self.armed = True
        self.rudder_cmd: float | None = None
        self.throttle_cmd: float | None = None
        self._pending: list[can.Message] = []

    # ------------------------------------------------------------------ the step
    def step(self, t: float, frames: Sequence[can.Message]) -> list[can.Message]:
        dt = t - self.t if self._started else NOMINAL_DT
        dt = MAX_DT if dt > MAX_DT else (0.0 if dt < 0.0 else dt)
        self.t, self._started = t, True
        revision = getattr(self.params, "revision", None)
        if revision is None or revision != self._settings_revision:  # settings are read only when a parameter changed
            self._configure()
        news = self.sensors.apply_frames(t, frames, self.decoder.decode)
        self.estimator.step(t, dt, self.sensors, news)
        self.health.step(self, t)
        demand = self.mode.update(self, t)
        if not self.armed and self.mode.mode is not Mode.FAULT:
            demand = NEUTRAL
        self.rudder_cmd, self.throttle_cmd = demand.rudder, demand.throttle
        out, self._pending = self._pending, []
        if not self.health.rc_override:
            self.output.frames(t, demand.rudder, demand.throttle, out)
        return out

    def _configure(self) -> None:
        self.settings = Settings(self.params)
        self._settings_revision = getattr(self.params, "revision", None)
        self.estimator.configure(self.settings.estimation)
        self.navigator.configure(self.settings.guidance)
        self.throttle.configure(self.settings.throttle)

    # ------------------------------------------------------------------ what modes use (modes.Vehicle)
    @property
    def est(self) -> Estimate:
        """The latest estimate (the last step's, or as a request since has moved the frame or home)."""
        return self.estimator.estimate

    def readiness(self, t: float, require_armed: bool = True) -> str:
        reason = self.health.readiness(self, t)
        if not reason and require_armed and not self.armed:
            reason = "actuators are disabled (disarmed)"
        return reason

    def manual_demand(self, t: float) -> Demand:
        if t - self.manual_t > self.settings.man_timeout:
            return NEUTRAL
        return Demand(self.manual_rudder * self.settings.max_rudder, self.manual_throttle)

    def measured_rudder(self) -> float:
        return self.sensors.rudder_angle_rad

    def switch_mode(self, t: float, mode: Mode, text: str, severity: int = MAV_SEVERITY_INFO) -> CommandResult:
        new = self.modes[mode]
        result = new.enter(self, t)
        if not result.accepted:
            return result
        old = self.mode
        if new is not old:
            old.exit(self, t)
        if old.is_autopilot_mode and not new.is_autopilot_mode:
            self.navigator.stop()
        self.mode = new
        self.output.forget()  # the new mode's first orders go out at once
        self.event(t, EventKind.MODE_CHANGED, text, severity, mode=mode.value, previous=old.mode.value)
        return result

    def event(self, t: float, kind: EventKind, text: str, severity: int = MAV_SEVERITY_INFO, **data) -> None:
        self.events.append(Event(t, kind, text, severity, data))

    def _mission_change_guard(self) -> str:
        if self.mode.is_autopilot_mode:
            return f"the mission cannot change in {self.mode.mode.value} mode"
        return ""

    # ------------------------------------------------------------------ VehicleCore requests
    def request_mode(self, t: float, mode: Mode) -> CommandResult:
        if mode is self.mode.mode:
            return CommandResult.ok()
        if mode is Mode.FAULT:
            return self._refuse(t, Refusal.DENIED, "Fault is entered by the autopilot, not requested")
        if self.mode.mode is Mode.FAULT and mode is not Mode.MANUAL:
            return self._refuse(t, Refusal.DENIED, "leave Fault by switching to Manual first")
        leaving_fault = self.mode.mode is Mode.FAULT
        result = self._answer(t, self.switch_mode(t, mode, f"Mode {mode.value}"))
        if result.accepted and leaving_fault:
            self.health.fault_reasons = ()
            self.health.estop_latched = False
            self.armed = True
            self.output.request_drive_fault_clear()  # a stalled drive latches its fault
        return result

    def start_mission(self, t: float, first_seq: int = 0, resume: bool = False) -> CommandResult:
        return self._answer(t, self.auto.start_mission(self, t, first_seq, resume))

    def set_current_waypoint(self, t: float, seq: int) -> CommandResult:
        return self._answer(t, self.auto.set_current_waypoint(self, t, seq))

    def reposition(self, t: float, lat_deg: float, lon_deg: float) -> CommandResult:
        return self._answer(t, self.guided.go_to(self, t, lat_deg, lon_deg))

    def set_manual_input(self, t: float, rudder: float, throttle: float) -> CommandResult:
        for name, value in (("rudder", rudder), ("throttle", throttle)):
            if not isinstance(value, (int, float)) or not math.isfinite(value) or not -1.0 <= value <= 1.0:
                return self._refuse(t, Refusal.INVALID, f"manual {name} {value!r} outside -1..1")
        self.manual_rudder, self.manual_throttle, self.manual_t = float(rudder), float(throttle), t
        return CommandResult.ok()

    def note_gcs_heartbeat(self, t: float) -> None:
        self.health.gcs_last_t = t

    def set_actuators_enabled(self, t: float, enabled: bool) -> CommandResult:
        if enabled == self.armed:
            return CommandResult.ok()
        if enabled and self.mode.mode is Mode.FAULT:
            return self._refuse(t, Refusal.DENIED, "leave Fault by switching to Manual first")
        self.armed = enabled
        self.event(t, EventKind.INFO, "Actuators enabled" if enabled else "Actuators disabled", MAV_SEVERITY_INFO)
        if not enabled and self.mode.is_autopilot_mode:
            self.switch_mode(t, Mode.HOLD, "Disarmed: holding", MAV_SEVERITY_INFO)
        return CommandResult.ok()

    def emergency_stop(self, t: float) -> CommandResult:
        self.health.estop_latched = True
        self.health.check(self, t)
        if self.mode.mode is not Mode.FAULT:
            self.health.fault_reasons = ("emergency stop",)
            self.switch_mode(t, Mode.FAULT, "Fault: emergency stop", MAV_SEVERITY_EMERGENCY)
        return CommandResult.ok()

    def set_speed(self, t: float, speed_mps: float, ground: bool = False) -> CommandResult:
        if not isinstance(speed_mps, (int, float)) or math.isnan(speed_mps) or speed_mps <= 0.0:
            self.throttle.speed_control_off()
            self.event(t, EventKind.INFO, "Speed control off: fixed mission throttle", MAV_SEVERITY_INFO)
            return CommandResult.ok()
        if not math.isfinite(speed_mps) or speed_mps > self.settings.spd_max:
            return self._refuse(t, Refusal.INVALID, f"speed {speed_mps} m/s above SPD_MAX {self.settings.spd_max:g}")
        self.throttle.hold_speed(float(speed_mps), ground)
        self.event(t, EventKind.INFO, f"Speed setpoint {speed_mps:g} m/s "
                   f"({'ground' if ground else 'water'})", MAV_SEVERITY_INFO)
        return CommandResult.ok()

    def set_home(self, t: float, lat_deg: float | None, lon_deg: float | None) -> CommandResult:
        frame = self.estimator.frame
        if lat_deg is None and lon_deg is None:
            if not self.est.position_fix or frame is None:
                return self._refuse(t, Refusal.TEMPORARILY_REJECTED, "no GPS position fix to use as home")
            lat_deg, lon_deg = frame.to_global(self.est.north, self.est.east)
        elif lat_deg is None or lon_deg is None:
            return self._refuse(t, Refusal.INVALID, "home needs both latitude and longitude")
        if not (math.isfinite(lat_deg) and math.isfinite(lon_deg)) or abs(lat_deg) > 90 or abs(lon_deg) > 180 \
                or (lat_deg == 0.0 and lon_deg == 0.0):
            return self._refuse(t, Refusal.INVALID, f"home {lat_deg}, {lon_deg} is not a valid position")
        self.estimator.set_home(float(lat_deg), float(lon_deg))
        self.event(t, EventKind.INFO, f"Home set to {lat_deg:.7f}, {lon_deg:.7f}", MAV_SEVERITY_INFO)
        return CommandResult.ok()

    def start_rudder_calibration(self, t: float) -> CommandResult:
        if self.mode.is_autopilot_mode:
            return self._refuse(t, Refusal.DENIED, f"rudder calibration is refused in {self.mode.mode.value} mode")
        if self.health.rc_override:
            return self._refuse(t, Refusal.TEMPORARILY_REJECTED, "the RC transmitter drives the actuators")
        self._pending.append(rudder_calibration_frame())
        self.event(t, EventKind.INFO, "Rudder calibration started", MAV_SEVERITY_INFO)
        return CommandResult.ok()

    # ------------------------------------------------------------------ reporting
    @property
    def active_triggers(self) -> frozenset[str]:
        return self.health.active_triggers

    @property
    def gcs_last_t(self) -> float | None:
        return self.health.gcs_last_t

    def auto_readiness(self, t: float, require_armed: bool = True) -> str:
        return self.readiness(t, require_armed)

    def drain_events(self) -> list[Event]:
        events, self.events = self.events, []
        return events

    def _answer(self, t: float, result: CommandResult) -> CommandResult:
        """A stage's or mode's answer to a request; a refusal is also reported as an event."""
        return result if result.accepted else self._refuse(t, result.refusal, result.reason)

    def _refuse(self, t: float, refusal: Refusal | None, reason: str) -> CommandResult:
        self.event(t, EventKind.REFUSAL, reason, MAV_SEVERITY_WARNING)
        return CommandResult.refused(refusal or Refusal.DENIED, reason)

    def snapshot(self) -> VehicleSnapshot:
        return vehicle_snapshot(self)
