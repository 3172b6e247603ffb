"""Digging: the dig-and-dump cycle in a soil."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from excavator.cli import options
from excavator.cli.common import need_engine, write_text
from excavator.cli.registry import Command, Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from excavator.cli.registry import Size
    from excavator.io.output import Outputs


HYDRAULIC_STEP = 1e-3
"""Longest control step (s) of ``cycle --actuation hydraulic``: the hydraulic simulation's
default, within its implicit step's stability for the stiff circuit."""


def _cycle_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    parser.add_argument(
        "--soil",
        metavar="NAME",
        default="sandy-loam",
        help="the soil, by name in the soils file (default: sandy-loam, the paper's; the "
        "shipped file also has dry-sand, clay and gravel)",
    )
    parser.add_argument(
        "--soils",
        metavar="FILE",
        type=Path,
        help="your own soils file (default: the shipped soils.yaml)",
    )
    length = options.number(lambda x: 0 <= x <= 10, "a number of m from 0 to 10")
    parser.add_argument(
        "--depth",
        metavar="M",
        type=length,
        default=0.2,
        help="depth of the cut below the ground, m (default: 0.2)",
    )
    parser.add_argument(
        "--length",
        metavar="M",
        type=length,
        default=0.8,
        help="length of the cut toward the machine, m (default: 0.8)",
    )
    parser.add_argument(
        "--radius",
        metavar="M",
        type=length,
        default=3.1,
        help="the cut's start from the slew axis, m (default: 3.1)",
    )
    parser.add_argument(
        "--swing",
        metavar="DEG",
        type=options.angle,
        default=90.0,
        help="the house's slew to the truck, deg (default: 90)",
    )
    parser.add_argument(
        "--dump-height",
        metavar="M",
        type=length,
        default=1.6,
        help="the teeth above the ground at the dump, m (default: 1.6)",
    )
    parser.add_argument(
        "--dt",
        metavar="S",
        type=options.step,
        default=0.01,
        help="sample spacing, s (default: 0.01)",
    )
    parser.add_argument(
        "--strict",
        action="store_true",
        help="exit 1 if a cylinder leaves its stroke, exceeds relief or nears toggle",
    )
    parser.add_argument(
        "--actuation",
        choices=("force", "hydraulic", "electric"),
        default="force",
        help="hydraulic: also track the cycle on the machine's hydraulics, for the cycle time "
        "and the pump's energy by phase; electric: on its electric actuators, the battery's "
        "(both need the [engine] extra) (default: force)",
    )
    parser.add_argument(
        "--plot",
        metavar="PNG",
        type=Path,
        help="also draw forces, pressures, soil force and payload over time (the [plot] extra)",
    )
    options.width(parser)
    options.formats(parser, "table", "csv", "json", "markdown")
    options.output(parser)


def _cycle_size(args: argparse.Namespace) -> Size:
    """--dt: the cycle's samples; a hydraulic cycle steps at HYDRAULIC_STEP at most."""
    from excavator.analysis.cycle import CycleSpec
    from excavator.cli.registry import Size

    period = sum(CycleSpec().durations)
    return Size(
        "--dt",
        "dt",
        args.dt,
        "samples",
        lambda dt: period / dt,
        (period / 10, period / 1010),
        period / 1e-3,
        integer=False,
        less=False,
    )


def cycle(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.cycle import CycleSpec, dig_cycle
    from excavator.analysis.feasibility import feasibility
    from excavator.dynamics.model import load_model
    from excavator.hydraulics.circuit import duty
    from excavator.io.cycles import cycle_text
    from excavator.machine.soils import load_soils

    model = load_model(args.params, "none")
    soils = load_soils(args.soils)
    if args.soil not in soils:
        raise ExcavatorError(
            f"--soil {args.soil!r}: no such soil; choose one of {', '.join(sorted(soils))}"
        )
    soil = soils[args.soil]
    spec = CycleSpec(
        radius=args.radius,
        depth=args.depth,
        length=args.length,
        swing=math.radians(args.swing),
        dump_height=args.dump_height,
    )
    if args.actuation != "force" and args.format in ("csv", "json"):
        raise ExcavatorError(
            f"--actuation {args.actuation} prints a table: use --format table or markdown"
        )
    if args.actuation == "electric" and args.plot is not None:
        raise ExcavatorError("--plot draws pressures: it needs --actuation force or hydraulic")
    if args.actuation == "electric":
        from excavator.electric.drive import drive_of

        need_engine("--actuation electric")
        drive_of(model.params)  # one line before anything is computed, where it has none
    tracked = args.actuation != "force"
    run = dig_cycle(model, soil, spec, min(args.dt, HYDRAULIC_STEP) if tracked else args.dt)
    title = (
        f"Dig-and-dump cycle in {soil.name}: cut {args.depth:g} m deep and {args.length:g} m "
        f"long from {args.radius:g} m, swing {args.swing:g} deg, dump at {args.dump_height:g} m; "
        f"{model.params.path.name}"
    )
    density = soil.density(model.params.gravity)
    load = duty(model.params, run.operation.force, run.operation.rate)
    if args.plot is not None:
        from excavator.io.plots import plot_cycle

        plot_cycle(run, load.pressure, model.params.relief_pressure, outputs.open_binary(args.plot))
    from excavator.io.layout import terminal_width

    width = terminal_width(args.width, sys.stdout if args.output is None else None)
    text = cycle_text(run, model.params, density, args.format, title, width)
    if args.actuation == "electric":
        from excavator.analysis.cycle import electric_cycle
        from excavator.io.cycles import electric_cycle_text

        text += electric_cycle_text(
            electric_cycle(model, run), run, density, args.format == "markdown", width
        )
    if args.actuation == "hydraulic":
        from excavator.analysis.cycle import hydraulic_cycle
        from excavator.io.cycles import hydraulic_cycle_text

        text += hydraulic_cycle_text(
            hydraulic_cycle(model, run), run, density, args.format == "markdown", width
        )
    write_text(outputs, args, text)
    flags = feasibility(model.params, run.operation, load)
    broken = flags.violations(run.t)
    return [f"infeasible: {v.describe()}" for v in broken] if args.strict else []


CYCLE = Command(
    "cycle",
    "a dig-and-dump cycle in a soil: soil forces, fill, cylinders",
    _cycle_arguments,
    cycle,
    (
        "excavator cycle --soil clay --depth 0.25",
        "excavator cycle --actuation hydraulic --plot cycle.png",
        "excavator cycle --actuation electric --params my_electric_machine.yaml",
    ),
    machine=False,
    size=_cycle_size,
)

COMMANDS = (CYCLE,)
