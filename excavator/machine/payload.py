"""The load in the bucket (section LOAD ON THE BUCKET, eqs. 30-31).

The heaped volume is the struck volume plus the excess heaped above it at the standard's
angle of repose: 1:1 for SAE J296, 1:2 for CECE. The mass is the soil density times it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from excavator.errors import ExcavatorError
from excavator.machine.parameters import Parameters, require_bucket

__all__ = [
    "MAX_PAYLOAD",
    "STANDARDS",
    "BucketLoad",
    "bucket_load",
    "checked_mass",
    "excess_volume",
    "resolve_payload",
    "struck_volume",
]

STANDARDS = ("sae", "cece")
"""Bucket rating standards: SAE J296 (1:1 repose) and CECE (1:2 repose)."""


@dataclass(frozen=True)
class BucketLoad:
    """A rated bucket load: volumes in m^3, mass in kg, soil density in kg/m^3."""

    standard: str
    struck_volume: float
    excess_volume: float
    heaped_volume: float
    soil_density: float
    mass: float

    def as_dict(self) -> dict[str, float | str]:
        """The load as plain JSON-ready values."""
        return asdict(self)


def struck_volume(bucket: dict[str, float]) -> float:
    """V_s = P_area (W_f + W_r) / 2 (m^3), eq. 30."""
    return bucket["P_area"] * (bucket["W_f"] + bucket["W_r"]) / 2


def excess_volume(bucket: dict[str, float], standard: str) -> float:
    """V_e (m^3), eq. 31: L_b W_f^2 / 4 - W_f^3 / 12 (SAE J296) or half of it (CECE)."""
    if standard not in STANDARDS:
        raise ExcavatorError(f"unknown bucket standard {standard!r}: choose sae or cece")
    lb, wf = bucket["L_b"], bucket["W_f"]
    sae = lb * wf**2 / 4 - wf**3 / 12
    return sae if standard == "sae" else sae / 2


def bucket_load(
    params: Parameters, standard: str = "sae", soil_density: float | None = None
) -> BucketLoad:
    """The heaped load V_h = V_s + V_e and its mass m_C = rho V_h (kg).

    ``soil_density`` (kg/m^3) defaults to the parameter file's (sandy loam, 1200).
    """
    bucket = require_bucket(params, f"a rated load ({standard})")
    rho = params.soil_density if soil_density is None else soil_density
    if rho is None:
        raise ExcavatorError(
            f"{params.path.name}: a rated load needs the soil's density: the file has no soil "
            "section; give --soil-density KG_M3"
        )
    if not (math.isfinite(rho) and rho > 0):
        raise ExcavatorError(f"soil density must be a positive number of kg/m^3, got {rho}")
    vs = struck_volume(bucket)
    ve = excess_volume(bucket, standard)
    return BucketLoad(standard, vs, ve, vs + ve, rho, rho * (vs + ve))


def resolve_payload(
    params: Parameters, payload: str | float = "rated", soil_density: float | None = None
) -> float:
    """The payload mass (kg) for ``payload``: "sae", "cece", "none", a mass in kg, or
    "rated" (the default): SAE J296's heaped load where the file has a bucket section, else
    none."""
    if payload == "rated":
        payload = "sae" if params.bucket is not None else "none"
    if isinstance(payload, str):
        if payload == "none":
            return 0.0
        if payload not in STANDARDS:
            raise ExcavatorError(
                f"payload must be sae, cece, none or a mass in kg, got {payload!r}"
            )
        return bucket_load(params, payload, soil_density).mass
    return checked_mass(float(payload))


MAX_PAYLOAD = 1e6
"""Largest payload (kg) taken: wide enough for any excavator."""


def checked_mass(mass: float) -> float:
    """``mass`` (kg) if it is a payload: finite, from 0 to MAX_PAYLOAD; else ExcavatorError."""
    if not (math.isfinite(mass) and 0 <= mass <= MAX_PAYLOAD):
        raise ExcavatorError(
            f"payload mass must be a non-negative number of kg up to {MAX_PAYLOAD:g}, got {mass}"
        )
    return mass
