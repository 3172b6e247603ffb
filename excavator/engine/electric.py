"""The electric step on the engine: ``excavator.analysis.electric``'s controller, plant and
RK4 as one casadi function over CHUNK steps, generated as C, compiled once per structure and
cached beside the step engine's libraries (``excavator.engine.engine``).

``electric_rollout(x, q_ref, qd_ref, qdd_ref, f_tip, plant_payload, controller_payload, kp,
kd, dt, electric, machine)``, the reference, the force on the teeth and the payloads given per
step, gives for each step the state after it (8), and at the state before it the motor
torques held (4), the joint accelerations (4), the rod forces (4), the rods' accelerations
(4), where a torque was clipped (4, 1 or 0) and the motors' speeds (4). The
drive's numbers (``electric_numbers``: 2 pi / lead per joint, the screw's two efficiencies,
the rotor's inertia, the top speed and the peak curve's coefficients, padded to PEAK_TERMS)
are a runtime input, as the machine's numbers are: one library serves every drive and
payload of one structure. Where a screw drives or is driven back is solved as the NumPy path
solves it, in MODE_PASSES passes of the same equations at each sample, and held over the
step's later stages of RK4.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from excavator.dynamics.model import ExcavatorModel
from excavator.electric.drive import OVERSPEED, Drive
from excavator.engine import symbolic
from excavator.engine.engine import (
    CHUNK,
    PlantModel,
    _Call,
    _padded,
    machine_numbers,
    structure_key,
    symbolic_plant,
)
from excavator.engine.library import compiled_functions, uncompiled
from excavator.machine.parameters import require_spatial, require_swing

__all__ = ["ELECTRIC", "ElectricEngine", "build_electric_engine", "electric_numbers", "step_chunk"]

PEAK_TERMS = 8
"""Coefficients of the peak curve the engine takes (the parameter file allows at most 8)."""
ELECTRIC = 8 + PEAK_TERMS
"""The drive's numbers: ratio (4), efficiency, back efficiency, rotor inertia, top speed,
then the peak curve."""
MODE_PASSES = 2
"""Passes of the screws' modes (``excavator.analysis.electric.accelerations``)."""
NAME = "electric_rollout"


def electric_numbers(drive: Drive) -> np.ndarray:
    """The drive's numbers, ELECTRIC of them, as the engine takes them."""
    peak = np.zeros(PEAK_TERMS)
    peak[: len(drive.duties["peak"])] = drive.duties["peak"]
    scalars = [drive.efficiency, drive.back_efficiency, drive.rotor_inertia, drive.max_speed]
    return np.concatenate([drive.ratio, scalars, peak])


def _polynomial(coefficients: Any, x: Any) -> Any:
    """Horner's rule of ascending ``coefficients`` at ``x``."""
    out = coefficients[PEAK_TERMS - 1]
    for k in range(PEAK_TERMS - 2, -1, -1):
        out = out * x + coefficients[k]
    return out


class _Drive:
    """The drive's symbols and its rules, as ``excavator.electric.drive.Drive`` has them."""

    def __init__(self, numbers: Any) -> None:
        self.ratio, self.eta, self.back = numbers[0:4], numbers[4], numbers[5]
        self.rotor, self.top, self.peak = numbers[6], numbers[7], numbers[8:ELECTRIC]

    def factor(self, driving: Any) -> Any:
        return ca.if_else(driving, self.eta, 1 / self.back)

    def bounds(self, speed: Any) -> tuple[Any, Any]:
        w = ca.fabs(speed)
        peak = _polynomial(self.peak, ca.fmin(w, self.top))
        over = ca.fmin(ca.fmax((w - self.top) / (OVERSPEED * self.top), 0), 1)
        held = ca.if_else(w >= self.top, -over * peak, peak)
        return ca.if_else(speed < 0, -held, -peak), ca.if_else(speed > 0, held, peak)


def _rods(machine: PlantModel) -> Any:
    """A function of q: dl/dq and its derivative in q, each (4,), exact."""
    q = ca.SX.sym("q", 4)
    _, jacobian = symbolic.cylinder_lengths(machine.model.params, q)
    return ca.Function("rods", [q], [jacobian, ca.diag(ca.jacobian(jacobian, q))])


def _plant(
    machine: PlantModel,
    drive: _Drive,
    rods: Any,
    x: Any,
    torque: Any,
    mass: Any,
    tip: Any,
    modes: Any = None,
) -> Any:
    """qdd, the rod forces, the rods' accelerations and the screws' modes at state ``x``
    under held ``torque`` and the force ``tip`` (N, frame I) on the teeth: the modes solved
    for, or ``modes`` held."""
    q, qd = x[:4], x[4:]
    jacobian, curvature = rods(q)
    rate = jacobian * qd
    inertia = symbolic.mass_matrix(machine.chain, machine.payload, q, mass)
    bias = machine.inverse(q, qd, ca.SX.zeros(4), mass, tip)
    m = drive.rotor * drive.ratio**2
    driving = torque * drive.ratio * rate >= 0 if modes is None else modes
    for _ in range(MODE_PASSES if modes is None else 1):
        used = driving
        c = drive.factor(driving)
        lhs = inertia + ca.diag(c * m * jacobian**2)
        rhs = c * drive.ratio * torque * jacobian - c * m * jacobian * curvature * qd**2 - bias
        qdd = ca.solve(lhs, rhs)
        rod = jacobian * qdd + curvature * qd**2
        force = c * (drive.ratio * torque - m * rod)
        driving = force * rate >= 0
    return qdd, force, rod, used


def _step(machine: PlantModel) -> Any:
    sym = ca.SX.sym
    x, q_ref, qd_ref, qdd_ref = sym("x", 8), sym("q_ref", 4), sym("qd_ref", 4), sym("qdd_ref", 4)
    tip = sym("f_tip", 3)
    plant, controller, kp, kd, dt = sym("plant"), sym("ctrl"), sym("kp"), sym("kd"), sym("dt")
    numbers = sym("electric", ELECTRIC)
    drive = _Drive(numbers)
    q, qd = x[:4], x[4:]
    command = qdd_ref + kd * (qd_ref - qd) + kp * (q_ref - q)
    rods = _rods(machine)
    jacobian, curvature = rods(q)
    rate = jacobian * qd
    force = machine.inverse(q, qd, command, controller, tip) / jacobian
    wanted = force / (drive.factor(force * rate >= 0) * drive.ratio) + drive.rotor * drive.ratio * (
        jacobian * command + curvature * qd**2
    )
    low, high = drive.bounds(drive.ratio * rate)
    torque = ca.fmin(ca.fmax(wanted, low), high)
    limited = ca.fabs(torque - wanted) > 1e-9 * (1 + ca.fabs(wanted))

    qdd, rod_force, rod, modes = _plant(machine, drive, rods, x, torque, plant, tip)

    def f(s: Any) -> Any:
        return ca.vertcat(s[4:], _plant(machine, drive, rods, s, torque, plant, tip, modes)[0])

    k1 = ca.vertcat(qd, qdd)  # RK4, its first stage shared with the outputs
    k2 = f(x + dt / 2 * k1)
    k3 = f(x + dt / 2 * k2)
    after = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + f(x + dt * k3))
    inputs = [x, q_ref, qd_ref, qdd_ref, tip, plant, controller, kp, kd, dt, numbers]
    inputs.append(machine.inputs)
    outputs = [after, torque, qdd, rod_force, rod, limited, drive.ratio * rate]
    step = ca.Function("electric_step", inputs, outputs)
    return step.mapaccum(NAME, CHUNK, [0], [0])


OUTPUTS = (8, 4, 4, 4, 4, 4, 4)
"""Columns of the rollout's outputs, per step (module docstring)."""


@dataclass(frozen=True)
class ElectricEngine:
    """The electric rollout of one machine (its numbers bound), compiled or not, and one
    reusable call of it through its buffer (``excavator.engine.engine._Call``)."""

    function: Any
    numbers: np.ndarray
    compiled: bool
    call: _Call = field(init=False, repr=False)

    def __post_init__(self) -> None:
        outputs = [np.empty((CHUNK, k)) for k in OUTPUTS]
        object.__setattr__(self, "call", _Call(self.function, outputs))


def build_electric_engine(
    model: ExcavatorModel, compiled: bool = True, cache: Path | None = None
) -> ElectricEngine:
    """The electric rollout of ``model``'s machine, compiled and cached like the step
    engine's (a three-dimensional arm with a swing cylinder: the engine's structure)."""
    require_spatial(model.params, "the engine (a three-dimensional arm)")
    require_swing(model.params, "the engine")
    compiler = uncompiled("the electric engine") if compiled else None
    numbers = machine_numbers(model)
    if compiler is None:
        return ElectricEngine(_step(symbolic_plant(model, fold=True)), numbers, False)
    digest = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:8]
    key = f"{structure_key(model)}-{digest}"

    def build() -> dict[str, Any]:
        return {NAME: _step(symbolic_plant(model))}

    functions, _ = compiled_functions(
        build, (NAME,), "engine-electric", key, compiler, ("-O3",), cache
    )
    return ElectricEngine(functions[NAME], numbers, True)


def step_chunk(
    engine: ElectricEngine,
    reference: Any,
    first: int,
    x: np.ndarray,
    loads: tuple[np.ndarray, np.ndarray, np.ndarray],
    gains: tuple[float, float],
    drive: np.ndarray,
) -> tuple[np.ndarray, ...]:
    """One call: up to CHUNK steps from the sample ``first`` of ``reference`` (a Reference)
    from state ``x``, with ``loads`` per sample of the reference: the force on the teeth
    (N, frame I; (n, 3)), the plant's payload and the controller's (kg; (n,) each). The
    states after each step (n, 8) and, at each sample, the torques, qdd, forces, rods'
    accelerations, clipping flags and motor speeds (n, 4 each)."""
    n = min(CHUNK, len(reference.q) - first)
    rows = [np.asarray(a[first : first + n]) for a in (reference.q, reference.qd, reference.qdd)]
    rows += [np.asarray(a[first : first + n]).reshape(n, -1) for a in loads]
    padded = [_padded(r) for r in rows]
    padded[-2:] = [p[:, 0] for p in padded[-2:]]  # the payloads: one number per step
    shared = [np.full(CHUNK, v) for v in (*gains, reference.dt)]
    numbers = [np.repeat(v[None], CHUNK, axis=0) for v in (drive, engine.numbers)]
    engine.call(x, *padded, *shared, *numbers)
    return tuple(out[:n].copy() for out in engine.call.outputs)
