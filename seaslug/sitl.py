"""`seaslug sitl`: the loopback CAN hub, the plant process and the autopilot process, supervised together.

The launcher runs the hub itself and starts `seaslug sim` and `seaslug autopilot` as children joined
by it. Ctrl-C (SIGINT to the process group) or SIGTERM to the launcher stops all of them; a child
that dies stops the others; if the launcher itself is killed, the kernel ends the children
(PR_SET_PDEATHSIG), so nothing is left behind.

The launcher also listens to the boat on a loopback endpoint of its own and prints what an operator
needs to see (`seaslug.sitl_console`). With `--speedup N` it hands both children one clock epoch, so
all of them run on the same sped-up timeline (`seaslug.clock`); `--instance N` moves every port and
the state directory (`seaslug.sitl_instance`).
"""
from __future__ import annotations

import argparse
import ctypes
import select
import signal
import socket
import subprocess
import sys
import threading
import time

from seaslug.clock import check_speedup
from seaslug.config import ConfigError, load_config
from seaslug.sitl_instance import check_instance, sitl_instance

CHILD_STOP_TIMEOUT_S = 10.0
_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


def _checked(convert, check):
    """An argparse type: `convert` the text, then `check` the value; either's ValueError is the message."""
    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a {'whole ' if convert is int else ''}number: {text!r}") from None
        try:
            return check(value)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    return parse


_speedup = _checked(float, check_speedup)
_instance = _checked(int, check_instance)


def _endpoint_url(text: str) -> str:
    from gcs_bridge.endpoints import endpoint_from_url

    try:
        endpoint_from_url(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def _add_own_arguments(parser: argparse.ArgumentParser) -> None:
    """The launcher's own options; everything else on the command line is the plant's."""
    parser.add_argument("--config", help="TOML configuration file for the autopilot, only the keys that "
                                         "differ (default: none, seaslug/default_config.toml as it is)")
    parser.add_argument("--autopilot-log-level", default="INFO", choices=["DEBUG", "INFO", "WARNING", "ERROR"],
                        help="the autopilot's log messages from this level up (default %(default)s)")
    parser.add_argument("--speedup", type=_speedup, default=1.0, metavar="N",
                        help="run plant, autopilot and every timer N times faster than the wall clock "
                             "(default %(default)s: real time; QGC and MAVSDK keep up to about 10)")
    parser.add_argument("--instance", type=_instance, default=0, metavar="N",
                        help="run boat N beside others: system id N+1, CAN hub port and plant control port "
                             "+10 N, MAVSDK on 14540+N, QGC on 14550 for all, state in [sitl] "
                             "state_directory/N (default %(default)s)")
    parser.add_argument("--out", action="append", type=_endpoint_url, default=[], metavar="URL",
                        help="also send MAVLink to this endpoint, in the form of [mavlink] endpoints "
                             "(udpout:HOST:PORT, udpin:HOST:PORT, serial:DEVICE:BAUD); repeatable "
                             "(default: none)")
    parser.add_argument("--wipe", action="store_true",
                        help="start with default parameters and no mission, forgetting this instance's "
                             "stored ones (default: parameters kept from the last run)")
    parser.add_argument("--resume-mission", action="store_true",
                        help="load the mission, and the waypoint it had reached, that the last run of this "
                             "instance left (default: start with no mission)")


def _own_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="seaslug sitl", add_help=False)
    _add_own_arguments(parser)
    return parser


def configure(parser: argparse.ArgumentParser) -> None:
    _add_own_arguments(parser)
    from sim.cli import add_plant_arguments

    add_plant_arguments(parser.add_argument_group("plant (passed on to `seaslug sim`)"))
    parser.epilog = ("QGroundControl on this machine connects by itself (UDP 14550); MAVSDK scripts use "
                     "udpin://0.0.0.0:14540 (14540+N for --instance N).")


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


def _console_socket() -> socket.socket:
    """The loopback UDP socket the autopilot sends the launcher's copy of its MAVLink to."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.setblocking(False)
    return sock


def _forget_state(instance, wipe: bool, resume_mission: bool) -> list[str]:
    """Remove what this run must not start with; returns what was removed, for the console."""
    doomed = [instance.mission_path] if wipe or not resume_mission else []
    if wipe:
        doomed.append(instance.parameters_path)
    removed = []
    for path in doomed:
        if path.exists():
            path.unlink()
            removed.append(path.name)
    return removed


def run(args: argparse.Namespace) -> int:
    own, plant_args = _own_parser().parse_known_args(args.argv)
    try:
        cfg = load_config(own.config)
        instance = sitl_instance(cfg, own.instance)
    except (ConfigError, ValueError) as exc:
        print(f"seaslug sitl: {exc}", file=sys.stderr)
        return 2
    from canbus.hub import HubThread

    sitl = cfg.section("sitl")
    try:
        instance.state_directory.mkdir(parents=True, exist_ok=True)
        removed = _forget_state(instance, own.wipe, own.resume_mission)
    except OSError as exc:
        print(f"seaslug sitl: cannot use the state directory {instance.state_directory}: {exc.strerror or exc}",
              file=sys.stderr)
        return 1
    hub = HubThread(sitl["can_hub_host"], instance.can_hub_port, sitl["can_hub_channel"])
    try:
        hub.start()
    except OSError as exc:
        print(f"seaslug sitl: cannot start the CAN hub on {sitl['can_hub_host']}:{instance.can_hub_port}: "
              f"{exc.strerror or exc} (is another SITL running as instance {instance.number}? "
              f"--instance picks another)", file=sys.stderr)
        return 1

    supervisor = Supervisor()
    interrupted = threading.Event()

    def on_signal(signum, _frame) -> None:
        interrupted.set()

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    console = _console_socket()
    clock = ["--speedup", repr(own.speedup), "--clock-epoch", repr(time.monotonic())]
    seaslug = [sys.executable, "-m", "seaslug.cli"]
    bus = ["--can-interface", "socketcand", "--can-host", sitl["can_hub_host"],
           "--can-port", str(hub.port), "--can-channel", sitl["can_hub_channel"]]
    autopilot = [*seaslug, "autopilot", "--can-interface", "socketcand", "--log-level", own.autopilot_log_level,
                 "--sitl-instance", str(instance.number), *clock,
                 "--out", f"udpout:127.0.0.1:{console.getsockname()[1]}"]
    for url in own.out:
        autopilot += ["--out", url]
    if own.config:
        autopilot += ["--config", own.config]
    if not any(arg.split("=")[0] == "--control-port" for arg in plant_args):
        plant_args = ["--control-port", str(instance.plant_control_port), *plant_args]
    supervisor.start("plant", [*seaslug, "sim", *bus, *clock, *plant_args])
    supervisor.start("autopilot", autopilot)
    endpoints = [instance.endpoint(url) for url in cfg.section("mavlink")["endpoints"]] + own.out
    speed = f" at {own.speedup:g}x real time" if own.speedup != 1 else ""
    print(f"seaslug sitl: boat {instance.system_id} (instance {instance.number}){speed}; MAVLink to "
          f"{', '.join(endpoints)}; state in {instance.state_directory}"
          f"{' (' + ' and '.join(removed) + ' removed)' if removed else ''}. Ctrl-C stops.", flush=True)

    from seaslug.sitl_console import ConsoleEcho

    import mavlink_dialect

    parser = mavlink_dialect.mavlink().MAVLink(None)
    parser.robust_parsing = True
    echo = ConsoleEcho(instance.system_id, f"; MAVSDK: udpin://0.0.0.0:{instance.mavsdk_port}")
    exit_code = 0
    while not interrupted.is_set():
        readable, _, _ = select.select([console], [], [], 0.2)
        while readable:
            try:
                datagram = console.recv(65536)
            except BlockingIOError:
                break
            for message in parser.parse_buffer(datagram) or ():
                for line in echo.feed(message):
                    print(line, flush=True)
        exited = supervisor.first_exit()
        if exited is not None:
            name, code = exited
            print(f"seaslug sitl: {name} exited with code {code}; stopping", file=sys.stderr)
            exit_code = 1
            break
    supervisor.stop_all(signal.SIGTERM)
    hub.stop()
    console.close()
    print("seaslug sitl: stopped", flush=True)
    return exit_code
