"""The boat's state in one line, built from the standard messages a ground station receives.

`VehicleStatus.from_messages` takes the fields of the latest HEARTBEAT, SYS_STATUS, GPS_RAW_INT,
BATTERY_STATUS (per bank), MISSION_CURRENT and the SeaSlug NODE_STATUS; it is plain data, so the
`seaslug vehicle status` line is tested without a boat.
"""
from __future__ import annotations

from dataclasses import dataclass

from canbus.nodes import PrimaryError
from mavlink_dialect import modes

MAV_STATE_CRITICAL, MAV_STATE_EMERGENCY = 5, 6
MAV_AUTOPILOT_ARDUPILOTMEGA = 3
MAV_SYS_STATUS_PREARM_CHECK = 0x10000000
GPS_FIX_NAMES = {0: "no GPS", 1: "no fix", 2: "2D fix", 3: "3D fix", 4: "DGPS fix", 5: "RTK float", 6: "RTK fixed"}
MISSION_STATE_NAMES = {0: "state unknown", 1: "no mission", 2: "not started", 3: "active", 4: "paused", 5: "complete"}
UINT16_UNKNOWN = 65535


def _mode_name(custom_mode: int, system_status: int) -> str:
    if system_status in (MAV_STATE_CRITICAL, MAV_STATE_EMERGENCY):
        return "Fault"
    entry = next((info for info in modes.MODE_TABLE if info.user_selectable and info.rover_custom_mode == custom_mode), None)
    return entry.name if entry is not None else f"mode {custom_mode}"


def _errors(word: int) -> tuple[str, ...]:
    return tuple(flag.name.lower().replace("_", " ") for flag in PrimaryError if word & flag)


@dataclass(frozen=True)
class VehicleStatus:
    mode: str
    armed: bool
    fix: str
    satellites: int | None
    battery: str
    mission: str
    faults: tuple[str, ...]       # the autopilot's own error word (NODE_STATUS), as the firmware kept it
    ready: bool | None            # SYS_STATUS pre-arm health: ready for Auto (None: not reported)

    @staticmethod
    def from_messages(messages: dict[str, dict], batteries: dict[int, dict] | None = None) -> "VehicleStatus":
        beat = messages["HEARTBEAT"]
        gps = messages.get("GPS_RAW_INT")
        sys_status = messages.get("SYS_STATUS")
        ready = None
        if sys_status is not None and sys_status["onboard_control_sensors_present"] & MAV_SYS_STATUS_PREARM_CHECK:
            ready = bool(sys_status["onboard_control_sensors_health"] & MAV_SYS_STATUS_PREARM_CHECK)
        node_status = messages.get("NODE_STATUS")
        return VehicleStatus(
            mode=_mode_name(beat["custom_mode"], beat["system_status"]),
            armed=bool(beat["base_mode"] & modes.MODE_FLAG_SAFETY_ARMED),
            fix=GPS_FIX_NAMES.get(gps["fix_type"], f"fix type {gps['fix_type']}") if gps else "GPS not reported",
            satellites=gps["satellites_visible"] if gps else None,
            battery=_battery(batteries or {}, sys_status),
            mission=_mission(messages.get("MISSION_CURRENT"), beat["autopilot"] == MAV_AUTOPILOT_ARDUPILOTMEGA),
            faults=_errors(node_status["primary_errors"]) if node_status else (),
            ready=ready,
        )

    def line(self) -> str:
        satellites = f" ({self.satellites} satellites)" if self.satellites is not None else ""
        ready = {True: ", ready for Auto", False: ", not ready for Auto", None: ""}[self.ready]
        faults = ", ".join(self.faults) or "none"
        return (f"{self.mode}, {'armed' if self.armed else 'disarmed'}, {self.fix}{satellites}, {self.battery}, "
                f"mission {self.mission}, faults: {faults}{ready}")


def _battery(batteries: dict[int, dict], sys_status: dict | None) -> str:
    parts = []
    for bank, fields in sorted(batteries.items()):
        volts = fields["voltages"][0]
        remaining = fields["battery_remaining"]
        text = f"{volts / 1000:.1f} V" if volts != UINT16_UNKNOWN else "? V"
        parts.append(f"bank {bank} {text}" + (f" {remaining} %" if remaining >= 0 else ""))
    if parts:
        return "battery " + ", ".join(parts)
    if sys_status is not None and sys_status["voltage_battery"] != UINT16_UNKNOWN:
        remaining = sys_status["battery_remaining"]
        return f"battery {sys_status['voltage_battery'] / 1000:.1f} V" + (f" {remaining} %" if remaining >= 0 else "")
    return "battery not reported"


def _mission(current: dict | None, home_is_item_0: bool) -> str:
    if current is None:
        return "not reported"
    state = current.get("mission_state", 0)
    if state == 1 or current["total"] in (0, UINT16_UNKNOWN):
        return "none"
    number = current["seq"] if home_is_item_0 else current["seq"] + 1
    return f"item {number} of {current['total']} {MISSION_STATE_NAMES.get(state, f'state {state}')}"
