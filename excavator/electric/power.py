"""From the motors' shafts to the battery: each motor's and its inverter's losses, the DC bus
the motors share, what braking does with the power the load returns, and the battery's
internal resistance. Every power in W, per sample (N,) or per motor (N, 4). No Pinocchio.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from excavator.electric.drive import Drive
from excavator.frozen import Frozen
from excavator.machine.parameters import Parameters

__all__ = ["Battery", "Flows", "battery_of", "flows"]


@dataclass(frozen=True, repr=False)
class Battery(Frozen):
    """A battery of open-circuit ``voltage`` (V), ``capacity`` (J) and internal
    ``resistance`` (ohm), and what its machine's ``braking`` does with returned power:
    "regenerative" charges the battery, "resistor" burns it."""

    voltage: float
    capacity: float
    resistance: float
    braking: str

    def hours(self, energy: float, seconds: float) -> float:
        """Hours a full charge lasts drawing ``energy`` (J) every ``seconds`` (s); inf where
        nothing is drawn."""
        return float("inf") if energy <= 0 else self.capacity * seconds / energy / 3600

    @property
    def max_power(self) -> float:
        """The most the battery can deliver at its terminals (W): V^2 / (4 R)."""
        return self.voltage**2 / (4 * self.resistance)


def battery_of(params: Parameters) -> Battery:
    """The Battery of a parameter file with an ``electric`` section."""
    e = params.electric
    assert e is not None, "drive_of checks the section first"
    b = e["battery"]
    return Battery(b["voltage"], b["capacity"], b["resistance"], e["braking"])


@dataclass(frozen=True, repr=False)
class Flows(Frozen):
    """Where the power goes at each sample: ``shaft`` T omega of each motor (N, 4);
    ``motor_loss`` and ``inverter_loss`` (N, 4), never negative; ``bus`` the DC power the
    inverters draw together (N,); ``burnt`` in the braking resistor (N,); ``terminal`` at
    the battery's terminals (N,); ``resistance_loss`` I^2 R (N,); ``chemical`` V I, what
    the battery's charge gives (N,; negative charging); ``current`` I (A, (N,));
    ``saturated`` where the battery cannot deliver the power asked (N,)."""

    shaft: np.ndarray
    motor_loss: np.ndarray
    inverter_loss: np.ndarray
    bus: np.ndarray
    burnt: np.ndarray
    terminal: np.ndarray
    resistance_loss: np.ndarray
    chemical: np.ndarray
    current: np.ndarray
    saturated: np.ndarray


def _converter(power: np.ndarray, efficiency: float) -> np.ndarray:
    """The input power (W) of a converter of ``efficiency`` delivering ``power``: P / eta
    where it delivers (P >= 0), P eta where power flows back through it."""
    return np.where(power >= 0, power / efficiency, power * efficiency)


def flows(drive: Drive, battery: Battery, torque: np.ndarray, speed: np.ndarray) -> Flows:
    """The power flows of motor torques ``torque`` (N m) at ``speed`` (rad/s), each (N, 4);
    joints without a motor (NaN) draw nothing."""
    shaft = np.nan_to_num(torque * speed)
    terminals = _converter(shaft, drive.motor_efficiency)
    dc = _converter(terminals, drive.inverter_efficiency)
    bus = dc.sum(axis=1)
    terminal = np.maximum(bus, 0.0) if battery.braking == "resistor" else bus
    burnt = terminal - bus
    saturated = terminal > battery.max_power
    asked = np.minimum(terminal, battery.max_power)
    v, r = battery.voltage, battery.resistance
    current = (v - np.sqrt(v**2 - 4 * r * asked)) / (2 * r)  # V I - I^2 R = P
    return Flows(
        shaft=shaft,
        motor_loss=terminals - shaft,
        inverter_loss=dc - terminals,
        bus=bus,
        burnt=burnt,
        terminal=terminal,
        resistance_loss=current**2 * r,
        chemical=v * current,
        current=current,
        saturated=saturated,
    )
