"""A figure-of-eight of eq. 33's form fitted to a machine the paper's move does not fit
(``excavator fit-move``): not the paper's path, a way to run its form on another machine."""

from __future__ import annotations

from typing import Any

import numpy as np

from excavator.kinematics.inverse import inverse_pose
from excavator.kinematics.path import AMPLITUDE, CENTRE, MOVE_PERIOD, move_path
from excavator.machine.parameters import Parameters

__all__ = ["FIT_STEPS", "PAPER_ARM", "fitted_move"]


PAPER_ARM = 2.07 + 1.05
"""m: the paper machine's boom and stick, l_12 + l_23 (Table 1), to which eq. 33's
figure-of-eight is sized."""


def fitted_move(params: Parameters, samples: int = 301) -> dict[str, Any] | None:
    """A figure-of-eight of eq. 33's form for another machine: the paper's centre and
    amplitude scaled by its arm (l_12 + l_23) against the paper's; where that does not fit,
    the centre on a grid about it and the amplitude halved, until every one of ``samples``
    over a period is within reach and the joint limits with the bucket level (eq. 39). The
    largest amplitude wins, then the centre nearest the scaled paper's. None where nothing
    fits. Not the paper's path: a way to run the move's form on a machine it does not fit."""
    scale = (params.chain["l_12"] + params.chain["l_23"]) / PAPER_ARM
    t = np.linspace(0.0, MOVE_PERIOD, samples)
    paper = np.array(CENTRE) * scale
    offsets = [(0.0, 0.0)] + [
        (dx, dy) for dx in FIT_STEPS for dy in FIT_STEPS if (dx, dy) != (0.0, 0.0)
    ]
    best: tuple[float, float, dict[str, Any]] | None = None
    for dx, dy in offsets:
        centre = paper + scale * np.array([dx, dy])
        amplitude = AMPLITUDE * scale
        for _ in range(8):
            move = {"centre": [float(c) for c in centre], "amplitude": amplitude}
            move["side"] = params.swing_fixed
            if np.isfinite(inverse_pose(params, move_path(t, move).p, strict=False).q).all():
                key = (-amplitude, float(np.hypot(dx, dy)))
                if best is None or key < best[:2]:
                    best = (*key, move)
                break
            amplitude /= 2
        if best is not None and best[0] == -AMPLITUDE * scale:
            break  # the full amplitude fits: nothing beats it
    return None if best is None else best[2]


FIT_STEPS = (-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6)
"""m at the paper's scale: the offsets of the centres tried about the scaled paper's."""
