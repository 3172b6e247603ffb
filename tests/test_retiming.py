"""``excavator retime``: the fastest timing of a path within the actuators' limits, checked
from the written file with the package's own force computation (``forces --trajectory``),
against the best uniform slowing of the move found here by bisection, and on the hydraulic
circuit's simulation."""

from __future__ import annotations

import io
from pathlib import Path

import hypothesis.strategies as st
import numpy as np
import pytest
from hypothesis import given
from hypothesis.extra.numpy import arrays

pytest.importorskip("toppra")

from scipy.spatial import cKDTree

import excavator
from excavator.analysis.actuation import hydraulic_simulation
from excavator.analysis.operation import analyse
from excavator.analysis.retiming import Limits, move_joint_path, retime
from excavator.analysis.simulation import move_reference
from excavator.cli import main
from excavator.cli.common import joint_reference
from excavator.electric.drive import drive_of
from excavator.hydraulics.circuit import circuit_of
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.hydraulics.forces import areas, relief_force_limits
from excavator.kinematics.frames import link_poses

MARGIN = 0.9


def _table(text: str) -> dict[str, np.ndarray]:
    header, *_ = text.splitlines()
    data = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, k] for k, name in enumerate(header.split(","))}


def _columns(table: dict[str, np.ndarray], name: str) -> np.ndarray:
    return np.column_stack([table[f"{name}{k}"] for k in range(1, 5)])


def _use(params, q, qd, force, pump=None):
    """Each limit's largest share of its undrated value, computed here: relief forces,
    the valves' rod speeds and the pump's flow."""
    low, high = relief_force_limits(params)
    cap, annulus = areas(params)
    circuit = circuit_of(params)
    _, dl_dq = cylinder_lengths(params, q)
    rate = dl_dq * qd
    inflow = np.where(rate >= 0, cap, annulus) * np.abs(rate)
    return {
        "relief": float(np.max(np.maximum(force / high, force / low))),
        "rod speed": float(np.max(inflow / circuit.rated_flow())),
        "pump": float(inflow.sum(axis=1).max() / (pump or circuit.pump_flow)),
    }


@pytest.fixture(scope="module")
def retimed(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("retime") / "retimed.csv"
    assert main(["retime", "--output", str(path)]) == 0
    return path


def test_the_retimed_move_keeps_every_limit_in_forces_own_computation(retimed, capsys, params):
    capsys.readouterr()
    assert main(["forces", "--trajectory", str(retimed), "--format", "csv"]) == 0
    table = _table(capsys.readouterr().out)
    q, qd, force = (_columns(table, n) for n in ("q", "qd", "force"))
    use = _use(params, q, qd, force)
    for limit, value in use.items():
        assert value <= MARGIN * 1.001, limit
    assert max(use.values()) > MARGIN * 0.99  # and some limit binds


def test_the_file_rates_are_used_not_re_splined(retimed, capsys):
    capsys.readouterr()
    main(["forces", "--trajectory", str(retimed), "--format", "csv"])
    out = _table(capsys.readouterr().out)
    given = _table(retimed.read_text())
    for name in ("qd", "qdd"):
        np.testing.assert_allclose(_columns(out, name), _columns(given, name), rtol=1e-6, atol=1e-8)


def _uniform_ok(params, model, period: float) -> bool:
    ref = move_reference(params, 1e-3, round(period / 1e-3), 0, period)
    op = analyse(model, np.zeros(len(ref.q)), ref.q, ref.qd, ref.qdd)
    return max(_use(params, ref.q, ref.qd, op.force).values()) <= MARGIN


def test_the_retimed_move_is_no_slower_than_the_best_uniform_slowing(retimed, loaded, params):
    low, high = 3.0, 20.0
    assert _uniform_ok(params, loaded, high) and not _uniform_ok(params, loaded, low)
    while high - low > 1e-3:
        middle = (low + high) / 2
        low, high = (low, middle) if _uniform_ok(params, loaded, middle) else (middle, high)
    t = _table(retimed.read_text())["t"]
    assert t[-1] <= high + 1e-3


def test_the_retimed_move_sped_up_by_two_percent_breaks_a_limit(retimed, loaded, params):
    given = _table(retimed.read_text())
    q, qd, qdd = (_columns(given, n) for n in ("q", "qd", "qdd"))
    op = analyse(loaded, given["t"], q, 1.02 * qd, 1.02**2 * qdd)
    assert max(_use(params, q, 1.02 * qd, op.force).values()) > MARGIN


def test_the_circuit_follows_the_retimed_move(retimed, loaded, params):
    reference = joint_reference(loaded, retimed)
    sim = hydraulic_simulation(loaded, 1e-3, (len(reference.q) - 1) * 1e-3, reference=reference)
    point3 = link_poses(params, sim.run.states[:, :4])["bucket"][1]
    path = move_joint_path(loaded).evaluate(np.linspace(0.0, 3.0, 30001))[0]
    distance, _ = cKDTree(link_poses(params, path)["bucket"][1]).query(point3)
    after = sim.column("t") >= 1.0
    assert distance[after].max() <= 0.010
    assert sim.column("pump_saturated").mean() <= 0.05


def test_a_bigger_pump_buys_time_until_the_valves_bind(loaded):
    path = move_joint_path(loaded)
    shipped = retime(loaded, path, Limits(), 601)
    doubled = retime(loaded, path, Limits(pump_flow=2 * circuit_of(loaded.params).pump_flow), 601)
    assert doubled.duration < shipped.duration
    assert any(name.startswith("rod speed") for name, *_ in doubled.binding()[:1])


def test_electric_motors_keep_their_torque_and_speed(tmp_path):
    from excavator.analysis.electric import rod_state
    from excavator.machine.catalogue import machine_file

    out = tmp_path / "exact.csv"
    assert main(["retime", "--machine", "exact", "--actuation", "electric", "--grid", "3001",
                 "--output", str(out)]) == 0  # fmt: skip
    params = excavator.load_parameters(machine_file("exact"))
    model = excavator.load_model(params, 0.0)
    drive = drive_of(params)
    given = _table(out.read_text())
    q, qd, qdd = (_columns(given, n) for n in ("q", "qd", "qdd"))
    op = analyse(model, given["t"], q, qd, qdd)
    jacobian, curvature = rod_state(model, q)
    rod = jacobian * qdd + curvature * qd**2
    torque = drive.shaft_torque(op.force, jacobian * qd) + drive.rotor_inertia * drive.ratio * rod
    bound = drive.limit("peak", np.linspace(0, drive.max_speed, 257)).min()
    moving = np.isfinite(drive.ratio)
    assert np.abs(torque[:, moving]).max() <= MARGIN * bound * 1.01
    speed = np.abs(drive.speed(jacobian * qd))[:, moving]
    assert speed.max() <= MARGIN * drive.max_speed * 1.001


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--margin", "0"], "(0, 1]"),
        (["--margin", "1.5"], "(0, 1]"),
        (["--grid", "200000"], "--grid"),
        (["--pump-flow", "-3"], "--pump-flow"),
        (["--pump-flow", "80", "--actuation", "electric"], "--pump-flow"),
    ],
)
def test_bad_options_get_one_line(argv, message, capsys):
    assert main(["retime", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


def test_a_path_outside_the_limits_and_rates_of_another_motion_get_one_line(tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert main(["retime", "--grid", "101", "--output", str(out)]) == 0
    lines = out.read_text().splitlines()
    header, rows = lines[0], [r.split(",") for r in lines[1:]]
    wrong = [[r[0], *r[1:5], *(str(2 * float(v)) for v in r[5:9]), *r[9:]] for r in rows]
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join([header, *(",".join(r) for r in wrong)]) + "\n")
    capsys.readouterr()
    assert main(["retime", "--trajectory", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "does not match the positions" in err and len(err.splitlines()) == 1
    outside = tmp_path / "outside.csv"
    outside.write_text("t,q1,q2,q3,q4\n" + "".join(f"{t},0,0,-1,{-3.5 + t}\n" for t in range(5)))
    assert main(["retime", "--trajectory", str(outside)]) == 2
    err = capsys.readouterr().err.strip()
    assert "outside its limits" in err and len(err.splitlines()) == 1
    half = tmp_path / "half.csv"
    half.write_text("t,q1,q2,q3,q4,qd1,qd2,qd3,qd4\n" + "0,0,0,-1,-1,0,0,0,0\n" * 4)
    assert main(["forces", "--trajectory", str(half)]) == 2
    assert "qdd1..qdd4" in capsys.readouterr().err


def test_a_missing_toppra_is_one_line(monkeypatch, capsys):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "toppra" else real(name, *a)
    )
    assert main(["retime"]) == 2
    assert "[plan]" in capsys.readouterr().err


@given(
    arrays(float, st.integers(5, 200), elements=st.floats(0.0, 1e3)),
    st.integers(1, 20).map(lambda k: 2 * k + 1),
)
def test_an_opening_never_rises_above_its_bound_and_is_idempotent(x, width):
    from excavator.analysis.retiming import opened

    once = opened(x, width)
    assert (once <= x).all()
    np.testing.assert_array_equal(opened(once, width), once)


def test_the_command_lines_caps_are_the_planners_own():
    from excavator.analysis import optimal, retiming
    from excavator.cli import planning

    assert planning.MAX_GRID == retiming.MAX_GRID
    assert planning.MAX_INTERVALS == optimal.MAX_INTERVALS


def test_the_plot_of_a_retiming_is_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    plot = tmp_path / "limits.png"
    argv = ["retime", "--grid", "301", "--output", str(tmp_path / "r.csv"), "--plot", str(plot)]
    assert main(argv) == 0
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
