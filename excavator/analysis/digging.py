"""Digging forces in the manner of ISO 6015: bucket breakout and arm tear-out at relief.

Each is a cylinder at the relief pressure on its cap side (extending the bucket cylinder
curls the bucket, extending the stick cylinder crowds the arm), its torque about the joint
by eq. 19, tau = F dl/dq (through the six-bar's dl4/dq4 for the bucket), and the force at
the tooth tip (point 4) tangent to the circle about that joint: F_tip = |tau| / radius.
ISO 6015 measures at the bucket lip; our point 4 is the tooth tip, as the paper defines it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from excavator.budget import require
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.hydraulics.forces import relief_force_limits
from excavator.machine.parameters import JOINT_NAMES, Parameters, require_hydraulic

__all__ = ["TEAROUT_BUCKET_ANGLE", "DiggingForces", "digging_forces"]

TEAROUT_BUCKET_ANGLE = 0.0
"""Bucket angle theta4 (rad) for the arm tear-out: the teeth in line with the stick, so the
tip is at its largest radius from the stick pin, l23 + l34 (SAE J1179's position; ISO 6015
takes the bucket position of largest force, which depends on how far the bucket may curl)."""


@dataclass(frozen=True, repr=False)
class DiggingForces(Frozen):
    """Tip forces (N) over joint angles (rad): ``breakout`` over the bucket angle
    ``bucket_angle``, and ``tearout`` over the stick angle ``stick_angle``; the maxima are
    ``bucket_breakout`` and ``arm_tearout``; ``limit`` says what bounds the actuators' force
    (the relief pressure, or electric motors' peak torque)."""

    bucket_angle: np.ndarray
    breakout: np.ndarray
    stick_angle: np.ndarray
    tearout: np.ndarray
    limit: str = ""

    @property
    def bucket_breakout(self) -> float:
        return float(self.breakout.max())

    @property
    def arm_tearout(self) -> float:
        return float(self.tearout.max())

    def as_dict(self) -> dict[str, object]:
        """JSON-ready: the maxima (N), the angles (deg) where they occur, and the curves."""
        i, j = int(np.argmax(self.breakout)), int(np.argmax(self.tearout))
        return {
            "bucket_breakout": self.bucket_breakout,
            "bucket_breakout_angle": float(np.degrees(self.bucket_angle[i])),
            "arm_tearout": self.arm_tearout,
            "arm_tearout_angle": float(np.degrees(self.stick_angle[j])),
            "breakout_curve": {
                "bucket_angle": np.degrees(self.bucket_angle).tolist(),
                "force": self.breakout.tolist(),
            },
            "tearout_curve": {
                "stick_angle": np.degrees(self.stick_angle).tolist(),
                "force": self.tearout.tolist(),
            },
        }


def _sweep(params: Parameters, joint: int, samples: int, others: np.ndarray) -> np.ndarray:
    q = np.tile(others, (samples, 1))
    q[:, joint] = np.linspace(*params.limits[JOINT_NAMES[joint]], samples)
    return q


BYTES_PER_SAMPLE = 2048
"""Memory (bytes) one angle of the two curves takes at its peak: an estimate, rounded up."""


def digging_forces(params: Parameters, samples: int = 181) -> DiggingForces:
    """Bucket breakout over the bucket's range and arm tear-out over the stick's, at relief.

    ``samples`` angles per curve, checked against the memory budget first."""
    at_relief, limit = _pushing(params)
    require(samples * BYTES_PER_SAMPLE, f"digging-force curves of {samples} angles")
    l23, l34 = params.chain["l_23"], params.chain["l_34"]
    middle = (params.lower_limits + params.upper_limits) / 2
    bucket = _sweep(params, 3, samples, middle)
    _, dl_dq = cylinder_lengths(params, bucket)
    breakout = at_relief[3] * np.abs(dl_dq[:, 3]) / l34
    stick = _sweep(params, 2, samples, np.array([*middle[:3], TEAROUT_BUCKET_ANGLE]))
    _, dl_dq = cylinder_lengths(params, stick)
    radius = np.hypot(l23 + l34 * np.cos(TEAROUT_BUCKET_ANGLE), l34 * np.sin(TEAROUT_BUCKET_ANGLE))
    tearout = at_relief[2] * np.abs(dl_dq[:, 2]) / radius
    return DiggingForces(bucket[:, 3], breakout, stick[:, 2], tearout, limit)


def _pushing(params: Parameters) -> tuple[np.ndarray, str]:
    """Each actuator's largest pushing force (N), (4,), and what sets it: a hydraulic
    cylinder's relief pressure on its cap side, p A_cap; an electric actuator's peak motor
    torque at standstill through its screw, (2 pi / lead) T_peak(0) eta."""
    kinds = {params.actuator_kind(n) for n in params.cylinders}
    if kinds == {"electric"}:
        from excavator.electric.drive import drive_of

        drive = drive_of(params, "digging forces")
        peak = drive.limit("peak", np.zeros(4))
        return drive.ratio * peak * drive.efficiency, "the motors' peak torque at standstill"
    require_hydraulic(params, "digging forces at relief (ISO 6015)")
    _, push = relief_force_limits(params)
    return push, f"relief pressure {params.relief_pressure / 1e6:g} MPa"
