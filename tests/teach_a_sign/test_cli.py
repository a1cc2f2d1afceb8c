"""`hri data glove`, `hri teach`, `hri recognize`, `hri perform` as a user runs them."""

from __future__ import annotations

import json
import sqlite3

import numpy as np
import pytest

from console.cli import main
from recognizers.triplet_cnn import TripletCNN
from scenarios.teach_a_sign.data import synthetic_demos


@pytest.fixture(scope="module")
def glove(tmp_path_factory):
    out = tmp_path_factory.mktemp("glove")
    assert main(["data", "glove", "--performers", "2", "--repeats", "1", "--seed", "0",
                 "--split", "--out", str(out)]) == 0
    demos = synthetic_demos(performers=2, repeats=1, seed=0)
    model = TripletCNN(width=4, max_epochs=5, learning_rate=0.05).fit(demos.images,
                                                                      demos.labels)
    model.save(out / "cnn.safetensors")
    return out


def _demo(glove, performer: str, sign: str):
    return next(p for p in sorted((glove / "demos").glob(f"{performer}_S1_*_{sign}.bvh")))


@pytest.fixture(scope="module")
def library(glove) -> str:
    """A library given a run's checkpoint, with two signs taught."""
    lib = str(glove / "signs.db")
    for sign in ("Hi", "Orange"):
        assert main(["teach", "--name", sign, "--demo", str(_demo(glove, "P01", sign)),
                     "--library", lib, "--model", str(glove / "cnn.safetensors"),
                     "--threshold", "0.02"] if sign == "Hi" else
                    ["teach", "--name", sign, "--demo", str(_demo(glove, "P01", sign)),
                     "--library", lib]) == 0
    return lib


def test_teach_recognise_round_trip_and_unknown(glove, library, capsys) -> None:
    lib = library
    capsys.readouterr()
    assert main(["--json", "recognize", "--demo", str(_demo(glove, "P01", "Orange")),
                 "--library", lib]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["sign"] == "Orange" and out["distance"] < 1e-3 and out["runner_up"] == "Hi"
    assert out["score"] == out["distance"]  # a run's checkpoint: no cohort, plain distances
    assert main(["--json", "recognize", "--demo", str(_demo(glove, "P02", "Black")),
                 "--library", lib]) == 0
    assert json.loads(capsys.readouterr().out)["sign"] == "unknown"
    assert main(["recognize", "--demo", str(_demo(glove, "P02", "Black")), "--library",
                 lib]) == 0
    assert "; distance > threshold 0.020)" in capsys.readouterr().out
    db = sqlite3.connect(lib)
    names = [r[0] for r in db.execute("SELECT name FROM signs")]
    assert sorted(names) == ["Hi", "Orange"]
    (spec,) = db.execute("SELECT value FROM meta WHERE key='embedder'").fetchone()
    assert json.loads(spec)["name"] == "triplet-cnn"  # what made the embeddings, on record


def test_user_mistakes_exit_2(glove, library, tmp_path, capsys) -> None:
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n")
    assert main(["teach", "--name", "x", "--demo", str(bad), "--library",
                 str(tmp_path / "l.db")]) == 2
    assert "bad.bvh" in capsys.readouterr().err
    auslan = tmp_path / "cold-1.tsd"
    auslan.write_text("\t".join(["0.1"] * 22) + "\n")
    assert main(["recognize", "--demo", str(auslan), "--library", library]) == 2
    assert "cold-1.tsd: an Auslan recording" in capsys.readouterr().err
    assert main(["recognize", "--demo", str(_demo(glove, "P01", "Hi")), "--library",
                 str(tmp_path / "none.db")]) == 2
    assert main(["perform", "--sign", "Nope", "--library", library,
                 "--out", str(tmp_path)]) == 2
    assert main(["teach", "--name", "x", "--demo", str(_demo(glove, "P01", "Hi")),
                 "--library", str(tmp_path / "new.db"), "--set", "embedder.width=0"]) == 2
    assert "embedder.width: 0 is outside its range" in capsys.readouterr().err


@pytest.mark.slow
def test_perform_saves_frames(library, tmp_path) -> None:
    out = tmp_path / "perf"
    assert main(["perform", "--sign", "Orange", "--library", library,
                 "--out", str(out), "--fps", "4", "--width", "160", "--height", "120"]) == 0
    frames = sorted((out / "frames").glob("*.png"))
    assert len(frames) >= 4
    rows = (out / "joints.csv").read_text().splitlines()
    assert rows[0].startswith("time,waist_yaw") and len(rows) > 10
    q = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    assert np.ptp(q[:, 1:], axis=0).max() > 0.3  # the arm really moved
