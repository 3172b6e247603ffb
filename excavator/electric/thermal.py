"""A first-order thermal model of each motor: its temperature rise relaxes with one time
constant tau towards a steady rise that goes with the torque squared, (T / T_S1)^2 times the
rise at which the S1 (continuous) torque at standstill holds it at its limit. A motor rated S2
for t minutes from cold reaches the limit at t with its S2 torque, so
1 - exp(-t / tau) = (T_S1 / T_S2)^2 (IEC 60034-1's duty types read as this model). One tau
is fitted to both S2 ratings at standstill. No Pinocchio.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from excavator.electric.drive import Drive
from excavator.frozen import Frozen
from excavator.machine.parameters import Parameters

__all__ = ["RATED_MINUTES", "Repeated", "Thermal", "heating", "repeated", "rise", "thermal_of"]

RATED_MINUTES = {"S2_60": 60.0, "S2_30": 30.0}
"""The minutes of each S2 duty, from cold."""


@dataclass(frozen=True, repr=False)
class Thermal(Frozen):
    """A motor's time constant ``tau`` (s), fitted; the ``ambient``, ``start`` and ``limit``
    temperatures (degC, the parameter file's assumptions); and the minutes each S2 rating
    takes to reach the limit with the fitted tau (``reproduced``)."""

    tau: float
    ambient: float
    start: float
    limit: float
    reproduced: dict[str, float]


def _fractions(drive: Drive) -> dict[str, float]:
    """(T_S1 / T_S2)^2 at standstill, for each S2 duty."""
    s1 = drive.limit("S1", np.zeros(1))[0]
    return {duty: (s1 / drive.limit(duty, np.zeros(1))[0]) ** 2 for duty in RATED_MINUTES}


def thermal_of(params: Parameters, drive: Drive) -> Thermal:
    """The Thermal of a machine: tau fitted to its S2 ratings at standstill by least squares
    on their relative times, t_k = tau a_k with a_k = -ln(1 - (T_S1 / T_S2,k)^2), so
    tau = sum(a_k / t_k) / sum((a_k / t_k)^2)."""
    e = params.electric
    assert e is not None, "drive_of checks the section first"
    a = {duty: -math.log(1 - share) for duty, share in _fractions(drive).items()}
    per = [a[duty] / (60 * minutes) for duty, minutes in RATED_MINUTES.items()]
    tau = sum(per) / sum(x * x for x in per)
    reproduced = {duty: tau * a[duty] / 60 for duty in RATED_MINUTES}
    t = e["thermal"]
    return Thermal(tau, t["ambient"], t["start"], t["limit"], reproduced)


def heating(drive: Drive, torque: np.ndarray) -> np.ndarray:
    """The steady rise of each motor as a share of its limit's, (T / T_S1(0))^2, of torques
    ``torque`` (N m); 0 where there is no motor. The copper's loss alone, at the standstill
    rating: the losses that make the S1 curve fall with speed are left out."""
    s1 = drive.limit("S1", np.zeros(1))[0]
    return np.nan_to_num((torque / s1) ** 2)


def rise(thermal: Thermal, share: np.ndarray, dt: float, start: np.ndarray) -> np.ndarray:
    """Temperatures (degC) at the end of each of the samples' steps of ``dt`` (s), from
    ``start`` (degC per motor), the heating ``share`` (N, 4) held over each step: the exact
    step of the first-order model, theta_ss + (theta - theta_ss) exp(-dt / tau)."""
    decay = math.exp(-dt / thermal.tau)
    steady = thermal.ambient + (thermal.limit - thermal.ambient) * share
    out = np.empty_like(share)
    theta = np.asarray(start, dtype=float)
    for k in range(len(share)):  # a recurrence: each step needs the last
        theta = steady[k] + (theta - steady[k]) * decay
        out[k] = theta
    return out


def _first_cycle(
    a: np.ndarray, rises: np.ndarray, settled: float, start: float, limit: float
) -> int | None:
    """The first cycle (from 0) in which one motor's rise reaches ``limit``, the cycles
    starting at settled + (start - settled) a(P)^n: the peak of a cycle grows with its
    starting rise, which moves monotonically towards ``settled``; None if it never does."""

    def reaches(cycle: int) -> bool:
        theta = settled + (start - settled) * a[-1] ** cycle
        return bool((theta * a + rises).max() >= limit)

    if reaches(0):
        return 0
    high = 1
    while not reaches(high):
        high *= 2
        if high > 2**40:
            return None
    low = high // 2  # reaches(low) is False, reaches(high) True
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (low, middle) if reaches(middle) else (middle, high)
    return high


@dataclass(frozen=True)
class Repeated:
    """A cycle repeated without end: per motor, its ``steady`` highest temperature (degC)
    once the cycles have settled, whether it stays under the limit (``continuous``), and
    if not the ``hours`` until it first reaches the limit from the start temperature."""

    steady: np.ndarray
    continuous: np.ndarray
    hours: np.ndarray


def repeated(thermal: Thermal, share: np.ndarray, dt: float) -> Repeated:
    """What a cycle of heating ``share`` (N, 4, each held over dt s) does repeated: the model
    is linear, so a cycle from temperature theta_n gives theta(t) = theta_n a(t) + b(t), with
    a(t) = exp(-t / tau) and b(t) the cycle's response from 0 rise; the cycles settle at
    theta_n = b(P) / (1 - a(P)). Exact, ripple within the cycle included."""
    n = len(share)
    a = np.exp(-dt * np.arange(1, n + 1) / thermal.tau)[:, None]
    rises = rise(thermal, share, dt, np.full(share.shape[1], thermal.ambient)) - thermal.ambient
    settled = rises[-1] / (1 - a[-1])  # rise at the start of each settled cycle
    steady = thermal.ambient + (settled * a + rises).max(axis=0)
    hours = np.full(share.shape[1], np.inf)
    start = thermal.start - thermal.ambient
    for k in np.flatnonzero(steady >= thermal.limit):
        cycles = _first_cycle(
            a[:, 0], rises[:, k], settled[k], start, thermal.limit - thermal.ambient
        )
        if cycles is not None:
            theta = settled[k] + (start - settled[k]) * a[-1, 0] ** cycles
            within = int(
                np.argmax(theta * a[:, 0] + rises[:, k] >= thermal.limit - thermal.ambient)
            )
            hours[k] = (cycles * n + within + 1) * dt / 3600
    return Repeated(steady, steady < thermal.limit, hours)
