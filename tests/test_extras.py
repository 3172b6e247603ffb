"""A missing extra is bad input, not a bug: every command and option that needs one says so
in one line, exit 2, before anything is written, folders included. The extras' imports are
refused in a subprocess by a ``sys.meta_path`` finder, as on a plain ``pip install .``."""

from __future__ import annotations

import subprocess
import sys

import pytest

BLOCKER = """
import sys
class Refuse:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in {blocked!r}:
            raise ModuleNotFoundError('No module named ' + repr(name), name=name)
sys.meta_path.insert(0, Refuse())
from excavator.cli import main
sys.exit(main({argv!r}))
"""

CASES = [
    ("plot", ["plot", "--output", "figures"], "figures"),
    ("plot", ["draw", "--output", "side.svg"], "side.svg"),
    ("plot", ["envelope", "--grid", "3", "--plot", "envelope.png"], "envelope.png"),
    ("plot", ["cycle", "--plot", "cycle.png"], "cycle.png"),
    ("engine", ["energy", "--duration", "0.01", "--output", "ledger.txt"], "ledger.txt"),
    (
        "engine",
        ["simulate", "--actuation", "hydraulic", "--duration", "0.01", "--output", "h.csv"],
        "h.csv",
    ),
    ("engine", ["cycle", "--actuation", "hydraulic", "--output", "c.txt"], "c.txt"),
    ("engine", ["synth-log", "--output", "log.csv"], "log.csv"),
    ("engine", ["simulate", "--batch", "2", "--duration", "0.01", "--output", "b.txt"], "b.txt"),
    ("engine", ["plot", "--actuation", "hydraulic", "--output", "figures"], "figures"),
    ("identify", ["identify", "log.csv", "--consistent"], "log.csv"),
    ("scale", ["sweep", "digging", "--output", "study"], "study"),
    ("scale", ["sweep", "digging", "--output", "study", "--serial"], "study"),
    ("scale", ["weigh", "a.csv", "b.csv", "--fit", "f.json", "--output", "f.parquet"], "f.parquet"),
    ("scale", ["weigh", "log.parquet", "--fit", "fit.json"], "log.parquet"),
    ("scale", ["tip-force", "log.mcap", "--map", "map.yaml"], "log.mcap"),
]
MODULES = {
    "plot": ("matplotlib",),
    "engine": ("casadi",),
    "identify": ("cvxpy", "clarabel"),
    "scale": ("distributed", "dask", "pyarrow", "mcap", "mcap_ros2"),
}


@pytest.mark.parametrize(
    ("extra", "argv", "target"), CASES, ids=[" ".join(c[1][:3]) for c in CASES]
)
def test_a_missing_extra_is_one_line_and_exit_2(extra, argv, target, tmp_path):
    code = BLOCKER.format(blocked=set(MODULES[extra]), argv=argv)
    result = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 2, result.stderr[-1500:]
    assert result.stdout == "" and result.stderr.count("\n") == 1, result.stderr
    assert f"needs the {extra} extra: pip install 'excavator[{extra}]'" in result.stderr
    assert f"excavator {argv[0]}: error:" in result.stderr
    assert not (tmp_path / target).exists() and list(tmp_path.iterdir()) == []
