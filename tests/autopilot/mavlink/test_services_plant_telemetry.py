"""The full telemetry set from the real core in lockstep with the plant: every value has come through the
plant's CAN frames, the core's snapshot and real MAVLink bytes."""
from __future__ import annotations

import math
from collections import defaultdict

import pytest

import mavlink_dialect
from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from autopilot.shell.lockstep import Lockstep
from sim.config import DEFAULT_START_DAYS, DEFAULT_START_SECONDS, PlantConfig
from sim.plant import Plant


@pytest.fixture(scope="module")
def received():
    plant = Plant(PlantConfig(solar=True, rudder_calibrated=True, gps_startup_s=2.0), seed=5)
    lockstep = Lockstep(plant, AutopilotCore())
    services = MavlinkServices(lockstep.core, telemetry="radio")
    mav = mavlink_dialect.mavlink()
    packer, parser = mav.MAVLink(None, srcSystem=1, srcComponent=1), mav.MAVLink(None)
    inbox: dict[str, list] = defaultdict(list)

    def downlink(ls, t):
        for item in services.tick(t):
            for msg in parser.parse_buffer(item.msg.pack(packer)) or ():
                inbox[msg.get_type()].append(msg)

    lockstep.run_until(6.0, downlink)
    return plant, lockstep.core.snapshot(), inbox


def test_system_time_is_the_simulated_gps_date(received):
    plant, snap, inbox = received
    start_us = (DEFAULT_START_DAYS * 86400 + DEFAULT_START_SECONDS) * 1e6
    last = inbox["SYSTEM_TIME"][-1]
    assert last.time_unix_usec == pytest.approx(start_us + last.time_boot_ms * 1000, abs=20_000)


def test_node_status_rudder_raw_and_tokimec_from_the_bus(received):
    plant, snap, inbox = received
    nodes = inbox["NODE_STATUS"][-1]
    assert nodes.rudder_status & 0x1 and nodes.imu_status & 0x1 and nodes.hil_status & 0x1
    assert nodes.power_voltage != 255 and nodes.rudder_temp != 127
    raw = inbox["RUDDER_RAW"][-1]
    assert (raw.port_limit_val, raw.starboard_limit_val) == (plant.rudder_node.port_limit_adc,
                                                             plant.rudder_node.starboard_limit_adc)
    tok = inbox["TOKIMEC"][-1]
    assert tok.z_accel == pytest.approx(9.81 * 256, abs=30)
    assert tok.latitude == pytest.approx(math.radians(plant.config.start_lat_deg) * 2 ** 29, abs=2 ** 29 * 1e-6)
    assert len(inbox["TOKIMEC"]) == len(inbox["NODE_STATUS"]) == 6             # 1 Hz over 6 s
    assert len(inbox["RUDDER_RAW"]) >= 5           # from the first 0x080 on (the rudder node talks at 4 Hz)


def test_main_power_solar_and_wso100_air_from_the_bus(received):
    plant, snap, inbox = received
    power = inbox["MAIN_POWER"][-1]
    assert power.solar_voltage == 17500 and 0 < power.solar_current <= round(plant.config.solar_w / 17.5 * 1000)
    wso = inbox["WSO100"][-1]
    assert wso.temperature == pytest.approx(plant.config.air_temperature_c, abs=0.01)
    assert wso.pressure == pytest.approx(plant.config.air_pressure_pa / 1000)
    assert wso.humidity == pytest.approx(plant.config.humidity_ratio * 100, abs=0.01)


def test_sys_status_health_bits_as_ardupilot_sets_them(received):
    plant, snap, inbox = received
    m = mavlink_dialect.mavlink()
    status = inbox["SYS_STATUS"][-1]
    # nothing is in error at the dock: QGC's "unhealthy" is enabled and not healthy
    assert status.onboard_control_sensors_enabled & ~status.onboard_control_sensors_health == 0
    rc = m.MAV_SYS_STATUS_SENSOR_RC_RECEIVER      # the RC node reports, no transmitter override needed
    assert status.onboard_control_sensors_enabled & rc and status.onboard_control_sensors_health & rc
    fence = m.MAV_SYS_STATUS_GEOFENCE             # no fence: not present, never breached
    assert not status.onboard_control_sensors_present & fence and status.onboard_control_sensors_health & fence
    assert status.battery_remaining == round(plant.power.actuator_soc * 100)


def test_battery_remaining_follows_the_bank_state_of_charge():
    from sim.power import PowerConfig, PowerModel

    plant = Plant(PlantConfig(rudder_calibrated=True, gps_startup_s=2.0), seed=5)
    plant.power_model = PowerModel(PowerConfig(initial_actuator_soc=0.4))
    lockstep = Lockstep(plant, AutopilotCore())
    services = MavlinkServices(lockstep.core, telemetry="radio")
    lockstep.run_until(3.0)
    (status,) = services.telemetry.build("SYS_STATUS", lockstep.core.snapshot())
    (battery,) = services.telemetry.build("BATTERY_STATUS", lockstep.core.snapshot())
    assert abs(status.battery_remaining - 40) <= 2 and battery.battery_remaining == status.battery_remaining
