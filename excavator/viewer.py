"""Viewer: meshcat playback of an operation, live in the browser or as a self-contained page.

The scene is computed first, with NumPy, as world transforms of simple solids per frame
(``build_scene``); meshcat only draws it, as a self-contained page (``write_page``) or live
(``serve``). The world is z-up (REP 103): frame I of the paper hangs under it by
``WORLD_FROM_PAPER``.

What the scene shows: the four bodies as the URDF's visuals (machine yellow), the payload
heaped in the bucket, each cylinder as a barrel from its cap pin C_k and a rod to its rod pin
H_k, the six-bar links B1-H4 and B2-H4, the path of point 3, a ground grid, and a side view.
Each barrel's colour shows its force: red pushes, blue pulls, and the colour's strength is
|F| over that cylinder's peak |F| in the operation (grey at zero force).

meshcat is imported only here, and only when a scene is drawn.
"""

from __future__ import annotations

import base64
import contextlib
import html as html_escape
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np
import pinocchio as pin

from .errors import ExcavatorError
from .hydraulics import CYLINDERS, pin_points
from .kinematics import WORLD_FROM_PAPER, link_poses
from .model import ExcavatorModel
from .operation import Operation
from .output import write_atomically

__all__ = [
    "BYTES_PER_FRAME", "PULL_COLOUR", "PUSH_COLOUR", "Scene", "Solid", "build_scene",
    "force_colours", "screenshot", "serve", "static_page", "write_page",
]

BYTES_PER_FRAME = 65536
"""Memory (bytes) one frame of a playback takes, its recorded commands included: an
estimate, rounded up (the 301-frame page is 1.7 MB)."""
MAX_SPEED = 1e3
"""Fastest playback, as a multiple of real time."""

PUSH_COLOUR = np.array([0.86, 0.08, 0.06])
"""Barrel colour at a cylinder's peak push."""
PULL_COLOUR = np.array([0.05, 0.30, 0.95])
"""Barrel colour at a cylinder's peak pull."""
ZERO_FORCE_COLOUR = np.array([0.62, 0.62, 0.64])
ROD_COLOUR = np.array([0.82, 0.84, 0.86])
LINK_COLOUR = np.array([0.30, 0.30, 0.32])
PATH_COLOUR = 0x1E8C3C
GROUND_BELOW_SWING_PIN = 0.9
"""Height (m) of the swing pin (point 0) above the ground: drawing only, not in the paper."""
BARREL_RADIUS, ROD_RADIUS, LINK_RADIUS = 0.045, 0.022, 0.018
CAMERA_TARGET = np.array([1.2, 0.0, 0.1])
"""World point (m) the camera looks at: the arm's middle. meshcat draws the machine shifted
by minus it, since its camera always looks at the origin."""
CAMERA_OFFSET = np.array([0.0, -3.7, 0.7])
"""Camera position (m) from the target: from the machine's left side, a little above."""
ROOT = "excavator"
LINK_ENDS = (("link_B1H4", "B1", "H4"), ("link_B2H4", "B2", "H4"))


@dataclass(frozen=True)
class Solid:
    """One drawn solid: a box (size = lengths x, y, z) or a cylinder along its y axis
    (size = height, radius), in metres, with world transforms (N, 4, 4) per frame and
    colours (N, 3) per frame (RGB in 0..1)."""

    path: str
    shape: str
    size: tuple[float, ...]
    transforms: np.ndarray
    colours: np.ndarray


@dataclass(frozen=True)
class Scene:
    """Everything drawn, frame by frame at times ``t`` (s); ``path`` (M, 3) world points."""

    t: np.ndarray
    solids: list[Solid]
    path: np.ndarray


def _body_solids(model: ExcavatorModel, q: np.ndarray) -> list[Solid]:
    geometry = pin.buildGeomFromUrdfString(model.model, model.urdf, pin.GeometryType.VISUAL)
    data = geometry.createData()
    frames = np.empty((len(q), geometry.ngeoms, 4, 4))
    for i, qi in enumerate(q):
        pin.forwardKinematics(model.model, model.data, qi)
        pin.updateGeometryPlacements(model.model, model.data, geometry, data)
        frames[i] = [placement.homogeneous for placement in data.oMg]
    solids = []
    for k, obj in enumerate(geometry.geometryObjects):
        size = tuple(2.0 * float(h) for h in obj.geometry.halfSide)
        colour = np.broadcast_to(np.asarray(obj.meshColor[:3], dtype=float), (len(q), 3))
        solids.append(Solid(f"bodies/{obj.name}", "box", size, frames[:, k], colour))
    return solids


def _along(start: np.ndarray, end: np.ndarray, offset: float | np.ndarray) -> np.ndarray:
    """Transforms (N, 4, 4) whose y axis runs from start to end, origin at start + offset u
    (``offset`` in m, one for all or (N,))."""
    u = end - start
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    helper = np.where(np.abs(u[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
    x = np.cross(u, helper)
    x /= np.linalg.norm(x, axis=-1, keepdims=True)
    out = np.zeros((len(u), 4, 4))
    out[:, :3, 0], out[:, :3, 1], out[:, :3, 2] = x, u, np.cross(x, u)
    out[:, :3, 3] = start + np.asarray(offset)[..., None] * u
    out[:, 3, 3] = 1.0
    return out


def force_colours(force: np.ndarray) -> np.ndarray:
    """Barrel colours (N, 4, 3): grey at zero force, to PUSH_COLOUR or PULL_COLOUR at the
    cylinder's peak |F| over the operation; strength |F| / peak |F|."""
    peak = np.abs(force).max(axis=0)
    share = np.abs(force) / np.where(peak > 0, peak, 1.0)
    hue = np.where(force[..., None] >= 0, PUSH_COLOUR, PULL_COLOUR)
    return ZERO_FORCE_COLOUR + share[..., None] * (hue - ZERO_FORCE_COLOUR)


def _cylinder_solids(model: ExcavatorModel, op: Operation) -> list[Solid]:
    pins = {k: v @ WORLD_FROM_PAPER.T for k, v in pin_points(model.params, op.q).items()}
    colours = force_colours(op.force)
    n, solids = len(op.t), []
    for k, name in enumerate(CYLINDERS):
        cap, rod_end = pins[f"C{k + 1}"], pins[f"H{k + 1}"]
        lengths = op.length[:, k]
        part = min(lengths.min(), 0.55 * lengths.max())  # barrel = rod: overlap at full stroke
        solids.append(Solid(f"cylinders/{name}/barrel", "cylinder", (part, BARREL_RADIUS),
                            _along(cap, rod_end, part / 2), colours[:, k]))
        solids.append(Solid(f"cylinders/{name}/rod", "cylinder", (part, ROD_RADIUS),
                            _along(cap, rod_end, lengths - part / 2),
                            np.broadcast_to(ROD_COLOUR, (n, 3))))
    for path, a, b in LINK_ENDS:
        length = float(np.linalg.norm(pins[b][0] - pins[a][0]))
        solids.append(Solid(f"linkage/{path}", "cylinder", (length, LINK_RADIUS),
                            _along(pins[a], pins[b], length / 2),
                            np.broadcast_to(LINK_COLOUR, (n, 3))))
    return solids


def build_scene(model: ExcavatorModel, op: Operation) -> Scene:
    """The drawn scene of ``op``: bodies, cylinders coloured by force, six-bar, path."""
    point3 = link_poses(model.params, op.q)["bucket"][1] @ WORLD_FROM_PAPER.T
    return Scene(op.t, _body_solids(model, op.q) + _cylinder_solids(model, op), point3)


def _hex(colour: np.ndarray) -> int:
    r, g, b = (round(255 * float(c)) for c in colour)
    return (r << 16) | (g << 8) | b


def _draw(window: Any, scene: Scene, speed: float, repetitions: int) -> None:
    import meshcat.animation
    import meshcat.geometry as g
    import meshcat.transformations as tf

    vis = window[ROOT]

    shapes = {"box": lambda s: g.Box(list(s)), "cylinder": lambda s: g.Cylinder(s[0], s[1])}
    for solid in scene.solids:
        material = g.MeshLambertMaterial(color=_hex(solid.colours[0]))
        vis[solid.path].set_object(shapes[solid.shape](solid.size), material)
        vis[solid.path].set_transform(solid.transforms[0])
    vis["path"].set_object(g.Line(g.PointsGeometry(scene.path.T.astype(np.float32)),
                                  g.LineBasicMaterial(color=PATH_COLOUR, linewidth=3)))
    # meshcat's camera always looks at the world origin: put the arm's middle there.
    vis.set_transform(tf.translation_matrix(-CAMERA_TARGET))
    ground = -GROUND_BELOW_SWING_PIN - CAMERA_TARGET[2]
    window["/Grid"].set_transform(tf.translation_matrix([0, 0, ground]))
    window["/Axes"].set_property("visible", False)
    dx, dy, dz = CAMERA_OFFSET  # the camera's own frame is y-up: (x, z, -y)
    window["/Cameras/default/rotated/<object>"].set_property("position", [dx, dz, -dy])
    fps = speed * (len(scene.t) - 1) / (scene.t[-1] - scene.t[0])
    anim = meshcat.animation.Animation(default_framerate=fps)
    for i in range(len(scene.t)):
        with anim.at_frame(vis, i) as frame:
            for solid in scene.solids:
                frame[solid.path].set_transform(solid.transforms[i])
                if solid.path.endswith("barrel"):
                    frame[f"{solid.path}/<object>"].set_property(
                        "material.color", "color", solid.colours[i].tolist())
    window.set_animation(anim, play=True, repetitions=repetitions)


class _Recorder:
    """A meshcat window that records commands instead of sending them: no server, no socket."""

    def __init__(self) -> None:
        self.commands: list[bytes] = []

    def send(self, command: Any) -> None:
        import umsgpack

        self.commands.append(umsgpack.packb(command.lower()))


_LEGEND = ("cylinder colour: <b style='color:#dc140f'>red pushes</b>, "
           "<b style='color:#0d4cf2'>blue pulls</b>; strength = |F| / peak |F| of that "
           "cylinder; grey = no force. Green line: path of point 3 (eq. 33).")


def static_page(commands: list[bytes], title: str) -> str:
    """A self-contained HTML page replaying recorded meshcat commands: no server, no network."""
    import meshcat

    script = (Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js").read_text(
        encoding="utf-8")
    replay = "\n".join(
        f'await viewer.handle_command_bytearray(_bytes("{base64.b64encode(c).decode()}"));'
        for c in commands)
    return f"""<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{html_escape.escape(title)}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#legend {{ position: fixed; left: 10px; bottom: 10px; padding: 6px 10px; font: 13px sans-serif;
  background: rgba(255, 255, 255, 0.85); border-radius: 4px; }}
</style></head>
<body>
<div id="meshcat-pane"></div>
<div id="legend"><b>{html_escape.escape(title)}</b><br>{_LEGEND}</div>
<script>{script}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
function _bytes(b64) {{ return Uint8Array.from(atob(b64), c => c.charCodeAt(0)); }}
(async () => {{
{replay}
}})();
</script>
</body>
</html>
"""


def write_page(model: ExcavatorModel, op: Operation, target: str | Path | TextIO,
               speed: float = 1.0, title: str = "excavator: move operation") -> None:
    """Write a self-contained page that plays ``op`` once from load, with meshcat's play,
    pause and scrub controls, to ``target``: a path (written atomically) or a text stream."""
    scene = _scene(model, op, speed)
    import meshcat

    recorder = _Recorder()
    _draw(meshcat.Visualizer(window=recorder), scene, speed, repetitions=1)
    page = static_page(recorder.commands, title)
    if isinstance(target, (str, Path)):
        write_atomically(Path(target), page)
    else:
        target.write(page)


@contextlib.contextmanager
def serve(model: ExcavatorModel, op: Operation, speed: float = 1.0) -> Iterator[Any]:
    """Play ``op`` in a live meshcat viewer, looping, for the duration of the ``with`` block.

    The server (``excavator.server``) binds 127.0.0.1 only and stops when the block ends, or
    when this process dies by any signal. Yields the ``meshcat.Visualizer``, whose ``url()``
    is the page; nothing is printed."""
    scene = _scene(model, op, speed)
    import meshcat

    server = subprocess.Popen([sys.executable, "-m", "excavator.server"],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL)
    try:
        assert server.stdout is not None
        urls = dict(server.stdout.readline().decode().strip().split("=", 1) for _ in range(2))
        if "zmq_url" not in urls:
            raise ExcavatorError("the viewer's server did not start")
        with open(os.devnull, "w") as quiet, contextlib.redirect_stdout(quiet):
            vis = meshcat.Visualizer(zmq_url=urls["zmq_url"])  # it prints its URL on stdout
        _draw(vis, scene, speed, repetitions=1_000_000)
        yield vis
    finally:
        server.terminate()
        try:
            server.wait(timeout=5)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()


def _scene(model: ExcavatorModel, op: Operation, speed: float) -> Scene:
    if not (np.isfinite(speed) and 0 < speed <= MAX_SPEED):
        raise ExcavatorError(f"speed must be a positive number up to {MAX_SPEED:g}, got {speed}")
    return build_scene(model, op)


def chromium() -> str | None:
    """Path of a Chromium executable, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if found := shutil.which(name):
            return found
    return None


def screenshot(page: str | Path, png: str | Path, at_ms: int = 1500,
               size: tuple[int, int] = (1280, 720)) -> str:
    """Render ``page`` in headless Chromium after ``at_ms`` ms of page time into ``png``.

    Returns Chromium's stderr (console messages included). Raises ExcavatorError when no
    Chromium is installed or it fails.
    """
    browser = chromium()
    if browser is None:
        raise ExcavatorError("no chromium on PATH: install Debian's chromium package")
    with tempfile.TemporaryDirectory() as profile:
        args = [browser, "--headless", "--no-sandbox", "--disable-gpu",
                "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update",
                "--disable-sync", "--hide-scrollbars", f"--user-data-dir={profile}",
                "--enable-logging=stderr", "--v=0", f"--window-size={size[0]},{size[1]}",
                f"--screenshot={Path(png).resolve()}", f"--virtual-time-budget={at_ms}",
                Path(page).resolve().as_uri()]
        started = time.monotonic()
        result = subprocess.run(args, capture_output=True, text=True, timeout=180, check=False)
    if result.returncode != 0 or not Path(png).exists():
        raise ExcavatorError(f"chromium failed after {time.monotonic() - started:.1f} s "
                             f"(exit {result.returncode})")
    return result.stderr
