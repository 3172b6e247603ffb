"""The errors the package raises: each carries one line that says what and where."""

from __future__ import annotations

__all__ = [
    "ExcavatorError",
    "OutputError",
    "ParameterError",
    "ReachError",
    "SampleError",
    "SingularPoseError",
]


class ExcavatorError(ValueError):
    """Base class: bad input to the model. Its message is one line for the user."""


class ParameterError(ExcavatorError):
    """A parameter file is malformed: the message names the file, the field and the problem."""


class OutputError(ExcavatorError, OSError):
    """A file or folder the user named cannot be written: the message names it."""


class SampleError(ExcavatorError):
    """A problem at one sample of a trajectory: ``sample`` is its index, ``reason`` the why."""

    prefix = "sample"

    def __init__(self, sample: int, reason: str) -> None:
        self.sample, self.reason = sample, reason
        super().__init__(f"{self.prefix} {sample}: {reason}")

    def shifted(self, offset: int) -> SampleError:
        """The same error for a trajectory of which this one's was a slice from ``offset``."""
        return type(self)(self.sample + offset, self.reason)


class ReachError(SampleError):
    """A point of a path is out of the arm's reach, or outside the joint limits."""

    prefix = "path sample"


class SingularPoseError(SampleError):
    """A cylinder cannot hold a pose: dead centre or linkage toggle (dl/dq = 0), or no assembly."""
