"""From logs to the machine: the links' inertial parameters and the cylinders' friction by
least squares, onboard weighing of the payload, and the force on the teeth.

The torque a cylinder gives its joint is measured by its pressures, tau_k = (p_A A_A -
p_B A_B) dl_k/dq_k (eq. 19 read forwards). It equals the joint torque of the arm's dynamics
plus the cylinder's friction torque. The dynamics are linear in the links' inertial
parameters pi (10 per link: Pinocchio's ``computeJointTorqueRegressor``, tau = Y(q, qd, qdd)
pi), and the friction is linear in three numbers per cylinder (Coulomb, viscous, and a
Coulomb part proportional to the pressures: ``FRICTION``). Not all of pi is identifiable from
joint torques: a QR decomposition with column pivoting of the stacked regressor keeps the
base parameters, each an independent column plus a known combination of the dependent ones
(Gautier and Khalil's base parameters, found numerically). The payload enters as a point
mass at the bucket's centre of mass (eq. 32), linear in its mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pinocchio as pin

from excavator.analysis.logs import Log
from excavator.dynamics.algorithms import inverse_dynamics
from excavator.dynamics.model import ExcavatorModel, load_model
from excavator.errors import ExcavatorError
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import CYLINDERS, cylinder_lengths
from excavator.hydraulics.forces import areas
from excavator.kinematics.frames import tip_jacobian
from excavator.machine.parameters import LINK_NAMES

__all__ = [
    "FRICTION",
    "PARAMETER_NAMES",
    "Identification",
    "Weighing",
    "consistent_parameters",
    "fitted_links",
    "identify",
    "measured_torques",
    "payload_torques",
    "pivoted_columns",
    "pseudo_inertia",
    "regressor",
    "tip_forces",
    "true_parameters",
    "weigh",
]

FRICTION = ("coulomb", "viscous", "coulomb_per_pressure")
"""Each cylinder's friction, F = F_C s(v) + b v + c_p (|p_A| + |p_B|) s(v), s(v) = tanh(v /
SIGN_VELOCITY): the form ``excavator.engine.circuit.friction`` has without its Stribeck
breakaway."""
SIGN_VELOCITY = 1e-3
"""Rod speed (m/s) over which the identification's sign(v) turns: our regularisation."""
_INERTIAL = ("m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
PARAMETER_NAMES = (
    *(f"{link}.{p}" for link in LINK_NAMES for p in _INERTIAL),
    *(f"{c}.{f}" for c in CYLINDERS for f in FRICTION),
)
"""The 52 unknowns: Pinocchio's 10 dynamic parameters per link (mass, first moments, inertia
about the joint's origin), then each cylinder's FRICTION."""
ZERO_COLUMN = 1e-12
"""A column whose norm is below this fraction of the largest is zero but for rounding (the
swing link's mass moves nothing the joint torques see): measured here, such columns are
1e-14 of the largest and the smallest real ones 1e-8."""
RANK_TOLERANCE = 1e-8
"""|R_ii| below this fraction of |R_00| marks a column dependent on those before it."""


def _empty(model: ExcavatorModel) -> ExcavatorModel:
    return model if model.payload_mass == 0 else load_model(model.params, "none")


def measured_torques(model: ExcavatorModel, log: Log) -> np.ndarray:
    """(N, 4) joint torques (N m) the cylinders give, from the logged pressures (eq. 19)."""
    cap, annulus = areas(model.params)
    _, dl_dq = cylinder_lengths(model.params, log.q)
    return (log.p_a * cap - log.p_b * annulus) * dl_dq


def regressor(model: ExcavatorModel, log: Log) -> np.ndarray:
    """(4 N, 52): rows sample by sample, joint by joint; columns PARAMETER_NAMES. The
    friction columns are those of the friction torques the cylinders lose, so that
    measured torque = regressor @ (pi, friction)."""
    empty = _empty(model)
    n = len(log.t)
    out = np.zeros((4 * n, len(PARAMETER_NAMES)))
    for i in range(n):
        out[4 * i : 4 * i + 4, :40] = pin.computeJointTorqueRegressor(
            empty.model, empty.data, log.q[i], log.qd[i], log.qdd[i]
        )
    _, dl_dq = cylinder_lengths(model.params, log.q)
    velocity = dl_dq * log.qd
    sign = np.tanh(velocity / SIGN_VELOCITY)
    pressure = np.abs(log.p_a) + np.abs(log.p_b)
    for k in range(4):
        rows = np.arange(n) * 4 + k
        columns = 40 + 3 * k + np.arange(3)
        terms = np.column_stack([sign[:, k], velocity[:, k], pressure[:, k] * sign[:, k]])
        out[rows[:, None], columns[None, :]] = terms * dl_dq[:, k : k + 1]
    return out


def noise_weights(model: ExcavatorModel, log: Log) -> np.ndarray:
    """(4 N,) weights of the rows: one over each measured torque's noise for equal, independent
    pressure noise on every sensor, 1 / (sqrt(A_A^2 + A_B^2) |dl/dq|) (weighted least squares:
    the noise's scale does not matter)."""
    cap, annulus = areas(model.params)
    _, dl_dq = cylinder_lengths(model.params, log.q)
    return (1.0 / (np.sqrt(cap**2 + annulus**2) * np.abs(dl_dq))).ravel()


def payload_torques(model: ExcavatorModel, log: Log) -> np.ndarray:
    """(4 N,) joint torques (N m) of 1 kg at the bucket's centre of mass (eq. 32) along the
    log: the payload's torques are its mass times these."""
    one = load_model(model.params, 1.0)
    empty = _empty(model)
    return (
        inverse_dynamics(one, log.q, log.qd, log.qdd)
        - inverse_dynamics(empty, log.q, log.qd, log.qdd)
    ).ravel()


@dataclass(frozen=True)
class Identification(Frozen):
    """Identified base parameters: ``names`` (each the independent parameter it is built
    on, index ``columns`` in PARAMETER_NAMES), ``combinations`` (r, 52), each base
    parameter as a combination of PARAMETER_NAMES, ``values`` and ``standard_errors`` (r,),
    ``residual`` (RMS, in weighted units), ``rows``, the torque equations fitted, and
    ``slow_rod`` (m/s), under which rod speed its rows were left out (``weigh`` leaves out
    the same)."""

    names: tuple[str, ...]
    columns: np.ndarray
    combinations: np.ndarray
    values: np.ndarray
    standard_errors: np.ndarray
    residual: float
    rows: int
    slow_rod: float = 0.0

    def torques(self, rows: np.ndarray) -> np.ndarray:
        """Predicted torques of a ``regressor`` (4 N, 52) (N m, flat): its independent
        ``columns`` times the base values (the dependent columns are their combinations)."""
        return rows[:, self.columns] @ self.values

    def of(self, parameters: np.ndarray) -> np.ndarray:
        """The base parameters of a full parameter vector (52,), for comparison."""
        return self.combinations @ parameters


def true_parameters(model: ExcavatorModel, friction: np.ndarray | None = None) -> np.ndarray:
    """The (52,) parameters of ``model``'s empty machine, and ``friction`` (12,) or zeros."""
    empty = _empty(model)
    inertial = np.concatenate(
        [empty.model.inertias[j].toDynamicParameters() for j in range(1, empty.model.njoints)]
    )
    return np.concatenate([inertial, np.zeros(12) if friction is None else friction])


EQUATION_SIGMA = 0.04
"""The equations' filter (s): before the fit, each row of the regressor and the measured
torque it must match are convolved with one Gaussian of this standard deviation (parallel
filtering: tau = Y pi holds for the filtered rows wherever Y is linear in the filtered
signals, as it is in qdd; our choice of filter). It averages the pressure noise and the
encoders' quantisation steps out of the accelerations before they meet, a -3 dB band of
3.3 Hz (0.1325 / sigma)."""
DECIMATION = 0.08
"""Seconds between the filtered rows kept, twice EQUATION_SIGMA: there the filtered noise's
correlation has fallen to exp(-1), so the residuals are near independent and the least
squares' standard errors honest (every 10 ms row kept, they came out two to three times
smaller than the spread over noise draws on the evaluation's logs; every 80 ms, within it)."""
SLOW_ROD = 0.01
"""Rod speed (m/s) under which a joint's rows are left out, wherever the rod is this slow
within the filter's reach: about a reversal the seals' friction has a Stribeck hump and
presliding (Simscape's seal model puts the hump within 0.01 m/s: FIELD-NOTES), which
FRICTION does not model. On the evaluation's logs with exact rates and no noise, the
well-determined base parameters came out up to 5.9 % off with every row in, 1.2 % with
this cut, 0.7 % at 0.04 m/s; but 0.04 m/s left too little of the swing's slow rod, whose
least-squares forces on the held-out move then went 25-80 % wrong on 5 of 10 seeds."""


def pseudo_inertia(parameters: np.ndarray) -> np.ndarray:
    """The 4x4 pseudo-inertia of one link's 10 dynamic parameters (Pinocchio's order: m, m c,
    then the inertia about the link's origin Ixx, Ixy, Iyy, Ixz, Iyz, Izz),
    [[tr(I)/2 E - I, m c], [m c^T, m]]: positive semidefinite exactly when the parameters
    are those of a physical body (Wensing, Kim and Slotine, 2018, as the field notes give
    it)."""
    m, h = parameters[0], parameters[1:4]
    xx, xy, yy, xz, yz, zz = parameters[4:10]
    inertia = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    out = np.zeros((4, 4))
    out[:3, :3] = np.trace(inertia) / 2 * np.eye(3) - inertia
    out[:3, 3] = out[3, :3] = h
    out[3, 3] = m
    return out


def consistent_parameters(
    model: ExcavatorModel,
    logs: list[Log],
    prior_weight: float = 1e-4,
    slow_rod: float = SLOW_ROD,
) -> np.ndarray:
    """The full parameters (52,) that fit ``logs`` best (weighted least squares, as
    ``identify``) among physical ones: each link's pseudo-inertia positive semidefinite, its
    centre of mass in its plane (the paper's form, Table 1) and the friction coefficients
    non-negative, a semidefinite program (cvxpy, Clarabel). Parameters the logs do not touch
    keep the parameter file's values; what they leave free otherwise is drawn, by
    ``prior_weight``, towards them. Needs the extra ``[identify]``."""
    return _consistent(model, *_stacked(model, logs, slow_rod), prior_weight)


def _consistent(
    model: ExcavatorModel, w: np.ndarray, y: np.ndarray, prior_weight: float = 1e-4
) -> np.ndarray:
    """``consistent_parameters`` of the stacked rows ``w`` and targets ``y``."""
    import cvxpy as cp

    _, r = np.linalg.qr(np.column_stack([w, y]))  # the same least squares, 53 rows
    r = r / np.abs(r[:, -1]).max()
    norms = np.linalg.norm(r[:, :-1], axis=0)
    scale = np.where(norms > ZERO_COLUMN * norms.max(), norms, 1.0)  # unit columns
    prior = true_parameters(model)
    x = cp.Variable(len(PARAMETER_NAMES))
    fit = cp.sum_squares((r[:, :-1] @ cp.diag(1 / scale)) @ x - r[:, -1])
    pi = cp.multiply(1 / scale, x)
    relative = 1 / (np.abs(prior) + 1e-3 * np.abs(prior).max())  # each parameter's own size
    pull = prior_weight * cp.sum_squares(cp.multiply(relative[:40], pi[:40] - prior[:40]))
    untouched = np.flatnonzero(norms <= ZERO_COLUMN * norms.max())
    constraints = [
        pi[40:] >= 0,
        pi[[10 * k + 3 for k in range(4)]] == 0,  # centres of mass in the links' planes
        pi[untouched] == prior[untouched],  # what the logs cannot see stays the file's
    ]
    for link in range(4):
        p = pi[10 * link : 10 * link + 10]
        inertia = cp.bmat([[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]])
        half = (p[4] + p[6] + p[9]) / 2
        top = half * np.eye(3) - inertia
        matrix = cp.bmat(
            [
                [top, cp.reshape(p[1:4], (3, 1), order="F")],
                [cp.reshape(p[1:4], (1, 3), order="F"), cp.reshape(p[0], (1, 1), order="F")],
            ]
        )
        constraints.append((matrix + matrix.T) / 2 >> 0)
    problem = cp.Problem(cp.Minimize(fit + pull), constraints)
    problem.solve(solver=cp.CLARABEL)
    if x.value is None:
        raise ExcavatorError(f"the consistent fit failed: {problem.status}")
    return np.asarray(x.value) / scale


def _step(log: Log) -> float:
    return float(np.median(np.diff(log.t))) if len(log.t) > 1 else 1.0


def _every(log: Log) -> int:
    """Samples between the filtered rows kept (DECIMATION)."""
    return max(1, round(DECIMATION / _step(log)))


def _smooth(log: Log, values: np.ndarray) -> np.ndarray:
    """``values`` of one segment (along axis 0) convolved with the EQUATION_SIGMA Gaussian."""
    from scipy.ndimage import gaussian_filter1d

    return gaussian_filter1d(values, EQUATION_SIGMA / _step(log), axis=0, mode="nearest")


def _reach(log: Log) -> int:
    """Samples the EQUATION_SIGMA Gaussian reaches either side (four sigma)."""
    return math.ceil(4 * EQUATION_SIGMA / _step(log))


def _kept(log: Log, start: int, stop: int) -> np.ndarray:
    """The samples of the segment ``start:stop`` whose filtered rows are kept: trusted,
    beyond the filter's reach of either end, one every DECIMATION."""
    keep = np.zeros(stop - start, dtype=bool)
    keep[_reach(log) : stop - start - _reach(log) : _every(log)] = True
    return keep & log.trusted[start:stop]


def _moving(model: ExcavatorModel, log: Log, slow_rod: float) -> np.ndarray:
    """(N, 4) whether each joint's rod is at least as fast as ``slow_rod`` (m/s) throughout
    the filter's reach of each sample, within its segment (with 0, every row: a rod at rest
    too)."""
    from scipy.ndimage import minimum_filter1d

    _, dl_dq = cylinder_lengths(model.params, log.q)
    speed, out = np.abs(dl_dq * log.qd), np.zeros(log.q.shape, dtype=bool)
    for start, stop in log.segments:
        slowest = minimum_filter1d(speed[start:stop], 2 * _reach(log) + 1, axis=0)
        out[start:stop] = slowest >= slow_rod
    return out


def _filtered(model: ExcavatorModel, log: Log, slow_rod: float) -> tuple[np.ndarray, np.ndarray]:
    """One log's rows (m, 52) and targets (m,) after the parallel filter (EQUATION_SIGMA),
    weighted (``noise_weights``), cut (``slow_rod``, the filter's reach at a segment's ends, the
    untrusted samples) and decimated (DECIMATION): the measured torques less the payload's."""
    n = len(log.t)
    rows = regressor(model, log).reshape(n, 4, -1)
    target = measured_torques(model, log)
    if log.payload is not None:
        target = target - log.payload[:, None] * payload_torques(model, log).reshape(n, 4)
    weight = noise_weights(model, log).reshape(n, 4) * _moving(model, log, slow_rod)
    out_rows, out_targets = [], []
    for start, stop in log.segments:
        index = _kept(log, start, stop)
        w = weight[start:stop][index]
        smooth = _smooth(log, rows[start:stop])[index]
        torque = _smooth(log, target[start:stop])[index]
        kept = w.ravel() > 0
        out_rows.append((smooth * w[..., None]).reshape(-1, rows.shape[2])[kept])
        out_targets.append((torque * w).ravel()[kept])
    if not out_rows:
        return np.zeros((0, len(PARAMETER_NAMES))), np.zeros(0)
    return np.vstack(out_rows), np.concatenate(out_targets)


def _stacked(
    model: ExcavatorModel, logs: list[Log], slow_rod: float
) -> tuple[np.ndarray, np.ndarray]:
    """The rows of every log (``_filtered``), stacked."""
    parts = [_filtered(model, log, slow_rod) for log in logs]
    return np.vstack([w for w, _ in parts]), np.concatenate([y for _, y in parts])


def identify(
    model: ExcavatorModel,
    logs: list[Log],
    consistent: bool = False,
    slow_rod: float = SLOW_ROD,
) -> Identification:
    """Weighted least squares (``noise_weights``) of the base parameters on ``logs``, each
    log's known ``payload`` taken out first (a log without one is taken as empty), on the
    rows of the parallel filter (``_filtered``: EQUATION_SIGMA, DECIMATION), those where a
    rod is slower than ``slow_rod`` (m/s) left out: SLOW_ROD for the machine's parameters, 0
    for a weigher's calibration, which should fit the slow rows of the cycles it will weigh
    as well as their fast ones. The
    reported residual is in weighted units (N m over the torque's noise scale, m^2). With
    ``consistent``, the values are those of ``consistent_parameters`` (physical links,
    non-negative friction), and the standard errors still the least squares'."""
    w, y = _stacked(model, logs, slow_rod)
    if not len(y):
        raise ExcavatorError(
            f"the logs have no usable stretch: a fit needs rods moving faster than {slow_rod:g} "
            f"m/s for over {8 * EQUATION_SIGMA:g} s within a segment"
        )
    fit = replace(_fit(w, y), slow_rod=slow_rod)
    if not consistent:
        return fit
    values = fit.of(_consistent(model, w, y))
    residual = float(np.sqrt(np.mean((y - w[:, fit.columns] @ values) ** 2)))
    return replace(fit, values=values, residual=residual)


def pivoted_columns(w: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """QR with column pivoting of ``w``'s columns scaled to unit norm, those it does not
    touch at all (ZERO_COLUMN) left out: the columns in pivot order (indices into ``w``),
    R, and the rank, the first ``rank`` of them independent (RANK_TOLERANCE), each of the
    others a combination of those (Gautier's numerical base parameters)."""
    import scipy.linalg

    scale = np.linalg.norm(w, axis=0)
    used = np.flatnonzero(scale > ZERO_COLUMN * scale.max())
    _, r, pivots = scipy.linalg.qr(w[:, used] / scale[used], mode="economic", pivoting=True)
    diagonal = np.abs(np.diag(r))
    return used[pivots], r, int((diagonal > RANK_TOLERANCE * diagonal[0]).sum())


def _fit(w: np.ndarray, y: np.ndarray) -> Identification:
    import scipy.linalg

    scale = np.linalg.norm(w, axis=0)
    order, r, rank = pivoted_columns(w)
    if rank == 0 or len(y) <= rank:
        raise ExcavatorError("the logs do not excite the arm: no parameter is identifiable")
    independent, dependent = order[:rank], order[rank:]
    # scaled dependent columns = scaled independent ones @ K
    k = scipy.linalg.solve_triangular(r[:rank, :rank], r[:rank, rank:])
    combinations = np.zeros((rank, w.shape[1]))
    combinations[np.arange(rank), independent] = 1.0
    combinations[:, dependent] = (k * scale[dependent][None, :]) / scale[independent][:, None]
    base = w[:, independent]
    units = scale[independent]  # solved on unit columns: the raw ones span 10 decades
    solution, *_ = np.linalg.lstsq(base / units, y, rcond=None)
    values = solution / units
    residual = y - base @ values
    dof = len(y) - rank
    variance = float(residual @ residual) / dof
    unit_covariance = np.linalg.pinv((base / units).T @ (base / units))
    covariance = variance * unit_covariance / np.outer(units, units)
    names = tuple(PARAMETER_NAMES[i] for i in independent)
    return Identification(
        names,
        independent,
        combinations,
        values,
        np.sqrt(np.maximum(np.diag(covariance), 0)),
        float(np.sqrt(np.mean(residual**2))),
        len(y),
    )


@dataclass(frozen=True)
class Weighing(Frozen):
    """The payload of each segment of a log (one bucket cycle each): ``mass`` and its
    ``standard_error`` (kg), and the ``quasistatic`` estimate from the boom's torque alone
    (kg, the classical onboard weigher's principle), each (segments,)."""

    mass: np.ndarray
    standard_error: np.ndarray
    quasistatic: np.ndarray


WEIGH_ROWS = 10
"""Fewest moving rows (the fit's ``slow_rod``) a carry is weighed on; with fewer, on all its
rows."""
CARRY_MIN = 5.0
"""Least payload (kg) a cycle must seem to carry for the weigher to look for its carry."""
CARRY_SHARE = 0.5
"""A cycle carries where its smoothed payload is over this share of its typical loaded
level (the 75th percentile over the cycle: the carry is most of a cycle, the soil's push
while it fills a short part)."""
CARRY_TRIM = 0.2
"""Seconds cut from either end of a carry: the fill's and the dump's edges."""
CARRY_SMOOTHING = 0.3
"""Seconds of the moving least squares of the payload that finds the carry."""


def carry_window(log: Log, start: int, stop: int, yp: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Which samples of the segment ``start:stop`` to weigh on, for a cycle that fills,
    carries and dumps: the payload that explains the residual torques ``r`` (n, 4) through
    the payload's torques per kg ``yp`` (n, 4), in least squares over a moving
    CARRY_SMOOTHING window, is the cycle's apparent load; its carry is the longest run over
    CARRY_SHARE of its typical level, trimmed by CARRY_TRIM at either end. A cycle that does
    not seem to carry CARRY_MIN kg is weighed where the apparent load stays within CARRY_MIN
    of its median (the soil's push while digging left out); one that seems to carry all
    along, whole."""
    from scipy.ndimage import uniform_filter1d

    dt = float(log.t[start + 1] - log.t[start]) if stop - start > 1 else 1.0
    width = max(1, round(CARRY_SMOOTHING / dt))
    fit = uniform_filter1d(np.sum(yp * r, axis=1), width, mode="nearest")
    scale = uniform_filter1d(np.sum(yp * yp, axis=1), width, mode="nearest")
    smooth = fit / np.where(scale > 0, scale, np.inf)
    level = float(np.percentile(smooth, 75)) if len(smooth) else 0.0
    if level < CARRY_MIN:
        return np.abs(smooth - np.median(smooth)) < CARRY_MIN
    over = smooth > CARRY_SHARE * level
    if over.all():
        return over
    edges = np.flatnonzero(np.diff(np.concatenate([[0], over.astype(int), [0]])))
    first, last = max(edges.reshape(-1, 2), key=lambda run: run[1] - run[0])
    trim = min(round(CARRY_TRIM / dt), (last - first) // 4)
    keep = np.zeros(stop - start, bool)
    keep[first + trim : last - trim] = True
    return keep


def weigh(model: ExcavatorModel, fitted: Identification, log: Log) -> Weighing:
    """Per segment, the payload that best explains what the fitted model leaves over,
    m = y_p . r / y_p . y_p over every joint of its carry (``carry_window``: a cycle fills,
    lifts, swings and dumps), with the full dynamics: y_p and r weighted by ``noise_weights``
    and filtered as the identification's equations are (``_smooth``, decimated by
    DECIMATION), its standard error from their residual; and the quasistatic estimate from
    the boom torque with gravity alone over the same samples, the dynamics ignored."""
    rows, measured = regressor(model, log), measured_torques(model, log)
    weight = noise_weights(model, log).reshape(-1, 4)
    y_p = payload_torques(model, log).reshape(-1, 4) * weight
    left = (measured.ravel() - fitted.torques(rows)).reshape(-1, 4) * weight
    zero = np.zeros_like(log.q)
    gravity = inverse_dynamics(_empty(model), log.q, zero, zero)[:, 1]
    per_kg = inverse_dynamics(load_model(model.params, 1.0), log.q, zero, zero)[:, 1] - gravity
    boom = measured[:, 1] - gravity
    moving_rows = _moving(model, log, fitted.slow_rod)
    masses, errors, quasistatic = [], [], []
    for start, stop in log.segments:
        yp, r = (_smooth(log, x[start:stop]) for x in (y_p, left))
        carry = carry_window(log, start, stop, yp, r)
        held = log.trusted[start:stop] & carry
        kept = _kept(log, start, stop) & carry
        moving = moving_rows[start:stop][kept].ravel()
        if moving.sum() < WEIGH_ROWS:  # a carry held still: its rows at rest, friction and all
            moving[:] = True
        yp, r = yp[kept].ravel()[moving], r[kept].ravel()[moving]
        mass = float(yp @ r / (yp @ yp))
        noise = r - mass * yp
        sigma2 = float(noise @ noise) / max(len(r) - 1, 1)
        masses.append(mass)
        errors.append(float(np.sqrt(sigma2 / (yp @ yp))))
        quasistatic.append(float(np.median((boom / per_kg)[start:stop][held])))
    return Weighing(np.array(masses), np.array(errors), np.array(quasistatic))


def tip_forces(
    model: ExcavatorModel,
    log: Log,
    payload: float | np.ndarray,
    fitted: Identification | None = None,
) -> np.ndarray:
    """(N, 3) force (N, frame I) of the soil on the teeth at each sample: the least-squares
    F of J_tip^T F = tau_model - tau_measured, tau_model the torques the arm and its friction
    need without contact: the ``fitted`` model's, else the parameter file's inverse dynamics,
    with ``payload`` kg, one for the log or one per sample (the actuators supply
    tau_model - J_tip^T F, as ``analyse`` has it; the payload's torques are linear in it)."""
    if fitted is None:
        empty = inverse_dynamics(_empty(model), log.q, log.qd, log.qdd).ravel()
    else:
        empty = fitted.torques(regressor(model, log))
    per_sample = np.broadcast_to(np.asarray(payload, dtype=float), log.t.shape)
    needed = (empty + np.repeat(per_sample, 4) * payload_torques(model, log)).reshape(-1, 4)
    excess = needed - measured_torques(model, log)
    jac = tip_jacobian(model.params, log.q)  # (N, 3, 4)
    return np.stack(
        [np.linalg.lstsq(j.T, e, rcond=None)[0] for j, e in zip(jac, excess, strict=True)]
    )


def fitted_links(parameters: np.ndarray) -> dict[str, dict[str, Any]]:
    """The parameter file's ``links`` values (in its units: kg, m, deg, kg m^2) of full
    parameters (52,): per link, the mass, the centre of mass in the link's xy plane as the
    paper writes it (distance, angle and side, Table 1) and the inertia about it (Table 2,
    [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]), by the parallel-axis theorem from Pinocchio's inertia
    about the link's origin. A centre of mass off the xy plane is refused: the paper's form
    cannot hold it."""
    out = {}
    for k, link in enumerate(LINK_NAMES):
        p = parameters[10 * k : 10 * k + 10]
        mass, com = float(p[0]), p[1:4] / p[0]
        if abs(com[2]) > 1e-6:
            raise ExcavatorError(f"links.{link}: the fitted centre of mass is off the link's plane")
        xx, xy, yy, xz, yz, zz = p[4:10]
        about_origin = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        about_com = about_origin - mass * (com @ com * np.eye(3) - np.outer(com, com))
        angle = math.degrees(math.atan2(com[1], com[0]))
        out[link] = {
            "mass": mass,
            "com_distance": float(np.hypot(com[0], com[1])),
            "com_angle": abs(angle),
            "com_side": 1 if angle >= 0 else -1,
            "inertia": [
                float(about_com[i, j]) for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
            ],
        }
    return out
