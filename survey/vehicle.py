"""The live boat through MAVSDK (`mavsdk.asyncio`): connect, upload, download, clear, start.

    async with connect("udpin://0.0.0.0:14540") as boat:
        await boat.upload(mission)
        assert await boat.download() == mission
        await boat.start()          # arms the actuators, then MAV_CMD_MISSION_START

Missions go through the mission_raw plugin, so frames and commands reach the boat exactly as the
`Mission` holds them (LOCAL_OFFSET_NED for relative missions). An ArduPilot-style autopilot (the
SeaSlug "rover" profile) keeps home in MAVLink item 0: uploads then lead with a placeholder home
item, which the autopilot drops, and downloads take it as the mission's home (`Mission.home`).
Messages the plugins do not expose (MISSION_START's COMMAND_ACK, NAV_CONTROLLER_OUTPUT, HEARTBEAT
fields) go through MAVSDK's mavlink_direct plugin. Every failure is a `VehicleError` with one sentence.
"""
from __future__ import annotations

import asyncio
import contextlib
import json
import math
from dataclasses import dataclass
from typing import AsyncIterator

from mavsdk.asyncio import Autopilot, ComponentType, Configuration, Mavsdk, MavsdkConnectionError
from mavsdk.asyncio.plugins.mavlink_direct import MavlinkDirectAsync, MavlinkDirectError, MavlinkMessage
from mavsdk.asyncio.plugins.mission_raw import MissionItem, MissionRawAsync, MissionRawError, MissionRawResult
from mavsdk.asyncio.plugins.param import ParamAsync, ParamError, ParamResult
from mavsdk.asyncio.plugins.telemetry import TelemetryAsync
from mavsdk.logging import log_subscribe

import mavlink_dialect
from mavlink_dialect import modes
from mavlink_dialect.enums import MAV_CMD_COMPONENT_ARM_DISARM, MAV_CMD_DO_SET_MODE, MAV_CMD_MISSION_START
from mavlink_dialect.frames import from_int, to_int
from mavlink_dialect.modes import SeaSlugMode
from mavlink_dialect.statustext import StatusTextAssembler
from survey.model import GLOBAL_FRAMES, Mission, MissionError, Waypoint, check_capacity
from survey.status import VehicleStatus

DEFAULT_URL = "udpin://0.0.0.0:14540"
MAV_MODE_FLAG_SAFETY_ARMED = 128
HEARTBEAT_WAIT_S = 3.0
REFUSAL_TEXT_WAIT_S = 1.0     # the boat sends its reason right after the COMMAND_ACK
REFUSAL_PREFIX = "Command refused: "
COMMAND_ATTEMPTS = 3
PARAM_WAIT_S = 10.0
STATUS_LISTEN_S = 2.5          # the slowest stream the status line reads (BATTERY_STATUS) is 0.5 Hz
PARAM_REFUSAL_PREFIXES = ("Parameter refused: ", "Unknown parameter")
DEFAULT_CONNECT_TIMEOUT_S = 15.0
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


PARAM_REASONS = {
    ParamResult.TIMEOUT: "the boat did not answer in time (is the name right?)",
    ParamResult.NO_SYSTEM: "no boat is connected",
    ParamResult.WRONG_TYPE: "the boat holds it with another type",
    ParamResult.PARAM_NAME_TOO_LONG: "parameter names have at most 16 characters",
    ParamResult.DOES_NOT_EXIST: "the boat has no such parameter",
    ParamResult.VALUE_OUT_OF_RANGE: "the value is out of range",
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
        items.append(
            MissionItem(
                seq=seq, frame=wp.frame, command=wp.command, current=int(seq == 0), autocontinue=int(wp.autocontinue),
                param1=wp.param1, param2=wp.param2, param3=wp.param3, param4=wp.param4,
                x=to_int(wp.x, wp.frame), y=to_int(wp.y, wp.frame), z=wp.z, mission_type=0,
            )
        )
    return items


def from_mission_items(items: list[MissionItem], home_first: bool = False) -> Mission:
    """The mission the boat holds; with `home_first` item 0 is the boat's home, kept as `Mission.home`."""
    home = None
    if home_first and items:
        first, items = items[0], items[1:]
        if first.frame in GLOBAL_FRAMES and (first.x, first.y) != (0, 0):  # 0,0: the boat has no home yet
            home = (from_int(first.x, first.frame), from_int(first.y, first.frame))
    waypoints = []
    for item in items:
        try:
            waypoints.append(
                Waypoint(
                    from_int(item.x, item.frame), from_int(item.y, item.frame), item.z, item.frame, item.command,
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


async def _retry_on_timeout(transfer):
    """A whole mission transfer again when MAVSDK's timed out (a lossy radio, a busy machine): an
    upload replaces the mission atomically, so a repeat is safe."""
    for attempt in range(1, COMMAND_ATTEMPTS + 1):
        try:
            return await transfer()
        except MissionRawError as exc:
            if exc.result is not MissionRawResult.TIMEOUT or attempt == COMMAND_ATTEMPTS:
                raise


@dataclass
class Boat:
    """A connected boat. Build it with `connect()`."""

    system: object
    autopilot: Autopilot

    def __post_init__(self) -> None:
        self.mission_raw = MissionRawAsync(self.system)
        self.telemetry = TelemetryAsync(self.system)
        self.direct = MavlinkDirectAsync(self.system)
        self.param = ParamAsync(self.system)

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
            await _retry_on_timeout(lambda: self.mission_raw.upload_mission(to_mission_items(mission, self.home_first)))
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
            items = await _retry_on_timeout(self.mission_raw.download_mission)
        except MissionRawError as exc:
            raise _mission_raw_error("downloading the mission", exc) from None
        return from_mission_items(list(items), self.home_first)

    async def clear(self) -> None:
        try:
            await _retry_on_timeout(self.mission_raw.clear_mission)
        except MissionRawError as exc:
            raise _mission_raw_error("clearing the mission", exc) from None

    async def start(self, arm: bool = True) -> None:
        """Arm the actuators (unless `arm` is False), then MAV_CMD_MISSION_START from the first item:
        the boat switches to Auto and follows the mission. A refused start leaves the boat as it was:
        actuators this call enabled are disabled again."""
        armed_here = arm and not await self.armed()
        try:
            if armed_here:
                await self.command("enable the actuators (arm)", MAV_CMD_COMPONENT_ARM_DISARM, 1.0)
            await self.command("start the mission", MAV_CMD_MISSION_START, 0.0)
        except VehicleError:
            if armed_here:   # also when the arm's ACK was lost but the boat did arm
                with contextlib.suppress(VehicleError):
                    await self.command("disable the actuators again (disarm)", MAV_CMD_COMPONENT_ARM_DISARM, 0.0)
            raise

    async def armed(self) -> bool:
        """The armed flag of the boat's next HEARTBEAT."""
        heartbeat = await self.next_message("HEARTBEAT")
        return bool(heartbeat["base_mode"] & MAV_MODE_FLAG_SAFETY_ARMED)

    async def next_message(self, name: str, timeout_s: float = HEARTBEAT_WAIT_S) -> dict:
        """The fields of the next `name` message from the boat."""
        async def first() -> dict:
            async for message in self.direct.subscribe_message(name):
                return json.loads(message.fields_json)
        try:
            return await asyncio.wait_for(first(), timeout_s)
        except asyncio.TimeoutError:
            raise VehicleError(f"the boat sent no {name} within {timeout_s:g} s") from None

    async def command(self, what: str, command_id: int, *params: float) -> None:
        """COMMAND_LONG to the autopilot; a refusal raises VehicleError with the boat's own reason (the
        STATUSTEXT it sends with the COMMAND_ACK) and the MAV_RESULT."""
        system_id = await self.system.get_system_id()
        values = tuple(params) + (0.0,) * (7 - len(params))
        fields = {"target_system": system_id, "target_component": 1, "command": command_id, "confirmation": 0,
                  **{f"param{i}": value for i, value in enumerate(values, 1)}}
        message = MavlinkMessage(message_name="COMMAND_LONG", system_id=0, component_id=0,
                                 target_system_id=system_id, target_component_id=1, fields_json=json.dumps(fields))
        async with self.status_texts() as texts:
            for attempt in range(1, COMMAND_ATTEMPTS + 1):
                try:
                    ack = await self.direct.send_command(message)
                    break
                except MavlinkDirectError as exc:
                    # MAVSDK gives up after about 1.5 s; a radio (or a busy machine) can lose or delay
                    # the ACK. Every command sent here is safe to repeat (arm, mode, start).
                    if attempt == COMMAND_ATTEMPTS:
                        raise VehicleError(f"could not {what}: the boat did not acknowledge "
                                           f"({exc.result.name}, {COMMAND_ATTEMPTS} tries)") from None
            result = json.loads(ack.fields_json).get("result")
            if result == 0:
                return
            reason = await texts.refusal()
        code = MAV_RESULT_NAMES.get(result, result)
        raise VehicleError(f"the boat refused to {what}: {reason} ({code})" if reason else
                           f"the boat refused to {what} ({code})")

    async def set_mode(self, mode: SeaSlugMode) -> None:
        """MAV_CMD_DO_SET_MODE with the mode's custom_mode (the mode table QGC uses too)."""
        await self.command(f"switch to {modes.info(mode).name}", MAV_CMD_DO_SET_MODE,
                           float(modes.MODE_FLAG_CUSTOM_MODE_ENABLED), float(modes.custom_mode(mode)))

    async def arm(self, enabled: bool = True) -> None:
        await self.command("enable the actuators (arm)" if enabled else "disable the actuators (disarm)",
                           MAV_CMD_COMPONENT_ARM_DISARM, 1.0 if enabled else 0.0)

    async def get_parameter(self, name: str) -> float:
        try:
            return await asyncio.wait_for(self.param.get_param_float(name), PARAM_WAIT_S)
        except ParamError as exc:
            raise VehicleError(f"could not read {name}: {PARAM_REASONS.get(exc.result, exc.result.name)}") from None
        except asyncio.TimeoutError:
            raise VehicleError(f"the boat did not answer the read of {name} within {PARAM_WAIT_S:g} s") from None

    async def set_parameter(self, name: str, value: float) -> float:
        """Set and return the value the boat holds; a refusal raises with the boat's reason."""
        async with self.status_texts() as texts:
            try:
                await asyncio.wait_for(self.param.set_param_float(name, value), PARAM_WAIT_S)
                return await self.get_parameter(name)
            except (ParamError, asyncio.TimeoutError) as exc:
                reason = await texts.refusal(prefixes=PARAM_REFUSAL_PREFIXES)
                if not reason:
                    reason = PARAM_REASONS.get(exc.result, exc.result.name) \
                        if isinstance(exc, ParamError) else "no answer"
                raise VehicleError(f"the boat refused {name} = {value:g}: {reason}") from None

    async def status(self, listen_s: float = STATUS_LISTEN_S) -> VehicleStatus:
        """Listen `listen_s` seconds (every stream has sent by then) and sum up what arrived."""
        await self.direct.load_custom_xml(mavlink_dialect.xml_path().read_text())
        latest: dict[str, dict] = {}
        batteries: dict[int, dict] = {}

        async def keep(name: str) -> None:
            async for message in self.direct.subscribe_message(name):
                fields = json.loads(message.fields_json)
                if name == "BATTERY_STATUS":
                    batteries[fields["id"]] = fields
                latest[name] = fields

        names = ("HEARTBEAT", "SYS_STATUS", "GPS_RAW_INT", "BATTERY_STATUS", "MISSION_CURRENT", "NODE_STATUS")
        tasks = [asyncio.ensure_future(keep(name)) for name in names]
        try:
            await asyncio.sleep(listen_s)
        finally:
            for task in tasks:
                task.cancel()
            await asyncio.gather(*tasks, return_exceptions=True)
        if "HEARTBEAT" not in latest:
            raise VehicleError(f"the boat sent no HEARTBEAT within {listen_s:g} s")
        return VehicleStatus.from_messages(latest, batteries)

    @contextlib.asynccontextmanager
    async def status_texts(self) -> AsyncIterator["StatusTexts"]:
        """Collect the boat's STATUSTEXT while the block runs (subscribed before it starts)."""
        texts = StatusTexts()

        async def collect() -> None:
            async for message in self.direct.subscribe_message("STATUSTEXT"):
                texts.add(json.loads(message.fields_json))

        task = asyncio.ensure_future(collect())
        await asyncio.sleep(0)   # the subscription is made when the task first runs
        try:
            yield texts
        finally:
            task.cancel()
            await asyncio.gather(task, return_exceptions=True)


class StatusTexts:
    """STATUSTEXT received during a command, chunks joined (MAVLink 2 id/chunk_seq)."""

    def __init__(self) -> None:
        self.texts: list[str] = []
        self._assembler = StatusTextAssembler()
        self._arrived = asyncio.Event()

    def add(self, fields: dict) -> None:
        texts = self._assembler.add(str(fields.get("text", "")), int(fields.get("id", 0) or 0))
        if texts:
            self.texts += texts
            self._arrived.set()

    async def refusal(self, timeout_s: float = REFUSAL_TEXT_WAIT_S, prefixes: tuple[str, ...] = (REFUSAL_PREFIX,)) -> str:
        """The boat's reason for a refusal ('' if none came in time)."""
        loop = asyncio.get_running_loop()
        deadline = loop.time() + timeout_s
        while True:
            for text in self.texts:
                for prefix in prefixes:
                    if text.startswith(prefix):
                        return text[len(prefix):] if prefix.endswith(": ") else text
            remaining = deadline - loop.time()
            if remaining <= 0:
                leftovers = self._assembler.flush()
                if not leftovers:
                    return ""
                self.texts += leftovers
                continue
            self._arrived.clear()
            with contextlib.suppress(asyncio.TimeoutError):
                await asyncio.wait_for(self._arrived.wait(), remaining)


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
