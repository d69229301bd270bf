"""Each estimation equation pinned to hand-computed values (thesis §4.2-4.3, appendix B)."""
import math

import pytest
from pyproj import Geod, Proj

from autopilot.estimation.extrapolation import PositionExtrapolator
from autopilot.estimation.gps_filter import FixVerdict, GpsFixFilter
from autopilot.estimation.imu_filter import LowPass, euler_rates, low_pass_alpha
from autopilot.estimation.lever_arm import antenna_offset_ne, induced_velocity_ne
from autopilot.estimation.local_frame import LocalFrame, meridian_radius, prime_vertical_radius

LAT0, LON0 = 36.963765, -122.00191  # the firmware's gpsOrigin


def test_radii_reproduce_the_firmware_gains():
    # the 2015 firmware's: 0.0110977 m and 0.0089054 m per 1e-7 degree at the origin
    per_1e7_deg = math.pi / 180.0 / 1e7
    assert meridian_radius(math.radians(LAT0)) * per_1e7_deg == pytest.approx(0.0110977, abs=5e-8)
    east_gain = prime_vertical_radius(math.radians(LAT0)) * math.cos(math.radians(LAT0)) * per_1e7_deg
    assert east_gain == pytest.approx(0.0089054, abs=5e-8)


def test_local_frame_eq_4_9_hand_values():
    frame = LocalFrame(LAT0, LON0)
    north, east = frame.to_local(LAT0 + 1e-3, LON0)
    assert north == pytest.approx(110.977, abs=1e-3)  # 1e4 x 0.0110977
    north, east = frame.to_local(LAT0, LON0 + 1e-3)
    assert north == 0.0 and east == pytest.approx(89.054, abs=1e-3)


def test_local_frame_inverse_is_exact():
    frame = LocalFrame(LAT0, LON0)
    for n, e in [(0.0, 0.0), (1234.5, -987.6), (-5000.0, 5000.0)]:
        back = frame.to_local(*frame.to_global(n, e))
        assert back == pytest.approx((n, e), abs=1e-6)


def test_local_frame_against_pyproj_over_10_km_square():
    """Stated accuracy: <= 0.02 m along the axes, <= 1.07 m in range at the corners of a 10 km square."""
    frame = LocalFrame(LAT0, LON0)
    geod = Geod(ellps="WGS84")
    aeqd = Proj(proj="aeqd", lat_0=LAT0, lon_0=LON0, ellps="WGS84")
    worst_range = worst_axis = worst_projection = 0.0
    for i in range(-10, 11):
        for j in range(-10, 11):
            n, e = 500.0 * i, 500.0 * j
            lat, lon = frame.to_global(n, e)
            _, _, distance = geod.inv(LON0, LAT0, lon, lat)
            error = abs(distance - math.hypot(n, e))
            worst_range = max(worst_range, error)
            if i == 0 or j == 0:
                worst_axis = max(worst_axis, error)
            x, y = aeqd(lon, lat)
            worst_projection = max(worst_projection, math.hypot(x - e, y - n))
    assert worst_axis < 0.02
    assert worst_range < 1.07
    assert worst_projection < 1.5


def test_extrapolation_integrates_velocity_and_resets_on_fix():
    ex = PositionExtrapolator()
    ex.reset(10.0, 20.0)
    for _ in range(25):
        ex.advance(0.01, 2.0, -1.0)
    assert (ex.north, ex.east) == pytest.approx((10.5, 19.75))
    for _ in range(75):  # a missed fix: carries on
        ex.advance(0.01, 2.0, -1.0)
    assert (ex.north, ex.east) == pytest.approx((12.0, 19.0))
    ex.reset(11.9, 19.1)
    assert (ex.north, ex.east) == (11.9, 19.1)
    ex.advance(0.5, 2.0, 0.0)
    ex.rebase(1.9, -0.9)  # same fix seen from a frame 10 m north and 20 m east: integral kept
    assert (ex.fix_north, ex.fix_east, ex.north, ex.east) == pytest.approx((1.9, -0.9, 2.9, -0.9))


def test_lever_arm_offset_eq_4_12():
    # Heading east: an antenna 2.709 m aft and 0.155 m to port sits west and a little north.
    dn, de = antenna_offset_ne(math.pi / 2, -2.709, -0.155)
    assert (dn, de) == pytest.approx((0.155, -2.709))
    assert antenna_offset_ne(0.0, -2.709, -0.155) == pytest.approx((-2.709, -0.155))


def test_lever_arm_induced_velocity_and_correction_eq_4_16():
    # Heading north turning to starboard at 0.1 rad/s: Omega x r = (-r y, r x) = (0.0155, -0.2709)
    assert induced_velocity_ne(0.0, 0.1, -2.709, -0.155) == pytest.approx((0.0155, -0.2709))
    (dn, de), (dvn, dve) = antenna_offset_ne(0.0, -2.709, -0.155), induced_velocity_ne(0.0, 0.1, -2.709, -0.155)
    assert (100.0 - dn, 50.0 - de, 1.5 - dvn, 0.0 - dve) == pytest.approx((102.709, 50.155, 1.4845, 0.2709))


def test_euler_rates_eq_b4_hand_values():
    assert euler_rates(0.1, 0.2, 0.3, 0.0, 0.0) == pytest.approx((0.1, 0.2, 0.3))
    roll_rate, pitch_rate, yaw_rate = euler_rates(0.1, 0.2, 0.3, math.pi / 6, math.pi / 4)
    assert roll_rate == pytest.approx(0.4598076, abs=1e-7)
    assert pitch_rate == pytest.approx(0.0232051, abs=1e-7)
    assert yaw_rate == pytest.approx(0.3598076 / 0.7071068, abs=1e-6)  # (q sin + r cos) / cos(pitch)


def test_low_pass_2hz_cutoff():
    alpha = low_pass_alpha(2.0, 0.01)
    assert alpha == pytest.approx(0.01 / (1.0 / (4.0 * math.pi) + 0.01))
    assert alpha == pytest.approx(0.111635, abs=1e-6)
    # Amplitude of a 2 Hz sine after the filter: the discrete first-order gain 0.686 (~ -3 dB)
    lp = LowPass()
    peak = 0.0
    for k in range(2000):
        y = lp.update(math.sin(2 * math.pi * 2.0 * k * 0.01), alpha)
        if k > 1000:
            peak = max(peak, abs(y))
    assert peak == pytest.approx(0.686, abs=0.01)
    slow, slow_peak = LowPass(), 0.0
    for k in range(4000):
        y = slow.update(math.sin(2 * math.pi * 0.1 * k * 0.01), alpha)
        if k > 1000:
            slow_peak = max(slow_peak, abs(y))
    assert slow_peak == pytest.approx(1.0, abs=0.005)  # well below the cutoff: passes


def test_gps_startup_needs_five_consecutive_3d_fixes():
    f = GpsFixFilter(5, 11.0)
    verdicts = [f.offer(0.25 * k, LAT0, LON0, True) for k in range(4)]
    assert verdicts == [FixVerdict.STARTING] * 4
    assert f.offer(1.0, LAT0, LON0, False) is FixVerdict.NO_3D_FIX  # restarts the run
    assert [f.offer(1.25 + 0.25 * k, LAT0, LON0, True) for k in range(5)][-1] is FixVerdict.ACCEPTED
    assert f.ready


def test_gps_rejects_zero_and_slew_in_both_directions():
    f = GpsFixFilter(1, 11.0)
    assert f.offer(0.0, LAT0, LON0, True) is FixVerdict.ACCEPTED
    assert f.offer(0.25, 0.0, 0.0, True) is FixVerdict.ZERO
    step_30m = 30.0 / 110977.0  # degrees of latitude for ~30 m
    assert f.offer(1.0, LAT0 + step_30m, LON0, True) is FixVerdict.SLEW    # 30 m in 1 s: north
    assert f.offer(1.0, LAT0 - step_30m, LON0, True) is FixVerdict.SLEW    # and south
    assert f.offer(1.0, LAT0 + step_30m / 3, LON0, True) is FixVerdict.ACCEPTED  # 10 m in 1 s
    assert f.offer(2.0, math.nan, LON0, True) is FixVerdict.OUT_OF_RANGE
    assert f.offer(2.0, 91.0, LON0, True) is FixVerdict.OUT_OF_RANGE
