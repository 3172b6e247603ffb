"""The command line: ``excavator COMMAND``, with argparse; the commands are in ``commands``.

Data goes to stdout (or ``--output FILE``), messages to stderr. Every command keeps one
contract (SECURITY.md):

- exit 0 on success; 1 when ``--strict`` finds a broken limit, after the data is written;
  2 for bad input (an unreadable, unwritable or full file or folder of the user's included),
  with exactly one line on stderr; 70 for a bug of ours, with one line saying so and then
  the traceback; 130, 143 and 129 on SIGINT (Ctrl-C), SIGTERM and SIGHUP, with one line;
- all input is checked before the first byte of output, and a run that fails writes nothing:
  its outputs are committed together at its end (``excavator.output``).
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import traceback
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import FrameType

__all__ = ["main"]

EXIT_BAD_INPUT = 2
EXIT_INFEASIBLE = 1  # --strict: the data is written, and a limit is broken
EXIT_BUG = 70  # EX_SOFTWARE of sysexits.h
PAYLOADS = ("sae", "cece", "none")
MAX_MASS, MAX_FORCE, MAX_DURATION = 1e6, 1e9, 1e6  # kg, N, s: wide enough for any excavator
MIN_STEP = 1e-6  # s: a step below a microsecond is below any hydraulic time constant
MAX_COUNT = 10**12  # samples, frames, angles: more is refused before any arithmetic
_SIGNALS = (signal.SIGTERM, signal.SIGHUP)


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(f"{self.prog}: error: {message}")


class _UsageError(Exception):
    pass


class _Stopped(BaseException):
    """A signal that ends the run (SIGTERM, SIGHUP): raised so that every ``finally`` runs,
    outputs are discarded and child processes stop."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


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


def _numbers(count: int, parse: Callable[[str], float], what: str) -> Callable[[str], list[float]]:
    def parse_all(text: str) -> list[float]:
        parts = text.split(",")
        if len(parts) != count:
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return [parse(part) for part in parts]

    parse_all.__name__ = what
    return parse_all


def _whole(minimum: int, maximum: int = MAX_COUNT) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text[:20]) if len(text) <= 20 else None
        except ValueError:
            value = None
        if value is None:
            raise argparse.ArgumentTypeError(f"{text[:40]!r} is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        if value > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum:g}, got {value}")
        return value

    parse.__name__ = f"whole number of at least {minimum}"
    return parse


def _memory_budget(text: str) -> int:
    from excavator.budget import parse_size
    from excavator.errors import ExcavatorError

    try:
        return parse_size(text)
    except ExcavatorError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


_positive = _number(lambda x: x > 0, "a positive number")
_mass = _number(lambda x: 0 <= x <= MAX_MASS, f"a non-negative number of kg up to {MAX_MASS:g}")
_density = _number(lambda x: 0 < x <= 1e5, "a positive number of kg/m^3 up to 1e5")
_force = _number(lambda x: abs(x) <= MAX_FORCE, f"a number of N within ±{MAX_FORCE:g}")
_duration = _number(
    lambda x: 0 < x <= MAX_DURATION, f"a positive number of s up to {MAX_DURATION:g}"
)
_step = _number(lambda x: MIN_STEP <= x <= 1.0, f"a positive number of s from {MIN_STEP:g} to 1")
_angle = _number(lambda x: abs(x) <= 360, "a number of degrees within ±360")
_gain = _number(lambda x: 0 <= x <= 1e6, "a non-negative number up to 1e6")
_speed = _number(lambda x: 0 < x <= 1e3, "a positive number up to 1000")
_samples, _repeats = _whole(2), _whole(1, 1000)


def _params(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--params", metavar="FILE", type=Path, help="parameter file (default: the paper's machine)"
    )


def _output(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--output", metavar="FILE", type=Path, help="write to FILE (atomically) instead of stdout"
    )


def _format(parser: argparse.ArgumentParser, *choices: str) -> None:
    parser.add_argument(
        "--format",
        choices=choices,
        default=choices[0],
        help=f"output format (default: {choices[0]})",
    )


def _machine() -> _Parser:
    common = _Parser(add_help=False)
    _params(common)
    load = common.add_mutually_exclusive_group()
    load.add_argument(
        "--payload",
        choices=PAYLOADS,
        default="sae",
        help="bucket load: SAE J296 or CECE heaped soil, or none (default: sae)",
    )
    load.add_argument(
        "--payload-mass",
        metavar="KG",
        type=_mass,
        help="payload mass in kg, instead of a rated load",
    )
    common.add_argument(
        "--soil-density",
        metavar="KG_M3",
        type=_density,
        help="soil density for the rated load (default: the file's, 1200)",
    )
    return common


def _forces(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--samples",
        metavar="N",
        type=_samples,
        default=301,
        help="samples from 0 to the duration, both ends included (default: 301)",
    )
    parser.add_argument(
        "--duration",
        metavar="S",
        type=_duration,
        default=3.0,
        help="duration in s (default: 3, one period of the path)",
    )
    _format(parser, "table", "csv", "json", "markdown")
    parser.add_argument(
        "--trajectory",
        metavar="FILE",
        type=Path,
        help="your own operation instead of the move: a CSV of t,x3,y3,z3,pitch "
        "or t,q1,q2,q3,q4 (SI), optionally with fx,fy,fz",
    )
    parser.add_argument(
        "--tip-force",
        metavar="FX,FY,FZ",
        default=None,
        type=_numbers(3, _force, "three forces FX,FY,FZ in N"),
        help="force on the machine at the tooth tip, N in frame I (y up)",
    )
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
    _stance(parser)
    _fit(parser)
    from excavator.dynamics.algorithms import METHODS  # imports Pinocchio: inside main's handlers

    parser.add_argument(
        "--method",
        choices=METHODS,
        default="rnea",
        help="inverse dynamics: Pinocchio's RNEA, or the paper's Lagrange, "
        "Gibbs-Appell/Kane or virtual work (default: rnea)",
    )
    _output(parser)


def _groups(text: str) -> tuple[str, ...]:
    from excavator.io.tables import COLUMN_GROUPS  # the table's groups, named once

    groups = tuple(g.strip() for g in text.split(",") if g.strip())
    unknown = [g for g in groups if g not in COLUMN_GROUPS]
    if not groups or unknown:
        raise argparse.ArgumentTypeError(
            f"must name column groups from {', '.join(COLUMN_GROUPS)}, got {text!r}"
        )
    return groups


def _width(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--width",
        metavar="N",
        type=_whole(20, 10_000),
        help="fit the table to N columns (default: COLUMNS, else the terminal's, else 100)",
    )


def _fit(parser: argparse.ArgumentParser) -> None:
    """How the human table fits the terminal (``excavator.io.layout``)."""
    _width(parser)
    show = parser.add_mutually_exclusive_group()
    show.add_argument(
        "--columns",
        metavar="GROUPS",
        type=_groups,
        help="the table's column groups, such as q,force,pressure (default: what fits)",
    )
    show.add_argument("--wide", action="store_true", help="every column group, however wide")


def _stance(parser: argparse.ArgumentParser) -> None:
    """The whole machine's stance for the stability columns (cop_x, cop_z, margin)."""
    parser.add_argument(
        "--blade",
        choices=("up", "down"),
        default="up",
        help="the dozer blade raised or on the ground, for the stability margin (default: up)",
    )
    parser.add_argument(
        "--slew",
        metavar="DEG",
        type=_angle,
        default=0.0,
        help="the house's slew over the tracks, deg (default: 0, the arm over the blade)",
    )


def _slew(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--angle",
        metavar="DEG",
        type=_angle,
        default=90.0,
        help="slew from 0 to this angle, deg (default: 90, over the side)",
    )
    parser.add_argument(
        "--time",
        metavar="S",
        type=_number(lambda x: 0.1 <= x <= 1000, "a number of s from 0.1 to 1000"),
        default=3.0,
        help="from rest to rest, s (default: 3: a peak of 2 x angle / time, 60 deg/s)",
    )
    parser.add_argument(
        "--radius",
        metavar="M",
        type=_number(lambda x: 0 < x <= 100, "a positive number of m up to 100"),
        default=3.0,
        help="the bucket pin's radius from the slew axis, m (default: 3)",
    )
    parser.add_argument(
        "--height",
        metavar="M",
        type=_number(lambda x: abs(x) <= 100, "a number of m within ±100"),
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
    _format(parser, "table", "csv", "json")
    _output(parser)


def _cycle(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    parser.add_argument(
        "--soil",
        metavar="NAME",
        default="sandy-loam",
        help="the soil, by name in the soils file (default: sandy-loam, the paper's; the "
        "shipped file also has dry-sand, clay and gravel)",
    )
    parser.add_argument(
        "--soils",
        metavar="FILE",
        type=Path,
        help="your own soils file (default: the shipped soils.yaml)",
    )
    length = _number(lambda x: 0 <= x <= 10, "a number of m from 0 to 10")
    parser.add_argument(
        "--depth",
        metavar="M",
        type=length,
        default=0.2,
        help="depth of the cut below the ground, m (default: 0.2)",
    )
    parser.add_argument(
        "--length",
        metavar="M",
        type=length,
        default=0.8,
        help="length of the cut toward the machine, m (default: 0.8)",
    )
    parser.add_argument(
        "--radius",
        metavar="M",
        type=length,
        default=3.1,
        help="the cut's start from the slew axis, m (default: 3.1)",
    )
    parser.add_argument(
        "--swing",
        metavar="DEG",
        type=_angle,
        default=90.0,
        help="the house's slew to the truck, deg (default: 90)",
    )
    parser.add_argument(
        "--dump-height",
        metavar="M",
        type=length,
        default=1.6,
        help="the teeth above the ground at the dump, m (default: 1.6)",
    )
    parser.add_argument(
        "--dt", metavar="S", type=_step, default=0.01, help="sample spacing, s (default: 0.01)"
    )
    parser.add_argument(
        "--strict",
        action="store_true",
        help="exit 1 if a cylinder leaves its stroke, exceeds relief or nears toggle",
    )
    parser.add_argument(
        "--actuation",
        choices=("force", "hydraulic"),
        default="force",
        help="hydraulic: also track the cycle on the machine's hydraulics, for the cycle time "
        "and the pump's energy by phase (needs the [engine] extra) (default: force)",
    )
    parser.add_argument(
        "--plot",
        metavar="PNG",
        type=Path,
        help="also draw forces, pressures, soil force and payload over time (the [plot] extra)",
    )
    _width(parser)
    _format(parser, "table", "csv", "json", "markdown")
    _output(parser)


def _mjcf(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--linkage-masses",
        action="store_true",
        help="give the six-bar's links and the cylinders' barrels and rods the masses of the "
        "file's linkage_masses section (default: a gram each, as good as the paper's none)",
    )
    _output(parser)


def _completion(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("shell", choices=("bash", "zsh"), help="the shell")
    _output(parser)


def _payload(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    parser.add_argument(
        "--standard",
        choices=("sae", "cece"),
        default="sae",
        help="SAE J296 (1:1 repose) or CECE (1:2 repose) (default: sae)",
    )
    parser.add_argument(
        "--soil-density",
        metavar="KG_M3",
        type=_density,
        help="soil density (default: the file's, 1200 kg/m^3)",
    )
    _format(parser, "table", "json")
    _output(parser)


def _bench(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--samples",
        metavar="N",
        type=_samples,
        default=2000,
        help="states of the move operation for the formulations (default: 2000)",
    )
    parser.add_argument(
        "--pipeline-samples",
        metavar="N",
        type=_samples,
        default=200_000,
        help="samples for the whole pipeline (default: 200000)",
    )
    parser.add_argument(
        "--repeats",
        metavar="R",
        type=_repeats,
        default=7,
        help="repeats; each figure is their median (default: 7)",
    )
    parser.add_argument(
        "--envs",
        metavar="N",
        type=_samples,
        default=1000,
        help="simulations in the engine's batch (default: 1000)",
    )
    parser.add_argument(
        "--grid",
        metavar="N",
        type=_samples,
        default=100,
        help="angles per joint of the envelope, N^3 poses (default: 100)",
    )
    _format(parser, "table", "markdown")
    _output(parser)


def _digging(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    parser.add_argument(
        "--samples",
        metavar="N",
        type=_samples,
        default=181,
        help="joint angles per curve (default: 181)",
    )
    _format(parser, "table", "json")
    _output(parser)


def _lift(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    _format(parser, "table", "json", "markdown", "csv")
    _output(parser)


def _envelope(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--grid",
        metavar="N",
        type=_samples,
        default=100,
        help="angles per joint for boom, stick and bucket: N^3 poses (default: 100)",
    )
    _format(parser, "table", "json")
    parser.add_argument(
        "--plot",
        metavar="PNG",
        type=Path,
        help="also write a heat map (needs matplotlib: the [plot] extra)",
    )
    _output(parser)


def _params_and_payload(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    parser.add_argument(
        "--payload", choices=PAYLOADS, default="sae", help="bucket load (default: sae)"
    )


def _plot(parser: argparse.ArgumentParser) -> None:
    _params_and_payload(parser)
    parser.add_argument(
        "--output",
        dest="folder",
        metavar="DIR",
        type=Path,
        required=True,
        help="folder for the PNGs",
    )
    parser.add_argument(
        "--actuation",
        choices=("force", "hydraulic"),
        default="force",
        help="hydraulic: also the chamber pressures and spools of the move under hydraulic "
        "actuation (needs the [engine] extra) (default: force)",
    )


def _hydraulic_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--feedback",
        metavar="K",
        type=_gain,
        default=10.0,
        help="hydraulic actuation: the tracking gain, 1/s: the joints' errors die as "
        "(s + K)^2, on top of the flow feed-forward (default: 10)",
    )
    loop = parser.add_mutually_exclusive_group()
    loop.add_argument(
        "--spool",
        metavar="FILE",
        type=Path,
        help="hydraulic actuation in open loop: spool commands from a CSV t,u1..u4 (each in "
        "[-1, 1]) instead of tracking the move",
    )
    loop.add_argument(
        "--trajectory",
        metavar="FILE",
        type=Path,
        help="hydraulic actuation: track this joint-form trajectory file, sampled every --dt "
        "(such as excavator excite writes), instead of the move; the run lasts the file",
    )


def _colour(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--colour",
        choices=("force", "pressure"),
        default="force",
        help="what the barrels' colour shows on the --html page; pressure needs --actuation "
        "hydraulic (default: force)",
    )


def _simulate(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--actuation",
        choices=("force", "hydraulic"),
        default="force",
        help="force: ideal cylinder forces; hydraulic: valves, pump and oil from the parameter "
        "file's hydraulics section (needs the [engine] extra) (default: force)",
    )
    _hydraulic_options(parser)
    _stance(parser)
    _fit(parser)
    parser.add_argument(
        "--controller-payload",
        choices=PAYLOADS,
        help="payload the controller's model assumes (default: the plant's)",
    )
    parser.add_argument(
        "--gains",
        metavar="KP,KD",
        default=[400.0, 40.0],
        type=_numbers(2, _gain, "two gains KP,KD"),
        help="PD gains on every joint, 1/s^2 and 1/s (default: 400,40)",
    )
    parser.add_argument(
        "--perturb",
        metavar="DEG",
        type=_angle,
        default=2.0,
        help="start each joint this far off the path (default: 2)",
    )
    parser.add_argument(
        "--duration", metavar="S", type=_duration, default=3.0, help="simulated time (default: 3)"
    )
    parser.add_argument(
        "--dt",
        metavar="S",
        type=_step,
        default=1e-3,
        help="control and integration step (default: 0.001)",
    )
    parser.add_argument(
        "--integrator",
        choices=("rk4", "euler"),
        default="rk4",
        help="RK4, or semi-implicit Euler for long runs (default: rk4)",
    )
    parser.add_argument(
        "--batch",
        metavar="N",
        type=_whole(1, 100_000),
        help="run N simulations at once on the compiled engine (the [engine] extra), each "
        "started --perturb deg off at random, and print the distribution of their errors",
    )
    parser.add_argument(
        "--perturb-seed",
        metavar="S",
        type=_whole(0, 2**32 - 1),
        default=0,
        help="seed of the batch's random starts (default: 0)",
    )
    _format(parser, "table", "csv", "json", "markdown")
    parser.add_argument(
        "--html",
        metavar="FILE",
        type=Path,
        help="also write a playback page of the simulated motion",
    )
    _colour(parser)
    _output(parser)


def _play(parser: argparse.ArgumentParser) -> None:
    _params_and_payload(parser)
    parser.add_argument(
        "--samples",
        metavar="N",
        type=_samples,
        default=301,
        help="frames over one period (default: 301)",
    )
    parser.add_argument(
        "--speed",
        metavar="X",
        type=_speed,
        default=1.0,
        help="playback speed, 1 = real time (default: 1)",
    )
    parser.add_argument("--open", action="store_true", help="open the viewer in a browser")
    parser.add_argument(
        "--cycle",
        action="store_true",
        help="play the dig-and-dump cycle of `excavator cycle` instead: the soil with its cut "
        "and the soil's force on the teeth as an arrow",
    )
    parser.add_argument(
        "--soil",
        metavar="NAME",
        default="sandy-loam",
        help="the soil of --cycle, by name in the shipped soils (default: sandy-loam)",
    )
    parser.add_argument(
        "--html",
        metavar="FILE",
        type=Path,
        help="write a self-contained page (no server, no network) instead",
    )


def _convert(parser: argparse.ArgumentParser) -> None:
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
    _output(parser)


def _pose(text: str) -> list[float]:
    return _numbers(4, _angle, "four joint angles in deg")(text)


def _energy(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--duration", metavar="S", type=_duration, default=3.0, help="simulated time (default: 3)"
    )
    parser.add_argument(
        "--dt", metavar="S", type=_step, default=1e-3, help="control step (default: 0.001)"
    )
    _hydraulic_options(parser)
    _format(parser, "table", "json")
    _output(parser)


_fraction = _number(lambda x: 0 <= x <= 0.1, "a fraction of full scale from 0 to 0.1")


def _masses(text: str) -> list[float]:
    parts = text.split(",")
    if not 1 <= len(parts) <= 1000:
        raise argparse.ArgumentTypeError(f"must be 1 to 1000 masses KG,KG,..., got {text[:40]!r}")
    return [_mass(part) for part in parts]


def _synth_log(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    parser.add_argument(
        "--payloads",
        metavar="KG,KG,...",
        type=_masses,
        default=[0.0, 43.39, 86.78],
        help="one move cycle per payload, kg (default: 0,43.39,86.78: empty, half, rated)",
    )
    parser.add_argument(
        "--fill-dump",
        action="store_true",
        help="each cycle (4.5 s) fills its bucket as it digs, carries and dumps: the payload "
        "steps up and down (default: the move with its payload held throughout)",
    )
    parser.add_argument(
        "--seed",
        metavar="S",
        type=_whole(0, 2**32 - 1),
        default=0,
        help="seed of the noise (default: 0)",
    )
    parser.add_argument(
        "--noise",
        metavar="F",
        type=_fraction,
        default=0.0025,
        help="pressure noise, a fraction of 35 MPa (default: 0.0025)",
    )
    parser.add_argument(
        "--tip-force",
        metavar="FX,FY,FZ",
        type=_numbers(3, _force, "FX,FY,FZ"),
        help="a constant force on the teeth, N in frame I (default: none)",
    )
    parser.add_argument(
        "--trajectory",
        metavar="FILE",
        type=Path,
        help="each cycle tracks this joint-form trajectory file, sampled every 1 ms (such as "
        "excavator excite writes), instead of the move",
    )
    _output(parser)


def _identify(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "logs",
        metavar="LOG",
        type=Path,
        nargs="+",
        help="logs with a payload column (calibration) or taken as empty",
    )
    _params(parser)
    parser.add_argument(
        "--consistent",
        action="store_true",
        help="keep every link physical (pseudo-inertia positive semidefinite) and the friction "
        "non-negative: a semidefinite program (the [identify] extra: cvxpy, Clarabel)",
    )
    parser.add_argument(
        "--parameters",
        metavar="FILE",
        type=Path,
        help="with --consistent: also write a parameter file like the base one, its links "
        "replaced by the fitted ones",
    )
    parser.add_argument(
        "--slow-rod",
        metavar="M/S",
        type=_number(lambda x: 0 <= x <= 1, "a rod speed in m/s from 0 to 1"),
        help="leave out the rows where a rod is slower (default: 0.01, where the seals' "
        "friction is least like the fit's; 0 to calibrate a weigher on its own cycles)",
    )
    parser.add_argument(
        "--output",
        metavar="FIT",
        type=Path,
        help="write the fit (JSON, for weigh and tip-force) to FIT atomically",
    )


def _excite(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    parser.add_argument(
        "--seed",
        metavar="S",
        type=_whole(0, 2**32 - 1),
        default=0,
        help="seed of the design's random start (default: 0)",
    )
    _output(parser)


def _weigh(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("log", metavar="LOG", type=Path, help="a log, one cycle per segment")
    _params(parser)
    parser.add_argument(
        "--fit",
        metavar="FIT",
        type=Path,
        required=True,
        help="the fit that excavator identify wrote",
    )
    _format(parser, "table", "json")
    _output(parser)


def _tip_force(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("log", metavar="LOG", type=Path, help="a log")
    _params(parser)
    parser.add_argument(
        "--payload-mass",
        metavar="KG",
        type=_mass,
        default=0.0,
        help="the payload, kg: known, or as excavator weigh estimated it (default: 0)",
    )
    parser.add_argument(
        "--fit",
        metavar="FIT",
        type=Path,
        help="the fit of excavator identify (default: the parameter file's model)",
    )
    _format(parser, "csv", "json")
    _output(parser)


def _evaluate(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    parser.add_argument(
        "--spread",
        metavar="F",
        type=_number(lambda x: 0 <= x <= 0.5, "a fraction from 0 to 0.5"),
        default=0.3,
        help="the logs' machine has its links' masses and inertias up to this fraction off the "
        "parameter file's, which is all the estimators know (default: 0.3)",
    )
    parser.add_argument(
        "--cycles",
        metavar="N",
        type=_whole(1, 10_000),
        default=50,
        help="test cycles, payloads from empty to 120 %% of rated (default: 50)",
    )
    parser.add_argument(
        "--seed",
        metavar="S",
        type=_whole(0, 2**32 - 1),
        default=0,
        help="seed of payloads and noise (default: 0)",
    )
    parser.add_argument(
        "--plot",
        metavar="FILE",
        type=Path,
        help="also draw estimated against true payload, a PNG (the [plot] extra)",
    )
    _format(parser, "table", "json")
    _output(parser)


def _draw(parser: argparse.ArgumentParser) -> None:
    _params(parser)
    parser.add_argument(
        "--pose",
        metavar="DEG,DEG,DEG,DEG",
        type=_pose,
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


# name: (help, takes the machine options, adds its own arguments)
_SUBCOMMANDS: dict[str, tuple[str, bool, Callable[[argparse.ArgumentParser], None]]] = {
    "forces": ("cylinder-force table of the loaded move operation", True, _forces),
    "urdf": ("the URDF used for the forces", True, _output),
    "payload": ("rated bucket load (eqs. 30-31)", False, _payload),
    "play": ("play the loaded move operation in the browser (meshcat)", False, _play),
    "simulate": ("track the move operation under cylinder forces (ABA)", True, _simulate),
    "synth-log": ("a synthetic machine log from the hydraulic simulation", False, _synth_log),
    "excite": ("an exciting trajectory for identification (Fourier series)", False, _excite),
    "identify": ("inertial and friction parameters from logs (base parameters)", False, _identify),
    "weigh": ("the payload of each bucket cycle of a log", False, _weigh),
    "tip-force": ("the force of the soil on the teeth along a log", False, _tip_force),
    "evaluate": ("Monte-Carlo of onboard weighing on synthetic cycles", False, _evaluate),
    "energy": (
        "the energy ledger of the move under hydraulic actuation (needs the [engine] extra)",
        True,
        _energy,
    ),
    "digging-forces": ("bucket breakout and arm tear-out, ISO 6015 style", False, _digging),
    "lift-chart": ("rated lift charts by ISO 10567: tipping and hydraulics", False, _lift),
    "envelope": ("static cylinder forces over the workspace, worst poses", True, _envelope),
    "slew": ("the stability margin while the house slews with the load out", True, _slew),
    "cycle": ("a dig-and-dump cycle in a soil: soil forces, fill, cylinders", False, _cycle),
    "mjcf": ("a MuJoCo model with the closed chains closed, actuators and sensors", True, _mjcf),
    "plot": (
        "PNGs of the paper's Figures 6-8, pressures and digging forces (needs the [plot] extra)",
        False,
        _plot,
    ),
    "bench": ("benchmark the formulations, pipeline and start-up", False, _bench),
    "convert": ("a parameter file in the paper's form or as pin coordinates", False, _convert),
    "draw": (
        "the labelled side view of a machine, as SVG or PNG (needs the [plot] extra)",
        False,
        _draw,
    ),
    "completion": ("a shell's completion script: bash or zsh", False, _completion),
}


def _parser(only: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser: every subcommand, or ``only`` that one (the others' options
    take a few ms to build, which a command that runs need not spend)."""
    parser = _Parser(
        prog="excavator",
        description=(
            "Dynamics of a mini hydraulic excavator's manipulator: joint torques by RNEA and "
            "hydraulic cylinder forces for the loaded move operation, and what follows from them."
        ),
    )
    from excavator import __version__

    parser.add_argument("--version", action="version", version=f"excavator {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    machine, budget = _machine(), _Parser(add_help=False)
    budget.add_argument(
        "--quiet",
        action="store_true",
        help="say nothing on stderr but errors: no progress, no 'wrote FILE' (default: say)",
    )
    budget.add_argument(
        "--memory-budget",
        metavar="SIZE",
        type=_memory_budget,
        help="refuse runs that would need more memory, such as 512M or 4G "
        "(default: EXCAVATOR_MEMORY_BUDGET, else 2G)",
    )
    from excavator.cli.examples import epilog

    for name, (text, with_machine, arguments) in _SUBCOMMANDS.items():
        if only is not None and name != only:
            continue
        parents: list[_Parser] = [machine, budget] if with_machine else [budget]
        arguments(
            sub.add_parser(
                name,
                help=text,
                parents=parents,
                epilog=epilog(name),
                formatter_class=argparse.RawDescriptionHelpFormatter,
            )
        )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (module docstring)."""
    with _signals():
        try:
            return _run(argv)
        except _UsageError as error:
            print(error, file=sys.stderr)
            return EXIT_BAD_INPUT
        except BrokenPipeError:  # the reader (head, less) stopped early: not an error
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - silences the flush at exit
            return 0
        except KeyboardInterrupt:
            print("excavator: interrupted", file=sys.stderr)
            return 128 + signal.SIGINT
        except _Stopped as stop:
            print(f"excavator: stopped by {signal.Signals(stop.signum).name}", file=sys.stderr)
            return 128 + stop.signum
        except Exception as error:
            from excavator.errors import ExcavatorError

            if isinstance(error, (ExcavatorError, OSError)):
                print(f"excavator: error: {_one_line(error)}", file=sys.stderr)
                return EXIT_BAD_INPUT
            print(
                "excavator: internal error: this is a bug in excavator, please report it "
                "with the traceback below",
                file=sys.stderr,
            )
            traceback.print_exc()
            return EXIT_BUG


def _run(argv: Sequence[str] | None) -> int:
    if "_ARGCOMPLETE" in os.environ:  # a shell asks for completions: answer and exit
        import argcomplete

        argcomplete.autocomplete(_parser())
    argv = sys.argv[1:] if argv is None else list(argv)
    first = argv[0] if argv else None  # options before the command: only -h and --help
    args = _parser(first if first in _SUBCOMMANDS else None).parse_args(argv)
    from excavator.budget import set_budget
    from excavator.cli.commands import COMMANDS
    from excavator.io.output import Outputs

    set_budget(args.memory_budget)
    try:
        outputs = Outputs(f"excavator {args.command}", quiet=args.quiet)
        with warnings.catch_warnings(), outputs:
            # NumPy's overflow warnings would add lines: results are checked to be finite.
            warnings.simplefilter("ignore", RuntimeWarning)
            failures = COMMANDS[args.command](args, outputs)
    finally:
        set_budget(None)
    for line in failures:
        print(f"excavator {args.command}: {line}", file=sys.stderr)
    return EXIT_INFEASIBLE if failures else 0


@contextmanager
def _signals() -> Iterator[None]:
    """SIGTERM and SIGHUP raise _Stopped while the run lasts (in the main thread only)."""

    def stop(signum: int, _frame: FrameType | None) -> None:
        raise _Stopped(signum)

    try:
        previous = {signum: signal.signal(signum, stop) for signum in _SIGNALS}
    except ValueError:  # not the main thread: leave signals to the caller
        previous = {}
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def _one_line(error: BaseException) -> str:
    if isinstance(error, OSError) and error.filename:
        return f"{error.filename}: {error.strerror}"
    return " ".join(str(error).split())
