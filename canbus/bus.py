"""Opening the SeaSlug CAN bus through any python-can interface.

Field: `socketcan` on `can0` (the [can] section). SITL: `socketcand` against the loopback hub
(`seaslug can-hub`, host/port/channel from the [sitl] section).
"""
from __future__ import annotations

import logging
import socket

import can

from seaslug.config import Config


# python-can's socketcand client logs a WARNING for every TCP read that ends mid-frame, which is normal
# at high frame rates; only that message is dropped, its other warnings (bad data) stay visible.
_SOCKETCAND_LOGGER = "can.interfaces.socketcand.socketcand"


def _not_incomplete_message(record: logging.LogRecord) -> bool:
    return not record.getMessage().startswith("Got incomplete message")


class CanBusUnavailable(OSError):
    """The configured CAN interface could not be opened; the message says which and why."""


def open_bus(interface: str, channel: str, **kwargs) -> can.BusABC:
    """`can.Bus(interface=..., channel=..., **kwargs)` with a clear error when it cannot be opened.

    For `socketcand`, pass host= and port=.
    """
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
        where = f"{kwargs['host']}:{kwargs['port']} " if interface == "socketcand" else ""
        raise CanBusUnavailable(f"cannot open CAN interface {interface!r} channel {channel!r} {where}: {exc}") from exc


def _check_listening(host: str, port: int) -> None:
    # python-can's socketcand client retries a refused connect in a tight loop for 10 s; fail fast instead.
    try:
        socket.create_connection((host, port), timeout=2).close()
    except OSError as exc:
        raise CanBusUnavailable(
            f"no CAN hub listening on {host}:{port} ({exc.strerror or exc}); start it with `seaslug can-hub`"
        ) from exc


def open_bus_from_config(cfg: Config) -> can.BusABC:
    """The bus named by the configuration's [can] section ([sitl] host/port/channel for socketcand)."""
    can_cfg = cfg.section("can")
    interface = can_cfg["interface"]
    if interface == "socketcand":
        sitl = cfg.section("sitl")
        return open_bus("socketcand", sitl["can_hub_channel"], host=sitl["can_hub_host"], port=sitl["can_hub_port"])
    return open_bus(interface, can_cfg["channel"], bitrate=can_cfg["bitrate"])
