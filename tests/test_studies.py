"""excavator sweep: design studies on Dask, their Parquet partitions, resumption and fronts."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("distributed")
pq = pytest.importorskip("pyarrow.parquet")

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from excavator.analysis.digging import digging_forces  # noqa: E402
from excavator.cli import main  # noqa: E402
from excavator.machine.parameters import load_parameters, parameters_from, read_yaml  # noqa: E402
from excavator.studies import results  # noqa: E402
from excavator.studies.results import non_dominated  # noqa: E402

STUDY = """schema: excavator-study/1
machine: paper
parameters:
  cylinders.stick.bore: {values: [40, 60, 70]}
  cylinders.stick.rod: {values: [35, 45]}
  cylinders.bucket.bore: {range: [50, 70]}
design: {kind: grid, points: 4}
outputs: [digging]
"""
"""24 variants; stick bore 40 mm with its 45 mm rod is no cylinder: that variant's rows (4)
have a reason, and each value alone (the others the machine's) is valid."""


def _rows(folder):
    import pyarrow as pa

    parts = sorted(folder.glob("part-*.parquet"))
    table = pa.concat_tables([pq.read_table(p) for p in parts]).to_pydict()
    order = np.argsort(table["variant"])
    return {k: [v[i] for i in order] for k, v in table.items()}


def _same(a, b):
    """Two studies' rows equal, NaN equal to NaN."""
    assert a.keys() == b.keys()
    for key in a:
        if key == "reason":
            assert a[key] == b[key]
        else:
            assert np.array_equal(np.array(a[key], float), np.array(b[key], float), equal_nan=True)
    return True


def _study(tmp_path, text=STUDY, name="study.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_study_on_two_worker_processes_gives_the_rows_of_one_process(tmp_path, capsys):
    study = _study(tmp_path)
    assert main(["sweep", str(study), "--output", str(tmp_path / "dask"), "--workers", "2"]) == 0
    assert main(["sweep", str(study), "--output", str(tmp_path / "one"), "--serial"]) == 0
    on_dask, serial = _rows(tmp_path / "dask"), _rows(tmp_path / "one")
    assert on_dask["variant"] == list(range(24)) and _same(on_dask, serial)


def test_each_variant_is_the_machine_with_its_values_and_a_bad_one_has_its_reason(tmp_path):
    """Every row against digging_forces of the parameter file edited by hand; the 40 mm bore
    with the 45 mm rod gets the parameter file's own reason, and the others complete."""
    assert main(["sweep", str(_study(tmp_path)), "--output", str(tmp_path / "o"), "--serial"]) == 0
    rows = _rows(tmp_path / "o")
    base = load_parameters()
    raw = read_yaml(base.path)
    for i in range(24):
        raw["cylinders"]["stick"]["bore"]["value"] = rows["cylinders.stick.bore"][i]
        raw["cylinders"]["stick"]["rod"]["value"] = rows["cylinders.stick.rod"][i]
        raw["cylinders"]["bucket"]["bore"]["value"] = rows["cylinders.bucket.bore"][i]
        bad = rows["cylinders.stick.bore"][i] < rows["cylinders.stick.rod"][i]
        if bad:
            assert "must be thinner than the bore" in rows["reason"][i]
            assert np.isnan(rows["bucket_breakout_N"][i])
            continue
        expected = digging_forces(parameters_from(raw, base.path))
        assert rows["reason"][i] == ""
        assert rows["bucket_breakout_N"][i] == pytest.approx(expected.bucket_breakout, rel=1e-12)
        assert rows["arm_tearout_N"][i] == pytest.approx(expected.arm_tearout, rel=1e-12)
    assert sum(1 for r in rows["reason"] if r) == 4
    assert sorted(set(rows["cylinders.bucket.bore"])) == pytest.approx([50, 170 / 3, 190 / 3, 70])


def test_a_study_killed_midway_resumes_only_the_missing_partitions(tmp_path, monkeypatch, capsys):
    study, out = _study(tmp_path), tmp_path / "killed"
    written = []
    original = results.Folder.write

    def dying(self, number, table):
        if len(written) == 2:
            raise KeyboardInterrupt
        written.append(number)
        original(self, number, table)

    monkeypatch.setattr(results.Folder, "write", dying)
    assert main(["sweep", str(study), "--output", str(out), "--serial"]) == 130
    monkeypatch.setattr(results.Folder, "write", original)
    manifest = json.loads((out / "manifest.json").read_text())
    assert sorted(map(int, manifest["done"])) == sorted(written) and len(written) == 2
    capsys.readouterr()
    assert main(["sweep", str(study), "--output", str(out), "--serial"]) == 0
    said = capsys.readouterr().err
    finished = sum(manifest["done"].values())
    assert f"{24 - finished} variants computed ({finished} before)" in said
    assert main(["sweep", str(study), "--output", str(tmp_path / "whole"), "--serial"]) == 0
    assert _same(_rows(out), _rows(tmp_path / "whole"))


def test_sigkill_leaves_finished_partitions_and_a_rerun_completes_them(tmp_path):
    study, out = _study(tmp_path), tmp_path / "out"
    command = [sys.executable, "-m", "excavator", "sweep", str(study), "--output", str(out)]
    process = subprocess.Popen([*command, "--serial"], stderr=subprocess.DEVNULL)
    for _ in range(600):
        manifest = out / "manifest.json"
        if manifest.is_file() and json.loads(manifest.read_text())["done"]:
            break
        if process.poll() is not None:
            break
        import time

        time.sleep(0.02)
    process.kill()
    process.wait()
    assert subprocess.run([*command, "--serial"], capture_output=True).returncode == 0
    assert main(["sweep", str(study), "--output", str(tmp_path / "whole"), "--serial"]) == 0
    assert _same(_rows(out), _rows(tmp_path / "whole"))


def test_a_folder_of_another_study_is_refused(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["sweep", str(_study(tmp_path)), "--output", str(out), "--serial"]) == 0
    other = _study(tmp_path, STUDY.replace("points: 4", "points: 3"), "other.yaml")
    capsys.readouterr()
    assert main(["sweep", str(other), "--output", str(out), "--serial"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "another study" in err[0]


@pytest.mark.parametrize(
    ("edit", "says"),
    [
        (("cylinders.stick.bore", "cylinders.stick.bores"), "no such number in the parameter file"),
        (("values: [40, 60, 70]", "values: [40, -60]"), "makes no valid machine"),
        (("kind: grid", "kind: sobol"), "design.kind: must be one of grid, random, lhs"),
        (("[digging]", "[digging, warp]"), "'warp' is not an output"),
        (("points: 4", "points: 1000000"), "over the 1,000,000 a study may have (6,000,000 var"),
        (("machine: paper", "machine: !!python/object:os.system x"), "not valid YAML"),
    ],
)
def test_a_bad_study_file_is_one_line_and_writes_nothing(tmp_path, capsys, edit, says):
    study = _study(tmp_path, STUDY.replace(*edit))
    assert main(["sweep", str(study), "--output", str(tmp_path / "o"), "--serial"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err
    assert not (tmp_path / "o").exists()


def test_a_study_over_the_time_budget_is_refused_with_its_estimate(tmp_path, capsys):
    study = _study(tmp_path, STUDY.replace("points: 4", "points: 400"))
    code = main(["sweep", str(study), "--output", str(tmp_path / "o"), "--time-budget", "1s"])
    err = capsys.readouterr().err
    assert code == 2 and "2,400 variants at" in err and "--time-budget" in err


def test_an_unreachable_scheduler_is_one_line(tmp_path, capsys):
    with socket.socket() as s:  # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    study = _study(tmp_path)
    address = f"tcp://127.0.0.1:{port}"
    os.environ["DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT"] = "2s"
    try:
        code = main(["sweep", str(study), "--output", str(tmp_path / "o"), "--scheduler", address])
    finally:
        del os.environ["DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT"]
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "no Dask scheduler answered" in err[0]


def test_the_local_cluster_listens_on_loopback_only():
    """The sockets this process and its workers listen on, as psutil sees them."""
    psutil = pytest.importorskip("psutil")
    from excavator.studies.runner import Runner

    with Runner(workers=2) as runner:
        pids = [os.getpid(), *(c.pid for c in psutil.Process().children(recursive=True))]
        listening = [
            c.laddr
            for pid in pids
            for c in psutil.Process(pid).net_connections(kind="inet")
            if c.status == psutil.CONN_LISTEN
        ]
        assert runner.client.scheduler_info()["workers"] and listening
        assert {address.ip for address in listening} == {"127.0.0.1"}


def test_best_lists_the_non_dominated_variants(tmp_path, capsys):
    out = tmp_path / "o"
    study = str(_study(tmp_path))
    args = ["sweep", study, "--output", str(out), "--serial", "--format", "csv"]
    assert main([*args, "--best", "bucket_breakout_N,arm_tearout_N:max"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    rows = _rows(out)
    x, y = np.array(rows["bucket_breakout_N"]), -np.array(rows["arm_tearout_N"])
    listed = [int(line.split(",")[0]) for line in lines[1:]]
    front = [i for i in range(24) if np.isfinite(x[i]) and not _dominated(x, y, i)]
    assert listed and set(listed) <= set(front)  # of equal points (the rod alone differs), one
    assert {(x[i], y[i]) for i in listed} == {(x[i], y[i]) for i in front}


def _dominated(x, y, i):
    return any(
        np.isfinite(x[j]) and x[j] <= x[i] and y[j] <= y[i] and (x[j] < x[i] or y[j] < y[i])
        for j in range(len(x))
    )


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=1, max_size=40))
def test_non_dominated_is_the_brute_force_front(points):
    x, y = (np.array(v, float) for v in zip(*points, strict=True))
    kept = set(non_dominated(x, y).tolist())
    for i in range(len(x)):
        twin = any(x[j] == x[i] and y[j] == y[i] for j in kept)
        if _dominated(x, y, i):
            assert i not in kept
        else:
            assert i in kept or twin  # of equal points, one is kept


CHEAP = """schema: excavator-study/1
machine: paper
parameters:
  cylinders.stick.bore: {range: [50, 70]}
  cylinders.bucket.bore: {range: [50, 70]}
design: {kind: lhs, samples: SAMPLES, seed: 7}
outputs: [digging]
"""


def test_ten_thousand_cheap_variants_on_two_workers(tmp_path, capsys):
    """10^4 variants (digging forces only) in batches of 1000: every row, once, and each
    force rises with its bore as relief pressure times area says (F ~ D^2)."""
    study = _study(tmp_path, CHEAP.replace("SAMPLES", "10000"))
    out = tmp_path / "o"
    assert main(["sweep", str(study), "--output", str(out), "--workers", "2", "--quiet"]) == 0
    assert len(list(out.glob("part-*.parquet"))) == 10
    rows = _rows(out)
    assert rows["variant"] == list(range(10_000)) and not any(rows["reason"])
    bucket = np.array(rows["cylinders.bucket.bore"])
    breakout = np.array(rows["bucket_breakout_N"])
    assert np.allclose(breakout / bucket**2, breakout[0] / bucket[0] ** 2, rtol=1e-12)
    strata = np.floor((bucket - 50) / 20 * 10_000)  # a Latin hypercube: one sample per stratum
    assert sorted(strata) == list(range(10_000))


def _peak_rss(tmp_path, samples):
    """The client's peak resident memory (kB) over a study of ``samples`` cheap variants on
    two workers, measured in its own process."""
    study = _study(tmp_path, CHEAP.replace("SAMPLES", str(samples)), f"s{samples}.yaml")
    code = (
        "import resource, sys; from excavator.cli import main; "
        f"code = main(['sweep', {str(study)!r}, '--output', {str(tmp_path / str(samples))!r}, "
        "'--workers', '2', '--quiet', '--time-budget', 'none']); "
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss); sys.exit(code)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-2000:]
    return int(result.stdout.split()[-1])


@pytest.mark.slow
def test_the_clients_memory_is_flat_in_the_number_of_variants(tmp_path):
    """From 10^4 to 10^5 variants the client's peak RSS grows by at most 50 MB: it holds the
    design (16 bytes a variant here) and a few batches, never the results."""
    small, large = _peak_rss(tmp_path, 10_000), _peak_rss(tmp_path, 100_000)
    assert large - small <= 50 * 1024, (small, large)
