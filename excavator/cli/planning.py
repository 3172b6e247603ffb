"""Planning a motion: ``excavator retime``, the fastest timing of a path within the
actuators' limits (``excavator.analysis.retiming``), and ``excavator optimise``, an optimal
dig-to-dump motion (``excavator.analysis.optimal``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from excavator.cli import options
from excavator.cli.common import machine_model, need_extra
from excavator.cli.registry import Command, Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from excavator.dynamics.model import ExcavatorModel
    from excavator.io.output import Outputs

__all__ = ["COMMANDS"]

MAX_GRID = 100_001
"""Most grid points of a retiming (``excavator.analysis.retiming.MAX_GRID``)."""


def _margin(text: str) -> float:
    return options.number(lambda x: 0 < x <= 1, "a share in (0, 1]")(text)


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--actuation",
        choices=("hydraulic", "electric"),
        default="hydraulic",
        help="the limits of the machine's hydraulic circuit (default) or of its electric "
        "actuators (a machine without an electric section gets --motor's, sized by "
        "excavator compare's rule)",
    )
    parser.add_argument(
        "--motor",
        metavar="MACHINE",
        default="exact",
        help="with --actuation electric on a hydraulic machine: the shipped machine whose "
        "motor sizes its electric actuators (default: exact)",
    )
    parser.add_argument(
        "--margin",
        metavar="K",
        type=_margin,
        default=0.9,
        help="the share of each limit the motion may use, the rest left to a controller "
        "(default: 0.9)",
    )
    parser.add_argument(
        "--pump-flow",
        metavar="L/MIN",
        type=options.number(lambda x: 0 < x <= 1e4, "a flow in L/min, above 0"),
        help="the pump's flow instead of the circuit's (what a bigger pump buys)",
    )


def _retime_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--trajectory",
        metavar="FILE",
        type=Path,
        help="retime this trajectory file's path, from rest to rest, instead of the move "
        "(which is retimed as a cycle)",
    )
    _common(parser)
    parser.add_argument(
        "--tip-force",
        metavar="FX,FY,FZ",
        type=options.numbers(3, options.force, "three forces FX,FY,FZ in N"),
        help="a force on the machine at the tooth tip, N in frame I (y up), held all along",
    )
    parser.add_argument(
        "--grid",
        metavar="N",
        type=options.whole(11, MAX_GRID),
        default=3001,
        help=f"points along the path (default: 3001; at most {MAX_GRID})",
    )
    parser.add_argument(
        "--dt",
        metavar="S",
        type=options.step,
        default=1e-3,
        help="the written file's sample step (default: 0.001, what simulate follows)",
    )
    options.output(parser)


def drive_and_model(args: argparse.Namespace, model: ExcavatorModel) -> tuple[Any, Any]:
    """The Drive and the model that --actuation electric plans on, or (None, ``model``)."""
    if args.actuation == "hydraulic":
        from excavator.machine.parameters import require_hydraulic

        require_hydraulic(model.params, "--actuation hydraulic")
        if model.params.circuit is None or model.params.hydraulics is None:
            raise ExcavatorError(
                f"{model.params.path.name}: --actuation hydraulic needs the hydraulics and "
                "circuit sections (the pump, the valves and the relief)"
            )
        return None, model
    from excavator.dynamics.model import load_model
    from excavator.electric.drive import drive_of

    params = model.params
    if params.electric is None:
        from excavator.analysis.comparison import electric_variant
        from excavator.machine.catalogue import machine_file
        from excavator.machine.parameters import load_parameters

        params = electric_variant(params, load_parameters(machine_file(args.motor)))
    return drive_of(params), load_model(params, model.payload_mass)


def retime(args: argparse.Namespace, outputs: Outputs) -> Failures:
    need_extra("toppra", "plan", "retime")
    import numpy as np

    from excavator.analysis import retiming

    drive, model = drive_and_model(args, machine_model(args))
    if args.trajectory is None:
        path = retiming.move_joint_path(model)
    else:
        from excavator.analysis.trajectory import load_trajectory

        path = retiming.file_joint_path(model, load_trajectory(args.trajectory, model.params))
    pump = None if args.pump_flow is None else args.pump_flow / 60e3
    tip = None if args.tip_force is None else np.array(args.tip_force)
    limits = retiming.Limits(args.margin, drive, tip, pump)
    result = retiming.retime(model, path, limits, args.grid)
    t, q, qd, qdd = result.sample(args.dt)
    stream = outputs.open(args.output)
    names = [f"{n}{k}" for n in ("q", "qd", "qdd") for k in range(1, 5)]
    stream.write(",".join(["t", *names]) + "\n")
    np.savetxt(stream, np.column_stack([t, q, qd, qdd]), delimiter=",", fmt="%.12g")
    report = _report(args, model, result)
    print(report, file=sys.stdout if args.output is not None else sys.stderr, end="")
    return ()


def _report(args: argparse.Namespace, model: ExcavatorModel, result: Any) -> str:
    """The duration and where each limit binds."""
    kind = "its hydraulic circuit" if args.actuation == "hydraulic" else "electric actuators"
    lines = [
        f"# retimed: {result.path.name} on {model.params.path.name}, {kind}, margin "
        f"{args.margin:g}",
        f"duration {result.duration:.3f} s"
        + (
            f" (the path's {result.path.length:g} s; path speed at both ends "
            f"{result.sd[0]:.3f} of its own)"
            if result.path.cyclic
            else f" (the file's {result.path.length:.3f} s), from rest to rest"
        ),
        "binding limits (share of the time; first and last time bound):",
    ]
    for name, first, last, share in result.binding():
        lines.append(f"  {name:34s} {100 * share:5.1f} %   {first:6.3f}-{last:.3f} s")
    return "\n".join(lines) + "\n"


RETIME = Command(
    "retime",
    "the fastest timing of the move or a trajectory's path within the actuators' limits "
    "(needs the [plan] extra)",
    _retime_arguments,
    retime,
    (
        "excavator retime --grid 301 --output retimed.csv",
        "excavator simulate --actuation hydraulic --trajectory retimed.csv",
        "excavator retime --pump-flow 80 --output faster.csv",
        "excavator retime --actuation electric --machine exact --output exact.csv",
    ),
    machine=True,
)

COMMANDS = (RETIME,)
