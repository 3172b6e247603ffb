"""The machine's equations as casadi expressions: dynamics from the Pinocchio model's own
placements and inertias, and the cylinders' closed forms (eqs. 19-29).

The pip ``pin`` wheel has no ``pinocchio.casadi``, so the dynamics are written here, once, as
the recursive Newton-Euler algorithm over the chain that ``excavator.dynamics`` reads from the
Pinocchio model (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, section 5.3, in body
frames). The payload is a runtime input: a point mass at the bucket's centre of mass (eq. 32),
so one expression serves every payload. The mass matrix is the Jacobian of RNEA in qdd (RNEA
is linear in qdd) and the forward dynamics solve M qdd = tau - RNEA(q, qd, 0). Pinocchio stays
the reference: the tests hold these to ``pin.rnea``, ``pin.crba`` and ``pin.aba``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from excavator.dynamics.formulations import Chain, PointMass
from excavator.machine.parameters import Parameters

__all__ = [
    "Tip",
    "cylinder_lengths",
    "forward_dynamics",
    "inverse_dynamics",
    "mass_matrix",
    "plant",
    "rk4",
]

SX = Any  # casadi.SX: casadi ships no types


def _rotation(axis: np.ndarray, angle: SX) -> SX:
    """Rodrigues' rotation by ``angle`` about the unit ``axis`` (a constant)."""
    k = ca.SX(
        np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    )
    return ca.SX.eye(3) + ca.sin(angle) * k + (1 - ca.cos(angle)) * (k @ k)


@dataclass(frozen=True)
class Tip:
    """Where an external force acts: ``lever`` (m) on body ``body``, and the rotation
    ``world_from_input`` that takes the force (as a user gives it) into the model's world."""

    body: int
    lever: np.ndarray
    world_from_input: np.ndarray


def inverse_dynamics(
    chain: Chain,
    payload: PointMass | None,
    q: SX,
    qd: SX,
    qdd: SX,
    payload_mass: SX,
    tip: Tip | None = None,
    tip_force: SX | None = None,
) -> SX:
    """Joint torques (N m) of eq. 11/15/16 by RNEA, with ``payload_mass`` (kg) at the
    payload's lever on its body; gravity enters as the base's upward acceleration. A
    ``tip_force`` (N) at ``tip`` pushes on the machine: the torques are those of the
    actuators, tau - J_tip^T f, the force carried into each body's frame like gravity."""
    n = len(chain.masses)
    w, dw = ca.SX.zeros(3), ca.SX.zeros(3)
    ao = ca.SX(-chain.gravity)
    push = None if tip is None or tip_force is None else ca.SX(tip.world_from_input) @ tip_force
    rotations, forces, moments = [], [], []
    for i in range(n):
        axis = ca.SX(chain.axes[i])
        r = ca.SX(chain.rotations[i]) @ _rotation(chain.axes[i], q[i])  # body i -> parent
        p = ca.SX(chain.offsets[i])
        ao = r.T @ (ao + ca.cross(dw, p) + ca.cross(w, ca.cross(w, p)))
        w_parent = r.T @ w
        w = w_parent + axis * qd[i]
        dw = r.T @ dw + axis * qdd[i] + ca.cross(w_parent, axis * qd[i])
        f, m = _body(w, dw, ao, chain.masses[i], chain.levers[i], chain.inertias[i])
        if payload is not None and payload.body == i:
            fp, mp = _body(w, dw, ao, payload_mass, payload.lever, np.zeros((3, 3)))
            f, m = f + fp, m + mp
        if tip is not None and push is not None:
            push = r.T @ push
            if tip.body == i:
                f, m = f - push, m - ca.cross(ca.SX(tip.lever), push)
        rotations.append(r)
        forces.append(f)
        moments.append(m)
    tau: list[SX] = [ca.SX(0)] * n
    force, moment = ca.SX.zeros(3), ca.SX.zeros(3)
    for i in reversed(range(n)):
        if i + 1 < n:
            r, p = rotations[i + 1], ca.SX(chain.offsets[i + 1])
            force, moment = r @ force, r @ moment + ca.cross(p, r @ force)
        force, moment = forces[i] + force, moments[i] + moment
        tau[i] = ca.dot(ca.SX(chain.axes[i]), moment)
    return ca.vertcat(*tau)


def _joints(chain: Chain, tip: Tip, q: SX) -> tuple[list[tuple[SX, SX]], SX]:
    """Each joint's axis and origin up to ``tip.body``, and the point ``tip.lever`` on it,
    in the chain's world."""
    rotation, position = ca.SX.eye(3), ca.SX.zeros(3)
    joints = []
    for i in range(tip.body + 1):
        position = position + rotation @ ca.SX(chain.offsets[i])
        rotation = rotation @ ca.SX(chain.rotations[i])
        joints.append((rotation @ ca.SX(chain.axes[i]), position))
        rotation = rotation @ _rotation(chain.axes[i], q[i])
    return joints, position + rotation @ ca.SX(tip.lever)


def point_position(chain: Chain, tip: Tip, q: SX) -> SX:
    """The position (m) of the point ``tip.lever`` on body ``tip.body``, in the frame the
    force at ``tip`` is given in (frame I for the tooth tip), from the chain's origin."""
    _, point = _joints(chain, tip, q)
    return ca.SX(tip.world_from_input).T @ point


def point_velocity(chain: Chain, tip: Tip, q: SX, qd: SX) -> SX:
    """The velocity (m/s) of the point ``tip.lever`` on body ``tip.body``, in the frame the
    force at ``tip`` is given in (``world_from_input`` undone): the sum over its joints of
    qd_i a_i x (p - o_i), a_i the joint's axis and o_i its origin, in the chain's world."""
    joints, point = _joints(chain, tip, q)
    velocity = ca.SX.zeros(3)
    for i, (axis, origin) in enumerate(joints):
        velocity = velocity + qd[i] * ca.cross(axis, point - origin)
    return ca.SX(tip.world_from_input).T @ velocity


def _body(
    w: SX, dw: SX, ao: SX, mass: Any, lever: np.ndarray, inertia: np.ndarray
) -> tuple[SX, SX]:
    """Force and moment about the body's origin that its motion needs (Newton and Euler)."""
    c = ca.SX(lever)
    a = ao + ca.cross(dw, c) + ca.cross(w, ca.cross(w, c))
    force = mass * a
    spin = ca.SX(inertia)
    return force, spin @ dw + ca.cross(w, spin @ w) + ca.cross(c, force)


def mass_matrix(chain: Chain, payload: PointMass | None, q: SX, payload_mass: SX) -> SX:
    """M(q) (kg m^2): the Jacobian of RNEA in qdd, which it is linear in."""
    qdd = ca.SX.sym("qdd", q.shape[0])
    zero = ca.SX.zeros(q.shape[0])
    tau = inverse_dynamics(chain, payload, q, zero, qdd, payload_mass)
    return ca.jacobian(tau, qdd)


def forward_dynamics(
    chain: Chain,
    payload: PointMass | None,
    q: SX,
    qd: SX,
    tau: SX,
    payload_mass: SX,
    tip: Tip | None = None,
    tip_force: SX | None = None,
) -> SX:
    """Joint accelerations (rad/s^2) under ``tau`` (and a ``tip_force`` at ``tip``, as in
    ``inverse_dynamics``): M(q) qdd = tau - RNEA(q, qd, 0)."""
    zero = ca.SX.zeros(q.shape[0])
    bias = inverse_dynamics(chain, payload, q, qd, zero, payload_mass, tip, tip_force)
    return ca.solve(mass_matrix(chain, payload, q, payload_mass), tau - bias)


def _triangle(a: float, b: float, alpha: SX) -> SX:
    """Law of cosines: the side (m) opposite the angle ``alpha`` between sides a and b."""
    return ca.sqrt(a**2 + b**2 - 2 * a * b * ca.cos(alpha))


def cylinder_lengths(params: Parameters, q: SX) -> tuple[SX, SX]:
    """Cylinder lengths (m) and dl/dq (m/rad), each (4,), of eqs. 20-29 at ``q`` (symbols or
    expressions): the closed forms of ``excavator.hydraulics`` written again in casadi; dl/dq
    is their exact derivative."""
    angles = ca.SX.sym("q", 4)
    length = _lengths(params, angles)
    function = ca.Function("cylinders", [angles], [length, ca.diag(ca.jacobian(length, angles))])
    length, dl_dq = function(q)
    return length, dl_dq


def _lengths(params: Parameters, q: SX) -> SX:
    c = params.cylinders
    sw, bm, st, bk = c["swing"], c["boom"], c["stick"], c["bucket"]
    l1 = _triangle(sw["l_0C1"], sw["l_0H1"], q[0] + sw["delta_BA"])  # eqs. 20-21
    l2 = _triangle(
        bm["l_1H2"], bm["l_1C2"], math.pi / 2 + q[1] - (bm["delta_L1"] - bm["delta_L2"])
    )  # eqs. 22-23
    l3 = _triangle(
        st["l_2C3"], st["l_2H3"], math.pi - q[2] - (st["delta_BR1"] + st["delta_BR2"])
    )  # eqs. 24-25
    gamma = math.pi - q[3] - (bk["delta_C1"] + bk["delta_C2"])  # eq. 26
    m = _triangle(bk["l_3B2"], bk["l_3B1"], gamma)  # eq. 27
    e = bk["l_B1H4"]
    alpha = (
        ca.acos((bk["l_B2H4"] ** 2 - m**2 - e**2) / (2 * m * e))
        - ca.asin(bk["l_3B2"] * ca.sin(gamma) / m)
        - bk["delta_C3"]
    )  # eq. 28
    return ca.vertcat(l1, l2, l3, _triangle(bk["l_C4B1"], e, alpha))  # eq. 29


def plant(
    params: Parameters,
    chain: Chain,
    payload: PointMass | None,
    state: SX,
    force: SX,
    payload_mass: SX,
    tip: Tip | None = None,
    tip_force: SX | None = None,
) -> SX:
    """x' = (qd, qdd) of the arm driven by cylinder forces ``force`` (N), tau = F dl/dq, and
    pushed by ``tip_force`` at ``tip``."""
    q, qd = state[:4], state[4:]
    _, dl_dq = cylinder_lengths(params, q)
    qdd = forward_dynamics(chain, payload, q, qd, force * dl_dq, payload_mass, tip, tip_force)
    return ca.vertcat(qd, qdd)


def rk4(f: Any, x: SX, dt: SX) -> SX:
    """One classical Runge-Kutta step of x' = f(x), as ``excavator.analysis.simulation``'s."""
    k1 = f(x)
    k2 = f(x + dt / 2 * k1)
    k3 = f(x + dt / 2 * k2)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + f(x + dt * k3))


def euler(f: Any, x: SX, dt: SX) -> SX:
    """One semi-implicit (symplectic) Euler step of x = (q, qd), as
    ``excavator.analysis.simulation``'s: qd first, then q with the new qd."""
    n = x.shape[0] // 2
    qd = x[n:] + dt * f(x)[n:]
    return ca.vertcat(x[:n] + dt * qd, qd)


INTEGRATORS = {"rk4": rk4, "euler": euler}
"""The engine's fixed-step integrators, by the command line's names."""
