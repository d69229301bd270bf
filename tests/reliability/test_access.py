"""Access control: with MAVLink 2 signing on, unsigned, replayed and wrongly keyed commands sent over
loopback UDP to `gcs_bridge.link.MavlinkLink` are refused and counted and never reach the boat; a
second ground station cannot take over a mission upload in progress (MAV_MISSION_DENIED)."""
import asyncio
import socket

import pytest

import mavlink_dialect
from autopilot.api import Mode
from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from gcs_bridge.link import MavlinkLink
from mavlink_dialect import modes
from reliability.fuzzing import MAV, BoatState
from reliability.sitl import offset

KEY = bytes(range(32))
WRONG_KEY = bytes(reversed(range(32)))
URL = "udpin:127.0.0.1:0"
MAVUTIL = mavlink_dialect.mavutil()


@pytest.fixture
def peers():
    opened = []

    def connect(port, key=None, sysid=255):
        conn = MAVUTIL.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=sysid, source_component=190,
                                          dialect=mavlink_dialect.DIALECT_NAME)
        if key is not None:
            conn.setup_signing(key, sign_outgoing=True)
        opened.append(conn)
        return conn

    yield connect
    for conn in opened:
        conn.close()


class Boat:
    """Core + services behind a signed link: what arrives is handled, what they answer is sent."""

    def __init__(self, link: MavlinkLink) -> None:
        self.link = link
        self.core = AutopilotCore()
        self.services = MavlinkServices(self.core)
        self.t = 0.0

    async def serve_until(self, frames: int) -> None:
        """Serve until the link has accepted or refused `frames` frames in all (3 s at most)."""
        stats = self.link.stats[URL]
        for _ in range(600):
            self.t += 0.01
            for received in self.link.drain():
                for item in self.services.handle(self.t, received.message, received.peer):
                    self.link.send(item.msg, item.to)
            if stats.messages_in + stats.signature_refused + stats.bad_data >= frames:
                return
            await asyncio.sleep(0.005)
        raise AssertionError(f"only {stats} after waiting")


def _requests(conn):
    """Requests that would each change the boat if accepted."""
    hold = modes.custom_mode(modes.SeaSlugMode.HOLD)
    return [
        conn.mav.command_long_encode(1, 1, MAV.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 0, 0, 0, 0, 0, 0),
        conn.mav.command_long_encode(1, 1, MAV.MAV_CMD_DO_SET_MODE, 0, 1, hold, 0, 0, 0, 0, 0),
        conn.mav.command_long_encode(1, 1, MAV.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 21196, 0, 0, 0, 0, 0),
        conn.mav.param_set_encode(1, 1, b"WP_SWITCH_DIST", 25.0, MAV.MAV_PARAM_TYPE_REAL32),
        conn.mav.mission_count_encode(1, 1, 0, 0),
    ]


async def test_unsigned_replayed_and_wrongly_keyed_commands_are_refused_and_counted(peers):
    async with MavlinkLink([URL], signing_key=KEY) as link:
        boat = Boat(link)
        port = link.endpoints[0].local_address[1]
        before = BoatState.of(boat.core)
        unsigned, wrong, good = peers(port), peers(port, WRONG_KEY, sysid=254), peers(port, KEY, sysid=253)
        good.mav.heartbeat_send(MAV.MAV_TYPE_GCS, MAV.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        await boat.serve_until(1)

        for conn in (unsigned, wrong):
            for request in _requests(conn):
                conn.mav.send(request)
        await boat.serve_until(11)
        assert link.stats[URL].signature_refused == 10
        assert BoatState.of(boat.core) == before

        # the right key gets through: a signed disarm, recorded off the air for a replay
        disarm = bytes(_requests(good)[0].pack(good.mav))
        replayer = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            replayer.sendto(disarm, ("127.0.0.1", port))
            await boat.serve_until(12)
            assert boat.core.snapshot().actuators_enabled is False
            assert boat.core.set_actuators_enabled(boat.t, True).accepted
            armed = BoatState.of(boat.core)
            for _ in range(3):
                replayer.sendto(disarm, ("127.0.0.1", port))
            await boat.serve_until(15)
        finally:
            replayer.close()

        stats = link.stats[URL]
        assert (stats.signature_refused, stats.messages_in) == (10 + 3, 2)
        assert BoatState.of(boat.core) == armed   # no replayed disarm reached the boat
        assert armed.mode is before.mode is Mode.MANUAL and armed.params == before.params


def _parsed(msg, sysid):
    return MAV.MAVLink(None).parse_buffer(msg.pack(MAV.MAVLink(None, sysid, 190)))[0]


def test_a_second_ground_station_cannot_take_over_an_upload_in_progress():
    core = AutopilotCore()
    services = MavlinkServices(core)
    first, second = ("udp", ("127.0.0.1", 40001)), ("udp", ("127.0.0.1", 40002))
    points = [offset(30.0, 0.0), offset(90.0, 0.0), offset(90.0, 40.0)]

    def item(seq, lat_lon):
        return MAV.MAVLink_mission_item_int_message(1, 1, seq, 0, 16, 0, 1, 0, 0, 0, 0,
                                                    round(lat_lon[0] * 1e7), round(lat_lon[1] * 1e7), 0, 0)

    def texts(out):
        return [o.msg.text.decode() if isinstance(o.msg.text, bytes) else o.msg.text
                for o in out if o.msg.get_type() == "STATUSTEXT"]

    def acks(out):
        return [(o.to, o.msg.type) for o in out if o.msg.get_type() == "MISSION_ACK"]

    wire = [(0.0, 0.0)] + points   # rover profile: item 0 is home
    out = services.handle(0.0, _parsed(MAV.MAVLink_mission_count_message(1, 1, len(wire), 0), 255), first)
    assert [o.msg.get_type() for o in out] == ["MISSION_REQUEST_INT"]
    out = services.handle(0.01, _parsed(item(0, wire[0]), 255), first)

    # the intruder tries a new upload and an item of its own mid-transfer
    out = services.handle(0.02, _parsed(MAV.MAVLink_mission_count_message(1, 1, 2, 0), 254), second)
    assert acks(out) == [(second, MAV.MAV_MISSION_DENIED)]
    assert any("another ground station" in text for text in texts(out))
    out = services.handle(0.03, _parsed(item(1, offset(500.0, 0.0)), 254), second)
    assert acks(out) == [(second, MAV.MAV_MISSION_DENIED)]
    assert core.mission.items() == ()

    for seq in range(1, len(wire)):
        out = services.handle(0.04 + seq * 0.01, _parsed(item(seq, wire[seq]), 255), first)
    assert acks(out) == [(first, MAV.MAV_MISSION_ACCEPTED)]
    stored = core.mission.items()
    assert [(round(i.x, 6), round(i.y, 6)) for i in stored] == [(round(a, 6), round(b, 6)) for a, b in points]
