"""excavator: dynamics of the manipulator of a mini hydraulic excavator in load condition.

A reproduction of the paper *Dynamic modelling of the manipulator of a mini-hydraulic
excavator in load condition*: a URDF built from one parameter file, inverse dynamics by
Pinocchio's RNEA and CRBA, and the hydraulic cylinder forces of eq. 19 through analytic
cylinder-length Jacobians, the bucket's six-bar linkage included.

The entry points a user starts from are here; the rest is in the layers, from the bottom:
``machine``, ``kinematics``, ``hydraulics``, ``dynamics``, ``analysis``, ``io``, ``viewer``
and ``cli``. Each name is imported on first use, so that ``import excavator`` (and the
command line) stays light.

>>> import excavator
>>> model = excavator.load_model()              # the paper's machine, SAE J296 load
>>> op = excavator.move_operation(model)         # eq. 33, 301 samples over 3 s
>>> op.force.shape
(301, 4)
>>> excavator.viewer.write_page(model, op, "move.html")  # doctest: +SKIP
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

__version__ = "0.2.0"

_LAZY = {
    name: module
    for module, names in {
        "machine.parameters": "Parameters default_parameter_file load_parameters",
        "machine.payload": "BucketLoad bucket_load",
        "dynamics.model": "ExcavatorModel load_model",
        "analysis.operation": "Operation analyse move_operation",
        "analysis.trajectory": "load_trajectory trajectory_operation",
        "analysis.simulation": "Simulation simulate",
        "analysis.digging": "DiggingForces digging_forces",
        "analysis.lift_chart": "LiftChart lift_chart",
        "analysis.envelope": "Envelope envelope",
        "errors": (
            "ExcavatorError OutputError ParameterError ReachError SampleError SingularPoseError"
        ),
    }.items()
    for name in names.split()
}
"""Public name -> the module that defines it."""
_LAYERS = (
    "machine",
    "kinematics",
    "hydraulics",
    "dynamics",
    "analysis",
    "io",
    "viewer",
    "cli",
    "errors",
)

__all__ = [
    "BucketLoad",
    "DiggingForces",
    "Envelope",
    "ExcavatorError",
    "ExcavatorModel",
    "LiftChart",
    "Operation",
    "OutputError",
    "ParameterError",
    "Parameters",
    "ReachError",
    "SampleError",
    "Simulation",
    "SingularPoseError",
    "analyse",
    "bucket_load",
    "default_parameter_file",
    "digging_forces",
    "envelope",
    "lift_chart",
    "load_model",
    "load_parameters",
    "load_trajectory",
    "move_operation",
    "simulate",
    "trajectory_operation",
]

if TYPE_CHECKING:  # for type checkers and editors: the same names, imported eagerly
    from excavator.analysis.digging import DiggingForces, digging_forces
    from excavator.analysis.envelope import Envelope, envelope
    from excavator.analysis.lift_chart import LiftChart, lift_chart
    from excavator.analysis.operation import Operation, analyse, move_operation
    from excavator.analysis.simulation import Simulation, simulate
    from excavator.analysis.trajectory import load_trajectory, trajectory_operation
    from excavator.dynamics.model import ExcavatorModel, load_model
    from excavator.errors import (
        ExcavatorError,
        OutputError,
        ParameterError,
        ReachError,
        SampleError,
        SingularPoseError,
    )
    from excavator.machine.parameters import Parameters, default_parameter_file, load_parameters
    from excavator.machine.payload import BucketLoad, bucket_load


def __getattr__(name: str) -> object:
    """A public name, or a layer such as ``excavator.viewer``, imported on first use."""
    if name in _LAZY:
        value = getattr(importlib.import_module(f"excavator.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    if name in _LAYERS:
        return importlib.import_module(f"excavator.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*__all__, *_LAYERS, "__version__"])
