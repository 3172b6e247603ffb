"""The hydraulic circuit's numbers and its NumPy form: the circuit of a parameter file
(``Circuit``, ``circuit_of``), the open centre's series passages, a valve's rated flow, the
neutral pump pressure, and the duty of the cylinders along a motion (pressures, flows and
power from forces and rod speeds). The same circuit as casadi expressions, for the hydraulic
simulation, is ``excavator.hydraulics.flows``; both take their areas from ``areas``.

A cylinder pushes (F > 0) with its cap side, of area A_cap = pi D^2 / 4, and pulls with its
rod side, of annulus area A_ann = pi (D^2 - d^2) / 4. The working side is the one that
carries the force. Bores, rods, strokes, the relief pressure and the toggle threshold are
assumptions of the parameter file, not the paper's.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from excavator.frozen import Frozen
from excavator.hydraulics.forces import areas, per_cylinder
from excavator.machine.parameters import JOINT_NAMES, Parameters

__all__ = [
    "CUSHION",
    "EDGES",
    "SEALS",
    "Circuit",
    "Duty",
    "circuit_of",
    "duty",
    "orifice_scale",
    "series_area",
]

EDGES = ("P_A", "B_T", "P_B", "A_T")
"""A valve's metering edges, each with its area per cylinder."""
SEALS = (
    "coulomb",
    "coulomb_per_pressure",
    "breakaway",
    "stribeck_velocity",
    "viscous",
    "leakage",
    "bristle_stiffness",
)
"""The seals' numbers of the parameter file (``excavator.hydraulics.flows.friction``)."""
CUSHION = ("stiffness", "damping")
"""The end cushions' numbers of the parameter file (``excavator.hydraulics.flows``)."""


def series_area(
    squares: Any,
    add: Callable[[Any], Any] = np.sum,
    sqrt: Callable[[Any], Any] = math.sqrt,
) -> Any:
    """The one area (m^2) of passages in series, whose pressure drops add under the orifice
    equation: 1 / A^2 = sum_k 1 / A_k^2, of the passages' squared areas ``squares`` (m^4).
    ``add`` and ``sqrt`` are NumPy's and ``math``'s, or casadi's for expressions."""
    return 1 / sqrt(add(1 / squares))


def orifice_scale(discharge: Any, density: Any, sqrt: Callable[[Any], Any] = math.sqrt) -> Any:
    """C_d sqrt(2 / rho) (m^3/s per m^2 per sqrt(Pa)): the orifice equation's factor,
    Q = C_d A sqrt(2 dp / rho) (``sqrt``: ``math``'s, or casadi's for expressions)."""
    return discharge * sqrt(2 / density)


@dataclass(frozen=True)
class Circuit:
    """The circuit's numbers in SI, per cylinder as arrays (4,) in the order of JOINT_NAMES:
    areas ``cap`` and ``annulus`` (m^2), ``stroke`` (m), edge areas ``edges[name]`` (m^2) for
    EDGES, chamber volumes at x = 0 ``base_a`` and at full stroke ``base_b`` (dead and hose
    volume, m^3); the scalars of the ``hydraulics`` section; and ``open_centre``: open-centre
    valves on a fixed pump (each valve's centre bypass ``bypass`` > 0, m^2), else
    closed-centre valves on a load-sensing pump (every ``bypass`` 0), the circuit's structure.

    ``numbers()`` packs every number into one vector, and ``unpacked`` builds a circuit of
    the same structure from such a vector: of floats, or of casadi symbols, so that one
    compiled hydraulic step serves every circuit of one structure."""

    cap: Any
    annulus: Any
    stroke: Any
    min_length: Any
    edges: dict[str, Any]
    base_a: Any
    base_b: Any
    density: Any
    bulk_modulus: Any
    vapour_pressure: Any
    tank: Any
    pump_flow: Any
    pump_efficiency: Any
    margin: Any
    main_relief: Any
    port_relief: Any
    relief_gradient: Any
    make_up: Any
    discharge: Any
    bandwidth: Any
    overlap: Any
    seals: dict[str, Any]
    cushion: dict[str, Any]
    bypass: Any
    bypass_closing: Any
    pump_line: Any
    open_centre: bool

    def numbers(self) -> np.ndarray:
        """Every number of the circuit, in one vector (the order of the fields; the edges,
        seals and cushion in EDGES, SEALS and CUSHION order)."""
        parts: list[np.ndarray] = []
        for field in fields(self):
            value = getattr(self, field.name)
            if field.name == "edges":
                parts += [np.asarray(value[e], float) for e in EDGES]
            elif field.name in ("seals", "cushion"):
                keys = SEALS if field.name == "seals" else CUSHION
                parts.append(np.array([value[k] for k in keys], float))
            elif field.name != "open_centre":
                parts.append(np.atleast_1d(np.asarray(value, float)))
        return np.concatenate(parts)

    @classmethod
    def unpacked(cls, vector: Any, open_centre: bool) -> Circuit:
        """The circuit of ``numbers()`` ``vector`` (floats or casadi symbols)."""
        values: dict[str, Any] = {}
        at = 0

        def take(size: int) -> Any:
            nonlocal at
            at += size
            return vector[at - size : at] if size > 1 else vector[at - 1]

        for field in fields(cls):
            name = field.name
            if name == "edges":
                values[name] = {e: take(4) for e in EDGES}
            elif name in ("seals", "cushion"):
                values[name] = {k: take(1) for k in (SEALS if name == "seals" else CUSHION)}
            elif name != "open_centre":
                values[name] = take(4 if name in _PER_CYLINDER else 1)
        return cls(**values, open_centre=open_centre)

    def neutral_pressure(self) -> float:
        """An open-centre pump's pressure (Pa) with every spool in neutral: the whole pump flow
        through the centre passages in series (``series_area``), Q = Cd A sqrt(2 (p - p_T) /
        rho), and past the main relief what the passages cannot take through it, G_r (p -
        p_main): with s = sqrt(p - p_T), G_r s^2 + k s - G_r (p_main - p_T) - Q = 0,
        k = Cd A sqrt(2 / rho). The tank pressure for a load-sensing circuit, whose pump line
        is not a state."""
        if not self.open_centre:
            return float(self.tank)
        k = orifice_scale(self.discharge, self.density) * float(series_area(self.bypass**2))
        free = self.tank + (self.pump_flow / k) ** 2
        if free <= self.main_relief:
            return float(free)
        g, head = self.relief_gradient, self.main_relief - self.tank
        s = (-k + math.sqrt(k**2 + 4 * g * (g * head + self.pump_flow))) / (2 * g)
        return float(self.tank + s**2)

    def rated_flow(self) -> np.ndarray:
        """Each valve's P->A flow (m^3/s) at full spool and the load-sensing margin."""
        return self.discharge * self.edges["P_A"] * math.sqrt(2 * self.margin / self.density)


_PER_CYLINDER = ("cap", "annulus", "stroke", "min_length", "base_a", "base_b", "bypass")


def circuit_of(params: Parameters) -> Circuit:
    """The Circuit of a parameter file with a ``hydraulics`` section (ValueError without)."""
    h = params.hydraulics
    if h is None:
        raise ValueError(f"{params.path}: no hydraulics section")
    cap, annulus = areas(params)
    low = per_cylinder(params, "min_length")
    stroke = per_cylinder(params, "max_length") - low
    volumes, valves = h["volumes"], h["valves"]

    def per(section: dict[str, Any], key: str) -> np.ndarray:
        return np.array([section[n][key] for n in JOINT_NAMES])

    pump = h["pump"]
    bypass = per(valves, "P_T")
    return Circuit(
        cap=cap,
        annulus=annulus,
        stroke=stroke,
        min_length=low,
        edges={e: per(valves, e) for e in EDGES},
        base_a=per(volumes, "dead_A") + per(volumes, "hose_A"),
        base_b=per(volumes, "dead_B") + per(volumes, "hose_B"),
        density=h["oil"]["density"],
        bulk_modulus=h["oil"]["bulk_modulus"],
        vapour_pressure=h["oil"]["vapour_pressure"],
        tank=h["tank_pressure"],
        pump_flow=pump["displacement"] * pump["speed"],
        pump_efficiency=pump["efficiency"],
        margin=pump["margin"],
        main_relief=params.relief_pressure,
        port_relief=h["reliefs"]["port_pressure"],
        relief_gradient=h["reliefs"]["gradient"],
        make_up=h["reliefs"]["make_up"],
        discharge=valves["discharge_coefficient"],
        bandwidth=valves["bandwidth"],
        overlap=valves["overlap"],
        seals={k: h["seals"][k] for k in SEALS},
        cushion={k: h["cushion"][k] for k in CUSHION},
        bypass=bypass,
        bypass_closing=valves["bypass_closing"],
        pump_line=volumes["pump_line"],
        open_centre=bool(bypass.any()),
    )


@dataclass(frozen=True, repr=False)
class Duty(Frozen):
    """Per sample, (N, 4): ``pressure`` on the working side (Pa, >= 0), ``flow`` of oil into
    the working side (m^3/s; negative when the load drives oil out of it), ``power`` F dl/dt
    (W; negative when the load drives the cylinder), and the working side's ``area`` (m^2)."""

    pressure: np.ndarray
    flow: np.ndarray
    power: np.ndarray
    area: np.ndarray


def duty(params: Parameters, force: np.ndarray, rate: np.ndarray) -> Duty:
    """Pressures p = F / A_cap (pushing) or |F| / A_ann (pulling) of cylinder forces
    ``force`` (N) at rod speeds ``rate`` (m/s), each (N, 4); flows Q = s A v with s = +1
    pushing and -1 pulling (v = dl/dt), and power P = F v. An actuator that is not a
    hydraulic cylinder has NaN pressure and flow: it has none."""
    cap, annulus = areas(params, lenient=True)
    pushing = force >= 0
    area = np.where(pushing, cap, annulus)
    sign = np.where(pushing, 1.0, -1.0)
    return Duty(np.abs(force) / area, sign * area * rate, force * rate, area)
