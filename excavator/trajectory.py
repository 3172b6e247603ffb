"""Trajectory files: your own operation, as a CSV of point-3 positions or of joint angles.

Two forms, told apart by the header (SI units: s, m, rad; comma-separated, one header row):

- ``t, x3, y3, z3, pitch``: point 3 in frame I and the bucket's pitch
  theta2 + theta3 + theta4, through the inverse kinematics of eqs. 34-39;
- ``t, q1, q2, q3, q4``: the joint angles.

Either may add ``fx, fy, fz``: a force (N, frame I) on the machine at the tooth tip, such as
the soil's when digging. The samples are interpolated by a cubic spline (not-a-knot), whose
exact first and second derivatives give the rates: no finite differences of raw samples.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import ExcavatorError, SampleError
from .kinematics import inverse_pose, pose_rates
from .model import ExcavatorModel
from .operation import Operation, analyse

__all__ = ["MIN_SAMPLES", "TrajectoryFile", "load_trajectory", "trajectory_operation"]

MIN_SAMPLES = 4
"""Fewest samples a trajectory file may hold: a not-a-knot cubic spline needs four."""

_FORMS = {"point": ("t", "x3", "y3", "z3", "pitch"), "joints": ("t", "q1", "q2", "q3", "q4")}
_TIP = ("fx", "fy", "fz")


@dataclass(frozen=True)
class TrajectoryFile:
    """A parsed trajectory file: its ``form`` ("point" or "joints"), times ``t`` (N,) in s,
    ``values`` (N, 4) (x3, y3, z3, pitch or q1..q4) and ``tip_force`` (N, 3) or None."""

    path: Path
    form: str
    t: np.ndarray
    values: np.ndarray
    tip_force: np.ndarray | None


def load_trajectory(path: str | Path) -> TrajectoryFile:
    """Read and check a trajectory file; a bad one gets one line naming the file and row."""
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as stream:
            rows = list(csv.reader(stream))
    except OSError as error:
        raise ExcavatorError(f"{path}: cannot read trajectory file: {error.strerror}") from None
    if not rows:
        raise ExcavatorError(f"{path}: empty trajectory file")
    header = [name.strip() for name in rows[0]]
    form = _form(path, header)
    data = _numbers(path, rows[1:], len(header))
    columns = {name: data[:, i] for i, name in enumerate(header)}
    if len(data) < MIN_SAMPLES:
        raise ExcavatorError(f"{path}: {len(data)} samples: a trajectory needs at least "
                             f"{MIN_SAMPLES}")
    t = columns["t"]
    if (bad := np.diff(t) <= 0).any():
        i = int(np.argmax(bad)) + 1
        raise ExcavatorError(f"{path}: row {i + 2}: time {t[i]:g} s does not increase "
                             f"(previous {t[i - 1]:g} s)")
    tip = np.column_stack([columns[c] for c in _TIP]) if _TIP[0] in columns else None
    values = np.column_stack([columns[c] for c in _FORMS[form][1:]])
    return TrajectoryFile(path, form, t, values, tip)


def _form(path: Path, header: list[str]) -> str:
    names = set(header)
    if len(names) != len(header):
        raise ExcavatorError(f"{path}: a column name is repeated in the header")
    tip = set(_TIP) & names
    if tip and tip != set(_TIP):
        raise ExcavatorError(f"{path}: tip force needs all of fx, fy, fz")
    for form, columns in _FORMS.items():
        if names - tip == set(columns):
            return form
    raise ExcavatorError(f"{path}: header must be t,x3,y3,z3,pitch or t,q1,q2,q3,q4 "
                         f"(optionally with fx,fy,fz), got {','.join(header)}")


def _numbers(path: Path, rows: list[list[str]], width: int) -> np.ndarray:
    out = np.empty((len(rows), width))
    for i, row in enumerate(rows):
        if len(row) != width:
            raise ExcavatorError(f"{path}: row {i + 2}: {len(row)} values, the header has "
                                 f"{width}")
        for j, text in enumerate(row):
            try:
                value = float(text)
            except ValueError:
                raise ExcavatorError(f"{path}: row {i + 2}: {text.strip()!r} is not a "
                                     "number") from None
            if not math.isfinite(value):
                raise ExcavatorError(f"{path}: row {i + 2}: {text.strip()} is not finite")
            out[i, j] = value
    return out


def trajectory_operation(model: ExcavatorModel, trajectory: TrajectoryFile,
                         method: str = "rnea",
                         tip_force: np.ndarray | None = None) -> Operation:
    """The operation of a trajectory file, at its own sample times. ``tip_force`` (3,), in N
    in frame I, is added to the file's tip-force columns, if any."""
    from scipy.interpolate import CubicSpline  # only for trajectory files

    spline = CubicSpline(trajectory.t, trajectory.values, axis=0)
    x, xd, xdd = spline(trajectory.t), spline(trajectory.t, 1), spline(trajectory.t, 2)
    try:
        if trajectory.form == "joints":
            q, qd, qdd = x, xd, xdd
        else:
            pose = inverse_pose(model.params, x[:, :3], x[:, 3])
            q = pose.q
            qd, qdd = pose_rates(model.params, pose, xd[:, :3], xdd[:, :3], xd[:, 3],
                                 xdd[:, 3])
        force = _tip(trajectory.tip_force, tip_force)
        return analyse(model, trajectory.t, q, qd, qdd, method, force)
    except SampleError as error:
        raise ExcavatorError(f"{trajectory.path}: row {error.sample + 2}: "
                             f"{error.reason}") from None


def _tip(from_file: np.ndarray | None, extra: np.ndarray | None) -> np.ndarray | None:
    if from_file is None:
        return extra
    return from_file if extra is None else from_file + extra
