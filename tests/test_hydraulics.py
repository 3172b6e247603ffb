"""Hydraulics: cylinder lengths (eqs. 20-29), analytic dl/dq, drawn pins, forces (eq. 19)."""

import numpy as np
import pytest

import excavator

# From the paper's formulas, as the docs' conventions page states them ("Numbers the tests
# check"): cylinder lengths over one period (m).
LENGTH_RANGES = [(0.883, 0.987), (1.065, 1.107), (1.227, 1.411), (1.082, 1.141)]
CYLINDER_ENDS = [("C1", "H1"), ("C2", "H2"), ("C3", "H3"), ("C4", "H4")]


def test_length_ranges_over_the_move_are_the_reading_notes(params):
    path = excavator.kinematics.move_path(np.linspace(0, 3, 3001))
    length, _ = excavator.hydraulics.cylinder_lengths(
        params, excavator.kinematics.inverse_kinematics(params, path.p)
    )
    for k, (low, high) in enumerate(LENGTH_RANGES):
        assert length[:, k].min() == pytest.approx(low, abs=6e-4)
        assert length[:, k].max() == pytest.approx(high, abs=6e-4)


def test_analytic_dl_dq_against_central_differences(params, random_poses):
    _, dl_dq = excavator.hydraulics.cylinder_lengths(params, random_poses)
    h = 1e-6
    for k in range(4):
        step = np.zeros(4)
        step[k] = h
        up, _ = excavator.hydraulics.cylinder_lengths(params, random_poses + step)
        down, _ = excavator.hydraulics.cylinder_lengths(params, random_poses - step)
        np.testing.assert_allclose((up[:, k] - down[:, k]) / (2 * h), dl_dq[:, k], atol=1e-8)
        other = [j for j in range(4) if j != k]
        assert np.abs(up[:, other] - down[:, other]).max() == 0.0  # the Jacobian is diagonal


def test_drawn_pins_span_the_closed_form_lengths(params, random_poses):
    length, _ = excavator.hydraulics.cylinder_lengths(params, random_poses)
    pins = excavator.hydraulics.pin_points(params, random_poses)
    for k, (cap, rod) in enumerate(CYLINDER_ENDS):
        drawn = np.linalg.norm(pins[rod] - pins[cap], axis=1)
        np.testing.assert_allclose(drawn, length[:, k], atol=1e-12)


def test_six_bar_closes(params, random_poses):
    c = params.cylinders["bucket"]
    pins = excavator.hydraulics.pin_points(params, random_poses)
    poses = excavator.kinematics.link_poses(params, random_poses)
    bucket_pin = poses["bucket"][1]
    for a, b, length in [
        ("B1", "H4", c["l_B1H4"]),
        ("B2", "H4", c["l_B2H4"]),
        ("B1", "C4", c["l_C4B1"]),
    ]:
        np.testing.assert_allclose(np.linalg.norm(pins[a] - pins[b], axis=1), length, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(pins["B1"] - bucket_pin, axis=1), c["l_3B1"])
    np.testing.assert_allclose(np.linalg.norm(pins["B2"] - bucket_pin, axis=1), c["l_3B2"])


def test_swing_cylinder_lies_in_the_horizontal_plane(params, random_poses):
    pins = excavator.hydraulics.pin_points(params, random_poses)
    assert np.abs(pins["C1"][:, 1]).max() == 0.0 and np.abs(pins["H1"][:, 1]).max() == 0.0


def test_virtual_power_at_every_sample(move):
    # eq. 19 is virtual work: the cylinders' power equals the joints' power
    np.testing.assert_allclose(
        (move.force * move.rate).sum(axis=1),
        (move.tau * move.qd).sum(axis=1),
        rtol=1e-12,
        atol=1e-9,
    )


def test_rates_are_time_derivatives_of_lengths(loaded):
    h = 1e-6
    mid = excavator.move_operation(loaded, samples=31, duration=3.0)
    ahead = excavator.kinematics.move_path(mid.t + h)
    behind = excavator.kinematics.move_path(mid.t - h)
    params = loaded.params
    up, _ = excavator.hydraulics.cylinder_lengths(
        params, excavator.kinematics.inverse_kinematics(params, ahead.p)
    )
    down, _ = excavator.hydraulics.cylinder_lengths(
        params, excavator.kinematics.inverse_kinematics(params, behind.p)
    )
    np.testing.assert_allclose((up - down) / (2 * h), mid.rate, atol=1e-8)


def test_dead_centre_is_reported_not_inf():
    tau = np.array([[1.0, 2.0, 3.0, 4.0], [1.0, 2.0, 3.0, 4.0]])
    dl_dq = np.array([[0.2, 0.2, -0.2, -0.1], [0.2, 0.0, -0.2, -0.1]])
    with pytest.raises(excavator.SingularPoseError, match="sample 1: the boom cylinder"):
        excavator.hydraulics.cylinder_forces(tau, dl_dq)


def test_six_bar_that_cannot_assemble_is_reported(edited_params):
    def long_link(raw):
        raw["cylinders"]["bucket"]["l_B2H4"]["value"] = 0.9  # longer than l_B1H4 + l_B1B2

    params = excavator.load_parameters(edited_params(long_link))  # geometry not yet checked
    q = np.array([[0.0, 0.5, -1.5, -1.9], [0.0, 0.5, -1.5, -2.0]])
    with pytest.raises(
        excavator.SingularPoseError, match="sample 0: the bucket's six-bar linkage cannot close"
    ):
        excavator.hydraulics.cylinder_lengths(params, q)
