"""What a study computes of each variant: named outputs, each a few numbers (columns named
with their SI unit), from the package's own analyses, and the row of a variant.

- ``digging``: the ISO 6015 bucket breakout and arm tear-out forces at relief
  (``excavator.analysis.digging``), N;
- ``move_forces``: the largest cylinder force (N) and working-side pressure (Pa, p = F / A)
  of each cylinder over the move of eq. 33 with the rated payload (quasi-static RNEA);
- ``rated_lift``: ISO 10567's rated load at 3 m from the slew axis, 0 m above the ground,
  the least of its three cases (``excavator.analysis.lift_chart``), kg;
- ``stability``: the least stability margin over the move, the house straight ahead, m;
- ``hydraulic_move``: the move on the hydraulic circuit for 3 s at 1 ms (the compiled
  engine): point 3's largest tracking error after 1 s (m) and the pump's shaft energy (J);
- ``dig_cycle``: the dig-and-dump cycle in sandy loam (the paper's soil): its time (s) and
  the energy its cylinders deliver (J, ``excavator.io.cycles``);
- ``retimed``: the fastest period of the move within the circuit's limits at the default
  margin (``excavator.analysis.retiming``, 3001 points), s.

A variant whose parameter file is not valid, or whose analysis refuses it (an arm that cannot
reach, a simulation that diverges), has its reason and no outputs (NaN): one line, like the
command's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from excavator.analysis.operation import Operation
    from excavator.dynamics.model import ExcavatorModel
    from excavator.machine.parameters import Parameters
    from excavator.studies.design import Study

__all__ = ["OUTPUTS", "Output", "Variant", "evaluate", "output_columns"]

CYLINDERS = ("swing", "boom", "stick", "bucket")
LIFT_RADIUS, LIFT_HEIGHT = 3.0, 0.0
"""The rated lift's cell (m): the issue's 3 m from the slew axis, at ground level."""
HYDRAULIC_DURATION, HYDRAULIC_DT = 3.0, 1e-3
RETIMING_GRID = 3001
SOIL = "sandy-loam"


class Variant:
    """One variant's parameters, and what its outputs share, each made on first use: its
    model (rated payload) and the move operation of eq. 33 on it."""

    def __init__(self, params: Parameters) -> None:
        self.params = params

    @cached_property
    def model(self) -> ExcavatorModel:
        from excavator.dynamics.model import load_model

        return load_model(self.params)

    @cached_property
    def move(self) -> Operation:
        from excavator.analysis.operation import move_operation

        return move_operation(self.model)


@dataclass(frozen=True)
class Output:
    """An output: its ``columns`` and what computes them of a Variant."""

    columns: tuple[str, ...]
    compute: Callable[[Variant], list[float]]


def _digging(variant: Variant) -> list[float]:
    from excavator.analysis.digging import digging_forces

    forces = digging_forces(variant.params)
    return [forces.bucket_breakout, forces.arm_tearout]


def _move_forces(variant: Variant) -> list[float]:
    from excavator.hydraulics.circuit import duty

    op = variant.move
    pressure = duty(variant.params, op.force, op.rate).pressure
    return [*np.abs(op.force).max(axis=0), *np.nanmax(pressure, axis=0)]


def _rated_lift(variant: Variant) -> list[float]:
    from excavator.analysis.lift_chart import lift_chart

    chart = lift_chart(variant.model, np.array([LIFT_RADIUS]), np.array([LIFT_HEIGHT]))
    rated = chart.rated[:, 0, 0]
    if np.isnan(rated).all():
        raise ExcavatorError(f"the bucket pin cannot reach {LIFT_RADIUS:g} m, {LIFT_HEIGHT:g} m")
    return [float(np.nanmin(rated))]


def _stability(variant: Variant) -> list[float]:
    from excavator.analysis.stability import stability
    from excavator.dynamics.whole_machine import whole_machine

    op = variant.move
    return [float(stability(whole_machine(variant.model), op.q, op.qd, op.qdd).margin.min())]


def _hydraulic_move(variant: Variant) -> list[float]:
    from excavator.analysis.actuation import hydraulic_simulation, ledger
    from excavator.hydraulics.circuit import circuit_of

    model = variant.model
    sim = hydraulic_simulation(model, HYDRAULIC_DT, HYDRAULIC_DURATION)
    late = sim.column("t") >= 1.0
    shaft = ledger(sim, circuit_of(model.params).pump_efficiency).shaft
    return [float(sim.column("error")[late].max()), shaft]


def _dig_cycle(variant: Variant) -> list[float]:
    from excavator.analysis.cycle import dig_cycle
    from excavator.hydraulics.circuit import duty
    from excavator.io.cycles import cycle_summary
    from excavator.machine.soils import load_soils

    model = variant.model
    soil = load_soils()[SOIL]
    run = dig_cycle(model.with_payload(0.0), soil)
    load = duty(model.params, run.operation.force, run.operation.rate)
    summary = cycle_summary(run, load, soil.density(model.params.gravity))
    return [summary.time, summary.energy]


def _retimed(variant: Variant) -> list[float]:
    from excavator.analysis.retiming import Limits, move_joint_path, retime

    model = variant.model
    return [retime(model, move_joint_path(model), Limits(), RETIMING_GRID).duration]


OUTPUTS = {
    "digging": Output(("bucket_breakout_N", "arm_tearout_N"), _digging),
    "move_forces": Output(
        (*(f"peak_force_{c}_N" for c in CYLINDERS), *(f"peak_pressure_{c}_Pa" for c in CYLINDERS)),
        _move_forces,
    ),
    "rated_lift": Output(("rated_lift_3m_kg",), _rated_lift),
    "stability": Output(("least_margin_m",), _stability),
    "hydraulic_move": Output(("tracking_error_m", "pump_shaft_J"), _hydraulic_move),
    "dig_cycle": Output(("cycle_time_s", "cycle_energy_J"), _dig_cycle),
    "retimed": Output(("fastest_period_s",), _retimed),
}
"""Every output by name (module docstring)."""


def output_columns(names: tuple[str, ...]) -> list[str]:
    """The columns of the outputs ``names``, in order."""
    return [column for name in names for column in OUTPUTS[name].columns]


def evaluate(study: Study, values: np.ndarray) -> tuple[list[float], str]:
    """The outputs of the variant ``values`` (one per parameter) and its reason: ("" and
    every output) or (a one-line reason and NaNs)."""
    from excavator.machine.parameters import parameters_from

    try:
        variant = Variant(parameters_from(study.variant(values), study.machine))
        row = [float(v) for name in study.outputs for v in OUTPUTS[name].compute(variant)]
        return row, ""
    except ExcavatorError as error:
        reason = str(error).removeprefix(f"{study.machine}: ").splitlines()[0]
        return [float("nan")] * len(output_columns(study.outputs)), reason
