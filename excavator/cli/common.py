"""What the commands share: the machine the options ask for, writing a command's text, the
table's fit, the stability columns, the extras' checks and the hydraulic run."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from excavator.cli.options import needs_extra
from excavator.cli.registry import Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    import numpy as np

    from excavator.analysis.operation import Operation
    from excavator.analysis.simulation import Reference
    from excavator.analysis.stability import Stability
    from excavator.dynamics.model import ExcavatorModel
    from excavator.io.layout import Layout
    from excavator.io.output import Outputs
    from excavator.machine.parameters import Parameters


def payload_of(args: argparse.Namespace) -> str | float:
    """The payload the machine options ask for: a rated heap, or --payload-mass."""
    payload: str | float = args.payload if args.payload_mass is None else args.payload_mass
    return payload


def machine_model(args: argparse.Namespace) -> ExcavatorModel:
    from excavator.dynamics.model import load_model

    return load_model(args.params, payload_of(args), args.soil_density)


def write_text(outputs: Outputs, args: argparse.Namespace, text: str) -> Failures:
    """Write a command's whole ``text`` to its output: nothing fails afterwards. In the table
    format, its prose lines (those with no aligned columns) wrap to the terminal's width."""
    if getattr(args, "format", None) == "table":  # not CSV, JSON, URDF, MJCF nor a log
        text = wrapped(text, args)
    outputs.open(args.output).write(text)
    return ()


def wrapped(text: str, args: argparse.Namespace) -> str:
    from excavator.io.layout import fitted, terminal_width

    width = terminal_width(
        getattr(args, "width", None), sys.stdout if args.output is None else None
    )
    lines = [
        fitted(line, width)
        if len(line) > width and "  " not in line.strip() and not line.startswith("|")
        else line
        for line in text.split("\n")
    ]
    return "\n".join(lines)


def table_layout(args: argparse.Namespace) -> Layout:
    """The table's fit: --width (else COLUMNS, else stdout's terminal where the table goes to
    stdout, else 100), --columns or --wide."""
    from excavator.io.layout import Layout, terminal_width

    groups = "all" if args.wide else args.columns
    return Layout(terminal_width(args.width, sys.stdout if args.output is None else None), groups)


def stability_columns(
    args: argparse.Namespace, model: ExcavatorModel, tip: np.ndarray | None = None
) -> Callable[[Operation], Stability] | None:
    """The stability columns' function of an operation, where the file has the whole
    machine (``--blade``, ``--slew``); None where it has not."""
    if model.params.whole_machine is None:
        return None
    from excavator.analysis.stability import stability
    from excavator.dynamics.whole_machine import whole_machine

    machine = whole_machine(model, args.blade)
    slew = math.radians(args.slew)
    return lambda op: stability(machine, op.q, op.qd, op.qdd, slew, tip_force=tip)


def need_extra(module: str, extra: str, what: str) -> None:
    """One line, exit 2, where ``module`` of the extra ``extra`` that ``what`` needs is
    missing: checked before anything is written."""
    import importlib.util

    try:
        found = importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        found = False
    if not found:
        raise ExcavatorError(f"{what} {needs_extra(extra)}")


def need_engine(what: str) -> None:
    """``need_extra`` of the engine's casadi."""
    need_extra("casadi", "engine", what)


def say(text: str) -> None:
    """One line for the user on stderr, at once."""
    print(text, file=sys.stderr, flush=True)


def hydraulic_run(
    model: ExcavatorModel,
    dt: float,
    duration: float,
    feedback: float,
    spool: Path | None,
    reference: Reference | None = None,
) -> tuple[Any, float]:
    import time

    need_engine("--actuation hydraulic")
    from excavator.analysis.actuation import hydraulic_simulation, load_spools
    from excavator.engine.actuation import build_hydraulic_engine

    spools = None if spool is None else load_spools(spool)
    if model.params.hydraulics is not None:
        build_hydraulic_engine(model)  # compiled (once per machine) before the clock starts
    start = time.perf_counter()
    sim = hydraulic_simulation(model, dt, duration, feedback, spools, reference=reference)
    return sim, time.perf_counter() - start


def joint_reference(model: ExcavatorModel, path: Path, dt: float = 1e-3) -> Reference:
    """A joint-form trajectory file sampled every ``dt`` s, as a Reference (its spline's
    rates)."""
    import numpy as np

    from excavator.analysis.simulation import Reference
    from excavator.analysis.trajectory import load_trajectory, trajectory_operation

    trajectory = load_trajectory(path, model.params)
    steps = np.diff(trajectory.t)
    if trajectory.form != "joints" or np.abs(steps - dt).max() > 1e-9:
        raise ExcavatorError(f"{path}: needs joint angles q1..q4 sampled every {dt * 1e3:g} ms")
    op = trajectory_operation(model, trajectory)
    return Reference(1e-3, op.q, op.qd, op.qdd)


def moving_joints(params: Parameters) -> Any:
    """1 for each joint that moves, 0 for a fixed swing's (FIXED_SWING): what --perturb
    offsets."""
    import numpy as np

    return np.array([0.0 if params.swing_fixed else 1.0, 1.0, 1.0, 1.0])


def controller_payload(args: argparse.Namespace, plant: ExcavatorModel) -> float:
    """The payload (kg) the controller's model assumes: --controller-payload, else the plant's."""
    if args.controller_payload is None:
        return plant.payload_mass
    from excavator.machine.payload import resolve_payload

    return resolve_payload(plant.params, args.controller_payload, args.soil_density)


def move_piece(params: Parameters, dt: float, period: float, start: int, stop: int) -> Reference:
    """The move's samples ``start`` to ``stop`` (exclusive) of ``dt``, its figure-of-eight in
    ``period`` s: a simulation's reference, piece by piece."""
    from excavator.analysis.simulation import move_reference

    return move_reference(params, dt, stop - 1, start, period)
