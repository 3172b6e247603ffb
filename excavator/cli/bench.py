"""Benchmark: the cost of each formulation, of the whole pipeline and of start-up.

Every figure is the median of repeats, and is set against a baseline timed in turn with it
in the same run, since the machine may be shared and noisy: a plain Python loop of
``pin.rnea`` over the same states, or ``python -c "import pinocchio"`` for start-up. This is
a benchmark, not a test: it asserts nothing.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from excavator.analysis.operation import Operation, move_operation
from excavator.analysis.simulation import Reference, move_reference
from excavator.dynamics.algorithms import formulation_chain, inverse_dynamics
from excavator.dynamics.formulations import FORMULATIONS, Chain, PointMass
from excavator.dynamics.model import ExcavatorModel

__all__ = ["Row", "baselines_note", "benchmark", "format_rows"]

LOOP_SAMPLES = 200
"""States for the per-sample loops of the formulations (they are slow in Python)."""


@dataclass(frozen=True)
class Row:
    """One measurement of ``count`` items: the medians of ``seconds`` and of the same run's
    ``baseline`` seconds, and ``ratio``, the median of the paired ratios: candidate and
    baseline are timed in turn, so that a noisy spell slows both of a pair."""

    section: str
    name: str
    count: int
    seconds: float
    baseline: float
    ratio: float

    @property
    def per_item_us(self) -> float:
        return 1e6 * self.seconds / self.count


def _seconds(run: Callable[[], object]) -> float:
    start = time.perf_counter()
    run()
    return time.perf_counter() - start


def _paired(
    section: str,
    name: str,
    count: int,
    run: Callable[[], object],
    baseline: Callable[[], object],
    repeats: int,
    scale: float = 1.0,
) -> Row:
    """Time ``run`` and ``baseline`` in turn, ``repeats`` times; ``scale`` converts the
    baseline's time to ``count`` items when it runs over another number."""
    pairs = [(_seconds(run), scale * _seconds(baseline)) for _ in range(repeats)]
    ours, theirs = zip(*pairs, strict=True)
    return Row(
        section,
        name,
        count,
        statistics.median(ours),
        statistics.median(theirs),
        statistics.median(a / b for a, b in pairs),
    )


def _rnea_loop(model: ExcavatorModel, op: Operation, count: int) -> Callable[[], None]:
    """The baseline: ``pin.rnea`` state by state, on C-ordered copies (its best layout)."""
    m, d = model.model, model.data
    q, qd, qdd = (np.ascontiguousarray(x[:count]) for x in (op.q, op.qd, op.qdd))

    def run() -> None:
        for i in range(count):
            pin.rnea(m, d, q[i], qd[i], qdd[i])

    return run


def _formulation_rows(model: ExcavatorModel, op: Operation, repeats: int) -> list[Row]:
    n, section = len(op.t), "per sample"
    loop = _rnea_loop(model, op, n)
    rows = [
        _paired(section, "pin.rnea, plain Python loop (baseline)", n, loop, loop, repeats),
        _paired(
            section,
            "pin.rneaInParallel, whole batch",
            n,
            lambda: inverse_dynamics(model, op.q, op.qd, op.qdd),
            loop,
            repeats,
        ),
    ]
    chain, points = formulation_chain(model)
    m = min(n, LOOP_SAMPLES)
    one_by_one = [(op.q[i : i + 1], op.qd[i : i + 1], op.qdd[i : i + 1]) for i in range(m)]
    for name, f in FORMULATIONS.items():
        rows.append(
            _paired(
                section,
                f"{name}, vectorised over the batch",
                n,
                partial(f, chain, op.q, op.qd, op.qdd, points),
                loop,
                repeats,
            )
        )
        rows.append(
            _paired(
                section,
                f"{name}, one sample per call",
                m,
                partial(_each, f, chain, one_by_one, points),
                loop,
                repeats,
                scale=m / n,
            )
        )
    return rows


def _each(
    f: Callable[..., object],
    chain: Chain,
    states: Sequence[tuple[np.ndarray, ...]],
    points: list[PointMass],
) -> None:
    """``f`` on one state per call: the cost of a formulation from a Python loop."""
    for state in states:
        f(chain, *state, points)


def _pipeline_row(model: ExcavatorModel, samples: int, repeats: int) -> Row:
    op = move_operation(model, samples)
    return _paired(
        "pipeline",
        "move_operation: path, IK, rates, RNEA, hydraulics",
        samples,
        lambda: move_operation(model, samples),
        _rnea_loop(model, op, samples),
        repeats,
    )


def _startup_row(repeats: int) -> Row:
    """Both processes with their bytecode cached (in a private PYTHONPYCACHEPREFIX, filled by
    a first run), as an installed package has it, even where PYTHONDONTWRITEBYTECODE is set."""
    with tempfile.TemporaryDirectory() as prefix:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env["PYTHONPYCACHEPREFIX"] = prefix

        def process(*args: str) -> Callable[[], object]:
            command = [sys.executable, *args]
            return partial(subprocess.run, command, stdout=subprocess.DEVNULL, check=True, env=env)

        ours, theirs = process("-m", "excavator", "forces"), process("-c", "import pinocchio")
        ours(), theirs()  # the bytecode written
        return _paired("start-up", "excavator forces, whole process", 1, ours, theirs, repeats)


ENGINE_STEPS = 1000
"""Steps of the move operation (dt = 1 ms, RK4) per engine measurement."""
COMMAND_SECONDS = (3.0, 33.0)
"""The simulated durations of the two whole ``excavator simulate`` commands whose difference
is the cost of the 30 000 steps between them: enough steps that the difference stands well
above the noise of two processes' start-up (9000 steps, 12 s less 3 s, did not always)."""


def _bare_steps(model: ExcavatorModel, reference: Reference) -> Callable[[], None]:
    """The baseline of the engine rows: the bare Pinocchio calls one step of the package's
    own simulation makes (4 ``pin.aba`` + 1 ``pin.rnea`` from Python), on the same states."""
    q_ref, qd_ref = reference.q[:-1], reference.qd[:-1]
    tau = np.zeros(4)

    def bare() -> None:
        for q, qd in zip(q_ref, qd_ref, strict=True):
            for _ in range(4):
                pin.aba(model.model, model.data, q, qd, tau)
            pin.rnea(model.model, model.data, q, qd, tau)

    return bare


def _simulate_command_row(model: ExcavatorModel, repeats: int) -> Row:
    """Whole ``excavator simulate --format csv --output FILE`` commands, the longer's time less
    the shorter's (COMMAND_SECONDS): what each step between them costs, from start-up to CSV,
    against the bare Pinocchio calls of as many steps (``_bare_steps``)."""
    short, long = COMMAND_SECONDS
    steps = round((long - short) / 1e-3)
    bare = _bare_steps(model, move_reference(model.params, 1e-3, steps))
    with tempfile.TemporaryDirectory() as folder:

        def command(duration: float) -> Callable[[], object]:
            args = ["simulate", "--duration", f"{duration:g}", "--format", "csv", "--quiet"]
            output = ["--output", str(Path(folder) / "simulation.csv")]
            line = [sys.executable, "-m", "excavator", *args, *output]
            return partial(subprocess.run, line, stdout=subprocess.DEVNULL, check=True)

        shorter, longer = command(short), command(long)
        shorter()  # bytecode and the engine's library in the caches
        pairs = [(_seconds(longer) - _seconds(shorter), _seconds(bare)) for _ in range(repeats)]
    ours, theirs = zip(*pairs, strict=True)
    return Row(
        "simulate command",
        f"excavator simulate, {long:g} s less {short:g} s, whole commands to CSV, per step",
        steps,
        statistics.median(ours),
        statistics.median(theirs),
        statistics.median(a / b for a, b in pairs),
    )


def _engine_rows(model: ExcavatorModel, repeats: int, envs: int) -> list[Row]:
    """The step engine, single and batched, against ``_bare_steps``; and its compile times."""
    try:
        from excavator.engine import CHUNK, build_engine, rollout, simulate_batch
    except ImportError:  # the [engine] extra is not installed
        return []
    reference = move_reference(model.params, 1e-3, ENGINE_STEPS)
    x0 = np.concatenate([reference.q[0], reference.qd[0]])
    bare = _bare_steps(model, reference)
    engine, plain = build_engine(model), build_engine(model, compiled=False)
    m = model.payload_mass
    single = partial(rollout, engine, reference, x0, ENGINE_STEPS, m, m, 400.0, 40.0)
    slow = partial(rollout, plain, reference, x0, CHUNK, m, m, 400.0, 40.0)
    batch = partial(
        simulate_batch,
        engine,
        reference,
        np.tile(x0, (envs, 1)),
        CHUNK,
        np.full(envs, m),
        np.full(envs, m),
        400.0,
        40.0,
    )
    steps = envs * CHUNK
    return [
        _paired(
            "engine",
            "compiled step (RK4, controller), dt 1 ms",
            ENGINE_STEPS,
            single,
            bare,
            repeats,
        ),
        _paired(
            "engine", "uncompiled step", CHUNK, slow, bare, repeats, scale=CHUNK / ENGINE_STEPS
        ),
        _paired(
            "engine",
            f"batch of {envs}, per environment-step",
            steps,
            batch,
            bare,
            repeats,
            scale=steps / ENGINE_STEPS,
        ),
        *_compile_rows(model),
    ]


def _compile_rows(model: ExcavatorModel) -> list[Row]:
    """First-call code generation and compilation of each library, in an empty cache, set
    against loading it from the cache afterwards."""
    from excavator.engine import derivatives
    from excavator.engine.engine import GROUPS, compiled_group, structure_key
    from excavator.engine.library import find_compiler

    compiler = find_compiler()
    if compiler is None:
        return []
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        cache, key = Path(folder), structure_key(model)
        for name in GROUPS:
            build = partial(compiled_group, model, name, key, compiler, cache)
            first, again = _seconds(build), _seconds(build)
            what = f"engine {name}: generate C and compile (baseline: load the cache)"
            rows.append(Row("compile", what, 1, first, again, first / again))
        lazy = partial(derivatives, model, cache=cache)
        first, again = _seconds(lazy), _seconds(lazy)
        rows.append(
            Row(
                "compile",
                "derivatives, on first use (baseline: load the cache)",
                1,
                first,
                again,
                first / again,
            )
        )
    return rows


def _envelope_row(model: ExcavatorModel, grid: int, repeats: int) -> Row:
    """``envelope_extremes`` end to end over grid^3 poses, against ``pin.rneaInParallel``
    alone on the same static states, on all of the model's threads."""
    from excavator.analysis.envelope import envelope_extremes, envelope_poses

    q = np.asfortranarray(envelope_poses(model, grid).T)
    zero = np.zeros_like(q)

    def rnea() -> None:
        pin.rneaInParallel(model.threads, model.pool, q, zero, zero)

    return _paired(
        "pipeline",
        f"envelope, {grid}^3 poses: grid, RNEA, hydraulics (baseline: rneaInParallel alone)",
        grid**3,
        partial(envelope_extremes, model, grid),
        rnea,
        repeats,
    )


HYDRAULIC_SECONDS = 3.0
"""Simulated seconds of the hydraulic move per measurement."""


def _hydraulic_rows(model: ExcavatorModel, repeats: int) -> list[Row]:
    """The hydraulic move (dt 1 ms, compiled and uncompiled, the building of the uncompiled
    functions included), against the force-driven simulation of the same move on the compiled
    step engine, in the same run."""
    try:
        from excavator.analysis.actuation import hydraulic_simulation
        from excavator.engine import build_engine, rollout
        from excavator.engine.actuation import build_hydraulic_engine, run_hydraulic
    except ImportError:
        return []
    if model.params.hydraulics is None:
        return []
    build_hydraulic_engine(model)  # compiled before the clock starts
    steps = round(HYDRAULIC_SECONDS / 1e-3)
    reference = move_reference(model.params, 1e-3, steps)
    engine, m = build_engine(model), model.payload_mass
    x0 = np.concatenate([reference.q[0], np.zeros(4)])
    forced = partial(rollout, engine, reference, x0, steps, m, m, 400.0, 40.0)
    hydraulic = build_hydraulic_engine(model)
    rest = hydraulic_simulation(model, 1e-3, 1e-3).run.states[0]
    stepped = partial(run_hydraulic, hydraulic, reference, rest, steps, m)
    return [
        _paired(
            "hydraulic",
            "the hydraulic step alone, compiled (baseline: the force-driven compiled step)",
            steps,
            stepped,
            forced,
            repeats,
        ),
        _paired(
            "hydraulic",
            f"move under hydraulic actuation, {HYDRAULIC_SECONDS:g} s, compiled "
            "(baseline: force-driven, compiled)",
            steps,
            partial(hydraulic_simulation, model, 1e-3, HYDRAULIC_SECONDS),
            forced,
            repeats,
        ),
        _paired(
            "hydraulic",
            "the same, uncompiled (baseline: force-driven, compiled)",
            steps,
            partial(hydraulic_simulation, model, 1e-3, HYDRAULIC_SECONDS, compiled=False),
            forced,
            max(1, repeats // 3),
        ),
    ]


ELECTRIC_STEPS = 300
"""Steps of the electric simulation timed (NumPy path: about 1 ms each)."""


def _electric_rows(model: ExcavatorModel, repeats: int) -> list[Row]:
    """The electric step (the paper's machine on eXact's motors, ``excavator compare``'s
    sizing) against the force-driven compiled step of the same run."""
    try:
        from excavator.engine import CHUNK, build_engine, rollout
        from excavator.engine.electric import build_electric_engine, electric_numbers, step_chunk
    except ImportError:  # the [engine] extra is not installed
        return []
    from excavator.analysis.comparison import electric_variant
    from excavator.analysis.electric import (
        ElectricController,
        electric_pieces,
        engine_electric_pieces,
    )
    from excavator.dynamics.model import load_model
    from excavator.electric.drive import drive_of
    from excavator.electric.power import battery_of
    from excavator.machine.catalogue import machine_file
    from excavator.machine.parameters import load_parameters

    variant = electric_variant(model.params, load_parameters(machine_file("exact")))
    plant = load_model(variant, model.payload_mass)
    drive, battery = drive_of(variant), battery_of(variant)
    reference = move_reference(model.params, 1e-3, ENGINE_STEPS, 0, 9.0)
    x0 = np.concatenate([reference.q[0], reference.qd[0]])
    controller = ElectricController(plant, drive)

    def numpy_path() -> None:
        list(electric_pieces(plant, controller, battery, reference.piece, x0, ELECTRIC_STEPS))

    electric = build_electric_engine(plant)  # compiled (once per structure) before the clock
    numbers, gains = electric_numbers(drive), (controller.kp, controller.kd)
    samples = len(reference.q)
    loads = (np.zeros((samples, 3)), np.zeros(samples), np.zeros(samples))

    def compiled() -> None:
        x = x0
        for first in range(0, ENGINE_STEPS, CHUNK):
            after, *_ = step_chunk(electric, reference, first, x, loads, gains, numbers)
            x = after[-1]

    def simulation() -> None:
        list(engine_electric_pieces(plant, controller, battery, reference.piece, x0, ENGINE_STEPS))

    engine, m = build_engine(model), model.payload_mass
    forced = partial(rollout, engine, reference, x0, ENGINE_STEPS, m, m, 400.0, 40.0)
    short = partial(rollout, engine, reference, x0, ELECTRIC_STEPS, m, m, 400.0, 40.0)
    return [
        _paired(
            "electric",
            "compiled electric step (RK4, motors, screws, rotors), dt 1 ms",
            ENGINE_STEPS,
            compiled,
            forced,
            repeats,
        ),
        _paired(
            "electric",
            "the same with its flows, state of charge and error, per step",
            ENGINE_STEPS,
            simulation,
            forced,
            repeats,
        ),
        _paired("electric", "the same, NumPy path", ELECTRIC_STEPS, numpy_path, short, repeats),
    ]


def benchmark(
    model: ExcavatorModel,
    samples: int = 2000,
    pipeline_samples: int = 200_000,
    repeats: int = 7,
    envs: int = 1000,
    grid: int = 100,
    progress: Callable[[Iterable[Any], int], Iterable[Any]] | None = None,
    only: str | None = None,
) -> list[Row]:
    """Measure the formulations over ``samples`` states of the move operation, the pipeline
    over ``pipeline_samples``, the envelope over ``grid``^3 poses, the start-up of
    ``excavator forces``, the engine (one run, a batch of ``envs`` and its compilation), the
    hydraulic move, the electric step, and the estimates of runs before they start; ``only``
    one of SECTIONS.
    ``progress`` wraps the stages (and their count) for a progress bar."""
    stages: dict[str, Callable[[], list[Row]]] = {
        "formulations": lambda: _formulation_rows(model, move_operation(model, samples), repeats),
        "pipeline": lambda: [
            _pipeline_row(model, pipeline_samples, repeats),
            _envelope_row(model, grid, repeats),
        ],
        "start-up": lambda: [_startup_row(repeats), _simulate_command_row(model, repeats)],
        "engine": lambda: _engine_rows(model, repeats, envs),
        "hydraulic": lambda: _hydraulic_rows(model, repeats),
        "electric": lambda: _electric_rows(model, repeats),
        "plan": lambda: _plan_rows(model, repeats),
        "sweep": lambda: _sweep_rows(max(1, repeats // 3)),
        "estimate": lambda: _estimate_rows(pipeline_samples, grid),
    }
    chosen = [stage for name, stage in stages.items() if only in (None, name)]
    shown: Iterable[Callable[[], list[Row]]] = chosen
    if progress is not None:
        shown = progress(chosen, len(chosen))
    return [row for stage in shown for row in stage()]


SECTIONS = (
    "formulations",
    "pipeline",
    "start-up",
    "engine",
    "hydraulic",
    "electric",
    "plan",
    "sweep",
    "estimate",
)
"""What ``excavator bench --only`` can measure alone."""


def _plan_rows(model: ExcavatorModel, repeats: int) -> list[Row]:
    """Retiming the 3001-point move and a 100-interval dig-to-dump solve from its warm
    start, in this process, against a whole ``excavator simulate --duration 3`` command."""
    try:
        import toppra  # noqa: F401

        from excavator.analysis import optimal, retiming
    except ImportError:  # the [plan] extra is not installed
        return []
    import math

    command = [sys.executable, "-m", "excavator", "simulate", "--duration", "3"]
    whole = partial(subprocess.run, command, stdout=subprocess.DEVNULL, check=True)
    path = retiming.move_joint_path(model)
    truck = optimal.Truck(2.2, 1.0, math.radians(45))
    problem = optimal.dig_to_dump(model, truck, intervals=100)
    return [
        _paired(
            "plan",
            "retime the 3001-point move (TOPP-RA) / one simulate --duration 3 command",
            1,
            partial(retiming.retime, model, path, retiming.Limits(), 3001),
            whole,
            repeats,
        ),
        _paired(
            "plan",
            "least-time dig to dump, 100 intervals (IPOPT) / the same command",
            1,
            partial(optimal.solve, model, problem),
            whole,
            max(1, repeats // 3),
        ),
    ]


SWEEP_STUDY = """schema: excavator-study/1
machine: paper
parameters:
  cylinders.boom.bore: {range: [60, 80]}
  hydraulics.pump.displacement: {range: [14, 22]}
  links.boom.mass: {range: [150, 200]}
design: {kind: lhs, samples: 100, seed: 1}
outputs: [hydraulic_move]
"""
"""100 hydraulic moves that differ only in a bore, the pump and a mass: one structure."""


def _sweep_rows(repeats: int) -> list[Row]:
    """A study of 100 hydraulic moves (SWEEP_STUDY) on a local cluster of one worker against
    the same variants in a loop in this process (the runner's overhead), and on two workers
    against one (the speed-up); each cluster started, and its workers warmed by one variant,
    before the clock starts (a cluster's start is a fixed cost of about 1.5 s here, and a
    worker's first variant imports Pinocchio and casadi)."""
    try:
        import distributed  # noqa: F401
        import pyarrow  # noqa: F401
    except ImportError:  # the [scale] extra is not installed
        return []
    from excavator.machine.catalogue import machine_file
    from excavator.studies.design import read_study
    from excavator.studies.outputs import OUTPUTS
    from excavator.studies.results import Folder
    from excavator.studies.runner import Runner
    from excavator.studies.sweep import batch_size, pilot_seconds, run_study

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "study.yaml"
        path.write_text(SWEEP_STUDY, encoding="utf-8")
        study = read_study(path, machine_file, tuple(OUTPUTS))
        pilot_seconds(study)  # compiled (or loaded) before the clock starts
        runs = iter(range(10**6))

        def on(runner: Runner) -> None:
            out = Path(folder) / f"run{next(runs)}"
            batch = batch_size(study.size(), runner.workers)
            run_study(study, Folder.open(out, study, study.size(), batch), runner, _ignore)

        def timed(workers: int) -> float:
            """The study's seconds in this process (0) or on a local cluster of
            ``workers``, started and each worker warmed by a pilot variant before the clock."""
            runner = Runner(serial=True) if workers == 0 else Runner(workers=workers)
            with runner:
                list(runner.run(pilot_seconds_of, study, range(workers)))
                return _seconds(partial(on, runner))

        times = [[timed(n) for n in (0, 1, 2)] for _ in range(repeats)]
    serial, one, two = zip(*times, strict=True)
    return [
        _row(
            "100 hydraulic moves on a local cluster of 1 worker (baseline: a loop in this process)",
            one,
            serial,
        ),
        _row("the same on 2 workers (baseline: 1 worker)", two, one),
    ]


def _ignore(count: int) -> None:
    """No progress bar in a benchmark."""


def _row(name: str, ours: tuple[float, ...], theirs: tuple[float, ...]) -> Row:
    """A sweep row of paired times, as ``_paired`` makes them."""
    ratio = statistics.median(a / b for a, b in zip(ours, theirs, strict=True))
    return Row("sweep", name, 100, statistics.median(ours), statistics.median(theirs), ratio)


def pilot_seconds_of(study: Any, _: int) -> float:
    """A worker's warm-up: one pilot variant (``pilot_seconds``)."""
    from excavator.studies.sweep import pilot_seconds

    return pilot_seconds(study)


def _estimate_rows(samples: int, grid: int) -> list[Row]:
    """What ``forces`` and ``envelope`` estimate before they run (``costs``), against their
    runs' measured time, outputs counted and not written: once each, as a user's run is."""
    from excavator.cli.costs import estimate, pilot
    from excavator.cli.main import parse

    rows = []
    for argv, count in (
        (["forces", "--samples", str(samples), "--format", "csv"], samples),
        (["envelope", "--grid", str(grid)], grid**3),
    ):
        command, args = parse(argv)
        found = estimate(command, args, always=True)
        assert found is not None
        measured, _ = pilot(command, args, found.size, found.size.value)
        rows.append(
            Row(
                "estimate",
                f"excavator {' '.join(argv)}: the estimate before it runs (baseline: the run)",
                count,
                found.time(),
                measured,
                found.time() / measured,
            )
        )
    return rows


def format_rows(rows: list[Row], markdown: bool = False, width: int = 100) -> str:
    """The measurements as a table: per-item cost and ratio to the same run's baseline; the
    ``what`` column wraps so that the table fits ``width`` characters."""
    header = ["section", "what", "items", "median [s]", "per item [us]", "x baseline"]
    body = [
        [
            r.section,
            r.name,
            str(r.count),
            f"{r.seconds:.4f}",
            f"{r.per_item_us:.2f}",
            f"{r.ratio:.2f}",
        ]
        for r in rows
    ]
    if markdown:
        lines = ["| " + " | ".join(header) + " |", "|---|---|---:|---:|---:|---:|"]
        return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in body]) + "\n"
    widths = [max(len(row[i]) for row in [header, *body]) for i in range(len(header))]
    widths[1] = max(20, min(widths[1], width - sum(widths) + widths[1] - 2 * (len(widths) - 1)))
    lines = []
    for row in [header, *body]:
        for k, part in enumerate(textwrap.wrap(row[1], widths[1]) or [""]):
            cells = [row[0], part, *row[2:]] if k == 0 else ["", part] + [""] * 4
            lines.append(
                "  ".join(
                    c.ljust(w) if i < 2 else c.rjust(w)
                    for i, (c, w) in enumerate(zip(cells, widths, strict=True))
                ).rstrip()
            )
    return "\n".join(lines) + "\n"


def baselines_note(rows: list[Row]) -> str:
    """What each section's baseline is."""
    return (
        "Baselines, timed in turn with each row: per sample and move_operation, a plain "
        "Python loop of pin.rnea over the same states; envelope, pin.rneaInParallel alone on "
        "its static states; start-up, python -c 'import pinocchio'; engine, 4 pin.aba + 1 "
        "pin.rnea per step from Python, on the same states; compile, loading the cached "
        "library; hydraulic and electric, the force-driven move on the compiled engine; "
        "sweep, the same study in a loop in this process, then on one worker; estimate, the "
        "run it estimates. A hydraulic row's simulated seconds per wall second are 1e-3 / (per "
        "item [s]).\n"
        "Medians of the repeats; x baseline is the median of the paired ratios. "
        f"numpy {np.__version__}, pinocchio {pin.__version__}.\n"
    )
