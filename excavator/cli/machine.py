"""The machine itself: its URDF and MJCF, its parameter file in either form, its side view
and its rated bucket load."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from excavator.cli import options
from excavator.cli.common import machine_model, write_text
from excavator.cli.registry import Command, Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from excavator.io.output import Outputs

    pass


def urdf(args: argparse.Namespace, outputs: Outputs) -> Failures:
    return write_text(outputs, args, machine_model(args).urdf)


def _mjcf_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--linkage-masses",
        action="store_true",
        help="give the six-bar's links and the cylinders' barrels and rods the masses of the "
        "file's linkage_masses section (default: a gram each, as good as the paper's none)",
    )
    options.output(parser)


def mjcf(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.io.mjcf import mjcf_text
    from excavator.machine.parameters import require_spatial, require_swing

    model = machine_model(args)
    require_spatial(model.params, "MuJoCo's model")
    require_swing(model.params, "MuJoCo's model (a tendon per cylinder)")
    if args.linkage_masses and model.params.linkage_masses is None:
        raise ExcavatorError(
            f"--linkage-masses: {model.params.path.name} has no linkage_masses section (the "
            "shipped mini_excavator.yaml has one to copy)"
        )
    text = mjcf_text(model, linkage_masses=args.linkage_masses)
    write_text(outputs, args, text)
    return ()


def _convert_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", type=Path, help="a parameter file, either form")
    parser.add_argument(
        "--to",
        choices=("paper", "pins"),
        required=True,
        help="the paper's lengths and angles, or pin coordinates",
    )
    parser.add_argument(
        "--unit",
        choices=("mm", "m"),
        default="mm",
        help="unit of the pin coordinates (default: mm)",
    )
    options.output(parser)


def convert(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.machine.conversion import converted

    return write_text(outputs, args, converted(args.file, args.to, args.unit))


def _draw_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    parser.add_argument(
        "--pose",
        metavar="DEG,DEG,DEG,DEG",
        type=options.pose,
        help="joint angles theta1..theta4 in deg (default: the middle of the "
        "joint limits, swing 0)",
    )
    parser.add_argument(
        "--output",
        metavar="FILE",
        type=Path,
        required=True,
        help="the drawing: FILE.svg or FILE.png",
    )


def draw(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    from excavator.machine.parameters import load_parameters

    fmt = args.output.suffix.lower().lstrip(".")
    if fmt not in ("svg", "png"):
        raise ExcavatorError(f"{args.output}: the drawing is written as .svg or .png")
    params = load_parameters(args.params)
    middle = (params.lower_limits + params.upper_limits) / 2
    q = np.array([0.0, *middle[1:]]) if args.pose is None else np.radians(args.pose)
    from excavator.hydraulics.cylinders import cylinder_lengths

    cylinder_lengths(params, q[None])  # the six-bar must assemble at the pose
    from excavator.io.drawing import save, side_view

    save(side_view(params, q), outputs.open_binary(args.output), fmt)
    return ()


def _payload_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    parser.add_argument(
        "--standard",
        choices=("sae", "cece"),
        default="sae",
        help="SAE J296 (1:1 repose) or CECE (1:2 repose) (default: sae)",
    )
    parser.add_argument(
        "--soil-density",
        metavar="KG_M3",
        type=options.density,
        help="soil density (default: the file's, 1200 kg/m^3)",
    )
    options.formats(parser, "table", "json")
    options.output(parser)


def payload(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.io.reports import payload_report
    from excavator.machine.parameters import load_parameters
    from excavator.machine.payload import bucket_load

    load = bucket_load(load_parameters(args.params), args.standard, args.soil_density)
    return write_text(outputs, args, payload_report(load, args.format))


def _machines_arguments(parser: argparse.ArgumentParser) -> None:
    options.formats(parser, "table", "json")
    options.output(parser)


def machines(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.io.reports import machines_report
    from excavator.machine.catalogue import MACHINES

    return write_text(outputs, args, machines_report(MACHINES, args.format))


MACHINES = Command(
    "machines",
    "the shipped machines by name, their sources and what each lacks",
    _machines_arguments,
    machines,
    (
        "excavator machines",
        "excavator forces --machine paper --samples 5",
    ),
    machine=False,
)

URDF = Command(
    "urdf",
    "the URDF used for the forces",
    options.output,
    urdf,
    ("excavator urdf --payload cece > machine.urdf",),
    machine=True,
)

MJCF = Command(
    "mjcf",
    "a MuJoCo model with the closed chains closed, actuators and sensors",
    _mjcf_arguments,
    mjcf,
    (
        "excavator mjcf --linkage-masses --output excavator.xml",
        "excavator mjcf --payload none > empty.xml",
    ),
    machine=True,
)

CONVERT = Command(
    "convert",
    "a parameter file in the paper's form or as pin coordinates",
    _convert_arguments,
    convert,
    (
        "excavator convert --to pins --output pins.yaml"
        " \"$(python -c 'import excavator; print(excavator.default_parameter_file())')\"",
        "excavator convert --to paper pins.yaml --output paper.yaml",
    ),
    machine=False,
)

DRAW = Command(
    "draw",
    "the labelled side view of a machine, as SVG or PNG (needs the [plot] extra)",
    _draw_arguments,
    draw,
    (
        "excavator draw --output side.svg",
        "excavator draw --pose 0,40,-100,-110 --output side.png",
    ),
    machine=False,
)

PAYLOAD = Command(
    "payload",
    "rated bucket load (eqs. 30-31)",
    _payload_arguments,
    payload,
    (
        "excavator payload",
        "excavator payload --standard cece --soil-density 1600",
    ),
    machine=False,
)

COMMANDS = (
    MACHINES,
    URDF,
    MJCF,
    CONVERT,
    DRAW,
    PAYLOAD,
)
