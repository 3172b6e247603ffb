"""An operation: a joint trajectory carried through dynamics and hydraulics, all samples at once.

``move_operation`` is the paper's loaded move operation (eq. 33, eqs. 34-39, eq. 19);
``analyse`` does the same for any trajectory (t, q, qd, qdd).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .dynamics import inverse_dynamics
from .errors import ExcavatorError
from .hydraulics import cylinder_forces, cylinder_lengths, extension_rates
from .kinematics import MOVE_PERIOD, inverse_kinematics, joint_rates, move_path
from .model import ExcavatorModel

__all__ = ["Operation", "analyse", "move_operation", "sample_times"]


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


def analyse(model: ExcavatorModel, t: np.ndarray, q: np.ndarray, qd: np.ndarray,
            qdd: np.ndarray) -> Operation:
    """Torques by RNEA with payload, then cylinder lengths, rates and forces (eq. 19)."""
    tau = inverse_dynamics(model, q, qd, qdd)
    length, dl_dq = cylinder_lengths(model.params, q)
    return Operation(np.asarray(t, dtype=float), q, qd, qdd, tau, length, dl_dq,
                     extension_rates(dl_dq, qd), cylinder_forces(tau, dl_dq))


def sample_times(samples: int, duration: float) -> np.ndarray:
    """``samples`` times evenly spaced from 0 to ``duration`` s, both ends included."""
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ExcavatorError(f"samples must be a whole number of at least 2, got {samples}")
    if not (math.isfinite(duration) and duration > 0):
        raise ExcavatorError(f"duration must be a positive number of seconds, got {duration}")
    return np.linspace(0.0, duration, int(samples))


def move_operation(model: ExcavatorModel, samples: int = 301,
                   duration: float = MOVE_PERIOD) -> Operation:
    """The move operation: point 3 on the path of eq. 33, bucket level (eq. 39).

    Joint angles by inverse kinematics (eqs. 34-39, swing angle corrected), rates exactly
    through point 3's Jacobian, then ``analyse``. One period is 3 s.
    """
    path = move_path(sample_times(samples, duration))
    q = inverse_kinematics(model.params, path.p)
    qd, qdd = joint_rates(model.params, q, path.pd, path.pdd)
    return analyse(model, path.t, q, qd, qdd)
