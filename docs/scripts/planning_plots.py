"""The planning page's two figures, made by the commands a user types: the retimed move's
path speed and binding limits on the shipped pump, and the Pareto front of the dig-to-dump
motion (least energy against cycle time).

    python docs/scripts/planning_plots.py docs/

Run by hand (about half a minute), not by the tests.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from excavator.cli import main


def make(folder: Path) -> None:
    with tempfile.TemporaryDirectory() as scratch:
        motion = str(Path(scratch) / "retimed.csv")
        retime = ["retime", "--output", motion, "--plot", str(folder / "retime_limits.png")]
        pareto = ["optimise", "--pareto", "6", "--intervals", "30", "--plot"]
        for argv in (retime, [*pareto, str(folder / "pareto.png")]):
            if main([*argv, "--quiet"]) != 0:
                raise SystemExit(f"failed: excavator {' '.join(argv)}")


if __name__ == "__main__":
    make(Path(sys.argv[1] if len(sys.argv) > 1 else "docs"))
