"""The MAVLink enum numbers SeaSlug code names: MAV_CMD, MAV_SEVERITY and MAV_PARAM_TYPE.

Spelled out so that the core, the sim and the tools need not load the generated dialect to name a
command; `tests/mavlink_dialect/test_enums.py` checks every one against it.
"""
from __future__ import annotations

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_DO_SET_MODE = 176
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_CMD_MISSION_START = 300
MAV_CMD_COMPONENT_ARM_DISARM = 400

MAV_SEVERITY_EMERGENCY = 0
MAV_SEVERITY_ALERT = 1
MAV_SEVERITY_CRITICAL = 2
MAV_SEVERITY_ERROR = 3
MAV_SEVERITY_WARNING = 4
MAV_SEVERITY_NOTICE = 5
MAV_SEVERITY_INFO = 6
MAV_SEVERITY_DEBUG = 7

MAV_PARAM_TYPE_REAL32 = 9   # every SeaSlug parameter travels as a float
