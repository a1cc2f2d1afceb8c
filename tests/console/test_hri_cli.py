"""The `hri` command line: exit codes, messages, render, list, run directories."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import run_scenarios

import scenarios
from common.registry import Registry
from console.cli import main
from console.commands.run import parse_overrides
from console.frames import to_text


def run_cli(*args: str):
    return subprocess.run([sys.executable, "-m", "console.cli", *args],
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args, choices", [
    (["render", "--robot", "nao", "--text"], "hoap2, rasa, uhand"),
    (["render", "--robot", "uhand", "--pose", "lizard", "--text"], "rock"),
    (["render", "--robot", "uhand", "--camera", "top", "--text"], "front"),
    (["render", "--robot", "uhand", "--engine", "webots", "--text"], "mujoco, pybullet"),
    (["run", "nosuch"], "teach-a-sign"),
])
def test_bad_names_exit_2_with_one_line_listing_choices(args, choices, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and choices in err and "Traceback" not in err


def test_render_png(tmp_path):
    out = tmp_path / "hand.png"
    assert main(["render", "--robot", "uhand", "--engine", "pybullet", "--pose", "scissors",
                 "--out", str(out), "--width", "160", "--height", "120"]) == 0
    import cv2

    img = cv2.imread(str(out))
    assert img.shape == (120, 160, 3) and img.std() > 10


def test_render_text_fits_80_columns():
    proc = run_cli("render", "--robot", "uhand", "--engine", "pybullet", "--pose", "scissors",
                   "--text", "--width", "160", "--height", "120")
    assert proc.returncode == 0, proc.stderr
    lines = [line for line in proc.stdout.splitlines() if line]
    assert 10 < len(lines) <= 60 and all(line.count("▀") <= 80 for line in lines)


def test_text_frame_packs_two_pixel_rows_per_line():
    rgb = np.zeros((4, 3, 3), np.uint8)
    rgb[0] = (255, 0, 0)
    rgb[1] = (0, 0, 255)
    frame = to_text(rgb)
    assert frame.height == 2 and frame.width == 3
    first = frame._lines[0][0]
    assert first.text == "▀▀▀"
    assert first.style.color.triplet == (255, 0, 0) and first.style.bgcolor.triplet == (0, 0, 255)


def test_list_json_reports_engines_robots_and_scenarios(capsys):
    assert main(["--json", "list"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["engines"]["mujoco"]["ok"] and info["engines"]["pybullet"]["ok"]
    assert info["robots"]["hoap2"]["joints"] == 25
    assert "robot-gallery" in info["scenarios"]


def test_list_names_every_component_a_config_can_pick(capsys):
    assert main(["--json", "list"]) == 0
    components = json.loads(capsys.readouterr().out)["components"]
    assert {"recognizer", "agent", "responder", "executor"} <= set(components)
    assert "sarsa" in components["responder"] and "iocaine" in components["agent"]
    knn = components["recognizer"]["angle-knn"]
    assert knn["ok"] and knn["summary"].startswith("k nearest neighbours")
    main(["list"])
    assert "components (--set FIELD=NAME)" in capsys.readouterr().out


def test_doctor_renders_on_both_engines(capsys):
    assert main(["--json", "doctor"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["mujoco"]["ok"] and report["pybullet"]["ok"]
    assert "egl" in report["mujoco"]["backend"].lower()


def test_run_writes_a_complete_run_directory(tmp_path, capsys):
    code = main(["--json", "run", "robot-gallery", "--runs-dir", str(tmp_path),
                 "--robots", "uhand", "--width", "64", "--height", "48"])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    run_dir = tmp_path / out["run_dir"].split("/")[-1]
    results = json.loads((run_dir / "results.json").read_text())
    assert results["schema_version"] == 1 and results["status"] == "ok"
    assert results["config"]["robots"] == ["uhand"] and results["versions"]["mujoco"]
    assert (run_dir / "tracking.csv").is_file() and (run_dir / "config.toml").is_file()
    assert list((run_dir / "frames").glob("uhand-mujoco-rock-front.png"))
    assert not list(tmp_path.glob(".*partial"))


def test_run_config_from_the_run_directory_repeats_the_run(tmp_path, capsys):
    main(["--json", "run", "robot-gallery", "--runs-dir", str(tmp_path), "--robots", "uhand",
          "--engines", "pybullet", "--width", "32", "--height", "24"])
    first = json.loads(capsys.readouterr().out)
    config = tmp_path / first["run_dir"].split("/")[-1] / "config.toml"
    main(["--json", "run", "robot-gallery", "--runs-dir", str(tmp_path), "--config",
          str(config)])
    second = json.loads(capsys.readouterr().out)
    assert first["metrics"]["tracking.uhand.pybullet.max_deg"] == \
        second["metrics"]["tracking.uhand.pybullet.max_deg"]


@pytest.mark.parametrize("args, message", [
    (["--width", "abc"], "field 'width': expected an integer"),
    (["--colour", "red"], "unknown field 'colour'"),
    (["--preset", "huge"], "unknown preset 'huge'"),
    (["--config", "/nonexistent.toml"], "does not exist"),
])
def test_bad_config_values_exit_2(args, message, capsys, tmp_path):
    assert main(["run", "robot-gallery", "--runs-dir", str(tmp_path), *args]) == 2
    assert message in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_malformed_toml_names_the_file(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("width = [unclosed\n")
    assert main(["run", "robot-gallery", "--config", str(bad)]) == 2
    assert "bad.toml: not valid TOML" in capsys.readouterr().err


def test_json_stdout_is_exactly_one_object_even_with_pybullet(tmp_path):
    proc = run_cli("--json", "render", "--robot", "uhand", "--engine", "pybullet",
                   "--out", str(tmp_path / "f.png"), "--width", "32", "--height", "24")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout) == {"png": str(tmp_path / "f.png")}


# -- the one run path from the command line (the `probe` scenario of run_scenarios.py) ------
PROBE_SCRIPT = Path(__file__).with_name("run_scenarios.py")
WIDE = run_scenarios.WIDE.strip()


@pytest.fixture
def probe(monkeypatch):
    monkeypatch.setattr(scenarios, "REGISTRY", run_scenarios.with_probe())


def only_run_dir(runs: Path) -> Path:
    (run_dir,) = runs.iterdir()
    return run_dir


def test_a_scenario_that_raises_leaves_a_failed_run_dir_and_one_line(probe, tmp_path, capsys):
    assert main(["run", "probe", "--runs-dir", str(tmp_path), "--outcome", "crash"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    run_dir = only_run_dir(tmp_path)
    assert err[-1].startswith("hri: probe failed: ZeroDivisionError: division by zero (see ")
    assert err[-1].endswith(f"{run_dir.name}/traceback.txt)")
    assert not any("Traceback" in line for line in err)
    assert json.loads((run_dir / "results.json").read_text())["status"] == "failed"


def test_a_user_error_found_mid_run_exits_2_naming_the_run_dir(probe, tmp_path, capsys):
    assert main(["run", "probe", "--runs-dir", str(tmp_path), "--outcome", "user-error"]) == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert last == (f"hri: probe failed: field 'source': no recordings in '/nowhere' "
                    f"(see {only_run_dir(tmp_path)})")


def test_ctrl_c_writes_a_cancelled_run_dir_and_exits_130(probe, tmp_path, capsys):
    assert main(["run", "probe", "--runs-dir", str(tmp_path), "--outcome", "interrupt"]) == 130
    results = json.loads((only_run_dir(tmp_path) / "results.json").read_text())
    assert results["status"] == "cancelled" and len(results["tables"]["steps"]) == 3


def test_execution_options_reach_the_scenario_and_results_json(probe, tmp_path, capsys):
    assert main(["--json", "run", "probe", "--runs-dir", str(tmp_path), "--executor", "local",
                 "--workers", "2"]) == 0
    results = json.loads((only_run_dir(tmp_path) / "results.json").read_text())
    expected = {"executor": "local", "address": "", "workers": 2}
    assert results["execution"] == expected and results["tables"]["execution"] == [expected]
    assert "executor" not in results["config"] and "workers" not in results["config"]


@pytest.mark.parametrize("args, message", [
    (["--executor", "slurm"], "invalid choice: 'slurm'"),
    (["--address", "tcp://127.0.0.1:8786"], "--address is for the dask executor"),
    (["--workers", "-1"], "--workers must be 0 (one per core) or more"),
])
def test_bad_execution_options_exit_2(probe, args, message, tmp_path, capsys):
    assert main(["run", "probe", "--runs-dir", str(tmp_path), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
    assert not list(tmp_path.iterdir())


def test_run_without_a_scenario_names_the_choices(capsys):
    assert main(["run"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "teach-a-sign" in err


@pytest.mark.parametrize("flags", [
    ["--set", "classifier.n_neighbors=7"],
    ["--set", "classifier.n-neighbors=7"],
    ["--classifier.n-neighbors", "7"],
    ["--classifier.n_neighbors=7"],
    ["--neighbours", "7"],  # the scenario's alias of classifier.n_neighbors
])
def test_component_parameters_pass_through_to_the_config(probe, flags, tmp_path, capsys):
    assert main(["--json", "run", "probe", "--runs-dir", str(tmp_path), *flags]) == 0
    results = json.loads((only_run_dir(tmp_path) / "results.json").read_text())
    assert results["config"]["classifier"] == {"name": "angle-knn", "n_neighbors": 7,
                                               "impute_missing": False, "missing": "mean"}


def test_parse_overrides_keeps_dots_and_turns_dashes_into_underscores():
    assert parse_overrides(["embedder.batch-size=64", "embedder=raw-1nn"],
                           ["--embedder.learning-rate", "-0.5", "--all-poses"]) == {
        "embedder.batch_size": "64", "embedder": "raw-1nn",
        "embedder.learning_rate": "-0.5", "all_poses": "true"}


def test_piped_tables_are_not_wrapped_at_80_columns(probe, tmp_path, capsys):
    assert main(["run", "probe", "--runs-dir", str(tmp_path), "--steps", "2"]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if WIDE in line]
    assert len(rows) == 2 and all(len(line) > 150 for line in rows)


def test_json_run_has_one_object_on_stdout_and_plain_progress_on_stderr(tmp_path):
    proc = subprocess.run(
        [sys.executable, str(PROBE_SCRIPT), "--json", "run", "probe", "--runs-dir",
         str(tmp_path), "--steps", "4", "--step-delay", "0.3"],
        capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["status"] == "ok" and out["metrics"]["steps"] == 4
    assert out["run_dir"] == str(only_run_dir(tmp_path))
    err = proc.stderr.splitlines()
    assert any(line.endswith(" step 2 of 4") for line in err)  # the log lines stay
    progress = [line for line in err if line.startswith("[")]
    assert progress and all(re.fullmatch(r"\[ *\d+%\] probe: (starting|step \d) — 0:00:0\d",
                                         line) for line in progress)
    assert "\r" not in proc.stderr and "\x1b" not in proc.stderr  # no live bar


TINY_TEACH = """\
performers = 3
folds = 2
strict_folds = 0
performer_folds = 0
rounds = 20
eval_repeats = 1
episodes = 0
vocabulary = 20

[embedder]
max_epochs = 2
"""


@pytest.mark.slow  # two tiny teach-a-sign runs, ~10 s each
def test_one_config_gives_the_same_metrics_on_any_executor(tmp_path, capsys):
    config = tmp_path / "config.toml"
    config.write_text(TINY_TEACH)
    metrics, executions = [], []
    for execution in (["--executor", "serial"], ["--executor", "local", "--workers", "2"]):
        assert main(["--json", "run", "teach-a-sign", "--preset", "quick", "--config",
                     str(config), "--runs-dir", str(tmp_path / "runs"), *execution]) == 0
        out = json.loads(capsys.readouterr().out)
        metrics.append({k: v for k, v in out["metrics"].items() if k != "wall_time_s"})
        executions.append(json.loads(Path(out["run_dir"], "results.json").read_text())[
            "execution"])
    assert metrics[0] == metrics[1] and len(metrics[0]) > 10
    assert [e["executor"] for e in executions] == ["serial", "local"]


def test_run_all_reports_a_scenario_that_does_not_import_and_runs_the_rest(monkeypatch,
                                                                           tmp_path, capsys):
    reg = Registry("scenario")
    reg.register("probe", "run_scenarios:SCENARIO")
    reg.register("broken", "no_such_module_for_tests:SCENARIO")
    monkeypatch.setattr(scenarios, "REGISTRY", reg)
    assert main(["run-all", "--runs-dir", str(tmp_path)]) == 1
    captured = capsys.readouterr()
    assert "hri: broken: not available (ModuleNotFoundError" in captured.err
    assert "probe: ok →" in captured.out
    recorded = json.loads((only_run_dir(tmp_path) / "results.json").read_text())
    assert recorded["config"]["steps"] == 2  # its quick preset
    assert recorded["execution"]["requested"] == "auto"  # on the executor `hri run` picks
