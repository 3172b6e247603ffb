"""The machine's logs: synthetic ones, an exciting trajectory, identification, weighing,
the tooth force and their Monte-Carlo evaluation."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from excavator.cli import options
from excavator.cli.common import joint_reference, need_engine, need_extra, say, write_text
from excavator.cli.registry import Command, Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from excavator.cli.registry import Size
    from excavator.io.output import Outputs


_fraction = options.number(lambda x: 0 <= x <= 0.1, "a fraction of full scale from 0 to 0.1")


def _masses(text: str) -> list[float]:
    parts = text.split(",")
    if not 1 <= len(parts) <= 1000:
        raise argparse.ArgumentTypeError(f"must be 1 to 1000 masses KG,KG,..., got {text[:40]!r}")
    return [options.mass(part) for part in parts]


def _synth_log_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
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
        type=options.whole(0, 2**32 - 1),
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
        type=options.numbers(3, options.force, "FX,FY,FZ"),
        help="a constant force on the teeth, N in frame I (default: none)",
    )
    parser.add_argument(
        "--trajectory",
        metavar="FILE",
        type=Path,
        help="each cycle tracks this joint-form trajectory file, sampled every 1 ms (such as "
        "excavator excite writes), instead of the move",
    )
    options.output(parser)


def _synth_log_size(args: argparse.Namespace) -> Size:
    """--payloads: one hydraulic cycle each."""
    from excavator.cli.registry import Size

    payloads = args.payloads
    return Size(
        "--payloads",
        "payloads",
        len(payloads),
        "cycles",
        float,
        (1, 2),
        10,
        setting=lambda n: payloads[: int(n)],
        advice="use fewer --payloads",
    )


def synth_log(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    need_engine("synth-log (the hydraulic simulation)")
    from excavator.dynamics.model import load_model
    from excavator.identification.logs import log_text
    from excavator.identification.synthetic import synthetic_log

    model = load_model(args.params, "none")
    tip = None if args.tip_force is None else np.array(args.tip_force)
    reference, duration = None, 3.0
    if args.trajectory is not None:
        if args.fill_dump:
            raise ExcavatorError("--fill-dump cycles are the move's: not with --trajectory")
        reference = joint_reference(model, args.trajectory)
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
    return write_text(outputs, args, log_text(t, columns))


def _excite_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    parser.add_argument(
        "--seed",
        metavar="S",
        type=options.whole(0, 2**32 - 1),
        default=0,
        help="seed of the design's random start (default: 0)",
    )
    parser.add_argument(
        "--iterations",
        metavar="N",
        type=options.whole(1, 10_000),
        default=60,
        help="SLSQP iterations of the design: fewer is faster and less exciting (default: 60)",
    )
    options.output(parser)


def excite(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    from excavator.dynamics.model import load_model
    from excavator.identification.excitation import PERIOD, design_excitation, fourier
    from excavator.io.reports import trajectory_csv

    design = design_excitation(load_model(args.params, "none"), args.seed, args.iterations)
    t = np.arange(round(PERIOD / 1e-3) + 1) * 1e-3
    q, _, _ = fourier(design.coefficients, t)
    if not args.quiet:
        say(
            f"excavator excite: regressor condition {design.condition:.3g} "
            f"(from {design.start:.3g} at the start)"
        )
    return write_text(outputs, args, trajectory_csv(t, q))


def _identify_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "logs",
        metavar="LOG",
        type=Path,
        nargs="+",
        help="logs with a payload column (calibration) or taken as empty",
    )
    options.params(parser)
    parser.add_argument(
        "--consistent",
        action="store_true",
        help="keep every link physical (pseudo-inertia positive semidefinite) and the friction "
        "non-negative: a semidefinite program (the [identify] extra: cvxpy, Clarabel)",
    )
    parser.add_argument(
        "--write-params",
        metavar="FILE",
        type=Path,
        help="with --consistent: also write a parameter file like --params, its links "
        "replaced by the fitted ones",
    )
    parser.add_argument(
        "--slow-rod",
        metavar="M/S",
        type=options.number(lambda x: 0 <= x <= 1, "a rod speed in m/s from 0 to 1"),
        help="leave out the rows where a rod is slower (default: 0.01, where the seals' "
        "friction is least like the fit's; 0 to calibrate a weigher on its own cycles)",
    )
    parser.add_argument(
        "--output",
        metavar="FIT",
        type=Path,
        help="write the fit (JSON, for weigh and tip-force) to FIT atomically",
    )


def identify(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import time

    from excavator.budget import require
    from excavator.dynamics.model import load_model
    from excavator.identification.filtering import SLOW_ROD
    from excavator.identification.fit import Identifier
    from excavator.identification.logs import BYTES_PER_ROW, load_log
    from excavator.io.fits import fit_text, fitted_parameter_file

    if args.write_params is not None and not args.consistent:
        raise ExcavatorError("--write-params needs --consistent: only a physical fit makes links")
    if args.consistent:
        need_extra("cvxpy", "identify", "--consistent")
    model = load_model(args.params, "none")
    logs: list[Any] = []
    for path in args.logs:  # all of them are fitted together: their rows count together
        logs.append(load_log(path, model.params))
        rows = sum(len(log.t) for log in logs)
        require(rows * BYTES_PER_ROW, f"logs of {rows:,} rows in all")
    start = time.perf_counter()
    slow_rod = SLOW_ROD if args.slow_rod is None else args.slow_rod
    fit = Identifier(model, slow_rod=slow_rod, consistent=args.consistent).fit(logs)
    seconds = time.perf_counter() - start
    if args.write_params is not None:
        names = [path.name for path in args.logs]
        outputs.open(args.write_params).write(fitted_parameter_file(model, fit, names))
    return write_text(outputs, args, fit_text(fit, seconds))


def _fleet_arguments(parser: argparse.ArgumentParser) -> None:
    """The logs (files, folders or glob patterns), ``--map`` and where a fleet runs."""
    from excavator.cli.studies import runner_arguments

    parser.add_argument(
        "log",
        metavar="LOG",
        type=Path,
        nargs="+",
        help="logs: CSV, Parquet or ROS 2 MCAP files, folders of them or glob patterns "
        "(quoted); more than one file is a fleet, written to --output FILE.parquet",
    )
    options.params(parser)
    parser.add_argument(
        "--map",
        metavar="FILE",
        type=Path,
        help="for MCAP logs: the mapping file of their topics, joints and fields (YAML)",
    )
    runner_arguments(parser)


def _weigh_arguments(parser: argparse.ArgumentParser) -> None:
    _fleet_arguments(parser)
    parser.add_argument(
        "--fit",
        metavar="FIT",
        type=Path,
        required=True,
        help="the fit that excavator identify wrote",
    )
    options.formats(parser, "table", "json")
    options.output(parser)


def _fleet_logs(args: argparse.Namespace) -> list[Path] | None:
    """The logs of a fleet (module docstring of studies.fleet), or None for one log file;
    one line where a Parquet or MCAP log's extra is missing."""
    from excavator.io.log_files import expand_logs

    logs = expand_logs(args.log)
    for suffix, module, what in (
        (".parquet", "pyarrow", "a Parquet"),
        (".mcap", "mcap_ros2", "an MCAP"),
    ):
        if any(log.suffix == suffix for log in logs):
            need_extra(module, "scale", f"{what} log")
    if logs == args.log and len(logs) == 1:
        return None
    if args.output is None or args.output.suffix != ".parquet":
        raise ExcavatorError(f"{len(logs)} logs are a fleet: its rows go to --output FILE.parquet")
    return logs


def _fleet(args: argparse.Namespace, outputs: Outputs, command: str, logs: list[Path]) -> Failures:
    """Every log of a fleet as a task on the runner, its rows to one Parquet file."""
    from excavator.cli.studies import runner_of

    need_extra("pyarrow", "scale", f"excavator {command} over a fleet")
    import pyarrow.parquet as pq

    from excavator.studies.fleet import Fleet, fleet_table, tip_force_log, weigh_log

    fleet = Fleet(args.params, args.fit, args.map, getattr(args, "payload_mass", 0.0))
    task = weigh_log if command == "weigh" else tip_force_log
    per_log: dict[Path, list[dict[str, Any]]] = {}
    with runner_of(args) as runner:
        for rows in runner.run(task, fleet, logs):
            per_log[Path(rows[0]["log"])] = rows
    rows = [row for log in logs for row in per_log[log]]
    pq.write_table(fleet_table(command, rows), outputs.open_binary(args.output))
    failed = sum(1 for row in rows if row["reason"])
    say(f"{len(logs)} logs, {len(rows) - failed} cycles, {failed} logs with a reason")
    return []


def weigh(args: argparse.Namespace, outputs: Outputs) -> Failures:
    logs = _fleet_logs(args)
    if logs is not None:
        return _fleet(args, outputs, "weigh", logs)
    from excavator.io.reports import weighing_report
    from excavator.studies.fleet import Fleet, weigh_log

    log_path = args.log[0]
    rows = weigh_log(Fleet(args.params, args.fit, args.map), log_path)
    if rows[0]["reason"]:
        raise ExcavatorError(rows[0]["reason"])
    cycles = [{k: v for k, v in row.items() if k not in ("log", "reason")} for row in rows]
    return write_text(outputs, args, weighing_report(log_path.name, cycles, args.format))


def _tip_force_arguments(parser: argparse.ArgumentParser) -> None:
    _fleet_arguments(parser)
    parser.add_argument(
        "--payload-mass",
        metavar="KG",
        type=options.mass,
        default=0.0,
        help="the payload, kg: known, or as excavator weigh estimated it (default: 0)",
    )
    parser.add_argument(
        "--fit",
        metavar="FIT",
        type=Path,
        help="the fit of excavator identify (default: the parameter file's model)",
    )
    options.formats(parser, "csv", "json")
    options.output(parser)


def tip_force(args: argparse.Namespace, outputs: Outputs) -> Failures:
    logs = _fleet_logs(args)
    if logs is not None:
        return _fleet(args, outputs, "tip-force", logs)
    import numpy as np

    from excavator.dynamics.model import load_model
    from excavator.identification.tooth_force import tip_forces
    from excavator.io.fits import read_fit
    from excavator.io.log_files import read_log
    from excavator.io.reports import tip_force_report

    model = load_model(args.params, "none")
    fit = None if args.fit is None else read_fit(args.fit, model)
    log = read_log(args.log[0], model.params, args.map)
    force = tip_forces(model, log, args.payload_mass, fit)
    table = np.column_stack([log.t, force, log.trusted.astype(float)])
    return write_text(outputs, args, tip_force_report(table, args.format))


def _evaluate_arguments(parser: argparse.ArgumentParser) -> None:
    options.params(parser)
    parser.add_argument(
        "--spread",
        metavar="F",
        type=options.number(lambda x: 0 <= x <= 0.5, "a fraction from 0 to 0.5"),
        default=0.3,
        help="the logs' machine has its links' masses and inertias up to this fraction off the "
        "parameter file's, which is all the estimators know (default: 0.3)",
    )
    parser.add_argument(
        "--cycles",
        metavar="N",
        type=options.whole(1, 10_000),
        default=50,
        help="test cycles, payloads from empty to 120 %% of rated (default: 50)",
    )
    parser.add_argument(
        "--seed",
        metavar="S",
        type=options.whole(0, 2**32 - 1),
        default=0,
        help="seed of payloads and noise (default: 0)",
    )
    parser.add_argument(
        "--plot",
        metavar="FILE",
        type=Path,
        help="also draw estimated against true payload, a PNG (the [plot] extra)",
    )
    parser.add_argument(
        "--only",
        choices=("weighing", "tip-force", "identification"),
        help="run this evaluation alone (default: all three; identification takes most time)",
    )
    options.formats(parser, "table", "json")
    options.output(parser)


EVALUATION_RATE = (45.0, 0.1)
"""s, s per cycle: ``evaluate``'s fixed cost (the identification and tooth-force stages,
compiling included) and its weighing's per test cycle, measured on the 2-core machine of
docs/reference/performance.md on 2026-12-21."""


def _evaluate_size(args: argparse.Namespace) -> Size:
    from excavator.cli.registry import Size

    return Size(
        "--cycles", "cycles", args.cycles, "test cycles", float, (1, 2), 0, rate=EVALUATION_RATE
    )


def evaluate(args: argparse.Namespace, outputs: Outputs) -> Failures:
    need_engine("evaluate (synthetic logs from the hydraulic simulation)")
    from excavator.cli.progress import progress
    from excavator.dynamics.model import load_model
    from excavator.identification.evaluation import (
        evaluate_identification,
        evaluate_tip_force,
        evaluate_weighing,
        perturbed,
    )
    from excavator.io.reports import evaluation_report

    model = load_model(args.params, "none")
    truth = load_model(perturbed(model.params, args.seed, args.spread), "none")
    stages = {
        "weighing": lambda: evaluate_weighing(model, args.cycles, args.seed, truth=truth),
        "tip-force": lambda: evaluate_tip_force(
            model, min(args.cycles, 10), args.seed, truth=truth
        ),
        "identification": lambda: evaluate_identification(model, args.seed, truth=truth),
    }
    chosen = [name for name in stages if args.only in (None, name)]
    if args.plot is not None and "weighing" not in chosen:
        raise ExcavatorError(f"--plot draws the weighing: not with --only {args.only}")
    shown = progress(args, "evaluations")(chosen, len(chosen))
    done = {name: stages[name]() for name in shown}
    weighing, tip, fitting = (done.get(name) for name in stages)
    if args.plot is not None:
        assert weighing is not None
        from excavator.io.plots import plot_weighing

        plot_weighing(weighing, outputs.open_binary(args.plot))
    report = evaluation_report(
        weighing, tip, fitting, args.cycles, args.seed, args.spread, args.format
    )
    return write_text(outputs, args, report)


SYNTH_LOG = Command(
    "synth-log",
    "a synthetic machine log from the hydraulic simulation",
    _synth_log_arguments,
    synth_log,
    (
        "excavator synth-log --output log.csv",
        "excavator synth-log --payloads 0,86.78 --noise 0.005 --output log.csv",
    ),
    machine=False,
    size=_synth_log_size,
)

EXCITE = Command(
    "excite",
    "an exciting trajectory for identification (Fourier series)",
    _excite_arguments,
    excite,
    (
        "excavator excite --iterations 3 --output excitation.csv",
        "excavator excite --output excitation.csv",
    ),
    machine=False,
)

IDENTIFY = Command(
    "identify",
    "inertial and friction parameters from logs (base parameters)",
    _identify_arguments,
    identify,
    (
        "excavator synth-log --output log.csv && excavator identify log.csv --output fit.json",
        "excavator identify log.csv --consistent --write-params fitted.yaml",
    ),
    machine=False,
)

WEIGH = Command(
    "weigh",
    "the payload of each bucket cycle of a log",
    _weigh_arguments,
    weigh,
    (
        "excavator synth-log --output log.csv && excavator identify log.csv --output fit.json"
        " && excavator weigh log.csv --fit fit.json",
    ),
    machine=False,
)

TIP_FORCE = Command(
    "tip-force",
    "the force of the soil on the teeth along a log",
    _tip_force_arguments,
    tip_force,
    (
        "excavator synth-log --tip-force 2000,0,0 --output log.csv"
        " && excavator tip-force log.csv --payload-mass 86.78 | head -3",
    ),
    machine=False,
)

EVALUATE = Command(
    "evaluate",
    "Monte-Carlo of onboard weighing on synthetic cycles",
    _evaluate_arguments,
    evaluate,
    (
        "excavator evaluate --only tip-force --cycles 2",
        "excavator evaluate --cycles 50 --plot weighing.png",
    ),
    machine=False,
    size=_evaluate_size,
)

COMMANDS = (
    SYNTH_LOG,
    EXCITE,
    IDENTIFY,
    WEIGH,
    TIP_FORCE,
    EVALUATE,
)
