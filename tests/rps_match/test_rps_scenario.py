"""End to end: the scenario's metrics and tables, the robot's frames, `hri data rps`.

The whole run at the small budget is the session's `small_run` (conftest); the older
`stages` (recognition, robot) still choose what runs."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from rps_runs import SMALL

import scenarios
from common.errors import UserError
from console.cli import main
from performers.rps import make_subjects, record_session
from recognizers.rps_windows import KalmanSettings
from scenarios.config import config_to_dict
from scenarios.events import Recorder
from scenarios.rps_match.config import model_keys
from scenarios.rps_match.player import RobotPlayer
from scenarios.rps_match.recognition import folder_windows
from scenarios.rps_match.robot import RobotHand
from sensors.leap import read_leap, write_leap
from sensors.myo import read_myo_csv

torch.set_num_threads(1)


def _metric_names(config) -> set[str]:
    emg, baseline = model_keys(config)
    names = {"knn.accuracy", f"{emg}.accuracy", "ensemble.accuracy", f"{baseline}.accuracy",
             f"{emg}.accuracy.interfered", f"{emg}.accuracy.updated",
             "ensemble.accuracy.occluded"}
    for method in ("qlearning", "sarsa"):
        for ratio in ("3-2-1", "3-1-0", "3-0-0"):
            names |= {f"rl.{method}.{ratio}.{k}" for k in ("win", "draw", "lose")}
    names |= {f"league.{o}.win" for o in ("uniform", "constant", "cycling", "copy",
                                          "win-stay-lose-shift", "frequency", "human-like",
                                          "second-guess", "adversary")}
    return names | {"league.adversary.lose"}


@pytest.mark.slow
def test_scenario_runs_and_reports_every_metric(small_run):
    config, result, events = small_run.config, small_run.result, small_run.events
    assert _metric_names(config) <= set(result.metrics)
    assert all(0.0 <= result.metrics[k] <= 1.0 for k in _metric_names(config))
    assert result.metrics["rl.qlearning.3-0-0.win"] == 1.0
    assert result.metrics["rl.sarsa.3-1-0.lose"] == 0.0
    for name in ("table1", "table2", "table3", "interference", "occlusion", "league",
                 "qtable.qlearning.3-2-1", "qtable.sarsa.3-0-0", "robot_rounds"):
        assert result.tables[name], name
    assert [r["state"] for r in result.tables["qtable.sarsa.3-1-0"]] == ["rock", "paper",
                                                                           "scissors"]
    assert [r["method"] for r in result.tables["table1"]][:3] == ["Ensemble", "k-NN", "DCNN"]
    assert len(result.tables["table1"]) == 4  # and the emg_baseline beside them
    assert result.tables["table1"][3]["method"] == "TD+LDA"  # emg_baseline = emg-td-lda
    for row in result.tables["interference"]:  # the baseline meets every disturbance too
        assert {"lda.clean", "lda.interfered", "lda.updated"} <= set(row), row
    assert "qtable.qlearning.3-2-1" in events.tables  # shown live during training
    assert set(result.figures) == {"fig8_qlearning_q_values", "fig9_sarsa_q_values"}
    assert len(result.frames) == 3
    for row in result.tables["robot_rounds"]:
        assert f"round{row['round']:02d}-{row['human']}-vs-{row['robot']}" in result.frames
    assert events.progress_calls[-1][0] == events.progress_calls[-1][1]
    assert "sensor_round" not in result.tables  # no leap_source
    _assert_the_agent_played(config, result.tables["robot_rounds"])
    assert config_to_dict(result.config)["emg"]["epochs"] == 6


def _assert_the_agent_played(config, rows):
    """The uHand's gestures are the robot player's, round after round: in fair play the
    config's agent committing before the recognised gesture, learning from it; when
    answering, the responder answering the recognised gesture, learning the true one."""
    player = RobotPlayer(config)
    for row in rows:
        player.commit()
        assert player.reply(row["recognised"]) == row["robot"]
        player.learn(row["robot"], row["recognised"], row["human"])


def _labelled_leap_folder(folder, people: int = 2, seconds: float = 3.0):
    """Our performers' Leap streams through the real writer, sorted by gesture."""
    rng = np.random.default_rng(7)
    for person in make_subjects(people, rng):
        for rec in record_session(person, seconds, rng):
            write_leap(folder / rec.gesture / f"person{person.id}.jsonl", rec.leap)
    return folder


@pytest.mark.slow
def test_the_paper_robot_answers_stages_can_be_left_out_and_leap_eval_scores(tmp_path):
    scenario = scenarios.get("rps-match")
    config = scenario.make_config("standard", overrides={
        **SMALL, "robot_play": "answer", "stages": "recognition,robot", "train_subjects": 3,
        "leap_eval": str(_labelled_leap_folder(tmp_path))})
    assert config.protocols == ("recognition", "interference", "occlusion", "leap-eval",
                                "robot")  # what the stages recognition and robot ran
    result = scenario.run(config, Recorder())
    assert "table3" not in result.tables and "league" not in result.tables
    assert {"table1", "interference", "occlusion"} <= set(result.tables)
    assert len(result.tables["robot_rounds"]) == 3
    _assert_the_agent_played(config, result.tables["robot_rounds"])
    assert sorted(r["file"] for r in result.tables["leap_eval"]) == sorted(
        f"{g}/person{i}.jsonl" for g in ("rock", "paper", "scissors") for i in (1, 2))
    assert result.metrics["leap_eval.accuracy"] > 0.8  # people like the ones it trained on
    assert {f"leap_eval.{g}.accuracy" for g in ("rock", "paper", "scissors")
            } | {"leap_eval.file_accuracy"} <= set(result.metrics)


def test_leap_eval_needs_its_protocol_and_an_existing_folder(tmp_path, capsys):
    scenario = scenarios.get("rps-match")
    for protocols in ({"stages": "rl"}, {"protocols": "recognition,rl"}):
        with pytest.raises(UserError, match=r"^field 'leap_eval': .* the protocol "
                                            r"'leap-eval', which protocols leaves out"):
            scenario.make_config(overrides={"leap_eval": str(tmp_path), **protocols})
    code = main(["run", "rps-match", "--preset", "quick", "--runs-dir", str(tmp_path / "runs"),
                 "--leap-eval", str(tmp_path / "missing")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "missing" in err


def test_roshambo_without_a_data_folder_is_a_user_error(monkeypatch, tmp_path):
    monkeypatch.delenv("HRI_DATA_DIR", raising=False)
    scenario = scenarios.get("rps-match")
    config = scenario.make_config(overrides={"emg_dataset": "roshambo"})
    with pytest.raises(UserError, match="data folder"):
        scenario.run(config, Recorder())


def test_cli_refuses_a_non_emg_baseline_in_one_line(capsys, tmp_path):
    code = main(["run", "rps-match", "--preset", "quick", "--runs-dir", str(tmp_path),
                 "--stages", "recognition", "--set", "emg_baseline=angle-knn"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "field 'emg_baseline': 'angle-knn' is not an sEMG classifier" in err


def _finger_pixels(rgb: np.ndarray) -> int:
    """Yellow finger pixels above the palm (the upper 40 % of the frame)."""
    top = rgb[: int(0.4 * len(rgb))].astype(int)
    return int(np.sum((top[..., 0] > 150) & (top[..., 1] > 110) & (top[..., 2] < 90)))


@pytest.mark.slow
@pytest.mark.parametrize("engine", ["mujoco", "pybullet"])
def test_uhand_shows_the_chosen_gesture(engine):
    with RobotHand(engine, size=120) as hand:
        pixels = {g: _finger_pixels(hand.show(g)) for g in ("rock", "scissors", "paper")}
    assert pixels["rock"] < pixels["scissors"] < pixels["paper"]


def test_hri_data_rps_writes_readable_real_formats(tmp_path, capsys):
    code = main(["data", "rps", "--subjects", "2", "--seconds", "0.6", "--seed", "1",
                 "--out", str(tmp_path)])
    assert code == 0
    for gesture in ("rock", "paper", "scissors"):
        frames = read_leap(tmp_path / "subject02" / f"{gesture}.leap.jsonl")
        myo = read_myo_csv(tmp_path / "subject02" / f"{gesture}.myo.csv")
        assert len(myo.emg) == 120 and 50 < len(frames) <= 69
    assert (tmp_path / "subjects.json").exists()
    windows = folder_windows(tmp_path, 2, KalmanSettings())  # the scenario's --recordings
    assert sorted(set(windows.y)) == ["paper", "rock", "scissors"]
    assert set(windows.subject) == {1, 2} and windows.X.shape[1] == 815
    with pytest.raises(UserError, match="need 3"):
        folder_windows(tmp_path, 3, KalmanSettings())
    assert main(["data", "rps", "--subjects", "0", "--out", str(tmp_path)]) == 2
    assert "--subjects must be at least 1" in capsys.readouterr().err
