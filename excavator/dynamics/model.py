"""The model: a parameter file and a payload, built into a Pinocchio model through the URDF."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from excavator.hydraulics.cylinders import check_geometry
from excavator.machine.description import urdf_text
from excavator.machine.parameters import Parameters, load_parameters
from excavator.machine.payload import resolve_payload

__all__ = ["ExcavatorModel", "load_model"]


@dataclass
class ExcavatorModel:
    """The machine: its parameters, payload (kg), URDF text and Pinocchio model.

    ``model.gravity`` is set from the parameter file; the payload is part of the bucket body.
    """

    params: Parameters
    payload_mass: float
    urdf: str
    model: pin.Model
    data: pin.Data = field(repr=False)
    threads: int = field(default_factory=lambda: os.cpu_count() or 1)
    _pool: pin.ModelPool | None = field(default=None, repr=False)

    @property
    def pool(self) -> pin.ModelPool:
        """Pinocchio's pool of model copies, for batch algorithms over many states."""
        if self._pool is None:
            self._pool = pin.ModelPool(self.model, self.threads)
        return self._pool


def load_model(
    params: str | Path | Parameters | None = None,
    payload: str | float = "sae",
    soil_density: float | None = None,
) -> ExcavatorModel:
    """Build the machine of a parameter file (default: the paper's) with its payload.

    ``payload`` is "sae" (SAE J296 heaped load, the default), "cece", "none", or a mass in kg;
    ``soil_density`` (kg/m^3) overrides the file's. Raises ExcavatorError (ParameterError for
    a bad file) with a one-line reason.
    """
    if not isinstance(params, Parameters):
        params = load_parameters(params)
    check_geometry(params)
    mass = resolve_payload(params, payload, soil_density)
    urdf = urdf_text(params, mass)
    model = pin.buildModelFromXML(urdf)
    model.gravity.linear = np.array([0.0, 0.0, -params.gravity])
    return ExcavatorModel(params, mass, urdf, model, model.createData())
