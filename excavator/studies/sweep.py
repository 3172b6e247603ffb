"""A study run: its variants in batches on a Runner, each batch a partition of its output
folder, timed and estimated before it starts.

Variants are ordered by the values of the parameters that change the machine's structure (the
joints' placements, the cylinders' pins: ``structural``) and cut into batches of consecutive
variants, so that a batch holds one structure or few: the compiled engines are built from the
structure alone (``excavator.engine.engine.structure_key``), cached on disk and loaded once
per process, and a worker compiles one only for a structure it has not met. The rest (masses,
bores, the pump, the reliefs, the whole machine) are the engines' runtime numbers.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from excavator.budget import require
from excavator.studies.design import Study
from excavator.studies.outputs import evaluate, output_columns
from excavator.studies.results import Folder, partition_table
from excavator.studies.runner import Runner, worker_setup

__all__ = ["MAX_BATCH", "Done", "batch_size", "order", "pilot_seconds", "run_study", "structural"]

MAX_BATCH = 1000
"""Variants per batch (and partition) at most."""
BATCHES_PER_WORKER = 4
"""Batches per worker at least, where there are variants enough: the last batches then finish
together."""
RUNTIME_KEYS = ("bore", "rod", "min_length", "max_length", "lead")
"""A cylinder's numbers that are the engines' runtime inputs or none of theirs."""


def structural(path: str) -> bool:
    """Whether the parameter at ``path`` shapes the compiled engines (module docstring)."""
    if path.startswith(("chain.", "gravity", "pins.")):
        return True
    return path.startswith("cylinders.") and path.split(".")[-1] not in RUNTIME_KEYS


def order(study: Study, design: np.ndarray) -> np.ndarray:
    """The variants' order: grouped by their structural parameters' values (stable)."""
    keys = [design[:, i] for i, p in enumerate(study.parameters) if structural(p.path)]
    if not keys:
        return np.arange(len(design))
    return np.lexsort(keys[::-1])


def batch_size(variants: int, workers: int) -> int:
    """Variants per batch: BATCHES_PER_WORKER batches per worker, 1 to MAX_BATCH."""
    return max(1, min(MAX_BATCH, math.ceil(variants / (BATCHES_PER_WORKER * workers))))


def pilot_seconds(study: Study) -> float:
    """Seconds one variant takes here: the design's first, run twice (the first run compiles
    or loads what it needs; the second is timed)."""
    first = np.array([p.values[0] if p.values else p.low for p in study.parameters])
    evaluate(study, first)
    start = time.perf_counter()
    evaluate(study, first)
    return time.perf_counter() - start


def _batch(study: Study, item: tuple[int, np.ndarray, np.ndarray]) -> tuple[int, Any, int, float]:
    """One batch, on a worker: its partition's table, the libraries it compiled and its CPU
    seconds."""
    from excavator.engine.library import COMPILED

    worker_setup()
    number, variants, values = item
    before, cpu = len(COMPILED), time.process_time()
    rows = [evaluate(study, v) for v in values]
    table = partition_table(study, output_columns(study.outputs), variants, values, rows)
    return number, table, len(COMPILED) - before, time.process_time() - cpu


@dataclass
class Done:
    """What a run did: ``computed`` variants now (of ``variants``), ``failed`` of them with a
    reason, the libraries ``compiled`` by the workers, their ``cpu`` seconds and the
    ``wall`` seconds."""

    variants: int
    computed: int = 0
    failed: int = 0
    compiled: int = 0
    cpu: float = 0.0
    wall: float = 0.0


def _items(
    folder: Folder, design: np.ndarray, ranked: np.ndarray
) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
    for number in folder.missing():
        chosen = ranked[number * folder.batch : (number + 1) * folder.batch]
        yield number, chosen, design[chosen]


def run_study(study: Study, folder: Folder, runner: Runner, advance: Callable[[int], None]) -> Done:
    """Compute the variants ``folder`` lacks on ``runner``, writing each partition as it
    finishes; ``advance(n)`` after each, n its variants."""
    require(study.size() * len(study.parameters) * 24, f"a design of {study.size():,} variants")
    design = study.design()
    ranked = order(study, design)
    done, start = Done(study.size()), time.perf_counter()
    for number, table, compiled, cpu in runner.run(_batch, study, _items(folder, design, ranked)):
        folder.write(number, table)
        reasons = table.column("reason").to_pylist()
        done.computed += len(reasons)
        done.failed += sum(1 for r in reasons if r)
        done.compiled += compiled
        done.cpu += cpu
        advance(len(reasons))
    done.wall = time.perf_counter() - start
    return done
