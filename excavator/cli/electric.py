"""``simulate --actuation electric`` and ``energy --actuation electric``: the arm on its
electric actuators (``excavator.analysis.electric``), streamed, with the ledger from the
battery to the arm and the motors' heat."""

from __future__ import annotations

import argparse
import time
from collections.abc import Iterator
from functools import partial
from typing import TYPE_CHECKING, Any

from excavator.cli.common import (
    controller_payload,
    joint_reference,
    machine_model,
    move_piece,
    moving_joints,
    table_layout,
    write_text,
)
from excavator.cli.registry import Failures

if TYPE_CHECKING:
    import numpy as np

    from excavator.analysis.electric import ElectricPiece
    from excavator.dynamics.model import ExcavatorModel
    from excavator.io.output import Outputs

__all__ = ["electric_energy", "electric_simulate"]


def _run(args: argparse.Namespace) -> tuple[ExcavatorModel, Any, Iterator[ElectricPiece]]:
    """The plant, its drive and the simulation's pieces, from the command's options."""
    import numpy as np

    from excavator.analysis.electric import (
        ElectricController,
        electric_pieces,
        engine_electric_pieces,
    )
    from excavator.dynamics.model import load_model
    from excavator.electric.drive import drive_of
    from excavator.electric.power import battery_of

    plant = machine_model(args)
    drive = drive_of(plant.params)
    steps = round(args.duration / args.dt)
    if args.trajectory is not None:
        whole = joint_reference(plant, args.trajectory, args.dt)
        steps = len(whole.q) - 1

        def reference(start: int, stop: int) -> Any:
            return whole.piece(start, stop)

    else:
        reference = partial(move_piece, plant.params, args.dt, args.period)

    gains = getattr(args, "gains", None) or (900.0, 60.0)
    known = hasattr(args, "controller_payload")  # simulate's; energy's controller knows
    payload = controller_payload(args, plant) if known else plant.payload_mass
    controller = ElectricController(load_model(plant.params, payload), drive, *gains)
    first = reference(0, 1)
    offset = np.radians(getattr(args, "perturb", 0.0)) * moving_joints(plant.params)
    x0 = np.concatenate([first.q[0] + offset, first.qd[0]])
    battery = battery_of(plant.params)
    if _on_engine(plant, args.integrator):
        pieces = engine_electric_pieces(plant, controller, battery, reference, x0, steps)
    else:
        pieces = electric_pieces(plant, controller, battery, reference, x0, steps, args.integrator)
    return plant, drive, pieces


def _on_engine(plant: ExcavatorModel, integrator: str) -> bool:
    """Whether the electric step runs on the engine: the extra ``[engine]`` installed, RK4,
    and a machine of the engine's structure (a swing cylinder, every link's full inertia);
    else the NumPy path."""
    params = plant.params
    if integrator != "rk4" or params.swing_fixed or params.planar_links:
        return False
    try:
        import casadi  # noqa: F401
    except ImportError:
        return False
    return True


def _period(args: argparse.Namespace) -> float:
    """The cycle's period (s): the move's, or a trajectory's whole length."""
    return args.period if args.trajectory is None else float("inf")


def _what(args: argparse.Namespace, plant: ExcavatorModel) -> str:
    loop = "the move" if args.trajectory is None else args.trajectory.name
    if args.trajectory is None and args.period != 3.0:
        loop += f" in {args.period:g} s"
    off = getattr(args, "perturb", 0.0)
    start = f", start {off:g} deg off" if off else ""
    return (
        f"Electric actuation tracking {loop}: payload {plant.payload_mass:.2f} kg, dt "
        f"{args.dt:g} s{start}, {plant.params.path.name}"
    )


def electric_simulate(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.electric import ELECTRIC_COLUMNS
    from excavator.io.electric import ElectricTotals, electric_summary
    from excavator.io.tables import absent_columns, write_electric

    started = time.perf_counter()
    plant, drive, pieces = _run(args)
    totals = ElectricTotals(plant.params, drive, args.dt, _period(args))

    def matrices() -> Iterator[np.ndarray]:
        for piece in pieces:
            totals.add(piece)
            yield piece.matrix()

    absent = absent_columns(plant.params) | {
        f"motor_{name}1" for name in ("speed", "torque", "power") if plant.params.swing_fixed
    }
    write_electric(
        outputs.open(args.output),
        matrices(),
        ELECTRIC_COLUMNS,
        frozenset(absent),
        args.format,
        args.dt,
        _what(args, plant),
        lambda: electric_summary(totals, time.perf_counter() - started),
        table_layout(args),
    )
    return ()


def electric_energy(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.io.electric import ElectricTotals, ledger_text

    plant, drive, pieces = _run(args)
    totals = ElectricTotals(plant.params, drive, args.dt, _period(args))
    for piece in pieces:
        totals.add(piece)
    head = f"Energy ledger, {_what(args, plant)[0].lower()}{_what(args, plant)[1:]}"
    return write_text(outputs, args, ledger_text(totals, head, args.format))
