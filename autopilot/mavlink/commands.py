"""Command protocol (mavlink.io command.md): COMMAND_LONG and COMMAND_INT, each answered by COMMAND_ACK.

A core `Refusal` becomes a MAV_RESULT (INVALID -> DENIED: MAVLink has no separate code for bad
parameters) and its reason a STATUSTEXT, at most once a minute per command and reason (the ACK
answers every try). Commands and messages we do not implement are UNSUPPORTED with no STATUSTEXT,
as ArduPilot answers them: QGC asks for cameras, gimbals and component metadata at every connect. The
legacy SET_MODE message is acknowledged too (COMMAND_ACK with command = 11, as ArduPilot does).

Rudder calibration is MAV_CMD_PREFLIGHT_CALIBRATION with param7 = 1 (the actuator-calibration slot);
the SeaSlug has no gyro, compass, baro, radio or accelerometer calibration to run. All parameters 0
(QGC's Sensors page sends it to end any calibration) is accepted: nothing is running.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Hashable

from autopilot.api import CommandResult, Mode, Refusal
from mavlink_dialect import modes
from mavlink_dialect.frames import GLOBAL_FRAMES
from mavlink_dialect.frames import from_int as xy_from_int

from .context import Outgoing, ServiceContext, core_mode
from .identity import IdentityService
from .missions import MissionService
from .parameters import ParameterService
from .telemetry import TelemetryService

EMERGENCY_STOP_MAGIC = 21196
MIN_STREAM_INTERVAL_S = 0.01   # the services tick at 100 Hz; nothing can stream faster
MSG_ID_SET_MODE = 11

REFUSAL_RESULTS = {
    Refusal.DENIED: "MAV_RESULT_DENIED",
    Refusal.TEMPORARILY_REJECTED: "MAV_RESULT_TEMPORARILY_REJECTED",
    Refusal.INVALID: "MAV_RESULT_DENIED",
    Refusal.FAILED: "MAV_RESULT_FAILED",
    Refusal.UNSUPPORTED: "MAV_RESULT_UNSUPPORTED",
}


@dataclass(frozen=True)
class Command:
    """COMMAND_LONG and COMMAND_INT in one form; positions in degrees (or metres for local frames)."""

    command: int
    params: tuple[float, float, float, float, float, float, float]
    frame: int | None          # None: came as COMMAND_LONG
    partner: tuple[int, int]
    peer: Hashable

    @property
    def p(self) -> tuple[float, ...]:
        return (math.nan,) + self.params   # p[1] .. p[7] as the spec numbers them

    @staticmethod
    def from_long(msg: Any, peer: Hashable) -> "Command":
        return Command(msg.command, (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6,
                                     msg.param7), None, (msg.get_srcSystem(), msg.get_srcComponent()), peer)

    @staticmethod
    def from_int(msg: Any, peer: Hashable) -> "Command":
        return Command(msg.command, (msg.param1, msg.param2, msg.param3, msg.param4, xy_from_int(msg.x, msg.frame),
                                     xy_from_int(msg.y, msg.frame), msg.z), msg.frame,
                       (msg.get_srcSystem(), msg.get_srcComponent()), peer)


@dataclass(frozen=True)
class Reply:
    result: CommandResult
    messages: tuple[Any, ...] = ()   # sent after the ACK, to the requester
    broadcast: tuple[Any, ...] = ()  # sent after the ACK, to every link


def _ok(*messages: Any, broadcast: tuple[Any, ...] = ()) -> Reply:
    return Reply(CommandResult.ok(), tuple(messages), broadcast)


def _refuse(refusal: Refusal, reason: str) -> Reply:
    return Reply(CommandResult.refused(refusal, reason))


class CommandService:
    def __init__(self, ctx: ServiceContext, identity: IdentityService, telemetry: TelemetryService,
                 missions: MissionService, parameters: ParameterService) -> None:
        self.ctx = ctx
        self.identity = identity
        self.telemetry = telemetry
        self.missions = missions
        self.parameters = parameters
        m = ctx.mavlink
        self.handlers: dict[int, Callable[[float, Command], Reply]] = {
            m.MAV_CMD_DO_SET_MODE: self._set_mode,
            m.MAV_CMD_DO_SET_STANDARD_MODE: self._set_standard_mode,
            m.MAV_CMD_COMPONENT_ARM_DISARM: self._arm_disarm,
            m.MAV_CMD_NAV_RETURN_TO_LAUNCH: lambda t, c: Reply(ctx.core.request_mode(t, Mode.RETURN)),
            m.MAV_CMD_MISSION_START: self._mission_start,
            m.MAV_CMD_DO_SET_MISSION_CURRENT: self._set_mission_current,
            m.MAV_CMD_DO_CHANGE_SPEED: self._change_speed,
            m.MAV_CMD_DO_SET_HOME: self._set_home,
            m.MAV_CMD_DO_REPOSITION: self._reposition,
            m.MAV_CMD_PREFLIGHT_CALIBRATION: self._calibration,
            m.MAV_CMD_PREFLIGHT_STORAGE: self._storage,
            m.MAV_CMD_REQUEST_MESSAGE: lambda t, c: self._request_message(c.p[1], c.p[2]),
            m.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: lambda t, c: _ok(self.identity.autopilot_version()),
            m.MAV_CMD_GET_HOME_POSITION: lambda t, c: self._request_message(m.MAVLINK_MSG_ID_HOME_POSITION, 0),
            m.MAV_CMD_SET_MESSAGE_INTERVAL: self._set_message_interval,
            m.MAV_CMD_GET_MESSAGE_INTERVAL: self._get_message_interval,
        }

    # --- entry points ---
    def handle_long(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        if not self.ctx.addressed_to_us(msg.target_system, msg.target_component):
            return []
        return self._run(t, Command.from_long(msg, peer))

    def handle_int(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        if not self.ctx.addressed_to_us(msg.target_system, msg.target_component):
            return []
        return self._run(t, Command.from_int(msg, peer))

    def handle_set_mode(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        if not self.ctx.addressed_to_us(msg.target_system):
            return []
        command = Command(MSG_ID_SET_MODE, (msg.base_mode, msg.custom_mode, 0, 0, 0, 0, 0), None,
                          (msg.get_srcSystem(), msg.get_srcComponent()), peer)
        return self._answer(t, command, self._mode_request(t, msg.base_mode, msg.custom_mode))

    def _run(self, t: float, command: Command) -> list[Outgoing]:
        handler = self.handlers.get(command.command)
        if handler is None:
            reply = _refuse(Refusal.UNSUPPORTED, f"command {command.command} is not supported")
        else:
            reply = handler(t, command)
        return self._answer(t, command, reply)

    def _answer(self, t: float, command: Command, reply: Reply) -> list[Outgoing]:
        m = self.ctx.mavlink
        result = reply.result
        code = m.MAV_RESULT_ACCEPTED if result.accepted else getattr(m, REFUSAL_RESULTS[result.refusal])
        ack = self.ctx.mav.command_ack_encode(command.command, code, 0, 0, command.partner[0], command.partner[1])
        out = [Outgoing(ack, command.peer)]
        if result.accepted:
            out += [Outgoing(msg, command.peer) for msg in reply.messages]
            out += [Outgoing(msg) for msg in reply.broadcast]
        elif result.refusal is Refusal.UNSUPPORTED:
            self.ctx.announced_refusals.add(result.reason)
        elif result.reason:
            out += self.ctx.refusal_text(t, "Command refused", result.reason, command.peer,
                                         kind=(command.command, result.reason))
        return out

    # --- modes, arming, mission ---
    def _mode_request(self, t: float, base: float, custom: float) -> Reply:
        if not (math.isfinite(base) and math.isfinite(custom)):
            return _refuse(Refusal.INVALID, "mode request with NaN base or custom mode")
        mode = modes.mode_from_set_mode(int(base), int(custom))
        if mode is None:
            return _refuse(Refusal.INVALID, f"no SeaSlug mode for base_mode {int(base)} custom_mode {int(custom)}")
        return Reply(self.ctx.core.request_mode(t, core_mode(mode)))

    def _set_mode(self, t: float, c: Command) -> Reply:
        return self._mode_request(t, c.p[1], c.p[2])

    def _set_standard_mode(self, t: float, c: Command) -> Reply:
        mode = modes.mode_from_standard_mode(int(c.p[1])) if math.isfinite(c.p[1]) else None
        if mode is None:
            return _refuse(Refusal.FAILED, f"standard mode {c.p[1]:g} is not available on the SeaSlug")
        return Reply(self.ctx.core.request_mode(t, core_mode(mode)))

    def _arm_disarm(self, t: float, c: Command) -> Reply:
        core = self.ctx.core
        if c.p[1] == 1:
            return Reply(core.set_actuators_enabled(t, True))
        if c.p[1] == 0:
            if c.p[2] == EMERGENCY_STOP_MAGIC:
                return Reply(core.emergency_stop(t))
            return Reply(core.set_actuators_enabled(t, False))
        return _refuse(Refusal.INVALID, f"arm/disarm param1 must be 0 or 1, not {c.p[1]:g}")

    def _mission_start(self, t: float, c: Command) -> Reply:
        first = c.p[1]
        if math.isnan(first):
            first = 0.0
        if not math.isfinite(first) or first != int(first) or first < 0:
            return _refuse(Refusal.INVALID, f"mission start item {first:g} is not a sequence number")
        offset = self.ctx.profile.mission_seq_offset
        # param1 0 names no item: an interrupted mission resumes, as ArduPilot does it
        return Reply(self.ctx.core.start_mission(t, max(int(first) - offset, 0), resume=first == 0))

    def _set_mission_current(self, t: float, c: Command) -> Reply:
        result = self.missions.set_current(t, c.p[1])
        if not result.accepted:
            return Reply(result)
        snap = self.ctx.core.snapshot()
        return _ok(broadcast=(self.telemetry.mission_current(snap),))

    # --- navigation ---
    def _change_speed(self, t: float, c: Command) -> Reply:
        kind, speed = c.p[1], c.p[2]
        if kind not in (0, 1):
            return _refuse(Refusal.INVALID, f"speed type {kind:g} is not water (0) or ground (1) speed")
        if speed == -1:
            return _ok()   # "no change" (spec)
        if speed == -2:
            speed = math.nan   # "return to default": fixed mission throttle
        elif not math.isfinite(speed) or speed <= 0:
            return _refuse(Refusal.INVALID, f"speed {speed:g} m/s is not a positive number")
        return Reply(self.ctx.core.set_speed(t, speed, ground=kind == 1))

    def _position(self, c: Command) -> tuple[float, float] | Reply:
        if c.frame is not None and c.frame not in GLOBAL_FRAMES:
            return _refuse(Refusal.INVALID, f"frame {c.frame} is not a global frame")
        lat, lon = c.p[5], c.p[6]
        if not (math.isfinite(lat) and math.isfinite(lon)) or abs(lat) > 90 or abs(lon) > 180:
            return _refuse(Refusal.INVALID, f"position {lat:g}, {lon:g} is not a valid latitude/longitude")
        return lat, lon

    def _set_home(self, t: float, c: Command) -> Reply:
        if c.p[1] == 1:
            return Reply(self.ctx.core.set_home(t, None, None))
        position = self._position(c)
        if isinstance(position, Reply):
            return position
        return Reply(self.ctx.core.set_home(t, *position))

    def _reposition(self, t: float, c: Command) -> Reply:
        position = self._position(c)
        if isinstance(position, Reply):
            return position
        speed = c.p[1]
        if math.isfinite(speed) and speed > 0:
            result = self.ctx.core.set_speed(t, speed)
            if not result.accepted:
                return Reply(result)
        return Reply(self.ctx.core.reposition(t, *position))

    # --- calibration and storage ---
    def _calibration(self, t: float, c: Command) -> Reply:
        others = [c.p[i] for i in range(1, 7)]
        if all(value == 0 for value in others):
            if c.p[7] == 1:
                return Reply(self.ctx.core.start_rudder_calibration(t))
            if c.p[7] == 0:
                return _ok()
        return _refuse(Refusal.UNSUPPORTED, "only rudder calibration exists (PREFLIGHT_CALIBRATION param7 = 1)")

    def _storage(self, t: float, c: Command) -> Reply:
        params_action, mission_action = c.p[1], c.p[2]
        if mission_action not in (0, -1) and not math.isnan(mission_action):
            return _refuse(Refusal.UNSUPPORTED, "the mission is stored by the core on every upload")
        if params_action == 1:
            self.parameters.request_save()
            return _ok()
        return _refuse(Refusal.UNSUPPORTED, "parameters can only be written to storage (param1 = 1); "
                                            "they are loaded at start")

    # --- message requests and rates ---
    def _request_message(self, msg_id: float, index: float) -> Reply:
        m = self.ctx.mavlink
        if not math.isfinite(msg_id):
            return _refuse(Refusal.INVALID, "requested message id is NaN")
        msg_id = int(msg_id)
        snap = self.ctx.core.snapshot()
        if msg_id == m.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            return _ok(self.identity.autopilot_version())
        if msg_id == m.MAVLINK_MSG_ID_HEARTBEAT:
            return _ok(self.identity.heartbeat(snap))
        if msg_id == m.MAVLINK_MSG_ID_AVAILABLE_MODES:
            wanted = int(index) if math.isfinite(index) else 0
            found = self.identity.available_modes(wanted)
            if not found:
                return _refuse(Refusal.INVALID, f"there is no mode with index {wanted}")
            return _ok(*found)
        name = self.telemetry.ids.get(msg_id)
        if name is None:
            return _refuse(Refusal.UNSUPPORTED, f"message {msg_id} cannot be requested")
        messages = self.telemetry.build(name, snap)
        if not messages:
            return _refuse(Refusal.TEMPORARILY_REJECTED, f"{name} is not available yet (no fix or no home)")
        return _ok(*messages)

    def _set_message_interval(self, t: float, c: Command) -> Reply:
        msg_id, interval_us = c.p[1], c.p[2]
        name = self.telemetry.ids.get(int(msg_id)) if math.isfinite(msg_id) else None
        if name is None:
            return _refuse(Refusal.INVALID, f"message {msg_id:g} is not a telemetry stream")
        if interval_us == -1:
            self.telemetry.set_interval(name, None)
        elif interval_us == 0:
            self.telemetry.reset_interval(name)
        elif math.isfinite(interval_us) and interval_us >= MIN_STREAM_INTERVAL_S * 1e6:
            self.telemetry.set_interval(name, interval_us / 1e6)
        else:
            return _refuse(Refusal.INVALID, f"interval {interval_us:g} us for {name} is not -1, 0 or >= 10000")
        return _ok()

    def _get_message_interval(self, t: float, c: Command) -> Reply:
        m = self.ctx.mavlink
        msg_id = int(c.p[1]) if math.isfinite(c.p[1]) else -1
        if not 0 <= msg_id <= 65535:
            return _refuse(Refusal.INVALID, f"message id {c.p[1]:g} is not a MAVLink message id")
        if msg_id == m.MAVLINK_MSG_ID_HEARTBEAT:
            interval = 1_000_000
        elif msg_id in self.telemetry.ids:
            interval = self.telemetry.interval_us(self.telemetry.ids[msg_id])
        else:
            interval = 0   # "not available"
        return _ok(self.ctx.mav.message_interval_encode(msg_id, interval))
