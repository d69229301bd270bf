"""`seaslug bridge` between a serial pty (the boat's radio) and two UDP ground stations."""
import asyncio
import os
import signal
import subprocess
import sys

import pytest

from gcs_bridge.cli import Bridge

from link_helpers import MAV, gcs_heartbeat, recv_type

VEHICLE = MAV.MAVLink(None, srcSystem=1, srcComponent=1)
RADIO = MAV.MAVLink(None, srcSystem=51, srcComponent=68)


class PtyVehicle:
    """The boat end of the radio: raw MAVLink on the pty master."""

    def __init__(self, master: int) -> None:
        self.master = master
        self.parser = MAV.MAVLink(None)
        self.inbox = []

    def send(self, message) -> None:
        os.write(self.master, message.pack(VEHICLE if message.get_type() != "RADIO_STATUS" else RADIO))

    async def recv(self, msg_type, timeout=3.0):
        loop = asyncio.get_running_loop()
        deadline = loop.time() + timeout
        while loop.time() < deadline:
            for index, message in enumerate(self.inbox):
                if message.get_type() == msg_type:
                    return self.inbox.pop(index)
            try:
                self.inbox.extend(self.parser.parse_buffer(os.read(self.master, 4096)) or [])
            except BlockingIOError:
                await asyncio.sleep(0.005)
        return None


@pytest.fixture
def pty_vehicle():
    master, slave = os.openpty()
    os.set_blocking(master, False)
    yield PtyVehicle(master), os.ttyname(slave)
    os.close(master)
    os.close(slave)


def boat_heartbeat():
    return MAV.MAVLink_heartbeat_message(MAV.MAV_TYPE_SURFACE_BOAT, MAV.MAV_AUTOPILOT_ARDUPILOTMEGA, 1, 10, 4, 3)


async def test_bridge_forwards_both_ways_and_routes_acks(pty_vehicle, pymavlink_peers):
    vehicle, tty = pty_vehicle
    gcs_a = pymavlink_peers("udpin:127.0.0.1:0", source_system=255, source_component=190)
    bridge = Bridge([f"serial:{tty}:57600", f"udpout:127.0.0.1:{gcs_a.port.getsockname()[1]}", "udpin:127.0.0.1:0"])
    stop, ready = asyncio.Event(), asyncio.Event()
    running = asyncio.ensure_future(bridge.run(stop, on_ready=ready.set))
    try:
        await asyncio.wait_for(ready.wait(), 5)
        gcs_b = pymavlink_peers(f"udpout:127.0.0.1:{bridge.link.endpoints[2].local_address[1]}",
                                source_system=254, source_component=190)
        gcs_heartbeat(gcs_b)
        assert (await vehicle.recv("HEARTBEAT")).get_srcSystem() == 254

        assert (await recv_type(gcs_a, "HEARTBEAT")).get_srcSystem() == 254  # GCS to GCS too, like a router
        vehicle.send(boat_heartbeat())
        assert (await recv_type(gcs_a, "HEARTBEAT", src_system=1)).custom_mode == 10
        assert (await recv_type(gcs_b, "HEARTBEAT", src_system=1)).custom_mode == 10

        gcs_a.mav.command_long_send(1, 1, MAV.MAV_CMD_DO_SET_MODE, 0, 1, 4, 0, 0, 0, 0, 0)
        command = await vehicle.recv("COMMAND_LONG")
        assert command.get_srcSystem() == 255 and command.param2 == 4
        vehicle.send(MAV.MAVLink_command_ack_message(command.command, MAV.MAV_RESULT_ACCEPTED,
                                                     target_system=255, target_component=190))
        vehicle.send(boat_heartbeat())
        assert (await recv_type(gcs_a, "COMMAND_ACK")).result == MAV.MAV_RESULT_ACCEPTED
        assert (await recv_type(gcs_b, ["COMMAND_ACK", "HEARTBEAT"], src_system=1)).get_type() == "HEARTBEAT"

        # RADIO_STATUS passes both ways: from the boat's radio to the ground, and from a ground radio to the boat
        vehicle.send(MAV.MAVLink_radio_status_message(180, 170, 55, 30, 31, 2, 1))
        assert (await recv_type(gcs_a, "RADIO_STATUS")).txbuf == 55
        gcs_b.mav.srcSystem, gcs_b.mav.srcComponent = 51, 68
        gcs_b.mav.radio_status_send(150, 140, 90, 20, 21, 0, 0)
        assert (await vehicle.recv("RADIO_STATUS")).rssi == 150
    finally:
        stop.set()
        await running
    assert bridge.link.stats[f"serial:{tty}:57600"].messages_in == 4


def test_cli_refuses_a_malformed_endpoint():
    result = subprocess.run([sys.executable, "-m", "seaslug.cli", "bridge", "--from", "serial:/dev/ttyX",
                             "--to", "udpout:127.0.0.1:14550"], capture_output=True, text=True, timeout=30)
    assert result.returncode == 2
    assert "serial:/dev/ttyX" in result.stderr


def test_cli_exits_cleanly_on_ctrl_c():
    process = subprocess.Popen([sys.executable, "-m", "seaslug.cli", "bridge", "--from", "udpin:127.0.0.1:0",
                                "--to", "udpout:127.0.0.1:9"], stderr=subprocess.PIPE, text=True)
    try:
        assert "forwarding between" in process.stderr.readline()
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=10) == 0
        assert "udpin:127.0.0.1:0: in 0 msgs" in process.stderr.read()
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
