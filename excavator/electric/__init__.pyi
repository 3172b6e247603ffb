"""Names for type checkers and for lazy_loader (the package: ``__init__.py``)."""

from .drive import Drive, drive_of
from .power import Battery, Flows, battery_of, flows
from .thermal import RATED_MINUTES, Repeated, Thermal, heating, repeated, rise, thermal_of

__all__ = [
    "RATED_MINUTES",
    "Battery",
    "Drive",
    "Flows",
    "Repeated",
    "Thermal",
    "battery_of",
    "drive_of",
    "flows",
    "heating",
    "repeated",
    "rise",
    "thermal_of",
]
