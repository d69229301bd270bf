"""STATUSTEXT chunks joined into the texts the boat sent."""
from __future__ import annotations

from mavlink_dialect.statustext import STATUSTEXT_CHUNK, StatusTextAssembler


def _chunks(text: str) -> list[str]:
    return [text[i:i + STATUSTEXT_CHUNK] for i in range(0, len(text), STATUSTEXT_CHUNK)]


def test_unchunked_texts_pass_through():
    assembler = StatusTextAssembler()
    assert assembler.add("Home set") == ["Home set"]
    assert assembler.flush() == []


def test_chunks_join_when_the_short_last_one_arrives():
    assembler = StatusTextAssembler()
    text = "x" * 50 + "y" * 50 + "end"
    first, second, last = _chunks(text)
    assert assembler.add(first, 3) == []
    assert assembler.add(second, 3) == []
    assert assembler.add(last, 3) == [text]


def test_a_text_of_whole_chunks_ends_when_another_text_comes_or_on_flush():
    assembler = StatusTextAssembler()
    whole = "a" * 100
    for chunk in _chunks(whole):
        assert assembler.add(chunk, 4) == []
    assert assembler.add("next") == [whole, "next"]
    for chunk in _chunks(whole):
        assembler.add(chunk, 5)
    assert assembler.flush() == [whole]
