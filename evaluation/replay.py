"""Replay (thesis §3.3.1): a recorded tlog run back through a fresh control core and MAVLink services.

What the datalogger writes (`autopilot.shell.datalogger`): LOG_SETUP, the parameter table and any mission
restored from storage, then per control step its inputs (MAVLink messages handed to the services,
CAN frames handed to the core), CONTROL_STEP with the exact step time, what the step sent and its
CONTROLLER_DATA. Replay builds the core with the recorded parameters (and `overrides`), restores the
same mission, builds `MavlinkServices` as LOG_SETUP says, and steps them as the shell did: the
recorded messages through `services.handle`, the frames through `core.step`, then `services.tick`,
all at the recorded step time. The one command interpreter of the live autopilot thus interprets
the recorded ground-station traffic again (mode changes, arming, MANUAL_CONTROL, missions,
parameters); a PARAM_SET of an overridden parameter is not repeated. The new rudder and throttle
commands are compared with the recorded ones, and a refusal (COMMAND_ACK, MISSION_ACK) the recorded
step did not send is reported. Open loop: the recorded sensor frames are fed back
whatever the new commands are.
"""
from __future__ import annotations

import collections
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import can
import numpy as np

import mavlink_dialect
from autopilot.api import MissionItem, Mode
from autopilot.shell.datalogger import CAN_EXTENDED_FLAG, LOGGER_COMPONENT_ID, NO_CURRENT_SEQ
from mavlink_dialect.enums import MAV_SEVERITY_WARNING
from mavlink_dialect.frames import from_int

MAV_RESULT_ACCEPTED = 0
MAV_MISSION_ACCEPTED = 0


class ReplayError(ValueError):
    """The log cannot be replayed (unreadable, no control steps, parameter refused)."""


@dataclass(frozen=True)
class ReplayResult:
    t: np.ndarray
    recorded_rudder: np.ndarray      # rad, as logged (float32)
    replayed_rudder: np.ndarray      # rad, the fresh core's command rounded to float32 like the log
    recorded_throttle: np.ndarray
    replayed_throttle: np.ndarray
    overrides: dict[str, float]
    refusals: list[str]              # requests the replayed services refused where the recorded run did not
    warnings: list[str]              # the replayed autopilot's warning texts (e.g. a fault open loop)

    @property
    def rudder_difference(self) -> np.ndarray:
        return self.replayed_rudder - self.recorded_rudder

    def summary(self) -> dict[str, float | int]:
        diff = self.rudder_difference
        finite = diff[np.isfinite(diff)]
        throttle = np.abs(self.replayed_throttle - self.recorded_throttle)
        return {
            "ticks": int(self.t.size),
            "rudder_identical_fraction": _identical_fraction(self.replayed_rudder, self.recorded_rudder),
            "rudder_diff_max_deg": float(np.degrees(np.abs(finite).max())) if finite.size else 0.0,
            "rudder_diff_rms_deg": float(np.degrees(np.sqrt(np.mean(finite ** 2)))) if finite.size else 0.0,
            "throttle_identical_fraction": _identical_fraction(self.replayed_throttle, self.recorded_throttle),
            "throttle_diff_max": float(np.nanmax(throttle)) if np.isfinite(throttle).any() else 0.0,
        }


def _identical_fraction(replayed: np.ndarray, recorded: np.ndarray) -> float:
    same = (replayed == recorded) | (np.isnan(replayed) & np.isnan(recorded))
    return float(same.mean()) if same.size else math.nan


def frame_from_record(msg) -> can.Message:
    extended = bool(msg.id & CAN_EXTENDED_FLAG)
    return can.Message(arbitration_id=msg.id & ~CAN_EXTENDED_FLAG, is_extended_id=extended,
                       data=bytes(msg.data[:msg.len]), dlc=msg.len)


def _f32(value: float) -> float:
    return float(np.float32(value))


def _text(value) -> str:
    return (value.decode("utf-8", errors="replace") if isinstance(value, (bytes, bytearray)) else str(value)).rstrip("\0")


class _Start:
    """What a log says about the autopilot before its first step."""

    def __init__(self) -> None:
        self.setup = None
        self.params: dict[str, float] = {}
        self.mission_count: int | None = None   # a restored mission was recorded (maybe empty)
        self.mission: list[MissionItem] = []
        self.mission_current = -1

    def take(self, msg) -> None:
        kind = msg.get_type()
        if kind == "LOG_SETUP" and self.setup is None:
            self.setup = msg
        elif kind == "PARAM_VALUE":
            self.params[_text(msg.param_id)] = msg.param_value
        elif kind == "MISSION_COUNT":
            self.mission_count, self.mission = msg.count, []
        elif kind == "MISSION_ITEM_INT":
            self.mission.append(MissionItem(
                seq=msg.seq, frame=msg.frame, command=msg.command, x=from_int(msg.x, msg.frame),
                y=from_int(msg.y, msg.frame), z=msg.z, param1=msg.param1, param2=msg.param2,
                param3=msg.param3, param4=msg.param4, current=bool(msg.current), autocontinue=bool(msg.autocontinue)))
        elif kind == "MISSION_CURRENT":
            self.mission_current = -1 if msg.seq == NO_CURRENT_SEQ else msg.seq


class _Replayer:
    """The autopilot rebuilt from a log's start, stepped as the shell stepped it."""

    def __init__(self, start: _Start, overrides: Mapping[str, float]) -> None:
        from autopilot.core import AutopilotCore
        from autopilot.mavlink import MavlinkServices
        from autopilot.params import ParameterStore
        from autopilot.shell.persistence import restore_mission

        params = ParameterStore()
        for name, value in start.params.items():
            # PARAM_VALUE carries float32: a value equal to the default in float32 is the default
            if params.index(name) is None or name in overrides or _f32(params.get(name)) == value:
                continue
            result = params.set(name, value, Mode.MANUAL)
            if not result.accepted:
                raise ReplayError(f"recorded parameter {name}={value:g} refused: {result.reason}")
        for name, value in overrides.items():
            result = params.set(name, value, Mode.MANUAL)
            if not result.accepted:
                raise ReplayError(f"parameter {name}={value:g} refused: {result.reason}")
        self.core = AutopilotCore(params)
        self.overrides = dict(overrides)
        self.refusals: list[str] = []
        self.step_refusals: list[tuple[tuple, str]] = []
        self.warnings: list[str] = []
        if start.mission_count is not None:
            for problem in restore_mission(self.core, 0.0, start.mission, start.mission_current):
                self.warnings.append(f"t=0.00 {problem}")
        setup = start.setup
        self.services = MavlinkServices(self.core, system_id=setup.system_id, component_id=setup.component_id,
                                        profile=_text(setup.profile), telemetry=_text(setup.telemetry))

    def step(self, t: float, received: list, frames: list[can.Message]) -> None:
        for msg in received:
            if msg.get_type() == "PARAM_SET" and _text(msg.param_id) in self.overrides:
                continue
            self._note(t, self.services.handle(t, msg, ("replay", msg.get_srcSystem(), msg.get_srcComponent())))
        self.core.step(t, frames)
        self._note(t, self.services.tick(t))

    def _note(self, t: float, outgoing) -> None:
        for item in outgoing:
            msg = item.msg
            key = refusal_key(msg)
            if key is not None:
                self.step_refusals.append((key, f"t={t:.2f} {key[0]} {key[1]}: result {key[2]}"))
            elif msg.get_type() == "STATUSTEXT" and msg.severity <= MAV_SEVERITY_WARNING:  # warning and worse
                self.warnings.append(f"t={t:.2f} {_text(msg.text)}")

    def end_step(self, recorded_refusals: list[tuple]) -> None:
        """Keep the refusals of this step that the recorded run did not send as well."""
        recorded = collections.Counter(recorded_refusals)
        for key, text in self.step_refusals:
            if recorded[key] > 0:
                recorded[key] -= 1
            else:
                self.refusals.append(text)
        self.step_refusals = []


def refusal_key(msg) -> tuple | None:
    """("COMMAND_ACK", command, result) or ("MISSION_ACK", mission_type, type) for a refusal, else None."""
    kind = msg.get_type()
    if kind == "COMMAND_ACK" and msg.result != MAV_RESULT_ACCEPTED:
        return kind, msg.command, msg.result
    if kind == "MISSION_ACK" and msg.type != MAV_MISSION_ACCEPTED:
        return kind, msg.mission_type, msg.type
    return None


def replay(path: str | Path, overrides: Mapping[str, float] | None = None) -> ReplayResult:
    """Run the log at `path` through a fresh core and services with `overrides` applied to its parameters."""
    overrides = dict(overrides or {})
    mavutil = mavlink_dialect.mavutil()
    try:
        conn = mavutil.mavlink_connection(str(path), dialect=mavlink_dialect.DIALECT_NAME)
    except OSError as exc:
        raise ReplayError(f"cannot read {path}: {exc.strerror or exc}") from None
    start = _Start()
    replayer: _Replayer | None = None
    logger_id: tuple[int, int] | None = None
    received: list = []          # the next step's MAVLink inputs
    frames: list[can.Message] = []
    recorded_refusals: list[tuple] = []  # what the recorded step refused (its COMMAND_ACK / MISSION_ACK)
    stepped = False              # between a CONTROL_STEP and its CONTROLLER_DATA: messages are outputs
    t = 0.0
    times, rec_rudder, new_rudder, rec_throttle, new_throttle = [], [], [], [], []
    ticks_without_step = 0
    try:
        while (msg := conn.recv_match()) is not None:
            kind = msg.get_type()
            if kind == "BAD_DATA":
                continue
            source = (msg.get_srcSystem(), msg.get_srcComponent())
            if kind == "LOG_SETUP" and logger_id is None and source[1] == LOGGER_COMPONENT_ID:
                logger_id = source
            if source != logger_id and not (logger_id is None and source[1] == LOGGER_COMPONENT_ID):
                if not stepped:
                    received.append(msg)
                elif (key := refusal_key(msg)) is not None:
                    recorded_refusals.append(key)
                continue
            if kind == "CAN_FRAME":
                frames.append(frame_from_record(msg))
            elif kind == "CONTROL_STEP":
                if replayer is None:
                    replayer = _Replayer(start, overrides)
                t = msg.time_s
                replayer.step(t, received, frames)
                received, frames, stepped = [], [], True
            elif kind == "CONTROLLER_DATA":
                if replayer is None or not stepped:
                    ticks_without_step += 1
                    continue
                snap = replayer.core.snapshot()
                times.append(t)
                rec_rudder.append(msg.commanded_rudder_angle)
                new_rudder.append(_f32(snap.rudder_command_rad))
                rec_throttle.append(msg.commanded_throttle)
                new_throttle.append(_f32(snap.throttle_command))
                replayer.end_step(recorded_refusals)
                recorded_refusals, stepped = [], False
            elif replayer is None:
                start.take(msg)
    finally:
        conn.close()
    if not times and not ticks_without_step:
        raise ReplayError(f"{path} holds no CONTROLLER_DATA control ticks")
    if not times:
        raise ReplayError(f"{path} has no LOG_SETUP and CONTROL_STEP records, which a replay needs: "
                          f"it was written by an older datalogger")
    return ReplayResult(np.asarray(times), np.asarray(rec_rudder), np.asarray(new_rudder),
                        np.asarray(rec_throttle), np.asarray(new_throttle), overrides,
                        replayer.refusals, replayer.warnings)


def plot_replay(result: ReplayResult, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    top.plot(result.t, np.degrees(result.recorded_rudder), label="recorded", linewidth=1)
    label = ", ".join(f"{k}={v:g}" for k, v in result.overrides.items()) or "unchanged parameters"
    top.plot(result.t, np.degrees(result.replayed_rudder), label=f"replayed ({label})", linewidth=1, linestyle="--")
    top.set_ylabel("Rudder command (deg), + port")
    top.legend(loc="best", fontsize="small")
    bottom.plot(result.t, np.degrees(result.rudder_difference), color="tab:red", linewidth=1)
    bottom.set_ylabel("Replayed - recorded (deg)")
    bottom.set_xlabel("Time (s)")
    fig.suptitle("Open-loop replay through the control core")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
