"""`seaslug autopilot`: the onboard service, on the boat (socketcan + serial radio) or in SITL."""
from __future__ import annotations

import argparse
import asyncio
import logging
import signal

from seaslug.config import ConfigError, load_config


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", help="TOML configuration file (defaults: seaslug/default_config.toml)")
    parser.add_argument("--can-interface", help="python-can interface, overrides [can] interface")
    parser.add_argument("--can-channel", help="CAN channel, overrides [can] channel")
    parser.add_argument("--endpoint", action="append", metavar="URL",
                        help="MAVLink endpoint (udpout:HOST:PORT, udpin:HOST:PORT, serial:DEVICE:BAUD); "
                             "repeat for several; replaces [mavlink] endpoints")
    parser.add_argument("--log-level", default="INFO", choices=["DEBUG", "INFO", "WARNING", "ERROR"])


def overrides_from_args(args: argparse.Namespace) -> dict:
    overrides: dict = {}
    if args.can_interface:
        overrides.setdefault("can", {})["interface"] = args.can_interface
    if args.can_channel:
        overrides.setdefault("can", {})["channel"] = args.can_channel
    if args.endpoint:
        overrides["mavlink"] = {"endpoints": list(args.endpoint)}
    return overrides


async def _main(cfg) -> None:
    from autopilot.shell import serve

    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for signum in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(signum, stop.set)
    await serve(cfg, stop)


def run(args: argparse.Namespace) -> int:
    logging.basicConfig(level=args.log_level, format="%(asctime)s autopilot %(levelname)s %(name)s: %(message)s")
    try:
        cfg = load_config(args.config, overrides_from_args(args))
    except ConfigError as exc:
        print(f"seaslug autopilot: {exc}")
        return 2
    from canbus.bus import CanBusUnavailable

    try:
        asyncio.run(_main(cfg))
    except CanBusUnavailable as exc:
        logging.getLogger("seaslug.autopilot").error("%s", exc)
        return 1
    except OSError as exc:  # a MAVLink endpoint that cannot be opened: serial device absent, UDP port taken
        logging.getLogger("seaslug.autopilot").error("cannot open a MAVLink endpoint: %s", exc)
        return 1
    except ValueError as exc:  # a malformed endpoint URL or signing key in the configuration
        logging.getLogger("seaslug.autopilot").error("configuration: %s", exc)
        return 2
    return 0
