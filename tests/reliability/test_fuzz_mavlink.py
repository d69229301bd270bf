"""Fuzzing the MAVLink input path: every message type the services handle, with random and extreme
fields (NaN, inf, out of range), into `MavlinkServices.handle`; raw and mutated bytes into the link
layer's parser. Nothing may raise, and a refused request must leave the boat exactly as it was."""
import asyncio
import copy
import functools

from hypothesis import HealthCheck, event, given, settings, strategies as st

from autopilot.api import Mode
from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from gcs_bridge.endpoints import Endpoint
from gcs_bridge.link import MavlinkLink
from reliability.fuzzing import (
    GCS_PEER, HANDLED_MESSAGES, MAV, BoatState, feed_messages, message_fields, mutated_wire, packed_and_parsed,
    received_message, upload_mission,
)
from reliability.sitl import booted_lockstep, lawnmower

FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@functools.cache
def _booted_in_manual_with_mission():
    lockstep = booted_lockstep()
    assert lockstep.upload_waypoints(lawnmower()).result.name == "ACCEPTED"
    return lockstep.core


@functools.cache
def _booted_in_auto():
    lockstep = booted_lockstep()
    lockstep.upload_waypoints(lawnmower())
    assert lockstep.start_mission().accepted
    lockstep.run_for(5.0)
    assert lockstep.core.snapshot().mode is Mode.AUTO
    return lockstep.core


CORES = {"fresh": AutopilotCore, "manual": _booted_in_manual_with_mission, "auto": _booted_in_auto}


def _fresh_services(kind: str):
    core = copy.deepcopy(CORES[kind]()) if kind != "fresh" else AutopilotCore()
    return core, MavlinkServices(core)


@FUZZ
@given(kind=st.sampled_from(sorted(CORES)), messages=st.lists(received_message(), min_size=1, max_size=6))
def test_random_messages_never_raise_and_refusals_change_nothing(kind, messages):
    core, services = _fresh_services(kind)
    for refusal in feed_messages(core, services, messages):
        event(refusal)


@FUZZ
@given(kind=st.sampled_from(sorted(CORES)), msg_type=st.sampled_from(HANDLED_MESSAGES), data=st.data())
def test_every_handled_type_with_extreme_fields(kind, msg_type, data):
    core, services = _fresh_services(kind)
    feed_messages(core, services, [data.draw(received_message(msg_type))])


@FUZZ
@given(kind=st.sampled_from(sorted(CORES)), fields=message_fields("PARAM_SET"))
def test_param_set_refused_by_the_table_leaves_every_parameter(kind, fields):
    core, services = _fresh_services(kind)
    fields.update(target_system=1, target_component=1)
    parsed = packed_and_parsed(MAV.MAVLink_param_set_message(**fields))
    name = parsed.param_id
    before = BoatState.of(core)
    refusal = core.params.check(name, parsed.param_value, core.snapshot().mode)
    services.handle(core.t, parsed, GCS_PEER)
    if refusal:
        assert BoatState.of(core).params == before.params, refusal


@FUZZ
@given(kind=st.sampled_from(["fresh", "manual", "auto"]), items=st.lists(message_fields("MISSION_ITEM_INT"),
                                                                         min_size=1, max_size=5))
def test_fuzzed_mission_upload_is_all_or_nothing(kind, items):
    """MISSION_COUNT then every requested item; a refused upload leaves
    the stored mission identical, an accepted one holds exactly what was sent."""
    core, services = _fresh_services(kind)
    event(f"upload in {kind}: MISSION_ACK {upload_mission(core, services, items)}")


class MemoryEndpoint(Endpoint):
    """An in-process endpoint: bytes handed to `receive` reach the link like datagrams from a socket."""

    scheme = "memory"
    datagrams = True

    def __init__(self) -> None:
        super().__init__("memory:fuzz")
        self.sent: list[bytes] = []

    async def _open(self) -> None:
        return None

    def send(self, frame: bytes, address=None) -> None:
        self.sent.append(frame)

    def peers(self) -> list:
        return []

    async def close(self) -> None:
        return None

    def receive(self, data: bytes) -> None:
        self._received(data, ("127.0.0.1", 40000))


async def _open_link():
    endpoint = MemoryEndpoint()
    link = MavlinkLink([endpoint])
    await link.open()
    return endpoint, link


HEARTBEAT_WIRE = bytes(MAV.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3).pack(MAV.MAVLink(None, 255, 190)))


@FUZZ
@given(chunks=st.lists(st.one_of(st.binary(max_size=300), mutated_wire()), min_size=1, max_size=8))
def test_raw_and_mutated_bytes_into_the_link_parser_never_raise_nor_jam_it(chunks):
    """Whatever arrived before, the next good datagram is parsed and handed on."""
    endpoint, link = asyncio.run(_open_link())
    core = AutopilotCore()
    services = MavlinkServices(core)
    for chunk in chunks:
        endpoint.receive(chunk)
        for received in link.drain():
            services.handle(0.0, received.message, received.peer)
    endpoint.receive(HEARTBEAT_WIRE)
    assert [r.message.get_type() for r in link.drain()][-1:] == ["HEARTBEAT"]


def test_garbage_is_counted_and_the_next_frame_still_gets_through():
    endpoint, link = asyncio.run(_open_link())
    endpoint.receive(b"\xfd\x09garbage\x00\xff")
    endpoint.receive(HEARTBEAT_WIRE)
    assert [r.message.get_type() for r in link.drain()] == ["HEARTBEAT"]
    assert link.stats["memory:fuzz"].bad_data == 1
