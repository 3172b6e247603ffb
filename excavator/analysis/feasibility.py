"""Whether a motion is feasible for the cylinders: within their strokes, under the relief
pressure on their working sides (``excavator.hydraulics.circuit.duty``) and away from toggle.
The strokes, the relief pressure and the toggle threshold are assumptions of the parameter
file, not the paper's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from excavator.analysis.operation import Operation
from excavator.frozen import Frozen
from excavator.hydraulics.circuit import Duty
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.hydraulics.forces import per_cylinder
from excavator.machine.parameters import Parameters

__all__ = ["Feasibility", "Violation", "feasibility"]


@dataclass(frozen=True)
class Violation:
    """One cylinder breaking one limit: ``kind`` is "stroke", "relief" or "toggle"; it
    starts at ``start`` (s) and is worst, by ``amount`` (m, Pa or m/rad), at ``worst`` (s).
    Or the whole machine ("machine") tipping: ``kind`` "tipping", ``amount`` the lowest
    stability margin (m, negative)."""

    kind: str
    cylinder: str
    start: float
    worst: float
    amount: float

    def describe(self) -> str:
        """One line: which cylinder, when and by how much."""
        what = {
            "stroke": ("outside its stroke", 1e3, "mm"),
            "relief": ("above relief pressure", 1e-6, "MPa"),
            "toggle": ("near toggle (|dl/dq| under the threshold)", 1e3, "mm/rad"),
            "tipping": ("would tip: its centre of pressure leaves the support", -1e3, "mm"),
        }
        text, scale, unit = what[self.kind]
        who = "machine" if self.kind == "tipping" else f"{self.cylinder} cylinder"
        return (
            f"{who} {text} from t = {self.start:.3f} s, by up to "
            f"{self.amount * scale:.3g} {unit} at t = {self.worst:.3f} s"
        )


@dataclass(frozen=True, repr=False)
class Feasibility(Frozen):
    """Per sample, (N, 4): ``stroke`` how far the length is outside [min, max] (m, 0 inside),
    ``relief`` how far the pressure is above relief (Pa, 0 below), ``toggle`` how far |dl/dq|
    is under the toggle threshold (m/rad, 0 above); NaN where a machine has no such limit
    (no circuit, a fixed swing's cylinder)."""

    stroke: np.ndarray
    relief: np.ndarray
    toggle: np.ndarray

    def violations(self, t: np.ndarray) -> list[Violation]:
        """Every cylinder and limit that is broken, with when and by how much."""
        out = []
        for kind in ("stroke", "relief", "toggle"):
            excess = getattr(self, kind)
            for k, cylinder in enumerate(CYLINDERS):
                bad = excess[:, k] > 0
                if bad.any():
                    worst = int(np.argmax(excess[:, k]))
                    out.append(
                        Violation(
                            kind,
                            cylinder,
                            float(t[int(np.argmax(bad))]),
                            float(t[worst]),
                            float(excess[worst, k]),
                        )
                    )
        return out


def feasibility(params: Parameters, op: Operation, load: Duty) -> Feasibility:
    """Where the operation leaves a cylinder's stroke, exceeds the relief pressure, or brings
    a cylinder near toggle (|dl/dq| below the parameter file's threshold)."""
    low, high = per_cylinder(params, "min_length"), per_cylinder(params, "max_length")
    stroke = np.maximum(low - op.length, 0) + np.maximum(op.length - high, 0)
    if params.circuit is None:  # no relief, no threshold: nothing to check (NaN, absent)
        absent = np.full_like(stroke, np.nan)
        return Feasibility(stroke, absent, absent)
    relief = np.maximum(load.pressure - params.relief_pressure, 0)
    toggle = np.maximum(params.toggle_threshold - np.abs(op.dl_dq), 0)
    return Feasibility(stroke, relief, toggle)
