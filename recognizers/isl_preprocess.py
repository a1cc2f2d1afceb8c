"""Preprocessing of a signer's video frames (paper §II): grayscale, histogram equalisation,
Gaussian filtering.

The paper records its signers against a dark background under changing light and
normalises each frame by histogram equalisation, then removes noise with a Gaussian filter.
Equalisation is written out from the paper's Eqs. 1–2 (the transform is the image's
cumulative histogram) rather than only calling `cv2.equalizeHist`, so the formula the
paper states is the one that runs; with `from_darkest=True` (the default) the darkest
occupied level maps to 0, which is exactly what OpenCV does and what a dark background
needs — Eq. 2 as printed would lift a background covering 70 % of the frame to grey 178.
"""

from __future__ import annotations

import cv2
import numpy as np


def to_gray(rgb: np.ndarray) -> np.ndarray:
    """`uint8[h, w, 3]` RGB (or an already gray `uint8[h, w]`) → `uint8[h, w]`."""
    if rgb.ndim == 2:
        return rgb
    return cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)


def equalize_histogram(gray: np.ndarray, levels: int = 256, from_darkest: bool = True
                       ) -> np.ndarray:
    """Histogram equalisation, Eq. 2: s_k = (L − 1) · Σ_{j≤k} n_j / n.

    `from_darkest=True` subtracts the darkest occupied level's count from numerator and
    denominator (s_k = (L − 1)(c_k − c_min)/(n − c_min)), matching `cv2.equalizeHist`
    bit for bit. A constant image is returned unchanged (its CDF carries no contrast).
    """
    counts = np.bincount(gray.ravel(), minlength=levels)
    cdf = np.cumsum(counts)
    total = gray.size
    lowest = int(np.flatnonzero(counts)[0])
    if counts[lowest] == total:
        return gray.copy()
    if from_darkest:
        base = counts[lowest]
        scale = np.float32(levels - 1) / np.float32(total - base)
        lut = np.rint((cdf - base).astype(np.float32) * scale)
        lut[:lowest + 1] = 0
    else:
        lut = np.rint(cdf.astype(np.float64) * (levels - 1) / total)
    return np.clip(lut, 0, levels - 1).astype(np.uint8)[gray]


def gaussian_filter(gray: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian smoothing (OpenCV, kernel sized from sigma); sigma 0 leaves the frame as is."""
    if sigma <= 0:
        return gray
    return cv2.GaussianBlur(gray, (0, 0), sigma)


def preprocess(frame: np.ndarray, sigma: float = 1.0, equalize: bool = True) -> np.ndarray:
    """One frame through the paper's chain: gray → equalised → Gaussian filtered."""
    gray = to_gray(frame)
    if equalize:
        gray = equalize_histogram(gray)
    return gaussian_filter(gray, sigma)
