"""The motion: the forces along the move or a trajectory (``forces``), its simulation under
cylinder forces or hydraulics (``simulate``) and the hydraulic energy ledger (``energy``)."""

from __future__ import annotations

import argparse
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

from excavator.cli import options
from excavator.cli.common import (
    controller_payload,
    hydraulic_run,
    joint_reference,
    machine_model,
    move_piece,
    moving_joints,
    need_engine,
    stability_columns,
    table_layout,
    write_text,
)
from excavator.cli.registry import Command, Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from collections.abc import Iterator

    from excavator.analysis.simulation import Simulation
    from excavator.cli.registry import Size
    from excavator.dynamics.model import ExcavatorModel
    from excavator.io.output import Outputs
    from excavator.machine.parameters import Parameters


def _loop(args: argparse.Namespace) -> str:
    """What a hydraulic run follows, for its title."""
    if args.spool is not None:
        return f"spools from {args.spool.name}"
    return "tracking the move" if args.trajectory is None else f"tracking {args.trajectory.name}"


def _hydraulic(args: argparse.Namespace) -> tuple[Any, ExcavatorModel, float]:
    """The hydraulic simulation of ``simulate --actuation hydraulic`` and ``energy``, with
    its wall time (s)."""
    model = machine_model(args)
    reference, duration = None, args.duration
    if args.trajectory is not None:
        reference = joint_reference(model, args.trajectory, args.dt)
        duration = (len(reference.q) - 1) * args.dt
    elif args.period != 3.0:  # MOVE_PERIOD
        from excavator.analysis.simulation import move_reference

        reference = move_reference(model.params, args.dt, round(duration / args.dt), 0, args.period)
    sim, wall = hydraulic_run(model, args.dt, duration, args.feedback, args.spool, reference)
    return sim, model, wall


def _simulate_hydraulic(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.actuation import BYTES_PER_STEP, HYDRAULIC_COLUMNS
    from excavator.budget import require
    from excavator.io.reports import hydraulic_summary
    from excavator.io.tables import write_hydraulic

    if args.html is not None:
        require(round(args.duration / args.dt) * BYTES_PER_STEP, "a playback page")
    sim, model, wall = _hydraulic(args)
    loop = _loop(args)
    title = (
        f"Hydraulic actuation, {loop}: payload {model.payload_mass:.2f} kg, dt {args.dt:g} s, "
        f"feedback {args.feedback:g} 1/s, {model.params.path.name}"
    )
    out = outputs.open(args.output)
    if args.html is not None:
        _hydraulic_page(sim, model, outputs.open(args.html), args.colour)
    write_hydraulic(
        out,
        sim.table,
        HYDRAULIC_COLUMNS,
        args.format,
        args.dt,
        title,
        hydraulic_summary(sim, model, wall),
        table_layout(args),
    )
    return ()


def _hydraulic_page(sim: Any, model: ExcavatorModel, html: Any, colour: str) -> None:
    from excavator.viewer.page import PRESSURE_LEGEND, write_page
    from excavator.viewer.scene import pressure_colours

    extra: dict[str, Any] = {}
    if colour == "pressure":
        colours = pressure_colours(sim.sides("pA"), sim.sides("pB"), model.params.relief_pressure)
        extra = {"colours": colours, "legend": PRESSURE_LEGEND}
    write_page(model, sim.operation(model), html, title="excavator: hydraulic move", **extra)


def _simulate_batch(args: argparse.Namespace, outputs: Outputs, steps: int) -> Failures:
    """``simulate --batch N``: N runs on the compiled engine from random starts, summarised."""
    import numpy as np

    from excavator.analysis.simulation import move_reference
    from excavator.budget import require
    from excavator.hydraulics.cylinders import CYLINDERS
    from excavator.io.reports import batch_report
    from excavator.kinematics.frames import link_poses

    require(args.batch * (steps + 1) * 160, f"a batch of {args.batch} runs of {steps} steps")
    need_engine("--batch")
    from excavator.engine import build_engine, simulate_batch

    plant = machine_model(args)
    controller = float(controller_payload(args, plant))
    reference = move_reference(plant.params, args.dt, steps)
    rng = np.random.default_rng(args.perturb_seed)
    offsets = np.radians(rng.normal(0.0, abs(args.perturb), (args.batch, 4)))
    x0 = np.concatenate(
        [reference.q[0] + offsets, np.tile(reference.qd[0], (args.batch, 1))], axis=1
    )
    states, forces = simulate_batch(
        build_engine(plant),
        reference,
        x0,
        steps,
        np.full(args.batch, plant.payload_mass),
        np.full(args.batch, controller),
        args.gains[0],
        args.gains[1],
        integrator=args.integrator,
    )
    point3 = link_poses(plant.params, states[:, :, :4].reshape(-1, 4))["bucket"][1]
    target = link_poses(plant.params, reference.q)["bucket"][1]
    error = np.linalg.norm(point3.reshape(args.batch, steps + 1, 3) - target, axis=2)
    late = (np.arange(steps + 1) * args.dt) >= min(1.0, steps * args.dt)
    worst = error[:, late].max(axis=1)
    peaks = np.abs(forces).max(axis=(0, 1))
    summary = {
        "runs": args.batch,
        "seed": args.perturb_seed,
        "perturb_deg": args.perturb,
        "error_after_1s_m": {
            "median": float(np.median(worst)),
            "p95": float(np.percentile(worst, 95)),
            "max": float(worst.max()),
        },
        "peak_force_N": dict(zip(CYLINDERS, map(float, peaks), strict=True)),
    }
    title = (
        f"{args.batch} simulated move operations on the compiled engine, each started "
        f"N(0, {abs(args.perturb):g} deg) off per joint (seed {args.perturb_seed}), dt "
        f"{args.dt:g} s, {args.integrator}, {steps} steps, plant payload "
        f"{plant.payload_mass:.2f} kg, controller payload {controller:.2f} kg"
    )
    return write_text(outputs, args, batch_report(summary, title, args.format))


def _stepper(params: Parameters) -> Any:
    """What steps ``simulate``: the compiled engine where the extra ``[engine]`` is
    installed (uncompiled, with one line on stderr, where no C compiler is found), else the
    NumPy path of the core install. A machine the engine does not model (a fixed swing, a
    planar inertia, no circuit) is stepped on the NumPy path."""
    from excavator.analysis.simulation import engine_pieces, simulate_pieces

    if params.swing_fixed or params.planar_links or params.circuit is None:
        return simulate_pieces
    try:
        import casadi  # noqa: F401
    except ImportError:
        return simulate_pieces
    return engine_pieces


def _kept(pieces: Iterator[Simulation], kept: list[Simulation]) -> Iterator[Simulation]:
    for piece in pieces:
        kept.append(piece)
        yield piece


def _forces_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--samples",
        metavar="N",
        type=options.samples,
        default=301,
        help="samples from 0 to the duration, both ends included (default: 301)",
    )
    parser.add_argument(
        "--duration",
        metavar="S",
        type=options.duration,
        default=3.0,
        help="duration in s (default: 3, one period of the path)",
    )
    options.formats(parser, "table", "csv", "json", "markdown")
    parser.add_argument(
        "--trajectory",
        metavar="FILE",
        type=Path,
        help="your own operation instead of the move: a CSV of t,x3,y3,z3,pitch "
        "or t,q1,q2,q3,q4 (SI), optionally with fx,fy,fz",
    )
    options.tip_force(parser, "force on the machine at the tooth tip, N in frame I (y up)")
    parser.add_argument(
        "--strict",
        action="store_true",
        help="exit 1 if a cylinder leaves its stroke, exceeds relief pressure "
        "or nears toggle, or the machine would tip (the table is written all the same)",
    )
    parser.add_argument(
        "--linkage-masses",
        action="store_true",
        help="give the six-bar's links and the cylinders' barrels and rods the masses of the "
        "file's linkage_masses section (default: none, as the paper)",
    )
    options.stance(parser)
    options.table_fit(parser)
    from excavator.dynamics.algorithms import METHODS  # imports Pinocchio: inside main's handlers

    parser.add_argument(
        "--method",
        choices=METHODS,
        default="rnea",
        help="inverse dynamics: Pinocchio's RNEA, or the paper's Lagrange, "
        "Gibbs-Appell/Kane or virtual work (default: rnea)",
    )
    options.output(parser)


def forces(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    from excavator.analysis.operation import STREAM_CHUNK, fine_samples, move_operation_chunks
    from excavator.cli.progress import progress
    from excavator.io.tables import write_report

    model = machine_model(args)
    method = "" if args.method == "rnea" else f", method {args.method}"
    tip = None if args.tip_force is None else np.array(args.tip_force)
    linkage = args.linkage_masses
    if linkage and model.params.linkage_masses is None:
        raise ExcavatorError(
            f"--linkage-masses: {model.params.path.name} has no linkage_masses section (the "
            "shipped mini_excavator.yaml has one to copy)"
        )
    if args.trajectory is None:
        pieces = move_operation_chunks(
            model, args.samples, args.duration, args.method, tip, linkage_masses=linkage
        )
        fine = fine_samples(args.duration, args.samples)
        motion = None
        if fine > args.samples:
            motion = move_operation_chunks(
                model, fine, args.duration, args.method, tip, linkage_masses=linkage
            )
        what = f"{_move_name(model.params)}: {args.samples} samples over {args.duration:g} s"
    else:
        from excavator.analysis.trajectory import load_trajectory, trajectory_pieces

        trajectory = load_trajectory(args.trajectory, model.params)
        pieces = trajectory_pieces(model, trajectory, args.method, tip, linkage_masses=linkage)
        fine = fine_samples(float(trajectory.t[-1] - trajectory.t[0]), len(trajectory.t))
        motion = None
        if fine > len(trajectory.t):
            motion = trajectory_pieces(
                model, trajectory, args.method, tip, linkage_masses=linkage, samples=fine
            )
        what = f"Trajectory {args.trajectory.name}: {len(trajectory.t)} samples"
    extra = "" if tip is None else f", tip force {args.tip_force} N"
    extra += ", with the links' and cylinders' masses" if linkage else ""
    title = f"{what}, payload {model.payload_mass:.2f} kg, {model.params.path.name}{method}{extra}"
    margin = stability_columns(args, model, tip)
    if margin is not None:
        title += f", blade {args.blade}, slew {args.slew:g} deg"
    stream = outputs.open(args.output)
    count = -(-(args.samples if args.trajectory is None else len(trajectory.t)) // STREAM_CHUNK)
    shown = progress(args, "samples")(pieces, count)
    totals = write_report(
        stream, model.params, shown, args.format, title, margin, table_layout(args), motion
    )
    return [f"infeasible: {v.describe()}" for v in totals.violations] if args.strict else []


def _move_name(params: Parameters, loaded: bool = True) -> str:
    """What the move is, for a title: the paper's (eq. 33), or a fitted one, said so."""
    if params.move is None:
        return "Loaded move operation (eq. 33)" if loaded else "move operation"
    (x0, y0), a = params.move["centre"], params.move["amplitude"]
    view = ", in the side view" if params.move.get("side") else ""
    move = (
        f"move of eq. 33's form fitted to {params.path.name}{view} (centre {x0:.3g}, "
        f"{y0:.3g} m, amplitude {a:.3g} m; not the paper's path)"
    )
    return f"Loaded {move}" if loaded else move


def fit_move(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.kinematics.fitting import fitted_move
    from excavator.machine.parameters import load_parameters

    params = load_parameters(args.params)
    move = fitted_move(params)
    if move is None:
        raise ExcavatorError(
            f"{params.path.name}: no figure-of-eight of eq. 33's form fits within its reach "
            "and joint limits, however small"
        )
    (x0, y0), a = move["centre"], move["amplitude"]
    view = "\n# In the side view (x forward, y up): the swing is fixed." if move["side"] else ""
    text = (
        f"# A figure-of-eight of eq. 33's form fitted to {params.path.name}: the paper's\n"
        "# centre and amplitude scaled by its arm (l_12 + l_23), the amplitude halved until\n"
        f"# every sample is within reach and the joint limits.{view} Add to the file.\n"
        "move:\n"
        f"  centre: {{value: [{x0:.6g}, {y0:.6g}], unit: m, symbol: '(x0, y0)', "
        "assumption: 'eq. 33 scaled to this machine (excavator fit-move)'}\n"
        f"  amplitude: {{value: {a:.6g}, unit: m, symbol: a, "
        "assumption: 'eq. 33 scaled to this machine (excavator fit-move)'}\n"
    )
    return write_text(outputs, args, text)


def _fit_move_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    options.output(parser)


def _forces_size(args: argparse.Namespace) -> Size:
    """--samples of the move; a trajectory's rows, measured by pilots on the move."""
    from excavator.cli.registry import Size

    if args.trajectory is None:
        return Size("--samples", "samples", args.samples, "samples", float, (11, 2011), 20_000)
    return Size(
        "--trajectory",
        "samples",
        _rows(args.trajectory),
        "samples",
        float,
        (11, 2011),
        20_000,
        pilot_args={"trajectory": None, "duration": 3.0},
        advice="use a shorter --trajectory file",
    )


def _rows(path: Path) -> int:
    """The lines of a regular file, read in blocks (0 for a device or a FIFO, which may never
    end, or where it cannot be read: their own errors come when it is loaded)."""
    import stat

    try:
        if not stat.S_ISREG(path.stat().st_mode):
            return 0
        with path.open("rb") as file:
            return sum(block.count(b"\n") for block in iter(lambda: file.read(1 << 20), b""))
    except OSError:
        return 0


def _simulate_size(args: argparse.Namespace) -> Size | None:
    """--duration in steps of --dt, or --batch in runs of its steps; a trajectory's own."""
    from excavator.cli.registry import Size

    if getattr(args, "trajectory", None) is not None or getattr(args, "spool", None) is not None:
        return None  # as long as the user's file: bounded by the memory budget as it is read
    steps = partial(_steps, args.dt)
    if getattr(args, "batch", None) is not None:
        each = steps(args.duration)
        return Size("--batch", "batch", args.batch, "env-steps", lambda n: n * each, (2, 12), 6e5)
    pilot = (10 * args.dt, 1010 * args.dt)
    return Size("--duration", "duration", args.duration, "steps", steps, pilot, 20_000, False)


def _steps(dt: float, duration: float) -> float:
    return duration / dt


def _simulate_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--actuation",
        choices=("force", "hydraulic", "electric"),
        default="force",
        help="force: ideal cylinder forces; hydraulic: valves, pump and oil from the parameter "
        "file's hydraulics section (needs the [engine] extra); electric: motors turning "
        "screws, from its electric section (default: force)",
    )
    options.hydraulic(parser)
    options.period(parser)
    options.stance(parser)
    options.table_fit(parser)
    parser.add_argument(
        "--controller-payload",
        choices=options.PAYLOADS,
        help="payload the controller's model assumes (default: the plant's)",
    )
    parser.add_argument(
        "--gains",
        metavar="KP,KD",
        default=None,
        type=options.numbers(2, options.gain, "two gains KP,KD"),
        help="PD gains on every joint, 1/s^2 and 1/s (default: 400,40; 900,60 with "
        "--actuation electric)",
    )
    parser.add_argument(
        "--perturb",
        metavar="DEG",
        type=options.angle,
        default=2.0,
        help="start each joint this far off the path (default: 2)",
    )
    parser.add_argument(
        "--duration",
        metavar="S",
        type=options.duration,
        default=3.0,
        help="simulated time (default: 3)",
    )
    parser.add_argument(
        "--dt",
        metavar="S",
        type=options.step,
        default=1e-3,
        help="control and integration step (default: 0.001)",
    )
    _integrator(parser)
    parser.add_argument(
        "--batch",
        metavar="N",
        type=options.whole(1, 100_000),
        help="run N simulations at once on the compiled engine (the [engine] extra), each "
        "started --perturb deg off at random, and print the distribution of their errors",
    )
    parser.add_argument(
        "--perturb-seed",
        metavar="S",
        type=options.whole(0, 2**32 - 1),
        default=0,
        help="seed of the batch's random starts (default: 0)",
    )
    options.formats(parser, "table", "csv", "json", "markdown")
    parser.add_argument(
        "--html",
        metavar="FILE",
        type=Path,
        help="also write a playback page of the simulated motion",
    )
    options.colour(parser)
    options.output(parser)


def simulate(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import time

    import numpy as np

    from excavator.analysis.simulation import BYTES_PER_STEP, ComputedTorque
    from excavator.budget import require
    from excavator.dynamics.model import load_model
    from excavator.io.reports import simulation_summary
    from excavator.io.tables import write_simulation

    steps = round(args.duration / args.dt)
    if steps < 1:
        raise ExcavatorError(f"--dt {args.dt:g} s is longer than --duration {args.duration:g} s")
    electric = args.actuation == "electric"
    args.gains = args.gains or ([900.0, 60.0] if electric else [400.0, 40.0])
    _period_or_trajectory(args)
    if args.actuation != "force" and args.batch is not None:
        raise ExcavatorError("--batch needs --actuation force")
    if args.actuation == "hydraulic":
        return _simulate_hydraulic(args, outputs)
    if args.actuation == "electric":
        from excavator.cli.electric import electric_simulate

        for option, given in (("--spool", args.spool), ("--html", args.html)):
            if given is not None:
                raise ExcavatorError(f"{option} needs --actuation hydraulic or force")
        return electric_simulate(args, outputs)
    for option, given in (
        ("--spool", args.spool is not None),
        ("--trajectory", args.trajectory is not None),
        ("--colour pressure", args.colour == "pressure"),
    ):
        if given:
            raise ExcavatorError(f"{option} needs --actuation hydraulic or electric")
    if args.batch is not None:
        return _simulate_batch(args, outputs, steps)
    if args.html is not None:
        require(steps * BYTES_PER_STEP, f"a playback page of {steps} steps")
    plant = machine_model(args)
    controller = ComputedTorque(
        load_model(plant.params, controller_payload(args, plant)), *args.gains
    )
    out = outputs.open(args.output)
    html = None if args.html is None else outputs.open(args.html)
    reference = partial(move_piece, plant.params, args.dt, args.period)
    start = reference(0, 1)
    pieces = _stepper(plant.params)(
        plant,
        controller,
        reference,
        start.q[0] + np.radians(args.perturb) * moving_joints(plant.params),
        start.qd[0],
        steps,
        args.integrator,
    )
    from excavator.analysis.simulation import STREAM_STEPS
    from excavator.cli.progress import progress

    pieces = iter(progress(args, "steps")(pieces, -(-steps // STREAM_STEPS)))
    kept: list[Simulation] = []
    if html is not None:
        pieces = _kept(pieces, kept)
    title = (
        f"Simulated {_move_name(plant.params, loaded=False)}: plant payload "
        f"{plant.payload_mass:.2f} kg, controller "
        f"payload {controller.model.payload_mass:.2f} kg, gains {args.gains[0]:g},"
        f"{args.gains[1]:g}, start {args.perturb:g} deg off, dt {args.dt:g} s, "
        f"{args.integrator}"
    )
    margin = stability_columns(args, plant)
    write_simulation(
        out,
        pieces,
        args.format,
        args.dt,
        title,
        simulation_summary(time.perf_counter()),
        margin,
        table_layout(args),
    )
    if html is not None:
        from excavator.analysis.simulation import joined
        from excavator.viewer.page import write_page

        write_page(plant, joined(kept).operation(), html, title="excavator: simulated move")
    return ()


def _integrator(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--integrator",
        choices=("rk4", "euler"),
        default="rk4",
        help="RK4, or semi-implicit Euler for long runs (default: rk4; force and electric "
        "actuation)",
    )


def _energy_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--actuation",
        choices=("hydraulic", "electric"),
        default="hydraulic",
        help="hydraulic: the circuit's ledger, from the pump's shaft (needs the [engine] "
        "extra); electric: from the battery (default: hydraulic)",
    )
    _integrator(parser)
    options.period(parser)
    parser.add_argument(
        "--duration",
        metavar="S",
        type=options.duration,
        default=3.0,
        help="simulated time (default: 3)",
    )
    parser.add_argument(
        "--dt", metavar="S", type=options.step, default=1e-3, help="control step (default: 0.001)"
    )
    options.hydraulic(parser)
    options.formats(parser, "table", "json")
    options.output(parser)


def _period_or_trajectory(args: argparse.Namespace) -> None:
    if args.trajectory is not None and args.period != 3.0:
        raise ExcavatorError("--period slows the move: a --trajectory file has its own times")


def energy(args: argparse.Namespace, outputs: Outputs) -> Failures:
    _period_or_trajectory(args)
    if args.actuation == "electric":
        from excavator.cli.electric import electric_energy

        if args.spool is not None:
            raise ExcavatorError("--spool needs --actuation hydraulic")
        return electric_energy(args, outputs)
    from excavator.analysis.actuation import cycle_ledgers, ledger
    from excavator.hydraulics.circuit import circuit_of
    from excavator.io.reports import ledger_report

    sim, model, _ = _hydraulic(args)
    efficiency = circuit_of(model.params).pump_efficiency
    book, cycles = ledger(sim, efficiency), cycle_ledgers(sim, efficiency)
    head = (
        f"Energy ledger, hydraulic actuation, {_loop(args)}, {sim.column('t')[-1]:g} s, "
        f"{model.params.path.name}"
    )
    return write_text(outputs, args, ledger_report(book, cycles, head, args.format))


FORCES = Command(
    "forces",
    "cylinder-force table of the loaded move operation",
    _forces_arguments,
    forces,
    (
        "excavator forces --samples 7 --width 80",
        "excavator forces --format csv --output forces.csv",
        "excavator forces --payload none --linkage-masses --strict",
    ),
    machine=True,
    size=_forces_size,
)

SIMULATE = Command(
    "simulate",
    "track the move operation under cylinder forces (ABA)",
    _simulate_arguments,
    simulate,
    (
        "excavator simulate --duration 1 --width 80",
        "excavator simulate --actuation hydraulic --format csv > hydraulic.csv",
        "excavator simulate --batch 20 --format json",
    ),
    machine=True,
    size=_simulate_size,
)

ENERGY = Command(
    "energy",
    "the energy ledger of the move under hydraulic actuation (needs the [engine] extra)",
    _energy_arguments,
    energy,
    (
        "excavator energy",
        "excavator energy --format json",
    ),
    machine=True,
    size=_simulate_size,
)

FIT_MOVE = Command(
    "fit-move",
    "a figure-of-eight of eq. 33's form for a machine the paper's move does not fit",
    _fit_move_arguments,
    fit_move,
    (
        "excavator fit-move",
        "excavator fit-move --params my_machine.yaml >> my_machine.yaml",
    ),
    machine=False,
)

COMMANDS = (
    FORCES,
    SIMULATE,
    ENERGY,
    FIT_MOVE,
)
