"""The memory budget: sizes that cannot stream are checked against it before allocation.

The budget defaults to 2 GiB. ``EXCAVATOR_MEMORY_BUDGET`` (bytes, or with a suffix: ``512M``,
``4GiB``) or the command line's ``--memory-budget`` changes it. A run that would need more is
refused up front, in one line that says how much it would need.
"""

from __future__ import annotations

import os
import re

from excavator.errors import ExcavatorError

__all__ = ["DEFAULT_BUDGET", "ENVIRONMENT", "memory_budget", "parse_size", "require", "set_budget"]

DEFAULT_BUDGET = 2 << 30
"""Bytes: 2 GiB."""
ENVIRONMENT = "EXCAVATOR_MEMORY_BUDGET"
_SUFFIX = {"": 1, "k": 1 << 10, "m": 1 << 20, "g": 1 << 30, "t": 1 << 40}
_SIZE = re.compile(r"^\s*([0-9]+(?:\.[0-9]*)?)\s*([kmgt]?)(?:i?b)?\s*$", re.IGNORECASE)
_override: int | None = None


def parse_size(text: str) -> int:
    """Bytes of a size such as ``2147483648``, ``512M``, ``2G`` or ``4GiB`` (binary units)."""
    match = _SIZE.match(text)
    if match is None:
        raise ExcavatorError(f"memory budget must be a size such as 512M or 2G, got {text[:40]!r}")
    size = float(match[1]) * _SUFFIX[match[2].lower()]
    if not 1 <= size <= 1 << 50:
        raise ExcavatorError(f"memory budget must be between 1 byte and 1 PiB, got {text!r}")
    return int(size)


def memory_budget() -> int:
    """The budget in bytes: ``set_budget``'s, else the environment's, else DEFAULT_BUDGET."""
    if _override is not None:
        return _override
    text = os.environ.get(ENVIRONMENT)
    return DEFAULT_BUDGET if text is None else parse_size(text)


def set_budget(size: int | None) -> None:
    """Set the budget for this process (None: back to the environment's or the default)."""
    global _override
    _override = size


def require(size: float, what: str) -> None:
    """Refuse, with one line, a run whose ``what`` would need ``size`` bytes over budget."""
    budget = memory_budget()
    if size > budget:
        raise ExcavatorError(
            f"{what} would need about {_human(size)} of memory, over the "
            f"budget of {_human(budget)} (set --memory-budget or "
            f"{ENVIRONMENT})"
        )


def _human(size: float) -> str:
    """``size`` bytes in binary units, such as ``2.0 GiB``."""
    unit = "B"
    for larger in ("KiB", "MiB", "GiB", "TiB"):
        if size < 1024:
            break
        size, unit = size / 1024, larger
    return f"{size:.0f} B" if unit == "B" else f"{size:.1f} {unit}"
