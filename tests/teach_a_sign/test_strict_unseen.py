"""Strict-unseen: trained on pseudo-signs only, one-shot on the 16 paper signs."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

import scenarios.teach_a_sign.embedder as embedder_module
from common.errors import UserError
from executors import Execution, map_jobs
from recognizers.metrics import cosine_distances
from scenarios.components import Component
from scenarios.teach_a_sign.data import synthetic_demos
from scenarios.teach_a_sign.embedder import cached_embedder, preset_embedder
from scenarios.teach_a_sign.protocol import baseline_distances, summary, train_fold
from scenarios.teach_a_sign.unseen import (
    FAR_POSITIVES,
    PROTOCOL,
    open_set_threshold,
    score_strict_unseen,
    unseen_job,
    vocabulary_embedder,
    vocabulary_split,
)

torch.set_num_threads(1)


@pytest.mark.slow
def test_cnn_beats_both_baselines_on_signs_it_never_trained_on() -> None:
    demos = synthetic_demos(performers=4, repeats=2, seed=0)
    vocabulary = vocabulary_split(100, 4, 1, seed=0, fraction=0.2, signers=8)
    # the run's 4 people and 4 more sign the pseudo-signs
    assert sorted(set(vocabulary.demos.groups.tolist())) == [f"P{k:02d}" for k in range(1, 9)]
    trained = set(vocabulary.demos.labels[vocabulary.train].tolist())
    assert not trained & set(demos.classes)  # no paper sign in training
    assert not trained & set(vocabulary.demos.labels[vocabulary.val].tolist())
    baselines = baseline_distances(demos, ["dtw-1nn", "raw-1nn"], 3)
    both = (True, False)  # the preset's net input, then the plain image
    # the standard preset's network for 15 of its 40 epochs: enough for the pattern
    jobs = [unseen_job(vocabulary, preset_embedder().build(seed=0).set_params(
        derivatives=derivatives, max_epochs=15)) for derivatives in both]
    with Execution("local", workers=2).make() as executor:  # the two trainings side by side
        models = map_jobs(executor, train_fold, jobs)
    stats = {derivatives: summary(score_strict_unseen(
        model, demos, baselines, "cnn", (4, 16), 300, 1, 0).rows, PROTOCOL)
        for derivatives, model in zip(both, models, strict=True)}
    for group in ("test", "performer"):  # any pair; taught by one, shown by another
        for n in (4, 16):
            cnn = stats[True][("cnn", group, n)][0]
            assert cnn > stats[True][("dtw", group, n)][0] + 0.02, (group, n)
            assert cnn > stats[True][("raw", group, n)][0] + 0.02, (group, n)
        # the rows' rates of change are what tells the unseen signs apart (seed 0: 16-way
        # 0.80 vs 0.74 any pair, 0.85 vs 0.76 by performer)
        assert cnn > stats[False][("cnn", group, 16)][0] + 0.03, group


def test_default_embedder_is_trained_once_then_loaded_from_the_cache(tmp_path,
                                                                     monkeypatch) -> None:
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path))
    spec = Component("recognizer", "triplet-cnn", (("width", 4), ("max_epochs", 2),
                                                   ("learning_rate", 0.05)))
    model, open_set = cached_embedder(spec, seed=0, performers=2, vocabulary=12, signers=2)
    stored = sorted(p.name for p in (tmp_path / "teach-a-sign").iterdir())
    assert [p.split(".", 1)[1] for p in stored] == ["cohort.npy", "json", "safetensors"]

    def no_training(*_, **__):
        raise AssertionError("trained again instead of loading the cache")

    monkeypatch.setattr(embedder_module, "train_embedder", no_training)
    again, same = cached_embedder(spec, seed=0, performers=2, vocabulary=12, signers=2)
    images = synthetic_demos(performers=2, repeats=1, seed=1).images[:5]
    np.testing.assert_allclose(again.transform(images), model.transform(images), atol=1e-6)
    assert same.threshold == open_set.threshold and np.isfinite(same.threshold)
    # the cohort: embeddings of the pseudo-signs it trained on, kept and loaded as they were
    np.testing.assert_array_equal(same.cohort.cohort, open_set.cohort.cohort)
    assert same.cohort.top_k == open_set.cohort.top_k
    assert same.cohort.dim == model.embedding_dim


class _Identity:
    """A toy embedder: the state image's first two numbers are its embedding."""

    def transform(self, X: np.ndarray) -> np.ndarray:
        return np.asarray(X)[:, :2]


def _circle(signs: int, people: int = 4, spread: float = 0.05, seed: int = 0):
    rng = np.random.default_rng(seed)
    angles = np.arange(signs) * 0.7
    labels = np.repeat(np.arange(signs).astype(str), people)
    points = np.stack([np.cos(angles), np.sin(angles)], 1)[labels.astype(int)]
    groups = np.tile([f"P{k}" for k in range(people)], signs)
    return points + rng.normal(0, spread, points.shape), labels, groups


def test_open_set_threshold_lets_through_the_stated_share_of_one_shot_matches() -> None:
    points, labels, groups = _circle(8)
    threshold = open_set_threshold(_Identity(), points, labels, groups, recall=0.9)
    dist = cosine_distances(points)
    cross = (labels[:, None] == labels[None]) & (groups[:, None] != groups[None])
    assert np.mean(dist[cross] <= threshold) == pytest.approx(0.9, abs=0.02)
    # a rule of the known side only: a library of 3 of the signs or all 8 — the same cut,
    # and so the same recall of a taught sign whatever else the library holds
    few = np.isin(labels, ["0", "3", "6"])
    assert open_set_threshold(_Identity(), points[few], labels[few], groups[few],
                              recall=0.9) == pytest.approx(threshold, abs=0.01)
    # one person only: any two demonstrations of a sign count
    alone = open_set_threshold(_Identity(), points, labels, None, recall=0.9)
    assert 0.0 < alone < 1 - np.cos(0.7)


def test_the_episodes_cut_lets_the_asked_share_of_other_peoples_takes_through() -> None:
    """`open_set_recall` is the share of another person's takes of a sign the episodes'
    cut lets through, on the calibration signs: a higher one cuts looser, on plain
    distances and on S-norm scores alike."""
    from scenarios.teach_a_sign.data import Demos
    from scenarios.teach_a_sign.episodes import _open_sets

    points, labels, groups = _circle(8)
    calibration = Demos(labels, groups, points, [], 100.0)
    cohort = np.random.default_rng(1).normal(0, 1, (40, 2))
    cross = (labels[:, None] == labels[None]) & (groups[:, None] != groups[None])
    cuts = {}
    for recall in (0.6, 0.95):
        plain, normed = _open_sets(_Identity(), calibration, None, calibration, cohort, 0,
                                   recall)
        assert np.mean(cosine_distances(points)[cross] <= plain.threshold) == \
            pytest.approx(recall, abs=0.02)
        assert normed.cohort is not None and normed is not plain
        cuts[recall] = plain.threshold, normed.threshold
    assert cuts[0.95][0] > cuts[0.6][0] and cuts[0.95][1] > cuts[0.6][1]

def test_the_pseudo_signs_train_with_far_positives_unless_told_to_draw_at_random() -> None:
    prototype = preset_embedder().build(seed=0)
    far = vocabulary_embedder(prototype, "farthest")
    # the farthest take of the sign, a wider margin; the paper-sign folds' net untouched
    assert (far.positive_pool, far.margin) == (0, 0.3)
    assert (prototype.positive_pool, prototype.margin) == (1, 0.2)
    assert {k: v for k, v in far.get_params().items() if k not in FAR_POSITIVES} == {
        k: v for k, v in prototype.get_params().items() if k not in FAR_POSITIVES}
    assert vocabulary_embedder(prototype, "random") is prototype
    dtw = Component("recognizer", "dtw-1nn").build()  # mines no positives: as it is
    assert vocabulary_embedder(dtw, "farthest") is dtw


def test_open_set_threshold_refuses_signs_shown_once() -> None:
    points, labels, groups = _circle(3, people=1)
    with pytest.raises(UserError, match="two demonstrations"):
        open_set_threshold(_Identity(), points, labels, groups)


def test_velocity_vocabulary_trains_on_the_input_the_paper_signs_are_tested_on() -> None:
    plain = vocabulary_split(12, 2, 1, seed=0, fraction=0.2, signers=2)
    fast = vocabulary_split(12, 2, 1, seed=0, fraction=0.2, signers=2, velocity=True)
    assert plain.demos.positions is None
    assert fast.demos.positions is not None and not np.allclose(fast.demos.images,
                                                                 plain.demos.images)
    np.testing.assert_array_equal(fast.demos.images, plain.demos.with_velocity().images)


def test_a_damaged_cached_embedder_is_trained_again(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path))
    spec = Component("recognizer", "triplet-cnn", (("width", 4), ("max_epochs", 1),
                                                   ("learning_rate", 0.05)))
    # one thread both times: the same bits (the free cores' count may change in between)
    _, open_set = cached_embedder(spec, seed=0, performers=2, vocabulary=12, signers=2,
                                  threads=1)
    (cohort,) = (tmp_path / "teach-a-sign").glob("*.cohort.npy")
    cohort.write_bytes(b"not an array")
    _, again = cached_embedder(spec, seed=0, performers=2, vocabulary=12, signers=2,
                               threads=1)
    np.testing.assert_array_equal(again.cohort.cohort, open_set.cohort.cohort)
    assert np.load(cohort).shape == open_set.cohort.cohort.shape  # and kept again


def test_a_cold_cache_trains_on_the_free_cores_and_records_how_many(tmp_path,
                                                                    monkeypatch) -> None:
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(embedder_module, "free_cores", lambda: 2)
    seen = []
    real_fit = embedder_module.train_fold

    def fit_and_count(*args):
        seen.append(torch.get_num_threads())
        return real_fit(*args)

    monkeypatch.setattr(embedder_module, "train_fold", fit_and_count)
    spec = Component("recognizer", "triplet-cnn", (("width", 4), ("max_epochs", 1),
                                                   ("learning_rate", 0.05)))
    before = torch.get_num_threads()
    cached_embedder(spec, seed=0, performers=2, vocabulary=12, signers=2)
    assert seen == [2] and torch.get_num_threads() == before  # and given back
    (meta,) = (tmp_path / "teach-a-sign").glob("*.json")
    assert json.loads(meta.read_text())["threads"] == 2
    # a busy machine still trains, on one thread
    monkeypatch.setattr(embedder_module, "free_cores", lambda: 0)
    cached_embedder(spec, seed=1, performers=2, vocabulary=12, signers=2)
    assert seen == [2, 1]


def test_an_open_set_taken_from_other_networks_unseen_signs_lets_their_share_through(
) -> None:
    """An Auslan run's first network is cut where the other folds' networks let the
    asked share (`open_set_recall`) of their unseen signs' one-shot matches through:
    takes that spread as a new sign's do,
    not as the validation takes of signs it trained on; pooled over the other folds, and
    normalised against the first network's own cohort."""
    from scenarios.teach_a_sign.data import Demos
    from scenarios.teach_a_sign.unseen import training_cohort, transferred_open_sets

    trained, labels, groups = _circle(8, spread=0.02, seed=1)  # a network's own signs
    new, _, _ = _circle(8, spread=0.08, seed=2)  # takes of signs it never saw
    other, _, _ = _circle(8, spread=0.12, seed=3)

    def unseen(points):
        return Demos(labels, groups, points, [], 100.0)

    plain, normed = transferred_open_sets(_Identity(), trained, [(_Identity(), trained,
                                                                 unseen(new))])
    own = open_set_threshold(_Identity(), trained, labels, groups)
    assert plain.threshold == pytest.approx(open_set_threshold(_Identity(), new, labels,
                                                               groups))
    assert plain.threshold > 2 * own  # the own validation takes would cut too tight
    np.testing.assert_array_equal(normed.cohort.cohort,  # the first network's own cohort
                                  training_cohort(_Identity(), trained).cohort)
    cross = (labels[:, None] == labels[None]) & (groups[:, None] != groups[None])
    both = np.concatenate([cosine_distances(new)[cross], cosine_distances(other)[cross]])
    for recall in (0.9, 0.6):
        pooled, _ = transferred_open_sets(_Identity(), trained, [
            (_Identity(), trained, unseen(new)), (_Identity(), trained, unseen(other))],
            recall=recall)
        assert np.mean(both <= pooled.threshold) == pytest.approx(recall, abs=0.01)
