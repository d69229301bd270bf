"""Heartbeat and identity: HEARTBEAT at 1 Hz, AUTOPILOT_VERSION, AVAILABLE_MODES, CURRENT_MODE.

HEARTBEAT is sent from `tick`, which the control loop calls, so a wedged loop goes quiet (MAVLink
heartbeat guidance). A HEARTBEAT from a ground station is the GCS-alive signal for the core.
"""
from __future__ import annotations

from typing import Any, Hashable

from autopilot.api import Mode, VehicleSnapshot
from mavlink_dialect import modes

from .context import Outgoing, ServiceContext, seaslug_mode

HEARTBEAT_PERIOD_S = 1.0
FLIGHT_SW_VERSION = (0, 1, 0)   # seaslug package version, major.minor.patch
FIRMWARE_VERSION_TYPE_DEV = 0   # not OFFICIAL, so QGC does not nag about "latest stable" (anchors A2)


class IdentityService:
    def __init__(self, ctx: ServiceContext) -> None:
        self.ctx = ctx
        self._next_heartbeat: float | None = None

    # --- what we say about ourselves ---
    def heartbeat(self, snap: VehicleSnapshot) -> Any:
        m = self.ctx.mavlink
        mode = seaslug_mode(snap.mode)
        if snap.mode is Mode.FAULT:
            status = m.MAV_STATE_CRITICAL
        elif snap.actuators_enabled:
            status = m.MAV_STATE_ACTIVE
        else:
            status = m.MAV_STATE_STANDBY
        return self.ctx.mav.heartbeat_encode(
            m.MAV_TYPE_SURFACE_BOAT, self.ctx.profile.autopilot,
            modes.base_mode(mode, snap.actuators_enabled), modes.custom_mode(mode), status)

    def autopilot_version(self) -> Any:
        m = self.ctx.mavlink
        capabilities = (m.MAV_PROTOCOL_CAPABILITY_MISSION_INT | m.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                        | m.MAV_PROTOCOL_CAPABILITY_MAVLINK2 | self.ctx.profile.param_encoding_capability)
        major, minor, patch = FLIGHT_SW_VERSION
        version = (major << 24) | (minor << 16) | (patch << 8) | FIRMWARE_VERSION_TYPE_DEV
        return self.ctx.mav.autopilot_version_encode(
            capabilities, version, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0, 0, 0)

    def available_modes(self, index: int) -> list[Any]:
        """All modes (index 0) or the one at 1-based `index`; empty when out of range."""
        table = modes.available_modes()
        chosen = range(1, len(table) + 1) if index == 0 else [index] if 1 <= index <= len(table) else []
        return [self.ctx.mav.available_modes_encode(
            len(table), i, table[i - 1].standard_mode, table[i - 1].rover_custom_mode,
            table[i - 1].mode_properties, table[i - 1].name.encode()) for i in chosen]

    def current_mode(self, snap: VehicleSnapshot) -> Any:
        info = modes.info(seaslug_mode(snap.mode))
        return self.ctx.mav.current_mode_encode(info.standard_mode, info.rover_custom_mode,
                                                info.rover_custom_mode)

    # --- the 1 Hz beat and ground-station liveness ---
    def tick(self, t: float, snap: VehicleSnapshot) -> list[Outgoing]:
        if self._next_heartbeat is not None and t < self._next_heartbeat:
            return []
        self._next_heartbeat = t + HEARTBEAT_PERIOD_S
        return [Outgoing(self.heartbeat(snap))]

    def mode_changed(self, t: float, snap: VehicleSnapshot) -> list[Outgoing]:
        """HEARTBEAT and CURRENT_MODE at once, so QGC's mode validation sees the change."""
        self._next_heartbeat = t + HEARTBEAT_PERIOD_S
        return [Outgoing(self.heartbeat(snap)), Outgoing(self.current_mode(snap))]

    def handle_heartbeat(self, t: float, msg: Any, sender: Hashable) -> list[Outgoing]:
        if msg.type == self.ctx.mavlink.MAV_TYPE_GCS:
            self.ctx.core.note_gcs_heartbeat(t)
        return []
