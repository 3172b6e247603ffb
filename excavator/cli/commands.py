"""The commands of the command line, one function each: ``args`` and the run's outputs in,
the ``--strict`` failures out.

Each imports what it needs when it runs, so that ``excavator forces`` loads neither the
viewer, nor matplotlib, nor the formulations. A command writes its data to
``outputs.open(args.output)`` (stdout by default) and its side files through the same
``outputs``, which commits them all when the command returns, or none if it raises. It
returns the lines that make the run fail after the data is written (``--strict``).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

from excavator.errors import ExcavatorError
from excavator.io.output import Outputs

if TYPE_CHECKING:
    from pathlib import Path

    import numpy as np

    from excavator.analysis.operation import Operation
    from excavator.analysis.simulation import Reference, Simulation
    from excavator.analysis.stability import Stability
    from excavator.dynamics.model import ExcavatorModel
    from excavator.io.layout import Layout
    from excavator.io.tables import SimulationTotals
    from excavator.machine.parameters import Parameters

__all__ = ["COMMANDS"]

Failures = Sequence[str]


def _load(args: argparse.Namespace) -> str | float:
    """The payload the machine options ask for: a rated heap, or --payload-mass."""
    payload: str | float = args.payload if args.payload_mass is None else args.payload_mass
    return payload


def _model(args: argparse.Namespace) -> ExcavatorModel:
    from excavator.dynamics.model import load_model

    return load_model(args.params, _load(args), args.soil_density)


def _text(outputs: Outputs, args: argparse.Namespace, text: str) -> Failures:
    """Write a command's whole ``text`` to its output: nothing fails afterwards. In the table
    format, its prose lines (those with no aligned columns) wrap to the terminal's width."""
    if getattr(args, "format", None) == "table":  # not CSV, JSON, URDF, MJCF nor a log
        text = _wrapped(text, args)
    outputs.open(args.output).write(text)
    return ()


def _wrapped(text: str, args: argparse.Namespace) -> str:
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


def forces(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    from excavator.analysis.operation import STREAM_CHUNK, move_operation_chunks
    from excavator.cli.progress import progress
    from excavator.io.tables import write_report

    model = _model(args)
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
        what = f"Loaded move operation (eq. 33): {args.samples} samples over {args.duration:g} s"
    else:
        from excavator.analysis.trajectory import load_trajectory, trajectory_pieces

        trajectory = load_trajectory(args.trajectory, model.params)
        pieces = trajectory_pieces(model, trajectory, args.method, tip, linkage_masses=linkage)
        what = f"Trajectory {args.trajectory.name}: {len(trajectory.t)} samples"
    extra = "" if tip is None else f", tip force {args.tip_force} N"
    extra += ", with the links' and cylinders' masses" if linkage else ""
    title = f"{what}, payload {model.payload_mass:.2f} kg, {model.params.path.name}{method}{extra}"
    margin = _stability(args, model, tip)
    if margin is not None:
        title += f", blade {args.blade}, slew {args.slew:g} deg"
    stream = outputs.open(args.output)
    count = -(-(args.samples if args.trajectory is None else len(trajectory.t)) // STREAM_CHUNK)
    shown = progress(args, "samples")(pieces, count)
    totals = write_report(stream, model.params, shown, args.format, title, margin, _layout(args))
    return [f"infeasible: {v.describe()}" for v in totals.violations] if args.strict else []


def _layout(args: argparse.Namespace) -> Layout:
    """The table's fit: --width (else COLUMNS, else stdout's terminal where the table goes to
    stdout, else 100), --columns or --wide."""
    from excavator.io.layout import Layout, terminal_width

    groups = "all" if args.wide else args.columns
    return Layout(terminal_width(args.width, sys.stdout if args.output is None else None), groups)


def _stability(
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


def digging_forces(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json

    from excavator.analysis.digging import digging_forces
    from excavator.machine.parameters import load_parameters

    params = load_parameters(args.params)
    forces = digging_forces(params, args.samples)
    if args.format == "json":
        return _text(outputs, args, json.dumps(forces.as_dict(), indent=1) + "\n")
    summary = forces.as_dict()
    lines = [
        f"Digging forces at relief pressure {params.relief_pressure / 1e6:g} MPa "
        "(ISO 6015 style, force at the tooth tip)",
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
    return _text(outputs, args, "\n".join(lines) + "\n")


def lift_chart(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.lift_chart import lift_chart
    from excavator.dynamics.model import load_model
    from excavator.io.lift_charts import chart_text

    model = load_model(args.params, "none")
    return _text(outputs, args, chart_text(lift_chart(model), args.format, model.params.path.name))


def envelope(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json

    from excavator.analysis.envelope import envelope_extremes
    from excavator.cli.progress import progress
    from excavator.hydraulics.cylinders import CYLINDERS

    model = _model(args)
    out = outputs.open(args.output)
    plot = None if args.plot is None else outputs.open_binary(args.plot)
    result = envelope_extremes(model, args.grid, progress(args, "poses"))
    if plot is not None:
        from excavator.io.plots import plot_envelope

        plot_envelope(result, plot)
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
    if args.format == "json":
        out.write(json.dumps({"poses": result.poses, "worst": rows}, indent=1) + "\n")
        return ()
    lines = [
        f"Static cylinder forces (gravity and payload {model.payload_mass:.2f} kg) over "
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
    out.write(_wrapped("\n".join(lines), args) + "\n")
    return ()


def _summary(started: float) -> Callable[[SimulationTotals], str]:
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


def simulate(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import time
    from functools import partial

    import numpy as np

    from excavator.analysis.simulation import BYTES_PER_STEP, ComputedTorque, simulate_pieces
    from excavator.budget import require
    from excavator.dynamics.model import load_model
    from excavator.io.tables import write_simulation

    steps = round(args.duration / args.dt)
    if steps < 1:
        raise ExcavatorError(f"--dt {args.dt:g} s is longer than --duration {args.duration:g} s")
    if args.actuation == "hydraulic":
        if args.batch is not None:
            raise ExcavatorError("--batch needs --actuation force")
        return _simulate_hydraulic(args, outputs)
    for option, given in (
        ("--spool", args.spool is not None),
        ("--trajectory", args.trajectory is not None),
        ("--colour pressure", args.colour == "pressure"),
    ):
        if given:
            raise ExcavatorError(f"{option} needs --actuation hydraulic")
    if args.batch is not None:
        return _simulate_batch(args, outputs, steps)
    if args.html is not None:
        require(steps * BYTES_PER_STEP, f"a playback page of {steps} steps")
    plant = _model(args)
    controller = ComputedTorque(load_model(plant.params, _model_payload(args, plant)), *args.gains)
    out = outputs.open(args.output)
    html = None if args.html is None else outputs.open(args.html)
    reference = partial(_reference, plant.params, args.dt, steps)
    start = reference(0, 1)
    pieces = simulate_pieces(
        plant,
        controller,
        reference,
        start.q[0] + np.radians(args.perturb),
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
        f"Simulated move operation: plant payload {plant.payload_mass:.2f} kg, controller "
        f"payload {controller.model.payload_mass:.2f} kg, gains {args.gains[0]:g},"
        f"{args.gains[1]:g}, start {args.perturb:g} deg off, dt {args.dt:g} s, "
        f"{args.integrator}"
    )
    margin = _stability(args, plant)
    write_simulation(
        out,
        pieces,
        args.format,
        args.dt,
        title,
        _summary(time.perf_counter()),
        margin,
        _layout(args),
    )
    if html is not None:
        from excavator.analysis.simulation import joined
        from excavator.viewer.page import write_page

        write_page(plant, joined(kept).operation(), html, title="excavator: simulated move")
    return ()


def _loop(args: argparse.Namespace) -> str:
    """What a hydraulic run follows, for its title."""
    if args.spool is not None:
        return f"spools from {args.spool.name}"
    return "tracking the move" if args.trajectory is None else f"tracking {args.trajectory.name}"


def _hydraulic(args: argparse.Namespace) -> tuple[Any, ExcavatorModel, float]:
    """The hydraulic simulation of ``simulate --actuation hydraulic`` and ``energy``, with
    its wall time (s)."""
    model = _model(args)
    reference, duration = None, args.duration
    if args.trajectory is not None:
        reference = _joint_reference(model, args.trajectory, args.dt)
        duration = (len(reference.q) - 1) * args.dt
    sim, wall = _hydraulic_run(model, args.dt, duration, args.feedback, args.spool, reference)
    return sim, model, wall


def _need_engine(what: str) -> None:
    """One line, exit 2, where the extra ``[engine]`` (casadi) that ``what`` needs is missing."""
    try:
        import casadi  # noqa: F401
    except ImportError:
        raise ExcavatorError(f"{what} needs the engine: pip install 'excavator[engine]'") from None


def _hydraulic_run(
    model: ExcavatorModel,
    dt: float,
    duration: float,
    feedback: float,
    spool: Path | None,
    reference: Reference | None = None,
) -> tuple[Any, float]:
    import time

    _need_engine("--actuation hydraulic")
    from excavator.analysis.actuation import hydraulic_simulation, load_spools
    from excavator.engine.actuation import build_hydraulic_engine

    spools = None if spool is None else load_spools(spool)
    if model.params.hydraulics is not None:
        build_hydraulic_engine(model)  # compiled (once per machine) before the clock starts
    start = time.perf_counter()
    sim = hydraulic_simulation(model, dt, duration, feedback, spools, reference=reference)
    return sim, time.perf_counter() - start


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


def _hydraulic_summary(sim: Any, model: ExcavatorModel, wall: float) -> str:
    import numpy as np

    from excavator.analysis.actuation import ledger
    from excavator.engine.circuit import circuit_of

    circuit = circuit_of(model.params)
    book = ledger(sim, circuit.pump_efficiency)
    t = sim.column("t")
    late = t >= min(1.0, t[-1])
    lines = [
        "peak pressure A/B [MPa]: "
        + ", ".join(
            f"{name} {sim.column(f'pA{k}').max() / 1e6:.2f}/{sim.column(f'pB{k}').max() / 1e6:.2f}"
            for k, name in enumerate(("swing", "boom", "stick", "bucket"), start=1)
        ),
        "peak |F| [kN]: "
        + ", ".join(
            f"{name} {np.abs(sim.column(f'force{k}')).max() / 1e3:.2f}"
            for k, name in enumerate(("swing", "boom", "stick", "bucket"), start=1)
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


def _simulate_hydraulic(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.actuation import BYTES_PER_STEP, HYDRAULIC_COLUMNS
    from excavator.budget import require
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
        _hydraulic_summary(sim, model, wall),
        _layout(args),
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


def energy(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json

    from excavator.analysis.actuation import cycle_ledgers, ledger
    from excavator.engine.circuit import circuit_of

    sim, model, _ = _hydraulic(args)
    efficiency = circuit_of(model.params).pump_efficiency
    book, cycles = ledger(sim, efficiency), cycle_ledgers(sim, efficiency)
    if args.format == "json":
        record: dict[str, Any] = {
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
        return _text(outputs, args, json.dumps(record, indent=1) + "\n")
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
    loop = _loop(args)
    head = (
        f"Energy ledger, hydraulic actuation, {loop}, {sim.column('t')[-1]:g} s, "
        f"{model.params.path.name}"
    )
    return _text(outputs, args, head + "\n\n" + "\n".join(rows) + "\n")


def _simulate_batch(args: argparse.Namespace, outputs: Outputs, steps: int) -> Failures:
    """``simulate --batch N``: N runs on the compiled engine from random starts, summarised."""
    import json

    import numpy as np

    from excavator.analysis.simulation import move_reference
    from excavator.budget import require
    from excavator.hydraulics.cylinders import CYLINDERS
    from excavator.kinematics.frames import link_poses

    require(args.batch * (steps + 1) * 160, f"a batch of {args.batch} runs of {steps} steps")
    try:
        from excavator.engine import build_engine, simulate_batch
    except ImportError:
        raise ExcavatorError("--batch needs the engine: pip install 'excavator[engine]'") from None
    plant = _model(args)
    controller = float(_model_payload(args, plant))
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
    if args.format == "json":
        return _text(outputs, args, json.dumps(summary, indent=1) + "\n")
    lines = [
        f"{args.batch} simulated move operations on the compiled engine, each started "
        f"N(0, {abs(args.perturb):g} deg) off per joint (seed {args.perturb_seed}), dt "
        f"{args.dt:g} s, {args.integrator}, {steps} steps, plant payload "
        f"{plant.payload_mass:.2f} kg, controller payload {controller:.2f} kg",
        "",
        "point-3 error, worst after 1 s: median {:.4f} mm, 95 % {:.4f} mm, max {:.4f} mm".format(
            *(1e3 * summary["error_after_1s_m"][k] for k in ("median", "p95", "max"))
        ),
        "peak |F| over all runs [kN]: "
        + ", ".join(f"{c} {f / 1e3:.3f}" for c, f in zip(CYLINDERS, peaks, strict=True)),
    ]
    return _text(outputs, args, "\n".join(lines) + "\n")


def _model_payload(args: argparse.Namespace, plant: ExcavatorModel) -> float:
    """The payload (kg) the controller's model assumes: --controller-payload, else the plant's."""
    if args.controller_payload is None:
        return plant.payload_mass
    from excavator.machine.payload import resolve_payload

    return resolve_payload(plant.params, args.controller_payload, args.soil_density)


def _reference(params: Parameters, dt: float, steps: int, start: int, stop: int) -> Reference:
    from excavator.analysis.simulation import move_reference

    return move_reference(params, dt, stop - 1, start)


def _kept(pieces: Iterator[Simulation], kept: list[Simulation]) -> Iterator[Simulation]:
    for piece in pieces:
        kept.append(piece)
        yield piece


def plot(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    from excavator.analysis.digging import digging_forces
    from excavator.analysis.operation import move_operation
    from excavator.dynamics.model import load_model
    from excavator.io.plots import (
        HYDRAULIC_PLOT_NAMES,
        PLOT_NAMES,
        STABILITY_PLOT_NAMES,
        plot_all,
        plot_hydraulic,
    )

    loaded = load_model(args.params, args.payload)
    empty = load_model(loaded.params, "none")
    hydraulic = None
    if args.actuation == "hydraulic":
        hydraulic, _ = _hydraulic_run(loaded, 1e-3, 3.0, 10.0, None)
    args.folder.mkdir(parents=True, exist_ok=True)
    names = PLOT_NAMES + (HYDRAULIC_PLOT_NAMES if hydraulic is not None else ())
    if loaded.params.whole_machine is not None:
        names += STABILITY_PLOT_NAMES
    streams = {name: outputs.open_binary(args.folder / name) for name in names}
    plot_all(
        loaded.params,
        move_operation(loaded),
        move_operation(empty),
        digging_forces(loaded.params),
        streams.__getitem__,
    )
    if loaded.params.whole_machine is not None:
        _plot_stability(loaded, empty, streams)
    if hydraulic is not None:
        column = hydraulic.column
        p_a, p_b, spool = (
            np.column_stack([column(f"{n}{k}") for k in range(1, 5)]) for n in ("pA", "pB", "spool")
        )
        plot_hydraulic(
            column("t"), p_a, p_b, spool, loaded.params.relief_pressure, streams.__getitem__
        )
    return ()


def _plot_stability(loaded: ExcavatorModel, empty: ExcavatorModel, streams: dict[str, Any]) -> None:
    """The rated lift chart and the move operation's stability margins, loaded and empty."""
    from excavator.analysis.lift_chart import lift_chart
    from excavator.analysis.operation import move_operation
    from excavator.analysis.stability import stability
    from excavator.dynamics.whole_machine import whole_machine
    from excavator.io.plots import plot_stability

    margins = {}
    for label, model in (("loaded", loaded), ("empty", empty)):
        op = move_operation(model)
        margins[f"{label}, blade up"] = stability(whole_machine(model), op.q, op.qd, op.qdd).margin
    plot_stability(lift_chart(loaded), op.t, margins, streams.__getitem__)


def mjcf(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.io.mjcf import mjcf_text

    model = _model(args)
    if args.linkage_masses and model.params.linkage_masses is None:
        raise ExcavatorError(
            f"--linkage-masses: {model.params.path.name} has no linkage_masses section (the "
            "shipped mini_excavator.yaml has one to copy)"
        )
    text = mjcf_text(model, linkage_masses=args.linkage_masses)
    _text(outputs, args, text)
    return ()


def urdf(args: argparse.Namespace, outputs: Outputs) -> Failures:
    return _text(outputs, args, _model(args).urdf)


def payload(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json

    from excavator.machine.parameters import load_parameters
    from excavator.machine.payload import bucket_load

    load = bucket_load(load_parameters(args.params), args.standard, args.soil_density)
    if args.format == "json":
        return _text(outputs, args, json.dumps(load.as_dict(), indent=1) + "\n")
    name = {"sae": "SAE J296 (1:1 repose)", "cece": "CECE (1:2 repose)"}[load.standard]
    return _text(
        outputs,
        args,
        f"Bucket load by {name}, soil {load.soil_density:g} kg/m^3\n"
        f"  struck volume V_s (eq. 30)  {load.struck_volume:.4f} m^3\n"
        f"  excess volume V_e (eq. 31)  {load.excess_volume:.4f} m^3\n"
        f"  heaped volume V_h           {load.heaped_volume:.4f} m^3\n"
        f"  mass m_C                    {load.mass:.2f} kg\n",
    )


def play(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import time

    from excavator.analysis.operation import move_operation
    from excavator.budget import require
    from excavator.dynamics.model import load_model
    from excavator.viewer.live import serve
    from excavator.viewer.page import write_page
    from excavator.viewer.scene import BYTES_PER_FRAME

    require(args.samples * BYTES_PER_FRAME, f"a playback of {args.samples} frames")
    legend = None
    if args.cycle:
        from excavator.viewer.cycle import CYCLE_LEGEND

        model, op, scene, title = _cycle_playback(args)
        legend = CYCLE_LEGEND
    else:
        model = load_model(args.params, args.payload)
        op, scene = move_operation(model, args.samples), None
        title = f"excavator: loaded move operation, payload {model.payload_mass:.2f} kg"
    if args.html is not None:
        page = outputs.open(args.html)
        if legend is None:
            write_page(model, op, page, speed=args.speed, title=title)
        else:
            write_page(model, op, page, args.speed, title, None, legend, scene)
        return ()
    with serve(model, op, speed=args.speed, scene=scene) as vis:
        say = (lambda text: None) if args.quiet else _say
        say(f"excavator play: viewer at {vis.url()} (Ctrl-C to stop)")
        if args.open:
            import webbrowser

            if not webbrowser.open(vis.url(), new=2):
                say(f"excavator play: no browser could be opened; open {vis.url()} yourself")
        while True:
            time.sleep(3600)


def _say(text: str) -> None:
    """One line for the user on stderr, at once."""
    print(text, file=sys.stderr, flush=True)


def _cycle_playback(args: argparse.Namespace) -> tuple[Any, ...]:
    """The model, operation, scene and title of ``play --cycle``: --samples frames."""
    from excavator.analysis.cycle import CycleSpec, dig_cycle
    from excavator.dynamics.model import load_model
    from excavator.machine.soils import load_soils
    from excavator.viewer.cycle import cycle_scene

    model = load_model(args.params, "none")
    soils = load_soils()
    if args.soil not in soils:
        raise ExcavatorError(
            f"--soil {args.soil!r}: no such soil; choose one of {', '.join(sorted(soils))}"
        )
    spec = CycleSpec()
    run = dig_cycle(model, soils[args.soil], spec, sum(spec.durations) / (args.samples - 1))
    title = f"excavator: dig-and-dump cycle in {args.soil}"
    return model, run.operation, cycle_scene(model, run, spec), title


def bench(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.operation import BYTES_PER_SAMPLE
    from excavator.budget import require
    from excavator.cli.bench import baselines_note, benchmark, format_rows
    from excavator.dynamics.model import load_model

    require(
        max(args.samples, args.pipeline_samples) * BYTES_PER_SAMPLE,
        f"a benchmark of {max(args.samples, args.pipeline_samples)} samples",
    )
    require(args.grid**3 * 160, f"a benchmark envelope of {args.grid}^3 poses")
    require(args.envs * 250 * 200, f"a benchmark batch of {args.envs} simulations")
    from excavator.cli.progress import progress

    rows = benchmark(
        load_model(),
        args.samples,
        args.pipeline_samples,
        args.repeats,
        args.envs,
        args.grid,
        progress(args, "stages"),
    )
    return _text(
        outputs,
        args,
        format_rows(rows, markdown=args.format == "markdown") + "\n" + baselines_note(rows),
    )


def convert(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.machine.pin_form import converted

    return _text(outputs, args, converted(args.file, args.to, args.unit))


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


"""Command name -> function(args) -> str | Output."""


def synth_log(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    _need_engine("synth-log (the hydraulic simulation)")
    from excavator.analysis.logs import log_text
    from excavator.analysis.synthetic import synthetic_log
    from excavator.dynamics.model import load_model

    model = load_model(args.params, "none")
    tip = None if args.tip_force is None else np.array(args.tip_force)
    reference, duration = None, 3.0
    if args.trajectory is not None:
        if args.fill_dump:
            raise ExcavatorError("--fill-dump cycles are the move's: not with --trajectory")
        reference = _joint_reference(model, args.trajectory)
        duration = (len(reference.q) - 1) * reference.dt
    columns = synthetic_log(
        model,
        args.payloads,
        args.seed,
        args.noise,
        tip_force=tip,
        duration=duration,
        reference=reference,
        fill_dump=args.fill_dump,
    )
    t = columns.pop("t")
    return _text(outputs, args, log_text(t, columns))


def _joint_reference(model: ExcavatorModel, path: Path, dt: float = 1e-3) -> Reference:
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


def excite(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    _need_engine("excite (the valves' rated flows)")
    from excavator.analysis.excitation import PERIOD, design_excitation, fourier
    from excavator.dynamics.model import load_model

    design = design_excitation(load_model(args.params, "none"), args.seed)
    t = np.arange(round(PERIOD / 1e-3) + 1) * 1e-3
    q, _, _ = fourier(design.coefficients, t)
    lines = ["t,q1,q2,q3,q4"] + [
        ",".join(repr(float(v)) for v in (ti, *qi)) for ti, qi in zip(t, q, strict=True)
    ]
    if not args.quiet:
        _say(
            f"excavator excite: regressor condition {design.condition:.3g} "
            f"(from {design.start:.3g} at the start)"
        )
    return _text(outputs, args, "\n".join(lines) + "\n")


def _fit_record(fit: Any, seconds: float) -> dict[str, Any]:
    from excavator.analysis.identification import PARAMETER_NAMES

    def combination(row: Any) -> str:
        terms = [f"{v:+.6g} {PARAMETER_NAMES[j]}" for j, v in enumerate(row) if abs(v) > 1e-12]
        return " ".join(terms)

    return {
        "schema": "excavator-fit/1",
        "base_parameters": [
            {"name": n, "value": float(v), "standard_error": float(e), "is": combination(row)}
            for n, v, e, row in zip(
                fit.names, fit.values, fit.standard_errors, fit.combinations, strict=True
            )
        ],
        "columns": [int(c) for c in fit.columns],
        "combinations": fit.combinations.tolist(),
        "residual": fit.residual,
        "rows": fit.rows,
        "slow_rod": fit.slow_rod,
        "fit_seconds": seconds,
    }


def identify(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json
    import time

    from excavator.analysis.identification import SLOW_ROD
    from excavator.analysis.identification import identify as fit_logs
    from excavator.analysis.logs import load_log
    from excavator.dynamics.model import load_model

    if args.parameters is not None and not args.consistent:
        raise ExcavatorError("--parameters needs --consistent: only a physical fit makes links")
    from excavator.analysis.logs import BYTES_PER_ROW
    from excavator.budget import require

    model = load_model(args.params, "none")
    logs: list[Any] = []
    for path in args.logs:  # all of them are fitted together: their rows count together
        logs.append(load_log(path, model.params))
        rows = sum(len(log.t) for log in logs)
        require(rows * BYTES_PER_ROW, f"logs of {rows:,} rows in all")
    if args.consistent:
        try:
            import cvxpy  # noqa: F401
        except ImportError:
            raise ExcavatorError(
                "--consistent needs cvxpy: pip install 'excavator[identify]'"
            ) from None
    start = time.perf_counter()
    slow_rod = SLOW_ROD if args.slow_rod is None else args.slow_rod
    fit = fit_logs(model, logs, args.consistent, slow_rod)
    seconds = time.perf_counter() - start
    if args.parameters is not None:
        _write_fitted(model, logs, args, outputs, slow_rod)
    text = json.dumps(_fit_record(fit, seconds), indent=1) + "\n"
    return _text(outputs, args, text)


def _write_fitted(
    model: ExcavatorModel,
    logs: list[Any],
    args: argparse.Namespace,
    outputs: Outputs,
    slow_rod: float,
) -> None:
    """The base parameter file with its links replaced by the consistent fit's, each value
    noting where it came from (the links are not identifiable one by one: the fit file gives
    the standard errors of the combinations that are)."""
    import yaml

    from excavator.analysis.identification import consistent_parameters, fitted_links
    from excavator.machine.parameters import read_yaml

    raw = read_yaml(model.params.path)
    names = ", ".join(path.name for path in args.logs)
    fitted = consistent_parameters(model, logs, slow_rod=slow_rod)
    for link, values in fitted_links(fitted).items():
        for key, value in values.items():
            leaf = raw["links"][link][key]
            leaf["value"] = value
            leaf.pop("assumption", None)
            leaf["note"] = (
                f"identified from {names} (excavator identify --consistent); alone not "
                "identifiable: see the fit's base parameters and their standard errors"
            )
    outputs.open(args.parameters).write(yaml.safe_dump(raw, sort_keys=False, allow_unicode=True))


def _load_fit(path: Path) -> Any:
    import json

    import numpy as np

    from excavator.analysis.identification import PARAMETER_NAMES, Identification
    from excavator.machine.text import read_text

    text = read_text(path, 16 * 2**20, "fit", ExcavatorError)
    try:
        record = json.loads(text)
        rows = record["base_parameters"]
        columns = np.array(record["columns"], dtype=int)
        combinations = np.array(record["combinations"], dtype=float)
        values = np.array([r["value"] for r in rows], dtype=float)
        errors = np.array([r["standard_error"] for r in rows], dtype=float)
        names = tuple(str(r["name"]) for r in rows)
    except (ValueError, KeyError, TypeError):
        raise ExcavatorError(f"{path}: not a fit that excavator identify wrote") from None
    n = len(PARAMETER_NAMES)
    shapes_ok = combinations.shape == (len(values), n) and columns.shape == values.shape
    if record.get("schema") != "excavator-fit/1" or not shapes_ok:
        raise ExcavatorError(f"{path}: not a fit that excavator identify wrote")
    if not (np.isfinite(values).all() and np.isfinite(combinations).all()):
        raise ExcavatorError(f"{path}: values must be finite")
    if columns.size and (columns.min() < 0 or columns.max() >= n):
        raise ExcavatorError(f"{path}: a column index outside the {n} parameters")
    slow_rod = record.get("slow_rod", 0.0)
    if (
        isinstance(slow_rod, bool)
        or not isinstance(slow_rod, int | float)
        or not 0 <= slow_rod <= 1
    ):
        raise ExcavatorError(f"{path}: slow_rod must be a rod speed from 0 to 1 m/s")
    residual = float(record.get("residual", 0))
    return Identification(names, columns, combinations, values, errors, residual, 0, slow_rod)


def weigh(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json

    from excavator.analysis.identification import weigh as weigh_log
    from excavator.analysis.logs import load_log
    from excavator.dynamics.model import load_model

    model = load_model(args.params, "none")
    log = load_log(args.log, model.params)
    result = weigh_log(model, _load_fit(args.fit), log)
    cycles = [
        {
            "cycle": k,
            "t_start_s": float(log.t[a]),
            "payload_kg": float(m),
            "standard_error_kg": float(e),
            "quasistatic_kg": float(qs),
        }
        for k, ((a, _), m, e, qs) in enumerate(
            zip(log.segments, result.mass, result.standard_error, result.quasistatic, strict=True),
            start=1,
        )
    ]
    if args.format == "json":
        return _text(outputs, args, json.dumps(cycles, indent=1) + "\n")
    lines = [
        f"Payload per cycle of {args.log.name} (full dynamics; quasistatic: boom torque alone)",
        "",
        "cycle  start [s]  payload [kg]      quasistatic [kg]",
    ]
    lines += [
        f"{c['cycle']:5d}  {c['t_start_s']:9.2f}  {c['payload_kg']:7.2f} "
        f"± {c['standard_error_kg']:.2f}  {c['quasistatic_kg']:10.2f}"
        for c in cycles
    ]
    return _text(outputs, args, "\n".join(lines) + "\n")


def tip_force(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json

    import numpy as np

    from excavator.analysis.identification import tip_forces
    from excavator.analysis.logs import load_log
    from excavator.dynamics.model import load_model

    model = load_model(args.params, "none")
    fit = None if args.fit is None else _load_fit(args.fit)
    log = load_log(args.log, model.params)
    force = tip_forces(model, log, args.payload_mass, fit)
    table = np.column_stack([log.t, force, log.trusted.astype(float)])
    names = ("t", "fx", "fy", "fz", "trusted")
    if args.format == "json":
        rows = [dict(zip(names, map(float, row), strict=True)) for row in table]
        return _text(outputs, args, json.dumps(rows) + "\n")
    lines = [",".join(names)] + [",".join(repr(float(v)) for v in row) for row in table]
    return _text(outputs, args, "\n".join(lines) + "\n")


def evaluate(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json

    _need_engine("evaluate (synthetic logs from the hydraulic simulation)")
    from excavator.analysis.evaluation import (
        evaluate_identification,
        evaluate_tip_force,
        evaluate_weighing,
        perturbed,
    )
    from excavator.cli.progress import progress
    from excavator.dynamics.model import load_model

    model = load_model(args.params, "none")
    truth = load_model(perturbed(model.params, args.seed, args.spread), "none")
    stages = [
        lambda: evaluate_weighing(model, args.cycles, args.seed, truth=truth),
        lambda: evaluate_tip_force(model, min(args.cycles, 10), args.seed, truth=truth),
        lambda: evaluate_identification(model, args.seed, truth=truth),
    ]
    weighing, tip, fitting = (stage() for stage in progress(args, "evaluations")(stages, 3))
    if args.plot is not None:
        from excavator.io.plots import plot_weighing

        plot_weighing(weighing, outputs.open_binary(args.plot))
    if args.format == "json":
        record = {"weighing": weighing, "tip_force": tip, "identification": fitting}
        return _text(outputs, args, json.dumps(record, indent=1) + "\n")
    lines = [
        f"Onboard weighing, {args.cycles} synthetic cycles (seed {args.seed}), payloads from "
        f"empty to 120 % of rated {weighing['rated_kg']:.2f} kg, fitted on "
        f"{weighing['calibration_cycles']} calibration cycles in {weighing['fit_seconds']:.2f} s; "
        f"the logs' machine has its links' masses and inertias up to {100 * args.spread:.0f} % "
        "off the parameter file's, which is all the estimators know",
        "",
        "pressure noise [% of 35 MPa]  RMS error [kg]  [% of rated]  quasistatic [% of rated]",
    ]
    lines += [
        f"{100 * row['noise']:28.2f}  {row['rms_kg']:14.3f}  {row['rms_percent']:12.2f}  "
        f"{row['quasistatic_percent']:24.2f}"
        for row in weighing["noise_sweep"]
    ]
    lines += [
        "",
        f"Tooth force, {tip['cycles']} cycles with a known dig profile, smoothed over "
        f"{tip['window_s']:g} s: RMS magnitude error {tip['rms_magnitude_N']:.0f} N "
        f"({tip['rms_magnitude_percent']:.2f} % of the {tip['breakout_N'] / 1e3:.1f} kN "
        f"breakout), largest direction error {tip['max_direction_deg']:.1f} deg where the force "
        "exceeds 20 % of breakout",
        "",
        *_identification_lines(fitting),
    ]
    return _text(outputs, args, "\n".join(lines) + "\n")


def _identification_lines(fitting: dict[str, Any]) -> list[str]:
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


HYDRAULIC_STEP = 1e-3
"""Longest control step (s) of ``cycle --actuation hydraulic``: the hydraulic simulation's
default, within its implicit step's stability for the stiff circuit."""


def cycle(args: argparse.Namespace, outputs: Outputs) -> Failures:
    from excavator.analysis.circuit import duty, feasibility
    from excavator.analysis.cycle import CycleSpec, dig_cycle
    from excavator.dynamics.model import load_model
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
    if args.actuation == "hydraulic" and args.format in ("csv", "json"):
        raise ExcavatorError("--actuation hydraulic prints a table: use --format table or markdown")
    hydraulic = args.actuation == "hydraulic"
    run = dig_cycle(model, soil, spec, min(args.dt, HYDRAULIC_STEP) if hydraulic else args.dt)
    title = (
        f"Dig-and-dump cycle in {soil.name}: cut {args.depth:g} m deep and {args.length:g} m "
        f"long from {args.radius:g} m, swing {args.swing:g} deg, dump at {args.dump_height:g} m; "
        f"{model.params.path.name}"
    )
    density = soil.density(model.params.gravity)
    load = duty(model.params, run.operation)
    if args.plot is not None:
        from excavator.io.plots import plot_cycle

        plot_cycle(run, load.pressure, model.params.relief_pressure, outputs.open_binary(args.plot))
    from excavator.io.layout import terminal_width

    width = terminal_width(args.width, sys.stdout if args.output is None else None)
    text = cycle_text(run, model.params, density, args.format, title, width)
    if hydraulic:
        from excavator.analysis.cycle import hydraulic_cycle
        from excavator.io.cycles import hydraulic_cycle_text

        text += hydraulic_cycle_text(
            hydraulic_cycle(model, run), run, density, args.format == "markdown", width
        )
    _text(outputs, args, text)
    flags = feasibility(model.params, run.operation, load)
    broken = flags.violations(run.t)
    return [f"infeasible: {v.describe()}" for v in broken] if args.strict else []


def completion(args: argparse.Namespace, outputs: Outputs) -> Failures:
    """The shell code that completes excavator's commands and options, by argcomplete."""
    import argcomplete

    return _text(outputs, args, argcomplete.shellcode(["excavator"], shell=args.shell))


SLEW_COLUMNS = ("t", "slew", "slew_rate", "cop_x", "cop_z", "stability_margin", "static_margin")
"""The columns of ``excavator slew --format csv``: s, rad, rad/s, m (cop in frame I)."""


def slew(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import json

    import numpy as np

    from excavator.analysis.stability import slew
    from excavator.dynamics.whole_machine import whole_machine
    from excavator.errors import ReachError
    from excavator.kinematics.inverse import inverse_kinematics
    from excavator.kinematics.path import BUCKET_PITCH

    model = _model(args)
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
    table = np.column_stack(
        [run.t, run.angle, run.rate, run.moving.cop, run.moving.margin, run.still.margin]
    )
    low, still = int(np.argmin(run.moving.margin)), float(run.still.margin.min())
    tipped = (
        [f"the machine would tip at t = {run.t[low]:.2f} s"] if run.moving.margin[low] < 0 else []
    )
    if args.format == "json":
        rows = [dict(zip(SLEW_COLUMNS, map(float, r), strict=True)) for r in table]
        _text(outputs, args, json.dumps(rows, indent=1) + "\n")
    elif args.format == "csv":
        lines = [",".join(SLEW_COLUMNS), *(",".join(f"{x:.12g}" for x in r) for r in table)]
        _text(outputs, args, "\n".join(lines) + "\n")
    else:
        _text(outputs, args, _slew_text(args, model, run, low, still))
    return tipped if args.strict else []


def _slew_text(
    args: argparse.Namespace, model: ExcavatorModel, run: Any, low: int, still: float
) -> str:
    lines = [
        f"Slew of the house from 0 to {args.angle:g} deg in {args.time:g} s, rest to rest "
        f"(cycloidal), bucket pin at radius {args.radius:g} m, height {args.height:g} m,",
        f"payload {model.payload_mass:.2f} kg, blade {args.blade}, {model.params.path.name}",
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


COMMANDS = {
    "forces": forces,
    "urdf": urdf,
    "payload": payload,
    "play": play,
    "bench": bench,
    "digging-forces": digging_forces,
    "lift-chart": lift_chart,
    "envelope": envelope,
    "slew": slew,
    "cycle": cycle,
    "mjcf": mjcf,
    "completion": completion,
    "plot": plot,
    "simulate": simulate,
    "energy": energy,
    "synth-log": synth_log,
    "identify": identify,
    "excite": excite,
    "weigh": weigh,
    "tip-force": tip_force,
    "evaluate": evaluate,
    "convert": convert,
    "draw": draw,
}
