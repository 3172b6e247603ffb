"""The dig-and-dump cycle: approach, penetrate, drag, curl, lift, swing, dump and return.

The cycle is set by a few numbers (``CycleSpec``): where the cut starts (its radius from the
slew axis), how deep and how long it is, the slew to the truck and the dump height. Each
phase moves the tooth tip (point 4) along a straight line in the arm's plane, the bucket's
pitch theta2 + theta3 + theta4 and the house's slew between two keyframes, on a
minimum-jerk time law s = 10 tau^3 - 15 tau^4 + 6 tau^5, whose exact derivatives give the
rates. The arm points straight ahead of the house (theta1 = 0); the house slews for the
truck (``excavator.dynamics.whole_machine``). Point 3 follows from the tip and the pitch,
p3 = p4 - l34 (cos pitch, sin pitch), and the joints from the inverse kinematics (eqs.
34-39, the pitch changing, ``pose_rates``).

The soil. Below the ground the tip cuts to the depth d = y_ground - y_tip, as the bucket is
dragged toward the machine: the bucket is a flat blade along its chord from the pin to the
teeth, at the rake rho between the chord and the horizontal (clamped to RAKE_LIMITS: out of
them the bucket's shell, not its teeth, meets the soil), and the soil's force is Reece's
(``excavator.analysis.soil``) on the bucket's width W_f, at the tip's speed toward the
machine. The swept soil, W_f d v dt, fills the bucket at its density in place, gamma/g, up to
the heaped volume of eqs. 30-31 (a bank cubic metre takes a cubic metre of the heap: no
swell, an assumption; the rest spills); the load empties over the dump. The load is a point
mass at the bucket's centre of mass (eq. 32), so the payload m(t) now changes with time.

The dynamics. The joint torques are RNEA's on the whole machine, slewing, at the payload of
each sample (linear in m: tau = tau_0 + m (tau_1 - tau_0)), plus the momentum of the soil
taken up from rest, m_dot J_c^T v_c (the derivative of the payload's momentum in Lagrange's
equations with a time-varying mass), less the soil's force at the tip, J_tip^T F_tip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from excavator.analysis.operation import BYTES_PER_SAMPLE, Operation
from excavator.analysis.soil import cutting_force
from excavator.budget import require
from excavator.dynamics.model import ExcavatorModel
from excavator.dynamics.whole_machine import WholeMachine, whole_machine, whole_torques
from excavator.errors import ExcavatorError, ReachError
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.hydraulics.forces import cylinder_forces, extension_rates
from excavator.kinematics.frames import bucket_point_jacobian, tip_jacobian
from excavator.kinematics.inverse import inverse_pose
from excavator.kinematics.rates import pose_rates
from excavator.machine.parameters import require_bucket
from excavator.machine.payload import bucket_load
from excavator.machine.soils import Soil

__all__ = [
    "PHASES",
    "RAKE_LIMITS",
    "SETTLED",
    "Cycle",
    "CycleSpec",
    "ElectricCycle",
    "HydraulicCycle",
    "dig_cycle",
    "electric_cycle",
    "hydraulic_cycle",
]

PHASES = ("approach", "penetrate", "drag", "curl", "lift", "swing", "dump", "return")
RAKE_LIMITS = (math.radians(15.0), math.radians(100.0))
"""Rake angles (rad) within which the bucket cuts as a flat blade along its chord."""


@dataclass(frozen=True, repr=False)
class CycleSpec(Frozen):
    """A dig-and-dump cycle: the cut starts at ``radius`` (m) from the slew axis, ``depth``
    (m) below the ground and ``length`` (m) long toward the machine; the house slews by
    ``swing`` (rad) to the truck, where the teeth dump at ``dump_height`` (m) above the
    ground; each phase of PHASES lasts ``durations`` (s). The attitudes (bucket pitch, rad)
    are ours, those of a bucket that digs with its teeth down and toward the machine and
    carries curled: an assumption, like the durations (a cycle of about 15 s)."""

    radius: float = 3.1
    depth: float = 0.2
    length: float = 0.8
    swing: float = math.pi / 2
    dump_height: float = 1.6
    durations: tuple[float, ...] = (1.5, 1.0, 2.0, 1.5, 1.5, 2.5, 1.5, 3.0)
    dig_pitch: float = math.radians(-120.0)
    drag_pitch: float = math.radians(-135.0)
    carry_pitch: float = math.radians(-190.0)
    dump_pitch: float = math.radians(-50.0)

    def keyframes(self, ground: float, swing_pin: float) -> np.ndarray:
        """(9, 4): tip x and y in frame I (m), pitch and slew (rad), at each phase's ends."""
        x0, dig = self.radius - swing_pin, self.radius - swing_pin - 0.15
        end = dig - self.length
        carry = (end - 0.25, ground + 0.15)
        dump = (x0 - 0.4, ground + self.dump_height)
        return np.array(
            [
                [x0 + 0.2, ground + 0.6, self.dig_pitch + math.radians(20), 0.0],
                [x0, ground, self.dig_pitch, 0.0],
                [dig, ground - self.depth, self.dig_pitch, 0.0],
                [end, ground - self.depth, self.drag_pitch, 0.0],
                [*carry, self.carry_pitch, 0.0],
                [*dump, self.carry_pitch, 0.0],
                [*dump, self.carry_pitch, self.swing],
                [dump[0] + 0.3, dump[1], self.dump_pitch, self.swing],
                [x0 + 0.2, ground + 0.6, self.dig_pitch + math.radians(20), 0.0],
            ]
        )


@dataclass(frozen=True, repr=False)
class Cycle(Frozen):
    """A dig-and-dump cycle, sample by sample: ``t`` (N,) s, ``phase`` (N,) the index in
    PHASES; the arm ``q``, ``qd``, ``qdd`` (N, 4) and the house's ``slew``, ``slew_rate``,
    ``slew_acceleration`` (N,), rad and s; the tip's ``depth`` in the soil (m), the ``rake``
    (rad), the soil's force on the teeth ``tip_force`` (N, 3) in N in frame I, the
    ``payload`` (kg) and its ``inflow`` (kg/s, soil taken up from rest), the ``swept`` bank
    volume (m^3) so far; and the ``operation`` (joint torques and cylinder forces, eq. 19)."""

    t: np.ndarray
    phase: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    slew: np.ndarray
    slew_rate: np.ndarray
    slew_acceleration: np.ndarray
    depth: np.ndarray
    rake: np.ndarray
    tip_force: np.ndarray
    payload: np.ndarray
    inflow: np.ndarray
    swept: np.ndarray
    operation: Operation = field(repr=False)


def _law(tau: np.ndarray, duration: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Minimum jerk: s, ds/dt, d2s/dt2 at normalised times ``tau`` in [0, 1]."""
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    sd = 30 * tau**2 * (1 - tau) ** 2 / duration
    sdd = 60 * tau * (1 - 3 * tau + 2 * tau**2) / duration**2
    return s, sd, sdd


def _path(spec: CycleSpec, keys: np.ndarray, dt: float) -> tuple[np.ndarray, ...]:
    """Times, phase indices, and the keyframe quantities with their first two derivatives."""
    pieces, start = [], 0.0
    for j, duration in enumerate(spec.durations):
        steps = max(2, round(duration / dt))
        tau = np.arange(steps) / steps
        s, sd, sdd = _law(tau, duration)
        delta = keys[j + 1] - keys[j]
        pieces.append(
            (
                start + tau * duration,
                np.full(steps, j),
                keys[j] + s[:, None] * delta,
                sd[:, None] * delta,
                sdd[:, None] * delta,
            )
        )
        start += duration
    last = (np.array([start]), np.array([len(PHASES) - 1]), keys[-1:], 0 * keys[-1:], 0 * keys[-1:])
    return tuple(np.concatenate(parts) for parts in zip(*pieces, last, strict=True))


def _arm(model: ExcavatorModel, x: np.ndarray, xd: np.ndarray, xdd: np.ndarray) -> tuple:
    """Point 3 from the tip and the pitch, then the joints, exactly."""
    l34 = model.params.chain["l_34"]
    pitch, rate, accel = x[:, 2], xd[:, 2], xdd[:, 2]
    c, s = np.cos(pitch), np.sin(pitch)
    zero = np.zeros(len(x))
    p3 = np.column_stack([x[:, 0] - l34 * c, x[:, 1] - l34 * s, zero])
    pd = np.column_stack([xd[:, 0] + l34 * s * rate, xd[:, 1] - l34 * c * rate, zero])
    pdd = np.column_stack(
        [
            xdd[:, 0] + l34 * (c * rate**2 + s * accel),
            xdd[:, 1] + l34 * (s * rate**2 - c * accel),
            zero,
        ]
    )
    pose = inverse_pose(model.params, p3, pitch)
    qd, qdd = pose_rates(model.params, pose, pd, pdd, rate, accel)
    return pose.q, qd, qdd


def dig_cycle(
    model: ExcavatorModel, soil: Soil, spec: CycleSpec | None = None, dt: float = 0.01
) -> Cycle:
    """The dig-and-dump cycle of ``spec`` (default: CycleSpec()) in ``soil``, sampled every
    ``dt`` s, on the machine of ``model`` (its payload is ignored: the bucket fills from
    empty). Needs the parameter file's ``whole_machine`` section (the ground and the slew).
    Raises ExcavatorError naming the phase where the arm cannot follow the cycle."""
    spec = spec or CycleSpec()
    w = model.params.whole_machine
    if w is None:
        raise ExcavatorError(
            f"{model.params.path.name} has no whole_machine section: the cycle needs the "
            "ground under the machine and the house's slew"
        )
    require_bucket(model.params, "the cycle (the cut's width, the bucket's capacity)")
    if not (math.isfinite(dt) and dt > 0):
        raise ExcavatorError(f"dt must be a positive number of s, got {dt}")
    samples = sum(max(2, round(d / dt)) for d in spec.durations) + 1
    require(samples * BYTES_PER_SAMPLE, f"a cycle of {samples} samples")
    keys = spec.keyframes(-w["swing_pin"][1], w["swing_pin"][0])
    t, phase, x, xd, xdd = _path(spec, keys, dt)
    try:
        q, qd, qdd = _arm(model, x, xd, xdd)
    except ReachError as error:
        name = PHASES[int(phase[min(error.sample, len(phase) - 1)])]
        raise ExcavatorError(f"the cycle's {name} phase: {error.reason}") from None
    soil_state = _soil(model, soil, t, phase, x, xd)
    empty, unit = whole_machine(model.with_payload(0.0)), whole_machine(model.payload_alone())
    operation = _dynamics(empty, unit, t, q, qd, qdd, x[:, 3], xd[:, 3], xdd[:, 3], *soil_state)
    depth, rake, tip_force, payload, inflow, swept = soil_state
    return Cycle(
        t,
        phase,
        q,
        qd,
        qdd,
        x[:, 3],
        xd[:, 3],
        xdd[:, 3],
        depth,
        rake,
        tip_force,
        payload,
        inflow,
        swept,
        operation,
    )


def _soil(
    model: ExcavatorModel,
    soil: Soil,
    t: np.ndarray,
    phase: np.ndarray,
    x: np.ndarray,
    xd: np.ndarray,
) -> tuple[np.ndarray, ...]:
    """Depth, rake, the soil's force on the teeth (frame I), payload, inflow and swept volume."""
    params = model.params
    assert params.whole_machine is not None
    ground = -params.whole_machine["swing_pin"][1]
    width = require_bucket(params, "the cycle")["W_f"]
    digging = np.isin(phase, [PHASES.index(p) for p in ("penetrate", "drag", "curl")])
    depth = np.where(digging, np.maximum(ground - x[:, 1], 0.0), 0.0)
    rake = np.clip(np.arctan2(-np.sin(x[:, 2]), -np.cos(x[:, 2])), *RAKE_LIMITS)
    speed = np.maximum(-xd[:, 0], 0.0)  # toward the machine
    cut = cutting_force(soil, rake, depth, width, speed, params.gravity)
    tip_force = np.column_stack([-cut.along, cut.up, np.zeros(len(x))])  # travel is -x
    density = soil.density(params.gravity)
    capacity = density * bucket_load(params, "sae").heaped_volume
    rate = width * depth * speed  # bank m^3/s
    swept = np.concatenate([[0.0], np.cumsum((rate[1:] + rate[:-1]) / 2 * np.diff(t))])
    filled = np.minimum(density * swept, capacity)
    inflow = np.where(density * swept < capacity, density * rate, 0.0)
    dump = phase == PHASES.index("dump")
    share = np.ones(len(x))
    if dump.any():
        share[dump] = np.linspace(1.0, 0.0, int(dump.sum()))
    share[phase > PHASES.index("dump")] = 0.0
    return depth, rake, tip_force, filled * share, inflow, swept


def _dynamics(
    empty: WholeMachine,
    unit: WholeMachine,
    t: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    slew: np.ndarray,
    slew_rate: np.ndarray,
    slew_acceleration: np.ndarray,
    depth: np.ndarray,
    rake: np.ndarray,
    tip_force: np.ndarray,
    payload: np.ndarray,
    inflow: np.ndarray,
    swept: np.ndarray,
) -> Operation:
    """Joint torques (module docstring) and the cylinders' lengths, rates and forces."""
    params = empty.arm.params
    motion = (q, qd, qdd, slew, slew_rate, slew_acceleration)
    tau0, tau1 = (whole_torques(m, *motion)[:, 7:] for m in (empty, unit))  # unit: 1 kg alone
    bucket = params.links["bucket"].com
    v_c = np.einsum("nik,nk->ni", bucket_point_jacobian(params, q, bucket), qd)
    taken_up = inflow[:, None] * np.einsum(
        "nik,ni->nk", bucket_point_jacobian(params, q, bucket), v_c
    )
    tau = tau0 + payload[:, None] * tau1 + taken_up
    tau = tau - np.einsum("nik,ni->nk", tip_jacobian(params, q), tip_force)
    length, dl_dq = cylinder_lengths(params, q)
    return Operation(
        t, q, qd, qdd, tau, length, dl_dq, extension_rates(dl_dq, qd), cylinder_forces(tau, dl_dq)
    )


SETTLED = 0.02
"""Point 3's distance (m) from the cycle's end within which the arm has finished the cycle."""


@dataclass(frozen=True, repr=False)
class HydraulicCycle(Frozen):
    """A cycle under hydraulic actuation: the simulation (``sim``, an
    ``excavator.analysis.actuation.HydraulicSimulation``), the ``time`` (s) at which point 3
    settles within SETTLED of the cycle's end (nan if it does not in the time allowed), and
    each phase's pump ``shaft`` energy (J), by name, the settling after the end as "settle"."""

    sim: Any = field(repr=False)
    time: float
    shaft: dict[str, float]


def hydraulic_cycle(
    model: ExcavatorModel,
    cycle: Cycle,
    feedback: float = 10.0,
    settle: float = 3.0,
    compiled: bool = True,
) -> HydraulicCycle:
    """``cycle`` tracked on the machine's hydraulics (``excavator.analysis.actuation``): the
    valve controller follows its joints; the payload and, as a soil's resistance of at most
    that force (it holds the teeth back where they stall), the force at the teeth are the
    ideal cycle's against time; ``settle`` s more hold the cycle's end. The house's slew drive
    is not in the hydraulic model: the slew's loads on the arm are left out."""
    from excavator.analysis.actuation import hydraulic_simulation, ledger

    reference, tip, payload = _held(cycle, settle, "a hydraulic cycle")
    steps, dt = len(reference.q) - 1, reference.dt
    sim = hydraulic_simulation(
        model,
        dt,
        steps * dt,
        feedback,
        None,
        compiled,
        tip[:steps],
        reference,
        payload[:steps],
        soil=True,
    )
    error = sim.column("error")
    efficiency = model.params.hydraulics["pump"]["efficiency"] if model.params.hydraulics else 1
    shaft = {
        name: ledger(sim, efficiency, a, b).shaft for name, (a, b) in _phases(cycle, len(error))
    }
    return HydraulicCycle(sim, _settled(cycle, error, dt), shaft)


def _held(cycle: Cycle, settle: float, what: str) -> tuple[Any, np.ndarray, np.ndarray]:
    """The cycle's joints as a Reference, its end held ``settle`` s more, and the force on
    the teeth (N, 3) and the payload (kg) at each of its samples (none while it holds)."""
    from excavator.analysis.simulation import Reference

    dt = float(cycle.t[1] - cycle.t[0])
    if not np.allclose(np.diff(cycle.t), dt, rtol=1e-9, atol=1e-12):
        raise ExcavatorError(f"{what} needs evenly spaced samples: durations in steps of dt")
    extra = round(settle / dt)
    hold = np.repeat(cycle.q[-1:], extra, axis=0)
    still = np.zeros_like(hold)
    reference = Reference(
        dt,
        np.vstack([cycle.q, hold]),
        np.vstack([cycle.qd, still]),
        np.vstack([cycle.qdd, still]),
    )
    tip = np.vstack([cycle.tip_force, np.zeros((extra, 3))])
    return reference, tip, np.concatenate([cycle.payload, np.zeros(extra)])


def _settled(cycle: Cycle, error: np.ndarray, dt: float) -> float:
    """When point 3 is within SETTLED of the cycle's end for good (s), or nan."""
    end = len(cycle.t) - 1
    late = np.nonzero(error[end:] > SETTLED)[0]
    settled = end + (late[-1] + 1 if len(late) else 0)
    return float(settled * dt) if settled < len(error) else float("nan")


def _phases(cycle: Cycle, samples: int) -> list[tuple[str, tuple[int, int]]]:
    """Each phase's first and last sample, and the settling after the cycle's end."""
    end = len(cycle.t) - 1
    starts = [int(np.argmax(cycle.phase == j)) for j in range(len(PHASES))]
    bounds = list(zip(starts, [*starts[1:], end], strict=True))
    return [*zip(PHASES, bounds, strict=True), ("settle", (end, samples - 1))]


@dataclass(frozen=True, repr=False)
class ElectricCycle(Frozen):
    """A cycle on electric actuators: the simulation's ``pieces``
    (``excavator.analysis.electric.ElectricPiece``), the ``time`` (s) at which point 3
    settles within SETTLED of the cycle's end (nan if it does not), and the energy drawn
    from the battery in each phase (J), by name, the settling after the end as "settle"."""

    pieces: Any = field(repr=False)
    time: float
    battery: dict[str, float]


def electric_cycle(model: ExcavatorModel, cycle: Cycle, settle: float = 3.0) -> ElectricCycle:
    """``cycle`` tracked on the machine's electric actuators, on the engine
    (``excavator.analysis.electric``): the controller follows its joints, with the payload
    and the soil's force at the teeth of the ideal cycle against time (fed forward as
    well); ``settle`` s more hold its end. As on the hydraulics, the house's slew drive is
    not in the model."""
    from excavator.analysis.electric import ElectricController, engine_electric_pieces
    from excavator.electric.drive import drive_of
    from excavator.electric.power import battery_of

    reference, tip, payload = _held(cycle, settle, "an electric cycle")
    steps, dt = len(reference.q) - 1, reference.dt
    controller = ElectricController(model, drive_of(model.params, "an electric cycle"))
    x0 = np.concatenate([reference.q[0], reference.qd[0]])
    battery = battery_of(model.params)
    pieces = list(
        engine_electric_pieces(
            model, controller, battery, reference.piece, x0, steps, loads=(tip, payload)
        )
    )
    error = np.concatenate([p.error for p in pieces])
    chemical = np.concatenate([p.flows.chemical for p in pieces])
    drawn = np.concatenate([[0.0], np.cumsum((chemical[1:] + chemical[:-1]) / 2 * dt)])
    energy = {name: float(drawn[b] - drawn[a]) for name, (a, b) in _phases(cycle, len(error))}
    return ElectricCycle(pieces, _settled(cycle, error, dt), energy)
