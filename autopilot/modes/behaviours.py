"""The six SeaSlug modes. Each answers questions about itself (reporting asks the mode, never the
number) and, every step, says what the actuators should do: a `Demand` of rudder (rad, + = port) and
throttle (-1..1), where None means "do not command this actuator".

Modes act on a `Vehicle` (the core) through the small set of methods named in `Vehicle` below.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from autopilot.api import CommandResult, Mode, Refusal

RUDDER_CENTRED_RAD = 0.03        # the rudder node's own dead band
FAULT_CENTRING_TIMEOUT_S = 5.0   # stop ordering the rudder after this even if it never reports centred


@dataclass(frozen=True, slots=True)
class Demand:
    rudder: float | None
    throttle: float | None


NEUTRAL = Demand(0.0, 0.0)


class Vehicle(Protocol):
    def manual_demand(self, t: float) -> Demand: ...
    def auto_readiness(self, t: float, require_armed: bool = True) -> str: ...
    def begin_mission(self, t: float) -> str: ...
    def follow_mission(self, t: float) -> Demand: ...
    def begin_return(self, t: float) -> str: ...
    def follow_return(self, t: float) -> Demand: ...
    def follow_guided(self, t: float) -> Demand: ...
    def measured_rudder(self) -> float: ...


class ModeBehaviour:
    mode: Mode
    requires_position = False
    is_autopilot_mode = False
    has_manual_input = False
    actuators_live = True     # reported as "armed"

    def enter(self, vehicle: Vehicle, t: float) -> CommandResult:
        return CommandResult.ok()

    def exit(self, vehicle: Vehicle, t: float) -> None:
        return None

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        raise NotImplementedError


class ManualMode(ModeBehaviour):
    mode = Mode.MANUAL
    has_manual_input = True

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        return vehicle.manual_demand(t)


class HoldMode(ModeBehaviour):
    mode = Mode.HOLD

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        return NEUTRAL


def _enter_navigating(vehicle: Vehicle, t: float, begin) -> CommandResult:
    """Auto and Return: the core subsystems must be ready and the route must start, else not yet."""
    reason = vehicle.auto_readiness(t) or begin(t)
    if reason:
        return CommandResult.refused(Refusal.TEMPORARILY_REJECTED, reason)
    return CommandResult.ok()


class AutoMode(ModeBehaviour):
    mode = Mode.AUTO
    requires_position = True
    is_autopilot_mode = True

    def enter(self, vehicle: Vehicle, t: float) -> CommandResult:
        return _enter_navigating(vehicle, t, vehicle.begin_mission)

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        return vehicle.follow_mission(t)


class ReturnMode(ModeBehaviour):
    mode = Mode.RETURN
    requires_position = True
    is_autopilot_mode = True

    def enter(self, vehicle: Vehicle, t: float) -> CommandResult:
        return _enter_navigating(vehicle, t, vehicle.begin_return)

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        return vehicle.follow_return(t)


class GuidedMode(ModeBehaviour):
    """Go to the point the ground station names, then keep station there; with no point, hold.

    An autonomous mode under the thesis' rules (§2.7): entered only with the core subsystems enabled
    and active and a position fix, faulted like Auto. It may be entered disarmed (QGC's Start Mission
    selects Guided before it arms); the go-to point itself needs the actuators enabled.
    """

    mode = Mode.GUIDED
    requires_position = True
    is_autopilot_mode = True

    def enter(self, vehicle: Vehicle, t: float) -> CommandResult:
        reason = vehicle.auto_readiness(t, require_armed=False)
        if reason:
            return CommandResult.refused(Refusal.TEMPORARILY_REJECTED, reason)
        return CommandResult.ok()

    def update(self, vehicle: Vehicle, t: float) -> Demand:
        return vehicle.follow_guided(t)


class FaultMode(ModeBehaviour):
    """Rudder ordered to centre until it is there (or a timeout), then released; propeller stopped."""

    mode = Mode.FAULT
    actuators_live = False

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


def make_modes() -> dict[Mode, ModeBehaviour]:
    return {m.mode: m for m in (ManualMode(), HoldMode(), AutoMode(), ReturnMode(), GuidedMode(), FaultMode())}
