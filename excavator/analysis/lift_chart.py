"""Rated lift charts by ISO 10567: the lower of 75 % of the static tipping load and 87 % of
the hydraulic lift capacity, at the arm nose (bucket) pin, without the bucket.

The chart's grid is the maker's: radius of the bucket pin from the slew axis across, its
height above the ground down. Each of the three cases of ``TIPPING_CASES`` (over the front
with the blade down and up, over the side) has its own tipping loads; the hydraulic capacity
is the same in all three, since the arm's pose is. Makers' notes on the rule (the Kubota U25
and Cat manuals' lifting-capacity pages): "75 % of the static tipping load or 87 % of the
hydraulic lifting capacity", "lift point: stick nose without bucket".
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from excavator.analysis.envelope import static_forces
from excavator.analysis.stability import TIPPING_CASES, tipping_loads
from excavator.dynamics.model import ExcavatorModel
from excavator.errors import ExcavatorError
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.hydraulics.forces import relief_force_limits
from excavator.kinematics.inverse import inverse_pose
from excavator.kinematics.path import BUCKET_PITCH
from excavator.kinematics.rates import point3_jacobian
from excavator.machine.parameters import require_hydraulic

__all__ = [
    "CHART_HEIGHTS",
    "CHART_RADII",
    "HYDRAULIC_SHARE",
    "TIPPING_SHARE",
    "LiftChart",
    "hydraulic_capacity",
    "lift_chart",
    "without_bucket",
]

CHART_RADII = np.arange(1.5, 3.51, 0.5)
"""Radii (m) of the bucket pin from the slew axis in ``excavator lift-chart``: 1.5 to 3.5 m."""
CHART_HEIGHTS = np.arange(2.5, -1.01, -0.5)
"""Heights (m) of the bucket pin above the ground in ``excavator lift-chart``, top down."""
TIPPING_SHARE = 0.75
"""ISO 10567: the rated load is at most 75 % of the static tipping load."""
HYDRAULIC_SHARE = 0.87
"""ISO 10567: the rated load is at most 87 % of the hydraulic lift capacity."""


@dataclass(frozen=True, repr=False)
class LiftChart(Frozen):
    """Rated loads (kg) at a grid of bucket-pin positions: ``radius`` (R,) from the slew
    axis and ``height`` (H,) above the ground, m. For each case of ``cases`` (C,):
    ``tipping[c, i, j]`` the static tipping load and ``rated[c, i, j]`` the rated load, at
    ``height[i]``, ``radius[j]``; ``hydraulic[i, j]`` the hydraulic capacity and
    ``cylinder[i, j]`` the cylinder that limits it. ``limit[c, i, j]`` is "hydraulic" where
    87 % of the hydraulic capacity is the lower (a maker's asterisk), else "tipping". All are
    nan (limit "") where the pin cannot go."""

    radius: np.ndarray
    height: np.ndarray
    cases: tuple[str, ...]
    tipping: np.ndarray
    hydraulic: np.ndarray
    cylinder: np.ndarray
    rated: np.ndarray
    limit: np.ndarray


def without_bucket(arm: ExcavatorModel) -> ExcavatorModel:
    """The arm with its bucket (and payload) taken off: the bucket body massless and its
    joint unlimited, as ISO 10567 rates the arm nose pin."""
    model = pin.Model(arm.model)
    model.inertias[model.getJointId("bucket")] = pin.Inertia.Zero()
    params = arm.params
    limits = {**params.limits, "bucket": (-math.inf, math.inf)}
    return dataclasses.replace(
        arm,
        params=dataclasses.replace(params, limits=limits),
        payload_mass=0.0,
        model=model,
        data=model.createData(),
        _pool=None,
    )


def hydraulic_capacity(arm: ExcavatorModel, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The largest load (kg) hanging from the bucket pin (point 3) that the boom and stick
    cylinders hold at relief pressure, pushing (cap side) or pulling (rod side), at poses
    ``q`` (N, 4) of ``arm``; and the name of the cylinder that limits it (N,).

    A load m adds m g dy3/dq to the holding torques, so each cylinder's force is
    F = F_0 + m F_1: linear in m, and the capacity is the largest m within
    -p A_ann <= F <= p A_cap for both cylinders.
    """
    params = arm.params
    require_hydraulic(params, "a lift chart's hydraulic capacity")
    held, dl_dq = static_forces(arm, q)
    per_kg = params.gravity * point3_jacobian(params, q)[:, 1, :] / dl_dq[:, :3]
    pull, push = relief_force_limits(params)
    mass = np.full((len(q), 2), np.inf)
    for column, k in enumerate((1, 2)):  # boom, stick
        bound = np.where(per_kg[:, k] > 0, push[k], pull[k])
        with np.errstate(divide="ignore"):
            mass[:, column] = np.where(
                per_kg[:, k] != 0, (bound - held[:, k]) / per_kg[:, k], np.inf
            )
    limit = np.where(mass[:, 0] <= mass[:, 1], CYLINDERS[1], CYLINDERS[2]).astype(object)
    return np.maximum(mass.min(axis=1), 0.0), limit


def lift_chart(
    arm: ExcavatorModel, radius: np.ndarray = CHART_RADII, height: np.ndarray = CHART_HEIGHTS
) -> LiftChart:
    """The rated lift chart of ISO 10567 over ``radius`` x ``height`` (m) for the three
    cases of TIPPING_CASES, the house slewed and the arm straight ahead of it (theta1 = 0).
    ``arm`` is any model of the machine: its bucket and payload are taken off."""
    if arm.params.whole_machine is None:
        raise ExcavatorError(
            f"{arm.params.path.name} has no whole_machine section: a rated lift chart "
            "needs the undercarriage, house and counterweight for its tipping loads"
        )
    bare = without_bucket(arm)
    x0, y0 = arm.params.whole_machine["swing_pin"]
    rr, hh = np.meshgrid(np.asarray(radius, float), np.asarray(height, float))
    points = np.column_stack([rr.ravel() - x0, hh.ravel() - y0, np.zeros(rr.size)])
    q = inverse_pose(bare.params, points, BUCKET_PITCH, strict=False).q
    inside = ~np.isnan(q).any(axis=1)
    shape = (len(TIPPING_CASES), *rr.shape)
    tipping, hydraulic = np.full(shape, np.nan), np.full(rr.size, np.nan)
    cylinder = np.full(rr.size, "", dtype=object)
    if inside.any():
        hydraulic[inside], cylinder[inside] = hydraulic_capacity(bare, q[inside])
        for c, case in enumerate(TIPPING_CASES):
            flat = np.full(rr.size, np.nan)
            flat[inside] = tipping_loads(case, arm, q[inside])
            tipping[c] = flat.reshape(rr.shape)
    hydraulic = hydraulic.reshape(rr.shape)
    rated = np.minimum(TIPPING_SHARE * tipping, HYDRAULIC_SHARE * hydraulic)
    limit = np.where(
        np.isnan(rated),
        "",
        np.where(HYDRAULIC_SHARE * hydraulic < TIPPING_SHARE * tipping, "hydraulic", "tipping"),
    ).astype(object)
    return LiftChart(
        rr[0].copy(),
        hh[:, 0].copy(),
        tuple(case.name for case in TIPPING_CASES),
        tipping,
        hydraulic,
        cylinder.reshape(rr.shape),
        rated,
        limit,
    )
