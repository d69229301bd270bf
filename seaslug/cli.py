"""`seaslug` command line: one subcommand per capability, each owned by its package.

Each subcommand module exposes `configure(parser)` and `run(args) -> int`. Modules are imported only
when their subcommand runs, so `seaslug --help` stays fast and one package's import error cannot
break the others.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.metadata
import sys

# name -> (module, one-line help)
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "sitl": ("seaslug.sitl", "start the SITL plant and the autopilot, ready for QGroundControl on UDP 14550"),
    "sim": ("sim.cli", "run the SITL plant process on a CAN bus"),
    "autopilot": ("autopilot.shell.cli", "run the autopilot service (field or SITL)"),
    "can-hub": ("canbus.cli", "run the loopback CAN hub (socketcand protocol) that joins SITL processes"),
    "bridge": ("gcs_bridge.cli", "run the MAVLink link layer standalone (e.g. serial radio to UDP)"),
    "mission": ("survey.cli", "plan, preview, upload, download and watch missions"),
    "vehicle": ("survey.vehicle_cli", "status, mode, arm/disarm and parameters of the boat (a small ground station)"),
    "log": ("survey.cli_log", "export a run's tlog as survey data (NetCDF, CSV, GeoJSON, GPX), map or summarise it"),
    "evaluate": ("evaluation.cli_evaluate", "run thesis missions in lockstep SITL and report crosstrack"),
    "replay": ("evaluation.cli_replay", "replay a recorded log through the control core"),
    "sweep": ("evaluation.cli_sweep", "run a batch of evaluations over a grid of conditions"),
    "bench": ("evaluation.cli_bench", "print performance figures of the control loop and links"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="seaslug", description="SeaSlug autonomous surface vessel autopilot")
    parser.add_argument("--version", action="version", version=f"%(prog)s {importlib.metadata.version('seaslug')}",
                        help="print the installed version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (_module, help_text) in SUBCOMMANDS.items():
        sub.add_parser(name, help=help_text, add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    if not argv or argv[0] not in SUBCOMMANDS:
        parser.parse_args(argv or ["--help"])
        return 2
    name = argv[0]
    module_name, help_text = SUBCOMMANDS[name]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name and module_name.startswith(exc.name):
            print(f"seaslug {name}: not available in this build ({exc})", file=sys.stderr)
            return 2
        raise
    sub_parser = argparse.ArgumentParser(prog=f"seaslug {name}", description=help_text)
    module.configure(sub_parser)
    args = sub_parser.parse_args(argv[1:])
    args.argv = argv[1:]  # as given, for subcommands that pass options on to a child process
    return int(module.run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
