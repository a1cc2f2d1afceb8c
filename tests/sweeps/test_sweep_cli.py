"""`hri sweep` end to end on tiny robot-gallery cells: summary, resume, retries, Dask."""

from __future__ import annotations

import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from common.errors import UserError
from console.cli import main

GRID = ["robot-gallery", "--grid", "width=32,48", "--robots", "uhand", "--height", "24"]
ENV = {**os.environ, "MUJOCO_GL": "egl", "OMP_NUM_THREADS": "1"}


def sweep(capsys, out: Path, *extra: str, grid: list[str] = GRID) -> tuple[int, dict]:
    code = main(["--json", "sweep", *grid, "--out", str(out), *extra])
    stdout = capsys.readouterr().out.strip()
    return code, (json.loads(stdout.splitlines()[-1]) if stdout else {})


def summary_without_timing(out: Path) -> list[dict]:
    rows = json.loads((out / "summary.json").read_text())["rows"]
    return [{k: v for k, v in row.items() if not k.startswith("wall_time_s")} for row in rows]


def manifest(out: Path) -> dict:
    return json.loads((out / "sweep.json").read_text())


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("sweep") / "local"
    code = main(["sweep", *GRID, "--seeds", "0,1", "--workers", "2", "--out", str(out)])
    assert code == 0
    return out


def test_local_sweep_summary_has_every_cell(local_sweep):
    summary = json.loads((local_sweep / "summary.json").read_text())
    assert summary["grid_keys"] == ["width"]
    assert [(r["width"], r["seeds"], r["cells_ok"]) for r in summary["rows"]] == [
        ("32", "0+1", 2), ("48", "0+1", 2)]
    metric = "parity.uhand.max_diff_deg"
    for row in summary["rows"]:
        assert row[f"{metric}.mean"] > 0
        assert row[f"{metric}.sd"] == 0.0  # physics does not depend on seed
        # so the t interval over the two seeds has width 0 around the mean
        assert row[f"{metric}.ci95_lo"] == row[f"{metric}.ci95_hi"] == row[f"{metric}.mean"]
        assert row[f"{metric}.n"] == 2
        assert row["wall_time_s.ci95_lo"] <= row["wall_time_s.mean"] <= row[
            "wall_time_s.ci95_hi"]
    csv_lines = (local_sweep / "summary.csv").read_text().strip().splitlines()
    assert len(csv_lines) == 3 and all(f"{metric}.{c}" in csv_lines[0]
                                       for c in ("mean", "sd", "ci95_lo", "ci95_hi", "n"))
    # width 48 against width 32, seed by seed, for every metric (uhand parity is not the
    # gallery's key metric, rasa's is)
    assert summary["paired_metrics"] == summary["metrics"]
    paired = {r["metric"]: r for r in summary["paired"]}
    assert set(paired) == set(summary["metrics"])
    parity = paired[metric]
    assert (parity["axis"], parity["width"], parity["baseline"], parity["seeds"]) == (
        "width", "48", "32", "0+1")
    assert parity["diff.mean"] == pytest.approx(parity["mean"] - parity["baseline_mean"])
    assert parity["diff.ci95_lo"] == parity["diff.ci95_hi"] and parity["diff.n"] == 2
    with (local_sweep / "paired.csv").open() as fh:
        assert [r["metric"] for r in csv.DictReader(fh)] == [r["metric"]
                                                             for r in summary["paired"]]
    cells = manifest(local_sweep)["cells"]
    # what the means are taken over: every cell, its seed and its own figures
    with (local_sweep / "cells.csv").open() as fh:
        per_cell = list(csv.DictReader(fh))
    assert [(r["width"], r["seed"], r["status"], r["run_dir"]) for r in per_cell] == [
        (str(c["values"]["width"]), str(c["values"]["seed"]), "ok", c["run_dir"])
        for c in cells]
    for row, cell in zip(per_cell, cells, strict=True):
        assert float(row["parity.uhand.max_diff_deg"]) == pytest.approx(
            cell["metrics"]["parity.uhand.max_diff_deg"], rel=1e-12)
    assert manifest(local_sweep)["status"] == "complete" and len(cells) == 4
    for cell in cells:
        results = json.loads((local_sweep / cell["run_dir"] / "results.json").read_text())
        assert cell["status"] == "ok" and cell["attempts"] == 1
        assert (results["config"]["width"], results["config"]["seed"]) == (
            cell["values"]["width"], cell["values"]["seed"])
        assert results["metrics"]["parity.uhand.max_diff_deg"] == cell["metrics"][
            "parity.uhand.max_diff_deg"]


def test_cells_record_their_serial_execution_and_the_manifest_the_sweeps(local_sweep):
    assert manifest(local_sweep)["executor"] == {"executor": "local", "address": "",
                                                 "workers": 2}
    for cell in manifest(local_sweep)["cells"]:
        results = json.loads((local_sweep / cell["run_dir"] / "results.json").read_text())
        assert results["execution"] == {"executor": "serial", "address": "", "workers": 1}


@pytest.fixture
def probe(monkeypatch):
    """The `probe` scenario of tests/console (ends as its config says), in this process."""
    monkeypatch.syspath_prepend(str(Path(__file__).parents[1] / "console"))
    import run_scenarios

    import scenarios

    monkeypatch.setattr(scenarios, "REGISTRY", run_scenarios.with_probe())


def test_a_cell_that_raises_is_failed_with_its_traceback_and_runs_again(probe, tmp_path,
                                                                       capsys):
    out = tmp_path / "probe"
    grid = ["probe", "--grid", "outcome=ok,crash,user-error", "--executor", "serial"]
    code, report = sweep(capsys, out, grid=grid)
    assert code == 1 and (report["ok"], report["failed"]) == (1, 2)
    cells = {c["values"]["outcome"]: c for c in manifest(out)["cells"]}
    assert cells["crash"]["status"] == "failed"
    assert cells["crash"]["error"] == "ZeroDivisionError: division by zero"
    crashed = out / cells["crash"]["run_dir"]
    assert json.loads((crashed / "results.json").read_text())["status"] == "failed"
    assert "ZeroDivisionError" in (crashed / "traceback.txt").read_text()
    assert len(json.loads((crashed / "results.json").read_text())["tables"]["steps"]) == 3
    assert cells["user-error"]["error"] == "field 'source': no recordings in '/nowhere'"
    assert not (out / cells["user-error"]["run_dir"] / "traceback.txt").exists()
    code, report = sweep(capsys, out, grid=grid)
    assert report["skipped"] == 1 and report["ran"] == 2  # failed cells run again


def test_list_sweeps_and_cell_rows_for_the_runs_screen(local_sweep, tmp_path):
    from console.sweeps.sweep_dir import cell_rows, list_sweeps, read_sweep

    (local_sweep.parent / "not-a-sweep").mkdir(exist_ok=True)
    (local_sweep.parent / "broken").mkdir(exist_ok=True)
    (local_sweep.parent / "broken" / "sweep.json").write_text("{")
    sweeps = list_sweeps(local_sweep.parent)
    assert [s["path"] for s in sweeps] == [str(local_sweep)]
    assert sweeps[0]["counts"] == {"ok": 4} and sweeps[0]["scenario"] == "robot-gallery"
    rows = cell_rows(read_sweep(local_sweep))
    assert [(r["width"], r["seed"], r["status"]) for r in rows] == [
        ("32", "0", "ok"), ("32", "1", "ok"), ("48", "0", "ok"), ("48", "1", "ok")]
    assert all(Path(r["run_dir"], "results.json").is_file() for r in rows)
    with pytest.raises(UserError, match="not valid JSON"):
        read_sweep(local_sweep.parent / "broken")
    assert list_sweeps(tmp_path / "missing") == []


def test_rerunning_a_finished_sweep_runs_nothing(local_sweep, capsys):
    before = sorted(p.name for p in (local_sweep / "runs").iterdir())
    code, report = sweep(capsys, local_sweep, "--seeds", "0,1", "--workers", "2")
    assert code == 0 and report["ran"] == 0 and report["skipped"] == 4
    assert sorted(p.name for p in (local_sweep / "runs").iterdir()) == before


@pytest.mark.parametrize("args, named", [
    (["--grid", "widht=32,48"], "'widht'"),
    (["--grid", "width=32,wide"], "'width'"),
    (["--grid", "all_poses=maybe"], "'all_poses'"),
    (["--grid", "width"], "--grid"),
    (["--grid", "width=32", "--grid", "width=48"], "'width' is given twice"),
    (["--seeds", "0,one"], "--seeds"),
])
def test_bad_grid_key_or_value_exits_2_naming_it(args, named, tmp_path, capsys):
    assert main(["sweep", "robot-gallery", *args, "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and named in err and "Traceback" not in err
    assert not (tmp_path / "s").exists()


def test_sweep_directory_of_another_sweep_is_refused(local_sweep, capsys):
    assert main(["sweep", *GRID, "--grid", "height=24,32", "--out", str(local_sweep)]) == 2
    assert "grid keys" in capsys.readouterr().err
    assert main(["sweep", *GRID, "--seeds", "0,1", "--set", "all_poses=true",
                 "--out", str(local_sweep)]) == 2
    assert "all_poses" in capsys.readouterr().err


@pytest.mark.slow
def test_dask_local_cluster_gives_the_local_summary(local_sweep, tmp_path, capsys):
    out = tmp_path / "dask"
    code, report = sweep(capsys, out, "--seeds", "0,1", "--executor", "dask", "--workers", "2")
    assert code == 0 and report["ran"] == 4
    assert summary_without_timing(out) == summary_without_timing(local_sweep)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc: subprocess.Popen) -> None:
    """Stop a process and everything it started (it leads its own session)."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


@pytest.mark.slow
def test_dask_scheduler_and_worker_processes_by_address(local_sweep, tmp_path, capsys):
    pytest.importorskip("distributed")
    port = _free_port()
    dask = Path(sys.executable).with_name("dask")
    env = {**ENV, "DASK_DISTRIBUTED__NANNY__PRE_SPAWN_ENVIRON__MALLOC_TRIM_THRESHOLD_": "None"}
    started = []
    try:
        started.append(subprocess.Popen(
            [str(dask), "scheduler", "--host", "127.0.0.1", "--port", str(port),
             "--no-dashboard"], env=env, start_new_session=True,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        started.append(subprocess.Popen(
            [str(dask), "worker", f"tcp://127.0.0.1:{port}", "--host", "127.0.0.1",
             "--nthreads", "1", "--nworkers", "2", "--no-dashboard"], env=env,
            start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        out = tmp_path / "remote"
        code, report = sweep(capsys, out, "--seeds", "0,1", "--executor", "dask",
                             "--address", f"tcp://127.0.0.1:{port}")
        assert code == 0 and report["ran"] == 4
        assert summary_without_timing(out) == summary_without_timing(local_sweep)
        assert all(c["worker"].split(":")[1] != str(os.getpid())
                   for c in manifest(out)["cells"])
    finally:
        for proc in reversed(started):
            _stop(proc)


def _start_cli_sweep(out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "console.cli", "sweep", *GRID, "--out", str(out), *extra],
        env=ENV, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        text=True)


def _wait_for(out: Path, proc: subprocess.Popen, predicate, timeout: float = 90.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.stderr.read()
        try:
            state = manifest(out)
        except (FileNotFoundError, json.JSONDecodeError):
            state = None
        if state is not None and predicate(state):
            return state
        time.sleep(0.02)
    raise AssertionError("sweep did not reach the awaited state")


@pytest.mark.slow
def test_killed_worker_mid_sweep_retries_that_cell_and_completes(tmp_path):
    out = tmp_path / "killed"
    proc = _start_cli_sweep(out, "--workers", "1")
    try:
        state = _wait_for(out, proc, lambda m: any(c["status"] == "running"
                                                   for c in m["cells"]))
        victim = next(c for c in state["cells"] if c["status"] == "running")
        os.kill(int(victim["worker"].rsplit(":", 1)[1]), signal.SIGKILL)
        assert proc.wait(timeout=120) == 0, proc.stderr.read()
    finally:
        _stop(proc)
    cells = {c["id"]: c for c in manifest(out)["cells"]}
    assert manifest(out)["status"] == "complete"
    assert all(c["status"] == "ok" for c in cells.values())
    assert cells[victim["id"]]["attempts"] == 2


@pytest.mark.slow
def test_interrupted_sweep_resumes_and_finishes(tmp_path, capsys):
    out = tmp_path / "interrupted"
    grid = ["robot-gallery", "--grid", "width=32,40,48", "--robots", "uhand", "--height", "24"]
    # Ctrl-C as a terminal sends it, even when this suite runs as a background job (which
    # starts with SIGINT ignored, and a child Python keeps it ignored)
    proc = subprocess.Popen(
        [sys.executable, "-m", "console.cli", "sweep", *grid, "--out", str(out),
         "--workers", "1"], env=ENV, start_new_session=True, stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for(out, proc, lambda m: any(c["status"] == "ok" for c in m["cells"]))
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=60) == 130
    finally:
        _stop(proc)
    state = manifest(out)
    done = [c for c in state["cells"] if c["status"] == "ok"]
    assert state["status"] == "interrupted" and 1 <= len(done) < 3
    assert all(c["status"] in ("ok", "pending") for c in state["cells"])
    assert all((out / c["run_dir"] / "results.json").is_file() for c in done)
    code, report = sweep(capsys, out, "--workers", "1", grid=grid)
    assert code == 0 and report["skipped"] == len(done) and report["ran"] == 3 - len(done)
    assert manifest(out)["status"] == "complete"
    assert len([p for p in (out / "runs").iterdir() if not p.name.startswith(".")]) == 3
