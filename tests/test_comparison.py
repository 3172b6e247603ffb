"""Hydraulic against electric actuation (``excavator compare``): the sizing rule by hand,
the bisection, and the comparison's own sums."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from excavator.analysis.comparison import PERIOD_STEP, electric_variant, shortest_period, top_speeds
from excavator.cli import main
from excavator.electric.drive import drive_of
from excavator.machine.catalogue import machine_file
from excavator.machine.parameters import load_parameters

PEAK, ETA, TOP = 60.2614, 0.64, 495.0  # eXact's peak torque at standstill (N m), screw, speed
RELIEF = 21e6  # Pa, the paper's file
BORES = {"swing": 0.060, "boom": 0.070, "stick": 0.060, "bucket": 0.060}  # m, the paper's file


@pytest.fixture(scope="module")
def variant():
    return electric_variant(load_parameters(), load_parameters(machine_file("exact")))


def test_each_lead_is_the_longest_whose_peak_force_covers_the_iso_6015_force(variant):
    drive = drive_of(variant)
    for k, (name, bore) in enumerate(BORES.items()):
        force = RELIEF * math.pi * bore**2 / 4  # p A_cap
        lead = 2 * math.pi * PEAK * ETA / force
        assert variant.cylinders[name]["lead"] == pytest.approx(lead, rel=1e-12), name
        peak_force = drive.ratio[k] * drive.limit("peak", np.zeros(1))[0] * drive.efficiency
        assert peak_force == pytest.approx(force, rel=1e-12), name
    assert top_speeds(variant)[1] == pytest.approx(
        2 * math.pi * PEAK * ETA / (RELIEF * math.pi * 0.035**2) * TOP / (2 * math.pi)
    )
    assert variant.circuit is None and set(variant.kinds.values()) == {"electric"}


@pytest.mark.parametrize("threshold", [2.0, 3.0, 7.77, 13.3])
def test_the_shortest_period_is_found_to_its_step(threshold):
    found = shortest_period(lambda period: period >= threshold)
    assert found >= threshold and found - max(threshold, 3.0) <= PERIOD_STEP + 1e-12


def test_compare_adds_up(capsys):
    argv = ["compare", "--period", "6", "--cycle-factor", "3", "--dt", "0.002", "--format", "json"]
    assert main(argv) == 0
    result = json.loads(capsys.readouterr().out)
    e, h = result["electric"], result["hydraulic"]
    spent = sum(e["lines_J"].values())
    assert spent == pytest.approx(e["energy_J"], rel=5e-3)
    assert sum(h["lines_J"].values()) == pytest.approx(h["energy_J"], rel=5e-3)
    capacity = result["battery_kWh"] * 3.6e6
    assert e["hours_per_battery"] == pytest.approx(capacity / (e["energy_J"] / 6) / 3600)
    assert h["hours_per_battery"] == pytest.approx(capacity / (h["energy_J"] / 0.9 / 6) / 3600)
    assert e["tracking_error_m"] < 0.01 and not e["at_a_limit"]
    cycle = result["cycle"]
    assert cycle["factor"] == 3 and cycle["duration_s"] == pytest.approx(3 * 14.5, abs=0.01)
    assert cycle["hydraulic"]["energy_J"] > 0 and cycle["electric"]["energy_J"] > 0
    assert cycle["electric"]["tracking_error_m"] < 0.01 and not cycle["electric"]["at_a_limit"]
    for side in ("hydraulic", "electric"):
        book = cycle[side]
        assert sum(book["lines_J"].values()) == pytest.approx(book["energy_J"], rel=5e-3), side
    work = [
        cycle[side]["lines_J"]["work on the arm" if side == "hydraulic" else "arm"]
        for side in ("hydraulic", "electric")
    ]
    assert work[1] == pytest.approx(work[0], rel=0.02)  # one motion, two machines: one work


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--motor", "paper"], "this file has none"),
        (["--motor", "exakt"], "did you mean exact?"),
        (["--machine", "exact"], "needs hydraulic cylinders"),
        (["--period", "0.1"], "must be a period from 0.3 to 3600 s"),
        (["--cycle-factor", "0.5"], "must be a factor from 1 to 20"),
    ],
)
def test_bad_comparisons_are_one_line(argv, message, capsys):
    assert main(["compare", "--period", "6", "--cycle-factor", "3", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err
