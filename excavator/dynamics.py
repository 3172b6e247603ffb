"""Inverse dynamics through Pinocchio: RNEA (torques), CRBA (mass matrix), gravity, Coriolis.

All functions take batches: q, qd, qdd of shape (N, 4) in rad, rad/s, rad/s^2, and return
torques in N m. The payload is part of the bucket body (a fixed link folded into it), so it
enters every term as eq. 32 does.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .model import ExcavatorModel

__all__ = ["coriolis_matrix", "gravity_torques", "inverse_dynamics", "mass_matrix"]


def _batch(x: np.ndarray) -> np.ndarray:
    return np.atleast_2d(np.asarray(x, dtype=float))


def inverse_dynamics(model: ExcavatorModel, q: np.ndarray, qd: np.ndarray,
                     qdd: np.ndarray) -> np.ndarray:
    """Joint torques tau = M(q) qdd + C(q, qd) qd + g(q) (N m), shape (N, 4), by batch RNEA.

    This is the torque the actuators supply, tau_k of eqs. 11, 15 and 16.
    """
    q, qd, qdd = _batch(q), _batch(qd), _batch(qdd)
    tau = pin.rneaInParallel(model.threads, model.pool, np.asfortranarray(q.T),
                             np.asfortranarray(qd.T), np.asfortranarray(qdd.T))
    return tau.T  # (N, 4), a view: no copy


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
    return np.array([pin.computeCoriolisMatrix(model.model, model.data, qi, vi).copy()
                     for qi, vi in zip(q, qd, strict=True)])
