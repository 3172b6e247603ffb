"""Hydraulic and electric actuation side by side, on one machine and one motion.

The electric machine is sized by one rule (``electric_variant``): a given motor (another
machine's ``electric`` section, eXact's by default) on every actuator, each screw's lead the
longest whose peak force at standstill, 2 pi T_peak(0) eta / lead, covers the hydraulic
cylinder's ISO 6015 force (its relief pressure on its cap side, p A_cap); a longer lead
would be faster but weaker. The motion is then feasible for it where each rod's top speed
stays under lead omega_max / (2 pi).

The motion is the move slowed uniformly to the shortest period that the circuit follows
(``shortest_period``): point 3 within FOLLOWS of its path after the first second, found by
bisection to PERIOD_STEP.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import TypeVar

import numpy as np

from excavator.errors import ParameterError
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.hydraulics.forces import relief_force_limits
from excavator.machine.parameters import Parameters, require_hydraulic

__all__ = [
    "FOLLOWS",
    "PERIOD_STEP",
    "electric_variant",
    "shortest_period",
    "shortest_run",
    "top_speeds",
]

FOLLOWS = 0.01
"""m: how close point 3 must stay to its path after the first second for a circuit to
follow a motion (our choice: a grading tolerance of a centimetre)."""
PERIOD_STEP = 0.1
"""s: the bisection's resolution of the shortest period."""


def electric_variant(params: Parameters, motor: Parameters) -> Parameters:
    """``params`` with its hydraulic cylinders replaced by electric actuators: ``motor``'s
    electric section on each, the leads by the module docstring's rule (m per revolution)."""
    require_hydraulic(params, "sizing electric actuators against its cylinders")
    if motor.electric is None:
        raise ParameterError(
            f"{motor.path.name}: the motor of the electric actuators comes from a machine's "
            "electric section, and this file has none"
        )
    _, push = relief_force_limits(params)  # p A_cap, N
    peak = float(np.polynomial.polynomial.polyval(0.0, motor.electric["motor"]["peak"]))
    eta = motor.electric["screw"]["efficiency"]
    cylinders = {
        name: {
            **{k: v for k, v in fields.items() if k not in ("bore", "rod")},
            "lead": 2 * np.pi * peak * eta / push[k],
        }
        for k, (name, fields) in enumerate(
            (n, params.cylinders[n]) for n in CYLINDERS if n in params.cylinders
        )
    }
    kinds = dict.fromkeys(cylinders, "electric")
    return dataclasses.replace(
        params, cylinders=cylinders, kinds=kinds, electric=motor.electric, circuit=None
    )


def top_speeds(variant: Parameters) -> np.ndarray:
    """Each electric actuator's top rod speed (m/s), lead omega_max / (2 pi), (4,)."""
    assert variant.electric is not None
    top = variant.electric["motor"]["max_speed"]
    return np.array(
        [
            variant.cylinders[n]["lead"] * top / (2 * np.pi) if n in variant.cylinders else np.nan
            for n in CYLINDERS
        ]
    )


def shortest_period(
    follows: Callable[[float], bool],
    low: float = 3.0,
    high: float = 6.0,
    limit: float = 60.0,
    step: float = PERIOD_STEP,
) -> float:
    """The shortest period (s) at which ``follows(period)`` holds, by doubling ``high`` until
    it does and bisecting to ``step``; ``low`` itself if it holds there. (Of any measure of
    slowness: the cycle's is a factor on its durations.)"""
    if follows(low):
        return low
    while not follows(high):
        low, high = high, 2 * high
        if high > limit:
            raise ValueError(f"nothing up to {limit:g} is followed")
    while high - low > step:
        middle = (low + high) / 2
        low, high = (low, middle) if follows(middle) else (middle, high)
    return high


Run = TypeVar("Run")


def shortest_run(
    run: Callable[[float], Run],
    passes: Callable[[Run], bool],
    low: float = 3.0,
    high: float = 6.0,
    limit: float = 60.0,
    step: float = PERIOD_STEP,
) -> tuple[float, Run]:
    """``shortest_period`` of ``passes(run(x))``, and the run there: kept, not run again.
    The value found is always the last one that passed, so only that run is kept."""
    kept: dict[float, Run] = {}

    def follows(x: float) -> bool:
        result = run(x)
        if not passes(result):
            return False
        kept.clear()
        kept[x] = result
        return True

    found = shortest_period(follows, low, high, limit, step)
    return found, kept[found]
