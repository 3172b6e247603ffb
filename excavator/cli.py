"""The command line: ``excavator forces | urdf | payload | play | bench | digging-forces |
lift-chart | envelope | plot``.

Data goes to stdout (or ``--output FILE``, written atomically), messages to stderr. Bad input
gets one line on stderr and exit status 2. Heavy modules are imported only by the
subcommand that needs them.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NamedTuple

from .dynamics import METHODS
from .output import write_atomically

__all__ = ["main"]

EXIT_BAD_INPUT = 2
EXIT_INFEASIBLE = 1  # --strict: the data is written, and a limit is broken


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(f"{self.prog}: error: {message}")


class _UsageError(Exception):
    pass


def _number(check: Callable[[float], bool], what: str) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not (math.isfinite(value) and check(value)):
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return value
    parse.__name__ = what
    return parse


_positive = _number(lambda x: x > 0, "a positive number")
_real = _number(lambda x: True, "a number")


def _numbers(count: int, parse: Callable[[str], float], what: str) -> Callable[[str], list]:
    def parse_all(text: str) -> list[float]:
        parts = text.split(",")
        if len(parts) != count:
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return [parse(part) for part in parts]
    parse_all.__name__ = what
    return parse_all
_non_negative = _number(lambda x: x >= 0, "a non-negative number")


def _whole(minimum: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        return value
    parse.__name__ = f"whole number of at least {minimum}"
    return parse


_samples, _repeats = _whole(2), _whole(1)


def _machine_options() -> argparse.ArgumentParser:
    common = _Parser(add_help=False)
    common.add_argument("--params", metavar="FILE", type=Path,
                        help="parameter file (default: the paper's machine)")
    load = common.add_mutually_exclusive_group()
    load.add_argument("--payload", choices=("sae", "cece", "none"), default="sae",
                      help="bucket load: SAE J296 or CECE heaped soil, or none (default: sae)")
    load.add_argument("--payload-mass", metavar="KG", type=_non_negative,
                      help="payload mass in kg, instead of a rated load")
    common.add_argument("--soil-density", metavar="KG_M3", type=_positive,
                        help="soil density for the rated load (default: the file's, 1200)")
    return common


def _output_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--output", metavar="FILE", type=Path,
                        help="write to FILE (atomically) instead of stdout")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="excavator", description=(
        "Dynamics of a mini hydraulic excavator's manipulator: joint torques by RNEA and "
        "hydraulic cylinder forces for the loaded move operation."))
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    machine = _machine_options()
    forces = sub.add_parser("forces", parents=[machine],
                            help="cylinder-force table of the loaded move operation")
    forces.add_argument("--samples", metavar="N", type=_samples, default=301,
                        help="samples from 0 to the duration, both ends included (default: 301)")
    forces.add_argument("--duration", metavar="S", type=_positive, default=3.0,
                        help="duration in s (default: 3, one period of the path)")
    forces.add_argument("--format", choices=("table", "csv", "json", "markdown"),
                        default="table", help="output format (default: table)")
    forces.add_argument("--trajectory", metavar="FILE", type=Path,
                        help="your own operation instead of the move: a CSV of t,x3,y3,z3,pitch "
                        "or t,q1,q2,q3,q4 (SI), optionally with fx,fy,fz")
    forces.add_argument("--tip-force", metavar="FX,FY,FZ", default=None,
                        type=_numbers(3, _real, "three numbers FX,FY,FZ"),
                        help="force on the machine at the tooth tip, N in frame I (y up)")
    forces.add_argument("--strict", action="store_true",
                        help="exit 1 if a cylinder leaves its stroke, exceeds relief pressure "
                        "or nears toggle (the table is written all the same)")
    forces.add_argument("--method", choices=METHODS,
                        default="rnea", help="inverse dynamics: Pinocchio's RNEA, or the "
                        "paper's Lagrange, Gibbs-Appell/Kane or virtual work (default: rnea)")
    _output_option(forces)
    urdf = sub.add_parser("urdf", parents=[machine], help="the URDF used for the forces")
    _output_option(urdf)
    payload = sub.add_parser("payload", help="rated bucket load (eqs. 30-31)")
    payload.add_argument("--params", metavar="FILE", type=Path,
                         help="parameter file (default: the paper's machine)")
    payload.add_argument("--standard", choices=("sae", "cece"), default="sae",
                         help="SAE J296 (1:1 repose) or CECE (1:2 repose) (default: sae)")
    payload.add_argument("--soil-density", metavar="KG_M3", type=_positive,
                         help="soil density (default: the file's, 1200 kg/m^3)")
    payload.add_argument("--format", choices=("table", "json"), default="table")
    _output_option(payload)
    bench = sub.add_parser("bench", help="benchmark the formulations, pipeline and start-up")
    bench.add_argument("--samples", metavar="N", type=_samples, default=2000,
                       help="states of the move operation for the formulations (default: 2000)")
    bench.add_argument("--pipeline-samples", metavar="N", type=_samples, default=200_000,
                       help="samples for the whole pipeline (default: 200000)")
    bench.add_argument("--repeats", metavar="R", type=_repeats, default=7,
                       help="repeats; each figure is their median (default: 7)")
    bench.add_argument("--format", choices=("table", "markdown"), default="table")
    digging = sub.add_parser("digging-forces", help="bucket breakout and arm tear-out, ISO 6015")
    digging.add_argument("--params", metavar="FILE", type=Path,
                         help="parameter file (default: the paper's machine)")
    digging.add_argument("--samples", metavar="N", type=_samples, default=181,
                         help="joint angles per curve (default: 181)")
    digging.add_argument("--format", choices=("table", "json"), default="table")
    _output_option(digging)
    lift = sub.add_parser("lift-chart", help="hydraulic lift capacity, ISO 10567 style")
    lift.add_argument("--params", metavar="FILE", type=Path,
                      help="parameter file (default: the paper's machine)")
    lift.add_argument("--format", choices=("table", "json"), default="table")
    _output_option(lift)
    env = sub.add_parser("envelope", parents=[machine],
                         help="static cylinder forces over the workspace, worst poses")
    env.add_argument("--grid", metavar="N", type=_samples, default=100,
                     help="angles per joint for boom, stick and bucket: N^3 poses "
                     "(default: 100)")
    env.add_argument("--format", choices=("table", "json"), default="table")
    env.add_argument("--plot", metavar="PNG", type=Path,
                     help="also write a heat map (needs matplotlib: the [plot] extra)")
    _output_option(env)
    plot = sub.add_parser("plot", help="PNGs of the paper's Figures 6-8, pressures and "
                          "digging forces (needs the [plot] extra)")
    plot.add_argument("--params", metavar="FILE", type=Path,
                      help="parameter file (default: the paper's machine)")
    plot.add_argument("--payload", choices=("sae", "cece", "none"), default="sae")
    plot.add_argument("--output", metavar="DIR", type=Path, required=True,
                      help="folder for the PNGs")
    simulate = sub.add_parser("simulate", parents=[machine],
                              help="track the move operation under cylinder forces (ABA)")
    simulate.add_argument("--controller-payload", choices=("sae", "cece", "none"),
                          help="payload the controller's model assumes (default: the plant's)")
    simulate.add_argument("--gains", metavar="KP,KD", default=[400.0, 40.0],
                          type=_numbers(2, _non_negative, "two numbers KP,KD"),
                          help="PD gains on every joint, 1/s^2 and 1/s (default: 400,40)")
    simulate.add_argument("--perturb", metavar="DEG", type=_real, default=2.0,
                          help="start each joint this far off the path (default: 2)")
    simulate.add_argument("--duration", metavar="S", type=_positive, default=3.0,
                          help="simulated time (default: 3)")
    simulate.add_argument("--dt", metavar="S", type=_positive, default=1e-3,
                          help="control and integration step (default: 0.001)")
    simulate.add_argument("--integrator", choices=("rk4", "euler"), default="rk4",
                          help="RK4, or semi-implicit Euler for long runs (default: rk4)")
    simulate.add_argument("--format", choices=("table", "csv", "json", "markdown"),
                          default="table")
    simulate.add_argument("--html", metavar="FILE", type=Path,
                          help="also write a playback page of the simulated motion")
    _output_option(simulate)
    play = sub.add_parser("play", help="play the loaded move operation in the browser (meshcat)")
    play.add_argument("--params", metavar="FILE", type=Path,
                      help="parameter file (default: the paper's machine)")
    play.add_argument("--payload", choices=("sae", "cece", "none"), default="sae",
                      help="bucket load (default: sae)")
    play.add_argument("--samples", metavar="N", type=_samples, default=301,
                      help="frames over one period (default: 301)")
    play.add_argument("--speed", metavar="X", type=_positive, default=1.0,
                      help="playback speed, 1 = real time (default: 1)")
    play.add_argument("--open", action="store_true", help="open the viewer in a browser")
    play.add_argument("--html", metavar="FILE", type=Path,
                      help="write a self-contained page (no server, no network) instead")
    return parser


def _model(args: argparse.Namespace):
    from .model import load_model

    load = args.payload if args.payload_mass is None else args.payload_mass
    return load_model(args.params, load, args.soil_density)


class _Output(NamedTuple):
    """A command's data, and the lines that make it fail after the data is written."""

    text: str
    failures: Sequence[str] = ()


def _forces(args: argparse.Namespace) -> _Output:
    import numpy as np

    from .operation import move_operation
    from .tables import Report, format_report

    model = _model(args)
    method = "" if args.method == "rnea" else f", method {args.method}"
    tip = None if args.tip_force is None else np.array(args.tip_force)
    if args.trajectory is None:
        op = move_operation(model, args.samples, args.duration, args.method, tip)
        what = (f"Loaded move operation (eq. 33): {args.samples} samples over "
                f"{args.duration:g} s")
    else:
        from .trajectory import load_trajectory, trajectory_operation

        op = trajectory_operation(model, load_trajectory(args.trajectory), args.method, tip)
        what = f"Trajectory {args.trajectory.name}: {len(op.t)} samples"
    report = Report.of(model.params, op)
    extra = "" if tip is None else f", tip force {args.tip_force} N"
    title = (f"{what}, payload {model.payload_mass:.2f} kg, {model.params.path.name}"
             f"{method}{extra}")
    failures = [f"infeasible: {v.describe()}" for v in report.violations] if args.strict else []
    return _Output(format_report(report, args.format, title), failures)


def _digging_forces(args: argparse.Namespace) -> str:
    import json

    from .digging import digging_forces
    from .parameters import load_parameters

    params = load_parameters(args.params)
    forces = digging_forces(params, args.samples)
    if args.format == "json":
        return json.dumps(forces.as_dict(), indent=1) + "\n"
    summary = forces.as_dict()
    lines = [f"Digging forces at relief pressure {params.relief_pressure / 1e6:g} MPa "
             "(ISO 6015 style, force at the tooth tip)",
             f"  bucket breakout  {forces.bucket_breakout / 1e3:7.2f} kN at bucket angle "
             f"{summary['bucket_breakout_angle']:.1f} deg",
             f"  arm tear-out     {forces.arm_tearout / 1e3:7.2f} kN at stick angle "
             f"{summary['arm_tearout_angle']:.1f} deg (bucket in line with the stick)", "",
             "bucket θ4 [deg]  breakout [kN]    stick θ3 [deg]  tear-out [kN]"]
    step = max(1, len(forces.bucket_angle) // 12)
    for i in range(0, len(forces.bucket_angle), step):
        lines.append(f"{math.degrees(forces.bucket_angle[i]):15.1f}  "
                     f"{forces.breakout[i] / 1e3:13.2f}    "
                     f"{math.degrees(forces.stick_angle[i]):14.1f}  "
                     f"{forces.tearout[i] / 1e3:13.2f}")
    return "\n".join(lines) + "\n"


def _lift_chart(args: argparse.Namespace) -> str:
    import json

    import numpy as np

    from .capacity import lift_chart
    from .model import load_model

    chart = lift_chart(load_model(args.params, "none"), np.arange(1.0, 3.01, 0.25),
                       np.arange(2.0, -1.51, -0.25))
    if args.format == "json":
        return json.dumps({"reach": chart.reach.tolist(), "height": chart.height.tolist(),
                           "capacity": [[None if np.isnan(x) else float(x) for x in row]
                                        for row in chart.capacity],
                           "limit": chart.limit.tolist()}, indent=1) + "\n"
    header = "height \\ reach [m] " + "".join(f"{r:7.2f}" for r in chart.reach)
    rows = [f"{h:18.2f} " + "".join("      -" if np.isnan(x) else f"{x:7.0f}" for x in row)
            for h, row in zip(chart.height, chart.capacity, strict=True)]
    return ("Hydraulic lift capacity (kg) at the bucket pin, over the front, boom and stick "
            "cylinders at relief pressure.\nHeight and reach of the pin from the swing pin; "
            "- where the pin cannot go. Tipping is NOT included: the paper gives no\n"
            "undercarriage mass. ISO 10567 rates 87 % of the hydraulic capacity (and 75 % of "
            "the tipping load).\n\n" + "\n".join([header, *rows]) + "\n")


def _envelope(args: argparse.Namespace) -> str:
    import json
    import math as m

    from .capacity import envelope
    from .hydraulics import CYLINDERS

    model = _model(args)
    result = envelope(model, args.grid)
    if args.plot is not None:
        from .plots import plot_envelope

        plot_envelope(result, args.grid, args.plot)
    rows = []
    for k, name in enumerate(CYLINDERS[1:], start=1):
        for kind, index in (("push", result.worst_push[k]), ("pull", result.worst_pull[k])):
            force = float(result.force[index, k])
            if (force > 0) == (kind == "push") and force != 0:
                rows.append({"cylinder": name, "kind": kind, "force": force,
                             "q": [m.degrees(x) for x in result.q[index]]})
    if args.format == "json":
        return json.dumps({"poses": len(result.q), "worst": rows}, indent=1) + "\n"
    lines = [f"Static cylinder forces (gravity and payload {model.payload_mass:.2f} kg) over "
             f"{len(result.q)} poses within the joint limits, swing at 0 (gravity is along the "
             "swing axis: the swing cylinder carries no static force)", "",
             "cylinder  worst      F [kN]   θ2 [deg]  θ3 [deg]  θ4 [deg]"]
    lines += [f"{r['cylinder']:8}  {r['kind']:5}  {r['force'] / 1e3:9.3f}  "
              f"{r['q'][1]:9.2f} {r['q'][2]:9.2f} {r['q'][3]:9.2f}" for r in rows]
    return "\n".join(lines) + "\n"


def _simulate(args: argparse.Namespace) -> str:
    import time

    import numpy as np

    from .model import load_model
    from .simulation import ComputedTorque, move_reference, simulate
    from .tables import format_simulation

    plant = _model(args)
    controller_payload = args.controller_payload or (
        args.payload if args.payload_mass is None else args.payload_mass)
    controller = ComputedTorque(load_model(plant.params, controller_payload, args.soil_density),
                                *args.gains)
    steps = round(args.duration / args.dt)
    if steps < 1:
        raise ValueError(f"--dt {args.dt:g} s is longer than --duration {args.duration:g} s")
    reference = move_reference(plant.params, args.dt, steps)
    offset = np.radians(args.perturb)
    started = time.perf_counter()
    sim = simulate(plant, controller, reference, reference.q[0] + offset, reference.qd[0],
                   steps, args.integrator)
    wall = time.perf_counter() - started
    if args.html is not None:
        from .viewer import animate

        animate(plant, sim.operation(), html=args.html, title="excavator: simulated move")
    late = sim.t >= 1.0
    summary = (f"point-3 error: {1e3 * sim.error[0]:.2f} mm at start, "
               + (f"{1e3 * sim.error[late].max():.4f} mm at most after 1 s, " if late.any()
                  else "")
               + f"{1e3 * sim.error[-1]:.4f} mm at the end. "
               f"Simulated {sim.t[-1]:g} s in {wall:.2f} s ({sim.t[-1] / wall:.2f} simulated "
               "seconds per wall second).")
    title = (f"Simulated move operation: plant payload {plant.payload_mass:.2f} kg, controller "
             f"payload {controller.model.payload_mass:.2f} kg, gains {args.gains[0]:g},"
             f"{args.gains[1]:g}, start {args.perturb:g} deg off, dt {args.dt:g} s, "
             f"{args.integrator}")
    return format_simulation(sim, args.format, title, summary)


def _plot(args: argparse.Namespace) -> str:
    from .digging import digging_forces
    from .model import load_model
    from .operation import move_operation
    from .plots import plot_all

    loaded = load_model(args.params, args.payload)
    empty = load_model(loaded.params, "none")
    paths = plot_all(loaded.params, move_operation(loaded), move_operation(empty),
                     digging_forces(loaded.params), args.output)
    for path in paths:
        print(f"excavator plot: wrote {path}", file=sys.stderr)
    return ""


def _urdf(args: argparse.Namespace) -> str:
    return _model(args).urdf


def _payload(args: argparse.Namespace) -> str:
    import json

    from .parameters import load_parameters
    from .payload import bucket_load

    load = bucket_load(load_parameters(args.params), args.standard, args.soil_density)
    if args.format == "json":
        return json.dumps(load.as_dict(), indent=1) + "\n"
    name = {"sae": "SAE J296 (1:1 repose)", "cece": "CECE (1:2 repose)"}[load.standard]
    return (f"Bucket load by {name}, soil {load.soil_density:g} kg/m^3\n"
            f"  struck volume V_s (eq. 30)  {load.struck_volume:.4f} m^3\n"
            f"  excess volume V_e (eq. 31)  {load.excess_volume:.4f} m^3\n"
            f"  heaped volume V_h           {load.heaped_volume:.4f} m^3\n"
            f"  mass m_C                    {load.mass:.2f} kg\n")


def _play(args: argparse.Namespace) -> str:
    import time

    from .model import load_model
    from .operation import move_operation
    from .viewer import animate

    model = load_model(args.params, args.payload)
    op = move_operation(model, args.samples)
    title = f"excavator: loaded move operation, payload {model.payload_mass:.2f} kg"
    if args.html is not None:
        animate(model, op, html=args.html, speed=args.speed, title=title)
        print(f"excavator play: wrote {args.html}", file=sys.stderr)
        return ""
    vis = animate(model, op, speed=args.speed, title=title)
    print(f"excavator play: viewer at {vis.url()} (Ctrl-C to stop)", file=sys.stderr, flush=True)
    if args.open:
        vis.open()
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        return ""


def _bench(args: argparse.Namespace) -> str:
    from .bench import baselines_note, benchmark, format_rows
    from .model import load_model

    rows = benchmark(load_model(), args.samples, args.pipeline_samples, args.repeats)
    return format_rows(rows, markdown=args.format == "markdown") + "\n" + baselines_note(rows)


_COMMANDS = {"forces": _forces, "urdf": _urdf, "payload": _payload, "play": _play,
             "bench": _bench, "digging-forces": _digging_forces, "lift-chart": _lift_chart,
             "envelope": _envelope, "plot": _plot, "simulate": _simulate}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    try:
        args = _parser().parse_args(argv)
        result = _COMMANDS[args.command](args)
        text, failures = (result, ()) if isinstance(result, str) else result
        output = getattr(args, "output", None)
        if args.command == "plot" or output is None:
            sys.stdout.write(text)
        else:
            write_atomically(output, text)
        for line in failures:
            print(f"excavator {args.command}: {line}", file=sys.stderr)
        if failures:
            return EXIT_INFEASIBLE
    except _UsageError as error:
        print(error, file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # the reader (head, less) stopped early: not an error
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - silences the flush at exit
        return 0
    except (ValueError, OSError) as error:
        print(f"excavator: error: {_one_line(error)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


def _one_line(error: BaseException) -> str:
    if isinstance(error, OSError) and error.filename:
        return f"{error.filename}: {error.strerror}"
    return " ".join(str(error).split())
