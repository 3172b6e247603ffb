"""An operation: a joint trajectory carried through dynamics and hydraulics, all samples at once.

``move_operation`` is the paper's loaded move operation (eq. 33, eqs. 34-39, eq. 19);
``analyse`` does the same for any trajectory (t, q, qd, qdd). The NumPy stages run over
slices of CHUNK samples, which stay in cache, on the model's threads (NumPy releases the
GIL); the RNEA runs over the whole batch in Pinocchio's own threads.

``move_operation_chunks`` yields the move operation in pieces of STREAM_CHUNK samples, so
that a command can compute and write any number of samples in bounded memory; the whole
operation at once is checked against the memory budget first.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import partial

import numpy as np

from excavator.budget import require
from excavator.dynamics.algorithms import inverse_dynamics
from excavator.dynamics.model import ExcavatorModel
from excavator.errors import ExcavatorError, SampleError
from excavator.frozen import Frozen
from excavator.hydraulics.cylinders import cylinder_lengths, pose_lengths
from excavator.hydraulics.forces import cylinder_forces, extension_rates
from excavator.kinematics.frames import tip_force_torques
from excavator.kinematics.inverse import inverse_pose
from excavator.kinematics.path import MOVE_PERIOD, machine_move, move_path
from excavator.kinematics.rates import pose_rates
from excavator.machine.parameters import Parameters

__all__ = [
    "BYTES_PER_SAMPLE",
    "CHUNK",
    "FINE_STEP",
    "STREAM_CHUNK",
    "Operation",
    "analyse",
    "fine_samples",
    "move_operation",
    "move_operation_chunks",
    "sample_times",
]

CHUNK = 16384
"""Samples per slice of the NumPy stages: about 128 kB an array, small enough for the cache."""
STREAM_CHUNK = 65536
"""Samples per piece of a streamed operation: four slices of CHUNK."""
FINE_STEP = 1e-3
"""Time (s) between the samples a summary's peaks and energies are taken from, whatever is
printed: 1 ms, over a hundred samples in the fastest of the move's cylinder cycles."""
MAX_FINE = 1_000_001
"""Most samples of that fine motion: beyond 1000 s of it, its step grows past FINE_STEP."""
BYTES_PER_SAMPLE = 4096
"""Memory (bytes) that one sample of a whole operation takes at its peak, with its report:
measured about 2.6 kB, rounded up."""


@dataclass(frozen=True, repr=False)
class Operation(Frozen):
    """A trajectory and what it costs, sample by sample.

    ``t`` (N,) in s. Each of the others is (N, 4), column k for joint/cylinder k (swing,
    boom, stick, bucket): ``q`` (rad), ``qd`` (rad/s), ``qdd`` (rad/s^2), ``tau`` joint
    torque (N m), ``length`` cylinder length (m), ``dl_dq`` (m/rad), ``rate`` cylinder
    extension rate (m/s) and ``force`` cylinder force (N, positive pushing).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    length: np.ndarray
    dl_dq: np.ndarray
    rate: np.ndarray
    force: np.ndarray

    def _repr_html_(self) -> str:
        """The peaks, as a notebook shows the operation."""
        from excavator.analysis.summary import peaks_html

        span = f"{len(self.t)} samples over {self.t[-1] - self.t[0]:g} s"
        return peaks_html(self.t, self.force, f"Operation: {span}")


def _in_chunks(
    threads: int, stage: Callable[..., tuple[np.ndarray, ...]], *arrays: np.ndarray
) -> tuple[np.ndarray, ...]:
    """``stage(*arrays)`` for a stage returning a tuple of arrays, computed slice by slice.

    Each worker writes its slice of the results into arrays allocated once, while the slice
    is still in cache; errors name the sample's index in the whole trajectory.
    """
    n = len(arrays[0])
    if n <= CHUNK:
        return stage(*arrays)
    probe = stage(*(a[:1] for a in arrays))  # the results' shapes and types
    outputs = tuple(np.empty((n, *x.shape[1:]), dtype=x.dtype, order="F") for x in probe)

    def run(start: int) -> None:
        try:
            parts = stage(*(a[start : start + CHUNK] for a in arrays))
        except SampleError as error:
            raise error.shifted(start) from None
        for out, part in zip(outputs, parts, strict=True):
            out[start : start + len(part)] = part

    from concurrent.futures import ThreadPoolExecutor  # only for large batches: 4 ms to import

    with ThreadPoolExecutor(max_workers=threads) as pool:
        list(pool.map(run, range(0, n, CHUNK)))
    return outputs


def _cylinders(params: Parameters, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, ...]:
    length, dl_dq = cylinder_lengths(params, q)
    return length, dl_dq, extension_rates(dl_dq, qd)


def _move(params: Parameters, t: np.ndarray) -> tuple[np.ndarray, ...]:
    path = move_path(t, machine_move(params))
    at = inverse_pose(params, path.p)
    qd, qdd = pose_rates(params, at, path.pd, path.pdd)
    length, dl_dq = pose_lengths(params, at)
    return at.q, qd, qdd, length, dl_dq, extension_rates(dl_dq, qd)


def _finish(
    model: ExcavatorModel,
    method: str,
    tip_force: np.ndarray | None,
    linkage: bool,
    t: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    length: np.ndarray,
    dl_dq: np.ndarray,
    rate: np.ndarray,
) -> Operation:
    tau = inverse_dynamics(model, q, qd, qdd, method)
    if linkage:  # the six-bar's links' and the cylinders' masses, by virtual power
        from excavator.dynamics.linkage import linkage_torques

        tau = tau + linkage_torques(model.params, q, qd, qdd)
    if tip_force is not None:  # the soil pushes on the tip: the actuators add -J^T F
        tau = tau - tip_force_torques(model.params, q, tip_force)
    return Operation(
        np.array(t, dtype=float),
        q,
        qd,
        qdd,
        tau,
        length,
        dl_dq,
        rate,
        cylinder_forces(tau, dl_dq),
    )


def analyse(
    model: ExcavatorModel,
    t: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    method: str = "rnea",
    tip_force: np.ndarray | None = None,
    linkage_masses: bool = False,
) -> Operation:
    """Torques with payload (by RNEA, or by one of the paper's formulations: ``method`` as in
    ``inverse_dynamics``), then cylinder lengths, rates and forces (eq. 19). ``tip_force``
    (3,) or (N, 3), in N in frame I, is an external force on the tooth tip, such as the
    soil's when digging: it enters as the generalized force J_tip^T F. With
    ``linkage_masses``, the six-bar's links and the cylinders have the masses of the file's
    ``linkage_masses`` section (``excavator.dynamics.linkage``); without, none (the paper)."""
    q, qd, qdd = (np.array(x, dtype=float, ndmin=2) for x in (q, qd, qdd))  # our own copies
    cylinders = _in_chunks(model.threads, partial(_cylinders, model.params), q, qd)
    return _finish(model, method, tip_force, linkage_masses, t, q, qd, qdd, *cylinders)


MAX_DURATION = 1e6
"""Longest duration (s) of an operation or a simulation: about 11.6 days."""


def sample_times(
    samples: int, duration: float, start: int = 0, stop: int | None = None
) -> np.ndarray:
    """Times ``start`` to ``stop`` (default: all) of ``samples`` times evenly spaced from 0 to
    ``duration`` s, both ends included: the same numbers as ``np.linspace``, piece by piece."""
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ExcavatorError(f"samples must be a whole number of at least 2, got {samples}")
    if not (math.isfinite(duration) and 0 < duration <= MAX_DURATION):
        raise ExcavatorError(
            "duration must be a positive number of seconds, at most "
            f"{MAX_DURATION:g}, got {duration}"
        )
    stop = int(samples) if stop is None else stop
    t = np.arange(start, stop, dtype=float) * (duration / (samples - 1)) + 0.0
    if stop == samples and stop > start:
        t[-1] = duration
    return t


def _move_piece(
    model: ExcavatorModel,
    t: np.ndarray,
    method: str,
    tip_force: np.ndarray | None,
    linkage: bool = False,
) -> Operation:
    moved = _in_chunks(model.threads, partial(_move, model.params), t)
    return _finish(model, method, tip_force, linkage, t, *moved)


def move_operation(
    model: ExcavatorModel,
    samples: int = 301,
    duration: float = MOVE_PERIOD,
    method: str = "rnea",
    tip_force: np.ndarray | None = None,
    linkage_masses: bool = False,
) -> Operation:
    """The move operation: point 3 on the path of eq. 33, bucket level (eq. 39).

    Joint angles by inverse kinematics (eqs. 34-39, swing angle corrected), rates exactly
    through point 3's Jacobian, then ``analyse`` with ``method``, ``tip_force`` and
    ``linkage_masses``. One period is 3 s. Raises ExcavatorError if the samples would not fit
    in the memory budget (``move_operation_chunks`` streams them instead).
    """
    t = sample_times(samples, duration)
    require(samples * BYTES_PER_SAMPLE, f"the move operation of {samples} samples")
    return _move_piece(model, t, method, tip_force, linkage_masses)


def fine_samples(duration: float, samples: int) -> int:
    """Samples over ``duration`` (s) at FINE_STEP, at most MAX_FINE, and never fewer than the
    ``samples`` printed: what a summary's peaks and energies are integrated over."""
    return max(samples, min(round(duration / FINE_STEP) + 1, MAX_FINE))


def move_operation_chunks(
    model: ExcavatorModel,
    samples: int = 301,
    duration: float = MOVE_PERIOD,
    method: str = "rnea",
    tip_force: np.ndarray | None = None,
    chunk: int = STREAM_CHUNK,
    linkage_masses: bool = False,
) -> Iterator[Operation]:
    """The move operation of ``move_operation``, in pieces of at most ``chunk`` samples.

    Errors name the sample's index in the whole operation."""
    sample_times(samples, duration, 0, 0)  # checks the arguments before the first piece
    for start in range(0, samples, chunk):
        t = sample_times(samples, duration, start, min(start + chunk, samples))
        try:
            yield _move_piece(model, t, method, tip_force, linkage_masses)
        except SampleError as error:
            raise error.shifted(start) from None
