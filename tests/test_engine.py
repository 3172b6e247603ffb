"""The step engine against Pinocchio and the closed forms, compiled against uncompiled, a
simulation against the package's, and its cache."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

pytest.importorskip("casadi")

import excavator
from excavator.analysis.simulation import ComputedTorque, move_reference, simulate
from excavator.engine import NO_COMPILER, build_engine, rollout


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return tmp_path / "cache" / "excavator"


@pytest.fixture
def engine(loaded, cache):
    return build_engine(loaded)


def _states(params, rng, n=50):
    q = rng.uniform(params.lower_limits, params.upper_limits, size=(n, 4))
    return q, rng.normal(size=(n, 4)), rng.normal(size=(n, 4))


def _relative(a, b):
    return np.abs(np.asarray(a, float).ravel() - b).max() / max(np.abs(b).max(), 1e-12)


@pytest.mark.parametrize("payload", [0.0, 86.78, 250.0])
def test_engine_dynamics_are_pinocchios(engine, loaded, rng, payload):
    """RNEA, CRBA and ABA at random states, for payloads the engine takes at runtime."""
    model = excavator.load_model(payload=payload)
    for q, qd, qdd in zip(*_states(model.params, rng), strict=True):
        tau = pin.rnea(model.model, model.data, q, qd, qdd)
        assert _relative(engine.inverse_dynamics(q, qd, qdd, payload), tau) < 1e-9
        mass = pin.crba(model.model, model.data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        assert _relative(engine.mass_matrix(q, payload), mass.ravel(order="F")) < 1e-9
        qdd_pin = pin.aba(model.model, model.data, q, qd, tau)
        assert _relative(engine.forward_dynamics(q, qd, tau, payload), qdd_pin) < 1e-9


def test_engine_cylinders_are_the_closed_forms(engine, params, random_poses):
    length, dl_dq = excavator.hydraulics.cylinder_lengths(params, random_poses)
    for q, ell, jac in zip(random_poses, length, dl_dq, strict=True):
        got_length, got_jac = engine.cylinders(q)
        assert np.abs(np.array(got_length).ravel() - ell).max() < 1e-12  # m
        assert np.abs(np.array(got_jac).ravel() - jac).max() < 1e-12  # m/rad


def _run(engine, model, steps=3000, dt=1e-3):
    reference = move_reference(model.params, dt, steps)
    x0 = np.concatenate([reference.q[0] + np.radians(2), reference.qd[0]])
    return reference, rollout(
        engine, reference, x0, steps, model.payload_mass, model.payload_mass, 400.0, 40.0
    )


def test_a_simulation_through_the_engine_is_the_packages(engine, loaded):
    """3 s of the move, tracked from 2 deg off: the engine's RK4 and controller against the
    package's, stepped with Pinocchio's ABA."""
    reference, (states, forces) = _run(engine, loaded)
    sim = simulate(
        loaded,
        ComputedTorque(loaded),
        reference,
        reference.q[0] + np.radians(2),
        reference.qd[0],
        3000,
    )
    assert np.abs(states[:, :4] - sim.q).max() < 1e-9  # rad
    assert np.abs(forces - sim.force[:-1]).max() < 1e-6 * np.abs(sim.force).max()


def test_compiled_and_uncompiled_agree(engine, loaded, monkeypatch, capsys):
    assert engine.compiled
    monkeypatch.setenv(NO_COMPILER, "1")
    plain = build_engine(loaded)
    assert not plain.compiled
    assert "runs uncompiled" in capsys.readouterr().err
    _, (compiled_states, compiled_forces) = _run(engine, loaded, steps=300)
    _, (plain_states, plain_forces) = _run(plain, loaded, steps=300)
    np.testing.assert_allclose(plain_states, compiled_states, rtol=0, atol=1e-12)
    np.testing.assert_allclose(plain_forces, compiled_forces, rtol=1e-12, atol=1e-9)


def test_the_cache_builds_once_per_machine(engine, loaded, cache, edited_params):
    library = engine.library
    assert library is not None and library.parent == cache and library.is_file()
    first = library.stat().st_mtime_ns
    again = build_engine(loaded)
    assert again.library == library and library.stat().st_mtime_ns == first  # no recompile

    def heavier_boom(raw):
        raw["links"]["boom"]["mass"]["value"] = 180.0

    other = build_engine(excavator.load_model(edited_params(heavier_boom)))
    assert other.library != library and other.library.is_file()  # a new machine: compiled


def test_a_corrupt_cache_entry_is_built_again(cache):
    """Across processes, as a user meets it: one run fills the cache, the entry is then
    overwritten with garbage, and the next run rebuilds it and computes right. (Within one
    process the library is mapped, and stays as it was loaded.)"""
    code = (
        "import excavator, numpy as np; from excavator.engine import build_engine; "
        "m = excavator.load_model(); e = build_engine(m); "
        "print(e.library, float(e.inverse_dynamics(np.zeros(4), np.zeros(4), "
        "np.zeros(4), m.payload_mass)[1]))"
    )

    def run() -> tuple[Path, float]:
        out = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            check=True,
            env={**os.environ, "XDG_CACHE_HOME": str(cache.parent)},
        )
        path, value = out.stdout.split()
        return Path(path), float(value)

    library, first = run()
    library.write_bytes(b"not a library")
    again, second = run()
    model = excavator.load_model()
    expected = pin.rnea(model.model, model.data, np.zeros(4), np.zeros(4), np.zeros(4))[1]
    assert again == library and first == second == pytest.approx(expected, rel=1e-9)
    assert library.stat().st_size > 1000
