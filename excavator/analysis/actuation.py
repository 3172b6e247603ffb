"""Hydraulic actuation: the move operation (or spool commands from a file) run through the
valves, pump and oil of the parameter file's ``hydraulics`` section, and the energy ledger.

The simulation itself is ``excavator.engine.actuation`` (compiled, linearly implicit); this
module starts it at rest on the path with the pressures that hold the arm (eq. 19), reads
spool files, and turns the run into columns and a ledger.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from excavator.analysis.operation import Operation
from excavator.analysis.simulation import Reference, move_reference
from excavator.budget import require
from excavator.dynamics.algorithms import gravity_torques
from excavator.dynamics.model import ExcavatorModel
from excavator.engine.actuation import (
    LINES,
    MONITORS,
    SUBSTEPS,
    HydraulicRun,
    build_hydraulic_engine,
    rest_pressures,
    run_hydraulic,
)
from excavator.errors import ExcavatorError
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.kinematics.frames import link_poses
from excavator.kinematics.path import MOVE_PERIOD
from excavator.machine.csv_files import read_table
from excavator.machine.parameters import require_circuit

__all__ = [
    "BYTES_PER_STEP",
    "HYDRAULIC_COLUMNS",
    "HydraulicSimulation",
    "Ledger",
    "cycle_ledgers",
    "hydraulic_simulation",
    "ledger",
    "load_spools",
]

BYTES_PER_STEP = 2000
"""Memory (bytes) one step of a hydraulic simulation keeps: states, ledger and monitors."""
MAX_SPOOL_BYTES = 256 * 2**20
SPOOL_RANGES = {"t": (0.0, 1e6), **{f"u{k}": (-1.0, 1.0) for k in range(1, 5)}}
"""A spool file's columns, in order, and their ranges (s; each spool's command, 1)."""
BYTES_PER_SPOOL_ROW = 256
"""Memory (bytes) one row of a spool file takes as it is read: an estimate, rounded up."""
HYDRAULIC_COLUMNS = (
    "t",
    *(f"{name}{k}" for name in ("q", "qd", "pA", "pB", "spool", "force") for k in range(1, 5)),
    "pump_pressure",
    "pump_flow",
    "error",
    *(f"{name}{k}" for name in ("relief", "end_stop", "cavitation") for k in range(1, 5)),
    "pump_saturated",
)
"""Columns of ``simulate --actuation hydraulic`` (s, rad, rad/s, Pa, 1, N, Pa, m^3/s, m; the
flags 0 or 1)."""


@dataclass(frozen=True, repr=False)
class HydraulicSimulation(Frozen):
    """A hydraulic run as columns: ``table`` (N, len(HYDRAULIC_COLUMNS)) in SI, and ``run``,
    the engine's states, ledger and monitors."""

    table: np.ndarray
    run: HydraulicRun

    def column(self, name: str) -> np.ndarray:
        return self.table[:, HYDRAULIC_COLUMNS.index(name)]

    def sides(self, name: str) -> np.ndarray:
        """The four columns ``name``1..4 as (N, 4): "q", "pA", "spool", ..."""
        return np.column_stack([self.column(f"{name}{k}") for k in range(1, 5)])

    def operation(self, model: ExcavatorModel) -> Operation:
        """The run as an Operation (for the viewer): qdd by differences of qd, tau = F dl/dq."""
        q, qd, force = self.sides("q"), self.sides("qd"), self.sides("force")
        length, dl_dq = cylinder_lengths(model.params, q)
        t = self.column("t")
        qdd = np.gradient(qd, t, axis=0)
        return Operation(t, q, qd, qdd, force * dl_dq, length, dl_dq, dl_dq * qd, force)


def _rest_state(model: ExcavatorModel, q: np.ndarray) -> np.ndarray:
    """At rest at pose q, the chambers holding the static forces of eq. 19."""
    from excavator.hydraulics.circuit import circuit_of

    _, dl_dq = cylinder_lengths(model.params, q[None])
    static = gravity_torques(model, q)[0] / dl_dq[0]
    circuit = circuit_of(model.params)
    p_a, p_b = rest_pressures(circuit, static)
    pump, bristles = [circuit.neutral_pressure()], np.zeros(4)
    return np.concatenate([q, np.zeros(4), p_a, p_b, np.zeros(4), pump, bristles])


def hydraulic_simulation(
    model: ExcavatorModel,
    dt: float,
    duration: float,
    feedback: float = 10.0,
    spools: tuple[np.ndarray, np.ndarray] | None = None,
    compiled: bool = True,
    tip_force: np.ndarray | None = None,
    reference: Reference | None = None,
    payload: np.ndarray | None = None,
    soil: bool = False,
    substeps: int = SUBSTEPS,
) -> HydraulicSimulation:
    """The arm on its hydraulics for ``duration`` s in control steps of ``dt``, from rest on
    the move's path (eq. 33) at t = 0: tracking the move in closed loop (``feedback`` in 1/s,
    ``excavator.engine.actuation``), or driven by ``spools`` (times, commands (N, 4)) in open
    loop, linearly interpolated; ``tip_force`` (3,) or (steps, 3), N in frame I, pushes on the
    teeth; ``reference`` (at least duration / dt + 1 samples of dt) is tracked instead of
    the move; ``payload`` (steps,), kg per step, replaces the model's; with ``soil`` the tip
    force is a soil's resistance of at most that force, which holds the teeth back where
    they stall (``excavator.engine.actuation``); ``substeps``, the integration steps per
    control step. Raises ExcavatorError without a ``hydraulics`` section."""
    require_circuit(model.params, "--actuation hydraulic")
    steps = max(1, round(duration / dt))
    require(steps * BYTES_PER_STEP, f"a hydraulic simulation of {steps} steps")
    if reference is None:
        reference = move_reference(model.params, dt, steps)
    elif len(reference.q) < steps + 1 or abs(reference.dt - dt) > 1e-12:
        raise ExcavatorError(f"the reference needs {steps + 1} samples of {dt:g} s")
    else:
        reference = reference.piece(0, steps + 1)
    engine = build_hydraulic_engine(model, compiled, substeps=substeps)
    commands = None
    if spools is not None:
        times = np.arange(steps) * dt
        commands = np.column_stack([np.interp(times, spools[0], u) for u in spools[1].T])
    run = run_hydraulic(
        engine,
        reference,
        _rest_state(model, reference.q[0]),
        steps,
        model.payload_mass if payload is None else payload,
        feedback,
        commands,
        tip_force,
        soil,
    )
    return HydraulicSimulation(_table(model, reference, run), run)


def _table(model: ExcavatorModel, reference: Reference, run: HydraulicRun) -> np.ndarray:
    x, watch = run.states, dict(zip(MONITORS, run.monitors.T, strict=True))
    point3 = link_poses(model.params, x[:, :4])["bucket"][1]
    error = np.linalg.norm(point3 - link_poses(model.params, reference.q)["bucket"][1], axis=1)
    flags = [watch[f"{name}{k}"] for name in ("relief", "stop", "cavitation") for k in range(1, 5)]
    return np.column_stack(
        [
            np.arange(len(x)) * run.dt,
            x[:, :20],  # q, qd, pA, pB, spools: the pump line is pump_pressure
            run.monitors[:, :4],
            watch["pump_pressure"],
            watch["pump_flow"],
            error,
            *flags,
            (watch["share"] < 1 - 1e-9).astype(float),
        ]
    )


@dataclass(frozen=True)
class Ledger:
    """Where the pump's shaft energy went over a run (J): ``lines`` maps each line to its
    energy, summing to ``shaft``; ``recoverable``, the energy the boom's load gave back while
    lowering (negative work of the boom cylinder); ``efficiency``, the positive work on the
    arm over the shaft energy; ``closure``, (shaft - sum of lines) / shaft."""

    shaft: float
    lines: dict[str, float]
    recoverable: float
    efficiency: float
    closure: float


def ledger(
    sim: HydraulicSimulation, pump_efficiency: float, start: int = 0, stop: int = -1
) -> Ledger:
    """The energy ledger of a hydraulic run (``excavator.engine.actuation.LINES``) between
    its samples ``start`` and ``stop`` (default: the whole run): the pump's hydraulic energy
    divided by its efficiency is the shaft's, and the pump's own loss is the difference. An
    open-centre circuit's bypass, main relief and pump line have lines of their own (on a
    load-sensing pump they are exactly 0, and left out)."""
    energy = sim.run.energy[stop] - sim.run.energy[start]
    total = dict(zip(LINES, energy, strict=True))
    hydraulic = total["pump"]
    shaft = hydraulic / pump_efficiency
    lines = {"pump loss": shaft - hydraulic}
    if any(total[key] for key in ("bypass", "main_relief", "line_compression")):  # open centre
        lines["open-centre bypass"] = total["bypass"]
        lines["main relief"] = total["main_relief"]
        lines["oil compression, pump line"] = total["line_compression"]
    names = {
        "meter_in": "throttling, meter-in",
        "meter_out": "throttling, meter-out",
        "relief": "reliefs and make-up",
        "leakage": "leakage",
        "compression": "oil compression",
        "friction": "friction",
        "end_stop": "end stops",
    }
    for key, label in names.items():
        for k, cylinder in enumerate(("swing", "boom", "stick", "bucket"), start=1):
            lines[f"{label}, {cylinder}"] = total[f"{key}{k}"]
    for k, cylinder in enumerate(("swing", "boom", "stick", "bucket"), start=1):
        lines[f"work on the arm, {cylinder} extending"] = total[f"work_extending{k}"]
        lines[f"work on the arm, {cylinder} retracting"] = total[f"work_retracting{k}"]
    given_back = sum(total[f"given_back{k}"] for k in range(1, 5))
    net = sum(total[f"work_extending{k}"] + total[f"work_retracting{k}"] for k in range(1, 5))
    positive = net + given_back  # the work the cylinders did on the arm, none given back
    closure = (shaft - sum(lines.values())) / shaft if shaft else 0.0
    efficiency = positive / shaft if shaft else 0.0
    return Ledger(shaft, lines, total["given_back2"], efficiency, closure)


def cycle_ledgers(
    sim: HydraulicSimulation, pump_efficiency: float, period: float = MOVE_PERIOD
) -> list[Ledger]:
    """The ledger of each whole cycle of ``period`` s (the move's, eq. 33) in the run."""
    per = round(period / sim.run.dt)
    cycles = (len(sim.table) - 1) // per
    return [ledger(sim, pump_efficiency, k * per, (k + 1) * per) for k in range(cycles)]


def load_spools(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """A spool-command file: CSV ``t,u1,u2,u3,u4`` (s; each in [-1, 1], as joysticks give),
    times from 0, increasing, read by the one CSV reader (``excavator.machine.csv_files``)."""
    spools = tuple(SPOOL_RANGES)[1:]

    def header_rule(names: list[str]) -> str | None:
        return None if names == list(SPOOL_RANGES) else "the header must be t,u1,u2,u3,u4"

    table = read_table(
        path,
        "spool file",
        tuple(SPOOL_RANGES),
        SPOOL_RANGES,
        max_bytes=MAX_SPOOL_BYTES,
        bytes_per_row=BYTES_PER_SPOOL_ROW,
        min_rows=2,
        increasing="t",
        header_rule=header_rule,
    )
    if table.values[0, 0] != 0:
        raise ExcavatorError(f"{table.where(0, 't')}: the first time must be 0")
    return table.column("t"), table.columns(spools)
