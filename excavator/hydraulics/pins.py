"""Pin points of the cylinders and the six-bar in frame I (m), for drawing and for checking
the closed forms: the distance between a cylinder's pins is its length of eqs. 20-29.

Eqs. 20-29 fix only the angle between the sides of each triangle; where each side lies on
its body is the parameter file's ``drawing`` section (an assumption, drawing only).
"""

from __future__ import annotations

import numpy as np

from excavator.kinematics.frames import link_poses
from excavator.machine.parameters import Parameters

__all__ = ["local_pins", "pin_points"]


def _dir(angle: np.ndarray | float) -> np.ndarray:
    """Unit vectors (..., 3) in a link's xy plane at ``angle`` from its x axis."""
    angle = np.asarray(angle, dtype=float)
    return np.stack([np.cos(angle), np.sin(angle), np.zeros_like(angle)], axis=-1)


def _azimuth(angle: float) -> np.ndarray:
    """Unit vector in the horizontal xz plane at ``angle`` about y from x (towards -z)."""
    return np.array([np.cos(angle), 0.0, -np.sin(angle)])


def local_pins(params: Parameters, q: np.ndarray) -> dict[str, tuple[str, np.ndarray]]:
    """Each pin point as (link it is fixed to, position (N, 3) in that link's frame); a
    fixed swing (no swing cylinder) has no C1 and H1."""
    n, c = len(q), params.cylinders
    ones = np.ones((n, 1))
    bm, st, bk = c["boom"], c["stick"], c["bucket"]
    chain = params.chain
    foot = chain["l_01"] * _dir(chain["delta_L3"])
    boom_h2, stick_c3 = bm["delta_L2"], np.pi - st["delta_BR1"]  # the deltas as drawn
    psi_c2 = boom_h2 - np.pi / 2 + bm["delta_L1"] - bm["delta_L2"]  # eq. 22
    phi_h3 = stick_c3 - np.pi + st["delta_BR1"] + st["delta_BR2"]  # eq. 24
    boom_tip = np.array([chain["l_12"], 0.0, 0.0])
    tip = np.array([chain["l_23"], 0.0, 0.0])
    b1 = tip + bk["l_3B1"] * _dir(np.pi - bk["delta_C1"])  # eq. 26: B1 on the stick
    c4 = b1 + bk["l_C4B1"] * _dir(np.pi - bk["delta_C1"] - bk["delta_C3"])  # eq. 28
    b2_stick = tip + bk["l_3B2"] * _dir(q[:, 3] + bk["delta_C2"])  # B2 in the stick frame
    h4 = _h4(b1, b2_stick, bk["l_B1H4"], bk["l_B2H4"])
    return {
        **_swing_pins(params, ones),
        "C2": ("base", ones * (foot + bm["l_1C2"] * _dir(psi_c2))),
        "H2": ("boom", ones * (bm["l_1H2"] * _dir(boom_h2))),
        "C3": ("boom", ones * (boom_tip + st["l_2C3"] * _dir(stick_c3))),
        "H3": ("stick", ones * (st["l_2H3"] * _dir(phi_h3))),
        "C4": ("stick", ones * c4),
        "B1": ("stick", ones * b1),
        "H4": ("stick", h4),
        "B2": ("bucket", ones * (bk["l_3B2"] * _dir(bk["delta_C2"]))),
    }


def _swing_pins(params: Parameters, ones: np.ndarray) -> dict[str, tuple[str, np.ndarray]]:
    """The swing cylinder's pins, C1 on the house and H1 on the bracket (none if fixed)."""
    if params.swing_fixed:
        return {}
    sw, azimuth_h1 = params.cylinders["swing"], params.drawing["swing_H1"]
    azimuth_c1 = azimuth_h1 - sw["delta_BA"]  # eq. 20: angle C1-0-H1 = theta1 + delta_BA
    return {
        "C1": ("inertial", ones * (sw["l_0C1"] * _azimuth(azimuth_c1))),
        "H1": ("base", ones * (sw["l_0H1"] * _azimuth(azimuth_h1))),
    }


def _h4(b1: np.ndarray, b2: np.ndarray, e: float, f: float) -> np.ndarray:
    """Joint H4 of the six-bar from B1 and B2 (stick frame): where circles of radii e, f meet.

    H4 is taken counter-clockwise of B1->B2 seen from B1, on the cylinder's side of the stick
    (the assembly mode of eq. 28).
    """
    chord = b2 - b1
    m = np.linalg.norm(chord, axis=-1)
    angle = np.arctan2(chord[:, 1], chord[:, 0]) + np.arccos(
        np.clip((m**2 + e**2 - f**2) / (2 * m * e), -1.0, 1.0)
    )
    return b1 + e * _dir(angle)


def pin_points(params: Parameters, q: np.ndarray) -> dict[str, np.ndarray]:
    """3-D positions (N, 3) in frame I (m) of every cylinder's two pins and the six-bar joints.

    Cylinder k runs from C_k (its cap end) to H_k (its rod end); the six-bar adds B1 (link on
    the stick), B2 (link on the bucket) and H4 (where the links meet the bucket cylinder's rod).
    Placement on the bodies is an assumption for drawing (``drawing`` in the parameter file);
    for every placement |C_k H_k| equals the length of eqs. 20-29.
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    poses = link_poses(params, q)
    poses["inertial"] = (np.broadcast_to(np.eye(3), (len(q), 3, 3)), np.zeros((len(q), 3)))
    out = {}
    for name, (link, local) in local_pins(params, q).items():
        rotation, origin = poses[link]
        out[name] = origin + np.einsum("nij,nj->ni", rotation, local)
    return out
