"""Joining STATUSTEXT chunks: MAVLink 2 sends a text longer than 50 bytes as chunks sharing an id.

A chunk shorter than 50 bytes ends its text. A text of a whole number of chunks has no short last
chunk, so `flush` hands out what is still open when the caller knows nothing more will come.
"""
from __future__ import annotations

STATUSTEXT_CHUNK = 50   # bytes in STATUSTEXT.text


class StatusTextAssembler:
    """Feed it each STATUSTEXT's text and id; it returns whole texts as they complete."""

    def __init__(self) -> None:
        self._open: dict[int, list[str]] = {}

    def add(self, text: str, text_id: int = 0) -> list[str]:
        """The texts this STATUSTEXT completes: itself when unchunked, its whole text when it is the
        last chunk, and any other chunked text left open (a new text means that one ended)."""
        if not text_id:
            return self.flush() + [text]
        done = [text for _, text in self._flush_except(text_id)]
        parts = self._open.setdefault(text_id, [])
        parts.append(text)
        if len(text.encode("utf-8")) < STATUSTEXT_CHUNK:
            done.append("".join(self._open.pop(text_id)))
        return done

    def flush(self) -> list[str]:
        """Every text still open, joined, oldest first."""
        return [text for _, text in self._flush_except(None)]

    def _flush_except(self, keep: int | None) -> list[tuple[int, str]]:
        closed = [(text_id, "".join(parts)) for text_id, parts in self._open.items() if text_id != keep]
        for text_id, _ in closed:
            del self._open[text_id]
        return closed
