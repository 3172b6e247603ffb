"""Hydraulic actuation against physics derived here: the integrator's order and stability,
statics, the oil's stiffness, conservation of oil mass and energy, reliefs and the pump."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("casadi")

import casadi as ca

import excavator
from excavator.analysis.actuation import HYDRAULIC_COLUMNS, hydraulic_simulation, ledger
from excavator.analysis.simulation import ComputedTorque, move_reference, simulate
from excavator.cli import main
from excavator.engine.actuation import (
    GAMMA,
    LINES,
    MONITORS,
    SUBSTEPS,
    build_hydraulic_engine,
    householder,
    ros2,
    run_hydraulic,
    structured_solve,
)
from excavator.hydraulics.circuit import circuit_of
from excavator.hydraulics.flows import PRESLIDING, chamber_volumes, friction

MPA = 1e6


@pytest.fixture(scope="module")
def quiet(quiet_params):
    model = excavator.load_model(quiet_params)
    return model, build_hydraulic_engine(model)


@pytest.fixture(scope="module")
def move_run():
    model = excavator.load_model()
    return model, hydraulic_simulation(model, 1e-3, 3.0)


@pytest.fixture(scope="module")
def fine_run(move_run):
    """The move again, its integration step halved at the same control step."""
    model, _ = move_run
    return hydraulic_simulation(model, 1e-3, 3.0, substeps=2 * SUBSTEPS)


def _static(model, q):
    """Static cylinder forces of eq. 19 (N) at pose q, from Pinocchio's gravity torques."""
    _, dl_dq = excavator.hydraulics.cylinder_lengths(model.params, q[None])
    return pin.computeGeneralizedGravity(model.model, model.data, q) / dl_dq[0]


def _at_rest(model, engine, q, low=3 * MPA):
    force = _static(model, q)
    c = engine.circuit
    p_a = np.where(force >= 0, (force + low * c.annulus) / c.cap, low)
    p_b = np.where(force >= 0, low, (low * c.cap - force) / c.annulus)
    return np.concatenate(
        [q, np.zeros(4), p_a, p_b, np.zeros(4), [c.neutral_pressure()], np.zeros(4)]
    )


def _hold(model, engine, x0, seconds, dt=5e-4, tip=None):
    steps = round(seconds / dt)
    reference = move_reference(model.params, dt, steps)
    closed = np.zeros((steps, 4))
    return run_hydraulic(engine, reference, x0, steps, model.payload_mass, 0.0, closed, tip)


def test_ros2_is_second_order_and_l_stable():
    """One step on x' = lambda x, by the package's own ROS2: R(z) - e^z = O(z^3), and
    R(z) -> 0 as z -> -infinity (with gamma = 1 + 1/sqrt 2)."""
    x, lam = ca.SX.sym("x"), ca.SX.sym("lam")
    step = ca.Function(
        "r",
        [x, lam],
        [ros2(lambda s: lam * s, lambda s: ca.reshape(lam, 1, 1), x, 1.0)],
    )

    def r(z):
        return float(step(1.0, z))

    local = [abs(r(z) - math.exp(z)) for z in (-2e-3, -1e-3)]
    assert local[0] / local[1] == pytest.approx(8.0, rel=0.02)  # third-order local error
    assert abs(r(-1e9)) < 1e-8 and pytest.approx(1 + 2**-0.5) == GAMMA
    assert all(abs(r(-(10.0**k))) < 1 for k in range(-3, 10))  # A-stable on the real axis


def test_chamber_pressures_hold_the_arm_as_eq_19_says(quiet):
    """Valves shut, friction off, at the pressures that eq. 19's static forces need: the arm
    stays, and p_A A_A - p_B A_B stays those forces within 0.1 %."""
    model, engine = quiet
    q = move_reference(model.params, 1e-3, 1).q[0]
    run = _hold(model, engine, _at_rest(model, engine, q), 0.3)
    assert np.abs(run.states[:, :4] - q).max() < 1e-6  # rad
    c = engine.circuit
    held = run.states[-1, 8:12] * c.cap - run.states[-1, 12:16] * c.annulus
    static = _static(model, run.states[-1, :4])
    assert np.abs(held - static).max() <= 1e-3 * np.abs(static).max()


def test_the_arm_oscillates_on_its_oil_at_the_predicted_frequency(quiet):
    """Valves shut, friction off: the lowest frequency of the arm on its oil, by zero
    crossings, against the generalised eigenvalues of
    K = sum_k (dl_k/dq)^T beta (A_A^2 / V_A + A_B^2 / V_B) (dl_k/dq) and M(q), within 2 %."""
    model, engine = quiet
    c = engine.circuit
    q = move_reference(model.params, 1e-3, 1).q[0]
    length, dl_dq = excavator.hydraulics.cylinder_lengths(model.params, q[None])
    volume_a, volume_b = chamber_volumes(c, length[0] - c.min_length)
    k_oil = c.bulk_modulus * (c.cap**2 / volume_a + c.annulus**2 / volume_b)
    stiffness = np.diag(k_oil * dl_dq[0] ** 2)
    mass = pin.crba(model.model, model.data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    import scipy.linalg

    omega2, modes = scipy.linalg.eigh(stiffness, mass)
    predicted = math.sqrt(omega2[0]) / (2 * math.pi)
    x0 = _at_rest(model, engine, q)
    x0[:4] += 1e-4 * modes[:, 0] / np.abs(modes[:, 0]).max()
    dt = 2e-4
    run = _hold(model, engine, x0, 1.0, dt)
    signal = (run.states[:, :4] - q) @ (mass @ modes[:, 0])  # the mode's coordinate
    signal -= signal.mean()
    crossings = np.flatnonzero(np.diff(np.sign(signal)) != 0)
    measured = (len(crossings) - 1) / 2 / ((crossings[-1] - crossings[0]) * dt)
    assert measured == pytest.approx(predicted, rel=0.02)


def test_the_ledger_closes_and_the_work_is_the_arms_energy(move_run):
    """Over the move: the lines sum to the shaft energy, and the cylinders' net work on the
    arm equals the change of its kinetic and potential energy, by Pinocchio."""
    model, sim = move_run
    book = ledger(sim, circuit_of(model.params).pump_efficiency)
    assert abs(sum(book.lines.values()) - book.shaft) < 5e-3 * book.shaft
    total = dict(zip(LINES, sim.run.energy[-1], strict=True))
    work = sum(total[f"work_extending{k}"] + total[f"work_retracting{k}"] for k in range(1, 5))
    energies = []
    for x in (sim.run.states[0], sim.run.states[-1]):
        kinetic = pin.computeKineticEnergy(model.model, model.data, x[:4], x[4:8])
        energies.append(kinetic + pin.computePotentialEnergy(model.model, model.data, x[:4]))
    moved = sum(total[f"work_extending{k}"] - total[f"work_retracting{k}"] for k in range(1, 5))
    assert abs(work - (energies[1] - energies[0])) < 0.01 * moved
    assert 0 < book.efficiency < 1 and book.recoverable > 0


def _mass_errors(model, sim, until):
    """Per chamber (A1..A4, B1..B4): the change of m = rho(p) V(x), rho = rho_0 exp(p / beta),
    from the start to step ``until``, less the mass flow integrated alongside (kg); and the
    mass that flowed."""
    c = circuit_of(model.params)
    x = sim.run.states[[0, until]]
    length, _ = excavator.hydraulics.cylinder_lengths(model.params, x[:, :4])
    volume_a, volume_b = chamber_volumes(c, length - c.min_length)
    mass = np.concatenate(
        [
            c.density * np.exp(x[:, 8:12] / c.bulk_modulus) * volume_a,
            c.density * np.exp(x[:, 12:16] / c.bulk_modulus) * volume_b,
        ],
        axis=1,
    )
    total = dict(zip(LINES, sim.run.energy[until], strict=True))
    flowed = np.array([total[f"mass_{side}{k}"] for side in "ab" for k in range(1, 5)])
    return mass[1] - mass[0] - flowed, flowed


@pytest.mark.slow  # about 40 s: the half-step run
def test_each_chambers_oil_mass_changes_by_its_integrated_flow(move_run, fine_run):
    """The oil mass in each chamber against its integrated mass flow. The pressure, not the
    mass, is the state, so the two agree to the integration's accuracy: within 0.5 % of the
    smallest chamber's full oil mass at either step, and the typical chamber's error falls
    at least twofold when the integration step halves (2.6-fold measured: the step is of
    second order, but the steep make-up and relief valves and the edges' overlap are kinks
    for it). Checked half-way, where the arm is at the far end of its figure-eight, and at
    the end, where it is back near its start."""
    model, _ = move_run
    c = circuit_of(model.params)
    full = (c.density * (c.base_a + c.cap * c.stroke)).min()
    errors = []
    for sim in (move_run[1], fine_run):
        half = len(sim.run.states) // 2
        (error, flowed), (end, _) = _mass_errors(model, sim, half), _mass_errors(model, sim, -1)
        assert np.abs(flowed).max() > 0.01  # kg: oil did move
        assert max(np.abs(error).max(), np.abs(end).max()) < 5e-3 * full
        errors.append(np.median(np.abs(np.concatenate([error, end]))))
    assert errors[1] < errors[0] / 2


def _seal(circuit):
    """The friction of ``excavator.hydraulics.flows`` as a numeric function of (v, p_A, p_B, z):
    force (N) and bristle rate (m/s), per cylinder."""
    v, p_a, p_b, z = (ca.SX.sym(n, 4) for n in ("v", "pa", "pb", "z"))
    force, rate = friction(circuit, v, p_a, p_b, z)
    return ca.Function("seal", [v, p_a, p_b, z], [force, rate])


def test_a_seal_creeps_on_its_bristles_then_slides_on_the_stribeck_curve():
    """The LuGre seal, from rest (z = 0), pushed at a constant slow speed v: with g constant,
    dz/dx = 1 - sigma_0 z / g gives z = g / sigma_0 (1 - exp(-sigma_0 x / g)) by hand, so
    the friction is a spring of stiffness sigma_0 at first (presliding) and then the Stribeck
    curve's g + b_v v; integrated here by scipy from the package's bristle rate."""
    from scipy.integrate import solve_ivp

    raw = yaml.safe_load(excavator.default_parameter_file().read_text(encoding="utf-8"))
    seals = {k: v["value"] for k, v in raw["hydraulics"]["seals"].items()}
    sigma = seals["bristle_stiffness"] * 1e3  # N/mm to N/m
    circuit = circuit_of(excavator.load_model().params)
    seal = _seal(circuit)
    v, p = 1e-3, np.array([5e6, 2e6, 8e6, 0.5e6])  # m/s, well below v_S; Pa
    g = (seals["coulomb"] + seals["coulomb_per_pressure"] * 1e-6 * (p + 1e6)) * (
        1 + (seals["breakaway"] - 1) * math.exp(-((v / seals["stribeck_velocity"]) ** 2))
    ) + sigma * PRESLIDING  # p_A = p, p_B = 1 MPa; and the named regularisation
    pb = np.full(4, 1e6)

    def rate(_, z):
        return np.asarray(seal(np.full(4, v), p, pb, z)[1]).ravel()

    reach = (g / sigma).max()  # m, the presliding range
    times = np.array([0.1, 0.5, 2.0, 15.0]) * reach / v  # s: that many ranges
    run = solve_ivp(rate, (0, times[-1]), np.zeros(4), t_eval=times, rtol=1e-10, atol=1e-15)
    for x, z in zip(v * times, run.y.T, strict=True):
        force = np.asarray(seal(np.full(4, v), p, pb, z)[0]).ravel()
        expected = g * (1 - np.exp(-sigma * x / g)) + seals["viscous"] * v
        np.testing.assert_allclose(force, expected, rtol=1e-6)
    assert (force > 0.999 * g).all()  # sliding: on the curve


def test_a_seal_remembers_its_direction_where_the_rod_reverses():
    """Hysteresis: a rod oscillating x = X sin(w t), X four presliding ranges l = g / sigma_0,
    its seal's g made constant (no breakaway, no viscous part). Where the rod reverses the
    bristles still hold the friction of the way it came, g (1 - 2 exp(-2 X / l)), against a
    static map's 0; and from the exponential branches, by hand, the friction's work per cycle
    is 4 g X - 4 g l (1 - exp(-2 X / l)), whatever the speed (the model is rate-independent
    then)."""
    from scipy.integrate import solve_ivp

    base = circuit_of(excavator.load_model().params)
    circuit = replace(base, seals={**base.seals, "breakaway": 1.0, "viscous": 0.0})
    seal = _seal(circuit)
    p, pb = np.full(4, 3e6), np.full(4, 1e6)
    c = circuit.seals
    sigma = c["bristle_stiffness"]
    g = c["coulomb"] + c["coulomb_per_pressure"] * 4e6 + sigma * PRESLIDING
    reach = g / sigma
    amplitude, omega = 4 * reach, 2 * math.pi * 0.5

    def velocity(t):
        return np.full(4, amplitude * omega * math.cos(omega * t))

    run = solve_ivp(
        lambda t, z: np.asarray(seal(velocity(t), p, pb, z)[1]).ravel(),
        (0, 4.0),
        np.zeros(4),
        t_eval=np.linspace(2.0, 4.0, 20001),  # the second cycle
        rtol=1e-10,
        atol=1e-15,
        method="LSODA",
    )
    force = np.array(
        [
            np.asarray(seal(velocity(t), p, pb, z)[0]).ravel()[0]
            for t, z in zip(run.t, run.y.T, strict=True)
        ]
    )
    reversal = np.argmin(np.abs(run.t - 2.5))  # x = +X, v = 0, after moving out
    held = g * (1 - 2 * math.exp(-2 * amplitude / reach))
    assert force[reversal] == pytest.approx(held, rel=1e-3)
    x = amplitude * np.sin(omega * run.t)
    work = np.trapezoid(force, x)  # over one whole cycle
    by_hand = 4 * g * amplitude - 4 * g * reach * (1 - math.exp(-2 * amplitude / reach))
    assert work == pytest.approx(by_hand, rel=1e-3)


def test_a_relief_caps_its_pressure(quiet):
    """Valves shut and 20 kN pushing the teeth down: holding it would take the boom's cap past
    its port relief (eq. 19 says how far); the relief opens, the boom sinks, and the pressure
    stays on the relief's characteristic, p_port + Q / G, far below."""
    model, engine = quiet
    q = move_reference(model.params, 1e-3, 1).q[0]
    push = np.array([0.0, -2e4, 0.0])
    c = engine.circuit
    _, dl_dq = excavator.hydraulics.cylinder_lengths(model.params, q[None])
    held = (
        _static(model, q)
        - excavator.kinematics.tip_force_torques(model.params, q, push)[0] / dl_dq[0]
    )
    needed = (held[1] + 3 * MPA * c.annulus[1]) / c.cap[1]
    assert needed > c.port_relief + 5 * MPA  # far past it, without the relief
    run = _hold(model, engine, _at_rest(model, engine, q), 0.3, tip=push)
    watch = dict(zip(MONITORS, run.monitors.T, strict=True))
    assert watch["relief2"].any()
    _, levers = excavator.hydraulics.cylinder_lengths(model.params, run.states[:, :4])
    outflow = c.cap[1] * np.abs(levers[:, 1] * run.states[:, 5]).max()  # m^3/s, lowering
    peak = run.states[:, 9].max()
    assert c.port_relief < peak < c.port_relief + outflow / c.relief_gradient + 0.5 * MPA
    assert peak < needed - 5 * MPA


def _open_centre(edited_params, bypass_mm2):
    """The paper's machine on open-centre valves, each with a centre bypass of ``bypass_mm2``
    at neutral (so a fixed pump); and the raw numbers, for the hand computations."""
    raw = {}

    def edit(file):
        for name in ("swing", "boom", "stick", "bucket"):
            file["hydraulics"]["valves"][name]["P_T"]["value"] = bypass_mm2
        raw.update(file)

    return excavator.load_model(edited_params(edit)), raw["hydraulics"]


def _pump_by_hand(h):
    """Pump flow (m^3/s) from the raw file: displacement (cm^3/rev) x speed (rpm)."""
    return h["pump"]["displacement"]["value"] * 1e-6 * h["pump"]["speed"]["value"] / 60


def _idle(model, seconds=0.2):
    """The spools in neutral (open loop) for ``seconds``, the arm at rest on the move's
    start."""
    neutral = (np.array([0.0, seconds]), np.zeros((2, 4)))
    return hydraulic_simulation(model, 1e-3, seconds, spools=neutral)


@pytest.mark.slow  # about 12 s: an open centre's compile
def test_an_open_centre_pump_idles_at_the_drop_of_its_centre_passages(edited_params):
    """Spools in neutral: the fixed pump's whole flow returns through the four centre
    passages in series, so its pressure settles where Q = Cd A sqrt(2 (p - p_T) / rho), with
    1 / A^2 the sum of the passages' 1 / A_k^2, by hand from the file's numbers; the bypass
    line of the ledger takes that pressure times the flow, and the ledger closes."""
    model, h = _open_centre(edited_params, 50.0)
    sim = _idle(model)
    area = 50e-6 / 2  # four equal passages in series: A / sqrt(4)
    rho, cd = h["oil"]["density"]["value"], h["valves"]["discharge_coefficient"]["value"]
    q = _pump_by_hand(h)
    idle = h["tank_pressure"]["value"] * 1e6 + rho / 2 * (q / (cd * area)) ** 2
    pump = sim.column("pump_pressure")
    np.testing.assert_allclose(pump[-50:], idle, rtol=2e-3)
    book = ledger(sim, circuit_of(model.params).pump_efficiency)
    assert abs(book.closure) < 5e-3
    last = ledger(sim, 1.0, len(pump) - 101, -1)  # the last 0.1 s
    assert last.lines["open-centre bypass"] == pytest.approx(idle * q * 0.1, rel=5e-3)


def test_an_open_centre_pump_shut_in_relieves_at_the_main_relief(edited_params):
    """Centre passages too small for the pump's flow (by hand, the idle pressure would be
    far past the main relief): the pump line relieves, and its pressure settles where the
    passages and the relief take the flow together, Q = k sqrt(p - p_T) + G_r (p - p_main),
    solved by hand; the main relief's line takes most of the pump's energy."""
    model, h = _open_centre(edited_params, 0.5)
    rho, cd = h["oil"]["density"]["value"], h["valves"]["discharge_coefficient"]["value"]
    q, tank = _pump_by_hand(h), h["tank_pressure"]["value"] * 1e6
    k = cd * 0.5e-6 / 2 * math.sqrt(2 / rho)
    relief = model.params.relief_pressure
    assert (q / k) ** 2 > 10 * relief  # without the relief
    gradient = h["reliefs"]["gradient"]["value"] / 60_000 / 1e6  # (L/min)/MPa to SI
    p = np.roots([gradient, k, -gradient * (relief - tank) - q]).max() ** 2 + tank
    sim = _idle(model)
    np.testing.assert_allclose(sim.column("pump_pressure")[-50:], p, rtol=1e-3)
    last = ledger(sim, 1.0, len(sim.column("t")) - 101, -1)
    assert last.lines["main relief"] > 0.9 * last.shaft


def test_an_open_centre_machine_tracks_the_move_and_its_ledger_closes(edited_params, move_run):
    """The move on open-centre valves: the ledger closes with its bypass and pump-line lines,
    the pump delivers its whole flow, and point 3 follows within twice the load-sensing
    machine's error after 1 s (the same pump flow limits both; without compensators the
    flow goes to the lightest load)."""
    model, _ = _open_centre(edited_params, 50.0)
    sim = hydraulic_simulation(model, 1e-3, 3.0)
    book = ledger(sim, circuit_of(model.params).pump_efficiency)
    assert abs(book.closure) < 5e-3 and book.lines["open-centre bypass"] > 0
    np.testing.assert_allclose(sim.column("pump_flow"), circuit_of(model.params).pump_flow)
    late = sim.column("t") >= 1.0
    assert sim.column("error")[late].max() < 2 * move_run[1].column("error")[late].max()


def test_a_saturated_pump_slows_the_motion_and_says_so(move_run, edited_params):
    model, sim = move_run
    assert sim.column("pump_saturated").mean() > 0.5  # the paper's move needs more than 40 L/min
    assert sim.column("pump_flow").max() <= circuit_of(model.params).pump_flow * (1 + 1e-9)

    def big_pump(raw):
        raw["hydraulics"]["pump"]["displacement"]["value"] = 200.0

    bigger = hydraulic_simulation(excavator.load_model(edited_params(big_pump)), 1e-3, 3.0)
    late = sim.column("t") >= 1.0
    assert bigger.column("pump_saturated").mean() < 0.05
    assert sim.column("error")[late].max() > 1.3 * bigger.column("error")[late].max()


@pytest.mark.slow  # about 40 s: the half-step run
def test_halving_the_step_changes_the_peak_pressures_little(move_run, fine_run):
    """The integration step halved, the controller's step kept: every chamber's peak
    pressure over the move, the jolt of starting at rest under a moving reference included,
    moves by under 0.1 % (the issue's goal; 0.07 % at most measured, in the jolt)."""
    _, sim = move_run
    for name in ("pA", "pB"):
        coarse, fine = sim.sides(name), fine_run.sides(name)
        np.testing.assert_allclose(fine.max(axis=0), coarse.max(axis=0), rtol=1e-3)


def _ideal(edited_params, beta):
    """The paper's machine with no friction or leakage, a pump of unlimited flow in effect,
    valves three times as large (the stick alone needs 62 L/min at the paper's speed) and
    near zero-lapped (an overlap of 1 %, which the spool crosses in 0.3 ms where the rod
    reverses), and the bulk modulus ``beta`` (MPa)."""

    def edit(raw):
        h = raw["hydraulics"]
        for key in ("coulomb", "coulomb_per_pressure", "viscous", "leakage"):
            h["seals"][key]["value"] = 1e-9
        h["seals"]["breakaway"]["value"] = 1.0
        h["pump"]["displacement"]["value"] = 1000.0
        h["oil"]["bulk_modulus"]["value"] = beta
        h["valves"]["overlap"]["value"] = 0.01
        for name in ("swing", "boom", "stick", "bucket"):
            for edge in ("P_A", "B_T", "P_B", "A_T"):
                h["valves"][name][edge]["value"] *= 3

    return excavator.load_model(edited_params(edit))


@pytest.mark.slow  # about 70 s: four bulk moduli
def test_with_stiffer_oil_the_run_converges_to_the_force_driven_one(edited_params):
    """Friction off and flow unlimited: as beta grows from 1.5 to 10 GPa, the hydraulic run
    of the move, from rest on its path, comes ever closer to the force-driven simulation
    (computed torque, its step as fine) and its cylinder forces to the inverse-dynamics forces
    of ``excavator forces``, within 1 % of each cylinder's peak from 1 s on at 6 and 10 GPa.
    The control step shrinks as 1/beta: a sampled loop must outpace the oil, whose natural
    frequency grows as sqrt(beta)."""
    worst, drift = [], []
    for beta, dt in ((1500.0, 4e-4), (6000.0, 1e-4), (10000.0, 6e-5)):
        model = _ideal(edited_params, beta)
        steps = round(3.0 / dt)
        sim = hydraulic_simulation(model, dt, 3.0)
        reference = move_reference(model.params, dt, steps)
        ideal = simulate(
            model,
            ComputedTorque(model),
            reference,
            reference.q[0],
            np.zeros(4),
            steps,
        )
        tau = pin_rnea(model, reference)
        _, dl_dq = excavator.hydraulics.cylinder_lengths(model.params, reference.q)
        expected = tau / dl_dq
        late = sim.column("t") >= 1.0
        error = np.abs(sim.sides("force") - expected)[late].max(axis=0)
        worst.append(error / np.abs(expected).max(axis=0))
        drift.append(np.abs(sim.sides("q") - ideal.q)[late].max())
    assert (worst[1] < 0.01).all() and (worst[2] < 0.01).all()
    assert worst[2].max() < worst[1].max() < worst[0].max()
    assert drift[2] < drift[1] < drift[0]


def pin_rnea(model, reference):
    """Joint torques (N m) of the reference by Pinocchio's RNEA, sample by sample."""
    return np.array(
        [
            pin.rnea(model.model, model.data, q, qd, qdd)
            for q, qd, qdd in zip(reference.q, reference.qd, reference.qdd, strict=True)
        ]
    )


def test_compiled_and_uncompiled_agree():
    model = excavator.load_model()
    compiled = hydraulic_simulation(model, 1e-3, 0.05)
    plain = hydraulic_simulation(model, 1e-3, 0.05, compiled=False)
    np.testing.assert_allclose(plain.table, compiled.table, rtol=1e-9, atol=1e-6)


def test_simulate_hydraulic_and_energy_commands(capsys, tmp_path):
    assert (
        main(["simulate", "--actuation", "hydraulic", "--duration", "0.2", "--format", "csv"]) == 0
    )
    out = capsys.readouterr().out.splitlines()
    assert out[0].split(",") == list(HYDRAULIC_COLUMNS) and len(out) == 202
    assert main(["energy", "--duration", "6", "--format", "json"]) == 0
    book = json.loads(capsys.readouterr().out)
    assert sum(book["lines_J"].values()) == pytest.approx(book["shaft_J"], rel=1e-9)
    cycles = book["cycles"]  # two whole cycles of the 3 s move, which add up to the run
    assert len(cycles) == 2 and sum(c["shaft_J"] for c in cycles) == pytest.approx(book["shaft_J"])
    assert cycles[1]["shaft_J"] == pytest.approx(cycles[0]["shaft_J"], rel=0.1)  # it repeats
    spool = tmp_path / "spool.csv"
    spool.write_text("t,u1,u2,u3,u4\n0,0,0.5,0,0\n0.2,0,0.5,0,0\n")
    assert (
        main(
            [
                "simulate",
                "--actuation",
                "hydraulic",
                "--spool",
                str(spool),
                "--duration",
                "0.2",
                "--format",
                "json",
            ]
        )
        == 0
    )
    rows = json.loads(capsys.readouterr().out)
    assert rows[-1]["qd2"] > 0.05  # the boom rises on its open valve


def _slow_trajectory(folder):
    """A joint-form trajectory file: from the move's start, the boom, stick and bucket each
    turn 0.1 rad in 1 s on a cosine ramp, sampled every 1 ms; and its angles."""
    t = np.arange(1001) * 1e-3
    q0 = move_reference(excavator.load_model().params, 1e-3, 1).q[0]
    q = q0 + np.outer((1 - np.cos(np.pi * t)) / 2, [0.0, 0.1, -0.1, 0.1])
    path = folder / "slow.csv"
    rows = [
        "t,q1,q2,q3,q4",
        *(",".join(f"{v:.12g}" for v in (ti, *qi)) for ti, qi in zip(t, q, strict=True)),
    ]
    path.write_text("\n".join(rows) + "\n")
    return path, q


def test_simulate_hydraulic_tracks_a_trajectory_file(tmp_path, capsys):
    """--trajectory: a slow move that the pump can feed is tracked over the file's whole
    second, its joints within 5 mrad of the file's after 0.2 s (2.7 mrad measured, the bucket
    lagging on its seals' friction: the controller has no integral action)."""
    path, q = _slow_trajectory(tmp_path)
    args = ["simulate", "--actuation", "hydraulic", "--trajectory", str(path), "--format", "csv"]
    assert main(args) == 0
    out = capsys.readouterr().out.splitlines()
    header = out[0].split(",")
    table = np.array([[float(v) for v in line.split(",")] for line in out[1:]])
    assert len(table) == len(q) and table[-1, header.index("t")] == pytest.approx(1.0)
    angles = table[:, [header.index(f"q{k}") for k in range(1, 5)]]
    assert np.abs(angles - q)[200:].max() < 5e-3


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["simulate", "--spool", "x.csv"], "--spool needs --actuation hydraulic"),
        (["simulate", "--actuation", "hydraulic", "--batch", "2"], "--batch needs --actuation"),
        (["simulate", "--actuation", "hydraulic", "--spool", "BAD"], "header must be t,u1"),
        (["simulate", "--actuation", "hydraulic", "--spool", "RANGE"], "out of range (-1 to 1)"),
        (["energy", "--params", "NOHYD"], "hydraulics: missing section"),
        (["energy", "--params", "MIXED"], "hydraulics.valves.*.P_T: must be 0 for every valve"),
        (["simulate", "--trajectory", "TRAJ"], "--trajectory needs --actuation hydraulic"),
        (
            ["simulate", "--actuation", "hydraulic", "--trajectory", "TRAJ", "--dt", "2e-3"],
            "sampled every 2 ms",
        ),
    ],
)
def test_bad_hydraulic_input_gets_one_line(capsys, tmp_path, edited_params, args, message):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,a\n0,1\n")
    out_of_range = tmp_path / "range.csv"
    out_of_range.write_text("t,u1,u2,u3,u4\n0,0,2,0,0\n1,0,0,0,0\n")
    no_hydraulics = edited_params(lambda raw: raw.pop("hydraulics"))
    swap = {"BAD": str(bad), "RANGE": str(out_of_range), "NOHYD": str(no_hydraulics)}
    swap["TRAJ"] = str(_slow_trajectory(tmp_path)[0])
    if "MIXED" in args:  # one valve open-centre, the others closed
        swap["MIXED"] = str(
            edited_params(lambda raw: raw["hydraulics"]["valves"]["boom"]["P_T"].update(value=5))
        )
    assert main([swap.get(a, a) for a in args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_the_playback_page_can_colour_the_barrels_by_pressure(tmp_path, capsys, move_run):
    """--colour pressure: the page says so, and each barrel's colour is red where its cap
    side's pressure is the higher, blue where the rod side's is, by the relief's share."""
    from excavator.viewer.scene import PULL_COLOUR, PUSH_COLOUR, pressure_colours

    page = tmp_path / "move.html"
    args = ["simulate", "--actuation", "hydraulic", "--duration", "0.3"]
    assert main([*args, "--html", str(page), "--colour", "pressure"]) == 0
    assert "chamber pressure" in page.read_text(encoding="utf-8")
    p_a, p_b = np.array([[21e6, 0.0, 0, 0]]), np.array([[0.0, 10.5e6, 0, 0]])
    colours = pressure_colours(p_a, p_b, 21e6)
    np.testing.assert_allclose(colours[0, 0], PUSH_COLOUR)
    grey = pressure_colours(np.zeros((1, 4)), np.zeros((1, 4)), 21e6)[0, 2]
    np.testing.assert_allclose(colours[0, 1], grey + 0.5 * (PULL_COLOUR - grey))
    assert main(["simulate", "--colour", "pressure"]) == 2
    assert "--colour pressure needs --actuation hydraulic" in capsys.readouterr().err


def test_plot_draws_the_pressures_and_spools(tmp_path):
    pytest.importorskip("matplotlib")
    assert main(["plot", "--actuation", "hydraulic", "--output", str(tmp_path)]) == 0
    for name in ("hydraulic_pressures.png", "hydraulic_spools.png"):
        assert (tmp_path / name).stat().st_size > 10_000


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 9), st.integers(0, 3))
def test_structured_solve_is_numpys_solve(seed, size, then):
    """Random sparse systems whose diagonal is full (as I - gamma h J's), with or without a
    second block: the structured solve (a diagonal block eliminated, then ``then``, each by
    its Schur complement, Householder QR) gives numpy's x."""
    rng = np.random.default_rng(seed)
    pattern = (rng.random((size, size)) < 0.3) | np.eye(size, dtype=bool)
    values = np.where(pattern, rng.normal(size=(size, size)), 0.0) + 3 * np.eye(size)
    symbol = ca.SX.sym("m", ca.Sparsity.triplet(size, size, *map(list, np.nonzero(pattern))))
    rhs = ca.SX.sym("b", size)
    second = tuple(int(i) for i in rng.choice(size, min(then, size), replace=False))
    solve = ca.Function("s", [symbol, rhs], [structured_solve(symbol, second)(rhs)])
    b = rng.normal(size=size)
    x = np.asarray(solve(ca.project(ca.DM(values), symbol.sparsity()), b)).ravel()
    assert np.allclose(values @ x, b, atol=1e-9)
    assert np.allclose(x, np.linalg.solve(values, b), atol=1e-9)


def test_householder_qr_is_orthogonal_and_triangular():
    """Q^T applied to the identity is orthogonal, and Q R gives the matrix back."""
    a = np.random.default_rng(3).normal(size=(7, 7))
    m, b = ca.SX.sym("m", 7, 7), ca.SX.sym("b", 7)
    reflect, r = householder(m)
    qt = np.column_stack(
        [np.asarray(ca.Function("q", [m, b], [reflect(b)])(a, e)).ravel() for e in np.eye(7)]
    )
    upper = np.asarray(ca.Function("r", [m], [r])(a))
    assert np.allclose(qt @ qt.T, np.eye(7), atol=1e-12) and np.allclose(np.tril(upper, -1), 0)
    assert np.allclose(qt.T @ upper, a, atol=1e-12)
