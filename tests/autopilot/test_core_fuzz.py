"""Whatever arrives on the bus or through the API, the core answers and never raises."""
import math

import can
from hypothesis import given, settings
from hypothesis import strategies as st

from autopilot.api import CommandResult, Mode
from autopilot.core import AutopilotCore
from tests.autopilot import bus_frames as bf

KNOWN_IDS = [0x080, 0x090, 0x102, 0x106, 0x107, 0x108, 0x109, 0x10A, 0x300, 0x301, 0x402]
N2K_IDS = [0x09F10D02, 0x09F80105, 0x09F80205, 0x0DF50B05, 0x0DF5030B, 0x0DF21404, 0x0DF80505, 0x09FD0205]

frames = st.builds(
    lambda ext, std_id, ext_id, data: can.Message(arbitration_id=ext_id if ext else std_id, is_extended_id=ext,
                                                   data=data),
    st.booleans(), st.sampled_from(KNOWN_IDS) | st.integers(0, 0x7FF),
    st.sampled_from(N2K_IDS) | st.integers(0, 0x1FFFFFFF), st.binary(min_size=0, max_size=8))
numbers = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([0.0, -1.0, 1.0, 1e308])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(frames, max_size=6), min_size=1, max_size=30))
def test_random_frames_never_crash_the_step(bursts):
    core = AutopilotCore()
    t = 0.0
    for burst in bursts:
        good = bf.all_core(36.95 + t * 1e-5, -122.0)
        out = core.step(t, good + burst)
        assert isinstance(out, list)
        t += 0.01
    snap = core.snapshot()
    assert snap.mode in set(Mode)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["manual", "speed", "home", "reposition", "mode", "waypoint", "start",
                                            "arm", "calibrate"]), numbers, numbers), max_size=12))
def test_random_requests_get_an_answer(calls):
    core = AutopilotCore()
    core.step(0.0, bf.all_core(36.95, -122.0))
    for t, (name, a, b) in enumerate(calls, start=1):
        if name == "manual":
            result = core.set_manual_input(t, a, b)
        elif name == "speed":
            result = core.set_speed(t, a, ground=b > 0)
        elif name == "home":
            result = core.set_home(t, a, b)
        elif name == "reposition":
            result = core.reposition(t, a, b)
        elif name == "mode":
            result = core.request_mode(t, list(Mode)[int(abs(a)) % 5 if math.isfinite(a) else 0])
        elif name == "waypoint":
            result = core.set_current_waypoint(t, int(a) if math.isfinite(a) and abs(a) < 1e9 else -1)
        elif name == "start":
            result = core.start_mission(t, int(a) if math.isfinite(a) and abs(a) < 1e9 else -1)
        elif name == "arm":
            result = core.set_actuators_enabled(t, a > 0)
        else:
            result = core.start_rudder_calibration(t)
        assert isinstance(result, CommandResult)
        assert result.accepted or result.reason
        core.step(t + 0.01, bf.all_core(36.95, -122.0))
