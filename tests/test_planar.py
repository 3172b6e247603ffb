"""A link given by its pitch inertia alone (``pitch_inertia``): a motion at a fixed swing
depends on nothing else, and what swings, or is three-dimensional, is refused in one line."""

from __future__ import annotations

import copy
import csv
import io

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import excavator
from excavator.cli import main
from excavator.dynamics.algorithms import inverse_dynamics
from excavator.machine.parameters import load_parameters

RAW = yaml.safe_load(excavator.default_parameter_file().read_text(encoding="utf-8"))
MOVING = ("boom", "stick", "bucket")


def _write(path, raw):
    path.write_text(yaml.safe_dump(raw, sort_keys=False), encoding="utf-8")
    return path


def _planar(raw):
    """The paper's file with every link's inertia given by its pitch axis's (Izz) alone."""
    out = copy.deepcopy(raw)
    for link in out["links"].values():
        izz = link.pop("inertia")["value"][2]
        link["pitch_inertia"] = {"value": izz, "unit": "kg m^2", "symbol": "I_zz"}
    return out


def _symmetric(raw, xx, yy, xy):
    """The paper's file with each link symmetric about the mid-plane (Ixz = Iyz = 0), its
    other in-plane moments scaled: ``xx``, ``yy`` of Izz (kept physical), ``xy`` of them."""
    out = copy.deepcopy(raw)
    for link in out["links"].values():
        izz = link["inertia"]["value"][2]
        ixx, iyy = xx * izz, yy * izz
        link["inertia"]["value"] = [ixx, iyy, izz, xy * min(ixx, iyy), 0.0, 0.0]
    return out


@pytest.fixture(scope="module")
def planar_file(tmp_path_factory):
    return _write(tmp_path_factory.mktemp("planar") / "planar.yaml", _planar(RAW))


@settings(
    max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    xx=st.floats(0.6, 1.5),  # of Izz: with yy, a physical body (the triangle inequality)
    yy=st.floats(0.6, 1.5),
    xy=st.floats(-0.1, 0.1),
    swing=st.floats(-1.0, 1.0),
    seed=st.integers(0, 2**32 - 1),
)
def test_a_motion_at_a_fixed_swing_depends_on_the_pitch_inertia_alone(
    planar_file, tmp_path_factory, xx, yy, xy, swing, seed
):
    reference = _write(tmp_path_factory.mktemp("sym") / "sym.yaml", _symmetric(RAW, xx, yy, xy))
    params = load_parameters(reference)
    rng = np.random.default_rng(seed)
    q = rng.uniform(params.lower_limits, params.upper_limits, (20, 4))
    q[:, 0] = swing
    qd, qdd = rng.normal(size=(20, 4)), rng.normal(size=(20, 4))
    qd[:, 0] = qdd[:, 0] = 0.0
    torques = [
        inverse_dynamics(excavator.load_model(path, "sae"), q, qd, qdd)
        for path in (planar_file, reference)
    ]
    np.testing.assert_allclose(torques[0], torques[1], rtol=1e-9, atol=1e-9)


def test_forces_of_a_trajectory_at_a_fixed_swing_run_on_the_pitch_inertia(
    planar_file, tmp_path, capsys
):
    t = np.linspace(0, 2, 41)
    rows = np.column_stack(
        [t, 0 * t, 0.3 + 0.2 * np.sin(t), -1.6 + 0.3 * np.sin(2 * t), -1.8 + 0.2 * t]
    )
    trajectory = tmp_path / "still.csv"
    trajectory.write_text(
        "t,q1,q2,q3,q4\n" + "".join(",".join(f"{x:.9f}" for x in r) + "\n" for r in rows)
    )
    reference = _write(tmp_path / "sym.yaml", _symmetric(RAW, 1.2, 0.9, 0.1))

    def forces(path):
        argv = ["forces", "--params", str(path), "--trajectory", str(trajectory)]
        assert main([*argv, "--format", "csv"]) == 0
        return np.array(list(csv.reader(io.StringIO(capsys.readouterr().out)))[1:], float)

    np.testing.assert_allclose(forces(planar_file), forces(reference), rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["forces"], "a motion that swings the house (theta1 moves) needs the full inertia"),
        (["mjcf"], "MuJoCo's model needs the full inertia of every link"),
        (["slew"], "a slew of the house needs the full inertia"),
        (["simulate", "--duration", "0.1"], "needs the full inertia of every link"),
    ],
)
def test_three_dimensional_commands_refuse_a_planar_inertia_in_one_line(
    planar_file, argv, message, capsys
):
    assert main([*argv, "--params", str(planar_file)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    assert message in err and "links.base, links.boom, links.stick, links.bucket" in err, err


def test_inertia_and_pitch_inertia_together_are_one_line(tmp_path, capsys):
    raw = copy.deepcopy(RAW)
    raw["links"]["boom"]["pitch_inertia"] = {"value": 60.0, "unit": "kg m^2", "symbol": "I"}
    path = _write(tmp_path / "both.yaml", raw)
    assert main(["forces", "--params", str(path)]) == 2
    err = capsys.readouterr().err
    assert "links.boom: give inertia or pitch_inertia, not both" in err
