"""A run's measurements from the tlog the autopilot wrote (SITL, lockstep or the boat): one tidy time series.

Where the data is in the tlog (`autopilot.shell.datalogger`):
- CONTROLLER_DATA, every control tick: the autopilot's position (lat/lon and local north/east), course
  and speed over ground, heading, water speed, crosstrack, mode and fault bits.
- CAN_FRAME, every frame the autopilot received: the DST800's 128267 depth and 130310 water
  temperature, the WSO100's 130306 apparent wind and 130311 air temperature/humidity/pressure, the
  power node's 127508 actuator battery. They are decoded here with the bus codec the autopilot uses
  (`canbus.frames.BusDecoder`), at the sensors' own rates and resolution. (The DST800 and WSO100
  MAVLink messages carry the same readings for a ground station at 1 Hz.)
Salinity is in no tlog: the SeaSlug's CTD (a Sea-Bird 19plus, thesis §2.2.2) logs to its own memory,
not the bus. The autopilot's estimate of the water's drift (its sigma too) comes from CONTROLLER_DATA;
it is missing (NaN) where the estimate was not valid, and in logs written before it existed.

One row per DST800 reading (1 Hz, the science sensor's clock), or per second of control ticks when the
log has none; each row takes the navigation of its control tick and each sensor's latest reading, left
empty (NaN) when that reading is older than twice the sensor's period. Rows before the first position
fix are left out.
"""
from __future__ import annotations

import math
import struct
from dataclasses import dataclass, field
from pathlib import Path

import can
import numpy as np

import mavlink_dialect
from autopilot.shell.datalogger import CAN_EXTENDED_FLAG, FAULT_BITS, OTHER_FAULT_BIT
from canbus.frames import BusDecoder
from canbus.nodes import NodeId, PrimaryError
from mavlink_dialect.modes import SeaSlugMode

KELVIN = 273.15
MODE_NAMES = {int(mode): mode.name.lower() for mode in SeaSlugMode}   # CONTROLLER_DATA.mode
_MAGIC_V1, _MAGIC_V2 = 0xFE, 0xFD
_SIGNED = 0x01
# Readings older than this at a row are not used (twice the sensor's period).
MAX_AGE_S = {"dst800": 2.0, "wind": 0.2, "air": 1.0}
SENSOR_PGNS = (127508, 128259, 128267, 130306, 130310, 130311)


class RunLogError(ValueError):
    """A tlog that cannot be read as a SeaSlug run: says why in one sentence."""


def fault_names(flags: int) -> list[str]:
    """The fault triggers the CONTROLLER_DATA fault bits stand for."""
    by_bit: dict[int, list[str]] = {}
    for name, bit in FAULT_BITS.items():
        by_bit.setdefault(int(bit), []).append(name)
    by_bit.setdefault(int(PrimaryError.MANUAL_OVERRIDE), []).append("manual override")
    by_bit[OTHER_FAULT_BIT] = ["other fault"]
    names = []
    for bit, labels in sorted(by_bit.items()):
        if flags & bit:
            names.append(" or ".join(sorted(labels)))
    return names


@dataclass
class RunLog:
    """Everything read from one tlog. Times are Unix seconds (the tlog's record stamps)."""

    path: Path
    nav: dict[str, np.ndarray]                 # CONTROLLER_DATA per control tick
    readings: dict[str, dict[str, np.ndarray]]  # sensor -> {"t": ..., field: ...}
    records: int
    table: dict[str, np.ndarray] = field(default_factory=dict)   # the tidy series (see `tidy`)

    @property
    def name(self) -> str:
        return self.path.stem


def _frames(data: bytes, path: Path):
    """(Unix time, MAVLink packet) for every record; RunLogError for a file that is not a tlog."""
    position, size, count = 0, len(data), 0
    while position < size:
        if size - position < 8 + 3:
            raise RunLogError(f"{path} ends inside a record at byte {position} (truncated: {count} whole records before it)")
        (stamp_us,) = struct.unpack_from(">Q", data, position)
        magic, length = data[position + 8], data[position + 9]
        if magic == _MAGIC_V2:
            total = 12 + length + (13 if size - position > 10 and data[position + 10] & _SIGNED else 0)
        elif magic == _MAGIC_V1:
            total = 8 + length
        else:
            raise RunLogError(f"{path} is not a tlog: byte {position + 8} starts no MAVLink packet "
                              f"(a tlog is 8-byte timestamps each followed by one packet)")
        end = position + 8 + total
        if end > size:
            raise RunLogError(f"{path} ends inside a record at byte {position} (truncated: {count} whole records before it)")
        yield stamp_us / 1e6, data[position + 8:end]
        position = end
        count += 1


def read_run(path: str | Path) -> RunLog:
    """Read a tlog the autopilot wrote; RunLogError if it is missing, foreign, truncated or holds no run."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise RunLogError(f"cannot read {path}: {exc.strerror or exc}") from None
    if not data:
        raise RunLogError(f"{path} is empty")
    mavlink = mavlink_dialect.mavlink()
    parser = mavlink.MAVLink(None)
    nav_id, can_id = mavlink.MAVLINK_MSG_ID_CONTROLLER_DATA, mavlink.MAVLINK_MSG_ID_CAN_FRAME
    decoder = BusDecoder(pgns=SENSOR_PGNS)
    nav: dict[str, list] = {k: [] for k in ("t", "lat", "lon", "north", "east", "sog", "cog", "yaw", "water_speed",
                                            "crosstrack", "mode", "fault_flags", "fix",
                                            "current_north", "current_east", "current_sigma")}
    rows: dict[str, dict[str, list]] = {
        "depth": {"t": [], "depth": []}, "water_temperature": {"t": [], "temperature": []},
        "water_speed": {"t": [], "speed": []}, "wind": {"t": [], "speed": [], "angle": []},
        "air": {"t": [], "temperature": [], "humidity": [], "pressure": []}, "battery": {"t": [], "power": []},
    }
    records = 0
    for t, packet in _frames(data, path):
        records += 1
        msgid = packet[7] | packet[8] << 8 | packet[9] << 16 if packet[0] == _MAGIC_V2 else packet[5]
        if msgid not in (nav_id, can_id):
            continue
        try:
            msg = parser.decode(bytearray(packet))
        except Exception:  # noqa: BLE001 - pymavlink raises several kinds for a corrupt packet
            raise RunLogError(f"{path}: record {records} is a corrupt MAVLink packet (bad checksum or length)") from None
        if msgid == nav_id:
            nav["t"].append(t)
            nav["lat"].append(msg.lat / 1e7)
            nav["lon"].append(msg.lon / 1e7)
            for key, attr in (("north", "north"), ("east", "east"), ("sog", "sog"), ("cog", "cog"), ("yaw", "yaw"),
                              ("water_speed", "water_speed"), ("crosstrack", "crosstrack"), ("mode", "mode"),
                              ("fault_flags", "fault_flags")):
                nav[key].append(getattr(msg, attr))
            nav["fix"].append(msg.reset == 0 and (msg.lat != 0 or msg.lon != 0))
            for key in ("current_north", "current_east", "current_sigma"):
                nav[key].append(_current_component(msg, key))
            continue
        frame = can.Message(arbitration_id=msg.id & ~CAN_EXTENDED_FLAG, is_extended_id=bool(msg.id & CAN_EXTENDED_FLAG),
                            data=bytes(msg.data[:msg.len]), dlc=msg.len, timestamp=t)
        if not frame.is_extended_id:
            continue
        decoded = decoder.decode(frame)
        if decoded is None:
            continue
        _keep_reading(rows, t, decoded)
    if not nav["t"]:
        raise RunLogError(f"{path} holds no CONTROLLER_DATA: not a log the SeaSlug autopilot wrote")
    sensors = ("depth", "water_temperature", "wind", "air")
    if not any(rows[key]["t"] for key in sensors):
        raise RunLogError(f"{path} holds no sensor data: no DST800 or WSO100 reading reached the autopilot")
    arrays = {k: np.asarray(v, dtype=bool if k == "fix" else float) for k, v in nav.items()}
    readings = {name: {k: np.asarray(v, dtype=float) for k, v in cols.items()} for name, cols in rows.items()}
    run = RunLog(path, arrays, readings, records)
    run.table = tidy(run)
    if not run.table["time"].size:
        raise RunLogError(f"{path} has sensor data but never a position fix, so nothing can be placed on a map")
    return run


def _keep_reading(rows: dict, t: float, decoded) -> None:
    f, pgn = decoded.fields, decoded.pgn
    if pgn == 128267 and f.get("depth") is not None:
        rows["depth"]["t"].append(t)
        rows["depth"]["depth"].append(f["depth"] + (f.get("offset") or 0.0))
    elif pgn == 130310 and f.get("waterTemperature") is not None:
        rows["water_temperature"]["t"].append(t)
        rows["water_temperature"]["temperature"].append(_celsius(f["waterTemperature"]))
    elif pgn == 128259 and f.get("speedWaterReferenced") is not None:
        rows["water_speed"]["t"].append(t)
        rows["water_speed"]["speed"].append(f["speedWaterReferenced"])
    elif pgn == 130306 and f.get("windSpeed") is not None:
        rows["wind"]["t"].append(t)
        rows["wind"]["speed"].append(f["windSpeed"])
        rows["wind"]["angle"].append(math.nan if f.get("windAngle") is None else f["windAngle"])
    elif pgn == 130311 and decoded.source != int(NodeId.RUDDER):   # the rudder node's box temperature is not weather
        rows["air"]["t"].append(t)
        temperature, humidity, pressure = f.get("temperature"), f.get("humidity"), f.get("atmosphericPressure")
        rows["air"]["temperature"].append(math.nan if temperature is None else _celsius(temperature))
        rows["air"]["humidity"].append(math.nan if humidity is None else humidity)
        rows["air"]["pressure"].append(math.nan if pressure is None else pressure)
    elif pgn == 127508 and f.get("voltage") is not None and f.get("current") is not None:
        rows["battery"]["t"].append(t)
        rows["battery"]["power"].append(f["voltage"] * f["current"])


def _celsius(kelvin: float) -> float:
    """Kelvin at the PGNs' 0.01 K resolution as Celsius, without the subtraction's float residue."""
    return round(kelvin - KELVIN, 2)


def _as_of(times: np.ndarray, values: np.ndarray, at: np.ndarray, max_age: float) -> np.ndarray:
    """values[i] of the latest times[i] <= at (NaN when none, or older than max_age)."""
    if not times.size:
        return np.full(at.shape, np.nan)
    index = np.searchsorted(times, at, side="right") - 1
    safe = np.clip(index, 0, None)
    out = values[safe].astype(float)
    out[(index < 0) | (at - times[safe] > max_age)] = np.nan
    return out


def tidy(run: RunLog) -> dict[str, np.ndarray]:
    """The tidy series: one row per DST800 reading with a position fix (see the module docstring)."""
    nav, readings = run.nav, run.readings
    dst_times = np.union1d(readings["depth"]["t"], readings["water_temperature"]["t"])
    if dst_times.size:
        at = dst_times
    else:
        at = np.arange(nav["t"][0], nav["t"][-1] + 1e-9, 1.0)
    tick = np.searchsorted(nav["t"], at, side="right") - 1
    keep = tick >= 0
    at, tick = at[keep], tick[keep]
    keep = nav["fix"][tick]
    at, tick = at[keep], tick[keep]
    table: dict[str, np.ndarray] = {"time": at}
    for key in ("lat", "lon", "north", "east", "sog", "cog", "yaw", "water_speed", "crosstrack", "mode", "fault_flags",
                "current_north", "current_east", "current_sigma"):
        table[key] = nav[key][tick]
    dst = MAX_AGE_S["dst800"]
    table["depth"] = _as_of(readings["depth"]["t"], readings["depth"]["depth"], at, dst)
    table["water_temperature"] = _as_of(readings["water_temperature"]["t"], readings["water_temperature"]["temperature"],
                                        at, dst)
    wind = readings["wind"]
    speed = _as_of(wind["t"], wind["speed"], at, MAX_AGE_S["wind"])
    angle = _as_of(wind["t"], wind["angle"], at, MAX_AGE_S["wind"])
    table["apparent_wind_speed"], table["apparent_wind_angle"] = speed, angle
    table["wind_speed"], table["wind_from_direction"] = true_wind(speed, angle, table["yaw"], table["sog"], table["cog"])
    air = readings["air"]
    for key in ("temperature", "humidity", "pressure"):
        table[f"air_{key}"] = _as_of(air["t"], air[key], at, MAX_AGE_S["air"])
    return table



def _current_component(msg, key: str) -> float:
    """A drift field of CONTROLLER_DATA: the datalogger writes NaN where the estimate was not valid. A
    log from before the estimate existed carries the MAVLink 2 extension fields as zeros, sigma
    included: no estimate."""
    return getattr(msg, key) if msg.current_sigma != 0.0 else math.nan

def true_wind(apparent_speed, apparent_angle, heading, sog, cog) -> tuple[np.ndarray, np.ndarray]:
    """True wind speed and the direction it blows from (rad from north, 0..2pi) from the WSO100's
    apparent wind (angle from the bow, clockwise) and the boat's heading and ground velocity."""
    from_abs = apparent_angle + heading
    rel_n, rel_e = -apparent_speed * np.cos(from_abs), -apparent_speed * np.sin(from_abs)  # air relative to the boat
    true_n, true_e = rel_n + sog * np.cos(cog), rel_e + sog * np.sin(cog)
    return np.hypot(true_n, true_e), np.mod(np.arctan2(-true_e, -true_n), 2 * np.pi)
