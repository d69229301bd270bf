"""`seaslug autopilot`: the onboard service, on the boat (socketcan + serial radio) or in SITL."""
from __future__ import annotations

import argparse
import asyncio
import logging
import signal
import sys

from seaslug.clock import add_clock_arguments, clock_from_args
from seaslug.config import ConfigError, load_config


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", help="TOML configuration file with the keys that differ from the "
                                         "defaults (default: none, seaslug/default_config.toml as it is)")
    parser.add_argument("--can-interface", help="python-can interface (default: [can] interface)")
    parser.add_argument("--can-channel", help="CAN channel (default: [can] channel)")
    parser.add_argument("--endpoint", action="append", metavar="URL",
                        help="MAVLink endpoint (udpout:HOST:PORT, udpin:HOST:PORT, serial:DEVICE:BAUD); "
                             "repeat for several; replaces [mavlink] endpoints (default: those endpoints)")
    parser.add_argument("--out", action="append", default=[], metavar="URL",
                        help="an extra MAVLink endpoint besides [mavlink] endpoints, in the same form; "
                             "repeatable (default: none)")
    parser.add_argument("--sitl-instance", type=int, metavar="N",
                        help="run as SITL instance N: system id N+1, its CAN hub port and MAVSDK port "
                             "14540+N, state under [sitl] state_directory/N (default: not SITL; "
                             "`seaslug sitl` passes it)")
    parser.add_argument("--log-level", default="INFO", choices=["DEBUG", "INFO", "WARNING", "ERROR"],
                        help="log messages from this level up (default %(default)s)")
    parser.add_argument("--check", action="store_true",
                        help="dry run: check the configuration, listen to the CAN interface and open every "
                             "MAVLink endpoint (radio included) for 2 s each, then exit without starting the "
                             "control loop; exit code 0 only if all passed")
    add_clock_arguments(parser)


def config_from_args(args: argparse.Namespace):
    """The configuration the options describe (ConfigError or ValueError says what is wrong)."""
    from seaslug.sitl_instance import sitl_instance

    overrides = overrides_from_args(args)
    cfg = load_config(args.config, overrides)
    if args.sitl_instance is not None:
        overrides.update(sitl_instance(cfg, args.sitl_instance).config_overrides(cfg))
        cfg = load_config(args.config, overrides)
    if args.out:
        overrides["mavlink"] = {"endpoints": [*cfg.section("mavlink")["endpoints"], *args.out]}
        cfg = load_config(args.config, overrides)
    return cfg


def overrides_from_args(args: argparse.Namespace) -> dict:
    overrides: dict = {}
    if args.can_interface:
        overrides.setdefault("can", {})["interface"] = args.can_interface
    if args.can_channel:
        overrides.setdefault("can", {})["channel"] = args.can_channel
    if args.endpoint:
        overrides["mavlink"] = {"endpoints": list(args.endpoint)}
    return overrides


async def _main(cfg, clock) -> None:
    from autopilot.shell.service import serve

    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for signum in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(signum, stop.set)
    await serve(cfg, stop, clock=clock)


def run(args: argparse.Namespace) -> int:
    logging.basicConfig(level=args.log_level, format="%(asctime)s autopilot %(levelname)s %(name)s: %(message)s")
    try:
        clock = clock_from_args(args)
        cfg = config_from_args(args)
    except (ConfigError, ValueError) as exc:
        print(f"seaslug autopilot: {exc}", file=sys.stderr)
        return 2
    if args.check:
        from autopilot.shell.check import run_checks

        return run_checks(cfg)
    from canbus.bus import CanBusUnavailable

    try:
        asyncio.run(_main(cfg, clock))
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
