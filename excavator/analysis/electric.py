"""The arm on electric actuators: each motor's torque, limited by its peak curve at its speed,
turns its screw; the rotors' inertia is in the dynamics. A computed-torque controller (the
force-driven simulation's) asks for rod forces and the motor torques that give them; the
plant holds the torques over each step of dt (``excavator.analysis.simulation``).

With torques T held, rod k's force is F_k = c_k ((2 pi / lead_k) T_k - m_k xdd_k), where
c_k is the screw's efficiency (driving) or one over its back efficiency (driven), m_k the
rotor's inertia at the rod, J (2 pi / lead)^2, and xdd_k = J_k qdd_k + J'_k qd_k^2 the rod's
acceleration (J_k = dl_k/dq_k, eqs. 20-29; J'_k its derivative, by central differences).
With tau = F J (eq. 19), the arm's M qdd + h = tau becomes

    (M + diag(c m J^2)) qdd = c (2 pi / lead) T J - c m J J' qd^2 - h,

solved on the joints that move (a fixed swing's is held).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from excavator.analysis.simulation import INTEGRATORS, Reference
from excavator.dynamics.algorithms import bias_torques, inverse_dynamics, mass_matrix
from excavator.dynamics.model import ExcavatorModel
from excavator.electric.drive import Drive
from excavator.electric.power import Battery, Flows, flows
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.kinematics.frames import link_poses

__all__ = [
    "ELECTRIC_COLUMNS",
    "ElectricController",
    "ElectricPiece",
    "accelerations",
    "electric_pieces",
    "engine_electric_pieces",
    "rod_state",
]

_STEP = 1e-6
"""rad: the central difference of dl/dq (its error about 1e-12 of J')."""


def rod_state(model: ExcavatorModel, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """dl/dq (m/rad) and its derivative in q (m/rad^2) at poses q (N, 4): each cylinder's
    length depends on its own joint alone, so one shift of every joint gives them all."""
    _, jacobian = cylinder_lengths(model.params, np.concatenate([q, q + _STEP, q - _STEP]))
    n = len(q)
    return jacobian[:n], (jacobian[n : 2 * n] - jacobian[2 * n :]) / (2 * _STEP)


@dataclass
class ElectricController:
    """Computed torque on ``model``: the rod forces F = tau / (dl/dq) of
    tau = ID(q, qd, qdd_ref + kd (qd_ref - qd) + kp (q_ref - q)), and the motor torques
    T = F lead / (2 pi c) + J (2 pi / lead) xdd that give them, clipped to what the motors
    can do at their speed (``Drive.torque_bounds``); ``limited`` says where. Its gains are
    stiffer than the force-driven loop's (400 and 40): a screw's efficiency switches where
    its rod reverses, so the force a held torque gives jumps there, and a critically damped
    loop at 30 rad/s rides it out."""

    model: ExcavatorModel
    drive: Drive
    kp: float = 900.0
    kd: float = 60.0

    def torques(
        self, q: np.ndarray, qd: np.ndarray, reference: tuple[np.ndarray, ...]
    ) -> tuple[np.ndarray, np.ndarray]:
        q_ref, qd_ref, qdd_ref = reference
        command = qdd_ref + self.kd * (qd_ref - qd) + self.kp * (q_ref - q)
        tau = inverse_dynamics(self.model, q, qd, command)[0]
        jacobian, curvature = (x[0] for x in rod_state(self.model, q[None]))
        rate, d = jacobian * qd, self.drive
        force = tau / jacobian
        wanted = d.shaft_torque(force, rate) + d.rotor_inertia * d.ratio * (
            jacobian * command + curvature * qd**2
        )
        low, high = d.torque_bounds(d.speed(rate))
        torque = np.clip(wanted, low, high)
        return torque, np.abs(torque - wanted) > 1e-9 * (1 + np.abs(wanted))


def accelerations(
    model: ExcavatorModel,
    drive: Drive,
    q: np.ndarray,
    qd: np.ndarray,
    torque: np.ndarray,
    modes: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Joint accelerations (rad/s^2), rod forces (N) and rod accelerations (m/s^2), each
    (4,), of motor torques ``torque`` (N m) held at state (q, qd): the module docstring's
    equation; and the screws' modes (True where one drives) they were solved with. Whether
    a screw drives or is driven back (its c) follows from the power it passes, F v, which
    depends on the answer: the modes are guessed from T omega, then taken from F v,
    MODE_PASSES passes at most, the same as the engine's; or ``modes`` given, held (a step's
    later stages hold its first's, as they hold its torques)."""
    (jacobian,), (curvature,) = rod_state(model, q[None])
    rate = jacobian * qd
    mass, bias = mass_matrix(model, q)[0], bias_torques(model, q, qd)
    moving = slice(1, 4) if model.params.swing_fixed else slice(0, 4)
    driving = drive.driving(torque, drive.speed(rate)) if modes is None else modes
    for _ in range(MODE_PASSES if modes is None else 1):
        c, m = drive.factor(driving), drive.reflected_mass
        lhs = mass + np.diag(c * m * jacobian**2)
        rhs = c * drive.ratio * torque * jacobian - c * m * jacobian * curvature * qd**2 - bias
        qdd = np.zeros(4)
        qdd[moving] = np.linalg.solve(lhs[moving, moving], rhs[moving])
        rod = jacobian * qdd + curvature * qd**2
        force = c * (drive.ratio * torque - m * rod)
        agreed = np.where(np.isnan(force), driving, force * rate >= 0)
        if np.array_equal(agreed, driving):
            break
        driving = agreed
    return qdd, force, rod, driving


MODE_PASSES = 2
"""Passes of the screws' modes: a guess from T omega, then F v's; the engine's the same."""

ELECTRIC_COLUMNS = (
    "t",
    *(f"{name}{k}" for name in ("q", "qd", "force") for k in range(1, 5)),
    *(f"motor_{name}{k}" for name in ("speed", "torque", "power") for k in range(1, 5)),
    "battery_power",
    "battery_soc",
    *(f"motor_{name}{k}" for name in ("limit", "overspeed") for k in range(1, 5)),
    "error",
)
"""The columns of ``simulate --actuation electric`` (s, rad, rad/s, N, rad/s, N m, W, W, 1,
flags 0 or 1, m)."""


@dataclass(frozen=True, repr=False)
class ElectricPiece(Frozen):
    """A piece of an electric simulation at ``t`` (N,): ``q``, ``qd``, rod ``force``, motor
    ``speed`` and ``torque`` (held), each (N, 4); ``acceleration`` qdd (N, 4); ``rod`` the
    rods' accelerations (m/s^2, (N, 4)); the power ``flows``; ``soc`` the battery's state of
    charge after each sample (N,), 1 at the start; ``limited`` and ``overspeed`` flags
    (N, 4); ``error`` point 3's distance from its reference (m)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    acceleration: np.ndarray
    rod: np.ndarray
    force: np.ndarray
    speed: np.ndarray
    torque: np.ndarray
    flows: Flows
    soc: np.ndarray
    limited: np.ndarray
    overspeed: np.ndarray
    error: np.ndarray

    def matrix(self) -> np.ndarray:
        """The piece as rows of ELECTRIC_COLUMNS."""
        return np.column_stack(
            [
                self.t,
                self.q,
                self.qd,
                self.force,
                self.speed,
                self.torque,
                self.torque * self.speed,
                self.flows.chemical,
                self.soc,
                self.limited,
                self.overspeed,
                self.error,
            ]
        )


def electric_pieces(
    plant: ExcavatorModel,
    controller: ElectricController,
    battery: Battery,
    reference: Callable[[int, int], Reference],
    x0: np.ndarray,
    steps: int,
    integrator: str = "rk4",
    chunk: int = 8192,
) -> Iterator[ElectricPiece]:
    """The plant tracking ``reference(start, stop)`` from state ``x0`` (q, qd) for ``steps``
    steps, in pieces of ``chunk`` samples, on the NumPy path: memory does not grow with the
    steps."""
    step, drive = INTEGRATORS[integrator], controller.drive
    x, charge = np.asarray(x0, dtype=float), _Charge(battery)
    for start in range(0, steps + 1, chunk):
        piece = reference(start, min(start + chunk, steps + 1))
        count = len(piece.q)
        states, torques = np.empty((count, 8)), np.empty((count, 4))
        limited = np.zeros((count, 4))
        qdd, force, rod = np.empty((count, 4)), np.empty((count, 4)), np.empty((count, 4))
        for j in range(count):
            i, states[j] = start + j, x
            torque, flag = controller.torques(x[:4], x[4:], piece.at(i * piece.dt))
            torques[j], limited[j] = torque, flag
            qdd[j], force[j], rod[j], modes = accelerations(plant, drive, x[:4], x[4:], torque)
            if i < steps:

                def f(
                    _t: float, s: np.ndarray, torque: np.ndarray = torque, modes: Any = modes
                ) -> np.ndarray:
                    held = accelerations(plant, drive, s[:4], s[4:], torque, modes)[0]
                    return np.concatenate([s[4:], held])

                x = step(f, i * piece.dt, x, piece.dt)
        yield _piece(
            plant, drive, charge, start, piece, states, (torques, qdd, force, rod, limited)
        )


def engine_electric_pieces(
    plant: ExcavatorModel,
    controller: ElectricController,
    battery: Battery,
    reference: Callable[[int, int], Reference],
    x0: np.ndarray,
    steps: int,
    chunk: int = 8192,
    loads: tuple[np.ndarray, np.ndarray] | None = None,
) -> Iterator[ElectricPiece]:
    """``electric_pieces`` (RK4) on the engine (``excavator.engine.electric``, the extra
    ``[engine]``): the same controller, plant and integrator, generated as C. ``loads``,
    per sample (steps + 1), are a force on the teeth (N, frame I; (n, 3)), which the
    controller feeds forward, and the payload (kg; (n,)), of plant and controller alike; by
    default none and the models' own."""
    from excavator.engine.electric import build_electric_engine, electric_numbers, step_chunk

    engine = build_electric_engine(plant)
    numbers, drive = electric_numbers(controller.drive), controller.drive
    gains = (controller.kp, controller.kd)
    n = steps + 1
    tip, payload = loads if loads is not None else (np.zeros((n, 3)), None)
    masses = (
        np.full(n, plant.payload_mass) if payload is None else payload,
        np.full(n, controller.model.payload_mass) if payload is None else payload,
    )
    x, charge = np.asarray(x0, dtype=float), _Charge(battery)
    for start in range(0, steps + 1, chunk):
        piece = reference(start, min(start + chunk, steps + 1))
        parts: list[tuple[np.ndarray, ...]] = []
        here = slice(start, start + len(piece.q))
        given = (tip[here], masses[0][here], masses[1][here])
        for first in range(0, len(piece.q), CHUNK_STEPS):
            after, *rest = step_chunk(engine, piece, first, x, given, gains, numbers)
            parts.append((np.vstack([x[None], after[:-1]]), *rest))
            x = after[-1]
        states, *columns = (np.concatenate(c) for c in zip(*parts, strict=True))
        yield _piece(plant, drive, charge, start, piece, states, tuple(columns))


CHUNK_STEPS = 250
"""Steps per call of the engine's electric rollout (``excavator.engine.engine.CHUNK``)."""


class _Charge:
    """The battery's state of charge carried from piece to piece: trapezoids of the
    chemical power between samples."""

    def __init__(self, battery: Battery) -> None:
        self.battery, self.soc = battery, 1.0
        self.last: float | None = None

    def after(self, chemical: np.ndarray, dt: float) -> np.ndarray:
        joined = chemical if self.last is None else np.concatenate([[self.last], chemical])
        used = np.cumsum((joined[1:] + joined[:-1]) / 2) * dt
        drawn = used if self.last is not None else np.concatenate([[0.0], used])
        soc = self.soc - drawn / self.battery.capacity
        self.soc, self.last = float(soc[-1]), float(chemical[-1])
        return soc


def _piece(
    plant: ExcavatorModel,
    drive: Drive,
    charge: _Charge,
    start: int,
    piece: Reference,
    states: np.ndarray,
    columns: tuple[np.ndarray, ...],
) -> ElectricPiece:
    """An ElectricPiece of the samples' ``states`` (n, 8) and, at each, the held torques,
    qdd, rod forces, rods' accelerations, clipping flags and, from the engine, the motors'
    speeds (``columns``)."""
    torques, qdd, force, rod, limited, *speeds = columns
    q, qd = states[:, :4], states[:, 4:]
    speed = speeds[0] if speeds else drive.speed(rod_state(plant, q)[0] * qd)
    power = flows(drive, charge.battery, torques, speed)
    soc = charge.after(power.chemical, piece.dt)
    point3 = link_poses(plant.params, q)["bucket"][1]
    error = np.linalg.norm(point3 - link_poses(plant.params, piece.q)["bucket"][1], axis=1)
    t = (start + np.arange(len(q))) * piece.dt
    overspeed = np.abs(speed) >= drive.max_speed
    return ElectricPiece(
        t, q, qd, qdd, rod, force, speed, torques, power, soc, limited, overspeed, error
    )
