"""The budgets of a run: memory, checked before allocation, and time, checked before the
first computation.

The memory budget defaults to 2 GiB. ``EXCAVATOR_MEMORY_BUDGET`` (bytes, or with a suffix:
``512M``, ``4GiB``) or the command line's ``--memory-budget`` changes it. A run that would need
more is refused up front, in one line that says how much it would need.

The time budget defaults to one hour. ``EXCAVATOR_TIME_BUDGET`` or ``--time-budget`` (``90``,
``90s``, ``25m``, ``4h``, ``2d``, or ``none`` for no limit) changes it. A command whose
estimated run time is over it is refused, in one line with the estimate and how to shrink
the run or raise the budget (``excavator.cli.costs``).
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from typing import TypeVar

from excavator.errors import ExcavatorError

__all__ = [
    "DEFAULT_BUDGET",
    "DEFAULT_TIME_BUDGET",
    "ENVIRONMENT",
    "TIME_ENVIRONMENT",
    "memory_budget",
    "parse_duration",
    "parse_size",
    "require",
    "set_budget",
    "set_time_budget",
    "time_budget",
]

DEFAULT_BUDGET = 2 << 30
"""Bytes: 2 GiB."""
ENVIRONMENT = "EXCAVATOR_MEMORY_BUDGET"
_SUFFIX = {"": 1, "k": 1 << 10, "m": 1 << 20, "g": 1 << 30, "t": 1 << 40}
_SIZE = re.compile(r"^\s*([0-9]+(?:\.[0-9]*)?)\s*([kmgt]?)(?:i?b)?\s*$", re.IGNORECASE)
_override: int | None = None
_Value = TypeVar("_Value", int, float)
DEFAULT_TIME_BUDGET = 3600.0
"""Seconds: one hour."""
TIME_ENVIRONMENT = "EXCAVATOR_TIME_BUDGET"
_SECONDS = {"": 1.0, "s": 1.0, "m": 60.0, "min": 60.0, "h": 3600.0, "d": 86400.0}
_DURATION = re.compile(r"^\s*([0-9]+(?:\.[0-9]*)?)\s*(s|min|m|h|d)?\s*$", re.IGNORECASE)
_time_override: float | None = None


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
    return DEFAULT_BUDGET if text is None else _from_environment(ENVIRONMENT, parse_size, text)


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


def parse_duration(text: str) -> float:
    """Seconds of a duration such as ``90``, ``90s``, ``25m``, ``4h`` or ``2d``; ``none`` is
    no limit (infinity)."""
    if text.strip().lower() == "none":
        return float("inf")
    match = _DURATION.match(text)
    if match is None:
        raise ExcavatorError(
            f"time budget must be a duration such as 90s, 25m or 4h (or none), got {text[:40]!r}"
        )
    seconds = float(match[1]) * _SECONDS[(match[2] or "").lower()]
    if not 0 < seconds <= 1e9:
        raise ExcavatorError(f"time budget must be over 0 s and at most 1e9 s, got {text!r}")
    return seconds


def time_budget() -> float:
    """The time budget in s: ``set_time_budget``'s, else the environment's, else one hour."""
    if _time_override is not None:
        return _time_override
    text = os.environ.get(TIME_ENVIRONMENT)
    if text is None:
        return DEFAULT_TIME_BUDGET
    return _from_environment(TIME_ENVIRONMENT, parse_duration, text)


def _from_environment(name: str, parse: Callable[[str], _Value], text: str) -> _Value:
    """``parse(text)`` of the environment variable ``name``, whose errors name it."""
    try:
        return parse(text)
    except ExcavatorError as error:
        raise ExcavatorError(f"{name}: {error}") from None


def set_time_budget(seconds: float | None) -> None:
    """Set the time budget for this process (None: back to the environment's or the default)."""
    global _time_override
    _time_override = seconds
