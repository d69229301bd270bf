"""The serial endpoint over a pseudo-terminal: both directions, garbage, and a peer that stops reading."""
import asyncio
import os

import pytest

from gcs_bridge.endpoints import SerialEndpoint
from gcs_bridge.link import MavlinkLink

from link_helpers import MAV, until

RADIO = MAV.MAVLink(None, srcSystem=51, srcComponent=68)  # SiK radios speak as '3'/'D'
GCS = MAV.MAVLink(None, srcSystem=255, srcComponent=190)


@pytest.fixture
def pty_pair():
    master, slave = os.openpty()
    os.set_blocking(master, False)
    yield master, os.ttyname(slave)
    os.close(master)
    os.close(slave)


async def read_master(master, idle_s=0.3):
    """Everything the link wrote, read until the pty stays quiet for `idle_s`."""
    loop = asyncio.get_running_loop()
    chunks, quiet_since = [], loop.time()
    while loop.time() - quiet_since < idle_s:
        try:
            chunk = os.read(master, 65536)
        except BlockingIOError:
            chunk = b""
        if chunk:
            chunks.append(chunk)
            quiet_since = loop.time()
        else:
            await asyncio.sleep(0.01)
    return b"".join(chunks)


async def next_message(link, timeout=3.0):
    return (await asyncio.wait_for(link.recv(), timeout)).message


async def test_serial_both_directions_with_garbage_between_frames(pty_pair):
    master, path = pty_pair
    url = f"serial:{path}:57600"
    async with MavlinkLink([url]) as link:
        heartbeat = MAV.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3).pack(GCS)
        # The stray 0xFE looks like a MAVLink 1 start: it swallows the first heartbeat; the parser
        # must resynchronise and deliver the second.
        os.write(master, b"\x00line noise\xfe\x05" + heartbeat + heartbeat)
        message = await next_message(link)
        assert message.get_type() == "HEARTBEAT" and message.get_srcSystem() == 255
        assert link.stats[url].bad_data >= 1
        assert link.stats[url].messages_in == 1

        link.send(MAV.MAVLink_wso100_message(5.5, 1.0, 18.0, 101.25, 60.0))
        decoded = MAV.MAVLink(None).parse_buffer(await read_master(master, idle_s=0.1))
        assert [m.get_type() for m in decoded] == ["WSO100"]
        assert decoded[0].pressure == 101.25


async def test_radio_status_from_the_radio_is_kept_and_delivered(pty_pair):
    master, path = pty_pair
    url = f"serial:{path}:57600"
    async with MavlinkLink([url]) as link:
        os.write(master, MAV.MAVLink_radio_status_message(180, 170, 55, 30, 31, 2, 1).pack(RADIO))
        message = await next_message(link)
        assert message.get_type() == "RADIO_STATUS" and message.txbuf == 55
        assert link.radio_status[url].remrssi == 170


async def test_writer_never_blocks_when_the_peer_stops_reading(pty_pair):
    master, path = pty_pair
    url = f"serial:{path}:57600"
    frames = 5000  # 120 kB of DST800: far beyond the pty's ~36 KiB buffer
    async with MavlinkLink([url]) as link:
        endpoint = link.endpoints[0]
        for depth in range(frames):
            link.send(MAV.MAVLink_dst800_message(0.0, 0.0, float(depth)))  # returns at once
        assert endpoint.stats.dropped_out > 0
        assert endpoint.queued_frames <= 100

        received = MAV.MAVLink(None).parse_buffer(await read_master(master)) or []
        depths = [m.depth for m in received if m.get_type() == "DST800"]
        assert depths[-1] == frames - 1                       # the newest frames survive
        assert all(a < b for a, b in zip(depths, depths[1:]))  # in order, none duplicated
        assert len(depths) + endpoint.stats.dropped_out == frames


async def test_bytes_queued_before_open_are_discarded(pty_pair):
    # Stale commands must not act after a restart; pyserial's open() flushes the input for us.
    master, path = pty_pair
    stale = MAV.MAVLink_command_long_message(1, 1, MAV.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
    os.write(master, stale.pack(GCS))
    async with MavlinkLink([f"serial:{path}:57600"]) as link:
        os.write(master, MAV.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3).pack(GCS))
        assert (await next_message(link)).get_type() == "HEARTBEAT"


async def test_unplugged_radio_is_reopened_when_it_comes_back(tmp_path):
    radio = tmp_path / "radio"  # a stable name, like /dev/serial/by-id/... for a USB radio
    first_master, first_slave = os.openpty()
    radio.symlink_to(os.ttyname(first_slave))
    url = f"serial:{radio}:57600"
    link = MavlinkLink([SerialEndpoint(url, str(radio), 57600, reopen_interval_s=0.05)])
    second_master = second_slave = None
    async with link:
        endpoint = link.endpoints[0]
        os.close(first_slave)
        os.close(first_master)  # unplugged: reads fail, the transport is lost
        await until(lambda: not endpoint.is_open)
        link.send(MAV.MAVLink_dst800_message(0.0, 0.0, 1.0))
        assert endpoint.stats.dropped_out == 1

        second_master, second_slave = os.openpty()
        radio.unlink()
        radio.symlink_to(os.ttyname(second_slave))
        await until(lambda: endpoint.is_open)
        assert endpoint.stats.reconnects == 1
        os.write(second_master, MAV.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3).pack(GCS))
        assert (await next_message(link)).get_type() == "HEARTBEAT"
    os.close(second_master)
    os.close(second_slave)


async def test_radio_plugged_in_after_start_is_opened_when_it_appears(tmp_path):
    radio = tmp_path / "radio"  # not there yet: the boat booted before the radio was plugged in
    url = f"serial:{radio}:57600"
    link = MavlinkLink([SerialEndpoint(url, str(radio), 57600, reopen_interval_s=0.05)])
    async with link:
        endpoint = link.endpoints[0]
        assert not endpoint.is_open
        link.send(MAV.MAVLink_dst800_message(0.0, 0.0, 1.0))
        assert endpoint.stats.dropped_out == 1
        master, slave = os.openpty()
        radio.symlink_to(os.ttyname(slave))
        await until(lambda: endpoint.is_open)
        os.write(master, MAV.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3).pack(GCS))
        assert (await next_message(link)).get_type() == "HEARTBEAT"
    os.close(master)
    os.close(slave)
