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

_LAZY = {name: module for module, names in {
    "capacity": "Envelope LiftChart envelope lift_chart",
    "circuit": "Duty Feasibility areas duty feasibility",
    "description": "urdf_text",
    "digging": "DiggingForces digging_forces",
    "dynamics": "METHODS coriolis_matrix gravity_torques inverse_dynamics mass_matrix",
    "errors": (
        "ExcavatorError OutputError ParameterError ReachError SampleError "
        "SingularPoseError"),
    "hydraulics": "CYLINDERS cylinder_forces cylinder_lengths extension_rates pin_points",
    "kinematics": (
        "MOVE_PERIOD PathSamples inverse_kinematics joint_rates link_poses move_path "
        "point3_jacobian point_positions reachable tip_force_torques tip_jacobian"),
    "model": "ExcavatorModel load_model payload_mass",
    "operation": "Operation analyse move_operation",
    "parameters": "Parameters default_parameter_file load_parameters",
    "payload": "BucketLoad bucket_load",
    "simulation": "ComputedTorque Simulation move_reference simulate",
    "trajectory": "TrajectoryFile load_trajectory trajectory_operation",
}.items() for name in names.split()}
"""Public name -> its module: each module is imported on first use, so that ``import excavator``
(and the command line) stays light."""

__all__ = sorted(_LAZY)

__version__ = "0.1.0"
_MODULES = ("viewer", "kinematics", "hydraulics", "dynamics", "formulations", "simulation",
            "capacity", "circuit", "digging", "operation", "parameters", "payload", "tables",
            "trajectory", "model", "errors", "output", "budget", "plots")


def __getattr__(name: str) -> object:
    """A public name, or a module such as ``excavator.viewer``, imported on first use."""
    import importlib

    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    if name in _MODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*__all__, *_MODULES])
