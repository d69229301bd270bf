"""Opening the SeaSlug CAN bus through any python-can interface.

Field: `socketcan` on `can0`. SITL: `socketcand` against the loopback hub (`seaslug can-hub`). The
caller names the interface and channel, as `can.Bus` takes them; this package reads no configuration.
"""
from __future__ import annotations

import errno
import logging
import socket
from pathlib import Path

import can


# python-can's socketcand client logs a WARNING for every TCP read that ends mid-frame, which is normal
# at high frame rates; only that message is dropped, its other warnings (bad data) stay visible.
_SOCKETCAND_LOGGER = "can.interfaces.socketcand.socketcand"


def _not_incomplete_message(record: logging.LogRecord) -> bool:
    return not record.getMessage().startswith("Got incomplete message")


SEASLUG_BITRATE = 250_000   # firmware NODE_CAN_BAUD
IFF_UP = 0x1                # /sys/class/net/<interface>/flags


class CanBusUnavailable(OSError):
    """The configured CAN interface could not be opened; the message says which and why."""


def open_bus(interface: str, channel: str, **kwargs) -> can.BusABC:
    """`can.Bus(interface=..., channel=..., **kwargs)` with a clear error when it cannot be opened.

    For `socketcand`, pass host= and port=. For `socketcan`, a missing or down interface is refused
    with the command that brings it up (bitrate= goes into that command).
    """
    if interface == "socketcan":
        _check_socketcan_up(channel, kwargs.get("bitrate") or SEASLUG_BITRATE)
    if interface == "socketcand":
        missing = {"host", "port"} - set(kwargs)
        if missing:
            raise CanBusUnavailable(f"socketcand needs {sorted(missing)}")
        _check_listening(kwargs["host"], kwargs["port"])
        socketcand_log = logging.getLogger(_SOCKETCAND_LOGGER)
        if _not_incomplete_message not in socketcand_log.filters:
            socketcand_log.addFilter(_not_incomplete_message)
    try:
        return can.Bus(interface=interface, channel=channel, **kwargs)
    except (can.CanError, OSError, ValueError, ImportError) as exc:
        if interface == "socketcan" and getattr(exc, "errno", None) == errno.EAFNOSUPPORT:
            raise CanBusUnavailable("this kernel has no SocketCAN: load it with `sudo modprobe can_raw`, then "
                                    f"`{socketcan_up_command(channel, kwargs.get('bitrate') or SEASLUG_BITRATE)}`") from exc
        where = f"{kwargs['host']}:{kwargs['port']} " if interface == "socketcand" else ""
        raise CanBusUnavailable(f"cannot open CAN interface {interface!r} channel {channel!r} {where}: {exc}") from exc


def socketcan_up_command(channel: str, bitrate: int = SEASLUG_BITRATE) -> str:
    return f"sudo ip link set {channel} up type can bitrate {bitrate}"


def _check_socketcan_up(channel: str, bitrate: int, sys_class_net: Path = Path("/sys/class/net")) -> None:
    # python-can binds to a down interface without complaint; every send then fails with ENETDOWN.
    device = sys_class_net / channel
    if not device.exists():
        raise CanBusUnavailable(
            f"there is no SocketCAN interface {channel!r}: plug in the CAN adapter (`ip link show` lists the "
            f"interfaces; a USB adapter appears as can0) and bring it up with `{socketcan_up_command(channel, bitrate)}`")
    try:
        flags = int((device / "flags").read_text(), 16)
    except (OSError, ValueError):
        return  # cannot tell; python-can reports what goes wrong when it opens the interface
    if not flags & IFF_UP:
        raise CanBusUnavailable(f"SocketCAN interface {channel!r} is down: bring it up with "
                                f"`{socketcan_up_command(channel, bitrate)}`")


def _check_listening(host: str, port: int) -> None:
    # python-can's socketcand client retries a refused connect in a tight loop for 10 s; fail fast instead.
    try:
        socket.create_connection((host, port), timeout=2).close()
    except OSError as exc:
        raise CanBusUnavailable(
            f"no CAN hub listening on {host}:{port} ({exc.strerror or exc}); start it with `seaslug can-hub`"
        ) from exc
