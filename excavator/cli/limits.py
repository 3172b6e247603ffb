"""What the machine can do: digging forces, the static force envelope, the rated lift chart
and the stability of a slew."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING

from excavator.cli import options
from excavator.cli.common import machine_model, write_text
from excavator.cli.registry import Command, Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from excavator.cli.registry import Size
    from excavator.io.output import Outputs


def _digging_forces_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    parser.add_argument(
        "--samples",
        metavar="N",
        type=options.samples,
        default=181,
        help="joint angles per curve (default: 181)",
    )
    options.formats(parser, "table", "json")
    options.output(parser)


def digging_forces(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.digging import digging_forces
    from excavator.io.reports import digging_report
    from excavator.machine.parameters import load_parameters

    params = load_parameters(args.params)
    forces = digging_forces(params, args.samples)
    return write_text(outputs, args, digging_report(params, forces, args.format))


def _digging_forces_size(args: argparse.Namespace) -> Size:
    from excavator.cli.registry import Size

    return Size("--samples", "samples", args.samples, "samples", float, (11, 2011), 20_000)


def _envelope_size(args: argparse.Namespace) -> Size:
    from excavator.cli.registry import Size

    return Size("--grid", "grid", args.grid, "poses", _cube, (10, 60), 200**3, output=float)


def _cube(grid: float) -> float:
    return grid**3


def _envelope_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--grid",
        metavar="N",
        type=options.samples,
        default=100,
        help="angles per joint for boom, stick and bucket: N^3 poses (default: 100)",
    )
    options.formats(parser, "table", "json")
    parser.add_argument(
        "--plot",
        metavar="PNG",
        type=Path,
        help="also write a heat map (needs matplotlib: the [plot] extra)",
    )
    options.output(parser)


def envelope(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.envelope import envelope_extremes
    from excavator.cli.progress import progress
    from excavator.io.reports import envelope_report

    model = machine_model(args)
    outputs.open(args.output)
    plot = None if args.plot is None else outputs.open_binary(args.plot)
    result = envelope_extremes(model, args.grid, progress(args, "poses"))
    if plot is not None:
        from excavator.io.plots import plot_envelope

        plot_envelope(result, plot)
    return write_text(outputs, args, envelope_report(result, model.payload_mass, args.format))


def _ranges_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    options.formats(parser, "table", "json")
    options.output(parser)


def ranges(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.ranges import working_ranges
    from excavator.io.reports import ranges_report
    from excavator.machine.parameters import load_parameters

    params = load_parameters(args.params)
    return write_text(
        outputs, args, ranges_report(working_ranges(params), params.path.name, args.format)
    )


def _lift_chart_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    options.formats(parser, "table", "json", "markdown", "csv")
    options.output(parser)


def lift_chart(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.lift_chart import lift_chart
    from excavator.dynamics.model import load_model
    from excavator.io.lift_charts import chart_text

    model = load_model(args.params, "none")
    return write_text(
        outputs, args, chart_text(lift_chart(model), args.format, model.params.path.name)
    )


def _slew_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--angle",
        metavar="DEG",
        type=options.angle,
        default=90.0,
        help="slew from 0 to this angle, deg (default: 90, over the side)",
    )
    parser.add_argument(
        "--time",
        metavar="S",
        type=options.number(lambda x: 0.1 <= x <= 1000, "a number of s from 0.1 to 1000"),
        default=3.0,
        help="from rest to rest, s (default: 3: a peak of 2 x angle / time, 60 deg/s)",
    )
    parser.add_argument(
        "--radius",
        metavar="M",
        type=options.number(lambda x: 0 < x <= 100, "a positive number of m up to 100"),
        default=3.0,
        help="the bucket pin's radius from the slew axis, m (default: 3)",
    )
    parser.add_argument(
        "--height",
        metavar="M",
        type=options.number(lambda x: abs(x) <= 100, "a number of m within ±100"),
        default=1.0,
        help="the bucket pin's height above the ground, m (default: 1)",
    )
    parser.add_argument(
        "--blade",
        choices=("up", "down"),
        default="up",
        help="the dozer blade raised or on the ground (default: up)",
    )
    parser.add_argument(
        "--strict", action="store_true", help="exit 1 if the machine would tip during the slew"
    )
    options.formats(parser, "table", "csv", "json")
    options.output(parser)


def slew(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    from excavator.analysis.stability import slew
    from excavator.dynamics.whole_machine import whole_machine
    from excavator.errors import ReachError
    from excavator.io.reports import slew_report
    from excavator.kinematics.inverse import inverse_kinematics
    from excavator.kinematics.path import BUCKET_PITCH

    model = machine_model(args)
    machine = whole_machine(model, args.blade)
    w = model.params.whole_machine
    assert w is not None  # whole_machine checked it
    at = [[args.radius - w["swing_pin"][0], args.height - w["swing_pin"][1], 0.0]]
    try:
        q = inverse_kinematics(model.params, np.array(at), BUCKET_PITCH)[0]
    except ReachError as error:
        raise ExcavatorError(
            f"--radius {args.radius:g} --height {args.height:g}: the bucket pin cannot go "
            f"there with the bucket level ({error.reason})"
        ) from None
    run = slew(machine, q, math.radians(args.angle), args.time, 301)
    title = (
        f"Slew of the house from 0 to {args.angle:g} deg in {args.time:g} s, rest to rest "
        f"(cycloidal), bucket pin at radius {args.radius:g} m, height {args.height:g} m,\n"
        f"payload {model.payload_mass:.2f} kg, blade {args.blade}, {model.params.path.name}"
    )
    write_text(outputs, args, slew_report(title, run, args.format))
    low = int(np.argmin(run.moving.margin))
    tipped = (
        [f"the machine would tip at t = {run.t[low]:.2f} s"] if run.moving.margin[low] < 0 else []
    )
    return tipped if args.strict else []


DIGGING_FORCES = Command(
    "digging-forces",
    "bucket breakout and arm tear-out, ISO 6015 style",
    _digging_forces_arguments,
    digging_forces,
    (
        "excavator digging-forces",
        "excavator digging-forces --format json",
    ),
    machine=False,
    size=_digging_forces_size,
)

ENVELOPE = Command(
    "envelope",
    "static cylinder forces over the workspace, worst poses",
    _envelope_arguments,
    envelope,
    (
        "excavator envelope --grid 20",
        "excavator envelope --plot envelope.png",
    ),
    machine=True,
    size=_envelope_size,
)

RANGES = Command(
    "ranges",
    "working ranges: reach, reach at ground level, digging depth, dump height",
    _ranges_arguments,
    ranges,
    (
        "excavator ranges",
        "excavator ranges --format json",
    ),
    machine=False,
)

LIFT_CHART = Command(
    "lift-chart",
    "rated lift charts by ISO 10567: tipping and hydraulics",
    _lift_chart_arguments,
    lift_chart,
    (
        "excavator lift-chart",
        "excavator lift-chart --format csv > chart.csv",
    ),
    machine=False,
)

SLEW = Command(
    "slew",
    "the stability margin while the house slews with the load out",
    _slew_arguments,
    slew,
    (
        "excavator slew --time 2",
        "excavator slew --angle 180 --radius 2.5 --format csv",
    ),
    machine=True,
)

COMMANDS = (
    DIGGING_FORCES,
    ENVELOPE,
    RANGES,
    LIFT_CHART,
    SLEW,
)
