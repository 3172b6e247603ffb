"""The model: a parameter file built into a Pinocchio model through the URDF, once for the
empty machine; a payload is added by Pinocchio's inertia algebra (``with_payload``)."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from excavator.hydraulics.cylinders import check_geometry
from excavator.machine.description import urdf_text
from excavator.machine.parameters import Parameters, load_parameters
from excavator.machine.payload import checked_mass, resolve_payload

__all__ = ["ExcavatorModel", "load_model"]

PAYLOAD_FRAME = "payload"
"""The URDF's frame of the payload: the bucket's centre of mass (eq. 32), fixed to the bucket."""


@dataclass
class ExcavatorModel:
    """The machine: its parameters, payload (kg) and Pinocchio model.

    ``model.gravity`` is set from the parameter file; the payload is a point mass at the
    bucket's centre of mass (eq. 32), part of the bucket body. ``empty_bucket`` is the
    bucket's own spatial inertia, which the payload is added to. ``urdf`` is the URDF text of
    the loaded machine, made when first asked for (the viewer's and MJCF's geometry).
    """

    params: Parameters
    payload_mass: float
    model: pin.Model = field(repr=False)
    data: pin.Data = field(repr=False)
    empty_bucket: pin.Inertia = field(repr=False)
    threads: int = field(default_factory=lambda: os.cpu_count() or 1, repr=False)
    _pool: pin.ModelPool | None = field(default=None, repr=False)
    _urdf: str | None = field(default=None, repr=False)

    def __repr__(self) -> str:
        return (
            f"ExcavatorModel({self.params.path.name}, payload {self.payload_mass:.2f} kg, "
            f"{self.model.nq} joints)"
        )

    @property
    def pool(self) -> pin.ModelPool:
        """Pinocchio's pool of model copies, for batch algorithms over many states."""
        if self._pool is None:
            self._pool = pin.ModelPool(self.model, self.threads)
        return self._pool

    @property
    def urdf(self) -> str:
        """The URDF text of this machine with its payload."""
        if self._urdf is None:
            self._urdf = urdf_text(self.params, self.payload_mass)
        return self._urdf

    def _payload_inertia(self, mass: float) -> tuple[int, pin.Inertia]:
        """The bucket's joint, and the spatial inertia of ``mass`` kg at the payload's frame
        in it: a point mass, no inertia of its own (eq. 32)."""
        frame = self.model.frames[self.model.getFrameId(PAYLOAD_FRAME)]
        lever = np.array(frame.placement.translation)
        return frame.parentJoint, pin.Inertia(mass, lever, np.zeros((3, 3)))

    def with_payload(self, mass: float) -> ExcavatorModel:
        """The same machine carrying ``mass`` kg instead (0: empty): the bucket's inertia is
        its own plus the point mass's, by Pinocchio's inertia algebra, as the URDF parser
        folds the payload's fixed link into the bucket."""
        mass = checked_mass(mass)
        if mass == self.payload_mass:
            return self
        joint, payload = self._payload_inertia(mass)
        model = pin.Model(self.model)
        model.inertias[joint] = self._loaded_bucket(payload)
        return ExcavatorModel(
            self.params, mass, model, model.createData(), self.empty_bucket, self.threads
        )

    def _loaded_bucket(self, payload: pin.Inertia) -> pin.Inertia:
        """The bucket's inertia with ``payload``: Pinocchio's sum, its centre of mass
        weighted as Pinocchio's URDF parser weighs a fixed link's (m_b/m c_b + m_p/m c_p), so
        that the model is the xacro-built one to the last bit; empty, the bucket's own
        inertia exactly (adding a massless point would round its centre of mass)."""
        bucket = self.empty_bucket
        if payload.mass == 0:
            return bucket.copy()
        total = bucket.mass + payload.mass
        lever = (bucket.mass / total) * bucket.lever + (payload.mass / total) * payload.lever
        return pin.Inertia(total, lever, (bucket + payload).inertia)

    def payload_alone(self, mass: float = 1.0) -> ExcavatorModel:
        """The payload of ``mass`` kg on massless links: its torques, which are linear in its
        mass, with no difference of two machines."""
        joint, payload = self._payload_inertia(checked_mass(mass))
        model = pin.Model(self.model)
        for j in range(1, model.njoints):
            model.inertias[j] = pin.Inertia.Zero()
        model.inertias[joint] = payload
        return ExcavatorModel(
            self.params, mass, model, model.createData(), pin.Inertia.Zero(), self.threads
        )


def load_model(
    params: str | Path | Parameters | None = None,
    payload: str | float = "rated",
    soil_density: float | None = None,
) -> ExcavatorModel:
    """Build the machine of a parameter file (default: the paper's) with its payload.

    ``payload`` is "rated" (the default: SAE J296's heaped load where the file has a bucket
    section, else none), "sae", "cece", "none", or a mass in kg;
    ``soil_density`` (kg/m^3) overrides the file's. Raises ExcavatorError (ParameterError for
    a bad file) with a one-line reason.
    """
    if not isinstance(params, Parameters):
        params = load_parameters(params)
    check_geometry(params)
    mass = resolve_payload(params, payload, soil_density)
    urdf = urdf_text(params, 0.0)
    model = pin.buildModelFromXML(urdf)
    model.gravity.linear = np.array([0.0, 0.0, -params.gravity])
    bucket = model.frames[model.getFrameId(PAYLOAD_FRAME)].parentJoint
    empty = ExcavatorModel(
        params, 0.0, model, model.createData(), model.inertias[bucket].copy(), _urdf=urdf
    )
    return empty.with_payload(mass)
