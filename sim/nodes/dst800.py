"""Airmar DST800 triducer: 128259 water speed, 128267 depth, 130310 water temperature, each at 1 Hz."""
from __future__ import annotations

from sim.frames import pgn_frames
from sim.nodes import DST800_ADDRESS
from sim.schedule import RateSchedule, busy_pattern

PADDLE_WHEEL = 0
KELVIN = 273.15


class Dst800Node:
    key = "dst800"

    def __init__(self, plant) -> None:
        self.plant = plant
        self.rng = plant.rng("dst800")
        self.schedule = RateSchedule(1, phase_ticks=11)
        self.busy = busy_pattern(self.schedule)
        self.sid = 0

    def emit(self, tick: int, t: float, out: list) -> None:
        if not self.schedule.due(tick):
            return
        plant = self.plant
        cfg = plant.config
        self.sid = (self.sid + 1) % 250
        noise = plant.env.state.speed_noise_mps
        # A paddle wheel cannot tell astern from ahead.
        speed = abs(plant.vessel.water_speed_mps + (self.rng.gauss(0.0, noise) if noise else 0.0))
        out.extend(pgn_frames(t, 128259, {"sid": self.sid, "speedWaterReferenced": speed,
                                          "speedGroundReferenced": None,
                                          "speedWaterReferencedType": PADDLE_WHEEL}, DST800_ADDRESS))
        out.extend(pgn_frames(t, 128267, {"sid": self.sid, "depth": cfg.water_depth_m, "offset": 0.0},
                              DST800_ADDRESS))
        out.extend(pgn_frames(t, 130310, {"sid": self.sid, "waterTemperature": cfg.water_temperature_c + KELVIN},
                              DST800_ADDRESS))
