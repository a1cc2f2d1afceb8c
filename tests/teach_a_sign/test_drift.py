"""Day-to-day drift: per-session correction, drifted training copies, velocity features."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from common.errors import UserError
from recognizers.drift import augment_images, normalise_sessions, velocity_series
from recognizers.hand_track import continuous_quaternions
from recognizers.state_image import state_image


def _series(rng: np.random.Generator, n: int = 40) -> np.ndarray:
    t = np.linspace(0, 1, n)[:, None]
    position = np.hstack([np.sin(3 * t), np.cos(2 * t), t]) * 0.2 + rng.normal(0, 0.01, (n, 3))
    turn = Rotation.from_rotvec(np.hstack([t, 0.5 * t, 0 * t]))
    quats = continuous_quaternions(turn.as_quat(), np.array([0.0, 0, 0, 1]))
    bends = np.clip(0.5 + 0.3 * np.sin(5 * t + np.arange(5)), 0, 1)
    return np.hstack([position, quats, bends])


def _drifted(s: np.ndarray, offset: np.ndarray, turn: Rotation, gain: np.ndarray) -> np.ndarray:
    out = s.copy()
    out[:, :3] = turn.apply(s[:, :3]) + offset
    out[:, 3:7] = continuous_quaternions((turn * Rotation.from_quat(s[:, 3:7])).as_quat(),
                                         np.array([0.0, 0, 0, 1]))
    out[:, 7:] = s[:, 7:] * gain
    return out


def test_session_normalisation_undoes_a_days_offset_rotation_and_gain() -> None:
    rng = np.random.default_rng(0)
    day1 = [_series(rng) for _ in range(6)]
    turn = Rotation.from_rotvec([0.0, 0.0, 0.2])
    day2 = [_drifted(s, np.array([0.1, -0.05, 0.03]), turn, np.full(5, 1.3)) for s in day1]
    sessions = np.array(["d1"] * 6 + ["d2"] * 6)
    fixed = normalise_sessions(day1 + day2, sessions)
    before = np.mean([np.abs(a - b).mean() for a, b in zip(day1, day2, strict=True)])
    after = np.mean([np.abs(a - b).mean() for a, b in zip(fixed[:6], fixed[6:], strict=True)])
    assert after < 0.05 * before


def test_augmented_copies_keep_labels_shapes_and_stay_close() -> None:
    rng = np.random.default_rng(1)
    images = np.stack([state_image(_series(rng)) for _ in range(5)]).astype(np.float32)
    labels = np.array(list("abcde"))
    X, y = augment_images(images, labels, 2, np.random.default_rng(0))
    assert X.shape == (15, 12, 50) and X.dtype == np.float32 and list(y[5:10]) == list(labels)
    change = np.abs(X[5:] - np.concatenate([images, images])).mean()
    assert 0.001 < change < 0.1
    same, _ = augment_images(images, labels, 0, np.random.default_rng(0))
    assert same is images


def test_velocity_ignores_where_the_tracker_origin_sits() -> None:
    s = _series(np.random.default_rng(2))
    moved = s.copy()
    moved[:, :3] += np.array([0.3, -0.2, 0.1])
    np.testing.assert_allclose(velocity_series(moved, 100.0), velocity_series(s, 100.0),
                               atol=1e-9)
    assert np.abs(velocity_series(s, 100.0)[:, :3]).max() > 0


def test_velocity_demos_keep_the_positions_for_imitation_and_ignore_the_origin() -> None:
    from scenarios.teach_a_sign.data import Demos

    rng = np.random.default_rng(0)
    series = [_series(rng) for _ in range(3)]
    shifted = [s + np.r_[0.3, -0.2, 0.1, np.zeros(9)] for s in series]  # tracker moved
    demos, moved = (Demos(np.array(["a", "b", "a"]), np.array(["P1", "P1", "P2"]),
                          np.stack([state_image(s) for s in ss]), ss, 60.0)
                    for ss in (series, shifted))
    fast, fast_moved = demos.with_velocity(), moved.with_velocity()
    assert not np.allclose(demos.images, moved.images)
    np.testing.assert_allclose(fast.images, fast_moved.images, atol=1e-5)
    np.testing.assert_allclose(fast.images[1], state_image(velocity_series(series[1], 60.0)))
    assert fast.imitation_series(2) is series[2] and demos.imitation_series(2) is series[2]
    part = fast.subset(np.array([False, True, True]))
    assert part.imitation_series(0) is series[1] and part.with_velocity() is part


def test_two_gloves_drift_together_and_each_is_normalised_and_differentiated() -> None:
    """A two-glove series (24 channels) is the two gloves side by side: augmentation moves
    both with one tracker offset and rotation (one transmitter), a bend gain each; session
    normalisation and velocity treat each glove as a glove of its own."""
    rng = np.random.default_rng(3)
    right, left = _series(rng), _series(rng)
    both = np.hstack([right, left])
    image = state_image(both)
    assert image.shape == (24, 50)
    np.testing.assert_array_equal(image[12:], state_image(left))
    same = np.stack([np.vstack([state_image(right)] * 2)] * 4)  # both gloves alike
    X, _ = augment_images(same, np.arange(4), 1, np.random.default_rng(0))
    np.testing.assert_allclose(X[4:, :7], X[4:, 12:19], atol=1e-6)  # one tracker's drift
    assert not np.allclose(X[4:, 7:12], X[4:, 19:24])  # each glove its own bend gain
    np.testing.assert_array_equal(velocity_series(both, 100.0)[:, 12:],
                                  velocity_series(left, 100.0))
    day1 = [np.hstack([_series(rng), _series(rng)]) for _ in range(6)]
    turn = Rotation.from_rotvec([0.0, 0.0, 0.2])
    day2 = [np.hstack([_drifted(s[:, :12], np.array([0.1, -0.05, 0.03]), turn, np.full(5, 1.3)),
                       _drifted(s[:, 12:], np.array([0.1, -0.05, 0.03]), turn, np.full(5, 0.8))])
            for s in day1]
    fixed = normalise_sessions(day1 + day2, np.array(["d1"] * 6 + ["d2"] * 6))
    before = np.mean([np.abs(a - b).mean() for a, b in zip(day1, day2, strict=True)])
    after = np.mean([np.abs(a - b).mean() for a, b in zip(fixed[:6], fixed[6:], strict=True)])
    assert fixed[0].shape == (40, 24) and after < 0.05 * before
    with pytest.raises(UserError, match="frames × 12 channels"):
        state_image(both[:, :13])


def test_a_velocity_runs_teacher_is_embedded_from_the_images_its_network_reads() -> None:
    """The episodes' robot teacher goes the full teach path with the track the robot
    imitates (positions); what is embedded is the state image the network reads (the
    velocity), as every other library of the run embeds it."""
    from recognizers.hand_track import HandTrack
    from recognizers.triplet_cnn import TripletCNN
    from scenarios.teach_a_sign.data import Demos
    from scenarios.teach_a_sign.lfd import teach
    from scenarios.teach_a_sign.library import SignLibrary

    rng = np.random.default_rng(4)
    series = [_series(rng) for _ in range(6)]
    demos = Demos(np.array(list("aabbcc")), np.array(["P1", "P2"] * 3),
                  np.stack([state_image(s) for s in series]), series, 60.0).with_velocity()
    model = TripletCNN(width=4, embedding_dim=8, max_epochs=1, seed=0).fit(demos.images,
                                                                           demos.labels)
    track = HandTrack(demos.imitation_series(0), 60.0, "right", 0.6)
    with SignLibrary(":memory:") as library:
        library.set_model(None, 2.0, 8)
        teach(library, model, "a", track, "demo 0", image=demos.images[0])
        (stored,) = library.examples("a")
    np.testing.assert_allclose(stored.embedding, model.transform(demos.images[:1])[0],
                               atol=1e-6)
    assert not np.allclose(stored.embedding, model.transform(
        state_image(track.channels)[None])[0], atol=1e-3)  # the positions' image differs
