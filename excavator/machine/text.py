"""Untrusted text in and out of messages: files read within a size cap, values shortened.

Files that users pass (parameter and trajectory files) are data from anyone (SECURITY.md):
they are read up to a cap, so that ``/dev/zero`` or a huge file is refused before it fills
memory, decoded as UTF-8 with or without a byte-order mark, and an undecodable byte is named
by its offset. Values quoted in messages are shortened, so that a message stays one line.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

__all__ = ["nearest", "read_text", "short"]

SHORT = 40
"""Most characters of a user's value quoted in a message."""


def read_text(path: Path, limit: int, what: str, error: type[Exception]) -> str:
    """The text of the file at ``path``, at most ``limit`` bytes, as UTF-8 (a byte-order
    mark, as spreadsheet programs write, is dropped). Raises ``error`` with one line that
    names the file: unreadable, too large, or not UTF-8 (with the byte's offset)."""
    try:
        with path.open("rb") as stream:
            data = stream.read(limit + 1)
    except OSError as failure:
        raise error(f"{path}: cannot read {what}: {failure.strerror}") from None
    if len(data) > limit:
        raise error(f"{path}: {what} larger than {limit:,} bytes")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as failure:
        raise error(
            f"{path}: not UTF-8 text: byte 0x{data[failure.start]:02x} at offset "
            f"{failure.start} cannot be decoded"
        ) from None


def short(value: Any, quote: bool = True) -> str:
    """``value`` for a message: its repr (or str, unquoted), cut to SHORT characters."""
    text = repr(value) if quote else str(value)
    text = " ".join(text.split())
    return text if len(text) <= SHORT else text[: SHORT - 3] + "..."


def nearest(word: str, candidates: Iterable[str]) -> str:
    """``"; did you mean X?"`` with the candidates nearest to ``word`` (all of the equally
    near, by difflib's similarity ratio), or ``""`` where none is near."""
    import difflib

    scored = [(difflib.SequenceMatcher(None, word, c).ratio(), c) for c in candidates]
    best = max((score for score, _ in scored), default=0.0)
    if best < 0.6:
        return ""
    names = [c for score, c in scored if score == best]
    return f"; did you mean {' or '.join(names)}?"
