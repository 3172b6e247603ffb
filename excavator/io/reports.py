"""The reports of the commands: each turns a result into the text of one output format
(the human table, CSV, JSON or markdown). The command line only chooses and writes them."""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from excavator.hydraulics.cylinders import CYLINDERS

if TYPE_CHECKING:
    import numpy as np

    from excavator.analysis.digging import DiggingForces
    from excavator.analysis.envelope import EnvelopeExtremes
    from excavator.analysis.ranges import WorkingRanges
    from excavator.dynamics.model import ExcavatorModel
    from excavator.io.tables import SimulationTotals
    from excavator.machine.catalogue import ShippedMachine
    from excavator.machine.parameters import Parameters
    from excavator.machine.payload import BucketLoad

__all__ = [
    "SLEW_COLUMNS",
    "batch_report",
    "digging_report",
    "envelope_report",
    "evaluation_report",
    "hydraulic_summary",
    "identification_lines",
    "ledger_report",
    "payload_report",
    "simulation_summary",
    "slew_report",
    "tip_force_report",
    "trajectory_csv",
    "weighing_report",
]


def _json(record: Any) -> str:
    return json.dumps(record, indent=1) + "\n"


def machines_report(machines: Sequence[ShippedMachine], fmt: str) -> str:
    """``excavator machines``: each shipped machine, its files, source and what it lacks."""
    if fmt == "json":
        return _json(
            [
                {
                    "name": m.name,
                    "files": list(m.files),
                    "summary": m.summary,
                    "source": m.source,
                    "lacks": m.lacks,
                }
                for m in machines
            ]
        )
    lines = ["Shipped machines (--machine NAME; the first is the default)"]
    for m in machines:
        lines += [
            "",
            f"{m.name}: {m.summary}",
            f"Files: {', '.join(m.files)} (in urdf/).",
            f"Source: {m.source}.",
            f"Lacks: {m.lacks}.",
        ]
    return "\n".join(lines) + "\n"


def ranges_report(ranges: WorkingRanges, name: str, fmt: str) -> str:
    """``excavator ranges``: the working ranges and the poses that reach them."""
    import numpy as np

    from excavator.analysis.ranges import RANGE_NAMES

    values = {key: getattr(ranges, key) for key in RANGE_NAMES}
    if fmt == "json":
        return _json(
            {
                "file": name,
                "from": ranges.origin,
                "ground_m": ranges.ground,
                **{f"{key}_m": value for key, value in values.items()},
                "poses_deg": {k: np.degrees(q).round(3).tolist() for k, q in ranges.poses.items()},
            }
        )
    lines = [
        f"Working ranges of {name} within its joint limits: the tooth tip in the side view; "
        f"distances from the {ranges.origin}, the ground {-ranges.ground:.3f} m below the boom "
        "foot",
        "",
        f"{'':30}  {'[m]':>6}  {'boom [deg]':>10}  {'stick [deg]':>11}  {'bucket [deg]':>12}",
    ]
    for key, title in RANGE_NAMES.items():
        q = np.round(np.degrees(ranges.poses[key]), 1) + 0.0  # + 0.0: no "-0.0"
        lines.append(f"{title:30}  {values[key]:6.3f}  {q[1]:10.1f}  {q[2]:11.1f}  {q[3]:12.1f}")
    return "\n".join(lines) + "\n"


def digging_report(params: Parameters, forces: DiggingForces, fmt: str) -> str:
    """``excavator digging-forces``: the ISO 6015 breakout and tear-out, and their curves."""
    summary = forces.as_dict()
    if fmt == "json":
        return _json(summary)
    lines = [
        f"Digging forces at {forces.limit} (ISO 6015 style, force at the tooth tip)",
        f"  bucket breakout  {forces.bucket_breakout / 1e3:7.2f} kN at bucket angle "
        f"{summary['bucket_breakout_angle']:.1f} deg",
        f"  arm tear-out     {forces.arm_tearout / 1e3:7.2f} kN at stick angle "
        f"{summary['arm_tearout_angle']:.1f} deg (bucket in line with the stick)",
        "",
        "bucket θ4 [deg]  breakout [kN]    stick θ3 [deg]  tear-out [kN]",
    ]
    step = max(1, len(forces.bucket_angle) // 12)
    for i in range(0, len(forces.bucket_angle), step):
        lines.append(
            f"{math.degrees(forces.bucket_angle[i]):15.1f}  "
            f"{forces.breakout[i] / 1e3:13.2f}    "
            f"{math.degrees(forces.stick_angle[i]):14.1f}  "
            f"{forces.tearout[i] / 1e3:13.2f}"
        )
    return "\n".join(lines) + "\n"


def envelope_report(result: EnvelopeExtremes, payload_mass: float, fmt: str) -> str:
    """``excavator envelope``: each cylinder's worst static push and pull, and their poses."""
    rows: list[dict[str, Any]] = []
    for k, name in enumerate(CYLINDERS[1:], start=1):
        for kind, force, q in (
            ("push", result.push[k], result.push_q[k]),
            ("pull", result.pull[k], result.pull_q[k]),
        ):
            if (force > 0) == (kind == "push") and force != 0:
                rows.append(
                    {
                        "cylinder": name,
                        "kind": kind,
                        "force": float(force),
                        "q": [math.degrees(x) for x in q],
                    }
                )
    if fmt == "json":
        return _json({"poses": result.poses, "worst": rows})
    lines = [
        f"Static cylinder forces (gravity and payload {payload_mass:.2f} kg) over "
        f"{result.poses} poses within the joint limits, swing at 0 (gravity is along the "
        "swing axis: the swing cylinder carries no static force)",
        "",
        "cylinder  worst      F [kN]   θ2 [deg]  θ3 [deg]  θ4 [deg]",
    ]
    lines += [
        f"{r['cylinder']:8}  {r['kind']:5}  {r['force'] / 1e3:9.3f}  "
        f"{r['q'][1]:9.2f} {r['q'][2]:9.2f} {r['q'][3]:9.2f}"
        for r in rows
    ]
    return "\n".join(lines) + "\n"


def payload_report(load: BucketLoad, fmt: str) -> str:
    """``excavator payload``: the rated bucket load by eqs. 30-31."""
    if fmt == "json":
        return _json(load.as_dict())
    name = {"sae": "SAE J296 (1:1 repose)", "cece": "CECE (1:2 repose)"}[load.standard]
    return (
        f"Bucket load by {name}, soil {load.soil_density:g} kg/m^3\n"
        f"  struck volume V_s (eq. 30)  {load.struck_volume:.4f} m^3\n"
        f"  excess volume V_e (eq. 31)  {load.excess_volume:.4f} m^3\n"
        f"  heaped volume V_h           {load.heaped_volume:.4f} m^3\n"
        f"  mass m_C                    {load.mass:.2f} kg\n"
    )


def simulation_summary(started: float) -> Callable[[SimulationTotals], str]:
    """The summary line of ``excavator simulate``: point 3's errors and the speed of a run
    started at ``started`` (``time.perf_counter``)."""
    import time

    def summary(totals: SimulationTotals) -> str:
        wall = max(time.perf_counter() - started, 1e-9)
        late = "" if totals.late is None else f"{1e3 * totals.late:.4f} mm at most after 1 s, "
        return (
            f"point-3 error: {1e3 * totals.start:.2f} mm at start, {late}"
            f"{1e3 * totals.end:.4f} mm at the end. Simulated {totals.t:g} s in "
            f"{wall:.2f} s ({totals.t / wall:.2f} simulated seconds per wall second)."
        )

    return summary


def _pump_summary(sim: Any, circuit: Any, book: Any) -> str:
    """The pump's line of the hydraulic summary: a load-sensing pump's saturation, or an open
    centre's share of the pump's energy that its bypass throttled to tank."""
    if circuit.open_centre:
        bypass = book.lines["open-centre bypass"] / (book.shaft * circuit.pump_efficiency)
        return (
            f"pump: fixed, {circuit.pump_flow * 6e4:.1f} L/min, peak "
            f"{sim.column('pump_pressure').max() / 1e6:.2f} MPa; the open centre's bypass took "
            f"{100 * bypass:.0f} % of its energy (the flow the valves did not take)"
        )
    return (
        f"pump: peak {sim.column('pump_flow').max() * 6e4:.1f} of "
        f"{circuit.pump_flow * 6e4:.1f} L/min, saturated "
        f"{100 * sim.column('pump_saturated').mean():.0f} % of the time (the valves then get "
        "a share of their demand, and the arm lags)"
    )


def hydraulic_summary(sim: Any, model: ExcavatorModel, wall: float) -> str:
    """The summary of ``excavator simulate --actuation hydraulic``: peak pressures and forces,
    the pump, point 3's error, the flags and the energy; ``wall`` the run's wall time, s."""
    import numpy as np

    from excavator.analysis.actuation import ledger
    from excavator.hydraulics.circuit import circuit_of

    circuit = circuit_of(model.params)
    book = ledger(sim, circuit.pump_efficiency)
    t = sim.column("t")
    late = t >= min(1.0, t[-1])
    lines = [
        "peak pressure A/B [MPa]: "
        + ", ".join(
            f"{name} {sim.column(f'pA{k}').max() / 1e6:.2f}/{sim.column(f'pB{k}').max() / 1e6:.2f}"
            for k, name in enumerate(CYLINDERS, start=1)
        ),
        "peak |F| [kN]: "
        + ", ".join(
            f"{name} {np.abs(sim.column(f'force{k}')).max() / 1e3:.2f}"
            for k, name in enumerate(CYLINDERS, start=1)
        ),
        _pump_summary(sim, circuit, book),
        f"point-3 error after {t[late][0]:g} s: max {1e3 * sim.column('error')[late].max():.1f} mm",
        "flagged samples: "
        + ", ".join(
            f"{what} {int(sum(sim.column(f'{flag}{k}').sum() for k in range(1, 5)))}"
            for what, flag in (
                ("relief open", "relief"),
                ("end stop", "end_stop"),
                ("cavitation", "cavitation"),
            )
        ),
        f"energy: pump shaft {book.shaft / 1e3:.2f} kJ, efficiency {100 * book.efficiency:.1f} %, "
        f"boom lowering gave back {book.recoverable / 1e3:.2f} kJ (recoverable), ledger closes "
        f"to {abs(book.closure):.1e} (excavator energy: every line)",
        f"{t[-1] / wall:.1f} simulated s per wall s",
    ]
    return "\n".join(lines)


def ledger_report(book: Any, cycles: list[Any], head: str, fmt: str) -> str:
    """``excavator energy``: the hydraulic energy ledger, whole and per cycle."""
    if fmt == "json":
        return _json(
            {
                "shaft_J": book.shaft,
                "lines_J": book.lines,
                "recoverable_boom_lowering_J": book.recoverable,
                "efficiency": book.efficiency,
                "closure": book.closure,
                "cycles": [
                    {"shaft_J": c.shaft, "efficiency": c.efficiency, "recoverable_J": c.recoverable}
                    for c in cycles
                ],
            }
        )
    width = max(map(len, book.lines))
    rows = [f"{'line':<{width}}  {'energy [J]':>11}  {'of shaft':>8}"]
    rows += [
        f"{name:<{width}}  {value:11.1f}  {100 * value / book.shaft:7.2f} %"
        for name, value in book.lines.items()
    ]
    total = sum(book.lines.values())
    rows += [
        f"{'sum of the lines':<{width}}  {total:11.1f}  {100 * total / book.shaft:7.2f} %",
        f"{'pump shaft':<{width}}  {book.shaft:11.1f}  {100.0:7.2f} %",
        "",
        f"The ledger closes to {abs(book.closure):.1e} of the shaft energy. Efficiency (positive "
        f"work on the arm over shaft energy): {100 * book.efficiency:.1f} %. Boom lowering "
        f"gave back {book.recoverable:.1f} J that a recovery circuit could store.",
    ]
    if len(cycles) > 1:
        rows += ["", "per cycle of the move (3 s): shaft [J], efficiency, boom lowering [J]"]
        rows += [
            f"  cycle {k}: {c.shaft:9.1f}  {100 * c.efficiency:5.1f} %  {c.recoverable:8.1f}"
            for k, c in enumerate(cycles, start=1)
        ]
    return head + "\n\n" + "\n".join(rows) + "\n"


def batch_report(summary: dict[str, Any], title: str, fmt: str) -> str:
    """``excavator simulate --batch``: the distribution of the runs' errors and peak forces."""
    if fmt == "json":
        return _json(summary)
    error = summary["error_after_1s_m"]
    peaks = summary["peak_force_N"]
    lines = [
        title,
        "",
        "point-3 error, worst after 1 s: median {:.4f} mm, 95 % {:.4f} mm, max {:.4f} mm".format(
            *(1e3 * error[k] for k in ("median", "p95", "max"))
        ),
        "peak |F| over all runs [kN]: " + ", ".join(f"{c} {f / 1e3:.3f}" for c, f in peaks.items()),
    ]
    return "\n".join(lines) + "\n"


SLEW_COLUMNS = ("t", "slew", "slew_rate", "cop_x", "cop_z", "stability_margin", "static_margin")
"""The columns of ``excavator slew --format csv``: s, rad, rad/s, m (cop in frame I)."""


def slew_report(title: str, run: Any, fmt: str) -> str:
    """``excavator slew``: the slew's stability margins over time, moving and at rest."""
    import numpy as np

    table = np.column_stack(
        [run.t, run.angle, run.rate, run.moving.cop, run.moving.margin, run.still.margin]
    )
    if fmt == "json":
        return _json([dict(zip(SLEW_COLUMNS, map(float, r), strict=True)) for r in table])
    if fmt == "csv":
        lines = [",".join(SLEW_COLUMNS), *(",".join(f"{x:.12g}" for x in r) for r in table)]
        return "\n".join(lines) + "\n"
    low = int(np.argmin(run.moving.margin))
    return _slew_table(title, run, low, float(run.still.margin.min()))


def _slew_table(title: str, run: Any, low: int, still: float) -> str:
    lines = [
        *title.split("\n"),
        "",
        "t [s]  slew [deg]  rate [deg/s]  margin [m]  at rest [m]",
    ]
    for i in range(0, len(run.t), 15):
        lines.append(
            f"{run.t[i]:5.2f}  {math.degrees(run.angle[i]):10.1f}  "
            f"{math.degrees(run.rate[i]):12.1f}  {run.moving.margin[i]:10.3f}  "
            f"{run.still.margin[i]:11.3f}"
        )
    margin = float(run.moving.margin[low])
    lines += [
        "",
        f"Lowest margin: {margin:.3f} m at t = {run.t[low]:.2f} s "
        f"(slew {math.degrees(run.angle[low]):.1f} deg),",
        f"against {still:.3f} m, the lowest at rest: the slew takes "
        f"{(still - margin) / still:.0%} of it.",
    ]
    return "\n".join(lines) + "\n"


def trajectory_csv(t: np.ndarray, q: np.ndarray) -> str:
    """A joint-form trajectory file: ``t,q1,q2,q3,q4`` in s and rad, exact to the last digit."""
    lines = ["t,q1,q2,q3,q4"] + [
        ",".join(repr(float(v)) for v in (ti, *qi)) for ti, qi in zip(t, q, strict=True)
    ]
    return "\n".join(lines) + "\n"


def weighing_report(name: str, cycles: list[dict[str, Any]], fmt: str) -> str:
    """``excavator weigh``: the payload of each cycle of the log ``name``."""
    if fmt == "json":
        return _json(cycles)
    lines = [
        f"Payload per cycle of {name} (full dynamics; quasistatic: boom torque alone)",
        "",
        "cycle  start [s]  payload [kg]      quasistatic [kg]",
    ]
    lines += [
        f"{c['cycle']:5d}  {c['t_start_s']:9.2f}  {c['payload_kg']:7.2f} "
        f"± {c['standard_error_kg']:.2f}  {c['quasistatic_kg']:10.2f}"
        for c in cycles
    ]
    return "\n".join(lines) + "\n"


def tip_force_report(table: np.ndarray, fmt: str) -> str:
    """``excavator tip-force``: t, the force on the teeth (N, frame I) and whether it is trusted."""
    names = ("t", "fx", "fy", "fz", "trusted")
    if fmt == "json":
        rows = [dict(zip(names, map(float, row), strict=True)) for row in table]
        return json.dumps(rows) + "\n"
    lines = [",".join(names)] + [",".join(repr(float(v)) for v in row) for row in table]
    return "\n".join(lines) + "\n"


def evaluation_report(
    weighing: dict[str, Any] | None,
    tip: dict[str, Any] | None,
    fitting: dict[str, Any] | None,
    cycles: int,
    seed: int,
    spread: float,
    fmt: str,
) -> str:
    """``excavator evaluate``: weighing over noise, the tooth force and the identification,
    each where it was run (None: left out by ``--only``)."""
    if fmt == "json":
        records = {"weighing": weighing, "tip_force": tip, "identification": fitting}
        return _json({k: v for k, v in records.items() if v is not None})
    paragraphs = []
    if weighing is not None:
        paragraphs.append(_weighing_lines(weighing, cycles, seed, spread))
    if tip is not None:
        paragraphs.append(
            [
                f"Tooth force, {tip['cycles']} cycles with a known dig profile, smoothed over "
                f"{tip['window_s']:g} s: RMS magnitude error {tip['rms_magnitude_N']:.0f} N "
                f"({tip['rms_magnitude_percent']:.2f} % of the {tip['breakout_N'] / 1e3:.1f} kN "
                f"breakout), largest direction error {tip['max_direction_deg']:.1f} deg where "
                "the force exceeds 20 % of breakout",
            ]
        )
    if fitting is not None:
        paragraphs.append(identification_lines(fitting))
    return "\n\n".join("\n".join(lines) for lines in paragraphs) + "\n"


def _weighing_lines(weighing: dict[str, Any], cycles: int, seed: int, spread: float) -> list[str]:
    lines = [
        f"Onboard weighing, {cycles} synthetic cycles (seed {seed}), payloads from "
        f"empty to 120 % of rated {weighing['rated_kg']:.2f} kg, fitted on "
        f"{weighing['calibration_cycles']} calibration cycles in {weighing['fit_seconds']:.2f} s; "
        f"the logs' machine has its links' masses and inertias up to {100 * spread:.0f} % "
        "off the parameter file's, which is all the estimators know",
        "",
        "pressure noise [% of 35 MPa]  RMS error [kg]  [% of rated]  quasistatic [% of rated]",
    ]
    return lines + [
        f"{100 * row['noise']:28.2f}  {row['rms_kg']:14.3f}  {row['rms_percent']:12.2f}  "
        f"{row['quasistatic_percent']:24.2f}"
        for row in weighing["noise_sweep"]
    ]


def identification_lines(fitting: dict[str, Any]) -> list[str]:
    """``evaluate``'s paragraph on the identification record of ``evaluate_identification``."""

    def forces(key: str) -> str:
        return ", ".join(f"{k} {v:.1f} %" for k, v in fitting[key].items())

    largest = fitting["largest_error_percent"]
    worst = "" if largest is None else f" (largest error {largest:.1f} %)"
    return [
        f"Identification from {fitting['logged_seconds']:.0f} s of the designed excitation "
        f"(regressor condition {fitting['excitation_condition']:.3g}), least squares in "
        f"{fitting['fit_seconds']:.2f} s, consistent in {fitting['consistent_fit_seconds']:.2f} "
        f"s: {fitting['base_parameters']} base parameters, {fitting['well_determined']} of the "
        f"links' with a standard error under 1 %, {fitting['within_two_percent']} of them within "
        f"2 % of the truth{worst}; the held-out move's cylinder forces, RMS error of peak: "
        f"consistent fit {forces('force_rms_percent_of_peak')}; least squares "
        f"{forces('least_squares_force_rms_percent_of_peak')}",
    ]
