"""The options that several commands share, and the types that check every value a user
gives: a bad one is refused by argparse in one line (``Parser``), before the command runs."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

MAX_COUNT = 10**12  # samples, frames, angles: more is refused before any arithmetic


PAYLOADS = ("sae", "cece", "none")


MAX_MASS, MAX_FORCE, MAX_DURATION = 1e6, 1e9, 1e6  # kg, N, s: wide enough for any excavator


MIN_STEP = 1e-6  # s: a step below a microsecond is below any hydraulic time constant


class Parser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{self.prog}: error: {message}")


class UsageError(Exception):
    pass


def needs_extra(extra: str) -> str:
    """How every message about a missing extra ends: what to install."""
    return f"needs the {extra} extra: pip install 'excavator[{extra}]'"


def number(check: Callable[[float], bool], what: str) -> Callable[[str], float]:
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


def numbers(count: int, parse: Callable[[str], float], what: str) -> Callable[[str], list[float]]:
    def parse_all(text: str) -> list[float]:
        parts = text.split(",")
        if len(parts) != count:
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return [parse(part) for part in parts]

    parse_all.__name__ = what
    return parse_all


def whole(minimum: int, maximum: int = MAX_COUNT) -> Callable[[str], int]:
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


def time_budget(text: str) -> float:
    from excavator.budget import parse_duration

    return _argument(parse_duration, text)


def memory_budget(text: str) -> int:
    from excavator.budget import parse_size

    return _argument(parse_size, text)


_Parsed = TypeVar("_Parsed")


def _argument(parse: Callable[[str], _Parsed], text: str) -> _Parsed:
    """``parse(text)`` as argparse's type: its one-line ExcavatorError a usage error."""
    from excavator.errors import ExcavatorError

    try:
        return parse(text)
    except ExcavatorError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


positive = number(lambda x: x > 0, "a positive number")


mass = number(lambda x: 0 <= x <= MAX_MASS, f"a non-negative number of kg up to {MAX_MASS:g}")


density = number(lambda x: 0 < x <= 1e5, "a positive number of kg/m^3 up to 1e5")


force = number(lambda x: abs(x) <= MAX_FORCE, f"a number of N within ±{MAX_FORCE:g}")


duration = number(lambda x: 0 < x <= MAX_DURATION, f"a positive number of s up to {MAX_DURATION:g}")


step = number(lambda x: MIN_STEP <= x <= 1.0, f"a positive number of s from {MIN_STEP:g} to 1")


angle = number(lambda x: abs(x) <= 360, "a number of degrees within ±360")


gain = number(lambda x: 0 <= x <= 1e6, "a non-negative number up to 1e6")


speed = number(lambda x: 0 < x <= 1e3, "a positive number up to 1000")


samples, repeats = whole(2), whole(1, 1000)


def params(parser: argparse.ArgumentParser) -> None:
    """``--params FILE`` or ``--machine NAME`` (a shipped one), one or the other."""
    machine = parser.add_mutually_exclusive_group()
    machine.add_argument(
        "--params", metavar="FILE", type=Path, help="parameter file (default: the paper's machine)"
    )
    machine.add_argument(
        "--machine",
        metavar="NAME",
        dest="params",
        type=shipped_machine,
        help="a shipped machine by name, instead of --params (excavator machines lists them)",
    )


def shipped_machine(text: str) -> Path:
    from excavator.machine.catalogue import machine_file

    return _argument(machine_file, text)


def output(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--output", metavar="FILE", type=Path, help="write to FILE (atomically) instead of stdout"
    )


def formats(parser: argparse.ArgumentParser, *choices: str) -> None:
    parser.add_argument(
        "--format",
        choices=choices,
        default=choices[0],
        help=f"output format (default: {choices[0]})",
    )


def machine_options() -> Parser:
    common = Parser(add_help=False)
    params(common)
    load = common.add_mutually_exclusive_group()
    load.add_argument(
        "--payload",
        choices=PAYLOADS,
        default="rated",
        help="bucket load: SAE J296 or CECE heaped soil, or none (default: sae where the file "
        "has a bucket section, else none)",
    )
    load.add_argument(
        "--payload-mass",
        metavar="KG",
        type=mass,
        help="payload mass in kg, instead of a rated load",
    )
    common.add_argument(
        "--soil-density",
        metavar="KG_M3",
        type=density,
        help="soil density for the rated load (default: the file's, 1200)",
    )
    return common


def groups(text: str) -> tuple[str, ...]:
    from excavator.io.tables import COLUMN_GROUPS  # the table's groups, named once

    groups = tuple(g.strip() for g in text.split(",") if g.strip())
    unknown = [g for g in groups if g not in COLUMN_GROUPS]
    if not groups or unknown:
        raise argparse.ArgumentTypeError(
            f"must name column groups from {', '.join(COLUMN_GROUPS)}, got {text!r}"
        )
    return groups


def width(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--width",
        metavar="N",
        type=whole(20, 10_000),
        help="fit the table to N columns (default: COLUMNS, else the terminal's, else 100)",
    )


def table_fit(parser: argparse.ArgumentParser) -> None:
    """How the human table fits the terminal (``excavator.io.layout``)."""
    width(parser)
    show = parser.add_mutually_exclusive_group()
    show.add_argument(
        "--columns",
        metavar="GROUPS",
        type=groups,
        help="the table's column groups, such as q,force,pressure (default: what fits)",
    )
    show.add_argument("--wide", action="store_true", help="every column group, however wide")


def stance(parser: argparse.ArgumentParser) -> None:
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
        type=angle,
        default=0.0,
        help="the house's slew over the tracks, deg (default: 0, the arm over the blade)",
    )


period_seconds = number(lambda x: 0.3 <= x <= 3600, "a period from 0.3 to 3600 s")


def period(parser: argparse.ArgumentParser) -> None:
    """``--period S``: the move's figure-of-eight slowed (or sped up) uniformly."""
    parser.add_argument(
        "--period",
        metavar="S",
        type=period_seconds,
        default=3.0,
        help="take the move's figure-of-eight in S seconds: the same path as eq. 33's 3 s, "
        "slowed or sped up uniformly (default: 3)",
    )


def tip_force(parser: argparse.ArgumentParser, text: str) -> None:
    """``--tip-force FX,FY,FZ``: a force on the teeth (N, frame I), as ``text`` says."""
    parser.add_argument(
        "--tip-force",
        metavar="FX,FY,FZ",
        type=numbers(3, force, "three forces FX,FY,FZ in N"),
        help=text,
    )


def motor(parser: argparse.ArgumentParser, text: str) -> None:
    """``--motor MACHINE``: the shipped machine whose electric section sizes the electric
    actuators of a hydraulic one (``excavator compare``'s rule), as ``text`` says."""
    parser.add_argument("--motor", metavar="MACHINE", default="exact", help=text)


def hydraulic(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--feedback",
        metavar="K",
        type=gain,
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


def colour(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--colour",
        choices=("force", "pressure"),
        default="force",
        help="what the barrels' colour shows on the --html page; pressure needs --actuation "
        "hydraulic (default: force)",
    )


def params_and_payload(parser: argparse.ArgumentParser) -> None:
    params(parser)
    parser.add_argument(
        "--payload",
        choices=PAYLOADS,
        default="rated",
        help="bucket load (default: sae where the file has a bucket section, else none)",
    )


def pose(text: str) -> list[float]:
    return numbers(4, angle, "four joint angles in deg")(text)
