"""Tools: the benchmark and shell completion."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from excavator.cli import options
from excavator.cli.common import write_text
from excavator.cli.registry import Command, Failures

if TYPE_CHECKING:
    from excavator.io.output import Outputs

    pass


def _bench_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--samples",
        metavar="N",
        type=options.samples,
        default=2000,
        help="states of the move operation for the formulations (default: 2000)",
    )
    parser.add_argument(
        "--pipeline-samples",
        metavar="N",
        type=options.samples,
        default=200_000,
        help="samples for the whole pipeline (default: 200000)",
    )
    parser.add_argument(
        "--repeats",
        metavar="R",
        type=options.repeats,
        default=7,
        help="repeats; each figure is their median (default: 7)",
    )
    parser.add_argument(
        "--envs",
        metavar="N",
        type=options.samples,
        default=1000,
        help="simulations in the engine's batch (default: 1000)",
    )
    parser.add_argument(
        "--grid",
        metavar="N",
        type=options.samples,
        default=100,
        help="angles per joint of the envelope, N^3 poses (default: 100)",
    )
    from excavator.cli.bench import SECTIONS  # imports Pinocchio: inside main's handlers

    parser.add_argument(
        "--only",
        choices=SECTIONS,
        help="measure this section alone (default: all; engine and hydraulic compile)",
    )
    options.formats(parser, "table", "markdown")
    options.output(parser)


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
        args.only,
    )
    from excavator.io.layout import terminal_width

    width = terminal_width(None, sys.stdout if args.output is None else None)
    table = format_rows(rows, markdown=args.format == "markdown", width=width)
    return write_text(outputs, args, table + "\n" + baselines_note(rows))


def _completion_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("shell", choices=("bash", "zsh"), help="the shell")
    options.output(parser)


def completion(args: argparse.Namespace, outputs: Outputs) -> Failures:
    """The shell code that completes excavator's commands and options, by argcomplete."""
    import argcomplete

    return write_text(outputs, args, argcomplete.shellcode(["excavator"], shell=args.shell))


BENCH = Command(
    "bench",
    "benchmark the formulations, pipeline and start-up",
    _bench_arguments,
    bench,
    (
        "excavator bench --only formulations --samples 100 --repeats 1",
        "excavator bench --samples 100 --pipeline-samples 2000 --repeats 1 --envs 2 --grid 5",
        "excavator bench --format markdown",
    ),
    machine=False,
)

COMPLETION = Command(
    "completion",
    "a shell's completion script: bash or zsh",
    _completion_arguments,
    completion,
    (
        "excavator completion bash > /dev/null",
        'eval "$(excavator completion bash)"   # in ~/.bashrc',
        'eval "$(excavator completion zsh)"    # in ~/.zshrc',
    ),
    machine=False,
)

COMMANDS = (
    BENCH,
    COMPLETION,
)
