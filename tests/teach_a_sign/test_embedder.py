"""Triplet loss, the embedding network, the baselines and the n-way evaluator."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch
from scipy.spatial.distance import cdist
from tslearn.metrics import cdist_dtw

from common.errors import UserError
from recognizers.check import check_recognizer
from recognizers.embedding_net import StateImageNet, count_parameters, triplet_loss
from recognizers.metrics import cosine_distances, dtw_distances, euclidean_distances
from recognizers.nearest_neighbour import DtwOneNN, series_dataset
from recognizers.nway import draw_rounds, nway_accuracy
from recognizers.triplet_cnn import (
    TripletCNN,
    _class_members,
    as_images,
    bf16_supported,
    resolve_precision,
)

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


def test_rates_of_change_as_rows_below_the_image_and_in_the_checkpoint(tmp_path) -> None:
    X, y = TripletCNN.example_data(1)
    model = TripletCNN(width=4, max_epochs=2, learning_rate=0.05, derivatives=True).fit(X, y)
    assert model.mean_.shape == (24,)  # the image's 12 rows, then their 12 rates
    first = model.model_.features[0]
    assert first(torch.zeros(1, 1, 24, 50)).shape[2] == 24
    loaded = TripletCNN.load(model.save(tmp_path / "cnn.safetensors"))
    assert loaded.derivatives
    np.testing.assert_allclose(loaded.transform(X), model.transform(X), atol=1e-6)
    plain = TripletCNN(width=4, max_epochs=2, learning_rate=0.05).fit(X, y)
    assert plain.mean_.shape == (12,) and not TripletCNN.load(
        plain.save(tmp_path / "plain.safetensors")).derivatives


def test_training_lowers_the_loss_and_the_lr_schedule_follows_the_paper() -> None:
    X, y = TripletCNN.example_data(0)
    model = TripletCNN(width=4, max_epochs=30, learning_rate=0.05, lr_patience=1,
                       stop_patience=3, seed=0).fit(X, y)
    h = model.history_
    assert min(h["val_loss"]) < h["val_loss"][0]
    assert len(h["val_loss"]) < 30 or h["lr"][-1] <= 0.05
    assert all(lr in (0.05, 0.01, 0.002, 0.0004) or lr < 0.0004 for lr in
               np.round(h["lr"], 10))


def test_positives_are_the_farthest_of_their_pool_or_random_as_in_the_paper(tmp_path) -> None:
    X, y = TripletCNN.example_data(1)
    model = TripletCNN(width=4, max_epochs=2, learning_rate=0.05, positive_pool=0).fit(X, y)
    t, classes = model._tensor(X), _class_members(y)
    emb = model._embed(t, autocast=True)  # what mining sees
    dist = cosine_distances(emb)
    farthest = []
    for pool in (0, 1):
        model.positive_pool = pool
        rows = model._mine(emb, y, classes, np.random.default_rng(0), 1)
        assert len(rows) == len(y) and (y[rows[:, 0]] == y[rows[:, 1]]).all()
        farthest.append([dist[a, p] == max(dist[a, q] for q in classes[y[a]][0] if q != a)
                         for a, p, _ in rows])
    assert all(farthest[0]) and not all(farthest[1])
    model.positive_pool = 0
    assert TripletCNN.load(model.save(tmp_path / "cnn.safetensors")).positive_pool == 0
    with pytest.raises(UserError, match="positive_pool"):
        TripletCNN(positive_pool=-1).fit(X, y)


def test_bad_checkpoint_is_a_user_error(tmp_path) -> None:
    bad = tmp_path / "x.safetensors"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(UserError, match="not a teach-a-sign checkpoint"):
        TripletCNN.load(bad)


@pytest.mark.parametrize("y, message", [
    (np.zeros(6), "at least two classes"),
    (np.arange(6), "a class with at least two examples"),  # no anchor has a positive
])
def test_training_data_that_gives_no_triplet_is_refused(y, message) -> None:
    X = np.random.default_rng(0).normal(size=(6, 12, 50)).astype(np.float32)
    with pytest.raises(UserError, match=message):
        TripletCNN(width=2, embedding_dim=4, max_epochs=1).fit(X, y, X, y)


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


def test_precision_is_checked_resolved_and_bfloat16_trains_deterministically() -> None:
    X, y = TripletCNN.example_data(1)
    with pytest.raises(UserError, match=r"TripletCNN\.precision: 'float16'"):
        TripletCNN(width=4, max_epochs=1, precision="float16").fit(X, y)
    assert resolve_precision("auto") == ("bfloat16" if bf16_supported() else "float32")
    kw = dict(width=4, max_epochs=3, learning_rate=0.05, seed=2, precision="bfloat16")
    a, b = TripletCNN(**kw).fit(X, y), TripletCNN(**kw).fit(X, y)
    assert a.precision_ == "bfloat16" and a.history_ == b.history_
    np.testing.assert_array_equal(a.transform(X), b.transform(X))
    assert a.transform(X).dtype == np.float32
    f32 = TripletCNN(**(kw | {"precision": "float32"})).fit(X, y)
    np.testing.assert_allclose(a.transform(X), f32.transform(X), atol=0.05)


def test_two_threads_train_the_same_weights_every_time() -> None:
    """`hri teach`'s cold cache trains on two threads: without deterministic kernels the
    gather's backward adds repeated rows in a varying order (here 3 pairs in 5 differed)."""
    from executors.jobs import torch_threads

    X, y = TripletCNN.example_data(1)
    kw = dict(width=8, max_epochs=4, learning_rate=0.05, derivatives=True, negative_pool=8,
              anchor_repeats=3, positive_pool=0, margin=0.3, precision="float32")
    threads = torch.get_num_threads()
    with torch_threads(2):
        first = TripletCNN(**kw).fit(X, y).transform(X)
        for _ in range(2):
            np.testing.assert_array_equal(TripletCNN(**kw).fit(X, y).transform(X), first)
    assert not torch.are_deterministic_algorithms_enabled()  # given back afterwards
    assert torch.get_num_threads() == threads


def test_distinct_images_once_gives_the_stacked_batchs_update() -> None:
    """Embedding each distinct image once and gathering the triplets must give the
    gradient of forwarding all 3 × k images (up to float rounding)."""
    X, y = TripletCNN.example_data(0)
    model = TripletCNN(width=4, max_epochs=1, precision="float32").fit(X, y)
    tx = model._tensor(as_images(X))
    triplets = np.array([[0, 1, 9], [1, 0, 9], [2, 0, 17], [0, 2, 9]])

    def grads(stacked: bool) -> list[torch.Tensor]:
        net = copy.deepcopy(model.model_)
        a, p, n = triplets.T
        if stacked:
            emb = net(torch.cat([tx[a], tx[p], tx[n]]))
        else:
            distinct, where = np.unique(triplets.T.ravel(), return_inverse=True)
            emb = net(tx[torch.from_numpy(distinct)])[torch.from_numpy(where)]
        triplet_loss(emb[:4], emb[4:8], emb[8:], 5.0).backward()  # margin: loss > 0
        return [q.grad for q in net.parameters()]

    for g_stacked, g_once in zip(grads(True), grads(False), strict=True):
        torch.testing.assert_close(g_once, g_stacked, rtol=1e-5, atol=1e-6)
        assert g_once.abs().sum() > 0


def test_compiled_dtw_and_matrix_euclidean_equal_the_references() -> None:
    rng = np.random.default_rng(0)
    series = [rng.normal(size=(int(rng.integers(5, 30)), 12)) for _ in range(12)]
    X = series_dataset(series)
    np.testing.assert_array_equal(dtw_distances(X), cdist_dtw(X))
    np.testing.assert_array_equal(dtw_distances(X, X[:4]), cdist_dtw(X, X[:4]))
    np.testing.assert_array_equal(DtwOneNN().pairwise(X), cdist_dtw(X))
    rows = rng.normal(size=(30, 600))
    np.testing.assert_allclose(euclidean_distances(rows, rows[:7]), cdist(rows, rows[:7]),
                               rtol=1e-12, atol=1e-6)  # √rounding for identical rows
    assert np.all(np.diag(euclidean_distances(rows)) == 0)


def test_two_gloves_rows_train_load_and_refuse_one_gloves_images(tmp_path) -> None:
    """Two gloves' state images (24 rows) train a net of that input; the checkpoint knows
    its rows (from its input statistics), and a one-glove image is refused by name."""
    X, y = TripletCNN.example_data(1)
    both = np.concatenate([X, X[::-1]], axis=1)
    model = TripletCNN(width=4, max_epochs=2, learning_rate=0.05, derivatives=True).fit(both, y)
    assert model.rows_ == 24 and model.mean_.shape == (48,)
    loaded = TripletCNN.load(model.save(tmp_path / "cnn.safetensors"))
    assert loaded.rows_ == 24
    np.testing.assert_allclose(loaded.transform(both), model.transform(both), atol=1e-6)
    with pytest.raises(UserError, match="12 rows for an embedder trained on 24"):
        loaded.transform(X)
    with pytest.raises(UserError, match="expected state images"):
        as_images(np.zeros((2, 13, 50)))
    assert TripletCNN.load(TripletCNN(width=4, max_epochs=1).fit(X, y).save(
        tmp_path / "one.safetensors")).rows_ == 12
