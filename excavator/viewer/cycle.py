"""The scene of a dig-and-dump cycle: the machine slewing on its tracks, the soil with the
cut, and the soil's force on the teeth as an arrow.

Everything but the undercarriage and the blade turns with the house about the slew axis
(the URDF's ``undercarriage`` link stays). The soil is drawn as the ground around the
finished cut, a trench as wide as the bucket, as deep and as long as the cycle's cut, cut
away on the camera's side. The arrow is the soil's force on the teeth, drawn from them (beside
the bucket, on the camera's side, which would hide it), FORCE_SCALE m per kN: it points back
into the open trench, against the travel.
"""

from __future__ import annotations

import numpy as np

from excavator.analysis.cycle import Cycle, CycleSpec
from excavator.dynamics.model import ExcavatorModel
from excavator.kinematics.frames import WORLD_FROM_PAPER, link_poses
from excavator.machine.parameters import require_bucket
from excavator.viewer.scene import Scene, Solid, along, build_scene

__all__ = ["CYCLE_LEGEND", "FORCE_SCALE", "cycle_scene"]

CYCLE_LEGEND = (
    "cylinder colour: <b style='color:#dc140f'>red pushes</b>, "
    "<b style='color:#0d4cf2'>blue pulls</b>; brown: the soil, with the cut (cut away on this "
    "side); magenta arrow: the soil's force on the teeth, 0.15 m per kN. Green line: the path of "
    "point 3."
)
"""What the cycle's page shows, under its title."""

FORCE_SCALE = 0.15
"""Length of the tip-force arrow (m) per kN."""
SOIL_COLOUR = np.array([0.45, 0.30, 0.16])
ARROW_COLOUR = np.array([0.95, 0.05, 0.60])
_SOIL_DEPTH, _SOIL_SPAN = 0.6, 3.0  # the ground slab's thickness and lateral span (m)


def _slew_transforms(axis_x: float, slew: np.ndarray) -> np.ndarray:
    """World transforms (N, 4, 4) turning by ``slew`` about the vertical slew axis, which
    passes through the world point (axis_x, 0, 0)."""
    c, s = np.cos(slew), np.sin(slew)
    out = np.zeros((len(slew), 4, 4))
    out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1] = c, -s, s, c
    out[:, 2, 2] = out[:, 3, 3] = 1.0
    out[:, 0, 3] = axis_x - c * axis_x
    out[:, 1, 3] = -s * axis_x
    return out


def _soil(model: ExcavatorModel, spec: CycleSpec, n: int) -> list[Solid]:
    """The ground around the cut: four boxes (before, beyond, the far side, the trench
    floor); the side toward the camera is left open, a cutaway that shows the teeth in the
    cut."""
    w = model.params.whole_machine
    assert w is not None
    ground, x0 = -w["swing_pin"][1], w["swing_pin"][0]
    keys = spec.keyframes(ground, x0)
    near, far = keys[3, 0], keys[2, 0]  # the cut runs from far to near (frame I x)
    half = require_bucket(model.params, "the cycle's scene")["W_f"] / 2
    boxes = {  # name: (x from, x to, lateral from, lateral to, top, bottom) in the world
        "before": (near - 2.0, near, -_SOIL_SPAN / 2, _SOIL_SPAN / 2, ground, ground - _SOIL_DEPTH),
        "beyond": (far, far + 2.0, -_SOIL_SPAN / 2, _SOIL_SPAN / 2, ground, ground - _SOIL_DEPTH),
        "left": (near, far, half, _SOIL_SPAN / 2, ground, ground - _SOIL_DEPTH),
        "floor": (near, far, -half, half, ground - spec.depth, ground - _SOIL_DEPTH),
    }
    solids = []
    for name, (x1, x2, y1, y2, z1, z2) in boxes.items():
        at = np.eye(4)
        at[:3, 3] = [(x1 + x2) / 2, (y1 + y2) / 2, (z1 + z2) / 2]
        solids.append(
            Solid(
                f"soil/{name}",
                "box",
                (abs(x2 - x1), abs(y2 - y1), abs(z1 - z2)),
                np.broadcast_to(at, (n, 4, 4)),
                np.broadcast_to(SOIL_COLOUR, (n, 3)),
            )
        )
    return solids


def _arrow(model: ExcavatorModel, cycle: Cycle) -> Solid:
    """The soil's force on the teeth: a unit cylinder from the teeth, scaled to FORCE_SCALE m
    per kN."""
    poses = link_poses(model.params, cycle.q)
    rotation, origin = poses["bucket"]
    tip = (origin + rotation[:, :, 0] * model.params.chain["l_34"]) @ WORLD_FROM_PAPER.T
    force = cycle.tip_force @ WORLD_FROM_PAPER.T
    size = np.linalg.norm(force, axis=1)
    direction = np.where(size[:, None] > 0, force, [[0.0, 0.0, -1.0]])
    length = np.maximum(FORCE_SCALE * size / 1e3, 1e-6)
    width = require_bucket(model.params, "the cycle's scene")["W_f"]
    tip = tip + np.array([0.0, -width / 2 - 0.05, 0.0])  # beside it
    scales = np.ones((len(size), 3))
    scales[:, 1] = length  # the unit cylinder's axis is y
    return Solid(
        "soil/tip_force",
        "cylinder",
        (1.0, 0.03),
        along(tip, tip + direction, length / 2),
        np.broadcast_to(ARROW_COLOUR, (len(size), 3)),
        scales,
    )


def cycle_scene(model: ExcavatorModel, cycle: Cycle, spec: CycleSpec | None = None) -> Scene:
    """The scene of ``cycle`` (made with ``spec``, default CycleSpec()) on ``model``'s
    machine, which needs the ``whole_machine`` section."""
    spec = spec or CycleSpec()
    w = model.params.whole_machine
    assert w is not None  # dig_cycle needs it too
    base = build_scene(model, cycle.operation)
    turn = _slew_transforms(-w["swing_pin"][0], cycle.slew)
    solids = [
        s
        if s.path.startswith("bodies/undercarriage")
        else Solid(s.path, s.shape, s.size, turn @ s.transforms, s.colours)
        for s in base.solids
    ]
    arrow = _arrow(model, cycle)
    arrow = Solid(
        arrow.path, arrow.shape, arrow.size, turn @ arrow.transforms, arrow.colours, arrow.scales
    )
    n = len(cycle.t)
    path = np.einsum("nij,nj->ni", turn[:, :3, :3], base.path) + turn[:, :3, 3]
    return Scene(cycle.t, [*solids, arrow, *_soil(model, spec, n)], path, base.ground)
