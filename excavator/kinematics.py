"""Kinematics: the move path (eq. 33), its inverse kinematics (eqs. 34-39) and exact rates.

Frames follow the paper: the inertial frame I is y-up (g = [0, -g, 0], eq. 16); frame 1 turns
by theta1 about y; frames 2, 3, 4 turn by theta2, theta3, theta4 about their z axes, with x
along the link from its joint to the next point. The URDF hangs frame I under a z-up world
by ``WORLD_FROM_PAPER`` (REP 103, for viewers). Joint angles are the paper's, in rad.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from .errors import ReachError
from .parameters import JOINT_NAMES, Parameters

if TYPE_CHECKING:
    from .model import ExcavatorModel

__all__ = [
    "MOVE_PERIOD",
    "POINT_FRAMES",
    "WORLD_FROM_PAPER",
    "PathSamples",
    "Pose",
    "check_limits",
    "inverse_kinematics",
    "inverse_pose",
    "joint_rates",
    "link_poses",
    "move_path",
    "point3_drift",
    "point3_jacobian",
    "point_positions",
    "pose",
    "pose_rates",
    "reachable",
    "tip_force_torques",
    "tip_jacobian",
]

WORLD_FROM_PAPER = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
"""Rotation from the paper's y-up frame I to the z-up world: +90 deg about x."""

POINT_FRAMES = ("point_0", "point_1", "point_2", "point_3", "point_4")
"""URDF frames of the paper's points: joint centres 0-3 and the bucket tooth tip 4."""

MOVE_PERIOD = 3.0
"""Period of the move path of eq. 33 (s): x repeats every 1.5 s, z every 3 s."""

BUCKET_PITCH = -np.pi
"""theta2 + theta3 + theta4 during the move operation (rad), eq. 39: bucket kept level."""

_X0, _Y0, _AMPLITUDE = 2.0, 0.76, 0.40  # eq. 33, m
_OMEGA_Z = 2 * np.pi / 3  # eq. 33, rad/s
_OMEGA_X = 2 * _OMEGA_Z


@dataclass(frozen=True)
class PathSamples:
    """Point 3 in frame I at times ``t`` (s): position (m), velocity (m/s), acceleration (m/s^2).

    Arrays ``p``, ``pd``, ``pdd`` have shape (N, 3).
    """

    t: np.ndarray
    p: np.ndarray
    pd: np.ndarray
    pdd: np.ndarray


def _columns(*columns: np.ndarray) -> np.ndarray:
    """An (N, k) array stored column by column (Fortran order), so that each column is
    contiguous: the vectorised formulas below work column-wise."""
    return np.stack(columns).T


def _empty(n: int, k: int) -> np.ndarray:
    return np.empty((k, n)).T


def move_path(t: np.ndarray) -> PathSamples:
    """The move operation's path of point 3 (eq. 33) and its exact time derivatives.

    x3 = 0.40 sin(4 pi t / 3) + 2, y3 = 0.76, z3 = 0.40 cos(2 pi t / 3), in m, t in s.
    """
    t = np.asarray(t, dtype=float)
    sz, cz = np.sin(_OMEGA_Z * t), np.cos(_OMEGA_Z * t)
    sx, cx = 2 * sz * cz, 1 - 2 * sz * sz  # omega_x = 2 omega_z: double angles
    zero, a = np.zeros_like(t), _AMPLITUDE
    p = _columns(a * sx + _X0, zero + _Y0, a * cz)
    pd = _columns(a * _OMEGA_X * cx, zero, -a * _OMEGA_Z * sz)
    pdd = _columns(-a * _OMEGA_X**2 * sx, zero, -a * _OMEGA_Z**2 * cz)
    return PathSamples(t, p, pd, pdd)


def _foot(params: Parameters) -> tuple[float, float]:
    """Point 1 in frame 1's xy plane (m): l01 (cos dL3, sin dL3), eq. 34."""
    c = params.chain
    return c["l_01"] * np.cos(c["delta_L3"]), c["l_01"] * np.sin(c["delta_L3"])


class Pose(NamedTuple):
    """Joint angles ``q`` (N, 4) in rad with their cosines ``cos`` and sines ``sin``."""

    q: np.ndarray
    cos: np.ndarray
    sin: np.ndarray


def pose(q: np.ndarray) -> Pose:
    """The Pose of joint angles ``q`` (N, 4), rad."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    return Pose(q, np.cos(q), np.sin(q))


def inverse_kinematics(params: Parameters, p: np.ndarray,
                       bucket_pitch: float = BUCKET_PITCH) -> np.ndarray:
    """Joint angles (N, 4) in rad that put point 3 at ``p`` (N, 3) in frame I (eqs. 34-39).

    The swing angle is point 3's azimuth, theta1 = -atan2(z3, x3): eq. 36 as printed,
    -atan(z3 / y3), is a misprint (READING-NOTES). Elbow up, as in eqs. 37-38. The bucket
    keeps theta2 + theta3 + theta4 = ``bucket_pitch`` (eq. 39: -pi). Raises ReachError
    naming the first sample that is out of reach or outside the joint limits.
    """
    return inverse_pose(params, p, bucket_pitch).q


def reachable(params: Parameters, p: np.ndarray,
              bucket_pitch: float = BUCKET_PITCH) -> np.ndarray:
    """Which points ``p`` (N, 3) point 3 can be put at, within the joint limits: (N,) bool."""
    return ~np.isnan(inverse_pose(params, p, bucket_pitch, strict=False).q).any(axis=1)


def inverse_pose(params: Parameters, p: np.ndarray, bucket_pitch: float = BUCKET_PITCH,
                 strict: bool = True) -> Pose:
    """``inverse_kinematics`` with the angles' cosines and sines, found from the same
    triangles (eqs. 34-38) without further trigonometric calls. With ``strict`` False,
    a point out of reach or outside the limits gets nan angles instead of a ReachError."""
    with np.errstate(divide="ignore", invalid="ignore"):  # faults are reported, not computed
        return _inverse_pose(params, np.atleast_2d(np.asarray(p, dtype=float)), bucket_pitch,
                             strict)


def _inverse_pose(params: Parameters, p: np.ndarray, bucket_pitch: float,
                  strict: bool) -> Pose:
    x3, y3, z3 = p[:, 0], p[:, 1], p[:, 2]
    l12, l23 = params.chain["l_12"], params.chain["l_23"]
    a, b = _foot(params)
    reach = np.hypot(x3, z3)
    c1, s1 = x3 / reach, -z3 / reach  # theta1 = -atan2(z3, x3): eq. 36, corrected
    d = np.hypot(x3 - a * c1, -z3 - a * s1)  # eq. 34
    r = np.hypot(d, y3 - b)  # eq. 35
    out_of_reach = _check_reach(p, reach - a, r, l12, l23, strict)
    cos_shoulder = (l12**2 + r**2 - l23**2) / (2 * l12 * r)
    sin_shoulder = np.sqrt(1 - cos_shoulder**2)
    sin_rise, cos_rise = (y3 - b) / r, d / r
    cos_elbow = (l12**2 + l23**2 - r**2) / (2 * l12 * l23)
    q = _empty(len(p), 4)
    q[:, 0] = -np.arctan2(z3, x3)
    q[:, 1] = np.arccos(cos_shoulder) + np.arcsin(sin_rise)  # eq. 37
    q[:, 2] = np.arccos(cos_elbow) - np.pi  # eq. 38
    q[:, 3] = bucket_pitch - q[:, 2] - q[:, 1]  # eq. 39
    q[out_of_reach] = np.nan
    q[check_limits(params, q, strict)] = np.nan
    c2 = cos_shoulder * cos_rise - sin_shoulder * sin_rise
    s2 = sin_shoulder * cos_rise + cos_shoulder * sin_rise
    c3, s3 = -cos_elbow, -np.sqrt(1 - cos_elbow**2)  # theta3 in (-pi, 0)
    c23, s23 = c2 * c3 - s2 * s3, s2 * c3 + c2 * s3
    cp, sp = np.cos(bucket_pitch), np.sin(bucket_pitch)
    cos = _columns(c1, c2, c3, cp * c23 + sp * s23)
    sin = _columns(s1, s2, s3, sp * c23 - cp * s23)
    return Pose(q, cos, sin)


def _check_reach(p: np.ndarray, ahead: np.ndarray, r: np.ndarray, l12: float, l23: float,
                 strict: bool) -> np.ndarray:
    """Where point 3 is out of reach (N,); with ``strict``, a ReachError for the first."""
    reasons = (
        (~(ahead > 0), lambda i: "it is not ahead of the boom foot (point 1)"),
        (~(r < l12 + l23), lambda i: f"it is {r[i]:.4f} m from point 1, beyond the "
                                     f"stretched arm's {l12 + l23:.4f} m"),
        (~(r > abs(l12 - l23)), lambda i: f"it is {r[i]:.4f} m from point 1, inside the "
                                          f"folded arm's {abs(l12 - l23):.4f} m"),
    )
    for bad, why in reasons:
        if strict and bad.any():
            i = int(np.argmax(bad))
            raise ReachError(i, f"point 3 at {np.round(p[i], 4).tolist()} m is out of reach: "
                                f"{why(i)}")
    return np.logical_or.reduce([bad for bad, _ in reasons])


def check_limits(params: Parameters, q: np.ndarray, strict: bool) -> np.ndarray:
    """Where a joint is outside its limits (N,); with ``strict``, a ReachError for the first."""
    lower, upper = params.lower_limits, params.upper_limits
    bad = (q < lower) | (q > upper)
    if strict and bad.any():
        i, k = map(int, np.argwhere(bad)[0])
        raise ReachError(
            i, f"{JOINT_NAMES[k]} angle {np.degrees(q[i, k]):.2f} deg is outside "
            f"its limits [{np.degrees(lower[k]):.1f}, {np.degrees(upper[k]):.1f}] deg "
            f"(limits are an assumption of {params.path.name})")
    return bad.any(axis=1)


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
    a, _ = _foot(params)
    c, s = pose.cos, pose.sin
    boom = l12 * c[:, 1], l12 * s[:, 1]
    stick = (l23 * (c[:, 1] * c[:, 2] - s[:, 1] * s[:, 2]),
             l23 * (s[:, 1] * c[:, 2] + c[:, 1] * s[:, 2]))
    return _Arm(c[:, 0], s[:, 0], boom, stick, a + boom[0] + stick[0],
                -boom[1] - stick[1], -stick[1], boom[0] + stick[0], stick[0])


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


def joint_rates(params: Parameters, q: np.ndarray, pd: np.ndarray,
                pdd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint velocities (rad/s) and accelerations (rad/s^2), each (N, 4), from point 3's.

    Exact: qd = J^-1 pd and qdd = J^-1 (pdd - dJ/dt qd), J the Jacobian of point 3 in
    theta1..theta3 (inverted in closed form); the bucket keeps its pitch (eq. 39), so
    qd4 = -qd2 - qd3, likewise qdd4. Raises ReachError where J is singular.
    """
    return pose_rates(params, pose(q), pd, pdd)


def pose_rates(params: Parameters, pose: Pose, pd: np.ndarray, pdd: np.ndarray,
               pitch_rate: np.ndarray | float = 0.0,
               pitch_accel: np.ndarray | float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """``joint_rates`` at a Pose, whose cosines and sines it reuses. The bucket's pitch
    theta2 + theta3 + theta4 may change, at ``pitch_rate`` (rad/s) and ``pitch_accel``
    (rad/s^2); the move operation keeps it still (eq. 39)."""
    q, arm = pose.q, _arm(params, pose)
    det = _planar_det(arm)
    if (bad := (np.abs(det) < 1e-9) | (np.abs(arm.rho) < 1e-9)).any():
        i = int(np.argmax(bad))
        raise ReachError(i, "the arm is singular there (stretched, folded, or point 3 on "
                            "the swing axis)")
    qd = np.empty_like(q)
    qd[:, :3] = _solve(arm, det, pd)
    qd[:, 3] = pitch_rate - qd[:, 1] - qd[:, 2]
    qdd = np.empty_like(q)
    qdd[:, :3] = _solve(arm, det, pdd - _drift(arm, qd))
    qdd[:, 3] = pitch_accel - qdd[:, 1] - qdd[:, 2]
    return qd, qdd


def _rotation_y(angle: np.ndarray) -> np.ndarray:
    c, s, o, i = np.cos(angle), np.sin(angle), np.zeros_like(angle), np.ones_like(angle)
    return np.stack([np.stack([c, o, s], -1), np.stack([o, i, o], -1),
                     np.stack([-s, o, c], -1)], -2)


def _rotation_z(angle: np.ndarray) -> np.ndarray:
    c, s, o, i = np.cos(angle), np.sin(angle), np.zeros_like(angle), np.ones_like(angle)
    return np.stack([np.stack([c, -s, o], -1), np.stack([s, c, o], -1),
                     np.stack([o, o, i], -1)], -2)


def link_poses(params: Parameters, q: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Rotation (N, 3, 3) and origin (N, 3) of frames 1-4 in frame I, by eqs. 1-3.

    Keys are the links: base (frame 1), boom (2), stick (3), bucket (4). Computed with NumPy
    over all samples, independently of Pinocchio.
    """
    q = np.atleast_2d(q)
    a, b = _foot(params)
    r1 = _rotation_y(q[:, 0])
    poses = {"base": (r1, np.zeros((len(q), 3)))}
    origin, phi = r1 @ np.array([a, b, 0.0]), np.zeros(len(q))
    for k, (link, length) in enumerate(
            (("boom", params.chain["l_12"]), ("stick", params.chain["l_23"]),
             ("bucket", None)), start=1):
        phi = phi + q[:, k]
        rotation = r1 @ _rotation_z(phi)
        poses[link] = (rotation, origin)
        if length is not None:
            origin = origin + rotation[:, :, 0] * length
    return poses


def tip_jacobian(params: Parameters, q: np.ndarray) -> np.ndarray:
    """d p4 / d q (N, 3, 4) of the tooth tip (point 4) in frame I (m/rad), NumPy, analytic:
    column k is z_k x (p4 - p_k), z_k joint k's axis and p_k its centre."""
    poses = link_poses(params, q)
    tip = poses["bucket"][1] + poses["bucket"][0][:, :, 0] * params.chain["l_34"]
    swing_axis = np.broadcast_to([0.0, 1.0, 0.0], tip.shape)
    pitch_axis = poses["base"][0][:, :, 2]
    columns = [np.cross(swing_axis, tip)]
    columns += [np.cross(pitch_axis, tip - poses[link][1]) for link in ("boom", "stick", "bucket")]
    return np.stack(columns, axis=-1)


def tip_force_torques(params: Parameters, q: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Generalized force J_tip^T F (N, 4) in N m of a force ``force`` (3,) or (N, 3), in N in
    frame I, applied to the machine at the tooth tip (the soil's reaction when digging)."""
    jac = tip_jacobian(params, np.atleast_2d(q))
    return np.einsum("nik,ni->nk", jac, np.broadcast_to(force, (len(jac), 3)))


def point_positions(model: ExcavatorModel, q: np.ndarray) -> np.ndarray:
    """Points 0-4 in frame I (m), shape (N, 5, 3), through Pinocchio's frame placements."""
    import pinocchio as pin

    q = np.atleast_2d(q)
    ids = [model.model.getFrameId(name) for name in POINT_FRAMES]
    out = np.empty((len(q), len(ids), 3))
    for i, qi in enumerate(q):
        pin.framesForwardKinematics(model.model, model.data, qi)
        out[i] = [model.data.oMf[f].translation for f in ids]
    return out @ WORLD_FROM_PAPER
