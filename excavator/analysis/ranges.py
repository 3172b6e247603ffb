"""The working ranges a maker's data sheet gives, from the joint limits, the pins and the
ground: the maximum reach, the maximum reach at ground level, the maximum digging depth and
the maximum dump height.

Each is a search of the tooth tip (point 4) over the side view at zero swing (x forward, y
up, eqs. 1-3), within the joint limits of the parameter file:

- maximum reach: the tip's farthest horizontal distance ahead;
- maximum reach at ground level: the farthest with the tip on the ground;
- maximum digging depth: the tip's lowest point below the ground;
- maximum dump height: the tip's highest point with the bucket hanging from its pin, the tip
  at or below the bucket pin (point 3), as a bucket must point to empty.

Distances are from the slew axis where the file has a ``whole_machine`` (which places point 0
on the house), else from the boom foot pin (point 1), and say which. The definitions are ours,
after the figures catalogues print; no standard's text could be read from this machine. A
grid over the limits finds each extreme's neighbourhood and a bounded local search (SLSQP,
scipy) refines it; the tests hold it to a brute-force search.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from excavator.errors import ExcavatorError
from excavator.kinematics.frames import link_poses
from excavator.kinematics.inverse import boom_foot
from excavator.machine.parameters import Parameters

__all__ = ["RANGE_NAMES", "WorkingRanges", "ground_height", "working_ranges"]

RANGE_NAMES = {
    "reach": "maximum reach",
    "reach_at_ground": "maximum reach at ground level",
    "dig_depth": "maximum digging depth",
    "dump_height": "maximum dump height",
}
"""Each working range's name on a data sheet, in the report's order."""

GRID = 41
"""Angles per joint of the grid that seeds the local searches."""
SEEDS = 4
"""Local searches per extreme, from the grid's best poses."""


@dataclass(frozen=True)
class WorkingRanges:
    """The working ranges (m) and the poses (rad, q1..q4) that reach them; ``origin`` is what
    the distances are measured from: "slew axis" or "boom foot"; ``ground`` the ground's
    height (m) above point 1, the boom foot."""

    reach: float
    reach_at_ground: float
    dig_depth: float
    dump_height: float
    poses: dict[str, np.ndarray]
    origin: str
    ground: float

    def __repr__(self) -> str:
        return (
            f"WorkingRanges(reach {self.reach:.3f} m, at ground {self.reach_at_ground:.3f} m, "
            f"dig depth {self.dig_depth:.3f} m, dump height {self.dump_height:.3f} m, from the "
            f"{self.origin})"
        )


def ground_height(params: Parameters) -> float:
    """The ground's height (m) relative to the boom foot pin (point 1): the file's ``ground``,
    else what its ``whole_machine`` places (point 0's height and point 1 above it, eq. 34)."""
    if params.ground is not None:
        return params.ground
    if params.whole_machine is None:
        raise ExcavatorError(
            f"{params.path.name}: has neither ground nor whole_machine: the working ranges need "
            "the ground's height (ground: the ground's height relative to the boom foot, m)"
        )
    return -(params.whole_machine["swing_pin"][1] + boom_foot(params)[1])


def tip(params: Parameters, q: np.ndarray) -> np.ndarray:
    """The tooth tip (N, 2) in the side view, x forward and y up, from point 1 (m)."""
    rotation, origin = link_poses(params, q)["bucket"]
    point = origin + rotation[:, :, 0] * params.chain["l_34"]
    return point[:, :2] - np.array(boom_foot(params))


def working_ranges(params: Parameters) -> WorkingRanges:
    """The working ranges of the machine (module docstring)."""
    ground = ground_height(params)
    lower, upper = params.lower_limits[1:], params.upper_limits[1:]
    if params.whole_machine is not None:
        shift = params.whole_machine["swing_pin"][0] + boom_foot(params)[0]
        origin = "slew axis"
    else:
        shift, origin = 0.0, "boom foot"

    def at(x: np.ndarray) -> np.ndarray:
        return tip(params, np.concatenate([np.zeros((len(x), 1)), x], axis=1))

    grid = np.stack(
        np.meshgrid(*(np.linspace(lo, hi, GRID) for lo, hi in zip(lower, upper, strict=True))),
        axis=-1,
    ).reshape(-1, 3)
    points = at(grid)
    near = np.abs(points[:, 1] - ground) <= np.ptp(points[:, 1]) / GRID
    search = _Search(at, grid, lower, upper)

    def hanging(x: np.ndarray) -> np.ndarray:
        """How far (m) the tip is below the bucket pin: the bucket can empty where >= 0."""
        return params.chain["l_34"] * -np.sin(np.atleast_2d(x).sum(axis=1))

    found = {
        "reach": search.best(lambda p: -p[0], -points[:, 0]),
        "reach_at_ground": search.best(
            lambda p: -p[0], np.where(near, -points[:, 0], np.inf), ground=ground, what="the ground"
        ),
        "dig_depth": search.best(lambda p: p[1], points[:, 1]),
        "dump_height": search.best(
            lambda p: -p[1],
            np.where(hanging(grid) >= 0, -points[:, 1], np.inf),
            hanging,
            what="a pose with the bucket hanging from its pin",
        ),
    }
    tips = {name: at(x[None])[0] for name, x in found.items()}
    return WorkingRanges(
        reach=float(tips["reach"][0] + shift),
        reach_at_ground=float(tips["reach_at_ground"][0] + shift),
        dig_depth=float(ground - tips["dig_depth"][1]),
        dump_height=float(tips["dump_height"][1] - ground),
        poses={name: np.concatenate([[0.0], x]) for name, x in found.items()},
        origin=origin,
        ground=float(ground),
    )


class _Search:
    """Local searches (SLSQP within the joint limits) of the tip's extremes, seeded by the
    grid's best poses."""

    def __init__(
        self,
        at: Callable[[np.ndarray], np.ndarray],
        grid: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
    ) -> None:
        self.at, self.grid, self.bounds = at, grid, list(zip(lower, upper, strict=True))

    def best(
        self,
        objective: Callable[[np.ndarray], float],
        scores: np.ndarray,
        above: Callable[[np.ndarray], np.ndarray] | None = None,
        ground: float | None = None,
        what: str = "",
    ) -> np.ndarray:
        """The pose (boom, stick, bucket; rad) minimising ``objective`` of the tip, from the
        grid's SEEDS best ``scores``, where given: ``above(pose) >= 0``, the tip on
        ``ground``; ``what`` the constraints mean, for the error where none is met."""

        def point(x: np.ndarray) -> np.ndarray:
            return self.at(x[None])[0]

        constraints = []
        if ground is not None:
            constraints.append({"type": "eq", "fun": lambda x: point(x)[1] - ground})
        if above is not None:
            constraints.append({"type": "ineq", "fun": lambda x: float(above(x)[0])})
        lower, upper = np.array(self.bounds).T
        kept = []
        for start in self.grid[np.argsort(scores)[:SEEDS]]:
            result = scipy.optimize.minimize(
                lambda x: objective(point(x)),
                start,
                method="SLSQP",
                bounds=self.bounds,
                constraints=constraints,
                options={"ftol": 1e-12, "maxiter": 200},
            )
            x = np.clip(result.x, lower, upper)
            held = above is None or float(above(x)[0]) >= -1e-9
            if held and (ground is None or abs(point(x)[1] - ground) < 1e-9):
                kept.append(x)
        if not kept:
            raise ExcavatorError(f"the tooth tip cannot reach {what} within the joint limits")
        return min(kept, key=lambda x: objective(point(x)))
