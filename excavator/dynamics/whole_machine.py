"""The whole machine on the ground: undercarriage and blade, the house that slews on it with
its counterweight and operator, and the paper's arm on top, unchanged, as one Pinocchio model.

Frames. The ground frame G has its origin on the ground under the slew axis, x forward (to
the blade), y up and z lateral, as the paper's frame I (y up, eq. 16). The house turns on the
undercarriage by the slew angle psi, about y: this is the upper structure's rotation over the
tracks, which is not the paper's theta1 (the swing bracket's rotation of the boom about the
swing pin, point 0, on the house). At psi = 0 frame I is frame G moved to point 0
(``whole_machine.swing_pin``); it turns with the house.

The undercarriage is a free-flyer that stands still: Pinocchio's RNEA then returns, as the
free-flyer's six torques, the wrench the ground must exert on the machine for the motion (the
base reaction wrench): the rate of change of the whole machine's momentum minus its weight.
The Pinocchio world is z-up (``WORLD_FROM_PAPER``); results are given in G's axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from excavator.dynamics.algorithms import still_swing, threads_for
from excavator.dynamics.model import ExcavatorModel
from excavator.errors import ExcavatorError
from excavator.kinematics.frames import WORLD_FROM_PAPER
from excavator.machine.parameters import require_spatial

__all__ = ["BLADE_POSITIONS", "WholeMachine", "ground_wrench", "whole_machine", "whole_torques"]

BLADE_POSITIONS = ("up", "down")
"""The dozer blade raised, or lowered onto the ground (ISO 10567's two over-front cases)."""
_FREE_FLYER = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])  # the undercarriage at G, level


@dataclass
class WholeMachine:
    """The machine on the ground: ``arm`` (the paper's model, with its payload), the
    ``blade`` position, whether the ``bucket`` is on (ISO 10567 rates lifts without it), a
    ``pin_load`` (kg) hanging at the bucket pin (point 3), and the Pinocchio ``model``
    whose configuration is [free-flyer (7), slew psi, theta1..theta4]."""

    arm: ExcavatorModel
    blade: str
    bucket: bool
    pin_load: float
    model: pin.Model
    data: pin.Data = field(repr=False)
    _pool: pin.ModelPool | None = field(default=None, repr=False)

    @property
    def mass(self) -> float:
        """The whole machine's mass (kg), the pin load included."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    @property
    def pool(self) -> pin.ModelPool:
        """Pinocchio's pool of model copies, for batch RNEA."""
        if self._pool is None:
            self._pool = pin.ModelPool(self.model, self.arm.threads)
        return self._pool

    def configuration(self, slew: np.ndarray | float, q: np.ndarray) -> np.ndarray:
        """Pinocchio configurations (N, 12) of slew angles ``slew`` (rad) and arm joint
        angles ``q`` (N, 4), rad."""
        q = np.atleast_2d(q)
        n = len(q)
        return np.column_stack([np.tile(_FREE_FLYER, (n, 1)), np.broadcast_to(slew, n), q])

    def centre_of_mass(self, slew: np.ndarray | float, q: np.ndarray) -> np.ndarray:
        """The whole machine's centre of mass (N, 3) in G (m), by Pinocchio."""
        out = [pin.centerOfMass(self.model, self.data, c) for c in self.configuration(slew, q)]
        return np.array(out) @ WORLD_FROM_PAPER


def _point(xy: list[float]) -> np.ndarray:
    """A point [x, y] of G's plane of symmetry in the z-up world (m)."""
    return WORLD_FROM_PAPER @ np.array([xy[0], xy[1], 0.0])


def _box(mass: float, com: list[float], size: list[float]) -> pin.Inertia:
    """A uniform box of ``size`` [x, y, z] in G's axes (m), as a world-frame inertia."""
    sx, sy, sz = size
    box = pin.Inertia.FromBox(mass, sx, sz, sy)  # G's (x, y, z) are the world's (x, z, -y)
    return pin.Inertia(mass, _point(com), box.inertia)


def _lumped(w: dict[str, Any], names: tuple[str, ...], blade: str | None = None) -> pin.Inertia:
    total = pin.Inertia.Zero()
    for name in names:
        body = w[name]
        total += (
            _box(body["mass"], body["com"], body["size"])
            if "size" in body
            else (pin.Inertia(body["mass"], _point(body["com"]), np.zeros((3, 3))))
        )
    if blade is not None:  # the blade does not move: a point mass
        total += pin.Inertia(
            w["blade"]["mass"], _point(w["blade"][f"com_{blade}"]), np.zeros((3, 3))
        )
    return total


def _distinct_frames(arm: pin.Model) -> pin.Model:
    """A copy of the arm model whose links named as their joints ("boom") are renamed
    ``<link>_body``: ``pin.appendModel`` cannot tell such frames apart."""
    copy = pin.Model(arm)
    for i, frame in enumerate(copy.frames):
        if frame.type == pin.FrameType.BODY and copy.existJointName(frame.name):
            renamed = pin.Frame(frame)
            renamed.name = f"{frame.name}_body"
            copy.frames[i] = renamed
    return copy


def whole_machine(
    arm: ExcavatorModel, blade: str = "up", bucket: bool = True, pin_load: float = 0.0
) -> WholeMachine:
    """The whole machine of ``arm``'s parameter file (its ``whole_machine`` section) with the
    blade ``up`` or ``down``; without the bucket (and its payload) where ``bucket`` is False;
    with ``pin_load`` kg hanging at the bucket pin, rigidly. Raises ExcavatorError if the
    file has no ``whole_machine`` section."""
    w = arm.params.whole_machine
    if w is None:
        raise ExcavatorError(
            f"{arm.params.path.name} has no whole_machine section: tipping and the "
            "stability margin need the undercarriage, house and counterweight"
        )
    if blade not in BLADE_POSITIONS:
        raise ExcavatorError(f"blade must be 'up' or 'down', got {blade!r}")
    model = pin.Model()
    base = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "undercarriage")
    model.appendBodyToJoint(base, _lumped(w, ("undercarriage",), blade), pin.SE3.Identity())
    house = model.addJoint(base, pin.JointModelRZ(), pin.SE3.Identity(), "slew")
    model.appendBodyToJoint(
        house, _lumped(w, ("house", "counterweight", "operator")), pin.SE3.Identity()
    )
    mount = pin.SE3(np.eye(3), _point(w["swing_pin"]))
    frame = model.addFrame(pin.Frame("swing_pin", house, mount, pin.FrameType.OP_FRAME))
    model = pin.appendModel(model, _distinct_frames(arm.model), frame, pin.SE3.Identity())
    model.gravity.linear = np.array([0.0, 0.0, -arm.params.gravity])
    if not bucket:
        model.inertias[model.getJointId("bucket")] = pin.Inertia.Zero()
    if pin_load:
        at = model.frames[model.getFrameId("point_3")]
        model.inertias[at.parentJoint] += pin.Inertia(
            pin_load, at.placement.translation, np.zeros((3, 3))
        )
    return WholeMachine(arm, blade, bucket, float(pin_load), model, model.createData())


def whole_torques(
    machine: WholeMachine,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    slew: np.ndarray | float = 0.0,
    slew_rate: np.ndarray | float = 0.0,
    slew_acceleration: np.ndarray | float = 0.0,
) -> np.ndarray:
    """RNEA on the whole machine (N, 11): the ground's wrench on the undercarriage (the
    free-flyer's six, in the z-up world at G's origin), the slew drive's torque (N m) and
    the arm's four joint torques (N m). Arguments as ``ground_wrench``."""
    q = np.atleast_2d(q)
    n = len(q)
    if np.any(np.asarray(slew_rate) != 0) or np.any(np.asarray(slew_acceleration) != 0):
        require_spatial(machine.arm.params, "a slew of the house")
    still_swing(machine.arm, np.atleast_2d(qd), np.atleast_2d(qdd))
    zero = np.zeros((n, 6))
    v = np.column_stack([zero, np.broadcast_to(slew_rate, n), np.atleast_2d(qd)])
    a = np.column_stack([zero, np.broadcast_to(slew_acceleration, n), np.atleast_2d(qdd)])
    tau = pin.rneaInParallel(
        threads_for(machine.arm, n),
        machine.pool,
        np.asfortranarray(machine.configuration(slew, q).T),
        np.asfortranarray(v.T),
        np.asfortranarray(a.T),
    )
    return np.asarray(tau).reshape(machine.model.nv, -1).T


def ground_wrench(
    machine: WholeMachine,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    slew: np.ndarray | float = 0.0,
    slew_rate: np.ndarray | float = 0.0,
    slew_acceleration: np.ndarray | float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """The wrench the ground exerts on the machine, force (N, 3) in N and moment about G's
    origin (N, 3) in N m, in G's axes, by RNEA on the whole machine: the free-flyer's six
    torques. Arm states ``q``, ``qd``, ``qdd`` (N, 4) in rad, rad/s, rad/s^2; the slew angle,
    rate and acceleration in rad, rad/s, rad/s^2 (scalars or (N,))."""
    tau = whole_torques(machine, q, qd, qdd, slew, slew_rate, slew_acceleration)
    return tau[:, :3] @ WORLD_FROM_PAPER, tau[:, 3:6] @ WORLD_FROM_PAPER
