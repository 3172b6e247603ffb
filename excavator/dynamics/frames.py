"""The paper's points through Pinocchio's frame placements."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from excavator.dynamics.model import ExcavatorModel

from excavator.kinematics.frames import POINT_FRAMES, WORLD_FROM_PAPER

__all__ = ["point_positions"]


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
