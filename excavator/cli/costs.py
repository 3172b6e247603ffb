"""What a run will cost, checked before it starts: the bytes it writes against the free space
where they land, and its time against the time budget.

A command whose size a user sets (``forces --samples``, ``envelope --grid``, ``simulate
--duration``) names that knob as a ``Size`` (``registry``). Where the run is larger than the knob's
``small``, two pilot runs of the command itself, at the knob's ``pilot`` values and with every
output counted instead of written, measure on this machine the bytes of each output and the
seconds per unit of work. Both are linear in the work's units (samples, poses, steps), so the
full run's bytes and seconds follow by extrapolation. This is the calibration the docs'
contract page describes: the bytes come out within a few per cent; the time is the pilots'
rate, so it is as good as the machine is steady.

A run whose outputs do not fit (``output.landing`` says where each lands, the spool of stdout
included) or whose time is over the budget (``budget.time_budget``) is refused in one line
that gives the estimate, what there is, and the largest knob that would fit.
"""

from __future__ import annotations

import argparse
import io
import math
import os
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, BinaryIO, cast

from excavator.errors import ExcavatorError
from excavator.io.output import Outputs

if TYPE_CHECKING:
    from excavator.cli.registry import Command, Size

__all__ = ["Estimate", "check", "estimate", "pilot"]

_FORMATS = {"table": "table", "csv": "CSV", "json": "JSON", "markdown": "Markdown table"}


@dataclass(frozen=True)
class Estimate:
    """A run's seconds, linear in the work's units, and bytes per output (None: stdout),
    linear in the outputs' (``Size.output``), from the pilots at the knob's ``pilot``
    values; ``time(value)`` and ``bytes(path, value)`` give them at any value of the knob
    (default: the run's own)."""

    size: Size
    seconds: tuple[float, float]
    writes: dict[Path | None, tuple[float, float]]

    def _line(
        self, pair: tuple[float, float], scale: Callable[[float], float], value: float
    ) -> float:
        (u1, u2), (y1, y2) = (scale(v) for v in self.size.pilot), pair
        slope = (y2 - y1) / (u2 - u1)
        if slope <= 0:  # pilots out of order (a stall in the low one): the larger, proportionally
            slope = y2 / u2 if u2 > 0 else 0.0
        return max(y2 + slope * (scale(value) - u2), 0.0)

    def time(self, value: float | None = None) -> float:
        """Seconds of the run at ``value`` of the knob."""
        size = self.size
        return self._line(self.seconds, size.units, size.value if value is None else value)

    def bytes(self, path: Path | None, value: float | None = None) -> float:
        """Bytes written to ``path`` (None: stdout) at ``value`` of the knob."""
        size = self.size
        scale = size.units if size.output is None else size.output
        return self._line(self.writes[path], scale, size.value if value is None else value)


class _Counter(io.RawIOBase):
    """A stream that keeps only the number of bytes written to it."""

    def __init__(self) -> None:
        self.count = 0

    def writable(self) -> bool:
        return True

    def write(self, data: Any) -> int:
        size = memoryview(data).nbytes
        self.count += size
        return size

    def tell(self) -> int:
        return self.count

    def seekable(self) -> bool:
        return False


class _Counting(Outputs):
    """A pilot's outputs: every stream counts its bytes, nothing is written."""

    def __init__(self) -> None:
        super().__init__(quiet=True)
        self.counters: dict[Path | None, tuple[_Counter, IO[Any]]] = {}

    def _open(self, path: Path | None, binary: bool) -> IO[Any]:
        counter = _Counter()
        raw = cast(BinaryIO, counter)
        stream = (
            raw if binary else cast(IO[Any], io.TextIOWrapper(raw, encoding="utf-8", newline=""))
        )
        self.counters[path] = counter, stream
        return stream

    def sizes(self) -> dict[Path | None, float]:
        for _, stream in self.counters.values():
            stream.flush()
        return {path: float(counter.count) for path, (counter, _) in self.counters.items()}


def pilot(
    command: Command, args: argparse.Namespace, size: Size, value: float
) -> tuple[float, dict[Path | None, float]]:
    """Seconds and bytes per output of ``command`` run at ``value`` of its knob ``size``, its
    outputs counted and not written."""
    setting = value if size.setting is None else size.setting(value)
    given = {**vars(args), size.attribute: setting, "quiet": True, "strict": False}
    trial = argparse.Namespace(**{**given, **size.pilot_args})
    counting = _Counting()
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        command.run(trial, counting)
    return time.perf_counter() - start, counting.sizes()


def estimate(command: Command, args: argparse.Namespace, always: bool = False) -> Estimate | None:
    """The run's estimate from two pilots (module docstring); None for a command without a
    size, or a run known small (unless ``always``)."""
    size = command.size(args) if command.size is not None else None
    if size is None or (size.is_small() and not always):
        return None
    low, high = size.pilot
    if size.rate is not None:
        fixed, rate = size.rate
        return Estimate(size, (fixed + rate * size.units(low), fixed + rate * size.units(high)), {})
    warm, _ = pilot(command, args, size, low)  # pays once what a first run pays: imports, caches
    t1, b1 = pilot(command, args, size, low)
    t1 = min(t1, warm)  # a stall in the low pilot would flatten the rate: under-estimate
    t2, b2 = pilot(command, args, size, high)
    writes = {path: (b1.get(path, 0.0), b2.get(path, 0.0)) for path in dict.fromkeys([*b1, *b2])}
    return Estimate(size, (t1, t2), writes)


def check(command: Command, args: argparse.Namespace) -> None:
    """Refuse, in one line, a run whose outputs do not fit where they land, or whose time is
    over the budget; nothing is written and nothing else computed first."""
    found = estimate(command, args)
    if found is not None:
        _check_disk(found, args)
        _check_time(found)


def _check_disk(found: Estimate, args: argparse.Namespace) -> None:
    from excavator.io import output

    systems: dict[int, tuple[Path, list[Path | None]]] = {}  # by file system: their sum
    for path in found.writes:
        folder = output.landing(path, found.bytes(path))
        if folder is not None:
            systems.setdefault(os.stat(folder).st_dev, (folder, []))[1].append(path)
    for folder, paths in systems.values():
        free = output.free_space(folder)
        need = sum(found.bytes(path) for path in paths)
        if need <= free:
            continue
        names = " and ".join(_what(path, args) for path in paths)
        verb = "would take" if len(paths) == 1 else "would take together"
        fit = _largest(found, partial(_fits, found, paths, free))
        raise ExcavatorError(
            f"{names} {verb} about {_bytes(need)} and {folder} has {_bytes(free)} free; "
            f"{_advice(found.size, fit)}"
        )


def _fits(found: Estimate, paths: list[Path | None], free: float, value: float) -> bool:
    return sum(found.bytes(path, value) for path in paths) <= free


def _check_time(found: Estimate) -> None:
    from excavator.budget import time_budget

    budget, seconds = time_budget(), found.time()
    if seconds <= budget:
        return
    size = found.size
    fit = _largest(found, lambda value: found.time(value) <= budget)
    raise ExcavatorError(
        f"{_count(size.units(size.value))} {size.unit} would take about {_duration(seconds)}; "
        f"{_advice(size, fit)}, or --time-budget {_ceiling(seconds)}"
    )


def _largest(found: Estimate, fits: Callable[[float], bool]) -> float | None:
    """The knob's value nearest the run's whose work ``fits``, at the knob's display
    precision; None where not even the first pilot's does."""
    size = found.size
    low, high = size.pilot[0], size.value
    if not fits(low):
        return None
    for _ in range(200):  # bisection on the knob, in log space: the work is monotonic in it
        middle = math.sqrt(low * high)
        low, high = (middle, high) if fits(middle) else (low, middle)
    return _rounded(low, size)


def _rounded(value: float, size: Size) -> float:
    """``value`` to three significant digits, towards less work."""
    digits = 10 ** (math.floor(math.log10(value)) - 2)
    steps = value / digits
    rounded = (math.floor(steps) if size.less else math.ceil(steps)) * digits
    return float(math.floor(rounded)) if size.integer and size.less else rounded


def _advice(size: Size, fit: float | None) -> str:
    if size.advice is not None:
        return size.advice
    if fit is None:
        return f"use a smaller {size.option}" if size.less else f"use a larger {size.option}"
    shown = f"{int(fit)}" if size.integer else f"{fit:g}"
    return f"use {size.option} {shown} or {'less' if size.less else 'more'}"


def _what(path: Path | None, args: argparse.Namespace) -> str:
    if path is None:
        return f"the {_FORMATS.get(getattr(args, 'format', ''), 'output')}"
    return str(path)


def _bytes(size: float) -> str:
    """Bytes for people, decimal as disks are sold: 615 GB, 38 GB, 2.1 MB."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if size >= scale:
            shown = size / scale
            return f"{shown:.0f} {unit}" if shown >= 10 else f"{shown:.1f} {unit}"
    return f"{size:.0f} B"


def _count(units: float) -> str:
    """A count for people: 27,000 below a million, else 2.7·10^10."""
    if units < 1e6:
        return f"{units:,.0f}"
    mantissa, exponent = f"{units:.1e}".split("e")
    return f"{mantissa}·10^{int(exponent)}"


def _duration(seconds: float) -> str:
    for unit, scale in (("days", 86400.0), ("hours", 3600.0), ("minutes", 60.0)):
        if seconds >= 2 * scale:
            return f"{seconds / scale:.1f} {unit}"
    return f"{seconds:.0f} s"


def _ceiling(seconds: float) -> str:
    """A --time-budget that would take ``seconds``: whole hours, minutes or seconds up."""
    for unit, scale in (("h", 3600.0), ("m", 60.0)):
        if seconds >= scale:
            return f"{math.ceil(seconds / scale)}{unit}"
    return f"{math.ceil(seconds)}s"
