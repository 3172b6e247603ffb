"""Fleet logs: weigh and tip-force over many logs on Dask; logs in Parquet and ROS 2 MCAP."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("distributed")
pq = pytest.importorskip("pyarrow.parquet")
pytest.importorskip("mcap_ros2")

import pyarrow as pa  # noqa: E402
from mcap_ros2.writer import Writer  # noqa: E402

from excavator.cli import main  # noqa: E402

HEADER = """================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec"""
JOINT_STATE = (
    "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
    "float64[] effort\n" + HEADER
)
PRESSURES = "std_msgs/Header header\nfloat64[4] cap\nfloat64[4] rod\n" + HEADER
JOINTS = ["swing_joint", "boom_joint", "arm_joint", "bucket_joint"]
MAP = """schema: excavator-log-map/1
joints: {topic: /joint_states, names: [swing_joint, boom_joint, arm_joint, bucket_joint],
         unit: deg}
pressures:
  topic: /cylinder_pressures
  fields: ["cap[0]", "cap[1]", "cap[2]", "cap[3]", "rod[0]", "rod[1]", "rod[2]", "rod[3]"]
  unit: bar
"""


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    """A log of 20 bucket cycles of known payloads, the fit identified from it, and the
    20 one-cycle logs it splits into."""
    folder = tmp_path_factory.mktemp("fleet")
    payloads = ",".join(f"{m:g}" for m in np.linspace(0, 86.78, 20))
    log = folder / "log.csv"
    assert main(["synth-log", "--payloads", payloads, "--output", str(log)]) == 0
    assert main(["identify", str(log), "--output", str(folder / "fit.json")]) == 0
    lines = log.read_text().splitlines()
    t = np.array([float(line.split(",")[0]) for line in lines[1:]])
    cuts = [0, *(np.flatnonzero(np.diff(t) > 2 * np.median(np.diff(t))) + 1), len(t)]
    (folder / "logs").mkdir()
    for k in range(20):
        body = lines[1 + cuts[k] : 1 + cuts[k + 1]]
        (folder / "logs" / f"cycle{k:02d}.csv").write_text("\n".join([lines[0], *body]) + "\n")
    return folder


def _columns(path):
    names = path.read_text().splitlines()[0].split(",")
    values = np.loadtxt(path, delimiter=",", skiprows=1)
    return {name: values[:, k] for k, name in enumerate(names)}


def _mcap(path, columns, pressure_every=1, stamps=None):
    """The log's columns as a ROS 2 recording: JointState in deg, pressures in bar on a
    topic of their own, every ``pressure_every``-th sample."""
    t = columns["t"] if stamps is None else stamps
    with open(path, "wb") as stream:
        writer = Writer(stream)
        joints = writer.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE)
        pressures = writer.register_msgdef("excavator_msgs/msg/CylinderPressures", PRESSURES)
        for i, ti in enumerate(t):
            sec = int(np.floor(ti))
            stamp = {"sec": sec, "nanosec": round((ti - sec) * 1e9)}
            header = {"stamp": stamp, "frame_id": "base"}
            q = [float(np.degrees(columns[f"q{k}"][i])) for k in range(1, 5)]
            state = {"header": header, "name": JOINTS[::-1], "position": q[::-1]}
            state |= {"velocity": [], "effort": []}
            writer.write_message("/joint_states", joints, state, log_time=round(ti * 1e9))
            if i % pressure_every == 0:
                cap = [float(columns[f"pA{k}"][i] / 1e5) for k in range(1, 5)]
                rod = [float(columns[f"pB{k}"][i] / 1e5) for k in range(1, 5)]
                message = {"header": header, "cap": cap, "rod": rod}
                writer.write_message("/cylinder_pressures", pressures, message, round(ti * 1e9))
        writer.finish()


def _weigh(capsys, *args):
    assert main(["weigh", *map(str, args), "--format", "json"]) == 0
    import json

    return np.array([c["payload_kg"] for c in json.loads(capsys.readouterr().out)])


def test_weigh_reads_an_mcap_recording_as_its_csv_log(fleet, tmp_path, capsys):
    log, fit = fleet / "logs" / "cycle05.csv", fleet / "fit.json"
    (tmp_path / "map.yaml").write_text(MAP)
    _mcap(tmp_path / "log.mcap", _columns(log))
    from_csv = _weigh(capsys, log, "--fit", fit)
    from_mcap = _weigh(capsys, tmp_path / "log.mcap", "--fit", fit, "--map", tmp_path / "map.yaml")
    assert from_mcap == pytest.approx(from_csv, abs=1e-6)  # kg: the same samples, re-stamped
    _mcap(tmp_path / "half.mcap", _columns(log), pressure_every=2)
    half = _weigh(capsys, tmp_path / "half.mcap", "--fit", fit, "--map", tmp_path / "map.yaml")
    assert half == pytest.approx(from_csv, abs=0.5)  # pressures at half the rate, interpolated


def test_weigh_reads_a_parquet_log_as_its_csv_log(fleet, tmp_path, capsys):
    log, fit = fleet / "logs" / "cycle07.csv", fleet / "fit.json"
    pq.write_table(pa.table(_columns(log)), tmp_path / "log.parquet")
    assert _weigh(capsys, tmp_path / "log.parquet", "--fit", fit) == pytest.approx(
        _weigh(capsys, log, "--fit", fit), abs=1e-12
    )


@pytest.mark.parametrize(
    ("damage", "says"),
    [
        ("truncate", "not a complete MCAP file"),
        ("joint", "has no joint 'bucket_joint'"),
        ("backwards", "is not after the one before"),
        ("topic", "no messages on the topic '/pressures'"),
    ],
)
def test_a_bad_mcap_log_is_one_line(fleet, tmp_path, capsys, damage, says):
    log, fit = fleet / "logs" / "cycle01.csv", fleet / "fit.json"
    columns = _columns(log)
    stamps = None
    if damage == "backwards":
        stamps = columns["t"].copy()
        stamps[30] = stamps[28]
    if damage == "joint":
        JOINTS[3] = "tilt_joint"  # recorded under another name than the map's
    try:
        _mcap(tmp_path / "log.mcap", columns, stamps=stamps)
    finally:
        JOINTS[3] = "bucket_joint"
    mapping = MAP
    if damage == "topic":
        mapping = MAP.replace("topic: /cylinder_pressures", "topic: /pressures")
    if damage == "truncate":
        data = (tmp_path / "log.mcap").read_bytes()
        (tmp_path / "log.mcap").write_bytes(data[: len(data) // 2])
    (tmp_path / "map.yaml").write_text(mapping)
    args = [
        "weigh",
        str(tmp_path / "log.mcap"),
        "--fit",
        str(fit),
        "--map",
        str(tmp_path / "map.yaml"),
    ]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err


def test_weigh_over_a_fleet_on_two_workers_gives_the_rows_one_by_one(fleet, tmp_path, capsys):
    fit, logs = fleet / "fit.json", sorted((fleet / "logs").glob("*.csv"))
    out = tmp_path / "fleet.parquet"
    args = ["weigh", str(fleet / "logs"), "--fit", str(fit), "--output", str(out)]
    assert main([*args, "--workers", "2"]) == 0
    table = pq.read_table(out).to_pydict()
    assert table["log"] == [str(p) for p in logs] and not any(table["reason"])
    one_by_one = np.concatenate([_weigh(capsys, log, "--fit", fit) for log in logs])
    assert np.array_equal(np.array(table["payload_kg"]), one_by_one)
    truth = np.linspace(0, 86.78, 20)
    assert np.abs(one_by_one - truth).max() < 2.0  # kg: the known payloads, within 2.3 %


def test_a_fleet_goes_to_parquet_and_a_bad_log_is_its_row(fleet, tmp_path, capsys):
    fit = fleet / "fit.json"
    (tmp_path / "bad.csv").write_text("t,q1\n0,0\n")
    pattern = str(fleet / "logs" / "cycle0[0-2].csv")
    args = ["weigh", pattern, str(tmp_path / "bad.csv"), "--fit", str(fit), "--serial"]
    assert main(args) == 2  # a fleet's rows go to a Parquet file
    assert "--output FILE.parquet" in capsys.readouterr().err
    assert main([*args, "--output", str(tmp_path / "f.parquet")]) == 0
    table = pq.read_table(tmp_path / "f.parquet").to_pydict()
    assert len(table["log"]) == 4 and "missing column 'q2'" in table["reason"][-1]


def test_tip_force_over_a_fleet_gives_each_cycles_peak_of_the_one_log_command(fleet, tmp_path):
    """The fleet's peak tip force per cycle is the largest trusted sample of the one-log
    command's table for that log."""
    logs = sorted((fleet / "logs").glob("cycle0[0-3].csv"))
    out = tmp_path / "tips.parquet"
    args = ["tip-force", *map(str, logs), "--payload-mass", "40", "--output", str(out)]
    assert main([*args, "--serial"]) == 0
    table = pq.read_table(out).to_pydict()
    assert table["log"] == [str(p) for p in logs] and not any(table["reason"])
    for log, peak in zip(logs, table["peak_force_N"], strict=True):
        one = tmp_path / f"{log.stem}.csv"
        assert main(["tip-force", str(log), "--payload-mass", "40", "--output", str(one)]) == 0
        header = one.read_text().splitlines()[0].split(",")
        values = np.loadtxt(one, delimiter=",", skiprows=1)
        trusted = values[:, header.index("trusted")] > 0
        force = np.linalg.norm(values[:, [header.index(f"f{a}") for a in "xyz"]], axis=1)
        assert peak == pytest.approx(force[trusted].max(), rel=1e-6)


def test_an_mcap_log_beyond_the_decompressed_cap_is_one_line(fleet, tmp_path, capsys, monkeypatch):
    """The cap is read from the file's chunk index before any message is decoded."""
    import excavator.io.log_files as log_files

    (tmp_path / "map.yaml").write_text(MAP)
    _mcap(tmp_path / "log.mcap", _columns(fleet / "logs" / "cycle02.csv"))
    monkeypatch.setattr(log_files, "MAX_LOG_BYTES", 1 << 10)
    args = ["weigh", str(tmp_path / "log.mcap"), "--fit", str(fleet / "fit.json")]
    assert main([*args, "--map", str(tmp_path / "map.yaml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "MiB decompressed, over the 0.0 MiB a log may have" in err[0]


def test_pressures_without_header_stamps_are_one_line(fleet, tmp_path, capsys):
    """A pressure topic of std_msgs/Float64MultiArray has no header: no time to read."""
    columns = _columns(fleet / "logs" / "cycle03.csv")
    path = tmp_path / "log.mcap"
    with open(path, "wb") as stream:
        writer = Writer(stream)
        joints = writer.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE)
        array = writer.register_msgdef("std_msgs/msg/Float64", "float64 data")
        for i, ti in enumerate(columns["t"][:50]):
            stamp = {"sec": int(ti), "nanosec": round((ti - int(ti)) * 1e9)}
            q = [float(np.degrees(columns[f"q{k}"][i])) for k in range(1, 5)]
            state = {"header": {"stamp": stamp, "frame_id": ""}, "name": JOINTS, "position": q}
            writer.write_message("/joint_states", joints, state | {"velocity": [], "effort": []})
            writer.write_message("/cylinder_pressures", array, {"data": 1.0})
        writer.finish()
    mapping = MAP.replace(
        '"cap[0]", "cap[1]", "cap[2]", "cap[3]", "rod[0]", "rod[1]", "rod[2]", "rod[3]"',
        ", ".join(["data"] * 8),
    )
    (tmp_path / "map.yaml").write_text(mapping)
    args = [
        "weigh",
        str(path),
        "--fit",
        str(fleet / "fit.json"),
        "--map",
        str(tmp_path / "map.yaml"),
    ]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "messages without header stamps" in err[0]
