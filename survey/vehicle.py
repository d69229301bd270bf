"""The live boat through MAVSDK (`mavsdk.asyncio`): connect, upload, download, clear, start.

    async with connect("udpin://0.0.0.0:14540") as boat:
        await boat.upload(mission)
        assert await boat.download() == mission
        await boat.start()          # arms the actuators (MAVSDK action), then MAV_CMD_MISSION_START

Missions go through the mission_raw plugin, so frames and commands reach the boat exactly as the
`Mission` holds them (LOCAL_OFFSET_NED for relative missions). An ArduPilot-style autopilot (the
SeaSlug "rover" profile) keeps home in MAVLink item 0: uploads then lead with a placeholder home
item, which the autopilot drops, and downloads take it as the mission's home (`Mission.home`).
Messages the plugins do not expose (MISSION_START's COMMAND_ACK, NAV_CONTROLLER_OUTPUT, HEARTBEAT
fields) go through MAVSDK's mavlink_direct plugin. Every failure is a `VehicleError` with one sentence.
"""
from __future__ import annotations

import contextlib
import json
import math
from dataclasses import dataclass
from typing import AsyncIterator

from mavsdk.asyncio import Autopilot, ComponentType, Configuration, Mavsdk, MavsdkConnectionError
from mavsdk.asyncio.plugins.action import ActionAsync, ActionError
from mavsdk.asyncio.plugins.mavlink_direct import MavlinkDirectAsync, MavlinkDirectError, MavlinkMessage
from mavsdk.asyncio.plugins.mission_raw import MissionItem, MissionRawAsync, MissionRawError, MissionRawResult
from mavsdk.asyncio.plugins.telemetry import TelemetryAsync
from mavsdk.logging import log_subscribe

from survey.model import GLOBAL_FRAMES, Mission, MissionError, Waypoint, check_capacity, item_int_scale

DEFAULT_URL = "udpin://0.0.0.0:14540"
DEFAULT_CONNECT_TIMEOUT_S = 15.0
MAV_CMD_MISSION_START = 300
MAV_RESULT_NAMES = {0: "ACCEPTED", 1: "TEMPORARILY_REJECTED", 2: "DENIED", 3: "UNSUPPORTED", 4: "FAILED", 5: "IN_PROGRESS", 6: "CANCELLED"}
MISSION_RAW_REASONS = {
    MissionRawResult.TIMEOUT: "the boat did not answer the mission transfer in time",
    MissionRawResult.TOO_MANY_MISSION_ITEMS: "the boat has no room for that many mission items",
    MissionRawResult.NO_SYSTEM: "no boat is connected",
    MissionRawResult.BUSY: "another mission transfer with the boat is in progress",
    MissionRawResult.DENIED: "the boat denied it (no mission changes in Auto mode or while another ground station transfers one)",
    MissionRawResult.UNSUPPORTED: "the boat does not support an item in this mission",
    MissionRawResult.INVALID_ARGUMENT: "the boat refused an item of this mission as invalid",
    MissionRawResult.INT_MESSAGES_NOT_SUPPORTED: "the boat does not speak the MISSION_ITEM_INT protocol",
    MissionRawResult.TRANSFER_CANCELLED: "the mission transfer was cancelled",
    MissionRawResult.NO_MISSION_AVAILABLE: "the boat has no mission",
}


class VehicleError(RuntimeError):
    """A failed exchange with the boat; the message is one sentence."""


def _silence_mavsdk_log(_level, _message, _file, _line) -> bool:
    # MAVSDK prints coloured log lines to stdout; the CLI reports failures itself.
    return True


def to_mission_items(mission: Mission, home_first: bool = False) -> list[MissionItem]:
    """MISSION_ITEM_INT items for mission_raw; with `home_first` a placeholder home leads at seq 0."""
    waypoints = list(mission.items)
    if home_first:
        waypoints.insert(0, Waypoint(0.0, 0.0, frame=0))
    items = []
    for seq, wp in enumerate(waypoints):
        scale = item_int_scale(wp.frame)
        items.append(
            MissionItem(
                seq=seq, frame=wp.frame, command=wp.command, current=int(seq == 0), autocontinue=int(wp.autocontinue),
                param1=wp.param1, param2=wp.param2, param3=wp.param3, param4=wp.param4,
                x=round(wp.x * scale), y=round(wp.y * scale), z=wp.z, mission_type=0,
            )
        )
    return items


def from_mission_items(items: list[MissionItem], home_first: bool = False) -> Mission:
    """The mission the boat holds; with `home_first` item 0 is the boat's home, kept as `Mission.home`."""
    home = None
    if home_first and items:
        first, items = items[0], items[1:]
        if first.frame in GLOBAL_FRAMES and (first.x, first.y) != (0, 0):  # 0,0: the boat has no home yet
            scale = item_int_scale(first.frame)
            home = (first.x / scale, first.y / scale)
    waypoints = []
    for item in items:
        scale = item_int_scale(item.frame)
        try:
            waypoints.append(
                Waypoint(
                    item.x / scale, item.y / scale, item.z, item.frame, item.command,
                    item.param1, item.param2, item.param3, item.param4, bool(item.autocontinue),
                )
            )
        except MissionError as exc:
            raise VehicleError(f"the boat sent mission item {item.seq} that cannot be used: {exc}") from None
    try:
        return Mission(waypoints, home=home)
    except MissionError as exc:
        raise VehicleError(f"the boat sent a home item that cannot be used: {exc}") from None


def _mission_raw_error(action: str, exc: MissionRawError) -> VehicleError:
    reason = MISSION_RAW_REASONS.get(exc.result, f"MAVSDK reported {exc.result.name}")
    return VehicleError(f"{action} failed: {reason}")


@dataclass
class Boat:
    """A connected boat. Build it with `connect()`."""

    system: object
    autopilot: Autopilot

    def __post_init__(self) -> None:
        self.mission_raw = MissionRawAsync(self.system)
        self.telemetry = TelemetryAsync(self.system)
        self.direct = MavlinkDirectAsync(self.system)
        self.action = ActionAsync(self.system)

    @property
    def home_first(self) -> bool:
        """ArduPilot-style autopilots keep home in MAVLink mission item 0."""
        return self.autopilot == Autopilot.ARDUPILOT

    @property
    def seq_offset(self) -> int:
        """MAVLink sequence number of the mission's first item."""
        return 1 if self.home_first else 0

    async def upload(self, mission: Mission, capacity: int | None = None, verify: bool = False) -> None:
        """Send the whole mission; the boat swaps it in only when every item has arrived. With
        `verify` it is downloaded again and compared item by item."""
        try:
            check_capacity(mission, capacity if capacity is not None else max(len(mission), 1))
        except MissionError as exc:
            raise VehicleError(f"upload refused before sending: {exc}") from None
        try:
            await self.mission_raw.upload_mission(to_mission_items(mission, self.home_first))
        except MissionRawError as exc:
            raise _mission_raw_error(f"uploading {len(mission)} items", exc) from None
        if verify:
            stored = await self.download()
            if stored != mission:
                differ = next((i for i, (a, b) in enumerate(zip(stored.items, mission.items), 1) if a != b), None)
                where = f"item {differ} differs" if differ else f"it holds {len(stored)} items instead of {len(mission)}"
                raise VehicleError(f"the boat stored a different mission than was sent: {where}")

    async def download(self) -> Mission:
        try:
            items = await self.mission_raw.download_mission()
        except MissionRawError as exc:
            raise _mission_raw_error("downloading the mission", exc) from None
        return from_mission_items(list(items), self.home_first)

    async def clear(self) -> None:
        try:
            await self.mission_raw.clear_mission()
        except MissionRawError as exc:
            raise _mission_raw_error("clearing the mission", exc) from None

    async def start(self, arm: bool = True) -> None:
        """Arm the actuators (unless `arm` is False), then MAV_CMD_MISSION_START from the first item:
        the boat switches to Auto and follows the mission."""
        if arm:
            try:
                await self.action.arm()
            except ActionError as exc:
                raise VehicleError(f"the boat refused to enable its actuators (arm): {exc.result.name}") from None
        system_id = await self.system.get_system_id()
        fields = {
            "target_system": system_id, "target_component": 1, "command": MAV_CMD_MISSION_START, "confirmation": 0,
            "param1": 0.0, "param2": 0.0, "param3": 0.0, "param4": 0.0, "param5": 0.0, "param6": 0.0, "param7": 0.0,
        }
        command = MavlinkMessage(message_name="COMMAND_LONG", system_id=0, component_id=0, target_system_id=system_id,
                                 target_component_id=1, fields_json=json.dumps(fields))
        try:
            ack = await self.direct.send_command(command)
        except MavlinkDirectError as exc:
            raise VehicleError(f"starting the mission failed: the boat did not acknowledge MISSION_START ({exc.result.name})") from None
        result = json.loads(ack.fields_json).get("result")
        if result != 0:
            raise VehicleError(f"the boat refused to start the mission: MISSION_START {MAV_RESULT_NAMES.get(result, result)}")


@contextlib.asynccontextmanager
async def connect(url: str = DEFAULT_URL, timeout_s: float = DEFAULT_CONNECT_TIMEOUT_S) -> AsyncIterator[Boat]:
    """Connect to the first autopilot on a MAVSDK connection URL (udpin://, udpout://, serial://)."""
    if not (math.isfinite(timeout_s) and timeout_s > 0):
        raise VehicleError(f"the connection timeout must be a positive number of seconds, got {timeout_s!r}")
    log_subscribe(_silence_mavsdk_log)
    config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
    async with Mavsdk(config) as mavsdk:
        try:
            await mavsdk.add_any_connection(url)
        except MavsdkConnectionError as exc:
            raise VehicleError(f"cannot open the connection {url!r}: {exc}") from None
        system = await mavsdk.first_autopilot(timeout_s=timeout_s)
        if system is None:
            raise VehicleError(f"no boat answered on {url} within {timeout_s:g} s")
        yield Boat(system, await system.autopilot_type())
