"""The quick preset end to end (one run, shared: `conftest.quick_run`), lighting
invariance, the default model, and the `hri` commands."""

from __future__ import annotations

import json

import numpy as np
import pytest
from isl_runs import TINY

import scenarios
import scenarios.isl_act.model as model_module
from console.cli import main
from engines import make_engine
from performers.isl_gestures import gesture
from performers.isl_signer import SIGNER, make_performers, perform
from recognizers.isl_model import load_model
from robots import get_robot
from scenarios.config import build_config, config_to_dict
from scenarios.isl_act.config import PRESETS, IslActConfig
from scenarios.isl_act.data import histograms, set_motion, synthetic_set
from scenarios.isl_act.model import (
    default_model,
    default_model_config,
    default_model_folder,
    keep_default_model,
)
from sensors.video import write_video

pytestmark = pytest.mark.slow
FLOOR = 0.75  # held-out-performer accuracy the quick preset must reach (the paper: ~0.90)
TABLES = {"accuracy", "bins_18_vs_36", "flow_methods", "per_gesture", "confusion",
          "by_performer", "by_illumination", "demo"}


def test_quick_preset_reaches_the_floor_and_the_papers_patterns(quick_run):
    config, result, events = quick_run
    videos, classes = config.per_gesture * len(config.gestures), len(config.gestures)
    assert set(result.tables) == TABLES and set(result.figures) == {"feature_space",
                                                                     "patterns"}
    m = result.metrics
    for key in ("accuracy", "accuracy.18bins", "accuracy.36bins", "accuracy.1nn",
                "accuracy.illumination_held_out"):
        assert 0.0 <= m[key] <= 1.0, key
    assert m["accuracy"] >= FLOOR
    assert m["accuracy.illumination_held_out"] >= FLOOR
    assert m["accuracy.farneback"] > m["accuracy.block"]  # dense flow serves better
    assert m["accuracy.1nn"] >= FLOOR - 0.1  # the 1-NN is reported and works too
    confusion = result.tables["confusion"]
    assert len(confusion) == classes and sum(sum(v for k, v in row.items() if k != "true")
                                             for row in confusion) == videos
    assert {r["bins"] for r in result.tables["bins_18_vs_36"]} == {18, 36}
    assert {r["performer"] for r in result.tables["by_performer"]} == {"p0", "p1", "p2", "p3"}
    assert len(result.figures["feature_space"].series) == classes + 1  # + the means
    demo = result.tables["demo"]
    assert len(demo) == config.demo_videos
    assert any(k.startswith("demo0_1_hoap2_") for k in result.frames)
    assert events.progress_calls and "accuracy" in events.tables
    assert {r["classifier"] for r in result.tables["accuracy"]} == {"nearest-mean", "1nn"}
    assert set(result.tables["bins_18_vs_36"][0]) == {"bins", "nearest-mean", "1nn"}
    meta = json.loads(result.files["model/isl_model.json"])
    assert meta["classifier"] == "nearest-mean" and meta["config"] == config_to_dict(config)


def test_the_default_model_is_the_standard_presets():
    """`hri classify`'s default model is trained as `--preset standard` trains it (all 20
    gestures; the quick preset is a smoke run on the paper's 8); the protocols a run does
    do not change the model, nor where it is kept."""
    standard = scenarios.get("isl-act").make_config("standard")
    assert model_module.DEFAULT_MODEL_PRESET == "standard"
    assert default_model_config() == standard and len(standard.gestures) == 20
    fewer = scenarios.get("isl-act").make_config(
        "standard", overrides={"protocols": "held-out-performer,robot"})
    assert default_model_folder(fewer) == default_model_folder()


def test_a_run_of_the_default_config_keeps_its_model(quick_run, quick_model, capsys,
                                                     monkeypatch):
    """`hri classify` without `--model` uses the model the default model's preset trains
    (made `quick` here, as for the shared run): that run kept it, recorded with the config
    that trained it."""
    monkeypatch.setattr(model_module, "DEFAULT_MODEL_PRESET", "quick")
    config = quick_run[0]
    assert default_model_folder().is_dir()
    assert "kept as the default model of `hri classify`" in quick_run[2].logs
    model = default_model()
    run_model = load_model(quick_model)
    assert model.config == run_model.config == config_to_dict(config)
    np.testing.assert_array_equal(model.train_features, run_model.train_features)
    videos = synthetic_set(config.video_spec())
    index = int(np.flatnonzero(videos.labels == "go")[0])
    path = videos.folder / videos.entries[index].file
    assert main(["--json", "classify", "--video", str(path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["gesture"] == "go" and out["model"]["classifier"] == "nearest-mean"


def test_the_default_model_trains_on_first_use(isl_cache, monkeypatch):
    """With no model kept, the default preset's videos, features and classifier are
    trained and kept; a run of another config keeps nothing."""
    monkeypatch.setitem(PRESETS, "tiny", TINY)
    monkeypatch.setattr(model_module, "DEFAULT_MODEL_PRESET", "tiny")
    folder = default_model_folder()
    assert not folder.is_dir()
    model = default_model()
    assert folder.is_dir() and load_model(folder).config == model.config
    config = default_model_config()
    videos = synthetic_set(config.video_spec())
    X = histograms(set_motion(videos, config.features())[0], config.bins,
                   config.min_magnitude)
    np.testing.assert_array_equal(model.train_features, X)
    assert not keep_default_model(build_config(IslActConfig, PRESETS["quick"]), model)


def test_one_gesture_under_two_lights_is_one_class(quick_run, quick_model):
    """A newcomer's GO under a bright and a dim light, filmed as the training videos were
    (their frame size and rate), is GO both times."""
    config, model = quick_run[0], load_model(quick_model)
    newcomer = make_performers(5, seed=config.seed)[4]  # not among the quick set's four
    predictions = []
    with make_engine("mujoco") as engine:
        engine.load(get_robot(SIGNER))
        for light in ("bright", "dim"):
            video = perform(engine, gesture("go"), newcomer, light, np.random.default_rng(3),
                            config.width, config.height, config.fps)
            predictions.append(model.predict_video(video).gesture)
    assert predictions == ["go", "go"]


def test_hri_classify_with_a_model(quick_model, tmp_path, capsys):
    newcomer = make_performers(5, seed=0)[4]
    with make_engine("mujoco") as engine:
        engine.load(get_robot(SIGNER))
        video = perform(engine, gesture("go"), newcomer, "side",
                        np.random.default_rng(1), 640, 480, fps=8.0)
    path = tmp_path / "sign.avi"
    write_video(path, video, 8.0)
    assert main(["--json", "classify", "--video", str(path), "--model", str(quick_model)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["gesture"] == "go" and out["action"] == "walking"  # 640×480 → 240×180
    assert out["model"]["classifier"] == "nearest-mean" and out["model"]["bins"] == 18
    assert out["distance"] == min(out["distances"].values())
    (tmp_path / "bad.mp4").write_bytes(b"nothing")
    assert main(["classify", "--video", str(tmp_path / "bad.mp4"),
                 "--model", str(quick_model)]) == 2
    assert "bad.mp4" in capsys.readouterr().err
    assert main(["classify", "--video", str(path), "--model", str(tmp_path)]) == 2


def test_hri_act_saves_frames_and_motion(tmp_path, capsys):
    assert main(["act", "--gesture", "go", "--engine", "mujoco", "--out", str(tmp_path),
                 "--frames", "3"]) == 0
    assert "WALKING" in capsys.readouterr().out
    assert len(list((tmp_path / "frames").glob("*.png"))) == 3
    assert (tmp_path / "walking.csv").is_file() and (tmp_path / "walking.measured.csv").is_file()
    assert main(["act", "--gesture", "moonwalk", "--engine", "mujoco",
                 "--out", str(tmp_path)]) == 2


def test_hri_data_isl_video(isl_cache, tmp_path, capsys):
    assert main(["data", "isl-video", "--per-gesture", "1", "--performers", "1",
                 "--gestures", "go", "--width", "160", "--height", "120", "--fps", "6",
                 "--out", str(tmp_path)]) == 0
    assert (tmp_path / "manifest.csv").is_file() and list((tmp_path / "go").glob("*.mp4"))
    assert main(["data", "isl-video", "--gestures", "nope", "--out", str(tmp_path)]) == 2
    assert main(["data", "isl-video", "--fps", "0", "--out", str(tmp_path)]) == 2
    assert "fps: 0.0 is outside its range (> 0)" in capsys.readouterr().err
