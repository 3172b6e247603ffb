"""Inverse dynamics through Pinocchio: RNEA (torques), CRBA (mass matrix), gravity, Coriolis.

All functions take batches: q, qd, qdd of shape (N, 4) in rad, rad/s, rad/s^2, and return
torques in N m. The payload is part of the bucket body (a fixed link folded into it), so it
enters every term as eq. 32 does.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from excavator.dynamics.model import ExcavatorModel
from excavator.errors import ExcavatorError
from excavator.machine.parameters import require_spatial

if TYPE_CHECKING:
    from excavator.dynamics.formulations import Chain, PointMass

__all__ = [
    "METHODS",
    "STATES_PER_THREAD",
    "coriolis_matrix",
    "formulation_chain",
    "forward_dynamics",
    "gravity_torques",
    "inverse_dynamics",
    "mass_matrix",
    "threads_for",
]


def _batch(x: np.ndarray) -> np.ndarray:
    return np.atleast_2d(np.asarray(x, dtype=float))


METHODS = ("rnea", "lagrange", "kane", "virtual-work")
"""Inverse-dynamics methods: Pinocchio's RNEA, and the paper's three formulations."""
STATES_PER_THREAD = 4096
"""Fewest states worth another of Pinocchio's threads: below it, spawning and the spinning
of idle OpenMP threads cost more than they save (a single state takes ``pin.rnea``)."""


def threads_for(model: ExcavatorModel, states: int) -> int:
    """Threads for a batch of ``states``: one per STATES_PER_THREAD, at most the model's."""
    return max(1, min(model.threads, states // STATES_PER_THREAD))


def still_swing(model: ExcavatorModel, qd: np.ndarray, qdd: np.ndarray) -> None:
    """Refuse, in one line, a motion whose swing moves on a machine with a planar inertia
    (``require_spatial``): its torques would depend on the unknown axes."""
    if model.params.planar_links and (np.any(qd[..., 0] != 0) or np.any(qdd[..., 0] != 0)):
        require_spatial(model.params, "a motion that swings the house (theta1 moves)")


def inverse_dynamics(
    model: ExcavatorModel, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, method: str = "rnea"
) -> np.ndarray:
    """Joint torques tau = M(q) qdd + C(q, qd) qd + g(q) (N m), shape (N, 4).

    This is the torque the actuators supply, tau_k of eqs. 11, 15 and 16. ``method`` is
    "rnea" (Pinocchio's batch RNEA, the default), or one of the paper's formulations in
    NumPy: "lagrange" (eqs. 8-11), "kane" (Gibbs-Appell, eqs. 12-15) or "virtual-work"
    (eqs. 16-18), with the payload added by eq. 32.
    """
    q, qd, qdd = _batch(q), _batch(qd), _batch(qdd)
    still_swing(model, qd, qdd)
    if method != "rnea":
        return _formulation(model, method, q, qd, qdd)
    if len(q) == 1:
        return pin.rnea(model.model, model.data, q[0], qd[0], qdd[0])[None].copy()
    tau = pin.rneaInParallel(
        threads_for(model, len(q)),
        model.pool,
        np.asfortranarray(q.T),
        np.asfortranarray(qd.T),
        np.asfortranarray(qdd.T),
    )
    return tau.reshape(model.model.nv, -1).T  # (N, 4) even for N = 1, a view: no copy


def formulation_chain(model: ExcavatorModel) -> tuple[Chain, list[PointMass]]:
    """The model as a chain for the paper's formulations, and its payload as a point mass.

    The chain's bucket is the bucket's own inertia (``empty_bucket``), so that the payload
    enters as eq. 32 says: a point mass at the bucket's centre of mass.
    """
    from excavator.dynamics.formulations import Chain, PointMass

    chain = Chain.from_model(model.model)
    if model.payload_mass == 0:
        return chain, []
    frame = model.model.frames[model.model.getFrameId("payload", pin.FrameType.BODY)]
    lever = np.array(frame.placement.translation)
    bucket = model.empty_bucket
    body = frame.parentJoint - 1
    masses, levers, inertias = chain.masses.copy(), chain.levers.copy(), chain.inertias.copy()
    masses[body], levers[body], inertias[body] = bucket.mass, bucket.lever, bucket.inertia
    chain = replace(chain, masses=masses, levers=levers, inertias=inertias)
    return chain, [PointMass(body, lever, model.payload_mass)]


def _formulation(
    model: ExcavatorModel, method: str, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> np.ndarray:
    from excavator.dynamics.formulations import FORMULATIONS

    if method not in FORMULATIONS:
        raise ExcavatorError(f"unknown method {method!r}: choose one of {', '.join(METHODS)}")
    chain, points = formulation_chain(model)
    return FORMULATIONS[method](chain, q, qd, qdd, points)


def mass_matrix(model: ExcavatorModel, q: np.ndarray) -> np.ndarray:
    """Joint-space mass matrices M(q) (kg m^2), shape (N, 4, 4), by CRBA, symmetrised."""
    q = _batch(q)
    out = np.empty((len(q), model.model.nv, model.model.nv))
    for i, qi in enumerate(q):
        upper = np.triu(pin.crba(model.model, model.data, qi))
        out[i] = upper + np.triu(upper, 1).T
    return out


def gravity_torques(model: ExcavatorModel, q: np.ndarray) -> np.ndarray:
    """Generalized gravity g(q) (N m), shape (N, 4): the torques that hold the arm still."""
    q = _batch(q)
    return np.array([pin.computeGeneralizedGravity(model.model, model.data, qi) for qi in q])


def coriolis_matrix(model: ExcavatorModel, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """Coriolis and centrifugal matrices C(q, qd) (kg m^2/s), shape (N, 4, 4); C qd is the term."""
    q, qd = _batch(q), _batch(qd)
    return np.array(
        [
            pin.computeCoriolisMatrix(model.model, model.data, qi, vi).copy()
            for qi, vi in zip(q, qd, strict=True)
        ]
    )


def bias_torques(model: ExcavatorModel, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """h(q, qd) = C(q, qd) qd + g(q) (N m), (4,), of one state: Pinocchio's nonlinear
    effects, the torques of a motion at zero acceleration."""
    return pin.nonLinearEffects(model.model, model.data, q, qd)


def held_swing(model: ExcavatorModel, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Joint accelerations (rad/s^2) with the swing held still: the boom, stick and bucket
    rows of M(q) qdd + h(q, qd) = tau solved, the swing's acceleration 0 and its torque the
    joint's reaction. Of one state (4,) or a batch (N, 4), a sample at a time."""
    qs, qds, taus = _batch(q), _batch(qd), _batch(tau)
    out = np.zeros_like(qs)
    for i, mass in enumerate(mass_matrix(model, qs)):
        bias = bias_torques(model, qs[i], qds[i])
        out[i, 1:] = np.linalg.solve(mass[1:, 1:], taus[i, 1:] - bias[1:])
    return out[0] if np.ndim(q) == 1 else out


def forward_dynamics(
    model: ExcavatorModel, q: np.ndarray, qd: np.ndarray, tau: np.ndarray
) -> np.ndarray:
    """Joint accelerations (rad/s^2) under joint torques ``tau`` (N m), by ABA: of one state
    (4,), or of a batch (N, 4) by Pinocchio's batch ABA. On a machine whose swing is fixed
    (FIXED_SWING), the swing is held: ``held_swing``."""
    if model.params.swing_fixed:
        return held_swing(model, q, qd, tau)
    if np.ndim(q) == 1:
        return pin.aba(model.model, model.data, q, qd, tau)
    qdd = pin.abaInParallel(
        threads_for(model, len(q)),
        model.pool,
        np.asfortranarray(np.transpose(q)),
        np.asfortranarray(np.transpose(qd)),
        np.asfortranarray(np.transpose(tau)),
    )
    return qdd.reshape(model.model.nv, -1).T
