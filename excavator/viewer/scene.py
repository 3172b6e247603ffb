"""The scene of an operation, computed with NumPy: world transforms and colours of simple
solids per frame, which meshcat only draws.

What the scene shows: the four bodies as the URDF's visuals (machine yellow), the payload
heaped in the bucket, each cylinder as a barrel from its cap pin C_k and a rod to its rod pin
H_k, the six-bar links B1-H4 and B2-H4, the path of point 3, a ground grid, and a side view.
Each barrel's colour shows its force: red pushes, blue pulls, and the colour's strength is
|F| over that cylinder's peak |F| in the operation (grey at zero force). The world is z-up
(REP 103): frame I of the paper hangs under it by ``WORLD_FROM_PAPER``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from excavator.analysis.operation import Operation
from excavator.dynamics.model import ExcavatorModel
from excavator.errors import ExcavatorError
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.hydraulics.pins import pin_points
from excavator.kinematics.frames import WORLD_FROM_PAPER, link_poses

__all__ = [
    "BARREL_RADIUS",
    "BYTES_PER_FRAME",
    "CAMERA_OFFSET",
    "CAMERA_TARGET",
    "GROUND_BELOW_SWING_PIN",
    "LINK_COLOUR",
    "LINK_ENDS",
    "LINK_RADIUS",
    "MAX_SPEED",
    "PATH_COLOUR",
    "PULL_COLOUR",
    "PUSH_COLOUR",
    "ROD_COLOUR",
    "ROD_RADIUS",
    "ROOT",
    "ZERO_FORCE_COLOUR",
    "Scene",
    "Solid",
    "along",
    "build_scene",
    "force_colours",
    "ground_height",
    "pressure_colours",
]


BYTES_PER_FRAME = 65536
"""Memory (bytes) one frame of a playback takes, its recorded commands included: an
estimate, rounded up (the 301-frame page is 1.7 MB)."""


MAX_SPEED = 1e3
"""Fastest playback, as a multiple of real time."""


PUSH_COLOUR = np.array([0.86, 0.08, 0.06])
"""Barrel colour at a cylinder's peak push."""


PULL_COLOUR = np.array([0.05, 0.30, 0.95])
"""Barrel colour at a cylinder's peak pull."""


ZERO_FORCE_COLOUR = np.array([0.62, 0.62, 0.64])


ROD_COLOUR = np.array([0.82, 0.84, 0.86])


LINK_COLOUR = np.array([0.30, 0.30, 0.32])


PATH_COLOUR = 0x1E8C3C


GROUND_BELOW_SWING_PIN = 0.9
"""Height (m) of the swing pin (point 0) above the ground where the parameter file has no
``whole_machine`` section (which gives it): drawing only, not in the paper."""


BARREL_RADIUS, ROD_RADIUS, LINK_RADIUS = 0.045, 0.022, 0.018


CAMERA_TARGET = np.array([1.2, 0.0, 0.1])
"""World point (m) the camera looks at: the arm's middle. meshcat draws the machine shifted
by minus it, since its camera always looks at the origin."""


CAMERA_OFFSET = np.array([0.0, -3.7, 0.7])
"""Camera position (m) from the target: from the machine's left side, a little above."""


ROOT = "excavator"


LINK_ENDS = (("link_B1H4", "B1", "H4"), ("link_B2H4", "B2", "H4"))


@dataclass(frozen=True, repr=False)
class Solid(Frozen):
    """One drawn solid: a box (size = lengths x, y, z) or a cylinder along its y axis
    (size = height, radius), in metres, with world transforms (N, 4, 4) per frame and
    colours (N, 3) per frame (RGB in 0..1); ``scales`` (N, 3), where given, stretch it along
    its own axes per frame (meshcat's animations carry no scale in their transforms)."""

    path: str
    shape: str
    size: tuple[float, ...]
    transforms: np.ndarray
    colours: np.ndarray
    scales: np.ndarray | None = None


@dataclass(frozen=True, repr=False)
class Scene(Frozen):
    """Everything drawn, frame by frame at times ``t`` (s); ``path`` (M, 3) world points;
    ``ground`` the ground's height in the world (m)."""

    t: np.ndarray
    solids: list[Solid]
    path: np.ndarray
    ground: float = -GROUND_BELOW_SWING_PIN


def _body_solids(model: ExcavatorModel, q: np.ndarray) -> list[Solid]:
    geometry = pin.buildGeomFromUrdfString(model.model, model.urdf, pin.GeometryType.VISUAL)
    data = geometry.createData()
    frames = np.empty((len(q), geometry.ngeoms, 4, 4))
    for i, qi in enumerate(q):
        pin.forwardKinematics(model.model, model.data, qi)
        pin.updateGeometryPlacements(model.model, model.data, geometry, data)
        frames[i] = [placement.homogeneous for placement in data.oMg]
    solids = []
    for k, obj in enumerate(geometry.geometryObjects):
        size = tuple(2.0 * float(h) for h in obj.geometry.halfSide)
        colour = np.broadcast_to(np.asarray(obj.meshColor[:3], dtype=float), (len(q), 3))
        solids.append(Solid(f"bodies/{obj.name}", "box", size, frames[:, k], colour))
    return solids


def along(start: np.ndarray, end: np.ndarray, offset: float | np.ndarray) -> np.ndarray:
    """Transforms (N, 4, 4) whose y axis runs from start to end, origin at start + offset u
    (``offset`` in m, one for all or (N,))."""
    u = end - start
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    helper = np.where(np.abs(u[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
    x = np.cross(u, helper)
    x /= np.linalg.norm(x, axis=-1, keepdims=True)
    out = np.zeros((len(u), 4, 4))
    out[:, :3, 0], out[:, :3, 1], out[:, :3, 2] = x, u, np.cross(x, u)
    out[:, :3, 3] = start + np.asarray(offset)[..., None] * u
    out[:, 3, 3] = 1.0
    return out


def force_colours(force: np.ndarray) -> np.ndarray:
    """Barrel colours (N, 4, 3): grey at zero force, to PUSH_COLOUR or PULL_COLOUR at the
    cylinder's peak |F| over the operation; strength |F| / peak |F|."""
    peak = np.abs(force).max(axis=0)
    share = np.abs(force) / np.where(peak > 0, peak, 1.0)
    hue = np.where(force[..., None] >= 0, PUSH_COLOUR, PULL_COLOUR)
    return ZERO_FORCE_COLOUR + share[..., None] * (hue - ZERO_FORCE_COLOUR)


def pressure_colours(p_a: np.ndarray, p_b: np.ndarray, scale: float) -> np.ndarray:
    """Barrel colours (N, 4, 3) by chamber pressure (Pa, (N, 4) each side): PUSH_COLOUR where
    the cap side's is the higher, PULL_COLOUR where the rod side's is; strength, the higher
    pressure over ``scale`` (the main relief), at most 1."""
    higher = np.maximum(p_a, p_b)
    share = np.clip(higher / scale, 0.0, 1.0)
    hue = np.where((p_a >= p_b)[..., None], PUSH_COLOUR, PULL_COLOUR)
    return ZERO_FORCE_COLOUR + share[..., None] * (hue - ZERO_FORCE_COLOUR)


def _cylinder_solids(
    model: ExcavatorModel, op: Operation, colours: np.ndarray | None = None
) -> list[Solid]:
    pins = {k: v @ WORLD_FROM_PAPER.T for k, v in pin_points(model.params, op.q).items()}
    colours = force_colours(op.force) if colours is None else colours
    n, solids = len(op.t), []
    for k, name in enumerate(CYLINDERS):
        if f"C{k + 1}" not in pins:
            continue  # a fixed swing has no cylinder
        cap, rod_end = pins[f"C{k + 1}"], pins[f"H{k + 1}"]
        lengths = op.length[:, k]
        part = min(lengths.min(), 0.55 * lengths.max())  # barrel = rod: overlap at full stroke
        solids.append(
            Solid(
                f"cylinders/{name}/barrel",
                "cylinder",
                (part, BARREL_RADIUS),
                along(cap, rod_end, part / 2),
                colours[:, k],
            )
        )
        solids.append(
            Solid(
                f"cylinders/{name}/rod",
                "cylinder",
                (part, ROD_RADIUS),
                along(cap, rod_end, lengths - part / 2),
                np.broadcast_to(ROD_COLOUR, (n, 3)),
            )
        )
    for path, a, b in LINK_ENDS:
        length = float(np.linalg.norm(pins[b][0] - pins[a][0]))
        solids.append(
            Solid(
                f"linkage/{path}",
                "cylinder",
                (length, LINK_RADIUS),
                along(pins[a], pins[b], length / 2),
                np.broadcast_to(LINK_COLOUR, (n, 3)),
            )
        )
    return solids


def build_scene(model: ExcavatorModel, op: Operation, colours: np.ndarray | None = None) -> Scene:
    """The drawn scene of ``op``: bodies, cylinders coloured by force (or by ``colours``,
    (N, 4, 3), such as ``pressure_colours``), six-bar, path."""
    point3 = link_poses(model.params, op.q)["bucket"][1] @ WORLD_FROM_PAPER.T
    solids = _body_solids(model, op.q) + _cylinder_solids(model, op, colours)
    return Scene(op.t, solids, point3, ground_height(model))


def ground_height(model: ExcavatorModel) -> float:
    """The ground's height in the world (m): below the swing pin by the file's
    ``whole_machine.swing_pin`` height, or by GROUND_BELOW_SWING_PIN."""
    w = model.params.whole_machine
    return -(w["swing_pin"][1] if w is not None else GROUND_BELOW_SWING_PIN)


def checked_scene(
    model: ExcavatorModel,
    op: Operation,
    speed: float,
    colours: np.ndarray | None = None,
    scene: Scene | None = None,
) -> Scene:
    """``scene``, or the scene of ``op``, once ``speed`` is checked."""
    if not (np.isfinite(speed) and 0 < speed <= MAX_SPEED):
        raise ExcavatorError(f"speed must be a positive number up to {MAX_SPEED:g}, got {speed}")
    return scene if scene is not None else build_scene(model, op, colours)
