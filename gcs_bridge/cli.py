"""`seaslug bridge`: forward MAVLink between endpoints, e.g. a serial radio and ground stations on UDP.

    seaslug bridge --from serial:/dev/ttyUSB0:57600 --to udpout:127.0.0.1:14550 --to udpin:0.0.0.0:14551

Every message goes on unchanged (system id, sequence, signature): to the peer its target was last
heard on, or, untargeted, to every other peer, so several ground stations share one radio and each
gets its own ACKs. Ctrl-C (or SIGTERM) stops it and prints the per-endpoint counters.
"""
from __future__ import annotations

import argparse
import asyncio
import signal
import sys

from .endpoints import endpoint_from_url
from .link import MavlinkLink


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--from", dest="source", required=True, metavar="URL",
                        help="vehicle-side endpoint: serial:DEVICE:BAUD, udpin:HOST:PORT or udpout:HOST:PORT")
    parser.add_argument("--to", dest="targets", action="append", required=True, metavar="URL",
                        help="ground-side endpoint; repeat for several ground stations")
    parser.add_argument("--serial-queue", type=int, default=100, metavar="FRAMES",
                        help="frames a stalled serial radio may queue before the oldest are dropped (default %(default)s)")


class Bridge:
    """All endpoints on one MavlinkLink; every received message is forwarded."""

    def __init__(self, urls: list[str], *, serial_queue_frames: int = 100) -> None:
        """ValueError, naming the URL, for a malformed endpoint."""
        self.link = MavlinkLink([
            endpoint_from_url(url, queue_frames=serial_queue_frames) if url.startswith("serial:")
            else endpoint_from_url(url)
            for url in urls])

    async def run(self, stop: asyncio.Event, on_ready=lambda: None) -> None:
        async with self.link:
            on_ready()
            forwarding = asyncio.ensure_future(self._forward_forever())
            await stop.wait()
            forwarding.cancel()
            await asyncio.gather(forwarding, return_exceptions=True)

    async def _forward_forever(self) -> None:
        async for received in self.link:
            self.link.forward(received)

    def report(self) -> str:
        lines = []
        for endpoint in self.link.endpoints:
            parsed, moved = self.link.stats[endpoint.url], endpoint.stats
            lines.append(f"{endpoint.url}: in {parsed.messages_in} msgs / {moved.bytes_in} B, "
                         f"out {moved.frames_out} frames / {moved.bytes_out} B, bad {parsed.bad_data}, "
                         f"dropped out {moved.dropped_out}, send errors {moved.send_errors}")
        return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    try:
        bridge = Bridge([args.source, *args.targets], serial_queue_frames=args.serial_queue)
    except ValueError as exc:
        print(f"seaslug bridge: {exc}", file=sys.stderr)
        return 2

    async def main() -> None:
        stop = asyncio.Event()
        loop = asyncio.get_running_loop()
        for signum in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(signum, stop.set)
        await bridge.run(stop, on_ready=lambda: print(
            f"seaslug bridge: forwarding between {', '.join(e.url for e in bridge.link.endpoints)}",
            file=sys.stderr, flush=True))

    try:
        asyncio.run(main())
    except OSError as exc:
        print(f"seaslug bridge: {exc}", file=sys.stderr)
        return 1
    print(bridge.report(), file=sys.stderr)
    return 0
