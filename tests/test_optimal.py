"""``excavator optimise``: the optimal dig-to-dump motion keeps every limit on a fine
resampling (checked with Pinocchio's RNEA, not the optimiser's values), reaches the same
energy from different warm starts and grids, and the circuit tracks it to the dump pose."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("casadi")

import excavator
from excavator.analysis.operation import analyse
from excavator.analysis.optimal import Problem, Truck, dig_to_dump, motion_energy, solve
from excavator.cli import main
from excavator.hydraulics.circuit import circuit_of
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.hydraulics.forces import areas, relief_force_limits


@pytest.fixture(scope="module")
def problem(loaded):
    truck = Truck(2.2, 1.0, math.radians(45))
    return dig_to_dump(loaded, truck, objective="energy", duration=4.0, intervals=30)


@pytest.fixture(scope="module")
def cheapest(loaded, problem):
    return solve(loaded, problem)


def test_the_optimum_keeps_every_limit_between_its_nodes(loaded, problem, cheapest):
    params = loaded.params
    t, q, qd, qdd = cheapest.sample(problem.duration / (10 * problem.intervals))
    force = analyse(loaded, t, q, qd, qdd).force
    low, high = relief_force_limits(params)
    assert np.max(np.maximum(force / high, force / low)) <= 0.9 * 1.01
    _, dl_dq = cylinder_lengths(params, q)
    rate = dl_dq * qd
    cap, annulus = areas(params)
    inflow = np.where(rate >= 0, cap, annulus) * np.abs(rate)
    assert inflow.sum(axis=1).max() <= 0.9 * circuit_of(params).pump_flow * 1.01
    assert (q >= params.lower_limits - 1e-6).all() and (q <= params.upper_limits + 1e-6).all()
    points = excavator.kinematics.frames.link_poses(params, q)["bucket"][1]
    assert points[:, 1].min() >= problem.ground - 0.01 * abs(problem.ground)


def test_warm_starts_and_a_finer_grid_reach_the_same_energy(loaded, problem, cheapest):
    for warm in (2.0, 6.0):
        other = solve(loaded, problem, warm_duration=warm)
        assert other.energy == pytest.approx(cheapest.energy, rel=0.01)
    finer = solve(loaded, Problem(**{**problem.__dict__, "intervals": 60}))
    assert finer.energy == pytest.approx(cheapest.energy, rel=0.01)


def test_the_energy_is_the_quasi_static_rule_recomputed(loaded, problem, cheapest):
    cap, annulus = areas(loaded.params)
    circuit = circuit_of(loaded.params)
    q, qd, qdd = cheapest.ends()  # both ends of each interval, with its own acceleration
    force = analyse(loaded, np.zeros(len(q)), q, qd, qdd).force
    _, dl_dq = cylinder_lengths(loaded.params, q)
    rate = dl_dq * qd
    flow = (np.where(rate >= 0, cap, annulus) * np.abs(rate)).sum(axis=1)
    pressure = np.max(np.maximum(force / cap, -force / annulus), axis=1) + circuit.margin
    power = pressure * flow / circuit.pump_efficiency
    n, h = problem.intervals, problem.duration / problem.intervals
    by_hand = float(np.sum(h * (power[:n] + power[n:]) / 2))
    assert cheapest.energy == pytest.approx(by_hand, rel=1e-6)
    t, *fine = cheapest.sample(h / 20)  # the same energy, finely, within the grid's error
    assert motion_energy(loaded, problem, t, *fine) == pytest.approx(by_hand, rel=0.01)


def test_the_circuit_tracks_the_least_time_motion_to_the_dump_pose(tmp_path, capsys):
    out = tmp_path / "optimal.csv"
    assert main(["optimise", "--intervals", "20", "--output", str(out)]) == 0
    report = capsys.readouterr().out
    ends = float(report.split("point 3 ends ")[1].split(" mm")[0])
    assert ends <= 20.0
    assert main(["forces", "--trajectory", str(out), "--format", "csv"]) == 0


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--margin", "0"], "(0, 1]"),
        (["--intervals", "5000"], "--intervals"),
        (["--pareto", "50"], "--pareto"),
        (["--dig", "1.9,-5"], "below the ground"),
        (["--dig", "9,0"], "--dig"),
        (["--truck-distance", "8"], "dump pose"),
        (["--objective", "energy"], "--duration"),
        (["--machine", "exact", "--actuation", "electric"], "swing is fixed"),
        (["--intervals", "400", "--max-iter", "10000", "--time-budget", "60s"], "time budget"),
    ],
)
def test_bad_input_gets_one_line(argv, message, capsys):
    assert main(["optimise", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1, err


def test_pareto_energy_falls_as_the_duration_grows(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    plot = tmp_path / "pareto.png"
    argv = ["optimise", "--pareto", "3", "--intervals", "16", "--plot", str(plot)]
    assert main(argv) == 0
    rows = np.loadtxt(capsys.readouterr().out.splitlines()[1:], delimiter=",", ndmin=2)
    assert (np.diff(rows[:, 0]) > 0).all() and rows[1:, 1].max() <= rows[0, 1] * 1.01
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_return_trip_ends_at_the_dig_pose_empty(tmp_path, capsys, loaded, problem):
    out = tmp_path / "cycle.csv"
    assert main(["optimise", "--intervals", "16", "--return", "--output", str(out)]) == 0
    report = capsys.readouterr().out
    assert "back to dig" in report and "payload 0.0 kg" in report
    assert float(report.split("point 3 ends ")[1].split(" mm")[0]) <= 20.0
    rows = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_allclose(rows[-1, 1:5], problem.start, atol=1e-6)  # IPOPT's tolerance
    np.testing.assert_allclose(rows[-1, 5:9], 0.0, atol=1e-6)


def test_electric_motors_keep_their_torque_and_speed_along_the_optimum(tmp_path, capsys):
    from excavator.analysis.comparison import electric_variant
    from excavator.analysis.electric import rod_state
    from excavator.electric.drive import drive_of
    from excavator.machine.catalogue import machine_file

    out = tmp_path / "electric.csv"
    argv = ["optimise", "--actuation", "electric", "--intervals", "16", "--output", str(out)]
    assert main(argv) == 0
    assert "energy from the battery" in capsys.readouterr().out
    variant = electric_variant(
        excavator.load_parameters(), excavator.load_parameters(machine_file("exact"))
    )
    model = excavator.load_model(variant)
    drive = drive_of(variant)
    rows = np.loadtxt(out, delimiter=",", skiprows=1)
    t, q, qd, qdd = rows[:, 0], rows[:, 1:5], rows[:, 5:9], rows[:, 9:13]
    force = analyse(model, t, q, qd, qdd).force
    jacobian, curvature = rod_state(model, q)
    rod = jacobian * qdd + curvature * qd**2
    rotor = drive.rotor_inertia * drive.ratio * rod
    bound = 0.9 * drive.least_peak() * 1.01
    for factor in (drive.efficiency, 1 / drive.back_efficiency):  # either screw mode
        assert np.abs(force / (factor * drive.ratio) + rotor).max() <= bound
    assert np.abs(drive.speed(jacobian * qd)).max() <= 0.9 * drive.max_speed * 1.01
