"""The real Auslan glove recordings through the same demonstration path."""

from __future__ import annotations

import json
import shutil
import sqlite3

import numpy as np
import pytest
from teach_runs import write_auslan_session

import scenarios
from common.errors import UserError
from console.cli import main
from recognizers.hand_track import track_from_auslan
from scenarios.events import Recorder
from scenarios.teach_a_sign.data import auslan_demos
from scenarios.teach_a_sign.protocol import baseline_distances
from scenarios.teach_a_sign.session import DemoSource, TeachConfig, recognise_sign
from sensors.auslan import load_auslan, read_tsd


@pytest.mark.data
def test_reads_every_session_and_renames_his_hers(data_dir) -> None:
    recs = load_auslan(data_dir, sessions=("tctodd1",))
    assert len(recs) == 285
    names = {r.sign for r in recs}
    assert "his_hers" in names and "her" not in names and len(names) == 95
    r = recs[0]
    assert r.right.position.shape[1] == 3 and r.right.bends.shape[1] == 5
    assert 45 <= len(r.right.position) <= 136
    track = track_from_auslan(r)
    assert track.series.shape == (len(r.right.position), 12)
    np.testing.assert_allclose(np.linalg.norm(track.quaternion, axis=1), 1, atol=1e-9)


@pytest.mark.data
def test_demonstrations_for_the_protocol(data_dir) -> None:
    demos = auslan_demos(str(data_dir), signs=("alive", "answer", "cost"))
    assert len(demos) == 27 and demos.images.shape == (27, 12, 50)
    assert set(demos.groups.tolist()) == {"tctodd1", "tctodd2", "tctodd3"}
    assert demos.arm_length is None


def test_malformed_tsd_names_file_and_line(tmp_path) -> None:
    good = "\t".join(["0.1"] * 22)
    path = tmp_path / "x-1.tsd"
    path.write_text(f"{good}\n{good}\n" + "\t".join(["0.1"] * 21) + "\n")
    with pytest.raises(UserError, match=r"x-1.tsd: line 3: expected 22 values, got 21"):
        read_tsd(path)
    path.write_text(f"{good}\n" + good.replace("0.1", "abc", 1) + "\n")
    with pytest.raises(UserError, match=r"line 2: 'abc' is not a number"):
        read_tsd(path)
    with pytest.raises(UserError, match="no Auslan session folders"):
        load_auslan(tmp_path)


def test_a_session_folder_without_recordings_is_named(tmp_path) -> None:
    (tmp_path / "auslan" / "tctodd1").mkdir(parents=True)
    (tmp_path / "auslan" / "tctodd1" / "README").write_text("nothing here")
    with pytest.raises(UserError, match=r"no Auslan recordings \(<sign>-<k>.tsd\) in .*tctodd1"):
        load_auslan(tmp_path)
    write_auslan_session(tmp_path / "auslan" / "tctodd2", ("cold",))
    with pytest.raises(UserError, match="of the signs asked"):
        load_auslan(tmp_path, signs=("hot",))


def test_too_few_signs_for_the_class_disjoint_folds_is_refused(tmp_path) -> None:
    """Every fold needs two signs it never trained on for its rounds: three signs cannot
    make two folds, four can."""
    write_auslan_session(tmp_path / "auslan" / "tctodd1", ("cold", "hot", "wet"))
    scenario = scenarios.get("teach-a-sign")
    config = scenario.make_config(None, overrides={
        "dataset": "auslan", "data_dir": str(tmp_path), "auslan_folds": "2"})
    with pytest.raises(UserError, match=r"Auslan: 3 sign\(s\); 2 class-disjoint folds need "
                                        r"at least 4"):
        scenario.execute(config, Recorder())


def _tiny_run(root, hand: str = "right"):
    """A tiny teach-a-sign run on four random-glove signs over two sessions, as
    `hri run` writes it (its checkpoint, config and metrics)."""
    for session in ("tctodd1", "tctodd2"):
        write_auslan_session(root / "auslan" / session, ("cold", "hot", "wet", "dry"), takes=3)
    assert main(["run", "teach-a-sign", "--runs-dir", str(root / "runs"), "--executor",
                 "serial", "--set", "dataset=auslan", "--set", f"data_dir={root}",
                 "--set", f"hand={hand}",
                 "--set", "auslan_folds=2", "--set", "rounds=20", "--set", "eval_repeats=1",
                 "--set", "episodes=1", "--set", "embedder.width=4", "--set",
                 "embedder.max_epochs=2", "--set", "frame_width=32", "--set",
                 "frame_height=24"]) == 0
    (run,) = (root / "runs").iterdir()
    return root, run


@pytest.fixture(scope="module")
def auslan_run(tmp_path_factory):
    return _tiny_run(tmp_path_factory.mktemp("auslan"))


def test_both_gloves_are_read_recognised_together_and_kept_by_the_library(
        tmp_path, capsys) -> None:
    """`hand=both`: two signs whose right hands are the same take apart only by the left
    glove; a run on both gloves keeps both palm references, and a library made from it
    reads both gloves of a new file. The baselines read the imitated (right) glove only."""
    from scenarios.teach_a_sign.data import OTHER_REFERENCE_METRIC, REFERENCE_METRIC

    write_auslan_session(tmp_path / "auslan" / "tctodd1", ("cold",), takes=1)
    cold = (tmp_path / "auslan" / "tctodd1" / "cold-1.tsd").read_text().splitlines()
    hot = []
    for line in cold:
        values = line.split("\t")  # left hand first (11 numbers), then the right
        hot.append("\t".join([f"{1 - float(v):.4f}" for v in values[:11]] + values[11:]))
    (tmp_path / "auslan" / "tctodd1" / "hot-1.tsd").write_text("\n".join(hot) + "\n")
    right = auslan_demos(str(tmp_path))
    both = auslan_demos(str(tmp_path), hand="both")
    assert right.images.shape == (2, 12, 50) and both.images.shape == (2, 24, 50)
    np.testing.assert_array_equal(right.images[0], right.images[1])  # one right hand
    assert not np.allclose(both.images[0], both.images[1])  # the left tells them apart
    np.testing.assert_array_equal(both.images[:, :12], right.images)
    assert {f"{REFERENCE_METRIC}.w", f"{OTHER_REFERENCE_METRIC}.w"} <= set(both.stats)
    assert len(both.positions[0][0]) == 12  # the robot imitates the right hand
    for name, dist in baseline_distances(both, ["dtw-1nn", "raw-1nn"], 1).items():
        assert dist[0, 1] == pytest.approx(0, abs=1e-5), name  # they read the right glove
    root, run = _tiny_run(tmp_path / "run", hand="both")
    lib, demo = tmp_path / "both.db", root / "auslan" / "tctodd1" / "cold-1.tsd"
    assert _teach(lib, demo, run / "models" / "cnn.safetensors") == 0
    reading = json.loads(dict(sqlite3.connect(lib).execute("SELECT key, value FROM meta")
                              )["reading"])
    metrics = json.loads((run / "results.json").read_text())["metrics"]
    assert reading["hand"] == "both" and reading["reference"] == [
        metrics[f"{name}.{a}"] for name in (REFERENCE_METRIC, OTHER_REFERENCE_METRIC)
        for a in "xyzw"]
    capsys.readouterr()
    assert main(["--json", "recognize", "--demo", str(demo), "--library", str(lib)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["sign"] == "cold" and out["distance"] < 1e-4


def _teach(lib, demo, model=None) -> int:
    return main(["teach", "--name", "cold", "--demo", str(demo), "--library", str(lib)]
                + (["--model", str(model)] if model else []))


def test_a_library_from_an_auslan_run_reads_tsd_files_as_the_run_did(auslan_run, tmp_path,
                                                                      capsys) -> None:
    root, run = auslan_run
    metrics = json.loads((run / "results.json").read_text())["metrics"]
    lib, demo = tmp_path / "auslan.db", root / "auslan" / "tctodd1" / "cold-1.tsd"
    assert _teach(lib, demo, run / "models" / "cnn.safetensors") == 0  # no --threshold
    db = sqlite3.connect(lib)
    meta = dict(db.execute("SELECT key, value FROM meta"))
    reading = json.loads(meta["reading"])
    assert reading["glove"] == "auslan" and reading["hand"] == "right"
    assert reading["reference"] == [metrics[f"auslan.palm_reference.{a}"] for a in "xyzw"]
    # the open set the run's episodes cut with: its cohort (kept beside the checkpoint)
    # and the threshold on S-norm scores against it
    assert float(meta["threshold"]) == metrics["open_set.normalised_threshold"]
    cohort = np.load(run / "models" / "cnn.cohort.npy")
    assert np.frombuffer(meta["cohort"], np.float32).tolist() == cohort.ravel().tolist()
    assert int(meta["cohort_top_k"]) == metrics["open_set.cohort_top_k"]
    assert json.loads(meta["embedder"])["width"] == 4  # the run's spec, not a preset's
    capsys.readouterr()
    assert main(["--json", "recognize", "--demo", str(demo), "--library", str(lib)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["sign"] == "cold" and out["distance"] < 1e-4
    # the other glove's file is refused by name, and nothing stored is touched
    bvh = tmp_path / "take.bvh"
    bvh.write_text("HIERARCHY\n")
    assert main(["recognize", "--demo", str(bvh), "--library", str(lib)]) == 2
    assert "take.bvh: not an Auslan recording (.tsd)" in capsys.readouterr().err
    assert [r[0] for r in sqlite3.connect(lib).execute("SELECT name FROM signs")] == ["cold"]


def test_a_run_a_library_cannot_read_as_it_did_is_refused(auslan_run, tmp_path,
                                                          capsys) -> None:
    root, run = auslan_run
    demo = root / "auslan" / "tctodd1" / "cold-1.tsd"
    copy = tmp_path / run.name
    shutil.copytree(run, copy)
    results = json.loads((copy / "results.json").read_text())
    results["config"]["velocity"] = True
    (copy / "results.json").write_text(json.dumps(results))
    assert _teach(tmp_path / "v.db", demo, copy / "models" / "cnn.safetensors") == 2
    assert "changed by velocity = True" in capsys.readouterr().err
    results["config"]["velocity"] = False
    results["metrics"] = {k: v for k, v in results["metrics"].items()
                          if not k.startswith("auslan.palm_reference")}
    (copy / "results.json").write_text(json.dumps(results))
    assert _teach(tmp_path / "r.db", demo, copy / "models" / "cnn.safetensors") == 2
    assert "no auslan.palm_reference.x … .w metrics" in capsys.readouterr().err
    results["metrics"] = json.loads((run / "results.json").read_text())["metrics"]
    (copy / "results.json").write_text(json.dumps(results))
    (copy / "models" / "cnn.cohort.npy").unlink()  # a checkpoint the run kept no open set for
    assert _teach(tmp_path / "t.db", demo, copy / "models" / "cnn.safetensors") == 2
    assert "give --threshold" in capsys.readouterr().err
    (copy / "models" / "cnn.cohort.npy").write_bytes(b"not numpy")
    assert _teach(tmp_path / "c.db", demo, copy / "models" / "cnn.safetensors") == 2
    assert "cnn.cohort.npy: not a cohort of embeddings" in capsys.readouterr().err
    (copy / "results.json").write_text("{")
    assert _teach(tmp_path / "j.db", demo, copy / "models" / "cnn.safetensors") == 2
    assert "results.json: not a run's results.json" in capsys.readouterr().err
    assert not any(tmp_path.glob("*.db"))  # refused before any library was made


def test_the_teach_screen_reads_files_as_its_library_does(auslan_run, tmp_path) -> None:
    """The TUI's Teach session: an Auslan library takes `.tsd` paths and refuses a
    synthetic performer (who signs with the Neuron glove) by name."""
    root, run = auslan_run
    lib = tmp_path / "auslan.db"
    assert _teach(lib, root / "auslan" / "tctodd1" / "cold-1.tsd",
                  run / "models" / "cnn.safetensors") == 0
    config = TeachConfig(library=str(lib))
    sign, why = recognise_sign(config, DemoSource(path=str(root / "auslan" / "tctodd1" /
                                                           "cold-1.tsd")))
    assert sign == "cold" and "distance 0.000" in why
    with pytest.raises(UserError, match="synthetic performers sign with the Neuron glove, "
                                        r"and this library's embedder reads Auslan"):
        recognise_sign(config, DemoSource(sign="Blue"))


def test_a_library_with_a_damaged_reading_is_named(auslan_run, tmp_path, capsys) -> None:
    root, run = auslan_run
    lib, demo = tmp_path / "auslan.db", root / "auslan" / "tctodd1" / "cold-1.tsd"
    assert _teach(lib, demo, run / "models" / "cnn.safetensors") == 0
    with sqlite3.connect(lib) as db:
        db.execute("UPDATE meta SET value='{\"glove\": ' WHERE key='reading'")
    capsys.readouterr()
    assert main(["recognize", "--demo", str(demo), "--library", str(lib)]) == 2
    assert "auslan.db: its record of how files are read is damaged" in capsys.readouterr().err
