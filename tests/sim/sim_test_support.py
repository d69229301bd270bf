"""Shared helpers for the plant tests: the autopilot's actuator frames and decoding with canbus."""
from __future__ import annotations

from collections import defaultdict

from canbus.custom import encode_custom
from canbus.frames import BusDecoder
from canbus.n2k import encode_pgn
from canbus.nodes import ACS300_PARAM_CURRENT_COMMAND, Acs300Command, NodeId
from sim.plant import Plant

PRIMARY = int(NodeId.PRIMARY)


def rudder_order(angle_rad: float, source: int = PRIMARY):
    return encode_pgn(127245, {"instance": None, "directionOrder": 0, "angleOrder": angle_rad, "position": None},
                      source=source)


def throttle_command(value: int):
    run = Acs300Command.RUN if value else Acs300Command.STANDBY
    return [encode_custom("ACS300_VEL_CMD", torque_feed_forward=0, velocity_command=0, command=int(run)),
            encode_custom("ACS300_WR_PARAM", address=ACS300_PARAM_CURRENT_COMMAND, value=value)]


def calibrate_rudder():
    return [encode_custom("RUDDER_SET_STATE", calibrate=1, reset=0, enable=1)]


class Run:
    """Steps a plant in lockstep, decoding everything it sends."""

    def __init__(self, plant: Plant) -> None:
        self.plant = plant
        self.tick = -1
        self.decoder = BusDecoder()
        self.messages = defaultdict(list)     # name -> [Decoded]

    @property
    def t(self) -> float:
        return self.tick / 100

    def step(self, frames=()):
        self.tick += 1
        out = self.plant.step(self.tick / 100, list(frames))
        decoded = []
        for msg in out:
            d = self.decoder.decode(msg)
            if d is not None:
                self.messages[d.name].append(d)
                decoded.append(d)
        return decoded

    def run_for(self, seconds: float, frames=()):
        self.step(frames)
        for _ in range(round(seconds * 100) - 1):
            self.step()

    def clear(self) -> None:
        self.messages.clear()

    def last(self, name: str, node_id: int | None = None):
        items = self.messages[name]
        if node_id is not None:
            items = [d for d in items if d.fields.get("node_id") == node_id]
        return items[-1]
