"""Inverse dynamics: identities between Pinocchio's algorithms, energy, and the payload (eq. 32)."""

import numpy as np
import pinocchio as pin

import excavator
from excavator.kinematics.frames import WORLD_FROM_PAPER


def test_gravity_is_rnea_at_rest(loaded, random_poses):
    zero = np.zeros_like(random_poses)
    np.testing.assert_allclose(
        excavator.dynamics.gravity_torques(loaded, random_poses),
        excavator.dynamics.inverse_dynamics(loaded, random_poses, zero, zero),
        atol=1e-9,
    )


def test_crba_times_acceleration_is_rnea_minus_gravity(loaded, random_poses, rng):
    a = rng.normal(size=random_poses.shape)
    zero = np.zeros_like(a)
    mass = excavator.dynamics.mass_matrix(loaded, random_poses)
    inertial = excavator.dynamics.inverse_dynamics(
        loaded, random_poses, zero, a
    ) - excavator.dynamics.inverse_dynamics(loaded, random_poses, zero, zero)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", mass, a), inertial, atol=1e-9)


def test_mass_matrix_is_symmetric_positive_definite(loaded, random_poses):
    mass = excavator.dynamics.mass_matrix(loaded, random_poses)
    np.testing.assert_array_equal(mass, np.swapaxes(mass, 1, 2))
    assert np.linalg.eigvalsh(mass).min() > 0


def test_coriolis_term_is_rnea_minus_gravity_at_zero_acceleration(loaded, random_poses, rng):
    qd = rng.normal(size=random_poses.shape)
    zero = np.zeros_like(qd)
    c = excavator.dynamics.coriolis_matrix(loaded, random_poses, qd)
    expected = excavator.dynamics.inverse_dynamics(
        loaded, random_poses, qd, zero
    ) - excavator.dynamics.gravity_torques(loaded, random_poses)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", c, qd), expected, atol=1e-9)


def test_batch_rnea_equals_a_loop_of_pin_rnea(loaded, random_poses, rng):
    qd, qdd = rng.normal(size=(2, *random_poses.shape))
    batch = excavator.dynamics.inverse_dynamics(loaded, random_poses, qd, qdd)
    loop = [
        pin.rnea(loaded.model, loaded.data, *x) for x in zip(random_poses, qd, qdd, strict=True)
    ]
    np.testing.assert_allclose(batch, loop, rtol=0, atol=1e-10)


def test_net_actuator_work_over_a_period_is_zero(move):
    # The path is periodic and the model conservative: the integral of tau . qd vanishes.
    power = (move.tau * move.qd).sum(axis=1)
    dt = move.t[1] - move.t[0]
    net = np.trapezoid(power, dx=dt)
    gross = np.trapezoid(np.abs(power), dx=dt)
    assert gross > 100.0  # J: the arm really works
    assert abs(net) < 1e-9 * gross


def test_actuator_work_equals_energy_change(loaded):
    op = excavator.move_operation(loaded, samples=6001, duration=1.7)
    energy = np.array(
        [
            pin.computeKineticEnergy(loaded.model, loaded.data, q, v)
            + pin.computePotentialEnergy(loaded.model, loaded.data, q)
            for q, v in zip(op.q, op.qd, strict=True)
        ]
    )
    power = (op.tau * op.qd).sum(axis=1)
    work = np.concatenate([[0.0], np.cumsum((power[1:] + power[:-1]) / 2 * np.diff(op.t))])
    assert np.abs(energy - energy[0] - work).max() < 1e-5 * np.abs(work).max()


def test_payload_adds_eq32_torques(loaded, unloaded, random_poses, rng):
    # eq. 32: tau_C = J_C^T m_C (a_CG4 - g) for a point mass at the bucket's centre of mass
    qd, qdd = rng.normal(size=(2, *random_poses.shape))
    extra = excavator.dynamics.inverse_dynamics(
        loaded, random_poses, qd, qdd
    ) - excavator.dynamics.inverse_dynamics(unloaded, random_poses, qd, qdd)
    model, data = unloaded.model, unloaded.data
    frame = model.getFrameId("payload")
    local = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    gravity = np.array([0, 0, -loaded.params.gravity])
    for i, (q, v, a) in enumerate(zip(random_poses, qd, qdd, strict=True)):
        pin.forwardKinematics(model, data, q, v, a)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        jac = pin.getFrameJacobian(model, data, frame, local)[:3]
        acc = pin.getFrameClassicalAcceleration(model, data, frame, local).linear
        np.testing.assert_allclose(
            extra[i], loaded.payload_mass * jac.T @ (acc - gravity), atol=1e-8
        )


def test_gravity_points_down_the_papers_y_axis(loaded):
    np.testing.assert_allclose(
        WORLD_FROM_PAPER.T @ loaded.model.gravity.linear, [0, -9.81, 0], atol=1e-15
    )


def test_one_state_is_a_batch_of_one(loaded, move):
    tau = excavator.dynamics.inverse_dynamics(loaded, move.q[0], move.qd[0], move.qdd[0])
    assert tau.shape == (1, 4)
    np.testing.assert_allclose(tau[0], move.tau[0], rtol=1e-12)
