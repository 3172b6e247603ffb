"""The registry of commands: each command is one record (``Command``) in the module of what
the user does with it, holding its arguments, its run function and its help examples together.
Adding a command touches its own module and ``ROOMS`` below, nothing else."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from excavator.io.output import Outputs

__all__ = ["Command", "Failures", "Size", "commands"]

Failures = Sequence[str]
"""The lines that make a run fail after its data is written (``--strict``): exit 1."""


@dataclass(frozen=True)
class Size:
    """A command's size knob: the option a user shrinks, its value and the work it makes.

    ``units(value)`` is the work (``unit``: samples, poses, steps) at a value of the knob;
    ``pilot`` are two small values whose runs measure bytes and seconds per unit; at or below
    ``small`` units of work the run is known small and is not estimated. ``less`` is False
    for a knob whose larger values are less work (``--dt``). ``pilot_args`` are set on the
    pilots too (a trajectory's pilots run on the move); ``setting`` turns a pilot's value
    into the option's (a list's first items); ``output(value)``, where given, is what the
    outputs' size grows with, where not the work (a heat map grows with --grid, not its
    cube); ``advice`` replaces "use OPTION VALUE or less" where no option shrinks the run.
    ``rate`` (s, s per unit), where given, is a constant measured on the machine the docs
    name, in place of pilots too long to run: the outputs are small."""

    option: str
    attribute: str
    value: float
    unit: str
    units: Callable[[float], float]
    pilot: tuple[float, float]
    small: float
    integer: bool = True
    less: bool = True
    pilot_args: dict[str, Any] = field(default_factory=dict)
    setting: Callable[[float], Any] | None = None
    output: Callable[[float], float] | None = None
    advice: str | None = None
    rate: tuple[float, float] | None = None

    def is_small(self) -> bool:
        return self.units(self.value) <= self.small


@dataclass(frozen=True)
class Command:
    """One command of ``excavator COMMAND``.

    ``arguments`` adds its own options to its parser; ``run`` takes the parsed options and the
    run's outputs and returns its ``--strict`` failures; the first of ``examples`` is run by
    the tests, so it runs in seconds; ``machine`` gives it the machine options (``--params``,
    ``--payload``, ``--payload-mass``, ``--soil-density``); ``size`` is the knob of its
    parsed options' size, whose bytes and time are checked before it runs (``costs``).
    """

    name: str
    summary: str
    arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace, Outputs], Failures]
    examples: tuple[str, ...]
    machine: bool = False
    size: Callable[[argparse.Namespace], Size | None] | None = None

    def epilog(self) -> str:
        """The examples section that ends the command's help."""
        return "examples:\n" + "\n".join(f"  {line}" for line in self.examples)


ROOMS = (
    ("the motion", "excavator.cli.motion"),
    ("actuation", "excavator.cli.actuators"),
    ("planning", "excavator.cli.planning"),
    ("studies", "excavator.cli.studies"),
    ("the machine", "excavator.cli.machine"),
    ("limits", "excavator.cli.limits"),
    ("digging", "excavator.cli.digging"),
    ("logs", "excavator.cli.logs"),
    ("seeing", "excavator.cli.seeing"),
    ("tools", "excavator.cli.tools"),
)
"""What the user does, and the module of its commands (each a ``COMMANDS`` tuple)."""


def commands() -> dict[str, Command]:
    """Every command by name, in the order of ``ROOMS``."""
    from importlib import import_module

    found: dict[str, Command] = {}
    for _, module in ROOMS:
        for command in import_module(module).COMMANDS:
            found[command.name] = command
    return found
