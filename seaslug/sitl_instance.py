"""Where SITL instance N lives: its system id, ports and state directory, worked out in one place.

As ArduPilot's SITL does (`-I N`), instance N moves every port by a fixed stride, so several boats run
side by side on one machine: system id N+1, CAN hub port [sitl] can_hub_port + 10 N, plant control
port 29537 + 10 N, MAVSDK on 14540 + N (PX4's convention) while every instance sends to QGC on
14550, and its own state directory [sitl] state_directory/N (parameters, mission, logs), never the
boat's. Both `seaslug sitl` and `seaslug autopilot --sitl-instance N` use these functions.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from seaslug.config import Config

MAX_INSTANCE = 254            # system ids 1..255
PORT_STRIDE = 10
MAVSDK_PORT = 14540
PLANT_CONTROL_PORT = 29537    # `seaslug sim --control-port` default


def check_instance(instance: int) -> int:
    """The instance number, or ValueError saying the allowed range."""
    if not 0 <= instance <= MAX_INSTANCE:
        raise ValueError(f"instance must be 0..{MAX_INSTANCE} (system id 1..255), got {instance}")
    return instance


@dataclass(frozen=True)
class SitlInstance:
    number: int
    state_directory: Path
    system_id: int
    can_hub_port: int
    plant_control_port: int

    @property
    def parameters_path(self) -> Path:
        return self.state_directory / "parameters.json"

    @property
    def mission_path(self) -> Path:
        return self.state_directory / "mission.json"

    @property
    def log_directory(self) -> Path:
        return self.state_directory / "logs"

    @property
    def mavsdk_port(self) -> int:
        return MAVSDK_PORT + self.number

    def endpoint(self, url: str) -> str:
        """A configured endpoint as this instance uses it: the MAVSDK port moves to 14540 + N."""
        head, sep, port = url.rpartition(":")
        if sep and url.startswith(("udpout:", "udpin:")) and port == str(MAVSDK_PORT):
            return f"{head}:{self.mavsdk_port}"
        return url

    def config_overrides(self, cfg: Config) -> dict[str, Any]:
        """What this instance changes in a configuration (nested, for `load_config(overrides=...)`)."""
        return {
            "vehicle": {"system_id": self.system_id},
            "mavlink": {"endpoints": [self.endpoint(url) for url in cfg.section("mavlink")["endpoints"]]},
            "parameters": {"storage": str(self.parameters_path), "mission_storage": str(self.mission_path)},
            "log": {"directory": str(self.log_directory)},
            "sitl": {"can_hub_port": self.can_hub_port},
        }


def sitl_instance(cfg: Config, number: int) -> SitlInstance:
    """Instance `number` of the configuration (ValueError for an instance or state directory it cannot have)."""
    check_instance(number)
    sitl = cfg.section("sitl")
    if not sitl["state_directory"]:
        raise ValueError("[sitl] state_directory must name a directory: SITL never uses the boat's state")
    can_hub_port = sitl["can_hub_port"] + PORT_STRIDE * number
    if can_hub_port > 65535:
        raise ValueError(f"instance {number} would put the CAN hub on port {can_hub_port}, past 65535; "
                         f"lower [sitl] can_hub_port or the instance")
    return SitlInstance(number=number, state_directory=Path(sitl["state_directory"]).expanduser() / str(number),
                        system_id=number + 1, can_hub_port=can_hub_port,
                        plant_control_port=PLANT_CONTROL_PORT + PORT_STRIDE * number)
