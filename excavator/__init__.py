"""excavator: dynamics of the manipulator of a mini hydraulic excavator in load condition.

A reproduction of the paper *Dynamic modelling of the manipulator of a mini-hydraulic
excavator in load condition*: a URDF built from one parameter file, inverse dynamics by
Pinocchio's RNEA and CRBA, and the hydraulic cylinder forces of eq. 19 through analytic
cylinder-length Jacobians, the bucket's six-bar linkage included.

>>> import excavator
>>> model = excavator.load_model()              # the paper's machine, SAE J296 load
>>> op = excavator.move_operation(model)         # eq. 33, 301 samples over 3 s
>>> op.force.shape
(301, 4)
>>> excavator.viewer.write_page(model, op, "move.html")  # doctest: +SKIP
"""

from .capacity import Envelope, LiftChart, envelope, lift_chart
from .circuit import Duty, Feasibility, areas, duty, feasibility
from .description import urdf_text
from .digging import DiggingForces, digging_forces
from .dynamics import METHODS, coriolis_matrix, gravity_torques, inverse_dynamics, mass_matrix
from .errors import ExcavatorError, ParameterError, ReachError, SingularPoseError
from .hydraulics import CYLINDERS, cylinder_forces, cylinder_lengths, extension_rates, pin_points
from .kinematics import (
    MOVE_PERIOD,
    PathSamples,
    inverse_kinematics,
    joint_rates,
    link_poses,
    move_path,
    point3_jacobian,
    point_positions,
    reachable,
    tip_force_torques,
    tip_jacobian,
)
from .model import ExcavatorModel, load_model, payload_mass
from .operation import Operation, analyse, move_operation
from .parameters import Parameters, default_parameter_file, load_parameters
from .payload import BucketLoad, bucket_load
from .simulation import ComputedTorque, Simulation, move_reference, simulate
from .trajectory import TrajectoryFile, load_trajectory, trajectory_operation

__all__ = [
    "CYLINDERS", "METHODS", "MOVE_PERIOD", "BucketLoad", "ComputedTorque", "DiggingForces",
    "Duty", "Envelope", "ExcavatorError", "ExcavatorModel", "Feasibility", "LiftChart",
    "Operation", "ParameterError", "Parameters", "PathSamples", "ReachError", "Simulation",
    "SingularPoseError", "TrajectoryFile", "analyse", "areas", "bucket_load", "coriolis_matrix",
    "cylinder_forces", "cylinder_lengths", "default_parameter_file", "digging_forces", "duty",
    "envelope", "extension_rates", "feasibility", "gravity_torques", "inverse_dynamics",
    "inverse_kinematics", "joint_rates", "lift_chart", "link_poses", "load_model",
    "load_parameters", "load_trajectory", "mass_matrix", "move_operation", "move_path",
    "move_reference", "payload_mass", "pin_points", "point3_jacobian", "point_positions",
    "reachable", "simulate", "tip_force_torques", "tip_jacobian", "trajectory_operation",
    "urdf_text",
]

__version__ = "0.1.0"


def __getattr__(name: str):
    """``excavator.viewer`` on first use: it is the only module that draws (meshcat)."""
    if name == "viewer":
        import importlib

        return importlib.import_module(".viewer", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
