"""Machine logs: joint angles and cylinder pressures over time, as an excavator's controller
records them, read and checked, with their rates.

A log is a CSV with a header: ``t`` (s), ``q1..q4`` (rad), ``pA1..pA4`` and ``pB1..pB4``
(Pa, gauge), and optionally ``qd1..qd4`` (rad/s), ``qdd1..qdd4`` (rad/s^2), ``payload`` (kg,
known during a calibration or for an evaluation) and ``fx, fy, fz`` (N, frame I: a known
force on the teeth, for an evaluation; the estimators never read it). Samples are evenly
spaced within each segment; a gap of more than twice the step starts a new segment (a log of
separate cycles).

Where the rates are not both logged they are taken by Gaussian derivative filters: the angles
convolved with a Gaussian of RATE_SIGMA s and with its first and second derivatives
(``scipy.ndimage.gaussian_filter1d``), and the pressures with the same Gaussian. Convolution
commutes with differentiation, so the accelerations are the second derivative of the very
angles the filter gives, and a torque linear in them (M qdd at a slowly changing pose) is
smoothed exactly as the pressures that measure it are: no filter bias between the two sides
of eq. 19. (A Savitzky-Golay filter's derivative kernels are not its smoothing kernel's
derivatives: on the evaluation's logs that mismatch biased identified base parameters by up to
13 % on noise-free logs.) Centred, the filter has no lag: it needs the samples after each
one, so it serves logs after the fact, not a controller in the loop.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from excavator.errors import ExcavatorError
from excavator.frozen import Frozen
from excavator.machine.csv_files import checked_columns, read_table
from excavator.machine.parameters import Parameters

__all__ = [
    "LOG_COLUMNS",
    "RATE_SIGMA",
    "Log",
    "columns_log",
    "flat_columns",
    "load_log",
    "log_of",
    "log_text",
]

LOG_COLUMNS = (
    "t",
    *(f"q{k}" for k in range(1, 5)),
    *(f"pA{k}" for k in range(1, 5)),
    *(f"pB{k}" for k in range(1, 5)),
)
"""The columns every log has; ``qd1..4``, ``qdd1..4`` and ``payload`` may follow."""
OPTIONAL = (
    *(f"qd{k}" for k in range(1, 5)),
    *(f"qdd{k}" for k in range(1, 5)),
    "payload",
    "fx",
    "fy",
    "fz",
)
RATE_SIGMA = 0.02
"""The rate filter's standard deviation (s): 2 samples at 100 Hz, a -3 dB band of 6.6 Hz
(0.1325 / sigma). Light, so that the hydraulic motion's fast changes survive; the
identification filters its equations further (``excavator.identification.filtering``)."""
TRUNCATE = 6.0
"""The Gaussian kernels reach RATE_SIGMA times this either side: at 4 (scipy's default)
the truncated second-derivative kernel, at 2 samples, gives the second derivative of t^2 as
1.78, at 6 as 2 to 4e-6."""
MAX_LOG_BYTES = 256 * 2**20
BYTES_PER_ROW = 4096
"""Memory (bytes) one row of a log takes while it is read and fitted: an estimate, rounded up
(its values as Python floats, then the regressor's 4 x 52 rows)."""
MIN_ROWS = 20
"""Samples a log has at least."""
MAX_PRESSURE = 1e9
"""Largest |pressure| (Pa) a log may hold: 10 000 bar."""


@dataclass(frozen=True, repr=False)
class Log(Frozen):
    """A checked log: ``t`` (N,), ``q``, ``qd``, ``qdd``, ``p_a``, ``p_b`` (N, 4) in SI,
    ``payload`` (N,) kg or None, ``segments``, the (start, stop) index of each evenly
    sampled piece, and ``trusted`` (N,), False within the rate filter's reach of a segment's
    ends, where estimated rates rest on a one-sided fit."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    p_a: np.ndarray
    p_b: np.ndarray
    payload: np.ndarray | None
    segments: tuple[tuple[int, int], ...]
    trusted: np.ndarray


RANGES = {
    "t": (-1e10, 1e10),
    **{f"q{k}": (-100.0, 100.0) for k in range(1, 5)},
    **{f"p{side}{k}": (-MAX_PRESSURE, MAX_PRESSURE) for side in "AB" for k in range(1, 5)},
    **{f"qd{k}": (-1e4, 1e4) for k in range(1, 5)},
    **{f"qdd{k}": (-1e6, 1e6) for k in range(1, 5)},
    "payload": (0.0, 1e6),
    **{f"f{axis}": (-1e9, 1e9) for axis in "xyz"},
}
"""Each column's range (s, rad, Pa, rad/s, rad/s^2, kg, N): wide enough for any machine and
any clock (a ROS stamp in s since 1970 included), checked before any arithmetic."""


def _segments(path: Path | str, t: np.ndarray) -> tuple[tuple[int, int], ...]:
    steps = np.diff(t)
    if (steps <= 0).any():
        bad = int(np.argmax(steps <= 0)) + 3
        raise ExcavatorError(f"{path}: line {bad}: times must increase")
    step = float(np.median(steps))
    cuts = [0, *(np.flatnonzero(steps > 2 * step) + 1), len(t)]
    out = []
    for start, stop in itertools.pairwise(cuts):
        inner = steps[start : stop - 1]
        if len(inner) and np.abs(inner - step).max() > 0.01 * step:
            bad = start + int(np.argmax(np.abs(inner - step))) + 3
            raise ExcavatorError(f"{path}: line {bad}: samples must be evenly spaced ({step:g} s)")
        out.append((int(start), int(stop)))
    return tuple(out)


def _reach(dt: float) -> int:
    """Samples the rate filter reaches either side: where fewer are left, the rates rest on
    a one-sided fit."""
    return math.ceil(TRUNCATE * RATE_SIGMA / dt)


def _rate(
    values: np.ndarray, dt: float, order: int, segments: tuple[tuple[int, int], ...]
) -> np.ndarray:
    """The ``order``-th derivative (0: the smoothed values) of each segment of ``values``."""
    from scipy.ndimage import gaussian_filter1d

    out = np.empty_like(values)
    for start, stop in segments:
        piece = values[start:stop]
        if len(piece) < 2 * _reach(dt) + 1:
            raise ExcavatorError(
                f"a segment of {len(piece)} samples is shorter than the rate filter's "
                f"{2 * _reach(dt) + 1}"
            )
        out[start:stop] = (
            gaussian_filter1d(
                piece, RATE_SIGMA / dt, axis=0, order=order, mode="nearest", truncate=TRUNCATE
            )
            / dt**order
        )
    return out


def load_log(path: Path, params: Parameters) -> Log:
    """Read and check a log (module docstring): one ExcavatorError naming the line and the
    column for anything wrong; joint angles within the parameter file's limits."""
    table = read_table(
        path,
        "log",
        LOG_COLUMNS,
        RANGES,
        max_bytes=MAX_LOG_BYTES,
        bytes_per_row=BYTES_PER_ROW,
        min_rows=MIN_ROWS,
        increasing="t",
    )
    return log_of({name: table.column(name) for name in table.header}, params, path)


def columns_log(column: dict[str, np.ndarray], params: Parameters, path: Path | str) -> Log:
    """The Log of columns read from another format than CSV (Parquet, MCAP), checked first by
    the CSV reader's rules (``checked_columns``), then as ``log_of`` checks any."""
    return log_of(checked_columns(path, column, LOG_COLUMNS, RANGES, MIN_ROWS, "log"), params, path)


def log_of(column: dict[str, np.ndarray], params: Parameters, path: Path | str = "log") -> Log:
    """The Log of columns by name (each (N,)), checked as ``load_log`` checks a file's."""

    def four(name: str) -> np.ndarray:
        return np.column_stack([column[f"{name}{k}"] for k in range(1, 5)])

    q, p_a, p_b = four("q"), four("pA"), four("pB")
    low, high = params.lower_limits - 1e-6, params.upper_limits + 1e-6
    outside = (q < low) | (q > high)
    if outside.any():
        i, k = np.argwhere(outside)[0]
        raise ExcavatorError(
            f"{path}: line {i + 2}, column q{k + 1}: {q[i, k]:g} rad is outside the joint limits"
        )
    if np.abs(np.concatenate([p_a, p_b], axis=1)).max() > MAX_PRESSURE:
        raise ExcavatorError(f"{path}: a pressure beyond {MAX_PRESSURE / 1e6:g} MPa")
    t = column["t"]
    segments = _segments(path, t)
    dt = float(np.median(np.diff(t)))
    payload = column.get("payload")
    if "qd1" in column and "qdd1" in column:
        everywhere = np.ones(len(t), dtype=bool)
        return Log(t, q, four("qd"), four("qdd"), p_a, p_b, payload, segments, everywhere)
    angles, rates, accelerations = (_rate(q, dt, order, segments) for order in (0, 1, 2))
    p_a, p_b = (_rate(p, dt, 0, segments) for p in (p_a, p_b))
    trusted = np.ones(len(t), dtype=bool)
    half = _reach(dt)
    for start, stop in segments:
        trusted[start : start + half] = trusted[stop - half : stop] = False
    return Log(t, angles, rates, accelerations, p_a, p_b, payload, segments, trusted)


def flat_columns(columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Columns by name, each (N,): a (N, k) array ``name`` becomes ``name1`` .. ``namek``."""
    flat = {}
    for name, values in columns.items():
        values = np.asarray(values, float)
        if values.ndim == 1:
            flat[name] = values
        else:
            flat.update({f"{name}{k + 1}": values[:, k] for k in range(values.shape[1])})
    return flat


def log_text(t: np.ndarray, columns: dict[str, np.ndarray]) -> str:
    """A log's CSV text: ``t`` and the named columns (each (N,) or (N, 4): ``flat_columns``)."""
    flat = {"t": np.asarray(t, float), **flat_columns(columns)}
    body = np.column_stack(list(flat.values()))
    lines = [",".join(flat)] + [",".join(repr(float(v)) for v in row) for row in body]
    return "\n".join(lines) + "\n"
