"""MavlinkLink over UDP endpoints with real pymavlink peers on loopback."""
import asyncio
import socket

import pytest

from gcs_bridge.link import MavlinkLink

from link_helpers import MAV, gcs_heartbeat, recv_type, until


async def next_of_type(link, msg_type, timeout=3.0):
    async def wait():
        while True:
            received = await link.recv()
            if received.message.get_type() == msg_type:
                return received
    return await asyncio.wait_for(wait(), timeout)


def port_of(link, index=0):
    return link.endpoints[index].local_address[1]


async def test_udpin_receives_from_a_gcs_and_replies_to_it(pymavlink_peers):
    async with MavlinkLink(["udpin:127.0.0.1:0"]) as link:
        gcs = pymavlink_peers(f"udpout:127.0.0.1:{port_of(link)}", source_system=255, source_component=190)
        gcs_heartbeat(gcs)
        received = await next_of_type(link, "HEARTBEAT")
        assert received.message.get_srcSystem() == 255
        assert received.peer.endpoint == "udpin:127.0.0.1:0"
        assert received.peer.address == ("127.0.0.1", gcs.port.getsockname()[1])
        assert link.gcs.latched(link.clock()).system_id == 255

        link.send(MAV.MAVLink_heartbeat_message(MAV.MAV_TYPE_SURFACE_BOAT, MAV.MAV_AUTOPILOT_ARDUPILOTMEGA,
                                                1, 10, MAV.MAV_STATE_ACTIVE, 3))
        reply = await recv_type(gcs, "HEARTBEAT")
        assert reply is not None and reply.get_srcSystem() == 1 and reply.custom_mode == 10
        assert gcs.mavlink20()


async def test_udpout_sends_to_a_listening_gcs_and_hears_its_replies(pymavlink_peers):
    gcs = pymavlink_peers("udpin:127.0.0.1:0", source_system=255)
    port = gcs.port.getsockname()[1]
    async with MavlinkLink([f"udpout:127.0.0.1:{port}"], system_id=1) as link:
        link.send(MAV.MAVLink_dst800_message(1.5, 12.0, 4.0))
        assert (await recv_type(gcs, "DST800")).depth == 4.0
        gcs_heartbeat(gcs)  # pymavlink udpin replies to the address it last heard
        received = await next_of_type(link, "HEARTBEAT")
        assert received.message.get_srcSystem() == 255


def garbage_datagrams():
    heartbeat = MAV.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3).pack(MAV.MAVLink(None, 255, 190))
    bad_crc = bytearray(heartbeat)
    bad_crc[-1] ^= 0xFF
    return [b"\x00\x01hello, not mavlink\xff" * 3, bytes(bad_crc), b"\xfd\x09\x00", heartbeat[:-4] + b"\x55" * 4]


async def test_garbage_is_counted_and_ignored(pymavlink_peers):
    async with MavlinkLink(["udpin:127.0.0.1:0"]) as link:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as raw:
            for datagram in garbage_datagrams():
                raw.sendto(datagram, ("127.0.0.1", port_of(link)))
        gcs = pymavlink_peers(f"udpout:127.0.0.1:{port_of(link)}", source_system=255)
        gcs_heartbeat(gcs)
        received = await next_of_type(link, "HEARTBEAT")
        assert received.message.get_srcSystem() == 255
        stats = link.stats["udpin:127.0.0.1:0"]
        assert stats.bad_data == 4
        assert stats.messages_in == 1


async def test_two_ground_stations_and_ack_routing(pymavlink_peers):
    async with MavlinkLink(["udpin:127.0.0.1:0"]) as link:
        gcs_a = pymavlink_peers(f"udpout:127.0.0.1:{port_of(link)}", source_system=255, source_component=190)
        gcs_b = pymavlink_peers(f"udpout:127.0.0.1:{port_of(link)}", source_system=254, source_component=190)
        gcs_heartbeat(gcs_a)
        await next_of_type(link, "HEARTBEAT")
        gcs_heartbeat(gcs_b)
        await next_of_type(link, "HEARTBEAT")
        assert {g.system_id for g in link.gcs.alive(link.clock())} == {255, 254}
        assert link.gcs.latched(link.clock()).system_id == 255  # first heard

        gcs_b.mav.command_long_send(1, 1, MAV.MAV_CMD_DO_SET_MODE, 0, 1, 10, 0, 0, 0, 0, 0)
        command = await next_of_type(link, "COMMAND_LONG")
        link.send(MAV.MAVLink_command_ack_message(command.message.command, MAV.MAV_RESULT_ACCEPTED,
                                                  target_system=command.message.get_srcSystem(),
                                                  target_component=command.message.get_srcComponent()))
        link.send(MAV.MAVLink_heartbeat_message(11, 3, 1, 10, 4, 3))  # untargeted: both get it

        ack = await recv_type(gcs_b, "COMMAND_ACK")
        assert ack.target_system == 254 and ack.result == MAV.MAV_RESULT_ACCEPTED
        first_at_a = await recv_type(gcs_a, ["COMMAND_ACK", "HEARTBEAT"])
        assert first_at_a.get_type() == "HEARTBEAT"  # the ACK sent before it never reached A
        assert await recv_type(gcs_b, "HEARTBEAT") is not None


async def test_consumer_queue_drops_oldest_and_counts(pymavlink_peers):
    async with MavlinkLink(["udpin:127.0.0.1:0"], receive_queue=3) as link:
        gcs = pymavlink_peers(f"udpout:127.0.0.1:{port_of(link)}", source_system=255)
        for depth in range(6):
            gcs.mav.dst800_send(0.0, 0.0, float(depth))
        stats = link.stats["udpin:127.0.0.1:0"]
        await until(lambda: stats.messages_in == 6)
        depths = [(await link.recv()).message.depth for _ in range(3)]
        assert depths == [3.0, 4.0, 5.0]
        assert stats.dropped_in == 3


def test_duplicate_endpoint_urls_are_refused():
    with pytest.raises(ValueError, match="twice"):
        MavlinkLink(["udpin:127.0.0.1:14550", "udpin:127.0.0.1:14550"])


async def test_failed_open_closes_what_was_opened():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        link = MavlinkLink(["udpin:127.0.0.1:0", f"udpin:127.0.0.1:{taken.getsockname()[1]}"])
        with pytest.raises(OSError):
            await link.open()
    assert not link.endpoints[0].is_open


async def test_udpout_by_hostname_reports_the_resolved_peer(pymavlink_peers):
    gcs = pymavlink_peers("udpin:127.0.0.1:0")
    port = gcs.port.getsockname()[1]
    async with MavlinkLink([f"udpout:127.1:{port}"]) as link:  # resolves to 127.0.0.1
        link.send(MAV.MAVLink_dst800_message(0.0, 0.0, 1.0))
        assert (await recv_type(gcs, "DST800")).depth == 1.0
        gcs_heartbeat(gcs)
        received = await next_of_type(link, "HEARTBEAT")
        assert link.endpoints[0].peers() == [received.peer.address]


@pytest.mark.parametrize("url,reason", [
    ("udp:127.0.0.1:14550", "unknown scheme"),
    ("udpout127.0.0.1", "expected SCHEME"),
    ("udpout:127.0.0.1", "expected udpout:HOST_OR_DEVICE:NUMBER"),
    ("udpin:127.0.0.1:port", "not a port/baud number"),
    ("udpin:127.0.0.1:70000", "out of range"),
    ("serial:/dev/ttyUSB0:0", "baud rate must be positive"),
])
def test_malformed_endpoint_urls_are_refused_with_a_reason(url, reason):
    from gcs_bridge.endpoints import endpoint_from_url

    with pytest.raises(ValueError, match=reason):
        endpoint_from_url(url)


async def test_udpin_keeps_only_the_most_recent_peers():
    from gcs_bridge.endpoints import UdpInEndpoint

    endpoint = UdpInEndpoint("udpin:127.0.0.1:0", "127.0.0.1", 0, max_peers=2)
    async with MavlinkLink([endpoint]) as link:
        sockets = [socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(3)]
        try:
            for sock in sockets:
                sock.bind(("127.0.0.1", 0))
                sock.sendto(b"x", ("127.0.0.1", endpoint.local_address[1]))
                await until(lambda: endpoint.peers() and endpoint.peers()[-1] == sock.getsockname())
            assert endpoint.peers() == [sockets[1].getsockname(), sockets[2].getsockname()]
        finally:
            for sock in sockets:
                sock.close()
        assert link.stats[endpoint.url].bad_data == 3
