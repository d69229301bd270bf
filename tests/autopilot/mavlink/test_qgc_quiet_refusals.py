"""What QGC 4.4.5 asks at connect and on its Setup pages that the boat does not have gets an answer,
and no red message: unsupported requests by their COMMAND_ACK alone, MAVLink FTP by a prompt NAK,
and a refusal's STATUSTEXT at most once per kind per minute."""
from __future__ import annotations

import struct

from autopilot.api import CommandResult, Refusal
from autopilot.mavlink import MavlinkServices
from services_fake_core import FakeCore
from services_harness import Harness, mavlink

# REQUEST_MESSAGE ids QGC asks at every connect and the boat does not serve
COMPONENT_INFORMATION, COMPONENT_METADATA, CAMERA_INFORMATION, GIMBAL_MANAGER_INFORMATION = 395, 397, 259, 280
FTP_OPEN_FILE_RO, FTP_NAK, FTP_ERR_FILE_NOT_FOUND = 4, 129, 10


def make():
    core = FakeCore()
    return core, Harness(MavlinkServices(core, profile="rover"))


def long(h, command, *params):
    params = list(params) + [0.0] * (7 - len(params))
    h.gcs.take()
    h.send(h.gcs.mav.command_long_encode(1, 1, command, 0, *params))
    return [a for a in h.gcs.received("COMMAND_ACK") if a.command == command][0]


def test_connect_requests_the_boat_lacks_are_refused_without_a_message():
    core, h = make()
    texts = []
    for msg_id in (COMPONENT_METADATA, COMPONENT_INFORMATION, CAMERA_INFORMATION, GIMBAL_MANAGER_INFORMATION):
        assert long(h, mavlink.MAV_CMD_REQUEST_MESSAGE, msg_id).result == mavlink.MAV_RESULT_UNSUPPORTED
        texts += h.gcs.texts()
    assert long(h, mavlink.MAV_CMD_REQUEST_CAMERA_INFORMATION, 1).result == mavlink.MAV_RESULT_UNSUPPORTED
    texts += h.gcs.texts()
    for stream in (mavlink.MAV_DATA_STREAM_RAW_SENSORS, mavlink.MAV_DATA_STREAM_EXTENDED_STATUS,   # APMFirmwarePlugin::
                   mavlink.MAV_DATA_STREAM_RC_CHANNELS, mavlink.MAV_DATA_STREAM_POSITION,      # initializeStreamRates
                   mavlink.MAV_DATA_STREAM_EXTRA1, mavlink.MAV_DATA_STREAM_EXTRA2, mavlink.MAV_DATA_STREAM_EXTRA3):
        h.send(h.gcs.mav.request_data_stream_encode(1, 1, stream, 2, 1))
    texts += h.gcs.texts()
    assert texts == []


def test_sensors_page_calibration_with_all_zeros_is_accepted_quietly():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_PREFLIGHT_CALIBRATION).result == mavlink.MAV_RESULT_ACCEPTED
    assert h.gcs.texts() == [] and core.called("start_rudder_calibration") == []


def test_mavlink_ftp_open_is_refused_at_once_with_file_not_found():
    core, h = make()
    seq = 41
    request = struct.pack("<HBBBBBBI", seq, 0, FTP_OPEN_FILE_RO, 15, 0, 0, 0, 0) + b"@PARAM/param.pck"
    h.send(h.gcs.mav.file_transfer_protocol_encode(0, 1, 1, list(request.ljust(251, b"\0"))))
    (answer,) = h.gcs.received("FILE_TRANSFER_PROTOCOL")
    assert (answer.target_system, answer.target_component) == (255, 190)
    payload = bytes(answer.payload)
    reply_seq, session, opcode, size, req_opcode = struct.unpack_from("<HBBBB", payload)
    assert (reply_seq, opcode, size, req_opcode, payload[12]) == (seq + 1, FTP_NAK, 1, FTP_OPEN_FILE_RO,
                                                                  FTP_ERR_FILE_NOT_FOUND)


def test_a_repeated_refusal_is_acked_every_time_but_texted_once_a_minute():
    core, h = make()
    core.refusals["set_actuators_enabled"] = CommandResult.refused(Refusal.TEMPORARILY_REJECTED, "no GPS fix yet")
    texts = []
    for second in range(130):
        ack = long(h, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
        assert ack.result == mavlink.MAV_RESULT_TEMPORARILY_REJECTED
        texts += [(round(h.t), text) for text in h.gcs.texts()]
        h.run(1.0)
    assert texts == [(0, "Command refused: no GPS fix yet"), (60, "Command refused: no GPS fix yet"),
                     (120, "Command refused: no GPS fix yet")]
