"""Orientation histograms: a pattern translating right or up lands in the expected bin."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from recognizers.orientation_histogram import (
    FLOW_METHODS,
    OrientationHistogramFeatures,
    direction_histogram,
    grid_shape,
    motion_histogram,
    video_motion,
)

RNG = np.random.default_rng(0)
TEXTURE = cv2.GaussianBlur((RNG.random((400, 520)) * 255).astype(np.uint8), (0, 0), 2)


def translating(dx: int, dy: int, frames: int = 4, height: int = 240, width: int = 320):
    """A textured pattern moving (dx, dy) pixels per frame (image coordinates, y down)."""
    out = []
    for i in range(frames):
        y, x = 60 - i * dy, 60 - i * dx
        gray = TEXTURE[y:y + height, x:x + width]
        out.append(np.repeat(gray[..., None], 3, axis=2))
    return out


# bins are centred on k·(360/bins)°: right (0°) is bin 0 and left (180°) bin 9 of 18 and
# 18 of 36; up (90°) is bin 9 of 36 but the edge between bins 4 and 5 of 18 — an exact 90°
# falls in bin 5 ([90°, 110°)), Farneback's estimate a hair either side of it
@pytest.mark.parametrize("method", FLOW_METHODS)
@pytest.mark.parametrize(("dx", "dy", "expected"), [
    (3, 0, {18: {0}, 36: {0}}),
    (0, -3, {18: {4, 5}, 36: {9}}),
    (-3, 0, {18: {9}, 36: {18}}),
])
def test_translation_lands_in_expected_bin(method, dx, dy, expected):
    motion = video_motion(translating(dx, dy), method=method)
    assert motion.shape == (3, 6, 5, 2)  # 3 pairs, 240/40 rows, 320/60 columns
    for bins in (18, 36):
        h = motion_histogram(motion, bins, min_magnitude=1.0)
        assert h.sum() == pytest.approx(1.0)
        assert set(np.flatnonzero(h > 0.9 * h.max())) <= expected[bins]
        assert h[sorted(expected[bins])].sum() == pytest.approx(1.0, abs=0.05)


def test_exact_up_vector_falls_in_bin_5_of_18():
    counts = direction_histogram(np.array([[0.0, -2.0]]), 18, 0.5)
    assert np.flatnonzero(counts).tolist() == [5]


def test_direction_histogram_counts_only_moving_vectors():
    vectors = np.array([[2.0, 0.0], [0.0, -2.0], [0.1, 0.1], [-3.0, 0.0], [0.0, 0.0]])
    counts = direction_histogram(vectors, 36, min_magnitude=0.5)
    assert counts.sum() == 3  # two vectors are below the threshold
    assert counts[0] == counts[9] == counts[18] == 1


def test_still_video_gives_the_zero_feature():
    still = translating(0, 0)
    for method in FLOW_METHODS:
        h = motion_histogram(video_motion(still, method=method), 18, 0.5)
        assert h.sum() == 0


def test_grid_needs_a_whole_cell():
    assert grid_shape(480, 640, 60, 40) == (12, 10)
    with pytest.raises(ValueError, match="smaller than one"):
        grid_shape(30, 50, 60, 40)


def test_feature_transformer_and_settings():
    videos = [translating(3, 0), translating(0, 3)]
    features = OrientationHistogramFeatures(bins=36, min_magnitude=1.0).fit(videos)
    X = features.transform(videos)
    assert X.shape == (2, 36)
    assert np.argmax(X[0]) == 0 and np.argmax(X[1]) == 27  # right, down
    with pytest.raises(ValueError, match="flow"):
        OrientationHistogramFeatures(flow="magic").fit(videos)
    with pytest.raises(ValueError, match="two frames"):
        features.transform([translating(1, 0, frames=1)])
