"""The step engine: the machine's dynamics, cylinders, controller and integrator as casadi
functions, generated as C, compiled once per machine and cached (``excavator.engine.library``);
uncompiled where there is no compiler.

``build_engine(model)`` makes, for the model's machine, two libraries:

- the step: ``mass_matrix(q, payload)`` (kg m^2), ``forward_dynamics(q, qd, tau, payload)``
  (rad/s^2), ``cylinders(q)``: lengths (m) and dl/dq (m/rad) of eqs. 20-29,
  ``tip_torques(q, f_tip)``: J_tip^T f (N m) of a force f (N, frame I) at the tooth tip, and
  ``rollout(x, q_ref, qd_ref, qdd_ref, f_tip, plant_payload, controller_payload, kp, kd, dt)``:
  ``CHUNK`` steps of the computed-torque controller of ``excavator.analysis.simulation``
  (saturated at relief, held over each step) and RK4, in one call: the states after each
  step (8, CHUNK) and the forces held over it (4, CHUNK); ``rollout_euler`` the same with
  semi-implicit Euler;
- the inverse dynamics: ``inverse_dynamics(q, qd, qdd, payload)`` (N m).

The payload (kg), the gains, the tip force and the reference are runtime inputs, and so are
the machine's numbers (``machine_numbers``: each link's mass, centre of mass and inertia, the
cylinders' bores and rods and the relief pressure), the last input of every function. So one
library serves every payload and every machine of one structure (``structure_key``: the
joints' placements and axes, gravity, the cylinders' pins and the six-bar, the tip); an
``Engine`` binds its machine's numbers to its functions. The tip force acts on the plant, and
the controller feeds it forward, as ``excavator forces --tip-force`` computes the forces that
hold it.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from excavator.budget import require
from excavator.dynamics.algorithms import formulation_chain
from excavator.dynamics.formulations import Chain, PointMass
from excavator.dynamics.model import ExcavatorModel
from excavator.engine import symbolic
from excavator.engine.library import compiled_functions, uncompiled
from excavator.hydraulics.forces import per_cylinder, piston_areas, relief_forces
from excavator.kinematics.frames import POINT_FRAMES, WORLD_FROM_PAPER
from excavator.machine.parameters import require_spatial, require_swing

__all__ = [
    "CHUNK",
    "Engine",
    "Functions",
    "PlantModel",
    "build_engine",
    "compiled_group",
    "engine_group",
    "machine_numbers",
    "numbers_symbols",
    "payload_point",
    "plant_model",
    "rollout",
    "simulate_batch",
    "structure_key",
    "symbolic_plant",
    "zero_pattern",
]

CHUNK = 250
"""Steps per rollout call: a longer run calls the rollout again from where it stopped."""
BLOCK = 16
"""Environments per call of a batch (a larger batch calls it again, a smaller one is padded):
enough work per call (16 x CHUNK steps, about 5 ms) to keep every core busy."""
SHARED = [1, 2, 3, 4, 7, 8, 9, 10]
"""The rollout's inputs that a batch shares: the reference, the tip force, the gains, dt and
the machine's numbers."""
LINK_NUMBERS = 10
"""Each link's numbers: mass (kg), centre of mass (m, 3) and inertia about it (kg m^2, Ixx,
Ixy, Iyy, Ixz, Iyz, Izz), in its joint's frame (``excavator.dynamics.formulations.Chain``)."""
MACHINE = 4 * LINK_NUMBERS + 9
"""The machine's numbers: the links', then the cylinders' bores (4, m), rods (4, m) and the
relief pressure (Pa)."""
ROLLOUTS = {"rk4": "rollout", "euler": "rollout_euler"}
"""The rollout function of each integrator."""
GROUPS = {
    "step": ("mass_matrix", "forward_dynamics", "cylinders", "tip_torques", *ROLLOUTS.values()),
    "inverse": ("inverse_dynamics",),
    "batch": tuple(f"{name}_block" for name in ROLLOUTS.values()),
}
"""The engine's libraries and their functions (module docstring); "batch" is built on the
first batch."""
GROUP_FLAGS = {"step": ("-O3",), "inverse": ("-O3",), "batch": ("-O3", "-fopenmp")}
"""Compiler flags: of -O1, -O2 and -O3, timed on the rollout here, -O3 ran fastest and
still compiles in about a second (``excavator bench``); OpenMP runs a batch's block of
environments on every core (``OMP_NUM_THREADS`` limits it)."""


Loader = Callable[[str], tuple[dict[str, Any], Path | None]]
"""Builds (or loads from the cache) one of GROUPS: its functions, and its library if compiled."""


@dataclass(frozen=True)
class Functions:
    """Casadi functions by name, whether they are compiled, and the compiled libraries they
    come from; as attributes, bound to one machine's ``numbers``, their last input."""

    functions: dict[str, Any]
    compiled: bool
    libraries: list[Path]
    numbers: np.ndarray = field(repr=False)

    def __getattr__(self, name: str) -> Any:
        try:
            function = self.functions[name]
        except KeyError:
            raise AttributeError(name) from None
        return partial(_bound, function, self.numbers)


def _bound(function: Any, numbers: np.ndarray, *inputs: Any) -> Any:
    """``function`` of ``inputs`` and, last, the machine's ``numbers``."""
    return function(*inputs, numbers)


@dataclass(frozen=True)
class Engine(Functions):
    """The functions of one machine (module docstring); ``load`` brings in a group of
    GROUPS on first use."""

    load: Loader = field(repr=False)
    batches: dict[tuple[str, int], _Call] = field(default_factory=dict, repr=False)

    def group(self, name: str) -> None:
        """Load the group ``name`` of GROUPS if it is not loaded yet."""
        if GROUPS[name][0] not in self.functions:
            functions, library = self.load(name)
            self.functions.update(functions)
            self.libraries.extend([] if library is None else [library])

    def batch(self, integrator: str, size: int) -> _Call:
        """A reusable call of the rollout of ``integrator`` over one environment
        (``size`` 1) or a block of BLOCK (compiled on first use)."""
        key = (integrator, size)
        if key not in self.batches:
            if size > 1:
                self.group("batch")
            name = ROLLOUTS[integrator] + ("" if size == 1 else "_block")
            outputs = [np.empty((size, CHUNK, 8)), np.empty((size, CHUNK, 4))]
            self.batches[key] = _Call(self.functions[name], outputs)
        return self.batches[key]


def payload_point(chain: Chain, points: list[PointMass]) -> PointMass:
    """Where the payload sits (eq. 32: the bucket's centre of mass), its mass left to runtime."""
    if points:
        return points[0]
    bucket = len(chain.masses) - 1
    return PointMass(bucket, chain.levers[bucket], 0.0)


@dataclass(frozen=True)
class PlantModel:
    """What the generated functions are built from: the model's parameters, its chain and
    where the payload sits; ``numbers``, the machine's numbers (MACHINE) as casadi symbols,
    which the chain's masses, centres of mass and inertias are made of, and ``inputs``, the
    symbols the functions take them as (``symbolic_plant``, ``numbers_symbols``); or None
    where they are the model's own floats."""

    model: ExcavatorModel
    chain: Chain
    payload: PointMass
    tip: symbolic.Tip
    numbers: Any = None
    inputs: Any = None

    def relief_limits(self) -> tuple[Any, Any]:
        """The forces (N) at which a cylinder's working side reaches the relief pressure,
        pulling -p A_ann and pushing p A_cap (``relief_force_limits``), of the numbers."""
        bore, rod, relief = self.numbers[40:44], self.numbers[44:48], self.numbers[48]
        return relief_forces(relief, *piston_areas(bore, rod))

    def inverse(self, q: Any, qd: Any, qdd: Any, mass: Any, tip_force: Any = None) -> Any:
        """The actuators' torques (N m), a ``tip_force`` (N, frame I) at the teeth held."""
        tip = None if tip_force is None else self.tip
        return symbolic.inverse_dynamics(self.chain, self.payload, q, qd, qdd, mass, tip, tip_force)

    def plant(self, x: Any, force: Any, tip_force: Any, mass: Any) -> Any:
        """x' under cylinder forces ``force`` (N) and ``tip_force`` (N, frame I)."""
        params, chain, payload = self.model.params, self.chain, self.payload
        return symbolic.plant(params, chain, payload, x, force, mass, self.tip, tip_force)


def plant_model(model: ExcavatorModel) -> PlantModel:
    """The PlantModel of ``model``'s machine: its chain without the payload (the payload's
    place, eq. 32, and the mass left to runtime), and the tooth tip (point 4), where a force
    given in frame I acts. Built from the empty machine whatever ``model``'s payload, so that
    every payload's engine is the same to the last bit (taking a payload out of the bucket's
    inertia again would leave rounding, and the hydraulic controller's dead-band jump can
    turn rounding into a different run)."""
    model = model.with_payload(0.0)
    chain, points = formulation_chain(model)
    frame = model.model.frames[model.model.getFrameId(POINT_FRAMES[4])]
    tip = symbolic.Tip(
        frame.parentJoint - 1, np.array(frame.placement.translation), WORLD_FROM_PAPER
    )
    return PlantModel(model, chain, payload_point(chain, points), tip)


def machine_numbers(model: ExcavatorModel) -> np.ndarray:
    """The MACHINE numbers of ``model``'s machine that its engine takes at runtime: each
    link's mass, centre of mass and inertia about it of the empty machine (LINK_NUMBERS),
    then the cylinders' bores and rods and the relief pressure (NaN where a machine has none:
    electric actuators, whose numbers are the electric engine's)."""
    chain = plant_model(model).chain
    inertia = chain.inertias
    links = np.column_stack(
        [
            chain.masses,
            chain.levers,
            *(inertia[:, i, j] for i, j in ((0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2))),
        ]
    )
    params = model.params
    cylinders = [per_cylinder(params, key, lenient=True) for key in ("bore", "rod")]
    relief = np.nan if params.circuit is None else params.relief_pressure
    return np.concatenate([links.ravel(), *cylinders, [relief]])


def numbers_symbols(name: str, values: np.ndarray, fold: bool = False) -> tuple[Any, Any]:
    """Casadi symbols for the runtime numbers ``values`` (a function's input) and what the
    equations are made of: the symbols, but an exact 0 where a value is 0. Which numbers are
    zero (a planar link's products of inertia and its centre of mass off its plane) is part
    of the structure, for it shapes the equations (the mass matrix's sparsity, and so its
    factorisation's rounding); ``zero_pattern`` is in the cache key. With ``fold``, the
    equations are made of the values themselves, as constants (the input stays, unused): an
    uncompiled engine, evaluated by casadi's virtual machine and never cached, then does the
    fewer operations of one machine's equations."""
    symbols = ca.SX.sym(name, len(values))
    if fold:
        return symbols, ca.SX(np.asarray(values, dtype=float))
    return symbols, ca.vertcat(*(0 if v == 0 else symbols[i] for i, v in enumerate(values)))


def zero_pattern(values: np.ndarray) -> bytes:
    """Which of ``values`` are exactly 0 (``numbers_symbols``), for a cache key."""
    return np.packbits(np.asarray(values) == 0).tobytes()


def symbolic_plant(model: ExcavatorModel, fold: bool = False) -> PlantModel:
    """The PlantModel of ``model``'s structure whose links' numbers are the symbols
    ``numbers`` (MACHINE, ``numbers_symbols``): the payload at the bucket's centre of mass
    (eq. 32); with ``fold``, its numbers folded in as constants (``numbers_symbols``)."""
    numeric = plant_model(model)
    inputs, numbers = numbers_symbols("machine", machine_numbers(model), fold)
    masses: Any = []
    levers: Any = []
    inertias: Any = []
    for i in range(len(numeric.chain.masses)):
        p = numbers[LINK_NUMBERS * i : LINK_NUMBERS * (i + 1)]
        xx, xy, yy, xz, yz, zz = (p[k] for k in range(4, 10))
        masses.append(p[0])
        levers.append(p[1:4])
        inertias.append(ca.blockcat([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]))
    chain = replace(numeric.chain, masses=masses, levers=levers, inertias=inertias)
    bucket = len(masses) - 1
    payload = PointMass(bucket, levers[bucket], 0.0)
    return PlantModel(numeric.model, chain, payload, numeric.tip, numbers, inputs)


def _step_functions(machine: PlantModel) -> dict[str, Any]:
    sym = ca.SX.sym
    q, qd, tau, tip, mass = sym("q", 4), sym("qd", 4), sym("tau", 4), sym("f_tip", 3), sym("m")
    zero = ca.SX.zeros(4)
    chain, payload, params = machine.chain, machine.payload, machine.model.params
    numbers = machine.inputs
    functions = {
        "mass_matrix": ca.Function(
            "mass_matrix", [q, mass, numbers], [symbolic.mass_matrix(chain, payload, q, mass)]
        ),
        "forward_dynamics": ca.Function(
            "forward_dynamics",
            [q, qd, tau, mass, numbers],
            [symbolic.forward_dynamics(chain, payload, q, qd, tau, mass)],
        ),
        "cylinders": ca.Function(
            "cylinders", [q, numbers], [*symbolic.cylinder_lengths(params, q)]
        ),
        "tip_torques": ca.Function(  # J_tip^T f: what the tip force adds to the joints
            "tip_torques",
            [q, tip, numbers],
            [machine.inverse(q, zero, zero, 0, None) - machine.inverse(q, zero, zero, 0, tip)],
        ),
    }
    for integrator, name in ROLLOUTS.items():
        functions[name] = _rollout(machine, name, integrator)
    return functions


def _batch_functions(machine: PlantModel, parallel: str) -> dict[str, Any]:
    return {
        f"{name}_block": _block(_rollout(machine, name, integrator), parallel)
        for integrator, name in ROLLOUTS.items()
    }


def _block(rollout: Any, parallel: str) -> Any:
    """``rollout`` mapped over BLOCK environments, the SHARED inputs shared: with OpenMP
    threads in generated C, else with casadi's own threads."""
    name = f"{rollout.name()}_block"
    if parallel == "openmp":  # only built to be compiled: see library.quiet_stderr
        return rollout.map(name, "openmp", BLOCK, SHARED, [])
    options = {"max_num_threads": os.cpu_count() or 1}
    return rollout.map(name, "thread", BLOCK, SHARED, [], options)


def _inverse_functions(machine: PlantModel) -> dict[str, Any]:
    sym = ca.SX.sym
    q, qd, qdd, mass = sym("q", 4), sym("qd", 4), sym("qdd", 4), sym("m")
    return {
        "inverse_dynamics": ca.Function(
            "inverse_dynamics",
            [q, qd, qdd, mass, machine.inputs],
            [machine.inverse(q, qd, qdd, mass)],
        )
    }


def _rollout(machine: PlantModel, name: str, integrator: str) -> Any:
    """CHUNK steps of control and ``integrator`` as one function (casadi's mapaccum)."""
    sym = ca.SX.sym
    x, ref_q, ref_qd, ref_qdd = sym("x", 8), sym("q_ref", 4), sym("qd_ref", 4), sym("qdd_ref", 4)
    tip, plant, controller = sym("f_tip", 3), sym("plant"), sym("ctrl")
    kp, kd, dt = sym("kp"), sym("kd"), sym("dt")
    params = machine.model.params
    low, high = machine.relief_limits()
    q, qd = x[:4], x[4:]
    command = ref_qdd + kd * (ref_qd - qd) + kp * (ref_q - q)
    _, dl_dq = symbolic.cylinder_lengths(params, q)
    torque = machine.inverse(q, qd, command, controller, tip)
    force = ca.fmin(ca.fmax(torque / dl_dq, low), high)
    after = symbolic.INTEGRATORS[integrator](lambda s: machine.plant(s, force, tip, plant), x, dt)
    inputs = [x, ref_q, ref_qd, ref_qdd, tip, plant, controller, kp, kd, dt, machine.inputs]
    step = ca.Function("step", inputs, [after, force])
    return step.mapaccum(name, CHUNK, [0], [0])


def structure_key(model: ExcavatorModel) -> str:
    """A hash of everything the generated functions are built from but the machine's numbers
    (``machine_numbers``, runtime inputs): the joints' placements and axes and gravity of the
    chain, the cylinders' pins and the six-bar (their bores and rods left out), the tip, the
    chunk and the equations' source. Machines of one structure share every library."""
    machine = plant_model(model)
    chain = machine.chain
    digest = hashlib.sha256()
    for array in (
        chain.rotations,
        chain.offsets,
        chain.axes,
        chain.gravity,
        machine.tip.lever,
        machine.tip.world_from_input,
    ):
        digest.update(np.ascontiguousarray(array, dtype=float).tobytes())
    numbers = ("bore", "rod", "min_length", "max_length", "lead")  # runtime, or not in it
    cylinders = sorted(
        (c, k, v)
        for c, f in model.params.cylinders.items()
        for k, v in f.items()
        if k not in numbers
    )
    digest.update(repr((cylinders, model.params.chain, machine.tip.body, MACHINE, CHUNK)).encode())
    digest.update(zero_pattern(machine_numbers(model)))
    for source in (symbolic.__file__, __file__):
        digest.update(Path(source or "").read_bytes())  # a change of the equations, too
    return digest.hexdigest()[:20]


def engine_group(
    model: ExcavatorModel, group: str, parallel: str = "openmp", fold: bool = False
) -> dict[str, Any]:
    """The functions of one of the engine's libraries, GROUPS (module docstring), their
    batches ``parallel`` ("openmp" in generated C, or "thread"); with ``fold``, the machine's
    numbers folded in (an uncompiled engine's)."""
    machine = symbolic_plant(model, fold)
    if group == "inverse":
        return _inverse_functions(machine)
    if group == "batch":
        return _batch_functions(machine, parallel)
    return _step_functions(machine)


def compiled_group(
    model: ExcavatorModel, group: str, key: str, compiler: str, cache: Path | None = None
) -> tuple[dict[str, Any], Path]:
    """The library of one of GROUPS for ``model``'s structure, whose ``structure_key`` is ``key``:
    loaded from ``cache``, or built and compiled by ``compiler`` first."""
    build = partial(engine_group, model, group)
    names, flags = GROUPS[group], GROUP_FLAGS[group]
    return compiled_functions(build, names, f"engine-{group}", key, compiler, flags, cache)


def build_engine(model: ExcavatorModel, compiled: bool = True, cache: Path | None = None) -> Engine:
    """The engine of ``model``'s machine, its numbers bound (its payload is a runtime input),
    compiled and cached in ``cache`` (default: ``cache_folder()``) where a C compiler is
    found, else uncompiled with one line on stderr; ``compiled=False`` asks for the
    uncompiled functions, silently. A structure already in the cache is loaded without
    building its expressions, whatever the machine's numbers."""
    require_spatial(model.params, "the engine (a three-dimensional arm)")
    require_swing(model.params, "the engine")
    compiler = uncompiled("the engine") if compiled else None
    key = structure_key(model)

    def load(group: str) -> tuple[dict[str, Any], Path | None]:
        if compiler is None:
            return engine_group(model, group, "thread", fold=True), None
        return compiled_group(model, group, key, compiler, cache)

    engine = Engine({}, compiler is not None, [], machine_numbers(model), load)
    for group in ("step", "inverse"):
        engine.group(group)
    return engine


def rollout(
    engine: Engine,
    reference: Any,
    x0: np.ndarray,
    steps: int,
    plant_payload: float,
    controller_payload: float,
    kp: float,
    kd: float,
    integrator: str = "rk4",
    tip_force: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """``steps`` steps of ``reference.dt`` from state ``x0`` (q, qd) with ``integrator``
    ("rk4" or "euler"): the states (steps + 1, 8) and the cylinder forces (steps, 4) held
    over each step. ``reference`` is an ``excavator.analysis.simulation.Reference`` with at
    least ``steps`` samples; ``tip_force`` (3,) or (steps, 3), N in frame I, pushes on the
    tooth tip (module docstring). A batch of one (``simulate_batch``)."""
    states, forces = simulate_batch(
        engine,
        reference,
        np.asarray(x0, float)[None],
        steps,
        np.array([plant_payload]),
        np.array([controller_payload]),
        kp,
        kd,
        integrator=integrator,
        tip_force=tip_force,
    )
    return states[0], forces[0]


def _padded(samples: np.ndarray) -> np.ndarray:
    """(CHUNK, k) rows of ``samples`` (count, k), the last repeated to fill the chunk: casadi's
    column-major (k, CHUNK) matrix, in memory."""
    filled = np.vstack([samples, np.repeat(samples[-1:], CHUNK - len(samples), axis=0)])
    return np.ascontiguousarray(filled, dtype=float)


class _Call:
    """One evaluation of a casadi function through its buffer: inputs and outputs are NumPy
    arrays in casadi's column-major layout (a (rows, cols) matrix is a C-ordered (cols, rows)
    array), passed without copies. (Converting the outputs of a batch to and from casadi's
    DM took longer than computing them.)"""

    def __init__(self, function: Any, outputs: list[np.ndarray]) -> None:
        self.buffer, self.trigger = function.buffer()
        self.outputs = outputs
        for i, out in enumerate(outputs):
            self.buffer.set_res(i, out.data)

    def __call__(self, *inputs: np.ndarray) -> None:
        held = [np.ascontiguousarray(x, dtype=float) for x in inputs]  # alive until the end
        for i, x in enumerate(held):
            self.buffer.set_arg(i, x.data)
        self.trigger()


def simulate_batch(
    engine: Engine,
    reference: Any,
    x0: np.ndarray,
    steps: int,
    plant_payload: np.ndarray,
    controller_payload: np.ndarray,
    kp: float,
    kd: float,
    integrator: str = "rk4",
    tip_force: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """``rollout`` of N independent simulations at once, in blocks of BLOCK on every core:
    starts ``x0`` (N, 8), payloads (N,) of plant and controller, the same
    reference, gains, tip force and ``integrator``. Returns states (N, steps + 1, 8) and
    forces (N, steps, 4)."""
    x = np.asarray(x0, dtype=float)
    n = len(x)
    require(n * steps * 12 * 8, f"a batch of {n} simulations of {steps} steps")
    tip = np.broadcast_to(np.zeros(3) if tip_force is None else tip_force, (steps, 3))
    size = 1 if n == 1 else BLOCK
    call = engine.batch(integrator, size)
    after, held = call.outputs
    payloads = [
        np.broadcast_to(np.asarray(p, float), (n,)) for p in (plant_payload, controller_payload)
    ]
    gains = [np.full(CHUNK, value) for value in (kp, kd, reference.dt)]  # per step, as mapped
    numbers = np.repeat(engine.numbers[None], CHUNK, axis=0)
    states, forces = np.empty((n, steps + 1, 8)), np.empty((n, steps, 4))
    states[:, 0] = x
    for start in range(0, steps, CHUNK):
        count = min(CHUNK, steps - start)
        piece = slice(start, start + count)
        refs = [_padded(getattr(reference, name)[piece]) for name in ("q", "qd", "qdd")]
        for first in range(0, n, size):
            envs = np.minimum(np.arange(first, first + size), n - 1)  # the last block padded
            per_env = [np.repeat(p[envs], CHUNK) for p in payloads]
            call(states[envs, start], *refs, _padded(tip[piece]), *per_env, *gains, numbers)
            keep = min(size, n - first)
            states[first : first + keep, start + 1 : start + 1 + count] = after[:keep, :count]
            forces[first : first + keep, piece] = held[:keep, :count]
    return states, forces
