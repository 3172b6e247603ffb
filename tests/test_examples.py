"""The examples run as a user would run them, and print the numbers the package computes."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import excavator

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _run(script: str, *args: str) -> str:
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_move_operation_example_prints_the_peak_forces(loaded, unloaded):
    lines = _run("move_operation.py").splitlines()
    assert len(lines) == 2 and "payload 86.78 kg" in lines[0] and "payload  0.00 kg" in lines[1]
    for line, model in zip(lines, (loaded, unloaded), strict=True):
        printed = [float(x) for x in re.findall(r"(-?\d+\.\d+) kN", line)]
        peaks = np.abs(excavator.move_operation(model).force).max(axis=0) / 1e3
        np.testing.assert_allclose(printed, peaks, atol=0.005)


def test_own_trajectory_example_prints_its_boom_cylinder(unloaded):
    out = _run("own_trajectory.py")
    stroke, push, power = (float(x) for x in re.findall(r"(\d+\.\d+) (?:m|kN|kW)", out))
    # independently: the boom cylinder's length as the distance between its drawn pins, and
    # its force as Pinocchio's torque over that distance's derivative by differences
    model = excavator.load_model(payload="cece")
    t = np.linspace(0.0, 2.0, 201)
    w = np.pi / 2.0
    q = np.column_stack(
        [0 * t, 0.5 + 0.3 * np.sin(w * t), -1.8 + 0 * t, -2.0 - 0.4 * np.sin(w * t)]
    )
    qd = np.column_stack([0 * t, 0.3 * w * np.cos(w * t), 0 * t, -0.4 * w * np.cos(w * t)])
    qdd = np.column_stack([0 * t, -0.3 * w**2 * np.sin(w * t), 0 * t, 0.4 * w**2 * np.sin(w * t)])

    def boom_length(x):
        pins = excavator.hydraulics.pin_points(model.params, x)
        return np.linalg.norm(pins["H2"] - pins["C2"], axis=-1)

    h = np.zeros(4)
    h[1] = 1e-6
    dl_dq = (boom_length(q + h) - boom_length(q - h)) / 2e-6
    tau = np.array([pin.rnea(model.model, model.data, *x)[1] for x in zip(q, qd, qdd, strict=True)])
    force = tau / dl_dq
    assert stroke == pytest.approx(np.ptp(boom_length(q)), abs=5e-4)
    assert push == pytest.approx(force.max() / 1e3, abs=5e-3)
    assert power == pytest.approx((force * dl_dq * qd[:, 1]).max() / 1e3, abs=5e-3)


def test_every_example_answers_help():
    for script in sorted(EXAMPLES.glob("*.py")):
        if script.name == "chromium.py":
            continue  # a helper module, not a script
        assert "usage" in _run(script.name, "--help").lower(), script.name
