"""A figure-of-eight of eq. 33's form for a machine the paper's move does not fit."""

from __future__ import annotations

import io

import numpy as np
import yaml

import excavator
from excavator.cli import main
from excavator.kinematics.fitting import fitted_move
from excavator.machine.parameters import load_parameters

RAW = yaml.safe_load(excavator.default_parameter_file().read_text(encoding="utf-8"))


def test_on_the_papers_machine_it_is_eq_33(params):
    move = fitted_move(params)
    assert move == {"centre": [2.0, 0.76], "amplitude": 0.40, "side": False}  # eq. 33, m


def _tight(tmp_path, stick):
    raw = yaml.safe_load(excavator.default_parameter_file().read_text(encoding="utf-8"))
    raw["limits"]["stick"]["value"] = stick
    path = tmp_path / "tight.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False), encoding="utf-8")
    return path


def test_a_machine_the_move_does_not_fit_runs_the_fitted_one(tmp_path, capsys):
    path = _tight(tmp_path, [-100, -30])
    assert main(["forces", "--params", str(path), "--samples", "5"]) == 2
    assert "stick angle" in capsys.readouterr().err
    assert main(["fit-move", "--params", str(path)]) == 0
    section = capsys.readouterr().out
    with path.open("a", encoding="utf-8") as file:
        file.write(section)
    params = load_parameters(path)
    assert params.move is not None and params.move != {"centre": [2.0, 0.76], "amplitude": 0.4}
    assert main(["forces", "--params", str(path), "--samples", "61", "--format", "csv"]) == 0
    q = np.loadtxt(
        io.StringIO(capsys.readouterr().out), delimiter=",", skiprows=1, usecols=(1, 2, 3, 4)
    )
    assert np.all(q >= params.lower_limits - 1e-12) and np.all(q <= params.upper_limits + 1e-12)
    assert main(["forces", "--params", str(path), "--samples", "5"]) == 0
    assert "not the paper's path" in " ".join(capsys.readouterr().out.split())


def test_a_machine_nothing_fits_is_one_line(tmp_path, capsys):
    path = _tight(tmp_path, [-31, -30])
    assert main(["fit-move", "--params", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "no figure-of-eight of eq. 33's form fits" in err
