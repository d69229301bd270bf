"""The ground-station side of a lockstep run: the calls it makes on the core, journalled as MAVLink.

Lockstep evaluation calls the core directly (no links, no MAVLink services: they cost more than the
core), yet a replay must repeat the same calls at the same ticks. So every call goes through
`CoreDriver`, which writes the message a spec-pure ground station would have sent for it (HEARTBEAT,
PARAM_SET, MISSION_COUNT + MISSION_ITEM_INT, COMMAND_LONG) to the datalogger, and hands the core
exactly what that message carries (a float32 parameter value, positions at MISSION_ITEM_INT
resolution). `evaluation.replay` feeds those messages through the real MAVLink services (the
"generic" profile, which `LOG_SETUP` names), as it does a real shell log's ground-station traffic.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Sequence

import numpy as np

import mavlink_dialect
from autopilot.api import CommandResult, MissionChange, MissionItem, Mode, ParamResult, VehicleCore
from autopilot.shell.datalogger import Datalogger
from mavlink_dialect.enums import MAV_CMD_COMPONENT_ARM_DISARM, MAV_CMD_MISSION_START, MAV_PARAM_TYPE_REAL32
from mavlink_dialect.frames import from_int, to_int

GCS_SYSTEM_ID = 255
GCS_COMPONENT_ID = 190          # MAV_COMP_ID_MISSIONPLANNER
MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, MAV_STATE_ACTIVE = 6, 8, 4
MAV_MISSION_TYPE_MISSION = 0
REPLAY_PROFILE = "generic"      # mission item 0 is the first real item, as the driver uploads it
REPLAY_TELEMETRY = "radio"


def _f32(value: float) -> float:
    return float(np.float32(value))


def as_sent(item: MissionItem) -> MissionItem:
    """The item as a receiver of its MISSION_ITEM_INT decodes it: int32 x/y, float32 params and z."""
    return replace(item, x=from_int(to_int(item.x, item.frame), item.frame),
                   y=from_int(to_int(item.y, item.frame), item.frame), z=_f32(item.z),
                   param1=_f32(item.param1), param2=_f32(item.param2), param3=_f32(item.param3),
                   param4=_f32(item.param4))


class CoreDriver:
    """Makes ground-station calls on `core` and journals each one into `logger` (when given)."""

    def __init__(self, core: VehicleCore, logger: Datalogger | None, target_system: int = 1,
                 target_component: int = 1) -> None:
        self.core = core
        self._logger = logger
        self._mavlink = mavlink_dialect.mavlink()
        self._mav = self._mavlink.MAVLink(None, srcSystem=GCS_SYSTEM_ID, srcComponent=GCS_COMPONENT_ID)
        self._target = (target_system, target_component)
        if logger is not None:  # the spec-pure services addressed by the journal replay it
            logger.record_setup(target_system, target_component, REPLAY_PROFILE, REPLAY_TELEMETRY)

    def _journal(self, t: float, msg) -> None:
        if self._logger is not None:
            self._logger.record_mavlink(t, msg.pack(self._mav), "in")

    def gcs_heartbeat(self, t: float) -> None:
        """The ground station's 1 Hz HEARTBEAT (the core faults after GCS_TIMEOUT of silence)."""
        self._journal(t, self._mav.heartbeat_encode(MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, 0, 0, MAV_STATE_ACTIVE))
        self.core.note_gcs_heartbeat(t)

    def set_param(self, t: float, name: str, value: float, mode: Mode = Mode.MANUAL) -> ParamResult:
        self._journal(t, self._mav.param_set_encode(*self._target, name.encode("ascii"), value, MAV_PARAM_TYPE_REAL32))
        return self.core.params.set(name, _f32(value), mode)

    def upload_mission(self, t: float, items: Sequence[MissionItem]) -> MissionChange:
        self._journal(t, self._mav.mission_count_encode(*self._target, len(items), MAV_MISSION_TYPE_MISSION))
        sent = [as_sent(item) for item in items]
        for item in sent:
            self._journal(t, self._mav.mission_item_int_encode(
                *self._target, item.seq, item.frame, item.command, int(item.current), int(item.autocontinue),
                item.param1, item.param2, item.param3, item.param4, to_int(item.x, item.frame), to_int(item.y, item.frame),
                item.z, MAV_MISSION_TYPE_MISSION))
        return self.core.mission.replace(sent)

    def set_actuators_enabled(self, t: float, enabled: bool) -> CommandResult:
        self._journal(t, self._command(MAV_CMD_COMPONENT_ARM_DISARM, 1.0 if enabled else 0.0))
        return self.core.set_actuators_enabled(t, enabled)

    def start_mission(self, t: float, first_seq: int = 0) -> CommandResult:
        self._journal(t, self._command(MAV_CMD_MISSION_START, float(first_seq)))
        return self.core.start_mission(t, first_seq)

    def _command(self, command: int, param1: float):
        return self._mav.command_long_encode(*self._target, command, 0, param1, 0, 0, 0, 0, 0, 0)
