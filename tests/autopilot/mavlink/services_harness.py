"""Lockstep byte-level harness: ground stations <-> `MavlinkServices`, in simulated time.

Every message is packed to MAVLink 2 bytes with pymavlink and parsed back on the other side, so the
services see exactly what a real link delivers. Loss is injected per direction with a seeded RNG.
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Any

import mavlink_dialect

from autopilot.mavlink import MavlinkServices

mavlink = mavlink_dialect.mavlink()
TICK = 0.01


@dataclass
class GroundStation:
    name: str
    sysid: int = 255
    compid: int = 190
    inbox: list[Any] = field(default_factory=list)
    rng: random.Random = field(default_factory=lambda: random.Random(0))
    drop_up: float = 0.0     # fraction of messages lost ground -> boat
    drop_down: float = 0.0   # fraction lost boat -> ground
    dropped: int = 0

    def __post_init__(self) -> None:
        self.mav = mavlink.MAVLink(None, srcSystem=self.sysid, srcComponent=self.compid)
        self.parser = mavlink.MAVLink(None)

    def received(self, type_name: str) -> list[Any]:
        return [msg for msg in self.inbox if msg.get_type() == type_name]

    def texts(self) -> list[str]:
        """STATUSTEXT texts received, chunked ones (same id) joined."""
        texts: list[str] = []
        open_chunks: dict[int, int] = {}   # id -> position in texts
        for msg in self.received("STATUSTEXT"):
            if msg.id == 0:
                texts.append(msg.text)
            elif msg.id in open_chunks and msg.chunk_seq > 0:
                texts[open_chunks[msg.id]] += msg.text
            else:
                open_chunks[msg.id] = len(texts)
                texts.append(msg.text)
        return texts

    def take(self) -> list[Any]:
        messages, self.inbox = self.inbox, []
        return messages


class Harness:
    def __init__(self, services: MavlinkServices, *stations: GroundStation, step_core: bool = False) -> None:
        self.services = services
        self.step_core = step_core   # also step the core (no CAN frames) each tick, as the shell does
        self.stations = {station.name: station for station in (stations or (GroundStation("qgc"),))}
        self.vehicle_mav = mavlink.MAVLink(None, srcSystem=services.ctx.system_id,
                                           srcComponent=services.ctx.component_id)
        self.vehicle_parser = mavlink.MAVLink(None)
        self.t = 0.0
        self.bytes_down = 0

    @property
    def gcs(self) -> GroundStation:
        return next(iter(self.stations.values()))

    def _deliver(self, outgoing) -> None:
        for item in outgoing:
            data = item.msg.pack(self.vehicle_mav)
            self.bytes_down += len(data)
            targets = self.stations.values() if item.to is None else [self.stations[item.to]]
            for station in targets:
                if station.drop_down and station.rng.random() < station.drop_down:
                    station.dropped += 1
                    continue
                parsed = station.parser.parse_buffer(data) or []
                station.inbox.extend(parsed)

    def send(self, msg: Any, station: str | None = None) -> None:
        """A ground station sends `msg` (a pymavlink message) at the current time."""
        gs = self.stations[station] if station else self.gcs
        data = msg.pack(gs.mav)
        if gs.drop_up and gs.rng.random() < gs.drop_up:
            gs.dropped += 1
            return
        for parsed in self.vehicle_parser.parse_buffer(data) or []:
            self._deliver(self.services.handle(self.t, parsed, gs.name))

    def tick(self) -> None:
        if self.step_core:
            self.services.core.step(self.t, [])
        self._deliver(self.services.tick(self.t))
        self.t = round(self.t + TICK, 6)

    def run(self, seconds: float) -> None:
        for _ in range(round(seconds / TICK)):
            self.tick()
