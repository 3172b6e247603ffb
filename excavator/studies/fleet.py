"""A fleet's logs, each a task on a Runner: the payload of each bucket cycle (``weigh``) or
the force on the teeth over each cycle (``tip_force``), one row per cycle.

A log that cannot be read or weighed gives one row with its reason (and no cycle), never a
stop of the fleet. Rows come back per log and are written as one Parquet table, in the order
of the logs.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from excavator.errors import ExcavatorError
from excavator.studies.runner import worker_setup

__all__ = ["FLEET_COLUMNS", "Fleet", "fleet_table", "tip_force_log", "weigh_log"]

FLEET_COLUMNS = {
    "weigh": ("cycle", "t_start_s", "payload_kg", "standard_error_kg", "quasistatic_kg"),
    "tip-force": ("cycle", "t_start_s", "t_end_s", "peak_force_N", "mean_force_N"),
}
"""Each fleet command's columns after ``log`` (and before ``reason``)."""


@dataclass(frozen=True)
class Fleet:
    """What every log's task shares: the parameter file, the fit (or None), the MCAP
    mapping (or None) and the payload (kg) the tip force takes."""

    params: Path | None
    fit: Path | None
    mapping: Path | None
    payload: float = 0.0


def _read(fleet: Fleet, log: Path) -> tuple[Any, Any, Any]:
    from excavator.dynamics.model import load_model
    from excavator.io.fits import read_fit
    from excavator.io.log_files import read_log

    model = load_model(fleet.params, "none")
    data = read_log(log, model.params, fleet.mapping)  # the log's own errors first
    fit = None if fleet.fit is None else read_fit(fleet.fit, model)
    return model, fit, data


def weigh_log(fleet: Fleet, log: Path) -> list[dict[str, Any]]:
    """The rows of one log's bucket cycles: its payloads (``excavator weigh``)."""
    from excavator.identification.weighing import Weigher

    worker_setup()
    try:
        model, fit, data = _read(fleet, log)
        result = Weigher(model, fit).weigh(data)
    except ExcavatorError as error:
        return [_failed(log, "weigh", error)]
    return [
        {
            "log": str(log),
            "cycle": k,
            "t_start_s": float(data.t[a]),
            "payload_kg": float(m),
            "standard_error_kg": float(e),
            "quasistatic_kg": float(qs),
            "reason": "",
        }
        for k, ((a, _), m, e, qs) in enumerate(
            zip(data.segments, result.mass, result.standard_error, result.quasistatic, strict=True),
            start=1,
        )
    ]


def tip_force_log(fleet: Fleet, log: Path) -> list[dict[str, Any]]:
    """The rows of one log's cycles: the peak and the mean magnitude of the force on the
    teeth over the samples whose rates are trusted (``excavator tip-force``)."""
    from excavator.identification.tooth_force import tip_forces

    worker_setup()
    try:
        model, fit, data = _read(fleet, log)
        force = np.linalg.norm(tip_forces(model, data, fleet.payload, fit), axis=1)
    except ExcavatorError as error:
        return [_failed(log, "tip-force", error)]
    rows = []
    for k, (a, b) in enumerate(data.segments, start=1):
        trusted = force[a:b][data.trusted[a:b]]
        rows.append(
            {
                "log": str(log),
                "cycle": k,
                "t_start_s": float(data.t[a]),
                "t_end_s": float(data.t[b - 1]),
                "peak_force_N": float(trusted.max()) if len(trusted) else float("nan"),
                "mean_force_N": float(trusted.mean()) if len(trusted) else float("nan"),
                "reason": "",
            }
        )
    return rows


def _failed(log: Path, command: str, error: ExcavatorError) -> dict[str, Any]:
    row: dict[str, Any] = {"log": str(log), "reason": str(error).splitlines()[0]}
    for column in FLEET_COLUMNS[command]:
        row[column] = 0 if column == "cycle" else float("nan")
    return row


def fleet_table(command: str, rows: list[dict[str, Any]]) -> Any:
    """The Parquet table of a fleet's rows: ``log``, the command's columns, ``reason``."""
    import pyarrow as pa

    names = ["log", *FLEET_COLUMNS[command], "reason"]
    return pa.table({name: [row[name] for row in rows] for name in names})
