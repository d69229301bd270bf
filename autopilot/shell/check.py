"""`seaslug autopilot --check`: a dry run on the dock that never starts the control loop.

The configuration has been read (and its ranges checked) before this runs. Then the CAN interface is
opened and listened to, and every MAVLink endpoint is opened the way the service would open it: the
radio's serial port (listened to for what it hears), a UDP port to listen on, a ground station's
address. Each check prints one line, "ok" or "FAIL" with what to do; the exit code is 0 only if all
passed.
"""
from __future__ import annotations

import socket
import time
from dataclasses import dataclass

import can

from autopilot.shell.service import open_bus_from_config
from canbus.bus import CanBusUnavailable

LISTEN_S = 2.0


@dataclass(frozen=True)
class CheckResult:
    ok: bool
    text: str

    def line(self) -> str:
        return f"{'ok  ' if self.ok else 'FAIL'} {self.text}"


def check_can(cfg, listen_s: float = LISTEN_S) -> CheckResult:
    interface, channel = cfg.section("can")["interface"], cfg.section("can")["channel"]
    name = f"CAN {interface} {channel if interface != 'socketcand' else cfg.section('sitl')['can_hub_channel']}"
    try:
        bus = open_bus_from_config(cfg)
    except CanBusUnavailable as exc:
        return CheckResult(False, f"{name}: {exc}")
    frames, ids = 0, set()
    try:
        deadline = time.monotonic() + listen_s
        while (remaining := deadline - time.monotonic()) > 0:
            try:
                frame = bus.recv(timeout=remaining)
            except (can.CanError, OSError) as exc:
                return CheckResult(False, f"{name}: receiving failed: {exc}")
            if frame is not None:
                frames += 1
                ids.add(frame.arbitration_id)
    finally:
        bus.shutdown()
    if not frames:
        return CheckResult(False, f"{name}: open, but no frame in {listen_s:g} s: are the nodes powered, is the "
                                  f"bus terminated (120 ohm at each end) and at {cfg.section('can')['bitrate']} bit/s?")
    return CheckResult(True, f"{name}: {frames} frames with {len(ids)} identifiers in {listen_s:g} s")


def _check_serial(url: str, device: str, baud: int, listen_s: float) -> CheckResult:
    import serial

    import mavlink_dialect

    try:
        port = serial.Serial(device, baud, timeout=0.1, exclusive=True)
    except serial.SerialException as exc:
        errno_ = getattr(exc, "errno", None)
        if errno_ == 2:
            why = "no such device: is the radio plugged in? (`ls /dev/serial/by-id/` lists USB serial devices)"
        elif errno_ == 13:
            why = "permission denied: add the service user to group dialout (`sudo usermod -aG dialout seaslug`)"
        elif errno_ == 11:
            why = "locked by another program (`fuser` on the device names it)"
        else:
            why = str(exc)
        return CheckResult(False, f"radio {url}: {why}")
    parser = mavlink_dialect.mavlink().MAVLink(None)
    parser.robust_parsing = True
    heard, kinds = 0, set()
    try:
        deadline = time.monotonic() + listen_s
        while time.monotonic() < deadline:
            data = port.read(1024)
            heard += len(data)
            for msg in parser.parse_buffer(data) or ():
                if msg.get_type() != "BAD_DATA":
                    kinds.add(msg.get_type())
    finally:
        port.close()
    if kinds:
        return CheckResult(True, f"radio {url}: open; heard {', '.join(sorted(kinds))} in {listen_s:g} s")
    if heard:
        return CheckResult(True, f"radio {url}: open; {heard} bytes in {listen_s:g} s but no MAVLink: are both "
                                 f"radios at {baud} baud with the same air speed and NET_ID?")
    return CheckResult(True, f"radio {url}: open at {baud} baud; nothing heard in {listen_s:g} s (normal until "
                             f"the ground station talks)")


def _check_udp(url: str, scheme: str, host: str, port: int) -> CheckResult:
    try:
        address = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM)[0][4]
    except socket.gaierror as exc:
        return CheckResult(False, f"{url}: cannot resolve {host!r}: {exc.strerror}")
    if scheme == "udpout":
        return CheckResult(True, f"{url}: sends to {address[0]}:{address[1]}")
    with socket.socket(socket.AF_INET6 if ":" in address[0] else socket.AF_INET, socket.SOCK_DGRAM) as probe:
        try:
            probe.bind(address)
        except OSError as exc:
            return CheckResult(False, f"{url}: cannot listen on {host}:{port}: {exc.strerror or exc} (is the "
                                      f"autopilot already running?)")
    return CheckResult(True, f"{url}: can listen on {host}:{port}")


def check_endpoint(url: str, listen_s: float = LISTEN_S) -> CheckResult:
    scheme, _, rest = url.partition(":")
    target, _, number = rest.rpartition(":")
    if scheme == "serial":
        return _check_serial(url, target, int(number), listen_s)
    return _check_udp(url, scheme, target, int(number))


def run_checks(cfg, listen_s: float = LISTEN_S) -> int:
    vehicle, mavlink = cfg.section("vehicle"), cfg.section("mavlink")
    print(f"ok   configuration: system id {vehicle['system_id']}, profile {mavlink['profile']}, telemetry "
          f"{mavlink['telemetry']}, signing {'on' if mavlink['signing_key'] else 'off'}", flush=True)
    results = [check_can(cfg, listen_s)]
    print(results[0].line(), flush=True)
    for url in mavlink["endpoints"]:
        results.append(check_endpoint(url, listen_s))
        print(results[-1].line(), flush=True)
    failed = sum(not result.ok for result in results)
    print(f"seaslug autopilot --check: {'all passed' if not failed else f'{failed} failed'}; the control loop "
          f"was not started", flush=True)
    return 0 if not failed else 1
