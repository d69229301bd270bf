"""Parameter protocol (mavlink.io parameter.md) over the core's single parameter table.

Every value goes out as MAV_PARAM_TYPE_REAL32 (integers too, as whole floats), so byte-wise and
C-cast decoders (QGC, pymavlink, MAVSDK) all read the same number. Index order: the core's table,
then the profile's read-only compatibility parameters. PARAM_REQUEST_LIST is answered at a paced
rate on `tick`, so a download does not swamp the radio. PARAM_SET always gets the PARAM_VALUE echo
with the value in force (broadcast, as the spec says), and a refusal also gets a STATUSTEXT.
Accepted changes raise `save_requested` for the shell, which saves the table atomically.
"""
from __future__ import annotations

from typing import Any, Hashable

from mavlink_dialect.enums import MAV_PARAM_TYPE_REAL32

from .context import SEVERITY_WARNING, Outgoing, ServiceContext

PARAM_INDEX_BY_NAME = -1

# PARAM_VALUE messages per second while a list is being sent, per telemetry stream set
LIST_RATE_HZ = {"radio": 50.0, "satellite": 1.0, "full": 100.0}


class ParameterService:
    def __init__(self, ctx: ServiceContext, stream_set: str) -> None:
        self.ctx = ctx
        self._table = ctx.core.params
        self._core_names = [spec.name for spec in self._table.specs()]
        core = set(self._core_names)
        self._compat = {p.name: p for p in ctx.profile.compat_params if p.name not in core}
        self.names = self._core_names + list(self._compat)
        self._index = {name: i for i, name in enumerate(self.names)}
        self._period = 1.0 / LIST_RATE_HZ[stream_set]
        self._queue: list[tuple[int, Hashable]] = []   # (index, peer) still to send
        self._next_send = 0.0
        self.save_requested = False

    def value(self, name: str) -> float:
        compat = self._compat.get(name)
        return float(compat.value) if compat else float(self._table.get(name))

    def _param_value(self, index: int) -> Any:
        name = self.names[index]
        return self.ctx.mav.param_value_encode(name.encode(), self.value(name), MAV_PARAM_TYPE_REAL32,
                                               len(self.names), index)

    @staticmethod
    def _name(msg: Any) -> str:
        raw = msg.param_id
        return (raw.decode("ascii", errors="replace") if isinstance(raw, bytes) else str(raw)).rstrip("\x00")

    def take_save_request(self) -> bool:
        requested, self.save_requested = self.save_requested, False
        return requested

    def request_save(self) -> None:
        self.save_requested = True

    # --- handlers ---
    def handle_request_list(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        if not self.ctx.addressed_to_us(msg.target_system, msg.target_component):
            return []
        queued = {index for index, queued_peer in self._queue if queued_peer == peer}
        self._queue += [(i, peer) for i in range(len(self.names)) if i not in queued]
        return []

    def handle_request_read(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        if not self.ctx.addressed_to_us(msg.target_system, msg.target_component):
            return []
        if msg.param_index == PARAM_INDEX_BY_NAME:
            name = self._name(msg)
            index = self._index.get(name)
            if index is None:
                return self.ctx.statustext(f"Unknown parameter {name!r}", SEVERITY_WARNING, peer)
        else:
            index = msg.param_index
            if not 0 <= index < len(self.names):
                return self.ctx.statustext(f"No parameter at index {index} (there are {len(self.names)})",
                                           SEVERITY_WARNING, peer)
        return [Outgoing(self._param_value(index), peer)]

    def handle_set(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        if not self.ctx.addressed_to_us(msg.target_system, msg.target_component):
            return []
        name = self._name(msg)
        index = self._index.get(name)
        if index is None:
            return self.ctx.statustext(f"Unknown parameter {name!r}", SEVERITY_WARNING, peer)
        value = float(msg.param_value)
        compat = self._compat.get(name)
        if compat is not None:
            accepted = value == float(compat.value)
            reason = "" if accepted else f"{name} is fixed at {compat.value:g}: {compat.meaning}"
        else:
            result = self._table.set(name, value, self.ctx.core.snapshot().mode)
            accepted, reason = result.accepted, result.reason
            self.save_requested |= accepted
        out = [Outgoing(self._param_value(index))]   # the echo, broadcast, with the value in force
        if not accepted:
            out += self.ctx.statustext(f"Parameter refused: {reason}", SEVERITY_WARNING, peer)
        return out

    def tick(self, t: float) -> list[Outgoing]:
        if not self._queue or t < self._next_send:
            return []
        index, peer = self._queue.pop(0)
        self._next_send = t + self._period
        return [Outgoing(self._param_value(index), peer)]
