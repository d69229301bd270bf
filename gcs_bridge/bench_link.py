"""Message throughput of the link layer over loopback UDP and a serial pseudo-terminal; prints figures.

    .venv/bin/python -m gcs_bridge.bench_link [--messages 20000]

A pty does not emulate the baud rate, so serial figures are the software ceiling, not a radio's.
"""
from __future__ import annotations

import argparse
import asyncio
import os
import time

import mavlink_dialect

from .link import MavlinkLink

mav = mavlink_dialect.mavlink()


def controller_data(i: int):
    return mav.MAVLink_controller_data_message(
        i, 1.0, 2.0, 3.0, 4.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 9.8, 1.5, 3, 369628000, -1220016000,
        1.7, 0.5, 0.8, 0, 10.0, -4.0, 1.0, 0.5, 0.05, -0.2, 20.0, -3.0, 1.2, 0.1, 0.5, 0.1, 0.5, 600.0, 2, 0)


async def _wait_for(link: MavlinkLink, url: str, count: int, timeout: float) -> int:
    deadline = time.perf_counter() + timeout
    while link.stats[url].messages_in < count and time.perf_counter() < deadline:
        await asyncio.sleep(0.001)
    return link.stats[url].messages_in


async def bench_udp(messages: int) -> dict:
    async with MavlinkLink(["udpin:127.0.0.1:0"], receive_queue=messages + 1) as receiver:
        port = receiver.endpoints[0].local_address[1]
        async with MavlinkLink([f"udpout:127.0.0.1:{port}"]) as sender:
            start = time.perf_counter()
            for i in range(messages):
                sender.send(controller_data(i))
                # asyncio reads one datagram per loop pass: an unpaced burst overflows the socket buffer
                await asyncio.sleep(0)
            got = await _wait_for(receiver, "udpin:127.0.0.1:0", messages, timeout=5)
            elapsed = time.perf_counter() - start
    return {"sent": messages, "received": got, "seconds": elapsed}


async def bench_serial_out(messages: int) -> dict:
    """Link -> pty master, paced by the endpoint's own back-pressure (no drops expected)."""
    master, slave = os.openpty()
    os.set_blocking(master, False)
    url = f"serial:{os.ttyname(slave)}:57600"
    parser, received = mav.MAVLink(None), [0]
    loop = asyncio.get_running_loop()

    def drain() -> None:
        try:
            received[0] += len(parser.parse_buffer(os.read(master, 65536)) or [])
        except BlockingIOError:
            pass

    loop.add_reader(master, drain)
    try:
        async with MavlinkLink([url]) as link:
            endpoint = link.endpoints[0]
            start = time.perf_counter()
            for i in range(messages):
                while endpoint.queued_frames > 50:
                    await asyncio.sleep(0)
                link.send(controller_data(i))
            deadline = time.perf_counter() + 30
            while received[0] < messages - endpoint.stats.dropped_out and time.perf_counter() < deadline:
                await asyncio.sleep(0.001)
            elapsed = time.perf_counter() - start
            dropped = endpoint.stats.dropped_out
    finally:
        loop.remove_reader(master)
        os.close(master)
        os.close(slave)
    return {"sent": messages, "received": received[0], "dropped": dropped, "seconds": elapsed}


async def bench_serial_in(messages: int) -> dict:
    """pty master -> link parser."""
    master, slave = os.openpty()
    url = f"serial:{os.ttyname(slave)}:57600"
    sender = mav.MAVLink(None, srcSystem=1, srcComponent=1)
    frames = b"".join(controller_data(i).pack(sender) for i in range(messages))
    try:
        async with MavlinkLink([url], receive_queue=messages + 1) as link:
            os.set_blocking(master, False)
            start = time.perf_counter()
            view = memoryview(frames)
            while view:
                try:
                    view = view[os.write(master, view[:4096]):]
                except BlockingIOError:
                    await asyncio.sleep(0)
                await asyncio.sleep(0)
            got = await _wait_for(link, url, messages, timeout=30)
            elapsed = time.perf_counter() - start
    finally:
        os.close(master)
        os.close(slave)
    return {"sent": messages, "received": got, "seconds": elapsed, "bytes": len(frames)}


def _line(name: str, result: dict, frame_bytes: int) -> str:
    rate = result["received"] / result["seconds"]
    extra = f", dropped {result['dropped']}" if "dropped" in result else ""
    return (f"{name:<28} {result['received']:>6}/{result['sent']} msgs in {result['seconds']:.2f} s = "
            f"{rate:8.0f} msg/s, {rate * frame_bytes / 1e6:.2f} MB/s{extra}")


async def run_all(messages: int) -> list[str]:
    frame_bytes = len(controller_data(0).pack(mav.MAVLink(None)))
    return [
        f"CONTROLLER_DATA frame: {frame_bytes} bytes; 100 Hz logging needs {100 * frame_bytes * 10} bit/s",
        _line("udp out -> udp in", await bench_udp(messages), frame_bytes),
        _line("serial pty, link -> peer", await bench_serial_out(messages), frame_bytes),
        _line("serial pty, peer -> link", await bench_serial_in(messages), frame_bytes),
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gcs_bridge.bench_link", description=__doc__.split("\n")[0])
    parser.add_argument("--messages", type=int, default=20000)
    args = parser.parse_args(argv)
    for line in asyncio.run(run_all(args.messages)):
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
