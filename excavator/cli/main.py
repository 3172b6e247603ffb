"""The command line: ``excavator COMMAND``, with argparse; the commands are records in the
modules of ``registry.ROOMS``.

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
import os
import signal
import sys
import traceback
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from types import FrameType
from typing import TYPE_CHECKING

from excavator.cli.options import (
    Parser,
    UsageError,
    machine_options,
    memory_budget,
    needs_extra,
    time_budget,
)
from excavator.machine.text import nearest

if TYPE_CHECKING:
    from excavator.cli.registry import Command

__all__ = ["main", "parse"]

EXIT_BAD_INPUT = 2


EXIT_INFEASIBLE = 1  # --strict: the data is written, and a limit is broken


EXIT_BUG = 70  # EX_SOFTWARE of sysexits.h


_SIGNALS = (signal.SIGTERM, signal.SIGHUP)


class _Stopped(BaseException):
    """A signal that ends the run (SIGTERM, SIGHUP): raised so that every ``finally`` runs,
    outputs are discarded and child processes stop."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _parser(
    only: str | None = None, known: dict[str, Command] | None = None
) -> argparse.ArgumentParser:
    """The command line's parser: every subcommand, or ``only`` that one (the others' options
    take a few ms to build, which a command that runs need not spend), of the registry's
    commands (``known``, where the caller has them)."""
    parser = Parser(
        prog="excavator",
        description=(
            "Dynamics of a mini hydraulic excavator's manipulator: joint torques by RNEA and "
            "hydraulic cylinder forces for the loaded move operation, and what follows from them."
        ),
    )
    from excavator import __version__

    parser.add_argument("--version", action="version", version=f"excavator {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    machine, budget = machine_options(), Parser(add_help=False)
    budget.add_argument(
        "--quiet",
        action="store_true",
        help="say nothing on stderr but errors: no progress, no 'wrote FILE' (default: say)",
    )
    budget.add_argument(
        "--memory-budget",
        metavar="SIZE",
        type=memory_budget,
        help="refuse runs that would need more memory, such as 512M or 4G "
        "(default: EXCAVATOR_MEMORY_BUDGET, else 2G)",
    )
    budget.add_argument(
        "--time-budget",
        metavar="DURATION",
        type=time_budget,
        help="refuse runs estimated to take longer, such as 90s, 25m, 4h or none "
        "(default: EXCAVATOR_TIME_BUDGET, else 1h)",
    )
    from excavator.cli.registry import commands

    for name, command in (known or commands()).items():
        if only is not None and name != only:
            continue
        parents: list[Parser] = [machine, budget] if command.machine else [budget]
        command.arguments(
            sub.add_parser(
                name,
                help=command.summary,
                description=command.summary[:1].upper() + command.summary[1:] + ".",
                parents=parents,
                epilog=command.epilog(),
                formatter_class=argparse.RawDescriptionHelpFormatter,
            )
        )
    return parser


def parse(argv: Sequence[str]) -> tuple[Command, argparse.Namespace]:
    """The command and the parsed options of ``excavator ARGV...``, not run."""
    from excavator.cli.registry import commands

    known = commands()
    args = _parser(argv[0], known).parse_args(argv)
    return known[args.command], args


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (module docstring)."""
    with _signals():
        try:
            return _run(argv)
        except UsageError as error:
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

            extra = _missing_extra(error)
            if extra is not None:
                print(f"{_prefix(argv)}: error: {needs_extra(extra)}", file=sys.stderr)
                return EXIT_BAD_INPUT
            if isinstance(error, (ExcavatorError, OSError)):
                print(f"{_prefix(argv)}: error: {_one_line(error)}", file=sys.stderr)
                return EXIT_BAD_INPUT
            print(
                "excavator: internal error: this is a bug in excavator, please report it "
                "with the traceback below",
                file=sys.stderr,
            )
            traceback.print_exc()
            return EXIT_BUG


EXTRAS = {
    "matplotlib": "plot",
    "casadi": "engine",
    "cvxpy": "identify",
    "clarabel": "identify",
    "mujoco": "mujoco",
}
"""The optional packages, by their top-level module, and the extra that installs each."""


def _missing_extra(error: BaseException) -> str | None:
    """The extra whose package is missing, where ``error`` is the import of an optional
    package failing: bad input (the installation's), not a bug."""
    if isinstance(error, ImportError) and error.name:
        return EXTRAS.get(error.name.split(".")[0])
    return None


def _prefix(argv: Sequence[str] | None) -> str:
    """``excavator COMMAND`` for the command being run, else ``excavator``: every error line
    starts with it."""
    words = sys.argv[1:] if argv is None else list(argv)
    if words and not words[0].startswith("-"):
        from excavator.cli.registry import commands

        if words[0] in commands():
            return f"excavator {words[0]}"
    return "excavator"


def _run(argv: Sequence[str] | None) -> int:
    if "_ARGCOMPLETE" in os.environ:  # a shell asks for completions: answer and exit
        import argcomplete

        argcomplete.autocomplete(_parser())
    argv = sys.argv[1:] if argv is None else list(argv)
    first = argv[0] if argv else None  # options before the command: only -h and --help
    from excavator.cli.registry import commands

    known = commands()
    if first in (None, "help"):
        print(_overview(known))
        return 0
    if not first.startswith("-") and first not in known:
        raise UsageError(
            f"excavator: error: unknown command {first[:40]!r}{nearest(first, known)} "
            "(excavator help lists the commands)"
        )
    parser = _parser(first if first in known else None, known)
    args, extra = parser.parse_known_args(argv)
    if extra:
        raise UsageError(_unrecognised(parser, args.command, extra))
    from excavator import budget as budgets
    from excavator.cli.costs import check
    from excavator.io.output import Outputs

    # the environment's budgets are read here, so that a bad one is bad input in any run
    memory, seconds = args.memory_budget, args.time_budget
    budgets.set_budget(budgets.memory_budget() if memory is None else memory)
    budgets.set_time_budget(budgets.time_budget() if seconds is None else seconds)
    try:
        check(known[args.command], args)
        outputs = Outputs(f"excavator {args.command}", quiet=args.quiet)
        with warnings.catch_warnings(), outputs:
            # NumPy's overflow warnings would add lines: results are checked to be finite.
            warnings.simplefilter("ignore", RuntimeWarning)
            failures = known[args.command].run(args, outputs)
    finally:
        budgets.set_budget(None)
        budgets.set_time_budget(None)
    for line in failures:
        print(f"excavator {args.command}: {line}", file=sys.stderr)
    return EXIT_INFEASIBLE if failures else 0


def _overview(known: dict[str, Command]) -> str:
    """What ``excavator`` and ``excavator help`` print: the commands grouped by what they
    are for (``registry.ROOMS``), each with its line."""
    from importlib import import_module

    from excavator.cli.registry import ROOMS

    width = max(map(len, known)) + 2
    lines = [
        "excavator: the dynamics of a mini hydraulic excavator's manipulator, its cylinders'",
        "forces and what follows from them.",
        "",
        "usage: excavator COMMAND [options]",
    ]
    for title, module in ROOMS:
        lines += ["", f"{title}:"]
        for command in import_module(module).COMMANDS:
            lines.append(f"  {command.name:<{width}}{command.summary}")
    lines += ["", "excavator COMMAND --help shows a command's options and examples."]
    return "\n".join(lines)


def _unrecognised(parser: argparse.ArgumentParser, command: str, extra: list[str]) -> str:
    """The one line for arguments that ``command`` does not take, with the nearest option."""
    subcommands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    options = [
        o for a in subcommands.choices[command]._actions for o in a.option_strings if o[:2] == "--"
    ]
    word = extra[0].split("=", 1)[0]
    hint = nearest(word, options) if word.startswith("-") else ""
    return f"excavator {command}: error: unrecognised argument {extra[0][:40]!r}{hint}"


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
