"""teach-a-sign end to end: every protocol on a tiny budget (the shared `micro` runs of
`conftest.py`), Auslan, and the config's fields (the presets' runs:
`test_teach_presets.py`)."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

import numpy as np
import pytest
from teach_runs import MICRO, run_scenario, tables_of

import scenarios
from common.errors import UserError
from console.cli import main
from console.rundir import write_run
from scenarios.teach_a_sign import embedder as embedder_module
from scenarios.teach_a_sign.data import synthetic_demos
from scenarios.teach_a_sign.embedder import load_checkpoint
from scenarios.teach_a_sign.protocol import NWAYS
from scenarios.teach_a_sign.unseen import vocabulary_split

RECOGNIZERS = ("cnn", "dtw", "raw")  # the default embedder and baselines, as labelled
@pytest.mark.slow
def test_every_protocol_reports_its_tables_and_metrics(micro) -> None:
    first, events = micro.result, micro.events
    for rec in RECOGNIZERS:
        for group in ("test", "train"):
            for n in NWAYS:
                assert 0.0 <= first.metrics[f"{rec}.{group}.{n}way"] <= 1.0
        for n in NWAYS:
            assert f"strict.{rec}.{n}way" in first.metrics
            assert f"performer.{rec}.{n}way" in first.metrics
            assert 0.0 <= first.metrics[f"strict_unseen.{rec}.{n}way"] <= 1.0
            assert 0.0 <= first.metrics[f"strict_unseen_performer.{rec}.{n}way"] <= 1.0
    assert {"segmentation.precision", "segmentation.recall"} <= set(first.metrics)
    # every synthetic protocol (cross-session is Auslan's: off, and said so)
    assert set(first.tables) == tables_of("loco", "strict", "performer", "strict-unseen",
                                        "episodes", "bound")
    assert any("protocol cross-session is off: the synthetic performers record no "
               "sessions" in line for line in events.logs)
    table1 = first.tables["table1"]
    assert [(r["recognizer"], r["group"]) for r in table1] == [
        (rec, g) for rec in RECOGNIZERS for g in ("Test", "Train")]
    assert set(table1[0]) == {"recognizer", "group", "16-way", "12-way", "8-way", "4-way"}
    assert "±" in table1[0]["4-way"]
    assert len(first.tables["table2"]) == 2 * 2 * 3  # folds × repeats × recognizers
    assert "learning_curves" in first.figures and events.progress_calls
    assert first.config.dataset == "synthetic"
    assert [r["group"] for r in first.tables["strict_unseen"]][:2] == ["Test", "Performer"]
    # the episodes ran on the strict-unseen network (it was trained): its open set kept
    assert "models/cnn_strict_unseen.cohort.npy" in first.files
    assert {"episodes.recognised", "open_set.normalised_threshold"} <= set(first.metrics)


@pytest.mark.slow
def test_a_pool_of_two_gives_the_serial_runs_numbers(micro, micro_local) -> None:
    assert micro.result.metrics == micro_local.result.metrics
    assert micro.result.tables == micro_local.result.tables


@pytest.mark.slow
def test_the_runs_networks_are_kept_and_teach_a_library(micro, tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("HRI_CACHE_DIR", str(micro.cache))
    first, events = micro.result, micro.events
    # the run's checkpoints carry their hyper-parameters (width 4 here, not the default
    # 32), so a new library can be taught from them as docs/teach-a-sign.md says
    run = write_run(first, tmp_path / "runs")
    for name, positives in (("cnn", (1, 0.2)), ("cnn_strict_unseen", (0, 0.3))):
        params = load_checkpoint(run / "models" / f"{name}.safetensors").get_params()
        assert params["width"] == 4
        # the pseudo-signs train with far positives, the paper-sign folds draw at random
        assert (params["positive_pool"], params["margin"]) == positives
    assert main(["data", "glove", "--performers", "1", "--repeats", "1", "--split",
                 "--out", str(tmp_path / "glove")]) == 0
    demo = next((tmp_path / "glove" / "demos").glob("P01_S1_*_Hi.bvh"))
    assert main(["teach", "--name", "Hi", "--demo", str(demo), "--library",
                 str(tmp_path / "signs.db"), "--model", str(run / "models" / "cnn.safetensors"),
                 "--threshold", "0.5"]) == 0
    # the run drew its vocabulary as the default embedder's training does, so its
    # strict-unseen network is kept as that embedder: the same weights and open set a
    # training of its own gives, loaded without training again
    assert "kept as the embedder `hri teach` gives" in " ".join(events.logs)
    spec, images = first.config.embedder, synthetic_demos(2, 1, seed=1).images[:5]
    fresh, fresh_set = embedder_module.train_embedder(spec, 0, 3, MICRO["vocabulary"])
    monkeypatch.setattr(embedder_module, "train_embedder", _no_training)
    kept, kept_set = embedder_module.cached_embedder(spec, 0, 3, MICRO["vocabulary"])
    np.testing.assert_array_equal(kept.transform(images), fresh.transform(images))
    assert kept_set.threshold == fresh_set.threshold
    np.testing.assert_array_equal(kept_set.cohort.cohort, fresh_set.cohort.cohort)
    # a run that draws it otherwise (velocity in place of position) keeps nothing
    vocabulary = vocabulary_split(MICRO["vocabulary"], 3, 1, 0, 0.2, velocity=True)
    assert not embedder_module.keep_run_embedder(replace(first.config, velocity=True), kept,
                                                 vocabulary)


def _no_training(*_, **__):
    raise AssertionError("trained again instead of loading the cache")


@pytest.mark.slow
def test_the_bound_scores_every_episode_query_with_the_network_that_never_saw_its_person(
        micro) -> None:
    result = micro.result  # every protocol, `episode_bound = true`
    m = result.metrics
    for key in ("recognised", "unknown_rejected", "best_cut.recognised"):
        assert 0.0 <= m[f"episodes.bound.{key}"] <= 1.0
    # the same queries as the episodes, each once: (sign, teacher, shown by)
    asked = [(r["taught"], r["teacher"], r["shown_by"]) for r in result.tables["episodes"]]
    bound = [(r["taught"], r["teacher"], r["shown_by"])
             for r in result.tables["episodes_bound"]]
    assert Counter(bound) == Counter(asked)


@pytest.mark.slow
@pytest.mark.data
def test_auslan_runs_the_same_protocol(data_dir) -> None:
    result, events = run_scenario(None, dataset="auslan", data_dir=str(data_dir),
                                  auslan_signs=12, auslan_folds=2, rounds=100,
                                  eval_repeats=1, width=4, max_epochs=5, learning_rate=0.05,
                                  episodes=0, dtw_step=4)
    assert result.config.dataset == "auslan"
    assert 0.25 < result.metrics["cnn.test.4way"] <= 1.0
    assert "strict.cnn.4way" not in result.metrics  # Auslan folds are already class-disjoint
    # taught on one day (session), recognised on another
    for rec in RECOGNIZERS:
        assert 0.25 < result.metrics[f"cross_session.{rec}.4way"] <= 1.0
    assert [r["group"] for r in result.tables["cross_session"]] == ["Cross-session"] * 3
    assert "strict_unseen.cnn.4way" not in result.metrics  # pseudo-signs are synthetic
    # the default list: the synthetic-only protocols are off on Auslan, and said so
    assert set(result.tables) == tables_of("loco", "cross-session")
    off = [line for line in events.logs if line.startswith("protocol ")]
    assert [line.split()[1] for line in off] == ["strict", "performer", "strict-unseen",
                                                 "episodes", "bound"]


@pytest.mark.slow
@pytest.mark.data
def test_one_auslan_session_runs_without_cross_session_rounds(data_dir, tmp_path) -> None:
    """A folder with one day of recordings: leave-one-class-out runs, and what needs two
    sessions (cross-session rounds, another session showing a taught sign) is left out
    and said, not reported as 0 or NaN."""
    (tmp_path / "auslan").mkdir()
    (tmp_path / "auslan" / "tctodd2").symlink_to(data_dir / "auslan" / "tctodd2")
    result, events = run_scenario(None, dataset="auslan", data_dir=str(tmp_path),
                                  auslan_signs=12, auslan_folds=2, rounds=100,
                                  eval_repeats=1, width=4, max_epochs=5, learning_rate=0.05,
                                  episodes=2, dtw_step=4)
    m = result.metrics
    assert 0.25 < m["cnn.test.4way"] <= 1.0
    assert not [k for k in m if k.startswith("cross_session.")]
    assert "cross_session" not in result.tables
    assert any("one session (tctodd2): no cross-session rounds" in line
               for line in events.logs)
    assert "episodes.recognised" not in m and "episodes.best_cut.recognised" not in m
    assert 0.0 <= m["episodes.unknown_rejected"] <= 1.0  # the untaught signs are asked
    assert all(np.isfinite(v) for v in m.values())


@pytest.mark.slow
def test_quick_preset_with_the_raw_image_embedder() -> None:
    """`--set embedder=raw-1nn`: the raw 1-NN is the embedder, scored once, under "raw"."""
    result, _ = run_scenario("quick", embedder="raw-1nn", folds=2, strict_folds=0,
                             performer_folds=0, rounds=50, eval_repeats=1, episodes=1,
                             vocabulary=0)
    assert {r["recognizer"] for r in result.tables["table1"]} == {"raw", "dtw"}
    assert "cnn.test.4way" not in result.metrics and "raw.test.4way" in result.metrics
    assert "episodes.recognised" in result.metrics


def test_embedder_and_its_parameters_are_chosen_by_name() -> None:
    scenario = scenarios.get("teach-a-sign")
    config = scenario.make_config("quick", overrides={"embedder.batch_size": "64"})
    assert config.embedder.name == "triplet-cnn"
    built = config.embedder.build(seed=config.seed)
    assert (built.batch_size, built.width, built.learning_rate) == (64, 8, 0.05)
    # the flat names of earlier versions still reach the embedder
    assert scenario.make_config("quick", overrides={"learning_rate": "0.01"}
                                ).embedder.build().learning_rate == 0.01
    raw = scenario.make_config("quick", overrides={"embedder": "raw-1nn"})
    assert raw.embedder.name == "raw-1nn" and raw.embedder.params == ()  # CNN params dropped


@pytest.mark.parametrize(("overrides", "message"), [
    ({"embedder.batch_size": "0"}, r"embedder\.batch_size: 0 is outside its range \(≥ 1\)"),
    ({"learning_rate": "-1"}, r"embedder\.learning_rate: -1\.0 is outside its range"),
    ({"embedder": "svm"}, r"field 'embedder': unknown recognizer 'svm' \(choices: .*raw-1nn"),
    ({"embedder.dropout": "0.5"}, r"embedder\.dropout: unknown parameter of TripletCNN"),
    ({"embedder": "dtw-1nn"}, r"'dtw-1nn' has no transform"),
    ({"embedder.precision": "fp8"}, r"embedder\.precision: 'fp8' is not one of auto, float32"),
    ({"folds": "0"}, r"field 'folds': 0 is outside its range \(≥ 1\)"),
    ({"bad_rate": "1.5"}, r"field 'bad_rate': 1\.5 is outside its range \(\[0, 1\]\)"),
    ({"engine": "ode"}, r"field 'engine': 'ode' is not one of mujoco, pybullet"),
    ({"baselines": "dtw-1nn,svm"}, r"field 'baselines': 'svm' is not one of"),
    ({"protocols": "loco,nosuch"}, r"field 'protocols': 'nosuch' is not one of .*loco"),
])
def test_bad_values_are_refused_with_the_field_named(overrides, message) -> None:
    with pytest.raises(UserError, match=message):
        scenarios.get("teach-a-sign").make_config("quick", overrides=overrides)
