"""An operation: the sliced, threaded pipeline equals the plain one, sample for sample."""

import numpy as np
import pytest

import excavator
from excavator.analysis.operation import CHUNK, _in_chunks


def test_large_operation_equals_its_pieces_computed_whole(loaded):
    n = 2 * CHUNK + 123
    op = excavator.move_operation(loaded, samples=n)
    params = loaded.params
    path = excavator.kinematics.move_path(np.linspace(0, 3, n))
    q = excavator.kinematics.inverse_kinematics(params, path.p)
    qd, qdd = excavator.kinematics.joint_rates(params, q, path.pd, path.pdd)
    tau = excavator.dynamics.inverse_dynamics(loaded, q, qd, qdd)
    length, dl_dq = excavator.hydraulics.cylinder_lengths(params, q)
    np.testing.assert_array_equal(op.q, q)
    # the pipeline takes cosines from the inverse kinematics' triangles: equal to round-off
    np.testing.assert_allclose(op.qdd, qdd, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(op.tau, tau, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(op.length, length, rtol=1e-14)
    np.testing.assert_allclose(
        op.force, excavator.hydraulics.cylinder_forces(tau, dl_dq), rtol=1e-11, atol=1e-7
    )


def test_errors_in_a_later_slice_name_the_global_sample(params):
    p = np.tile([[2.0, 0.76, 0.0]], (3 * CHUNK, 1))
    p[CHUNK + 5] = [5.0, 0.76, 0.0]
    with pytest.raises(excavator.ReachError, match=f"^path sample {CHUNK + 5}: point 3"):
        _in_chunks(2, lambda points: (excavator.kinematics.inverse_kinematics(params, points),), p)


def test_bad_sampling_is_a_clear_error(loaded):
    for samples, duration in [(1, 3.0), (10, 0.0), (10, float("nan")), (2.5, 3.0)]:
        with pytest.raises(excavator.ExcavatorError):
            excavator.move_operation(loaded, samples=samples, duration=duration)
