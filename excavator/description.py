"""Description: the xacro in ``urdf/`` turned into URDF text for one parameter file."""

from __future__ import annotations

import math

from .errors import ExcavatorError
from .parameters import Parameters, urdf_dir

__all__ = ["XACRO_FILE", "urdf_text"]

XACRO_FILE = "excavator.urdf.xacro"


def urdf_text(params: Parameters, payload_mass: float = 0.0) -> str:
    """The URDF (XML text) of the machine of ``params`` with a payload of ``payload_mass`` kg.

    The payload is a point mass at the bucket's centre of mass (eq. 32), on a fixed link.
    """
    import xacro  # about 20 ms: only where a URDF is made

    if not (math.isfinite(payload_mass) and payload_mass >= 0):
        raise ExcavatorError(
            f"payload mass must be a non-negative number of kg, got {payload_mass}")
    mappings = {"params": str(params.path.resolve()), "payload_mass": repr(float(payload_mass))}
    try:
        document = xacro.process_file(str(urdf_dir() / XACRO_FILE), mappings=mappings)
        return document.toprettyxml(indent="  ")
    except (xacro.XacroException, OSError, KeyError, TypeError) as error:
        raise ExcavatorError(f"{params.path}: the xacro failed: {error}") from None
