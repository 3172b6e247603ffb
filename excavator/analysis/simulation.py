"""Simulation and control: the arm driven by cylinder forces, tracking a trajectory.

The plant is Pinocchio's forward dynamics (ABA) of a model, driven by joint torques
tau = F dl/dq (eq. 19 read forwards) from cylinder forces F. A computed-torque controller
(inverse dynamics as feed-forward, plus joint-space PD, as Koivo et al. 1996 used) commands
the forces at each step of dt, saturated at the relief pressure on each side, and holds them
over the step (a digital controller at 1/dt). The controller may use another model than the
plant's, for instance one without the payload, to show what an unknown load costs.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from excavator.analysis.operation import Operation
from excavator.dynamics.algorithms import forward_dynamics, inverse_dynamics
from excavator.dynamics.model import ExcavatorModel
from excavator.errors import ExcavatorError
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.hydraulics.forces import cylinder_forces, extension_rates, relief_force_limits
from excavator.kinematics.frames import link_poses
from excavator.kinematics.inverse import inverse_kinematics
from excavator.kinematics.path import MOVE_PERIOD, machine_move, move_path
from excavator.kinematics.rates import joint_rates
from excavator.machine.parameters import Parameters

__all__ = [
    "BYTES_PER_STEP",
    "INTEGRATORS",
    "STREAM_STEPS",
    "ComputedTorque",
    "Reference",
    "Simulation",
    "engine_pieces",
    "euler_step",
    "integrate",
    "joined",
    "move_reference",
    "rk4_step",
    "simulate",
    "simulate_pieces",
]

STREAM_STEPS = 8192
"""Samples per piece of a streamed simulation."""
BYTES_PER_STEP = 2048
"""Memory (bytes) one sample of a whole simulation takes, with its playback: an estimate."""

State = np.ndarray  # (q, qd) stacked: shape (2 n,)
Derivative = Callable[[float, State], State]


def rk4_step(f: Derivative, t: float, x: State, dt: float) -> State:
    """One classical Runge-Kutta step of x' = f(t, x): fourth order."""
    k1 = f(t, x)
    k2 = f(t + dt / 2, x + dt / 2 * k1)
    k3 = f(t + dt / 2, x + dt / 2 * k2)
    k4 = f(t + dt, x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def euler_step(f: Derivative, t: float, x: State, dt: float) -> State:
    """One semi-implicit (symplectic) Euler step for x = (q, qd): qd first, then q with the
    new qd. First order, but its energy error stays bounded over long runs."""
    n = len(x) // 2
    qd = x[n:] + dt * f(t, x)[n:]
    return np.concatenate([x[:n] + dt * qd, qd])


INTEGRATORS = {"rk4": rk4_step, "euler": euler_step}


def integrate(
    f: Derivative,
    x0: State,
    dt: float,
    steps: int,
    step: Callable[[Derivative, float, State, float], State] = rk4_step,
) -> np.ndarray:
    """States (steps + 1, len(x0)) at t = 0, dt, ..., steps dt."""
    out = np.empty((steps + 1, len(x0)))
    out[0] = x0
    for i in range(steps):
        out[i + 1] = step(f, i * dt, out[i], dt)
    return out


@dataclass(frozen=True, repr=False)
class Reference(Frozen):
    """A joint trajectory to track, sampled every dt: ``q``, ``qd``, ``qdd`` at the times
    ``(start + i) dt``. The controller reads it at the start of each step only (it holds its
    forces over the step), so no samples between steps are needed."""

    dt: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    start: int = 0

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        i = round(t / self.dt) - self.start
        return self.q[i], self.qd[i], self.qdd[i]

    def piece(self, start: int, stop: int) -> Reference:
        """The samples ``start`` to ``stop`` (exclusive), counted from t = 0."""
        a, b = start - self.start, stop - self.start
        return Reference(self.dt, self.q[a:b], self.qd[a:b], self.qdd[a:b], start)


def move_reference(
    params: Parameters, dt: float, steps: int, start: int = 0, period: float = MOVE_PERIOD
) -> Reference:
    """The move operation (eq. 33, eqs. 34-39) as a Reference at the samples ``start`` to
    ``steps`` (both included) of dt; its figure-of-eight taken in ``period`` (s) instead of
    eq. 33's 3 s: the same path, slowed (or sped up) uniformly."""
    scale = MOVE_PERIOD / period
    path = move_path(np.arange(start, steps + 1) * dt * scale, machine_move(params))
    q = inverse_kinematics(params, path.p)
    rates = joint_rates(params, q, path.pd * scale, path.pdd * scale**2)
    return Reference(dt, q, *rates, start)


@dataclass
class ComputedTorque:
    """tau = ID(q, qd, qdd_ref + kd (qd_ref - qd) + kp (q_ref - q)) on the controller's own
    ``model``, turned into cylinder forces by F = tau / (dl/dq) and saturated at the relief
    pressure: -p A_ann <= F <= p A_cap (unlimited where the machine has no circuit or its
    actuators are not hydraulic). Gains ``kp`` (1/s^2) and ``kd`` (1/s)."""

    model: ExcavatorModel
    kp: float = 400.0
    kd: float = 40.0

    def __post_init__(self) -> None:
        params = self.model.params
        hydraulic = all(params.actuator_kind(name) == "hydraulic" for name in params.cylinders)
        if params.circuit is None or not hydraulic:  # no relief: ideal, unlimited actuators
            self.low, self.high = np.full(4, -np.inf), np.full(4, np.inf)
        else:
            self.low, self.high = relief_force_limits(params)

    def forces(
        self, q: np.ndarray, qd: np.ndarray, reference: tuple[np.ndarray, np.ndarray, np.ndarray]
    ) -> np.ndarray:
        q_ref, qd_ref, qdd_ref = reference
        command = qdd_ref + self.kd * (qd_ref - qd) + self.kp * (q_ref - q)
        tau = inverse_dynamics(self.model, q, qd, command)
        _, dl_dq = cylinder_lengths(self.model.params, q)
        return np.clip(cylinder_forces(tau, dl_dq)[0], self.low, self.high)


@dataclass(frozen=True, repr=False)
class Simulation(Frozen):
    """The simulated motion at ``t`` (N,) in s: ``q`` (rad), ``qd`` (rad/s), each (N, 4);
    ``force`` (N, 4), the cylinder forces (N) held over the step from each sample (the last
    repeats); ``tau`` (N, 4), the joint torques (N m) they apply at each sample; and
    ``error`` (N,), point 3's distance from its reference (m)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    force: np.ndarray
    tau: np.ndarray
    error: np.ndarray
    plant: ExcavatorModel

    def _repr_html_(self) -> str:
        """The peaks and the tracking error, as a notebook shows the simulation."""
        from excavator.analysis.summary import peaks_html

        note = (
            f"point 3's error: {1e3 * self.error[0]:.3f} mm at the start, "
            f"{1e3 * self.error[-1]:.4f} mm at the end"
        )
        span = f"{len(self.t)} steps over {self.t[-1] - self.t[0]:g} s"
        return peaks_html(self.t, self.force, f"Simulation: {span}", note)

    def operation(self) -> Operation:
        """The motion as an Operation (for tables and the viewer): qdd by ABA at each
        sample under the torques applied there (a batch)."""
        qdd = forward_dynamics(self.plant, self.q, self.qd, self.tau)
        length, dl_dq = cylinder_lengths(self.plant.params, self.q)
        return Operation(
            self.t,
            self.q,
            self.qd,
            qdd,
            self.tau,
            length,
            dl_dq,
            extension_rates(dl_dq, self.qd),
            self.force,
        )


def _torques(model: ExcavatorModel, q: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Joint torques tau = F dl/dq (N m), (N, 4), of cylinder forces (N) at poses q; 0 on a
    fixed swing, which has no cylinder (its joint's reaction holds it)."""
    _, dl_dq = cylinder_lengths(model.params, q)
    tau = force * dl_dq
    if model.params.swing_fixed:
        tau[..., 0] = 0.0
    return tau


def _rollout(
    plant: ExcavatorModel,
    controller: ComputedTorque,
    reference: Reference,
    x: State,
    force: np.ndarray | None,
    steps: int,
    step: Callable[[Derivative, float, State, float], State],
) -> tuple[np.ndarray, np.ndarray, State, np.ndarray | None]:
    """States and held forces at the samples of ``reference`` (one piece), from state ``x``;
    the sample ``steps`` is the last, where the previous force is repeated."""
    dt, n, count = reference.dt, len(x) // 2, len(reference.q)
    states, forces = np.empty((count, 2 * n)), np.empty((count, n))
    for j in range(count):
        i = reference.start + j
        states[j] = x
        if i < steps:
            force = controller.forces(x[:n], x[n:], reference.at(i * dt))

            def f(_t: float, s: State, force: np.ndarray = force) -> State:
                tau = _torques(plant, s[:n], force)[0]
                return np.concatenate([s[n:], forward_dynamics(plant, s[:n], s[n:], tau)])

            x = step(f, i * dt, x, dt)
        forces[j] = force
    return states, forces, x, force


def simulate_pieces(
    plant: ExcavatorModel,
    controller: ComputedTorque,
    reference: Callable[[int, int], Reference],
    q0: np.ndarray,
    qd0: np.ndarray,
    steps: int,
    integrator: str = "rk4",
    chunk: int = STREAM_STEPS,
) -> Iterator[Simulation]:
    """``simulate``, yielded in pieces of at most ``chunk`` samples, so that memory does not
    grow with the number of steps. ``reference(start, stop)`` gives the reference at the
    samples ``start`` to ``stop`` (exclusive)."""
    step = INTEGRATORS[integrator]
    x, force = np.concatenate([q0, qd0]), None
    for start in range(0, steps + 1, chunk):
        piece = reference(start, min(start + chunk, steps + 1))
        states, forces, x, force = _rollout(plant, controller, piece, x, force, steps, step)
        n = len(q0)
        yield _piece(plant, start, piece, states[:, :n], states[:, n:], forces)


def _piece(
    plant: ExcavatorModel,
    start: int,
    piece: Reference,
    q: np.ndarray,
    qd: np.ndarray,
    forces: np.ndarray,
) -> Simulation:
    """A Simulation piece at the samples of ``piece`` from ``start``: its states, held forces,
    torques and point 3's error."""
    point3 = link_poses(plant.params, q)["bucket"][1]
    error = np.linalg.norm(point3 - link_poses(plant.params, piece.q)["bucket"][1], axis=1)
    t = (start + np.arange(len(q))) * piece.dt
    return Simulation(t, q, qd, forces, _torques(plant, q, forces), error, plant)


def engine_pieces(
    plant: ExcavatorModel,
    controller: ComputedTorque,
    reference: Callable[[int, int], Reference],
    q0: np.ndarray,
    qd0: np.ndarray,
    steps: int,
    integrator: str = "rk4",
    chunk: int = STREAM_STEPS,
) -> Iterator[Simulation]:
    """``simulate_pieces`` on the step engine (``excavator.engine``, the extra
    ``[engine]``): the same controller and integrator, generated as C (uncompiled where
    there is no compiler), the controller's model the plant's machine with its own payload.
    The controller's gains and payload are ``controller``'s."""
    from excavator.engine import build_engine, rollout

    engine = build_engine(plant)
    x, last = np.concatenate([q0, qd0]), np.zeros((0, len(q0)))
    for start in range(0, steps + 1, chunk):
        stop = min(start + chunk, steps + 1)
        piece = reference(start, stop)
        taken = min(stop, steps) - start  # steps from this piece's samples: all but the last's
        states, forces = rollout(
            engine,
            piece,
            x,
            taken,
            plant.payload_mass,
            controller.model.payload_mass,
            controller.kp,
            controller.kd,
            integrator,
        )
        held = np.vstack([forces, (forces if taken else last)[-1:]])[: stop - start]
        x, last = states[-1], held
        yield _piece(
            plant, start, piece, states[: stop - start, :4], states[: stop - start, 4:], held
        )


def joined(pieces: list[Simulation]) -> Simulation:
    """One Simulation of its ``pieces``, in time order."""

    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(p, name) for p in pieces])

    return Simulation(
        cat("t"), cat("q"), cat("qd"), cat("force"), cat("tau"), cat("error"), pieces[0].plant
    )


def simulate(
    plant: ExcavatorModel,
    controller: ComputedTorque,
    reference: Reference,
    q0: np.ndarray,
    qd0: np.ndarray,
    steps: int,
    integrator: str = "rk4",
) -> Simulation:
    """Track ``reference`` from (q0, qd0) for ``steps`` steps of reference.dt."""
    if steps < 1:
        raise ExcavatorError(f"a simulation needs at least one step, got {steps}")
    (sim,) = simulate_pieces(
        plant, controller, reference.piece, q0, qd0, steps, integrator, chunk=steps + 1
    )
    return sim
