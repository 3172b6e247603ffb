"""The machine as it is drawn: pin coordinates in, the paper's lengths and angles out.

A pin file (``schema: excavator-pins/1``) is a parameter file whose geometry is written as the
2-D coordinates of every joint and pin on every body, as a side-view drawing or a CAD model
gives them, instead of the paper's triangle sides and angles (Table 1, Figures 2 and 5, eqs.
20-29 and 34-39), in ``pins.unit`` (mm or m); the drawing faces forward to +x with y up. Each
moving body (boom, stick, bucket, the links) is in a frame of its own, with any origin and
any rotation: its two joints give its frame, so a rigid motion of its drawing gives the same
machine. The bracket is not so: its frame is the machine's, on which gravity and the joint
zeros hang, so a rotation of it describes another machine. It therefore declares how it is
drawn: ``frame: machine`` (any origin, x forward and y up as the machine stands), or
``horizontal: [[x, y], [x, y]]``, two points of its drawing on a horizontal line, the second
ahead of the first, whose rotation is undone. A bracket that declares neither is refused. The
swing cylinder is given in a plan view (x forward, y to the machine's left) at theta1 = 0.

The bodies and their points (the paper's names):

- ``swing`` (plan view): ``axis`` (the swing axis), ``C1`` (cylinder foot, on the house), ``H1``
  (rod pin, on the swing bracket);
- ``bracket`` (side view, x forward and y up: frame 1): ``swing_pin`` (point 0), ``boom_pin``
  (point 1), ``C2`` (boom cylinder foot);
- ``boom``: ``boom_pin``, ``stick_pin`` (point 2), ``H2`` (boom cylinder rod), ``C3`` (stick
  cylinder foot);
- ``stick``: ``stick_pin``, ``bucket_pin`` (point 3), ``H3`` (stick cylinder rod), ``C4``
  (bucket cylinder foot), ``B1`` (the H-link's pin on the stick);
- ``bucket``: ``bucket_pin``, ``tooth_tip`` (point 4), ``B2`` (the link's pin on the bucket);
- ``link_B1H4`` and ``link_B2H4``: their two pins, ``B1``/``B2`` and ``H4``.

The paper's Figure 2, which would show what each delta measures, is lost; eqs. 20-29 use
delta_L1 - delta_L2 and delta_BR1 + delta_BR2 only. We read each delta as an angle on the
drawing that makes eqs. 20, 22, 24 and 26 hold exactly (the labelled side view,
``excavator draw``, shows them): delta_L3, of 0-1 above the horizontal; delta_L1, of 1-C2 from
straight down, towards the front; delta_L2, of 1-H2 above the boom's chord 1-2; delta_BR1, of
2-C3 from 2-1; delta_BR2, of 2-H3 from the stick's chord 2-3; delta_C1, of 3-B1 from 3-2;
delta_C2, of 3-B2 from the bucket's chord 3-4; delta_C3, of B1-C4 from 3-B1 produced; and
delta_BA, of 0-H1 from 0-C1 in the plan view. The drawing faces forward to +x with y up (the
plan view: y to the machine's left); delta_BR1, delta_C1 and delta_C3 count clockwise from
their reference line, all others counter-clockwise. With this reading the conversion is
exact both ways. The one thing the equations leave free, the azimuth of H1 on
the bracket, is the ``drawing`` section's ``swing_H1``.

Centres of mass may be a point on the drawing (``com: [x, y]`` in the body's pin coordinates)
and inertias radii of gyration about it (``gyration: [kx, ky, kz]``, m, along the paper's
link axes: I = m k^2), instead of the paper's distance, angle and tensor.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from excavator.errors import ParameterError

__all__ = [
    "BODIES",
    "PIN_SCHEMA",
    "paper_points",
    "paper_to_pins",
    "pins_to_paper",
]

from excavator.machine.schemas import PAPER_SCHEMA, PIN_SCHEMA
from excavator.machine.text import short

_UNITS = {"mm": 1e-3, "m": 1.0}
BODIES = {
    "swing": ("axis", "C1", "H1"),
    "bracket": ("swing_pin", "boom_pin", "C2"),
    "boom": ("boom_pin", "stick_pin", "H2", "C3"),
    "stick": ("stick_pin", "bucket_pin", "H3", "C4", "B1"),
    "bucket": ("bucket_pin", "tooth_tip", "B2"),
    "link_B1H4": ("B1", "H4"),
    "link_B2H4": ("B2", "H4"),
}
"""Each body's points, its joint first and the next joint second (the x axis of its frame)."""
_LINK_BODY = {"base": "bracket", "boom": "boom", "stick": "stick", "bucket": "bucket"}
_GEOMETRY = ("chain", "drawing")
_TRIANGLES = {
    "swing": ("l_0C1", "l_0H1", "delta_BA"),
    "boom": ("l_1C2", "l_1H2", "delta_L1", "delta_L2"),
    "stick": ("l_2C3", "l_2H3", "delta_BR1", "delta_BR2"),
    "bucket": ("l_3B1", "l_3B2", "l_B1H4", "l_B2H4", "l_C4B1", "delta_C1", "delta_C2", "delta_C3"),
}
"""The geometry fields of each cylinder in the paper form (the rest, bores and strokes, stay)."""


def _dir(angle: float) -> np.ndarray:
    return np.array([math.cos(angle), math.sin(angle)])


def _angle(v: np.ndarray) -> float:
    return math.atan2(float(v[1]), float(v[0]))


def _wrap(angle: float) -> float:
    """``angle`` (rad) in (-pi, pi]."""
    return math.pi - (math.pi - angle) % (2 * math.pi)


def _leaf(value: Any, unit: str, symbol: str) -> dict[str, Any]:
    return {"value": value, "unit": unit, "symbol": symbol}


def _deg(angle: float) -> float:
    return math.degrees(_wrap(angle))


# -- pins -> paper -----------------------------------------------------------------------


def _points(raw: Any, where: str) -> dict[str, dict[str, np.ndarray]]:
    """The bodies' points in m, each in its body's own frame, checked."""
    if not isinstance(raw, dict):
        raise ParameterError(f"{where}: must be a mapping with unit and the bodies")
    unit = raw.get("unit")
    if unit not in _UNITS:
        raise ParameterError(f"{where}.unit: must be 'mm' or 'm', got {short(unit)}")
    scale = _UNITS[unit]
    unknown = sorted(set(map(str, raw)) - {"unit", *BODIES})
    if unknown:
        raise ParameterError(f"{where}.{unknown[0][:40]}: unknown body")
    bodies = {}
    fixed = "swing" not in raw
    for body, names in BODIES.items():
        given = raw.get(body)
        if body == "swing" and fixed:
            continue
        if not isinstance(given, dict):
            raise ParameterError(f"{where}.{body}: missing body (its points: {', '.join(names)})")
        if body == "bracket":
            given = {k: v for k, v in given.items() if k not in BRACKET_FRAME}
            names = names[1:] if fixed else names
            if fixed and "swing_pin" in given:
                raise ParameterError(
                    f"{where}.bracket.swing_pin: the swing is fixed (no swing body), so it "
                    "has no swing pin; leave it out, or draw the swing"
                )
        extra = sorted(set(map(str, given)) - set(names))
        if extra:
            raise ParameterError(f"{where}.{body}.{extra[0][:40]}: unknown point")
        bodies[body] = {n: _point(given.get(n), f"{where}.{body}.{n}") * scale for n in names}
    if fixed:  # FIXED_SWING: point 0 on point 1
        bodies["bracket"]["swing_pin"] = bodies["bracket"]["boom_pin"]
    return bodies


def _point(raw: Any, where: str) -> np.ndarray:
    if raw is None:
        raise ParameterError(f"{where}: missing point")
    if not (
        isinstance(raw, list)
        and len(raw) == 2
        and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in raw)
    ):
        raise ParameterError(f"{where}: must be two numbers [x, y]")
    point = np.array(raw, dtype=float)
    if not np.isfinite(point).all() or np.abs(point).max() > 1e5:
        raise ParameterError(f"{where}: coordinates must be finite, within 100 m")
    return point


BRACKET_FRAME = ("frame", "horizontal")
"""The bracket's declarations of how it is drawn (module docstring)."""


def _bracket_angle(raw: Any, where: str) -> float:
    """The rotation (rad) of the bracket's drawing from the machine's frame, from its
    declaration: ``frame: machine`` (0) or ``horizontal`` (the angle of its two points)."""
    given = raw.get("bracket") if isinstance(raw, dict) else None
    given = given if isinstance(given, dict) else {}
    frame, horizontal = given.get("frame"), given.get("horizontal")
    if (frame is None) == (horizontal is None):
        raise ParameterError(
            f"{where}.bracket: say how it is drawn, in one way: frame: machine (x forward, y up "
            "as the machine stands) or horizontal: [[x, y], [x, y]] (two points on a "
            "horizontal line); its rotation sets the joint zeros and gravity"
        )
    if frame is not None:
        if frame != "machine":
            raise ParameterError(f"{where}.bracket.frame: must be 'machine', got {short(frame)}")
        return 0.0
    if not isinstance(horizontal, list) or len(horizontal) != 2:
        raise ParameterError(f"{where}.bracket.horizontal: must be two points [[x, y], [x, y]]")
    first, second = (
        _point(p, f"{where}.bracket.horizontal[{i}]") for i, p in enumerate(horizontal)
    )
    if np.hypot(*(second - first)) < 1e-9:
        raise ParameterError(f"{where}.bracket.horizontal: its two points coincide")
    return _angle(second - first)


class _Body:
    """A body's points in the paper's frame of it: origin at its joint, x towards the next."""

    def __init__(
        self,
        points: dict[str, np.ndarray],
        names: tuple[str, ...],
        where: str,
        angle: float | None = None,
        chord: bool = True,
    ) -> None:
        """``angle`` (rad) is the frame's rotation on the drawing where it is not the chord's
        from the joint to the next (the bracket's and the swing's, declared); ``chord``
        False lets the two coincide (a fixed swing's bracket)."""
        joint, after = points[names[0]], points[names[1]]
        chord_vector = after - joint
        self.length = float(np.hypot(*chord_vector))
        if chord and self.length < 1e-6:
            raise ParameterError(f"{where}.{names[1]}: coincides with {names[0]}")
        self.joint, self.angle = joint, (_angle(chord_vector) if angle is None else angle)
        self.local = {n: self.to_local(p) for n, p in points.items()}

    def to_local(self, point: np.ndarray) -> np.ndarray:
        """A point of the drawing (m) in this body's paper frame (m)."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        d = point - self.joint
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    def polar(self, name: str, origin: str | None = None) -> tuple[float, float]:
        """Distance (m) and angle (rad) of point ``name`` from ``origin`` (the joint)."""
        v = self.local[name] - (self.local[origin] if origin else 0.0)
        return float(np.hypot(*v)), _angle(v)


def _geometry(bodies: dict[str, dict[str, np.ndarray]], tilt: float, where: str) -> dict[str, Any]:
    """The paper's chain, cylinder triangles and drawing of the bodies' points, the bracket's
    drawing rotated by ``tilt`` (rad) from the machine's frame."""
    fixed = "swing" not in bodies
    bracket = _Body(
        bodies["bracket"], ("swing_pin", "boom_pin"), f"{where}.bracket", tilt, chord=not fixed
    )
    boom = _Body(bodies["boom"], BODIES["boom"], f"{where}.boom")
    stick = _Body(bodies["stick"], BODIES["stick"], f"{where}.stick")
    bucket = _Body(bodies["bucket"], BODIES["bucket"], f"{where}.bucket")
    l_01, delta_l3 = bracket.polar("boom_pin")
    l_1C2, psi_c2 = bracket.polar("C2", "boom_pin")
    l_1H2, delta_l2 = boom.polar("H2")
    l_2C3, c3 = boom.polar("C3", "stick_pin")
    delta_br1 = math.pi - c3
    l_2H3, delta_br2 = stick.polar("H3")
    l_3B1, b1 = stick.polar("B1", "bucket_pin")
    delta_c1 = math.pi - b1
    l_C4B1, c4 = stick.polar("C4", "B1")
    l_3B2, delta_c2 = bucket.polar("B2")
    links = {
        name: _Body(bodies[name], BODIES[name], f"{where}.{name}").length
        for name in ("link_B1H4", "link_B2H4")
    }
    geometry: dict[str, Any] = {
        "chain": {
            "l_01": l_01,
            "delta_L3": delta_l3,
            "l_12": boom.length,
            "l_23": stick.length,
            "l_34": bucket.length,
        },
        "cylinders": {
            "boom": {
                "l_1C2": l_1C2,
                "l_1H2": l_1H2,
                "delta_L1": psi_c2 + math.pi / 2,
                "delta_L2": delta_l2,
            },
            "stick": {
                "l_2C3": l_2C3,
                "l_2H3": l_2H3,
                "delta_BR1": delta_br1,
                "delta_BR2": delta_br2,
            },
            "bucket": {
                "l_3B1": l_3B1,
                "l_3B2": l_3B2,
                "l_B1H4": links["link_B1H4"],
                "l_B2H4": links["link_B2H4"],
                "l_C4B1": l_C4B1,
                "delta_C1": delta_c1,
                "delta_C2": delta_c2,
                "delta_C3": math.pi - delta_c1 - c4,
            },
        },
        "_frames": {"base": bracket, "boom": boom, "stick": stick, "bucket": bucket},
    }
    if fixed:  # FIXED_SWING: no swing pin, no swing cylinder, no drawing
        for key in ("l_01", "delta_L3"):
            geometry["chain"].pop(key)
        return geometry
    swing = _Body(bodies["swing"], ("axis", "H1"), f"{where}.swing", angle=0.0)
    l_0C1, az_c1 = swing.polar("C1")
    l_0H1, az_h1 = swing.polar("H1")
    geometry["cylinders"]["swing"] = {"l_0C1": l_0C1, "l_0H1": l_0H1, "delta_BA": az_h1 - az_c1}
    geometry["drawing"] = {"swing_H1": az_h1}
    return geometry


def _paper_leaf(key: str, value: float) -> dict[str, Any]:
    if key.startswith("delta") or key == "swing_H1":
        return _leaf(_deg(value), "deg", key)
    return _leaf(value, "m", key)


def _link_mass(link: str, raw: Any, frame: _Body, where: str) -> Any:
    """A link's entry with a drawn centre of mass and radii of gyration turned into the
    paper's distance, angle, side and inertia tensor (about the centre of mass)."""
    if not isinstance(raw, dict) or not ({"com", "gyration"} & set(raw)):
        return raw
    out = {k: v for k, v in raw.items() if k not in ("com", "gyration")}
    if "com" in raw:
        com = raw["com"]
        point = _point(com.get("value") if isinstance(com, dict) else None, f"{where}.com")
        if not isinstance(com, dict) or com.get("unit") not in _UNITS:
            raise ParameterError(f"{where}.com.unit: must be 'mm' or 'm'")
        local = frame.to_local(point * _UNITS[com["unit"]])
        distance, angle = float(np.hypot(*local)), _angle(local)
        if not 1e-6 <= distance <= 100:
            raise ParameterError(
                f"{where}.com: {distance:g} m from the link's joint; a centre of mass must lie "
                "from 1 um to 100 m from it"
            )
        out["com_distance"] = _leaf(distance, "m", f"l_CG ({link})")
        out["com_angle"] = _leaf(abs(math.degrees(angle)), "deg", f"alpha ({link})")
        out["com_side"] = _leaf(1 if angle >= 0 else -1, "1", f"sign(alpha) ({link})")
    if "gyration" in raw:
        gyration = raw["gyration"]
        radii = gyration.get("value") if isinstance(gyration, dict) else None
        mass = out.get("mass", {}).get("value") if isinstance(out.get("mass"), dict) else None
        if not (isinstance(radii, list) and len(radii) == 3 and isinstance(mass, (int, float))):
            raise ParameterError(
                f"{where}.gyration: must be three radii [kx, ky, kz] in m, with the link's mass"
            )
        _check_gyration(radii, f"{where}.gyration")
        out["inertia"] = _leaf(
            [float(mass) * float(k) ** 2 for k in radii] + [0.0, 0.0, 0.0],
            "kg m^2",
            f"I ({link}, from radii of gyration)",
        )
    return out


def _check_gyration(radii: list[Any], where: str) -> None:
    """Radii of gyration that make a body: positive numbers whose squares (the principal
    moments over the mass) meet the triangle inequality, named as the user wrote them."""
    if not all(isinstance(k, (int, float)) and not isinstance(k, bool) for k in radii):
        raise ParameterError(f"{where}: must be three numbers [kx, ky, kz] in m")
    if not all(0 < k <= 100 for k in radii):
        raise ParameterError(f"{where}: every radius must be positive, at most 100 m")
    squares = sorted(float(k) ** 2 for k in radii)
    if squares[0] + squares[1] < squares[2] * (1 - 1e-12):
        raise ParameterError(
            f"{where}: radii {[float(k) for k in radii]} m make no body: the squares of the two "
            "smaller must add up to at least the largest's (the triangle inequality)"
        )


def pins_to_paper(raw: dict[str, Any], where: str = "pins") -> dict[str, Any]:
    """The paper form (``excavator-parameters/1``) of a pin file's raw YAML mapping: the same
    file with ``pins`` replaced by the paper's ``chain``, cylinder triangles and ``drawing``."""
    if "pins" not in raw:
        raise ParameterError("pins: missing key (a pin file's coordinates)")
    bodies = _points(raw["pins"], where)
    geometry = _geometry(bodies, _bracket_angle(raw["pins"], where), where)
    out: dict[str, Any] = {"schema": PAPER_SCHEMA}
    for key, value in raw.items():
        if key in _GEOMETRY:
            raise ParameterError(f"{key}: not in a pin file, whose pins give the geometry")
        if key not in ("schema", "pins"):
            out[key] = value
    out["chain"] = {k: _paper_leaf(k, v) for k, v in geometry["chain"].items()}
    cylinders = out.get("cylinders")
    if not isinstance(cylinders, dict):
        raise ParameterError("cylinders: must be a mapping (bores, rods and strokes)")
    if "swing" in cylinders and "swing" not in geometry["cylinders"]:
        raise ParameterError(
            "cylinders.swing: the swing is fixed (pins has no swing body), so it has no "
            "cylinder; leave it out, or draw the swing"
        )
    for name, fields in geometry["cylinders"].items():
        given = cylinders.get(name)
        if not isinstance(given, dict):
            raise ParameterError(f"cylinders.{name}: missing key")
        if twice := sorted(set(fields) & set(map(str, given))):
            raise ParameterError(
                f"cylinders.{name}.{twice[0]}: not in a pin file, whose pins give the geometry"
            )
        cylinders[name] = {**{k: _paper_leaf(k, v) for k, v in fields.items()}, **given}
    if "drawing" in geometry:
        out["drawing"] = {k: _paper_leaf(k, v) for k, v in geometry["drawing"].items()}
    links = out.get("links")
    if isinstance(links, dict):
        for link in _LINK_BODY:
            if link in links:
                links[link] = _link_mass(
                    link, links[link], geometry["_frames"][link], f"links.{link}"
                )
    return out


# -- paper -> pins -----------------------------------------------------------------------


def paper_points(
    chain: dict[str, float], cylinders: dict[str, dict[str, float]], drawing: dict[str, float]
) -> dict[str, dict[str, np.ndarray]]:
    """Every body's points (m) in its paper frame, from the paper's values in SI (rad, m)."""
    bm, st, bk = (cylinders[n] for n in ("boom", "stick", "bucket"))
    foot = chain["l_01"] * _dir(chain["delta_L3"])
    stick_pin, bucket_pin = np.array([chain["l_12"], 0.0]), np.array([chain["l_23"], 0.0])
    b1 = bucket_pin + bk["l_3B1"] * _dir(math.pi - bk["delta_C1"])
    points = {
        "bracket": {
            "swing_pin": np.zeros(2),
            "boom_pin": foot,
            "C2": foot + bm["l_1C2"] * _dir(bm["delta_L1"] - math.pi / 2),
        },
        "boom": {
            "boom_pin": np.zeros(2),
            "stick_pin": stick_pin,
            "H2": bm["l_1H2"] * _dir(bm["delta_L2"]),
            "C3": stick_pin + st["l_2C3"] * _dir(math.pi - st["delta_BR1"]),
        },
        "stick": {
            "stick_pin": np.zeros(2),
            "bucket_pin": bucket_pin,
            "H3": st["l_2H3"] * _dir(st["delta_BR2"]),
            "C4": b1 + bk["l_C4B1"] * _dir(math.pi - bk["delta_C1"] - bk["delta_C3"]),
            "B1": b1,
        },
        "bucket": {
            "bucket_pin": np.zeros(2),
            "tooth_tip": np.array([chain["l_34"], 0.0]),
            "B2": bk["l_3B2"] * _dir(bk["delta_C2"]),
        },
        "link_B1H4": {"B1": np.zeros(2), "H4": np.array([bk["l_B1H4"], 0.0])},
        "link_B2H4": {"B2": np.zeros(2), "H4": np.array([bk["l_B2H4"], 0.0])},
    }
    if "swing" not in cylinders:  # FIXED_SWING: no swing, no swing pin
        del points["bracket"]["swing_pin"]
        return points
    sw, az_h1 = cylinders["swing"], drawing["swing_H1"]
    swing = {
        "axis": np.zeros(2),
        "C1": sw["l_0C1"] * _dir(az_h1 - sw["delta_BA"]),
        "H1": sw["l_0H1"] * _dir(az_h1),
    }
    return {"swing": swing, **points}


def paper_to_pins(
    raw: dict[str, Any],
    chain: dict[str, float],
    cylinders: dict[str, dict[str, float]],
    drawing: dict[str, float],
    unit: str = "mm",
) -> dict[str, Any]:
    """The pin form of a paper-form file's raw mapping, given its checked SI values: the
    geometry becomes ``pins`` (in ``unit``), everything else is kept as written."""
    scale = _UNITS[unit]
    points = paper_points(chain, cylinders, drawing)
    out: dict[str, Any] = {"schema": PIN_SCHEMA}
    out["pins"] = {
        "unit": unit,
        **{
            body: {n: [float(x / scale) for x in p] for n, p in pts.items()}
            for body, pts in points.items()
        },
    }
    out["pins"]["bracket"] = {"frame": "machine", **out["pins"]["bracket"]}
    for key, value in raw.items():
        if key in ("schema", *_GEOMETRY):
            continue
        if key == "cylinders":
            value = {
                name: {k: v for k, v in fields.items() if k not in _TRIANGLES[name]}
                for name, fields in value.items()
            }
        out[key] = value
    return out
