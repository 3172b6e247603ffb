"""Hydraulic lift capacity at the bucket pin, ISO 10567 style."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from excavator.analysis.envelope import static_forces
from excavator.dynamics.model import ExcavatorModel
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.hydraulics.forces import relief_force_limits
from excavator.kinematics.inverse import inverse_kinematics, reachable
from excavator.kinematics.path import BUCKET_PITCH
from excavator.kinematics.rates import point3_jacobian

__all__ = ["CHART_HEIGHTS", "CHART_REACHES", "LiftChart", "lift_chart"]

CHART_REACHES = np.arange(1.0, 3.01, 0.25)
"""Reaches (m) of the bucket pin from the swing axis in ``excavator lift-chart``: 1 to 3 m."""
CHART_HEIGHTS = np.arange(2.0, -1.51, -0.25)
"""Heights (m) of the bucket pin above the swing pin in ``excavator lift-chart``, top down."""


@dataclass(frozen=True)
class LiftChart(Frozen):
    """Hydraulic lift capacity (kg) at a grid of bucket-pin positions in the vertical plane
    ahead of the machine: ``capacity[i, j]`` at ``height[i]``, ``reach[j]`` (m, from the swing
    axis and the swing pin's height); nan where the pin cannot go. ``limit[i, j]`` names the
    cylinder that limits it."""

    reach: np.ndarray
    height: np.ndarray
    capacity: np.ndarray
    limit: np.ndarray


def lift_chart(model: ExcavatorModel, reach: np.ndarray, height: np.ndarray) -> LiftChart:
    """The largest load hanging from the bucket pin (point 3) that the boom and stick
    cylinders hold at relief pressure, pushing (cap side) or pulling (rod side), with the
    bucket level as in the move (BUCKET_PITCH, eq. 39).

    A load m adds m g dy3/dq to the holding torques, so each cylinder's force is
    F = F_0 + m F_1: linear in m, and the capacity is the largest m within
    -p A_ann <= F <= p A_cap for both cylinders. ``model`` should carry no payload.
    """
    params = model.params
    rr, hh = np.meshgrid(reach, height)
    points = np.column_stack([rr.ravel(), hh.ravel(), np.zeros(rr.size)])
    capacity = np.full(rr.size, np.nan)
    limit = np.full(rr.size, "", dtype=object)
    inside = reachable(params, points, BUCKET_PITCH)
    if inside.any():
        q = inverse_kinematics(params, points[inside], BUCKET_PITCH)
        held, dl_dq = static_forces(model, q)
        per_kg = params.gravity * point3_jacobian(params, q)[:, 1, :] / dl_dq[:, :3]
        pull, push = relief_force_limits(params)
        mass = np.full((len(q), 2), np.inf)
        for column, k in enumerate((1, 2)):  # boom, stick
            bound = np.where(per_kg[:, k] > 0, push[k], pull[k])
            with np.errstate(divide="ignore"):
                mass[:, column] = np.where(
                    per_kg[:, k] != 0, (bound - held[:, k]) / per_kg[:, k], np.inf
                )
        capacity[inside] = np.maximum(mass.min(axis=1), 0.0)
        limit[inside] = np.where(mass[:, 0] <= mass[:, 1], CYLINDERS[1], CYLINDERS[2])
    return LiftChart(
        np.asarray(reach), np.asarray(height), capacity.reshape(rr.shape), limit.reshape(rr.shape)
    )
