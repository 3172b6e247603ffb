"""Seeing the machine: playback in the browser and the paper's figures as PNGs."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from excavator.cli import options
from excavator.cli.common import hydraulic_run, need_extra, say
from excavator.cli.registry import Command, Failures
from excavator.errors import ExcavatorError

if TYPE_CHECKING:
    from excavator.cli.registry import Size
    from excavator.dynamics.model import ExcavatorModel
    from excavator.io.output import Outputs


def _plot_stability(loaded: ExcavatorModel, empty: ExcavatorModel, streams: dict[str, Any]) -> None:
    """The rated lift chart and the move operation's stability margins, loaded and empty."""
    from excavator.analysis.lift_chart import lift_chart
    from excavator.analysis.operation import move_operation
    from excavator.analysis.stability import stability
    from excavator.dynamics.whole_machine import whole_machine
    from excavator.io.plots import plot_stability

    margins = {}
    for label, model in (("loaded", loaded), ("empty", empty)):
        op = move_operation(model)
        margins[f"{label}, blade up"] = stability(whole_machine(model), op.q, op.qd, op.qdd).margin
    plot_stability(lift_chart(loaded), op.t, margins, streams.__getitem__)


def _cycle_playback(args: argparse.Namespace) -> tuple[Any, ...]:
    """The model, operation, scene and title of ``play --cycle``: --samples frames."""
    from excavator.analysis.cycle import CycleSpec, dig_cycle
    from excavator.dynamics.model import load_model
    from excavator.machine.soils import load_soils
    from excavator.viewer.cycle import cycle_scene

    model = load_model(args.params, "none")
    soils = load_soils()
    if args.soil not in soils:
        raise ExcavatorError(
            f"--soil {args.soil!r}: no such soil; choose one of {', '.join(sorted(soils))}"
        )
    spec = CycleSpec()
    run = dig_cycle(model, soils[args.soil], spec, sum(spec.durations) / (args.samples - 1))
    title = f"excavator: dig-and-dump cycle in {args.soil}"
    return model, run.operation, cycle_scene(model, run, spec), title


def _play_arguments(parser: argparse.ArgumentParser) -> None:
    options.params_and_payload(parser)
    parser.add_argument(
        "--samples",
        metavar="N",
        type=options.samples,
        default=301,
        help="frames over one period (default: 301)",
    )
    parser.add_argument(
        "--speed",
        metavar="X",
        type=options.speed,
        default=1.0,
        help="playback speed, 1 = real time (default: 1)",
    )
    parser.add_argument("--open", action="store_true", help="open the viewer in a browser")
    parser.add_argument(
        "--cycle",
        action="store_true",
        help="play the dig-and-dump cycle of `excavator cycle` instead: the soil with its cut "
        "and the soil's force on the teeth as an arrow",
    )
    parser.add_argument(
        "--soil",
        metavar="NAME",
        default="sandy-loam",
        help="the soil of --cycle, by name in the shipped soils (default: sandy-loam)",
    )
    parser.add_argument(
        "--html",
        metavar="FILE",
        type=Path,
        help="write a self-contained page (no server, no network) instead",
    )


def _play_size(args: argparse.Namespace) -> Size | None:
    """--samples of a page; a live viewer writes nothing and runs until stopped."""
    from excavator.cli.registry import Size

    if args.html is None:
        return None
    return Size("--samples", "samples", args.samples, "frames", float, (11, 211), 5000)


def play(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import time

    from excavator.analysis.operation import move_operation
    from excavator.budget import require
    from excavator.dynamics.model import load_model
    from excavator.viewer.live import serve
    from excavator.viewer.page import write_page
    from excavator.viewer.scene import BYTES_PER_FRAME

    require(args.samples * BYTES_PER_FRAME, f"a playback of {args.samples} frames")
    legend = None
    if args.cycle:
        from excavator.viewer.cycle import CYCLE_LEGEND

        model, op, scene, title = _cycle_playback(args)
        legend = CYCLE_LEGEND
    else:
        model = load_model(args.params, args.payload)
        op, scene = move_operation(model, args.samples), None
        title = f"excavator: loaded move operation, payload {model.payload_mass:.2f} kg"
    if args.html is not None:
        page = outputs.open(args.html)
        if legend is None:
            write_page(model, op, page, speed=args.speed, title=title)
        else:
            write_page(model, op, page, args.speed, title, None, legend, scene)
        return ()
    with serve(model, op, speed=args.speed, scene=scene) as vis:
        tell = (lambda text: None) if args.quiet else say
        tell(f"excavator play: viewer at {vis.url()} (Ctrl-C to stop)")
        if args.open:
            import webbrowser

            if not webbrowser.open(vis.url(), new=2):
                tell(f"excavator play: no browser could be opened; open {vis.url()} yourself")
        while True:
            time.sleep(3600)


def _plot_arguments(parser: argparse.ArgumentParser) -> None:
    options.params_and_payload(parser)
    parser.add_argument(
        "--output",
        dest="folder",
        metavar="DIR",
        type=Path,
        required=True,
        help="folder for the PNGs",
    )
    parser.add_argument(
        "--actuation",
        choices=("force", "hydraulic"),
        default="force",
        help="hydraulic: also the chamber pressures and spools of the move under hydraulic "
        "actuation (needs the [engine] extra) (default: force)",
    )


def plot(args: argparse.Namespace, outputs: Outputs) -> Failures:
    import numpy as np

    need_extra("matplotlib", "plot", "plot")  # before its folder is made
    if args.actuation == "hydraulic":
        need_extra("casadi", "engine", "--actuation hydraulic")

    from excavator.analysis.digging import digging_forces
    from excavator.analysis.operation import move_operation
    from excavator.dynamics.model import load_model
    from excavator.io.plots import (
        HYDRAULIC_PLOT_NAMES,
        PLOT_NAMES,
        STABILITY_PLOT_NAMES,
        plot_all,
        plot_hydraulic,
    )

    loaded = load_model(args.params, args.payload)
    empty = load_model(loaded.params, "none")
    hydraulic = None
    if args.actuation == "hydraulic":
        hydraulic, _ = hydraulic_run(loaded, 1e-3, 3.0, 10.0, None)
    args.folder.mkdir(parents=True, exist_ok=True)
    names = PLOT_NAMES + (HYDRAULIC_PLOT_NAMES if hydraulic is not None else ())
    if loaded.params.whole_machine is not None:
        names += STABILITY_PLOT_NAMES
    streams = {name: outputs.open_binary(args.folder / name) for name in names}
    plot_all(
        loaded.params,
        move_operation(loaded),
        move_operation(empty),
        digging_forces(loaded.params),
        streams.__getitem__,
    )
    if loaded.params.whole_machine is not None:
        _plot_stability(loaded, empty, streams)
    if hydraulic is not None:
        column = hydraulic.column
        p_a, p_b, spool = (
            np.column_stack([column(f"{n}{k}") for k in range(1, 5)]) for n in ("pA", "pB", "spool")
        )
        plot_hydraulic(
            column("t"), p_a, p_b, spool, loaded.params.relief_pressure, streams.__getitem__
        )
    return ()


PLAY = Command(
    "play",
    "play the loaded move operation in the browser (meshcat)",
    _play_arguments,
    play,
    (
        "excavator play --html move.html",
        "excavator play --cycle --open",
    ),
    machine=False,
    size=_play_size,
)

PLOT = Command(
    "plot",
    "PNGs of the paper's Figures 6-8, pressures and digging forces (needs the [plot] extra)",
    _plot_arguments,
    plot,
    ("excavator plot --output figures",),
    machine=False,
)

COMMANDS = (
    PLAY,
    PLOT,
)
