"""`seaslug can-hub`: run the loopback socketcand-protocol CAN hub until SIGINT/SIGTERM."""
from __future__ import annotations

import argparse
import asyncio
import logging
import signal
import sys

from canbus.hub import CanHub, serve_hub
from seaslug.config import load_config


def configure(parser: argparse.ArgumentParser) -> None:
    sitl = load_config().section("sitl")
    parser.add_argument("--host", default=sitl["can_hub_host"], help="address to listen on (default %(default)s)")
    parser.add_argument("--port", type=int, default=sitl["can_hub_port"], help="TCP port (default %(default)s)")
    parser.add_argument("--channel", default=sitl["can_hub_channel"], help="channel name clients open (default %(default)s)")


async def _serve(host: str, port: int, channel: str) -> None:
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for signum in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(signum, stop.set)
    hub = CanHub(channel)
    server = await serve_hub(host, port, channel, hub)
    bound = server.sockets[0].getsockname()
    print(f"can-hub: serving channel {channel} on {bound[0]}:{bound[1]}", flush=True)
    await stop.wait()
    server.close()
    hub.disconnect_all()
    await server.wait_closed()
    stats = hub.stats
    print(f"can-hub: stopped after {stats.frames_in} frames in, {stats.frames_out} out, "
          f"refused {dict(stats.refused)}", flush=True)


def run(args: argparse.Namespace) -> int:
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(levelname)s %(message)s")
    try:
        asyncio.run(_serve(args.host, args.port, args.channel))
    except OSError as exc:
        print(f"can-hub: cannot listen on {args.host}:{args.port}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    return 0
