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


_margin = options.number(lambda x: 0 < x <= 1, "a share in (0, 1]")


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--actuation",
        choices=("hydraulic", "electric"),
        default="hydraulic",
        help="the limits of the machine's hydraulic circuit (default) or of its electric "
        "actuators (a machine without an electric section gets --motor's, sized by "
        "excavator compare's rule)",
    )
    options.motor(
        parser,
        "with --actuation electric on a hydraulic machine: the shipped machine whose motor "
        "sizes its electric actuators (default: exact)",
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
    options.tip_force(
        parser, "a force on the machine at the tooth tip, N in frame I (y up), held all along"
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
    parser.add_argument(
        "--plot",
        metavar="FILE.png",
        type=Path,
        help="the path speed and each binding limit's use along the retimed motion",
    )
    options.output(parser)


def drive_and_model(args: argparse.Namespace, model: ExcavatorModel) -> tuple[Any, Any]:
    """The Drive and the model that --actuation electric plans on, or (None, ``model``)."""
    if args.actuation == "hydraulic":
        from excavator.machine.parameters import require_circuit, require_hydraulic

        require_hydraulic(model.params, "--actuation hydraulic")
        require_circuit(model.params, "--actuation hydraulic")
        return None, model
    from excavator.dynamics.model import load_model
    from excavator.electric.drive import drive_of

    if args.pump_flow is not None:
        raise ExcavatorError(
            "--pump-flow is the hydraulic circuit's: not with --actuation electric"
        )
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

    if args.plot is not None:
        need_extra("matplotlib", "plot", "--plot")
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
    _write_joints(outputs, args.output, *result.sample(args.dt))
    if args.plot is not None:
        from excavator.io.plots import plot_retimed

        bound = {name: result.use[:, k] for k, name in enumerate(result.limits)}
        uses = {name: bound[name] for name, *_ in result.binding()}
        title = f"{result.path.name} retimed: {result.duration:.2f} s"
        plot_retimed(result.t, result.sd, uses, title, outputs.open_binary(args.plot))
    _tell(args, _report(args, model, result))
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
        "excavator retime --actuation electric --machine exact --output exact.csv",
    ),
    machine=True,
)


def _optimise_arguments(parser: argparse.ArgumentParser) -> None:
    _common(parser)
    parser.add_argument(
        "--objective",
        choices=("time", "energy", "weighted"),
        default="time",
        help="least time (default), least energy at --duration, or energy + --weight x time",
    )
    parser.add_argument(
        "--duration",
        metavar="S",
        type=options.number(lambda x: 0.2 <= x <= 120, "a duration from 0.2 to 120 s"),
        help="the motion's duration, for --objective energy (and the straight motion's)",
    )
    parser.add_argument(
        "--weight",
        metavar="J/S",
        type=options.number(lambda x: 0 <= x <= 1e7, "a weight from 0 to 1e7 J per s"),
        default=1000.0,
        help="joules one second of duration is worth, for --objective weighted (default 1000)",
    )
    within = options.number(lambda x: abs(x) <= 100, "a number of m within ±100")
    pair = options.numbers(2, within, "two numbers X,Y in m")
    parser.add_argument(
        "--dig",
        metavar="X,Y",
        type=pair,
        help="the teeth at the dig pose, bucket full and curled, m in frame I (default: 1.9 m "
        "out and 0.15 m above the ground)",
    )
    parser.add_argument(
        "--truck-distance",
        metavar="M",
        type=options.number(lambda x: 0 < x <= 20, "a distance in m, above 0"),
        default=2.2,
        help="the truck's side from the swing axis (default 2.2 m)",
    )
    parser.add_argument(
        "--truck-height",
        metavar="M",
        type=options.number(lambda x: 0 < x <= 10, "a height in m, above 0"),
        default=1.0,
        help="the truck's side above the ground (default 1.0 m)",
    )
    parser.add_argument(
        "--truck-angle",
        metavar="DEG",
        type=options.number(lambda x: abs(x) <= 180, "an angle in degrees"),
        default=45.0,
        help="the swing angle that faces the truck (default 45 deg)",
    )
    parser.add_argument(
        "--intervals",
        metavar="N",
        type=options.whole(4, MAX_INTERVALS),
        default=40,
        help=f"collocation intervals (default 40; at most {MAX_INTERVALS})",
    )
    parser.add_argument(
        "--max-iter",
        metavar="N",
        type=options.whole(1, 10_000),
        default=500,
        help="IPOPT's iteration limit (default 500)",
    )
    parser.add_argument(
        "--pareto",
        metavar="N",
        type=options.whole(2, MAX_PARETO),
        help=f"the least energy at N durations from the least time to 2.5 times it (at most "
        f"{MAX_PARETO})",
    )
    parser.add_argument("--plot", metavar="FILE.png", type=Path, help="with --pareto: its plot")
    parser.add_argument(
        "--return",
        dest="back",
        action="store_true",
        help="and back from the dump pose to the dig pose, empty, by the same objective",
    )
    options.output(parser)


MAX_INTERVALS = 400
"""Most collocation intervals (``excavator.analysis.optimal.MAX_INTERVALS``)."""
MAX_PARETO = 20
"""Most durations of a Pareto front."""


def _problem(args: argparse.Namespace, model: ExcavatorModel, drive: Any) -> Any:
    """The Problem the options ask for: the dig pose to the dump pose over the truck."""
    import math

    from excavator.analysis.optimal import Truck, dig_to_dump

    truck = Truck(args.truck_distance, args.truck_height, math.radians(args.truck_angle))
    if args.objective == "energy" and args.duration is None and args.pareto is None:
        raise ExcavatorError("--objective energy needs --duration S")
    return dig_to_dump(
        model,
        truck,
        args.dig,
        objective=args.objective,
        duration=args.duration if args.objective == "energy" else None,
        weight=args.weight,
        intervals=args.intervals,
        margin=args.margin,
        drive=drive,
        max_iterations=args.max_iter,
        pump_flow=None if args.pump_flow is None else args.pump_flow / 60e3,
    )


def optimise(args: argparse.Namespace, outputs: Outputs) -> Failures:
    need_extra("casadi", "plan", "optimise")
    from dataclasses import replace

    from excavator.analysis import optimal
    from excavator.budget import time_budget

    drive, model = drive_and_model(args, machine_model(args))
    problem = _problem(args, model, drive)
    if args.back and args.pareto is not None:
        raise ExcavatorError("--return plans the whole cycle once: not with --pareto")
    solves = 1 + (args.pareto or 0) + int(args.back)
    estimate = solves * optimal.estimated_seconds(problem)
    if estimate > time_budget():
        raise ExcavatorError(
            f"optimise: {solves} solves of up to {args.max_iter} iterations on "
            f"{args.intervals} intervals could take {estimate:.0f} s, over the time budget "
            f"of {time_budget():.0f} s (use fewer --intervals or --max-iter)"
        )
    if args.plot is not None and args.pareto is None:
        raise ExcavatorError("--plot draws a Pareto front: it needs --pareto N")
    if args.plot is not None:
        need_extra("matplotlib", "plot", "--plot")
    if args.pareto is not None:
        return _pareto(args, outputs, model, replace(problem, objective="time"))
    phases = [(problem, optimal.solve(model, problem))]
    if args.back:
        back = replace(problem, start=problem.end, end=problem.start, payload=0.0)
        phases.append((back, optimal.solve(model, back)))
    lines = [line for phase in phases for line in _solution_lines(model, *phase)]
    if problem.drive is None:
        lines.append(_checked(model, phases))
    _write_joints(outputs, args.output, *_joined(phases, 1e-3)[:4])
    _tell(args, "\n".join(lines) + "\n")
    return ()


def _joined(phases: list[tuple[Any, Any]], dt: float, hold: float = 0.0) -> tuple[Any, ...]:
    """The phases one after the other every ``dt`` s, the last held ``hold`` s at rest: t,
    q, qd, qdd and the payload (kg) at each sample."""
    import numpy as np

    parts, start = [], 0.0
    for k, (problem, solution) in enumerate(phases):
        last = k == len(phases) - 1
        t, q, qd, qdd = solution.sample(dt, hold if last else 0.0)
        keep = slice(0, None) if k == 0 else slice(1, None)  # the joint sample once
        payload = np.full(len(t), problem.payload)
        parts.append([c[keep] for c in (t + start, q, qd, qdd, payload)])
        start += float(t[-1])  # the next phase from where this one stops
    return tuple(np.concatenate(column) for column in zip(*parts, strict=True))


def _solution_lines(model: ExcavatorModel, problem: Any, solution: Any) -> list[str]:
    from excavator.analysis.optimal import motion_energy, straight_motion

    kind = "its hydraulic circuit" if problem.drive is None else "electric actuators"
    source = "pump shaft" if problem.drive is None else "battery"
    straight = straight_motion(problem, solution.duration, 10 * problem.intervals + 1)
    plain = motion_energy(model, problem, *straight)
    binding = [name for name, use in solution.use.items() if use >= 0.995]
    return [
        f"# optimal ({problem.objective}): {'dig to dump' if problem.payload else 'back to dig'}"
        f" on {model.params.path.name}, {kind}, payload {problem.payload:.1f} kg, margin "
        f"{problem.margin:g}",
        f"duration {solution.duration:.3f} s, energy from the {source} {solution.energy:.0f} J",
        f"a straight joint-space motion of the same duration: {plain:.0f} J "
        f"({_saved(plain, solution.energy)})",
        f"IPOPT: {solution.iterations} iterations in {solution.seconds:.2f} s on "
        f"{problem.intervals} intervals",
        "binding: " + (", ".join(binding) if binding else "none"),
    ]


def _saved(plain: float, spent: float) -> str:
    """What the optimum saves against the straight motion, or what it costs more."""
    share = 100 * (plain - spent) / plain
    return (
        f"the optimum saves {share:.1f} %"
        if share >= 0
        else f"the optimum takes {-share:.1f} % more"
    )


def _checked(model: ExcavatorModel, phases: list[tuple[Any, Any]]) -> str:
    """The phases tracked on the hydraulic circuit, each payload in its phase, held 0.5 s
    at the end: point 3's distance then from the last phase's end pose."""
    import numpy as np

    from excavator.analysis.actuation import hydraulic_simulation
    from excavator.analysis.simulation import Reference
    from excavator.kinematics.frames import link_poses

    t, q, qd, qdd, payload = _joined(phases, 1e-3, hold=0.5)
    reference = Reference(1e-3, q, qd, qdd)
    sim = hydraulic_simulation(model, 1e-3, t[-1], reference=reference, payload=payload[1:])
    reached = link_poses(model.params, sim.run.states[-1:, :4])["bucket"][1][0]
    goal = link_poses(model.params, q[-1:])["bucket"][1][0]
    pose = "dump pose" if len(phases) == 1 else "dig pose"
    return (
        "tracked on the hydraulic circuit: point 3 ends "
        f"{1e3 * float(np.linalg.norm(reached - goal)):.1f} mm from the {pose}"
    )


def _write_joints(outputs: Outputs, path: Path | None, *columns: Any) -> None:
    """A joint-form trajectory file with its rates (t, q, qd, qdd) to ``path`` or stdout."""
    import numpy as np

    stream = outputs.open(path)
    names = [f"{n}{k}" for n in ("q", "qd", "qdd") for k in range(1, 5)]
    stream.write(",".join(["t", *names]) + "\n")
    np.savetxt(stream, np.column_stack(columns), delimiter=",", fmt="%.12g")


def _tell(args: argparse.Namespace, report: str) -> None:
    """The report: on stdout where the motion goes to a file, else on stderr."""
    print(report, file=sys.stdout if args.output is not None else sys.stderr, end="")


def _pareto(
    args: argparse.Namespace, outputs: Outputs, model: ExcavatorModel, problem: Any
) -> Failures:
    """The least time, then the least energy at each of --pareto durations up to 2.5 times
    it: a table of duration against energy, and its plot."""
    from dataclasses import replace

    import numpy as np

    from excavator.analysis.optimal import solve

    fastest = solve(model, problem)
    rows = [(fastest.duration, fastest.energy, fastest.seconds)]
    for duration in np.linspace(fastest.duration, 2.5 * fastest.duration, args.pareto)[1:]:
        at = solve(model, replace(problem, objective="energy", duration=float(duration)))
        rows.append((at.duration, at.energy, at.seconds))
    text = "duration [s],energy [J],solve [s]\n" + "".join(
        f"{d:.4f},{e:.1f},{s:.2f}\n" for d, e, s in rows
    )
    outputs.open(args.output).write(text)
    if args.plot is not None:
        from excavator.io.plots import plot_pareto

        plot_pareto(np.array(rows)[:, :2], model.params.path.name, outputs.open_binary(args.plot))
    return ()


OPTIMISE = Command(
    "optimise",
    "an optimal dig-to-dump motion over a truck's side: least time, energy or both "
    "(needs the [plan] extra)",
    _optimise_arguments,
    optimise,
    (
        "excavator optimise --intervals 20 --output optimal.csv",
        "excavator optimise --objective energy --duration 4 --output cheapest.csv",
        "excavator optimise --actuation electric --objective weighted --weight 500",
    ),
    machine=True,
)

COMMANDS = (RETIME, OPTIMISE)
