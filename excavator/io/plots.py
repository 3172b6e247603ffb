"""Plots with matplotlib (the optional extra ``[plot]``): the paper's Figures 6-8 redrawn,
pressures, digging-force curves, the static force envelope as a heat map, the rated lift
chart, the stability margin and a dig-and-dump cycle.

matplotlib is imported here only, with its non-interactive Agg backend.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from excavator.analysis.cycle import Cycle
from excavator.analysis.digging import DiggingForces
from excavator.analysis.envelope import EnvelopeExtremes
from excavator.analysis.lift_chart import LiftChart
from excavator.analysis.operation import Operation
from excavator.hydraulics.circuit import duty
from excavator.hydraulics.cylinders import CYLINDERS
from excavator.machine.parameters import Parameters

__all__ = [
    "HYDRAULIC_PLOT_NAMES",
    "PLOT_NAMES",
    "STABILITY_PLOT_NAMES",
    "plot_all",
    "plot_cycle",
    "plot_envelope",
    "plot_hydraulic",
    "plot_pareto",
    "plot_retimed",
    "plot_stability",
    "plot_weighing",
]

_UNITS = {
    "angle": ("joint angle", "deg"),
    "force": ("cylinder force", "kN"),
    "tau": ("joint torque", "kN m"),
    "pressure": ("working-side pressure", "MPa"),
}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Target) -> Target:
    fig.tight_layout()
    fig.savefig(path, dpi=110, format="png")
    _pyplot().close(fig)
    return path


def _curves(ax: Any, t: np.ndarray, values: np.ndarray, quantity: str, title: str) -> None:
    name, unit = _UNITS[quantity]
    for k, cylinder in enumerate(CYLINDERS):
        ax.plot(t, values[:, k], label=cylinder)
    ax.set(xlabel="t [s]", ylabel=f"{name} [{unit}]", title=title)
    ax.grid(alpha=0.3)
    ax.legend()


PLOT_NAMES = (
    "fig6_joint_angles.png",
    "fig7_cylinder_forces_loaded.png",
    "fig8_unloaded_torques_forces.png",
    "pressures.png",
    "digging_forces.png",
)
"""The files of ``plot_all``, in the order written."""
Target = Path | BinaryIO


def plot_all(
    params: Parameters,
    loaded: Operation,
    empty: Operation,
    digging: DiggingForces,
    target: Callable[[str], Target],
) -> list[Target]:
    """Draw the PNGs of PLOT_NAMES, each saved into ``target(name)`` (a path or a binary
    stream); return the targets."""
    plt = _pyplot()
    out = []
    fig, ax = plt.subplots(figsize=(7, 4))
    _curves(
        ax,
        loaded.t,
        np.degrees(loaded.q),
        "angle",
        "Figure 6: joint angles over the move path (eqs. 33-39)",
    )
    out.append(_save(fig, target("fig6_joint_angles.png")))
    fig, ax = plt.subplots(figsize=(7, 4))
    _curves(
        ax,
        loaded.t,
        loaded.force / 1e3,
        "force",
        "Figure 7: cylinder forces, move operation with load",
    )
    out.append(_save(fig, target("fig7_cylinder_forces_loaded.png")))
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    _curves(left, empty.t, empty.tau / 1e3, "tau", "Figure 8a: joint torques, no load")
    _curves(right, empty.t, empty.force / 1e3, "force", "Figure 8b: cylinder forces, no load")
    out.append(_save(fig, target("fig8_unloaded_torques_forces.png")))
    fig, ax = plt.subplots(figsize=(7, 4))
    _curves(
        ax,
        loaded.t,
        duty(params, loaded.force, loaded.rate).pressure / 1e6,
        "pressure",
        "Working-side pressures, move operation with load",
    )
    ax.axhline(params.relief_pressure / 1e6, color="k", ls="--", label="relief")
    ax.legend()
    out.append(_save(fig, target("pressures.png")))
    out.append(_digging(plt, digging, target("digging_forces.png")))
    return out


def _digging(plt: Any, digging: DiggingForces, path: Target) -> Target:
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    left.plot(np.degrees(digging.bucket_angle), digging.breakout / 1e3)
    left.set(
        xlabel="bucket angle θ4 [deg]",
        ylabel="tip force [kN]",
        title=f"Bucket breakout at relief: max {digging.bucket_breakout / 1e3:.1f} kN",
    )
    right.plot(np.degrees(digging.stick_angle), digging.tearout / 1e3)
    right.set(
        xlabel="stick angle θ3 [deg]",
        ylabel="tip force [kN]",
        title=f"Arm tear-out at relief: max {digging.arm_tearout / 1e3:.1f} kN",
    )
    for ax in (left, right):
        ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_envelope(envelope: EnvelopeExtremes, path: Target) -> Target:
    """Heat maps of the largest static |F| over the bucket angle, per boom and stick angle,
    for the boom, stick and bucket cylinders, as a PNG."""
    plt = _pyplot()
    force = envelope.heat / 1e3
    boom, stick = np.degrees(envelope.boom), np.degrees(envelope.stick)
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for ax, k in zip(axes, (1, 2, 3), strict=True):
        image = ax.pcolormesh(stick, boom, force[..., k], shading="auto")
        fig.colorbar(image, ax=ax, label="largest static |F| over θ4 [kN]")
        ax.set(
            xlabel="stick angle θ3 [deg]",
            ylabel="boom angle θ2 [deg]",
            title=f"{CYLINDERS[k]} cylinder",
        )
    return _save(fig, path)


HYDRAULIC_PLOT_NAMES = ("hydraulic_pressures.png", "hydraulic_spools.png")
"""The files of ``plot_hydraulic``."""


def plot_hydraulic(
    t: np.ndarray,
    p_a: np.ndarray,
    p_b: np.ndarray,
    spool: np.ndarray,
    relief: float,
    target: Callable[[str], Target],
) -> list[Target]:
    """Chamber pressures (Pa, (N, 4) each side) and spool positions against time ``t`` (s)
    of a hydraulic run, as HYDRAULIC_PLOT_NAMES saved into ``target(name)``."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for k, (ax, cylinder) in enumerate(zip(axes.ravel(), CYLINDERS, strict=True)):
        ax.plot(t, p_a[:, k] / 1e6, label="cap side A")
        ax.plot(t, p_b[:, k] / 1e6, label="rod side B")
        ax.axhline(relief / 1e6, color="k", ls="--", lw=0.8, label="main relief")
        ax.set(title=cylinder, ylabel="pressure [MPa]")
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set(xlabel="t [s]")
    axes[0, 0].legend()
    fig.suptitle("Chamber pressures under hydraulic actuation, move operation with load")
    out = [_save(fig, target(HYDRAULIC_PLOT_NAMES[0]))]
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, cylinder in enumerate(CYLINDERS):
        ax.plot(t, spool[:, k], label=cylinder)
    ax.set(xlabel="t [s]", ylabel="spool position [-1, 1]", title="Valve spools")
    ax.grid(alpha=0.3)
    ax.legend()
    out.append(_save(fig, target(HYDRAULIC_PLOT_NAMES[1])))
    return out


def plot_weighing(report: dict[str, Any], target: Target) -> Target:
    """Estimated against true payload (kg) of ``evaluate_weighing``'s record, at its default
    noise, with the quasistatic weigher's RMS error in the legend, as a PNG."""
    plt = _pyplot()
    true = np.asarray(report["true_kg"])
    fig, ax = plt.subplots(figsize=(5.5, 5))
    for row in report["noise_sweep"]:
        ax.plot(
            true,
            row["estimated_kg"],
            ".",
            label=f"noise {100 * row['noise']:.2f} % FS: RMS {row['rms_percent']:.2f} % of rated",
        )
    top = 1.25 * report["rated_kg"]
    ax.plot([0, top], [0, top], "k--", lw=0.8, label="exact")
    ax.set(
        xlabel="true payload [kg]",
        ylabel="estimated payload [kg]",
        title=f"Onboard weighing, {report['cycles']} synthetic cycles",
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, target)


def plot_retimed(
    t: np.ndarray, speed: np.ndarray, uses: dict[str, np.ndarray], title: str, target: Target
) -> Target:
    """A retimed path, as a PNG: above, its path speed (its own s per s) against time (s);
    below, each binding limit's use of its derated value along it, ``uses`` by name."""
    plt = _pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    top.plot(t, speed, "k-", lw=1)
    top.set(ylabel="path speed [1]", title=title)
    for name, use in uses.items():
        bottom.plot(t, 100 * use, lw=1, label=name)
    bottom.axhline(100, color="k", lw=0.6, ls="--")
    bottom.set(xlabel="t [s]", ylabel="use of the derated limit [%]", ylim=(0, 110))
    bottom.legend(fontsize=7, loc="lower right")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    return _save(fig, target)


def plot_pareto(front: np.ndarray, machine: str, target: Target) -> Target:
    """The least energy (kJ) against the duration (s) of the optimal dig-to-dump motions
    ``front`` (N, 2), as a PNG: each solve a point, joined in order."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(front[:, 0], front[:, 1] / 1e3, "o-", ms=4)
    ax.set(
        xlabel="cycle time, dig to dump [s]",
        ylabel="least energy [kJ]",
        title=f"Energy against time, {machine}",
    )
    ax.set_ylim(bottom=0)  # the whole energy: the front's shape at its true scale
    ax.grid(alpha=0.3)
    return _save(fig, target)


def plot_study(
    x: np.ndarray, y: np.ndarray, front: np.ndarray, labels: tuple[str, str], target: Target
) -> Target:
    """Two outputs of a study's variants against each other, as a PNG: every variant a dot,
    its non-dominated ones (indices ``front``) marked and joined."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(x, y, ".", ms=3, color="0.6", label="variants")
    ax.plot(x[front], y[front], "o-", ms=5, color="C3", label="non-dominated")
    ax.set(xlabel=labels[0], ylabel=labels[1], title="Study: the non-dominated variants")
    ax.grid(alpha=0.3)
    ax.legend()
    return _save(fig, target)


STABILITY_PLOT_NAMES = ("lift_chart.png", "stability_margin.png")
"""The files of ``plot_stability``, where the parameter file describes the whole machine."""


def plot_stability(
    chart: LiftChart, t: np.ndarray, margins: dict[str, np.ndarray], target: Callable[[str], Target]
) -> list[Target]:
    """The rated lift chart, one panel per case (kg, radius across, height up; * where the
    hydraulics limit), and the stability margins (m) against time of each run in
    ``margins``; saved into ``target(name)`` for the names of STABILITY_PLOT_NAMES."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(chart.cases), figsize=(13, 4.2), sharey=True)
    top = np.nanmax(chart.rated)
    for ax, case, rated, limit in zip(axes, chart.cases, chart.rated, chart.limit, strict=True):
        image = ax.imshow(
            rated,
            origin="upper",
            cmap="viridis",
            vmin=0,
            vmax=top,
            extent=(*_edges(chart.radius), *_edges(chart.height)),
            aspect="auto",
        )
        for i, h in enumerate(chart.height):
            for j, r in enumerate(chart.radius):
                if not np.isnan(rated[i, j]):
                    star = "*" if limit[i, j] == "hydraulic" else ""
                    ax.text(
                        r,
                        h,
                        f"{rated[i, j]:.0f}{star}",
                        ha="center",
                        va="center",
                        color="w",
                        fontsize=8,
                    )
        ax.set(title=case, xlabel="radius from the slew axis [m]")
    axes[0].set_ylabel("bucket pin height above ground [m]")
    fig.colorbar(image, ax=axes, label="rated load [kg] (* hydraulics limit)")
    fig.suptitle("Rated lift capacity, ISO 10567: min(75 % tipping, 87 % hydraulic), no bucket")
    out = [_save_untight(fig, target(STABILITY_PLOT_NAMES[0]))]
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, margin in margins.items():
        ax.plot(t, margin, label=label)
    ax.axhline(0.0, color="k", ls="--", label="tipping")
    ax.set(
        xlabel="t [s]",
        ylabel="stability margin [m]",
        title="Centre of pressure's distance inside the support, move operation",
    )
    ax.grid(alpha=0.3)
    ax.legend()
    out.append(_save(fig, target(STABILITY_PLOT_NAMES[1])))
    return out


def _edges(centres: np.ndarray) -> tuple[float, float]:
    """The outer edges (low, high) of evenly spaced cell centres, in either order."""
    step = abs(centres[1] - centres[0]) if len(centres) > 1 else 1.0
    return float(centres.min() - step / 2), float(centres.max() + step / 2)


def _save_untight(fig: Any, path: Target) -> Target:
    fig.savefig(path, dpi=110, format="png")
    _pyplot().close(fig)
    return path


def plot_cycle(cycle: Cycle, pressure: np.ndarray, relief: float, target: Target) -> Target:
    """One dig-and-dump cycle over time: the cylinder forces (kN), the working-side pressures
    (MPa, ``pressure`` (N, 4) in Pa, with the ``relief`` pressure) and the soil's force on
    the teeth (kN) with the payload (kg), each phase marked; saved into ``target``."""
    from excavator.analysis.cycle import PHASES

    plt = _pyplot()
    fig, (forces, pressures, soil) = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    _curves(forces, cycle.t, cycle.operation.force / 1e3, "force", "Cylinder forces")
    forces.title.set_y(1.1)
    _curves(pressures, cycle.t, pressure / 1e6, "pressure", "Working-side pressures")
    pressures.axhline(relief / 1e6, color="k", ls="--", lw=1)
    soil.plot(cycle.t, np.linalg.norm(cycle.tip_force, axis=1) / 1e3, color="#6b4f2a")
    soil.set(xlabel="t [s]", ylabel="soil force at the teeth [kN]", title="Soil and payload")
    load = soil.twinx()
    load.plot(cycle.t, cycle.payload, color="#1e5aa8")
    load.set_ylabel("payload [kg]", color="#1e5aa8")
    for ax in (forces, pressures, soil):
        for j, name in enumerate(PHASES):
            at = cycle.t[cycle.phase == j]
            if len(at):
                ax.axvspan(at[0], at[-1], color="0.5", alpha=0.08 * (j % 2))
                if ax is forces:
                    ax.text(
                        (at[0] + at[-1]) / 2,
                        1.02,
                        name,
                        transform=ax.get_xaxis_transform(),
                        ha="center",
                        fontsize=7,
                    )
    return _save(fig, target)
