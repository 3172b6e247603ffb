"""The viewer: drawn geometry matches the model, the page is self-contained, a real browser
renders it, and the live server listens on loopback only."""

import os
import re
import signal
import subprocess
import sys
import time
import urllib.request

import numpy as np
import pytest
from chromium import chromium, screenshot  # examples/chromium.py: a test helper

import excavator
from excavator import viewer

CYLINDER_ENDS = [("C1", "H1"), ("C2", "H2"), ("C3", "H3"), ("C4", "H4")]


@pytest.fixture(scope="module")
def scene(loaded, move):
    return viewer.build_scene(loaded, move)


@pytest.fixture(scope="module")
def page(loaded, move, tmp_path_factory):
    path = tmp_path_factory.mktemp("page") / "move.html"
    viewer.write_page(loaded, move, path)
    return path


def _solid(scene, path):
    return next(s for s in scene.solids if s.path == path)


def _ends(solid):
    """World end points of a cylinder solid (its y axis), shape (N, 3) each."""
    half = solid.transforms[:, :3, 1] * solid.size[0] / 2
    centre = solid.transforms[:, :3, 3]
    return centre - half, centre + half


def _world_pins(params, q):
    return {
        k: v @ excavator.kinematics.WORLD_FROM_PAPER.T
        for k, v in excavator.hydraulics.pin_points(params, q).items()
    }


def test_barrel_and_rod_span_the_computed_length(scene, loaded, move):
    pins = _world_pins(loaded.params, move.q)
    for k, name in enumerate(excavator.hydraulics.CYLINDERS):
        barrel_start, barrel_end = _ends(_solid(scene, f"cylinders/{name}/barrel"))
        rod_start, rod_end = _ends(_solid(scene, f"cylinders/{name}/rod"))
        np.testing.assert_allclose(
            np.linalg.norm(rod_end - barrel_start, axis=1), move.length[:, k], atol=1e-12
        )
        cap, head = CYLINDER_ENDS[k]
        np.testing.assert_allclose(barrel_start, pins[cap], atol=1e-12)
        np.testing.assert_allclose(rod_end, pins[head], atol=1e-12)
        # the rod slides inside the barrel: they overlap and stay on one axis
        assert (
            np.linalg.norm(rod_start - barrel_start, axis=1)
            < np.linalg.norm(barrel_end - barrel_start, axis=1)
        ).all()
        axis = _solid(scene, f"cylinders/{name}/barrel").transforms[:, :3, 1]
        np.testing.assert_allclose(
            _solid(scene, f"cylinders/{name}/rod").transforms[:, :3, 1], axis, atol=1e-12
        )


def test_six_bar_links_close(scene):
    _, h4_from_b1 = _ends(_solid(scene, "linkage/link_B1H4"))
    _, h4_from_b2 = _ends(_solid(scene, "linkage/link_B2H4"))
    _, rod_end = _ends(_solid(scene, "cylinders/bucket/rod"))
    np.testing.assert_allclose(h4_from_b1, h4_from_b2, atol=1e-12)
    np.testing.assert_allclose(h4_from_b1, rod_end, atol=1e-12)


def test_barrel_colours_follow_force(scene, move):
    # the legend: red pushes, blue pulls, strength |F| / peak |F| of that cylinder
    for k, name in enumerate(excavator.hydraulics.CYLINDERS):
        colours = _solid(scene, f"cylinders/{name}/barrel").colours
        f = move.force[:, k]
        hue = np.where(f[:, None] > 0, viewer.PUSH_COLOUR, viewer.PULL_COLOUR)
        strength = np.linalg.norm(colours - viewer.ZERO_FORCE_COLOUR, axis=1) / np.linalg.norm(
            hue - viewer.ZERO_FORCE_COLOUR, axis=1
        )
        np.testing.assert_allclose(strength, np.abs(f) / np.abs(f).max(), atol=1e-12)
        peak = int(np.argmax(np.abs(f)))
        np.testing.assert_allclose(colours[peak], hue[peak], atol=1e-12)


def test_bodies_follow_pinocchio(scene, loaded, move):
    stick = _solid(scene, "bodies/stick_0").transforms
    origin = excavator.kinematics.link_poses(loaded.params, move.q)["stick"][1]
    world = origin @ excavator.kinematics.WORLD_FROM_PAPER.T
    # the stick's box is drawn from its joint along x: its centre moves with the stick
    assert np.linalg.norm(stick[:, :3, 3] - world, axis=1).std() < 1e-9
    assert len({s.path for s in scene.solids}) == len(scene.solids)
    np.testing.assert_allclose(scene.path[:, 2], 0.76, atol=1e-12)  # eq. 33: y3 = 0.76 m up


def test_page_is_self_contained(page):
    text = page.read_text(encoding="utf-8")
    urls = set(re.findall(r"https?://[^\s\"'<>)]+", text))
    assert urls <= {"http://www.w3.org/1999/xhtml"}  # an XML namespace, not a resource
    assert not re.search(r"""(src|href)\s*=\s*["'](?!data:|#)""", text)
    assert "viewer.connect(" not in text  # replays recorded commands: no server
    assert text.count("await viewer.handle_command_bytearray(") > 10


def test_page_write_is_atomic(loaded, move, tmp_path):
    with pytest.raises(OSError):
        viewer.write_page(loaded, move, tmp_path / "absent" / "page.html")
    assert list(tmp_path.iterdir()) == []


def _machine_yellow_pixels(png):
    from PIL import Image

    rgb = np.asarray(Image.open(png).convert("RGB")).astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return rgb, int(((r > 180) & (g > 110) & (g < 210) & (b < 90) & (r - g > 30)).sum())


def test_real_browser_plays_the_page(page, tmp_path):
    if chromium() is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is missing in CI: .ci/run must install it")
        pytest.skip("no chromium on this machine")
    shots = []
    for ms in (400, 1400):
        png = tmp_path / f"frame-{ms}.png"
        log = screenshot(page, png, at_ms=ms, size=(960, 540))
        assert "Uncaught" not in log, [line for line in log.splitlines() if "Uncaught" in line]
        rgb, yellow = _machine_yellow_pixels(png)
        assert yellow > 2000, f"machine not visible at {ms} ms: {yellow} yellow pixels"
        shots.append(rgb)
    changed = np.abs(shots[0] - shots[1]).sum(axis=-1) > 30
    assert changed.mean() > 0.002, "the two frames are the same: the animation did not move"


def test_live_viewer_listens_on_loopback_and_prints_url_on_stderr():
    proc = subprocess.Popen(
        [sys.executable, "-m", "excavator", "play", "--samples", "31"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline, line = time.monotonic() + 60, ""
        while "viewer at" not in line and time.monotonic() < deadline:
            line = proc.stderr.readline()
        url = re.search(r"http://\S+", line).group(0)
        assert url.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(url, timeout=10) as response:
            assert response.status == 200
    finally:
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 130 and out == ""  # Ctrl-C: 130, by the exit-status contract
