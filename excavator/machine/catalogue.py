"""The machines that ship with the package, by name: ``--machine NAME`` and ``excavator
machines``.

Each is a parameter file beside the xacro (``urdf/``), with where its numbers come from and
what its source does not give (which the file then labels an assumption or leaves out).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from excavator.errors import ExcavatorError
from excavator.machine.parameters import urdf_dir
from excavator.machine.text import nearest

__all__ = ["DEFAULT_MACHINE", "MACHINES", "ShippedMachine", "machine_file"]


@dataclass(frozen=True)
class ShippedMachine:
    """A shipped machine: its ``name``, its parameter ``files`` in ``urdf/`` (the first is
    what ``--machine`` loads), what it is, its ``source`` and what that source ``lacks``."""

    name: str
    files: tuple[str, ...]
    summary: str
    source: str
    lacks: str

    @property
    def path(self) -> Path:
        return urdf_dir() / self.files[0]


MACHINES = (
    ShippedMachine(
        "paper",
        ("mini_excavator.yaml", "mini_excavator_pins.yaml"),
        "the mini hydraulic excavator of the paper, in its paper form and its pin form",
        "Dynamic modelling of the manipulator of a mini-hydraulic excavator in load condition: "
        "Tables 1 and 2 (geometry, masses, inertias), the section LOAD ON THE BUCKET",
        "the relief pressure, joint limits, hydraulic circuit and whole machine: each value a "
        "labelled assumption of the file, with its reason or source",
    ),
    ShippedMachine(
        "exact",
        ("exact.yaml",),
        "the eXact project's planar model of a Volvo ECR25 Electric front with electric "
        "linear actuators (not the catalogue ECR25)",
        "GitHub xuexianlim/eXactMPC: Python/excavatorConstants.py at commit 37ded62c (points, "
        "masses, centres of mass, pitch inertias, ground), MATLAB/simulation.m at commit "
        "b118d750 (actuator and joint ranges), Python/excavatorModel.py at commit 335d372c "
        "(the actuators' lead, efficiency and motor torque limits); the battery from Volvo CE "
        "(CONEXPO-CON/AGG News, 28 September 2021)",
        "the boom swing (fixed), inertia about all but the pitch axis, a circuit (the actuators "
        "are electric), bucket section, soil, whole machine and linkage masses: absent, not "
        "assumed; the motors' and inverter's efficiency, rotor inertia, top speed, battery "
        "resistance, braking and temperatures: labelled assumptions; the move is fitted",
    ),
)
"""Every shipped machine; the first is the default."""

DEFAULT_MACHINE = MACHINES[0].name


def machine_file(name: str) -> Path:
    """The parameter file of the shipped machine ``name``; an unknown name is one line with
    the nearest names."""
    for machine in MACHINES:
        if machine.name == name:
            return machine.path
    names = [m.name for m in MACHINES]
    raise ExcavatorError(
        f"unknown machine {name[:40]!r}{nearest(name, names)} (excavator machines lists "
        f"them: {', '.join(names)})"
    )
