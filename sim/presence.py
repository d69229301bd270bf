"""Which real node a frame on the bus comes from: like the thesis' HIL node, the plant stops emulating a
node while its real counterpart is heard, and takes it up again after `PRESENCE_TIMEOUT_S` of silence."""
from __future__ import annotations

from nmea2000 import NMEA2000Decoder

import can

from canbus.nodes import NodeId

PRESENCE_TIMEOUT_S = 1.0     # the HIL node's 100-tick presence window

# id -> (node, data length): a frame of the wrong length is garbage, not a sign of life.
_CUSTOM_OWNERS = {0x080: ("rudder", 7), 0x102: ("imu", 6), 0x106: ("imu", 6), 0x107: ("imu", 6),
                  0x108: ("imu", 8), 0x109: ("imu", 8), 0x10A: ("imu", 8), 0x402: ("acs300", 8)}
_STATUS_OWNERS = {int(NodeId.RUDDER): "rudder", int(NodeId.RC): "rc", int(NodeId.POWER): "power",
                  int(NodeId.IMU): "imu"}
_PGN_OWNERS = {126992: "gps200", 129025: "gps200", 129026: "gps200", 129029: "gps200", 129539: "gps200",
               128259: "dst800", 128267: "dst800", 130310: "dst800", 130306: "wso100", 130311: "wso100",
               127508: "power", 127173: "power"}
_FAST_PACKET_PGNS = frozenset({129029, 127173})
NODE_STATUS_ID = 0x090
RUDDER_PGN = 127245


def owner_of(msg: can.Message) -> str | None:
    """The emulated node whose frame this is, or None (commands, unknown ids, error frames)."""
    if msg.is_error_frame or msg.is_remote_frame:
        return None
    if not msg.is_extended_id:
        if msg.arbitration_id == NODE_STATUS_ID:
            return _STATUS_OWNERS.get(msg.data[0]) if msg.dlc == 8 else None
        owner = _CUSTOM_OWNERS.get(msg.arbitration_id)
        return owner[0] if owner and msg.dlc == owner[1] else None
    pgn, source, _destination, _priority = NMEA2000Decoder.extract_header(msg.arbitration_id)
    if pgn == RUDDER_PGN:
        # Only the rudder node reports a position; orders come from the primary and the RC node.
        return "rudder" if source == int(NodeId.RUDDER) else None
    if pgn not in _FAST_PACKET_PGNS and msg.dlc != 8:
        return None
    return _PGN_OWNERS.get(pgn)


class Presence:
    def __init__(self) -> None:
        self._last_heard: dict[str, float] = {}

    def heard(self, key: str, t: float) -> None:
        self._last_heard[key] = t

    def present(self, key: str, t: float) -> bool:
        last = self._last_heard.get(key)
        return last is not None and t - last < PRESENCE_TIMEOUT_S

    def present_keys(self, t: float) -> frozenset[str]:
        """The nodes heard within the timeout; forgets the others (usually there are none)."""
        if not self._last_heard:
            return frozenset()
        for key in [k for k, last in self._last_heard.items() if t - last >= PRESENCE_TIMEOUT_S]:
            del self._last_heard[key]
        return frozenset(self._last_heard)
