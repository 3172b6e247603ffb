"""The command line: ``excavator forces | urdf | payload | play | bench``.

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

from .dynamics import METHODS
from .output import write_atomically

__all__ = ["main"]

EXIT_BAD_INPUT = 2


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


def _forces(args: argparse.Namespace) -> str:
    from .operation import move_operation
    from .tables import format_operation

    model = _model(args)
    op = move_operation(model, args.samples, args.duration, args.method)
    method = "" if args.method == "rnea" else f", method {args.method}"
    title = (f"Loaded move operation (eq. 33): {args.samples} samples over {args.duration:g} s, "
             f"payload {model.payload_mass:.2f} kg, {model.params.path.name}{method}")
    return format_operation(op, args.format, title)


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
             "bench": _bench}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    try:
        args = _parser().parse_args(argv)
        text = _COMMANDS[args.command](args)
        output = getattr(args, "output", None)
        if output is None:
            sys.stdout.write(text)
        else:
            write_atomically(output, text)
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
