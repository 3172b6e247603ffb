"""The eXact machine (``--machine exact``) against its published numbers, and what a machine
without a swing, with a planar inertia and with actuators that are not hydraulic can run.

The published numbers are written here from their source, not read from the package:
GitHub xuexianlim/eXactMPC, Python/excavatorConstants.py at commit 37ded62c (points in each
body's frame, masses, centres of mass, pitch moments of inertia, gravity) and
MATLAB/simulation.m at commit b118d750 (the actuators' and joints' ranges).
"""

from __future__ import annotations

import csv
import io
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from excavator.cli import main
from excavator.dynamics.algorithms import forward_dynamics, inverse_dynamics
from excavator.dynamics.model import load_model
from excavator.hydraulics.cylinders import cylinder_lengths
from excavator.hydraulics.pins import pin_points
from excavator.kinematics.path import move_path
from excavator.machine.catalogue import machine_file
from excavator.machine.parameters import load_parameters, urdf_dir

# -- eXact's published constants (excavatorConstants.py) -------------------------------------
B = np.zeros(2)
C = np.array([0.135, -0.264])  # inertial frame
BOOM = {"A": (2.050, 0.0), "D": (1.025, 0.278), "E": (0.977, 0.737), "com": (1.025, 0.384)}
ARM = {
    "F": (-0.251, 0.158),
    "G": (-0.134, 0.320),
    "J": (0.880, 0.0),
    "L": (1.050, 0.0),
    "com": (0.225, 0.227),
}
BUCKET = {"K": (-0.014, 0.164), "M": (0.567, 0.0), "com": (0.289, 0.166)}
MASS = (227.343, 130.123, 53.000)
INERTIA = (67.768, 30.258, 3.021)
GRAVITY = 9.81
# simulation.m: actuator length ranges (m) and joint ranges (rad), as printed
RANGES = {
    "boom": ((0.905, 1.305), (-0.4737, 1.0923)),
    "stick": ((1.046, 1.556), (-2.5848, -0.5103)),
    "bucket": ((0.84, 1.26), (-2.8659, 0.7839)),
}


@pytest.fixture(scope="module")
def exact():
    return load_parameters(machine_file("exact"))


def _rotation(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def _newton_euler(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """Joint torques (N m) of boom, arm and bucket by a planar Newton-Euler of the published
    constants: absolute angles phi_i (sums of alpha, beta, gamma), each body's joint and
    centre of mass from its own frame, then forces and moments from the bucket back."""
    phi, omega, alpha = np.cumsum(q), np.cumsum(qd), np.cumsum(qdd)
    joints = [B]
    for frame, chord in ((BOOM, "A"), (ARM, "L")):
        k = len(joints) - 1
        joints.append(joints[-1] + _rotation(phi[k]) @ np.array(frame[chord]))
    coms = [
        joints[i] + _rotation(phi[i]) @ np.array(f["com"])
        for i, f in enumerate((BOOM, ARM, BUCKET))
    ]

    def accel(i: int, point: np.ndarray) -> np.ndarray:
        """Acceleration of a point of body i, from the base's joint outwards (planar)."""
        a = np.zeros(2)
        for j in range(i + 1):
            start = joints[j]
            end = joints[j + 1] if j < i else point
            r = end - start
            a = a + alpha[j] * np.array([-r[1], r[0]]) - omega[j] ** 2 * r
        return a

    g = np.array([0.0, -GRAVITY])
    force, moment, tau = np.zeros(2), 0.0, np.zeros(3)
    for i in (2, 1, 0):
        inertial = MASS[i] * (accel(i, coms[i]) - g)  # force on body i, gravity moved over
        outer = joints[i + 1] - joints[i] if i < 2 else np.zeros(2)
        r = coms[i] - joints[i]
        moment = (
            INERTIA[i] * alpha[i]
            + (r[0] * inertial[1] - r[1] * inertial[0])
            + (outer[0] * force[1] - outer[1] * force[0])
            + moment
        )
        force = inertial + force
        tau[i] = moment
    return tau


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_torques_equal_a_planar_newton_euler_of_the_published_constants(exact, seed):
    rng = np.random.default_rng(seed)
    low, high = exact.lower_limits[1:], exact.upper_limits[1:]
    q = rng.uniform(low, high)
    qd, qdd = rng.normal(0, 1, 3), rng.normal(0, 3, 3)
    model = load_model(exact, 0.0)
    tau = inverse_dynamics(model, *(np.array([0.0, *x]) for x in (q, qd, qdd)))[0]
    expected = _newton_euler(q, qd, qdd)
    assert tau[1:] == pytest.approx(expected, rel=1e-9, abs=1e-9 * np.abs(expected).max())


def test_actuator_lengths_at_the_joint_limits_are_the_published_ranges(exact):
    for k, (name, ((short, long), (low, high))) in enumerate(RANGES.items(), start=1):
        assert exact.limits[name] == pytest.approx((low, high), abs=1e-12)
        q = np.zeros((2, 4))
        q[:, k] = (low, high)
        q[:, 1:k] = 0.3  # any pose of the joints before: each length is its joint's alone
        length, _ = cylinder_lengths(exact, q)
        assert sorted(length[:, k]) == pytest.approx([short, long], abs=1e-3), name
        stroke = exact.cylinders[name]
        assert (stroke["min_length"], stroke["max_length"]) == (short, long)


def test_the_pins_are_the_published_points(exact):
    rng = np.random.default_rng(7)
    q = np.column_stack(
        [np.zeros(5), rng.uniform(exact.lower_limits[1:], exact.upper_limits[1:], (5, 3))]
    )
    pins = pin_points(exact, q)
    for i, (alpha, beta, gamma) in enumerate(q[:, 1:]):
        boom, arm = _rotation(alpha), _rotation(alpha + beta)
        a = boom @ BOOM["A"]
        lpin = a + arm @ ARM["L"]
        expected = {
            "C2": C,
            "H2": boom @ BOOM["D"],
            "C3": boom @ BOOM["E"],
            "H3": a + arm @ ARM["F"],
            "C4": a + arm @ ARM["G"],
            "B1": a + arm @ ARM["J"],
            "B2": lpin + _rotation(alpha + beta + gamma) @ BUCKET["K"],
        }
        for name, point in expected.items():
            assert pins[name][i, :2] == pytest.approx(point, abs=1e-12), name
            assert pins[name][i, 2] == pytest.approx(0.0, abs=1e-12)
        for link, length in (("B1", 0.240), ("B2", 0.240)):  # lenHJ, lenHK
            assert np.linalg.norm(pins["H4"][i] - pins[link][i]) == pytest.approx(length, abs=1e-12)
    assert exact.ground == -0.95737 and exact.gravity == GRAVITY


def test_nothing_unpublished_is_in_the_file(exact):
    assert exact.swing_fixed and exact.circuit is None and exact.hydraulics is None
    assert exact.whole_machine is None and exact.bucket is None and exact.soil_density is None
    assert exact.linkage_masses is None and exact.links["base"].mass == 0.0
    assert set(exact.planar_links) == {"boom", "stick", "bucket"}
    assert {exact.actuator_kind(n) for n in ("boom", "stick", "bucket")} == {"electric"}
    assert "bore" not in exact.cylinders["boom"] and "swing" not in exact.cylinders
    import yaml

    raw = yaml.safe_load(machine_file("exact").read_text(encoding="utf-8"))

    def leaves(node):
        if isinstance(node, dict) and "value" in node:
            yield node
        elif isinstance(node, dict):
            for child in node.values():
                yield from leaves(child)

    for leaf in leaves({k: v for k, v in raw.items() if k != "pins"}):
        assert ("source" in leaf) != ("assumption" in leaf), leaf  # one, and only one


def test_a_linear_actuator_has_no_force_model(tmp_path, capsys):
    path = _edited(tmp_path, "electric:\n", "unused:\n")
    text = path.read_text(encoding="utf-8").replace("kind: electric", "kind: linear")
    lines = text.split("\nunused:\n")[0].splitlines()
    path.write_text("\n".join(x for x in lines if "lead:" not in x) + "\n", encoding="utf-8")
    params = load_parameters(path)
    assert params.electric is None and params.actuator_kind("boom") == "linear"
    assert main(["forces", "--params", str(path), "--samples", "3", "--format", "csv"]) == 0
    rows = _csv(capsys.readouterr().out)
    assert {r["pressure2"] for r in rows} == {""} and all(float(r["force2"]) > 0 for r in rows)
    assert main(["simulate", "--actuation", "electric", "--params", str(path)]) == 2
    assert "needs the electric section" in capsys.readouterr().err


def test_the_side_view_move_is_eq_33s_form_turned_into_the_plane_and_its_derivatives_agree():
    move = {"centre": [1.8, 0.2], "amplitude": 0.4, "side": True}
    t, h = np.linspace(0, 3, 301), 1e-5
    path = move_path(t, move)
    assert np.all(path.p[:, 2] == 0) and np.ptp(path.p[:, 1]) == pytest.approx(0.8)
    flat = move_path(t, {**move, "side": False})
    assert path.p[:, 0] == pytest.approx(flat.p[:, 0]) and path.p[:, 1] - 0.2 == pytest.approx(
        flat.p[:, 2]
    )
    ahead, behind = move_path(t + h, move), move_path(t - h, move)
    assert (ahead.p - behind.p) / (2 * h) == pytest.approx(path.pd, abs=1e-6)
    assert (ahead.pd - behind.pd) / (2 * h) == pytest.approx(path.pdd, abs=1e-5)


def _csv(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def test_forces_run_the_exact_machine_on_its_figure_of_eight_with_the_swing_fixed(capsys):
    assert main(["forces", "--machine", "exact", "--samples", "31", "--format", "csv"]) == 0
    rows = _csv(capsys.readouterr().out)
    assert {r["q1"] for r in rows} <= {"0", "-0"} and {r["qd1"] for r in rows} <= {"0", "-0"}
    for column in ("force1", "length1", "pressure1", "pressure2", "flow3", "relief_excess2"):
        assert {r[column] for r in rows} == {""}, column  # absent: no such value
    for column in ("force2", "force3", "force4", "power2"):
        assert all(math.isfinite(float(r[column])) for r in rows)
    heights = [float(r["q2"]) for r in rows]
    assert max(heights) - min(heights) > 0.1  # the boom moves: the figure is in the side view


def test_simulate_runs_the_exact_machine_with_the_swing_held(capsys):
    argv = ["simulate", "--machine", "exact", "--duration", "1.5", "--format", "csv"]
    assert main(argv) == 0
    rows = _csv(capsys.readouterr().out)
    assert {r["q1"] for r in rows} <= {"0", "-0"} and {r["force1"] for r in rows} == {""}
    assert float(rows[-1]["error"]) < 1e-3  # tracks its path within 1 mm after 1.5 s


def _fixed_swing_paper(tmp_path):
    """The paper's machine with its swing fixed: no swing cylinder, swing limits, point 0."""
    text = (urdf_dir() / "mini_excavator.yaml").read_text(encoding="utf-8")
    import yaml

    raw = yaml.safe_load(text)
    del raw["cylinders"]["swing"], raw["limits"]["swing"], raw["drawing"]
    del raw["chain"]["l_01"], raw["chain"]["delta_L3"], raw["whole_machine"]
    for section in ("hydraulics", "linkage_masses"):
        del raw[section]
    path = tmp_path / "fixed.yaml"
    path.write_text(yaml.safe_dump(raw), encoding="utf-8")
    return path


def test_held_swing_inverts_the_inverse_dynamics_of_a_full_inertia(tmp_path):
    model = load_model(_fixed_swing_paper(tmp_path), "none")
    rng = np.random.default_rng(3)
    low, high = model.params.lower_limits, model.params.upper_limits
    q = rng.uniform(low, high, (20, 4))
    qd, qdd = rng.normal(0, 1, (20, 4)), rng.normal(0, 3, (20, 4))
    qd[:, 0] = qdd[:, 0] = 0.0
    tau = inverse_dynamics(model, q, qd, qdd)
    assert forward_dynamics(model, q, qd, tau) == pytest.approx(qdd, abs=1e-9)


def test_a_fixed_swing_hydraulic_machine_runs_on_a_side_view_move_and_says_what_needs_a_swing(
    tmp_path, capsys
):
    path = _fixed_swing_paper(tmp_path)
    assert main(["forces", "--params", str(path), "--samples", "5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "the move operation (eq. 33) swings the boom" in err, err
    assert main(["fit-move", "--params", str(path)]) == 0
    path.write_text(path.read_text(encoding="utf-8") + capsys.readouterr().out, encoding="utf-8")
    argv = ["forces", "--params", str(path), "--samples", "5", "--format", "csv"]
    assert main(argv) == 0
    rows = _csv(capsys.readouterr().out)
    assert {r["force1"] for r in rows} == {""} and {r["pressure1"] for r in rows} == {""}
    assert all(float(r["pressure2"]) > 0 for r in rows)  # its boom is hydraulic
    assert main(["digging-forces", "--params", str(path)]) == 0
    capsys.readouterr()
    for argv in (["mjcf", "--output", str(tmp_path / "m.xml")], ["simulate", "--batch", "2"]):
        assert main([*argv, "--params", str(path)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "needs the swing cylinder" in err, err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["forces", "--payload", "sae"], "needs the bucket section"),
        (["lift-chart"], "no whole_machine section"),
        (["slew"], "no whole_machine section"),
        (["cycle"], "no whole_machine section"),
        (["energy"], "hydraulics: missing section"),
        (["simulate", "--actuation", "hydraulic"], "hydraulics: missing section"),
        (["mjcf"], "needs the full inertia of every link"),
        (["excite", "--iterations", "1"], "cylinders.boom is an actuator of kind electric"),
    ],
)
def test_what_the_exact_machine_lacks_is_one_line_naming_it(argv, message, capsys, tmp_path):
    extra = ["--output", str(tmp_path / "out")] if argv[0] in ("mjcf",) else []
    assert main([*argv, "--machine", "exact", *extra]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err


def test_a_payload_mass_needs_no_bucket_geometry(capsys):
    assert main(["forces", "--machine", "exact", "--payload-mass", "100", "--samples", "3"]) == 0
    assert "payload 100.00 kg" in capsys.readouterr().out


def _edited(tmp_path, old: str, new: str):
    text = machine_file("exact").read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "edited.yaml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            "kind: electric",
            "kind: pneumatic",
            "cylinders.boom.kind: unknown actuator kind 'pneumatic'",
        ),
        ("kind: electric", "kind: [1, 2]", "cylinders.boom.kind: unknown actuator kind [1, 2]"),
        ("kind: electric", "kind: {a: 1}", "cylinders.boom.kind: unknown actuator kind {'a': 1}"),
        (
            "min_length: {value: 0.905",
            "min_length: {value: 0.105",
            None,  # the stroke below is edited too
        ),
        (
            "    boom_pin: [0.0, 0.0]    # B, [C]",
            "    swing_pin: [0, 0]\n    boom_pin: [0.0, 0.0]",
            "bracket.swing_pin: the swing is fixed",
        ),
        ("    frame: machine\n", "", "pins.bracket: say how it is drawn"),
        (
            "limits:\n",
            "limits:\n  swing: {value: [-1, 1], unit: deg, symbol: s}\n",
            "limits.swing: the swing is fixed",
        ),
        (
            "cylinders:\n",
            "cylinders:\n  swing: {min_length: {value: 1, unit: m, symbol: s}}\n",
            "cylinders.swing: the swing is fixed",
        ),
        (
            "    kind: electric\n    lead: {value: 2.5706931245, unit: mm/rev, symbol: p, "
            'source: "[M] 2444.16 rad/s of motor per m/s of rod: 2 pi / 2444.16 m per '
            'revolution"}\n    min_length: {value: 0.905',
            "    min_length: {value: 0.905",
            "cylinders.boom.bore: missing key",
        ),
    ],
)
def test_bad_machine_files_are_one_line(tmp_path, capsys, old, new, message):
    path = _edited(tmp_path, old, new)
    if message is None:  # a stroke the pins cannot reach over the joint's limits
        path.write_text(
            path.read_text(encoding="utf-8").replace(
                "max_length: {value: 1.305", "max_length: {value: 0.305"
            ),
            encoding="utf-8",
        )
        message = (
            "cylinders.boom: its stroke 0.105-0.305 m is out of the pins' reach, 0.905-1.305 m"
        )
    assert main(["forces", "--params", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err


def test_digging_forces_of_electric_actuators_are_at_their_peak_torque(exact, capsys):
    """2444.16 rad/s per m/s, 60.2614 N m of peak at standstill, 0.64 (excavatorModel.py)."""
    from excavator.analysis.digging import digging_forces

    forces = digging_forces(exact)
    push = 2444.16 * 60.2614 * 0.64  # N at the rod
    _, dl_dq = cylinder_lengths(
        exact, np.column_stack([np.zeros(181), np.zeros(181), np.zeros(181), forces.bucket_angle])
    )
    assert forces.breakout == pytest.approx(push * np.abs(dl_dq[:, 3]) / 0.567, rel=1e-6)
    assert "peak torque" in forces.limit
    assert main(["digging-forces", "--machine", "exact"]) == 0
    assert "at the motors' peak torque" in capsys.readouterr().out
