"""Lockstep SITL for reliability work: a booted plant + core (+ MAVLink services), and missions near
the plant's start. Booting (GPS start-up, first fixes) takes 20 s of simulated time, so callers boot
once and `copy.deepcopy` the result for every scenario.
"""
from __future__ import annotations

import copy
import math

from autopilot.api import Mode
from autopilot.core import AutopilotCore
from autopilot.params import ParameterStore
from autopilot.shell.lockstep import Lockstep
from sim.config import DEFAULT_START_LAT, DEFAULT_START_LON, PlantConfig
from sim.plant import Plant

BOOT_S = 20.0            # the plant's GPS needs 10 s for a 3-D fix, the core 5 good fixes after that
EARTH_RADIUS_M = 6_371_008.8


def offset(north_m: float, east_m: float) -> tuple[float, float]:
    """Latitude/longitude this many metres from the plant's start (small-distance approximation)."""
    lat = DEFAULT_START_LAT + math.degrees(north_m / EARTH_RADIUS_M)
    lon = DEFAULT_START_LON + math.degrees(east_m / (EARTH_RADIUS_M * math.cos(math.radians(DEFAULT_START_LAT))))
    return lat, lon


def lawnmower(legs: int = 4, length_m: float = 200.0, spacing_m: float = 40.0) -> list[tuple[float, float]]:
    """A lawnmower of `legs` north-south legs starting 30 m north of the start, as (lat, lon)."""
    points = []
    for leg in range(legs):
        north = (30.0, 30.0 + length_m) if leg % 2 == 0 else (30.0 + length_m, 30.0)
        points += [offset(north[0], leg * spacing_m), offset(north[1], leg * spacing_m)]
    return points


def fork(lockstep: Lockstep) -> Lockstep:
    """An independent copy of a lockstep run (plant, core and all their state), to branch scenarios."""
    return copy.deepcopy(lockstep)


def booted_lockstep(seed: int = 1, params: dict[str, float] | None = None, *, boot_s: float = BOOT_S,
                    gcs_heartbeat_period: float | None = 1.0) -> Lockstep:
    """Plant (rudder already calibrated) and core stepped until the core has a trusted position."""
    store = ParameterStore()
    for name, value in (params or {}).items():
        result = store.set(name, value, Mode.MANUAL)
        if not result.accepted:
            raise ValueError(result.reason)
    lockstep = Lockstep(Plant(PlantConfig(rudder_calibrated=True), seed=seed), AutopilotCore(store),
                        gcs_heartbeat_period=gcs_heartbeat_period)
    lockstep.run_for(boot_s)
    if not lockstep.core.snapshot().position_fix:
        raise RuntimeError(f"no position fix after {boot_s} s of simulated boot")
    return lockstep
