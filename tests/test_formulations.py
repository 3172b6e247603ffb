"""The paper's three formulations (eqs. 8-18, payload by eq. 32) against Pinocchio's RNEA."""

import os
import sysconfig
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import excavator
from excavator.dynamics.formulations import FORMULATIONS, Chain

ROBOTS = Path(
    sysconfig.get_paths()["purelib"], "cmeel.prefix", "share", "example-robot-data", "robots"
)
OTHER_ROBOTS = {
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "double_pendulum": "double_pendulum_description/urdf/double_pendulum.urdf",
}


def _relative_error(tau, reference):
    return np.abs(tau - reference).max() / np.abs(reference).max()


@pytest.mark.parametrize("method", list(FORMULATIONS))
def test_loaded_move_operation_matches_rnea(loaded, move, method):
    tau = excavator.dynamics.inverse_dynamics(loaded, move.q, move.qd, move.qdd, method=method)
    assert _relative_error(tau, move.tau) < 1e-9


@pytest.mark.parametrize("method", list(FORMULATIONS))
def test_random_states_with_and_without_payload(loaded, unloaded, random_poses, rng, method):
    qd, qdd = rng.normal(scale=2.0, size=(2, *random_poses.shape))
    for model in (loaded, unloaded):
        reference = excavator.dynamics.inverse_dynamics(model, random_poses, qd, qdd)
        tau = excavator.dynamics.inverse_dynamics(model, random_poses, qd, qdd, method=method)
        assert _relative_error(tau, reference) < 1e-9


def test_payload_enters_as_a_point_mass(loaded):
    chain, points = excavator.dynamics.formulation_chain(loaded)
    assert len(points) == 1 and points[0].mass == pytest.approx(86.78, abs=5e-3)
    assert chain.masses[3] == pytest.approx(42.56)  # Table 2: the bucket alone
    np.testing.assert_allclose(np.linalg.norm(points[0].lever), 0.29)  # l_3CG4, Table 1


def _robot(name):
    path = ROBOTS / OTHER_ROBOTS[name]
    if not path.exists():
        if os.environ.get("CI"):
            pytest.fail(f"example-robot-data is missing in CI: {path}")
        pytest.skip("example-robot-data is not installed")
    return pin.buildModelFromUrdf(str(path))


@pytest.mark.parametrize("robot", list(OTHER_ROBOTS))
@pytest.mark.parametrize("method", list(FORMULATIONS))
def test_other_robots_match_rnea(robot, method, rng):
    model = _robot(robot)
    data = model.createData()
    q, qd, qdd = rng.uniform(-np.pi, np.pi, size=(3, 100, model.nq))
    reference = np.array([pin.rnea(model, data, *s) for s in zip(q, qd, qdd, strict=True)])
    tau = FORMULATIONS[method](Chain.from_model(model), q, qd, qdd)
    assert _relative_error(tau, reference) < 1e-9


def test_kinematics_velocities_are_derivatives_of_positions(rng):
    model = _robot("ur5")
    chain = Chain.from_model(model)
    q, qd = rng.uniform(-2, 2, size=(2, 20, model.nq))
    h = 1e-6
    kin = excavator.dynamics.formulations.kinematics(chain, q, qd, np.zeros_like(q))
    ahead = excavator.dynamics.formulations.kinematics(chain, q + h * qd, qd, np.zeros_like(q))
    behind = excavator.dynamics.formulations.kinematics(chain, q - h * qd, qd, np.zeros_like(q))
    np.testing.assert_allclose((ahead.com - behind.com) / (2 * h), kin.com_v, atol=1e-8)


def test_non_revolute_chains_are_refused():
    model = pin.buildSampleModelHumanoidRandom()
    with pytest.raises(ValueError, match="only revolute joints"):
        Chain.from_model(model)


def test_unknown_method_is_a_clear_error(loaded, move):
    with pytest.raises(excavator.ExcavatorError, match="unknown method 'newton'"):
        excavator.dynamics.inverse_dynamics(loaded, move.q, move.qd, move.qdd, method="newton")
