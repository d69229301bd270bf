"""Following a running mission: a plain state machine fed with the boat's messages and explicit
time, plus the thin asyncio shell that feeds it from MAVSDK.

`MissionWatch` turns MISSION_CURRENT, MISSION_ITEM_REACHED, NAV_CONTROLLER_OUTPUT, HEARTBEAT,
BATTERY_STATUS and ground speed into a `WatchStatus`: current waypoint of n, crosstrack, distance
done and to go along the mission path, ETA, battery, and an outcome. The mission is complete when its last item is reached. It
fails on Fault (HEARTBEAT system_status CRITICAL or EMERGENCY: the SeaSlug reports Fault that way,
its custom_mode reads Hold), when the boat leaves Auto for longer than `left_auto_grace_s` before
the last item, or when no HEARTBEAT arrives for `link_timeout_s`.
"""
from __future__ import annotations

import asyncio
import enum
import json
import math
from dataclasses import dataclass, field
from typing import Callable

from mavlink_dialect.modes import ROVER_AUTO
from survey.model import Mission
from survey.preview import path_legs

MAV_STATE_CRITICAL, MAV_STATE_EMERGENCY = 5, 6
MAV_MODE_FLAG_CUSTOM_MODE_ENABLED = 1
MISSION_STATE_COMPLETE = 5
MIN_MEASURED_SPEED_MPS = 0.3  # below this the planned speed gives a steadier ETA


class Outcome(enum.Enum):
    RUNNING = "running"
    COMPLETE = "complete"
    FAULT = "fault"
    LEFT_AUTO = "left_auto"
    LINK_LOST = "link_lost"


@dataclass(frozen=True)
class WatchStatus:
    current: int  # 1-based number of the item being sailed to (0 before start), as QGC numbers it
    total: int
    crosstrack_m: float
    distance_to_go_m: float
    path_m: float  # length of the mission path from its first waypoint to its last
    eta_s: float
    battery_percent: dict[int, float]  # per BATTERY_STATUS id, where the boat knows the charge
    battery_voltage_v: dict[int, float]
    in_auto: bool
    outcome: Outcome
    reason: str = ""

    @property
    def done_m(self) -> float:
        """Metres of the mission path behind the boat (0 on the way to the first waypoint)."""
        if math.isnan(self.distance_to_go_m):
            return 0.0
        return min(max(self.path_m - self.distance_to_go_m, 0.0), self.path_m)

    def line(self) -> str:
        banks = sorted(set(self.battery_percent) | set(self.battery_voltage_v))
        battery = " ".join(
            f"bank{k} {self.battery_percent[k]:.0f}%" if k in self.battery_percent else f"bank{k} {self.battery_voltage_v[k]:.2f} V"
            for k in banks
        ) or "battery ?"
        xtrack = "?" if math.isnan(self.crosstrack_m) else f"{self.crosstrack_m:+.1f} m"
        to_go = "?" if math.isnan(self.distance_to_go_m) else f"{self.distance_to_go_m:.0f} m"
        eta = "?" if math.isnan(self.eta_s) else f"{self.eta_s / 60.0:.1f} min"
        return f"wp {self.current}/{self.total} xtrack {xtrack} to go {to_go} ETA {eta} {battery}"


@dataclass
class MissionWatch:
    mission: Mission
    water_speed_mps: float
    seq_offset: int = 0  # MAVLink seq of the mission's first item (1 when home is item 0)
    link_timeout_s: float = 5.0
    left_auto_grace_s: float = 2.0
    _last_heartbeat: float | None = field(default=None, init=False)
    _current_seq: int | None = field(default=None, init=False)
    _reached_seq: int = field(default=-1, init=False)
    _crosstrack: float = field(default=math.nan, init=False)
    _wp_dist: float = field(default=math.nan, init=False)
    _groundspeed: float = field(default=math.nan, init=False)
    _batteries: dict[int, float] = field(default_factory=dict, init=False)
    _voltages: dict[int, float] = field(default_factory=dict, init=False)
    _in_auto: bool = field(default=False, init=False)
    _seen_auto: bool = field(default=False, init=False)
    _left_auto_at: float | None = field(default=None, init=False)
    _fault: bool = field(default=False, init=False)
    _complete: bool = field(default=False, init=False)
    _last_text: str = field(default="", init=False)

    def __post_init__(self) -> None:
        # remaining path after each item: the sum of the legs that start at or after it
        positions = self.mission.positions
        legs = path_legs(self.mission) if positions else []
        lengths = [0.0] * len(positions)
        for leg in legs:
            if leg.start_index >= 0:
                lengths[leg.start_index] = leg.length_m
        self._after_position = [sum(lengths[i:]) for i in range(len(positions))]
        self._position_of_item = []
        position_index = -1
        for item in self.mission.items:
            position_index += item.has_position
            self._position_of_item.append(position_index)

    @property
    def total(self) -> int:
        return len(self.mission.items)

    # --- inputs ---
    def begin(self, t: float) -> None:
        """Watching starts: silence from now on counts towards link loss."""
        if self._last_heartbeat is None:
            self._last_heartbeat = t

    def heartbeat(self, t: float, base_mode: int, custom_mode: int, system_status: int) -> None:
        self._last_heartbeat = t
        self._fault = self._fault or system_status in (MAV_STATE_CRITICAL, MAV_STATE_EMERGENCY)
        in_auto = bool(base_mode & MAV_MODE_FLAG_CUSTOM_MODE_ENABLED) and custom_mode == ROVER_AUTO
        if in_auto:
            self._seen_auto, self._left_auto_at = True, None
        elif self._in_auto:
            self._left_auto_at = t
        self._in_auto = in_auto

    def mission_current(self, t: float, seq: int, mission_state: int = 0) -> None:
        self._current_seq = seq - self.seq_offset
        if mission_state == MISSION_STATE_COMPLETE:   # also when it finished before watching began
            self._complete = True

    def item_reached(self, t: float, seq: int) -> None:
        index = seq - self.seq_offset
        self._reached_seq = max(self._reached_seq, index)
        if index == self.total - 1:
            self._complete = True

    def nav_output(self, t: float, crosstrack_m: float, wp_dist_m: float) -> None:
        self._crosstrack, self._wp_dist = float(crosstrack_m), float(wp_dist_m)

    def battery(self, t: float, bank_id: int, remaining_percent: float, voltage_v: float = math.nan) -> None:
        """Out-of-range values (unknown charge is -1 or NaN) are left out rather than shown."""
        if math.isfinite(remaining_percent) and 0.0 <= remaining_percent <= 100.0:
            self._batteries[bank_id] = remaining_percent
        if math.isfinite(voltage_v) and voltage_v > 0.0:
            self._voltages[bank_id] = voltage_v

    def groundspeed(self, t: float, speed_mps: float) -> None:
        self._groundspeed = speed_mps

    def status_text(self, t: float, text: str) -> None:
        self._last_text = text

    # --- output ---
    def _outcome(self, t: float) -> tuple[Outcome, str]:
        if self._complete:
            return Outcome.COMPLETE, f"the boat reached the last of {self.total} items"
        said = f" (last message: {self._last_text})" if self._last_text else ""
        if self._fault:
            return Outcome.FAULT, f"the boat entered Fault mode{said}"
        if self._last_heartbeat is not None and t - self._last_heartbeat > self.link_timeout_s:
            return Outcome.LINK_LOST, f"no heartbeat from the boat for {t - self._last_heartbeat:.0f} s: link lost"
        if self._left_auto_at is not None and t - self._left_auto_at > self.left_auto_grace_s:
            return Outcome.LEFT_AUTO, f"the boat left Auto mode before finishing item {self.current_number(t)} of {self.total}{said}"
        return Outcome.RUNNING, ""

    def current_number(self, t: float) -> int:
        if self._complete:
            return self.total
        if self._current_seq is None:
            return 0
        return min(max(self._current_seq, self._reached_seq + 1), self.total - 1) + 1

    def status(self, t: float) -> WatchStatus:
        outcome, reason = self._outcome(t)
        number = self.current_number(t)
        to_go = math.nan
        if outcome is Outcome.COMPLETE:
            to_go = 0.0
        elif number > 0 and self._position_of_item and math.isfinite(self._wp_dist):
            position = self._position_of_item[number - 1]
            to_go = self._wp_dist + (self._after_position[position] if 0 <= position < len(self._after_position) else 0.0)
        speed = self._groundspeed if self._groundspeed >= MIN_MEASURED_SPEED_MPS else self.water_speed_mps
        return WatchStatus(
            current=number, total=self.total, crosstrack_m=self._crosstrack, distance_to_go_m=to_go,
            path_m=self._after_position[0] if self._after_position else 0.0,
            eta_s=to_go / speed if math.isfinite(to_go) else math.nan, battery_percent=dict(self._batteries),
            battery_voltage_v=dict(self._voltages),
            in_auto=self._in_auto, outcome=outcome, reason=reason,
        )


async def follow(boat, watch: MissionWatch, on_status: Callable[[WatchStatus], None], period_s: float = 0.5) -> WatchStatus:
    """Feed `watch` from the boat's messages until the mission ends; `on_status` gets each update."""
    loop = asyncio.get_running_loop()

    def now() -> float:
        return loop.time()

    async def pump(name: str, handle: Callable[[dict], None]) -> None:
        async for message in boat.direct.subscribe_message(name):
            handle(json.loads(message.fields_json))

    async def batteries() -> None:
        async for battery in boat.telemetry.subscribe_battery():
            watch.battery(now(), battery.id, battery.remaining_percent, battery.voltage_v)

    async def speeds() -> None:
        async for velocity in boat.telemetry.subscribe_velocity_ned():
            watch.groundspeed(now(), math.hypot(velocity.north_m_s, velocity.east_m_s))

    feeds = [
        pump("HEARTBEAT", lambda f: watch.heartbeat(now(), f["base_mode"], f["custom_mode"], f["system_status"])),
        pump("MISSION_CURRENT", lambda f: watch.mission_current(now(), f["seq"], f.get("mission_state", 0))),
        pump("MISSION_ITEM_REACHED", lambda f: watch.item_reached(now(), f["seq"])),
        pump("NAV_CONTROLLER_OUTPUT", lambda f: watch.nav_output(now(), f["xtrack_error"], f["wp_dist"])),
        pump("STATUSTEXT", lambda f: watch.status_text(now(), str(f.get("text", "")))),
        batteries(),
        speeds(),
    ]
    tasks = [asyncio.ensure_future(feed) for feed in feeds]
    watch.begin(now())
    try:
        while True:
            status = watch.status(now())
            on_status(status)
            if status.outcome is not Outcome.RUNNING:
                return status
            await asyncio.sleep(period_s)
    finally:
        for task in tasks:
            task.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)


async def watch_mission(
    boat, water_speed_mps: float, on_status: Callable[[WatchStatus], None], link_timeout_s: float = 5.0, period_s: float = 0.5
) -> WatchStatus:
    """Download the boat's mission and follow it until it completes, faults or the link drops."""
    from survey.vehicle import VehicleError

    mission = await boat.download()
    if not mission.items:
        raise VehicleError("the boat has no mission to watch")
    watch = MissionWatch(mission, water_speed_mps, boat.seq_offset, link_timeout_s)
    return await follow(boat, watch, on_status, period_s)
