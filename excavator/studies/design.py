"""A design study's file, read and checked, and its design: which variants of a machine to
compute.

A study file is safe YAML (``excavator.machine.safe_yaml``)::

    schema: excavator-study/1
    machine: paper                  # a shipped machine, or a parameter file beside the study
    parameters:                     # by their path in the parameter file, in its units
      cylinders.boom.bore: {range: [0.06, 0.08]}
      hydraulics.pump.displacement: {values: [10, 12, 14]}
    design: {kind: grid, points: 3} # grid, random or lhs (with samples and seed)
    outputs: [digging, hydraulic_move]

A ``range`` is sampled at ``points`` evenly spaced values on a grid, uniformly by ``random``
and by a Latin hypercube (``lhs``, scipy.stats.qmc.LatinHypercube) with its ``seed``; a list
of ``values`` is taken as it is on a grid, and one of its values is drawn otherwise. Each
value alone, the others the machine's own, must make a valid parameter file: else the study is
refused in one line. A combination that is not valid is a variant's row with its reason.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from excavator.errors import ExcavatorError, ParameterError
from excavator.machine.parameters import parameters_from, read_yaml
from excavator.machine.text import read_text, short

__all__ = [
    "DESIGNS",
    "MAX_VARIANTS",
    "SCHEMA",
    "Parameter",
    "Study",
    "read_study",
]

SCHEMA = "excavator-study/1"
DESIGNS = ("grid", "random", "lhs")
MAX_VARIANTS = 10**6
"""The most variants a study may have: its design matrix is then 8 MB per parameter."""
MAX_PARAMETERS = 32
MAX_STUDY_BYTES = 1 << 20
DEFAULT_POINTS = 5
"""Values of each range on a grid, unless ``points`` says."""


@dataclass(frozen=True)
class Parameter:
    """A parameter varied: its ``path`` in the parameter file, its ``unit`` there, and either
    ``low`` and ``high`` (a range) or ``values`` (a list), in that unit."""

    path: str
    unit: str
    low: float = math.nan
    high: float = math.nan
    values: tuple[float, ...] = ()

    def choices(self) -> int:
        return len(self.values)


@dataclass(frozen=True)
class Study:
    """A checked study: its file, the machine's parameter file and mapping (``base``), the
    ``parameters`` varied, the design (``kind``, ``points`` per range on a grid, ``samples``
    and ``seed`` otherwise) and the named ``outputs``; ``digest``, a hash of the study's and
    the machine's files and the package's version (``excavator.studies.results``)."""

    path: Path
    machine: Path
    base: dict[str, Any]
    parameters: tuple[Parameter, ...]
    kind: str
    points: int
    samples: int
    seed: int
    outputs: tuple[str, ...]
    digest: str

    @property
    def names(self) -> list[str]:
        return [p.path for p in self.parameters]

    def size(self) -> int:
        """How many variants the design has (a grid's product, computed without overflow)."""
        if self.kind != "grid":
            return self.samples
        return math.prod(p.choices() or self.points for p in self.parameters)

    def design(self) -> np.ndarray:
        """The variants' values, (size, parameters), in the parameter file's units."""
        columns = [self._grid_axis(p) for p in self.parameters]
        if self.kind == "grid":
            mesh = np.meshgrid(*columns, indexing="ij")
            return np.column_stack([m.ravel() for m in mesh])
        if self.kind == "random":
            unit = np.random.default_rng(self.seed).random((self.samples, len(self.parameters)))
        else:
            from scipy.stats import qmc

            unit = qmc.LatinHypercube(d=len(self.parameters), seed=self.seed).random(self.samples)
        return np.column_stack([_scaled(p, unit[:, i]) for i, p in enumerate(self.parameters)])

    def _grid_axis(self, parameter: Parameter) -> np.ndarray:
        if parameter.values:
            return np.array(parameter.values)
        return np.linspace(parameter.low, parameter.high, self.points)

    def variant(self, values: np.ndarray) -> dict[str, Any]:
        """The parameter file's mapping with ``values`` (one per parameter) set."""
        raw = copy.deepcopy(self.base)
        for parameter, value in zip(self.parameters, values, strict=True):
            _leaf(raw, parameter.path)["value"] = float(value)
        return raw

    def check_values(self) -> None:
        """Each parameter's every value alone (its range's ends), the others the machine's:
        one line naming the parameter and the value that makes no valid machine."""
        for parameter in self.parameters:
            for value in parameter.values or (parameter.low, parameter.high):
                raw = copy.deepcopy(self.base)
                _leaf(raw, parameter.path)["value"] = float(value)
                try:
                    parameters_from(raw, self.machine)
                except ParameterError as error:
                    reason = str(error).removeprefix(f"{self.machine}: ")
                    raise ExcavatorError(
                        f"{self.path}: parameters.{parameter.path}: {value:g} {parameter.unit} "
                        f"makes no valid machine ({reason})"
                    ) from None


def _scaled(parameter: Parameter, unit: np.ndarray) -> np.ndarray:
    """Values of ``parameter`` at points ``unit`` in [0, 1): a list's by index, a range's
    linearly."""
    if parameter.values:
        index = np.minimum((unit * len(parameter.values)).astype(int), len(parameter.values) - 1)
        return np.asarray(parameter.values)[index]
    return parameter.low + unit * (parameter.high - parameter.low)


def _leaf(raw: dict[str, Any], path: str) -> dict[str, Any]:
    """The leaf mapping (value, unit, symbol) at the dotted ``path`` of ``raw``; KeyError."""
    node: Any = raw
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            raise KeyError(path)
        node = node[key]
    if not isinstance(node, dict) or not isinstance(node.get("value"), (int, float)):
        raise KeyError(path)
    return node


def read_study(path: Path, machine_file: Any, output_names: tuple[str, ...]) -> Study:
    """The Study of the file ``path``: one ExcavatorError naming the file and the key for
    anything wrong. ``machine_file(name)`` is the parameter file of a shipped machine;
    ``output_names``, the outputs a study may ask for."""
    from excavator.machine.safe_yaml import parse

    text = read_text(path, MAX_STUDY_BYTES, "study file", ExcavatorError)
    try:
        raw = parse(path, text)
    except ParameterError as error:
        raise ExcavatorError(str(error).replace("parameter file", "study file")) from None
    _keys(path, raw, "", {"schema", "machine", "parameters", "design", "outputs"})
    if raw.get("schema") != SCHEMA:
        raise ExcavatorError(f"{path}: schema: must be {SCHEMA!r}, got {short(raw.get('schema'))}")
    machine = _machine(path, raw.get("machine"), machine_file)
    base = read_yaml(machine)
    design = raw.get("design", {"kind": "grid"})
    if not isinstance(design, dict):
        raise ExcavatorError(f"{path}: design: must be a mapping with kind")
    _keys(path, design, "design.", {"kind", "points", "samples", "seed"})
    kind = design.get("kind")
    if kind not in DESIGNS:
        raise ExcavatorError(f"{path}: design.kind: must be one of {', '.join(DESIGNS)}")
    points = _whole(path, design, "points", DEFAULT_POINTS, 2, 10**6)
    samples = _whole(path, design, "samples", 0 if kind == "grid" else -1, 1, MAX_VARIANTS)
    seed = _whole(path, design, "seed", 0, 0, 2**32 - 1)
    parameters = _parameters(path, raw.get("parameters"), base)
    outputs = _outputs(path, raw.get("outputs"), output_names)
    digest = hashlib.sha256(
        json.dumps([text, base, _version()], sort_keys=True).encode()
    ).hexdigest()[:24]
    study = Study(path, machine, base, parameters, kind, points, samples, seed, outputs, digest)
    study.check_values()
    return study


def _version() -> str:
    from excavator import __version__

    return __version__


def _keys(path: Path, raw: dict[str, Any], where: str, known: set[str]) -> None:
    unknown = sorted(set(map(str, raw)) - known)
    if unknown:
        raise ExcavatorError(f"{path}: {where}{short(unknown[0], quote=False)}: unknown key")


def _machine(path: Path, name: Any, machine_file: Any) -> Path:
    if not isinstance(name, str) or not name:
        raise ExcavatorError(f"{path}: machine: must name a shipped machine or a parameter file")
    if name.endswith((".yaml", ".yml")):
        machine = (path.parent / name).resolve()
        if not machine.is_file():
            raise ExcavatorError(f"{path}: machine: {short(name)}: no such parameter file")
        return machine
    try:
        return Path(machine_file(name))
    except ExcavatorError as error:
        raise ExcavatorError(f"{path}: machine: {error}") from None


def _whole(path: Path, raw: dict[str, Any], key: str, default: int, low: int, high: int) -> int:
    value = raw.get(key, default)
    if value == -1:
        raise ExcavatorError(f"{path}: design.{key}: a {raw['kind']} design needs it")
    if key not in raw:
        return int(value)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ExcavatorError(f"{path}: design.{key}: must be a whole number from {low} to {high}")
    return value


def _parameters(path: Path, raw: Any, base: dict[str, Any]) -> tuple[Parameter, ...]:
    if not isinstance(raw, dict) or not 1 <= len(raw) <= MAX_PARAMETERS:
        raise ExcavatorError(
            f"{path}: parameters: must map 1 to {MAX_PARAMETERS} parameter paths to a range "
            "or a list of values"
        )
    out = []
    for name, spec in raw.items():
        where = f"{path}: parameters.{short(name, quote=False)}"
        try:
            leaf = _leaf(base, str(name))
        except KeyError:
            raise ExcavatorError(f"{where}: no such number in the parameter file") from None
        out.append(_parameter(where, str(name), str(leaf.get("unit", "")), spec))
    return tuple(out)


def _parameter(where: str, name: str, unit: str, spec: Any) -> Parameter:
    if not isinstance(spec, dict) or len(spec) != 1 or next(iter(spec)) not in ("range", "values"):
        raise ExcavatorError(f"{where}: must be {{range: [LOW, HIGH]}} or {{values: [...]}}")
    key, numbers = next(iter(spec.items()))
    if not isinstance(numbers, list) or not numbers or len(numbers) > 10**4:
        raise ExcavatorError(f"{where}.{key}: must be a list of 1 to 10000 numbers")
    for number in numbers:
        if isinstance(number, bool) or not isinstance(number, (int, float)):
            raise ExcavatorError(f"{where}.{key}: {short(number)} is not a number")
        if not math.isfinite(number):
            raise ExcavatorError(f"{where}.{key}: {number} is not finite")
    if key == "values":
        return Parameter(name, unit, values=tuple(float(v) for v in numbers))
    if len(numbers) != 2 or not numbers[0] < numbers[1]:
        raise ExcavatorError(f"{where}.range: must be [LOW, HIGH] with LOW < HIGH")
    return Parameter(name, unit, float(numbers[0]), float(numbers[1]))


def _outputs(path: Path, raw: Any, names: tuple[str, ...]) -> tuple[str, ...]:
    if not isinstance(raw, list) or not raw:
        raise ExcavatorError(f"{path}: outputs: must list one or more of {', '.join(names)}")
    for name in raw:
        if name not in names:
            raise ExcavatorError(
                f"{path}: outputs: {short(name)} is not an output; choose from {', '.join(names)}"
            )
    if len(set(raw)) != len(raw):
        raise ExcavatorError(f"{path}: outputs: an output is listed twice")
    return tuple(raw)
