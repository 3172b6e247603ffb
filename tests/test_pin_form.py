"""The machine as drawn: pin coordinates converted to the paper's parameters and back, the
same forces either way, the pins against the closed forms, and the labelled side view."""

from __future__ import annotations

import csv
import io
import math
import re
from xml.etree import ElementTree

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import excavator
from excavator.cli import main
from excavator.dynamics.algorithms import inverse_dynamics
from excavator.machine import pin_form
from excavator.machine.parameters import load_parameters

RAW = yaml.safe_load(excavator.default_parameter_file().read_text(encoding="utf-8"))


def _write(path, data):
    path.write_text(
        yaml.safe_dump(data, sort_keys=False, allow_unicode=True, default_flow_style=None),
        encoding="utf-8",
    )
    return path


@pytest.fixture
def pin_file(params, tmp_path):
    return _write(
        tmp_path / "pins.yaml",
        pin_form.paper_to_pins(RAW, params.chain, params.cylinders, params.drawing),
    )


def _geometry(p):
    values = {f"chain.{k}": v for k, v in p.chain.items()}
    values |= {f"{c}.{k}": v for c, f in p.cylinders.items() for k, v in f.items()}
    return values | {f"drawing.{k}": v for k, v in p.drawing.items()}


def test_paper_to_pins_and_back_is_exact(params, pin_file):
    back = load_parameters(pin_file)
    for key, value in _geometry(params).items():
        assert abs(_geometry(back)[key] - value) < 1e-12, key  # m and rad alike
    for name, link in params.links.items():
        np.testing.assert_array_equal(back.links[name].inertia, link.inertia)


def test_pins_to_paper_and_back_is_exact(params, pin_file, tmp_path):
    pins = yaml.safe_load(pin_file.read_text(encoding="utf-8"))
    rotated = yaml.safe_load(pin_file.read_text(encoding="utf-8"))
    turn = 0.7  # the boom drawn in a CAD frame of its own, turned and moved
    c, s = math.cos(turn), math.sin(turn)
    for name, (x, y) in pins["pins"]["boom"].items():
        rotated["pins"]["boom"][name] = [c * x - s * y + 123.0, s * x + c * y - 45.0]
    paper = _write(tmp_path / "paper.yaml", pin_form.pins_to_paper(rotated))
    p = load_parameters(paper)
    again = pin_form.paper_to_pins(
        yaml.safe_load(paper.read_text(encoding="utf-8")), p.chain, p.cylinders, p.drawing
    )
    for body, points in pins["pins"].items():
        if body == "unit":
            continue
        for name, xy in points.items():
            if name not in pin_form.BRACKET_FRAME:
                np.testing.assert_allclose(again["pins"][body][name], xy, atol=1e-9)  # mm
    assert again["pins"]["bracket"]["frame"] == "machine"


def test_the_same_forces_from_either_form(capsys, pin_file):
    def forces(*params):
        assert main(["forces", *params, "--format", "csv", "--samples", "61"]) == 0
        return np.array(list(csv.reader(io.StringIO(capsys.readouterr().out)))[1:], float)

    paper, pins = forces(), forces("--params", str(pin_file))
    np.testing.assert_allclose(pins, paper, rtol=1e-9, atol=1e-9)


def _rotate(angle):
    return np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])


def test_converted_pins_are_the_closed_form_lengths_apart(params, random_poses):
    """The body-frame pins, placed by the joint angles alone (independently of the package's
    kinematics), are the lengths of eqs. 20-29 apart; H4 is where the links' circles meet."""
    points = pin_form.paper_points(params.chain, params.cylinders, params.drawing)
    length, _ = excavator.hydraulics.cylinder_lengths(params, random_poses)
    e, f = params.cylinders["bucket"]["l_B1H4"], params.cylinders["bucket"]["l_B2H4"]
    for q, ell in zip(random_poses, length, strict=True):
        foot = points["bracket"]["boom_pin"]
        boom, stick, bucket = (_rotate(x) for x in np.cumsum(q[1:]))
        p2 = foot + boom @ points["boom"]["stick_pin"]
        p3 = p2 + stick @ points["stick"]["bucket_pin"]

        def at(body, name, origin, rotation):
            return origin + rotation @ points[body][name]

        sw = points["swing"]
        c1, h1 = sw["C1"], _rotate(q[0]) @ sw["H1"]  # H1 turns with the bracket
        assert np.hypot(*(h1 - c1)) == pytest.approx(ell[0], abs=1e-12)
        c2, h2 = points["bracket"]["C2"], at("boom", "H2", foot, boom)
        assert np.hypot(*(h2 - c2)) == pytest.approx(ell[1], abs=1e-12)
        c3, h3 = at("boom", "C3", foot, boom), at("stick", "H3", p2, stick)
        assert np.hypot(*(h3 - c3)) == pytest.approx(ell[2], abs=1e-12)
        b1, c4 = at("stick", "B1", p2, stick), at("stick", "C4", p2, stick)
        b2 = at("bucket", "B2", p3, bucket)
        m = np.hypot(*(b2 - b1))
        along = (m**2 + e**2 - f**2) / (2 * m)
        unit = (b2 - b1) / m
        h4 = b1 + along * unit + math.sqrt(e**2 - along**2) * np.array([-unit[1], unit[0]])
        assert np.hypot(*(h4 - c4)) == pytest.approx(ell[3], abs=1e-12)


def test_a_drawn_centre_of_mass_and_radii_of_gyration(params, pin_file, tmp_path):
    raw = yaml.safe_load(pin_file.read_text(encoding="utf-8"))
    boom = params.links["boom"]
    com = boom.com[:2] * 1e3  # mm, in the boom's paper frame: a drawing frame like any other
    raw["links"]["boom"] = {
        "mass": raw["links"]["boom"]["mass"],
        "com": {"value": com.tolist(), "unit": "mm", "symbol": "CG2"},
        "gyration": {"value": [0.2, 0.66, 0.68], "unit": "m", "symbol": "k"},
    }
    drawn = load_parameters(_write(tmp_path / "drawn.yaml", raw)).links["boom"]
    np.testing.assert_allclose(drawn.com, boom.com, atol=1e-12)
    np.testing.assert_allclose(
        np.diag(drawn.inertia), boom.mass * np.array([0.2, 0.66, 0.68]) ** 2, rtol=1e-12
    )


def test_convert_command_both_ways(capsys, tmp_path, params):
    out = tmp_path / "pins.yaml"
    assert (
        main(
            [
                "convert",
                "--to",
                "pins",
                str(excavator.default_parameter_file()),
                "--output",
                str(out),
            ]
        )
        == 0
    )
    assert yaml.safe_load(out.read_text(encoding="utf-8"))["schema"] == "excavator-pins/1"
    assert main(["convert", "--to", "paper", str(out)]) == 0
    paper = yaml.safe_load(capsys.readouterr().out)
    assert paper["schema"] == "excavator-parameters/1"
    assert paper["cylinders"]["boom"]["delta_L1"]["value"] == pytest.approx(36.40, abs=1e-9)


BAD_PINS = [
    (lambda r: r["pins"].update(unit="inch"), "pins.unit: must be 'mm' or 'm'"),
    (lambda r: r["pins"]["boom"].pop("H2"), "pins.boom.H2: missing point"),
    (
        lambda r: r["pins"]["stick"].update(bucket_pin=list(r["pins"]["stick"]["stick_pin"])),
        "pins.stick.bucket_pin: coincides with stick_pin",
    ),
    (lambda r: r["pins"]["link_B1H4"].update(H4=[1.0, 0.0]), "links B1-H4 and B2-H4 cannot meet"),
    (lambda r: r["pins"]["bucket"].update(B2="here"), "pins.bucket.B2: must be two numbers"),
    (
        lambda r: r["cylinders"]["boom"].update(l_1C2=RAW["cylinders"]["boom"]["l_1C2"]),
        "cylinders.boom.l_1C2: not in a pin file",
    ),
    (lambda r: r.update(chain=RAW["chain"]), "chain: not in a pin file"),
    (lambda r: r["pins"]["bracket"].pop("frame"), "pins.bracket: say how it is drawn"),
    (
        lambda r: r["pins"]["bracket"].update(horizontal=[[0, 0], [1, 0]]),
        "pins.bracket: say how it is drawn, in one way",
    ),
    (lambda r: r["pins"]["bracket"].update(frame="cad"), "pins.bracket.frame: must be 'machine'"),
    (
        lambda r: r["links"]["boom"].update(
            gyration={"value": [0.1, 0.1, 0.5], "unit": "m", "symbol": "k"}
        ),
        "links.boom.gyration: radii [0.1, 0.1, 0.5] m make no body",
    ),
    (
        lambda r: r["links"]["boom"].update(
            gyration={"value": [0.2, -0.6, 0.6], "unit": "m", "symbol": "k"}
        ),
        "links.boom.gyration: every radius must be positive",
    ),
    (
        lambda r: r["links"]["boom"].update(
            mass={"value": 100, "unit": "kg", "symbol": "m"},
            com={"value": [5000.0, 0.0], "unit": "m", "symbol": "CG"},
        ),
        "links.boom.com: 5000 m from the link's joint",
    ),
]


@pytest.mark.parametrize(("edit", "message"), BAD_PINS, ids=[m for _, m in BAD_PINS])
def test_bad_pin_files_are_one_line(capsys, pin_file, edit, message):
    raw = yaml.safe_load(pin_file.read_text(encoding="utf-8"))
    edit(raw)
    _write(pin_file, raw)
    assert main(["forces", "--params", str(pin_file)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err


def test_a_pin_given_twice_is_refused_naming_it(capsys, pin_file):
    text = pin_file.read_text(encoding="utf-8")
    twice = re.sub(r"(\n    H2: \[[^\]]*\])", r"\1\1", text, count=1)
    pin_file.write_text(twice, encoding="utf-8")
    assert main(["forces", "--params", str(pin_file)]) == 2
    assert "'H2': duplicate key at lines" in capsys.readouterr().err


SYMBOLS = [
    "l_01",
    "δ_L3",
    "l_12",
    "l_23",
    "l_34",
    "l_0C1",
    "l_0H1",
    "δ_BA",
    "l_1C2",
    "l_1H2",
    "δ_L1",
    "δ_L2",
    "l_2C3",
    "l_2H3",
    "δ_BR1",
    "δ_BR2",
    "l_3B1",
    "l_3B2",
    "l_B1H4",
    "l_B2H4",
    "l_C4B1",
    "δ_C1",
    "δ_C2",
    "δ_C3",
]
"""Every length and angle of Table 1 that eqs. 20-29 and 34-39 use."""


def _svg(params, q):
    pytest.importorskip("matplotlib")
    from excavator.io.drawing import side_view

    fig = side_view(params, q)
    fig.set_dpi(72)  # the SVG backend's unit is the point: 72 per inch
    buffer = io.BytesIO()
    fig.savefig(buffer, format="svg")
    return fig, ElementTree.fromstring(buffer.getvalue())


def test_the_drawing_names_every_symbol_with_its_value(params):
    _, svg = _svg(params, np.radians([0.0, 40.0, -100.0, -110.0]))
    text = " ".join(t.text or "" for t in svg.iter("{http://www.w3.org/2000/svg}text"))
    for symbol in SYMBOLS:
        assert f"{symbol} = " in text, symbol
    assert "l_12 = 2.070 m" in text and "δ_L2 = 16.73°" in text and "δ_BA = 98.09°" in text


def test_the_drawing_puts_every_pin_where_the_pin_form_says(params):
    q = np.radians([0.0, 35.0, -95.0, -100.0])
    fig, svg = _svg(params, q)
    side = fig.axes[0]
    height = fig.get_size_inches()[1] * 72
    points = pin_form.paper_points(params.chain, params.cylinders, params.drawing)
    foot = points["bracket"]["boom_pin"]
    boom, stick = _rotate(q[1]), _rotate(q[1] + q[2])
    p2 = foot + boom @ points["boom"]["stick_pin"]
    expected = {
        "pin-C2": points["bracket"]["C2"],
        "pin-H2": foot + boom @ points["boom"]["H2"],
        "pin-C3": foot + boom @ points["boom"]["C3"],
        "point-2": p2,
        "pin-H3": p2 + stick @ points["stick"]["H3"],
        "pin-B1": p2 + stick @ points["stick"]["B1"],
        "point-1": foot,
    }
    ns = "{http://www.w3.org/2000/svg}"
    drawn = {g.get("id"): g for g in svg.iter(f"{ns}g") if g.get("id") in expected}
    assert set(drawn) == set(expected)
    for gid, point in expected.items():
        use = next(drawn[gid].iter(f"{ns}use"))
        x, y = side.transData.transform(point)
        assert float(use.get("x")) == pytest.approx(x, abs=0.01), gid
        assert float(use.get("y")) == pytest.approx(height - y, abs=0.01), gid


def test_draw_command_writes_svg_and_png(capsys, tmp_path, pin_file):
    pytest.importorskip("matplotlib")
    svg, png = tmp_path / "side.svg", tmp_path / "side.png"
    assert main(["draw", "--params", str(pin_file), "--output", str(svg)]) == 0
    assert main(["draw", "--pose", "5,40,-100,-110", "--output", str(png)]) == 0
    assert svg.read_text(encoding="utf-8").startswith("<?xml")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["draw", "--output", str(tmp_path / "side.pdf")]) == 2
    assert "written as .svg or .png" in capsys.readouterr().err


def test_the_papers_machine_ships_in_both_forms(params):
    shipped = excavator.default_parameter_file().with_name("mini_excavator_pins.yaml")
    drawn = load_parameters(shipped)
    for key, value in _geometry(params).items():
        assert abs(_geometry(drawn)[key] - value) < 1e-12, key


def test_the_drawing_puts_the_whole_machine_where_the_file_says(params):
    """The centres of mass and tipping lines, read back from the SVG, sit at the parameter
    file's ground-frame coordinates moved to frame I (point 0 at the origin)."""
    fig, svg = _svg(params, np.radians([0.0, 35.0, -95.0, -100.0]))
    side, height = fig.axes[0], fig.get_size_inches()[1] * 72
    w = params.whole_machine
    x0, y0 = w["swing_pin"]
    expected = {f"com-{n}": w[n]["com"] for n in ("undercarriage", "house", "counterweight")}
    expected["com-blade"] = w["blade"]["com_up"]
    half = w["undercarriage"]["track_length"] / 2
    expected |= {"tipping-front": [half, 0.0], "tipping-blade": [w["blade"]["edge"], 0.0]}
    ns = "{http://www.w3.org/2000/svg}"
    drawn = {g.get("id"): g for g in svg.iter(f"{ns}g") if g.get("id") in expected}
    assert set(drawn) == set(expected)
    for gid, (gx, gy) in expected.items():
        use = next(drawn[gid].iter(f"{ns}use"))
        x, y = side.transData.transform([gx - x0, gy - y0])
        assert float(use.get("x")) == pytest.approx(x, abs=0.01), gid
        assert float(use.get("y")) == pytest.approx(height - y, abs=0.01), gid


def _turned(points, angle, shift):
    c, si = math.cos(angle), math.sin(angle)
    return {
        n: [c * x - si * y + shift[0], si * x + c * y + shift[1]] for n, (x, y) in points.items()
    }


def _machine(path, poses):
    """Lengths, dl/dq and RNEA torques of a parameter file at ``poses``."""
    p = load_parameters(path)
    model = excavator.load_model(p, "none")
    length, jacobian = excavator.hydraulics.cylinder_lengths(p, poses)
    rng = np.random.default_rng(0)
    qd, qdd = rng.normal(size=poses.shape), rng.normal(size=poses.shape)
    torque = inverse_dynamics(model, poses, qd, qdd)
    return length, jacobian, torque


MOVING = ("boom", "stick", "bucket", "link_B1H4", "link_B2H4")


@settings(
    max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    body=st.sampled_from(MOVING),
    angle=st.floats(-math.pi, math.pi),
    shift=st.tuples(st.floats(-5e3, 5e3), st.floats(-5e3, 5e3)),
)
def test_a_rigid_motion_of_a_moving_bodys_drawing_is_the_same_machine(
    body, angle, shift, pin_file, random_poses, tmp_path_factory
):
    """Each moving body's frame is its own: turned and moved (mm) on its drawing, it gives
    every length, dl/dq and torque to 1e-12 (relative)."""
    raw = yaml.safe_load(pin_file.read_text(encoding="utf-8"))
    raw["pins"][body] = _turned(raw["pins"][body], angle, shift)
    moved = _write(tmp_path_factory.mktemp("moved") / "pins.yaml", raw)
    for before, after in zip(
        _machine(pin_file, random_poses), _machine(moved, random_poses), strict=True
    ):
        np.testing.assert_allclose(after, before, rtol=1e-12, atol=1e-12 * np.abs(before).max())


def test_a_bracket_drawn_turned_with_its_horizontal_declared_is_the_same_machine(
    pin_file, random_poses, tmp_path
):
    raw = yaml.safe_load(pin_file.read_text(encoding="utf-8"))
    bracket = {k: v for k, v in raw["pins"]["bracket"].items() if k != "frame"}
    turn, shift = 0.4, (250.0, -80.0)
    turned = _turned({**bracket, "left": [0.0, 0.0], "right": [100.0, 0.0]}, turn, shift)
    raw["pins"]["bracket"] = {n: turned[n] for n in bracket}
    raw["pins"]["bracket"]["horizontal"] = [turned["left"], turned["right"]]
    declared = _write(tmp_path / "declared.yaml", raw)
    for before, after in zip(
        _machine(pin_file, random_poses), _machine(declared, random_poses), strict=True
    ):
        np.testing.assert_allclose(after, before, rtol=1e-12, atol=1e-12 * np.abs(before).max())
    raw["pins"]["bracket"].pop("horizontal")
    raw["pins"]["bracket"]["frame"] = "machine"  # the same turned drawing, declared unturned
    other = load_parameters(_write(tmp_path / "other.yaml", raw))
    assert abs(other.chain["delta_L3"] - load_parameters(pin_file).chain["delta_L3"]) > 0.3
