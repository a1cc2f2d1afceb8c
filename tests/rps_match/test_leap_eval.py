"""`--leap-eval DIR`: labelled Leap recordings scored by the run's vision recognizer."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from sklearn.dummy import DummyClassifier
from sklearn.neighbors import KNeighborsClassifier
from test_rps_sensors import clamp_frame

from common.errors import UserError
from performers.rps import GESTURES, make_subject, make_subjects, perform
from recognizers.angle_knn import AngleKNN
from recognizers.fusion_ensemble import FusionEnsemble
from recognizers.rps_windows import KalmanSettings
from scenarios.events import Recorder
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig
from scenarios.rps_match.leap_eval import leap_eval_stage, read_leap_eval
from scenarios.rps_match.recognition import subject_windows
from sensors.leap import INTERACTION_BOX, write_leap


@pytest.fixture(scope="module")
def ensemble():
    """The vision member trained as a run trains it (5 synthetic subjects); the EMG
    member is a stand-in, leap_eval never asks it."""
    rng = np.random.default_rng(0)
    train = subject_windows(make_subjects(5, rng), 6.0, KalmanSettings(), rng)
    return FusionEnsemble(emg=DummyClassifier()).fit(train.X, train.y)


def _folder(tmp_path, rng):
    """New people, one per gesture, through the real writer, plus one who keeps losing
    their hand (frames without a usable hand)."""
    people = make_subjects(8, rng)[5:]
    for gesture, person in zip(GESTURES, people, strict=True):
        write_leap(tmp_path / gesture / f"p{person.id}.jsonl",
                   perform(person, gesture, 2.5, rng).leap)
    shaky = make_subject(9, rng, occlusion=3.0)
    write_leap(tmp_path / "rock" / "shaky.jsonl", perform(shaky, "rock", 2.5, rng).leap)
    return tmp_path


def _run(evalset, ensemble):
    result, events = Result("rps-match", None), Recorder()
    leap_eval_stage(evalset, ensemble, RPSMatchConfig(), events, result)
    return result, events


def test_scores_a_labelled_folder_written_by_our_performers(tmp_path, ensemble):
    evalset = read_leap_eval(str(_folder(tmp_path, np.random.default_rng(1))))
    result, events = _run(evalset, ensemble)
    rows = result.tables["leap_eval"]
    assert events.tables["leap_eval"] == rows
    assert [r["file"] for r in rows] == ["paper/p7.jsonl", "rock/p6.jsonl",
                                         "rock/shaky.jsonl", "scissors/p8.jsonl"]
    assert all(r["windows"] > 0 and r["label"] == r["file"].split("/")[0] for r in rows)
    shaky = next(r for r in rows if r["file"] == "rock/shaky.jsonl")
    assert shaky["frames_skipped"] > 0  # lost-hand frames: skipped and counted
    assert all(r["frames_skipped"] == 0 for r in rows if r is not shaky)
    m = result.metrics
    assert m["leap_eval.accuracy"] >= 0.9 and m["leap_eval.file_accuracy"] == 1.0
    assert {f"leap_eval.{g}.accuracy" for g in GESTURES} <= set(m)
    windows = np.array([r["windows"] for r in rows])
    right = np.array([r["accuracy"] for r in rows]) * windows
    assert m["leap_eval.accuracy"] == pytest.approx(right.sum() / windows.sum(), abs=1e-3)
    _, none = _run(None, ensemble)
    assert not none.tables  # no folder, no stage


def test_a_file_without_usable_hands_is_counted_not_scored(tmp_path, ensemble):
    rng = np.random.default_rng(2)
    person = make_subject(1, rng)
    write_leap(tmp_path / "paper" / "ok.jsonl", perform(person, "paper", 3.0, rng).leap)
    gone = [f for f in perform(person, "rock", 3.0, rng).leap]
    write_leap(tmp_path / "rock" / "gone.jsonl", [type(f)(f.id, f.timestamp) for f in gone])
    result, _ = _run(read_leap_eval(str(tmp_path)), ensemble)
    row = next(r for r in result.tables["leap_eval"] if r["file"] == "rock/gone.jsonl")
    assert row["frames_skipped"] == row["frames"] and row["windows"] == 0
    assert row["accuracy"] is None and row["correct"] is None
    assert result.metrics["leap_eval.file_accuracy"] == 1.0  # the scored file alone
    assert "leap_eval.rock.accuracy" not in result.metrics


def test_windows_clamped_at_the_box_are_scored_with_their_angles_missing(tmp_path, ensemble):
    # a recorder that clamps to the real box cuts off most fingertips of an open hand
    rng = np.random.default_rng(3)
    person = make_subject(1, rng)
    write_leap(tmp_path / "free" / "p.jsonl", perform(person, "paper", 3.0, rng).leap)
    lines = (tmp_path / "free" / "p.jsonl").read_text().splitlines()
    folder = tmp_path / "eval"
    (folder / "paper").mkdir(parents=True)
    (folder / "paper" / "clamped.jsonl").write_text("\n".join(
        [lines[0]] + [json.dumps(clamp_frame(json.loads(x), INTERACTION_BOX))
                      for x in lines[1:]]) + "\n")
    evalset = read_leap_eval(str(folder))
    result, events = _run(evalset, ensemble)
    (row,) = result.tables["leap_eval"]
    assert row["windows_partial"] > row["windows"] / 2 and row["windows_unscored"] == 0
    assert row["accuracy"] >= 0.9 and row["correct"]
    # a vision member that cannot fill angles leaves those windows unscored, counted
    angles, y = ensemble.vision_.example_data()
    plain = ensemble.assemble(KNeighborsClassifier().fit(angles, y), ensemble.emg_)
    result, _ = _run(evalset, plain)
    (row,) = result.tables["leap_eval"]
    assert row["windows_partial"] == 0 and row["windows_unscored"] > 0
    assert any("with angles missing" in line for line in events.logs)


def _one_line(exc: pytest.ExceptionInfo) -> str:
    message = str(exc.value)
    assert "\n" not in message
    return message


def test_bad_folders_and_files_fail_in_one_line(tmp_path):
    assert read_leap_eval("") is None
    with pytest.raises(UserError, match="not a folder") as exc:
        read_leap_eval(str(tmp_path / "missing"))
    _one_line(exc)
    (tmp_path / "rock").mkdir()
    with pytest.raises(UserError, match=r"no \*\.jsonl recordings"):
        read_leap_eval(str(tmp_path))
    (tmp_path / "lizard").mkdir()
    with pytest.raises(UserError, match="unknown gesture folder 'lizard'") as exc:
        read_leap_eval(str(tmp_path))
    _one_line(exc)
    (tmp_path / "lizard").rmdir()
    (tmp_path / "rock" / "bad.jsonl").write_text(json.dumps({"version": 6}) + "\n{oops\n")
    with pytest.raises(UserError, match=r"bad.jsonl:2: not valid JSON") as exc:
        read_leap_eval(str(tmp_path))
    _one_line(exc)
    (tmp_path / "rock" / "bad.jsonl").unlink()
    (tmp_path / "rock" / "dir.jsonl").mkdir()
    with pytest.raises(UserError, match=r"dir\.jsonl: cannot be read") as exc:
        read_leap_eval(str(tmp_path))
    _one_line(exc)
    (tmp_path / "rock" / "dir.jsonl").rmdir()
    (tmp_path / "loose.jsonl").write_text("")
    with pytest.raises(UserError, match="must sit in the folder of its gesture"):
        read_leap_eval(str(tmp_path))


def test_knn_compares_windows_with_missing_angles_on_the_angles_they_have():
    X, y = AngleKNN.example_data(seed=1)
    knn = AngleKNN().fit(X, y)
    partial = X.copy()
    partial[:, 5:] = np.nan  # only the thumb's and the index's angles are left
    seen = copy.copy(knn).set_params(impute_missing=True, missing="seen")
    assert np.mean(seen.predict(partial) == y) == 1.0
    assert np.mean(seen.predict(X) == y) == 1.0  # complete windows: the plain k-NN
    with pytest.raises(UserError, match="NaN"):
        knn.predict(partial)
    with pytest.raises(UserError, match=r"AngleKNN\.missing: must be one of mean, seen"):
        AngleKNN(missing="median").fit(X, y)
