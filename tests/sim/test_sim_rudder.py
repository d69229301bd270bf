"""Rudder dynamics (thesis Fig. 3.4) and the rudder node: calibration, deadband, resolution, stall."""
import math

import pytest

from canbus.custom import encode_custom
from canbus.nodes import NodeId, RudderError, RudderStatus
from sim.config import PlantConfig
from sim.plant import Plant
from sim.rudder import RUDDER_LIMIT_RAD, RudderActuator
from sim_test_support import Run, calibrate_rudder, rudder_order, throttle_command

RUDDER = int(NodeId.RUDDER)


def _step_response(actuator: RudderActuator, order: float, steps: int) -> list[float]:
    actuator.set_order(order)
    return [actuator.step() for _ in range(steps)]


def test_step_shows_the_0_08_s_delay_then_25_78_deg_per_s():
    actuator = RudderActuator(0.01)
    angles = _step_response(actuator, math.radians(40), 300)
    assert angles[:8] == [0.0] * 8                          # 8 steps = 0.08 s of pure delay
    assert angles[8] == pytest.approx(math.radians(25.78) * 0.01)
    # One second of motion (100 steps) slews exactly 25.78 deg, then it settles on the order.
    assert math.degrees(angles[8 + 99]) == pytest.approx(25.78)
    assert angles[-1] == pytest.approx(math.radians(40))


def test_saturates_at_45_degrees():
    actuator = RudderActuator(0.01)
    angles = _step_response(actuator, math.radians(80), 400)
    assert max(angles) == pytest.approx(RUDDER_LIMIT_RAD)
    assert actuator.at_port_limit


def test_deadband_option_ignores_small_orders():
    plain, banded = RudderActuator(0.01), RudderActuator(0.01, deadband=True)
    for a in (plain, banded):
        _step_response(a, math.radians(1.5), 100)
    assert plain.angle_rad == pytest.approx(math.radians(1.5))
    assert banded.angle_rad == 0.0
    _step_response(banded, math.radians(10), 200)
    assert abs(banded.angle_rad - math.radians(10)) <= math.radians(1.72)


def test_resolution_option_quantises_to_0_2_degrees():
    actuator = RudderActuator(0.01, resolution=True)
    _step_response(actuator, math.radians(3.13), 100)
    assert math.degrees(actuator.effective_angle_rad) == pytest.approx(3.2)


def test_uncalibrated_rudder_ignores_orders_until_0x081_sweep():
    run = Run(Plant(PlantConfig()))
    run.run_for(2.0, rudder_order(0.3))
    assert run.plant.truth.rudder_angle_rad == 0.0
    assert run.last("PGN127245").fields["position"] is None      # no angle until calibrated
    assert not run.last("NODE_STATUS", RUDDER).fields["status"] & RudderStatus.CALIBRATED

    run.clear()
    run.run_for(10.0, calibrate_rudder())
    statuses = [d.fields["status"] for d in run.messages["NODE_STATUS"] if d.fields["node_id"] == RUDDER]
    details = run.messages["RUDDER_DETAILS"]
    assert any(s & RudderStatus.CALIBRATING for s in statuses)
    assert any(s & RudderStatus.AT_PORT_LIMIT for s in statuses) or any(d.fields["port_limit_hit"] for d in details)
    assert any(d.fields["starboard_limit_hit"] for d in details)
    assert statuses[-1] == RudderStatus.CALIBRATED
    last = details[-1].fields
    assert (last["calibrated"], last["calibrating"]) == (1, 0)
    assert (last["port_limit_adc"], last["starboard_limit_adc"]) == (3500, 500)
    # Calibrated: it now follows orders and reports its angle.
    run.run_for(3.0, rudder_order(0.3))
    assert run.plant.truth.rudder_angle_rad == pytest.approx(0.3)
    assert run.last("PGN127245").fields["position"] == pytest.approx(0.3, abs=1e-4)


def test_stall_fault_raises_motor_inoperable_and_recalibration_clears_it():
    run = Run(Plant(PlantConfig(rudder_calibrated=True)))
    run.run_for(1.0)
    run.plant.inject("rudder_stall")
    run.run_for(2.0, rudder_order(0.4))
    status = run.last("NODE_STATUS", RUDDER).fields
    assert status["errors"] & RudderError.MOTOR_INOPERABLE
    assert run.plant.truth.rudder_angle_rad == 0.0
    assert run.plant.rudder_node.power_state == "disabled"
    run.plant.clear("rudder_stall")
    run.run_for(10.0, calibrate_rudder())
    status = run.last("NODE_STATUS", RUDDER).fields
    assert status["errors"] == 0 and status["status"] == RudderStatus.CALIBRATED


def test_tx_rate_message_changes_rudder_rates():
    run = Run(Plant(PlantConfig(rudder_calibrated=True)))
    run.run_for(1.0, [encode_custom("RUDDER_SET_TX_RATE", angle_rate=20, details_rate=255)])
    run.clear()
    run.run_for(5.0)
    assert len(run.messages["PGN127245"]) == 100          # 20 Hz
    assert len(run.messages["RUDDER_DETAILS"]) == 20       # unchanged 4 Hz


def test_rudder_power_state_follows_the_driver_modes():
    run = Run(Plant(PlantConfig(rudder_calibrated=True)))
    run.run_for(2.0)
    assert run.plant.rudder_node.power_state == "idle"
    run.run_for(0.5, rudder_order(0.2) + throttle_command(0))
    assert run.plant.rudder_node.power_state == "driving"


def test_order_on_the_bus_moves_the_blade_after_0_08_s_at_25_78_deg_per_s():
    run = Run(Plant(PlantConfig(rudder_calibrated=True)))
    run.run_for(1.0)
    angles = []
    run.step(rudder_order(math.radians(-30)))
    angles.append(run.plant.truth.rudder_angle_rad)
    for _ in range(150):
        run.step()
        angles.append(run.plant.truth.rudder_angle_rad)
    first_move = next(i for i, a in enumerate(angles) if a != 0.0)
    assert first_move == 8                                     # 0.08 s after the order arrived
    assert math.degrees(angles[first_move + 99]) == pytest.approx(-25.78)
    reported = run.last("PGN127245").fields["position"]
    assert reported == pytest.approx(math.radians(-30), abs=1e-4)


def test_a_healthy_rudder_chasing_busy_orders_never_reports_a_stall():
    import random
    rng = random.Random(4)
    run = Run(Plant(PlantConfig(rudder_calibrated=True)))
    for _ in range(600):               # a new order every 0.1 s, often reversing, for 60 s
        run.run_for(0.1, rudder_order(rng.uniform(-0.5, 0.5)))
    assert not any(d.fields["errors"] for d in run.messages["NODE_STATUS"] if d.fields["node_id"] == RUDDER)
    assert run.plant.rudder_node.power_state == "driving"
