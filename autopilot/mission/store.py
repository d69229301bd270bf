"""The mission store: validates a whole mission on entry and swaps it in atomically.

Accepted items: NAV_WAYPOINT (16), NAV_RETURN_TO_LAUNCH (20) and DO_CHANGE_SPEED (178), in the global
frames (degrees), LOCAL_NED (metres from the mission origin, which is home) and LOCAL_OFFSET_NED
(metres from where the boat is when the mission starts). Every refusal names the item and the reason.
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

from autopilot.api import MissionChange, MissionFrame, MissionItem, MissionResult
from autopilot.estimation.gps_filter import jump_distance_m
from mavlink_dialect.enums import MAV_CMD_DO_CHANGE_SPEED as CMD_DO_CHANGE_SPEED
from mavlink_dialect.enums import MAV_CMD_NAV_RETURN_TO_LAUNCH as CMD_NAV_RETURN_TO_LAUNCH
from mavlink_dialect.enums import MAV_CMD_NAV_WAYPOINT as CMD_NAV_WAYPOINT

SUPPORTED_COMMANDS = {CMD_NAV_WAYPOINT: "NAV_WAYPOINT", CMD_NAV_RETURN_TO_LAUNCH: "NAV_RETURN_TO_LAUNCH",
                      CMD_DO_CHANGE_SPEED: "DO_CHANGE_SPEED"}
GLOBAL_FRAMES = frozenset({MissionFrame.GLOBAL, MissionFrame.GLOBAL_RELATIVE_ALT, MissionFrame.GLOBAL_INT,
                           MissionFrame.GLOBAL_RELATIVE_ALT_INT})
LOCAL_FRAMES = frozenset({MissionFrame.LOCAL_NED, MissionFrame.LOCAL_OFFSET_NED})
# The local frame of eq. 4.9 holds its accuracy over missions far smaller than this (thesis §4.2.2).
MAX_MISSION_EXTENT_M = 100_000.0
SPEED_TYPE_WATER = 0.0    # MAV_CMD_DO_CHANGE_SPEED param1: "airspeed" is water speed on a boat
SPEED_TYPE_GROUND = 1.0
NO_CHANGE = -1.0
DEFAULT_CAPACITY = 500

# Returns why the mission may not change now ("" = it may), e.g. because the boat is in Auto.
ChangeGuard = Callable[[], str]


class Mission:
    """`MissionStore` implementation. `min_spacing` gives the current waypoint switch distance."""

    def __init__(self, capacity: int = DEFAULT_CAPACITY, min_spacing: Callable[[], float] = lambda: 10.0,
                 guard: ChangeGuard = lambda: "", max_speed: Callable[[], float] = lambda: 2.0) -> None:
        self.capacity = capacity
        self._items: tuple[MissionItem, ...] = ()
        self._min_spacing = min_spacing
        self._guard = guard
        self._max_speed = max_speed
        self.revision = 0

    def items(self) -> tuple[MissionItem, ...]:
        return self._items

    def replace(self, items: Sequence[MissionItem]) -> MissionChange:
        reason = self._guard()
        if reason:
            return MissionChange(MissionResult.DENIED, reason)
        items = tuple(items)
        refusal = validate_mission(items, self.capacity, self._min_spacing(), self._max_speed())
        if refusal is not None:
            return refusal
        self._items = items
        self.revision += 1
        return MissionChange(MissionResult.ACCEPTED)

    def clear(self) -> MissionChange:
        return self.replace(())


def validate_mission(items: tuple[MissionItem, ...], capacity: int, min_spacing: float,
                     max_speed: float) -> MissionChange | None:
    """None if the mission is acceptable, else the first refusal found."""
    if len(items) > capacity:
        return MissionChange(MissionResult.NO_SPACE, f"{len(items)} items exceed the capacity of {capacity}")
    for index, item in enumerate(items):
        refusal = validate_item(index, item, max_speed)
        if refusal is not None:
            return refusal
    return _check_spacing(items, min_spacing)


def validate_item(index: int, item: MissionItem, max_speed: float) -> MissionChange | None:
    def refuse(result: MissionResult, text: str) -> MissionChange:
        return MissionChange(result, f"item {item.seq}: {text}", item.seq)

    if item.seq != index:
        return MissionChange(MissionResult.INVALID_SEQUENCE, f"item {index} carries seq {item.seq}", item.seq)
    if item.command not in SUPPORTED_COMMANDS:
        return refuse(MissionResult.UNSUPPORTED, f"command {item.command} is not supported "
                      f"(supported: {', '.join(f'{n} {c}' for c, n in SUPPORTED_COMMANDS.items())})")
    if item.command == CMD_DO_CHANGE_SPEED:
        return _check_speed(item, max_speed, refuse)
    if item.command == CMD_NAV_RETURN_TO_LAUNCH:
        return None  # position fields are unused
    if item.frame not in GLOBAL_FRAMES and item.frame not in LOCAL_FRAMES:
        return refuse(MissionResult.UNSUPPORTED_FRAME, f"frame {item.frame} is not supported")
    if not math.isfinite(item.x):
        return refuse(MissionResult.INVALID_PARAM5_X, f"x {item.x} is not a number")
    if not math.isfinite(item.y):
        return refuse(MissionResult.INVALID_PARAM6_Y, f"y {item.y} is not a number")
    if item.frame in GLOBAL_FRAMES:
        if not -90.0 <= item.x <= 90.0:
            return refuse(MissionResult.INVALID_PARAM5_X, f"latitude {item.x} out of range")
        if not -180.0 <= item.y <= 180.0:
            return refuse(MissionResult.INVALID_PARAM6_Y, f"longitude {item.y} out of range")
        if item.x == 0.0 and item.y == 0.0:
            return refuse(MissionResult.INVALID_PARAM5_X, "latitude 0, longitude 0 is not a plausible waypoint")
    else:
        if abs(item.x) > MAX_MISSION_EXTENT_M:
            return refuse(MissionResult.INVALID_PARAM5_X, f"north {item.x} m is beyond {MAX_MISSION_EXTENT_M:g} m")
        if abs(item.y) > MAX_MISSION_EXTENT_M:
            return refuse(MissionResult.INVALID_PARAM6_Y, f"east {item.y} m is beyond {MAX_MISSION_EXTENT_M:g} m")
    return None


def _check_speed(item: MissionItem, max_speed: float, refuse) -> MissionChange | None:
    if item.param1 not in (SPEED_TYPE_WATER, SPEED_TYPE_GROUND):
        return refuse(MissionResult.INVALID_PARAM1, f"speed type {item.param1} is not water (0) or ground (1)")
    if item.param2 != NO_CHANGE and not (math.isfinite(item.param2) and 0.0 < item.param2 <= max_speed):
        return refuse(MissionResult.INVALID_PARAM2,
                      f"speed {item.param2} m/s outside 0..{max_speed:g} (or -1 for no change)")
    if item.param3 != NO_CHANGE and not (math.isfinite(item.param3) and 0.0 <= item.param3 <= 100.0):
        return MissionChange(MissionResult.INVALID, f"item {item.seq}: throttle {item.param3} % outside 0..100", item.seq)
    return None


def _check_spacing(items: tuple[MissionItem, ...], min_spacing: float) -> MissionChange | None:
    """Consecutive waypoints in the same kind of frame must be >= min_spacing apart (a shorter leg would
    be switched past at once), and no global waypoint may be far beyond the first."""
    previous: MissionItem | None = None
    first_global: MissionItem | None = None
    for item in items:
        if item.command != CMD_NAV_WAYPOINT:
            if item.command == CMD_NAV_RETURN_TO_LAUNCH:
                previous = None
            continue
        is_global = item.frame in GLOBAL_FRAMES
        if is_global:
            if first_global is None:
                first_global = item
            elif jump_distance_m(first_global.x, first_global.y, item.x, item.y) > MAX_MISSION_EXTENT_M:
                return MissionChange(MissionResult.INVALID, f"item {item.seq}: more than "
                                     f"{MAX_MISSION_EXTENT_M / 1000:g} km from item {first_global.seq}", item.seq)
        comparable = previous is not None and (
            (is_global and previous.frame in GLOBAL_FRAMES) or previous.frame == item.frame)
        if comparable:
            if is_global:
                gap = jump_distance_m(previous.x, previous.y, item.x, item.y)
            else:
                gap = math.hypot(item.x - previous.x, item.y - previous.y)
            if gap < min_spacing:
                return MissionChange(MissionResult.INVALID, f"item {item.seq}: {gap:.1f} m from item {previous.seq}, "
                                     f"closer than the waypoint switch distance {min_spacing:g} m", item.seq)
        previous = item
    return None
