"""Output formats of an operation: CSV and JSON in SI units, human table and Markdown.

CSV columns come first in this order, 1 swing, 2 boom, 3 stick, 4 bucket:
t, q1-q4, qd1-qd4, qdd1-qdd4, tau1-tau4, length1-length4, force1-force4 (s, rad, rad/s,
rad/s^2, N m, m, N). Then the circuit's: pressure1-4 (Pa, working side), flow1-4 (m^3/s
into the working side), power1-4 (W), and the feasibility flags, each by how much a limit is
broken and 0 where it holds: stroke_excess1-4 (m), relief_excess1-4 (Pa) and
toggle_excess1-4 (m/rad). Where the parameter file describes the whole machine, three more:
cop_x and cop_z, the centre of pressure on the ground in frame I (m), and stability_margin,
its distance inside the support polygon (m, negative where the machine would tip). JSON is
a list of objects with the same keys. The table and
Markdown formats show angles in deg, lengths in m, forces in kN and pressures in MPa, flag
the broken limits per sample, and end with the peaks, energies and feasibility.
"""

from __future__ import annotations

import io
import json
import math
import tempfile
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING, TextIO, TypedDict

import numpy as np

from excavator.analysis.feasibility import Feasibility, Violation, feasibility
from excavator.analysis.operation import Operation
from excavator.errors import ExcavatorError
from excavator.hydraulics.circuit import Duty, duty
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.io.layout import Column, Layout, choose, fitted, group_line
from excavator.machine.parameters import Parameters

if TYPE_CHECKING:
    from excavator.analysis.simulation import Simulation
    from excavator.analysis.stability import Stability

__all__ = [
    "COLUMNS",
    "SIMULATION_COLUMNS",
    "STABILITY_COLUMNS",
    "Report",
    "SimulationTotals",
    "Totals",
    "cell",
    "energies",
    "table_text",
    "write_electric",
    "write_hydraulic",
    "write_report",
    "write_simulation",
]

_QUANTITIES = ("q", "qd", "qdd", "tau", "length", "force")
_CIRCUIT = ("pressure", "flow", "power")
_FLAGS = ("stroke", "relief", "toggle")
COLUMNS = (
    "t",
    *(f"{name}{k}" for name in _QUANTITIES for k in range(1, 5)),
    *(f"{name}{k}" for name in _CIRCUIT for k in range(1, 5)),
    *(f"{name}_excess{k}" for name in _FLAGS for k in range(1, 5)),
)
STABILITY_COLUMNS = ("cop_x", "cop_z", "stability_margin")
SIMULATION_COLUMNS = (
    "t",
    *(f"{name}{k}" for name in ("q", "qd", "force") for k in range(1, 5)),
    "error",
)
_LITRES_PER_MINUTE = 60e3  # per m^3/s
PEAK_TIE = 1e-9
"""Peaks within this fraction of a cylinder's largest |F| are equal: the move repeats itself
every 1.5 s, and the first of each equal pair is reported."""
_BLOCK = 4096  # rows formatted and written at once: bounded memory, few writes


@dataclass(frozen=True)
class Report:
    """An operation with its circuit duty and feasibility, ready to print."""

    op: Operation
    duty: Duty
    feasibility: Feasibility
    stability: Stability | None = None
    absent: frozenset[str] = frozenset()

    @classmethod
    def of(
        cls,
        params: Parameters,
        op: Operation,
        stability: Callable[[Operation], Stability] | None = None,
    ) -> Report:
        load = duty(params, op.force, op.rate)
        flags = feasibility(params, op, load)
        return cls(op, load, flags, stability and stability(op), absent_columns(params))


def absent_columns(params: Parameters) -> frozenset[str]:
    """The columns a machine has no value for, written empty (CSV), null (JSON) or "—": a
    fixed swing's cylinder (FIXED_SWING), the pressures and flows of an actuator that is not
    a hydraulic cylinder, and the relief and toggle limits of a file without a circuit."""
    out: set[str] = set()
    for k, name in enumerate(CYLINDERS, start=1):
        if name not in params.cylinders:
            out |= {f"{c}{k}" for c in ("length", "force", *_CIRCUIT)}
            out |= {f"{flag}_excess{k}" for flag in _FLAGS}
        elif params.actuator_kind(name) != "hydraulic":
            out |= {f"pressure{k}", f"flow{k}", f"relief_excess{k}"}
    if params.circuit is None:
        out |= {f"{flag}_excess{k}" for flag in ("relief", "toggle") for k in range(1, 5)}
    return frozenset(out)


def _matrix(report: Report) -> np.ndarray:
    op, load, flags, margin = report.op, report.duty, report.feasibility, report.stability
    columns = [
        op.t,
        *(getattr(op, name) for name in _QUANTITIES),
        *(getattr(load, name) for name in _CIRCUIT),
        *(getattr(flags, name) for name in _FLAGS),
    ]
    if margin is not None:
        columns += [margin.cop, margin.margin]
    return _finite(
        np.column_stack(columns),
        COLUMNS + (STABILITY_COLUMNS if margin is not None else ()),
        report.absent,
    )


def _finite(
    matrix: np.ndarray, columns: tuple[str, ...], absent: frozenset[str] = frozenset()
) -> np.ndarray:
    """``matrix``, or ExcavatorError naming the first sample (by its time) and column that
    is not finite: an overflow of the inputs, never written as NaN or Infinity. The
    ``absent`` columns (``absent_columns``) are NaN by design: their values do not exist."""
    bad = ~np.isfinite(matrix)
    if absent:
        bad[:, [j for j, name in enumerate(columns) if name in absent]] = False
    if bad.any():
        i, j = map(int, np.argwhere(bad)[0])
        raise ExcavatorError(
            f"{columns[j]} at t = {matrix[i, 0]:g} s is not finite: the "
            "inputs overflow the arithmetic"
        )
    return matrix


class PeakRow(TypedDict):
    """One cylinder's peaks: push and pull (N) and the first times they are reached (s)."""

    cylinder: str
    push: float | None
    t_push: float | None
    pull: float | None
    t_pull: float | None


def energies(report: Report) -> tuple[np.ndarray, np.ndarray]:
    """Per cylinder, the energy it delivers (J, >= 0) and the energy the load returns to it
    (J, <= 0): trapezoidal integrals of max(P, 0) and min(P, 0) over time."""
    totals = Totals()
    totals.add(report)
    return totals.delivered, totals.returned


class _Peak:
    """The first sample within 1e-9 relative of the largest value so far of ``sign`` F, one
    cylinder, over pieces of an operation in time order."""

    def __init__(self, sign: float) -> None:
        self.sign, self.best, self.value, self.time, self.scale = sign, -np.inf, 0.0, 0.0, 0.0

    def add(self, t: np.ndarray, f: np.ndarray) -> None:
        self.scale = max(self.scale, float(np.abs(f).max()))
        tie = PEAK_TIE * self.scale
        signed = self.sign * f
        best = float(signed.max())
        if best > self.best + tie:
            i = int(np.argmax(signed >= best - tie))
            self.best, self.value, self.time = best, float(f[i]), float(t[i])
        self.best = max(self.best, best)

    def result(self) -> tuple[float | None, float | None]:
        return (self.value, self.time) if self.sign * self.value > 0 else (None, None)


class Totals:
    """What the summary of a report needs, gathered piece by piece in time order: peaks,
    peak pressures and flows, energies and the broken limits."""

    def __init__(self) -> None:
        self.peaks = [(_Peak(1.0), _Peak(-1.0)) for _ in CYLINDERS]
        self.pressure, self.flow = np.zeros(4), np.zeros(4)
        self.delivered, self.returned = np.zeros(4), np.zeros(4)
        self._last: tuple[float, np.ndarray] | None = None
        self._broken: dict[tuple[str, int], list[float]] = {}
        self.lowest_margin: tuple[float, float] | None = None  # (m, at t in s)
        self._tipped: Violation | None = None
        self.circuit = True  # whether the machine has relief and toggle limits to check

    def add_peaks(self, op: Operation) -> None:
        for k, (push, pull) in enumerate(self.peaks):
            push.add(op.t, op.force[:, k])
            pull.add(op.t, op.force[:, k])

    def add(self, report: Report) -> None:
        op, load = report.op, report.duty
        self.add_peaks(op)
        self.pressure = np.maximum(self.pressure, load.pressure.max(axis=0))
        self.flow = np.maximum(self.flow, np.abs(load.flow).max(axis=0))
        t, power = op.t, load.power
        if self._last is not None:  # the trapezoid between the last piece and this one
            t, power = np.concatenate([[self._last[0]], t]), np.vstack([self._last[1], power])
        self.delivered += np.trapezoid(np.maximum(power, 0), t, axis=0)
        self.returned += np.trapezoid(np.minimum(power, 0), t, axis=0)
        self._last = (float(op.t[-1]), load.power[-1])
        self._add_broken(report)
        if report.stability is not None:
            self._add_margin(op.t, report.stability.margin)

    def _add_margin(self, t: np.ndarray, margin: np.ndarray) -> None:
        i = int(np.argmin(margin))
        if self.lowest_margin is None or margin[i] < self.lowest_margin[0]:
            self.lowest_margin = (float(margin[i]), float(t[i]))
        if margin[i] < 0:
            start = self._tipped.start if self._tipped else float(t[int(np.argmax(margin < 0))])
            self._tipped = Violation("tipping", "machine", start, *self.lowest_margin[::-1])

    def _add_broken(self, report: Report) -> None:
        for kind in _FLAGS:
            excess = getattr(report.feasibility, kind)
            for k in range(4):
                bad = excess[:, k] > 0
                if not bad.any():
                    continue
                worst = int(np.argmax(excess[:, k]))
                amount = float(excess[worst, k])
                seen = self._broken.setdefault(
                    (kind, k), [float(report.op.t[int(np.argmax(bad))]), 0.0, -np.inf]
                )
                if amount > seen[2]:
                    seen[1:] = [float(report.op.t[worst]), amount]

    def peak_rows(self) -> list[PeakRow]:
        rows: list[PeakRow] = []
        for name, (push, pull) in zip(CYLINDERS, self.peaks, strict=True):
            (f_push, t_push), (f_pull, t_pull) = push.result(), pull.result()
            rows.append(
                {
                    "cylinder": name,
                    "push": f_push,
                    "t_push": t_push,
                    "pull": f_pull,
                    "t_pull": t_pull,
                }
            )
        return rows

    @property
    def violations(self) -> list[Violation]:
        """Every cylinder and limit broken, in the order of Feasibility.violations."""
        cylinders = [
            Violation(kind, CYLINDERS[k], *self._broken[kind, k])
            for kind in _FLAGS
            for k in range(4)
            if (kind, k) in self._broken
        ]
        return cylinders + ([self._tipped] if self._tipped else [])


def _csv_header(columns: tuple[str, ...]) -> str:
    return ",".join(columns) + "\n"


def _csv_rows(matrix: np.ndarray) -> Iterator[str]:
    """The rows of ``matrix`` as CSV, 12 significant digits, a block of _BLOCK rows at a time:
    one ``%`` over a whole block (as ``f"{x:.12g}"`` writes each number, four times faster)."""
    row = ",".join(["%.12g"] * matrix.shape[1]) + "\n"
    for start in range(0, len(matrix), _BLOCK):
        block = matrix[start : start + _BLOCK]
        text = (row * len(block)) % tuple(block.ravel().tolist())
        yield text.replace("nan", "")  # an absent value (absent_columns): an empty field


class _Json:
    """A JSON list of objects written row by row, as ``json.dumps(rows, indent=1)`` would."""

    def __init__(self, stream: TextIO, columns: tuple[str, ...]) -> None:
        self.stream, self.columns, self.first = stream, columns, True

    def rows(self, matrix: np.ndarray) -> None:
        for start in range(0, len(matrix), _BLOCK):
            parts = []
            for row in matrix[start : start + _BLOCK]:
                values = (None if math.isnan(x) else x for x in map(float, row))  # absent: null
                text = json.dumps(
                    dict(zip(self.columns, values, strict=True)), indent=1, allow_nan=False
                )
                parts.append(("[\n" if self.first else ",\n") + " " + text.replace("\n", "\n "))
                self.first = False
            self.stream.write("".join(parts))

    def close(self) -> None:
        self.stream.write("[]\n" if self.first else "\n]\n")


def _flags(report: Report, i: int) -> str:
    broken = [
        f"{CYLINDERS[k]}:{name}"
        for name in _FLAGS
        for k in range(4)
        if getattr(report.feasibility, name)[i, k] > 0
    ]
    if report.stability is not None and report.stability.margin[i] < 0:
        broken.append("machine:tipping")
    return " ".join(broken) or "-"


_HEADER = [
    "t [s]",
    *(f"{c} θ [deg]" for c in CYLINDERS),
    *(f"{c} l [m]" for c in CYLINDERS),
    *(f"{c} F [kN]" for c in CYLINDERS),
    *(f"{c} p [MPa]" for c in CYLINDERS),
    *(f"{c} |Q| [L/min]" for c in CYLINDERS),
    "flags",
]
_MARGIN_HEADER = "margin [m]"


def _group(group: str, label: str) -> list[Column]:
    return [Column(group, label, c) for c in CYLINDERS]


_T, _FLAGS_COLUMN = Column("t", "", "t [s]"), Column("flags", "", "flags")
_MARGIN = Column("margin", "", "margin [m]")
_REPORT_COLUMNS = [
    _T,
    *_group("q", "joint angle [deg]"),
    *_group("length", "cylinder length [m]"),
    *_group("force", "cylinder force [kN]"),
    *_group("pressure", "working pressure [MPa]"),
    *_group("flow", "working flow [L/min]"),
]
REPORT_DEFAULTS = {100: ("force", "pressure", "margin"), 0: ("force", "margin")}
"""The groups ``forces`` shows by default: at 100 columns and more the forces and pressures
(and the stability margin), below them the forces alone."""
COLUMN_GROUPS = ("q", "length", "force", "pressure", "flow", "margin", "error", "spool", "pump")
"""The groups ``--columns`` may name."""


def _human_rows(report: Report) -> list[list[str]]:
    op = report.op
    columns = [
        (op.t[:, None], 3, 1.0),
        (op.q, 2, 180 / np.pi),
        (op.length, 4, 1.0),
        (op.force, 3, 1e-3),
        (report.duty.pressure, 2, 1e-6),
        (np.abs(report.duty.flow), 1, _LITRES_PER_MINUTE),
    ]
    if report.stability is not None:
        columns.append((report.stability.margin[:, None], 3, 1.0))
    rows = []
    for i in range(len(op.t)):
        cells = [cell(x, digits, scale) for values, digits, scale in columns for x in values[i]]
        rows.append([*cells, _flags(report, i)])
    return rows


def cell(x: float | None, digits: int, scale: float = 1.0) -> str:
    """``x`` times ``scale`` to ``digits`` decimals; "—" where there is no value (None, NaN)."""
    return "—" if x is None or math.isnan(x) else f"{x * scale:.{digits}f}"


_SUMMARY_HEADER = [
    "cylinder",
    "peak push [kN]",
    "at t [s]",
    "peak pull [kN]",
    "at t [s]",
    "peak p [MPa]",
    "peak |Q| [L/min]",
    "energy in [J]",
    "energy out [J]",
]


def _summary_rows(totals: Totals) -> list[list[str]]:
    return [
        [
            p["cylinder"],
            cell(p["push"], 3, 1e-3),
            cell(p["t_push"], 3),
            cell(p["pull"], 3, 1e-3),
            cell(p["t_pull"], 3),
            cell(totals.pressure[k], 2, 1e-6),
            cell(totals.flow[k], 2, _LITRES_PER_MINUTE),
            cell(totals.delivered[k], 1),
            cell(totals.returned[k], 1),
        ]
        for k, p in enumerate(totals.peak_rows())
    ]


class _Aligned:
    """A table with right-aligned columns, two spaces apart. Rows are spooled to a temporary
    file as they come, so that the column widths are known before the first row is written
    and memory stays bounded. With a ``fit`` (its columns, their default groups per width,
    and the Layout), it shows the groups that fit, under a line of group labels, and cuts
    the flags to the width that is left."""

    def __init__(self, header: list[str], fit: _Fit | None = None) -> None:
        self.fit = fit
        self.header = header if fit is None else [c.name for c in fit.columns]
        self.widths = [len(h) for h in self.header]
        self.spool = tempfile.TemporaryFile("w+", encoding="utf-8")  # noqa: SIM115

    def add(self, rows: list[list[str]]) -> None:
        for row in rows:
            self.widths = [max(w, len(c)) for w, c in zip(self.widths, row, strict=True)]
        self.spool.write("".join("\t".join(row) + "\n" for row in rows))

    def write(self, stream: TextIO) -> None:
        keep, widths, top = list(range(len(self.header))), self.widths, None
        if self.fit is not None:
            keep = choose(self.fit.columns, self.widths, self.fit.layout, self.fit.defaults)
            columns = [self.fit.columns[i] for i in keep]
            widths = [self.widths[i] for i in keep]
            if columns[-1].group == "flags":  # the flags take what the width leaves
                used = sum(widths[:-1]) + 2 * (len(widths) - 1)
                widths[-1] = max(5, min(widths[-1], self.fit.layout.width - used))
            top = group_line(columns, widths)

        def line(cells: list[str]) -> str:
            picked = [cells[i] for i in keep]
            if self.fit is not None and len(picked[-1]) > widths[-1]:
                picked[-1] = picked[-1][: widths[-1] - 1] + "+"
            return "  ".join(c.rjust(w) for c, w in zip(picked, widths, strict=True)) + "\n"

        stream.write((f"{top}\n" if top else "") + line(self.header))
        stream.write("  ".join("-" * w for w in widths) + "\n")
        self.spool.seek(0)
        block: list[str] = []
        for row in self.spool:
            block.append(line(row.rstrip("\n").split("\t")))
            if len(block) == _BLOCK:
                stream.write("".join(block))
                block = []
        stream.write("".join(block))
        self.spool.close()


@dataclass(frozen=True)
class _Fit:
    """How a human table fits a width: its ``columns``, the groups it shows by default at
    each width (``defaults``, by the least width), and the ``layout``."""

    columns: list[Column]
    defaults: dict[int, tuple[str, ...]]
    layout: Layout


class _Markdown:
    """A Markdown table, written row by row."""

    def __init__(self, stream: TextIO, header: list[str]) -> None:
        self.stream = stream
        stream.write(
            "| " + " | ".join(header) + " |\n" + "|" + "|".join("---:" for _ in header) + "|\n"
        )

    def add(self, rows: list[list[str]]) -> None:
        self.stream.write("".join("| " + " | ".join(r) + " |\n" for r in rows))


def table_text(
    header: list[str], rows: list[list[str]], markdown: bool, width: int | None = None
) -> str:
    """A table, or in Markdown; an aligned table wider than ``width`` is wrapped: its first
    column repeated, its other columns in as many tables, one under the other, as fit."""
    out = io.StringIO()
    if markdown:
        _Markdown(out, header).add(rows)
        return out.getvalue().rstrip("\n")
    widths = [max(len(r[k]) for r in [header, *rows]) for k in range(len(header))]
    chunks: list[list[int]] = [[]]
    for k in range(1, len(header)):
        used = widths[0] + sum(widths[j] + 2 for j in chunks[-1])
        if width is not None and chunks[-1] and used + widths[k] + 2 > width:
            chunks.append([])
        chunks[-1].append(k)
    for chunk in chunks:
        keep = [0, *chunk]
        table = _Aligned([header[j] for j in keep])
        table.add([[r[j] for j in keep] for r in rows])
        table.write(out)
        out.write("\n")
    return out.getvalue().rstrip("\n")


def _feasibility_text(violations: list[Violation], circuit: bool = True) -> str:
    if not violations and not circuit:
        return (
            "Feasible: every actuator within its stroke (no relief or toggle to check: the "
            "file has no circuit)."
        )
    if not violations:
        return "Feasible: every cylinder within its stroke, below relief and clear of toggle."
    return "Infeasible:\n" + "\n".join(f"- {v.describe()}" for v in violations)


class _Writer:
    """One output in one format, written piece by piece: CSV and JSON rows as they come; a
    table (spooled, for its column widths) or Markdown, ended by a summary."""

    def __init__(
        self,
        stream: TextIO,
        fmt: str,
        columns: tuple[str, ...],
        header: list[str],
        title: str,
        fit: _Fit | None = None,
    ) -> None:
        self.stream, self.fmt, self.title, self.fit = stream, fmt, title, fit
        self.body: _Aligned | _Markdown | _Json | None = None
        if fmt == "csv":
            stream.write(_csv_header(columns))
        elif fmt == "json":
            self.body = _Json(stream, columns)
        elif fmt == "markdown":
            stream.write(f"## {title}\n\n")
            self.body = _Markdown(stream, header)
        else:
            self.body = _Aligned(header, fit)

    @property
    def width(self) -> int | None:
        """The width a table fits, or None (Markdown)."""
        return None if self.fit is None or self.fmt == "markdown" else self.fit.layout.width

    @property
    def human(self) -> bool:
        return isinstance(self.body, (_Aligned, _Markdown))

    def add(self, matrix: np.ndarray, rows: Callable[[], list[list[str]]]) -> None:
        """A piece: its ``matrix`` for CSV and JSON, its human ``rows`` (made only if needed)."""
        if isinstance(self.body, _Json):
            self.body.rows(matrix)
        elif self.body is None:
            self.stream.writelines(_csv_rows(matrix))
        else:
            self.body.add(rows())

    def close(self, summary: Callable[[], str]) -> None:
        """End the output; a human format ends with ``summary()``."""
        if isinstance(self.body, _Json):
            self.body.close()
        elif isinstance(self.body, _Aligned):
            title = self.title if self.width is None else fitted(self.title, self.width)
            self.stream.write(f"{title}\n\n")
            self.body.write(self.stream)
        if self.human:
            self.stream.write(summary())


def write_report(
    stream: TextIO,
    params: Parameters,
    pieces: Iterable[Operation],
    fmt: str,
    title: str = "",
    stability: Callable[[Operation], Stability] | None = None,
    layout: Layout | None = None,
    motion: Iterable[Operation] | None = None,
) -> Totals:
    """Write the operation given as ``pieces`` (in time order) to ``stream`` in ``fmt``:
    table, csv, json or markdown, with the STABILITY_COLUMNS of ``stability(piece)`` where
    given. Each piece is reported and written before the next is computed, so memory does
    not grow with the number of samples. The summary (peaks, energies, limits, the lowest
    margin) is of ``motion``, the same operation finely sampled, where given, so that it does
    not depend on the samples printed; else of ``pieces``. Returns the totals, whose
    ``violations`` a caller may check (``--strict``). A table fits ``layout``
    (``excavator.io.layout``), where given."""
    columns, header = COLUMNS, _HEADER
    human = [*_REPORT_COLUMNS, _FLAGS_COLUMN]
    if stability is not None:
        columns, header = COLUMNS + STABILITY_COLUMNS, [*_HEADER[:-1], _MARGIN_HEADER, "flags"]
        human = [*_REPORT_COLUMNS, _MARGIN, _FLAGS_COLUMN]
    defaults = REPORT_DEFAULTS
    if {f"pressure{k}" for k in range(1, 5)} <= absent_columns(params):  # no pressures
        defaults = {width: tuple(g for g in d if g != "pressure") for width, d in defaults.items()}
    fit = None if layout is None else _Fit(human, defaults, layout)
    totals, writer = Totals(), _Writer(stream, fmt, columns, header, title, fit)
    totals.circuit = params.circuit is not None
    for op in pieces:
        report = Report.of(params, op, stability)
        writer.add(_matrix(report), partial(_human_rows, report))
        if motion is None:
            totals.add(report)
        del op, report  # free this piece before the next is computed
    for op in motion or ():
        totals.add(Report.of(params, op, stability))
    writer.close(partial(_summary, totals, fmt == "markdown", writer.width))
    return totals


def _summary(totals: Totals, markdown: bool, width: int | None = None) -> str:
    summary = (
        "Peaks and energies (push > 0 extends the cylinder, pull < 0 retracts it; "
        "p and Q on the working side)"
    )
    sub = "### " if markdown else ""
    margin = ""
    if totals.lowest_margin is not None:
        low, at = totals.lowest_margin
        margin = (
            f"Lowest stability margin: {low:.3f} m at t = {at:.3f} s (the centre of pressure's "
            "distance inside the support polygon).\n"
        )
    text = f"{margin}{_feasibility_text(totals.violations, totals.circuit)}"
    if width is not None:
        summary, text = fitted(summary, width), fitted(text, width)
    return (
        f"\n{sub}{summary}\n\n"
        f"{table_text(_SUMMARY_HEADER, _summary_rows(totals), markdown, width)}\n\n"
        f"{text}\n"
    )


def _simulation_matrix(sim: Simulation, margin: Stability | None) -> np.ndarray:
    columns = [sim.t, sim.q, sim.qd, sim.force, sim.error]
    absent = absent_columns(sim.plant.params)
    if margin is None:
        return _finite(np.column_stack(columns), SIMULATION_COLUMNS, absent)
    return _finite(
        np.column_stack([*columns, margin.cop, margin.margin]),
        SIMULATION_COLUMNS + STABILITY_COLUMNS,
        absent,
    )


_SIMULATION_HEADER = [
    "t [s]",
    *(f"{c} θ [deg]" for c in CYLINDERS),
    *(f"{c} F [kN]" for c in CYLINDERS),
    "error [mm]",
]
_SIMULATION_COLUMNS = [
    _T,
    *_group("q", "joint angle [deg]"),
    *_group("force", "cylinder force [kN]"),
    Column("error", "", "error [mm]"),
]
SIMULATION_DEFAULTS = {100: ("q", "force", "error", "margin"), 0: ("force", "error", "margin")}
"""The groups ``simulate`` shows by default: the joint angles too from 100 columns."""


def _simulation_rows(
    sim: Simulation, margin: Stability | None, first: int, every: int
) -> list[list[str]]:
    return [
        [
            f"{sim.t[i]:.3f}",
            *(f"{np.degrees(x):.3f}" for x in sim.q[i]),
            *(cell(f, 3, 1e-3) for f in sim.force[i]),
            f"{1e3 * sim.error[i]:.4f}",
            *([] if margin is None else [f"{margin.margin[i]:.3f}"]),
        ]
        for i in range(first, len(sim.t), every)
    ]


@dataclass
class SimulationTotals:
    """What a simulation's summary needs, gathered piece by piece: point 3's error at the
    start, its largest after 1 s (None before), at the end, and the last time (s)."""

    start: float = 0.0
    late: float | None = None
    end: float = 0.0
    t: float = 0.0
    samples: int = 0

    def add(self, sim: Simulation) -> None:
        if self.samples == 0:
            self.start = float(sim.error[0])
        late = sim.t >= 1.0
        if late.any():
            self.late = max(self.late or 0.0, float(sim.error[late].max()))
        self.end, self.t = float(sim.error[-1]), float(sim.t[-1])
        self.samples += len(sim.t)


def write_simulation(
    stream: TextIO,
    pieces: Iterable[Simulation],
    fmt: str,
    dt: float,
    title: str = "",
    summary: Callable[[SimulationTotals], str] | None = None,
    stability: Callable[[Operation], Stability] | None = None,
    layout: Layout | None = None,
) -> SimulationTotals:
    """Write a simulation given as ``pieces`` (in time order): CSV or JSON with
    SIMULATION_COLUMNS (s, rad, rad/s, N, m), and STABILITY_COLUMNS of
    ``stability(sim.operation())`` where given; or a table of every 50 ms with degrees, kN
    and mm, then ``summary(totals)``. Memory does not grow with the number of steps."""
    columns, header, human = SIMULATION_COLUMNS, _SIMULATION_HEADER, list(_SIMULATION_COLUMNS)
    if stability is not None:
        columns, header = SIMULATION_COLUMNS + STABILITY_COLUMNS, [*header, _MARGIN_HEADER]
        human.append(_MARGIN)
    fit = None if layout is None else _Fit(human, SIMULATION_DEFAULTS, layout)
    totals, writer = SimulationTotals(), _Writer(stream, fmt, columns, header, title, fit)
    every = max(1, round(0.05 / dt))
    for sim in pieces:
        margin = None if stability is None else stability(sim.operation())
        writer.add(
            _simulation_matrix(sim, margin),
            partial(_simulation_rows, sim, margin, (-totals.samples) % every, every),
        )
        totals.add(sim)
        del sim  # free this piece before the next is computed
    width = writer.width
    text = (lambda: fitted(summary(totals), width)) if summary and width else None
    writer.close(lambda: f"\n{text() if text else (summary(totals) if summary else '')}\n")
    return totals


_HYDRAULIC_HEADER = [
    "t [s]",
    *(f"{c} θ [deg]" for c in CYLINDERS),
    *(f"{c} pA/pB [MPa]" for c in CYLINDERS),
    *(f"{c} spool" for c in CYLINDERS),
    *(f"{c} F [kN]" for c in CYLINDERS),
    "pump [MPa]",
    "pump [L/min]",
    "error [mm]",
]
_HYDRAULIC_COLUMNS = [
    _T,
    *_group("q", "joint angle [deg]"),
    *_group("pressure", "chambers pA/pB [MPa]"),
    *_group("spool", "spool"),
    *_group("force", "cylinder force [kN]"),
    Column("pump", "pump", "[MPa]"),
    Column("pump", "pump", "[L/min]"),
    Column("error", "", "error [mm]"),
]
HYDRAULIC_DEFAULTS = {
    100: ("pressure", "pump", "error", "force"),
    0: ("force", "pump", "error"),
}
"""The groups ``simulate --actuation hydraulic`` shows by default."""


def _hydraulic_rows(table: np.ndarray, columns: tuple[str, ...], every: int) -> list[list[str]]:
    index = {name: i for i, name in enumerate(columns)}

    def row(r: np.ndarray) -> list[str]:
        def get(name: str) -> float:
            return float(r[index[name]])

        return [
            f"{get('t'):.3f}",
            *(f"{math.degrees(get(f'q{k}')):.2f}" for k in range(1, 5)),
            *(f"{get(f'pA{k}') / 1e6:.2f}/{get(f'pB{k}') / 1e6:.2f}" for k in range(1, 5)),
            *(f"{get(f'spool{k}'):+.2f}" for k in range(1, 5)),
            *(f"{get(f'force{k}') / 1e3:.2f}" for k in range(1, 5)),
            f"{get('pump_pressure') / 1e6:.2f}",
            f"{get('pump_flow') * _LITRES_PER_MINUTE:.1f}",
            f"{1e3 * get('error'):.2f}",
        ]

    return [row(table[i]) for i in range(0, len(table), every)]


def write_hydraulic(
    stream: TextIO,
    table: np.ndarray,
    columns: tuple[str, ...],
    fmt: str,
    dt: float,
    title: str,
    summary: str,
    layout: Layout | None = None,
) -> None:
    """Write a hydraulic simulation's ``table`` (rows of ``columns``, SI): CSV or JSON with
    every column, or a table of every 50 ms (degrees, MPa, kN, L/min, mm) then ``summary``,
    fitted to ``layout`` where given."""
    fit = None if layout is None else _Fit(_HYDRAULIC_COLUMNS, HYDRAULIC_DEFAULTS, layout)
    writer = _Writer(stream, fmt, columns, _HYDRAULIC_HEADER, title, fit)
    every = max(1, round(0.05 / dt))
    block = every * max(1, _BLOCK // every)  # whole 50 ms strides per block
    for start in range(0, len(table), block):
        piece = _finite(table[start : start + block], columns)
        writer.add(piece, partial(_hydraulic_rows, piece, columns, every))
    width = writer.width
    writer.close(lambda: f"\n{fitted(summary, width) if width else summary}\n")


_ELECTRIC_HEADER = [
    "t [s]",
    *(f"{c} θ [deg]" for c in CYLINDERS),
    *(f"{c} T [N m]" for c in CYLINDERS),
    *(f"{c} ω [rad/s]" for c in CYLINDERS),
    *(f"{c} F [kN]" for c in CYLINDERS),
    "battery [kW]",
    "SOC [%]",
    "error [mm]",
    "flags",
]
_ELECTRIC_COLUMNS = [
    _T,
    *_group("q", "joint angle [deg]"),
    *_group("torque", "motor torque [N m]"),
    *_group("speed", "motor speed [rad/s]"),
    *_group("force", "rod force [kN]"),
    Column("battery", "battery", "[kW]"),
    Column("battery", "battery", "SOC [%]"),
    Column("error", "", "error [mm]"),
    _FLAGS_COLUMN,
]
ELECTRIC_DEFAULTS = {
    100: ("torque", "speed", "battery", "error", "flags"),
    0: ("torque", "battery", "error", "flags"),
}
"""The groups ``simulate --actuation electric`` shows by default."""


def _electric_rows(table: np.ndarray, columns: tuple[str, ...], every: int) -> list[list[str]]:
    index = {name: i for i, name in enumerate(columns)}

    def row(r: np.ndarray) -> list[str]:
        def get(name: str) -> float:
            return float(r[index[name]])

        flags = [
            f"{c}:{flag}"
            for flag in ("limit", "overspeed")
            for k, c in enumerate(CYLINDERS, start=1)
            if get(f"motor_{flag}{k}") > 0
        ]
        return [
            f"{get('t'):.3f}",
            *(f"{math.degrees(get(f'q{k}')):.2f}" for k in range(1, 5)),
            *(cell(get(f"motor_torque{k}"), 2) for k in range(1, 5)),
            *(cell(get(f"motor_speed{k}"), 1) for k in range(1, 5)),
            *(cell(get(f"force{k}"), 2, 1e-3) for k in range(1, 5)),
            f"{get('battery_power') / 1e3:.3f}",
            f"{100 * get('battery_soc'):.4f}",
            f"{1e3 * get('error'):.2f}",
            " ".join(flags) or "-",
        ]

    return [row(table[i]) for i in range(0, len(table), every)]


def write_electric(
    stream: TextIO,
    pieces: Iterable[np.ndarray],
    columns: tuple[str, ...],
    absent: frozenset[str],
    fmt: str,
    dt: float,
    title: str,
    summary: Callable[[], str],
    layout: Layout | None = None,
) -> None:
    """Write an electric simulation given as ``pieces`` (rows of ``columns``, SI, in time
    order): CSV or JSON with every column, the ``absent`` ones empty, or a table of every
    50 ms (degrees, N m, rad/s, kN, kW, %, mm) then ``summary()``, fitted to ``layout``."""
    fit = None if layout is None else _Fit(_ELECTRIC_COLUMNS, ELECTRIC_DEFAULTS, layout)
    writer = _Writer(stream, fmt, columns, _ELECTRIC_HEADER, title, fit)
    every, seen = max(1, round(0.05 / dt)), 0
    for piece in pieces:
        piece = _finite(piece, columns, absent)
        first = (-seen) % every
        writer.add(piece, partial(_electric_rows, piece[first:], columns, every))
        seen += len(piece)
    width = writer.width
    writer.close(lambda: f"\n{fitted(summary(), width) if width else summary()}\n")
