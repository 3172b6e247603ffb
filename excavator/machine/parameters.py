"""The parameter file: one YAML file holding every number of the model, with units.

The default file, ``urdf/mini_excavator.yaml``, is the paper's machine: Tables 1 and 2, the
bucket of the section LOAD ON THE BUCKET, and our labelled assumptions. Both the xacro and
this module read it. It is loaded with YAML's safe loader: a parameter file is data, never code.
On load every field is checked (name, type, unit, sign, inertia physics) and converted to SI:
lengths in m, angles in rad, masses in kg, inertia in kg m^2.

A parameter file is untrusted data (SECURITY.md): it is read whole only up to MAX_FILE_BYTES,
YAML anchors and aliases are refused before anything is built from them, a duplicate key is
an error, and every number must lie in a range wide enough for any excavator (RANGES) before
any arithmetic runs. Numbers may be written in any float syntax (``1.2e3``, ``.5``,
``1_000``); ``.nan`` and ``.inf`` are refused.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from excavator.cache import cache_folder, store
from excavator.errors import ParameterError
from excavator.frozen import Frozen
from excavator.machine.schemas import PAPER_SCHEMA, PIN_SCHEMA
from excavator.machine.text import read_text, short

__all__ = [
    "Link",
    "Parameters",
    "checked_section",
    "default_parameter_file",
    "inertia_tensor",
    "load_parameters",
    "parameters_from",
    "require_bucket",
    "require_circuit",
    "require_hydraulic",
    "require_spatial",
    "require_swing",
    "urdf_dir",
]

SCHEMA_VERSION = PAPER_SCHEMA
MAX_FILE_BYTES = 1_000_000
"""Largest parameter file read (bytes): the paper's is about 12 kB."""
LINK_NAMES = ("base", "boom", "stick", "bucket")
JOINT_NAMES = ("swing", "boom", "stick", "bucket")

# Kinds of leaf: how a value is checked and converted to SI.
(
    _LENGTH,
    _ANGLE,
    _MASS,
    _SIGN,
    _INERTIA,
    _LIMITS,
    _POSITIVE,
    _DIAMETER,
    _PRESSURE,
    _POINT,
    _BOX,
    _NONNEGATIVE,
    _HEIGHT,
    _POLYNOMIAL,
    _TEMPERATURE,
) = (
    "length",
    "angle",
    "mass",
    "sign",
    "inertia",
    "limits",
    "positive",
    "diameter",
    "pressure",
    "point",
    "box",
    "non-negative",
    "height",
    "polynomial",
    "temperature",
)
_UNITS = {
    _POLYNOMIAL: "N m",
    _TEMPERATURE: "degC",
    _HEIGHT: "m",
    _LENGTH: "m",
    _ANGLE: "deg",
    _MASS: "kg",
    _SIGN: "1",
    _INERTIA: "kg m^2",
    _LIMITS: "deg",
    _DIAMETER: "mm",
    _PRESSURE: "MPa",
    _POINT: "m",
    _BOX: "m",
}
_SCALE = {_DIAMETER: 1e-3, _PRESSURE: 1e6}  # to SI
_UNIT_SCALE = {
    "cm^3": 1e-6,
    "mm^2": 1e-6,
    "cm^3/rev": 1e-6,
    "rpm": 1 / 60,
    "N/MPa": 1e-6,
    "N/mm": 1e3,
    "(L/min)/MPa": 1 / 60_000 / 1e6,
    "kN/m^3": 1e3,
    "kPa": 1e3,
    "mm/rev": 1e-3,
    "kWh": 3.6e6,
}
"""To SI, for the other positive quantities: m^3, m^2, m^3/rev, rev/s, N/Pa, m^3/(s Pa)."""
RANGES = {
    _LENGTH: 100.0,
    _ANGLE: 360.0,
    _LIMITS: 360.0,
    _MASS: 1e6,
    _DIAMETER: 1e5,
    _PRESSURE: 1e4,
    _INERTIA: 1e10,
    _POSITIVE: 1e6,
    _SIGN: 1.0,
    _POINT: 100.0,
    _BOX: 100.0,
    _NONNEGATIVE: 1e6,
    _HEIGHT: 100.0,
    _POLYNOMIAL: 1e6,
    _TEMPERATURE: 500.0,
}
"""Largest magnitude of a value of each kind, in the file's units: lengths 100 m, angles
360 deg, masses 10^6 kg, diameters 10^5 mm (100 m), pressures 10^4 MPa, inertia entries
10^10 kg m^2 (10^6 kg at 100 m), and any other positive quantity 10^6 in its unit."""
TRIANGLE_TOLERANCE = 1e-12
"""Relative slack of the inertia's triangle inequality, I1 + I2 >= I3: a flat plate meets it
with equality, which rounding must not turn into an error."""
SMALLEST = {
    _LENGTH: 1e-6,
    _BOX: 1e-6,
    _MASS: 1e-6,
    _DIAMETER: 1e-3,
    _PRESSURE: 1e-6,
    _POSITIVE: 1e-9,
}
"""Smallest positive value of each kind, in the file's units (1 um, 1 mg, 1 Pa, ...): below
them, areas and ratios underflow and a result would not be finite."""
_LEAF_KEYS = {"value", "unit", "symbol"}
_LEAF_OPTIONAL = {"assumption", "note", "source"}


def _fields(kind: str, *names: str) -> dict[str, str]:
    return dict.fromkeys(names, kind)


_LINK = {
    "mass": _MASS,
    "com_distance": _LENGTH,
    "com_angle": _ANGLE,
    "com_side": _SIGN,
    "inertia": _INERTIA,
}
_STROKE = _fields(_LENGTH, "min_length", "max_length")
_CYLINDER = {**_fields(_DIAMETER, "bore", "rod"), **_STROKE}
ACTUATOR_KINDS: dict[str, dict[str, Any]] = {
    "hydraulic": _CYLINDER,
    "linear": _STROKE,
    "electric": {**_STROKE, "lead": (_POSITIVE, "mm/rev")},
}
"""What each kind of actuator (``cylinders.NAME.kind``, default ``hydraulic``) gives beside its
pins: a hydraulic cylinder its bore and rod (m) and its stroke as its shortest and longest
pin-to-pin lengths (m); a linear actuator of no stated kind its stroke alone, so that nothing
about pressures is asked of it; an electric one (a motor turning a screw) its stroke and its
screw's lead (m of rod travel per motor revolution), its motor, screw efficiencies, inverter
and battery in the file's ``electric`` section."""
_SCHEMA: dict[str, Any] = {
    "gravity": (_POSITIVE, "m/s^2"),
    "chain": {**_fields(_LENGTH, "l_01", "l_12", "l_23", "l_34"), "delta_L3": _ANGLE},
    "links": dict.fromkeys(LINK_NAMES, _LINK),
    "cylinders": {
        "swing": {**_fields(_LENGTH, "l_0C1", "l_0H1"), "delta_BA": _ANGLE, **_CYLINDER},
        "boom": {
            **_fields(_LENGTH, "l_1C2", "l_1H2"),
            **_fields(_ANGLE, "delta_L1", "delta_L2"),
            **_CYLINDER,
        },
        "stick": {
            **_fields(_LENGTH, "l_2C3", "l_2H3"),
            **_fields(_ANGLE, "delta_BR1", "delta_BR2"),
            **_CYLINDER,
        },
        "bucket": {
            **_fields(_LENGTH, "l_3B1", "l_3B2", "l_B1H4", "l_B2H4", "l_C4B1"),
            **_fields(_ANGLE, "delta_C1", "delta_C2", "delta_C3"),
            **_CYLINDER,
        },
    },
    "circuit": {"relief_pressure": _PRESSURE, "toggle_threshold": (_POSITIVE, "m/rad")},
    "bucket": {"P_area": (_POSITIVE, "m^2"), **_fields(_LENGTH, "W_f", "W_r", "L_b")},
    "soil": {"density": (_POSITIVE, "kg/m^3")},
    "limits": dict.fromkeys(JOINT_NAMES, _LIMITS),
    "drawing": _fields(_ANGLE, "swing_H1"),
    "ground": _HEIGHT,
    "move": {"centre": _POINT, "amplitude": _LENGTH},
}
_VOLUMES = {name: (_POSITIVE, "cm^3") for name in ("dead_A", "dead_B", "hose_A", "hose_B")}
_EDGES = {
    **{name: (_POSITIVE, "mm^2") for name in ("P_A", "B_T", "P_B", "A_T")},
    "P_T": (_NONNEGATIVE, "mm^2"),
}
_SCHEMA["hydraulics"] = {
    "oil": {
        "density": (_POSITIVE, "kg/m^3"),
        "bulk_modulus": _PRESSURE,
        "vapour_pressure": _PRESSURE,
    },
    "tank_pressure": _PRESSURE,
    "pump": {
        "displacement": (_POSITIVE, "cm^3/rev"),
        "speed": (_POSITIVE, "rpm"),
        "efficiency": (_POSITIVE, "1"),
        "margin": _PRESSURE,
    },
    "reliefs": {
        "port_pressure": _PRESSURE,
        "gradient": (_POSITIVE, "(L/min)/MPa"),
        "make_up": (_POSITIVE, "(L/min)/MPa"),
    },
    "valves": {
        "discharge_coefficient": (_POSITIVE, "1"),
        "bandwidth": (_POSITIVE, "Hz"),
        "overlap": (_POSITIVE, "1"),
        "bypass_closing": (_POSITIVE, "1"),
        **dict.fromkeys(JOINT_NAMES, _EDGES),
    },
    "seals": {
        "coulomb": (_POSITIVE, "N"),
        "coulomb_per_pressure": (_POSITIVE, "N/MPa"),
        "breakaway": (_POSITIVE, "1"),
        "stribeck_velocity": (_POSITIVE, "m/s"),
        "viscous": (_POSITIVE, "N s/m"),
        "bristle_stiffness": (_POSITIVE, "N/mm"),
        "leakage": (_POSITIVE, "(L/min)/MPa"),
    },
    "volumes": {**dict.fromkeys(JOINT_NAMES, _VOLUMES), "pump_line": (_POSITIVE, "cm^3")},
    "cushion": {"stiffness": (_POSITIVE, "N/mm"), "damping": (_POSITIVE, "N s/m")},
}
_MASS_AT = {"mass": _MASS, "com": _POINT}
_BODY = {**_MASS_AT, "size": _BOX}
_SCHEMA["whole_machine"] = {
    "swing_pin": _POINT,
    "undercarriage": {
        **_BODY,
        **_fields(_LENGTH, "track_gauge", "track_length", "track_width"),
    },
    "blade": {
        "mass": _MASS,
        **_fields(_POINT, "com_up", "com_down"),
        **_fields(_LENGTH, "edge", "height"),
    },
    "house": _BODY,
    "counterweight": _BODY,
    "operator": _MASS_AT,
}
_LINKAGE_LINK = {"mass": _MASS, "com": _LENGTH, "inertia": (_POSITIVE, "kg m^2")}
_LINKAGE_CYLINDER = {
    **{f"{part}_mass": _MASS for part in ("barrel", "rod")},
    **{f"{part}_com": _LENGTH for part in ("barrel", "rod")},
    **{f"{part}_inertia": (_POSITIVE, "kg m^2") for part in ("barrel", "rod")},
}
_SCHEMA["electric"] = {
    "screw": {"efficiency": (_POSITIVE, "1"), "back_efficiency": (_POSITIVE, "1")},
    "motor": {
        "efficiency": (_POSITIVE, "1"),
        "rotor_inertia": (_NONNEGATIVE, "kg m^2"),
        "max_speed": (_POSITIVE, "rad/s"),
        **dict.fromkeys(("S1", "S2_60", "S2_30", "peak"), _POLYNOMIAL),
    },
    "inverter": {"efficiency": (_POSITIVE, "1")},
    "battery": {
        "voltage": (_POSITIVE, "V"),
        "capacity": (_POSITIVE, "kWh"),
        "resistance": (_POSITIVE, "ohm"),
    },
    "thermal": dict.fromkeys(("ambient", "start", "limit"), _TEMPERATURE),
}
BRAKING = ("regenerative", "resistor")
"""What an electric machine's braking does with the energy the load returns
(``electric.braking``): back to the battery, or burnt in a resistor."""
DUTIES = ("S1", "S2_60", "S2_30", "peak")
"""The motor's rated duties (IEC 60034-1): continuous, 60 and 30 minutes from cold, and its
peak; each a torque limit (N m) polynomial in the motor's speed (rad/s), ascending powers."""
_SCHEMA["linkage_masses"] = {
    "link_B1H4": _LINKAGE_LINK,
    "link_B2H4": _LINKAGE_LINK,
    **dict.fromkeys(JOINT_NAMES, _LINKAGE_CYLINDER),
}
OPTIONAL_SECTIONS = (
    "hydraulics",
    "whole_machine",
    "linkage_masses",
    "ground",
    "bucket",
    "soil",
    "move",
    "circuit",
    "electric",
)
"""Sections a parameter file may leave out: ``circuit``, the relief pressure and the toggle
threshold of hydraulic cylinders; ``hydraulics``, the circuit that only
``--actuation hydraulic`` needs, and ``whole_machine``, the undercarriage, blade, house,
counterweight and operator that tipping and the stability margin need, and
``linkage_masses``, the six-bar links' and the cylinders' masses of ``--linkage-masses``, and
``ground``, the ground's height relative to the boom foot pin (m, negative below it), which
the working ranges need where there is no ``whole_machine`` to place it, and ``bucket`` and
``soil``, the bucket's section and the soil's density that a rated (heaped) load and the dig
cycle need; without a bucket the default payload is none; and ``move``, the centre (x0, y0)
and amplitude of a figure-of-eight of eq. 33's form for a machine the paper's does not fit
(``excavator fit-move`` writes it)."""


@dataclass(frozen=True, repr=False)
class Link(Frozen):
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
    ``toggle_threshold`` in m/rad are the circuit's (assumptions). ``source`` is the file's
    checked numbers in its own units, as ``{section: {key: {"value": number}}}``: all that
    the xacro reads. ``hydraulics`` is the circuit for ``--actuation hydraulic``
    (``excavator.hydraulics.circuit``), in SI units (m^3, m^2, Pa, m^3/rev, rev/s, Hz, N, N/Pa,
    N s/m, m^3/(s Pa)), or None where the file has no such section. ``whole_machine`` is
    the rest of the machine (``excavator.dynamics.whole_machine``): masses in kg, points
    ``[x, y]`` in m in the ground frame G (x forward from the slew axis, y up from the
    ground), box sizes ``[x, y, z]`` in m; or None. ``linkage_masses`` are the six-bar links'
    and the cylinders' barrels' and rods' masses (kg), centres of mass (m, along each part
    from its pin) and inertias (kg m^2, across its axis), ``excavator.dynamics.linkage``; or
    None. ``ground`` is the ground's height relative to the boom foot pin, point 1 (m); or
    None. ``planar_links`` are the links whose file gives only their pitch inertia
    (PITCH_INERTIA). ``move`` is the figure-of-eight that replaces eq. 33's, ``centre``
    [x0, y0] and ``amplitude`` in m; or None.
    """

    path: Path
    source: dict[str, Any]
    gravity: float
    chain: dict[str, float]
    links: dict[str, Link]
    cylinders: dict[str, dict[str, float]]
    bucket: dict[str, float] | None
    soil_density: float | None
    circuit: dict[str, float] | None
    limits: dict[str, tuple[float, float]]
    drawing: dict[str, float]
    hydraulics: dict[str, Any] | None = None
    whole_machine: dict[str, Any] | None = None
    linkage_masses: dict[str, Any] | None = None
    ground: float | None = None
    planar_links: tuple[str, ...] = ()
    move: dict[str, Any] | None = None
    kinds: dict[str, str] | None = None
    electric: dict[str, Any] | None = None

    def __repr__(self) -> str:
        optional = [s for s in OPTIONAL_SECTIONS[:4] if getattr(self, s) is not None]
        extra = f", with {', '.join(optional)}" if optional else ""
        return f"Parameters({self.path.name}{extra})"

    @property
    def swing_fixed(self) -> bool:
        """Whether the boom does not swing on the house (FIXED_SWING): no swing cylinder."""
        return "swing" not in self.cylinders

    @property
    def relief_pressure(self) -> float:
        """The main relief pressure (Pa), ``circuit.relief_pressure``: an assumption of the
        paper's file. ParameterError, one line, where the file has no circuit."""
        return self._circuit("relief_pressure")

    @property
    def toggle_threshold(self) -> float:
        """``circuit.toggle_threshold`` (m/rad): the |dl/dq| under which a cylinder is flagged
        as near toggle. ParameterError, one line, where the file has no circuit."""
        return self._circuit("toggle_threshold")

    def _circuit(self, key: str) -> float:
        if self.circuit is None:
            raise ParameterError(
                f"{self.path.name}: this needs circuit.{key}, and the file has no circuit "
                "section (the relief pressure and toggle threshold of hydraulic cylinders)"
            )
        return self.circuit[key]

    def actuator_kind(self, name: str) -> str:
        """The kind of the actuator ``name`` (ACTUATOR_KINDS): ``hydraulic`` unless the file
        says otherwise."""
        return (self.kinds or {}).get(name, "hydraulic")

    @property
    def lower_limits(self) -> np.ndarray:
        """Lower joint limits theta1..theta4 (rad), an assumption of the parameter file."""
        return np.array([self.limits[j][0] for j in JOINT_NAMES])

    @property
    def upper_limits(self) -> np.ndarray:
        """Upper joint limits theta1..theta4 (rad), an assumption of the parameter file."""
        return np.array([self.limits[j][1] for j in JOINT_NAMES])


def require_bucket(params: Parameters, what: str) -> dict[str, float]:
    """The bucket section of ``params``, which ``what`` needs; one line where it is absent."""
    if params.bucket is None:
        raise ParameterError(
            f"{params.path.name}: {what} needs the bucket section (P_area, W_f, W_r, L_b), "
            "which the file leaves out"
        )
    return params.bucket


def urdf_dir() -> Path:
    """The folder of the xacro, the shipped parameter files and their URDFs: the repository's
    top-level ``urdf/``, which the wheel maps into the package as ``excavator/urdf``."""
    package = Path(__file__).resolve().parent.parent
    installed = package / "urdf"
    return installed if installed.is_dir() else package.parent / "urdf"


def default_parameter_file() -> Path:
    """The paper's machine: ``mini_excavator.yaml`` beside the xacro."""
    return urdf_dir() / "mini_excavator.yaml"


def load_parameters(path: str | Path | None = None) -> Parameters:
    """Read and check a parameter file (default: the paper's machine), returning SI values.

    The file is in the paper's form (``excavator-parameters/1``) or in the pin form
    (``excavator-pins/1``: the geometry as the pin coordinates of a drawing).

    Raises ParameterError with one line naming the file, the field and the problem.
    """
    path = Path(path) if path is not None else default_parameter_file()
    return parameters_from(read_yaml(path), path)


def parameters_from(raw: dict[str, Any], path: Path) -> Parameters:
    """The Parameters of a parameter file's mapping ``raw`` (as ``read_yaml`` gives it),
    checked as ``load_parameters`` checks a file read from ``path``: a study's variant is one
    (``excavator.studies``)."""
    try:
        if raw.get("schema") == PIN_SCHEMA:  # the machine as drawn: pins to the paper's form
            from excavator.machine.pin_form import pins_to_paper

            raw = pins_to_paper(raw)
        return _build(path, raw)
    except ParameterError as error:
        raise ParameterError(f"{path}: {error}") from None


def read_yaml(path: Path, what: str = "parameter file") -> dict[str, Any]:
    """The mapping of a parameter file, checked as the module docstring says. A file read
    before is taken from the cache as JSON, by the hash of its bytes (YAML parsing takes ten
    times longer); the checks that follow run either way."""
    text = read_text(path, MAX_FILE_BYTES, what, ParameterError)
    entry = cache_folder() / f"params-{hashlib.sha256(text.encode()).hexdigest()[:24]}.json"
    try:
        cached = json.loads(entry.read_text(encoding="utf-8"))
        if isinstance(cached, dict):
            return cached
    except (OSError, ValueError):
        pass
    from excavator.machine.safe_yaml import parse  # YAML: imported only on a cache miss

    raw = parse(path, text)
    try:
        dumped = json.dumps(raw)
        if json.loads(dumped) == raw:  # only what JSON keeps exactly (string keys, numbers)
            store(entry, dumped.encode())
    except (TypeError, ValueError):
        pass
    return raw


PITCH_INERTIA = "pitch_inertia"
"""A link's moment of inertia about its centre of mass on the pitch axis alone (kg m^2),
where only a planar model of it is published: the body is taken as symmetric about the
machine's mid-plane (no products with the pitch axis), and its other two axes are left
unknown. Its tensor is then diag(I/2, I/2, I), a placeholder on which no motion at a fixed
swing depends; a motion that swings, or a three-dimensional analysis, is refused
(``require_spatial``)."""


def _planar(raw: dict[str, Any]) -> tuple[dict[str, Any], tuple[str, ...]]:
    """``raw`` with each link's ``pitch_inertia`` replaced by its placeholder tensor (the
    PITCH_INERTIA docstring), and the names of those links."""
    links = raw.get("links")
    if not isinstance(links, dict):
        return raw, ()
    planar, out = [], dict(links)
    for name, link in links.items():
        if not isinstance(link, dict) or PITCH_INERTIA not in link:
            continue
        where = f"links.{name}"
        if "inertia" in link:
            raise ParameterError(f"{where}: give inertia or {PITCH_INERTIA}, not both")
        pitch = _leaf((_POSITIVE, "kg m^2"), link[PITCH_INERTIA], f"{where}.{PITCH_INERTIA}")
        tensor = {"value": [pitch / 2, pitch / 2, pitch, 0.0, 0.0, 0.0], "unit": "kg m^2"}
        tensor["symbol"] = f"I ({name}: its pitch axis's; the others a placeholder)"
        out[name] = {**{k: v for k, v in link.items() if k != PITCH_INERTIA}, "inertia": tensor}
        planar.append(str(name))
    return {**raw, "links": out}, tuple(planar)


def require_spatial(params: Parameters, what: str) -> None:
    """One line where ``what``, a motion that swings or a three-dimensional analysis, needs
    the full inertia of links that give their pitch axis's alone."""
    if params.planar_links:
        names = ", ".join(f"links.{name}" for name in params.planar_links)
        raise ParameterError(
            f"{params.path.name}: {what} needs the full inertia of every link, and {names} "
            f"give only the pitch axis's ({PITCH_INERTIA}): add inertia: [Ixx, Iyy, Izz, "
            "Ixy, Ixz, Iyz], or keep the swing still"
        )


FIXED_SWING = (
    "A machine whose boom does not swing on its house has no swing cylinder: its file leaves "
    "out cylinders.swing, limits.swing, the swing pin (chain.l_01 and delta_L3) and drawing, "
    "and may leave out links.base. The swing joint is then held at 0, the boom foot (point 1) "
    "on its axis; the bracket's mass, if given, rides on the house."
)
"""What a fixed swing means (``Parameters.swing_fixed``)."""
_SWING_ONLY = (("limits", "swing"), ("chain", "l_01"), ("chain", "delta_L3"), ("drawing", ""))


def _kinds(raw: dict[str, Any]) -> tuple[dict[str, Any], dict[str, str]]:
    """``raw`` with each actuator's ``kind`` taken out, and the kinds (ACTUATOR_KINDS)."""
    cylinders = raw.get("cylinders")
    if not isinstance(cylinders, dict):
        return raw, {}
    kinds, out = {}, dict(cylinders)
    for name, actuator in cylinders.items():
        if not isinstance(actuator, dict):
            continue
        kind = actuator.get("kind", "hydraulic")
        if not isinstance(kind, str) or kind not in ACTUATOR_KINDS:  # a list is no key
            raise ParameterError(
                f"cylinders.{short(name, quote=False)}.kind: unknown actuator kind "
                f"{short(kind)} (one of {', '.join(ACTUATOR_KINDS)})"
            )
        kinds[str(name)] = kind
        out[name] = {k: v for k, v in actuator.items() if k != "kind"}
    return {**raw, "cylinders": out}, kinds


def _schema(raw: dict[str, Any], kinds: dict[str, str]) -> dict[str, Any]:
    """The schema that ``raw`` must meet: each actuator's fields by its kind, and a fixed
    swing's sections left out (FIXED_SWING)."""
    schema = dict(_SCHEMA)
    schema["cylinders"] = {
        name: {
            **{k: v for k, v in fields.items() if k not in _CYLINDER},
            **ACTUATOR_KINDS[kinds.get(name, "hydraulic")],
        }
        for name, fields in _SCHEMA["cylinders"].items()
    }
    cylinders = raw.get("cylinders")
    if not isinstance(cylinders, dict) or "swing" in cylinders:
        return schema
    for section, key in _SWING_ONLY:
        given = raw.get(section)
        if isinstance(given, dict) and (key in given or not key):
            raise ParameterError(
                f"{section}{'.' + key if key else ''}: the swing is fixed (cylinders has no "
                "swing), so leave this out, or give cylinders.swing"
            )
    schema["cylinders"].pop("swing")
    schema["limits"] = {k: v for k, v in schema["limits"].items() if k != "swing"}
    schema["chain"] = {k: v for k, v in schema["chain"].items() if k not in ("l_01", "delta_L3")}
    schema.pop("drawing")
    links = raw.get("links")
    if isinstance(links, dict) and "base" not in links:
        schema["links"] = {k: v for k, v in schema["links"].items() if k != "base"}
    return schema


_MASSLESS = Link(0.0, 0.0, 0.0, 1, np.zeros((3, 3)))
_FIXED_SOURCE: dict[str, dict[str, Any]] = {
    "chain": {"l_01": 0.0, "delta_L3": 0.0},
    "limits": {"swing": [0.0, 0.0]},
    "links": {"base": {"mass": 0.0, "com_distance": 0.0, "com_angle": 0.0, "com_side": 1}},
}
"""What the xacro reads of a fixed swing: point 1 on the swing axis, the joint held at 0,
a massless bracket (unless the file gives its mass)."""


def _fix_swing(values: dict[str, Any], source: dict[str, Any]) -> None:
    """Fill in, in place, what a fixed swing means (FIXED_SWING) for the xacro and the model."""
    values["chain"].update(l_01=0.0, delta_L3=0.0)
    values["limits"] = {"swing": (0.0, 0.0), **values["limits"]}
    values["drawing"] = {}
    for section, fields in _FIXED_SOURCE.items():
        for key, value in fields.items():
            if key in source[section]:
                continue
            if isinstance(value, dict):
                value = {k: {"value": v} for k, v in value.items()}
                value["inertia"] = {"value": [0.0] * 6}
            else:
                value = {"value": value}
            source[section] = {key: value, **source[section]}


def require_hydraulic(params: Parameters, what: str) -> None:
    """One line where ``what`` needs hydraulic cylinders and a relief pressure, and the
    file has no circuit section or an actuator of another kind (ACTUATOR_KINDS)."""
    other = [n for n in params.cylinders if params.actuator_kind(n) != "hydraulic"]
    if other:
        raise ParameterError(
            f"{params.path.name}: {what} needs hydraulic cylinders (bore, rod and relief), and "
            f"cylinders.{other[0]} is an actuator of kind {params.actuator_kind(other[0])}"
        )
    if params.circuit is None:
        raise ParameterError(
            f"{params.path.name}: {what} needs the relief pressure, and the file has no "
            "circuit section (relief_pressure, toggle_threshold)"
        )


def require_circuit(params: Parameters, what: str) -> None:
    """One line where ``what`` needs the hydraulics section (pump, valves, oil) and the
    file has none."""
    if params.hydraulics is None:
        raise ParameterError(
            f"{params.path}: hydraulics: missing section, which {what} needs (the shipped "
            "mini_excavator.yaml has one to copy)"
        )


def require_swing(params: Parameters, what: str) -> None:
    """One line where ``what`` needs the swing cylinder of a machine whose swing is fixed
    (FIXED_SWING)."""
    if params.swing_fixed:
        raise ParameterError(
            f"{params.path.name}: {what} needs the swing cylinder, and this machine's swing is "
            "fixed (its file has no cylinders.swing)"
        )


def _build(path: Path, raw: dict[str, Any]) -> Parameters:
    if raw.get("schema") != SCHEMA_VERSION:
        raise ParameterError(f"schema: must be {SCHEMA_VERSION!r}, got {short(raw.get('schema'))}")
    raw, planar = _planar(raw)
    raw, kinds = _kinds(raw)
    raw, braking = _braking(raw)
    schema = _schema(raw, kinds)
    values = _section(schema, {k: v for k, v in raw.items() if k != "schema"}, "")
    source = _source(schema, raw)
    if "swing" not in values["cylinders"]:
        _fix_swing(values, source)
    links = {
        name: _link(values["links"][name], f"links.{name}")
        if name in values["links"]
        else _MASSLESS
        for name in LINK_NAMES
    }
    for name, cylinder in values["cylinders"].items():
        _check_cylinder(cylinder, f"cylinders.{name}")
    if "hydraulics" in values:
        if "circuit" not in values:
            raise ParameterError("hydraulics: the circuit needs circuit.relief_pressure too")
        _check_hydraulics(values["hydraulics"], values["circuit"]["relief_pressure"])
    if "whole_machine" in values:
        _check_whole_machine(values["whole_machine"])
    electric = [name for name, kind in kinds.items() if kind == "electric"]
    if electric and "electric" not in values:
        raise ParameterError(
            f"cylinders.{electric[0]}: an electric actuator needs the electric section (its "
            "motor, screw, inverter and battery)"
        )
    if "electric" in values:
        values["electric"]["braking"] = braking
        _check_electric(values["electric"])
    return Parameters(
        path=path,
        source=source,
        gravity=values["gravity"],
        chain=values["chain"],
        links=links,
        cylinders=values["cylinders"],
        bucket=values.get("bucket"),
        soil_density=values["soil"]["density"] if "soil" in values else None,
        circuit=values.get("circuit"),
        limits=values["limits"],
        drawing=values["drawing"],
        hydraulics=values.get("hydraulics"),
        whole_machine=values.get("whole_machine"),
        linkage_masses=values.get("linkage_masses"),
        ground=values.get("ground"),
        planar_links=planar,
        move={**values["move"], "side": "swing" not in values["cylinders"]}
        if "move" in values
        else None,
        kinds=kinds,
        electric=values.get("electric"),
    )


def checked_section(schema: dict[str, Any], raw: Any, where: str) -> dict[str, Any]:
    """The values of a mapping ``raw`` of ``{value, unit, symbol}`` leaves checked against
    ``schema`` (kinds of this module: ``"angle"``, ``("positive", unit)``, ...) and converted to
    SI; ``where`` prefixes the field names in errors (ParameterError, one line)."""
    return _section(schema, raw, where)


def _section(schema: dict[str, Any], raw: Any, where: str) -> dict[str, Any]:
    if not isinstance(raw, dict):
        raise ParameterError(f"{where.rstrip('.') or 'file'}: must be a mapping")
    unknown = sorted(set(map(str, raw)) - set(schema))
    if unknown:
        raise ParameterError(f"{where}{short(unknown[0], quote=False)}: unknown key")
    out = {}
    for key, spec in schema.items():
        if key not in raw and not where and key in OPTIONAL_SECTIONS:
            continue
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
        raise ParameterError(f"{where}.{short(unknown[0], quote=False)}: unknown key")
    if raw["unit"] != unit:
        raise ParameterError(f"{where}.unit: must be {unit!r}, got {short(raw['unit'])}")
    return _convert(kind, raw["value"], f"{where}.value", unit)


def _source(schema: dict[str, Any], raw: dict[str, Any]) -> dict[str, Any]:
    """The numbers of a checked file, in its units, without its text: what the xacro reads."""
    return {
        key: _source(spec, raw[key]) if isinstance(spec, dict) else {"value": raw[key]["value"]}
        for key, spec in schema.items()
        if key in raw
    }


def _number(raw: Any, where: str, kind: str) -> float:
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise ParameterError(f"{where}: must be a number, got {type(raw).__name__}")
    if not math.isfinite(raw):
        raise ParameterError(f"{where}: must be finite, got {raw}")
    if abs(raw) > RANGES[kind]:
        raise ParameterError(
            f"{where}: {raw:g} is out of range: its magnitude is at most "
            f"{RANGES[kind]:g}{_unit(kind)}"
        )
    return float(raw)


def _unit(kind: str) -> str:
    unit = _UNITS.get(kind, "1")
    return "" if unit == "1" else f" {unit}"


def _vector(raw: Any, size: int, where: str, kind: str) -> list[float]:
    if not isinstance(raw, list) or len(raw) != size:
        raise ParameterError(f"{where}: must be a list of {size} numbers")
    return [_number(x, f"{where}[{i}]", kind) for i, x in enumerate(raw)]


def _convert(kind: str, raw: Any, where: str, unit: str = "") -> Any:
    if kind == _INERTIA:
        return _vector(raw, 6, where, kind)
    if kind == _POLYNOMIAL:
        if not isinstance(raw, list) or not 1 <= len(raw) <= 8:
            raise ParameterError(
                f"{where}: must be a list of 1 to 8 coefficients, ascending powers of the speed"
            )
        return _vector(raw, len(raw), where, kind)
    if kind == _TEMPERATURE:
        return _number(raw, where, kind)
    if kind == _POINT:
        return _vector(raw, 2, where, kind)
    if kind == _BOX:
        size = _vector(raw, 3, where, kind)
        if min(size) < SMALLEST[kind]:
            raise ParameterError(f"{where}: every side must be at least {SMALLEST[kind]:g} m")
        return size
    if kind == _LIMITS:
        lower, upper = _vector(raw, 2, where, kind)
        if not lower < upper:
            raise ParameterError(f"{where}: lower limit {lower} must be below upper {upper}")
        return math.radians(lower), math.radians(upper)
    value = _number(raw, where, kind)
    if kind == _ANGLE:
        return math.radians(value)
    if kind == _SIGN:
        if value not in (1.0, -1.0):
            raise ParameterError(f"{where}: must be +1 or -1, got {raw}")
        return int(value)
    if kind == _HEIGHT:
        return value
    if kind == _NONNEGATIVE:
        if value < 0:
            raise ParameterError(f"{where}: must not be negative, got {raw}")
        return value * _UNIT_SCALE.get(unit, 1.0)
    if value <= 0:
        raise ParameterError(f"{where}: must be positive, got {raw}")
    if value < SMALLEST[kind]:
        raise ParameterError(
            f"{where}: {value:g} is out of range: it is at least {SMALLEST[kind]:g}{_unit(kind)}"
        )
    return value * _SCALE.get(kind, 1.0) * _UNIT_SCALE.get(unit, 1.0)


def _check_cylinder(cylinder: dict[str, float], where: str) -> None:
    if "rod" in cylinder and not cylinder["rod"] < cylinder["bore"]:
        raise ParameterError(
            f"{where}.rod: the rod ({cylinder['rod'] * 1e3:g} mm) must be "
            f"thinner than the bore ({cylinder['bore'] * 1e3:g} mm)"
        )
    if not cylinder["min_length"] < cylinder["max_length"]:
        raise ParameterError(f"{where}.min_length: must be below max_length")


def _check_hydraulics(h: dict[str, Any], relief: float) -> None:
    """What the circuit's equations need of its numbers beyond their ranges."""
    for where, ok, need in (
        ("pump.efficiency", h["pump"]["efficiency"] <= 1, "at most 1"),
        ("valves.overlap", h["valves"]["overlap"] < 1, "below 1 (a fraction of spool stroke)"),
        ("valves.discharge_coefficient", h["valves"]["discharge_coefficient"] <= 1, "at most 1"),
        ("seals.breakaway", h["seals"]["breakaway"] >= 1, "at least 1 (times Coulomb)"),
        ("pump.margin", h["pump"]["margin"] < relief, "below circuit.relief_pressure"),
        ("reliefs.port_pressure", h["reliefs"]["port_pressure"] > relief, "above the main relief"),
        ("valves.bypass_closing", h["valves"]["bypass_closing"] <= 1, "at most 1 (full stroke)"),
        (
            "valves.*.P_T",
            len({h["valves"][name]["P_T"] > 0 for name in JOINT_NAMES}) == 1,
            "0 for every valve (closed centre) or positive for every valve (open centre)",
        ),
    ):
        if not ok:
            raise ParameterError(f"hydraulics.{where}: must be {need}")


def _braking(raw: dict[str, Any]) -> tuple[dict[str, Any], str]:
    """``raw`` with ``electric.braking`` taken out (a plain string of BRAKING), and it."""
    electric = raw.get("electric")
    if not isinstance(electric, dict):
        return raw, ""
    braking = electric.get("braking")
    if braking not in BRAKING:
        raise ParameterError(
            f"electric.braking: must be one of {', '.join(BRAKING)} (what braking does with "
            f"the energy), got {short(braking)}"
        )
    rest = {k: v for k, v in electric.items() if k != "braking"}
    return {**raw, "electric": rest}, str(braking)


def _check_electric(e: dict[str, Any]) -> None:
    """What the motors' and the battery's equations need of their numbers beyond their
    ranges: efficiencies in (0, 1], each duty's torque positive at standstill and the duties
    in order there, the peak curve positive up to the maximum speed, temperatures in order."""
    for where, value in (
        ("screw.efficiency", e["screw"]["efficiency"]),
        ("screw.back_efficiency", e["screw"]["back_efficiency"]),
        ("motor.efficiency", e["motor"]["efficiency"]),
        ("inverter.efficiency", e["inverter"]["efficiency"]),
    ):
        if value > 1:
            raise ParameterError(f"electric.{where}: must be in (0, 1], got {value:g}")
    motor = e["motor"]
    standstill = [motor[duty][0] for duty in DUTIES]
    if min(standstill) <= 0 or standstill != sorted(standstill):
        raise ParameterError(
            "electric.motor: the duties' torques at standstill (their first coefficients, "
            f"{', '.join(f'{x:g}' for x in standstill)} N m) must be positive and rise from "
            "S1 through S2_60 and S2_30 to peak"
        )
    speeds = np.linspace(0.0, motor["max_speed"], 201)
    peak = np.polynomial.polynomial.polyval(speeds, motor["peak"])
    if peak.min() <= 0:
        low = float(speeds[int(np.argmax(peak <= 0))])
        raise ParameterError(
            f"electric.motor.peak: reaches zero at {low:.4g} rad/s, below max_speed "
            f"({motor['max_speed']:g} rad/s)"
        )
    thermal = e["thermal"]
    if not thermal["ambient"] <= thermal["start"] < thermal["limit"]:
        raise ParameterError(
            "electric.thermal: must have ambient <= start < limit, got "
            f"{thermal['ambient']:g}, {thermal['start']:g}, {thermal['limit']:g} degC"
        )


def _check_whole_machine(w: dict[str, Any]) -> None:
    """What the tipping lines need: the blade's edge ahead of the tracks, the points above
    the ground."""
    tracks = w["undercarriage"]["track_length"] / 2
    for where, ok, need in (
        ("blade.edge", w["blade"]["edge"] > tracks, "ahead of the front idler (track_length/2)"),
        ("swing_pin", w["swing_pin"][1] > 0, "above the ground (y > 0)"),
        *(
            (f"{body}.com", w[body]["com"][1] > 0, "above the ground (y > 0)")
            for body in ("undercarriage", "house", "counterweight", "operator")
        ),
    ):
        if not ok:
            raise ParameterError(f"whole_machine.{where}: must be {need}")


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
        raise ParameterError(
            f"{where}.inertia: not positive definite "
            f"(principal moments {np.round(principal, 6).tolist()})"
        )
    if principal[0] + principal[1] < principal[2] * (1 - TRIANGLE_TOLERANCE):
        raise ParameterError(
            f"{where}.inertia: principal moments "
            f"{np.round(principal, 6).tolist()} break the triangle inequality"
        )
    return Link(raw["mass"], raw["com_distance"], raw["com_angle"], raw["com_side"], inertia)
