"""Distances the one-shot recognizers compare demonstrations with."""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import cdist


def cosine_distances(a: np.ndarray, b: np.ndarray | None = None) -> np.ndarray:
    """The paper's d(x, y) = 1 − x̂·ŷ between every row of `a` and every row of `b`."""
    a = np.asarray(a, dtype=np.float64)
    b = a if b is None else np.asarray(b, dtype=np.float64)
    an = a / np.maximum(np.linalg.norm(a, axis=1, keepdims=True), 1e-12)
    bn = b / np.maximum(np.linalg.norm(b, axis=1, keepdims=True), 1e-12)
    return 1.0 - an @ bn.T


def euclidean_distances(a: np.ndarray, b: np.ndarray | None = None) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64).reshape(len(a), -1)
    b = a if b is None else np.asarray(b, dtype=np.float64).reshape(len(b), -1)
    return cdist(a, b)
