"""Studies at scale: ``excavator sweep``, a design study of a machine's parameters on Dask
(``excavator.studies``), resumable, with its Pareto front."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from excavator.cli import options
from excavator.cli.common import need_extra, say
from excavator.cli.registry import Command, Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from excavator.io.output import Outputs
    from excavator.studies.design import Study
    from excavator.studies.results import Folder
    from excavator.studies.runner import Runner

__all__ = ["COMMANDS", "runner_arguments", "runner_of"]

_ADDRESS = re.compile(r"^(?:(?:tcp|tls|inproc)://)?[A-Za-z0-9.\-\[\]:]{1,200}$")


def _address(text: str) -> str:
    if not _ADDRESS.match(text):
        raise argparse.ArgumentTypeError(
            f"must be a scheduler's address such as tcp://10.0.0.5:8786, got {text[:60]!r}"
        )
    return text


def _objectives(text: str) -> tuple[str, str]:
    parts = text.split(",")
    if len(parts) != 2 or not all(
        re.fullmatch(r"[A-Za-z0-9_.]{1,80}(:max|:min)?", p) for p in parts
    ):
        raise argparse.ArgumentTypeError(
            f"must be two outputs X,Y, each minimised or with :max, got {text[:60]!r}"
        )
    return parts[0], parts[1]


SHIPPED = ("digging", "bores-and-pump")
"""The shipped studies (``urdf/studies``), by name."""


def _study_file(text: str) -> Path:
    """A study file's path, or a shipped study's by its name."""
    if text in SHIPPED:
        from excavator.machine.parameters import urdf_dir

        return urdf_dir() / "studies" / f"{text}.yaml"
    return Path(text)


def runner_arguments(parser: argparse.ArgumentParser) -> None:
    """Where the tasks run: ``--workers``, ``--scheduler``, ``--serial``, ``--dashboard``."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        metavar="N",
        type=options.whole(1, 1024),
        help="worker processes of the local Dask cluster (default: this machine's cores)",
    )
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        type=_address,
        help="run on the Dask cluster of this scheduler instead (trusted: SECURITY.md)",
    )
    where.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    parser.add_argument(
        "--dashboard",
        action="store_true",
        help="the local cluster's dashboard on http://127.0.0.1:8787 (default: none)",
    )


def runner_of(args: argparse.Namespace) -> Runner:
    """The Runner the options ask for; one line where its extra is missing."""
    if not args.serial:
        need_extra("distributed", "scale", f"excavator {args.command} on Dask")
    from excavator.studies.runner import Runner

    return Runner(args.workers, args.scheduler, args.dashboard, args.serial)


def _sweep_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "study",
        metavar="STUDY",
        type=_study_file,
        help=f"the study file (YAML), or a shipped study: {', '.join(SHIPPED)}",
    )
    parser.add_argument(
        "--output",
        metavar="FOLDER",
        type=Path,
        required=True,
        help="the study's folder: its Parquet partitions and manifest; a rerun resumes it",
    )
    runner_arguments(parser)
    parser.add_argument(
        "--best",
        metavar="X,Y",
        type=_objectives,
        help="list the non-dominated variants of two outputs (each minimised, or NAME:max)",
    )
    parser.add_argument(
        "--plot",
        metavar="X,Y",
        type=_objectives,
        help="draw two outputs of every variant, the non-dominated ones marked, to --figure",
    )
    parser.add_argument(
        "--figure",
        metavar="FILE",
        type=Path,
        help="the --plot's PNG (default: FOLDER/pareto.png)",
    )
    options.formats(parser, "table", "csv")


def sweep(args: argparse.Namespace, outputs: Outputs) -> Failures:
    need_extra("pyarrow", "scale", "excavator sweep")
    if args.plot is not None:
        need_extra("matplotlib", "plot", "excavator sweep --plot")
    from excavator.machine.catalogue import machine_file
    from excavator.studies.design import read_study
    from excavator.studies.outputs import OUTPUTS, output_columns

    study = read_study(args.study, machine_file, tuple(OUTPUTS))
    columns = output_columns(study.outputs)
    for chosen in (args.best, args.plot):
        for name in chosen or ():
            if name.split(":")[0] not in columns:
                raise ExcavatorError(
                    f"{name}: not an output of this study; it has {', '.join(columns)}"
                )
    folder = _run(study, args)
    if args.best is not None:
        outputs.open(None).write(_best_text(folder, args.best, args.format))
    if args.plot is not None:
        _plot(folder, args.plot, args.figure or args.output / "pareto.png", outputs)
    return []


def _run(study: Study, args: argparse.Namespace) -> Folder:
    """Estimate, open the folder, run what it lacks, and say what was done (stderr)."""
    from excavator.engine.library import COMPILED
    from excavator.studies.results import Folder
    from excavator.studies.sweep import batch_size, run_study

    before = len(COMPILED)
    runner = runner_of(args)
    variants = study.size()
    left = _left(args.output, study, variants)
    if left and args.scheduler is None:  # the estimate before a local cluster starts
        _check_cost(study, variants, left, runner.workers)
    if not left:
        return Folder.open(args.output, study, variants, 1)
    with runner:
        if args.scheduler is not None:  # how many workers the cluster has, then the estimate
            _check_cost(study, variants, left, runner.workers)
        folder = Folder.open(args.output, study, variants, batch_size(variants, runner.workers))
        with _Bar(args, folder.rows_left()) as bar:
            done = run_study(study, folder, runner, bar)
    cpu = done.cpu / max(done.computed, 1)
    where = "in this process" if args.serial else f"on {runner.workers} worker(s)"
    if not args.quiet:
        say(
            f"{done.computed} variants computed ({variants - done.computed} before), "
            f"{done.failed} with a reason, {where} in {done.wall:.1f} s: "
            f"{done.computed / max(done.wall, 1e-9):.2f} variants/s, {cpu:.3f} CPU-s each; "
            f"libraries compiled: {len(COMPILED) - before} here, {done.compiled} by the "
            f"workers; results in {args.output}"
        )
    return folder


def _left(path: Path, study: Study, variants: int) -> int:
    """Variants not yet in the folder ``path`` (all where it is no study's yet)."""
    from excavator.studies.results import MANIFEST, Folder

    if not (path / MANIFEST).is_file():
        return variants
    return Folder.open(path, study, variants, 1).rows_left()


def _check_cost(study: Study, variants: int, left: int, workers: int) -> None:
    """One line for a design too large or over the time budget, with its size and its time
    (a pilot variant's seconds x variants left / workers)."""
    from excavator.budget import time_budget
    from excavator.cli.costs import _ceiling, _duration
    from excavator.studies.design import MAX_VARIANTS
    from excavator.studies.sweep import pilot_seconds

    seconds = pilot_seconds(study)
    estimate = seconds * left / workers
    about = (
        f"{left:,} variants at {seconds:.2g} s each on {workers} worker(s) would take about "
        f"{_duration(estimate)}"
    )
    if variants > MAX_VARIANTS:
        raise ExcavatorError(
            f"{study.path}: the design has {variants:,} variants, over the {MAX_VARIANTS:,} a "
            f"study may have ({about})"
        )
    if estimate > time_budget():
        raise ExcavatorError(
            f"{study.path}: {about}; use fewer variants, or --time-budget {_ceiling(estimate)}"
        )


class _Bar:
    """The progress bar of the variants done and the time left, on a terminal's stderr."""

    def __init__(self, args: argparse.Namespace, total: int) -> None:
        self.shown = not args.quiet and sys.stderr.isatty()
        self.total, self.tqdm = total, None

    def __enter__(self) -> _Bar:
        if self.shown:
            from tqdm import tqdm

            self.tqdm = tqdm(
                total=self.total, unit="variant", desc="excavator sweep", file=sys.stderr
            )
        return self

    def __call__(self, count: int) -> None:
        if self.tqdm is not None:
            self.tqdm.update(count)

    def __exit__(self, *exc: Any) -> None:
        if self.tqdm is not None:
            self.tqdm.close()


def _front(folder: Folder, chosen: tuple[str, str]) -> tuple[dict[str, Any], Any]:
    """The rows' columns and the non-dominated rows' indices of the outputs ``chosen``."""
    import numpy as np

    from excavator.studies.results import non_dominated

    names = [c.split(":")[0] for c in chosen]
    data = folder.read(["variant", *folder.study.names, *dict.fromkeys(names)])
    signs = [-1.0 if c.endswith(":max") else 1.0 for c in chosen]
    x, y = (s * np.asarray(data[n], float) for s, n in zip(signs, names, strict=True))
    return data, non_dominated(x, y)


def _best_text(folder: Folder, chosen: tuple[str, str], form: str) -> str:
    data, front = _front(folder, chosen)
    names = ["variant", *folder.study.names, *dict.fromkeys(c.split(":")[0] for c in chosen)]
    rows = [[f"{data[n][i]:.6g}" for n in names] for i in front]
    if form == "csv":
        return "\n".join([",".join(names), *(",".join(r) for r in rows)]) + "\n"
    widths = [
        max(len(n), *(len(r[k]) for r in rows)) if rows else len(n) for k, n in enumerate(names)
    ]
    lines = ["  ".join(n.rjust(w) for n, w in zip(names, widths, strict=True))]
    lines += ["  ".join(v.rjust(w) for v, w in zip(r, widths, strict=True)) for r in rows]
    title = f"{len(rows)} non-dominated of {folder.variants} variants ({', '.join(chosen)})"
    return "\n".join([title, *lines]) + "\n"


def _plot(folder: Folder, chosen: tuple[str, str], figure: Path, outputs: Outputs) -> None:
    import numpy as np

    from excavator.io.plots import plot_study

    data, front = _front(folder, chosen)
    x, y = (np.asarray(data[c.split(":")[0]], float) for c in chosen)
    labels = (chosen[0].split(":")[0], chosen[1].split(":")[0])
    plot_study(x, y, front, labels, outputs.open_binary(figure))


SWEEP = Command(
    "sweep",
    "a design study: variants of a machine's parameters on Dask, to Parquet",
    _sweep_arguments,
    sweep,
    (
        "excavator sweep digging --output digging --workers 2 --best bucket_breakout_N:max,"
        "arm_tearout_N:max",
        "excavator sweep study.yaml --output study --best pump_shaft_J,bucket_breakout_N:max",
        "excavator sweep study.yaml --output study --scheduler tcp://10.0.0.5:8786",
    ),
)

COMMANDS = (SWEEP,)
