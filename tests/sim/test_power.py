"""Power model against thesis ch. 6 (Table 6.2, §6.2, §6.4) and the Algal Bloom mission (§5.3.1)."""
import math

import numpy as np
import pytest

from sim.power import (
    RUDDER_POWER_W,
    TABLE_6_2_ACTUATOR_POWER_W,
    TABLE_6_2_ENDURANCE_DAYS,
    TABLE_6_2_SPEED_MPS,
    PowerConfig,
    PowerModel,
    actuator_power_w,
    bank_endurance_h,
    endurance_h,
    mission_energy_budget,
    mission_energy_wh,
    range_m,
)

TABLE = list(zip(TABLE_6_2_SPEED_MPS, TABLE_6_2_ACTUATOR_POWER_W, TABLE_6_2_ENDURANCE_DAYS))


def run_for(model: PowerModel, seconds: int, speed: float, rudder: str, solar_w: float = 0.0, start: float = 0.0):
    reading = model.step(start, speed, rudder, solar_w)
    for k in range(1, seconds + 1):
        reading = model.step(start + k, speed, rudder, solar_w)
    return reading


@pytest.mark.parametrize("speed, power_w, _days", TABLE)
def test_planning_draw_matches_table_6_2(speed, power_w, _days):
    assert actuator_power_w(speed) == pytest.approx(power_w, abs=1e-9)


@pytest.mark.parametrize("speed, power_w, _days", TABLE)
def test_stepped_model_draws_table_6_2_with_the_rudder_state_it_was_measured_in(speed, power_w, _days):
    rudder = "idle" if speed == 0.0 else "driving"
    reading = run_for(PowerModel(), 3600, speed, rudder)
    assert reading.actuator_energy_used_wh == pytest.approx(power_w, rel=1e-9)
    assert reading.electronics_energy_used_wh == pytest.approx(8.59, rel=1e-9)
    assert reading.actuator_voltage_v * reading.actuator_current_a == pytest.approx(power_w, rel=1e-9)


def test_interpolates_between_rows_and_holds_full_power_past_top_speed():
    assert actuator_power_w(1.4) == pytest.approx(70.0 + (1.4 - 1.30) / (1.61 - 1.30) * (97.0 - 70.0))
    assert actuator_power_w(2.5) == pytest.approx(139.1)
    assert actuator_power_w(-1.07) == pytest.approx(52.3)


@pytest.mark.parametrize("speed, _power_w, days", TABLE)
def test_actuator_bank_endurance_matches_table_6_2(speed, _power_w, days):
    assert bank_endurance_h(speed)["actuator"] / 24.0 == pytest.approx(days, abs=0.05)


def test_endurance_figures_of_section_6_4():
    assert round(bank_endurance_h(1.93)["actuator"]) == 38  # "At maximum throttle ... 38 hours"
    assert round(bank_endurance_h(0.71)["actuator"]) == 134  # "134 hours when running at one-third throttle"
    assert round(bank_endurance_h(0.0)["actuator"]) == 391  # "when the system is idling ... 391 hours"
    electronics = bank_endurance_h(0.0)["electronics"]
    assert round(electronics) == 274 and round(electronics / 24.0, 1) == 11.4  # "274 hours (11.4 days)"
    # "the control electronics will run out of power in 11.4 days, limiting the total system endurance"
    assert endurance_h(0.0) == electronics
    assert endurance_h(1.93) == bank_endurance_h(1.93)["actuator"]


def test_maximum_range_is_389_km_near_1_1_mps():
    speeds = np.linspace(0.05, 1.93, 377)
    ranges = [range_m(v) for v in speeds]
    best = int(np.argmax(ranges))
    assert speeds[best] == pytest.approx(1.07, abs=0.01)
    assert round(ranges[best] / 1000.0) == 389


def test_full_speed_system_power_is_148_w():
    assert actuator_power_w(1.93) + 8.59 == pytest.approx(148.0, abs=0.5)  # §6.5 "(148W)"


def test_algal_bloom_mission_energy():
    # §5.3.1: 10.9 km planned, run at 1.4 m/s water speed (full throttle with the CTD); it took 2 h 12 min
    # because 11.2 km were travelled. The thesis gives no Wh figure; the energy follows from its stated
    # speed, time and Table 6.2: (78.71 W actuators + 8.59 W electronics) over the mission.
    budget = mission_energy_budget(10_900.0, 1.4)
    assert budget.duration_s == pytest.approx(10_900.0 / 1.4)
    assert 11_200.0 / 1.4 == pytest.approx(2 * 3600 + 12 * 60, abs=90.0)  # the thesis' own time checks out
    assert budget.actuator_wh == pytest.approx(78.7097 * budget.duration_s / 3600.0, rel=1e-4)
    assert budget.electronics_wh == pytest.approx(8.59 * budget.duration_s / 3600.0)
    assert budget.total_wh == pytest.approx(188.80, abs=0.01)
    assert mission_energy_wh(10_900.0, 1.4) == budget.total_wh
    assert budget.actuator_soc_after == pytest.approx(1.0 - 170.225 / 5280.0, abs=1e-5)
    # With the sunny-day 11.9 W of §6.3 on the 12 V bank the electronics bank is net positive, so it stays full.
    sunny = mission_energy_budget(10_900.0, 1.4, solar_w=11.9)
    assert sunny.electronics_soc_after == 1.0 and sunny.actuator_soc_after == budget.actuator_soc_after


def test_solar_that_covers_the_load_makes_the_bank_last_forever():
    assert math.isinf(bank_endurance_h(1.0, solar_w=10.0)["electronics"])
    assert bank_endurance_h(1.0, solar_w=10.0, config=PowerConfig(solar_bank="actuator"))["actuator"] == pytest.approx(
        5280.0 / (actuator_power_w(1.0) - 10.0)
    )


def test_rudder_states_set_the_actuator_draw_at_rest():
    for state, rudder_w in RUDDER_POWER_W.items():
        reading = run_for(PowerModel(), 3600, 0.0, state)
        assert reading.actuator_energy_used_wh == pytest.approx(3.04 + rudder_w, rel=1e-9)


def test_battery_voltage_falls_with_charge_and_soc_tracks_energy():
    model = PowerModel(PowerConfig(initial_actuator_soc=0.5))
    reading = run_for(model, 3600, 1.93, "driving")
    assert reading.actuator_soc == pytest.approx(0.5 - 139.1 / 5280.0)
    full = PowerModel().step(0.0, 1.93, "driving")
    assert reading.actuator_voltage_v < full.actuator_voltage_v
    assert 23.0 < reading.actuator_voltage_v < 25.5 and 11.8 < full.electronics_voltage_v < 12.8


def test_solar_charges_a_partly_empty_bank_and_is_curtailed_when_full():
    charging = run_for(PowerModel(PowerConfig(initial_electronics_soc=0.5)), 3600, 0.0, "idle", solar_w=20.0)
    assert charging.electronics_soc == pytest.approx(0.5 + (20.0 - 8.59) / 2352.0)
    assert charging.solar_energy_wh == pytest.approx(20.0)
    assert charging.solar_current_a * charging.solar_voltage_v == pytest.approx(20.0)
    full = run_for(PowerModel(), 3600, 0.0, "idle", solar_w=20.0)
    assert full.electronics_soc == 1.0
    assert full.solar_energy_wh == pytest.approx(8.59)  # MPPT throttles the panel to the load (§6.3)
    dark = run_for(PowerModel(), 10, 0.0, "idle")
    assert dark.solar_voltage_v == 0.0 and dark.solar_current_a == 0.0


def test_an_empty_bank_stays_at_zero_and_keeps_counting_demand():
    model = PowerModel(PowerConfig(initial_actuator_soc=0.0))
    reading = run_for(model, 60, 1.93, "driving")
    assert reading.actuator_soc == 0.0
    assert reading.actuator_energy_used_wh == pytest.approx(139.1 / 60.0)


def test_first_step_only_sets_the_clock():
    reading = PowerModel().step(1234.5, 1.93, "driving")
    assert reading.actuator_energy_used_wh == 0.0 and reading.actuator_soc == 1.0


@pytest.mark.parametrize(
    "args, message",
    [
        ((float("nan"), 1.0, "idle"), "t must be a finite number"),
        ((1.0, float("nan"), "idle"), "water_speed_mps must be a finite number"),
        ((1.0, 1.0, "spinning"), "rudder_state must be one of"),
        ((1.0, 1.0, "idle", -3.0), "solar_w must not be negative"),
        ((1.0, 1.0, "idle", float("inf")), "solar_w must be a finite number"),
    ],
)
def test_bad_step_inputs_are_refused_with_a_reason(args, message):
    with pytest.raises(ValueError, match=message):
        PowerModel().step(*args)


def test_time_going_backwards_is_refused_and_state_is_kept():
    model = PowerModel()
    model.step(10.0, 1.0, "driving")
    before = model.step(20.0, 1.0, "driving")
    with pytest.raises(ValueError, match="time went backwards"):
        model.step(5.0, 1.0, "driving")
    assert model.step(20.0, 1.0, "driving") == before


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: mission_energy_budget(1000.0, 0.0), "above zero"),
        (lambda: mission_energy_budget(-1.0, 1.0), "distance_m must not be negative"),
        (lambda: mission_energy_wh(float("nan"), 1.0), "distance_m must be a finite number"),
        (lambda: endurance_h(1.0, solar_w=-1.0), "solar_w must not be negative"),
        (lambda: PowerConfig(solar_bank="roof"), "solar_bank must be one of"),
        (lambda: PowerConfig(initial_actuator_soc=1.5), "initial_actuator_soc must be within 0..1"),
    ],
)
def test_bad_planning_inputs_are_refused_with_a_reason(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_a_changed_speed_changes_the_draw_at_once_and_a_return_gives_the_same_draw():
    # The model keeps the propeller power of the last speed; each reading must still be that of its own speed.
    model, currents = PowerModel(), []
    for k, speed in enumerate([1.07, 1.07, 0.0, 1.93, 1.07]):
        currents.append(model.step(float(k), speed, "idle").actuator_current_a)
    assert currents[1] == pytest.approx(currents[0], rel=1e-6) and currents[4] == pytest.approx(currents[0], rel=1e-6)
    assert currents[2] < currents[1] < currents[3]
