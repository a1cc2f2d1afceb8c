"""State images (12 × 50) and the quaternion sign convention."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from common.errors import UserError
from recognizers.hand_track import PALM_REFERENCE, continuous_quaternions
from recognizers.state_image import state_image, state_image_rgb, time_derivative
from scenarios.teach_a_sign.data import synthetic_demos


@pytest.fixture(scope="module")
def demos():
    return synthetic_demos(performers=2, repeats=1, seed=0)


def test_shape_and_ranges(demos) -> None:
    images = demos.images
    assert images.shape == (len(demos), 12, 50) and images.dtype == np.float32
    assert np.abs(images[:, 0:3]).max() < 0.6          # height-normalised location
    norms = np.linalg.norm(images[:, 3:7], axis=1)
    # resampled unit quaternions stay unit, unless a take crosses the hemisphere boundary
    # of the reference orientation (rare: far from every orientation signed)
    assert np.mean(np.abs(norms - 1) < 0.05) > 0.99
    assert images[:, 7:].min() >= 0 and images[:, 7:].max() <= 1
    assert demos.stats["segmentation.precision"] > 0.9


def test_same_palm_orientation_same_numbers_in_every_demo(demos) -> None:
    """The quaternion hemisphere is fixed against a reference, so a sign's palm rows agree
    across demonstrations (no q / −q swaps)."""
    for sign in ("Red", "Purple", "Back"):
        q = demos.images[demos.labels == sign][:, 3:7, 25]
        assert len(q) >= 1
        assert np.all(q @ q[0] > 0.5), sign


def test_continuous_quaternions_never_flip() -> None:
    turn = Rotation.from_rotvec(np.linspace(0, 2.0, 50)[:, None] * [0, 0, 1.0])
    q = turn.as_quat()
    q[::3] *= -1
    fixed = continuous_quaternions(q)
    assert np.all(np.einsum("ij,ij->i", fixed[1:], fixed[:-1]) > 0)
    assert np.all(fixed @ PALM_REFERENCE >= 0)


def test_resampling_keeps_endpoints() -> None:
    series = np.linspace(0, 1, 137)[:, None] * np.ones(12)
    image = state_image(series)
    assert image.shape == (12, 50)
    np.testing.assert_allclose(image[:, 0], 0, atol=1e-6)
    np.testing.assert_allclose(image[:, -1], 1, atol=1e-6)


def test_rates_of_change_are_per_sign_duration_whatever_the_speed() -> None:
    # the same shake made in 60 and in 150 frames: the same rates; a still row has none
    def shake(frames: int) -> np.ndarray:
        u = np.linspace(0, 1, frames)
        series = np.zeros((frames, 12))
        series[:, 0] = 0.1 * np.sin(2 * np.pi * 3 * u)  # 3 cycles of a 0.1 shake
        series[:, 7] = u  # a finger bending steadily through the sign
        return time_derivative(state_image(series)[None])[0]

    fast, slow = shake(60), shake(150)
    np.testing.assert_allclose(fast, slow, atol=0.05)  # resampling 60 vs 150 frames
    np.testing.assert_allclose(fast[7], 1.0, atol=1e-4)  # one full bend per sign
    assert np.abs(fast[1:7]).max() == 0 and fast.shape == (12, 50)
    peak = 0.1 * 2 * np.pi * 3  # the shake's fastest rate, per sign duration
    assert 0.85 * peak < np.abs(fast[0]).max() <= 1.01 * peak


@pytest.mark.parametrize("bad", [np.zeros((10, 11)), np.zeros((1, 12)),
                                 np.full((10, 12), np.nan)])
def test_bad_series_is_a_user_error(bad) -> None:
    with pytest.raises(UserError):
        state_image(bad)


def test_png_picture_like_fig5(demos) -> None:
    rgb = state_image_rgb(demos.images[0], scale=6)
    assert rgb.shape == (72, 300, 3) and rgb.dtype == np.uint8
    assert rgb.std() > 10
