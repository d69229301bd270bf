"""MAVLink FTP (mavlink.io file_transfer_protocol.md): a prompt refusal, because the boat serves no files.

QGC's ArduPilot plugin first asks for `@PARAM/param.pck` over FTP and, with no answer, waits out its
retries (about 12 s) before the normal parameter download. A NAK "file not found" to the open makes it
start PARAM_REQUEST_LIST at once. Every request gets its answer: session commands an ACK (no session
is ever open), file and directory commands "file not found", anything else "unknown command".
"""
from __future__ import annotations

import struct
from typing import Any, Hashable

from .context import Outgoing, ServiceContext

HEADER = struct.Struct("<HBBBBBBI")   # seq, session, opcode, size, req_opcode, burst_complete, padding, offset
PAYLOAD_LENGTH = 251

CMD_NONE, CMD_TERMINATE_SESSION, CMD_RESET_SESSIONS = 0, 1, 2
FILE_COMMANDS = frozenset({
    3,    # ListDirectory
    4,    # OpenFileRO
    5,    # ReadFile
    6,    # CreateFile
    7,    # WriteFile
    8,    # RemoveFile
    9,    # CreateDirectory
    10,   # RemoveDirectory
    11,   # OpenFileWO
    12,   # TruncateFile
    13,   # Rename
    14,   # CalcFileCRC32
    15,   # BurstReadFile
})
RSP_ACK, RSP_NAK = 128, 129
ERR_UNKNOWN_COMMAND, ERR_FILE_NOT_FOUND = 7, 10


class FtpService:
    def __init__(self, ctx: ServiceContext) -> None:
        self.ctx = ctx

    def handle(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        if not self.ctx.addressed_to_us(msg.target_system, msg.target_component):
            return []
        payload = bytes(msg.payload)
        if len(payload) < HEADER.size:
            return []   # no header, so no sequence number to answer
        seq, session, opcode, *_ = HEADER.unpack_from(payload)
        if opcode in (RSP_ACK, RSP_NAK):
            return []   # another component's answer
        if opcode in (CMD_NONE, CMD_TERMINATE_SESSION, CMD_RESET_SESSIONS):
            reply, data = RSP_ACK, b""
        else:
            reply = RSP_NAK
            data = bytes([ERR_FILE_NOT_FOUND if opcode in FILE_COMMANDS else ERR_UNKNOWN_COMMAND])
        header = HEADER.pack((seq + 1) & 0xFFFF, session, reply, len(data), opcode, 0, 0, 0)
        body = (header + data).ljust(PAYLOAD_LENGTH, b"\0")
        answer = self.ctx.mav.file_transfer_protocol_encode(0, msg.get_srcSystem(), msg.get_srcComponent(),
                                                            list(body))
        return [Outgoing(answer, peer)]
