"""Electric actuation against hand calculations, the force-driven simulation, Pinocchio's
energy and the motors' ratings.

The eXact machine's actuators are published (GitHub xuexianlim/eXactMPC,
Python/excavatorModel.py at commit 335d372c): motor speed 2444.16 rad/s per m/s of rod, an
efficiency of 0.64, and its motor's torque limits. The numbers are written here from there.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from excavator.analysis.electric import ElectricController, electric_pieces
from excavator.analysis.simulation import ComputedTorque, Reference, move_reference, simulate_pieces
from excavator.cli import main
from excavator.dynamics.algorithms import gravity_torques
from excavator.dynamics.model import load_model
from excavator.electric.drive import OVERSPEED, drive_of
from excavator.electric.power import battery_of
from excavator.electric.thermal import RATED_MINUTES, rise, thermal_of
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.io.electric import ElectricTotals, closure
from excavator.machine.catalogue import machine_file
from excavator.machine.parameters import load_parameters

RATIO = 2444.16  # rad/s of motor per m/s of rod
ETA = 0.64
S1, S2_60, S2_30 = 19.9091, 25.0769, 30.9119  # N m at standstill


@pytest.fixture(scope="module")
def exact():
    params = load_parameters(machine_file("exact"))
    return params, load_model(params, 0.0), drive_of(params)


def _slow(params, factor: float, dt: float = 1e-3, seconds: float = 3.0) -> Reference:
    """The machine's move slowed ``factor`` times: q(t / factor), its rates scaled."""
    steps = round(seconds * factor / dt)
    fast = move_reference(params, dt / factor, steps)
    return Reference(dt, fast.q, fast.qd / factor, fast.qdd / factor**2)


def _run(params, model, drive, reference, steps, battery=None, chunk=None):
    x0 = np.concatenate([reference.q[0], reference.qd[0]])
    controller = ElectricController(model, drive)
    pieces = electric_pieces(
        model,
        controller,
        battery or battery_of(params),
        reference.piece,
        x0,
        steps,
        chunk=chunk or steps + 1,
    )
    return list(pieces)


def test_holding_a_load_takes_f_lead_over_2_pi_eta(exact):
    """eXact's own rule, motor torque = joint torque / (2444.16 dl/dq 0.64), at rest."""
    params, model, drive = exact
    rng = np.random.default_rng(1)
    q = np.column_stack(
        [np.zeros(6), rng.uniform(params.lower_limits[1:], params.upper_limits[1:], (6, 3))]
    )
    tau = gravity_torques(model, q)
    _, dl_dq = cylinder_lengths(params, q)
    controller = ElectricController(model, drive)
    for i in range(len(q)):
        torque, _ = controller.torques(q[i], np.zeros(4), (q[i], np.zeros(4), np.zeros(4)))
        expected = tau[i, 1:] / (RATIO * dl_dq[i, 1:] * ETA)
        assert torque[1:] == pytest.approx(expected, rel=1e-9)


def test_lowering_a_load_the_screw_is_driven_back():
    """Driven back (F v < 0), the motor feels F lead eta_b / (2 pi)."""
    params = load_parameters(machine_file("exact"))
    drive = drive_of(params)
    force, rate = np.array([np.nan, 20e3, -5e3, 3e3]), np.array([np.nan, -0.05, 0.02, -0.01])
    torque = drive.shaft_torque(force, rate)
    assert torque[1:] == pytest.approx(force[1:] * ETA / RATIO, rel=1e-6)  # lead = 2 pi / ratio


def test_the_rotor_adds_j_times_ratio_squared_times_the_rod_acceleration(exact):
    """On one joint: the torque with a rotor minus without, times 2 pi / lead, is J (2 pi /
    lead)^2 xdd, xdd the rod's acceleration by finite differences of its length in time."""
    params, model, drive = exact
    bare = dataclasses.replace(drive, rotor_inertia=0.0)
    q = np.array([0.0, 0.3, -1.5, -1.0])
    qd, qdd = np.array([0.0, 0.2, -0.3, 0.4]), np.array([0.0, 0.5, 1.0, -2.0])
    reference = (q, qd, qdd)
    with_rotor, _ = ElectricController(model, drive, 0, 0).torques(q, qd, reference)
    without, _ = ElectricController(model, bare, 0, 0).torques(q, qd, reference)
    h = 1e-4
    times = np.array([-h, 0.0, h])[:, None]
    length, _ = cylinder_lengths(params, q + qd * times + qdd * times**2 / 2)
    xdd = (length[0] - 2 * length[1] + length[2]) / h**2
    added = (with_rotor - without) * drive.ratio
    expected = drive.rotor_inertia * drive.ratio**2 * xdd
    assert added[3] == pytest.approx(expected[3], rel=1e-5)
    assert drive.reflected_mass[3] == pytest.approx(1e-3 * RATIO**2, rel=1e-5)


def test_ideal_motors_are_the_force_driven_simulation(exact):
    params, model, drive = exact
    ideal = dataclasses.replace(
        drive,
        efficiency=1.0,
        back_efficiency=1.0,
        rotor_inertia=0.0,
        max_speed=1e9,
        duties={**drive.duties, "peak": np.array([1e12])},
    )
    steps = 3000
    reference = move_reference(params, 1e-3, steps)
    (electric,) = _run(params, model, ideal, reference, steps)
    (forced,) = simulate_pieces(
        model,
        ComputedTorque(model, 900.0, 60.0),  # the electric controller's gains
        reference.piece,
        reference.q[0],
        reference.qd[0],
        steps,
        chunk=steps + 1,
    )
    assert np.abs(electric.q - forced.q).max() < 1e-9


@pytest.fixture(scope="module")
def slow_run(exact):
    """The eXact machine's move, three times slower (9 s): inside every limit. In pieces of
    4000 samples, so that the ledger is gathered across them."""
    params, model, drive = exact
    reference = _slow(params, 3.0)
    steps = len(reference.q) - 1
    return reference, _run(params, model, drive, reference, steps, chunk=4000)


def _joined(pieces, name):
    return np.concatenate([getattr(p, name) for p in pieces])


def test_a_motion_inside_every_limit_tracks_within_a_millimetre(slow_run):
    _, pieces = slow_run
    assert not any(p.limited.any() or p.overspeed.any() for p in pieces)
    t, error = _joined(pieces, "t"), _joined(pieces, "error")
    assert error[t >= 1.0].max() < 1e-3


def _energy(model, q, qd):
    """The arm's kinetic plus potential energy (J), by Pinocchio."""
    pin.computeKineticEnergy(model.model, model.data, q, qd)
    pin.computePotentialEnergy(model.model, model.data, q)
    return model.data.kinetic_energy + model.data.potential_energy


def test_the_ledger_closes_and_the_arms_work_is_pinocchios_energy(exact, slow_run):
    params, model, drive = exact
    _, pieces = slow_run
    totals = ElectricTotals(params, drive, 1e-3)
    for piece in pieces:
        totals.add(piece)
    for book in [totals.whole(), *totals.cycles.values()]:
        assert closure(book) < 5e-3
    t, q, qd = (_joined(pieces, name) for name in ("t", "q", "qd"))
    speed = _joined(pieces, "speed")
    for k in range(3):  # each 3 s cycle
        first, last = np.flatnonzero((t >= 3 * k - 1e-9) & (t <= 3 * (k + 1) + 1e-9))[[0, -1]]
        change = _energy(model, q[last], qd[last]) - _energy(model, q[first], qd[first])
        book = totals.cycles[k]
        lifted = max(abs(change), 0.01 * abs(book["battery"]))
        assert book["arm"] == pytest.approx(change, abs=0.01 * lifted), k
        kinetic = 0.5 * drive.rotor_inertia * np.nansum(speed[[first, last]] ** 2, axis=1)
        assert book["rotors"] == pytest.approx(kinetic[1] - kinetic[0], abs=0.01 * lifted), k
    assert totals.whole()["battery"] > totals.whole()["arm"]


def test_braking_into_a_resistor_never_charges_the_battery(exact):
    params, model, drive = exact
    battery = dataclasses.replace(battery_of(params), braking="resistor")
    reference = _slow(params, 3.0, seconds=1.0)
    (piece,) = _run(params, model, drive, reference, len(reference.q) - 1, battery)
    assert np.all(np.diff(piece.soc) <= 0) and piece.flows.burnt.max() > 0
    regen = _run(params, model, drive, reference, len(reference.q) - 1)[0]
    assert regen.soc[-1] > piece.soc[-1]  # what the resistor burnt, regeneration kept


def test_a_motion_too_fast_for_the_motors_is_limited_flagged_and_held_to_their_speed(exact):
    params, model, drive = exact
    reference = move_reference(params, 1e-3, 1500)  # the 3 s move: the stick's too fast
    (piece,) = _run(params, model, drive, reference, 1500)
    assert piece.limited[:, 2].any() and piece.overspeed[:, 2].any()
    late = piece.t >= 0.5
    assert np.abs(piece.speed[late, 2]).max() <= (1 + 2 * OVERSPEED) * drive.max_speed
    assert piece.error.max() > 0.05  # it falls behind its path
    low, high = drive.torque_bounds(piece.speed)
    assert np.all(piece.torque[:, 1:] <= high[:, 1:] + 1e-9)
    assert np.all(piece.torque[:, 1:] >= low[:, 1:] - 1e-9)


def test_one_time_constant_reproduces_both_s2_ratings_within_5_percent(exact):
    params, _, drive = exact
    thermal = thermal_of(params, drive)
    assert 55 * 60 < thermal.tau < 61 * 60  # between the two ratings' own 56 and 60 min
    dt, steps = 10.0, 1200  # 200 min
    for duty, torque in (("S2_60", S2_60), ("S2_30", S2_30)):
        share = np.full((steps, 4), (torque / S1) ** 2)
        temperatures = rise(thermal, share, dt, np.full(4, thermal.ambient))[:, 1]
        reached = (int(np.argmax(temperatures >= thermal.limit)) + 1) * dt / 60
        assert reached == pytest.approx(RATED_MINUTES[duty], rel=0.05), duty
        assert thermal.reproduced[duty] == pytest.approx(reached, abs=dt / 60)
    steady = rise(thermal, np.full((steps * 3, 4), 1.0), dt, np.full(4, thermal.ambient))
    assert steady.max() < thermal.limit  # S1 for 10 h never passes it


def _exact_edited(tmp_path, old, new):
    text = machine_file("exact").read_text(encoding="utf-8")
    assert old in text, old
    path = tmp_path / "edited.yaml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("peak: {value: [60.2614,", "peak: {value: [10.2614,", "duties' torques at standstill"),
        ("[19.9091, -0.0147", "[19.9091, 'x'", "electric.motor.S1.value[1]: must be a number"),
        (
            "peak: {value: [60.2614, -0.05787",
            "peak: {value: [60.2614, -0.5787",
            "electric.motor.peak: reaches zero",
        ),
        (
            "efficiency: {value: 0.97",
            "efficiency: {value: 1.2",
            "electric.inverter.efficiency: must be in (0, 1]",
        ),
        (
            "voltage: {value: 48",
            "voltage: {value: 0",
            "electric.battery.voltage.value: must be positive",
        ),
        (
            "braking: regenerative",
            "braking: flywheel",
            "electric.braking: must be one of regenerative, resistor",
        ),
        (
            "limit: {value: 155",
            "limit: {value: 15",
            "electric.thermal: must have ambient <= start < limit",
        ),
        (
            "    lead: {value: 2.5706931245",
            "    lead: {value: -2.5",
            "lead.value: must be positive",
        ),
    ],
)
def test_bad_electric_sections_are_one_line(tmp_path, capsys, old, new, message):
    path = _exact_edited(tmp_path, old, new)
    assert main(["forces", "--params", str(path), "--samples", "3"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err


def test_electric_actuation_on_a_machine_without_it_is_one_line(capsys):
    for argv in (["simulate", "--actuation", "electric"], ["energy", "--actuation", "electric"]):
        assert main(argv) == 2
        out, err = capsys.readouterr()
        assert out == "" and err.count("\n") == 1 and "needs the electric section" in err, err


def test_simulate_electric_writes_its_columns(capsys):
    argv = ["simulate", "--actuation", "electric", "--machine", "exact", "--duration", "0.05"]
    assert main([*argv, "--format", "csv"]) == 0
    header, *rows = capsys.readouterr().out.splitlines()
    columns = header.split(",")
    for name in ("motor_speed2", "motor_torque3", "motor_power4", "battery_power", "battery_soc"):
        assert name in columns
    swing = [columns.index(c) for c in ("force1", "motor_speed1", "motor_torque1")]
    assert all(r.split(",")[i] == "" for r in rows for i in swing)  # a fixed swing has none
    assert len(rows) == 51


def test_energy_electric_prints_a_closing_ledger(capsys):
    argv = ["energy", "--actuation", "electric", "--machine", "exact", "--duration", "0.2"]
    assert main([*argv, "--format", "json"]) == 0
    import json

    ledger = json.loads(capsys.readouterr().out)
    assert ledger["closure"] < 5e-3 and ledger["run"]["battery"] > 0
    assert math.isfinite(ledger["hours_per_charge"])


def _electric_paper(tmp_path):
    """The paper's machine on eXact's motors (``excavator compare``'s sizing), as a file."""
    import yaml

    from excavator.analysis.comparison import electric_variant
    from excavator.machine.parameters import default_parameter_file

    raw = yaml.safe_load(default_parameter_file().read_text(encoding="utf-8"))
    exact = yaml.safe_load(machine_file("exact").read_text(encoding="utf-8"))
    variant = electric_variant(load_parameters(), load_parameters(machine_file("exact")))
    for name, cylinder in raw["cylinders"].items():
        for key in ("bore", "rod"):
            del cylinder[key]
        cylinder["kind"] = "electric"
        lead = float(1e3 * variant.cylinders[name]["lead"])
        cylinder["lead"] = {"value": lead, "unit": "mm/rev", "symbol": "p", "assumption": "sized"}
    for section in ("circuit", "hydraulics"):
        del raw[section]
    raw["electric"] = exact["electric"]
    path = tmp_path / "electric_paper.yaml"
    path.write_text(yaml.safe_dump(raw, allow_unicode=True), encoding="utf-8")
    return path


def test_the_engines_electric_step_is_the_numpy_paths(tmp_path):
    from excavator.analysis.electric import engine_electric_pieces

    params = load_parameters(_electric_paper(tmp_path))
    model, drive = load_model(params, "none"), drive_of(params)
    for period, steps in ((9.0, 1200), (3.0, 600)):  # within every limit; then at the limits
        reference = move_reference(params, 1e-3, steps, 0, period)
        x0 = np.concatenate([reference.q[0], reference.qd[0]])
        controller = ElectricController(model, drive)
        battery = battery_of(params)
        pieces = [
            list(engine_electric_pieces(model, controller, battery, reference.piece, x0, steps)),
            _run(params, model, drive, reference, steps, chunk=500),
        ]
        compiled, numpy_path = (
            {k: np.concatenate([getattr(p, k) for p in run]) for k in ("q", "torque", "soc")}
            for run in pieces
        )
        if period == 3.0:  # at the limits the torques chatter: rounding moves them
            assert np.abs(compiled["q"] - numpy_path["q"]).max() < 1e-6
            continue
        assert np.abs(compiled["q"] - numpy_path["q"]).max() < 1e-9
        assert compiled["torque"] == pytest.approx(numpy_path["torque"], abs=1e-6)
        assert compiled["soc"] == pytest.approx(numpy_path["soc"], abs=1e-12)


def test_simulate_electric_steps_on_the_engine_where_it_can(tmp_path, capsys):
    path = _electric_paper(tmp_path)
    argv = ["simulate", "--actuation", "electric", "--params", str(path), "--duration", "0.5"]
    assert main([*argv, "--format", "csv", "--payload", "none", "--perturb", "0"]) == 0
    header, *rows = capsys.readouterr().out.splitlines()
    last = dict(zip(header.split(","), rows[-1].split(","), strict=True))
    params = load_parameters(path)
    model, drive = load_model(params, "none"), drive_of(params)
    reference = move_reference(params, 1e-3, 500)
    (piece,) = _run(params, model, drive, reference, 500)
    assert float(last["q3"]) == pytest.approx(piece.q[-1, 2], abs=1e-9)
    assert float(last["motor_torque2"]) == pytest.approx(piece.torque[-1, 1], abs=1e-6)


@pytest.mark.slow  # about a minute: an hour of cycles at 1 ms on the engine
def test_an_hour_of_cycles_streams_in_bounded_memory(tmp_path):
    """3.6 million steps of 1 ms, the ledger per cycle: the process's peak memory is that of
    a run a hundred times shorter, give or take the pieces it streams."""
    import json
    import subprocess
    import sys

    path = _electric_paper(tmp_path)

    child = (
        "import resource, sys\n"
        "from excavator.cli import main\n"
        "status = main(sys.argv[1:])\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)\n"
        "sys.exit(status)\n"
    )

    def run(seconds: float) -> tuple[dict, float]:
        """The ledger of ``seconds`` of the move, and the process's peak memory (MB)."""
        argv = ["energy", "--actuation", "electric", "--params", str(path), "--period", "9"]
        argv += ["--duration", str(seconds), "--format", "json", "--payload", "none"]
        done = subprocess.run(
            [sys.executable, "-c", child, *argv], capture_output=True, text=True, check=True
        )
        return json.loads(done.stdout), int(done.stderr.split()[-1]) / 1024

    _, small = run(36.0)
    hour, large = run(3600.0)
    assert len(hour["cycles"]) == 400 and hour["closure"] < 5e-3
    assert large < small + 100, (small, large)  # MB: no growth with the steps
    per_cycle = [c["battery"] for c in hour["cycles"][1:]]
    assert max(per_cycle) - min(per_cycle) < 1e-3 * abs(np.mean(per_cycle))  # settled


def test_simulate_electric_starts_off_its_path_and_comes_back(capsys):
    argv = ["simulate", "--actuation", "electric", "--machine", "exact", "--period", "9"]
    assert main([*argv, "--duration", "1.5", "--format", "csv", "--perturb", "2"]) == 0
    header, *rows = capsys.readouterr().out.splitlines()
    error = [float(r.split(",")[header.split(",").index("error")]) for r in rows]
    assert error[0] > 0.02 and error[-1] < 1e-3  # 2 deg off at the start, back within 1 mm


def test_cycle_on_electric_actuators(tmp_path, capsys):
    path = str(_electric_paper(tmp_path))
    assert main(["cycle", "--actuation", "electric", "--params", path]) == 0
    out = capsys.readouterr().out
    assert "On electric actuators" in out and "battery energy [kJ]" in out
    assert "nan" not in out and "peak pressures swing —" in out  # no pressures: no cylinders
    rows = [line.split() for line in out.splitlines() if line.split()[:1] == ["drag"]]
    assert rows and float(rows[-1][1]) > 0  # the cut draws from the battery


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--format", "csv"], "--actuation electric prints a table"),
        (["--plot", "x.png"], "--plot draws pressures"),
    ],
)
def test_bad_electric_cycles_are_one_line(tmp_path, capsys, argv, message):
    path = str(_electric_paper(tmp_path))
    assert main(["cycle", "--actuation", "electric", "--params", path, *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err
    assert main(["cycle", "--actuation", "electric"]) == 2  # the paper's: hydraulic
    assert "needs the electric section" in capsys.readouterr().err
