"""The mission data model every file format, pattern and upload uses.

A `Waypoint` is one MAVLink mission item (MISSION_ITEM_INT fields): frame, command, param1-4, x, y,
z, autocontinue. Positions are held at exactly the resolution MISSION_ITEM_INT carries (1e-7 degree
for global frames, 0.1 mm for local frames, float32 for params and z), so a mission survives a
file, an upload and a download unchanged.

Relative missions (thesis §2.6) use MAV_FRAME_LOCAL_OFFSET_NED: x, y are metres north/east of
wherever the boat is when the mission starts.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Iterable, Sequence

import numpy as np

from survey import geodesy

from mavlink_dialect.enums import MAV_CMD_NAV_WAYPOINT
from mavlink_dialect.frames import (  # noqa: F401  (re-exported: survey.formats reads them from here)
    FRAME_GLOBAL, FRAME_GLOBAL_INT, FRAME_GLOBAL_RELATIVE_ALT, FRAME_GLOBAL_RELATIVE_ALT_INT, FRAME_LOCAL_NED,
    FRAME_LOCAL_OFFSET_NED, FRAME_MISSION, GLOBAL_FRAMES, LOCAL_FRAMES, from_int, int_scale as item_int_scale, to_int,
)

# MAV_CMD numbers of the navigation commands that carry a position in x, y
POSITION_COMMANDS = frozenset({16, 17, 18, 19, 21, 82})  # WAYPOINT, LOITER_UNLIM/TURNS/TIME, LAND, SPLINE_WAYPOINT


class MissionError(ValueError):
    """A mission that cannot be used; the message is one sentence saying which item and why."""


def _float32(value: float) -> float:
    return float(np.float32(value))


def _same(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


@dataclass(frozen=True, eq=False)
class Waypoint:
    """One mission item. For global frames x/y are latitude/longitude in degrees, for local frames
    metres north/east. Build positions with `Waypoint.at(lat, lon)` or `Waypoint.offset(north, east)`."""

    x: float
    y: float
    z: float = 0.0
    frame: int = FRAME_GLOBAL_RELATIVE_ALT
    command: int = MAV_CMD_NAV_WAYPOINT
    param1: float = 0.0  # hold time, s
    param2: float = 0.0  # acceptance radius, m (0: the boat's switch radius)
    param3: float = 0.0  # pass radius, m
    param4: float = math.nan  # yaw, deg (NaN: unchanged)
    autocontinue: bool = True

    def __post_init__(self) -> None:
        if not 0 <= int(self.frame) <= 21 or self.frame != int(self.frame):
            raise MissionError(f"frame {self.frame!r} is not a MAV_FRAME number")
        if not 0 <= int(self.command) <= 65535 or self.command != int(self.command):
            raise MissionError(f"command {self.command!r} is not a MAV_CMD number")
        object.__setattr__(self, "frame", int(self.frame))
        object.__setattr__(self, "command", int(self.command))
        object.__setattr__(self, "autocontinue", bool(self.autocontinue))
        for name in ("z", "param1", "param2", "param3", "param4"):
            value = float(getattr(self, name))
            if math.isinf(value):
                raise MissionError(f"{name} must be finite or NaN, got {value!r}")
            object.__setattr__(self, name, _float32(value))
        x, y = float(self.x), float(self.y)
        if self.has_position:
            if not (math.isfinite(x) and math.isfinite(y)):
                raise MissionError(f"position ({x!r}, {y!r}) must be finite numbers")
            if self.frame in GLOBAL_FRAMES:
                if abs(x) > 90.0:
                    raise MissionError(f"latitude {x!r} is not within -90..90 degrees")
                if abs(y) > 180.0:
                    raise MissionError(f"longitude {y!r} is not within -180..180 degrees")
        else:
            # MISSION_ITEM_INT carries x, y as integers: an unset (NaN) param5/6 of a command without a position is 0.
            x, y = (0.0 if math.isnan(v) else v for v in (x, y))
            if not (math.isfinite(x) and math.isfinite(y)):
                raise MissionError(f"x, y ({x!r}, {y!r}) must be finite numbers")
        try:
            x, y = from_int(to_int(x, self.frame), self.frame), from_int(to_int(y, self.frame), self.frame)
        except ValueError:
            limit = 2**31 / item_int_scale(self.frame)
            raise MissionError(f"x, y ({x!r}, {y!r}) exceed MAVLink's +-{limit:.0f} in frame {self.frame}") from None
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "y", y)

    @classmethod
    def at(cls, lat: float, lon: float, **fields) -> "Waypoint":
        return cls(lat, lon, **fields)

    @classmethod
    def offset(cls, north_m: float, east_m: float, **fields) -> "Waypoint":
        return cls(north_m, east_m, frame=FRAME_LOCAL_OFFSET_NED, **fields)

    @property
    def has_position(self) -> bool:
        return self.command in POSITION_COMMANDS and (self.frame in GLOBAL_FRAMES or self.frame in LOCAL_FRAMES)

    @property
    def is_relative(self) -> bool:
        return self.frame == FRAME_LOCAL_OFFSET_NED

    def _key(self) -> tuple:
        return (self.x, self.y, self.z, self.frame, self.command, self.param1, self.param2, self.param3, self.param4, self.autocontinue)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Waypoint):
            return NotImplemented
        return all(_same(a, b) if isinstance(a, float) else a == b for a, b in zip(self._key(), other._key()))

    def __hash__(self) -> int:
        return hash(tuple(None if isinstance(v, float) and math.isnan(v) else v for v in self._key()))


@dataclass(frozen=True)
class Mission:
    """An ordered list of mission items. `name` and `home` are labels, not part of equality: `home`
    (lat, lon) is where the boat starts from when known (a file's home row, the boat's home on
    download, the anchor of an anchored relative mission); ArduPilot keeps it as MAVLink item 0."""

    items: tuple[Waypoint, ...]
    name: str = ""
    home: tuple[float, float] | None = None

    def __init__(self, items: Iterable[Waypoint], name: str = "", home: tuple[float, float] | None = None) -> None:
        if home is not None:
            lat, lon = (float(v) for v in home)
            if not (math.isfinite(lat) and math.isfinite(lon) and abs(lat) <= 90.0 and abs(lon) <= 180.0):
                raise MissionError(f"home ({lat!r}, {lon!r}) is not a position (latitude within 90, longitude within 180)")
            home = (lat, lon)
        object.__setattr__(self, "items", tuple(items))
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "home", home)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Mission) and self.items == other.items

    def __hash__(self) -> int:
        return hash(self.items)

    def __len__(self) -> int:
        return len(self.items)

    @property
    def positions(self) -> tuple[Waypoint, ...]:
        """The items that carry a position, in order (the path the boat follows)."""
        return tuple(item for item in self.items if item.has_position)

    @property
    def position_numbers(self) -> tuple[int, ...]:
        """The waypoint number of each positioned item as QGroundControl shows it: the item's place in
        the mission counted from 1 (home, ArduPilot's item 0, is 0)."""
        return tuple(k + 1 for k, item in enumerate(self.items) if item.has_position)

    @property
    def is_relative(self) -> bool:
        """True when every positioned item is an offset from the boat's position at mission start."""
        positions = self.positions
        return bool(positions) and all(item.is_relative for item in positions)

    def check_single_frame(self) -> None:
        """Geometry needs one kind of frame: all global or all relative."""
        kinds = {"relative" if p.is_relative else "local" if p.frame in LOCAL_FRAMES else "global" for p in self.positions}
        if len(kinds) > 1:
            raise MissionError(f"the mission mixes {' and '.join(sorted(kinds))} waypoints; use one frame throughout")
        if kinds == {"local"}:
            raise MissionError("LOCAL_NED waypoints depend on the boat's stored origin; anchor them as global or relative waypoints")

    def anchored(self, lat: float, lon: float) -> "Mission":
        """A relative mission placed with its origin at (lat, lon): offsets become global waypoints."""
        items = []
        for item in self.items:
            if item.is_relative and item.has_position:
                wlat, wlon = geodesy.offset_position(lat, lon, item.x, item.y)
                item = replace(item, x=wlat, y=wlon, frame=FRAME_GLOBAL_RELATIVE_ALT)
            items.append(item)
        return Mission(items, self.name, (lat, lon))

    def relative_to(self, lat: float, lon: float) -> "Mission":
        """A global mission expressed as offsets from (lat, lon): runnable from wherever the boat starts."""
        items = []
        for item in self.items:
            if item.has_position and item.frame in GLOBAL_FRAMES:
                north, east = geodesy.local_ne(lat, lon, item.x, item.y)
                item = replace(item, x=north, y=east, frame=FRAME_LOCAL_OFFSET_NED)
            items.append(item)
        return Mission(items, self.name, self.home)


def mission_from_offsets(offsets_ne: Sequence[tuple[float, float]], name: str = "") -> Mission:
    """A relative mission of plain waypoints at the given (north, east) offsets in metres."""
    return Mission((Waypoint.offset(n, e) for n, e in offsets_ne), name)


def mission_from_positions(positions: Sequence[tuple[float, float]], name: str = "") -> Mission:
    """A global mission of plain waypoints at the given (lat, lon) positions in degrees."""
    return Mission((Waypoint.at(lat, lon) for lat, lon in positions), name)


def check_capacity(mission: Mission, capacity: int) -> None:
    """Refuse, before anything is sent, a mission the boat has no room for."""
    if len(mission) == 0:
        raise MissionError("the mission has no items; use `clear` to empty the boat's mission")
    if len(mission) > capacity:
        raise MissionError(f"the mission has {len(mission)} items but the boat holds at most {capacity}")
