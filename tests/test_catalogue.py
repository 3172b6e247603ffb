"""The shipped machines by name: ``--machine NAME`` and ``excavator machines``."""

from __future__ import annotations

import json

import pytest

from excavator.cli import main
from excavator.machine.catalogue import MACHINES
from excavator.machine.parameters import load_parameters, urdf_dir


def test_machines_lists_every_shipped_machine_with_its_source(capsys):
    assert main(["machines", "--format", "json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert [m["name"] for m in listed] == [m.name for m in MACHINES]
    for entry in listed:
        assert entry["source"] and entry["lacks"]
        for name in entry["files"]:
            assert (urdf_dir() / name).is_file()


@pytest.mark.parametrize("machine", MACHINES, ids=lambda m: m.name)
def test_every_shipped_machine_loads_in_each_of_its_forms_as_the_same_machine(machine):
    first, *others = (load_parameters(urdf_dir() / name) for name in machine.files)
    for other in others:
        for key, value in first.chain.items():
            assert other.chain[key] == pytest.approx(value, abs=1e-12), key
        for name, cylinder in first.cylinders.items():
            for key, value in cylinder.items():
                assert other.cylinders[name][key] == pytest.approx(value, abs=1e-12), key


@pytest.mark.parametrize("machine", MACHINES, ids=lambda m: m.name)
@pytest.mark.parametrize("unit", ["mm", "m"])
def test_every_shipped_machine_converts_both_ways_to_itself(machine, unit, tmp_path, capsys):
    first = load_parameters(machine.path)
    paper, pins = tmp_path / "paper.yaml", tmp_path / "pins.yaml"
    for source, form, target in ((machine.path, "paper", paper), (paper, "pins", pins)):
        argv = ["convert", str(source), "--to", form, "--unit", unit, "--output", str(target)]
        assert main([*argv, "--quiet"]) == 0
    for other in (load_parameters(paper), load_parameters(pins)):
        for key, value in first.chain.items():
            assert other.chain[key] == pytest.approx(value, abs=1e-12), key
        for name, cylinder in first.cylinders.items():
            assert other.cylinders[name] == pytest.approx(cylinder, abs=1e-12), name
        assert other.limits == first.limits and other.kinds == first.kinds
        assert other.planar_links == first.planar_links and other.ground == first.ground
        for name, link in first.links.items():
            assert other.links[name].com == pytest.approx(link.com, abs=1e-12), name
            assert other.links[name].inertia == pytest.approx(link.inertia, abs=1e-12), name


@pytest.mark.parametrize("machine", MACHINES, ids=lambda m: m.name)
def test_every_shipped_machine_draws(machine, tmp_path, capsys):
    out = tmp_path / "side.svg"
    assert main(["draw", "--machine", machine.name, "--output", str(out), "--quiet"]) == 0
    assert out.read_text(encoding="utf-8").lstrip().startswith("<")


def test_a_machine_by_name_is_its_file(capsys):
    assert main(["forces", "--machine", "paper", "--samples", "7", "--format", "csv"]) == 0
    named = capsys.readouterr().out
    assert (
        main(["forces", "--params", str(MACHINES[0].path), "--samples", "7", "--format", "csv"])
        == 0
    )
    assert capsys.readouterr().out == named


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["forces", "--machine", "papr"], "unknown machine 'papr'; did you mean paper?"),
        (["forces", "--machine", "exakt"], "unknown machine 'exakt'; did you mean exact?"),
        (["forces", "--machine", "ecr25"], "unknown machine 'ecr25' (excavator machines"),
        (
            ["forces", "--machine", "paper", "--params", "x.yaml"],
            "argument --params: not allowed with argument --machine",
        ),
    ],
)
def test_bad_machine_names_are_one_line(argv, message, capsys):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err
