"""MAVLink 2 signing on MavlinkLink: pymavlink peers with and without the key."""
import asyncio

import pytest

from gcs_bridge.link import MavlinkLink, signing_key_from_hex

from link_helpers import MAV, gcs_heartbeat, recv_type

KEY = bytes(range(32))
WRONG_KEY = bytes(range(1, 33))
URL = "udpin:127.0.0.1:0"


async def settle(link, count):
    """Wait until `count` frames were either accepted or refused."""
    stats = link.stats[URL]
    for _ in range(600):
        if stats.messages_in + stats.signature_refused + stats.bad_data >= count:
            return
        await asyncio.sleep(0.005)
    raise AssertionError(f"only {stats} after waiting")


def drain(link):
    return [received.message for received in link.drain()]


@pytest.fixture
async def signed_link():
    async with MavlinkLink([URL], signing_key=KEY) as link:
        yield link


def sender(pymavlink_peers, link, key=None, sysid=255):
    conn = pymavlink_peers(f"udpout:127.0.0.1:{link.endpoints[0].local_address[1]}", source_system=sysid)
    if key is not None:
        conn.setup_signing(key, sign_outgoing=True)
    return conn


async def test_signed_from_the_right_key_is_accepted(signed_link, pymavlink_peers):
    gcs_heartbeat(sender(pymavlink_peers, signed_link, KEY))
    await settle(signed_link, 1)
    assert [m.get_type() for m in drain(signed_link)] == ["HEARTBEAT"]
    assert signed_link.stats[URL].signature_refused == 0


async def test_unsigned_is_refused_and_counted(signed_link, pymavlink_peers):
    conn = sender(pymavlink_peers, signed_link)
    gcs_heartbeat(conn)
    conn.mav.command_long_send(1, 1, MAV.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
    await settle(signed_link, 2)
    assert drain(signed_link) == []
    assert signed_link.stats[URL].signature_refused == 2
    assert signed_link.gcs.latched(signed_link.clock()) is None  # a refused GCS is not a GCS


async def test_wrong_key_is_refused(signed_link, pymavlink_peers):
    gcs_heartbeat(sender(pymavlink_peers, signed_link, WRONG_KEY))
    await settle(signed_link, 1)
    assert drain(signed_link) == []
    assert signed_link.stats[URL].signature_refused == 1


async def test_replayed_signed_frame_is_refused(signed_link, pymavlink_peers):
    conn = sender(pymavlink_peers, signed_link, KEY)
    frame = MAV.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3).pack(conn.mav)
    conn.write(frame)
    conn.write(frame)  # same timestamp again: a replay
    await settle(signed_link, 2)
    assert len(drain(signed_link)) == 1
    assert signed_link.stats[URL].signature_refused == 1


async def test_unsigned_radio_status_is_accepted(signed_link, pymavlink_peers):
    radio = sender(pymavlink_peers, signed_link, sysid=51)
    radio.mav.srcComponent = 68
    radio.mav.radio_status_send(200, 190, 80, 20, 25, 0, 0)
    await settle(signed_link, 1)
    assert [m.get_type() for m in drain(signed_link)] == ["RADIO_STATUS"]
    assert signed_link.radio_status[URL].rssi == 200


async def test_outgoing_messages_are_signed(signed_link, pymavlink_peers):
    gcs = sender(pymavlink_peers, signed_link, KEY)
    gcs_heartbeat(gcs)
    await settle(signed_link, 1)
    wire = signed_link.send(MAV.MAVLink_heartbeat_message(11, 3, 1, 10, 4, 3))
    assert wire[2] & MAV.MAVLINK_IFLAG_SIGNED
    reply = await recv_type(gcs, "HEARTBEAT")  # the pymavlink peer checks the signature with KEY
    assert reply is not None and gcs.mav.signing.goodsig_count == 1


async def test_link_without_key_accepts_signed_and_unsigned(pymavlink_peers):
    async with MavlinkLink([URL]) as link:
        gcs_heartbeat(sender(pymavlink_peers, link, KEY))
        gcs_heartbeat(sender(pymavlink_peers, link))
        await settle(link, 2)
        assert len(drain(link)) == 2


def test_signing_key_from_config():
    assert signing_key_from_hex("") is None
    assert signing_key_from_hex(KEY.hex()) == KEY
    with pytest.raises(ValueError, match="32 bytes"):
        signing_key_from_hex("abcd")
    with pytest.raises(ValueError, match="hexadecimal"):
        signing_key_from_hex("zz" * 32)
