"""Cylinder lengths and their Jacobian dl/dq (eqs. 20-29), the bucket's six-bar linkage included."""

from __future__ import annotations

import numpy as np

from excavator.errors import ParameterError, SingularPoseError
from excavator.kinematics.inverse import Pose, pose
from excavator.machine.parameters import JOINT_NAMES, Parameters

__all__ = [
    "CYLINDERS",
    "DEAD_CENTRE_TOLERANCE",
    "check_geometry",
    "cylinder_lengths",
    "pose_lengths",
]


CYLINDERS = JOINT_NAMES
"""Cylinder k acts on joint k: swing, boom, stick, bucket."""


SIX_BAR_OPEN = "the bucket's six-bar linkage cannot close (links B1-H4 and B2-H4 cannot meet)"
DEAD_CENTRE_TOLERANCE = 1e-6
"""|dl/dq| (m/rad) below which a cylinder cannot hold a pose: dead centre or toggle."""


def _triangle(
    a: float, b: float, cos_alpha: np.ndarray, sin_alpha: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Law of cosines: the side opposite angle alpha (m), and its derivative in alpha (m/rad)."""
    length = np.sqrt(a**2 + b**2 - 2 * a * b * cos_alpha)
    return length, a * b * sin_alpha / length


def _angle(pose: Pose, k: int, sign: int, offset: float) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of alpha = sign theta_k + offset, from the pose's cos and sin of theta_k."""
    c, s = pose.cos[:, k], sign * pose.sin[:, k]
    return c * np.cos(offset) - s * np.sin(offset), s * np.cos(offset) + c * np.sin(offset)


def _six_bar(c: dict[str, float], gamma: tuple[np.ndarray, np.ndarray]) -> dict[str, np.ndarray]:
    """The bucket linkage of eqs. 26-29 with derivatives in theta4 by the chain rule.

    ``gamma`` is (cos, sin) of gamma_C (eq. 26: gamma_C = pi - theta4 - (delta_C1 + delta_C2),
    so d gamma_C / d theta4 = -1). Returns the cylinder length ``length`` (m) and ``dl_dq``
    (m/rad); ``closes`` is False where the links B1-H4 and B2-H4 cannot meet (acos of eq. 28
    out of [-1, 1]).
    """
    l3b1, l3b2, e, f, l_c4b1 = (c["l_3B1"], c["l_3B2"], c["l_B1H4"], c["l_B2H4"], c["l_C4B1"])
    cos_gamma, sin_gamma = gamma
    m, dm_dgamma = _triangle(l3b2, l3b1, cos_gamma, sin_gamma)  # eq. 27
    dm = -dm_dgamma
    u = (f**2 - m**2 - e**2) / (2 * m * e)
    du = (-(f**2 - e**2) / (2 * e * m**2) - 1 / (2 * e)) * dm
    w = l3b2 * sin_gamma / m
    dw = l3b2 * (-cos_gamma * m - sin_gamma * dm) / m**2
    closes = np.abs(u) < 1
    u_in = np.where(closes, u, 0.0)
    alpha = np.arccos(u_in) - np.arcsin(w) - c["delta_C3"]  # eq. 28
    dalpha = -du / np.sqrt(1 - u_in**2) - dw / np.sqrt(1 - w**2)
    length, dl_dalpha = _triangle(l_c4b1, e, np.cos(alpha), np.sin(alpha))  # eq. 29
    return {"length": length, "dl_dq": dl_dalpha * dalpha, "closes": closes}


def _swing(params: Parameters, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """The swing cylinder's length (m) and dl/dq (m/rad), eqs. 20-21; NaN where the swing is
    fixed (no swing cylinder: FIXED_SWING)."""
    if params.swing_fixed:
        nan = np.full(len(pose.q), np.nan)
        return nan, nan
    sw = params.cylinders["swing"]
    return _triangle(sw["l_0C1"], sw["l_0H1"], *_angle(pose, 0, 1, sw["delta_BA"]))


def _lengths(params: Parameters, pose: Pose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lengths (N, 4) in m, dl_k/dq_k (N, 4) in m/rad, and where the six-bar closes (N,)."""
    c = params.cylinders
    bm, st, bk = c["boom"], c["stick"], c["bucket"]
    l1, j1 = _swing(params, pose)
    alpha_l = _angle(pose, 1, 1, np.pi / 2 - (bm["delta_L1"] - bm["delta_L2"]))  # eq. 22
    alpha_br = _angle(pose, 2, -1, np.pi - (st["delta_BR1"] + st["delta_BR2"]))  # eq. 24
    l2, j2 = _triangle(bm["l_1H2"], bm["l_1C2"], *alpha_l)  # eq. 23
    l3, j3 = _triangle(st["l_2C3"], st["l_2H3"], *alpha_br)  # eq. 25
    bucket = _six_bar(bk, _angle(pose, 3, -1, np.pi - (bk["delta_C1"] + bk["delta_C2"])))
    length = np.stack([l1, l2, l3, bucket["length"]]).T  # column-wise: see kinematics
    dl_dq = np.stack([j1, j2, -j3, bucket["dl_dq"]]).T
    return length, dl_dq, bucket["closes"]


def _require_assembly(closes: np.ndarray, q: np.ndarray) -> None:
    """SingularPoseError at the first pose where the six-bar cannot close (eq. 28)."""
    if not closes.all():
        i = int(np.argmin(closes))
        raise SingularPoseError(i, f"{SIX_BAR_OPEN} at bucket angle {np.degrees(q[i, 3]):.2f} deg")


def cylinder_lengths(params: Parameters, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pin-to-pin lengths l_k (m) and their derivatives dl_k/dq_k (m/rad), each (N, 4).

    Eqs. 20-29; the derivatives are analytic, through eqs. 26-28 for the six-bar.
    Raises SingularPoseError where the six-bar cannot assemble.
    """
    return pose_lengths(params, pose(q))


def pose_lengths(params: Parameters, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """``cylinder_lengths`` at a Pose, whose cosines and sines it reuses."""
    length, dl_dq, closes = _lengths(params, pose)
    _require_assembly(closes, pose.q)
    return length, dl_dq


def check_geometry(params: Parameters, samples: int = 2001) -> None:
    """Raise ParameterError unless every cylinder can act over its joint's whole range.

    Over the joint limits, the six-bar must close (eq. 28), no cylinder may pass a dead
    centre (dl/dq must keep one sign, away from zero), and each stroke must meet the lengths
    its pins reach.
    """
    s = np.linspace(0.0, 1.0, samples)[:, None]
    q = params.lower_limits + s * (params.upper_limits - params.lower_limits)
    length, dl_dq, closes = _lengths(params, pose(q))
    where = f"{params.path}: "
    try:
        _require_assembly(closes, q)
    except SingularPoseError as error:
        raise ParameterError(
            f"{where}cylinders.bucket: {error.reason}, inside limits.bucket"
        ) from None
    for k, name in enumerate(CYLINDERS):
        if name not in params.cylinders:
            continue
        sign = np.sign(dl_dq[:, k])
        bad = (sign != sign[0]) | (np.abs(dl_dq[:, k]) < DEAD_CENTRE_TOLERANCE)
        if bad.any():
            i = int(np.argmax(bad))
            raise ParameterError(
                f"{where}cylinders.{name}: dead centre at {name} angle "
                f"{np.degrees(q[i, k]):.2f} deg, inside limits.{name}"
            )
        _check_stroke(params.cylinders[name], length[:, k], f"{where}cylinders.{name}", name)


def _check_stroke(cylinder: dict[str, float], length: np.ndarray, where: str, name: str) -> None:
    """ParameterError unless the stroke [min_length, max_length] meets the lengths (m) that
    the pins give over the joint's limits: else no pose within them can be reached."""
    low, high = float(length.min()), float(length.max())
    if cylinder["max_length"] < low or cylinder["min_length"] > high:
        raise ParameterError(
            f"{where}: its stroke {cylinder['min_length']:.4g}-{cylinder['max_length']:.4g} m "
            f"is out of the pins' reach, {low:.4g}-{high:.4g} m over limits.{name}"
        )
