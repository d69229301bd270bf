"""Fuzzing the MAVLink input path: every message type the services handle, with random and extreme
fields (NaN, inf, out of range), into `MavlinkServices.handle`; raw and mutated bytes into the link
layer's parser. Nothing may raise, and a refused request must leave the boat exactly as it was."""
import asyncio

from hypothesis import HealthCheck, event, given, settings, strategies as st

from gcs_bridge.link import MavlinkLink
from reliability.fuzzing import (
    CORE_KINDS, GCS_PEER, HANDLED_MESSAGES, HEARTBEAT_WIRE, MAV, BoatState, MemoryEndpoint, core_and_services,
    feed_messages, link_survives, message_fields, mutated_wire, packed_and_parsed, received_message, upload_mission,
)

FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FUZZ
@given(kind=st.sampled_from(CORE_KINDS), messages=st.lists(received_message(), min_size=1, max_size=6))
def test_random_messages_never_raise_and_refusals_change_nothing(kind, messages):
    core, services = core_and_services(kind)
    for refusal in feed_messages(core, services, messages):
        event(refusal)


@FUZZ
@given(kind=st.sampled_from(CORE_KINDS), msg_type=st.sampled_from(HANDLED_MESSAGES), data=st.data())
def test_every_handled_type_with_extreme_fields(kind, msg_type, data):
    core, services = core_and_services(kind)
    feed_messages(core, services, [data.draw(received_message(msg_type))])


@FUZZ
@given(kind=st.sampled_from(CORE_KINDS), fields=message_fields("PARAM_SET"))
def test_param_set_refused_by_the_table_leaves_every_parameter(kind, fields):
    core, services = core_and_services(kind)
    fields.update(target_system=1, target_component=1)
    parsed = packed_and_parsed(MAV.MAVLink_param_set_message(**fields))
    name = parsed.param_id
    before = BoatState.of(core)
    refusal = core.params.check(name, parsed.param_value, core.snapshot().mode)
    services.handle(core.t, parsed, GCS_PEER)
    if refusal:
        assert BoatState.of(core).params == before.params, refusal


@FUZZ
@given(kind=st.sampled_from(CORE_KINDS), items=st.lists(message_fields("MISSION_ITEM_INT"),
                                                                         min_size=1, max_size=5))
def test_fuzzed_mission_upload_is_all_or_nothing(kind, items):
    """MISSION_COUNT then every requested item; a refused upload leaves
    the stored mission identical, an accepted one holds exactly what was sent."""
    core, services = core_and_services(kind)
    event(f"upload in {kind}: MISSION_ACK {upload_mission(core, services, items)}")


@FUZZ
@given(chunks=st.lists(st.one_of(st.binary(max_size=300), mutated_wire()), min_size=1, max_size=8))
def test_raw_and_mutated_bytes_into_the_link_parser_never_raise_nor_jam_it(chunks):
    link_survives(chunks)


def test_garbage_is_counted_and_the_next_frame_still_gets_through():
    endpoint = MemoryEndpoint()
    link = MavlinkLink([endpoint])
    asyncio.run(link.open())
    endpoint.receive(b"\xfd\x09garbage\x00\xff")
    endpoint.receive(HEARTBEAT_WIRE)
    assert [r.message.get_type() for r in link.drain()] == ["HEARTBEAT"]
    assert link.stats["memory:fuzz"].bad_data == 1
