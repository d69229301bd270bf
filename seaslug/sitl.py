"""`seaslug sitl`: the loopback CAN hub, the plant process and the autopilot process, supervised together.

The launcher runs the hub itself and starts `seaslug sim` and `seaslug autopilot` as children joined
by it. Ctrl-C (SIGINT to the process group) or SIGTERM to the launcher stops all of them; a child
that dies stops the others; if the launcher itself is killed, the kernel ends the children
(PR_SET_PDEATHSIG), so nothing is left behind.
"""
from __future__ import annotations

import argparse
import ctypes
import signal
import subprocess
import sys
import threading
import time

from seaslug.config import ConfigError, load_config

CHILD_STOP_TIMEOUT_S = 10.0
_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


def _add_own_arguments(parser: argparse.ArgumentParser) -> None:
    """The launcher's own options; everything else on the command line is the plant's."""
    parser.add_argument("--config", help="TOML configuration file for the autopilot (see seaslug/default_config.toml)")
    parser.add_argument("--autopilot-log-level", default="INFO", choices=["DEBUG", "INFO", "WARNING", "ERROR"])
    parser.add_argument("--uncalibrated-rudder", action="store_true",
                        help="start the plant's rudder uncalibrated, as on the boat: it moves only after a "
                             "calibration (joystick button 9, or PREFLIGHT_CALIBRATION param7=1). "
                             "By default SITL starts with the rudder calibrated, ready to drive")


def _own_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="seaslug sitl", add_help=False)
    _add_own_arguments(parser)
    return parser


def configure(parser: argparse.ArgumentParser) -> None:
    _add_own_arguments(parser)
    from sim.cli import add_plant_arguments

    add_plant_arguments(parser.add_argument_group("plant (passed on to `seaslug sim`)"))
    parser.epilog = ("QGroundControl on this machine connects by itself (UDP 14550); MAVSDK scripts use "
                     "udpin://0.0.0.0:14540.")


class Supervisor:
    def __init__(self) -> None:
        self.children: list[tuple[str, subprocess.Popen]] = []
        self.stopping = threading.Event()

    def start(self, name: str, argv: list[str]) -> None:
        self.children.append((name, subprocess.Popen(argv, preexec_fn=_die_with_parent)))

    def stop_all(self, signum: int = signal.SIGTERM) -> None:
        self.stopping.set()
        for _name, proc in self.children:
            if proc.poll() is None:
                proc.send_signal(signum)
        deadline = time.monotonic() + CHILD_STOP_TIMEOUT_S
        for name, proc in self.children:
            try:
                proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                print(f"seaslug sitl: {name} did not stop in {CHILD_STOP_TIMEOUT_S:.0f} s; killing it", file=sys.stderr)
                proc.kill()
                proc.wait()

    def first_exit(self) -> tuple[str, int] | None:
        for name, proc in self.children:
            code = proc.poll()
            if code is not None:
                return name, code
        return None


def run(args: argparse.Namespace) -> int:
    own, plant_args = _own_parser().parse_known_args(args.argv)
    try:
        cfg = load_config(own.config)
    except ConfigError as exc:
        print(f"seaslug sitl: {exc}", file=sys.stderr)
        return 2
    from canbus.hub import HubThread

    sitl = cfg.section("sitl")
    hub = HubThread(sitl["can_hub_host"], sitl["can_hub_port"], sitl["can_hub_channel"])
    try:
        hub.start()
    except OSError as exc:
        print(f"seaslug sitl: cannot start the CAN hub on {sitl['can_hub_host']}:{sitl['can_hub_port']}: "
              f"{exc.strerror or exc} (is another SITL running?)", file=sys.stderr)
        return 1

    supervisor = Supervisor()
    interrupted = threading.Event()

    def on_signal(signum, _frame) -> None:
        interrupted.set()

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    seaslug = [sys.executable, "-m", "seaslug.cli"]
    bus = ["--can-interface", "socketcand", "--can-host", sitl["can_hub_host"],
           "--can-port", str(hub.port), "--can-channel", sitl["can_hub_channel"]]
    autopilot = [*seaslug, "autopilot", "--can-interface", "socketcand", "--log-level", own.autopilot_log_level]
    if own.config:
        autopilot += ["--config", own.config]
    if not own.uncalibrated_rudder and "--rudder-calibrated" not in plant_args:
        plant_args = ["--rudder-calibrated", *plant_args]
    supervisor.start("plant", [*seaslug, "sim", *bus, *plant_args])
    supervisor.start("autopilot", autopilot)
    endpoints = ", ".join(cfg.section("mavlink")["endpoints"])
    print(f"seaslug sitl: plant and autopilot running; MAVLink to {endpoints}. Ctrl-C stops.", flush=True)

    exit_code = 0
    while not interrupted.wait(0.2):
        exited = supervisor.first_exit()
        if exited is not None:
            name, code = exited
            print(f"seaslug sitl: {name} exited with code {code}; stopping", file=sys.stderr)
            exit_code = 1
            break
    supervisor.stop_all(signal.SIGTERM)
    hub.stop()
    print("seaslug sitl: stopped", flush=True)
    return exit_code
