"""A dig-and-dump cycle as text: a table by phase and one over time, or CSV and JSON.

CSV and JSON columns (SI units): t, phase (its name), q1-q4 (rad), slew (rad), force1-4 (N),
pressure1-4 (Pa, working side), tip_fx, tip_fy (N in frame I, the soil's force on the
teeth), depth (m), payload (kg). The table and Markdown give, per phase, its times, each
cylinder's peak force (kN) and pressure (MPa), the peak tip force, the payload at its end, the
energy the cylinders deliver (kJ) and the limits broken; then the same every 0.25 s; then the
cycle time, the soil moved and the specific energy per bank cubic metre.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from excavator.analysis.cycle import PHASES, SETTLED, Cycle, ElectricCycle, HydraulicCycle
from excavator.analysis.feasibility import Feasibility, feasibility
from excavator.hydraulics.circuit import Duty, duty
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.io.layout import fitted
from excavator.io.tables import cell, table_text
from excavator.machine.parameters import Parameters

__all__ = [
    "CYCLE_COLUMNS",
    "CycleSummary",
    "cycle_summary",
    "cycle_text",
    "electric_cycle_text",
    "hydraulic_cycle_text",
]

CYCLE_COLUMNS = (
    "t",
    "phase",
    *(f"q{k}" for k in range(1, 5)),
    "slew",
    *(f"force{k}" for k in range(1, 5)),
    *(f"pressure{k}" for k in range(1, 5)),
    "tip_fx",
    "tip_fy",
    "depth",
    "payload",
)
_KINDS = ("stroke", "relief", "toggle")


@dataclass(frozen=True)
class CycleSummary:
    """What a cycle costs: its ``time`` (s), the bank ``volume`` (m^3) it dumps, the energy
    its cylinders deliver (``energy``, J, the positive part of F dl/dt summed), ``specific``
    energy (J per bank m^3), the peak tip force (N) and each cylinder's peak pressure (Pa)."""

    time: float
    volume: float
    energy: float
    specific: float
    peak_tip_force: float
    peak_pressure: np.ndarray


def _delivered(cycle: Cycle, mask: np.ndarray) -> float:
    op = cycle.operation
    power = np.maximum(op.force * op.rate, 0.0)[mask].sum(axis=1)
    return float(np.trapezoid(power, cycle.t[mask])) if mask.sum() > 1 else 0.0


def cycle_summary(cycle: Cycle, load: Duty, density: float) -> CycleSummary:
    """The summary of ``cycle`` with its circuit ``load``, for a soil of ``density`` (kg/m^3,
    in place)."""
    volume = float(cycle.payload.max()) / density
    energy = _delivered(cycle, np.ones(len(cycle.t), bool))
    return CycleSummary(
        float(cycle.t[-1]),
        volume,
        energy,
        energy / volume if volume > 0 else float("nan"),
        float(np.linalg.norm(cycle.tip_force, axis=1).max()),
        load.pressure.max(axis=0),
    )


def _broken(flags: Feasibility, mask: np.ndarray) -> str:
    names = [
        f"{CYLINDERS[k]}:{kind}"
        for kind in _KINDS
        for k in range(4)
        if (getattr(flags, kind)[mask, k] > 0).any()
    ]
    return " ".join(names) or "-"


def _phase_rows(cycle: Cycle, load: Duty, flags: Feasibility) -> list[list[str]]:
    rows = []
    for j, name in enumerate(PHASES):
        k = cycle.phase == j
        if not k.any():
            continue
        rows.append(
            [
                name,
                f"{cycle.t[k][0]:.2f}-{cycle.t[k][-1]:.2f}",
                *(f"{x / 1e3:.2f}" for x in np.abs(cycle.operation.force[k]).max(axis=0)),
                *(cell(x, 1, 1e-6) for x in load.pressure[k].max(axis=0)),
                f"{np.linalg.norm(cycle.tip_force[k], axis=1).max() / 1e3:.2f}",
                f"{cycle.payload[k][-1]:.1f}",
                f"{_delivered(cycle, k) / 1e3:.2f}",
                _broken(flags, k),
            ]
        )
    return rows


def _time_rows(cycle: Cycle, load: Duty, every: float = 0.25) -> list[list[str]]:
    keep = np.unique(np.searchsorted(cycle.t, np.arange(0.0, cycle.t[-1] + 1e-9, every)))
    return [
        [
            f"{cycle.t[i]:.2f}",
            PHASES[int(cycle.phase[i])],
            *(f"{x / 1e3:.2f}" for x in cycle.operation.force[i]),
            *(cell(x, 1, 1e-6) for x in load.pressure[i]),
            f"{np.linalg.norm(cycle.tip_force[i]) / 1e3:.2f}",
            f"{cycle.payload[i]:.1f}",
        ]
        for i in keep[keep < len(cycle.t)]
    ]


def cycle_text(
    cycle: Cycle,
    params: Parameters,
    density: float,
    fmt: str,
    title: str,
    width: int | None = None,
) -> str:
    """The cycle in ``fmt`` (table, markdown, csv or json), soil of ``density`` (kg/m^3); a
    table wider than ``width`` wraps its columns, its text wraps too."""
    load = duty(params, cycle.operation.force, cycle.operation.rate)
    if fmt in ("csv", "json"):
        matrix = np.column_stack(
            [
                cycle.t,
                cycle.q,
                cycle.slew,
                cycle.operation.force,
                load.pressure,
                cycle.tip_force[:, :2],
                cycle.depth,
                cycle.payload,
            ]
        )
        names = [PHASES[int(j)] for j in cycle.phase]
        if fmt == "json":
            rows = [
                {"t": row[0], "phase": name, **dict(zip(CYCLE_COLUMNS[2:], row[1:], strict=True))}
                for row, name in zip(matrix.tolist(), names, strict=True)
            ]
            return json.dumps(rows, indent=1) + "\n"
        lines = [",".join(CYCLE_COLUMNS)]
        lines += [
            ",".join([f"{row[0]:.12g}", name, *(f"{x:.12g}" for x in row[1:])])
            for row, name in zip(matrix, names, strict=True)
        ]
        return "\n".join(lines) + "\n"
    markdown = fmt == "markdown"
    flags = feasibility(params, cycle.operation, load)
    summary = cycle_summary(cycle, load, density)
    phase_header = [
        "phase",
        "t [s]",
        *(f"{c} F [kN]" for c in CYLINDERS),
        *(f"{c} p [MPa]" for c in CYLINDERS),
        "tip F [kN]",
        "payload [kg]",
        "energy [kJ]",
        "limits broken",
    ]
    time_header = [
        "t [s]",
        "phase",
        *(f"{c} F [kN]" for c in CYLINDERS),
        *(f"{c} p [MPa]" for c in CYLINDERS),
        "tip F [kN]",
        "payload [kg]",
    ]
    head = "### " if markdown else ""
    fit = None if markdown else width
    phases = table_text(phase_header, _phase_rows(cycle, load, flags), markdown, fit)
    times = table_text(time_header, _time_rows(cycle, load), markdown, fit)
    text = (
        f"Cycle time {summary.time:.2f} s; soil moved {summary.volume:.4f} bank m^3 "
        f"({cycle.payload.max():.1f} kg); the cylinders deliver {summary.energy / 1e3:.2f} kJ: "
        f"specific energy {summary.specific / 1e3:.1f} kJ per bank m^3.\n"
        f"Peak tip force {summary.peak_tip_force / 1e3:.2f} kN; peak pressures "
        + ", ".join(
            f"{c} {cell(p, 1, 1e-6)}" for c, p in zip(CYLINDERS, summary.peak_pressure, strict=True)
        )
        + " MPa."
    )
    if fit is not None:
        title, text = fitted(title, fit), fitted(text, fit)
    return (
        f"{'## ' if markdown else ''}{title}\n\n{head}By phase (peaks; energy the cylinders "
        f"deliver)\n\n{phases}\n\n{head}Every 0.25 s\n\n{times}\n\n{text}\n"
    )


def hydraulic_cycle_text(
    run: HydraulicCycle, cycle: Cycle, density: float, markdown: bool, width: int | None = None
) -> str:
    """The cycle on the hydraulics: by phase, the pump's shaft energy, the share of the time
    the pump is saturated and point 3's largest lag; then the cycle time and the pump's
    energy per bank cubic metre."""
    sim, n = run.sim, len(cycle.t)
    error, saturated = sim.column("error"), sim.column("pump_saturated")
    rows = []
    for j, name in enumerate(PHASES):
        k = np.nonzero(cycle.phase == j)[0]
        rows.append(
            [
                name,
                f"{run.shaft[name] / 1e3:.2f}",
                f"{saturated[k].mean():.0%}",
                f"{1e3 * error[k].max():.0f}",
            ]
        )
    tail = slice(n - 1, len(error))
    rows.append(
        [
            "settle",
            f"{run.shaft['settle'] / 1e3:.2f}",
            f"{saturated[tail].mean():.0%}",
            f"{1e3 * error[tail].max():.0f}",
        ]
    )
    header = ["phase", "pump shaft energy [kJ]", "pump saturated", "point 3 behind [mm]"]
    intro = "On the hydraulics (the valve controller tracks the cycle"
    tracked = _Tracked(header, rows, run.time, sum(run.shaft.values()), "The pump's shaft energy")
    return _tracked_text(tracked, intro, float(cycle.payload.max()) / density, markdown, width)


@dataclass(frozen=True)
class _Tracked:
    """A cycle tracked on actuators, for its text: the phases' table (``header``, ``rows``),
    the ``time`` it settles (s, or nan), its ``total`` energy (J) and what that is."""

    header: list[str]
    rows: list[list[str]]
    time: float
    total: float
    what: str


def _tracked_text(
    tracked: _Tracked, intro: str, volume: float, markdown: bool, width: int | None
) -> str:
    """The section of a tracked cycle: ``intro``, the table, the cycle time and the energy
    per bank cubic metre of ``volume``."""
    finished = (
        f"the arm is within {1e3 * SETTLED:.0f} mm of the cycle's end at {tracked.time:.2f} s"
        if np.isfinite(tracked.time)
        else "the arm does not reach the cycle's end in the time allowed"
    )
    head = "### " if markdown else ""
    fit = None if markdown else width
    intro = f"{intro}; the soil's force and the payload as above)"
    text = (
        f"Cycle time: {finished}. {tracked.what} {tracked.total / 1e3:.2f} kJ: "
        f"{tracked.total / volume / 1e3:.1f} kJ per bank m^3."
    )
    if fit is not None:
        intro, text = fitted(intro, fit), fitted(text, fit)
    table = table_text(tracked.header, tracked.rows, markdown, fit)
    return f"\n{head}{intro}\n\n{table}\n\n{text}\n"


def electric_cycle_text(
    run: ElectricCycle, cycle: Cycle, density: float, markdown: bool, width: int | None = None
) -> str:
    """The cycle on electric actuators: by phase, the battery's energy, point 3's largest
    lag and the motors at a limit; then the cycle time and the energy per bank cubic
    metre."""
    error = np.concatenate([p.error for p in run.pieces])
    flags = np.concatenate([p.limited + p.overspeed for p in run.pieces]) > 0
    n, rows = len(cycle.t), []
    for j, name in enumerate((*PHASES, "settle")):
        k = np.nonzero(cycle.phase == j)[0] if j < len(PHASES) else np.arange(n - 1, len(error))
        limited = [c for i, c in enumerate(CYLINDERS) if flags[k, i].any()]
        rows.append(
            [
                name,
                f"{run.battery[name] / 1e3:.2f}",
                f"{1e3 * error[k].max():.0f}",
                ", ".join(limited) or "-",
            ]
        )
    header = ["phase", "battery energy [kJ]", "point 3 behind [mm]", "motors at a limit"]
    intro = "On electric actuators (the computed-torque controller tracks the cycle"
    tracked = _Tracked(header, rows, run.time, sum(run.battery.values()), "The battery's energy")
    return _tracked_text(tracked, intro, float(cycle.payload.max()) / density, markdown, width)
