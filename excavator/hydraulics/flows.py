"""The hydraulic circuit as casadi expressions: orifices, chambers, reliefs, the pump and
its sharing among the valves, seal friction and end stops, for the hydraulic simulation
(``excavator.engine.actuation``). The circuit's numbers and its NumPy form are
``excavator.hydraulics.circuit``: a ``Circuit`` of floats, or of casadi symbols, so that
one compiled step serves every circuit of a structure.

Pressures are gauge (Pa), flows m^3/s, positions along each cylinder's stroke x = l - l_min
(m). Every valve is a proportional spool u in [-1, 1]: u > 0 opens P->A and B->T (the
cylinder extends), u < 0 opens P->B and A->T. Two circuits: closed-centre valves on a
load-sensing pump (``_load_sensing``), or, where the valves have a centre bypass P->T,
open-centre valves on a fixed-displacement pump (``_open_centre``). The parameters are the parameter
file's ``hydraulics`` section (``excavator.machine.parameters``), each an assumption named
there. The sources of the equations are given where they are written; where the form is our
own choice it says so.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from excavator.hydraulics.circuit import Circuit, orifice_scale, series_area
from excavator.hydraulics.forces import piston_force

__all__ = [
    "ATMOSPHERE",
    "PRESLIDING",
    "REGULARISATION",
    "SHUT",
    "SMOOTHING",
    "Flows",
    "chamber_volumes",
    "flows",
    "friction",
    "orifice",
]

SX = Any
ATMOSPHERE = 101_325.0
"""Standard atmosphere (Pa): gauge pressures below p_v - ATMOSPHERE mean cavitation."""
SMOOTHING = 2e4
"""Pressure (Pa, 0.2 bar) over which a relief, a check valve or a compensator goes from shut
to its linear law: softplus instead of a kink, so that the implicit step's Jacobian changes
smoothly (our regularisation; a kink made the step overshoot at high bulk moduli)."""
PRESLIDING = 1e-6
"""The least presliding range g / sigma_0 of a seal's bristles (m, 1 um): g gets sigma_0
times it (0.3 N at the shipped stiffness), so that the bristles' rate stays within the step's
reach where the seals' friction is set near zero (our regularisation)."""
SHUT = 1e-9
"""Area (m^2, 10^-3 mm^2) a shut centre passage still counts, so that the passages' series
sum stays finite: it passes under 0.01 L/min at 20 MPa (our regularisation)."""
REGULARISATION = 1e4
"""Pressure difference (Pa, 0.1 bar) below which an orifice's flow turns linear in it, so
that its Jacobian stays finite: our choice, small against the margin of 1.5 MPa."""


def orifice(circuit: Circuit, area: SX, dp: SX) -> SX:
    """Turbulent orifice flow (m^3/s), Q = Cd A sign(dp) sqrt(2 |dp| / rho) (the orifice
    equation), written Q = Cd A sqrt(2 / rho) dp / (dp^2 + p_r^2)^(1/4): the same beyond
    p_r = REGULARISATION, linear below it, so dQ/d(dp) is finite at dp = 0. This is the form
    of MathWorks' Simscape documentation, Orifice with Variable Area Slot block, with its
    minimum pressure for turbulent flow p_Cr; p_r here is our choice."""
    scale = orifice_scale(circuit.discharge, circuit.density, ca.sqrt)
    return scale * area * dp / ca.sqrt(ca.sqrt(dp**2 + REGULARISATION**2))  # not pow: 4x slower


def _ramp(p: SX) -> SX:
    """max(p, 0) smoothed over SMOOTHING: SMOOTHING log(1 + exp(p / SMOOTHING)), exactly."""
    z = p / SMOOTHING
    return SMOOTHING * (ca.fmax(z, 0) + ca.log1p(ca.exp(-ca.fabs(z))))


def _opening(circuit: Circuit, u: SX) -> SX:
    """Fraction (0-1) of an edge's area open at spool u (> 0 for this edge's direction):
    closed within the overlap u_0, then linear to full area at u = 1."""
    return ca.fmin(ca.fmax((u - circuit.overlap) / (1 - circuit.overlap), 0), 1)


def chamber_volumes(circuit: Circuit, x: SX) -> tuple[SX, SX]:
    """Cap and rod chamber volumes (m^3) at stroke position x (m): dead and hose volume plus
    A_A x and A_B (stroke - x)."""
    return circuit.base_a + circuit.cap * x, circuit.base_b + circuit.annulus * (circuit.stroke - x)


def friction(circuit: Circuit, v: SX, p_a: SX, p_b: SX, z: SX) -> tuple[SX, SX]:
    """Seal friction (N) against rod velocity v (m/s), and the rate of its bristles'
    deflection z (m/s): the LuGre model with sigma_1 = 0 (Canudas de Wit et al., IEEE Trans.
    Autom. Control 40(3), 1995, as written out in auralius/LuGre's problem_formalization.pdf;
    the paper could not be reached from this machine),

        dz/dt = v - sigma_0 |v| z / g(v),    F = sigma_0 z + b_v v,

    with the Stribeck curve g(v) = (F_C0 + c_p (|p_A| + |p_B|)) (1 + (F_S/F_C - 1)
    exp(-(v/v_S)^2)), a Coulomb part partly proportional to the chamber pressures and the
    breakaway, the form and values of MathWorks' Simscape excavator example
    (simscape/Excavator-Simscape, Scripts_Data/Excavator_Init_Params.m). In steady sliding
    z = g(v) sign(v) / sigma_0 and F is that map; at a reversal the bristles still hold what
    they held, so F lags v (the seals' hysteresis), and below the breakaway the rod creeps
    on its bristles' stiffness sigma_0 (presliding). sigma_1, the bristles' damping, is left
    out: to damp the bristles against the arm's inertia it would need over 100 kN s/m, a
    force at speed the seals do not have."""
    s = circuit.seals
    coulomb = s["coulomb"] + s["coulomb_per_pressure"] * (ca.fabs(p_a) + ca.fabs(p_b))
    stribeck = 1 + (s["breakaway"] - 1) * ca.exp(-((v / s["stribeck_velocity"]) ** 2))
    stiffness = s["bristle_stiffness"]
    g = coulomb * stribeck + stiffness * PRESLIDING
    return stiffness * z + s["viscous"] * v, v - stiffness * ca.fabs(v) * z / g


def _relief(circuit: Circuit, p: SX) -> SX:
    """Flow (m^3/s) out of a chamber at pressure p through its port relief, a pressure-limited
    path to tank that opens at p_port with a linear gradient, less the flow in through its
    anti-cavitation check valve, which opens below tank pressure (the two valves of each
    port of an excavator's main valve; linear characteristics are our model)."""
    out = circuit.relief_gradient * _ramp(p - circuit.port_relief)
    return out - circuit.make_up * _ramp(circuit.tank - p)


def _end_stop(circuit: Circuit, x: SX, v: SX) -> SX:
    """Cushion force (N) on the rod past either end of the stroke: a stiff spring and damper
    (our penalty model of the end cushions)."""
    k, c = circuit.cushion["stiffness"], circuit.cushion["damping"]
    below, above = ca.fmax(-x, 0), ca.fmax(x - circuit.stroke, 0)
    return k * (below - above) - c * v * ca.if_else(below + above > 0, 1, 0)


@dataclass(frozen=True)
class Flows:
    """Every flow (m^3/s) and force (N) of the circuit at one state, each (4,) per cylinder
    unless said: meter-in ``p_a`` (P->A) and ``p_b`` (P->B), meter-out ``b_t`` and ``a_t``,
    port reliefs ``relief_a`` and ``relief_b`` (negative: make-up from tank), leakage A->B
    ``leak``; ``dp_a`` and ``dp_b``,
    the chamber pressures' rates (Pa/s); the pump's pressure ``pump_pressure`` and flow
    ``pump_flow`` (scalars), ``share`` (scalar, 1 unless the pump saturates); the open centre's
    ``bypass`` and main relief's ``main_relief`` flows and the pump line's pressure rate
    ``dp_pump`` (scalars, 0 on a load-sensing pump); the seals' bristle rates ``dz`` (m/s);
    the hydraulic force ``hydraulic`` = p_A A_A - p_B A_B, ``friction``, ``stop`` and the net
    ``force``."""

    p_a: SX
    p_b: SX
    b_t: SX
    a_t: SX
    relief_a: SX
    relief_b: SX
    leak: SX
    dp_a: SX
    dp_b: SX
    pump_pressure: SX
    pump_flow: SX
    share: SX
    bypass: SX
    main_relief: SX
    dp_pump: SX
    dz: SX
    hydraulic: SX
    friction: SX
    stop: SX
    force: SX


@dataclass(frozen=True)
class _Pump:
    """What the pump gives (module docstring's Flows): pressure, P->A and P->B flows (4,),
    share, delivered flow, bypass and main-relief flows, and the pump line's pressure rate."""

    pressure: SX
    q_a: SX
    q_b: SX
    share: SX
    flow: SX
    bypass: SX
    main_relief: SX
    dp_pump: SX


def _load_sensing(circuit: Circuit, u: SX, p_a: SX, p_b: SX) -> _Pump:
    """Load sensing: the pump holds the highest load pressure among the open valves plus the
    margin, capped by the main relief; with nothing open, the margin (stand-by). Each open
    section's pressure compensator keeps at most the margin across its meter-in edge, so a
    valve's flow does not depend on its load, and when the demand exceeds the pump's flow
    every section gets the same share of its demand (flow sharing), the share being 1 unless
    the pump saturates. The pump delivers what the valves take. Newer 1-2 t machines have
    such a circuit (Bobcat's R2 series: a load-sensing pump with a closed-centre, flow-sharing
    system, as Construction Plant News described them before Bauma); its form here (ideal
    compensators, equal shares) is our model."""
    open_a, open_b = _opening(circuit, u), _opening(circuit, -u)
    load = ca.if_else(open_a > 0, p_a, 0) + ca.if_else(open_b > 0, p_b, 0)
    highest = ca.mmax(ca.vertcat(0, load))
    pump = ca.fmin(highest + circuit.margin, circuit.main_relief)

    def meter_in(opening: SX, area: np.ndarray, chamber: SX) -> SX:
        drop = circuit.margin - _ramp(circuit.margin - _ramp(pump - chamber))  # check valve,
        return orifice(circuit, opening * area, drop)  # then the compensator

    q_a = meter_in(open_a, circuit.edges["P_A"], p_a)
    q_b = meter_in(open_b, circuit.edges["P_B"], p_b)
    demand = ca.sum1(q_a + q_b)
    share = ca.fmin(1, circuit.pump_flow / ca.fmax(demand, 1e-12))
    zero = ca.SX(0)
    q_a, q_b = q_a * share, q_b * share
    return _Pump(pump, q_a, q_b, share, ca.sum1(q_a + q_b), zero, zero, zero)


def _open_centre(circuit: Circuit, u: SX, p_a: SX, p_b: SX, p_pump: SX) -> _Pump:
    """Open centre: a fixed pump delivers its whole flow (displacement x speed) into a pump
    line of volume V_L at pressure p_pump, a state, dp_pump/dt = beta / V_L (Q_P - sum Q_in
    - Q_bypass - Q_relief) (the chamber law of ``flows``). What the valves' meter-in
    edges do not take returns to tank through their centre passages, in series (tandem
    centre): each passage of area A_C,k (1 - |u_k| / u_C) shuts as its spool moves, and the
    passages' drops add, 1 / A^2 = sum_k 1 / A_k^2, so any spool at u_C closes the bypass.
    Each meter-in edge has a load-check valve (flow from the pump line only) and no
    compensator, so the flow goes where the load is lightest; above the main relief the
    pump line relieves to tank on the reliefs' gradient. Older mini excavators have open
    centres (Bobcat's 325, whose open-centre system its E26 kept, Executive Hire News,
    September 2011); the series passages, their linear closing and one pump for the four
    valves are our model."""
    open_a, open_b = _opening(circuit, u), _opening(circuit, -u)
    q_a = orifice(circuit, open_a * circuit.edges["P_A"], _ramp(p_pump - p_a))
    q_b = orifice(circuit, open_b * circuit.edges["P_B"], _ramp(p_pump - p_b))
    centre = circuit.bypass * ca.fmax(1 - ca.fabs(u) / circuit.bypass_closing, 0)
    passage = series_area(centre**2 + SHUT**2, ca.sum1, ca.sqrt)
    bypass = orifice(circuit, passage, p_pump - circuit.tank)
    main_relief = circuit.relief_gradient * _ramp(p_pump - circuit.main_relief)
    net = circuit.pump_flow - ca.sum1(q_a + q_b) - bypass - main_relief
    dp_pump = circuit.bulk_modulus / circuit.pump_line * net
    flow = ca.SX(circuit.pump_flow)
    return _Pump(p_pump, q_a, q_b, ca.SX(1), flow, bypass, main_relief, dp_pump)


def flows(circuit: Circuit, u: SX, x: SX, v: SX, p: tuple[SX, SX, SX], z: SX) -> Flows:
    """The circuit at spools u, stroke positions x (m), rod velocities v (m/s), pressures
    p = (p_A, p_B, p_pump) (Pa: the chambers', (4,) each, and an open centre's pump line,
    unused on a load-sensing pump) and the seals' bristle deflections z (m, (4,)): every
    flow, the chamber pressure rates by
    dp/dt = beta / V(x) (Q_in - Q_out - A dx/dt) (the chamber law of MathWorks' Simscape
    documentation, Hydraulic Piston Chamber block: the compressibility flow V / beta dp/dt
    beside the piston's displacement flow A dx/dt), and
    the cylinder force F = p_A A_A - p_B A_B - F_friction (+ the end cushion)."""
    p_a, p_b, p_pump = p
    pump = (
        _open_centre(circuit, u, p_a, p_b, p_pump)
        if circuit.open_centre
        else _load_sensing(circuit, u, p_a, p_b)
    )
    in_a, in_b = pump.q_a, pump.q_b
    b_t = orifice(circuit, _opening(circuit, u) * circuit.edges["B_T"], p_b - circuit.tank)
    a_t = orifice(circuit, _opening(circuit, -u) * circuit.edges["A_T"], p_a - circuit.tank)
    relief_a, relief_b = _relief(circuit, p_a), _relief(circuit, p_b)
    leak = circuit.seals["leakage"] * (p_a - p_b)
    volume_a, volume_b = chamber_volumes(circuit, x)
    beta = circuit.bulk_modulus
    dp_a = beta / volume_a * (in_a - a_t - relief_a - leak - circuit.cap * v)
    dp_b = beta / volume_b * (in_b - b_t - relief_b + leak + circuit.annulus * v)
    hydraulic = piston_force(p_a, p_b, circuit.cap, circuit.annulus)
    rubbing, bristles = friction(circuit, v, p_a, p_b, z)
    stop = _end_stop(circuit, x, v)
    return Flows(
        in_a,
        in_b,
        b_t,
        a_t,
        relief_a,
        relief_b,
        leak,
        dp_a,
        dp_b,
        pump.pressure,
        pump.flow,
        pump.share,
        pump.bypass,
        pump.main_relief,
        pump.dp_pump,
        bristles,
        hydraulic,
        rubbing,
        stop,
        hydraulic - rubbing + stop,
    )
