"""The generated SeaSlug dialect: every message survives pack/parse, ids and names are free in all.xml."""
import math
import socket
from pathlib import Path

import pytest

import mavlink_dialect
from mavlink_dialect.generation import DialectGenerationError, generate_python

mav = mavlink_dialect.mavlink()

SEASLUG_MESSAGES = {
    "RUDDER_RAW", "WSO100", "DST800", "REVO_GS", "GPS200", "DSP3000", "TOKIMEC", "SEASLUG_RADIO",
    "BASIC_STATE", "MAIN_POWER", "NODE_STATUS", "WAYPOINT_STATUS", "BASIC_STATE2", "CONTROLLER_DATA",
    "TOKIMEC_WITH_TIME", "PARAM_VALUE_WITH_TIME",
}
# Thesis-era layouts kept byte for byte: CRC extras from Autoboat's generated seaslug.h (firmware facts §9).
THESIS_CRC_EXTRA = {
    "RUDDER_RAW": 201, "WSO100": 236, "DST800": 43, "REVO_GS": 44, "GPS200": 61, "DSP3000": 39, "TOKIMEC": 111,
    "BASIC_STATE": 136, "MAIN_POWER": 138, "NODE_STATUS": 78, "WAYPOINT_STATUS": 220, "BASIC_STATE2": 168,
    "TOKIMEC_WITH_TIME": 82, "PARAM_VALUE_WITH_TIME": 189,
}


def seaslug_classes():
    return {cls.msgname: cls for msgid, cls in mav.mavlink_map.items() if cls.msgname in SEASLUG_MESSAGES}


def sample_value(field_type: str, index: int, array_length: int):
    """A distinct value per field that survives the wire exactly (floats are binary fractions)."""
    if field_type == "char":
        return f"P{index}_NAME".encode()[:array_length]  # pymavlink takes bytes, decodes to str
    if field_type == "float":
        return -12.375 + index * 0.5
    if field_type.startswith("int"):
        return -(index + 3)
    return index + 7


def test_all_thesis_messages_are_defined_on_free_ids():
    classes = seaslug_classes()
    assert set(classes) == SEASLUG_MESSAGES
    assert all(cls.id >= 42000 for cls in classes.values())
    assert mav.MAVLINK_MSG_ID_CONTROLLER_DATA == 42180


@pytest.mark.parametrize("name", sorted(THESIS_CRC_EXTRA))
def test_thesis_messages_keep_their_layout(name):
    assert seaslug_classes()[name].crc_extra == THESIS_CRC_EXTRA[name]


@pytest.mark.parametrize("name", sorted(SEASLUG_MESSAGES))
def test_round_trip_pack_and_parse(name):
    cls = seaslug_classes()[name]
    values = {
        field: sample_value(cls.fieldtypes[i], i, cls.array_lengths[i])
        for i, field in enumerate(cls.fieldnames)
    }
    sender = mav.MAVLink(None, srcSystem=1, srcComponent=1)
    wire = cls(**values).pack(sender)
    assert wire[0] == 0xFD  # MAVLink 2
    decoded = mav.MAVLink(None).parse_buffer(wire)
    assert len(decoded) == 1
    message = decoded[0]
    assert message.get_type() == name
    assert message.get_msgId() == cls.id
    for field, value in values.items():
        expected = value.decode() if isinstance(value, bytes) else value
        assert getattr(message, field) == expected, field


def test_controller_data_carries_every_control_tick_quantity():
    fields = set(seaslug_classes()["CONTROLLER_DATA"].fieldnames)
    assert {
        "time_boot_ms", "yaw", "z_angle_vel", "water_speed", "lat", "lon", "sog", "cog",  # sensor inputs
        "north", "east", "north_speed", "east_speed",  # local position / velocity
        "aim_point_n", "aim_point_e", "a_cmd", "yaw_rate", "crosstrack",  # guidance
        "commanded_rudder_angle", "rudder_angle", "commanded_throttle", "throttle",  # actuators
        "mode", "fault_flags",
    } <= fields


def test_nan_floats_survive_the_wire():
    message = mav.MAVLink_waypoint_status_message(math.nan, math.nan, 1.0, 2.0, math.nan, math.nan, 3.0, 4.0)
    decoded = mav.MAVLink(None).parse_buffer(message.pack(mav.MAVLink(None)))[0]
    assert math.isnan(decoded.last_wp_lat) and decoded.next_wp_east == 4.0


def test_no_id_or_name_collision_with_pymavlink_all_xml(tmp_path):
    # mavgen refuses duplicate message ids and names, so a dialect that includes all.xml *and* ours
    # only generates when nothing collides.
    probe = tmp_path / "collision_probe.xml"
    probe.write_text("<mavlink><include>all.xml</include><include>seaslug.xml</include>"
                     "<messages/></mavlink>")
    generate_python([probe, mavlink_dialect.xml_path()], tmp_path / "out" / "collision_probe.py", validate=False)
    text = (tmp_path / "out" / "collision_probe.py").read_text()
    assert "MAVLINK_MSG_ID_CONTROLLER_DATA = 42180" in text
    assert "MAVLINK_MSG_ID_CAMERA_FEEDBACK = 180" in text  # ardupilotmega really was included


def test_collision_check_bites_on_a_taken_id(tmp_path):
    clash = tmp_path / "clash.xml"
    clash.write_text('<mavlink><include>all.xml</include><messages><message id="180" name="THESIS_ID">'
                     '<description>x</description><field type="uint8_t" name="a">a</field>'
                     '</message></messages></mavlink>')
    with pytest.raises(DialectGenerationError, match="Duplicate message id 180"):
        generate_python([clash], tmp_path / "clash.py", validate=False)


def test_generated_module_is_cached_by_xml_digest():
    module_dir = mavlink_dialect.generated_module_dir()
    from mavlink_dialect.generation import is_current, xml_digest

    assert is_current(module_dir, mavlink_dialect.DIALECT_NAME, xml_digest(mavlink_dialect.xml_path()))
    assert Path(mav.__file__).parent == module_dir


def test_mavutil_connection_speaks_the_dialect_over_loopback():
    mavutil = mavlink_dialect.mavutil()
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    receiver = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", dialect=mavlink_dialect.DIALECT_NAME)
    sender = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", dialect=mavlink_dialect.DIALECT_NAME,
                                        source_system=1, source_component=1)
    try:
        sender.mav.dst800_send(1.25, 14.5, 3.0)
        message = receiver.recv_match(type="DST800", blocking=True, timeout=5)
        assert message is not None
        assert (message.speed, message.temperature, message.depth) == (1.25, 14.5, 3.0)
        assert message.get_header().mlen and receiver.mavlink20()
    finally:
        sender.close()
        receiver.close()
