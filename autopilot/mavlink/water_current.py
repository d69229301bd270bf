"""The current estimate's telemetry: the dialect's WATER_CURRENT, and NAMED_VALUE_FLOAT "CUR_N" / "CUR_E"
(m/s) for a ground station that plots what it does not know (QGC's MAVLink Inspector and Analyze view)."""
from __future__ import annotations

from typing import Any, Callable

from autopilot.api import VehicleSnapshot

from .context import ServiceContext
from .fields import f32


class WaterCurrentStreams:
    def __init__(self, ctx: ServiceContext) -> None:
        self.ctx = ctx

    def builders(self) -> dict[str, Callable[[VehicleSnapshot], list[Any]]]:
        return {"WATER_CURRENT": self._water_current, "NAMED_VALUE_FLOAT": self._named_values}

    def _water_current(self, snap: VehicleSnapshot) -> list[Any]:
        current = snap.current
        return [self.ctx.mav.water_current_encode(round(snap.t * 1000) & 0xFFFFFFFF, f32(current.north),
                                                  f32(current.east), f32(current.sigma), int(current.valid))]

    def _named_values(self, snap: VehicleSnapshot) -> list[Any]:
        ms = round(snap.t * 1000) & 0xFFFFFFFF
        return [self.ctx.mav.named_value_float_encode(ms, name, f32(value))
                for name, value in ((b"CUR_N", snap.current.north), (b"CUR_E", snap.current.east))]
