"""L2+ aim point (near and far), lateral acceleration, rudder mapping eq. 4.21, speed control."""
import math

import pytest

from autopilot.guidance.l2plus import AIM_BEHIND_ACCEL, aim_point, lateral_acceleration
from autopilot.guidance.rudder import rudder_command
from autopilot.guidance.speed import SpeedController

TAN30 = math.tan(math.radians(30.0))
LEG = (0.0, 0.0, 1000.0, 0.0)  # wp0 -> wp1, due north


def test_aim_point_near_path_is_on_the_l2_circle():
    # |Vg| = 2, T* = 12 -> L2 = 24; e = 10 < L2: down = max(10/tan30, sqrt(24^2 - 10^2)) = 21.817
    aim = aim_point(500.0, 10.0, *LEG, 2.0, 12.0, 2.0, TAN30)
    assert aim.l2 == 24.0
    assert aim.crosstrack == pytest.approx(10.0)  # east of a northbound leg = right of it
    assert (aim.north, aim.east) == pytest.approx((500.0 + math.sqrt(476.0), 0.0))
    assert aim.distance_to_go == pytest.approx(500.0)


def test_aim_point_near_path_respects_intercept_angle():
    # e = 20: 20/tan30 = 34.64 > sqrt(24^2 - 20^2) = 13.27, so the intercept angle governs
    aim = aim_point(500.0, -20.0, *LEG, 2.0, 12.0, 2.0, TAN30)
    assert aim.crosstrack == pytest.approx(-20.0)
    assert aim.north == pytest.approx(500.0 + 20.0 / TAN30)


def test_aim_point_far_from_path_capped_by_m_star():
    # e = 100 > L2: min(100/tan30 = 173.2, M* L2 = 48) = 48
    aim = aim_point(500.0, 100.0, *LEG, 2.0, 12.0, 2.0, TAN30)
    assert (aim.north, aim.east) == pytest.approx((548.0, 0.0))
    # steep intercept angle: 100/tan80 = 17.63 < 48
    aim = aim_point(500.0, 100.0, *LEG, 2.0, 12.0, 2.0, math.tan(math.radians(80.0)))
    assert aim.north == pytest.approx(500.0 + 100.0 / math.tan(math.radians(80.0)))


def test_aim_point_never_past_next_waypoint():
    aim = aim_point(990.0, 5.0, *LEG, 2.0, 12.0, 2.0, TAN30)
    assert (aim.north, aim.east) == pytest.approx((1000.0, 0.0))
    past = aim_point(1010.0, 0.0, *LEG, 2.0, 12.0, 2.0, TAN30)
    assert past.distance_to_go == 0.0 and (past.north, past.east) == pytest.approx((1000.0, 0.0))


def test_lateral_acceleration_hand_value():
    # V = 2 m/s north, aim 20 m north 20 m east: sin(eta) = 1/sqrt2, L = 20 sqrt2 -> a = 2*4/(40) = 0.2
    a, behind = lateral_acceleration(0.0, 0.0, 2.0, 0.0, 20.0, 20.0)
    assert a == pytest.approx(0.2) and not behind
    assert lateral_acceleration(0.0, 0.0, 2.0, 0.0, 20.0, -20.0)[0] == pytest.approx(-0.2)
    assert lateral_acceleration(0.0, 0.0, 2.0, 0.0, 30.0, 0.0) == (0.0, False)


def test_lateral_acceleration_aim_behind_turns_hard_the_short_way():
    assert lateral_acceleration(0.0, 0.0, 2.0, 0.0, -10.0, 5.0) == (AIM_BEHIND_ACCEL, True)
    assert lateral_acceleration(0.0, 0.0, 2.0, 0.0, -10.0, -5.0) == (-AIM_BEHIND_ACCEL, True)
    assert lateral_acceleration(0.0, 0.0, 0.05, 0.0, -10.0, 5.0) == (0.0, False)  # not moving


def test_aim_behind_has_hysteresis_until_eta_below_80_deg():
    ahead_85 = (math.cos(math.radians(85.0)) * 20.0, math.sin(math.radians(85.0)) * 20.0)  # eta = 85 deg
    assert lateral_acceleration(0.0, 0.0, 2.0, 0.0, *ahead_85, was_behind=True) == (AIM_BEHIND_ACCEL, True)
    a, behind = lateral_acceleration(0.0, 0.0, 2.0, 0.0, *ahead_85, was_behind=False)
    assert not behind and a == pytest.approx(2 * 4 * math.sin(math.radians(85.0)) / 20.0)
    ahead_75 = (math.cos(math.radians(75.0)) * 20.0, math.sin(math.radians(75.0)) * 20.0)
    assert lateral_acceleration(0.0, 0.0, 2.0, 0.0, *ahead_75, was_behind=True)[1] is False


def test_rudder_mapping_eq_4_21():
    # -atan(5.8789 (0.2 - 0.4*0.1) / (2 * 1.8)) = -atan(0.2612844) = -0.2555708 rad (starboard)
    delta = rudder_command(0.2, 0.1, 2.0, 1.8, 5.8789, 0.4, math.radians(45.0))
    assert delta == pytest.approx(-0.2555708, abs=1e-7)
    assert rudder_command(-0.2, -0.1, 2.0, 1.8, 5.8789, 0.4, math.radians(45.0)) == pytest.approx(0.2555708, abs=1e-7)


def test_rudder_saturates_and_centres_when_stopped():
    max_rudder = math.radians(45.0)
    assert rudder_command(AIM_BEHIND_ACCEL, 0.0, 2.0, 1.8, 5.8789, 0.4, max_rudder) == -max_rudder
    assert rudder_command(-AIM_BEHIND_ACCEL, 0.0, 2.0, 1.8, 5.8789, 0.4, max_rudder) == max_rudder
    assert rudder_command(0.5, 0.0, 0.0, 1.8, 5.8789, 0.4, max_rudder) == 0.0
    assert rudder_command(0.5, 0.0, 2.0, math.nan, 5.8789, 0.4, max_rudder) == 0.0


def test_speed_controller_feed_forward_and_integral():
    pi = SpeedController()
    assert pi.throttle(1.0, 1.0, 0.01, 0.5, 0.2, 0.55) == pytest.approx(0.55)  # on speed: feed-forward
    pi.reset()
    first = pi.throttle(1.0, 0.5, 0.01, 0.5, 0.2, 0.55)
    assert first == pytest.approx(0.55 + 0.25 + 0.2 * 0.005)
    for _ in range(99):
        last = pi.throttle(1.0, 0.5, 0.01, 0.5, 0.2, 0.55)
    assert last == pytest.approx(0.55 + 0.25 + 0.2 * 0.5)  # 1 s of 0.5 m/s error
    assert pi.throttle(5.0, 0.0, 0.01, 0.5, 0.2, 0.55) == 1.0   # saturates, integral frozen
    assert pi.integral == pytest.approx(0.5)


def test_speed_controller_settles_on_a_1_hz_sensor_with_default_gains():
    """Instant plant (speed = 1.9 x throttle, thesis §3.2) sampled at 1 Hz like the DST800."""
    from autopilot.params import ParameterStore
    store = ParameterStore()
    kp, ki, ff = store.get("SPD_KP"), store.get("SPD_KI"), store.get("SPD_FF")
    pi, measured, speed = SpeedController(), 0.0, 0.0
    for k in range(6000):
        if k % 100 == 0:
            measured = speed
        speed = 1.9 * pi.throttle(1.0, measured, 0.01, kp, ki, ff)
    assert speed == pytest.approx(1.0, abs=0.01)
