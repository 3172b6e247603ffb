"""The working ranges against a brute-force search over the joint limits, written here from
the side view of eqs. 1-3 (point 1 at l_01 (cos delta_L3, sin delta_L3) from point 0, each
link's chord turned by the sum of the joint angles before it)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from excavator.analysis.ranges import working_ranges
from excavator.cli import main
from excavator.machine.parameters import load_parameters

GRID = 121


@pytest.fixture(scope="module")
def brute(params):
    c, w = params.chain, params.whole_machine
    lower, upper = params.lower_limits[1:], params.upper_limits[1:]
    axes = [np.linspace(lo, hi, GRID) for lo, hi in zip(lower, upper, strict=True)]
    q2, q3, q4 = np.meshgrid(*axes, indexing="ij", sparse=True)
    boom, stick, bucket = q2, q2 + q3, q2 + q3 + q4
    pin_x = c["l_12"] * np.cos(boom) + c["l_23"] * np.cos(stick)
    pin_y = c["l_12"] * np.sin(boom) + c["l_23"] * np.sin(stick)
    x = pin_x + c["l_34"] * np.cos(bucket)
    y = pin_y + c["l_34"] * np.sin(bucket)
    foot_x, foot_y = c["l_01"] * math.cos(c["delta_L3"]), c["l_01"] * math.sin(c["delta_L3"])
    ground = -(w["swing_pin"][1] + foot_y)  # below point 1
    shift = w["swing_pin"][0] + foot_x  # point 1 ahead of the slew axis
    x, y = np.broadcast_arrays(x, y)
    step = max((hi - lo) / (GRID - 1) for lo, hi in zip(lower, upper, strict=True))
    slack = 3 * (c["l_12"] + c["l_23"] + c["l_34"]) * step  # how far the grid can miss by
    on_ground = np.abs(y - ground) < slack
    hanging = np.broadcast_to(np.sin(bucket), x.shape) <= 0
    return {
        "reach": (x.max() + shift, slack),
        "reach_at_ground": (x[on_ground].max() + shift, 2 * slack),
        "dig_depth": (ground - y.min(), slack),
        "dump_height": (y[hanging].max() - ground, slack),
    }


@pytest.mark.parametrize("name", ["reach", "reach_at_ground", "dig_depth", "dump_height"])
def test_each_range_is_the_brute_force_searchs_within_its_grid(params, brute, name):
    found = getattr(working_ranges(params), name)
    best, slack = brute[name]
    assert best - slack / 10 <= found <= best + slack, (found, best, slack)


def test_the_poses_reach_the_ranges_within_the_limits(params):
    ranges = working_ranges(params)
    for pose in ranges.poses.values():
        assert np.all(pose >= params.lower_limits - 1e-12)
        assert np.all(pose <= params.upper_limits + 1e-12)
    assert ranges.reach >= ranges.reach_at_ground > 0 and ranges.origin == "slew axis"


def test_ranges_command(capsys):
    assert main(["ranges", "--format", "json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["from"] == "slew axis" and record["reach_m"] > record["reach_at_ground_m"]


def test_ranges_need_the_ground(capsys, edited_params):
    path = edited_params(lambda raw: raw.pop("whole_machine"))
    assert main(["ranges", "--params", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "has neither ground nor whole_machine" in err


def test_a_ground_given_with_the_file(capsys, edited_params, params):
    """A file without a whole machine gives its ground itself, and distances from the boom
    foot."""

    def edit(raw):
        raw.pop("whole_machine")
        raw["ground"] = {"value": -0.789228749992888, "unit": "m", "symbol": "y_G"}

    with_ground = working_ranges(load_parameters(edited_params(edit)))
    whole = working_ranges(params)
    assert with_ground.origin == "boom foot"
    assert with_ground.dig_depth == pytest.approx(whole.dig_depth, abs=1e-9)
    shift = whole.reach - with_ground.reach
    assert whole.reach_at_ground - with_ground.reach_at_ground == pytest.approx(shift, abs=1e-9)
