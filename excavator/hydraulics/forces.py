"""Cylinder forces (eq. 19) and extension rates."""

from __future__ import annotations

from typing import Any

import numpy as np

from excavator.errors import ParameterError, SingularPoseError
from excavator.hydraulics.cylinders import CYLINDERS, DEAD_CENTRE_TOLERANCE
from excavator.machine.parameters import Parameters

__all__ = [
    "areas",
    "cylinder_forces",
    "extension_rates",
    "per_cylinder",
    "piston_areas",
    "piston_force",
    "relief_force_limits",
    "relief_forces",
]


def extension_rates(dl_dq: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """Cylinder extension rates dl_k/dt = dl_k/dq_k * qd_k (m/s), shape (N, 4)."""
    return dl_dq * qd


def cylinder_forces(tau: np.ndarray, dl_dq: np.ndarray) -> np.ndarray:
    """Cylinder forces F_k = tau_k / (dl_k/dq_k) (N), eq. 19; positive pushes.

    Raises SingularPoseError at a dead centre or linkage toggle (|dl/dq| below
    DEAD_CENTRE_TOLERANCE), naming the cylinder and the sample, instead of returning inf.
    """
    bad = np.abs(dl_dq) < DEAD_CENTRE_TOLERANCE
    if bad.any():
        i, k = map(int, np.argwhere(bad)[0])
        raise SingularPoseError(
            i,
            f"the {CYLINDERS[k]} cylinder is at a dead centre "
            f"(dl/dq = {dl_dq[i, k]:.3g} m/rad) and cannot hold a torque",
        )
    return tau / dl_dq


def per_cylinder(params: Parameters, key: str, lenient: bool = False) -> np.ndarray:
    """The parameter file's ``key`` (SI) of each cylinder, (4,): swing, boom, stick, bucket;
    NaN for the swing where it is fixed (no swing cylinder). Where an actuator's kind has no
    such value (a linear actuator's bore): NaN if ``lenient``, else ParameterError, one line."""
    for name in CYLINDERS:
        if name in params.cylinders and key not in params.cylinders[name] and not lenient:
            raise ParameterError(
                f"{params.path.name}: this needs the {key} of each cylinder, and "
                f"cylinders.{name} is an actuator of kind {params.actuator_kind(name)}, which "
                "has none (its kind must be hydraulic)"
            )
    return np.array([params.cylinders.get(c, {}).get(key, np.nan) for c in CYLINDERS])


def piston_areas(bore: Any, rod: Any) -> tuple[Any, Any]:
    """Cap-side and rod-side (annulus) piston areas (m^2), pi D^2 / 4 and pi (D^2 - d^2) / 4,
    of bores ``bore`` and rods ``rod`` (m): of arrays, or of casadi expressions."""
    return np.pi * bore**2 / 4, np.pi * (bore**2 - rod**2) / 4


def areas(params: Parameters, lenient: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Cap-side and rod-side (annulus) piston areas (m^2), each (4,): swing, boom, stick,
    bucket (NaN where there is no hydraulic cylinder, if ``lenient``: ``per_cylinder``)."""
    bore, rod = (per_cylinder(params, key, lenient) for key in ("bore", "rod"))
    return piston_areas(bore, rod)


def piston_force(p_a: Any, p_b: Any, cap: Any, annulus: Any) -> Any:
    """The pressures' force on the rod (N), F = p_A A_A - p_B A_B (eq. 19's F from the
    chamber pressures, Pa, and the piston areas, m^2): of arrays, or of casadi expressions."""
    return p_a * cap - p_b * annulus


def relief_forces(relief: Any, cap: Any, annulus: Any) -> tuple[Any, Any]:
    """The forces (N) at which a cylinder's working side reaches the ``relief`` pressure
    (Pa): pulling -p A_ann on the rod side, and pushing p A_cap on the cap side."""
    return -relief * annulus, relief * cap


def relief_force_limits(params: Parameters) -> tuple[np.ndarray, np.ndarray]:
    """``relief_forces`` of the parameter file's relief pressure and areas, each (4,)."""
    return relief_forces(params.relief_pressure, *areas(params))
