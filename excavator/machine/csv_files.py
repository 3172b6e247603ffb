"""The one reader of the CSV inputs (logs, trajectory files, spool files): one set of rules
and one wording, so that every bad file gets one line naming the file, the line and the
column.

The rules: UTF-8 (a byte-order mark dropped) of at most ``max_bytes``, refused up front if
its rows would take more memory than the budget (``excavator.budget``); one header row of
known, distinct column names, the ``required`` ones all present, each stripped of spaces;
then rows of as many comma-separated numbers, finite and within each column's range; blank
lines skipped (their line numbers still counted); at least ``min_rows`` rows; and where
``increasing`` names a column, its values increasing by at least ``min_step``. What is
particular to one kind of file (even spacing, joint limits, a first time of 0) is checked by
its reader, with ``Table.where`` for the same wording.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from excavator.budget import require
from excavator.errors import ExcavatorError
from excavator.machine.text import read_text, short

__all__ = ["Table", "checked_columns", "read_table"]


@dataclass(frozen=True)
class Table:
    """A checked CSV file: its ``header`` and ``values`` (rows, columns), and the file
    ``lines`` (1-based) each row came from."""

    path: Path
    header: tuple[str, ...]
    values: np.ndarray
    lines: np.ndarray

    def column(self, name: str) -> np.ndarray:
        """The values (rows,) of the column ``name``."""
        return self.values[:, self.header.index(name)]

    def columns(self, names: Sequence[str]) -> np.ndarray:
        """The values (rows, len(names)) of the columns ``names``."""
        return np.column_stack([self.column(n) for n in names])

    def where(self, row: int, column: str | None = None) -> str:
        """The start of a message about ``row`` (0-based) and ``column``: the file, the line
        and the column."""
        at = f"{self.path}: line {int(self.lines[row])}"
        return at if column is None else f"{at}, column {column}"


def _names(where: str, names: Sequence[str], required: Sequence[str], known: Any) -> None:
    """One line (prefixed ``where``) for a ``required`` column missing from ``names``, or one
    of ``names`` not ``known``."""
    missing = [c for c in required if c not in names]
    if missing:
        raise ExcavatorError(f"{where}: missing column {missing[0]!r}")
    unknown = [c for c in names if c not in known]
    if unknown:
        raise ExcavatorError(f"{where}: unknown column {short(unknown[0])}")


def _header(path: Path, line: str, required: Sequence[str], known: set[str]) -> list[str]:
    header = [c.strip() for c in line.split(",")]
    _names(f"{path}: line 1", header, required, known)
    if len(set(header)) != len(header):
        twice = next(c for c in header if header.count(c) > 1)
        raise ExcavatorError(f"{path}: line 1: column {short(twice)} twice")
    return header


def _row(
    path: Path, number: int, line: str, header: list[str], ranges: Sequence[tuple[float, float]]
) -> list[float]:
    cells = line.split(",")
    if len(cells) != len(header):
        raise ExcavatorError(
            f"{path}: line {number}: {len(cells)} values for the header's {len(header)} columns"
        )
    row = []
    for cell, name, (low, high) in zip(cells, header, ranges, strict=True):
        where = f"{path}: line {number}, column {name}"
        try:
            value = float(cell)
        except ValueError:
            raise ExcavatorError(f"{where}: {short(cell.strip())} is not a number") from None
        if not math.isfinite(value):
            raise ExcavatorError(f"{where}: {short(cell.strip(), False)} is not finite")
        if not low <= value <= high:
            raise ExcavatorError(f"{where}: {value:g} is out of range ({low:g} to {high:g})")
        row.append(value)
    return row


def read_table(
    path: Path,
    what: str,
    required: Sequence[str],
    ranges: Mapping[str, tuple[float, float]],
    *,
    max_bytes: int,
    bytes_per_row: int,
    min_rows: int = 1,
    increasing: str | None = None,
    min_step: float = 0.0,
    header_rule: Callable[[list[str]], str | None] | None = None,
) -> Table:
    """The CSV file ``path`` (a ``what``, for messages), checked by the module's rules: the
    columns ``required``, and any other of ``ranges``, each within its (low, high).
    ``header_rule`` of the header's names gives a kind of file's own reason to refuse it
    (line 1), before the general rules, or None."""
    text = read_text(path, max_bytes, what, ExcavatorError)
    require(text.count("\n") * bytes_per_row, f"{path}: a {what} of {text.count(chr(10)):,} rows")
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise ExcavatorError(f"{path}: line 1: an empty {what}, with no header")
    names = [c.strip() for c in lines[0].split(",")]
    reason = None if header_rule is None else header_rule(names)
    if reason is not None:
        raise ExcavatorError(f"{path}: line 1: {reason}")
    header = _header(path, lines[0], required, set(ranges))
    limits = [ranges[name] for name in header]
    rows, numbers = [], []
    for number, line in enumerate(lines[1:], start=2):
        if line.strip():
            rows.append(_row(path, number, line, header, limits))
            numbers.append(number)
    if len(rows) < min_rows:
        raise ExcavatorError(f"{path}: {len(rows)} rows: a {what} needs at least {min_rows}")
    table = Table(path, tuple(header), np.array(rows, dtype=float), np.array(numbers))
    if increasing is not None:
        t = table.column(increasing)
        steps = np.diff(t)
        if (bad := (steps <= 0) | (steps < min_step)).any():
            i = int(np.argmax(bad)) + 1
            step = f" by at least {min_step:g}" if min_step > 0 else ""
            raise ExcavatorError(
                f"{table.where(i, increasing)}: {t[i]:.12g} after {t[i - 1]:.12g}: "
                f"times must increase{step}"
            )
    return table


def checked_columns(
    path: Path | str,
    columns: Mapping[str, np.ndarray],
    required: Sequence[str],
    ranges: Mapping[str, tuple[float, float]],
    min_rows: int = 1,
    what: str = "table",
) -> dict[str, np.ndarray]:
    """Columns of a ``what`` read from another format (Parquet, MCAP) checked by the same
    rules and in the same words as ``read_table``'s: the ``required`` names, no unknown one,
    equal lengths of at least ``min_rows``, finite values within ``ranges``; "row" in place of
    "line"."""
    _names(str(path), list(columns), required, ranges)
    out = {name: np.asarray(values, dtype=float) for name, values in columns.items()}
    lengths = {len(v) for v in out.values()}
    if len(lengths) != 1 or min(lengths) < min_rows:
        raise ExcavatorError(f"{path}: {min(lengths)} rows: a {what} needs at least {min_rows}")
    for name, values in out.items():
        low, high = ranges[name]
        bad = ~np.isfinite(values) | (values < low) | (values > high)
        if bad.any():
            i = int(np.argmax(bad))
            what = (
                "is not finite"
                if not np.isfinite(values[i])
                else (f"is out of range ({low:g} to {high:g})")
            )
            raise ExcavatorError(f"{path}: row {i + 1}, column {name}: {values[i]:g} {what}")
    return out
