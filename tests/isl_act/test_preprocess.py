"""Histogram equalisation (paper Eqs. 1–2) against OpenCV and a hand-made image."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from recognizers.isl_preprocess import equalize_histogram, gaussian_filter, preprocess, to_gray


def test_equalisation_matches_opencv_bit_for_bit():
    rng = np.random.default_rng(0)
    images = [(rng.beta(2, 5, (240, 320)) * 255).astype(np.uint8),
              rng.integers(30, 90, (50, 70), dtype=np.uint8),
              np.where(rng.random((60, 80)) < 0.7, 5, rng.integers(5, 250, (60, 80))
                       ).astype(np.uint8)]  # a dark background covering 70 % of the frame
    for image in images:
        np.testing.assert_array_equal(equalize_histogram(image), cv2.equalizeHist(image))


def test_four_level_image_follows_eq_2():
    # levels 0, 1, 2, 3 on 3, 3, 1, 1 of 8 pixels: CDF = 3/8, 6/8, 7/8, 8/8
    image = np.array([[0, 0, 0, 1], [1, 1, 2, 3]], dtype=np.uint8)
    paper = equalize_histogram(image, levels=4, from_darkest=False)
    # s_k = rint(3 · cdf): 1.125 → 1, 2.25 → 2, 2.625 → 3, 3 → 3
    np.testing.assert_array_equal(paper, np.array([[1, 1, 1, 2], [2, 2, 3, 3]]))
    # from the darkest level: 3 · (c_k − 3) / (8 − 3) = 0, 1.8, 2.4, 3 → 0, 2, 2, 3
    stretched = equalize_histogram(image, levels=4)
    np.testing.assert_array_equal(stretched, np.array([[0, 0, 0, 2], [2, 2, 2, 3]]))
    # on 256 levels the same image spreads over the whole range, darkest → 0, brightest → 255
    wide = equalize_histogram(image * 40)
    assert wide.min() == 0 and wide.max() == 255
    np.testing.assert_array_equal(wide, cv2.equalizeHist(image * 40))


def test_constant_image_is_left_alone():
    image = np.full((10, 12), 77, np.uint8)
    np.testing.assert_array_equal(equalize_histogram(image), image)


def test_preprocess_chain():
    rng = np.random.default_rng(1)
    rgb = rng.integers(0, 60, (40, 60, 3), dtype=np.uint8)  # a dark frame
    out = preprocess(rgb, sigma=1.0)
    assert out.shape == (40, 60) and out.dtype == np.uint8
    assert out.max() > 200  # equalisation stretched the dark frame
    assert out.std() < cv2.equalizeHist(to_gray(rgb)).std()  # the Gaussian smoothed it
    np.testing.assert_array_equal(gaussian_filter(to_gray(rgb), 0.0), to_gray(rgb))


@pytest.mark.parametrize("shape", [(5, 5, 3), (7, 9)])
def test_gray_accepts_color_and_gray(shape):
    frame = np.zeros(shape, np.uint8)
    assert to_gray(frame).shape == shape[:2]
