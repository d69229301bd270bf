"""Bytes from peers -> MAVLink messages, one pymavlink parser per peer; counts what it refuses.

Plain and synchronous: `MavlinkLink` feeds it whatever its endpoints read.
"""
from __future__ import annotations

import collections
import logging
import struct
from dataclasses import dataclass

import mavlink_dialect

from .routing import Peer

log = logging.getLogger(__name__)
mav = mavlink_dialect.mavlink()

SIGNATURE_REFUSED = "Invalid signature"  # pymavlink's reason for a refused signature or replay


@dataclass
class LinkStats:
    messages_in: int = 0
    bad_data: int = 0            # bad prefix, bad CRC, malformed header or payload, frame cut short
    signature_refused: int = 0   # unsigned, wrongly signed or replayed while signing is on
    unknown_messages: int = 0    # valid frames of message ids outside the dialect (still delivered)
    dropped_in: int = 0          # delivered messages dropped because the consumer fell behind
    sequence_gaps: int = 0       # messages lost on the way, from gaps in each sender's sequence numbers
    messages_out: int = 0


class PeerDecoder:
    """A parser per peer, so garbage or a cut-off frame from one peer cannot corrupt another's stream.

    `signing`: a pymavlink MAVLinkSigning shared by every parser (one replay window for the link),
    or None to accept signed and unsigned alike.
    """

    MAX_PEERS = 256  # parsers kept for the most recently heard peers; older ones are forgotten

    def __init__(self, signing=None) -> None:
        self.signing = signing
        self._parsers: collections.OrderedDict[Peer, object] = collections.OrderedDict()
        self._last_seq: dict[tuple[Peer, int, int], int] = {}

    def _new_parser(self):
        parser = mav.MAVLink(None)
        parser.robust_parsing = True  # bad bytes come back as BAD_DATA instead of exceptions
        if self.signing is not None:
            parser.signing = self.signing
        return parser

    def decode(self, peer: Peer, data: bytes, stats: LinkStats, *, datagram: bool) -> list:
        """Messages completed by `data`. With `datagram`, `data` is a whole UDP datagram: a frame
        left unfinished at its end is counted bad and forgotten instead of waiting for more bytes."""
        parser = self._parser_for(peer)
        try:
            decoded = parser.parse_buffer(data) or []
        except (mav.MAVError, struct.error, ValueError, IndexError) as exc:
            # robust_parsing covers framing; a payload pymavlink cannot unpack still lands here
            log.info("%s: unparseable bytes from %s: %s", peer.endpoint, peer.address, exc)
            stats.bad_data += 1
            self._parsers[peer] = self._new_parser()
            return []
        messages = []
        for message in decoded:
            if message.get_type() != "BAD_DATA":
                messages.append(message)
                self._count_gap(peer, message, stats)
            elif message.reason == SIGNATURE_REFUSED:
                stats.signature_refused += 1
            else:
                stats.bad_data += 1
        if datagram and parser.buf_len() > 0:
            stats.bad_data += 1
            self._parsers[peer] = self._new_parser()
        return messages

    def _parser_for(self, peer: Peer):
        parser = self._parsers.get(peer)
        if parser is None:
            parser = self._parsers[peer] = self._new_parser()
            if len(self._parsers) > self.MAX_PEERS:
                forgotten, _ = self._parsers.popitem(last=False)
                self._last_seq = {key: seq for key, seq in self._last_seq.items() if key[0] != forgotten}
        else:
            self._parsers.move_to_end(peer)
        return parser

    def _count_gap(self, peer: Peer, message, stats: LinkStats) -> None:
        if message.get_type().startswith("UNKNOWN_"):
            return  # pymavlink does not decode their header
        key = (peer, message.get_srcSystem(), message.get_srcComponent())
        seq = message.get_seq()
        last = self._last_seq.get(key)
        if last is not None:
            stats.sequence_gaps += (seq - last - 1) % 256  # a restarted sender looks like one gap
        self._last_seq[key] = seq
