"""The errors the package raises: each carries one line that says what and where."""

from __future__ import annotations

__all__ = ["ExcavatorError", "ParameterError", "ReachError", "SingularPoseError"]


class ExcavatorError(ValueError):
    """Base class: bad input to the model. Its message is one line for the user."""


class ParameterError(ExcavatorError):
    """A parameter file is malformed: the message names the file, the field and the problem."""


class ReachError(ExcavatorError):
    """A point of a path is out of the arm's reach: the message names the sample and why."""


class SingularPoseError(ExcavatorError):
    """A cylinder cannot hold a pose: dead centre or linkage toggle (dl/dq = 0), or no assembly."""
