"""What stock QGroundControl 4.4.5's ArduPilot/ArduRover plugin sends for each Fly-view button, against
the real core in lockstep with the plant, over real MAVLink bytes.

The flows follow QGC's sources: `APMFirmwarePlugin::startMission` (not flying: set "Guided" and wait
for the heartbeat to show it, arm and wait, then MAV_CMD_MISSION_START; flying: set "Auto"),
`guidedModeRTL` ("RTL"), `pauseVehicle` ("Hold"), `guidedModeGotoLocation` (COMMAND_INT
DO_REPOSITION, frame GLOBAL, speed -1, flag CHANGE_MODE, yaw NaN), `FirmwarePlugin::
_setFlightModeAndValidate` (3 tries of MAV_CMD_DO_SET_MODE, 1.3 s each), `_armVehicleAndValidate`
(one ARM_DISARM, 1.5 s). QGC's "flying" is `APMFirmwarePlugin::_handleIncomingHeartbeat` (armed and
system_status ACTIVE; CRITICAL/EMERGENCY keep a flying vehicle flying) and
`Vehicle::_handleExtendedSysState` (ON_GROUND false, IN_AIR true); the Fly view shows Start Mission,
Disarm and Takeoff when not flying, and Return, Pause, Continue and "Go to location" when flying.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from services_gcs_clients import upload, waypoint
from services_harness import GroundStation, mavlink
from sim.config import PlantConfig
from sim.plant import Plant

TICK = 0.01
ACK_TIMEOUT_S = 3.0                 # Vehicle::_sendMavCommandWorker
MODE_TRIES, MODE_WAIT_S = 3, 1.3    # FirmwarePlugin::_setFlightModeAndValidate
ARM_WAIT_S = 1.5                    # FirmwarePlugin::_armVehicleAndValidate
ARDUROVER_MODES = {0: "Manual", 1: "Acro", 3: "Steering", 4: "Hold", 5: "Loiter", 6: "Follow", 7: "Simple",
                   10: "Auto", 11: "RTL", 12: "Smart RTL", 15: "Guided", 16: "Initializing"}
MAV_DO_REPOSITION_FLAGS_CHANGE_MODE = 1


@dataclass
class VehicleView:
    """The vehicle as QGC's Vehicle object sees it."""

    armed: bool = False
    flying: bool = False
    flight_mode: str = ""
    flying_changes: list[tuple[float, bool]] = field(default_factory=list)
    flying_while_disarmed: list[float] = field(default_factory=list)   # when "Flying" showed unarmed

    def heartbeat(self, t: float, msg: Any) -> None:
        self.armed = bool(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
        self.flight_mode = ARDUROVER_MODES.get(msg.custom_mode, f"Unknown {msg.custom_mode}")
        flying = False
        if self.armed:
            flying = msg.system_status == mavlink.MAV_STATE_ACTIVE
            if not flying and self.flying:
                flying = msg.system_status in (mavlink.MAV_STATE_CRITICAL, mavlink.MAV_STATE_EMERGENCY)
        self._set_flying(t, flying)

    def extended_sys_state(self, t: float, msg: Any) -> None:
        if msg.landed_state == mavlink.MAV_LANDED_STATE_ON_GROUND:
            self._set_flying(t, False)
        elif msg.landed_state in (mavlink.MAV_LANDED_STATE_IN_AIR, mavlink.MAV_LANDED_STATE_TAKEOFF,
                                  mavlink.MAV_LANDED_STATE_LANDING):
            self._set_flying(t, True)

    def _set_flying(self, t: float, flying: bool) -> None:
        if flying and not self.armed:
            self.flying_while_disarmed.append(t)
        if flying != self.flying:
            self.flying = flying
            self.flying_changes.append((t, flying))


class QgcSession:
    """Plant, real core and services stepped together; `gs` is QGC, sysid 255 / compid 190."""

    def __init__(self, seed: int = 3, **config) -> None:
        config.setdefault("rudder_calibrated", True)
        config.setdefault("gps_startup_s", 2.0)
        self.plant = Plant(PlantConfig(**config), seed=seed)
        self.core = AutopilotCore()
        self.services = MavlinkServices(self.core, profile="rover", telemetry="radio")
        self.gs = GroundStation("qgc")
        self.vehicle_mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
        self.vehicle = VehicleView()
        self.t = 0.0
        self._tick = 0
        self._to_plant: list = []
        self._next_gcs_beat = 0.0
        self.sent: list[Any] = []       # everything QGC sent, in order
        self.heard: list[Any] = []      # everything QGC received, in order (`gs.inbox` is emptied by takes)

    # --- the link ---
    def _deliver(self, outgoing) -> None:
        for item in outgoing:
            if item.to not in (None, self.gs.name):
                continue
            for msg in self.gs.parser.parse_buffer(item.msg.pack(self.vehicle_mav)) or ():
                self.gs.inbox.append(msg)
                self.heard.append(msg)
                if msg.get_type() == "HEARTBEAT":
                    self.vehicle.heartbeat(self.t, msg)
                elif msg.get_type() == "EXTENDED_SYS_STATE":
                    self.vehicle.extended_sys_state(self.t, msg)

    def send(self, msg: Any) -> None:
        self.sent.append(msg)
        parser = mavlink.MAVLink(None)
        for parsed in parser.parse_buffer(msg.pack(self.gs.mav)) or ():
            self._deliver(self.services.handle(self.t, parsed, self.gs.name))

    def tick(self) -> None:
        self.t = round(self._tick * TICK, 6)
        frames = self.plant.step(self.t, self._to_plant)
        if self.t >= self._next_gcs_beat:
            self._next_gcs_beat = self.t + 1.0
            self.send(self.gs.mav.heartbeat_encode(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0))
        self._to_plant = self.core.step(self.t, frames)
        self._deliver(self.services.tick(self.t))
        self._tick += 1

    def run(self, seconds: float) -> None:
        for _ in range(round(seconds / TICK)):
            self.tick()

    def run_until(self, condition, timeout: float) -> bool:
        for _ in range(round(timeout / TICK)):
            self.tick()
            if condition():
                return True
        return False

    # --- what QGC sends ---
    def command_long(self, command: int, *params: float) -> Any:
        """One COMMAND_LONG and its COMMAND_ACK (None when none came within QGC's 3 s)."""
        params = list(params) + [0.0] * (7 - len(params))
        self.gs.take()
        self.send(self.gs.mav.command_long_encode(1, 1, command, 0, *params))
        return self._ack(command)

    def command_int(self, command: int, frame: int, p1: float, p2: float, p3: float, p4: float,
                    lat: float, lon: float, alt: float) -> Any:
        self.gs.take()
        self.send(self.gs.mav.command_int_encode(1, 1, frame, command, 0, 0, p1, p2, p3, p4,
                                                 round(lat * 1e7), round(lon * 1e7), alt))
        return self._ack(command)

    def _ack(self, command: int) -> Any:
        def answered():
            return [a for a in self.gs.received("COMMAND_ACK") if a.command == command]
        if not answered():
            self.run_until(answered, ACK_TIMEOUT_S)
        acks = answered()
        return acks[0] if acks else None

    def set_flight_mode_and_validate(self, name: str) -> bool:
        if self.vehicle.flight_mode == name:
            return True
        custom = next(number for number, mode_name in ARDUROVER_MODES.items() if mode_name == name)
        for _ in range(MODE_TRIES):
            self.command_long(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, custom)
            if self.vehicle.flight_mode == name or \
                    self.run_until(lambda: self.vehicle.flight_mode == name, MODE_WAIT_S):
                return True
        return False

    def arm_and_validate(self) -> bool:
        if self.vehicle.armed:
            return True
        self.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
        return self.vehicle.armed or self.run_until(lambda: self.vehicle.armed, ARM_WAIT_S)

    def start_mission(self) -> str:
        """The Start Mission / Continue Mission slider; returns QGC's message ("" when it went through)."""
        if self.vehicle.flying:
            if not self.set_flight_mode_and_validate("Auto"):
                return "Unable to start mission: Vehicle failed to change to Auto mode."
            return ""
        if not self.vehicle.armed:
            if not self.set_flight_mode_and_validate("Guided"):
                return "Unable to start mission: Vehicle failed to change to Guided mode."
            if not self.arm_and_validate():
                return "Unable to start mission: Vehicle failed to arm."
        ack = self.command_long(mavlink.MAV_CMD_MISSION_START)
        return "" if ack is not None and ack.result == mavlink.MAV_RESULT_ACCEPTED else "MISSION_START failed"

    def go_to_location(self, lat: float, lon: float) -> Any:
        return self.command_int(mavlink.MAV_CMD_DO_REPOSITION, mavlink.MAV_FRAME_GLOBAL, -1.0,
                                MAV_DO_REPOSITION_FLAGS_CHANGE_MODE, 0.0, math.nan, lat, lon, 0.0)

    def upload_mission(self, points: list[tuple[float, float]]) -> int | None:
        """Plan view Upload: home first (ArduPilot's item 0), then the waypoints."""
        home = self.core.snapshot().home or points[0]
        items = [waypoint(self.gs, 0, *home, frame=0)]
        items += [waypoint(self.gs, i + 1, lat, lon) for i, (lat, lon) in enumerate(points)]
        return self.upload_items(items)

    def upload_items(self, items: list[Any]) -> int | None:
        """MISSION_COUNT, then each MISSION_ITEM_INT the boat asks for; the MISSION_ACK type."""
        result, _ = upload(self.harness(), items)
        return result

    def harness(self) -> "_SessionHarness":
        """This session as the `Harness` the `services_gcs_clients` helpers drive."""
        return _SessionHarness(self)

    # --- what QGC shows ---
    def texts(self, worst_severity: int = mavlink.MAV_SEVERITY_DEBUG) -> list[str]:
        return [m.text for m in self.heard if m.get_type() == "STATUSTEXT" and m.severity <= worst_severity]

    def warnings(self) -> list[str]:
        """STATUSTEXTs at WARNING or worse. QGC's message panel counts NOTICE as a warning too
        (UASMessageHandler); the recorded run's test holds the connect to that."""
        return self.texts(mavlink.MAV_SEVERITY_WARNING)


class _SessionHarness:
    """The `Harness` interface the `services_gcs_clients` helpers drive, on a `QgcSession`."""

    def __init__(self, session: QgcSession) -> None:
        self.session = session
        self.stations = {session.gs.name: session.gs}
        self.gcs = session.gs

    @property
    def t(self) -> float:
        return self.session.t

    def tick(self) -> None:
        self.session.tick()

    def send(self, msg: Any, station: str | None = None) -> None:
        self.session.send(msg)
