"""MANUAL_CONTROL -> core manual input: sign, averaging, 9-bin hysteresis, deadband, timeout, buttons."""
from __future__ import annotations

import math

import pytest

from autopilot.api import CommandResult, Mode, Refusal
from autopilot.mavlink import MavlinkServices
from autopilot.mavlink.manual_control import RudderShaper, throttle_from_z
from services_fake_core import FakeCore
from services_harness import Harness


def make(mode=Mode.MANUAL):
    core = FakeCore()
    core.update(mode=mode)
    return core, Harness(MavlinkServices(core))


def stick(h, r=0, z=0, buttons=0, target=1):
    h.send(h.gcs.mav.manual_control_encode(target, 0, 0, z, r, buttons))


def hold_stick(h, seconds, **axes):
    """QGC's 25 Hz joystick: a message every 4 ticks."""
    for i in range(round(seconds / 0.01)):
        if i % 4 == 0:
            stick(h, **axes)
        h.tick()


def last_input(core):
    return core.called("set_manual_input")[-1][1:]


def test_full_right_stick_is_full_starboard_rudder():
    core, h = make()
    hold_stick(h, 0.5, r=1000, z=1000)
    rudder, throttle = last_input(core)
    assert rudder == pytest.approx(-1.0)          # SeaSlug + is port: r > 0 (yaw right) -> starboard
    assert throttle == pytest.approx(0.7)         # firmware x 7/10


def test_full_left_stick_is_full_port_rudder():
    core, h = make()
    hold_stick(h, 0.5, r=-1000, z=-1000)
    assert last_input(core) == (pytest.approx(1.0), pytest.approx(-0.7))


def test_rudder_moves_one_bin_per_tick():
    shaper = RudderShaper()
    outputs = [round(math.degrees(shaper.step(math.radians(45.0)))) for _ in range(10)]
    assert outputs == [6, 12, 18, 23, 28, 33, 39, 45, 45, 45]


def test_small_stick_is_inside_the_first_bin_and_hysteresis_holds_a_bin():
    core, h = make()
    hold_stick(h, 0.5, r=100)                     # 4.5 deg: below the 6 + 2 deg step up
    assert last_input(core)[0] == 0.0
    hold_stick(h, 0.5, r=200)                     # 9 deg: first bin, 6 deg
    assert last_input(core)[0] == pytest.approx(-6 / 45)
    hold_stick(h, 0.5, r=100)                     # 4.5 deg: above the 6 - 2.5 deg step down, stays
    assert last_input(core)[0] == pytest.approx(-6 / 45)
    hold_stick(h, 0.5, r=50)                      # 2.25 deg: below 3.5 deg, back to centre
    assert last_input(core)[0] == 0.0


@pytest.mark.parametrize("z, throttle", [(0, 0.0), (39, 0.0), (-39, 0.0), (40, 0.028), (500, 0.35), (-1000, -0.7)])
def test_throttle_deadband_and_scale(z, throttle):
    assert throttle_from_z(z) == pytest.approx(throttle)


def test_timeout_goes_neutral_once():
    core, h = make()
    hold_stick(h, 0.3, r=1000, z=800)
    calls_before = len(core.called("set_manual_input"))
    h.run(2.0)
    neutral = core.called("set_manual_input")[calls_before:]
    assert neutral[-1][1:] == (0.0, 0.0)
    assert neutral[-1][0] == pytest.approx(0.28 + 1.0 + 0.01, abs=0.011)   # last message + MAN_TIMEOUT
    assert [call for call in neutral if call[1:] == (0.0, 0.0)] == [neutral[-1]]


def test_timeout_follows_the_man_timeout_parameter():
    core, h = make()
    assert core.params.set("MAN_TIMEOUT", 0.2, Mode.MANUAL).accepted
    stick(h, r=1000)
    h.run(0.5)
    assert last_input(core) == (0.0, 0.0)
    assert core.called("set_manual_input")[-1][0] == pytest.approx(0.21, abs=0.011)


def test_calibration_button_rising_edge():
    core, h = make()
    stick(h, buttons=0x0100)
    stick(h, buttons=0x0100)     # still held: no new request
    stick(h, buttons=0)
    stick(h, buttons=0x0100)
    assert len(core.called("start_rudder_calibration")) == 2


def test_calibration_refusal_is_announced():
    core, h = make()
    core.refusals["start_rudder_calibration"] = CommandResult.refused(Refusal.DENIED, "only in Manual or Hold")
    stick(h, buttons=0x0100)
    assert h.gcs.texts() == ["Rudder calibration refused: only in Manual or Hold"]


def test_out_of_range_sticks_are_ignored_counted_and_announced_once():
    core, h = make()
    hold_stick(h, 0.2, r=400)
    good = last_input(core)
    stick(h, r=1500)
    stick(h, z=-32000)
    h.run(0.2)
    assert h.services.manual.rejected == 2
    assert len(h.gcs.texts()) == 1 and "r=1500 outside +-1000" in h.gcs.texts()[0]
    assert all(abs(call[1]) <= 1 and abs(call[2]) <= 1 for call in core.called("set_manual_input"))
    assert last_input(core) == good               # the refused values never reached the core


def test_unused_axis_keeps_its_value():
    core, h = make()
    hold_stick(h, 0.3, r=-1000, z=600)
    hold_stick(h, 0.3, r=32767, z=600)           # INT16_MAX = axis not in use
    assert last_input(core)[0] == pytest.approx(1.0)


def test_nothing_is_forwarded_outside_manual_mode():
    core, h = make(mode=Mode.AUTO)
    hold_stick(h, 0.5, r=1000, z=1000)
    assert core.called("set_manual_input") == []


def test_joystick_for_another_vehicle_is_ignored():
    core, h = make()
    for _ in range(5):
        stick(h, r=1000, target=7)
        h.tick()
    assert core.called("set_manual_input") == []
