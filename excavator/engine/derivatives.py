"""Exact derivatives of the step engine, for control (MPC) and identification.

- ``step``: one RK4 step of dt under held cylinder forces u (N), x = (q, qd), and its
  Jacobians d x_next / d x and d x_next / d u;
- ``forces``: the cylinder forces of eq. 19, F = ID(q, qd, qdd) / (dl/dq), and their
  Jacobians in q, qd and qdd (diagonal dl/dq, so each row divides by its own lever);
- ``forward``: ABA's qdd and its Jacobians in q, qd and tau, as Pinocchio's
  ``computeABADerivatives`` gives them.

They are casadi's algorithmic derivatives of the expressions in ``excavator.engine.symbolic``,
exact to round-off; the tests hold them to central differences and to Pinocchio's derivative
algorithms. Built uncompiled on first use (their C is large: compiling it takes seconds).
"""

from __future__ import annotations

from typing import Any

import casadi as ca

from excavator.dynamics.algorithms import formulation_chain
from excavator.dynamics.model import ExcavatorModel
from excavator.engine import symbolic
from excavator.engine.engine import payload_point

__all__ = ["Derivatives", "derivatives"]


class Derivatives:
    """The derivative functions of one machine (module docstring), casadi Functions."""

    def __init__(self, step: Any, forces: Any, forward: Any) -> None:
        self.step, self.forces, self.forward = step, forces, forward


def derivatives(model: ExcavatorModel) -> Derivatives:
    """The exact derivative functions of ``model``'s machine, its payload a runtime input."""
    chain, points = formulation_chain(model)
    payload = payload_point(chain, points)
    sym = ca.SX.sym
    q, qd, qdd, tau, u, mass, dt = (
        sym("q", 4),
        sym("qd", 4),
        sym("qdd", 4),
        sym("tau", 4),
        sym("u", 4),
        sym("m"),
        sym("dt"),
    )
    _, dl_dq = symbolic.cylinder_lengths(model.params, q)
    accel = symbolic.forward_dynamics(chain, payload, q, qd, tau, mass)
    forward = ca.Function(
        "forward",
        [q, qd, tau, mass],
        [accel, ca.jacobian(accel, q), ca.jacobian(accel, qd), ca.jacobian(accel, tau)],
    )
    force = symbolic.inverse_dynamics(chain, payload, q, qd, qdd, mass) / dl_dq
    forces = ca.Function(
        "forces",
        [q, qd, qdd, mass],
        [force, ca.jacobian(force, q), ca.jacobian(force, qd), ca.jacobian(force, qdd)],
    )
    x = sym("x", 8)

    def f(state: Any) -> Any:
        _, lever = symbolic.cylinder_lengths(model.params, state[:4])
        a = symbolic.forward_dynamics(chain, payload, state[:4], state[4:], u * lever, mass)
        return ca.vertcat(state[4:], a)

    k1 = f(x)
    k2 = f(x + dt / 2 * k1)
    k3 = f(x + dt / 2 * k2)
    after = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + f(x + dt * k3))
    step = ca.Function(
        "step", [x, u, mass, dt], [after, ca.jacobian(after, x), ca.jacobian(after, u)]
    )
    return Derivatives(step, forces, forward)
