"""``excavator compare``: hydraulic and electric actuation on one machine and one motion
(``excavator.analysis.comparison``), each cycle's energy from its source, where it went, the
peak power and the hours a battery gives."""

from __future__ import annotations

import argparse
import json
from functools import partial
from typing import TYPE_CHECKING, Any

from excavator.cli import options
from excavator.cli.common import machine_model, need_engine, say, write_text
from excavator.cli.registry import Command, Failures

if TYPE_CHECKING:
    from excavator.dynamics.model import ExcavatorModel
    from excavator.io.output import Outputs

__all__ = ["COMMANDS"]

PUMP_DRIVE = 0.90
"""Battery to pump shaft of an electric motor and its inverter driving the hydraulic
machine's pump, for its hours per charge: an assumption (no figure reached from here)."""


def _arguments(parser: argparse.ArgumentParser) -> None:
    options.motor(
        parser,
        "the shipped machine whose electric section (motor, screw, battery) sizes the "
        "electric actuators (default: exact)",
    )
    parser.add_argument(
        "--period",
        metavar="S",
        type=options.period_seconds,
        help="the move's period (default: the shortest the circuit follows, by bisection)",
    )
    parser.add_argument(
        "--cycle-factor",
        metavar="F",
        type=options.number(lambda x: 1 <= x <= 20, "a factor from 1 to 20"),
        help="the dig-and-dump cycle's durations times F (default: the least the circuit "
        "follows, by bisection)",
    )
    parser.add_argument(
        "--dt", metavar="S", type=options.step, default=1e-3, help="control step (default: 0.001)"
    )
    options.formats(parser, "table", "json")
    options.output(parser)


def _follows(model: ExcavatorModel, dt: float, period: float) -> tuple[Any, float]:
    """The hydraulic run of the move at ``period`` for two periods, and point 3's largest
    error after the first second (m)."""
    from excavator.analysis.simulation import move_reference
    from excavator.cli.common import hydraulic_run

    steps = round(2 * period / dt)
    reference = move_reference(model.params, dt, steps, 0, period)
    sim, _ = hydraulic_run(model, dt, 2 * period, 10.0, None, reference)
    late = sim.column("t") >= 1.0
    return sim, float(sim.column("error")[late].max())


def _electric(model: ExcavatorModel, variant: Any, dt: float, period: float) -> Any:
    """The electric run of the move at ``period`` for two periods, gathered."""
    import numpy as np

    from excavator.analysis.electric import ElectricController, engine_electric_pieces
    from excavator.analysis.simulation import move_reference
    from excavator.dynamics.model import load_model
    from excavator.electric.drive import drive_of
    from excavator.electric.power import battery_of
    from excavator.io.electric import ElectricTotals

    plant = load_model(variant, model.payload_mass)
    drive = drive_of(variant, "compare")
    steps = round(2 * period / dt)
    reference = move_reference(variant, dt, steps, 0, period)
    x0 = np.concatenate([reference.q[0], reference.qd[0]])
    controller = ElectricController(plant, drive)
    totals = ElectricTotals(variant, drive, dt, period)
    pieces = engine_electric_pieces(
        plant, controller, battery_of(variant), reference.piece, x0, steps
    )
    for piece in pieces:
        totals.add(piece)
    return totals


CYCLE_SOIL = "sandy-loam"
"""The soil of the compared dig-and-dump cycle (``excavator cycle``'s default)."""


def _cycle_run(model: ExcavatorModel, dt: float, factor: float) -> tuple[Any, Any, float]:
    """The dig-and-dump cycle with its durations times ``factor``, its hydraulic run, and
    point 3's largest error (m) during the cycle after its first second."""
    import dataclasses

    import numpy as np

    from excavator.analysis.cycle import CycleSpec, dig_cycle, hydraulic_cycle
    from excavator.machine.soils import load_soils

    spec, dt = CycleSpec(), min(dt, 1e-3)
    durations = tuple(round(d * factor / dt) * dt for d in spec.durations)  # whole steps
    cycle = dig_cycle(
        model, load_soils()[CYCLE_SOIL], dataclasses.replace(spec, durations=durations), dt
    )
    run = hydraulic_cycle(model, cycle)
    t = run.sim.column("t")
    during = (t >= 1.0) & (t <= cycle.t[-1])
    return cycle, run, float(np.max(run.sim.column("error")[during]))


def _cycle(model: ExcavatorModel, variant: Any, args: argparse.Namespace) -> dict[str, Any]:
    """The dig-and-dump cycle on both, slowed to the least factor the circuit follows: each
    tracked by its own controller, the payload and the soil's force the ideal cycle's."""
    import numpy as np

    from excavator.analysis.actuation import ledger
    from excavator.analysis.comparison import FOLLOWS, shortest_run
    from excavator.analysis.cycle import PHASES, electric_cycle
    from excavator.dynamics.model import load_model
    from excavator.electric.drive import drive_of
    from excavator.electric.power import battery_of
    from excavator.hydraulics.circuit import circuit_of
    from excavator.hydraulics.cylinders import CYLINDERS
    from excavator.io.electric import ElectricTotals

    factor = args.cycle_factor
    if factor is None:
        factor, (cycle, run, error) = shortest_run(
            partial(_cycle_run, model, args.dt), lambda r: r[2] <= FOLLOWS, 1.0, 1.5, 20.0, 0.05
        )
        say(
            f"compare: the circuit follows the dig-and-dump cycle at {factor:.2f} times its "
            "durations"
        )
    else:
        cycle, run, error = _cycle_run(model, args.dt, factor)
    efficiency = circuit_of(model.params).pump_efficiency
    t, end = run.sim.column("t"), float(cycle.t[-1])
    shaft = _shaft_power(run.sim, efficiency)
    battery = battery_of(variant)
    plant = load_model(variant, 0.0)
    electric = electric_cycle(plant, cycle)
    book = ElectricTotals(variant, drive_of(variant), float(cycle.t[1] - cycle.t[0]), end)
    for piece in electric.pieces:
        book.add(piece)
    samples = {
        name: np.concatenate([getattr(p, name) for p in electric.pieces])
        for name in ("t", "error", "limited", "overspeed")
    }
    inside = samples["t"] <= end
    late = inside & (samples["t"] >= 1.0)
    flags = (samples["limited"] + samples["overspeed"])[inside] > 0
    chemical = np.concatenate([p.flows.chemical for p in electric.pieces])[inside]
    hydraulic = sum(run.shaft[p] for p in PHASES)
    drawn = sum(electric.battery[p] for p in PHASES)
    return {
        "factor": factor,
        "duration_s": end,
        "hydraulic": {
            "energy_J": hydraulic,
            "lines_J": _grouped(ledger(run.sim, efficiency, 0, len(cycle.t) - 1).lines),
            "peak_power_W": float(shaft[t <= end].max()),
            "tracking_error_m": error,
            "hours_per_battery": battery.hours(hydraulic / PUMP_DRIVE, end),
        },
        "electric": {
            "energy_J": drawn,
            "hours_per_battery": battery.hours(drawn, end),
            "lines_J": {k: v for k, v in book.cycles[0].items() if k != "battery"},
            "peak_power_W": float(chemical.max()),
            "tracking_error_m": float(samples["error"][late].max()),
            "at_a_limit": [c for k, c in enumerate(CYLINDERS) if flags[:, k].any()],
        },
    }


def compare(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.actuation import cycle_ledgers
    from excavator.analysis.comparison import FOLLOWS, electric_variant, shortest_run, top_speeds
    from excavator.hydraulics.circuit import circuit_of
    from excavator.machine.catalogue import machine_file
    from excavator.machine.parameters import load_parameters

    need_engine("compare")
    model = machine_model(args)
    motor = load_parameters(machine_file(args.motor))
    variant = electric_variant(model.params, motor)
    period = args.period
    if period is None:
        follows = partial(_follows, model, args.dt)
        period, (sim, error) = shortest_run(follows, lambda r: r[1] <= FOLLOWS)
        say(f"compare: the circuit follows the move at {period:.2f} s and slower")
    else:
        sim, error = _follows(model, args.dt, period)
    efficiency = circuit_of(model.params).pump_efficiency
    hydraulic = cycle_ledgers(sim, efficiency, period)[-1]
    second = sim.column("t") >= period
    peak = float(_shaft_power(sim, efficiency)[second].max())
    totals = _electric(model, variant, args.dt, period)
    result = _result(model, variant, period, (error, peak), hydraulic, totals, top_speeds(variant))
    result["cycle"] = _cycle(model, variant, args)
    return write_text(
        outputs, args, _text(result) if args.format == "table" else json.dumps(result, indent=1)
    )


def _result(
    model: ExcavatorModel,
    variant: Any,
    period: float,
    tracking: tuple[float, float],
    hydraulic: Any,
    totals: Any,
    top: Any,
) -> dict[str, Any]:
    """The comparison as numbers (SI, per cycle); ``tracking`` is the hydraulic run's largest
    error after 1 s (m) and its pump shaft's peak power (W)."""
    from excavator.electric.power import battery_of
    from excavator.hydraulics.cylinders import CYLINDERS

    battery = battery_of(variant)
    cycle = totals.cycles[max(totals.cycles)]
    electric_from = cycle["battery"]
    shaft = hydraulic.shaft
    groups = _grouped(hydraulic.lines)
    return {
        "machine": model.params.path.name,
        "period_s": period,
        "hydraulic": {
            "source": "pump shaft",
            "energy_J": shaft,
            "lines_J": groups,
            "tracking_error_m": tracking[0],
            "peak_power_W": tracking[1],
            "hours_per_battery": battery.hours(shaft / PUMP_DRIVE, period),
            "pump_drive_efficiency": PUMP_DRIVE,
        },
        "electric": {
            "source": "battery",
            "energy_J": electric_from,
            "lines_J": {k: v for k, v in cycle.items() if k != "battery"},
            "tracking_error_m": totals.late_error,
            "peak_power_W": totals.peak_power,
            "hours_per_battery": battery.hours(electric_from, period),
            "leads_mm": {
                c: 1e3 * variant.cylinders[c]["lead"] for c in CYLINDERS if c in variant.cylinders
            },
            "top_rod_speed_m_s": dict(zip(CYLINDERS, map(float, top), strict=True)),
            "peak_motor_speed_rad_s": dict(
                zip(CYLINDERS, map(float, totals.peak_speed), strict=True)
            ),
            "heat": _heat(totals),
            "at_a_limit": [
                c for k, c in enumerate(CYLINDERS) if totals.limited[k] or totals.overspeed[k]
            ],
        },
        "battery_kWh": battery.capacity / 3.6e6,
    }


def _shaft_power(sim: Any, efficiency: float) -> Any:
    """A hydraulic run's pump shaft power (W) at each sample: p Q / eta."""
    return sim.column("pump_pressure") * sim.column("pump_flow") / efficiency


def _grouped(lines: dict[str, float]) -> dict[str, float]:
    """A hydraulic ledger's lines summed over the cylinders ("throttling, meter-in, boom" and
    the like into "throttling")."""
    groups: dict[str, float] = {}
    for line, value in lines.items():
        key = line.split(",")[0]
        groups[key] = groups.get(key, 0.0) + value
    return groups


def _heat(totals: Any) -> dict[str, str]:
    """Per motor, the cycle repeated: continuous, or the hours to the limit temperature."""
    from excavator.hydraulics.cylinders import CYLINDERS

    heat = totals.heat()
    return {
        c: "continuous" if heat.continuous[k] else f"limit after {heat.hours[k]:.2f} h"
        for k, c in enumerate(CYLINDERS)
        if c in totals.params.cylinders
    }


def _row(label: str, hydraulic: Any, electric: Any, spec: str = "") -> str:
    return f"{label:<34}{hydraulic:>14{spec}}{electric:>14{spec}}"


def _text(r: dict[str, Any]) -> str:
    h, e = r["hydraulic"], r["electric"]
    lines = [
        f"Hydraulic against electric actuation on {r['machine']}: the move in "
        f"{r['period_s']:.2f} s (the same path as eq. 33's, slowed uniformly), the second cycle",
        "",
        _row("", "hydraulic", "electric"),
        _row("from", h["source"], e["source"]),
        _row("energy per cycle [J]", h["energy_J"], e["energy_J"], ".1f"),
        _row(
            "point 3 off its path [mm]",
            1e3 * h["tracking_error_m"],
            1e3 * e["tracking_error_m"],
            ".2f",
        ),
        *_power_rows(r, h, e),
        *_where(h, e),
        "Leads [mm]: "
        + ", ".join(f"{c} {v:.3f}" for c, v in e["leads_mm"].items())
        + f". At a limit: {', '.join(e['at_a_limit']) or 'none'}. The cycle repeated, the "
        "motors' heat: "
        + ", ".join(f"{c} {v}" for c, v in e["heat"].items())
        + ". The hydraulic hours assume a "
        f"pump driven from the battery at {h['pump_drive_efficiency']:.0%} (an assumption).",
    ]
    return "\n".join(lines) + "\n" + _cycle_text(r)


def _power_rows(r: dict[str, Any], h: dict[str, Any], e: dict[str, Any]) -> list[str]:
    """The peak power and the hours per battery of a cycle, hydraulic against electric."""
    kwh = f"hours per {r['battery_kWh']:g} kWh"
    return [
        _row("peak power [kW]", h["peak_power_W"] / 1e3, e["peak_power_W"] / 1e3, ".2f"),
        _row(kwh, h["hours_per_battery"], e["hours_per_battery"], ".1f"),
    ]


def _where(h: dict[str, Any], e: dict[str, Any]) -> list[str]:
    """Where each machine's cycle's energy went, a line each (J), between empty lines."""
    return [
        "",
        "Where the hydraulic cycle's energy went [J]:",
        *(f"  {k:<32}{v:>12.1f}" for k, v in h["lines_J"].items()),
        "Where the electric cycle's energy went [J]:",
        *(f"  {k:<32}{v:>12.1f}" for k, v in e["lines_J"].items()),
        "",
    ]


def _cycle_text(r: dict[str, Any]) -> str:
    c = r["cycle"]
    h, e = c["hydraulic"], c["electric"]
    lines = [
        "",
        f"The dig-and-dump cycle in {CYCLE_SOIL} (excavator cycle's), its durations times "
        f"{c['factor']:.2f}: {c['duration_s']:.2f} s",
        "",
        _row("", "hydraulic", "electric"),
        _row("energy per cycle [J]", h["energy_J"], e["energy_J"], ".1f"),
        *_power_rows(r, h, e),
        *_where(h, e),
        f"Point 3 off its path after 1 s: {1e3 * h['tracking_error_m']:.2f} mm on the "
        f"hydraulics, {1e3 * e['tracking_error_m']:.2f} mm on the electric actuators. Motors at "
        f"a limit: {', '.join(e['at_a_limit']) or 'none'}.",
    ]
    return "\n".join(lines) + "\n"


COMPARE = Command(
    "compare",
    "hydraulic and electric actuation on one machine and motion (needs the [engine] extra)",
    _arguments,
    compare,
    (
        "excavator compare --period 6 --cycle-factor 3 --dt 0.002",
        "excavator compare --format json",
    ),
    machine=True,
)

COMMANDS = (COMPARE,)
