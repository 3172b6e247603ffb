"""Trajectory files: your own operation, as a CSV of point-3 positions or of joint angles.

Two forms, told apart by the header (SI units: s, m, rad; comma-separated, one header row):

- ``t, x3, y3, z3, pitch``: point 3 in frame I and the bucket's pitch
  theta2 + theta3 + theta4, through the inverse kinematics of eqs. 34-39;
- ``t, q1, q2, q3, q4``: the joint angles.

Either may add ``fx, fy, fz``: a force (N, frame I) on the machine at the tooth tip, such as
the soil's when digging. The samples are interpolated by a cubic spline (not-a-knot), whose
exact first and second derivatives give the rates: no finite differences of raw samples.

The joint form may also give the rates, ``qd1..qd4`` (rad/s) and ``qdd1..qdd4`` (rad/s^2),
both or neither: a time-optimal profile's (``excavator retime``), whose jumps in
acceleration a spline of the positions would overshoot. They are then used as they are, at
the rows, and between rows by the quintic Hermite spline through each row's q, qd and qdd;
each interval's are first checked against its positions (``RATE_TOLERANCE``).

A trajectory file is untrusted data (SECURITY.md): it is read up to MAX_FILE_BYTES, decoded
as UTF-8 with or without a byte-order mark, and every value is checked against a range wide
enough for any excavator (times within 10^6 s and at least MIN_STEP apart, lengths within
100 m, angles within the joint limits, forces within 10^9 N) before any arithmetic runs.
The operation is then computed and written in pieces (``trajectory_pieces``).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from excavator.analysis.operation import STREAM_CHUNK, Operation, analyse
from excavator.dynamics.model import ExcavatorModel
from excavator.errors import ExcavatorError, SampleError
from excavator.frozen import Frozen
from excavator.kinematics.inverse import check_limits, inverse_pose
from excavator.kinematics.rates import pose_rates
from excavator.machine.csv_files import read_table
from excavator.machine.parameters import Parameters
from excavator.machine.text import short

__all__ = [
    "MAX_FILE_BYTES",
    "MIN_SAMPLES",
    "MIN_STEP",
    "RATE_TOLERANCE",
    "TrajectoryFile",
    "joint_motion",
    "joint_spline",
    "load_trajectory",
    "trajectory_operation",
    "trajectory_pieces",
]

MIN_SAMPLES = 4
"""Fewest samples a trajectory file may hold: a not-a-knot cubic spline needs four."""
MAX_FILE_BYTES = 256 << 20
"""Largest trajectory file read (bytes): about 4 million rows of joint angles."""
MIN_STEP = 1e-6
"""Shortest time between two rows (s): the spline's rates would overflow below it."""
BYTES_PER_ROW = 512
"""Memory (bytes) per row of a loaded trajectory and its spline: an estimate, rounded up."""
_RANGES = {
    "t": 1e6,
    "x3": 100.0,
    "y3": 100.0,
    "z3": 100.0,
    "pitch": 100.0,
    "q1": 100.0,
    "q2": 100.0,
    "q3": 100.0,
    "q4": 100.0,
    **{f"qd{k}": 1e3 for k in range(1, 5)},
    **{f"qdd{k}": 1e6 for k in range(1, 5)},
    "fx": 1e9,
    "fy": 1e9,
    "fz": 1e9,
}
"""Largest magnitude of each column (s, m, rad, N) before anything is computed."""

_FORMS = {"point": ("t", "x3", "y3", "z3", "pitch"), "joints": ("t", "q1", "q2", "q3", "q4")}
_TIP = ("fx", "fy", "fz")
_RATES = tuple(f"qd{k}" for k in range(1, 5)) + tuple(f"qdd{k}" for k in range(1, 5))
RATE_TOLERANCE = 0.05
"""How far a file's rates may stray from its positions, as a share of each joint's largest
speed and acceleration in the file: over each interval of h, the trapezoid
h (qd_i + qd_i+1) / 2 is within h times 5 % of the largest speed (plus h^2 times the largest
|qdd| / 4 and 1e-9 rad) of the change in q, and the mean acceleration (qd_i+1 - qd_i) / h
is within the two rows' accelerations, widened by 5 % of the largest (plus 1e-6 rad/s^2):
a jump in acceleration between rows is allowed, rates of other positions are not."""


@dataclass(frozen=True, repr=False)
class TrajectoryFile(Frozen):
    """A parsed trajectory file: its ``form`` ("point" or "joints"), times ``t`` (N,) in s,
    ``values`` (N, 4) (x3, y3, z3, pitch or q1..q4), ``tip_force`` (N, 3) or None, and the
    file's ``lines`` each sample came from; the rows' ``rates`` (qd, qdd; (N, 4) each) where
    the file gives them."""

    path: Path
    form: str
    t: np.ndarray
    values: np.ndarray
    tip_force: np.ndarray | None
    lines: np.ndarray | None = None
    rates: tuple[np.ndarray, np.ndarray] | None = None

    def line(self, sample: int) -> int:
        """The file's line (1-based) of ``sample`` (0-based)."""
        return sample + 2 if self.lines is None else int(self.lines[sample])


def load_trajectory(path: str | Path, params: Parameters | None = None) -> TrajectoryFile:
    """Read and check a trajectory file; a bad one gets one line naming the file and row.

    With ``params``, joint angles are checked against its joint limits."""
    path = Path(path)
    table = read_table(
        path,
        "trajectory file",
        ("t",),
        {name: (-limit, limit) for name, limit in _RANGES.items()},
        max_bytes=MAX_FILE_BYTES,
        bytes_per_row=BYTES_PER_ROW,
        min_rows=MIN_SAMPLES,
        increasing="t",
        min_step=MIN_STEP,
        header_rule=_header_rule,
    )
    form = _form(table.header)
    columns = {name: table.column(name) for name in table.header}
    t = columns["t"]
    tip = np.column_stack([columns[c] for c in _TIP]) if _TIP[0] in columns else None
    values = np.column_stack([columns[c] for c in _FORMS[form][1:]])
    rates = None
    if _RATES[0] in columns:
        qd, qdd = (np.column_stack([columns[c] for c in n]) for n in (_RATES[:4], _RATES[4:]))
        rates = (qd, qdd)
        if (bad := _inconsistent(t, values, qd, qdd)) is not None:
            raise ExcavatorError(f"{table.where(bad[0])}: {bad[1]}")
    if form == "joints" and params is not None:
        try:
            check_limits(params, values, strict=True)
        except SampleError as error:
            raise ExcavatorError(f"{table.where(error.sample)}: {error.reason}") from None
    return TrajectoryFile(path, form, t, values, tip, table.lines, rates)


def _inconsistent(
    t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> tuple[int, str] | None:
    """The first row whose interval to the next breaks RATE_TOLERANCE, and why, or None."""
    h = np.diff(t)[:, None]
    speed, accel = np.abs(qd).max(axis=0), np.abs(qdd).max(axis=0)
    travel = np.abs(np.diff(q, axis=0) - h * (qd[1:] + qd[:-1]) / 2)
    positions = travel > RATE_TOLERANCE * h * speed + h**2 * accel / 4 + 1e-9
    mean = np.diff(qd, axis=0) / h
    slack = RATE_TOLERANCE * accel + 1e-6
    low, high = np.minimum(qdd[1:], qdd[:-1]) - slack, np.maximum(qdd[1:], qdd[:-1]) + slack
    speeds = (mean < low) | (mean > high)
    for bad, what, of in ((positions, "qd", "positions"), (speeds, "qdd", "speeds")):
        if bad.any():
            i, k = map(int, np.argwhere(bad)[0])
            return i, (
                f"{what}{k + 1} does not match the {of} between this row and the next "
                "(rates of another motion?)"
            )
    return None


def _header_rule(header: list[str]) -> str | None:
    """Why a trajectory file's header is refused (line 1), or None."""
    try:
        _form(header)
    except ValueError as error:
        return str(error)
    return None


def _form(header: Sequence[str]) -> str:
    """The form of a header: "point" or "joints" (ValueError, with the reason, if neither)."""
    names = set(header)
    if len(names) != len(header):
        raise ValueError("a column name is repeated in the header")
    tip = set(_TIP) & names
    if tip and tip != set(_TIP):
        raise ValueError("tip force needs all of fx, fy, fz")
    rates = set(_RATES) & names
    if rates and rates != set(_RATES):
        raise ValueError("rates need all of qd1..qd4 and qdd1..qdd4")
    for form, columns in _FORMS.items():
        if names - tip - rates == set(columns) and (form == "joints" or not rates):
            return form
    raise ValueError(
        "header must be t,x3,y3,z3,pitch or t,q1,q2,q3,q4 (optionally with fx,fy,fz, and the "
        f"joint form with qd1..qd4,qdd1..qdd4), got {short(','.join(header), False)}"
    )


def trajectory_operation(
    model: ExcavatorModel,
    trajectory: TrajectoryFile,
    method: str = "rnea",
    tip_force: np.ndarray | None = None,
) -> Operation:
    """The operation of a trajectory file, at its own sample times. ``tip_force`` (3,), in N
    in frame I, is added to the file's tip-force columns, if any."""
    (op,) = trajectory_pieces(model, trajectory, method, tip_force, len(trajectory.t))
    return op


def trajectory_pieces(
    model: ExcavatorModel,
    trajectory: TrajectoryFile,
    method: str = "rnea",
    tip_force: np.ndarray | None = None,
    chunk: int = STREAM_CHUNK,
    linkage_masses: bool = False,
    samples: int | None = None,
) -> Iterator[Operation]:
    """``trajectory_operation`` in pieces of at most ``chunk`` samples, in time order; with
    ``linkage_masses`` as in ``analyse``. At the file's rows, or, given ``samples``, at that
    many evenly spaced times from its first row to its last, its spline's and its tip force's
    (linearly interpolated between rows): the motion itself, finely, whatever the rows."""
    spline = joint_spline(trajectory)
    force = _tip(trajectory.tip_force, tip_force)
    times = trajectory.t
    if samples is not None:
        times = np.linspace(trajectory.t[0], trajectory.t[-1], samples)
        if force is not None and force.ndim == 2:
            force = np.column_stack([np.interp(times, trajectory.t, f) for f in force.T])
    for start in range(0, len(times), chunk):
        t = times[start : start + chunk]
        piece = None if force is None or force.ndim == 1 else force[start : start + chunk]
        try:
            yield _piece(
                model,
                trajectory,
                spline,
                t,
                method,
                force if piece is None else piece,
                linkage_masses,
            )
        except SampleError as error:
            where = _where(trajectory, times, error.sample + start, error.reason)
            raise ExcavatorError(where) from None


def joint_spline(trajectory: TrajectoryFile) -> Any:
    """The spline through a trajectory's rows, called as spline(t, order): the quintic
    Hermite spline of its rows' q, qd and qdd where it gives them, else a cubic spline
    (not-a-knot) of its values."""
    from scipy.interpolate import BPoly, CubicSpline  # only for trajectory files

    if trajectory.rates is None:
        return CubicSpline(trajectory.t, trajectory.values, axis=0)
    data = np.stack([trajectory.values, *trajectory.rates], axis=1)  # (N, 3, 4)
    return BPoly.from_derivatives(trajectory.t, data)


def joint_motion(
    params: Parameters, trajectory: TrajectoryFile, spline: Any, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, qd and qdd (N, 4 each) of ``trajectory`` at times ``t`` from its ``spline``
    (``joint_spline``): the joint form's own, the point form's through the inverse
    kinematics of eqs. 34-39 and their exact rates."""
    x, xd, xdd = spline(t), spline(t, 1), spline(t, 2)
    if trajectory.form == "joints":
        return x, xd, xdd
    pose = inverse_pose(params, x[:, :3], x[:, 3])
    qd, qdd = pose_rates(params, pose, xd[:, :3], xdd[:, :3], xd[:, 3], xdd[:, 3])
    return pose.q, qd, qdd


def _where(trajectory: TrajectoryFile, times: np.ndarray, sample: int, reason: str) -> str:
    """The one line of a sample that fails: the file's line where the sample is a row, else
    the time between two rows of the spline's and the line of the row before it."""
    if len(times) == len(trajectory.t) and np.array_equal(times, trajectory.t):
        return f"{trajectory.path}: line {trajectory.line(sample)}: {reason}"
    row = max(int(np.searchsorted(trajectory.t, times[sample], side="right")) - 1, 0)
    return (
        f"{trajectory.path}: at t = {times[sample]:.4g} s, between line "
        f"{trajectory.line(row)} and the next (the spline through the rows): {reason}"
    )


def _piece(
    model: ExcavatorModel,
    trajectory: TrajectoryFile,
    spline: object,
    t: np.ndarray,
    method: str,
    force: np.ndarray | None,
    linkage_masses: bool = False,
) -> Operation:
    q, qd, qdd = joint_motion(model.params, trajectory, spline, t)
    op = analyse(model, t, q, qd, qdd, method, force, linkage_masses)
    if (bad := ~np.isfinite(op.force).all(axis=1)).any():
        raise SampleError(
            int(np.argmax(bad)), "the forces overflow: the rates between these rows are too large"
        )
    return op


def _tip(from_file: np.ndarray | None, extra: np.ndarray | None) -> np.ndarray | None:
    if from_file is None:
        return extra
    return from_file if extra is None else from_file + extra
