"""The README and the documentation site stay true: every console example in them is run and
its output compared, and the site builds with warnings as errors."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
ELLIPSIS = "..."  # a line of its own in an expected output: any lines, or none


def _examples() -> list[tuple[str, str, str]]:
    """(page, command, expected output) of every ``$ `` line in a ``console`` block."""
    found = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for block in re.findall(r"```console\n(.*?)```", text, flags=re.S):
            for command, output in re.findall(r"^\$ (.*)\n((?:(?!\$ ).*\n)*)", block, re.M):
                found.append((page.relative_to(ROOT).as_posix(), command, output))
    return found


EXAMPLES = _examples()


def _matches(expected: list[str], actual: list[str]) -> bool:
    if not expected:
        return not actual
    if expected[0] == ELLIPSIS:
        return any(_matches(expected[1:], actual[i:]) for i in range(len(actual) + 1))
    return bool(actual) and expected[0] == actual[0] and _matches(expected[1:], actual[1:])


def test_the_pages_have_examples():
    pages = {page for page, _, _ in EXAMPLES}
    assert "README.md" in pages and len(pages) >= 4


@pytest.fixture(scope="module")
def folder_of(tmp_path_factory):
    """A page's own working folder, shared by its examples in order (as a user's shell is):
    the checkout's files linked in, the examples' outputs written there and nowhere else."""
    made: dict[str, Path] = {}

    def folder(page: str) -> Path:
        if page not in made:
            made[page] = tmp_path_factory.mktemp("page")
            for item in ROOT.iterdir():
                if item.name != ".git":
                    (made[page] / item.name).symlink_to(item)
        return made[page]

    return folder


@pytest.mark.parametrize(
    ("page", "command", "expected"), EXAMPLES, ids=[f"{p}: {c[:50]}" for p, c, _ in EXAMPLES]
)
def test_console_example(page, command, expected, folder_of):
    python = f"{sys.executable} -m excavator"
    shell = re.sub(r"(^|\| )excavator\b", lambda m: m.group(1) + python, command)
    shell = re.sub(r"^python\b", sys.executable, shell)
    result = subprocess.run(
        ["bash", "-o", "pipefail", "-c", shell + " 2>&1"],
        cwd=folder_of(page),
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
        env={**os.environ, "COLUMNS": "100"},
    )
    actual = result.stdout.splitlines()
    assert _matches(expected.splitlines(), actual), "\n".join(actual)


def test_the_site_builds_with_warnings_as_errors(tmp_path):
    # the interpreter that runs the tests must have it: a mkdocs elsewhere on PATH (pipx, a
    # pyenv shim) is not the one ``sys.executable -m mkdocs`` runs
    if importlib.util.find_spec("mkdocs") is None and not os.environ.get("CI"):
        pytest.skip("mkdocs is not installed (the docs extra)")
    result = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
        env={**os.environ, "DISABLE_MKDOCS_2_WARNING": "true"},
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert (tmp_path / "site" / "reference" / "cli" / "index.html").is_file()
