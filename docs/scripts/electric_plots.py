"""The electric-actuation page's two figures: the eXact machine's motors' operating points
over their torque-speed limits, and the battery's state of charge over an hour of cycles.

    python docs/scripts/electric_plots.py docs/

Run by hand (a minute), not by the tests: the hour is the settled cycle (the second of two)
repeated, its state of charge falling by that cycle's draw each time.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from excavator.analysis.electric import ElectricController, ElectricPiece, electric_pieces
from excavator.analysis.simulation import move_reference
from excavator.dynamics.model import load_model
from excavator.electric.drive import Drive, drive_of
from excavator.electric.power import battery_of
from excavator.machine.catalogue import machine_file
from excavator.machine.parameters import DUTIES, load_parameters

PERIOD, DT = 9.0, 1e-3  # the fitted move slowed to 9 s: within every limit


def _run() -> tuple[Drive, list[ElectricPiece]]:
    params = load_parameters(machine_file("exact"))
    model, drive = load_model(params, 0.0), drive_of(params)
    steps = round(2 * PERIOD / DT)
    reference = move_reference(params, DT, steps, 0, PERIOD)
    x0 = np.concatenate([reference.q[0], reference.qd[0]])
    controller = ElectricController(model, drive)
    pieces = list(
        electric_pieces(model, controller, battery_of(params), reference.piece, x0, steps)
    )
    return drive, pieces


def main(folder: Path) -> None:
    drive, pieces = _run()
    speed = np.concatenate([p.speed for p in pieces])
    torque = np.concatenate([p.torque for p in pieces])
    soc = np.concatenate([p.soc for p in pieces])
    fig, ax = plt.subplots(figsize=(8, 5))
    w = np.linspace(0, drive.max_speed, 200)
    for duty in DUTIES:
        ax.plot(w, drive.limit(duty, w), label=duty.replace("_", "-"))
    for k, name in enumerate(("boom", "stick", "bucket"), start=1):
        ax.plot(np.abs(speed[:, k]), np.abs(torque[:, k]), ".", ms=1, label=name)
    ax.set(xlabel="motor speed |ω| [rad/s]", ylabel="motor torque |T| [N m]", ylim=(0, 65))
    ax.set_title("The eXact machine's motors on its move in 9 s, over their limits")
    ax.legend(markerscale=8)
    fig.tight_layout()
    fig.savefig(folder / "electric_motors.png", dpi=110)
    per = round(PERIOD / DT)
    cycle = soc[per : 2 * per + 1] - soc[per]  # the settled cycle's fall
    cycles = int(3600 / PERIOD)
    hour = np.concatenate([k * cycle[-1] + cycle[:-1] for k in range(cycles)])
    t = np.arange(len(hour)) * DT / 60
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, 100 * (1 + hour))
    ax.set(xlabel="time [min]", ylabel="state of charge [%]")
    ax.set_title(f"{cycles} cycles of the 9 s move from a full 20 kWh battery")
    fig.tight_layout()
    fig.savefig(folder / "electric_soc.png", dpi=110)


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs"))
