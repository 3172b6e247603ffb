"""The package's shape: a small lazy top level, results that cannot be changed by accident,
and one version number."""

from __future__ import annotations

import ast
import importlib.metadata
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import excavator


def test_the_top_level_is_small_and_every_name_resolves():
    assert len(excavator.__all__) <= 30
    assert sorted(excavator.__all__) == sorted(excavator._LAZY)
    for name in excavator.__all__:
        assert getattr(excavator, name) is not None
    source = ast.parse(Path(excavator.__file__).read_text(encoding="utf-8"))
    checked = next(n for n in source.body if isinstance(n, ast.If))  # if TYPE_CHECKING:
    typed = {a.asname or a.name for n in checked.body for a in n.names}
    assert typed == set(excavator.__all__)


def test_import_excavator_imports_no_pinocchio():
    code = "import sys, excavator; print('pinocchio' in sys.modules, 'numpy' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out == ["False", "False"]


def test_version_is_single_sourced():
    assert importlib.metadata.version("excavator") == excavator.__version__


def test_results_cannot_be_written(loaded, move):
    sim_model = loaded
    results = [
        move,
        excavator.envelope(sim_model, 3),
        excavator.digging_forces(loaded.params, 5),
        excavator.lift_chart(loaded, np.array([2.0]), np.array([0.5])),
    ]
    for result in results:
        arrays = {k: v for k, v in vars(result).items() if isinstance(v, np.ndarray)}
        assert arrays, type(result).__name__
        for name, array in arrays.items():
            with pytest.raises(ValueError, match="read-only"):
                array[...] = 0
            assert not array.flags.writeable, name
    copy = move.force.copy()
    copy[0, 0] = 1.0  # a copy is the user's to change


def test_the_callers_arrays_stay_writable(loaded, move):
    q, qd, qdd = (np.array(x) for x in (move.q, move.qd, move.qdd))
    op = excavator.analyse(loaded, move.t, q, qd, qdd)
    assert not op.q.flags.writeable
    q[0, 0] = 0.0  # still the caller's own, writable array
    assert op.q[0, 0] == move.q[0, 0]
