"""The parameter file: one YAML file holding every number of the model, with units.

The default file, ``urdf/mini_excavator.yaml``, is the paper's machine: Tables 1 and 2, the
bucket of the section LOAD ON THE BUCKET, and our labelled assumptions. Both the xacro and
this module read it. It is loaded with YAML's safe loader: a parameter file is data, never code.
On load every field is checked (name, type, unit, sign, inertia physics) and converted to SI:
lengths in m, angles in rad, masses in kg, inertia in kg m^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .errors import ParameterError

__all__ = [
    "Link", "Parameters", "default_parameter_file", "inertia_tensor", "load_parameters", "urdf_dir",
]

SCHEMA_VERSION = "excavator-parameters/1"
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's is ten times faster
LINK_NAMES = ("base", "boom", "stick", "bucket")
JOINT_NAMES = ("swing", "boom", "stick", "bucket")

# Kinds of leaf: how a value is checked and converted to SI.
_LENGTH, _ANGLE, _MASS, _SIGN, _INERTIA, _LIMITS, _POSITIVE, _DIAMETER, _PRESSURE = (
    "length", "angle", "mass", "sign", "inertia", "limits", "positive", "diameter", "pressure")
_UNITS = {_LENGTH: "m", _ANGLE: "deg", _MASS: "kg", _SIGN: "1", _INERTIA: "kg m^2",
          _LIMITS: "deg", _DIAMETER: "mm", _PRESSURE: "MPa"}
_SCALE = {_DIAMETER: 1e-3, _PRESSURE: 1e6}  # to SI
_LEAF_KEYS = {"value", "unit", "symbol"}
_LEAF_OPTIONAL = {"assumption", "note"}


def _fields(kind: str, *names: str) -> dict[str, str]:
    return dict.fromkeys(names, kind)


_LINK = {"mass": _MASS, "com_distance": _LENGTH, "com_angle": _ANGLE, "com_side": _SIGN,
         "inertia": _INERTIA}
_CYLINDER = {**_fields(_DIAMETER, "bore", "rod"), **_fields(_LENGTH, "min_length", "max_length")}
_SCHEMA: dict[str, Any] = {
    "gravity": (_POSITIVE, "m/s^2"),
    "chain": {**_fields(_LENGTH, "l_01", "l_12", "l_23", "l_34"), "delta_L3": _ANGLE},
    "links": dict.fromkeys(LINK_NAMES, _LINK),
    "cylinders": {
        "swing": {**_fields(_LENGTH, "l_0C1", "l_0H1"), "delta_BA": _ANGLE, **_CYLINDER},
        "boom": {**_fields(_LENGTH, "l_1C2", "l_1H2"), **_fields(_ANGLE, "delta_L1", "delta_L2"),
                 **_CYLINDER},
        "stick": {**_fields(_LENGTH, "l_2C3", "l_2H3"),
                  **_fields(_ANGLE, "delta_BR1", "delta_BR2"), **_CYLINDER},
        "bucket": {**_fields(_LENGTH, "l_3B1", "l_3B2", "l_B1H4", "l_B2H4", "l_C4B1"),
                   **_fields(_ANGLE, "delta_C1", "delta_C2", "delta_C3"), **_CYLINDER},
    },
    "circuit": {"relief_pressure": _PRESSURE, "toggle_threshold": (_POSITIVE, "m/rad")},
    "bucket": {"P_area": (_POSITIVE, "m^2"), **_fields(_LENGTH, "W_f", "W_r", "L_b")},
    "soil": {"density": (_POSITIVE, "kg/m^3")},
    "limits": dict.fromkeys(JOINT_NAMES, _LIMITS),
    "drawing": _fields(_ANGLE, "swing_H1", "boom_H2", "stick_C3"),
}


@dataclass(frozen=True)
class Link:
    """Mass properties of one link (Table 2) and its centre of mass (Table 1).

    The centre of mass is at ``com_distance`` (m, l_(i-1)CGi) from the link's joint, in the
    link's xy plane, at ``com_angle`` (rad, alpha_i) from its x axis, on the ``com_side``
    (+1 or -1) of that axis. ``inertia`` (3x3, kg m^2) is about the centre of mass, in the
    link frame.
    """

    mass: float
    com_distance: float
    com_angle: float
    com_side: int
    inertia: np.ndarray

    @property
    def com(self) -> np.ndarray:
        """Centre of mass in the link frame (m)."""
        a = self.com_side * self.com_angle
        return self.com_distance * np.array([math.cos(a), math.sin(a), 0.0])


@dataclass(frozen=True)
class Parameters:
    """A validated parameter file in SI units (m, rad, kg, kg m^2, kg/m^3, m/s^2).

    ``chain``, ``cylinders[name]``, ``bucket`` and ``drawing`` are keyed by the file's names,
    which follow the paper's symbols (``l_01``, ``delta_L3``, ``l_B1H4``, ...); each cylinder
    also has ``bore`` and ``rod`` diameters and its ``min_length`` and ``max_length`` (m).
    ``limits[joint]`` is (lower, upper) in rad; ``relief_pressure`` in Pa and
    ``toggle_threshold`` in m/rad are the circuit's (assumptions).
    """

    path: Path
    gravity: float
    chain: dict[str, float]
    links: dict[str, Link]
    cylinders: dict[str, dict[str, float]]
    bucket: dict[str, float]
    soil_density: float
    relief_pressure: float
    toggle_threshold: float
    limits: dict[str, tuple[float, float]]
    drawing: dict[str, float]

    @property
    def lower_limits(self) -> np.ndarray:
        """Lower joint limits theta1..theta4 (rad), an assumption of the parameter file."""
        return np.array([self.limits[j][0] for j in JOINT_NAMES])

    @property
    def upper_limits(self) -> np.ndarray:
        """Upper joint limits theta1..theta4 (rad), an assumption of the parameter file."""
        return np.array([self.limits[j][1] for j in JOINT_NAMES])


def urdf_dir() -> Path:
    """The folder of the xacro and the default parameter file, installed or in the source tree."""
    installed = Path(str(resources.files("excavator"))) / "urdf"
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parent.parent / "urdf"


def default_parameter_file() -> Path:
    """The paper's machine: ``mini_excavator.yaml`` beside the xacro."""
    return urdf_dir() / "mini_excavator.yaml"


def load_parameters(path: str | Path | None = None) -> Parameters:
    """Read and check a parameter file (default: the paper's machine), returning SI values.

    Raises ParameterError with one line naming the file, the field and the problem.
    """
    path = Path(path) if path is not None else default_parameter_file()
    raw = _read_yaml(path)
    where = f"{path}: "
    try:
        return _build(path, raw)
    except ParameterError as error:
        raise ParameterError(where + str(error)) from None


def _read_yaml(path: Path) -> dict[str, Any]:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ParameterError(f"{path}: cannot read parameter file: {error.strerror}") from None
    try:
        raw = yaml.load(text, Loader=_SAFE_LOADER)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = f" at line {mark.line + 1}" if mark else ""
        raise ParameterError(f"{path}: not valid YAML{line}") from None
    if not isinstance(raw, dict):
        raise ParameterError(f"{path}: a parameter file is a YAML mapping")
    return raw


def _build(path: Path, raw: dict[str, Any]) -> Parameters:
    if raw.get("schema") != SCHEMA_VERSION:
        raise ParameterError(f"schema: must be {SCHEMA_VERSION!r}, got {raw.get('schema')!r}")
    values = _section(_SCHEMA, {k: v for k, v in raw.items() if k != "schema"}, "")
    links = {name: _link(values["links"][name], f"links.{name}") for name in LINK_NAMES}
    for name, cylinder in values["cylinders"].items():
        _check_cylinder(cylinder, f"cylinders.{name}")
    return Parameters(
        path=path,
        gravity=values["gravity"],
        chain=values["chain"],
        links=links,
        cylinders=values["cylinders"],
        bucket=values["bucket"],
        soil_density=values["soil"]["density"],
        relief_pressure=values["circuit"]["relief_pressure"],
        toggle_threshold=values["circuit"]["toggle_threshold"],
        limits=values["limits"],
        drawing=values["drawing"],
    )


def _section(schema: dict[str, Any], raw: Any, where: str) -> dict[str, Any]:
    if not isinstance(raw, dict):
        raise ParameterError(f"{where.rstrip('.') or 'file'}: must be a mapping")
    unknown = sorted(set(map(str, raw)) - set(schema))
    if unknown:
        raise ParameterError(f"{where}{unknown[0]}: unknown key")
    out = {}
    for key, spec in schema.items():
        if key not in raw:
            raise ParameterError(f"{where}{key}: missing key")
        if isinstance(spec, dict):
            out[key] = _section(spec, raw[key], f"{where}{key}.")
        else:
            out[key] = _leaf(spec, raw[key], f"{where}{key}")
    return out


def _leaf(spec: str | tuple[str, str], raw: Any, where: str) -> Any:
    kind, unit = spec if isinstance(spec, tuple) else (spec, _UNITS[spec])
    if not isinstance(raw, dict):
        raise ParameterError(f"{where}: must be a mapping with value, unit and symbol")
    keys = set(map(str, raw))
    if missing := sorted(_LEAF_KEYS - keys):
        raise ParameterError(f"{where}.{missing[0]}: missing key")
    if unknown := sorted(keys - _LEAF_KEYS - _LEAF_OPTIONAL):
        raise ParameterError(f"{where}.{unknown[0]}: unknown key")
    if raw["unit"] != unit:
        raise ParameterError(f"{where}.unit: must be {unit!r}, got {raw['unit']!r}")
    return _convert(kind, raw["value"], f"{where}.value")


def _number(raw: Any, where: str) -> float:
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise ParameterError(f"{where}: must be a number, got {type(raw).__name__}")
    if not math.isfinite(raw):
        raise ParameterError(f"{where}: must be finite, got {raw}")
    return float(raw)


def _vector(raw: Any, size: int, where: str) -> list[float]:
    if not isinstance(raw, list) or len(raw) != size:
        raise ParameterError(f"{where}: must be a list of {size} numbers")
    return [_number(x, f"{where}[{i}]") for i, x in enumerate(raw)]


def _convert(kind: str, raw: Any, where: str) -> Any:
    if kind == _INERTIA:
        return _vector(raw, 6, where)
    if kind == _LIMITS:
        lower, upper = _vector(raw, 2, where)
        if not lower < upper:
            raise ParameterError(f"{where}: lower limit {lower} must be below upper {upper}")
        return math.radians(lower), math.radians(upper)
    value = _number(raw, where)
    if kind == _ANGLE:
        return math.radians(value)
    if kind == _SIGN:
        if value not in (1.0, -1.0):
            raise ParameterError(f"{where}: must be +1 or -1, got {raw}")
        return int(value)
    if value <= 0:
        raise ParameterError(f"{where}: must be positive, got {raw}")
    return value * _SCALE.get(kind, 1.0)


def _check_cylinder(cylinder: dict[str, float], where: str) -> None:
    if not cylinder["rod"] < cylinder["bore"]:
        raise ParameterError(f"{where}.rod: the rod ({cylinder['rod'] * 1e3:g} mm) must be "
                             f"thinner than the bore ({cylinder['bore'] * 1e3:g} mm)")
    if not cylinder["min_length"] < cylinder["max_length"]:
        raise ParameterError(f"{where}.min_length: must be below max_length")


def inertia_tensor(products: list[float]) -> np.ndarray:
    """The 3x3 tensor of Table 2's [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (kg m^2).

    The table's products are read as the tensor's off-diagonal entries, the URDF convention:
    ``I[0, 1] = Ixy``. This is the one place where that convention is applied.
    """
    ixx, iyy, izz, ixy, ixz, iyz = products
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def _link(raw: dict[str, Any], where: str) -> Link:
    inertia = inertia_tensor(raw["inertia"])
    principal = np.linalg.eigvalsh(inertia)
    if principal[0] <= 0:
        raise ParameterError(f"{where}.inertia: not positive definite "
                             f"(principal moments {np.round(principal, 6).tolist()})")
    if principal[0] + principal[1] < principal[2] * (1 - 1e-12):
        raise ParameterError(f"{where}.inertia: principal moments "
                             f"{np.round(principal, 6).tolist()} break the triangle inequality")
    return Link(raw["mass"], raw["com_distance"], raw["com_angle"], raw["com_side"], inertia)
