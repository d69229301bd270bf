"""The datalogger: every control tick, every CAN frame the core received and all MAVLink traffic, as a tlog.

A tlog (what MAVProxy and QGroundControl write) is a sequence of records, each an 8-byte big-endian
timestamp in microseconds since the Unix epoch followed by one MAVLink packet, so pymavlink's
`mavutil.mavlink_connection(path)`, `mavlogdump.py` and MAVExplorer read it unchanged.

What the logger writes itself, as MAVLink 2 packets from component `LOGGER_COMPONENT_ID`:
- LOG_SETUP (SeaSlug dialect) first: the MAVLink ids, identity profile and stream set of the services;
- PARAM_VALUE for every parameter at the first `record_params` call and for each one that changes;
- per control step, after the step's inputs (the MAVLink messages handed to the services, then one
  CAN_FRAME per CAN frame handed to the core, `bus` 0, extended ids with bit 31): CONTROL_STEP
  (SeaSlug dialect) with the exact step time, then what the step sent, then CONTROLLER_DATA (thesis
  appendix A, firmware facts §7). That is what lets `evaluation.replay` run a log back through the
  same core and services bit for bit.
Both SeaSlug records are ordinary MAVLink 2 packets: tools without the dialect skip them as unknown
messages, as they skip CONTROLLER_DATA.

Size: at 100 Hz with every CAN frame and the radio stream set the log grows about 25 kB/s (about
2.2 GB a day). A file that reaches `max_file_bytes` (256 MiB by default, `[log] max_file_mb`) is closed
and the next one opened with the next serial; nothing is ever overwritten, and every file restates the
setup and all parameters. The logger itself deletes nothing: the shell applies the retention of
`[log] keep_mb` / `keep_days` (`autopilot.shell.log_retention`).

Crash safety: records are written with `os.write` (no user-space buffer survives a crash) as soon as
the oldest unwritten one is `FLUSH_INTERVAL_S` old in log time, so a kill -9 loses at most that much.
Every start opens a new file (exclusive create, never an existing name). A directory that cannot be
written or a disk that fills up is reported (logging and `status()`); recording calls never raise.
"""
from __future__ import annotations

import datetime as _dt
import errno
import logging
import math
import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import can

import mavlink_dialect
from mavlink_dialect.frames import int_scale
from autopilot.api import MissionItem, VehicleSnapshot
from autopilot.health.faults import PRIMARY_ERROR_BITS
from canbus.nodes import PrimaryError
from mavlink_dialect.modes import SeaSlugMode
from mavlink_dialect.enums import MAV_PARAM_TYPE_REAL32

log = logging.getLogger("seaslug.datalogger")

LOGGER_COMPONENT_ID = 155        # MAV_COMP_ID_LOG
FLUSH_INTERVAL_S = 1.0           # readable after kill -9 up to at most the last second
MAX_PENDING_BYTES = 8 * 1024 * 1024  # kept in memory while the disk refuses; older data is dropped
DEFAULT_MAX_FILE_BYTES = 256 * 1024 * 1024
CAN_EXTENDED_FLAG = 0x8000_0000  # MAVLink CAN_FRAME.id convention for 29-bit ids
DIRECTIONS = ("in", "out")
NO_CURRENT_SEQ = 0xFFFF           # MISSION_CURRENT.seq of a restored mission without a current waypoint


# CONTROLLER_DATA.fault_flags: the thesis' primary nodeErrors bits where a trigger has one, SeaSlug
# health-check bits from bit 16 for the rest (seaslug.xml), OTHER_FAULT_BIT for a trigger not listed.
FAULT_BITS = {
    **PRIMARY_ERROR_BITS,
    "gps bad": 1 << 16,      # the firmware's GPS_DISCONNECTED covers silence and lost fix alike; keep them apart
    "prop stalled": 1 << 17,
}
OTHER_FAULT_BIT = 1 << 31


@dataclass(frozen=True)
class LoggerStatus:
    path: Path | None           # file being written; None when none could be opened
    records: int                # records accepted (written or pending)
    bytes_written: int
    dropped_records: int        # lost to an unwritable directory or a full disk
    rejected_mavlink_bytes: int  # bytes handed to record_mavlink that were not valid MAVLink
    error: str | None           # last storage problem, None while all is well


def _finite(value: float) -> float:
    return float(value) if value is not None and math.isfinite(value) else math.nan


def _deg_e7(value: float) -> int:
    return int(round(value * 1e7)) if math.isfinite(value) else 0


def fault_flags(snapshot: VehicleSnapshot) -> int:
    """The CONTROLLER_DATA fault bits of the snapshot's fault triggers and RC override."""
    flags = int(PrimaryError.MANUAL_OVERRIDE) if snapshot.rc_override else 0
    for reason in snapshot.fault_reasons:
        flags |= int(FAULT_BITS.get(reason, OTHER_FAULT_BIT))
    return flags


def controller_data_from_snapshot(mav, snapshot: VehicleSnapshot,
                                  segment: tuple[tuple[float, float], tuple[float, float]] | None = None):
    """CONTROLLER_DATA for one tick from what the core reports in its snapshot.

    `segment` is the (from, to) leg in local north/east metres; by default the snapshot's active leg
    (NaN when not navigating). `throttle` is what the drive was last ordered (NaN before any order).
    """
    if segment is None and snapshot.active_leg is not None:
        leg = snapshot.active_leg
        segment = (leg.from_north_m, leg.from_east_m), (leg.to_north_m, leg.to_east_m)
    (last_n, last_e), (next_n, next_e) = segment if segment is not None else ((math.nan,) * 2, (math.nan,) * 2)
    accel = snapshot.accel_mps2
    body = snapshot.body_rates_rps
    course = snapshot.course_rad
    speed = snapshot.ground_speed_mps
    return mav.controller_data_encode(
        time_boot_ms=int(round(snapshot.t * 1000)) & 0xFFFFFFFF,
        last_wp_north=_finite(last_n), last_wp_east=_finite(last_e),
        next_wp_north=_finite(next_n), next_wp_east=_finite(next_e),
        yaw=_finite(snapshot.heading_rad), pitch=_finite(snapshot.pitch_rad), roll=_finite(snapshot.roll_rad),
        x_angle_vel=_finite(body[0]), y_angle_vel=_finite(body[1]), z_angle_vel=_finite(body[2]),
        x_accel=_finite(accel[0]), y_accel=_finite(accel[1]), z_accel=_finite(accel[2]),
        water_speed=_finite(snapshot.water_speed_mps),
        new_gps_fix=snapshot.gps_new_data & 0xFF,
        lat=_deg_e7(snapshot.lat_deg), lon=_deg_e7(snapshot.lon_deg),
        sog=_finite(speed), cog=_finite(course % (2 * math.pi) if math.isfinite(course) else course),
        hdop=_finite(snapshot.hdop),
        reset=0 if snapshot.position_fix else 1,
        north=_finite(snapshot.north_m), east=_finite(snapshot.east_m),
        north_speed=_finite(speed * math.cos(course)) if math.isfinite(course) else math.nan,
        east_speed=_finite(speed * math.sin(course)) if math.isfinite(course) else math.nan,
        yaw_rate=_finite(snapshot.yaw_rate_rps),
        a_cmd=_finite(snapshot.lateral_accel_cmd),
        aim_point_n=_finite(snapshot.aim_point_ne[0]), aim_point_e=_finite(snapshot.aim_point_ne[1]),
        crosstrack=_finite(snapshot.crosstrack_m),
        commanded_rudder_angle=_finite(snapshot.rudder_command_rad),
        commanded_throttle=_finite(snapshot.throttle_command),
        rudder_angle=_finite(snapshot.rudder_angle_rad),
        throttle=_finite(snapshot.drive_throttle),
        prop_speed=_finite(snapshot.prop_rpm),
        mode=int(SeaSlugMode[snapshot.mode.name]),
        fault_flags=fault_flags(snapshot),
        # the drift as guidance uses it: missing (NaN) while the estimate is not valid; sigma always
        current_north=_finite(snapshot.current.north) if snapshot.current.valid else math.nan,
        current_east=_finite(snapshot.current.east) if snapshot.current.valid else math.nan,
        current_sigma=_finite(snapshot.current.sigma),
    )


class Datalogger:
    """One tlog per instance, in `directory`; see the module docstring for what it holds.

    `epoch_s` is the Unix time that log time t = 0 corresponds to (it names the file and stamps the
    records); the shell passes the wall clock at start, lockstep runs a fixed value. `fsync` forces
    each flush to the storage device (real time, power loss); lockstep runs leave it off.
    """

    def __init__(self, directory: str | os.PathLike, epoch_s: float, system_id: int = 1,
                 fsync: bool = True, prefix: str = "seaslug",
                 max_file_bytes: int | None = DEFAULT_MAX_FILE_BYTES) -> None:
        self._mavlink = mavlink_dialect.mavlink()
        self._mav = self._mavlink.MAVLink(None, srcSystem=system_id, srcComponent=LOGGER_COMPONENT_ID)
        self._parser = self._mavlink.MAVLink(None)
        self._parser.robust_parsing = True
        self._epoch_us = int(round(epoch_s * 1e6))
        self._fsync = fsync
        self._pending: list[bytes] = []
        self._pending_bytes = 0
        self._pending_records = 0
        self._oldest_pending_t: float | None = None
        self._last_t = 0.0
        self._params: dict[str, float] = {}
        self._setup = None
        self._fd: int | None = None
        self._directory = Path(directory).expanduser()
        self._epoch_s, self._prefix = epoch_s, prefix
        self.max_file_bytes = max_file_bytes
        self._file_bytes = 0
        self.path: Path | None = None
        self.files: list[Path] = []  # every file written, oldest first
        self.records = 0
        self.bytes_written = 0
        self.dropped_records = 0
        self.rejected_mavlink_bytes = 0
        self.error: str | None = None
        self._open(self._directory, epoch_s, prefix)

    # --- file handling -------------------------------------------------------------------------
    def _open(self, directory: Path, epoch_s: float, prefix: str) -> None:
        stamp = _dt.datetime.fromtimestamp(epoch_s, _dt.timezone.utc).strftime("%Y%m%d-%H%M%S")
        try:
            directory.mkdir(parents=True, exist_ok=True)
            for serial in range(10_000):
                candidate = directory / f"{prefix}-{stamp}-{serial:03d}.tlog"
                try:
                    self._fd = os.open(candidate, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_APPEND, 0o644)
                except FileExistsError:
                    continue
                self.path = candidate
                self.files.append(candidate)
                self._file_bytes = 0
                return
            raise OSError(errno.EEXIST, f"10000 logs already named {prefix}-{stamp}-*")
        except OSError as exc:
            self._report(f"datalogger cannot create a log in {directory}: {exc.strerror or exc}")

    def _report(self, problem: str) -> None:
        if problem != self.error:
            log.error("%s", problem)
        self.error = problem

    def flush(self) -> None:
        """Hand everything pending to the kernel now (and to the device when fsync is on)."""
        if not self._pending:
            return
        if self._fd is None:
            self._drop_pending()
            return
        data = b"".join(self._pending)
        written = 0
        try:
            while written < len(data):
                written += os.write(self._fd, data[written:])
            if self._fsync:
                os.fsync(self._fd)
        except OSError as exc:
            self.bytes_written += written
            self._keep_unwritten(data[written:])
            self._report(f"datalogger write to {self.path} failed: {exc.strerror or exc}")
            return
        self.bytes_written += written
        self._file_bytes += written
        self._pending.clear()
        self._pending_bytes = 0
        self._pending_records = 0
        self._oldest_pending_t = None
        if self.error is not None:
            log.warning("datalogger writing to %s again", self.path)
            self.error = None

    def _rotate(self) -> None:
        """Close the full file and continue in the next one (named for the log time it starts at)."""
        self.close()
        self._open(self._directory, self._epoch_s + self._last_t, self._prefix)
        if self._setup is not None:
            self._append(self._last_t, self._setup.pack(self._mav))
        known = list(self._params.items())  # restated first: each file says what it ran with
        for index, (name, value) in enumerate(known):
            msg = self._mav.param_value_encode(name.encode("ascii"), value, MAV_PARAM_TYPE_REAL32, len(known), index)
            self._append(self._last_t, msg.pack(self._mav))

    def _keep_unwritten(self, rest: bytes) -> None:
        """After a failed write, keep the unwritten tail (bounded) to retry at the next flush.

        A partly written record is kept whole-or-nothing only by the kernel; the tail is retried as
        is, so the file stays a plain sequence of records once the disk has room again.
        """
        self._pending = [rest] if rest else []
        self._pending_bytes = len(rest)
        if not rest:
            self._pending_records = 0  # all written; only the fsync failed
        self._oldest_pending_t = self._last_t if rest else None  # retry once per FLUSH_INTERVAL_S
        if self._pending_bytes > MAX_PENDING_BYTES:
            self._drop_pending()

    def _drop_pending(self) -> None:
        self.dropped_records += self._pending_records
        self._pending.clear()
        self._pending_bytes = 0
        self._pending_records = 0
        self._oldest_pending_t = None

    def close(self) -> None:
        self.flush()
        if self._fd is not None:
            try:
                os.close(self._fd)
            except OSError as exc:
                self._report(f"datalogger close of {self.path} failed: {exc.strerror or exc}")
            self._fd = None

    def __enter__(self) -> "Datalogger":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def status(self) -> LoggerStatus:
        return LoggerStatus(self.path, self.records, self.bytes_written, self.dropped_records,
                            self.rejected_mavlink_bytes, self.error)

    # --- records -------------------------------------------------------------------------------
    def _append(self, t: float, packet: bytes) -> None:
        if self.max_file_bytes is not None and self._file_bytes >= self.max_file_bytes:
            self._rotate()
        t = max(t, self._last_t)  # a tlog's timestamps never go backwards
        self._last_t = t
        self._pending.append(struct.pack(">Q", self._epoch_us + int(round(t * 1e6))) + packet)
        self._pending_bytes += 8 + len(packet)
        self._pending_records += 1
        self.records += 1
        if self._oldest_pending_t is None:
            self._oldest_pending_t = t
        elif t - self._oldest_pending_t >= FLUSH_INTERVAL_S or self._pending_bytes > MAX_PENDING_BYTES:
            self.flush()

    def record_tick(self, t: float, record) -> None:
        """One control tick: a CONTROLLER_DATA message, or a `VehicleSnapshot` converted to one."""
        if isinstance(record, VehicleSnapshot):
            record = controller_data_from_snapshot(self._mav, record)
        self._append(t, record.pack(self._mav))

    def record_setup(self, system_id: int, component_id: int, profile: str, telemetry: str) -> None:
        """LOG_SETUP: how the MAVLink services were built (restated at the top of every file)."""
        self._setup = self._mav.log_setup_encode(system_id, component_id, profile.encode("ascii"),
                                                 telemetry.encode("ascii"))
        self._append(self._last_t, self._setup.pack(self._mav))

    def record_step(self, t: float) -> None:
        """CONTROL_STEP: the step at t ran on the inputs recorded since the previous step."""
        self._append(t, self._mav.control_step_encode(t).pack(self._mav))

    def record_can(self, t: float, frames: Iterable[can.Message]) -> None:
        """The CAN frames handed to the core on the tick at t, in order."""
        for frame in frames:
            data = bytes(frame.data[:8])
            arbitration = frame.arbitration_id | (CAN_EXTENDED_FLAG if frame.is_extended_id else 0)
            msg = self._mav.can_frame_encode(0, 0, 0, len(data), arbitration, data.ljust(8, b"\0"))
            self._append(t, msg.pack(self._mav))

    def record_mavlink(self, t: float, traffic, direction: str) -> None:
        """MAVLink traffic in either direction: raw bytes (any number of packets) or a message object.

        Bytes that are not valid MAVLink are counted in `rejected_mavlink_bytes`, never logged.
        """
        if direction not in DIRECTIONS:
            raise ValueError(f"direction must be one of {DIRECTIONS}, not {direction!r}")
        if isinstance(traffic, (bytes, bytearray, memoryview)):
            raw = bytes(traffic)
            try:
                messages = self._parser.parse_buffer(raw) or []
            except self._mavlink.MAVError:
                messages = []
            accepted = 0
            for msg in messages:
                if msg.get_type() == "BAD_DATA":
                    continue
                packet = bytes(msg.get_msgbuf())
                accepted += len(packet)
                self._append(t, packet)
            self.rejected_mavlink_bytes += max(0, len(raw) - accepted)
            return
        packet = traffic.get_msgbuf()
        self._append(t, bytes(packet) if packet else traffic.pack(self._mav))

    def record_restored_mission(self, t: float, items: Sequence[MissionItem], current: int) -> None:
        """The mission restored from storage before the first step: MISSION_COUNT, a MISSION_ITEM_INT
        per item and MISSION_CURRENT with the restored current waypoint, all from the logger."""
        self._append(t, self._mav.mission_count_encode(0, 0, len(items), 0).pack(self._mav))
        for item in items:
            scale = int_scale(item.frame)
            msg = self._mav.mission_item_int_encode(
                0, 0, item.seq, item.frame, item.command, int(item.current), int(item.autocontinue),
                item.param1, item.param2, item.param3, item.param4, int(round(item.x * scale)),
                int(round(item.y * scale)), item.z, 0)
            self._append(t, msg.pack(self._mav))
        self._append(t, self._mav.mission_current_encode(current if current >= 0 else NO_CURRENT_SEQ).pack(self._mav))

    def record_params(self, t: float, params: Mapping[str, float] | Sequence[tuple[str, float]]) -> None:
        """PARAM_VALUE for every parameter the first time, then only for those whose value changed."""
        items = list(params.items()) if isinstance(params, Mapping) else list(params)
        count = len(items)
        for index, (name, value) in enumerate(items):
            value = float(value)
            previous = self._params.get(name)
            if previous is not None and (previous == value or (math.isnan(previous) and math.isnan(value))):
                continue
            self._params[name] = value
            msg = self._mav.param_value_encode(name.encode("ascii"), value, MAV_PARAM_TYPE_REAL32, count, index)
            self._append(t, msg.pack(self._mav))
