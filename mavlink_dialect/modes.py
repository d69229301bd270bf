"""The one mode table every side shares: SeaSlug modes <-> MAVLink HEARTBEAT / SET_MODE / standard modes.

The autopilot presents itself as ArduPilot Rover (stock QGroundControl offers its mode selector only to ArduPilot and PX4), so custom_mode carries Rover
mode numbers. FAULT has no Rover counterpart: it reports as HOLD (actuators neutral) and cannot be
commanded. Numeric MAVLink constants are written out here (they are fixed by the spec) so that this
module does not need the 1.8 MB generated dialect; a test checks them against it.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

# MAV_MODE_FLAG
MODE_FLAG_CUSTOM_MODE_ENABLED = 1
MODE_FLAG_AUTO_ENABLED = 4
MODE_FLAG_GUIDED_ENABLED = 8
MODE_FLAG_STABILIZE_ENABLED = 16
MODE_FLAG_MANUAL_INPUT_ENABLED = 64
MODE_FLAG_SAFETY_ARMED = 128

# MAV_STANDARD_MODE
STANDARD_MODE_NON_STANDARD = 0
STANDARD_MODE_POSITION_HOLD = 1
STANDARD_MODE_SAFE_RECOVERY = 5
STANDARD_MODE_MISSION = 6

# MAV_MODE_PROPERTY
MODE_PROPERTY_NOT_USER_SELECTABLE = 2


class SeaSlugMode(enum.IntEnum):
    """Values equal the SEASLUG_MODE enum of seaslug.xml (CONTROLLER_DATA.mode)."""

    MANUAL = 0
    HOLD = 1
    AUTO = 2
    RETURN = 3
    FAULT = 4
    GUIDED = 5
    LOITER = 6


@dataclass(frozen=True)
class ModeInfo:
    mode: SeaSlugMode
    name: str                 # AVAILABLE_MODES.mode_name, and what GCS displays
    rover_custom_mode: int    # ArduPilot Rover custom_mode number
    standard_mode: int        # MAV_STANDARD_MODE (0 = non-standard)
    user_selectable: bool     # may a ground station command it?
    is_autopilot_mode: bool   # the controller steers (base_mode AUTO|GUIDED)
    has_manual_input: bool    # rudder/throttle come from the operator (base_mode MANUAL_INPUT)

    @property
    def mode_properties(self) -> int:
        """AVAILABLE_MODES.properties bits."""
        return 0 if self.user_selectable else MODE_PROPERTY_NOT_USER_SELECTABLE


ROVER_MANUAL, ROVER_HOLD, ROVER_LOITER, ROVER_AUTO, ROVER_RTL, ROVER_GUIDED = 0, 4, 5, 10, 11, 15

MODE_TABLE: tuple[ModeInfo, ...] = (
    ModeInfo(SeaSlugMode.MANUAL, "Manual", ROVER_MANUAL, STANDARD_MODE_NON_STANDARD, True, False, True),
    # A boat in Hold drifts with outputs neutral: that is not MAV_STANDARD_MODE_POSITION_HOLD.
    ModeInfo(SeaSlugMode.HOLD, "Hold", ROVER_HOLD, STANDARD_MODE_NON_STANDARD, True, False, False),
    ModeInfo(SeaSlugMode.AUTO, "Auto", ROVER_AUTO, STANDARD_MODE_MISSION, True, True, False),
    ModeInfo(SeaSlugMode.RETURN, "RTL", ROVER_RTL, STANDARD_MODE_SAFE_RECOVERY, True, True, False),
    # MAV_STANDARD_MODE has no "go to a point" mode.
    ModeInfo(SeaSlugMode.GUIDED, "Guided", ROVER_GUIDED, STANDARD_MODE_NON_STANDARD, True, True, False),
    # Loiter keeps the boat within LOIT_RADIUS of its point: a position hold, as ArduRover's.
    ModeInfo(SeaSlugMode.LOITER, "Loiter", ROVER_LOITER, STANDARD_MODE_POSITION_HOLD, True, True, False),
    ModeInfo(SeaSlugMode.FAULT, "Fault", ROVER_HOLD, STANDARD_MODE_NON_STANDARD, False, False, False),
)

_BY_MODE = {info.mode: info for info in MODE_TABLE}


def info(mode: SeaSlugMode) -> ModeInfo:
    return _BY_MODE[SeaSlugMode(mode)]


def base_mode(mode: SeaSlugMode, armed: bool) -> int:
    """HEARTBEAT.base_mode for a mode, built the way ArduPilot Rover builds it."""
    entry = info(mode)
    flags = MODE_FLAG_CUSTOM_MODE_ENABLED
    if entry.has_manual_input:
        flags |= MODE_FLAG_MANUAL_INPUT_ENABLED
    if entry.is_autopilot_mode:
        flags |= MODE_FLAG_AUTO_ENABLED | MODE_FLAG_GUIDED_ENABLED
    if armed:
        flags |= MODE_FLAG_SAFETY_ARMED
    return flags


def custom_mode(mode: SeaSlugMode) -> int:
    """HEARTBEAT.custom_mode (ArduPilot Rover numbering)."""
    return info(mode).rover_custom_mode


def mode_from_custom_mode(custom: int) -> SeaSlugMode | None:
    """The commandable SeaSlug mode for a Rover custom_mode, or None if SeaSlug has no such mode."""
    for entry in MODE_TABLE:
        if entry.user_selectable and entry.rover_custom_mode == custom:
            return entry.mode
    return None


def mode_from_standard_mode(standard: int) -> SeaSlugMode | None:
    """The commandable SeaSlug mode for MAV_CMD_DO_SET_STANDARD_MODE, or None if unsupported."""
    if standard == STANDARD_MODE_NON_STANDARD:
        return None
    for entry in MODE_TABLE:
        if entry.user_selectable and entry.standard_mode == standard:
            return entry.mode
    return None


def mode_from_set_mode(base: int, custom: int) -> SeaSlugMode | None:
    """Mode requested by SET_MODE / MAV_CMD_DO_SET_MODE.

    With CUSTOM_MODE_ENABLED the custom_mode decides (what QGC, MAVSDK and MAVProxy send); without
    it the thesis semantics apply: AUTO flag set and MANUAL clear -> Auto, MANUAL set and AUTO
    clear -> Manual. Anything else is not a mode request (None: refuse it).
    """
    if base & MODE_FLAG_CUSTOM_MODE_ENABLED:
        return mode_from_custom_mode(int(custom))
    auto = bool(base & MODE_FLAG_AUTO_ENABLED)
    manual = bool(base & MODE_FLAG_MANUAL_INPUT_ENABLED)
    if auto and not manual:
        return SeaSlugMode.AUTO
    if manual and not auto:
        return SeaSlugMode.MANUAL
    return None


def available_modes() -> tuple[ModeInfo, ...]:
    """The list AVAILABLE_MODES reports, in order (mode_index = position + 1).

    The standard-modes protocol wants each custom_mode listed once; FAULT shares HOLD's number (it
    reports as Hold, with system_status CRITICAL and a STATUSTEXT), so it is not listed separately.
    """
    return tuple(entry for entry in MODE_TABLE if entry.mode is not SeaSlugMode.FAULT)
