"""The `seaslug vehicle status` line from hand-written message fields (no boat, no sockets)."""
from canbus.nodes import PrimaryError
from survey.status import MAV_SYS_STATUS_PREARM_CHECK, VehicleStatus

ROVER, GENERIC = 3, 0


def messages(**changes):
    fields = {
        "HEARTBEAT": {"custom_mode": 10, "base_mode": 1 | 4 | 8 | 128, "system_status": 4, "autopilot": ROVER},
        "SYS_STATUS": {"onboard_control_sensors_present": MAV_SYS_STATUS_PREARM_CHECK,
                       "onboard_control_sensors_health": MAV_SYS_STATUS_PREARM_CHECK,
                       "voltage_battery": 12700, "battery_remaining": -1},
        "GPS_RAW_INT": {"fix_type": 3, "satellites_visible": 9},
        "MISSION_CURRENT": {"seq": 2, "total": 3, "mission_state": 3},
        "NODE_STATUS": {"primary_errors": 0},
    }
    for name, update in changes.items():
        fields[name] = {**fields[name], **update}
    return fields


def test_a_boat_in_auto_half_way_through_its_mission():
    banks = {0: {"voltages": [25430] + [65535] * 9, "battery_remaining": 88}}
    assert VehicleStatus.from_messages(messages(), banks).line() == (
        "Auto, armed, 3D fix (9 satellites), battery bank 0 25.4 V 88 %, mission item 2 of 3 active, "
        "faults: none, ready for Auto")


def test_a_boat_waiting_for_gps_and_one_in_fault():
    waiting = messages(HEARTBEAT={"custom_mode": 0, "base_mode": 1 | 64, "system_status": 3},
                       SYS_STATUS={"onboard_control_sensors_health": 0}, GPS_RAW_INT={"fix_type": 0, "satellites_visible": 0},
                       MISSION_CURRENT={"seq": 0, "total": 65535, "mission_state": 1})
    assert VehicleStatus.from_messages(waiting).line() == (
        "Manual, disarmed, no GPS (0 satellites), battery 12.7 V, mission none, faults: none, not ready for Auto")
    fault = messages(HEARTBEAT={"custom_mode": 4, "base_mode": 1, "system_status": 5},
                     NODE_STATUS={"primary_errors": int(PrimaryError.GCS_DISCONNECTED | PrimaryError.IMU_DISCONNECTED)},
                     MISSION_CURRENT={"mission_state": 4})
    line = VehicleStatus.from_messages(fault).line()
    assert line.startswith("Fault, disarmed,") and "mission item 2 of 3 paused" in line
    assert "faults: gcs disconnected, imu disconnected" in line


def test_generic_numbering_counts_from_the_first_item():
    generic = messages(HEARTBEAT={"autopilot": GENERIC}, MISSION_CURRENT={"seq": 2, "total": 3, "mission_state": 5})
    assert "mission item 3 of 3 complete" in VehicleStatus.from_messages(generic).line()
