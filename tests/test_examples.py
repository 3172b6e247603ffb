"""The examples run as a user would run them, and print what the README shows."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.parametrize("script", ["move_operation.py", "own_trajectory.py"])
def test_example_runs(script):
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / script)],
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    assert "kN" in result.stdout


def test_move_operation_example_prints_the_papers_load():
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / "move_operation.py")],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "payload 86.78 kg" in result.stdout and "payload  0.00 kg" in result.stdout
