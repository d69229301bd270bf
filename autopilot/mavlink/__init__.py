"""The autopilot's MAVLink microservices: a functional core stepped by the shell (see `services`)."""
from .context import Outgoing
from .services import MavlinkServices

__all__ = ["MavlinkServices", "Outgoing"]
