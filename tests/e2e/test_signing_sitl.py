"""MAVLink 2 signing on the real SITL: an unsigned mode change is refused, a signed one obeyed."""
from __future__ import annotations

import time

import mavlink_dialect
from sitl_process import SitlProcess, free_port

mavutil = mavlink_dialect.mavutil()
mavlink = mavlink_dialect.mavlink()
KEY = bytes(range(32))
ROVER_HOLD = 4


def _mode_after(gcs, seconds: float) -> int:
    """The custom_mode of the last boat heartbeat within `seconds`."""
    mode = None
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        msg = gcs.recv_match(type="HEARTBEAT", blocking=True, timeout=0.3)
        if msg is not None and msg.get_srcSystem() == 1:
            mode = msg.custom_mode
    return mode


def _ack(gcs, command: int, seconds: float):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        msg = gcs.recv_match(type="COMMAND_ACK", blocking=True, timeout=0.3)
        if msg is not None and msg.command == command:
            return msg
    return None


def test_unsigned_mode_change_refused_signed_one_obeyed(tmp_path):
    port = free_port()
    config = f'[mavlink]\nendpoints = ["udpout:127.0.0.1:{port}"]\nsigning_key = "{KEY.hex()}"\n'
    with SitlProcess(tmp_path, config=config) as sitl:
        gcs = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", source_system=255, source_component=190,
                                         dialect=mavlink_dialect.DIALECT_NAME)
        try:
            assert gcs.wait_heartbeat(timeout=30) is not None, sitl.log()
            set_hold = (1, 1, mavlink.MAV_CMD_DO_SET_MODE, 0, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                        ROVER_HOLD, 0, 0, 0, 0, 0)
            gcs.mav.command_long_send(*set_hold)
            assert _ack(gcs, mavlink.MAV_CMD_DO_SET_MODE, 2.0) is None    # dropped unanswered
            assert _mode_after(gcs, 2.5) == 0                             # still Manual

            gcs.setup_signing(KEY, sign_outgoing=True)
            gcs.mav.command_long_send(*set_hold)
            ack = _ack(gcs, mavlink.MAV_CMD_DO_SET_MODE, 3.0)
            assert ack is not None and ack.result == mavlink.MAV_RESULT_ACCEPTED
            assert _mode_after(gcs, 2.5) == ROVER_HOLD
        finally:
            gcs.close()
