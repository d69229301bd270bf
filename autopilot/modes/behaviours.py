"""The SeaSlug modes, as ArduPilot Rover's `mode.h` has them: each mode is entered (`enter`, which may
refuse), updated once per step (`update`, the actuator `Demand`) and left (`exit`, its cleanup), and
answers questions about itself (`is_autopilot_mode`, `has_manual_input`, `requires_position`), which
come from the one mode table, `autopilot.api.Mode`.

A `Demand` is rudder (rad, + = port) and throttle (-1..1), where None means "do not command this
actuator". Modes act on a `Vehicle` (the core) through the small set of members named below.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

from autopilot.api import CommandResult, EventKind, Mode, Refusal

if TYPE_CHECKING:
    from autopilot.estimation.estimator import Estimate, Estimator
    from autopilot.guidance.navigator import Leg, Navigator
    from autopilot.guidance.throttle import Throttle
    from autopilot.mission.store import Mission
    from autopilot.modes.loiter import LoiterMode
    from autopilot.sensing.sensor_state import SensorState
    from autopilot.settings import Settings

RUDDER_CENTRED_RAD = 0.03        # the rudder node's own dead band
FAULT_CENTRING_TIMEOUT_S = 5.0   # stop ordering the rudder after this even if it never reports centred


@dataclass(frozen=True, slots=True)
class Demand:
    rudder: float | None
    throttle: float | None


NEUTRAL = Demand(0.0, 0.0)


class Vehicle(Protocol):
    """What a mode may use of the core."""

    mode: ModeBehaviour
    settings: Settings
    sensors: SensorState
    mission: Mission
    estimator: Estimator
    navigator: Navigator
    throttle: Throttle
    loiter: LoiterMode

    @property
    def est(self) -> Estimate: ...
    def readiness(self, t: float, require_armed: bool = True) -> str: ...
    def manual_demand(self, t: float) -> Demand: ...
    def measured_rudder(self) -> float: ...
    def switch_mode(self, t: float, mode: Mode, text: str, severity: int = ...) -> CommandResult: ...
    def event(self, t: float, kind: EventKind, text: str, severity: int, **data) -> None: ...


class ModeBehaviour:
    mode: Mode

    @property
    def is_autopilot_mode(self) -> bool:
        return self.mode.is_autopilot_mode

    @property
    def has_manual_input(self) -> bool:
        return self.mode.has_manual_input

    @property
    def requires_position(self) -> bool:
        return self.mode.requires_position

    @property
    def actuators_live(self) -> bool:
        """Reported as "armed"."""
        return self.mode.actuators_live

    def enter(self, vehicle: Vehicle, t: float) -> CommandResult:
        return CommandResult.ok()

    def exit(self, vehicle: Vehicle, t: float) -> None:
        return None

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        raise NotImplementedError


def steer(v: Vehicle, leg: Leg, capture: bool = False) -> Demand:
    """Guidance on `leg` (`capture`: turning onto it), then its rudder and the throttle demand."""
    est, water = v.est, v.sensors.water_speed_mps
    v.navigator.steer(est, leg, capture)
    return Demand(v.navigator.rudder(est, water), v.throttle.demand(est, water))


def readiness_refusal(vehicle: Vehicle, t: float, require_armed: bool = True) -> CommandResult | None:
    """The autopilot modes' entry rule: the core subsystems ready (and armed), else not yet."""
    reason = vehicle.readiness(t, require_armed)
    return CommandResult.refused(Refusal.TEMPORARILY_REJECTED, reason) if reason else None


class ManualMode(ModeBehaviour):
    mode = Mode.MANUAL

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        return vehicle.manual_demand(t)


class HoldMode(ModeBehaviour):
    mode = Mode.HOLD

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        return NEUTRAL


class FaultMode(ModeBehaviour):
    """Rudder ordered to centre until it is there (or a timeout), then released; propeller stopped."""

    mode = Mode.FAULT

    def __init__(self) -> None:
        self.entered_t = -math.inf
        self.centre_ordered = False
        self.rudder_released = False

    def enter(self, vehicle: Vehicle, t: float) -> CommandResult:
        self.entered_t = t
        self.centre_ordered = self.rudder_released = False
        return CommandResult.ok()

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        if self.centre_ordered and not self.rudder_released:
            centred = abs(vehicle.measured_rudder()) < RUDDER_CENTRED_RAD
            self.rudder_released = centred or t - self.entered_t >= FAULT_CENTRING_TIMEOUT_S
        self.centre_ordered = True  # the centre order goes out at least once
        return Demand(None if self.rudder_released else 0.0, 0.0)
