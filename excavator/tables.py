"""Output formats of an operation: CSV and JSON in SI units, human table and Markdown.

CSV columns come first in this order, 1 swing, 2 boom, 3 stick, 4 bucket:
t, q1-q4, qd1-qd4, qdd1-qdd4, tau1-tau4, length1-length4, force1-force4 (s, rad, rad/s,
rad/s^2, N m, m, N). JSON is a list of objects with the same keys. The table and Markdown
formats show angles in deg, lengths in m and forces in kN, and end with the peaks.
"""

from __future__ import annotations

import json

import numpy as np

from .hydraulics import CYLINDERS
from .operation import Operation

__all__ = ["COLUMNS", "FORMATS", "format_operation", "peak_forces"]

_QUANTITIES = ("q", "qd", "qdd", "tau", "length", "force")
COLUMNS = ("t", *(f"{name}{k}" for name in _QUANTITIES for k in range(1, 5)))
FORMATS = ("table", "csv", "json", "markdown")


def _matrix(op: Operation) -> np.ndarray:
    return np.column_stack([op.t, *(getattr(op, name) for name in _QUANTITIES)])


def peak_forces(op: Operation) -> list[dict[str, float | str | None]]:
    """Per cylinder: the peak push (largest F > 0) and pull (most negative F < 0), in N, and
    the times (s) they occur; None where the cylinder never pushes, or never pulls."""
    rows = []
    for k, name in enumerate(CYLINDERS):
        f = op.force[:, k]
        i, j = int(np.argmax(f)), int(np.argmin(f))
        push = (float(f[i]), float(op.t[i])) if f[i] > 0 else (None, None)
        pull = (float(f[j]), float(op.t[j])) if f[j] < 0 else (None, None)
        rows.append({"cylinder": name, "push": push[0], "t_push": push[1],
                     "pull": pull[0], "t_pull": pull[1]})
    return rows


def _csv(op: Operation) -> str:
    lines = [",".join(COLUMNS)]
    lines += (",".join(f"{x:.12g}" for x in row) for row in _matrix(op))
    return "\n".join(lines) + "\n"


def _json(op: Operation) -> str:
    rows = [dict(zip(COLUMNS, map(float, row), strict=True)) for row in _matrix(op)]
    return json.dumps(rows, indent=1) + "\n"


def _human_rows(op: Operation) -> tuple[list[str], np.ndarray]:
    header = ["t [s]"]
    header += [f"{c} θ [deg]" for c in CYLINDERS]
    header += [f"{c} l [m]" for c in CYLINDERS]
    header += [f"{c} F [kN]" for c in CYLINDERS]
    body = np.column_stack([op.t, np.degrees(op.q), op.length, op.force / 1e3])
    return header, body


def _fmt(x: float | None, digits: int, scale: float = 1.0) -> str:
    return "—" if x is None else f"{x * scale:.{digits}f}"


def _summary_rows(op: Operation) -> list[list[str]]:
    return [[p["cylinder"], _fmt(p["push"], 3, 1e-3), _fmt(p["t_push"], 3),
             _fmt(p["pull"], 3, 1e-3), _fmt(p["t_pull"], 3)] for p in peak_forces(op)]


_SUMMARY_HEADER = ["cylinder", "peak push [kN]", "at t [s]", "peak pull [kN]", "at t [s]"]


def _digits(column: int) -> int:
    return 3 if column == 0 else 2 if column <= 4 else 4 if column <= 8 else 3


def _aligned(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]

    def line(cells: list[str]) -> str:
        return "  ".join(c.rjust(w) for c, w in zip(cells, widths, strict=True))

    return "\n".join([line(header), line(["-" * w for w in widths]), *map(line, rows)])


def _markdown(header: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---:" for _ in header) + "|"]
    return "\n".join(out + ["| " + " | ".join(r) + " |" for r in rows])


def _human(op: Operation, title: str, markdown: bool) -> str:
    header, body = _human_rows(op)
    rows = [[f"{x:.{_digits(i)}f}" for i, x in enumerate(row)] for row in body]
    render = _markdown if markdown else _aligned
    heading = f"## {title}" if markdown else title
    summary = "Peak cylinder forces (push > 0 extends the cylinder, pull < 0 retracts it)"
    return (f"{heading}\n\n{render(header, rows)}\n\n"
            f"{'### ' if markdown else ''}{summary}\n\n"
            f"{render(_SUMMARY_HEADER, _summary_rows(op))}\n")


def format_operation(op: Operation, fmt: str, title: str = "") -> str:
    """The operation as text in ``fmt``: table, csv, json or markdown."""
    if fmt == "csv":
        return _csv(op)
    if fmt == "json":
        return _json(op)
    return _human(op, title, markdown=fmt == "markdown")
