"""What an electric simulation comes to: its summary and its energy ledger from the battery
to the arm, per run and per cycle, gathered piece by piece in bounded memory, and the
motors' heat over the cycle repeated (``excavator.electric.thermal``)."""

from __future__ import annotations

import json

import numpy as np

from excavator.analysis.electric import ElectricPiece
from excavator.electric.drive import Drive
from excavator.electric.power import battery_of
from excavator.electric.thermal import Repeated, heating, repeated, thermal_of
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.kinematics.path import MOVE_PERIOD
from excavator.machine.parameters import Parameters

__all__ = ["LINES", "ElectricTotals", "electric_summary", "ledger_text"]

LINES = (
    ("battery", "drawn from the battery's charge (V I)"),
    ("resistance", "lost in its internal resistance (I^2 R)"),
    ("braking", "burnt in the braking resistor"),
    ("inverters", "lost in the inverters"),
    ("motors", "lost in the motors"),
    ("rotors", "kept as the rotors' kinetic energy (J omega domega/dt)"),
    ("screws", "lost in the screws"),
    ("arm", "work on the arm (sum of F v)"),
)
"""The ledger's lines (J): the battery's, then where it went. They must add up."""


class ElectricTotals:
    """The ledger and summary of an electric run, gathered piece by piece in time order:
    each line's energy (J) per cycle of ``period`` (s; default the move's, MOVE_PERIOD),
    the peaks, the flags, the heating of the last whole cycle, point 3's error after 1 s."""

    def __init__(
        self, params: Parameters, drive: Drive, dt: float, period: float = MOVE_PERIOD
    ) -> None:
        self.params, self.drive, self.dt, self.period = params, drive, dt, period
        self.cycles: dict[int, dict[str, float]] = {}
        self.limited, self.overspeed = np.zeros(4, dtype=bool), np.zeros(4, dtype=bool)
        self.peak_torque, self.peak_speed = np.zeros(4), np.zeros(4)
        self.peak_power, self.late_error, self.end = 0.0, 0.0, 0.0
        self.soc, self.samples = 1.0, 0
        self._last: tuple[float, dict[str, np.ndarray]] | None = None  # last sample's t, powers
        self._share: list[np.ndarray] = []
        self._last_cycle: np.ndarray | None = None

    def _powers(self, piece: ElectricPiece) -> dict[str, np.ndarray]:
        f, d = piece.flows, self.drive
        rate = piece.speed / d.ratio
        screw = (piece.torque - d.rotor_inertia * d.ratio * piece.rod) * piece.speed
        arm = np.nan_to_num(piece.force * rate)
        return {
            "battery": f.chemical,
            "resistance": f.resistance_loss,
            "braking": f.burnt,
            "inverters": f.inverter_loss.sum(axis=1),
            "motors": f.motor_loss.sum(axis=1),
            "rotors": np.nansum(d.rotor_inertia * piece.speed * d.ratio * piece.rod, axis=1),
            "screws": np.nan_to_num(screw - piece.force * rate).sum(axis=1),
            "arm": arm.sum(axis=1),
        }

    def add(self, piece: ElectricPiece) -> None:
        """One piece; its first sample follows the last piece's last."""
        powers, t = self._powers(piece), piece.t
        ending = {k: v[-1:] for k, v in powers.items()}
        if self._last is not None:  # the interval between the last piece and this one
            before, last = self._last
            powers = {k: np.concatenate([last[k], v]) for k, v in powers.items()}
            t = np.concatenate([[before], t])
        cycle = np.floor(t[:-1] / self.period + 1e-9).astype(int)
        for k in np.unique(cycle):
            inside = cycle == k
            book = self.cycles.setdefault(int(k), dict.fromkeys([name for name, _ in LINES], 0.0))
            for name, power in powers.items():
                book[name] += float(np.sum((power[1:] + power[:-1])[inside]) / 2 * self.dt)
        self._heat(piece)
        self.limited |= piece.limited.any(axis=0) > 0
        self.overspeed |= piece.overspeed.any(axis=0)
        self.peak_torque = np.fmax(
            self.peak_torque, np.nanmax(np.abs(piece.torque), axis=0, initial=0.0)
        )
        self.peak_speed = np.fmax(
            self.peak_speed, np.nanmax(np.abs(piece.speed), axis=0, initial=0.0)
        )
        self.peak_power = max(self.peak_power, float(piece.flows.chemical.max()))
        late = piece.t >= 1.0
        if late.any():
            self.late_error = max(self.late_error, float(piece.error[late].max()))
        self.end, self.soc, self.samples = (
            float(piece.t[-1]),
            float(piece.soc[-1]),
            self.samples + len(piece.t),
        )
        self._last = (float(piece.t[-1]), ending)

    def _heat(self, piece: ElectricPiece) -> None:
        """Keep the heating of the cycle under way; a finished cycle becomes the last one.
        The piece is cut where its samples start a cycle (whole arrays, not sample by
        sample)."""
        share = heating(self.drive, piece.torque)
        per_cycle = round(self.period / self.dt) if np.isfinite(self.period) else 0
        index = self.samples + np.arange(len(share))
        starts = np.flatnonzero(index % per_cycle == 0) if per_cycle else np.zeros(0, int)
        head, *cycles = np.split(share, starts)  # each of ``cycles`` starts a cycle
        if len(head):
            self._share.append(head)
        for part in cycles:
            if self._share:  # the cycle under way ends where this part starts
                self._last_cycle = np.concatenate(self._share)
            self._share = [part]

    def heat(self) -> Repeated:
        """The motors' heat over the last whole cycle (or the run, if shorter) repeated."""
        cycle = self._last_cycle if self._last_cycle is not None else np.concatenate(self._share)
        return repeated(thermal_of(self.params, self.drive), cycle, self.dt)

    def drive_hours(self) -> float:
        """Hours a full battery lasts at this run's mean draw (inf if it draws none)."""
        return battery_of(self.params).hours(self.whole()["battery"], self.end)

    def whole(self) -> dict[str, float]:
        """The ledger of the whole run (J)."""
        return {name: sum(c[name] for c in self.cycles.values()) for name, _ in LINES}


def closure(book: dict[str, float]) -> float:
    """How far the lines after the battery's miss it, as a share of the largest line."""
    spent = sum(v for k, v in book.items() if k != "battery")
    return abs(book["battery"] - spent) / max(abs(v) for v in book.values())


def electric_summary(totals: ElectricTotals, wall: float) -> str:
    """The summary under a simulation's table."""
    book, heat = totals.whole(), totals.heat()
    thermal = thermal_of(totals.params, totals.drive)
    hours = totals.drive_hours()
    moving = [k for k, c in enumerate(CYLINDERS) if c in totals.params.cylinders]
    peaks = ", ".join(
        f"{CYLINDERS[k]} {totals.peak_torque[k]:.1f} N m at up to {totals.peak_speed[k]:.0f} rad/s"
        for k in moving
    )
    flagged = [CYLINDERS[k] for k in moving if totals.limited[k] or totals.overspeed[k]]
    heats = "; ".join(
        f"{CYLINDERS[k]} "
        + (
            f"settles at {heat.steady[k]:.0f} degC"
            if heat.continuous[k]
            else f"reaches its limit after {heat.hours[k]:.2f} h"
        )
        for k in moving
    )
    return (
        f"point-3 error: {1e3 * totals.late_error:.3f} mm at most after 1 s. Motors: {peaks}. "
        + (
            f"At a limit (torque or speed): {', '.join(flagged)}. "
            if flagged
            else "Within every limit. "
        )
        + f"Battery: {book['battery']:.1f} J over {totals.end:g} s, peak "
        f"{totals.peak_power / 1e3:.2f} kW, "
        f"state of charge {100 * totals.soc:.4f} %; {hours:.1f} h per charge at this rate. "
        f"Heat, the cycle repeated (tau {thermal.tau / 60:.1f} min): {heats}. "
        f"Simulated {totals.end:g} s in {wall:.2f} s."
    )


def ledger_text(totals: ElectricTotals, head: str, fmt: str) -> str:
    """The ledger per run and per cycle, as a table or JSON."""
    book, cycles = totals.whole(), totals.cycles
    ends = {k: (k + 1) * totals.period for k in cycles}
    full = [c for k, c in sorted(cycles.items()) if ends[k] <= totals.end + 1e-9]
    if fmt == "json":
        return json.dumps(
            {
                "run": book,
                "cycles": full,
                "closure": closure(book),
                "hours_per_charge": totals.drive_hours(),
            },
            indent=1,
        )
    rows = [
        f"{name:<11} {book[name]:>12.1f}  "
        + "  ".join(f"{c[name]:>10.1f}" for c in full)
        + f"  {text}"
        for name, text in LINES
    ]
    header = f"{'line':<11} {'run [J]':>12}  " + "  ".join(
        f"{'cycle ' + str(i + 1) + ' [J]':>10}" for i in range(len(full))
    )
    worst = max([closure(book), *(closure(c) for c in full)])
    return (
        f"{head}\n\n{header}\n"
        + "\n".join(rows)
        + f"\n\nThe lines after the battery's add up to it within {100 * worst:.3f} % "
        f"(run and every cycle). {totals.drive_hours():.1f} h per charge at this rate.\n"
    )
