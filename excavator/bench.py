"""Benchmark: the cost of each formulation, of the whole pipeline and of start-up.

Every figure is the median of repeats, and is set against a baseline measured in the same
run, since the machine may be shared and noisy: a plain Python loop of ``pin.rnea`` over the
same states, or ``python -c "import pinocchio"`` for start-up. This is a benchmark, not a
test: it asserts nothing.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .dynamics import formulation_chain, inverse_dynamics
from .formulations import METHODS
from .model import ExcavatorModel
from .operation import Operation, move_operation

__all__ = ["Row", "baselines_note", "benchmark", "format_rows"]

LOOP_SAMPLES = 200
"""States for the per-sample loops of the formulations (they are slow in Python)."""


@dataclass(frozen=True)
class Row:
    """One measurement: ``seconds`` (median) for ``count`` items, and the same run's
    ``baseline`` seconds for the same count, so ``ratio`` = seconds / baseline."""

    section: str
    name: str
    count: int
    seconds: float
    baseline: float

    @property
    def ratio(self) -> float:
        return self.seconds / self.baseline

    @property
    def per_item_us(self) -> float:
        return 1e6 * self.seconds / self.count


def _median(run: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _rnea_loop(model: ExcavatorModel, op: Operation, count: int) -> Callable[[], None]:
    m, d = model.model, model.data
    states = list(zip(op.q[:count], op.qd[:count], op.qdd[:count], strict=True))

    def run() -> None:
        for q, qd, qdd in states:
            pin.rnea(m, d, q, qd, qdd)
    return run


def _formulation_rows(model: ExcavatorModel, op: Operation, repeats: int) -> list[Row]:
    n = len(op.t)
    loop = _median(_rnea_loop(model, op, n), repeats)
    rows = [Row("per sample", "pin.rnea, plain Python loop (baseline)", n, loop, loop),
            Row("per sample", "pin.rneaInParallel, whole batch", n,
                _median(lambda: inverse_dynamics(model, op.q, op.qd, op.qdd), repeats), loop)]
    chain, points = formulation_chain(model)
    m = min(n, LOOP_SAMPLES)
    one_by_one = [(op.q[i:i + 1], op.qd[i:i + 1], op.qdd[i:i + 1]) for i in range(m)]
    for name, formulation in METHODS.items():
        batch = _median(lambda f=formulation: f(chain, op.q, op.qd, op.qdd, points), repeats)
        single = _median(lambda f=formulation: [f(chain, *s, points) for s in one_by_one],
                         repeats)
        rows.append(Row("per sample", f"{name}, vectorised over the batch", n, batch, loop))
        rows.append(Row("per sample", f"{name}, one sample per call", m, single, loop * m / n))
    return rows


def _pipeline_row(model: ExcavatorModel, samples: int, repeats: int) -> Row:
    op = move_operation(model, samples)
    seconds = _median(lambda: move_operation(model, samples), repeats)
    loop = _median(_rnea_loop(model, op, samples), max(1, repeats // 2))
    return Row("pipeline", "move_operation: path, IK, rates, RNEA, hydraulics", samples,
               seconds, loop)


def _startup_row(repeats: int) -> Row:
    def process(*args: str) -> Callable[[], None]:
        return lambda: subprocess.run([sys.executable, *args], stdout=subprocess.DEVNULL,
                                      check=True)
    baseline = _median(process("-c", "import pinocchio"), repeats)
    seconds = _median(process("-m", "excavator", "forces"), repeats)
    return Row("start-up", "excavator forces, whole process", 1, seconds, baseline)


def benchmark(model: ExcavatorModel, samples: int = 2000, pipeline_samples: int = 200_000,
              repeats: int = 5) -> list[Row]:
    """Measure the formulations over ``samples`` states of the move operation, the pipeline
    over ``pipeline_samples``, and the start-up of ``excavator forces``."""
    op = move_operation(model, samples)
    return [*_formulation_rows(model, op, repeats), _pipeline_row(model, pipeline_samples,
                                                                  repeats),
            _startup_row(repeats)]


def format_rows(rows: list[Row], markdown: bool = False) -> str:
    """The measurements as a table: per-item cost and ratio to the same run's baseline."""
    header = ["section", "what", "items", "median [s]", "per item [us]", "x baseline"]
    body = [[r.section, r.name, str(r.count), f"{r.seconds:.4f}", f"{r.per_item_us:.2f}",
             f"{r.ratio:.2f}"] for r in rows]
    if markdown:
        lines = ["| " + " | ".join(header) + " |", "|---|---|---:|---:|---:|---:|"]
        return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in body]) + "\n"
    widths = [max(len(row[i]) for row in [header, *body]) for i in range(len(header))]
    return "\n".join("  ".join(c.ljust(w) if i < 2 else c.rjust(w)
                               for i, (c, w) in enumerate(zip(row, widths, strict=True)))
                     for row in [header, *body]) + "\n"


def baselines_note(rows: list[Row]) -> str:
    """What each section's baseline is."""
    return ("Baselines, measured in the same run: per sample and pipeline, a plain Python loop "
            "of pin.rnea over the same states; start-up, python -c 'import pinocchio'.\n"
            f"Medians of repeats. numpy {np.__version__}, pinocchio {pin.__version__}.\n")
