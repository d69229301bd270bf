"""`seaslug replay LOG`: feed a recorded tlog through the control core open loop and show what changes."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from evaluation.arguments import param_assignment
from evaluation.replay import ReplayError, plot_replay, replay


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("log", type=Path, help="a tlog written by the datalogger (autopilot or seaslug evaluate --log)")
    parser.add_argument("--param", type=param_assignment, action="append", default=[], metavar="NAME=VALUE",
                        help="replay with this parameter changed (repeatable; default: as recorded)")
    parser.add_argument("--plot", type=Path, default=None, metavar="PNG",
                        help="where to draw recorded vs replayed rudder (default: LOG with .replay.png)")


def run(args: argparse.Namespace) -> int:
    try:
        result = replay(args.log, dict(args.param))
    except ReplayError as exc:
        print(f"seaslug replay: {exc}", file=sys.stderr)
        return 1
    summary = result.summary()
    changed = ", ".join(f"{k}={v:g}" for k, v in result.overrides.items()) or "none"
    print(f"replayed {summary['ticks']} control ticks of {args.log} (parameters changed: {changed})")
    print(f"rudder command: identical on {100 * summary['rudder_identical_fraction']:.2f} % of ticks, "
          f"difference max {summary['rudder_diff_max_deg']:.3f} deg, rms {summary['rudder_diff_rms_deg']:.3f} deg")
    print(f"throttle command: identical on {100 * summary['throttle_identical_fraction']:.2f} % of ticks, "
          f"difference max {summary['throttle_diff_max']:.3f}")
    for line in result.refusals:
        print(f"refused on replay, not in the recorded run: {line}")
    for line in result.warnings:
        print(f"warning on replay (open loop): {line}")
    plot_path = args.plot if args.plot is not None else args.log.with_suffix(".replay.png")
    try:
        print(f"wrote {plot_replay(result, plot_path)}")
    except OSError as exc:
        print(f"seaslug replay: cannot write the plot {plot_path}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    return 0
