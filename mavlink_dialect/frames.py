"""MAV_FRAME classes and the x/y scaling of MISSION_ITEM_INT / COMMAND_INT, shared by every side.

MAVLink defines x/y of the *_INT messages as degrees * 1e7 in global frames and metres * 1e4 in
local frames; other frames (e.g. MAV_FRAME_MISSION) carry plain values. Numbers are MAVLink's
MAV_FRAME enum, spelled out so this module does not need the generated dialect (a test checks them).
"""
from __future__ import annotations

import math

FRAME_GLOBAL = 0
FRAME_LOCAL_NED = 1
FRAME_MISSION = 2
FRAME_GLOBAL_RELATIVE_ALT = 3
FRAME_GLOBAL_INT = 5
FRAME_GLOBAL_RELATIVE_ALT_INT = 6
FRAME_LOCAL_OFFSET_NED = 7
FRAME_BODY_NED = 8
FRAME_BODY_OFFSET_NED = 9
FRAME_GLOBAL_TERRAIN_ALT = 10
FRAME_GLOBAL_TERRAIN_ALT_INT = 11

GLOBAL_FRAMES = frozenset({FRAME_GLOBAL, FRAME_GLOBAL_RELATIVE_ALT, FRAME_GLOBAL_INT, FRAME_GLOBAL_RELATIVE_ALT_INT,
                           FRAME_GLOBAL_TERRAIN_ALT, FRAME_GLOBAL_TERRAIN_ALT_INT})
LOCAL_FRAMES = frozenset({FRAME_LOCAL_NED, FRAME_LOCAL_OFFSET_NED, FRAME_BODY_NED, FRAME_BODY_OFFSET_NED})


def int_scale(frame: int) -> float:
    """Factor between a position in degrees/metres and the int32 x/y of MISSION_ITEM_INT / COMMAND_INT."""
    if frame in GLOBAL_FRAMES:
        return 1e7
    if frame in LOCAL_FRAMES:
        return 1e4
    return 1.0


def from_int(value: int, frame: int) -> float:
    return value / int_scale(frame)


def to_int(value: float, frame: int) -> int:
    """Degrees/metres -> int32 wire value. ValueError for NaN/inf or a value that does not fit int32."""
    if not math.isfinite(value):
        raise ValueError(f"{value!r} is not a finite position")
    scaled = round(value * int_scale(frame))
    if not -2**31 <= scaled < 2**31:
        raise ValueError(f"{value!r} does not fit MAVLink's int32 x/y in frame {frame}")
    return scaled
