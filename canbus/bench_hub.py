"""Benchmark of the loopback CAN hub: one-way throughput and round-trip time between two processes.

    .venv/bin/python -m canbus.bench_hub [--frames 20000] [--pings 1000]

Prints figures; asserts nothing (timings depend on the machine and its load).
"""
from __future__ import annotations

import argparse
import multiprocessing
import statistics
import time

import can

from canbus.bus import open_bus
from canbus.hub import HubThread

PING_ID, PONG_ID, BULK_ID, READY_ID, DONE_ID = 0x100, 0x101, 0x200, 0x7F0, 0x7F1


def _echo_peer(port: int, bulk_frames: int) -> None:
    """Answer every ping with a pong; count bulk frames and report the count when asked."""
    bus = open_bus("socketcand", "can0", host="127.0.0.1", port=port)
    bus.send(can.Message(arbitration_id=READY_ID, is_extended_id=False))
    bulk = 0
    while True:
        msg = bus.recv(10)
        if msg is None:
            break
        if msg.arbitration_id == PING_ID:
            bus.send(can.Message(arbitration_id=PONG_ID, is_extended_id=False, data=msg.data))
        elif msg.arbitration_id == BULK_ID:
            bulk += 1
        elif msg.arbitration_id == DONE_ID:
            bus.send(can.Message(arbitration_id=DONE_ID, is_extended_id=False, data=bulk.to_bytes(4, "big")))
            break
    bus.shutdown()


def _wait_for(bus: can.BusABC, arbitration_id: int, timeout: float) -> can.Message:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        msg = bus.recv(deadline - time.monotonic())
        if msg is not None and msg.arbitration_id == arbitration_id:
            return msg
    raise TimeoutError(f"no frame 0x{arbitration_id:X} within {timeout} s")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20000, help="bulk frames for the throughput figure")
    parser.add_argument("--pings", type=int, default=1000, help="round trips for the RTT figure")
    args = parser.parse_args(argv)
    context = multiprocessing.get_context("spawn")
    with HubThread() as hub:
        bus = open_bus("socketcand", "can0", host=hub.host, port=hub.port)
        peer = context.Process(target=_echo_peer, args=(hub.port, args.frames))
        peer.start()
        bus.send(can.Message(arbitration_id=READY_ID, is_extended_id=False))  # joins the hub at once
        _wait_for(bus, READY_ID, 30)  # the peer has joined too
        rtts = []
        for i in range(args.pings):
            start = time.perf_counter()
            bus.send(can.Message(arbitration_id=PING_ID, is_extended_id=False, data=i.to_bytes(4, "big")))
            _wait_for(bus, PONG_ID, 5)
            rtts.append(time.perf_counter() - start)
        start = time.perf_counter()
        for i in range(args.frames):
            bus.send(can.Message(arbitration_id=BULK_ID, is_extended_id=False, data=i.to_bytes(8, "big")))
        bus.send(can.Message(arbitration_id=DONE_ID, is_extended_id=False))
        received = int.from_bytes(_wait_for(bus, DONE_ID, 60).data, "big")
        elapsed = time.perf_counter() - start
        peer.join(10)
        bus.shutdown()
    rtts.sort()
    print(f"hub RTT over {args.pings} ping/pong: median {statistics.median(rtts) * 1e3:.3f} ms, "
          f"p99 {rtts[int(0.99 * (len(rtts) - 1))] * 1e3:.3f} ms")
    print(f"hub throughput: {received}/{args.frames} frames delivered ({args.frames - received} lost) in "
          f"{elapsed:.3f} s = {received / elapsed:,.0f} frames/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
