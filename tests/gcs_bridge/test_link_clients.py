"""MavlinkLink as the vehicle side of real ground-station clients (MAVSDK), built from the seaslug config."""
import asyncio
import socket

from mavsdk.asyncio import ComponentType, Configuration, Mavsdk

from gcs_bridge.link import MavlinkLink
from seaslug.config import load_config

from link_helpers import MAV, beat_as_boat

KEY_HEX = "00" * 31 + "01"


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_link_from_config():
    config = load_config(overrides={"vehicle": {"system_id": 7},
                                    "mavlink": {"endpoints": ["udpin:127.0.0.1:0"], "signing_key": KEY_HEX}})
    link = MavlinkLink.from_config(config)
    assert [e.url for e in link.endpoints] == ["udpin:127.0.0.1:0"]
    wire = link.send(MAV.MAVLink_heartbeat_message(11, 3, 1, 4, 4, 3))  # not open: nothing leaves
    assert (wire[5], wire[6]) == (7, 1)  # MAVLink 2 header: sysid, compid
    assert wire[2] & MAV.MAVLINK_IFLAG_SIGNED


async def test_mavsdk_discovers_the_link_and_is_latched_as_gcs():
    port = free_udp_port()
    async with MavlinkLink([f"udpout:127.0.0.1:{port}"]) as link:
        beating = asyncio.ensure_future(beat_as_boat(link, custom_mode=4))
        config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
        try:
            async with Mavsdk(config) as mavsdk:
                await mavsdk.add_any_connection(f"udpin://127.0.0.1:{port}")
                system = await mavsdk.first_autopilot(timeout_s=10.0)
                assert system is not None
                loop = asyncio.get_running_loop()
                deadline = loop.time() + 5
                while link.gcs.latched(link.clock()) is None and loop.time() < deadline:
                    await asyncio.sleep(0.05)
        finally:
            beating.cancel()
        latched = link.gcs.latched(link.clock())
        assert (latched.system_id, latched.component_id) == (245, 190)  # MAVSDK's ground-station ids
        assert latched.peer.endpoint == f"udpout:127.0.0.1:{port}"


def test_outgoing_sequence_numbers_advance():
    link = MavlinkLink(["udpin:127.0.0.1:0"])
    frames = [link.send(MAV.MAVLink_heartbeat_message(11, 3, 1, 4, 4, 3)) for _ in range(258)]
    assert [frame[4] for frame in frames[:3]] == [0, 1, 2]
    assert [frame[4] for frame in frames[-3:]] == [255, 0, 1]
