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

    def with_overrides(self, overrides: dict[str, Any]) -> "Config":
        return Config(_merge(self.data, overrides))


def load_config(path: str | Path | None = None, overrides: dict[str, Any] | None = None) -> Config:
    """Load the defaults, then the file at `path` (if any), then `overrides` (nested dict)."""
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
    return Config(data)
