"""The labelled side view: the paper's lost Figures 2 and 5, drawn for any machine.

``side_view`` draws, at a pose, the bodies, the joints 0-4, every pin, the cylinders and the
six-bar's links, each labelled with its name; each length of eqs. 20-29 and 34-39 as a
dimension line with its symbol and value; each angle as an arc with its symbol and value;
and a plan view of the swing cylinder. It is what a user holds beside their drawing to see
that the parameter file is right. matplotlib (the optional extra ``[plot]``) is imported
here only. Text stays text in SVG, and every pin's marker is an SVG group ``pin-NAME`` (joints:
``point-K``), so the drawing can be read back and checked.
"""

from __future__ import annotations

import math
from typing import Any, BinaryIO

import numpy as np

from excavator.hydraulics.pins import pin_points
from excavator.kinematics.frames import link_poses
from excavator.machine.parameters import Parameters

__all__ = ["ANGLES", "LENGTHS", "side_view"]

LENGTHS = {  # symbol: the two points it joins, in the side view (or the plan view: swing)
    "l_01": ("0", "1"),
    "l_12": ("1", "2"),
    "l_23": ("2", "3"),
    "l_34": ("3", "4"),
    "l_1C2": ("1", "C2"),
    "l_1H2": ("1", "H2"),
    "l_2C3": ("2", "C3"),
    "l_2H3": ("2", "H3"),
    "l_3B1": ("3", "B1"),
    "l_3B2": ("3", "B2"),
    "l_B1H4": ("B1", "H4"),
    "l_B2H4": ("B2", "H4"),
    "l_C4B1": ("B1", "C4"),
}
"""Every length of eqs. 20-29 and 34-39 in the side view: symbol -> the points it joins."""
ANGLES = {  # symbol: vertex, the reference direction's point (or a direction), the arm's point
    "δ_L3": ("0", "horizontal", "1"),
    "δ_L1": ("1", "down", "C2"),
    "δ_L2": ("1", "2", "H2"),
    "δ_BR1": ("2", "1", "C3"),
    "δ_BR2": ("2", "3", "H3"),
    "δ_C1": ("3", "2", "B1"),
    "δ_C2": ("3", "4", "B2"),
    "δ_C3": ("B1", "produced 3", "C4"),
}
"""Every angle of eqs. 20-29 and 34-39 in the side view: symbol -> vertex, reference, arm."""
_BODIES = {
    "bracket": ("0", "1", "C2"),
    "boom": ("1", "H2", "2", "C3"),
    "stick": ("2", "H3", "C4", "B1", "3"),
    "bucket": ("3", "B2", "4"),
}
_YELLOW, _STEEL, _DIM = "#f5b00d", "#404045", "#1e5aa8"


def _value(params: Parameters, symbol: str) -> float:
    """The parameter behind a symbol of LENGTHS or ANGLES (m or rad)."""
    key = symbol.replace("δ_", "delta_")
    for section in (params.chain, *params.cylinders.values()):
        if key in section:
            return section[key]
    raise KeyError(symbol)


def _points(params: Parameters, q: np.ndarray) -> dict[str, np.ndarray]:
    """Side-view points (m, frame 1: x forward, y up) at ``q`` with the swing at 0."""
    side = np.array([[0.0, *q[1:]]])
    poses = link_poses(params, side)
    points = {
        name: p[0, :2] for name, p in pin_points(params, side).items() if name not in ("C1", "H1")
    }  # the swing cylinder is in the plan view
    if not params.swing_fixed:  # a fixed swing has no point 0 (FIXED_SWING)
        points["0"] = np.zeros(2)
    for k, link in enumerate(("boom", "stick", "bucket"), start=1):
        points[str(k)] = poses[link][1][0, :2]
    rotation, origin = poses["bucket"]
    points["4"] = (origin + rotation[:, :, 0] * params.chain["l_34"])[0, :2]
    return points


def _direction(points: dict[str, np.ndarray], vertex: str, ref: str) -> float:
    if ref == "horizontal":
        return 0.0
    if ref == "down":
        return -math.pi / 2
    if ref.startswith("produced "):
        v = points[vertex] - points[ref.split()[1]]
    else:
        v = points[ref] - points[vertex]
    return math.atan2(v[1], v[0])


def _arc(ax: Any, points: dict[str, np.ndarray], symbol: str, value: float) -> None:
    vertex, ref, arm = ANGLES[symbol]
    start = _direction(points, vertex, ref)
    end = _direction(points, vertex, arm)
    sweep = (end - start + math.pi) % (2 * math.pi) - math.pi  # the shorter way round
    radius = 0.09 + 0.015 * (list(ANGLES).index(symbol) % 3)
    t = np.linspace(start, start + sweep, 40)
    centre = points[vertex]
    ax.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), color=_DIM, lw=0.8)
    ax.plot(
        *np.column_stack(
            [centre, centre + 1.4 * radius * np.array([math.cos(start), math.sin(start)])]
        ),
        color=_DIM,
        lw=0.5,
        ls=":",
    )
    mid = start + sweep / 2
    at = centre + 1.9 * radius * np.array([math.cos(mid), math.sin(mid)])
    ax.text(
        *at,
        f"{symbol} = {math.degrees(value):.2f}°",
        fontsize=6,
        color=_DIM,
        ha="center",
        va="center",
    )


def _dimension(
    ax: Any, a: np.ndarray, b: np.ndarray, symbol: str, value: float, offset: float
) -> None:
    d = b - a
    normal = np.array([-d[1], d[0]]) / max(float(np.hypot(*d)), 1e-12)
    a2, b2 = a + offset * normal, b + offset * normal
    ax.annotate(
        "",
        xy=tuple(b2),
        xytext=tuple(a2),
        arrowprops={"arrowstyle": "<->", "color": _DIM, "lw": 0.6},
    )
    mid = (a2 + b2) / 2 + 0.02 * normal
    ax.text(
        *mid,
        f"{symbol} = {value:.3f} m",
        fontsize=6,
        color=_DIM,
        ha="center",
        va="center",
        rotation=_upright(math.degrees(math.atan2(d[1], d[0]))),
        rotation_mode="anchor",
    )


def _upright(degrees: float) -> float:
    return degrees - 180 if degrees > 90 else degrees + 180 if degrees < -90 else degrees


def _plan(ax: Any, params: Parameters, swing: float) -> None:
    """The swing cylinder in plan view (x forward, y to the left) at theta1 = ``swing``."""
    c = params.cylinders["swing"]
    h1 = params.drawing["swing_H1"] + swing  # the bracket turns by theta1 about y
    c1 = h1 - swing - c["delta_BA"]  # C1 is on the house: theta1 = 0 in its own frame
    points = {
        "0": np.zeros(2),
        "C1": c["l_0C1"] * np.array([math.cos(c1), math.sin(c1)]),
        "H1": c["l_0H1"] * np.array([math.cos(h1), math.sin(h1)]),
    }
    ax.plot(
        *np.column_stack([points["C1"], points["H1"]]), color=_STEEL, lw=4, solid_capstyle="round"
    )
    for name in ("0", "C1", "H1"):
        ax.plot(*points[name], "o", color="k", ms=4, gid=f"plan-{name}")
        ax.annotate(name, points[name], xytext=(4, 4), textcoords="offset points", fontsize=8)
    _dimension(ax, points["0"], points["C1"], "l_0C1", c["l_0C1"], 0.05)
    _dimension(ax, points["0"], points["H1"], "l_0H1", c["l_0H1"], -0.05)
    t = np.linspace(c1, h1, 30)
    ax.plot(0.12 * np.cos(t), 0.12 * np.sin(t), color=_DIM, lw=0.8)
    ax.text(
        0.22 * math.cos(t[15]),
        0.22 * math.sin(t[15]),
        f"α_BA = θ1 + δ_BA, δ_BA = {math.degrees(c['delta_BA']):.2f}°",
        fontsize=6,
        color=_DIM,
        ha="center",
    )
    ax.set(
        aspect="equal",
        title="swing cylinder, plan view (x forward, y left)",
        xlabel="x [m]",
        ylabel="y [m]",
    )
    ax.grid(alpha=0.2)


def side_view(params: Parameters, q: np.ndarray) -> Any:
    """The labelled side view of the machine of ``params`` at joint angles ``q`` (rad), with
    the plan view of the swing cylinder: a matplotlib Figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.fonttype"] = "none"  # text stays text: the labels can be read back
    points = _points(params, np.asarray(q, dtype=float))
    if params.swing_fixed:  # no swing to show in a plan view
        fig, side = plt.subplots(figsize=(12, 8))
    else:
        fig, (side, plan) = plt.subplots(1, 2, figsize=(16, 8), width_ratios=[3, 1])
    for body, names in _BODIES.items():
        outline = np.array([points[n] for n in names if n in points])
        side.fill(*outline.T, color=_YELLOW, alpha=0.35, lw=1.5, ec="#b07d00", label=body)
    for k in (2, 3, 4):
        ends = np.column_stack([points[f"C{k}"], points[f"H{k}"]])
        side.plot(*ends, color=_STEEL, lw=5, solid_capstyle="round", alpha=0.8)
    for link in (("B1", "H4"), ("B2", "H4")):
        side.plot(*np.column_stack([points[link[0]], points[link[1]]]), color="k", lw=2.5)
    for name, point in points.items():
        joint = name.isdigit()
        side.plot(
            *point,
            "o" if not joint else "s",
            color="k" if not joint else "#c0392b",
            ms=4 if not joint else 6,
            gid=f"point-{name}" if joint else f"pin-{name}",
        )
        side.annotate(
            name,
            (float(point[0]), float(point[1])),
            xytext=(5, 5),
            textcoords="offset points",
            fontsize=9 if joint else 8,
            weight="bold" if joint else "normal",
        )
    for i, (symbol, (a, b)) in enumerate(LENGTHS.items()):
        if a not in points or b not in points:
            continue  # the swing's, in the plan view, or a fixed swing's
        _dimension(
            side,
            points[a],
            points[b],
            symbol,
            _value(params, symbol),
            0.035 * (1 + i % 3) * (1 if i % 2 else -1),
        )
    for symbol, (vertex, *_) in ANGLES.items():
        if vertex in points:
            _arc(side, points, symbol, _value(params, symbol))
    if params.whole_machine is not None:
        _whole_machine(side, params.whole_machine)
    elif params.ground is not None:
        _ground(side, points, params.ground)
    degrees = ", ".join(f"{math.degrees(x):.1f}" for x in q)
    joints = "1-4" if params.swing_fixed else "0-4"
    side.set(
        aspect="equal",
        xlabel="x [m] (forward)",
        ylabel="y [m] (up)",
        title=f"{params.path.name}: side view at θ = ({degrees}) deg (joints {joints} red, "
        "pins black)",
    )
    side.grid(alpha=0.2)
    if not params.swing_fixed:
        _plan(plan, params, float(q[0]))
    fig.tight_layout()
    return fig


def _ground(ax: Any, points: dict[str, np.ndarray], ground: float) -> None:
    """The ground line, ``ground`` (m) above the boom foot (point 1), under the drawing."""
    xs = np.array([p[0] for p in points.values()])
    height = points["1"][1] + ground
    ax.plot([xs.min() - 0.3, xs.max() + 0.3], [height, height], color="#7a5230", lw=2)
    ax.annotate(
        f"ground, {-ground:.3f} m below point 1",
        (xs.min() - 0.3, height),
        xytext=(0, -12),
        textcoords="offset points",
        fontsize=8,
        color="#7a5230",
    )


def _whole_machine(ax: Any, w: dict[str, Any]) -> None:
    """The rest of the machine at slew 0, in frame I (point 0 at the origin): the ground, the
    slew axis, the tracks, the blade up (and its edge down), the house and the counterweight
    as boxes, and each body's centre of mass as a marker (SVG group ``com-NAME``)."""
    from matplotlib.patches import Rectangle

    x0, y0 = w["swing_pin"]
    under = w["undercarriage"]
    half = under["track_length"] / 2
    ax.axhline(-y0, color="#6b4f2a", lw=1.5)
    ax.plot([-x0, -x0], [-y0, 1.6 - y0], color="k", lw=0.8, ls="-.")
    ax.annotate("slew axis", (-x0, 1.6 - y0), fontsize=8, ha="center")
    boxes = (
        (under["com"], under["size"], "#202024"),
        (w["house"]["com"], w["house"]["size"], _STEEL),
        (w["counterweight"]["com"], w["counterweight"]["size"], "#606066"),
    )
    for (cx, cy), (sx, sy, _), colour in boxes:
        ax.add_patch(
            Rectangle((cx - x0 - sx / 2, cy - y0 - sy / 2), sx, sy, color=colour, alpha=0.25)
        )
    blade = w["blade"]
    ax.add_patch(
        Rectangle(
            (blade["edge"] - x0 - 0.04, blade["com_up"][1] - y0 - blade["height"] / 2),
            0.08,
            blade["height"],
            color=_YELLOW,
            alpha=0.6,
        )
    )
    for name, (x, label) in {
        "front": (half, "front idler (tipping line, blade up)"),
        "rear": (-half, "rear idler"),
        "blade": (blade["edge"], "blade edge (tipping line, blade down)"),
    }.items():
        ax.plot(x - x0, -y0, "^", color="#6b4f2a", ms=7, gid=f"tipping-{name}")
        ax.annotate(
            label,
            (x - x0, -y0),
            xytext=(0, -14),
            textcoords="offset points",
            fontsize=7,
            ha="center",
            rotation=0 if name == "rear" else 12,
        )
    coms = {
        name: w[name]["com"] for name in ("undercarriage", "house", "counterweight", "operator")
    }
    coms["blade"] = blade["com_up"]
    for name, (x, y) in coms.items():
        ax.plot(x - x0, y - y0, "P", color="#c0392b", ms=7, gid=f"com-{name}")
        ax.annotate(
            f"CoM {name} ({w[name]['mass']:g} kg)",
            (x - x0, y - y0),
            xytext=(5, -10),
            textcoords="offset points",
            fontsize=7,
        )


def save(fig: Any, target: BinaryIO, fmt: str) -> None:
    """Save ``fig`` as ``fmt`` (svg or png) into ``target`` and free it."""
    import matplotlib.pyplot as plt

    fig.savefig(target, format=fmt, dpi=150)
    plt.close(fig)
