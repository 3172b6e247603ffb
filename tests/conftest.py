"""Shared fixtures: the paper's machine with and without its load, and its move operation."""

from __future__ import annotations

import os

if "PYTEST_XDIST_WORKER" in os.environ:  # one core per worker: OpenMP would fight the others
    os.environ.setdefault("OMP_NUM_THREADS", "1")
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

import excavator

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))  # chromium.py
# compiled engines go to a cache of the test run's own, not the user's (processes inherit it)
os.environ.setdefault("XDG_CACHE_HOME", tempfile.mkdtemp(prefix="excavator-test-cache-"))


@pytest.fixture(scope="session")
def params() -> excavator.Parameters:
    return excavator.load_parameters()


@pytest.fixture(scope="session")
def loaded() -> excavator.ExcavatorModel:
    return excavator.load_model(payload="sae")


@pytest.fixture(scope="session")
def unloaded() -> excavator.ExcavatorModel:
    return excavator.load_model(payload="none")


@pytest.fixture(scope="session")
def move(loaded) -> excavator.Operation:
    return excavator.move_operation(loaded)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)


@pytest.fixture
def random_poses(params, rng) -> np.ndarray:
    """200 poses drawn uniformly inside the joint limits (rad)."""
    return rng.uniform(params.lower_limits, params.upper_limits, size=(200, 4))


@pytest.fixture
def edited_params(tmp_path) -> Callable[[Callable[[dict[str, Any]], None]], Path]:
    """Write a copy of the paper's parameter file with one edit applied to its raw YAML."""

    def write(edit: Callable[[dict[str, Any]], None]) -> Path:
        raw = yaml.safe_load(excavator.default_parameter_file().read_text(encoding="utf-8"))
        edit(raw)
        path = tmp_path / "edited.yaml"
        path.write_text(yaml.safe_dump(raw, allow_unicode=True), encoding="utf-8")
        return path

    return write


@dataclass(frozen=True)
class HandCircuit:
    """The circuit by hand, from the parameter file's raw numbers (mm, MPa), not through the
    package's parser: piston areas ``cap`` and ``annulus`` (m^2, each (4,), swing, boom,
    stick, bucket) and the ``relief`` pressure (Pa)."""

    cap: np.ndarray
    annulus: np.ndarray
    relief: float


@pytest.fixture(scope="session")
def by_hand() -> HandCircuit:
    raw = yaml.safe_load(excavator.default_parameter_file().read_text(encoding="utf-8"))
    cylinders = [raw["cylinders"][name] for name in ("swing", "boom", "stick", "bucket")]
    bore = np.array([c["bore"]["value"] for c in cylinders]) / 1e3
    rod = np.array([c["rod"]["value"] for c in cylinders]) / 1e3
    relief = raw["circuit"]["relief_pressure"]["value"] * 1e6
    return HandCircuit(np.pi / 4 * bore**2, np.pi / 4 * (bore**2 - rod**2), relief)


@pytest.fixture(scope="session")
def quiet_params(tmp_path_factory) -> Path:
    """The paper's parameter file with the seals' friction and leakage off (1e-9 of their
    units): the arm and its oil alone, for the hydraulic and identification checks. The
    bristles' stiffness goes too: their presliding floor alone (sigma_0 PRESLIDING, 0.3 N
    at the file's 300 N/mm) is a friction a noise-free fit finds."""
    raw = yaml.safe_load(excavator.default_parameter_file().read_text(encoding="utf-8"))
    seals = raw["hydraulics"]["seals"]
    for key in ("coulomb", "coulomb_per_pressure", "viscous", "leakage", "bristle_stiffness"):
        seals[key]["value"] = 1e-9
    seals["breakaway"]["value"] = 1.0
    path = tmp_path_factory.mktemp("quiet") / "quiet.yaml"
    path.write_text(yaml.safe_dump(raw, allow_unicode=True), encoding="utf-8")
    return path
