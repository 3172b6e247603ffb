"""The move path of the paper (eq. 33): point 3's position, velocity and acceleration."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from excavator.machine.parameters import Parameters

from excavator.frozen import Frozen

__all__ = [
    "AMPLITUDE",
    "BUCKET_PITCH",
    "CENTRE",
    "MOVE_PERIOD",
    "PathSamples",
    "machine_move",
    "move_path",
]


MOVE_PERIOD = 3.0
"""Period of the move path of eq. 33 (s): x repeats every 1.5 s, z every 3 s."""


BUCKET_PITCH = -np.pi
"""theta2 + theta3 + theta4 during the move operation (rad), eq. 39: bucket kept level."""


CENTRE, AMPLITUDE = (2.0, 0.76), 0.40
"""m: eq. 33's centre (x0, y0) of the figure-of-eight and its amplitude."""


_OMEGA_Z = 2 * np.pi / 3  # eq. 33, rad/s


_OMEGA_X = 2 * _OMEGA_Z


@dataclass(frozen=True, repr=False)
class PathSamples(Frozen):
    """Point 3 in frame I at times ``t`` (s): position (m), velocity (m/s), acceleration (m/s^2).

    Arrays ``p``, ``pd``, ``pdd`` have shape (N, 3).
    """

    t: np.ndarray
    p: np.ndarray
    pd: np.ndarray
    pdd: np.ndarray


def _columns(*columns: np.ndarray) -> np.ndarray:
    """An (N, k) array stored column by column (Fortran order), so that each column is
    contiguous: the vectorised formulas below work column-wise."""
    return np.stack(columns).T


def _empty(n: int, k: int) -> np.ndarray:
    return np.empty((k, n)).T


def move_path(t: np.ndarray, move: dict[str, Any] | None = None) -> PathSamples:
    """The move operation's path of point 3 (eq. 33) and its exact time derivatives.

    x3 = 0.40 sin(4 pi t / 3) + 2, y3 = 0.76, z3 = 0.40 cos(2 pi t / 3), in m, t in s; or,
    for a parameter file's ``move`` section (a figure-of-eight of eq. 33's form fitted to
    another machine, ``fitted_move``), its ``centre`` (x0, y0) and ``amplitude`` in place of
    (2, 0.76) and 0.40. A move with ``side`` true (a machine whose swing is fixed) is drawn
    in the side view: x3 as above, y3 = y0 + a cos(2 pi t / 3), z3 = 0.
    """
    x0, y0, a = (*CENTRE, AMPLITUDE) if move is None else (*move["centre"], move["amplitude"])
    t = np.asarray(t, dtype=float)
    sz, cz = np.sin(_OMEGA_Z * t), np.cos(_OMEGA_Z * t)
    sx, cx = 2 * sz * cz, 1 - 2 * sz * sz  # omega_x = 2 omega_z: double angles
    zero = np.zeros_like(t)
    p = [a * sx + x0, zero + y0, a * cz]
    pd = [a * _OMEGA_X * cx, zero, -a * _OMEGA_Z * sz]
    pdd = [-a * _OMEGA_X**2 * sx, zero, -a * _OMEGA_Z**2 * cz]
    if move is not None and move.get("side"):  # in the side view: z's term moves to y
        p, pd, pdd = [p[0], p[2] + y0, zero], [pd[0], pd[2], zero], [pdd[0], pdd[2], zero]
    return PathSamples(t, _columns(*p), _columns(*pd), _columns(*pdd))


def machine_move(params: Parameters) -> dict[str, Any] | None:
    """The move of ``params`` for ``move_path``: its ``move`` section, or None for the
    paper's path (eq. 33), which swings the boom and so needs a swing (ParameterError, one
    line, on a machine whose swing is fixed)."""
    if params.move is None and params.swing_fixed:
        from excavator.errors import ParameterError

        raise ParameterError(
            f"{params.path.name}: the move operation (eq. 33) swings the boom, and this "
            "machine's swing is fixed: add a move section of its own (excavator fit-move "
            "writes one, in the side view)"
        )
    return params.move
