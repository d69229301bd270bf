"""Replay (thesis §3.3.1): a recorded tlog fed back through a fresh control core, open loop.

Per recorded control tick (ended by its CONTROLLER_DATA) the core gets the CAN frames it received then
(CAN_FRAME records) and the ground-station calls made before it (`core_driver.JournalPlayer`); its
new rudder and throttle commands are compared with the recorded ones. With the recorded parameters a
lockstep log reproduces the rudder commands exactly; `overrides` show what a parameter change does.

Tick times: a log whose ticks sit on the 10 ms grid (lockstep) is replayed at exactly `k * 0.01`,
as it was run; other logs (real time) at the recorded microsecond times.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping

import can
import numpy as np

import mavlink_dialect
from autopilot.api import Mode, VehicleCore
from evaluation.core_driver import JournalPlayer
from autopilot.datalogger import CAN_EXTENDED_FLAG
from evaluation.runner import PERIOD_S

GRID_TOLERANCE_S = 2e-6
WARNING_SEVERITY = 4  # MAV_SEVERITY_WARNING and worse


class ReplayError(ValueError):
    """The log cannot be replayed (unreadable, no control ticks, parameter refused)."""


@dataclass(frozen=True)
class ReplayResult:
    t: np.ndarray
    recorded_rudder: np.ndarray      # rad, as logged (float32)
    replayed_rudder: np.ndarray      # rad, the fresh core's command rounded to float32 like the log
    recorded_throttle: np.ndarray
    replayed_throttle: np.ndarray
    overrides: dict[str, float]
    refusals: list[str]              # journalled calls the fresh core refused
    warnings: list[str]              # the fresh core's warning events (e.g. a fault open loop)

    @property
    def rudder_difference(self) -> np.ndarray:
        return self.replayed_rudder - self.recorded_rudder

    def summary(self) -> dict[str, float | int]:
        diff = self.rudder_difference
        same = (self.replayed_rudder == self.recorded_rudder) | (np.isnan(self.replayed_rudder)
                                                                 & np.isnan(self.recorded_rudder))
        finite = diff[np.isfinite(diff)]
        return {
            "ticks": int(self.t.size),
            "rudder_identical_fraction": float(same.mean()) if same.size else math.nan,
            "rudder_diff_max_deg": float(np.degrees(np.abs(finite).max())) if finite.size else 0.0,
            "rudder_diff_rms_deg": float(np.degrees(np.sqrt(np.mean(finite ** 2)))) if finite.size else 0.0,
            "throttle_diff_max": float(np.nanmax(np.abs(self.replayed_throttle - self.recorded_throttle)))
            if self.t.size else 0.0,
        }


def frame_from_record(msg) -> can.Message:
    extended = bool(msg.id & CAN_EXTENDED_FLAG)
    return can.Message(arbitration_id=msg.id & ~CAN_EXTENDED_FLAG, is_extended_id=extended,
                       data=bytes(msg.data[:msg.len]), dlc=msg.len)


def _f32(value: float) -> float:
    return float(np.float32(value))


def replay(path: str | Path, overrides: Mapping[str, float] | None = None,
           make_core: Callable[[], VehicleCore] | None = None) -> ReplayResult:
    """Feed the log at `path` through a fresh core with `overrides` applied to its parameters."""
    if make_core is None:
        from autopilot.core import AutopilotCore as make_core
    overrides = dict(overrides or {})
    core = make_core()
    for name, value in overrides.items():
        result = core.params.set(name, value, Mode.MANUAL)
        if not result.accepted:
            raise ReplayError(f"parameter {name}={value} refused: {result.reason}")
    player = JournalPlayer(core, skip_params=frozenset(overrides))

    mavutil = mavlink_dialect.mavutil()
    try:
        conn = mavutil.mavlink_connection(str(path), dialect=mavlink_dialect.DIALECT_NAME)
    except OSError as exc:
        raise ReplayError(f"cannot read {path}: {exc.strerror or exc}") from None
    pending: list = []          # messages since the last tick, in log order
    epoch_s: float | None = None
    times, rec_rudder, new_rudder, rec_throttle, new_throttle = [], [], [], [], []
    warnings: list[str] = []
    try:
        while (msg := conn.recv_match()) is not None:
            if msg.get_type() != "CONTROLLER_DATA":
                pending.append(msg)
                continue
            if epoch_s is None:
                epoch_s = msg._timestamp - msg.time_boot_ms / 1000.0
            t = _tick_time(msg._timestamp - epoch_s)
            frames = []
            for earlier in pending:
                if earlier.get_type() == "CAN_FRAME":
                    frames.append(frame_from_record(earlier))
                else:
                    player.feed(_tick_time(earlier._timestamp - epoch_s), earlier)
            pending.clear()
            core.step(t, frames)
            warnings.extend(f"t={e.t:.2f} {e.text}" for e in core.drain_events() if e.severity <= WARNING_SEVERITY)
            snap = core.snapshot()
            times.append(t)
            rec_rudder.append(msg.commanded_rudder_angle)
            new_rudder.append(_f32(snap.rudder_command_rad))
            rec_throttle.append(msg.commanded_throttle)
            new_throttle.append(_f32(snap.throttle_command))
    finally:
        conn.close()
    if not times:
        raise ReplayError(f"{path} holds no CONTROLLER_DATA control ticks")
    refusals = [f"t={t:.2f} {what}: {getattr(result, 'reason', '') or getattr(result, 'result', '')}"
                for t, what, result in player.results if not _accepted(result)]
    return ReplayResult(np.asarray(times), np.asarray(rec_rudder), np.asarray(new_rudder),
                        np.asarray(rec_throttle), np.asarray(new_throttle), overrides, refusals, warnings)


def _accepted(result) -> bool:
    if hasattr(result, "accepted"):
        return bool(result.accepted)
    return result.result.value == "MAV_MISSION_ACCEPTED"


def _tick_time(t_log: float) -> float:
    """`k * PERIOD_S` when the time sits on the control grid (as lockstep ran it), else as logged."""
    k = round(t_log / PERIOD_S)
    on_grid = k * PERIOD_S
    return on_grid if abs(t_log - on_grid) < GRID_TOLERANCE_S else t_log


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
