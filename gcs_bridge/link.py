"""`MavlinkLink`: MAVLink messages in and out over any set of endpoints.

    link = MavlinkLink(["udpout:127.0.0.1:14550", "serial:/dev/ttyUSB0:57600"], system_id=1, component_id=1)
    async with link:
        received = await link.recv()              # Received(message, peer); or link.drain() per tick
        link.send(ack)                            # routed by target_system/component, else to everyone
        link.send(status, peer=received.peer)     # to one peer

Every endpoint peer gets its own pymavlink parser, so garbage on one link cannot corrupt another;
bad bytes, bad CRCs and refused signatures are counted in `link.stats[url]`, never raised.
"""
from __future__ import annotations

import asyncio
import time
from dataclasses import dataclass
from typing import Callable, Iterable

import mavlink_dialect

from .decoding import LinkStats, PeerDecoder
from .endpoints import Endpoint, endpoint_from_url
from .routing import GcsRegistry, Peer, RoutingTable

mav = mavlink_dialect.mavlink()

SIGNING_EPOCH_UNIX_S = 1420070400  # MAVLink 2 signing timestamps count 10 us from 2015-01-01 UTC


@dataclass(frozen=True)
class Received:
    message: object   # a pymavlink MAVLink_message of the SeaSlug dialect
    peer: Peer


def signing_key_from_hex(text: str) -> bytes | None:
    """Config `signing_key` (hex of 32 bytes, empty = off) -> key bytes or None. ValueError if malformed."""
    text = text.strip()
    if not text:
        return None
    try:
        key = bytes.fromhex(text)
    except ValueError:
        raise ValueError("signing_key must be hexadecimal") from None
    if len(key) != 32:
        raise ValueError(f"signing_key must be 32 bytes (64 hex digits), got {len(key)} bytes")
    return key


class _LastFrame:
    """The file pymavlink's MAVLink.send() writes to: it keeps the frame for the endpoints."""

    frame = b""

    def write(self, buf) -> None:
        self.frame = bytes(buf)


def _allow_unsigned_radio_status(_parser, message_id: int) -> bool:
    # Radios inject RADIO_STATUS themselves and cannot sign it (MAVLink signing guide).
    return message_id == mav.MAVLINK_MSG_ID_RADIO_STATUS


class MavlinkLink:
    def __init__(self, endpoints: Iterable[Endpoint | str], *, system_id: int = 1, component_id: int = 1,
                 signing_key: bytes | None = None, signing_link_id: int = 0,
                 clock: Callable[[], float] = time.monotonic, wall_clock: Callable[[], float] = time.time,
                 gcs_timeout_s: float = 5.0, receive_queue: int = 1000) -> None:
        self.endpoints = [e if isinstance(e, Endpoint) else endpoint_from_url(e) for e in endpoints]
        if len({e.url for e in self.endpoints}) != len(self.endpoints):
            raise ValueError("the same endpoint URL is given twice")
        self.clock = clock
        self.stats = {e.url: LinkStats() for e in self.endpoints}
        self.routing = RoutingTable()
        self.gcs = GcsRegistry(gcs_timeout_s)
        self.radio_status: dict[str, object] = {}  # latest RADIO_STATUS per endpoint URL
        self._by_url = {e.url: e for e in self.endpoints}
        self._queue: asyncio.Queue[Received] = asyncio.Queue(maxsize=receive_queue)
        self._packed = _LastFrame()
        # MAVLink.send() (not pack()) advances the sequence number GCSs measure link loss with
        self._sender = mav.MAVLink(self._packed, srcSystem=system_id, srcComponent=component_id)
        signing = None
        if signing_key is not None:
            if len(signing_key) != 32:
                raise ValueError("a MAVLink 2 signing key is 32 bytes")
            signing = self._sender.signing
            signing.secret_key = bytes(signing_key)
            signing.link_id = signing_link_id
            signing.sign_outgoing = True
            signing.allow_unsigned_callback = _allow_unsigned_radio_status
            signing.timestamp = int((wall_clock() - SIGNING_EPOCH_UNIX_S) * 1e5)
        # one signing state for sending and for every peer's parser: a replay via another peer is caught too
        self._decoder = PeerDecoder(signing)

    @classmethod
    def from_config(cls, config, **overrides) -> "MavlinkLink":
        """The link `[vehicle]` and `[mavlink]` of a seaslug Config describe (endpoints, ids, signing key)."""
        vehicle, mavlink = config.section("vehicle"), config.section("mavlink")
        options = dict(system_id=vehicle["system_id"], component_id=vehicle["component_id"],
                       signing_key=signing_key_from_hex(mavlink["signing_key"]))
        options.update(overrides)
        return cls(mavlink["endpoints"], **options)

    async def open(self) -> None:
        """Open every endpoint; if one fails (port taken, no such device), close the others and raise."""
        try:
            for endpoint in self.endpoints:
                await endpoint.open(self._deliverer(endpoint))
        except BaseException:
            await self.close()
            raise

    async def close(self) -> None:
        for endpoint in self.endpoints:
            await endpoint.close()

    async def __aenter__(self) -> "MavlinkLink":
        await self.open()
        return self

    async def __aexit__(self, *exc) -> None:
        await self.close()

    async def recv(self) -> Received:
        return await self._queue.get()

    def drain(self) -> list[Received]:
        """Everything received so far, without waiting (for a loop that consumes once per tick)."""
        pending = []
        while not self._queue.empty():
            pending.append(self._queue.get_nowait())
        return pending

    def __aiter__(self):
        return self

    async def __anext__(self) -> Received:
        return await self.recv()

    def send(self, message, peer: Peer | None = None) -> bytes:
        """Pack `message` as this system and send it; returns the wire bytes.

        Without `peer`, a message with a known target_system goes only to where that system was
        last heard (the ground station that commanded gets the ACK); anything else goes everywhere.
        """
        self._sender.send(message)
        wire = self._packed.frame
        if peer is None:
            peer = self.routing.peer_for(getattr(message, "target_system", 0),
                                         getattr(message, "target_component", 0))
        self._dispatch(wire, peer)
        return wire

    def forward(self, received: Received) -> None:
        """Pass a received message on unchanged (same sysid, seq, signature): to its target if known,
        else to every peer except the one it came from."""
        message = received.message
        target = self.routing.peer_for(getattr(message, "target_system", 0),
                                       getattr(message, "target_component", 0))
        if target == received.peer:
            return
        self._dispatch(bytes(message.get_msgbuf()), target, exclude=received.peer)

    def _dispatch(self, wire: bytes, peer: Peer | None, exclude: Peer | None = None) -> None:
        if peer is not None:
            self._by_url[peer.endpoint].send(wire, peer.address)
            self.stats[peer.endpoint].messages_out += 1
            return
        for endpoint in self.endpoints:
            if exclude is not None and exclude.endpoint == endpoint.url:
                others = [a for a in endpoint.peers() if a != exclude.address]
                for address in others:
                    endpoint.send(wire, address)
                if others:
                    self.stats[endpoint.url].messages_out += 1
                continue
            endpoint.send(wire)
            self.stats[endpoint.url].messages_out += 1

    def _deliverer(self, endpoint: Endpoint):
        stats = self.stats[endpoint.url]

        def deliver(data: bytes, address) -> None:
            peer = Peer(endpoint.url, address)
            for message in self._decoder.decode(peer, data, stats, datagram=endpoint.datagrams):
                self._accept(stats, message, peer)
        return deliver

    def _accept(self, stats: LinkStats, message, peer: Peer) -> None:
        stats.messages_in += 1
        if message.get_type().startswith("UNKNOWN_"):
            stats.unknown_messages += 1  # pymavlink leaves its header unparsed: nothing to learn
        else:
            if message.get_msgId() == mav.MAVLINK_MSG_ID_RADIO_STATUS:
                self.radio_status[peer.endpoint] = message
            self.routing.learn(message.get_srcSystem(), message.get_srcComponent(), peer)
            self.gcs.observe(message, peer, self.clock())
        if self._queue.full():
            self._queue.get_nowait()  # drop the oldest: the consumer wants the freshest state
            stats.dropped_in += 1
        self._queue.put_nowait(Received(message, peer))
