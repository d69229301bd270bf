"""Hypothesis strategies for everything the autopilot reads from the outside world, and the oracles
the fuzz tests check: MAVLink messages of every type the services handle (field values biased towards
the ones that reach deep code: our system id, known commands, NaN/inf), CAN frames (known and random
ids, wrong DLC, remote/error frames, truncated fast packets) and the boat state a refusal must leave
unchanged. Shared by `tests/reliability/` (bounded) and `reliability/long_fuzz.py` (many examples).
"""
from __future__ import annotations

import asyncio
import copy
import functools
import math
import struct
from dataclasses import dataclass
from typing import Any

import can
from hypothesis import strategies as st

import mavlink_dialect
from autopilot.api import MissionResult, Mode
from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from gcs_bridge.endpoints import Endpoint
from gcs_bridge.link import MavlinkLink
from canbus.custom import database
from canbus.n2k import SUPPORTED_PGNS, can_id

MAV = mavlink_dialect.mavlink()
SYSTEM_ID = 1
COMPONENT_ID = 1

# Every message type `MavlinkServices.handle` dispatches (autopilot/mavlink/services.py).
HANDLED_MESSAGES = (
    "HEARTBEAT", "COMMAND_LONG", "COMMAND_INT", "SET_MODE", "MISSION_COUNT", "MISSION_ITEM_INT", "MISSION_ITEM",
    "MISSION_REQUEST_LIST", "MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK", "MISSION_CLEAR_ALL",
    "MISSION_SET_CURRENT", "PARAM_REQUEST_LIST", "PARAM_REQUEST_READ", "PARAM_SET", "REQUEST_DATA_STREAM",
    "MANUAL_CONTROL",
)
KNOWN_COMMANDS = tuple(getattr(MAV, name) for name in (
    "MAV_CMD_DO_SET_MODE", "MAV_CMD_DO_SET_STANDARD_MODE", "MAV_CMD_COMPONENT_ARM_DISARM",
    "MAV_CMD_NAV_RETURN_TO_LAUNCH", "MAV_CMD_MISSION_START", "MAV_CMD_DO_SET_MISSION_CURRENT",
    "MAV_CMD_DO_CHANGE_SPEED", "MAV_CMD_DO_SET_HOME", "MAV_CMD_DO_REPOSITION", "MAV_CMD_PREFLIGHT_CALIBRATION",
    "MAV_CMD_PREFLIGHT_STORAGE", "MAV_CMD_REQUEST_MESSAGE", "MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES",
    "MAV_CMD_GET_HOME_POSITION", "MAV_CMD_SET_MESSAGE_INTERVAL", "MAV_CMD_GET_MESSAGE_INTERVAL",
    "MAV_CMD_NAV_WAYPOINT", "MAV_CMD_DO_FLIGHTTERMINATION",
))
ACCEPTED_RESULTS = (MAV.MAV_RESULT_ACCEPTED, MAV.MAV_RESULT_IN_PROGRESS)

_INT_RANGES = {
    "uint8_t": (0, 2**8 - 1), "int8_t": (-2**7, 2**7 - 1), "uint16_t": (0, 2**16 - 1),
    "int16_t": (-2**15, 2**15 - 1), "uint32_t": (0, 2**32 - 1), "int32_t": (-2**31, 2**31 - 1),
    "uint64_t": (0, 2**64 - 1), "int64_t": (-2**63, 2**63 - 1),
}
_SPECIAL_FLOATS = (math.nan, math.inf, -math.inf, 0.0, -0.0, 1.0, -1.0, 1e38, -1e38, 3.4e38)


def _float_values(width: int) -> st.SearchStrategy[float]:
    return st.one_of(st.sampled_from(_SPECIAL_FLOATS), st.floats(width=width),
                     st.floats(-200.0, 200.0, width=width))


def _int_values(kind: str, name: str) -> st.SearchStrategy[int]:
    low, high = _INT_RANGES[kind]
    anything = st.integers(low, high)
    biased = {
        "target_system": st.sampled_from((0, SYSTEM_ID, SYSTEM_ID, 2)),
        "target_component": st.sampled_from((0, COMPONENT_ID, COMPONENT_ID, 190)),
        "command": st.sampled_from(KNOWN_COMMANDS),
        "seq": st.integers(0, 6), "count": st.integers(0, 8), "start_index": st.integers(-1, 8),
        "mission_type": st.sampled_from((0, 0, 0, 1, 2, 255)),
        "frame": st.sampled_from((0, 1, 3, 5, 6, 7, 2, 200)),
        "custom_mode": st.integers(0, 6), "base_mode": st.sampled_from((0, 1, 128, 129, 217, 255)),
        "param_index": st.integers(-1, 40),
    }.get(name)
    if biased is None or high < 8:
        return anything
    return st.one_of(biased, anything) if name != "command" else st.one_of(biased, biased, anything)


def _param_ids() -> st.SearchStrategy[bytes]:
    from autopilot.params import PARAMETERS
    names = [spec.name.encode() for spec in PARAMETERS]
    return st.one_of(st.sampled_from(names), st.binary(max_size=16))


def _field_strategy(name: str, kind: str, length: int) -> st.SearchStrategy:
    if kind == "char":
        return _param_ids() if name == "param_id" else st.binary(max_size=max(length, 1))
    if kind in ("float", "double"):
        element = _float_values(32 if kind == "float" else 64)
    else:
        element = _int_values(kind, name)
    if length:
        return st.lists(element, min_size=length, max_size=length)
    return element


def message_fields(msg_type: str) -> st.SearchStrategy[dict[str, Any]]:
    cls = getattr(MAV, f"MAVLink_{msg_type.lower()}_message")
    lengths = dict(zip(cls.ordered_fieldnames, cls.array_lengths))  # array_lengths is in wire order
    return st.fixed_dictionaries({name: _field_strategy(name, kind, lengths[name])
                                  for name, kind in zip(cls.fieldnames, cls.fieldtypes)})


@st.composite
def received_message(draw, msg_type: str | None = None, source_system: int = 255, source_component: int = 190):
    """A message of a handled type as the services receive it: packed by a ground station, then parsed."""
    msg_type = msg_type or draw(st.sampled_from(HANDLED_MESSAGES))
    fields = draw(message_fields(msg_type))
    cls = getattr(MAV, f"MAVLink_{msg_type.lower()}_message")
    sender = MAV.MAVLink(None, srcSystem=source_system, srcComponent=source_component)
    wire = cls(**fields).pack(sender)
    parsed = parse_wire(wire)
    assert len(parsed) == 1, f"{msg_type} did not survive pack/parse: {parsed}"
    return parsed[0]


def parse_wire(wire: bytes) -> list[Any]:
    parser = MAV.MAVLink(None)
    parser.robust_parsing = True
    return [m for m in (parser.parse_buffer(wire) or []) if m.get_type() != "BAD_DATA"]


@st.composite
def mutated_wire(draw) -> bytes:
    """Valid MAVLink 2 bytes of a handled message with a few bytes flipped, cut or inserted."""
    msg = draw(received_message())
    wire = bytearray(msg.get_msgbuf())
    for _ in range(draw(st.integers(1, 4))):
        action = draw(st.sampled_from(("flip", "cut", "insert")))
        position = draw(st.integers(0, max(len(wire) - 1, 0)))
        if action == "flip" and wire:
            wire[position] ^= draw(st.integers(1, 255))
        elif action == "cut":
            del wire[position:]
        else:
            wire[position:position] = draw(st.binary(min_size=1, max_size=8))
    return bytes(wire)


# ----------------------------------------------------------------------------------------------- CAN
CUSTOM_IDS = tuple(sorted(message.frame_id for message in database().messages))
FAST_PACKET_PGNS = (126992, 127173, 129029, 129539, 130306)


@st.composite
def can_frame(draw) -> can.Message:
    """Any frame a faulty or foreign node could put on the bus."""
    kind = draw(st.sampled_from(("custom", "pgn", "fast", "random", "random_ext", "remote", "error")))
    if kind == "custom":
        arbitration_id, extended = draw(st.sampled_from(CUSTOM_IDS)), False
    elif kind in ("pgn", "fast"):
        pgn = draw(st.sampled_from(FAST_PACKET_PGNS if kind == "fast" else SUPPORTED_PGNS))
        arbitration_id = can_id(draw(st.integers(0, 7)), pgn, draw(st.integers(0, 255)))
        extended = True
    elif kind == "random":
        arbitration_id, extended = draw(st.integers(0, 0x7FF)), False
    else:
        arbitration_id, extended = draw(st.integers(0, 0x1FFFFFFF)), True
    data = draw(st.binary(max_size=8))
    if kind == "fast" and data:
        # a fast-packet frame counter / length byte with garbage behind it: first, middle or orphan frames
        data = bytes([draw(st.integers(0, 255))]) + data[1:]
    dlc = draw(st.one_of(st.just(len(data)), st.integers(0, 8)))
    return can.Message(arbitration_id=arbitration_id, is_extended_id=extended, data=data, dlc=dlc,
                       is_remote_frame=kind == "remote", is_error_frame=kind == "error", check=False)


# ---------------------------------------------------------------------------------------- the oracle
@dataclass(frozen=True)
class BoatState:
    """What a refused input must leave exactly as it was."""

    mode: Mode
    actuators_enabled: bool
    mission: tuple
    params: tuple
    home: tuple[float, float] | None

    @staticmethod
    def of(core) -> "BoatState":
        snap = core.snapshot()
        params = tuple((spec.name, _bits(core.params.get(spec.name))) for spec in core.params.specs())
        return BoatState(snap.mode, snap.actuators_enabled, core.mission.items(), params, snap.home)


def _bits(value: float) -> bytes:
    """Compare floats bit for bit, so NaN equals NaN and -0.0 differs from 0.0."""
    return struct.pack("<d", value)


def refusals_in(outgoing) -> list[str]:
    """Descriptions of the refusing answers among the services' replies (COMMAND_ACK, MISSION_ACK)."""
    found = []
    for item in outgoing:
        msg = item.msg
        kind = msg.get_type()
        if kind == "COMMAND_ACK" and msg.result not in ACCEPTED_RESULTS:
            found.append(f"COMMAND_ACK {msg.command} result {msg.result}")
        elif kind == "MISSION_ACK" and msg.type != MAV.MAV_MISSION_ACCEPTED:
            found.append(f"MISSION_ACK result {msg.type}")
    return found


def accepted_in(outgoing) -> bool:
    return any((item.msg.get_type() == "COMMAND_ACK" and item.msg.result in ACCEPTED_RESULTS)
               or (item.msg.get_type() == "MISSION_ACK" and item.msg.type == MAV.MAV_MISSION_ACCEPTED)
               for item in outgoing)


# ------------------------------------------------------------------------------ properties (targets)
GCS_PEER = ("udpin:127.0.0.1:14550", ("127.0.0.1", 40000))


def feed_messages(core, services, messages) -> list[str]:
    """Hand each message to the services (a tick after each); a refused one must change nothing.
    Returns the refusals seen (for statistics)."""
    t, refusals = core.t, []
    for msg in messages:
        t += 0.01
        before = BoatState.of(core)
        out = services.handle(t, msg, GCS_PEER)
        refused = refusals_in(out)
        if refused and not accepted_in(out):
            refusals.append(f"refused {msg.get_type()}")
            assert BoatState.of(core) == before, f"{msg} was refused ({refused}) but changed the boat"
        services.tick(t)
    return refusals


def packed_and_parsed(msg, source_system: int = 255, source_component: int = 190):
    return MAV.MAVLink(None).parse_buffer(msg.pack(MAV.MAVLink(None, source_system, source_component)))[0]


def upload_mission(core, services, items: list[dict]) -> int:
    """MISSION_COUNT, then every item; all or nothing. Returns the MISSION_ACK result."""
    before = core.mission.items()
    t = core.t
    out = services.handle(t, packed_and_parsed(MAV.MAVLink_mission_count_message(1, 1, len(items), 0)), GCS_PEER)
    for seq, f in enumerate(items):
        t += 0.01
        item = MAV.MAVLink_mission_item_int_message(1, 1, seq, f["frame"], f["command"], 0, 1, f["param1"],
                                                    f["param2"], f["param3"], f["param4"], f["x"], f["y"], f["z"], 0)
        out = services.handle(t, packed_and_parsed(item), GCS_PEER)
    acks = [o.msg for o in out if o.msg.get_type() == "MISSION_ACK"]
    assert len(acks) == 1, f"expected one MISSION_ACK at the end, got {acks}"
    stored = core.mission.items()
    if acks[0].type == MAV.MAV_MISSION_ACCEPTED:
        sent = [(f["command"], f["frame"]) for f in items]
        # rover profile: item 0 is dropped when it is a home item, else kept (ground stations differ)
        assert [(i.command, i.frame) for i in stored] in (sent[1:], sent), "accepted mission differs from the upload"
    else:
        assert stored == before, "a refused upload changed the stored mission"
    return acks[0].type


def step_core_with(core, batches) -> None:
    """Garbage on the bus may change the mode (a frame can look like an e-stop) but never the mission or
    the parameters, and never raises."""
    before = BoatState.of(core)
    t = core.t
    for batch in batches:
        t += 0.01
        core.step(t, batch)
        assert core.snapshot().mode in Mode
    after = BoatState.of(core)
    assert (after.mission, after.params) == (before.mission, before.params)


# --------------------------------------------------------------------------- cores and the link to fuzz
@functools.cache
def _booted(auto: bool):
    from reliability.sitl import booted_lockstep, lawnmower
    lockstep = booted_lockstep()
    if lockstep.upload_waypoints(lawnmower()).result is not MissionResult.ACCEPTED:
        raise RuntimeError("the fuzz mission was refused")
    if auto:
        if not lockstep.start_mission().accepted:
            raise RuntimeError("the fuzz mission did not start")
        lockstep.run_for(5.0)
    return lockstep.core


CORE_KINDS = ("fresh", "manual", "auto")   # just built; booted with a mission in Manual; following it in Auto


def core_and_services(kind: str):
    """A core of `kind` (an independent copy each call) with its MAVLink services."""
    core = AutopilotCore() if kind == "fresh" else copy.deepcopy(_booted(kind == "auto"))
    return core, MavlinkServices(core)


class MemoryEndpoint(Endpoint):
    """An in-process endpoint: bytes handed to `receive` reach the link like datagrams from a socket."""

    scheme = "memory"
    datagrams = True

    def __init__(self) -> None:
        super().__init__("memory:fuzz")

    async def _open(self) -> None:
        return None

    def send(self, frame: bytes, address=None) -> None:
        return None   # the fuzzer does not listen to the boat

    def peers(self) -> list:
        return []

    async def close(self) -> None:
        return None

    def receive(self, data: bytes) -> None:
        self._received(data, ("127.0.0.1", 40000))


HEARTBEAT_WIRE = bytes(MAV.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3).pack(MAV.MAVLink(None, 255, 190)))


def link_survives(chunks: list[bytes]) -> None:
    """Raw datagrams into a `MavlinkLink` and what it parses into fresh services: nothing raises, and
    the next good datagram still gets through."""
    endpoint = MemoryEndpoint()
    link = MavlinkLink([endpoint])
    asyncio.run(link.open())
    services = MavlinkServices(AutopilotCore())
    for chunk in chunks:
        endpoint.receive(chunk)
        for received in link.drain():
            services.handle(0.0, received.message, received.peer)
    endpoint.receive(HEARTBEAT_WIRE)
    assert [r.message.get_type() for r in link.drain()][-1:] == ["HEARTBEAT"], "a good frame was lost"
