"""The two identities the autopilot can present to ground stations.

- "rover" (default): looks like ArduPilot Rover on a boat frame, because stock QGroundControl gives a
  mode selector and Start Mission / RTL / Hold actions only to ArduPilot and PX4.
  ArduPilot conventions follow from that: mission item 0 is home, parameters C-cast, and the
  parameters QGC's ArduPilot setup pages read are served, each mapped onto what the
  SeaSlug really has.
- "generic": spec-pure MAV_AUTOPILOT_GENERIC; mission item 0 is the first real item, byte-wise
  parameter encoding, no ArduPilot parameters.

Both use the mode table of `mavlink_dialect.modes` (custom_mode = Rover numbers) and serve the
standard-modes messages.
"""
from __future__ import annotations

from dataclasses import dataclass

from mavlink_dialect import modes

MAV_AUTOPILOT_GENERIC = 0
MAV_AUTOPILOT_ARDUPILOTMEGA = 3
MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE = 16
MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST = 131072


@dataclass(frozen=True)
class CompatParam:
    """A read-only parameter served only so a ground station's setup pages find what they read."""

    name: str
    value: float
    meaning: str   # why it has this value on the SeaSlug (shown when a write is refused)


@dataclass(frozen=True)
class IdentityProfile:
    name: str
    autopilot: int                 # HEARTBEAT.autopilot
    mission_seq_offset: int        # 1 when MAVLink mission item 0 is home (ArduPilot), else 0
    param_encoding_capability: int  # all values are REAL32, so both encodings read the same bytes
    compat_params: tuple[CompatParam, ...]
    # AVAILABLE_MODES / CURRENT_MODE carry MAV_STANDARD_MODE numbers. QGC renames a standard mode
    # ("Mission", "Safe Recovery"), but its ArduPilot plugin switches modes by ArduRover name ("Auto",
    # "RTL", "Guided") for its Fly-view buttons, so the rover identity reports them all non-standard.
    standard_mode_numbers: bool


def _rover_compat_params() -> tuple[CompatParam, ...]:
    no_rc = ("the SeaSlug has no RC input on the autopilot (its RC node drives the actuators on CAN); "
             "the ground-station joystick spans the full range")
    params = [
        CompatParam("FRAME_CLASS", 2, "2 = boat"),
        CompatParam("FRAME_TYPE", 0, "one rudder, one propeller"),
        CompatParam("RCMAP_ROLL", 1, no_rc),
        CompatParam("RCMAP_PITCH", 2, no_rc),
        CompatParam("RCMAP_THROTTLE", 3, no_rc),
        CompatParam("RCMAP_YAW", 4, no_rc),
    ]
    for channel in (1, 2, 3, 4):
        params += [
            CompatParam(f"RC{channel}_MIN", 1000, no_rc),
            CompatParam(f"RC{channel}_MAX", 2000, no_rc),
            CompatParam(f"RC{channel}_TRIM", 1500, no_rc),
            CompatParam(f"RC{channel}_REVERSED", 0, no_rc),
        ]
    heading = ("heading comes from the factory-calibrated Tokimec IMU; these values tell QGC's "
               "sensor page it is calibrated")
    params += [
        CompatParam("COMPASS_DEV_ID", 1, heading),
        CompatParam("COMPASS_USE", 1, heading),
        CompatParam("COMPASS_OFS_X", 0.001, heading),
        CompatParam("COMPASS_OFS_Y", 0.001, heading),
        CompatParam("COMPASS_OFS_Z", 0.001, heading),
        CompatParam("COMPASS_DEC", 0.0, "the IMU yaw is used as is; no declination is applied"),
    ]
    for n in (2, 3):
        params += [CompatParam(f"COMPASS_DEV_ID{n}", 0, "no such compass"),
                   CompatParam(f"COMPASS_USE{n}", 0, "no such compass")]
        params += [CompatParam(f"COMPASS_OFS{n}_{axis}", 0.0, "no such compass") for axis in "XYZ"]
    params += [CompatParam(f"INS_ACCOFFS_{axis}", 0.001, heading) for axis in "XYZ"]
    slots = (modes.ROVER_MANUAL, modes.ROVER_HOLD, modes.ROVER_AUTO, modes.ROVER_RTL,
             modes.ROVER_GUIDED, modes.ROVER_MANUAL)
    slot_meaning = "SeaSlug modes are chosen from the ground station: Manual, Hold, Auto, RTL, Guided"
    # ArduRover's names (QGC's Flight Modes page reads MODE1..6 and MODE_CH, then RC6..16_OPTION)
    params += [CompatParam(f"MODE{i}", slot, slot_meaning) for i, slot in enumerate(slots, 1)]
    params += [CompatParam("MODE_CH", 8, slot_meaning)]
    params += [CompatParam(f"RC{channel}_OPTION", 0, no_rc) for channel in range(6, 17)]
    params += [CompatParam("AHRS_ORIENTATION", 0, "the Tokimec IMU is mounted in its standard orientation")]
    # One monitored bank, the one BATTERY_STATUS reports: the actuator bank, measured by the power node
    # (PGN 127508). The 12 V electronics bank is not measured on the bus.
    no_analog = "no analog sensing: the power node measures the actuator bank and reports it on CAN"
    params += [
        CompatParam("BATT_MONITOR", 4, "actuator bank: voltage and current from the power node (PGN 127508)"),
        CompatParam("BATT_CAPACITY", 220_000, "actuator bank: four 220 Ah 6 V batteries in series (thesis §2.3)"),
        CompatParam("BATT_ARM_VOLT", 0, "arming does not check the battery voltage"),
        CompatParam("BATT_VOLT_PIN", -1, no_analog),
        CompatParam("BATT_CURR_PIN", -1, no_analog),
        CompatParam("BATT_VOLT_MULT", 1, no_analog),
        CompatParam("BATT_AMP_PERVLT", 0, no_analog),
        CompatParam("BATT_AMP_OFFSET", 0, no_analog),
        CompatParam("BATT2_MONITOR", 0, "the 12 V electronics bank is not measured on the bus"),
    ]
    return tuple(params)


ROVER = IdentityProfile("rover", MAV_AUTOPILOT_ARDUPILOTMEGA, 1,
                        MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST, _rover_compat_params(), False)
GENERIC = IdentityProfile("generic", MAV_AUTOPILOT_GENERIC, 0,
                          MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE, (), True)

PROFILES = {profile.name: profile for profile in (ROVER, GENERIC)}


def profile(name: str) -> IdentityProfile:
    try:
        return PROFILES[name]
    except KeyError:
        raise ValueError(f"unknown MAVLink identity profile {name!r}; choose one of {sorted(PROFILES)}") from None
