"""A study's output folder: its rows in Parquet partitions, a manifest of the finished ones,
and what is read back of a finished study (its Pareto front).

The folder is the one documented exception to "a failed run writes nothing": each partition
(``part-NNNNNN.parquet``, ``batch`` variants in design order) is written atomically
(``excavator.io.output``), and then the manifest (``manifest.json``), which lists it. A run
stopped by Ctrl-C, a signal or SIGKILL leaves the finished partitions, and a rerun of the same
study computes only the others. The manifest holds the study's digest (a hash of the study
file, the machine's parameter file and the package's version): a folder of another study is
refused in one line, and so is a folder that holds anything but a study's results.

A row is the variant's number in the design, its parameters (in the parameter file's units,
named by their paths, the unit in the column's Parquet metadata), its outputs (SI, the unit in
the name) and ``reason``: "" where it was computed, else why not (its outputs NaN).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from excavator.errors import ExcavatorError
from excavator.io.output import Outputs

if TYPE_CHECKING:
    import pyarrow as pa

    from excavator.studies.design import Study

__all__ = ["MANIFEST", "Folder", "non_dominated", "partition_table"]

MANIFEST = "manifest.json"
FORMAT = "excavator-study-results/1"


def partition_table(
    study: Study, columns: list[str], variants: np.ndarray, values: np.ndarray, rows: list[Any]
) -> pa.Table:
    """The Parquet table of one partition: the ``variants`` (their numbers in the design),
    their ``values`` and each one's (outputs, reason) of ``rows``."""
    import pyarrow as pa

    outputs = np.array([r[0] for r in rows], dtype=float).reshape(len(rows), len(columns))
    fields = [pa.field("variant", pa.int64())]
    arrays: list[Any] = [pa.array(np.asarray(variants), pa.int64())]
    for i, parameter in enumerate(study.parameters):
        fields.append(pa.field(parameter.path, pa.float64(), metadata={"unit": parameter.unit}))
        arrays.append(pa.array(values[:, i], pa.float64()))
    for j, name in enumerate(columns):
        fields.append(pa.field(name, pa.float64()))
        arrays.append(pa.array(outputs[:, j], pa.float64()))
    fields.append(pa.field("reason", pa.string()))
    arrays.append(pa.array([r[1] for r in rows], pa.string()))
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields))


@dataclass
class Folder:
    """A study's output folder (module docstring): ``done`` maps each finished partition's
    number to its rows."""

    path: Path
    study: Study
    variants: int
    batch: int
    done: dict[int, int]

    @classmethod
    def open(cls, path: Path, study: Study, variants: int, batch: int) -> Folder:
        """The folder ``path`` for ``study`` (created where missing), resuming what a run of
        the same study finished; one line for a folder of another study or of other files."""
        manifest = path / MANIFEST
        if path.exists() and not path.is_dir():
            raise ExcavatorError(f"--output {path}: not a folder (a study's results are a folder)")
        if manifest.is_file():
            return cls._resumed(path, study, _read_manifest(manifest))
        if path.is_dir() and any(not n.startswith(".") for n in os.listdir(path)):
            raise ExcavatorError(
                f"--output {path}: the folder holds other files and no {MANIFEST}: give a new "
                "or empty folder"
            )
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise ExcavatorError(
                f"--output {path}: cannot make the folder: {error.strerror}"
            ) from None
        folder = cls(path, study, variants, batch, {})
        folder._write_manifest()
        return folder

    @classmethod
    def _resumed(cls, path: Path, study: Study, manifest: dict[str, Any]) -> Folder:
        if manifest.get("study") != study.digest:
            raise ExcavatorError(
                f"--output {path}: holds the results of another study (or of another version "
                "of this study, its machine or the package): give another folder"
            )
        done = {int(k): int(v) for k, v in manifest["done"].items()}
        folder = cls(path, study, int(manifest["variants"]), int(manifest["batch"]), done)
        folder.done = {k: v for k, v in done.items() if folder.partition(k).is_file()}
        return folder

    def partition(self, number: int) -> Path:
        return self.path / f"part-{number:06d}.parquet"

    def partitions(self) -> int:
        return -(-self.variants // self.batch)

    def missing(self) -> list[int]:
        return [k for k in range(self.partitions()) if k not in self.done]

    def rows_left(self) -> int:
        return self.variants - sum(self.done.values())

    def write(self, number: int, table: pa.Table) -> None:
        """Write partition ``number`` atomically, then list it in the manifest."""
        import pyarrow.parquet as pq

        with Outputs(quiet=True) as outputs:
            pq.write_table(table, outputs.open_binary(self.partition(number)))
        self.done[number] = table.num_rows
        self._write_manifest()

    def _write_manifest(self) -> None:
        manifest = {
            "format": FORMAT,
            "study": self.study.digest,
            "study_file": str(self.study.path),
            "machine": str(self.study.machine),
            "variants": self.variants,
            "batch": self.batch,
            "done": {str(k): v for k, v in sorted(self.done.items())},
        }
        with Outputs(quiet=True) as outputs:
            outputs.open(self.path / MANIFEST).write(json.dumps(manifest, indent=1) + "\n")

    def read(self, columns: list[str]) -> dict[str, np.ndarray]:
        """``columns`` of every finished row, in design order: one partition at a time."""
        import pyarrow.parquet as pq

        parts = [pq.read_table(self.partition(k), columns=columns) for k in sorted(self.done)]
        return {c: np.concatenate([p.column(c).to_numpy() for p in parts]) for c in columns}


def _read_manifest(path: Path) -> dict[str, Any]:
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
        if manifest.get("format") != FORMAT or not isinstance(manifest.get("done"), dict):
            raise ValueError
        return dict(manifest)
    except (OSError, ValueError, AttributeError):
        raise ExcavatorError(f"{path}: not a study's manifest") from None


def non_dominated(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The indices of the points (x, y) that no other point dominates, both minimised (NaN
    rows left out), in increasing x: sorted by x then y, a point is kept where its y is below
    every y before it."""
    finite = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
    order = finite[np.lexsort((y[finite], x[finite]))]
    ys = y[order]
    best_before = np.concatenate([[np.inf], np.minimum.accumulate(ys)[:-1]])
    return order[ys < best_before]
