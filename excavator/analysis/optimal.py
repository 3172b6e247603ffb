"""An optimal point-to-point motion of the arm: direct collocation on the engine's rigid-body
dynamics (``excavator.engine.symbolic``), solved by IPOPT through casadi (the extra
``[plan]``), warm-started from a straight joint-space motion.

The motion is N intervals of h = T / N. The joint angles q and rates qd at the N + 1 nodes
and one acceleration qdd per interval are the unknowns, tied exactly by that constant
acceleration: q+ = q + h qd + h^2 qdd / 2 and qd+ = qd + h qdd. So the rates are linear
within an interval and reach their extremes at its ends, where every limit is kept: at both
ends of each interval, with its own acceleration (2N points; a limit on a rate, such as the
pump's flow, then holds between them too, up to the slow change of dl/dq). The dynamics
enter as inverse dynamics, tau = RNEA(q, qd, qdd) with the payload at the bucket's centre of
mass (eq. 32), and the rod forces F = tau / (dl/dq) (eq. 19). At each of those points:

- the joint limits, and each limit of ``excavator.analysis.retiming`` derated by the margin:
  relief forces, the valves' rod speeds and the pump's flow (each rod's speed split into
  extending and retracting parts, l' = e - r with e, r >= 0, whose inflows are A_cap e and
  A_ann r), or on electric actuators both screw modes' motor torques and the motors' speeds;
- the ground and the truck's side as obstacles of point 3 (the bucket's pin, the stick's end)
  and point 4 (the teeth): y >= the ground, and, for the truck's side at a distance d along
  the truck's direction and a height H, max(d - r, y - H) >= 0, r the point's distance along
  that direction: as a smooth maximum, (log(e^(k(d - r)) + e^(k(y - H))) - log 2) / k >= 0,
  never weaker than the maximum (k = SHARPNESS).

The energy is quasi-static. On the hydraulic circuit, the pump's shaft: p_s Q / eta_P with
Q = sum A_cap e + A_ann r and the pump pressure p_s at least every working side's pressure
(F / A_cap pushing, -F / A_ann pulling) plus the load-sensing margin: conservative, since a
cylinder whose spool is shut does not set it. On electric actuators, the battery's: the rod
power F l' through the screw (w+ / eta - w- eta_b), plus the rotors' J ratio^2 l'' l', through
the motor and inverter (s+ / (eta_m eta_i) - s- eta_m eta_i, the returned part only where
braking is regenerative); the battery's resistance is left out. Each interval's energy is
the trapezoid of the power at its two ends.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from excavator.analysis.ranges import ground_height
from excavator.analysis.retiming import DEFAULT_MARGIN
from excavator.dynamics.model import ExcavatorModel
from excavator.electric.drive import Drive
from excavator.errors import ExcavatorError
from excavator.frozen import Frozen
from excavator.hydraulics.circuit import circuit_of
from excavator.hydraulics.forces import areas, relief_force_limits
from excavator.kinematics.inverse import boom_foot
from excavator.machine.parameters import require_spatial, require_swing

__all__ = [
    "MAX_INTERVALS",
    "SHARPNESS",
    "Problem",
    "Solution",
    "Truck",
    "arm_pose",
    "dig_to_dump",
    "estimated_seconds",
    "motion_energy",
    "node_values",
    "quasi_static_power",
    "solve",
    "straight_motion",
]

MAX_INTERVALS = 400
"""Most collocation intervals of one solve."""
SHARPNESS = 50.0
"""k (1/m) of the obstacles' smooth maximum: the corner rounded by log(2) / k, 14 mm."""
SMOOTHING = 1e-3
"""Weight (s or kJ per (rad/s^3)^2 s) of the integral of the squared jerk in the objective,
sum over the nodes of (qdd+ - qdd)^2 / h: a regularisation. Without it the least energy
falls with every refinement of the grid (13.2, 12.3 and 11.6 kJ on 30, 60 and 120 intervals
for the docs' 4 s swing), the accelerations alternating from interval to interval to play
the quasi-static pump pressure (the highest working side's) against the flows; with it, 30
and 60 intervals agree to 0.01 %, and the least time to 0.2 %."""
SECONDS_PER_ITERATION = 1.1e-3
"""IPOPT's time per iteration per interval here (measured on 100 intervals: about 0.1 s an
iteration, most of it in IPOPT's own linear algebra)."""


@dataclass(frozen=True)
class Truck:
    """The truck's side: at ``distance`` (m) from the swing axis along the direction at
    ``angle`` (rad, the swing angle theta1 that faces it), ``height`` (m) above the ground."""

    distance: float
    height: float
    angle: float


@dataclass(frozen=True)
class Problem:
    """From ``start`` to ``end`` (joint angles, (4,)) at rest, carrying ``payload`` (kg), over
    the ``ground`` (m, frame I's y) past the ``truck``: ``objective`` "time", "energy" (at
    ``duration`` s) or "weighted" (energy + ``weight`` J per s of duration), on the hydraulic
    circuit (``drive`` None) or electric actuators, within ``margin`` of every limit."""

    start: np.ndarray
    end: np.ndarray
    payload: float
    ground: float
    truck: Truck
    objective: str = "time"
    duration: float | None = None
    weight: float = 0.0
    intervals: int = 40
    margin: float = DEFAULT_MARGIN
    drive: Drive | None = None
    max_iterations: int = 500
    pump_flow: float | None = None


@dataclass(frozen=True, repr=False)
class Solution(Frozen):
    """The optimum: node times ``t`` (N + 1,), ``q`` and ``qd`` there (N + 1, 4), each
    interval's acceleration ``qdd`` (N, 4), its ``energy`` (J) and ``duration`` (s), IPOPT's
    ``iterations`` and the ``seconds`` of the solve, and each named limit's largest ``use``
    of its derated value."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    energy: float
    duration: float
    iterations: int
    seconds: float
    use: dict[str, float] = field(default_factory=dict)

    def ends(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, qd and qdd at both ends of each interval, with its own acceleration: the
        points the limits are kept at, (2N, 4) each, the starts first."""
        return (
            np.vstack([self.q[:-1], self.q[1:]]),
            np.vstack([self.qd[:-1], self.qd[1:]]),
            np.vstack([self.qdd, self.qdd]),
        )

    def sample(self, dt: float, hold: float = 0.0) -> tuple[np.ndarray, ...]:
        """The motion every ``dt`` s, each interval at its constant acceleration, held at
        rest ``hold`` s past its end: t, q, qd and qdd."""
        t = np.arange(math.ceil((self.duration + hold) / dt - 1e-9) + 1) * dt  # to the end
        inside = np.minimum(t, self.duration)
        k = np.minimum((inside / (self.duration / len(self.qdd))).astype(int), len(self.qdd) - 1)
        tau = (inside - self.t[k])[:, None]
        moving = (t <= self.duration)[:, None]
        q = self.q[k] + self.qd[k] * tau + self.qdd[k] * tau**2 / 2
        return t, q, (self.qd[k] + self.qdd[k] * tau) * moving, self.qdd[k] * moving


def straight_motion(problem: Problem, duration: float, nodes: int) -> tuple[np.ndarray, ...]:
    """The straight joint-space motion from start to end in ``duration`` s on a minimum-jerk
    time law s = 10 tau^3 - 15 tau^4 + 6 tau^5: t, q, qd, qdd at ``nodes`` evenly spaced
    times."""
    t = np.linspace(0.0, duration, nodes)
    tau = t / duration
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    sd = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / duration
    sdd = (60 * tau - 180 * tau**2 + 120 * tau**3) / duration**2
    step = problem.end - problem.start
    return t, problem.start + s[:, None] * step, sd[:, None] * step, sdd[:, None] * step


class _Nodes:
    """The values at one node as a casadi function of (q, qd, qdd): rod forces, speeds and
    accelerations, and points 3 and 4 in frame I."""

    def __init__(self, model: ExcavatorModel, payload: float) -> None:
        import casadi as ca

        from excavator.engine import symbolic
        from excavator.engine.engine import symbolic_plant

        plant = symbolic_plant(model, fold=True)
        q, qd, qdd = (ca.SX.sym(n, 4) for n in ("q", "qd", "qdd"))
        _, dl = symbolic.cylinder_lengths(model.params, q)
        curvature = ca.diag(ca.jacobian(dl, q))
        force = plant.inverse(q, qd, qdd, payload) / dl
        pin = symbolic.Tip(plant.tip.body, np.zeros(3), plant.tip.world_from_input)
        points = [symbolic.point_position(plant.chain, tip, q) for tip in (pin, plant.tip)]
        outputs = [force, dl * qd, dl * qdd + curvature * qd**2, *points]
        self.function = ca.Function("node", [q, qd, qdd], outputs)


def node_values(model: ExcavatorModel, payload: float, q: Any, qd: Any, qdd: Any) -> list[Any]:
    """Rod forces (N), speeds (m/s), accelerations (m/s^2) and points 3 and 4 (m, frame I),
    each (N, k), at the nodes' q, qd, qdd (N, 4): the constraints' values, of floats."""
    function = _Nodes(model, payload).function.map(len(q))
    return [np.asarray(v).T for v in function(q.T, qd.T, qdd.T)]


def arm_pose(
    params: Any, teeth: tuple[float, float], pitch: float, swing: float, what: str
) -> np.ndarray:
    """The joint angles that put the teeth (point 4) at ``teeth`` (m: the distance out from
    the swing axis and the height, frame I's y) with the bucket at ``pitch`` (rad,
    theta2 + theta3 + theta4) and the swing at ``swing`` (rad); ExcavatorError, one line
    naming ``what``, out of reach or of the joint limits."""
    from excavator.errors import ReachError
    from excavator.kinematics.inverse import inverse_pose

    l34 = params.chain["l_34"]
    out, height = teeth[0] - l34 * math.cos(pitch), teeth[1] - l34 * math.sin(pitch)
    p3 = np.array([[out * math.cos(swing), height, -out * math.sin(swing)]])
    try:
        return np.asarray(inverse_pose(params, p3, pitch).q[0])
    except ReachError as error:
        raise ExcavatorError(f"{what}: {error.reason}") from None


DIG_PITCH, DUMP_PITCH = math.radians(-175.0), math.radians(-50.0)
"""The bucket's pitch (rad) at the dig pose, full and curled, and at the dump pose, open:
assumptions, like the dig-and-dump cycle's (``excavator.analysis.cycle.CycleSpec``)."""
DIG_TEETH = (1.9, 0.15)
"""The teeth at the dig pose by default: m out from the swing axis and above the ground."""
OVER_THE_SIDE = 0.4
"""How far past the truck's side and above it the teeth dump (m): an assumption."""


def dig_to_dump(
    model: ExcavatorModel, truck: Truck, dig: tuple[float, float] | None = None, **given: Any
) -> Problem:
    """The Problem from the dig pose (the teeth at ``dig``, m in frame I, by default
    DIG_TEETH over the ground; bucket full at DIG_PITCH) to the dump pose, the teeth
    OVER_THE_SIDE past the ``truck``'s side and above it at DUMP_PITCH, with the model's
    payload; ``given``, the Problem's other fields."""
    require_swing(model.params, "optimise (the engine's structure)")
    require_spatial(model.params, "optimise (the engine's structure)")
    ground = ground_height(model.params) + boom_foot(model.params)[1]  # in frame I
    teeth = dig or (DIG_TEETH[0], ground + DIG_TEETH[1])
    if teeth[1] < ground:
        raise ExcavatorError(f"--dig {teeth[0]:g},{teeth[1]:g}: the teeth are below the ground")
    dump = (truck.distance + OVER_THE_SIDE, ground + truck.height + OVER_THE_SIDE)
    start = arm_pose(model.params, teeth, DIG_PITCH, 0.0, "--dig")
    end = arm_pose(model.params, dump, DUMP_PITCH, truck.angle, "the dump pose over the truck")
    return Problem(start, end, model.payload_mass, ground, truck, **given)


def _smooth_max(a: Any, b: Any) -> Any:
    import casadi as ca

    k = SHARPNESS
    return (ca.log(ca.exp(k * a) + ca.exp(k * b)) - math.log(2)) / k


class _Builder:
    """The NLP of a Problem on casadi's Opti, its constraints kept by name."""

    def __init__(self, model: ExcavatorModel, problem: Problem) -> None:
        import casadi as ca

        self.ca, self.model, self.problem = ca, model, problem
        self.opti = ca.Opti()
        n = problem.intervals
        self.q, self.qd = self.opti.variable(4, n + 1), self.opti.variable(4, n + 1)
        self.qdd = self.opti.variable(4, n)
        self.free = problem.objective != "energy"  # the duration is an unknown
        self.duration: Any = self.opti.variable() if self.free else problem.duration
        self.named: list[tuple[str, Any, float, float]] = []
        self.points = _Nodes(model, problem.payload).function.map(2 * n)

    def keep(self, name: str, expression: Any, low: float, high: float) -> None:
        self.named.append((name, expression, low, high))
        self.opti.subject_to(self.opti.bounded(low, expression, high))

    def build(self) -> Any:
        ca, p, opti = self.ca, self.problem, self.opti
        q, qd, qdd = self.q, self.qd, self.qdd
        h = self.duration / p.intervals
        opti.subject_to(ca.vec(q[:, 1:] - q[:, :-1] - h * qd[:, :-1] - h**2 * qdd / 2) == 0)
        opti.subject_to(ca.vec(qd[:, 1:] - qd[:, :-1] - h * qdd) == 0)
        opti.subject_to(q[:, 0] == p.start)
        opti.subject_to(q[:, -1] == p.end)
        opti.subject_to(qd[:, 0] == 0)
        opti.subject_to(qd[:, -1] == 0)
        lower, upper = self.model.params.lower_limits, self.model.params.upper_limits
        for k in range(4):
            self.keep(f"joint limit {k + 1}", q[k, :], float(lower[k]), float(upper[k]))
        if self.free:
            opti.subject_to(opti.bounded(0.2, self.duration, 120.0))
        ends = (ca.horzcat(q[:, :-1], q[:, 1:]), ca.horzcat(qd[:, :-1], qd[:, 1:]))
        power = self._limits(self.points(*ends, ca.horzcat(qdd, qdd)))
        n = p.intervals
        energy = ca.sum2(h * (power[:, :n] + power[:, n:]) / 2)
        objective = {  # in s and kJ: scaled for IPOPT
            "time": self.duration,
            "energy": energy / 1e3,
            "weighted": (energy + p.weight * self.duration) / 1e3,
        }[p.objective]
        jerk = ca.sumsqr(qdd[:, 1:] - qdd[:, :-1]) / h  # the integral of the squared jerk
        opti.minimize(objective + SMOOTHING * jerk)
        return energy

    def _limits(self, values: Any) -> Any:
        """Every limit at the intervals' ends, and the power there."""
        ca, opti = self.ca, self.opti
        force, rate, accel, point3, point4 = values
        n = force.shape[1]
        extend, retract = opti.variable(4, n), opti.variable(4, n)
        opti.subject_to(ca.vec(extend) >= 0)
        opti.subject_to(ca.vec(retract) >= 0)
        opti.subject_to(ca.vec(rate - extend + retract) == 0)
        self._obstacles(point3, point4)
        if self.problem.drive is None:
            return self._hydraulic(force, extend, retract)
        return self._electric(force, rate, accel, (extend, retract))

    def _obstacles(self, *points: Any) -> None:
        p = self.problem
        truck = p.truck
        direction = np.array([math.cos(truck.angle), 0.0, -math.sin(truck.angle)])
        for name, point in zip(("point 3", "point 4"), points, strict=True):
            height = point[1, :]
            self.keep(f"ground, {name}", height - p.ground, 0.0, math.inf)
            reach = self.ca.DM(direction).T @ point
            clear = _smooth_max(truck.distance - reach, height - p.ground - truck.height)
            self.keep(f"truck's side, {name}", clear, 0.0, math.inf)

    def _hydraulic(self, force: Any, extend: Any, retract: Any) -> Any:
        ca, p, params = self.ca, self.problem, self.model.params
        m = p.margin
        circuit = circuit_of(params)
        low, high = relief_force_limits(params)
        cap, annulus = areas(params)
        rated = circuit.rated_flow()
        for k, name in enumerate(("swing", "boom", "stick", "bucket")):
            self.keep(f"relief force, {name}", force[k, :], m * low[k], m * high[k])
            self.keep(f"rod speed, {name} extending", cap[k] * extend[k, :], 0, m * rated[k])
            self.keep(f"rod speed, {name} retracting", annulus[k] * retract[k, :], 0, m * rated[k])
        flow = ca.sum1(ca.diag(cap) @ extend + ca.diag(annulus) @ retract)
        pump = circuit.pump_flow if p.pump_flow is None else p.pump_flow
        self.keep("pump flow", flow, 0.0, m * pump)
        mpa = self.opti.variable(1, force.shape[1])  # the pump's pressure in MPa: scaled
        for k in range(4):
            self.opti.subject_to(1e6 * mpa >= force[k, :] / cap[k] + circuit.margin)
            self.opti.subject_to(1e6 * mpa >= -force[k, :] / annulus[k] + circuit.margin)
        self.opti.set_initial(mpa, float(circuit.margin) / 1e6 + 5)
        return 1e6 * mpa * flow / circuit.pump_efficiency

    def _electric(self, force: Any, rate: Any, accel: Any, split: Any) -> Any:
        ca, p, drive = self.ca, self.problem, self.problem.drive
        assert drive is not None
        m = p.margin
        torque = m * drive.least_peak()
        rotor = drive.rotor_inertia * drive.ratio
        for k, name in enumerate(("swing", "boom", "stick", "bucket")):
            for factor, mode in ((drive.efficiency, ""), (1 / drive.back_efficiency, " back")):
                shaft = force[k, :] / (factor * drive.ratio[k]) + rotor[k] * accel[k, :]
                self.keep(f"motor torque{mode}, {name}", shaft, -torque, torque)
            speed = drive.ratio[k] * (split[0][k, :] + split[1][k, :])
            self.keep(f"motor speed, {name}", speed, 0.0, m * drive.max_speed)
        n = force.shape[1]
        parts = [self.opti.variable(4, n) for _ in range(4)]
        for part in parts:
            self.opti.subject_to(ca.vec(part) >= 0)
        w_in, w_out, s_in, s_out = parts
        self.opti.subject_to(ca.vec(force * rate - w_in + w_out) == 0)
        reflected = ca.diag(drive.rotor_inertia * drive.ratio**2)
        shaft = w_in / drive.efficiency - w_out * drive.back_efficiency + reflected @ (accel * rate)
        self.opti.subject_to(ca.vec(shaft - s_in + s_out) == 0)
        chain = drive.motor_efficiency * drive.inverter_efficiency
        regenerative = 1.0 if _regenerative(self.model) else 0.0
        return ca.sum1(s_in / chain - regenerative * chain * s_out)

    def warm(self, duration: float) -> None:
        _, q, qd, _ = straight_motion(self.problem, duration, self.problem.intervals + 1)
        qdd = np.diff(qd, axis=0) / (duration / self.problem.intervals)
        for variable, value in ((self.q, q), (self.qd, qd), (self.qdd, qdd)):
            self.opti.set_initial(variable, value.T)
        if self.free:
            self.opti.set_initial(self.duration, duration)


def motion_energy(
    model: ExcavatorModel, problem: Problem, t: np.ndarray, q: Any, qd: Any, qdd: Any
) -> float:
    """The quasi-static energy (J) of a smooth motion sampled at ``t``: the trapezoids of its
    power (``quasi_static_power``)."""
    power = quasi_static_power(model, problem, q, qd, qdd)
    return float(np.sum(np.diff(t) * (power[1:] + power[:-1]) / 2))


def quasi_static_power(model: ExcavatorModel, problem: Problem, q: Any, qd: Any, qdd: Any) -> Any:
    """The power (W) drawn from the source at each sample, by the module docstring's rules
    with NumPy, each slack at its least (the pump's pressure at the highest working side's,
    the rod power split by its sign)."""
    force, rate, accel, _, _ = node_values(model, problem.payload, q, qd, qdd)
    drive = problem.drive
    if drive is None:
        circuit = circuit_of(model.params)
        cap, annulus = areas(model.params)
        flow = np.where(rate >= 0, cap, annulus) * np.abs(rate)
        pressure = np.maximum(force / cap, -force / annulus).max(axis=1) + circuit.margin
        power = pressure * flow.sum(axis=1) / circuit.pump_efficiency
    else:
        rod = force * rate
        screw = np.where(rod >= 0, rod / drive.efficiency, rod * drive.back_efficiency)
        shaft = screw + drive.rotor_inertia * drive.ratio**2 * accel * rate
        chain = drive.motor_efficiency * drive.inverter_efficiency
        back = chain if _regenerative(model) else 0.0
        power = np.where(shaft >= 0, shaft / chain, shaft * back).sum(axis=1)
    return power


def _regenerative(model: ExcavatorModel) -> bool:
    electric = model.params.electric
    return electric is not None and electric.get("braking") == "regenerative"


def _values(builder: _Builder, value_of: Any) -> Any:
    """Each named constraint's label, its values (by ``value_of``: the solution's, or the
    last iterate's), and its bounds."""
    for label, expression, low, high in builder.named:
        yield label, np.atleast_1d(np.asarray(value_of(expression), float)).ravel(), low, high


def _worst(builder: _Builder) -> str:
    """The most violated named constraint at IPOPT's last iterate, as one phrase."""
    worst, name = 0.0, "the dynamics (the collocation equations)"
    for label, value, low, high in _values(builder, builder.opti.debug.value):
        scale = max(
            abs(low) if math.isfinite(low) else 0.0, abs(high) if math.isfinite(high) else 0.0, 1e-3
        )
        excess = float(np.max(np.maximum(low - value, value - high))) / scale
        if excess > worst:
            worst, name = excess, f"{label} (by {100 * excess:.3g} % of its bound)"
    return name


def estimated_seconds(problem: Problem) -> float:
    """The solve's time at its iteration limit (s), from SECONDS_PER_ITERATION."""
    return SECONDS_PER_ITERATION * problem.intervals * problem.max_iterations


def solve(model: ExcavatorModel, problem: Problem, warm_duration: float = 3.0) -> Solution:
    """The optimum of ``problem``; ExcavatorError, one line naming the most violated
    constraint, where IPOPT finds none."""
    builder = _Builder(model, problem)
    builder.build()
    builder.warm(problem.duration or warm_duration)
    options: dict[str, Any] = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes"}
    options["expand"] = True  # the NLP as SX: its derivatives evaluate faster
    options["ipopt.max_iter"] = problem.max_iterations
    builder.opti.solver("ipopt", options)
    start = time.perf_counter()
    try:
        found = builder.opti.solve()
    except RuntimeError:
        stats = builder.opti.stats()
        raise ExcavatorError(
            f"optimise: IPOPT found no feasible motion ({stats.get('return_status', '?')} after "
            f"{stats.get('iter_count', '?')} iterations); most violated: {_worst(builder)}"
        ) from None
    seconds = time.perf_counter() - start
    duration = float(found.value(builder.duration)) if builder.free else builder.duration
    q, qd, qdd = (np.asarray(found.value(v)).T for v in (builder.q, builder.qd, builder.qdd))
    use = {}
    for label, value, low, high in _values(builder, found.value):
        scale = [abs(b) for b in (low, high) if math.isfinite(b) and b != 0]
        if scale:
            use[label] = float(np.max(np.abs(value)) / max(scale))
    t = np.linspace(0.0, duration, problem.intervals + 1)
    iterations = int(found.stats()["iter_count"])
    solution = Solution(t, q, qd, qdd, 0.0, duration, iterations, seconds, use)
    power = quasi_static_power(model, problem, *solution.ends())
    n, h = problem.intervals, duration / problem.intervals
    spent = float(np.sum(h * (power[:n] + power[n:]) / 2))
    return replace(solution, energy=spent)
