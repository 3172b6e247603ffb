"""An electric linear actuator: a motor turning a screw. The screw's lead turns rod speed
into motor speed, the motor's torque-speed limits bound what it can do, the screw's
efficiency costs power in either direction, and the rotor's inertia reaches the rod as a
mass J (2 pi / lead)^2. The numbers are the parameter file's ``electric`` section and each
electric actuator's ``lead`` (``excavator.machine.parameters``). No Pinocchio.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from excavator.errors import ParameterError
from excavator.frozen import Frozen
from excavator.machine.parameters import DUTIES, JOINT_NAMES, Parameters

__all__ = ["OVERSPEED", "Drive", "drive_of"]

OVERSPEED = 0.02
"""The share of the maximum speed past it at which a motor brakes with its whole peak torque
(``Drive.torque_bounds``): the band in which an overspeed is held."""


@dataclass(frozen=True, repr=False)
class Drive(Frozen):
    """The electric actuators of a machine, (4,) per joint (NaN where a joint has none: a
    fixed swing): ``ratio`` 2 pi / lead (rad of motor per m of rod); the screw's
    ``efficiency`` driving (motor to rod, and holding) and ``back_efficiency`` driven (rod to
    motor, a load lowered); the motors' ``motor_efficiency`` (shaft to terminals),
    ``inverter_efficiency``, ``rotor_inertia`` (kg m^2) and ``max_speed`` (rad/s); the
    ``duties``' torque limits (N m) as polynomial coefficients in the speed (rad/s),
    ascending powers."""

    ratio: np.ndarray
    efficiency: float
    back_efficiency: float
    motor_efficiency: float
    inverter_efficiency: float
    rotor_inertia: float
    max_speed: float
    duties: dict[str, np.ndarray]

    @property
    def reflected_mass(self) -> np.ndarray:
        """The rotor's inertia at the rod (kg), J (2 pi / lead)^2, (4,)."""
        return self.rotor_inertia * self.ratio**2

    def speed(self, rate: np.ndarray) -> np.ndarray:
        """Motor speeds (rad/s) of rod speeds ``rate`` (m/s): omega = (2 pi / lead) v."""
        return self.ratio * rate

    def limit(self, duty: str, speed: np.ndarray) -> np.ndarray:
        """The ``duty``'s torque limit (N m) at motor speeds ``speed`` (rad/s, either sign)."""
        return np.polynomial.polynomial.polyval(np.abs(speed), self.duties[duty])

    def least_peak(self) -> float:
        """The least peak torque (N m) at any speed up to the maximum: a bound that holds
        whatever the speed, for planners whose limits cannot follow it (sampled at 257
        speeds)."""
        return float(self.limit("peak", np.linspace(0.0, self.max_speed, 257)).min())

    def driving(self, torque: np.ndarray, speed: np.ndarray) -> np.ndarray:
        """Where the motor drives the screw (its power T omega >= 0, holding included)."""
        return torque * speed >= 0

    def factor(self, driving: np.ndarray) -> np.ndarray:
        """The screw's factor c from shaft to rod, F = c (2 pi / lead) T_s: the efficiency
        where the motor drives, one over the back efficiency where the load drives."""
        return np.where(driving, self.efficiency, 1.0 / self.back_efficiency)

    def shaft_torque(self, force: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """The screw's torque on the motor (N m) that gives rod force ``force`` (N) at rod
        speed ``rate`` (m/s): F lead / (2 pi eta) where the motor drives or holds (F v >= 0),
        F lead eta_b / (2 pi) where the load drives it back (F v < 0)."""
        return force / (self.factor(force * rate >= 0) * self.ratio)

    def torque_bounds(self, speed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The motor torques allowed (N m) at ``speed`` (rad/s): within the peak curve; at
        the maximum speed none that drives the motor faster, and beyond it a brake that
        grows to the full peak torque at OVERSPEED past it, holding the speed there."""
        peak = self.limit("peak", np.minimum(np.abs(speed), self.max_speed))
        over = np.clip((np.abs(speed) - self.max_speed) / (OVERSPEED * self.max_speed), 0, 1)
        held = np.where(np.abs(speed) >= self.max_speed, -over * peak, peak)
        low = np.where(speed < 0, -held, -peak)
        high = np.where(speed > 0, held, peak)
        return low, high


def drive_of(params: Parameters, what: str = "--actuation electric") -> Drive:
    """The Drive of a parameter file; ParameterError, one line, where ``what`` finds no
    ``electric`` section or an actuator that is not electric."""
    e = params.electric
    if e is None:
        raise ParameterError(
            f"{params.path.name}: {what} needs the electric section (motor, screw, inverter, "
            "battery) and electric actuators, which the file has not"
        )
    other = [n for n in params.cylinders if params.actuator_kind(n) != "electric"]
    if other:
        raise ParameterError(
            f"{params.path.name}: {what} needs every actuator electric, and cylinders."
            f"{other[0]} is an actuator of kind {params.actuator_kind(other[0])}"
        )
    lead = np.array([params.cylinders.get(n, {}).get("lead", np.nan) for n in JOINT_NAMES])
    motor = e["motor"]
    return Drive(
        ratio=2 * np.pi / lead,
        efficiency=e["screw"]["efficiency"],
        back_efficiency=e["screw"]["back_efficiency"],
        motor_efficiency=motor["efficiency"],
        inverter_efficiency=e["inverter"]["efficiency"],
        rotor_inertia=motor["rotor_inertia"],
        max_speed=motor["max_speed"],
        duties={duty: np.array(motor[duty]) for duty in DUTIES},
    )
