"""Who is where on the links, and which ground stations are alive: plain objects stepped with time `t`."""
from __future__ import annotations

from dataclasses import dataclass

MAV_TYPE_GCS = 6
MSG_ID_HEARTBEAT = 0


@dataclass(frozen=True)
class Peer:
    """One remote party: the endpoint (by URL) and its address on it (UDP (host, port) or device)."""

    endpoint: str
    address: object


class RoutingTable:
    """Learns on which peer each (system, component) was last heard, like MAVLink routers do."""

    def __init__(self) -> None:
        self._by_component: dict[tuple[int, int], Peer] = {}
        self._by_system: dict[int, Peer] = {}

    def learn(self, system_id: int, component_id: int, peer: Peer) -> None:
        self._by_component[(system_id, component_id)] = peer
        self._by_system[system_id] = peer

    def peer_for(self, target_system: int, target_component: int = 0) -> Peer | None:
        """The peer a message addressed to (system, component) must go to; None: broadcast it.

        target_system 0 means everyone; target_component 0 means any component of the system.
        """
        if target_system == 0:
            return None
        if target_component != 0 and (target_system, target_component) in self._by_component:
            return self._by_component[(target_system, target_component)]
        return self._by_system.get(target_system)


@dataclass
class GroundStation:
    system_id: int
    component_id: int
    peer: Peer
    first_heard: float
    last_heartbeat: float


class GcsRegistry:
    """Ground-station liveness from their HEARTBEATs (type MAV_TYPE_GCS).

    The first ground station heard is latched (as the thesis firmware did). It stays latched while
    alive; once silent for `timeout_s`, the most recently heard live ground station takes over.
    With none alive the old one stays latched, so `silence_s` keeps growing for the fault logic.
    """

    def __init__(self, timeout_s: float) -> None:
        self.timeout_s = timeout_s
        self._stations: dict[tuple[int, int], GroundStation] = {}
        self._latched: tuple[int, int] | None = None

    def observe(self, message, peer: Peer, t: float) -> None:
        if message.get_msgId() != MSG_ID_HEARTBEAT or getattr(message, "type", None) != MAV_TYPE_GCS:
            return
        key = (message.get_srcSystem(), message.get_srcComponent())
        station = self._stations.get(key)
        if station is None:
            self._stations[key] = GroundStation(key[0], key[1], peer, t, t)
        else:
            station.peer, station.last_heartbeat = peer, t
        if self._latched is None:
            self._latched = key

    def is_alive(self, station: GroundStation, t: float) -> bool:
        return t - station.last_heartbeat <= self.timeout_s

    def alive(self, t: float) -> list[GroundStation]:
        return [s for s in self._stations.values() if self.is_alive(s, t)]

    def latched(self, t: float) -> GroundStation | None:
        if self._latched is None:
            return None
        current = self._stations[self._latched]
        if not self.is_alive(current, t):
            live = self.alive(t)
            if live:
                current = max(live, key=lambda s: s.last_heartbeat)
                self._latched = (current.system_id, current.component_id)
        return current

    def silence_s(self, t: float) -> float | None:
        """Seconds since the latched ground station's last HEARTBEAT; None if none was ever heard."""
        station = self.latched(t)
        return None if station is None else t - station.last_heartbeat
