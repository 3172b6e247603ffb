"""Time-optimal retiming of a geometric path within the actuators' limits, by TOPP-RA
(Pham and Pham, "A new approach to time-optimal path parameterization based on reachability
analysis", IEEE Transactions on Robotics 34(3), 2018; the ``toppra`` package, the extra
``[plan]``).

A path q(s), s in [0, S], with its exact q'(s) and q''(s), moves at a path speed sd(t) >= 0:
qd = q' sd and qdd = q' sdd + q'' sd^2. Every limit below is linear in u = sdd and
x = sd^2 at each point of the path, TOPP-RA's canonical form a u + b x + c = v, F v <= g:

- each cylinder's force F = tau / (dl/dq) within its relief forces, -p A_ann <= F <= p A_cap
  (eq. 19; tau by RNEA: a = M q' / (dl/dq), b = (M q'' + C q') / (dl/dq), c = g / (dl/dq),
  the tip force's J^T f in c);
- or, on electric actuators, each motor's torque T = F / (c ratio) + J ratio l'' (its screw
  driving, c = eta, and driven back, c = 1 / eta_b: both, since which one applies depends on
  the solution), within the least of its peak curve up to its maximum speed: a stated
  conservative bound, since TOPP-RA's constraints cannot follow a torque limit that depends
  on the speed;
- bounds on x alone: each rod's speed |dl/dq q'| sd within its valve's rated flow over its
  inflow area (``Circuit.rated_flow``), the pump's flow over the sum of the inflows
  sum A_in |dl/dq q'| sd (A_cap extending, A_ann retracting: the load-sensing circuit's flow
  sharing keeps every section's flow below the pump's, and no section is starved), and on
  electric actuators each motor's speed within its maximum.

Each limit is derated by ``margin``. The joint limits are the path's own: a path outside them
is refused. The move (eq. 33) is retimed as a cycle, with the same path speed at both ends,
which is chosen so that the period is the least; a trajectory file's path from rest to rest.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from excavator.analysis.electric import rod_state
from excavator.analysis.operation import analyse
from excavator.analysis.trajectory import TrajectoryFile, joint_motion, joint_spline
from excavator.dynamics.model import ExcavatorModel
from excavator.electric.drive import Drive
from excavator.errors import ExcavatorError, SampleError
from excavator.frozen import Frozen
from excavator.hydraulics.circuit import circuit_of
from excavator.hydraulics.cylinders import CYLINDERS, cylinder_lengths
from excavator.hydraulics.forces import areas, relief_force_limits
from excavator.kinematics.inverse import check_limits, inverse_kinematics
from excavator.kinematics.path import MOVE_PERIOD, machine_move, move_path
from excavator.kinematics.rates import joint_rates

__all__ = [
    "DEFAULT_MARGIN",
    "MAX_GRID",
    "JointPath",
    "Limits",
    "Retimed",
    "file_joint_path",
    "move_joint_path",
    "retime",
]

DEFAULT_MARGIN = 0.9
"""The share of each limit a retimed motion may use: the rest is a controller's authority."""
MAX_GRID = 100_001
"""Most grid points of a retiming (about 2 s per 10,000 here)."""
BINDING = 0.995
"""A limit binds at a grid point where its use is at least this share of its derated value."""

Evaluate = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class JointPath:
    """A geometric path: ``evaluate(s)`` gives q, q' and q'' (each (N, 4); rad, rad per unit
    of s and its square) at s (N,) in [0, ``length``]; ``cyclic`` where it ends where it
    starts, with the same tangent (the move); ``name`` for the report."""

    length: float
    evaluate: Evaluate
    cyclic: bool
    name: str


def move_joint_path(model: ExcavatorModel) -> JointPath:
    """The move operation's path (eq. 33, eqs. 34-39), its parameter s the time of eq. 33's
    own 3 s period: s' = 1 is the paper's speed."""
    params = model.params
    move = machine_move(params)

    def evaluate(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        path = move_path(s, move)
        q = inverse_kinematics(params, path.p)
        return (q, *joint_rates(params, q, path.pd, path.pdd))

    return JointPath(MOVE_PERIOD, evaluate, True, "the move (eq. 33)")


def file_joint_path(model: ExcavatorModel, trajectory: TrajectoryFile) -> JointPath:
    """A trajectory file's path, its parameter s the file's own time from its first row (its
    timing otherwise discarded): its spline's q, q' and q'' (``joint_motion``)."""
    spline, start = joint_spline(trajectory), float(trajectory.t[0])

    def evaluate(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return joint_motion(model.params, trajectory, spline, s + start)

    length = float(trajectory.t[-1] - start)
    return JointPath(length, evaluate, False, f"the path of {trajectory.path.name}")


@dataclass(frozen=True)
class Limits:
    """What a retiming keeps: ``margin`` of each limit (module docstring), on the machine's
    hydraulic circuit (``drive`` None) or on its electric actuators (``drive``), with a force
    ``tip_force`` (N, frame I; (3,)) on the teeth, and the pump's flow ``pump_flow`` (m^3/s;
    None: the circuit's)."""

    margin: float = DEFAULT_MARGIN
    drive: Drive | None = None
    tip_force: np.ndarray | None = None
    pump_flow: float | None = None


@dataclass(frozen=True, repr=False)
class Retimed(Frozen):
    """A retimed path: the grid ``s`` (N,), the path speed ``sd`` there and the path
    acceleration ``sdd`` over each interval (N - 1,); ``t`` (s) at the grid points; the
    names of the ``limits`` and, per grid point, each one's ``use`` (its share of the derated
    value, (N, k)); the ``path``."""

    path: JointPath
    s: np.ndarray
    sd: np.ndarray
    sdd: np.ndarray
    t: np.ndarray
    limits: tuple[str, ...]
    use: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def binding(self) -> list[tuple[str, float, float, float]]:
        """Each limit that binds: its name, the first and last time it binds (s) and the
        share of the duration it binds (intervals weighted by their time)."""
        dt = np.diff(self.t)
        out = []
        for k, name in enumerate(self.limits):
            at = self.use[:, k] >= BINDING
            if at.any():
                share = float(dt[at[:-1]].sum() / self.duration)
                times = self.t[at]
                out.append((name, float(times[0]), float(times[-1]), share))
        return sorted(out, key=lambda row: -row[3])

    def sample(self, dt: float) -> tuple[np.ndarray, ...]:
        """The motion every ``dt`` s from 0 to the end (its last sample at or past it): t,
        q, qd and qdd. Past the end a cycle goes on into its next period and a path from
        rest stays at rest."""
        t = np.arange(int(np.ceil(self.duration / dt - 1e-9)) + 1) * dt
        local = np.mod(t, self.duration) if self.path.cyclic else np.minimum(t, self.duration)
        i = np.clip(np.searchsorted(self.t, local, side="right") - 1, 0, len(self.sdd) - 1)
        tau = local - self.t[i]
        u = self.sdd[i]
        s = np.minimum(self.s[i] + self.sd[i] * tau + u * tau**2 / 2, self.path.length)
        sd = self.sd[i] + u * tau
        if not self.path.cyclic:
            rest = t >= self.duration
            sd, u = np.where(rest, 0.0, sd), np.where(rest, 0.0, u)
        q, qs, qss = self.path.evaluate(s)
        qd = qs * sd[:, None]
        return t, q, qd, qs * u[:, None] + qss * (sd**2)[:, None]


def _force_terms(
    model: ExcavatorModel, q: np.ndarray, qs: np.ndarray, qss: np.ndarray, tip: Any
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rod forces' a, b and c (N, 4) of the module docstring, from three passes of RNEA
    (``analyse``, eq. 19)."""
    zero = np.zeros_like(q)
    t = np.zeros(len(q))
    c = analyse(model, t, q, zero, zero, tip_force=tip).force
    a = analyse(model, t, q, zero, qs, tip_force=tip).force - c
    b = analyse(model, t, q, qs, qss, tip_force=tip).force - c
    return a, b, c


@dataclass(frozen=True)
class _Rows:
    """The canonical rows of every limit: v = a u + b x + c within [low, high], (N, k) each,
    and bounds on x (N, j), with their names."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    low: np.ndarray
    high: np.ndarray
    names: list[str]
    x_max: np.ndarray
    x_names: list[str]


def _hydraulic_rows(
    model: ExcavatorModel,
    limits: Limits,
    terms: tuple[np.ndarray, np.ndarray, np.ndarray],
    rate: np.ndarray,
) -> _Rows:
    """Relief forces, rod speeds and the pump's flow (module docstring); ``rate`` the rods'
    dl/ds (N, 4)."""
    params, m = model.params, limits.margin
    circuit = circuit_of(params)
    low, high = relief_force_limits(params)
    cap, annulus = areas(params)
    inflow = np.where(rate >= 0, cap, annulus) * np.abs(rate)  # m^3 per unit of s
    top = m * circuit.rated_flow() / np.where(rate >= 0, cap, annulus)  # m/s
    pump = m * (circuit.pump_flow if limits.pump_flow is None else limits.pump_flow)
    with np.errstate(divide="ignore"):
        x_rods = (top / np.abs(rate)) ** 2
        x_pump = (pump / np.nansum(inflow, axis=1)) ** 2
    n, (a, b, c) = len(rate), terms
    return _Rows(
        a,
        b,
        c,
        np.broadcast_to(m * low, (n, 4)),
        np.broadcast_to(m * high, (n, 4)),
        [f"relief force, {c}" for c in CYLINDERS],
        np.column_stack([x_rods, x_pump]),
        [f"rod speed, {c}" for c in CYLINDERS] + ["pump flow"],
    )


def _electric_rows(
    limits: Limits, terms: tuple[np.ndarray, ...], rate: np.ndarray, bend: np.ndarray
) -> _Rows:
    """Both modes' motor torques and the motors' speeds (module docstring); ``rate`` the
    rods' dl/ds and ``bend`` their d^2l/ds^2, each (N, 4): l'' = rate u + bend x."""
    drive, m = limits.drive, limits.margin
    assert drive is not None
    torque = m * drive.least_peak()
    rotor = drive.rotor_inertia * drive.ratio
    a, b, c = terms
    rows = []
    for factor in (drive.efficiency, 1 / drive.back_efficiency):
        k = 1 / (factor * drive.ratio)
        rows.append((k * a + rotor * rate, k * b + rotor * bend, k * c))
    a2, b2, c2 = (np.hstack(parts) for parts in zip(*rows, strict=True))
    n = len(rate)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_speed = (m * drive.max_speed / np.abs(drive.ratio * rate)) ** 2
    return _Rows(
        a2,
        b2,
        c2,
        np.full((n, 8), -torque),
        np.full((n, 8), torque),
        [f"motor torque, {c}{w}" for w in ("", " (driven back)") for c in CYLINDERS],
        x_speed,
        [f"motor speed, {c}" for c in CYLINDERS],
    )


def _rows(model: ExcavatorModel, path: JointPath, s: np.ndarray, limits: Limits) -> _Rows:
    q, qs, qss = path.evaluate(s)
    try:
        check_limits(model.params, q, strict=True)
    except SampleError as error:
        where = f"at s = {s[error.sample]:.4g} of {path.length:g}"
        raise ExcavatorError(
            f"{path.name} leaves the joint limits {where}: {error.reason}"
        ) from None
    terms = _force_terms(model, q, qs, qss, limits.tip_force)
    if limits.drive is None:
        _, jacobian = cylinder_lengths(model.params, q)
        rows = _hydraulic_rows(model, limits, terms, jacobian * qs)
    else:
        jacobian, curvature = rod_state(model, q)  # the rotors' l'' needs d^2l/dq^2
        rate, bend = jacobian * qs, jacobian * qss + curvature * qs**2
        rows = _electric_rows(limits, terms, rate, bend)
    keep = np.isfinite(rows.a).all(axis=0)  # a joint without an actuator: a fixed swing
    x_keep = ~np.isnan(rows.x_max).all(axis=0)
    x_max = np.where(np.isnan(rows.x_max), np.inf, rows.x_max)[:, x_keep]
    return _Rows(
        rows.a[:, keep],
        rows.b[:, keep],
        rows.c[:, keep],
        rows.low[:, keep],
        rows.high[:, keep],
        [name for name, k in zip(rows.names, keep, strict=True) if k],
        x_max,
        [name for name, k in zip(rows.x_names, x_keep, strict=True) if k],
    )


OPENING = 1 / 30
"""The share of the path over which the bounds on the path speed are opened (``opened``)."""


def opened(x: np.ndarray, width: int) -> np.ndarray:
    """The bound ``x`` on sd^2 along the grid with its peaks narrower than ``width`` points
    cut off (a morphological opening: the least over each window, then the most of those):
    never above ``x``. Where a rod reverses, the sum of the inflows has a corner, and the
    pump's bound on the speed a sharp peak, which the fastest motion would ride with a jump
    from full acceleration to full braking. A valve cannot reverse a cylinder's flow in no
    time (its spool's bandwidth), so the peak is cut: tracked on the circuit, the retimed
    move stays a few mm from its path instead of 13 mm, for about 1 % of its time."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    if width < 3:
        return x
    if width % 2 == 0:
        raise ValueError("the window of an opening is centred: an odd width")
    finite = np.where(np.isfinite(x), x, np.finfo(float).max)
    low = minimum_filter1d(finite, width, mode="nearest")
    return np.where(np.isfinite(x), maximum_filter1d(low, width, mode="nearest"), np.inf)


def _constraint(rows: _Rows) -> Any:
    """The rows as one TOPP-RA constraint, interpolated between grid points: each row
    scaled to v = (F - mid) / half, so that -1 <= v <= 1 at every point."""
    import toppra.constraint as tc

    half = (rows.high - rows.low) / 2
    mid = (rows.high + rows.low) / 2
    k = rows.a.shape[1]
    width = 2 * round(OPENING * len(rows.a) / 2) + 1  # odd: a window centred on each point
    top = opened(rows.x_max.min(axis=1, initial=np.inf), width)
    x = np.column_stack([np.zeros(len(rows.a)), top])
    params = (
        rows.a / half,
        rows.b / half,
        (rows.c - mid) / half,
        np.vstack([np.eye(k), -np.eye(k)]),
        np.ones(2 * k),
        None,
        x,
    )

    class Canonical(tc.LinearConstraint):
        def __init__(self) -> None:
            super().__init__()
            self.discretization_type = tc.DiscretizationType.Collocation
            self.identical = True

        def compute_constraint_params(self, path: Any, gridpoints: np.ndarray) -> tuple:
            return params

    return Canonical()


def _toppra_path(path: JointPath) -> Any:
    """``path`` as TOPP-RA's geometric path."""
    from toppra.interpolator import AbstractGeometricPath

    class Path(AbstractGeometricPath):
        def __call__(self, s: Any, order: int = 0) -> np.ndarray:
            return path.evaluate(np.atleast_1d(np.asarray(s, float)))[order]

        @property
        def dof(self) -> int:
            return 4

        @property
        def path_interval(self) -> np.ndarray:
            return np.array([0.0, path.length])

    return Path()


def _uses(rows: _Rows, u: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Each limit's share of its derated value at the grid points (N, k + j): the rows
    under the interval's u (the last point's, its interval's), and x over each bound."""
    u = np.append(u, u[-1])[:, None]
    v = rows.a * u + rows.b * x[:, None] + rows.c
    force = np.where(v >= 0, v / rows.high, v / rows.low)
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(np.isfinite(rows.x_max), x[:, None] / rows.x_max, 0.0)
    return np.hstack([force, speed])


def retime(model: ExcavatorModel, path: JointPath, limits: Limits, grid: int) -> Retimed:
    """The fastest motion along ``path`` within ``limits`` (module docstring), on ``grid``
    evenly spaced points of s; ExcavatorError, one line, where none is feasible."""
    import toppra

    s = np.linspace(0.0, path.length, grid)
    rows = _rows(model, path, s, limits)
    algorithm = toppra.algorithm.TOPPRA(
        [_constraint(rows)], _toppra_path(path), gridpoints=s, solver_wrapper="seidel"
    )
    ends = _end_speed(algorithm, rows) if path.cyclic else 0.0
    sdd, sd, _ = algorithm.compute_parameterization(ends, ends)
    if sd is None:
        raise ExcavatorError(_infeasible(rows, s, path))
    sd = np.maximum(sd, 0.0)
    t = np.concatenate([[0.0], np.cumsum(2 * np.diff(s) / (sd[1:] + sd[:-1]))])
    use = _uses(rows, sdd, sd**2)
    return Retimed(path, s, sd, sdd, t, tuple(rows.names + rows.x_names), use)


def _end_speed(algorithm: Any, rows: _Rows, halvings: int = 12) -> float:
    """The path speed at both ends of a cycle: the highest from which the rest of the path
    can be driven back to it, by bisection on TOPP-RA's controllable set at the start (the
    period falls as it rises: a faster start and end, the middle unchanged)."""
    low, high = (
        0.0,
        float(np.sqrt(min(rows.x_max[0].min(initial=1e6), rows.x_max[-1].min(initial=1e6)))),
    )

    def feasible(v: float) -> bool:
        sets = algorithm.compute_controllable_sets(v, v)
        return bool(np.isfinite(sets).all() and sets[0, 0] <= v**2 <= sets[0, 1] * (1 + 1e-9))

    if feasible(high):
        return high
    for _ in range(halvings):
        middle = (low + high) / 2
        low, high = (middle, high) if feasible(middle) else (low, middle)
    return low


def _infeasible(rows: _Rows, s: np.ndarray, path: JointPath) -> str:
    """The one line of a path that no timing keeps within the limits: the first limit that
    even holding still breaks, where one does."""
    at_rest = (rows.c < rows.low) | (rows.c > rows.high)
    if at_rest.any():
        i, k = map(int, np.argwhere(at_rest)[0])
        return (
            f"no timing of {path.name} keeps its limits: at s = {s[i]:.4g} of {path.length:g} "
            f"the {rows.names[k]} is broken even holding still"
        )
    return f"no timing of {path.name} keeps its limits (TOPP-RA found no feasible profile)"
