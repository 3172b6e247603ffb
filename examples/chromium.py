"""Headless Chromium: screenshots of a playback page, for the tests and the README's picture.

A helper of the tests and the examples, not package code: the package itself never starts a
browser. The flags are those measured to render WebGL in software on a headless machine.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
import time
from pathlib import Path

__all__ = ["chromium", "screenshot"]


def chromium() -> str | None:
    """Path of a Chromium executable, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if found := shutil.which(name):
            return found
    return None


def screenshot(
    page: str | Path, png: str | Path, at_ms: int = 1500, size: tuple[int, int] = (1280, 720)
) -> str:
    """Render ``page`` in headless Chromium after ``at_ms`` ms of page time into ``png``.

    Returns Chromium's stderr (console messages included). Raises RuntimeError when no
    Chromium is installed or it fails.
    """
    browser = chromium()
    if browser is None:
        raise RuntimeError("no chromium on PATH: install Debian's chromium package")
    with tempfile.TemporaryDirectory() as profile:
        args = [
            browser,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-unsafe-swiftshader",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            f"--user-data-dir={profile}",
            "--enable-logging=stderr",
            "--v=0",
            f"--window-size={size[0]},{size[1]}",
            f"--screenshot={Path(png).resolve()}",
            f"--virtual-time-budget={at_ms}",
            Path(page).resolve().as_uri(),
        ]
        started = time.monotonic()
        result = subprocess.run(args, capture_output=True, text=True, timeout=180, check=False)
    if result.returncode != 0 or not Path(png).exists():
        raise RuntimeError(
            f"chromium failed after {time.monotonic() - started:.1f} s (exit {result.returncode})"
        )
    return result.stderr
