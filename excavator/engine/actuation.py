"""The arm driven by its hydraulics: valves, pump and oil coupled to the dynamics, integrated
by a compiled, linearly implicit step, with an energy ledger.

The state is x = (q, qd, p_A, p_B, u, p_L, z), 25 numbers: joint angles and rates, the
chamber pressures (Pa, gauge), the spool positions, the pump line's pressure (a state of the
open-centre circuit; a load-sensing pump's pressure follows the loads, and x[20] stays) and
the seals' bristle deflections (m). The rate of x is the arm's forward dynamics under
tau = F dl/dq (eq. 19 read forwards) with F from ``excavator.hydraulics.flows``, the chambers'
and the pump line's pressure equation, a first-order spool, du/dt = 2 pi f_v (u_cmd - u),
and the seals' LuGre bristles.

**Integration.** At beta = 1.5 GPa a chamber's pressure has eigenvalues of 10^4 to 10^6 1/s,
so the step is ROS2, the two-stage Rosenbrock method of Verwer, Spee, Blom and Hundsdorfer
(SIAM J. Sci. Comput. 20, 1999; the paper could not be reached from this machine, so its
properties are derived here and tested): with gamma = 1 + 1/sqrt(2) and M = I - gamma h J,
J = df/dx at x_n,

    M k1 = f(x_n),    M k2 = f(x_n + h k1) - 2 k1,    x_n+1 = x_n + h (3/2 k1 + 1/2 k2).

On x' = lambda x its stability function is R(z) = 1 + z + z^2/2 + O(z^3) (second order) and
R(z) -> (2 gamma^2 - 4 gamma + 1) / (2 gamma^2) = 0 as z -> -infinity: L-stable, so the oil's
stiff modes are damped at any step instead of limiting it, and there is no Newton iteration
whose convergence could fail. J is casadi's exact Jacobian in the joint rates, pressures and
spools; the joint angles' columns are left out (a W-method: ``ros2``), and the rows of the
joint accelerations are taken at the control step's start for all its substeps (they change
with the arm's pose, slowly; the oil's rows, stiff and fast, are taken at each substep: with
every row at the start, halving the step moved the peak pressures by 0.14 %, with these rows
alone by 0.075 %, as with none), and the whole step
(controller, valves, pump, one factorisation, two solves) is generated as C with the rest of the
rollout, SUBSTEPS steps of dt / SUBSTEPS per control step. CVODES was
the other candidate: it is variable-step and error-controlled, but runs outside generated
code, with the controller between its calls. The ledger's power lines are integrated over
each step by the trapezoidal rule (second order, like the step).

**Control.** Closed loop, each joint k is asked the acceleration of a computed-torque law,
a* = qdd_ref + 2 k_x (qd_ref - qd) + k_x^2 (q_ref - q) (error dynamics (s + k_x)^2, k_x the
feedback gain), and its cylinder is commanded the rod velocity

    v = dl/dq (qd + dt a*) + alpha m_k (a* - a) / (dl/dq K dt):

the rate the rod should have at the end of the step, and a compression flow that makes up
the share alpha (PRESSURE_FEEDBACK) of the force shortfall in one step. Here a is the
joint's acceleration at the measured state (the model's, as an accelerometer would give it),
m_k = 1 / (M^-1)_kk the joint's inertia with the other joints free (M(q) the mass matrix with
the payload), so m_k (a* - a) / (dl/dq) is the force the cylinder lacks, and
K = beta (A_A^2 / V_A + A_B^2 / V_B) the oil's stiffness. (M_kk, the joint's inertia with the
others held, overstates the stick's and the bucket's response, coupled as they are, and let
them chatter; the whole M (a* - a) made a stalled bucket drag the stick and the boom.)
Pressure feedback scaled by that stiffness has the same loop gain per step, alpha, at any
bulk modulus; in a one-mode, continuous-time view it damps the oil-mass resonance, which
compensated meter-in edges leave undamped, at zeta = alpha / (2 omega_h dt). The velocity
becomes an opening by each metering edge's orifice law inverted: the meter-in edge's at the
margin, the meter-out edge's at the outlet chamber's measured pressure, whichever is smaller
(an overrunning load's speed is its meter-out edge's). The command is what brings the spool,
a first-order lag, to that opening at the end of the step (clipped to [-1, 1]); so it also
jumps the overlap where the rod reverses. This is flow feed-forward plus feedback, our
choice; the reference is the move or any other (a trajectory file's). Open loop, the spool
commands come from a file. Either is held over each control step dt.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from excavator.dynamics.model import ExcavatorModel
from excavator.engine import symbolic
from excavator.engine.engine import (
    CHUNK,
    Functions,
    PlantModel,
    _Call,
    _padded,
    machine_numbers,
    numbers_symbols,
    structure_key,
    symbolic_plant,
    zero_pattern,
)
from excavator.engine.library import compiled_functions, uncompiled
from excavator.errors import ExcavatorError
from excavator.hydraulics import circuit as circuit_module
from excavator.hydraulics import flows as circuit_equations
from excavator.hydraulics.circuit import Circuit, circuit_of
from excavator.hydraulics.flows import ATMOSPHERE, Flows, chamber_volumes, flows, orifice
from excavator.machine.parameters import require_spatial, require_swing

__all__ = [
    "GAMMA",
    "LINES",
    "MONITORS",
    "PRESSURE_FEEDBACK",
    "SUBSTEPS",
    "HydraulicEngine",
    "HydraulicRun",
    "build_hydraulic_engine",
    "householder",
    "rest_pressures",
    "ros2",
    "run_hydraulic",
    "structured_solve",
]

GAMMA = 1 + 1 / math.sqrt(2)
"""ROS2's gamma: L-stable (module docstring)."""
PER_CYLINDER = (
    "meter_in",
    "meter_out",
    "relief",
    "leakage",
    "compression",
    "friction",
    "end_stop",
    "work_extending",
    "work_retracting",
    "given_back",
    "mass_a",
    "mass_b",
)
LINES = (
    "pump",
    "bypass",
    "main_relief",
    "line_compression",
    *(f"{line}{k}" for line in PER_CYLINDER for k in range(1, 5)),
)
"""The integrated lines of a step: the pump's hydraulic energy (J), an open centre's bypass
and main relief and the oil compression in its pump line (J, 0 on a load-sensing pump), then
per cylinder k:
throttling on its meter-in and meter-out edges, relief, leakage, oil compression, friction,
end stops, the work on the arm while extending and retracting, the energy the load gives
back (negative work), and the oil mass that entered each chamber (kg)."""
MONITORS = (
    *(f"force{k}" for k in range(1, 5)),
    "pump_pressure",
    "pump_flow",
    "share",
    *(f"relief{k}" for k in range(1, 5)),
    *(f"stop{k}" for k in range(1, 5)),
    *(f"cavitation{k}" for k in range(1, 5)),
    *(f"tip_{axis}" for axis in "xyz"),
)
"""What each step reports at its end: forces (N), pump pressure (Pa) and flow (m^3/s), the
pump's share of the demand, and 1 where a relief passes flow, a cylinder is past an end of its
stroke, or a chamber is below the cavitation pressure; and the force at the teeth (N, frame I)
as it acts (a soil's, where it resists)."""
SUBSTEPS = 3
"""ROS2 steps per control step, unless said: h = dt / 3."""
PRESSURE_FEEDBACK = 0.5
"""The share alpha (1) of a cylinder's force shortfall that the closed loop's compression flow
makes up in one control step (module docstring): 0 < alpha < 1 keeps the sampled loop stable
at any bulk modulus, and it damps the arm's oscillation on its oil."""
STATE = 25
RATES = (4, 5, 6, 7)
"""The joint rates' places in the state: the second block of ``structured_solve``."""


def ros2(
    f: Any, jacobian: Any, x: Any, h: Any, first: Any = None, then: tuple[int, ...] = ()
) -> Any:
    """One ROS2 step (module docstring) of x' = f(x) with the matrix ``jacobian(x)`` in M. M
    is factored once (``structured_solve``) for both stages.

    ROS2 keeps order 2 for any matrix in place of df/dx (a W-method): expanding the stages,
    y1 = y + h f + h^2/2 f' f + O(h^3) whatever the matrix, its terms cancelling at h^2. So the
    hydraulic step passes df/dx without the columns of the joint angles, whose part (gravity's
    and the linkage's slow variation) is not stiff: the stiff coupling of the oil and the
    arm's inertia runs through the rates, the pressures and the spools, which it keeps."""
    solve = structured_solve(ca.SX.eye(x.shape[0]) - GAMMA * h * jacobian(x), then)
    k1 = solve(f(x) if first is None else first)  # ``first``: f(x), where it is known
    k2 = solve(f(x + h * k1) - 2 * k1)
    return x + h * (1.5 * k1 + 0.5 * k2)


def householder(matrix: Any) -> tuple[Callable[[Any], Any], Any]:
    """The QR factorisation of a square ``matrix`` by Householder reflections (Golub and Van
    Loan, Matrix Computations, 4th ed., algorithm 5.2.1): Q^T as a function of b and the upper
    triangle R. Backward stable, and two thirds of modified Gram-Schmidt's operations
    (casadi's ``qr``) on a dense matrix: 4 n^3 / 3 against 2 n^3."""
    n = matrix.shape[0]
    r = ca.SX(matrix)
    reflectors = []
    for k in range(n - 1):
        x = r[k:, k]
        norm = ca.norm_2(x)
        v = ca.vertcat(x[0] + ca.if_else(x[0] >= 0, norm, -norm), x[1:])
        beta = 2 / ca.dot(v, v)
        r[k:, k:] = r[k:, k:] - (beta * v) @ (v.T @ r[k:, k:])
        reflectors.append((k, v, beta))

    def apply(b: Any) -> Any:
        b = ca.SX(b)
        for k, v, beta in reflectors:
            b[k:] = b[k:] - (beta * ca.dot(v, b[k:])) * v
        return b

    return apply, ca.triu(r)


def structured_solve(matrix: Any, then: tuple[int, ...] = ()) -> Callable[[Any], Any]:
    """The solution x of ``matrix`` x = b, as a function of b, the matrix factored once and
    its structure used, by block elimination (Schur complements):

    1. the unknowns whose rows and columns meet no other such unknown's off the diagonal
       (here the joint angles, the spools, the bristles and a load-sensing pump's line: a
       diagonal block) are eliminated, found from the sparsity;
    2. then the unknowns ``then`` (here the joint rates, whose block is I + gamma h times the
       arm's damping: never singular), factored by Householder QR;
    3. and the rest (the chamber pressures) by Householder QR.

    A dense QR of the hydraulic step's 25 unknowns cost three times the operations of the
    whole rest of a substep; this, a fifth of them."""
    size = matrix.shape[0]
    rows, cols = matrix.sparsity().get_triplet()
    nonzero = np.zeros((size, size), dtype=bool)
    nonzero[rows, cols] = True
    easy: list[int] = []
    for i in np.argsort(nonzero.sum(axis=1), kind="stable"):
        if not (nonzero[i, easy].any() or nonzero[easy, i].any() or i in then):
            easy.append(int(i))
    easy.sort()
    hard = [i for i in range(size) if i not in easy]
    if not hard:
        return lambda rhs: rhs / ca.diag(matrix)
    diagonal = ca.diag(matrix[easy, easy])

    def rest(schur: Any) -> Callable[[Any], Any]:
        first = [hard.index(i) for i in then]
        others = [k for k in range(len(hard)) if k not in first]
        if not first or not others:
            return _dense(schur)
        return _eliminated(schur, first, others, _dense(schur[first, first]), _dense)

    return _eliminated(matrix, easy, hard, lambda b: b / diagonal, rest)


def _dense(matrix: Any) -> Callable[[Any], Any]:
    """The solve of a dense ``matrix``, factored once by Householder QR."""
    reflect, r = householder(matrix)
    return lambda b: ca.solve(r, reflect(b))


def _eliminated(
    matrix: Any,
    first: list[int],
    rest: list[int],
    solve_first: Callable[[Any], Any],
    factor_rest: Callable[[Any], Callable[[Any], Any]],
) -> Callable[[Any], Any]:
    """The solve of ``matrix`` = [[A, B], [C, D]] (A on the unknowns ``first``, solved by
    ``solve_first``) by the Schur complement S = D - C A^-1 B, factored by ``factor_rest``:
    u = A^-1 b_1, x_2 = S^-1 (b_2 - C u), x_1 = u - A^-1 B x_2."""
    b, c = matrix[first, rest], matrix[rest, first]
    a_inv_b = ca.horzcat(*(solve_first(b[:, j]) for j in range(len(rest))))
    solve_rest = factor_rest(matrix[rest, rest] - c @ a_inv_b)

    def solve(rhs: Any) -> Any:
        u = solve_first(rhs[first])
        x_rest = solve_rest(rhs[rest] - c @ u)
        out = ca.SX(matrix.shape[0], 1)
        out[rest] = x_rest
        out[first] = u - a_inv_b @ x_rest
        return out

    return solve


@dataclass(frozen=True)
class _Plant:
    """The arm (``machine``) on its ``circuit``, both of symbols: ``inputs``, the symbols
    the circuit's numbers (``Circuit.numbers``) are given as."""

    machine: PlantModel
    circuit: Circuit
    inputs: Any

    def cylinders(self, q: Any) -> tuple[Any, Any]:
        return symbolic.cylinder_lengths(self.machine.model.params, q)

    def circuit_at(self, x: Any) -> tuple[Flows, Any, Any, Any]:
        """The circuit's flows at state x, with the stroke positions, rod velocities and
        dl/dq."""
        length, dl_dq = self.cylinders(x[:4])
        stroke, velocity = length - self.circuit.min_length, dl_dq * x[4:8]
        pressures = (x[8:12], x[12:16], x[20])
        circuit = flows(self.circuit, x[16:20], stroke, velocity, pressures, x[21:25])
        return circuit, stroke, velocity, dl_dq

    def soil_force(self, x: Any, tip: Any, soil: Any) -> Any:
        """The force at the teeth (N, frame I): ``tip`` as given where ``soil`` is 0; where it
        is 1, a soil's resistance of at most ``tip``, which holds back the teeth's motion
        against it, F tanh(s / SOIL_SPEED) with s the teeth's speed against F (m/s): the full
        force while they cut, what holds them where they stall."""
        machine = self.machine
        velocity = symbolic.point_velocity(machine.chain, machine.tip, x[:4], x[4:8])
        size = ca.sqrt(ca.dot(tip, tip) + 1e-12)
        against = -ca.dot(velocity, tip) / size
        return ca.if_else(soil > 0, tip * ca.tanh(against / SOIL_SPEED), tip)

    def rate(self, x: Any, command: Any, payload: Any, tip: Any) -> Any:
        """x' at state x under spool commands ``command``, payload (kg) and tip force (N)."""
        machine = self.machine
        circuit, _, _, dl_dq = self.circuit_at(x)
        spool = 2 * math.pi * self.circuit.bandwidth * (command - x[16:20])
        qdd = symbolic.forward_dynamics(
            machine.chain,
            machine.payload,
            x[:4],
            x[4:8],
            circuit.force * dl_dq,
            payload,
            machine.tip,
            tip,
        )
        return ca.vertcat(
            x[4:8], qdd, circuit.dp_a, circuit.dp_b, spool, circuit.dp_pump, circuit.dz
        )

    def observe(self, x: Any) -> tuple[Any, Any]:
        """The ledger's rates (LINES: W, and kg/s for the masses) and the MONITORS at state
        x, from one evaluation of the circuit."""
        f, stroke, v, _ = self.circuit_at(x)
        return self._power(x, f, v), self._monitors(x, f, stroke)

    def _power(self, x: Any, f: Flows, v: Any) -> Any:
        c = self.circuit
        p_a, p_b, pump = x[8:12], x[12:16], f.pump_pressure
        net_a = f.p_a - f.a_t - f.relief_a - f.leak
        net_b = f.p_b - f.b_t - f.relief_b + f.leak
        work = f.force * v
        density_a = c.density * ca.exp(p_a / c.bulk_modulus)  # d rho / rho = dp / beta
        density_b = c.density * ca.exp(p_b / c.bulk_modulus)
        line = f.pump_flow - ca.sum1(f.p_a + f.p_b) - f.bypass - f.main_relief
        return ca.vertcat(
            pump * f.pump_flow,
            pump * f.bypass,
            pump * f.main_relief,
            pump * line if c.open_centre else 0,
            (pump - p_a) * f.p_a + (pump - p_b) * f.p_b,
            p_b * f.b_t + p_a * f.a_t,
            p_a * f.relief_a + p_b * f.relief_b,
            (p_a - p_b) * f.leak,
            p_a * (net_a - c.cap * v) + p_b * (net_b + c.annulus * v),
            f.friction * v,
            -f.stop * v,
            ca.if_else(v > 0, work, 0),
            ca.if_else(v < 0, work, 0),
            ca.fmax(-work, 0),
            density_a * net_a,
            density_b * net_b,
        )

    def _monitors(self, x: Any, f: Flows, stroke: Any) -> Any:
        c = self.circuit
        cavitating = ca.fmin(x[8:12], x[12:16]) < c.vapour_pressure - ATMOSPHERE
        stopped = ca.fmax(-stroke, stroke - c.stroke) > 0
        relieving = ca.fmax(f.relief_a, f.relief_b) > 0
        return ca.vertcat(
            f.force, f.pump_pressure, f.pump_flow, f.share, relieving, stopped, cavitating
        )

    def command(
        self,
        x: Any,
        reference: tuple[Any, Any, Any],
        gain: Any,
        dt: Any,
        motion: tuple[Any, Any],
    ) -> Any:
        """The closed-loop spool command (module docstring), in [-1, 1], held over the control
        step ``dt`` (s); ``motion`` is the arm's accelerations at x (rad/s^2, as measured)
        and the payload (kg)."""
        c = self.circuit
        q_ref, qd_ref, qdd_ref = reference
        length, dl_dq = self.cylinders(x[:4])
        wanted = qdd_ref + gain * (2 * (qd_ref - x[4:8]) + gain * (q_ref - x[:4]))
        velocity = dl_dq * (x[4:8] + dt * wanted)
        qdd, payload = motion
        machine = self.machine
        mass = symbolic.mass_matrix(machine.chain, machine.payload, x[:4], payload)
        inertia = 1 / ca.diag(ca.solve(mass, ca.SX.eye(4)))  # each joint's, the others free
        shortfall = inertia * (wanted - qdd) / dl_dq
        volume_a, volume_b = chamber_volumes(c, length - c.min_length)
        stiffness = c.bulk_modulus * (c.cap**2 / volume_a + c.annulus**2 / volume_b)
        velocity += PRESSURE_FEEDBACK * shortfall / (stiffness * dt)
        fraction = ca.fmin(*self._openings(x, velocity))
        spool = ca.sign(velocity) * ca.fmin(c.overlap + (1 - c.overlap) * fraction, 1)
        lag = ca.exp(-2 * math.pi * c.bandwidth * dt)  # the spool's over one step
        return ca.fmin(ca.fmax((spool - lag * x[16:20]) / (1 - lag), -1), 1)

    def _openings(self, x: Any, velocity: Any) -> tuple[Any, Any]:
        """The fractions of the metering edges' areas that pass the flows of rod velocity
        ``velocity`` (m/s, (4,)): the meter-in edge's at the compensator's margin, and the
        meter-out edge's at the outlet chamber's measured pressure, each by its orifice law
        inverted. Where the load overruns, the meter-out edge, the smaller opening, sets the
        speed (the inlet then fills by make-up), so the command takes the smaller."""
        c = self.circuit
        extending = velocity > 0
        speed = ca.fabs(velocity)

        def side(when_extending: Any, when_retracting: Any) -> Any:
            return ca.if_else(extending, when_extending, when_retracting)

        area_in, area_out = side(c.cap, c.annulus), side(c.annulus, c.cap)
        edge_in = side(c.edges["P_A"], c.edges["P_B"])
        edge_out = side(c.edges["B_T"], c.edges["A_T"])
        drop = side(x[12:16], x[8:12]) - c.tank
        meter_in = speed * area_in / orifice(c, edge_in, c.margin)
        meter_out = speed * area_out / ca.fmax(orifice(c, edge_out, drop), 1e-12)
        return meter_in, meter_out


def _step(plant: _Plant, substeps: int) -> Any:
    """One control step as a casadi Function: inputs x, q_ref, qd_ref, spool file command,
    tip force, payload, feedback gain, closed (1) or open (0) loop, dt, soil, and the
    machine's and the circuit's numbers; outputs the state after it, the ledger's increments
    over it and the monitors at its end."""
    sym = ca.SX.sym
    x, q_ref, qd_ref, spool = sym("x", STATE), sym("q_ref", 4), sym("qd_ref", 4), sym("u", 4)
    qdd_ref = sym("qdd_ref", 4)
    tip, payload, gain, closed, dt = sym("tip", 3), sym("m"), sym("k"), sym("closed"), sym("dt")
    soil = sym("soil")
    numbers = [plant.machine.inputs, plant.inputs]  # inputs of every inner function too
    s, u, m, f, y = sym("s", STATE), sym("held", 4), sym("m"), sym("f", 3), sym("y")
    f_s = plant.rate(s, u, m, plant.soil_force(s, f, y))
    rate_of = ca.Function("rate", [s, u, m, f, y, *numbers], [f_s])
    drift = rate_of(x, x[16:20], payload, tip, soil, *numbers)  # x' with the spools held
    closed_loop = plant.command(x, (q_ref, qd_ref, qdd_ref), gain, dt, (drift[4:8], payload))
    held = ca.if_else(closed > 0, closed_loop, spool)
    spooling = 2 * math.pi * plant.circuit.bandwidth * (held - x[16:20])
    first = ca.vertcat(drift[:16], spooling, drift[20:])  # x' at x under the held command
    stiff = ca.horzcat(ca.SX(STATE, 4), ca.jacobian(f_s, s[4:]))  # W: ros2; 0s structural
    jacobian_of = ca.Function("jacobian", [s, u, m, f, y, *numbers], [stiff])
    observe_of = ca.Function("observe", [s, *numbers], [*plant.observe(s)])

    def rate(state: Any) -> Any:
        return rate_of(state, held, payload, tip, soil, *numbers)

    arm = jacobian_of(x, held, payload, tip, soil, *numbers)[4:8, :]  # module docstring

    def jacobian(state: Any) -> Any:
        j = jacobian_of(state, held, payload, tip, soil, *numbers)
        return ca.vertcat(j[:4, :], arm, j[8:, :])

    def observe(state: Any) -> Any:
        return observe_of(state, *numbers)

    h, state, energy = dt / substeps, x, ca.SX.zeros(len(LINES))
    before, _ = observe(state)
    for substep in range(substeps):
        state = ros2(rate, jacobian, state, h, first if substep == 0 else None, RATES)
        now, monitors = observe(state)
        energy += h / 2 * (before + now)
        before = now
    return ca.Function(
        "hydraulic_step",
        [x, q_ref, qd_ref, qdd_ref, spool, tip, payload, gain, closed, dt, soil, *numbers],
        ca.cse([state, energy, ca.vertcat(monitors, plant.soil_force(state, tip, soil))]),
    )


SOIL_SPEED = 0.01
"""Speed of the teeth (m/s) over which a soil's resistance builds up to its full force
(``--actuation hydraulic`` with a soil): a regularisation of the rigid-plastic soil, whose
force would jump at rest."""


def _functions(model: ExcavatorModel, substeps: int) -> dict[str, Any]:
    numeric = circuit_of(model.params)
    inputs, numbers = numbers_symbols("circuit", numeric.numbers())
    circuit = Circuit.unpacked(numbers, numeric.open_centre)
    step = _step(_Plant(symbolic_plant(model), circuit, inputs), substeps)
    return {"hydraulic_rollout": step.mapaccum("hydraulic_rollout", CHUNK, [0], [0])}


def _key(model: ExcavatorModel, substeps: int) -> str:
    """The structure's key, the circuit's structure (open or closed centre, and how many
    numbers), the substeps and the equations' source: the circuit's numbers are runtime
    inputs."""
    circuit = circuit_of(model.params)
    shape = json.dumps([circuit.open_centre, len(circuit.numbers()), substeps]).encode()
    shape += zero_pattern(circuit.numbers())
    sources = b"".join(
        Path(source or "").read_bytes()
        for source in (__file__, circuit_equations.__file__, circuit_module.__file__)
    )
    return hashlib.sha256(structure_key(model).encode() + shape + sources).hexdigest()[:20]


@dataclass(frozen=True)
class HydraulicEngine:
    """The compiled (or uncompiled) hydraulic rollout of one structure, bound to one machine
    and its circuit: the functions' last inputs are the machine's numbers (``functions.numbers``)
    and the circuit's (``circuit.numbers()``)."""

    functions: Functions
    circuit: Circuit
    model: ExcavatorModel

    def call(self) -> _Call:
        outputs = [
            np.empty((CHUNK, STATE)),
            np.empty((CHUNK, len(LINES))),
            np.empty((CHUNK, len(MONITORS))),
        ]
        return _Call(self.functions.functions["hydraulic_rollout"], outputs)


def build_hydraulic_engine(
    model: ExcavatorModel,
    compiled: bool = True,
    cache: Path | None = None,
    substeps: int = SUBSTEPS,
) -> HydraulicEngine:
    """The hydraulic rollout of ``model`` and its parameter file's circuit (ValueError where
    the file has no ``hydraulics`` section), compiled and cached like the step engine's, one
    library per structure and circuit structure, in ``substeps`` ROS2 steps per control
    step."""
    require_spatial(
        model.params, "the hydraulic engine, which simulates the arm in three dimensions,"
    )
    require_swing(model.params, "the hydraulic engine")
    circuit = circuit_of(model.params)
    compiler = uncompiled("the hydraulic engine") if compiled else None
    numbers = machine_numbers(model)
    if compiler is None:
        functions = Functions(_functions(model, substeps), False, [], numbers)
        return HydraulicEngine(functions, circuit, model)
    loaded, library = compiled_functions(
        partial(_functions, model, substeps),
        ("hydraulic_rollout",),
        "hydraulic",
        _key(model, substeps),
        compiler,
        ("-O1", "-fno-math-errno"),  # sqrt as one instruction (no errno is read): 10 % faster
        cache,
    )
    return HydraulicEngine(Functions(loaded, True, [library], numbers), circuit, model)


@dataclass(frozen=True)
class HydraulicRun:
    """A hydraulic simulation at the samples t = i dt, i = 0..steps: ``states`` (steps + 1,
    STATE) as the module docstring's x; ``energy`` (steps + 1, len(LINES)), each line integrated
    from t = 0; ``monitors`` (steps + 1, len(MONITORS)), the first row at the start state."""

    dt: float
    states: np.ndarray
    energy: np.ndarray
    monitors: np.ndarray


def rest_pressures(
    circuit: Circuit, force: np.ndarray, low: float = 2e6
) -> tuple[np.ndarray, np.ndarray]:
    """Chamber pressures (Pa) that hold static cylinder forces ``force`` (N), (4,), the lower
    side at ``low`` (Pa): p_A A_A - p_B A_B = F."""
    p_a = np.where(force >= 0, (force + low * circuit.annulus) / circuit.cap, low)
    p_b = np.where(force >= 0, low, (low * circuit.cap - force) / circuit.annulus)
    return p_a, p_b


def run_hydraulic(
    engine: HydraulicEngine,
    reference: Any,
    x0: np.ndarray,
    steps: int,
    payload: float | np.ndarray,
    gain: float = 10.0,
    spool: np.ndarray | None = None,
    tip_force: np.ndarray | None = None,
    soil: bool = False,
) -> HydraulicRun:
    """``steps`` control steps of ``reference.dt`` from state ``x0`` (STATE,): tracking
    ``reference`` (an ``excavator.analysis.simulation.Reference``) in closed loop with
    feedback ``gain`` (1/s), or, given ``spool`` (steps, 4) in [-1, 1], in open loop. The
    ``payload`` (kg) is one for the run or one per step (steps,). With ``soil``, the tip force
    is a soil's resistance of at most that force (``_Plant.soil_force``)."""
    call = engine.call()
    after, lines, monitors = call.outputs
    closed = spool is None
    commands = np.zeros((steps, 4)) if spool is None else np.asarray(spool, float)
    tip = np.broadcast_to(np.zeros(3) if tip_force is None else tip_force, (steps, 3))
    load = np.broadcast_to(np.asarray(payload, float), (steps,))
    shared = [np.full(CHUNK, v) for v in (gain, float(closed), reference.dt, float(soil))]
    numbers = [
        np.repeat(vector[None], CHUNK, axis=0)
        for vector in (engine.functions.numbers, engine.circuit.numbers())
    ]
    states = np.empty((steps + 1, STATE))
    energy = np.zeros((steps + 1, len(LINES)))
    watch = np.empty((steps + 1, len(MONITORS)))
    states[0] = x0
    for start in range(0, steps, CHUNK):
        count = min(CHUNK, steps - start)
        piece = slice(start, start + count)
        refs = [_padded(getattr(reference, name)[piece]) for name in ("q", "qd", "qdd")]
        call(
            states[start],
            *refs,
            _padded(commands[piece]),
            _padded(tip[piece]),
            _padded(load[piece, None])[:, 0],
            *shared,
            *numbers,
        )
        if not np.isfinite(after[:count]).all():
            bad = start + int(np.argmin(np.isfinite(after[:count]).all(axis=1)))
            raise ExcavatorError(
                f"the hydraulic simulation diverged at t = {(bad + 1) * reference.dt:g} s: the "
                "circuit is too stiff for this step (try a smaller --dt)"
            )
        states[start + 1 : start + 1 + count] = after[:count]
        energy[start + 1 : start + 1 + count] = energy[start] + np.cumsum(lines[:count], axis=0)
        watch[start + 1 : start + 1 + count] = monitors[:count]
    watch[0] = watch[1]  # the start state's: as after the first step, to first order
    return HydraulicRun(reference.dt, states, energy, watch)
