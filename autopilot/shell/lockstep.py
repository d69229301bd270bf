"""Lockstep harness: the plant and the autopilot core stepped alternately in simulated time.

At each tick t the plant takes the actuator frames the core sent at the previous tick and returns its
sensor frames, which the core consumes at t. Frames pass as python-can Messages only (no bus); with
`wire=True` each one is rebuilt from its id and bytes, as a real bus would deliver it. The helpers feed
the core what a ground station would ask through the MAVLink services, via `autopilot.api` only.
"""
from __future__ import annotations

from typing import Callable, Iterable, Sequence

import can

from autopilot.api import CommandResult, MissionChange, MissionFrame, MissionItem, Mode, VehicleCore
from mavlink_dialect.enums import MAV_CMD_NAV_WAYPOINT

StepCallback = Callable[["Lockstep", float], bool | None]  # return True to stop early


def over_the_wire(frames: Iterable[can.Message], t: float) -> list[can.Message]:
    """What a receiver gets: a fresh Message with the id, flags and bytes, stamped with time t."""
    return [can.Message(timestamp=t, arbitration_id=m.arbitration_id, is_extended_id=m.is_extended_id,
                        is_remote_frame=m.is_remote_frame, is_error_frame=m.is_error_frame,
                        dlc=m.dlc, data=bytes(m.data)) for m in frames]


class Lockstep:
    """`plant` offers `step(t, frames) -> frames`; `core` is a `VehicleCore`."""

    def __init__(self, plant, core: VehicleCore, dt: float = 0.01, *, wire: bool = False,
                 gcs_heartbeat_period: float | None = 1.0) -> None:
        self.plant = plant
        self.core = core
        self.dt = dt
        self.wire = wire
        self.gcs_heartbeat_period = gcs_heartbeat_period  # None: the ground station stays silent
        self.tick = 0
        self.t = 0.0
        self.to_plant: list[can.Message] = []
        self.last_sensor_frames: list[can.Message] = []
        self.events = []  # every core event, oldest first
        self._next_heartbeat = 0.0

    def step(self) -> float:
        """One tick: plant, then core, at the same time t. Returns t."""
        t = self.tick * self.dt
        self.t = t
        to_plant = over_the_wire(self.to_plant, t) if self.wire else self.to_plant
        sensor_frames = self.plant.step(t, to_plant)
        if self.wire:
            sensor_frames = over_the_wire(sensor_frames, t)
        if self.gcs_heartbeat_period is not None and t >= self._next_heartbeat:
            self.core.note_gcs_heartbeat(t)
            self._next_heartbeat = t + self.gcs_heartbeat_period
        self.last_sensor_frames = sensor_frames
        self.to_plant = self.core.step(t, sensor_frames)
        self.events.extend(self.core.drain_events())
        self.tick += 1
        return t

    def run_until(self, t_end: float, on_step: StepCallback | None = None) -> float:
        """Step until simulated time reaches t_end (or `on_step` returns True). Returns the last t."""
        last_tick = round(t_end / self.dt)
        while self.tick <= last_tick:
            t = self.step()
            if on_step is not None and on_step(self, t):
                break
        return self.t

    def run_for(self, duration: float, on_step: StepCallback | None = None) -> float:
        return self.run_until(self.t + duration, on_step)

    def run_until_true(self, condition: Callable[[], bool], timeout: float) -> bool:
        """Step until `condition()` holds (checked after each tick) or `timeout` s pass; was it met?"""
        last_tick = round((self.t + timeout) / self.dt)
        while self.tick <= last_tick:
            self.step()
            if condition():
                return True
        return False

    # ----- what a ground station asks, through the core's API -----
    def request_mode(self, mode: Mode) -> CommandResult:
        return self.core.request_mode(self.t, mode)

    def upload(self, items: Sequence[MissionItem]) -> MissionChange:
        return self.core.mission.replace(items)

    def upload_waypoints(self, points: Sequence[tuple[float, float]],
                         frame: int = MissionFrame.GLOBAL) -> MissionChange:
        """NAV_WAYPOINT items at (x, y): (lat, lon) in global frames, (north, east) m in local ones."""
        return self.upload([MissionItem(seq=i, frame=int(frame), command=MAV_CMD_NAV_WAYPOINT, x=x, y=y)
                            for i, (x, y) in enumerate(points)])

    def start_mission(self, first_seq: int = 0) -> CommandResult:
        return self.core.start_mission(self.t, first_seq)

    def set_param(self, name: str, value: float):
        """PARAM_SET: refused with a reason when locked in the current mode or out of range."""
        return self.core.params.set(name, value, self.core.snapshot().mode)

    def manual(self, rudder: float, throttle: float) -> CommandResult:
        return self.core.set_manual_input(self.t, rudder, throttle)

    def events_of(self, kind) -> list:
        return [e for e in self.events if e.kind is kind]
