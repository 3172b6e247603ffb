"""An operation: a joint trajectory carried through dynamics and hydraulics, all samples at once.

``move_operation`` is the paper's loaded move operation (eq. 33, eqs. 34-39, eq. 19);
``analyse`` does the same for any trajectory (t, q, qd, qdd). The NumPy stages run over
slices of CHUNK samples, which stay in cache, on the model's threads (NumPy releases the
GIL); the RNEA runs over the whole batch in Pinocchio's own threads.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import partial

import numpy as np

from .dynamics import inverse_dynamics
from .errors import ExcavatorError, SampleError
from .hydraulics import cylinder_forces, cylinder_lengths, extension_rates
from .kinematics import MOVE_PERIOD, inverse_kinematics, joint_rates, move_path
from .model import ExcavatorModel
from .parameters import Parameters

__all__ = ["CHUNK", "Operation", "analyse", "move_operation", "sample_times"]

CHUNK = 16384
"""Samples per slice of the NumPy stages: about 128 kB an array, small enough for the cache."""


@dataclass(frozen=True)
class Operation:
    """A trajectory and what it costs, sample by sample.

    ``t`` (N,) in s. Each of the others is (N, 4), column k for joint/cylinder k (swing,
    boom, stick, bucket): ``q`` (rad), ``qd`` (rad/s), ``qdd`` (rad/s^2), ``tau`` joint
    torque (N m), ``length`` cylinder length (m), ``dl_dq`` (m/rad), ``rate`` cylinder
    extension rate (m/s) and ``force`` cylinder force (N, positive pushing).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    length: np.ndarray
    dl_dq: np.ndarray
    rate: np.ndarray
    force: np.ndarray


def _in_chunks(threads: int, stage: Callable[..., tuple[np.ndarray, ...]],
               *arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    """``stage(*arrays)``, computed slice by slice and joined; errors name global samples."""
    n = len(arrays[0])
    if n <= CHUNK:
        return stage(*arrays)
    starts = range(0, n, CHUNK)

    def run(start: int) -> tuple[np.ndarray, ...]:
        try:
            return stage(*(a[start:start + CHUNK] for a in arrays))
        except SampleError as error:
            raise error.shifted(start) from None

    with ThreadPoolExecutor(max_workers=threads) as pool:
        parts = list(pool.map(run, starts))
    return tuple(np.concatenate(column) for column in zip(*parts, strict=True))


def _hydraulics(params: Parameters, q: np.ndarray, qd: np.ndarray,
                tau: np.ndarray) -> tuple[np.ndarray, ...]:
    length, dl_dq = cylinder_lengths(params, q)
    return length, dl_dq, extension_rates(dl_dq, qd), cylinder_forces(tau, dl_dq)


def analyse(model: ExcavatorModel, t: np.ndarray, q: np.ndarray, qd: np.ndarray,
            qdd: np.ndarray) -> Operation:
    """Torques by RNEA with payload, then cylinder lengths, rates and forces (eq. 19)."""
    tau = inverse_dynamics(model, q, qd, qdd)
    length, dl_dq, rate, force = _in_chunks(model.threads, partial(_hydraulics, model.params),
                                            q, qd, tau)
    return Operation(np.asarray(t, dtype=float), q, qd, qdd, tau, length, dl_dq, rate, force)


def sample_times(samples: int, duration: float) -> np.ndarray:
    """``samples`` times evenly spaced from 0 to ``duration`` s, both ends included."""
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ExcavatorError(f"samples must be a whole number of at least 2, got {samples}")
    if not (math.isfinite(duration) and duration > 0):
        raise ExcavatorError(f"duration must be a positive number of seconds, got {duration}")
    return np.linspace(0.0, duration, int(samples))


def _move_kinematics(params: Parameters, t: np.ndarray) -> tuple[np.ndarray, ...]:
    path = move_path(t)
    q = inverse_kinematics(params, path.p)
    return (q, *joint_rates(params, q, path.pd, path.pdd))


def move_operation(model: ExcavatorModel, samples: int = 301,
                   duration: float = MOVE_PERIOD) -> Operation:
    """The move operation: point 3 on the path of eq. 33, bucket level (eq. 39).

    Joint angles by inverse kinematics (eqs. 34-39, swing angle corrected), rates exactly
    through point 3's Jacobian, then ``analyse``. One period is 3 s.
    """
    t = sample_times(samples, duration)
    q, qd, qdd = _in_chunks(model.threads, partial(_move_kinematics, model.params), t)
    return analyse(model, t, q, qd, qdd)
