"""Exact joint rates through point 3's Jacobian: qd and qdd from the path's velocity and
acceleration, with a closed-form inverse of the planar part (no finite differences)."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from excavator.errors import ReachError
from excavator.machine.parameters import Parameters

if TYPE_CHECKING:
    pass

from excavator.kinematics.inverse import Pose, boom_foot, pose
from excavator.kinematics.path import _empty

__all__ = ["SINGULAR_TOLERANCE", "joint_rates", "point3_drift", "point3_jacobian", "pose_rates"]

SINGULAR_TOLERANCE = 1e-9
"""Below this (m^2 for the planar determinant, m for point 3's distance from the swing
axis) the arm is singular: stretched, folded, or point 3 on the swing axis."""


class _Arm(NamedTuple):
    """Trigonometry of a batch of poses, computed once: swing (c1, s1), and point 3's reach
    rho and height h in frame 1 with their partials in theta2 and theta3 (m/rad)."""

    c1: np.ndarray
    s1: np.ndarray
    boom: tuple[np.ndarray, np.ndarray]  # l12 (cos theta2, sin theta2)
    stick: tuple[np.ndarray, np.ndarray]  # l23 (cos(theta2 + theta3), sin(theta2 + theta3))
    rho: np.ndarray
    rho_2: np.ndarray
    rho_3: np.ndarray
    h_2: np.ndarray
    h_3: np.ndarray


def _arm(params: Parameters, pose: Pose) -> _Arm:
    l12, l23 = params.chain["l_12"], params.chain["l_23"]
    a, _ = boom_foot(params)
    c, s = pose.cos, pose.sin
    boom = l12 * c[:, 1], l12 * s[:, 1]
    stick = (
        l23 * (c[:, 1] * c[:, 2] - s[:, 1] * s[:, 2]),
        l23 * (s[:, 1] * c[:, 2] + c[:, 1] * s[:, 2]),
    )
    return _Arm(
        c[:, 0],
        s[:, 0],
        boom,
        stick,
        a + boom[0] + stick[0],
        -boom[1] - stick[1],
        -stick[1],
        boom[0] + stick[0],
        stick[0],
    )


def point3_jacobian(params: Parameters, q: np.ndarray) -> np.ndarray:
    """d p3 / d(theta1, theta2, theta3), shape (N, 3, 3), in frame I (m/rad).

    Point 3 = (rho cos theta1, h, -rho sin theta1), rho and h its reach and height in frame 1.
    """
    arm = _arm(params, pose(q))
    c1, s1 = arm.c1, arm.s1
    jac = np.empty((len(q), 3, 3))
    jac[:, 0] = np.stack([-arm.rho * s1, arm.rho_2 * c1, arm.rho_3 * c1], axis=-1)
    jac[:, 1] = np.stack([np.zeros_like(c1), arm.h_2, arm.h_3], axis=-1)
    jac[:, 2] = np.stack([-arm.rho * c1, -arm.rho_2 * s1, -arm.rho_3 * s1], axis=-1)
    return jac


def point3_drift(params: Parameters, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """dJ/dt qd for point 3, shape (N, 3), in m/s^2: its acceleration when qdd = 0."""
    return _drift(_arm(params, pose(q)), qd)


def _drift(arm: _Arm, qd: np.ndarray) -> np.ndarray:
    w1, w2, w3 = qd[:, 0], qd[:, 1], qd[:, 1] + qd[:, 2]
    rho_dot = arm.rho_2 * qd[:, 1] + arm.rho_3 * qd[:, 2]
    w2_sq, w3_sq = w2 * w2, w3 * w3
    rho_drift = -arm.boom[0] * w2_sq - arm.stick[0] * w3_sq
    h_drift = -arm.boom[1] * w2_sq - arm.stick[1] * w3_sq
    coriolis, centripetal = 2 * rho_dot * w1, arm.rho * w1 * w1
    out = _empty(len(qd), 3)
    out[:, 0] = (rho_drift - centripetal) * arm.c1 - coriolis * arm.s1
    out[:, 1] = h_drift
    out[:, 2] = -(rho_drift - centripetal) * arm.s1 - coriolis * arm.c1
    return out


def _planar_det(arm: _Arm) -> np.ndarray:
    """Determinant of the planar 2x2 block of point 3's Jacobian: l12 l23 sin(theta3)."""
    return arm.rho_2 * arm.h_3 - arm.rho_3 * arm.h_2


def _solve(arm: _Arm, det: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x (N, 3) with J x = b, J the Jacobian of point 3, in closed form.

    The columns of J are rho e_t, rho_2 e_r + h_2 e_y and rho_3 e_r + h_3 e_y, with e_r the
    horizontal radial direction and e_t = d e_r / d theta1: so x1 = (b . e_t) / rho, and
    (x2, x3) solve the planar 2x2 system in (e_r, e_y), whose determinant is ``det``
    (``_planar_det``).
    """
    radial = b[:, 0] * arm.c1 - b[:, 2] * arm.s1
    out = _empty(len(b), 3)
    out[:, 0] = (-b[:, 0] * arm.s1 - b[:, 2] * arm.c1) / arm.rho
    out[:, 1] = (radial * arm.h_3 - arm.rho_3 * b[:, 1]) / det
    out[:, 2] = (arm.rho_2 * b[:, 1] - arm.h_2 * radial) / det
    return out


def joint_rates(
    params: Parameters, q: np.ndarray, pd: np.ndarray, pdd: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Joint velocities (rad/s) and accelerations (rad/s^2), each (N, 4), from point 3's.

    Exact: qd = J^-1 pd and qdd = J^-1 (pdd - dJ/dt qd), J the Jacobian of point 3 in
    theta1..theta3 (inverted in closed form); the bucket keeps its pitch (eq. 39), so
    qd4 = -qd2 - qd3, likewise qdd4. Raises ReachError where J is singular.
    """
    return pose_rates(params, pose(q), pd, pdd)


def pose_rates(
    params: Parameters,
    pose: Pose,
    pd: np.ndarray,
    pdd: np.ndarray,
    pitch_rate: np.ndarray | float = 0.0,
    pitch_accel: np.ndarray | float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """``joint_rates`` at a Pose, whose cosines and sines it reuses. The bucket's pitch
    theta2 + theta3 + theta4 may change, at ``pitch_rate`` (rad/s) and ``pitch_accel``
    (rad/s^2); the move operation keeps it still (eq. 39)."""
    q, arm = pose.q, _arm(params, pose)
    det = _planar_det(arm)
    if (bad := (np.abs(det) < SINGULAR_TOLERANCE) | (np.abs(arm.rho) < SINGULAR_TOLERANCE)).any():
        i = int(np.argmax(bad))
        raise ReachError(
            i, "the arm is singular there (stretched, folded, or point 3 on the swing axis)"
        )
    qd = np.empty_like(q)
    qd[:, :3] = _solve(arm, det, pd)
    qd[:, 3] = pitch_rate - qd[:, 1] - qd[:, 2]
    qdd = np.empty_like(q)
    qdd[:, :3] = _solve(arm, det, pdd - _drift(arm, qd))
    qdd[:, 3] = pitch_accel - qdd[:, 1] - qdd[:, 2]
    return qd, qdd
