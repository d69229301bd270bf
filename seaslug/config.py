"""Configuration: the packaged default TOML, overlaid by a user file and command-line overrides."""
from __future__ import annotations

import copy
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any


class ConfigError(ValueError):
    """A configuration file or value that cannot be used; the message says which and why."""


def default_config_text() -> str:
    return resources.files("seaslug").joinpath("default_config.toml").read_text()


def _merge(base: dict[str, Any], override: dict[str, Any], where: str = "") -> dict[str, Any]:
    merged = copy.deepcopy(base)
    for key, value in override.items():
        path = f"{where}{key}"
        if key not in base:
            raise ConfigError(f"unknown configuration key '{path}'")
        if isinstance(base[key], dict):
            if not isinstance(value, dict):
                raise ConfigError(f"'{path}' must be a table")
            merged[key] = _merge(base[key], value, path + ".")
        else:
            if type(value) is not type(base[key]) and not (isinstance(base[key], float) and isinstance(value, int)):
                raise ConfigError(f"'{path}' must be of type {type(base[key]).__name__}, got {value!r}")
            merged[key] = float(value) if isinstance(base[key], float) else value
    return merged


@dataclass(frozen=True)
class Config:
    """Nested dict of settings with attribute access by section: cfg.section('can')['channel']."""

    data: dict[str, Any]

    def section(self, name: str) -> dict[str, Any]:
        return self.data[name]

    def path(self, section: str, key: str) -> Path | None:
        value = self.data[section][key]
        return Path(value).expanduser() if value else None


def _in_range(data: dict[str, Any], section: str, key: str, low: float, high: float, why: str) -> None:
    value = data[section][key]
    if not low <= value <= high:  # NaN fails too
        raise ConfigError(f"[{section}] {key} = {value!r} is out of range: {why}")


def check_ranges(data: dict[str, Any]) -> None:
    """Refuse, with one sentence, every value outside the range the boat or its protocols can use."""
    from gcs_bridge.endpoints import endpoint_from_url
    from gcs_bridge.link import signing_key_from_hex
    from autopilot.mavlink.profiles import PROFILES
    from autopilot.mavlink.telemetry import STREAM_SETS

    for key in ("system_id", "component_id"):
        _in_range(data, "vehicle", key, 1, 255, f"MAVLink {key.replace('_', ' ')}s are 1..255")
    _in_range(data, "can", "bitrate", 10_000, 1_000_000, "classic CAN runs at 10 kbit/s to 1 Mbit/s")
    mavlink = data["mavlink"]
    for url in mavlink["endpoints"]:
        if not isinstance(url, str):
            raise ConfigError(f"[mavlink] endpoints must be strings, got {url!r}")
        try:
            endpoint_from_url(url)
        except ValueError as exc:
            raise ConfigError(f"[mavlink] endpoints: {exc}") from None
    if mavlink["profile"] not in PROFILES:
        raise ConfigError(f"[mavlink] profile = {mavlink['profile']!r} is unknown; choose one of {sorted(PROFILES)}")
    if mavlink["telemetry"] not in STREAM_SETS:
        raise ConfigError(f"[mavlink] telemetry = {mavlink['telemetry']!r} is unknown; "
                          f"choose one of {sorted(STREAM_SETS)}")
    try:
        signing_key_from_hex(mavlink["signing_key"])
    except ValueError as exc:
        raise ConfigError(f"[mavlink] {exc}") from None
    _in_range(data, "log", "max_file_mb", 1, 1024 * 1024, "a log file is 1 MiB to 1 TiB")
    log = data["log"]
    if log["keep_mb"] != 0:
        _in_range(data, "log", "keep_mb", log["max_file_mb"], 10_000_000,
                  f"0 keeps every log, otherwise from max_file_mb ({log['max_file_mb']}) to 10000000 MB")
    _in_range(data, "log", "keep_days", 0, 3650, "0 is no age limit, otherwise up to 3650 days")
    _in_range(data, "sitl", "can_hub_port", 1, 65535, "TCP ports are 1..65535")


def load_config(path: str | Path | None = None, overrides: dict[str, Any] | None = None) -> Config:
    """Load the defaults, then the file at `path` (if any), then `overrides` (nested dict); check ranges."""
    data = tomllib.loads(default_config_text())
    if path is not None:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as exc:
            raise ConfigError(f"cannot read configuration file {path}: {exc.strerror}") from exc
        except UnicodeDecodeError as exc:
            raise ConfigError(f"configuration file {path} is not UTF-8 text: {exc}") from exc
        try:
            user = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"configuration file {path} is not valid TOML: {exc}") from exc
        data = _merge(data, user)
    if overrides:
        data = _merge(data, overrides)
    check_ranges(data)
    return Config(data)
