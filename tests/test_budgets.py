"""The disk and time checks before a run, what a killed run leaves, and processes side by side
(SECURITY.md, docs/reference/contract.md).

The estimates are checked against what the runs really write; the refusals against a free
space the test sets (the free-space query replaced) and a time budget the test gives; the
partial files against a real SIGKILL; the cache against two real processes at once.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from excavator.cli import costs
from excavator.cli.main import main, parse
from excavator.io import output


def _estimate(argv: list[str]) -> costs.Estimate:
    command, args = parse(argv)
    found = costs.estimate(command, args, always=True)
    assert found is not None
    return found


@pytest.mark.parametrize("fmt", ["csv", "table", "json"])
def test_estimated_bytes_of_forces_are_within_ten_percent(tmp_path, fmt):
    for samples in (3000, 6000, 12000):
        target = tmp_path / f"forces-{samples}.{fmt}"
        argv = ["forces", "--samples", str(samples), "--format", fmt, "--output", str(target)]
        assert main([*argv, "--quiet"]) == 0
        estimated = _estimate(argv).bytes(target)
        assert abs(estimated / target.stat().st_size - 1) < 0.1, (samples, estimated)


def test_estimated_bytes_of_envelope_are_within_ten_percent(tmp_path):
    for grid in (40, 70, 100):
        target, plot = tmp_path / f"worst-{grid}.json", tmp_path / f"heat-{grid}.png"
        argv = ["envelope", "--grid", str(grid), "--format", "json", "--output", str(target)]
        argv += ["--plot", str(plot)]
        assert main([*argv, "--quiet"]) == 0
        found = _estimate(argv)
        for path in (target, plot):
            assert abs(found.bytes(path) / path.stat().st_size - 1) < 0.1, (grid, path)


@pytest.mark.parametrize(
    ("argv", "knob", "work"),
    [
        (["envelope", "--grid"], (100, 200, 400), lambda n: n**3),
        (["forces", "--format", "csv", "--samples"], (10**5, 2 * 10**5, 4 * 10**5), float),
    ],
)
def test_estimated_time_grows_with_the_size_as_the_work_does(argv, knob, work):
    """Each estimate is its own pilots' measurement: the ratios hold within the noise of a
    busy machine (a factor of two), far from any other growth."""
    small, middle, large = (_estimate([*argv, str(n)]).time() for n in knob)
    for ratio, expected in (
        (middle / small, work(knob[1]) / work(knob[0])),
        (large / small, work(knob[2]) / work(knob[0])),
    ):
        assert expected / 2 < ratio < expected * 2, (ratio, expected)


def _free(space: int):
    return lambda folder: space


def test_a_run_larger_than_the_free_space_of_its_target_is_refused(tmp_path, monkeypatch, capsys):
    real = tmp_path / "real" / "forces.csv"
    real.parent.mkdir()
    argv = ["forces", "--samples", "30000", "--format", "csv", "--output"]
    assert main([*argv, str(real), "--quiet"]) == 0
    folder = tmp_path / "full"
    folder.mkdir()
    monkeypatch.setattr(output, "free_space", _free(1_000_000))
    assert main([*argv, str(folder / "forces.csv")]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    estimated = float(err.split("forces.csv would take about ")[1].split(" MB")[0])
    assert abs(estimated * 1e6 / real.stat().st_size - 1) < 0.1, err
    assert f"and {folder} has 1.0 MB free; use --samples 1" in err
    assert list(folder.iterdir()) == []


def test_stdout_beyond_the_spool_is_checked_against_the_temporary_folder(monkeypatch, capsys):
    import tempfile

    seen = []

    def free(folder: Path) -> int:
        seen.append(folder)
        return 5_000_000

    monkeypatch.setattr(output, "free_space", free)
    assert main(["forces", "--samples", "30000", "--format", "csv"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.startswith("excavator forces: error: the CSV would take about "), err
    assert f" MB and {tempfile.gettempdir()} has 5.0 MB free; use --samples " in err
    assert seen == [Path(tempfile.gettempdir())]
    # within the spool's 8 MiB in memory, no disk is asked at all
    seen.clear()
    assert main(["forces", "--samples", "25000", "--format", "table", "--quiet"]) == 0
    assert seen == []


def test_a_run_over_the_time_budget_is_refused_at_once_and_runs_under_a_larger_one(
    tmp_path, capsys
):
    target = tmp_path / "worst.txt"
    argv = ["envelope", "--grid", "220", "--output", str(target)]
    start = time.perf_counter()
    assert main([*argv, "--time-budget", "1s"]) == 2
    refused = time.perf_counter() - start
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert "excavator envelope: error: 1.1·10^7 poses would take about" in err
    assert "use --grid " in err and "or less, or --time-budget " in err
    assert not target.exists()
    start = time.perf_counter()
    assert main([*argv, "--time-budget", "1h", "--quiet"]) == 0
    ran = time.perf_counter() - start
    assert target.exists() and refused < ran / 2


def test_the_suggested_size_fits_the_budget(capsys):
    assert main(["envelope", "--grid", "400", "--time-budget", "2s"]) == 2
    err = capsys.readouterr().err
    suggested = int(err.split("use --grid ")[1].split()[0])
    again = _estimate(["envelope", "--grid", str(suggested)]).time()  # its own pilots
    assert 1.0 < again < 3.0, (suggested, again)


@pytest.mark.parametrize(
    ("text", "seconds"),
    [("90", 90), ("90s", 90), ("25m", 1500), ("25min", 1500), ("1.5h", 5400), ("2d", 172800)],
)
def test_time_budgets_parse_as_durations(text, seconds):
    from excavator.budget import parse_duration

    assert parse_duration(text) == seconds


def _partials(folder: Path, name: str) -> list[Path]:
    return sorted(folder.glob(f".{name}.{output.PARTIAL}.*"))


def test_sigkill_leaves_the_users_file_and_one_named_partial_which_the_next_run_removes(tmp_path):
    target = tmp_path / "forces.csv"
    target.write_text("the user's file\n")
    command = [sys.executable, "-m", "excavator", "forces", "--samples", "1000000"]
    proc = subprocess.Popen(
        [*command, "--format", "csv", "--output", str(target)], stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 120
    while not _partials(tmp_path, "forces.csv") and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)  # the partial is being written
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partials = _partials(tmp_path, "forces.csv")
    assert len(partials) == 1 and partials[0].name.split(".")[4] == str(proc.pid)
    assert sorted(tmp_path.iterdir()) == sorted([target, *partials])
    assert target.read_text() == "the user's file\n"
    assert main(["forces", "--samples", "5", "--output", str(target), "--quiet"]) == 0
    assert _partials(tmp_path, "forces.csv") == []
    assert target.read_text().startswith("Loaded move operation")


def test_a_live_runs_partial_is_never_removed(tmp_path):
    target = tmp_path / "forces.txt"
    live = tmp_path / f".forces.txt.{output.PARTIAL}.{os.getpid()}.abcd1234"
    live.write_text("another run, still writing\n")
    assert main(["forces", "--samples", "5", "--output", str(target), "--quiet"]) == 0
    assert live.read_text() == "another run, still writing\n"


def _excavator(*argv: str, cache: Path) -> subprocess.Popen[str]:
    env = {**os.environ, "XDG_CACHE_HOME": str(cache)}
    command = [sys.executable, "-m", "excavator", *argv]
    return subprocess.Popen(
        command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def _libraries(cache: Path) -> dict[str, int]:
    return {p.name: p.stat().st_mtime_ns for p in (cache / "excavator").glob("*.so")}


@pytest.mark.slow  # about 15 s: three runs that compile the engine
def test_two_processes_on_an_empty_cache_leave_one_valid_entry_of_each_library(tmp_path):
    pytest.importorskip("casadi")
    import hashlib

    run = ("simulate", "--duration", "0.05", "--format", "csv", "--quiet")
    first = [_excavator(*run, cache=tmp_path) for _ in range(2)]
    outs = [proc.communicate(timeout=300) for proc in first]
    assert [proc.returncode for proc in first] == [0, 0], outs
    assert outs[0][0] == outs[1][0]
    libraries = _libraries(tmp_path)
    names = {name.rsplit("-", 1)[0] for name in libraries}
    assert len(names) == len(libraries) >= 1  # one entry of each library
    for name in libraries:
        library = tmp_path / "excavator" / name
        digest = (tmp_path / "excavator" / f"{name}.sha256").read_text()
        assert hashlib.sha256(library.read_bytes()).hexdigest() == digest
    third = _excavator(*run, cache=tmp_path)
    third.communicate(timeout=300)
    assert third.returncode == 0 and _libraries(tmp_path) == libraries  # compiled nothing


def _unwritable(tmp_path: Path) -> Path:
    """A cache base that cannot be written: a read-only folder, or (as root, whom no mode
    stops) a path below /proc."""
    if os.geteuid() == 0:
        return Path("/proc/excavator-test-cache")
    folder = tmp_path / "cache"
    (folder / "excavator").mkdir(parents=True)
    for path in (folder / "excavator", folder):
        path.chmod(0o555)
    return folder


@pytest.mark.slow  # about 8 s: compiles the engine in a private cache
def test_a_read_only_cache_falls_back_to_a_private_one_with_one_line(tmp_path):
    pytest.importorskip("casadi")
    proc = _excavator("simulate", "--duration", "0.05", cache=_unwritable(tmp_path))
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert err.count("\n") == 1 and "using a private temporary cache" in err, err
    assert out.startswith("Simulated move operation")


def test_outputs_on_one_file_system_are_summed(tmp_path, monkeypatch, capsys):
    table, page = tmp_path / "sim.csv", tmp_path / "sim.html"
    argv = ["simulate", "--duration", "30", "--format", "csv", "--output", str(table)]
    argv += ["--html", str(page)]
    found = _estimate(argv)
    each = [found.bytes(table), found.bytes(page)]
    assert min(each) > 0
    monkeypatch.setattr(output, "free_space", _free(int(max(each) * 1.05)))
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert f"{table} and {page} would take together about" in err, err
    assert list(tmp_path.iterdir()) == []


def test_two_processes_writing_one_output_leave_one_whole_file(tmp_path):
    target = tmp_path / "forces.csv"
    argv = ("forces", "--samples", "20001", "--format", "csv", "--output", str(target))
    runs = [_excavator(*argv, cache=tmp_path / "cache") for _ in range(2)]
    assert [run.communicate(timeout=300) and run.returncode for run in runs] == [0, 0]
    assert (
        main(
            [
                "forces",
                "--samples",
                "20001",
                "--format",
                "csv",
                "--output",
                str(tmp_path / "one.csv"),
                "--quiet",
            ]
        )
        == 0
    )
    assert target.read_bytes() == (tmp_path / "one.csv").read_bytes()
    assert {p.name for p in tmp_path.iterdir()} - {"cache"} == {"forces.csv", "one.csv"}
