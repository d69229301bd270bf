"""The ground-station side of a lockstep run: the calls it makes on the core, journalled as MAVLink.

Lockstep evaluation calls the core directly (no links), yet a replay must repeat the same calls at the
same ticks. So every call goes through `CoreDriver`, which also writes the message a ground station
would have sent for it (PARAM_SET, MISSION_COUNT + MISSION_ITEM_INT, COMMAND_LONG) to the datalogger,
from `GCS_SYSTEM_ID`/`GCS_COMPONENT_ID`. `JournalPlayer` turns those messages back into the same calls.
A real shell log holds the same messages (the real ground station's), so it replays the same way.
"""
from __future__ import annotations

import math
from typing import Sequence

import mavlink_dialect
from autopilot.api import CommandResult, MissionChange, MissionItem, Mode, ParamResult, Refusal, VehicleCore
from autopilot.datalogger import Datalogger

GCS_SYSTEM_ID = 255
GCS_COMPONENT_ID = 190          # MAV_COMP_ID_MISSIONPLANNER
MAV_CMD_MISSION_START = 300
MAV_CMD_COMPONENT_ARM_DISARM = 400
MAV_PARAM_TYPE_REAL32 = 9
MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, MAV_STATE_ACTIVE = 6, 8, 4
MAV_MISSION_TYPE_MISSION = 0


def _wire_xy(item: MissionItem) -> tuple[int, int]:
    if item.frame in (0, 3, 5, 6):
        return int(round(item.x * 1e7)), int(round(item.y * 1e7))
    return int(round(item.x * 1e4)), int(round(item.y * 1e4))


def _item_from_wire(msg) -> MissionItem:
    scale = 1e7 if msg.frame in (0, 3, 5, 6) else 1e4
    return MissionItem(seq=msg.seq, frame=msg.frame, command=msg.command, x=msg.x / scale, y=msg.y / scale,
                       z=msg.z, param1=msg.param1, param2=msg.param2, param3=msg.param3, param4=msg.param4,
                       current=bool(msg.current), autocontinue=bool(msg.autocontinue))


class CoreDriver:
    """Makes ground-station calls on `core` and journals each one into `logger` (when given)."""

    def __init__(self, core: VehicleCore, logger: Datalogger | None, target_system: int = 1,
                 target_component: int = 1) -> None:
        self.core = core
        self._logger = logger
        self._mavlink = mavlink_dialect.mavlink()
        self._mav = self._mavlink.MAVLink(None, srcSystem=GCS_SYSTEM_ID, srcComponent=GCS_COMPONENT_ID)
        self._target = (target_system, target_component)

    def _journal(self, t: float, msg) -> None:
        if self._logger is not None:
            self._logger.record_mavlink(t, msg.pack(self._mav), "in")

    def gcs_heartbeat(self, t: float) -> None:
        """The ground station's 1 Hz HEARTBEAT (the core faults after GCS_TIMEOUT of silence)."""
        self._journal(t, self._mav.heartbeat_encode(MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, 0, 0, MAV_STATE_ACTIVE))
        self.core.note_gcs_heartbeat(t)

    def set_param(self, t: float, name: str, value: float, mode: Mode = Mode.MANUAL) -> ParamResult:
        self._journal(t, self._mav.param_set_encode(*self._target, name.encode("ascii"), value, MAV_PARAM_TYPE_REAL32))
        return self.core.params.set(name, value, mode)

    def upload_mission(self, t: float, items: Sequence[MissionItem]) -> MissionChange:
        self._journal(t, self._mav.mission_count_encode(*self._target, len(items), MAV_MISSION_TYPE_MISSION))
        for item in items:
            x, y = _wire_xy(item)
            self._journal(t, self._mav.mission_item_int_encode(
                *self._target, item.seq, item.frame, item.command, int(item.current), int(item.autocontinue),
                item.param1, item.param2, item.param3, item.param4, x, y, item.z, MAV_MISSION_TYPE_MISSION))
        return self.core.mission.replace(items)

    def set_actuators_enabled(self, t: float, enabled: bool) -> CommandResult:
        self._journal(t, self._command(MAV_CMD_COMPONENT_ARM_DISARM, 1.0 if enabled else 0.0))
        return self.core.set_actuators_enabled(t, enabled)

    def start_mission(self, t: float, first_seq: int = 0) -> CommandResult:
        self._journal(t, self._command(MAV_CMD_MISSION_START, float(first_seq)))
        return self.core.start_mission(t, first_seq)

    def _command(self, command: int, param1: float):
        return self._mav.command_long_encode(*self._target, command, 0, param1, 0, 0, 0, 0, 0, 0)


class JournalPlayer:
    """Repeats the journalled ground-station calls of a log on a core, message by message."""

    def __init__(self, core: VehicleCore, skip_params: frozenset[str] = frozenset()) -> None:
        self.core = core
        self._skip_params = skip_params  # parameters the replay overrides: their recorded sets are not repeated
        self._upload: list[MissionItem] | None = None
        self._expected = 0
        self.results: list[tuple[float, str, object]] = []  # (t, what, result) of every call made

    def feed(self, t: float, msg) -> None:
        """One recorded message from the ground station; others (telemetry, the logger's own) are ignored."""
        if msg.get_srcSystem() != GCS_SYSTEM_ID:
            return
        kind = msg.get_type()
        if kind == "HEARTBEAT":
            self.core.note_gcs_heartbeat(t)
        elif kind == "PARAM_SET":
            name = msg.param_id if isinstance(msg.param_id, str) else msg.param_id.decode("ascii")
            if name in self._skip_params:
                return
            self._note(t, f"param {name}", self.core.params.set(name, msg.param_value, Mode.MANUAL))
        elif kind in ("MISSION_COUNT", "MISSION_ITEM_INT") and msg.mission_type != MAV_MISSION_TYPE_MISSION:
            return  # fences and rally points are not the core's mission
        elif kind == "MISSION_COUNT":
            self._upload, self._expected = [], msg.count
            if msg.count == 0:
                self._note(t, "mission", self.core.mission.clear())
                self._upload = None
        elif kind == "MISSION_ITEM_INT" and self._upload is not None:
            self._upload.append(_item_from_wire(msg))
            if len(self._upload) == self._expected:
                self._note(t, "mission", self.core.mission.replace(self._upload))
                self._upload = None
        elif kind == "COMMAND_LONG":
            self._command(t, msg)

    def _command(self, t: float, msg) -> None:
        if msg.command == MAV_CMD_COMPONENT_ARM_DISARM:
            self._note(t, "arm", self.core.set_actuators_enabled(t, msg.param1 >= 0.5))
        elif msg.command == MAV_CMD_MISSION_START:
            first = int(msg.param1) if math.isfinite(msg.param1) else 0
            self._note(t, "mission start", self.core.start_mission(t, first))
        else:
            self._note(t, f"command {msg.command}",
                       CommandResult.refused(Refusal.UNSUPPORTED, f"replay does not repeat MAV_CMD {msg.command}"))

    def _note(self, t: float, what: str, result: object) -> None:
        self.results.append((t, what, result))
