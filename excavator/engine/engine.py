"""The step engine: the machine's dynamics, cylinders, controller and integrator as casadi
functions, generated as C, compiled once per machine and cached; uncompiled where there is no
compiler.

``build_engine(model)`` makes, for the model's machine:

- ``inverse_dynamics(q, qd, qdd, payload)`` (N m), ``mass_matrix(q, payload)`` (kg m^2) and
  ``forward_dynamics(q, qd, tau, payload)`` (rad/s^2), the payload (kg) a runtime input;
- ``cylinders(q)``: lengths (m) and dl/dq (m/rad) of eqs. 20-29;
- ``rollout(x, q_ref, qd_ref, qdd_ref, plant_payload, controller_payload, kp, kd, dt)``:
  ``CHUNK`` steps of the computed-torque controller of ``excavator.analysis.simulation``
  (saturated at relief, held over each step) and RK4, in one call: the states after each
  step (8, CHUNK) and the forces held over it (4, CHUNK); ``rollout_euler`` the same with
  semi-implicit Euler.

The compiled library is cached in ``$XDG_CACHE_HOME/excavator`` (``~/.cache/excavator``),
keyed by a hash of everything it is built from: the links' placements, masses and inertias,
the cylinders' geometry and relief limits, the chunk and the casadi version. It is written
atomically, and an entry that will not load is built again. ``EXCAVATOR_NO_COMPILER=1``, or no
C compiler on the PATH, runs the same functions uncompiled, with one line on stderr saying so.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from excavator.budget import require
from excavator.cache import cache_folder
from excavator.dynamics.algorithms import formulation_chain
from excavator.dynamics.formulations import Chain, PointMass
from excavator.dynamics.model import ExcavatorModel
from excavator.engine import symbolic
from excavator.hydraulics.forces import relief_force_limits

__all__ = [
    "CHUNK",
    "NO_COMPILER",
    "Engine",
    "build_engine",
    "cache_folder",
    "payload_point",
    "rollout",
]

CHUNK = 250
"""Steps per rollout call: a longer run calls the rollout again from where it stopped."""
NO_COMPILER = "EXCAVATOR_NO_COMPILER"
"""Set to 1 to run the engine uncompiled even where a compiler is found."""
FUNCTIONS = (
    "inverse_dynamics",
    "mass_matrix",
    "forward_dynamics",
    "cylinders",
    "rollout",
    "rollout_euler",
)


@dataclass(frozen=True)
class Engine:
    """The casadi functions of one machine (module docstring), and whether they are compiled."""

    functions: dict[str, Any]
    compiled: bool
    library: Path | None

    def __getattr__(self, name: str) -> Any:
        try:
            return self.functions[name]
        except KeyError:
            raise AttributeError(name) from None


def payload_point(chain: Chain, points: list[PointMass]) -> PointMass:
    """Where the payload sits (eq. 32: the bucket's centre of mass), its mass left to runtime."""
    if points:
        return points[0]
    bucket = len(chain.masses) - 1
    return PointMass(bucket, chain.levers[bucket], 0.0)


def _functions(model: ExcavatorModel) -> dict[str, Any]:
    chain, points = formulation_chain(model)
    payload = payload_point(chain, points)
    sym = ca.SX.sym
    q, qd, qdd, tau, mass = sym("q", 4), sym("qd", 4), sym("qdd", 4), sym("tau", 4), sym("m")
    length, dl_dq = symbolic.cylinder_lengths(model.params, q)
    functions = {
        "inverse_dynamics": ca.Function(
            "inverse_dynamics",
            [q, qd, qdd, mass],
            [symbolic.inverse_dynamics(chain, payload, q, qd, qdd, mass)],
        ),
        "mass_matrix": ca.Function(
            "mass_matrix", [q, mass], [symbolic.mass_matrix(chain, payload, q, mass)]
        ),
        "forward_dynamics": ca.Function(
            "forward_dynamics",
            [q, qd, tau, mass],
            [symbolic.forward_dynamics(chain, payload, q, qd, tau, mass)],
        ),
        "cylinders": ca.Function("cylinders", [q], [length, dl_dq]),
    }
    for name, integrator in (("rollout", "rk4"), ("rollout_euler", "euler")):
        functions[name] = _rollout(
            model, chain, payload, functions["inverse_dynamics"], functions["cylinders"], integrator
        )
    return functions


def _rollout(
    model: ExcavatorModel,
    chain: Chain,
    payload: PointMass,
    inverse: Any,
    cylinders: Any,
    integrator: str,
) -> Any:
    """CHUNK steps of control and ``integrator`` as one function (casadi's mapaccum)."""
    sym = ca.SX.sym
    x, ref_q, ref_qd, ref_qdd = sym("x", 8), sym("q_ref", 4), sym("qd_ref", 4), sym("qdd_ref", 4)
    plant, controller, kp, kd, dt = sym("plant"), sym("ctrl"), sym("kp"), sym("kd"), sym("dt")
    low, high = relief_force_limits(model.params)
    q, qd = x[:4], x[4:]
    command = ref_qdd + kd * (ref_qd - qd) + kp * (ref_q - q)
    _, dl_dq = cylinders(q)
    force = ca.fmin(ca.fmax(inverse(q, qd, command, controller) / dl_dq, low), high)
    after = symbolic.INTEGRATORS[integrator](
        lambda s: symbolic.plant(model.params, chain, payload, s, force, plant), x, dt
    )
    step = ca.Function(
        "step", [x, ref_q, ref_qd, ref_qdd, plant, controller, kp, kd, dt], [after, force]
    )
    name = "rollout" if integrator == "rk4" else f"rollout_{integrator}"
    return step.mapaccum(name, CHUNK, [0], [0])


def _key(model: ExcavatorModel) -> str:
    chain, _ = formulation_chain(model)
    digest = hashlib.sha256()
    for array in (
        chain.rotations,
        chain.offsets,
        chain.axes,
        chain.masses,
        chain.levers,
        chain.inertias,
        chain.gravity,
        *relief_force_limits(model.params),
    ):
        digest.update(np.ascontiguousarray(array, dtype=float).tobytes())
    cylinders = sorted((c, k, v) for c, f in model.params.cylinders.items() for k, v in f.items())
    digest.update(repr((cylinders, CHUNK, ca.CasadiMeta.version())).encode())
    digest.update(Path(symbolic.__file__).read_bytes())  # a change of the equations, too
    return digest.hexdigest()[:20]


def _compiler() -> str | None:
    if os.environ.get(NO_COMPILER, "") not in ("", "0"):
        return None
    return shutil.which("cc") or shutil.which("gcc")


def _compile(functions: dict[str, Any], library: Path, compiler: str) -> None:
    """Generate the functions' C, compile it into ``library``, atomically."""
    library.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=library.parent) as folder:
        generator = ca.CodeGenerator("engine.c", {"with_header": False})
        for name in FUNCTIONS:
            generator.add(functions[name])
        generator.generate(folder + os.sep)
        built = Path(folder) / library.name
        subprocess.run(
            [compiler, "-O1", "-shared", "-fPIC", "-o", str(built), str(Path(folder) / "engine.c")],
            check=True,
            capture_output=True,
        )
        digest = Path(folder) / "digest"
        digest.write_text(_digest(built))
        os.replace(built, library)  # a new file: a library mapped by another process stays
        os.replace(digest, _digest_file(library))


def _digest(library: Path) -> str:
    return hashlib.sha256(library.read_bytes()).hexdigest()


def _digest_file(library: Path) -> Path:
    return library.with_name(library.name + ".sha256")


def _intact(library: Path) -> bool:
    """Whether a cached library is the one that was compiled: its bytes match the digest
    written beside it (a truncated or overwritten entry does not)."""
    try:
        return _digest_file(library).read_text() == _digest(library)
    except OSError:
        return False


def _load(library: Path) -> dict[str, Any]:
    return {name: ca.external(name, str(library)) for name in FUNCTIONS}


def build_engine(model: ExcavatorModel, compiled: bool = True, cache: Path | None = None) -> Engine:
    """The engine of ``model``'s machine (its payload is a runtime input), compiled and cached
    in ``cache`` (default: ``cache_folder()``) where a C compiler is found, else uncompiled
    with one line on stderr; ``compiled=False`` asks for the uncompiled functions, silently."""
    functions = _functions(model)
    if not compiled:
        return Engine(functions, False, None)
    compiler = _compiler()
    if compiler is None:
        print(
            "excavator: no C compiler (or EXCAVATOR_NO_COMPILER set): the engine runs uncompiled",
            file=sys.stderr,
        )
        return Engine(functions, False, None)
    library = (cache or cache_folder()) / f"engine-{_key(model)}.so"
    if not _intact(library):  # missing, or corrupt: build it (again)
        _compile(functions, library, compiler)
    return Engine(_load(library), True, library)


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
) -> tuple[np.ndarray, np.ndarray]:
    """``steps`` steps of ``reference.dt`` from state ``x0`` (q, qd) with ``integrator``
    ("rk4" or "euler"): the states (steps + 1, 8) and the cylinder forces (steps, 4) held
    over each step. ``reference`` is an ``excavator.analysis.simulation.Reference`` with at
    least ``steps`` samples. A batch of one (``rollout_batch``)."""
    states, forces = rollout_batch(
        engine,
        reference,
        np.asarray(x0, float)[None],
        steps,
        np.array([plant_payload]),
        np.array([controller_payload]),
        kp,
        kd,
        threads=1,
        integrator=integrator,
    )
    return states[0], forces[0]


def _padded(samples: np.ndarray) -> np.ndarray:
    """(4, CHUNK) columns of ``samples`` (k, 4), the last repeated to fill the chunk."""
    filled = np.vstack([samples, np.repeat(samples[-1:], CHUNK - len(samples), axis=0)])
    return filled.T


def rollout_batch(
    engine: Engine,
    reference: Any,
    x0: np.ndarray,
    steps: int,
    plant_payload: np.ndarray,
    controller_payload: np.ndarray,
    kp: float,
    kd: float,
    threads: int | None = None,
    integrator: str = "rk4",
) -> tuple[np.ndarray, np.ndarray]:
    """``rollout`` of N independent simulations at once, on ``threads`` threads (default:
    one per core): starts ``x0`` (N, 8), payloads (N,) of plant and controller, the same
    reference, gains and ``integrator``. Returns states (N, steps + 1, 8) and forces
    (N, steps, 4)."""
    x = np.asarray(x0, dtype=float)
    n = len(x)
    require(n * steps * 12 * 8, f"a batch of {n} simulations of {steps} steps")
    function = engine.functions["rollout" if integrator == "rk4" else f"rollout_{integrator}"]
    mapped = function.map(n, "thread", threads or os.cpu_count() or 1)
    # the rollout maps its per-step inputs over CHUNK steps: one block of CHUNK per environment
    plant = np.repeat(np.broadcast_to(np.asarray(plant_payload, float), (n,)), CHUNK)[None, :]
    controller = np.repeat(np.broadcast_to(np.asarray(controller_payload, float), (n,)), CHUNK)[
        None, :
    ]
    states, forces = np.empty((n, steps + 1, 8)), np.empty((n, steps, 4))
    states[:, 0] = x
    state = x.T
    for start in range(0, steps, CHUNK):
        count = min(CHUNK, steps - start)
        refs = [
            _padded(getattr(reference, name)[start : start + count]) for name in ("q", "qd", "qdd")
        ]
        after, held = mapped(state, *refs, plant, controller, kp, kd, reference.dt)
        after = np.array(after).reshape(8, n, CHUNK)[:, :, :count]
        held = np.array(held).reshape(4, n, CHUNK)[:, :, :count]
        states[:, start + 1 : start + 1 + count] = after.transpose(1, 2, 0)
        forces[:, start : start + count] = held.transpose(1, 2, 0)
        state = after[:, :, -1]
    return states, forces
