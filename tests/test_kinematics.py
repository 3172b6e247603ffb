"""Kinematics: the inverse kinematics of eqs. 34-39 against Pinocchio's forward kinematics."""

import numpy as np
import pinocchio as pin
import pytest

import excavator
from excavator.kinematics.frames import WORLD_FROM_PAPER

# From the paper's formulas, as the docs' conventions page states them ("Numbers the tests
# check"): extremes over one period (deg).
ANGLE_RANGES = [(-12.17, 12.17), (38.34, 48.67), (-128.55, -84.99), (-133.36, -100.12)]


def _path(samples=3001):
    return excavator.kinematics.move_path(
        np.linspace(0.0, excavator.kinematics.MOVE_PERIOD, samples)
    )


def test_forward_of_inverse_kinematics_is_eq33(loaded, params):
    path = _path()
    q = excavator.kinematics.inverse_kinematics(params, path.p)
    points = excavator.dynamics.point_positions(loaded, q)
    assert np.abs(points[:, 3] - path.p).max() < 1e-9
    assert np.abs(points[:, 0]).max() < 1e-12  # point 0 is the origin of frame I


def test_joint_angle_ranges_are_the_reading_notes(params):
    q = np.degrees(excavator.kinematics.inverse_kinematics(params, _path().p))
    for k, (low, high) in enumerate(ANGLE_RANGES):
        assert q[:, k].min() == pytest.approx(low, abs=0.006)
        assert q[:, k].max() == pytest.approx(high, abs=0.006)
    np.testing.assert_allclose(q[:, 1] + q[:, 2] + q[:, 3], -180.0, atol=1e-9)  # eq. 39


def test_path_derivatives_are_exact():
    t, h = np.linspace(0, 3, 97), 1e-5
    p, pd, pdd = (
        _path_at(t),
        excavator.kinematics.move_path(t).pd,
        excavator.kinematics.move_path(t).pdd,
    )
    np.testing.assert_allclose((_path_at(t + h) - _path_at(t - h)) / (2 * h), pd, atol=1e-8)
    np.testing.assert_allclose(
        (excavator.kinematics.move_path(t + h).pd - excavator.kinematics.move_path(t - h).pd)
        / (2 * h),
        pdd,
        atol=1e-7,
    )
    assert np.allclose(p[0], p[-1]) and np.allclose(pd[0], pd[-1])  # one period: 3 s


def _path_at(t):
    return excavator.kinematics.move_path(t).p


def test_joint_rates_against_finite_differences_of_the_inverse_kinematics(params):
    t, h = np.linspace(0, 3, 151), 1e-5
    path = excavator.kinematics.move_path(t)
    q = excavator.kinematics.inverse_kinematics(params, path.p)
    qd, qdd = excavator.kinematics.joint_rates(params, q, path.pd, path.pdd)
    ik = lambda s: excavator.kinematics.inverse_kinematics(params, _path_at(s))  # noqa: E731
    np.testing.assert_allclose((ik(t + h) - ik(t - h)) / (2 * h), qd, atol=1e-7)

    def rates(s):
        ps = excavator.kinematics.move_path(s)
        return excavator.kinematics.joint_rates(params, ik(s), ps.pd, ps.pdd)[0]

    np.testing.assert_allclose((rates(t + h) - rates(t - h)) / (2 * h), qdd, atol=1e-6)


def test_point3_jacobian_and_drift_match_pinocchio(loaded, params, random_poses, rng):
    model, data = loaded.model, loaded.data
    frame = model.getFrameId("point_3")
    qd = rng.normal(size=random_poses.shape)
    jac = excavator.kinematics.point3_jacobian(params, random_poses)
    drift = excavator.kinematics.point3_drift(params, random_poses, qd)
    frame_type = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for i, (q, v) in enumerate(zip(random_poses, qd, strict=True)):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        j_world = pin.getFrameJacobian(model, data, frame, frame_type)[:3]
        np.testing.assert_allclose(WORLD_FROM_PAPER.T @ j_world[:, :3], jac[i], atol=1e-12)
        assert np.abs(j_world[:, 3]).max() < 1e-12  # point 3 lies on the bucket joint's axis
        pin.forwardKinematics(model, data, q, v, np.zeros(4))
        a = pin.getFrameClassicalAcceleration(model, data, frame, frame_type).linear
        np.testing.assert_allclose(WORLD_FROM_PAPER.T @ a, drift[i], atol=1e-11)


def test_link_poses_match_pinocchio(loaded, params, random_poses):
    poses = excavator.kinematics.link_poses(params, random_poses)
    model, data = loaded.model, loaded.data
    for i, q in enumerate(random_poses[:50]):
        pin.framesForwardKinematics(model, data, q)
        for link, (rotation, origin) in poses.items():
            placement = data.oMf[model.getFrameId(link, pin.FrameType.BODY)]
            np.testing.assert_allclose(
                WORLD_FROM_PAPER.T @ placement.rotation, rotation[i], atol=1e-12
            )
            np.testing.assert_allclose(
                WORLD_FROM_PAPER.T @ placement.translation, origin[i], atol=1e-12
            )


@pytest.mark.parametrize(
    ("point", "reason"),
    [
        ([4.0, 0.76, 0.0], "beyond the stretched arm"),
        ([0.05, 0.76, 0.0], "not ahead of the boom foot"),
        ([1.2, 0.5, 0.0], "outside its limits"),
    ],
)
def test_unreachable_point_names_sample_and_reason(params, point, reason):
    p = np.array([[2.0, 0.76, 0.0], point])
    with pytest.raises(excavator.ReachError, match=f"path sample 1: .*{reason}"):
        excavator.kinematics.inverse_kinematics(params, p)


def test_closed_form_inverse_of_the_point3_jacobian(params, random_poses, rng):
    b = rng.normal(size=(len(random_poses), 3))
    kin, rates = excavator.kinematics, excavator.kinematics.rates
    arm = rates._arm(params, kin.pose(random_poses))
    x = rates._solve(arm, rates._planar_det(arm), b)
    jac = excavator.kinematics.point3_jacobian(params, random_poses)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", jac, x), b, atol=1e-10)


def test_singular_arm_is_reported(params):
    stretched = np.array([[0.0, 0.3, -1.0, -2.0], [0.0, 0.3, 0.0, -2.0]])
    with pytest.raises(excavator.ReachError, match="path sample 1: the arm is singular"):
        excavator.kinematics.joint_rates(params, stretched, np.ones((2, 3)), np.ones((2, 3)))


def test_inverse_pose_trigonometry_is_that_of_its_angles(params):
    at = excavator.kinematics.inverse_pose(params, _path().p)
    np.testing.assert_allclose(at.cos, np.cos(at.q), atol=1e-12)
    np.testing.assert_allclose(at.sin, np.sin(at.q), atol=1e-12)
