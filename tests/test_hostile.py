"""Hostile and careless input: each case runs ``excavator`` as a user would, in a process of
its own, and checks the contract of SECURITY.md: the exit status, exactly one line on stderr
and no traceback, nothing on stdout, and no file created or changed.

Cases are grouped in seven classes: parameter files, trajectory files, values on the command
line, outputs, signals, the viewer and the budgets of disk and time. Those that could
allocate without bound run under ``RLIMIT_AS``, so that a missing check fails the test
instead of eating the machine.
"""

from __future__ import annotations

import os
import resource
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest
import yaml

import excavator

PARAMS = excavator.default_parameter_file().read_text(encoding="utf-8")
MEMORY_LIMIT = 1 << 30  # bytes of address space for the cases marked `limited`
JOINTS = "t,q1,q2,q3,q4\n" + "".join(f"{0.1 * i:g},0,0.5,-1.5,-2\n" for i in range(5))
MARKER = "MARKER"


@dataclass(frozen=True)
class Case:
    """One hostile run: ``argv`` after ``excavator`` (``{d}`` is the case's folder), files to
    write first (name -> text or bytes), the exit status and a fragment of the one line."""

    id: str
    argv: tuple[str, ...]
    message: str
    status: int = 2
    files: dict[str, str | bytes] = field(default_factory=dict)
    limited: bool = False
    signal: int | None = None
    setup: Callable[[Path], None] | None = None
    env: dict[str, str] = field(default_factory=dict)


def _edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def _params(old: str, new: str) -> dict[str, str | bytes]:
    return {"bad.yaml": _edit(PARAMS, old, new)}


def _forces_with(name: str = "bad.yaml") -> tuple[str, ...]:
    return ("forces", "--params", f"{{d}}/{name}")


def _trajectory(text: str | bytes) -> dict[str, str | bytes]:
    return {"bad.csv": text}


TRAJECTORY = ("forces", "--trajectory", "{d}/bad.csv")
GRAVITY = "gravity: {value: 9.81,"
BOOM_MASS = "mass: {value: 175.48,"

PARAMETER_FILES = [
    Case(
        "alias bomb",
        _forces_with(),
        "anchors and aliases are not allowed",
        limited=True,
        files={
            "bad.yaml": "a: &a [x, x, x, x, x, x, x, x, x]\n"
            + "".join(
                f"{chr(98 + i)}: &{chr(98 + i)} [*{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, "
                f"*{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}]\n"
                for i in range(9)
            )
        },
    ),
    Case(
        "dev zero", ("forces", "--params", "/dev/zero"), "larger than 1,000,000 bytes", limited=True
    ),
    Case(
        "binary",
        _forces_with(),
        "not UTF-8 text: byte 0x80 at offset 0",
        files={"bad.yaml": bytes(range(128, 256))},
    ),
    Case(
        "windows-1252",
        _forces_with(),
        "not UTF-8 text: byte 0xe9 at offset",
        files={"bad.yaml": "# Pelle hydraulique: caract\u00e9ristiques\n".encode("cp1252")},
    ),
    Case(
        "duplicate key",
        _forces_with(),
        "'gravity': duplicate key at lines 11 and 12",
        files=_params("gravity: {", "gravity: {value: 1, unit: m/s^2, symbol: g}\ngravity: {"),
    ),
    Case(
        "nan",
        _forces_with(),
        "gravity.value: must be finite, got nan",
        files=_params(GRAVITY, "gravity: {value: .nan,"),
    ),
    Case(
        "inf",
        _forces_with(),
        "gravity.value: must be finite, got -inf",
        files=_params(GRAVITY, "gravity: {value: -.inf,"),
    ),
    Case(
        "huge mass",
        _forces_with(),
        "links.boom.mass.value: 1e+07 is out of range",
        files=_params(BOOM_MASS, "mass: {value: 1.0e+7,"),
    ),
    Case(
        "huge length",
        _forces_with(),
        "chain.l_12.value: 1000 is out of range",
        files=_params("l_12: {value: 2.07,", "l_12: {value: 1e3,"),
    ),
    Case("missing", _forces_with("absent.yaml"), "cannot read parameter file"),
    Case("directory", ("forces", "--params", "{d}"), "cannot read parameter file"),
    Case("empty", _forces_with(), "a parameter file is a YAML mapping", files={"bad.yaml": ""}),
    Case(
        "not yaml", _forces_with(), "not valid YAML at line 2", files={"bad.yaml": "a: 1\n  b: [\n"}
    ),
    Case(
        "python tag",
        _forces_with(),
        "not valid YAML",
        files={"bad.yaml": f"!!python/object/apply:os.system ['touch {MARKER}']\n"},
    ),
    Case(
        "code in a value",
        _forces_with(),
        "gravity.value: must be a number, got str",
        files=_params(
            GRAVITY, f"gravity: {{value: \"${{__import__('os').system('touch {MARKER}')}}\","
        ),
    ),
    Case(
        "long unknown key",
        _forces_with(),
        "unknown key",
        files=_params("chain:\n", "chain:\n  " + "k" * 1000 + ": 1\n"),
    ),
    Case(
        "long schema",
        _forces_with(),
        "schema: must be",
        files=_params("schema: excavator-parameters/1", "schema: " + "s" * 100_000),
    ),
    Case(
        "a list",
        _forces_with(),
        "a parameter file is a YAML mapping",
        files={"bad.yaml": "- 1\n- 2\n"},
    ),
    Case(
        "inertia",
        _forces_with(),
        "links.boom.inertia: not positive definite",
        files=_params("[6.81, 76.55, 82.00,", "[-6.81, 76.55, 82.00,"),
    ),
    Case(
        "unit",
        _forces_with(),
        "links.boom.mass.unit: must be 'kg', got 'lb'",
        files=_params("mass: {value: 175.48, unit: kg", "mass: {value: 175.48, unit: lb"),
    ),
]

TRAJECTORY_FILES = [
    Case(
        "dev zero",
        ("forces", "--trajectory", "/dev/zero"),
        "trajectory file larger than",
        limited=True,
    ),
    Case(
        "binary",
        TRAJECTORY,
        "not UTF-8 text: byte 0xff at offset 0",
        files=_trajectory(b"\xff\xfe\x00t"),
    ),
    Case(
        "windows-1252",
        TRAJECTORY,
        "not UTF-8 text: byte 0xb0 at offset",
        files=_trajectory("t,q1,q2,q3,q4\n0\u00b0,0,0,0,0\n".encode("cp1252")),
    ),
    Case(
        "nan",
        TRAJECTORY,
        "line 3, column q1: nan is not finite",
        files=_trajectory(_edit(JOINTS, "0.1,0,", "0.1,nan,")),
    ),
    Case(
        "inf",
        TRAJECTORY,
        "line 4, column q1: -inf is not finite",
        files=_trajectory(_edit(JOINTS, "0.2,0,", "0.2,-inf,")),
    ),
    Case(
        "huge time",
        TRAJECTORY,
        "line 6, column t: 1e+308 is out of range",
        files=_trajectory(_edit(JOINTS, "0.4,", "1e308,")),
    ),
    Case(
        "joint limits",
        TRAJECTORY,
        "line 5: stick angle -5.73 deg is outside its limits",
        files=_trajectory(_edit(JOINTS, "0.3,0,0.5,-1.5", "0.3,0,0.5,-0.1")),
    ),
    Case(
        "time goes back",
        TRAJECTORY,
        "line 4, column t: 0.05 after 0.1: times must increase",
        files=_trajectory(_edit(JOINTS, "0.2,", "0.05,")),
    ),
    Case(
        "nanosecond steps",
        TRAJECTORY,
        "line 4, column t: 0.1000000001 after 0.1: times must increase by at least 1e-06",
        files=_trajectory(_edit(JOINTS, "0.2,", "0.1000000001,")),
    ),
    Case(
        "header",
        TRAJECTORY,
        "header must be t,x3,y3,z3,pitch or t,q1,q2,q3,q4",
        files=_trajectory("t,a,b\n0,1,2\n"),
    ),
    Case(
        "repeated column",
        TRAJECTORY,
        "a column name is repeated",
        files=_trajectory("t,q1,q1,q3,q4\n0,0,0,0,0\n"),
    ),
    Case(
        "partial tip force",
        TRAJECTORY,
        "tip force needs all of fx, fy, fz",
        files=_trajectory("t,q1,q2,q3,q4,fx\n0,0,0,0,0,0\n"),
    ),
    Case(
        "huge tip force",
        TRAJECTORY,
        "line 2, column fy: -1e+10 is out of range",
        files=_trajectory(
            JOINTS.replace("q4\n", "q4,fx,fy,fz\n", 1).replace("-2\n", "-2,0,-1e10,0\n")
        ),
    ),
    Case(
        "too few rows",
        TRAJECTORY,
        "2 rows: a trajectory file needs at least 4",
        files=_trajectory("t,q1,q2,q3,q4\n0,0,0.5,-1.5,-2\n0.1,0,0.5,-1.5,-2\n"),
    ),
    Case("empty", TRAJECTORY, "empty trajectory file", files=_trajectory("")),
    Case("missing", ("forces", "--trajectory", "{d}/absent.csv"), "cannot read trajectory"),
    Case(
        "short row",
        TRAJECTORY,
        "line 2: 4 values for the header's 5 columns",
        files=_trajectory("t,q1,q2,q3,q4\n0,0,0.5,-1.5\n"),
    ),
    Case(
        "out of reach",
        TRAJECTORY,
        "line 4: point 3 at",
        files=_trajectory(
            "t,x3,y3,z3,pitch\n0,2,0.76,0,-3.14159\n0.1,2,0.76,0,-3.14159\n"
            "0.2,5,0.76,0,-3.14159\n0.3,2,0.76,0,-3.14159\n"
        ),
    ),
    Case("long header", TRAJECTORY, "header must be", files=_trajectory("x" * 100_000 + "\n")),
]

CLI_VALUES = [
    Case("payload 1e308", ("forces", "--payload-mass", "1e308"), "--payload-mass: must be"),
    Case("payload nan", ("forces", "--payload-mass", "nan"), "--payload-mass: must be"),
    Case("payload negative", ("forces", "--payload-mass", "-1"), "--payload-mass: must be"),
    Case("tip force 1e308", ("forces", "--tip-force", "1e308,1e308,1e308"), "--tip-force"),
    Case("tip force two", ("forces", "--tip-force", "1,2"), "three forces FX,FY,FZ"),
    Case("duration 1e7", ("forces", "--duration", "1e7"), "--duration: must be a positive"),
    Case("duration inf", ("simulate", "--duration", "inf"), "--duration: must be"),
    Case("one sample", ("forces", "--samples", "1"), "must be at least 2"),
    Case("samples 10^23", ("forces", "--samples", "9" * 23), "is not a whole number"),
    Case("nanosecond step", ("simulate", "--dt", "1e-9"), "--dt: must be a positive number"),
    Case(
        "step over duration",
        ("simulate", "--dt", "0.5", "--duration", "0.1"),
        "--dt 0.5 s is longer than --duration 0.1 s",
    ),
    Case("grid 1", ("envelope", "--grid", "1"), "must be at least 2"),
    Case("grid 10^6", ("envelope", "--grid", "1000000"), "poses would take about", limited=True),
    Case("speed 0", ("play", "--speed", "0"), "--speed: must be a positive number"),
    Case("slew nan", ("forces", "--slew", "nan"), "--slew: must be a number of degrees"),
    Case("soils /dev/zero", ("cycle", "--soils", "/dev/zero"), "soils file larger than"),
    Case("soil unknown", ("cycle", "--soil", "mud"), "no such soil"),
    Case("cycle of 10^7 samples", ("cycle", "--dt", "1e-6"), "would need about", limited=True),
    Case("cut too deep to reach", ("cycle", "--depth", "2"), "penetrate phase"),
    Case("slew time 0", ("slew", "--time", "0"), "--time: must be a number of s"),
    Case("slew out of reach", ("slew", "--radius", "50"), "the bucket pin cannot go there"),
    Case("budget 0", ("forces", "--memory-budget", "0"), "memory budget must be between"),
    Case("budget banana", ("forces", "--memory-budget", "banana"), "memory budget must be"),
    Case(
        "digging 10^9",
        ("digging-forces", "--samples", "1000000000"),
        "would need about",
        limited=True,
    ),
    Case(
        "bench 10^10",
        ("bench", "--pipeline-samples", "10000000000"),
        "would need about",
        limited=True,
    ),
    Case("bench grid 10^4", ("bench", "--grid", "10000"), "would need about", limited=True),
    Case("bench 10^9 envs", ("bench", "--envs", "1000000000"), "would need about", limited=True),
    Case(
        "page of 10^9 steps",
        ("simulate", "--duration", "1e6", "--html", "{d}/p.html"),
        "p.html would take",
        limited=True,
    ),
    Case("gains", ("simulate", "--gains=-1,2"), "--gains: must be"),
    Case("soil density 0", ("payload", "--soil-density", "0"), "--soil-density: must be"),
    Case(
        "budget 1k",
        ("forces", "--samples", "100", "--trajectory", "{d}/ok.csv", "--memory-budget", "1k"),
        "over the budget of 1.0 KiB",
        files={"ok.csv": JOINTS},
    ),
]


def _read_only(folder: Path) -> None:
    (folder / "file.txt").write_text("a file, not a folder\n")


OUTPUTS = [
    Case("dev full", ("forces", "--output", "/dev/full"), "/dev/full: cannot write: No space"),
    Case(
        "no folder",
        ("forces", "--output", "{d}/nofolder/out.csv"),
        "nofolder/out.csv: cannot write: No such file or directory",
    ),
    Case("a directory", ("forces", "--output", "{d}"), "is a directory"),
    Case(
        "inside a file",
        ("forces", "--output", "{d}/file.txt/out.csv"),
        "file.txt/out.csv: cannot write: Not a directory",
        setup=_read_only,
    ),
    Case("proc", ("forces", "--output", "/proc/version"), "/proc/version: cannot write"),
    Case(
        "plot side file",
        ("envelope", "--grid", "4", "--output", "{d}/out.txt", "--plot", "{d}/nofolder/heat.png"),
        "nofolder/heat.png: cannot write",
    ),
    Case(
        "html side file",
        (
            "simulate",
            "--duration",
            "0.01",
            "--output",
            "{d}/out.csv",
            "--html",
            "{d}/nofolder/sim.html",
        ),
        "nofolder/sim.html",
    ),
    Case(
        "failed run keeps the old file",
        ("forces", "--params", "{d}/absent.yaml", "--output", "{d}/file.txt"),
        "cannot read",
        setup=_read_only,
    ),
    Case("plot onto a file", ("plot", "--output", "{d}/file.txt"), "file.txt", setup=_read_only),
    Case(
        "page to dev full",
        ("play", "--samples", "5", "--html", "/dev/full"),
        "/dev/full: cannot write: No space",
    ),
]

SIGNALS = [
    Case(
        "forces SIGINT",
        ("forces", "--samples", "2000000", "--format", "csv", "--output", "{d}/out.csv"),
        "excavator: interrupted",
        130,
        signal=signal.SIGINT,
    ),
    Case(
        "forces SIGTERM",
        ("forces", "--samples", "2000000", "--output", "{d}/out.txt"),
        "stopped by SIGTERM",
        143,
        signal=signal.SIGTERM,
    ),
    Case(
        "forces SIGHUP",
        ("forces", "--samples", "1000000", "--format", "json"),
        "stopped by SIGHUP",
        129,
        signal=signal.SIGHUP,
    ),
    Case(
        "forces to stdout SIGINT",
        ("forces", "--samples", "2000000", "--format", "csv"),
        "excavator: interrupted",
        130,
        signal=signal.SIGINT,
    ),
    Case(
        "simulate SIGINT",
        ("simulate", "--duration", "1000", "--output", "{d}/sim.csv"),
        "excavator: interrupted",
        130,
        signal=signal.SIGINT,
    ),
    Case(
        "simulate SIGTERM",
        ("simulate", "--duration", "1000", "--format", "csv"),
        "stopped by SIGTERM",
        143,
        signal=signal.SIGTERM,
    ),
    Case(
        "envelope SIGTERM",
        ("envelope", "--grid", "1000", "--plot", "{d}/heat.png", "--output", "{d}/worst.txt"),
        "stopped by SIGTERM",
        143,
        signal=signal.SIGTERM,
    ),
]

VIEWER = [
    Case(
        "play SIGTERM",
        ("play", "--samples", "11"),
        "stopped by SIGTERM",
        143,
        signal=signal.SIGTERM,
    ),
    Case(
        "play SIGHUP", ("play", "--samples", "11"), "stopped by SIGHUP", 129, signal=signal.SIGHUP
    ),
    Case(
        "play SIGINT",
        ("play", "--samples", "11"),
        "excavator: interrupted",
        130,
        signal=signal.SIGINT,
    ),
    Case(
        "play no folder",
        ("play", "--samples", "5", "--html", "{d}/nofolder/p.html"),
        "nofolder/p.html: cannot write",
    ),
    Case("play speed", ("play", "--speed", "1e9"), "--speed: must be a positive number"),
    Case("play frames", ("play", "--samples", "100000000000"), "would need about", limited=True),
    Case(
        "play bad params",
        ("play", "--params", "{d}/bad.yaml"),
        "duplicate key",
        files=_params("gravity: {", "gravity: {value: 1, unit: m/s^2, symbol: g}\ngravity: {"),
    ),
]

PAYLOADS_1000 = ",".join(["10"] * 1000)

BUDGETS = [
    Case("forces 1e9 samples", ("forces", "--samples", "1000000000"), "would take about"),
    Case(
        "forces 1e9 CSV to a file",
        ("forces", "--samples", "1000000000", "--format", "csv", "--output", "{d}/f.csv"),
        "would take about",
    ),
    Case("envelope grid 3000", ("envelope", "--grid", "3000"), "poses would take about"),
    Case(
        "envelope with its plot",
        ("envelope", "--grid", "3000", "--plot", "{d}/heat.png", "--output", "{d}/worst.txt"),
        "poses would take about",
    ),
    Case("simulate 1e6 s", ("simulate", "--duration", "1e6"), "steps would take about"),
    Case(
        "simulate 1e6 s to a page",
        ("simulate", "--duration", "1e6", "--html", "{d}/p.html"),
        "p.html would take",
    ),
    Case("energy 1e6 s", ("energy", "--duration", "1e6"), "steps would take about"),
    Case(
        "batch of long runs",
        ("simulate", "--batch", "100000", "--duration", "100"),
        "env-steps would take about",
    ),
    Case(
        "a page of 1e8 frames",
        ("play", "--html", "{d}/p.html", "--samples", "100000000"),
        "would take about",
    ),
    Case(
        "a thousand cycles in a second",
        ("synth-log", "--payloads", PAYLOADS_1000, "--time-budget", "1s", "--output", "{d}/l.csv"),
        "cycles would take about",
    ),
    Case(
        "evaluation over budget",
        ("evaluate", "--cycles", "5000", "--time-budget", "5m"),
        "test cycles would take about",
    ),
    Case(
        "time budget of one second",
        ("forces", "--samples", "1000000", "--format", "json", "--time-budget", "1s"),
        "samples would take about",
    ),
    Case("time budget words", ("forces", "--time-budget", "soon"), "--time-budget: time budget"),
    Case("time budget zero", ("forces", "--time-budget", "0"), "must be over 0 s"),
    Case("time budget negative", ("forces", "--time-budget", "-1h"), "--time-budget"),
    Case(
        "time budget in the environment",
        ("urdf",),
        "EXCAVATOR_TIME_BUDGET: time budget must be a duration",
        env={"EXCAVATOR_TIME_BUDGET": "tomorrow"},
    ),
    Case(
        "memory budget in the environment",
        ("urdf",),
        "EXCAVATOR_MEMORY_BUDGET: memory budget must be a size",
        env={"EXCAVATOR_MEMORY_BUDGET": "lots"},
    ),
    Case(
        "a trajectory from /dev/zero over budget",
        ("forces", "--trajectory", "/dev/zero", "--time-budget", "1s"),
        "/dev/zero",
        limited=True,
    ),
]

CLASSES = {
    "parameter file": PARAMETER_FILES,
    "trajectory file": TRAJECTORY_FILES,
    "command-line value": CLI_VALUES,
    "output": OUTPUTS,
    "signal": SIGNALS,
    "viewer": VIEWER,
    "budget": BUDGETS,
}
CASES = [
    pytest.param(case, id=f"{kind}: {case.id}") for kind, cases in CLASSES.items() for case in cases
]


def test_the_suite_is_large_enough():
    assert len(CASES) >= 72
    assert all(len(cases) >= 5 for cases in CLASSES.values())


def _snapshot(folder: Path) -> dict[str, tuple[int, int, int]]:
    return {
        str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns, p.stat().st_mode)
        for p in folder.rglob("*")
    }


def _limit() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def _listening(pid: int) -> str:
    """Sockets a process tree of ``pid`` listens on, from ss."""
    out = subprocess.run(["ss", "-ltnpH"], capture_output=True, text=True, check=False).stdout
    return "\n".join(line for line in out.splitlines() if f"pid={pid}," in line)


def _run(case: Case, folder: Path) -> subprocess.CompletedProcess[str]:
    argv = [a.replace("{d}", str(folder)) for a in case.argv]
    command = [sys.executable, "-m", "excavator", *argv]
    env = {**os.environ, "COLUMNS": "100", **case.env}
    if case.signal is None:
        return subprocess.run(
            command,
            capture_output=True,
            text=True,
            cwd=folder,
            env=env,
            preexec_fn=_limit if case.limited else None,
            timeout=300,
            check=False,
        )
    proc = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=folder, env=env
    )
    if case.argv[0] == "play":
        assert proc.stderr is not None
        assert "viewer at http://127.0.0.1:" in proc.stderr.readline()
    else:
        time.sleep(3.0)  # well into the run
    assert proc.poll() is None, "the run ended before the signal"
    proc.send_signal(case.signal)
    out, err = proc.communicate(timeout=60)
    return subprocess.CompletedProcess(command, proc.returncode, out, err)


@pytest.mark.parametrize("case", CASES)
def test_hostile_input(case: Case, tmp_path: Path):
    for name, content in case.files.items():
        target = tmp_path / name
        if isinstance(content, bytes):
            target.write_bytes(content)
        else:
            target.write_text(content, encoding="utf-8")
    if case.setup is not None:
        case.setup(tmp_path)
    before = _snapshot(tmp_path)
    result = _run(case, tmp_path)
    assert result.returncode == case.status, result.stderr
    assert result.stdout == ""
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr, result.stderr
    assert case.message in result.stderr, result.stderr
    assert len(result.stderr) < 400
    assert _snapshot(tmp_path) == before
    assert not (tmp_path / MARKER).exists()


def test_viewer_refuses_other_addresses_and_leaves_nothing_listening():
    proc = subprocess.Popen(
        [sys.executable, "-m", "excavator", "play", "--samples", "11"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline()
        port = int(line.split("127.0.0.1:")[1].split("/")[0])
        servers = [
            int(p)
            for p in subprocess.run(
                ["pgrep", "-P", str(proc.pid)], capture_output=True, text=True
            ).stdout.split()
        ]
        assert len(servers) == 1
        sockets = _listening(servers[0])
        assert sockets and all("127.0.0.1:" in s for s in sockets.splitlines()), sockets
        address = _other_address()
        if address is not None:
            with pytest.raises(OSError), socket.create_connection((address, port), timeout=2):
                pass
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=30)
    time.sleep(0.5)
    assert (
        _listening(servers[0]) == ""
        and subprocess.run(["kill", "-0", str(servers[0])], capture_output=True).returncode != 0
    )


def test_viewer_server_dies_with_a_killed_player():
    proc = subprocess.Popen(
        [sys.executable, "-m", "excavator", "play", "--samples", "11"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stderr is not None
    proc.stderr.readline()
    server = int(
        subprocess.run(
            ["pgrep", "-P", str(proc.pid)], capture_output=True, text=True
        ).stdout.split()[0]
    )
    proc.kill()  # SIGKILL: no handler runs; the server sees its stdin close
    proc.wait(timeout=30)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and _listening(server):
        time.sleep(0.1)
    assert _listening(server) == ""


def _other_address() -> str | None:
    """This machine's first non-loopback IPv4 address, if it has one."""
    out = subprocess.run(["hostname", "-I"], capture_output=True, text=True, check=False).stdout
    addresses = [a for a in out.split() if "." in a and not a.startswith("127.")]
    return addresses[0] if addresses else None


def test_awkward_names_work_and_run_no_code(tmp_path):
    """File and folder names with quotes, $, braces, parentheses, semicolons, spaces and
    non-ASCII letters, and a name that is a Python expression creating a marker file."""
    names = [
        "o'brien's machines/mini.yaml",
        'say "hi"/m.yaml',
        "$HOME{x}(y);z/m.yaml",
        "über maschine/bagger.yaml",
        f"x'),__import__('os').system('touch {MARKER}'),('.yaml",
        f"${{__import__('os').system('touch {MARKER}')}}.yaml",
        "[c for c in ().__class__.__base__.__subclasses__()].yaml",
    ]
    for name in names:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(PARAMS, encoding="utf-8")
        result = subprocess.run(
            [
                sys.executable,
                "-m",
                "excavator",
                "forces",
                "--params",
                str(path),
                "--samples",
                "3",
                "--format",
                "csv",
            ],
            capture_output=True,
            text=True,
            cwd=tmp_path,
            check=False,
        )
        assert result.returncode == 0, (name, result.stderr)
        assert result.stdout.count("\n") == 4
    assert not list(tmp_path.rglob(MARKER))


def test_numbers_in_any_float_syntax(tmp_path):
    raw = yaml.safe_load(PARAMS)
    for text in ("9.81e0", "9.81E+0", "981e-2", "0_009.81"):
        path = tmp_path / "f.yaml"
        path.write_text(_edit(PARAMS, GRAVITY, f"gravity: {{value: {text},"), encoding="utf-8")
        assert excavator.load_parameters(path).gravity == pytest.approx(9.81, rel=1e-15)
    path.write_text(_edit(PARAMS, "l_01: {value: 0.25,", "l_01: {value: .25,"))
    assert excavator.load_parameters(path).chain["l_01"] == raw["chain"]["l_01"]["value"]


def test_a_byte_order_mark_is_accepted(tmp_path):
    plain, marked = tmp_path / "plain.csv", tmp_path / "marked.csv"
    plain.write_text(JOINTS, encoding="utf-8")
    marked.write_text(JOINTS, encoding="utf-8-sig")
    (tmp_path / "p.yaml").write_text(PARAMS, encoding="utf-8-sig")
    assert excavator.load_parameters(tmp_path / "p.yaml").gravity == 9.81
    a, b = (excavator.load_trajectory(p) for p in (plain, marked))
    assert (a.t == b.t).all() and (a.values == b.values).all()


def _excavator(*argv: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "excavator", *argv],
        capture_output=True,
        text=True,
        cwd=cwd,
        check=False,
    )


def test_output_keeps_the_mode_of_the_file_it_replaces(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    target.chmod(0o600)
    assert (
        _excavator(
            "forces", "--samples", "3", "--format", "csv", "--output", str(target)
        ).returncode
        == 0
    )
    assert (target.stat().st_mode & 0o777) == 0o600
    assert target.read_text().startswith("t,q1,")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]  # no temporary left


def test_output_follows_a_symlink_and_writes_a_device_in_place(tmp_path):
    real = tmp_path / "real.csv"
    real.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    assert (
        _excavator("forces", "--samples", "3", "--format", "csv", "--output", str(link)).returncode
        == 0
    )
    assert link.is_symlink() and real.read_text().startswith("t,q1,")
    before = os.stat("/dev/null")
    assert _excavator("forces", "--samples", "3", "--output", "/dev/null").returncode == 0
    after = os.stat("/dev/null")
    assert (after.st_mode, after.st_rdev, after.st_ino) == (
        before.st_mode,
        before.st_rdev,
        before.st_ino,
    )


def test_output_into_a_fifo_is_written_directly(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "excavator",
            "forces",
            "--samples",
            "3",
            "--format",
            "csv",
            "--output",
            str(fifo),
        ],
        stderr=subprocess.PIPE,
        text=True,
    )
    with fifo.open() as reader:
        text = reader.read()
    assert proc.wait(timeout=60) == 0 and text.count("\n") == 4
    assert fifo.is_fifo()


def _peak_rss_kb(*argv: str) -> int:
    """Peak resident memory (kB) of one ``excavator`` run, measured by a wrapper process."""
    probe = (
        "import resource, subprocess, sys; "
        "subprocess.run([sys.executable, '-m', 'excavator', *sys.argv[1:]], check=True); "
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe, *argv], capture_output=True, text=True, check=True
    ).stdout
    return int(out)


@pytest.mark.slow  # about 23 s: big runs
def test_streamed_forces_use_memory_that_does_not_grow_with_samples(tmp_path):
    def extra(samples: int) -> int:
        return (
            _peak_rss_kb(
                "forces",
                "--samples",
                str(samples),
                "--format",
                "csv",
                "--output",
                str(tmp_path / "out.csv"),
            )
            - base
        )

    base = _peak_rss_kb(
        "forces", "--samples", "10", "--format", "csv", "--output", str(tmp_path / "out.csv")
    )
    small, large = extra(100_000), extra(1_000_000)
    assert (tmp_path / "out.csv").read_text().count("\n") == 1_000_001
    assert large <= 1.5 * small, (base, small, large)
