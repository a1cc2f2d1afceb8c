"""The `hri` command line: exit codes, messages, render, list, run directories."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from console.cli import main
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
