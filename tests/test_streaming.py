"""Streaming: the operation, the envelope, the simulation and the report computed in pieces
equal the same computed whole, so that bounded memory costs nothing in the numbers."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest

import excavator
from excavator.analysis.envelope import envelope, envelope_extremes
from excavator.analysis.operation import move_operation_chunks, sample_times
from excavator.analysis.simulation import (
    ComputedTorque,
    joined,
    move_reference,
    simulate,
    simulate_pieces,
)
from excavator.budget import set_budget
from excavator.io.tables import Report, Totals, write_report, write_simulation


@pytest.mark.parametrize(("samples", "duration"), [(2, 3.0), (301, 3.0), (1000, 7.3)])
def test_sample_times_are_linspace_piece_by_piece(samples, duration):
    whole = np.linspace(0.0, duration, samples)
    pieces = np.concatenate(
        [sample_times(samples, duration, a, min(a + 97, samples)) for a in range(0, samples, 97)]
    )
    assert (pieces == whole).all()  # bit for bit


def test_move_operation_in_pieces_equals_it_whole(loaded):
    whole = excavator.move_operation(loaded, 1000)
    pieces = list(move_operation_chunks(loaded, 1000, chunk=128))
    assert len(pieces) == 8
    for name in ("t", "q", "qd", "qdd", "tau", "length", "force"):
        np.testing.assert_array_equal(
            np.concatenate([getattr(p, name) for p in pieces]), getattr(whole, name)
        )


def test_report_in_pieces_equals_it_whole(loaded):
    """Peaks, energies and broken limits gathered piece by piece equal the whole-array
    definitions (Feasibility.violations, np.trapezoid)."""
    op = excavator.move_operation(loaded, 1000, tip_force=np.array([0.0, -9e3, 0.0]))
    report = Report.of(loaded.params, op)
    totals = Totals()
    for piece in move_operation_chunks(
        loaded, 1000, tip_force=np.array([0.0, -9e3, 0.0]), chunk=77
    ):
        totals.add(Report.of(loaded.params, piece))
    assert [v.__dict__ for v in totals.violations] == [
        v.__dict__ for v in report.feasibility.violations(op.t)
    ]
    assert totals.violations  # the tip force breaks a limit, so the merge is exercised
    np.testing.assert_allclose(
        totals.delivered, np.trapezoid(np.maximum(report.duty.power, 0), op.t, axis=0), rtol=1e-12
    )
    np.testing.assert_allclose(
        totals.returned, np.trapezoid(np.minimum(report.duty.power, 0), op.t, axis=0), rtol=1e-12
    )
    for k, row in enumerate(totals.peak_rows()):
        assert row["push"] == (op.force[:, k].max() if op.force[:, k].max() > 0 else None)


@pytest.mark.parametrize("fmt", ["table", "csv", "json", "markdown"])
def test_written_report_does_not_depend_on_the_pieces(loaded, fmt):
    def text(chunk: int) -> str:
        out = io.StringIO()
        write_report(
            out, loaded.params, move_operation_chunks(loaded, 500, chunk=chunk), fmt, "title"
        )
        return out.getvalue()

    whole = text(500)
    assert text(33) == whole
    if fmt == "json":
        rows = json.loads(whole)
        assert len(rows) == 500 and rows[0]["t"] == 0.0


def test_envelope_extremes_equal_the_whole_envelope(loaded):
    whole = envelope(loaded, 17)
    extremes = envelope_extremes(loaded, 17)
    assert extremes.poses == len(whole.q) == 17**3
    for k in range(4):
        np.testing.assert_array_equal(extremes.push_q[k], whole.q[whole.worst_push[k]])
        np.testing.assert_array_equal(extremes.pull_q[k], whole.q[whole.worst_pull[k]])
        assert extremes.push[k] == whole.force[whole.worst_push[k], k]
    heat = np.abs(whole.force).reshape(17, 17, 17, 4).max(axis=2)
    np.testing.assert_array_equal(extremes.heat, heat)


def test_simulation_in_pieces_equals_it_whole(loaded):
    dt, steps = 2e-3, 150
    reference = move_reference(loaded.params, dt, steps)
    controller = ComputedTorque(loaded)
    start = reference.q[0] + np.radians(2)
    whole = simulate(loaded, controller, reference, start, reference.qd[0], steps)
    pieces = list(
        simulate_pieces(
            loaded, controller, reference.piece, start, reference.qd[0], steps, chunk=40
        )
    )
    assert len(pieces) == 4
    together = joined(pieces)
    for name in ("t", "q", "qd", "force", "tau", "error"):
        np.testing.assert_array_equal(getattr(together, name), getattr(whole, name))
    streamed = move_reference(loaded.params, dt, 79, 40)  # the reference of one piece alone
    np.testing.assert_array_equal(streamed.q, reference.q[40:80])


def test_written_simulation_does_not_depend_on_the_pieces(loaded):
    dt, steps = 5e-3, 90
    reference = move_reference(loaded.params, dt, steps)
    controller = ComputedTorque(loaded)

    def text(chunk: int, fmt: str) -> str:
        out = io.StringIO()
        pieces = simulate_pieces(
            loaded, controller, reference.piece, reference.q[0], reference.qd[0], steps, chunk=chunk
        )
        write_simulation(out, pieces, fmt, dt, "title", lambda totals: f"{totals.late}")
        return out.getvalue()

    for fmt in ("table", "csv"):
        assert text(7, fmt) == text(steps + 1, fmt)


def test_memory_budget_refuses_a_whole_operation_before_allocating(loaded):
    set_budget(1 << 20)
    try:
        # 10^6 samples at BYTES_PER_SAMPLE = 4096 bytes: 4.096e9 / 2^30 = 3.8 GiB
        with pytest.raises(excavator.ExcavatorError, match=r"would need about 3\.8 GiB"):
            excavator.move_operation(loaded, 1_000_000)
        assert next(move_operation_chunks(loaded, 1_000_000, chunk=10)).t.shape == (10,)
    finally:
        set_budget(None)
