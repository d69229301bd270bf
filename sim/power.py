"""Power model of the SeaSlug (thesis ch. 6): loads, both battery banks and optional solar input.

Figures come from thesis §2.3 and ch. 6:
- control electronics: a constant 8.59 W from the 12 V bank (§6.2.1);
- rudder driver (Applied Motion 2035): 23.90 W driving, 10.46 W idle, 2.49 W disabled (§6.2.2);
- actuator power vs water speed: Table 6.2, linearly interpolated between its rows;
- banks: 24 V from four 220 Ah 6 V lead-acid batteries = 5.28 kWh (§2.3); 12 V of 196 Ah.
  §2.3 names one 98 Ah gel battery, but §6.4's 2.3 kWh and "8.59 W for 274 hours" (= 2.35 kWh)
  only agree with two of them, so the 12 V bank is 2 x 98 Ah = 2.352 kWh.

Table 6.2 already contains the rudder: its idle row (13.5 W) is the ACS300 idle 3.04 W plus the
rudder idle 10.46 W, and its full-speed row (139.1 W) is the §6.2.3 propeller maximum 115.2 W plus
the rudder driving 23.90 W (under way the rudder is almost never idle, §6.2.2). The propeller alone
is therefore the table minus that rudder share, which lets `PowerModel.step` add the rudder's
actual state on top and still reproduce the table exactly.

`PowerModel` is a plain object stepped with explicit time; the planning functions are pure.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ELECTRONICS_POWER_W = 8.59
RUDDER_POWER_W = {"driving": 23.90, "idle": 10.46, "disabled": 2.49}

# Table 6.2: water speed (m/s) -> actuator power use (W), and the endurance (days) the thesis states.
TABLE_6_2_SPEED_MPS = (0.0, 0.71, 1.07, 1.30, 1.61, 1.93)
TABLE_6_2_ACTUATOR_POWER_W = (13.5, 39.5, 52.3, 70.0, 97.0, 139.1)
TABLE_6_2_ENDURANCE_DAYS = (16.3, 5.6, 4.2, 3.1, 2.3, 1.6)

# The rudder share inside each Table 6.2 row: idle when stationary, driving under way.
_TABLE_RUDDER_W = tuple(RUDDER_POWER_W["idle"] if v == 0.0 else RUDDER_POWER_W["driving"] for v in TABLE_6_2_SPEED_MPS)
PROPELLER_POWER_W = tuple(p - r for p, r in zip(TABLE_6_2_ACTUATOR_POWER_W, _TABLE_RUDDER_W))

BANKS = ("electronics", "actuator")


@dataclass(frozen=True)
class BatteryBank:
    """A lead-acid bank: capacity from nominal voltage x amp-hours, a linear rest-voltage curve, and sag."""

    nominal_voltage_v: float
    capacity_ah: float
    cells: int
    internal_resistance_ohm: float
    empty_cell_v: float = 1.98  # rest voltage per cell at 0 % state of charge
    full_cell_v: float = 2.12  # rest voltage per cell at 100 %

    @property
    def capacity_wh(self) -> float:
        return self.nominal_voltage_v * self.capacity_ah

    def open_circuit_voltage_v(self, soc: float) -> float:
        return self.cells * (self.empty_cell_v + (self.full_cell_v - self.empty_cell_v) * soc)

    def terminal(self, soc: float, power_w: float) -> tuple[float, float]:
        """(terminal voltage, current) delivering `power_w` (negative = charging): solves P = (E - I R) I."""
        emf = self.open_circuit_voltage_v(soc)
        r = self.internal_resistance_ohm
        if r == 0.0:
            return emf, power_w / emf
        # The smaller root is the physical operating point; the discriminant stays positive far
        # beyond any SeaSlug load (E^2 / 4R is kilowatts).
        current = (emf - math.sqrt(max(emf * emf - 4.0 * r * power_w, 0.0))) / (2.0 * r)
        return emf - current * r, current


@dataclass(frozen=True)
class PowerConfig:
    electronics_bank: BatteryBank = BatteryBank(nominal_voltage_v=12.0, capacity_ah=196.0, cells=6, internal_resistance_ohm=0.005)
    actuator_bank: BatteryBank = BatteryBank(nominal_voltage_v=24.0, capacity_ah=220.0, cells=12, internal_resistance_ohm=0.012)
    electronics_power_w: float = ELECTRONICS_POWER_W
    solar_bank: str = "electronics"  # the Xantrex MPPT charger fed a 12 V battery (§6.3)
    solar_panel_voltage_v: float = 17.5  # MPPT operating voltage of a 36-cell 20 W panel
    initial_electronics_soc: float = 1.0
    initial_actuator_soc: float = 1.0

    def __post_init__(self) -> None:
        if self.solar_bank not in BANKS:
            raise ValueError(f"solar_bank must be one of {BANKS}, got {self.solar_bank!r}")
        for name in ("initial_electronics_soc", "initial_actuator_soc"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must be within 0..1, got {value!r}")

    def bank(self, name: str) -> BatteryBank:
        return self.electronics_bank if name == "electronics" else self.actuator_bank

    def initial_soc(self, name: str) -> float:
        return self.initial_electronics_soc if name == "electronics" else self.initial_actuator_soc


@dataclass(frozen=True)
class PowerReading:
    """What the bus sensors would report. Currents are load currents (positive = drawn from the bank);
    the solar charge current is reported separately, as the charger does."""

    electronics_voltage_v: float
    electronics_current_a: float
    actuator_voltage_v: float
    actuator_current_a: float
    electronics_soc: float
    actuator_soc: float
    solar_voltage_v: float
    solar_current_a: float
    electronics_energy_used_wh: float
    actuator_energy_used_wh: float
    solar_energy_wh: float


def _finite(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return value


def actuator_power_w(water_speed_mps: float) -> float:
    """Rudder + propeller power at a steady water speed (Table 6.2, interpolated; astern counts as ahead).
    Speeds past the table's 1.93 m/s top speed are held at full power."""
    speed = abs(_finite("water_speed_mps", water_speed_mps))
    return float(np.interp(speed, TABLE_6_2_SPEED_MPS, TABLE_6_2_ACTUATOR_POWER_W))


def propeller_power_w(water_speed_mps: float) -> float:
    """Propeller driver power alone: Table 6.2 without the rudder share it was measured with."""
    speed = abs(_finite("water_speed_mps", water_speed_mps))
    return float(np.interp(speed, TABLE_6_2_SPEED_MPS, PROPELLER_POWER_W))


def _bank_loads_w(water_speed_mps: float, config: PowerConfig) -> dict[str, float]:
    return {"electronics": config.electronics_power_w, "actuator": actuator_power_w(water_speed_mps)}


def bank_endurance_h(water_speed_mps: float, solar_w: float = 0.0, config: PowerConfig | None = None) -> dict[str, float]:
    """Hours each bank lasts from its initial charge at a steady speed; `solar_w` is the mean solar
    input, credited to the configured solar bank. A bank that solar keeps topped up lasts forever (inf)."""
    config = config or PowerConfig()
    solar_w = _finite("solar_w", solar_w)
    if solar_w < 0.0:
        raise ValueError(f"solar_w must not be negative, got {solar_w!r}")
    endurance = {}
    for name, load_w in _bank_loads_w(water_speed_mps, config).items():
        net_w = load_w - (solar_w if name == config.solar_bank else 0.0)
        stored_wh = config.bank(name).capacity_wh * config.initial_soc(name)
        endurance[name] = math.inf if net_w <= 0.0 else stored_wh / net_w
    return endurance


def endurance_h(water_speed_mps: float, solar_w: float = 0.0, config: PowerConfig | None = None) -> float:
    """System endurance in hours: the first bank to run flat ends the mission (§6.4)."""
    return min(bank_endurance_h(water_speed_mps, solar_w, config).values())


def range_m(water_speed_mps: float, solar_w: float = 0.0, config: PowerConfig | None = None) -> float:
    """Distance through the water covered before the first bank runs flat (Fig. 6.6's dashed line)."""
    return abs(_finite("water_speed_mps", water_speed_mps)) * endurance_h(water_speed_mps, solar_w, config) * 3600.0


@dataclass(frozen=True)
class MissionEnergy:
    duration_s: float
    electronics_wh: float
    actuator_wh: float
    solar_wh: float
    electronics_soc_after: float
    actuator_soc_after: float

    @property
    def total_wh(self) -> float:
        """Energy the loads drew from both banks (before any solar credit)."""
        return self.electronics_wh + self.actuator_wh


def mission_energy_budget(
    distance_m: float, water_speed_mps: float, solar_w: float = 0.0, config: PowerConfig | None = None
) -> MissionEnergy:
    """Energy per bank and state of charge left after travelling `distance_m` at a steady water speed."""
    config = config or PowerConfig()
    distance_m = _finite("distance_m", distance_m)
    speed = abs(_finite("water_speed_mps", water_speed_mps))
    solar_w = _finite("solar_w", solar_w)
    if distance_m < 0.0:
        raise ValueError(f"distance_m must not be negative, got {distance_m!r}")
    if speed == 0.0:
        raise ValueError("water_speed_mps must be above zero to cover a distance")
    if solar_w < 0.0:
        raise ValueError(f"solar_w must not be negative, got {solar_w!r}")
    duration_h = distance_m / speed / 3600.0
    used = {name: load_w * duration_h for name, load_w in _bank_loads_w(speed, config).items()}
    soc_after = {}
    for name in BANKS:
        capacity_wh = config.bank(name).capacity_wh
        credit_wh = solar_w * duration_h if name == config.solar_bank else 0.0
        soc = config.initial_soc(name) + (credit_wh - used[name]) / capacity_wh
        soc_after[name] = min(max(soc, 0.0), 1.0)
    return MissionEnergy(
        duration_s=duration_h * 3600.0,
        electronics_wh=used["electronics"],
        actuator_wh=used["actuator"],
        solar_wh=solar_w * duration_h,
        electronics_soc_after=soc_after["electronics"],
        actuator_soc_after=soc_after["actuator"],
    )


def mission_energy_wh(
    distance_m: float, water_speed_mps: float, solar_w: float = 0.0, config: PowerConfig | None = None
) -> float:
    """Total energy (Wh) both banks deliver to cover `distance_m` at a steady water speed."""
    return mission_energy_budget(distance_m, water_speed_mps, solar_w, config).total_wh


@dataclass
class _BankState:
    soc: float
    energy_used_wh: float = 0.0


class PowerModel:
    """Both battery banks integrated over explicit time.

    Each `step(t, ...)` applies the given load over the interval since the previous step (the first
    step only sets the clock). Solar input charges the configured bank; once that bank is full the
    charger curtails the panel to the load, as the MPPT controller did in §6.3.
    """

    def __init__(self, config: PowerConfig | None = None) -> None:
        self.config = config or PowerConfig()
        self._t: float | None = None
        self._banks = {name: _BankState(self.config.initial_soc(name)) for name in BANKS}
        self._solar_energy_wh = 0.0
        # propeller_power_w of the last speed: the boat mostly holds one, and np.interp on a scalar is slow
        self._propeller_speed = math.nan
        self._propeller_w = math.nan

    def step(self, t: float, water_speed_mps: float, rudder_state: str, solar_w: float = 0.0) -> PowerReading:
        t = _finite("t", t)
        if self._t is not None and t < self._t:
            raise ValueError(f"time went backwards: t={t} after t={self._t}")
        if rudder_state not in RUDDER_POWER_W:
            raise ValueError(f"rudder_state must be one of {tuple(RUDDER_POWER_W)}, got {rudder_state!r}")
        solar_w = _finite("solar_w", solar_w)
        if solar_w < 0.0:
            raise ValueError(f"solar_w must not be negative, got {solar_w!r}")
        if water_speed_mps != self._propeller_speed:
            self._propeller_w = propeller_power_w(water_speed_mps)
            self._propeller_speed = water_speed_mps
        loads_w = {
            "electronics": self.config.electronics_power_w,
            "actuator": self._propeller_w + RUDDER_POWER_W[rudder_state],
        }
        dt_h = 0.0 if self._t is None else (t - self._t) / 3600.0
        self._t = t

        solar_bank = self._banks[self.config.solar_bank]
        headroom_wh = (1.0 - solar_bank.soc) * self.config.bank(self.config.solar_bank).capacity_wh
        harvest_w = solar_w
        if dt_h > 0.0:
            harvest_w = min(solar_w, loads_w[self.config.solar_bank] + headroom_wh / dt_h)
        for name, state in self._banks.items():
            credit_wh = harvest_w * dt_h if name == self.config.solar_bank else 0.0
            drawn_wh = loads_w[name] * dt_h
            state.energy_used_wh += drawn_wh
            capacity_wh = self.config.bank(name).capacity_wh
            state.soc = min(max(state.soc + (credit_wh - drawn_wh) / capacity_wh, 0.0), 1.0)
        self._solar_energy_wh += harvest_w * dt_h

        electronics_v, electronics_a = self.config.electronics_bank.terminal(self._banks["electronics"].soc, loads_w["electronics"])
        actuator_v, actuator_a = self.config.actuator_bank.terminal(self._banks["actuator"].soc, loads_w["actuator"])
        panel_v = self.config.solar_panel_voltage_v if harvest_w > 0.0 else 0.0
        return PowerReading(
            electronics_voltage_v=electronics_v,
            electronics_current_a=electronics_a,
            actuator_voltage_v=actuator_v,
            actuator_current_a=actuator_a,
            electronics_soc=self._banks["electronics"].soc,
            actuator_soc=self._banks["actuator"].soc,
            solar_voltage_v=panel_v,
            solar_current_a=harvest_w / panel_v if panel_v else 0.0,
            electronics_energy_used_wh=self._banks["electronics"].energy_used_wh,
            actuator_energy_used_wh=self._banks["actuator"].energy_used_wh,
            solar_energy_wh=self._solar_energy_wh,
        )
