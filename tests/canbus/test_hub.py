"""The socketcand-protocol hub joins python-can `socketcand` clients in separate processes."""
import logging
import multiprocessing
import queue
import signal
import socket
import subprocess
import sys
import threading
import time

import can
import pytest

from autopilot.shell.service import open_bus_from_config
from canbus.bus import CanBusUnavailable, open_bus
from canbus.hub import HubThread
from seaslug.config import load_config

PEERS = 3
FRAMES_PER_PEER = 2000
HELLO_ID = 0x7F0


def data_frame(index: int, counter: int) -> can.Message:
    # alternate 11-bit and 29-bit ids and vary the length so both id forms and DLCs 4..8 cross the hub
    extended = counter % 2 == 1
    arbitration_id = (0x18000000 if extended else 0x100) + index
    payload = counter.to_bytes(4, "big") + bytes(counter % 5)
    return can.Message(arbitration_id=arbitration_id, is_extended_id=extended, data=payload)


def peer(port: int, index: int, go, results) -> None:
    bus = open_bus("socketcand", "can0", host="127.0.0.1", port=port)
    bus.send(can.Message(arbitration_id=HELLO_ID + index, is_extended_id=False, data=b""))  # joins the hub at once
    expected = (PEERS - 1) * FRAMES_PER_PEER
    received = []

    def receive() -> None:
        deadline = time.monotonic() + 60
        while len(received) < expected and time.monotonic() < deadline:
            msg = bus.recv(0.5)
            if msg is not None and not (HELLO_ID <= msg.arbitration_id < HELLO_ID + PEERS):
                received.append((msg.arbitration_id, msg.is_extended_id, bytes(msg.data)))

    receiver = threading.Thread(target=receive)
    receiver.start()
    go.wait(30)
    for counter in range(FRAMES_PER_PEER):
        bus.send(data_frame(index, counter))
    receiver.join()
    bus.shutdown()
    results.put((index, received))


def wait_until(condition, timeout=30.0):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError("condition not reached")
        time.sleep(0.02)


def test_three_processes_exchange_every_frame_in_order_and_the_hub_stops_cleanly():
    context = multiprocessing.get_context("spawn")
    go, results = context.Event(), context.Queue()
    with HubThread() as hub:
        processes = [context.Process(target=peer, args=(hub.port, i, go, results)) for i in range(PEERS)]
        for process in processes:
            process.start()
        wait_until(lambda: hub.stats.joined == PEERS)
        go.set()
        got = dict(results.get(timeout=90) for _ in range(PEERS))
        for process in processes:
            process.join(30)
        assert [p.exitcode for p in processes] == [0] * PEERS
        assert hub.stats.frames_in == PEERS * (FRAMES_PER_PEER + 1)
        assert not hub.stats.refused
        port = hub.port
    for index, received in got.items():
        for other in set(range(PEERS)) - {index}:
            from_other = [frame for frame in received if frame[0] & 0xFF == other]
            expected = [data_frame(other, c) for c in range(FRAMES_PER_PEER)]
            assert from_other == [(m.arbitration_id, m.is_extended_id, bytes(m.data)) for m in expected]
        assert not [frame for frame in received if frame[0] & 0xFF == index]  # no echo to the sender
    with pytest.raises(ConnectionRefusedError):
        socket.create_connection(("127.0.0.1", port), timeout=2)


def handshake(port: int, channel: str = "can0") -> socket.socket:
    sock = socket.create_connection(("127.0.0.1", port), timeout=5)
    assert sock.recv(64) == b"< hi >"
    sock.sendall(f"< open {channel} >".encode())
    return sock


def test_malformed_commands_are_refused_and_counted():
    with HubThread() as hub:
        sock = handshake(hub.port)
        assert sock.recv(64) == b"< ok >"
        sock.sendall(b"< rawmode >")
        assert sock.recv(64) == b"< ok >"
        sock.sendall(b"< send 7FF 2 01 >"  # length says 2, one byte given
                     b"< send 800 1 01 >"  # 11-bit id out of range
                     b"< send 1FFFFFFFF 0 >"  # 29-bit id out of range
                     b"garbage>"
                     b"noise< bcmmode >"
                     b"< send 123 1 AB >")
        wait_until(lambda: hub.stats.frames_in == 1)  # only the last, valid frame
        assert dict(hub.stats.refused) == {"malformed_send": 3, "garbage": 2, "unsupported_command": 1}
        sock.close()


def test_handshake_for_another_channel_is_refused():
    with HubThread(channel="can0") as hub:
        sock = handshake(hub.port, channel="vcan7")
        assert sock.recv(128).startswith(b"< error unknown channel")
        assert sock.recv(64) == b""  # closed by the hub
        assert hub.stats.refused["unknown_channel"] == 1


def test_open_bus_refuses_clearly():
    with pytest.raises(CanBusUnavailable, match="socketcand needs"):
        open_bus("socketcand", "can0")
    with pytest.raises(CanBusUnavailable, match="cannot open CAN interface 'no_such_interface'"):
        open_bus("no_such_interface", "can0")


def test_open_bus_from_config_uses_the_sitl_hub_for_socketcand():
    with HubThread() as hub:
        cfg = load_config(overrides={"can": {"interface": "socketcand"}, "sitl": {"can_hub_port": hub.port}})
        bus = open_bus_from_config(cfg)
        assert bus.channel_info == f"socketcand on can0@127.0.0.1:{hub.port}"
        bus.shutdown()
    cfg = load_config(overrides={"can": {"interface": "virtual", "channel": "test-canbus"}})
    bus = open_bus_from_config(cfg)
    assert bus.channel_info.startswith("Virtual bus channel test-canbus")
    bus.shutdown()


@pytest.mark.parametrize("stop_signal", [signal.SIGTERM, signal.SIGINT])
def test_can_hub_command_serves_until_signalled_and_exits_zero(stop_signal):
    hub = subprocess.Popen([sys.executable, "-m", "seaslug.cli", "can-hub", "--port", "0"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        banner = hub.stdout.readline()
        assert banner.startswith("can-hub: serving channel can0 on 127.0.0.1:")
        port = int(banner.rsplit(":", 1)[1])
        a = open_bus("socketcand", "can0", host="127.0.0.1", port=port)
        b = open_bus("socketcand", "can0", host="127.0.0.1", port=port)
        b.send(can.Message(arbitration_id=0x090, is_extended_id=False, data=bytes(8)))  # b joins at once
        time.sleep(0.3)  # a joins after the hub's grace period
        b.send(can.Message(arbitration_id=0x102, is_extended_id=False, data=bytes(6)))
        msg = a.recv(5)
        assert (msg.arbitration_id, bytes(msg.data)) == (0x102, bytes(6))
        hub.send_signal(stop_signal)
        out, _ = hub.communicate(timeout=10)
        assert hub.returncode == 0
        assert "can-hub: stopped after 2 frames in" in out
        a.shutdown()
        b.shutdown()
    finally:
        if hub.poll() is None:
            hub.kill()
            hub.wait()


def test_only_the_socketcand_partial_read_warning_is_silenced(caplog):
    with HubThread() as hub:
        open_bus("socketcand", "can0", host=hub.host, port=hub.port).shutdown()
    client_log = logging.getLogger("can.interfaces.socketcand.socketcand")
    with caplog.at_level(logging.WARNING):
        client_log.warning("Got incomplete message => waiting for more data")
        client_log.warning("Bad data: No opening < found => discarding entire buffer 'x'")
    assert [r.getMessage()[:8] for r in caplog.records] == ["Bad data"]


def test_open_bus_fails_fast_without_a_hub():
    with HubThread() as hub:
        port = hub.port
    with pytest.raises(CanBusUnavailable, match=f"no CAN hub listening on 127.0.0.1:{port}"):
        open_bus("socketcand", "can0", host="127.0.0.1", port=port)
