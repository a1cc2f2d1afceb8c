"""Triplet loss, the embedding network, the baselines and the n-way evaluator."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from common.errors import UserError
from recognizers.check import check_recognizer
from recognizers.embedding_net import StateImageNet, count_parameters, triplet_loss
from recognizers.nearest_neighbour import DtwOneNN
from recognizers.nway import draw_rounds, nway_accuracy
from recognizers.triplet_cnn import TripletCNN

torch.set_num_threads(1)


def test_triplet_loss_against_hand_computed_values() -> None:
    a = torch.tensor([[1.0, 0.0], [1.0, 0.0]])
    p = torch.tensor([[1.0, 1.0], [2.0, 0.0]])   # d = 1 − 1/√2, then 0
    n = torch.tensor([[0.0, 1.0], [-1.0, 0.0]])  # d = 1, then 2
    first = max(0.0, (1 - 1 / np.sqrt(2)) - 1 + 0.2)   # 0 (already far enough)
    second = max(0.0, 0 - 2 + 0.2)                      # 0
    assert float(triplet_loss(a, p, n, 0.2)) == pytest.approx((first + second) / 2)
    hard = triplet_loss(a[:1], n[:1], p[:1], 0.2)       # swapped: positive is the far one
    assert float(hard) == pytest.approx(1 - (1 - 1 / np.sqrt(2)) + 0.2, rel=1e-6)


def test_default_network_has_about_the_papers_parameter_count() -> None:
    count = count_parameters(StateImageNet())
    assert abs(count - 2_462_912) / 2_462_912 < 0.01
    assert count_parameters(StateImageNet(width=8)) < count / 3
    assert StateImageNet()(torch.zeros(2, 12, 50)).shape == (2, 512)


def test_embedder_keeps_the_contract() -> None:
    check_recognizer(TripletCNN(width=4, max_epochs=3, learning_rate=0.05))


def test_training_is_deterministic_and_checkpoints_round_trip(tmp_path) -> None:
    X, y = TripletCNN.example_data(1)
    a = TripletCNN(width=4, max_epochs=4, learning_rate=0.05, seed=3).fit(X, y)
    b = TripletCNN(width=4, max_epochs=4, learning_rate=0.05, seed=3).fit(X, y)
    np.testing.assert_array_equal(a.transform(X), b.transform(X))
    assert a.history_ == b.history_
    loaded = TripletCNN.load(a.save(tmp_path / "cnn.safetensors"))
    np.testing.assert_allclose(loaded.transform(X), a.transform(X), atol=1e-6)
    assert loaded.width == 4


def test_training_lowers_the_loss_and_the_lr_schedule_follows_the_paper() -> None:
    X, y = TripletCNN.example_data(0)
    model = TripletCNN(width=4, max_epochs=30, learning_rate=0.05, lr_patience=1,
                       stop_patience=3, seed=0).fit(X, y)
    h = model.history_
    assert min(h["val_loss"]) < h["val_loss"][0]
    assert len(h["val_loss"]) < 30 or h["lr"][-1] <= 0.05
    assert all(lr in (0.05, 0.01, 0.002, 0.0004) or lr < 0.0004 for lr in
               np.round(h["lr"], 10))


def test_bad_checkpoint_is_a_user_error(tmp_path) -> None:
    bad = tmp_path / "x.safetensors"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(UserError, match="not a teach-a-sign checkpoint"):
        TripletCNN.load(bad)


def test_nway_on_a_toy_embedding_with_known_answers() -> None:
    labels = np.repeat(np.arange(5), 4)
    # perfect clusters: positives always nearest → accuracy 1
    points = np.eye(5)[labels] + 0.01 * np.arange(20)[:, None]
    dist = np.linalg.norm(points[:, None] - points[None], axis=2)
    rng = np.random.default_rng(0)
    idx = np.arange(20)
    assert nway_accuracy(dist, draw_rounds(labels, idx, idx, 4, 500, rng)) == 1.0
    # everything equally far: a strict win never happens → accuracy 0
    flat = np.ones((20, 20))
    assert nway_accuracy(flat, draw_rounds(labels, idx, idx, 4, 500, rng)) == 0.0
    # random distances: about 1 / n
    noise = rng.random((20, 20))
    for n in (2, 4):
        acc = nway_accuracy(noise + noise.T, draw_rounds(labels, idx, idx, n, 4000, rng))
        assert acc == pytest.approx(1 / n, abs=0.05)


def test_rounds_draw_anchor_positive_and_negatives_correctly() -> None:
    labels = np.array([0, 0, 1, 1, 2, 2])
    rounds = draw_rounds(labels, np.array([0, 1]), np.arange(6), 3, 200,
                         np.random.default_rng(1))
    assert np.all(labels[rounds[:, 0]] == 0) and np.all(labels[rounds[:, 1]] == 0)
    assert np.all(rounds[:, 0] != rounds[:, 1])
    assert np.all(labels[rounds[:, 2:]] != 0)
    with pytest.raises(UserError):
        draw_rounds(labels, np.array([0]), np.array([2, 3]), 3, 5, np.random.default_rng())


def test_dtw_copes_with_speed_where_raw_frames_cannot() -> None:
    t_slow, t_fast = np.linspace(0, 1, 80), np.linspace(0, 1, 40) ** 2
    slow = np.sin(2 * np.pi * t_slow)[:, None] * np.ones(12)
    fast = np.sin(2 * np.pi * t_fast)[:, None] * np.ones(12)
    other = np.cos(2 * np.pi * t_slow)[:, None] * np.ones(12)
    from recognizers.nearest_neighbour import series_dataset

    d = DtwOneNN().pairwise(series_dataset([slow, fast, other]))
    assert d[0, 1] < d[0, 2]
    with pytest.raises(UserError):
        DtwOneNN().fit(np.full((2, 5, 12), np.nan), ["a", "b"])
