"""The baselines the triplet CNN must beat, under the same one-shot protocol.

- `RawOneNN`: Euclidean 1-NN on the state images themselves (no learning at all).
- `DtwOneNN`: dynamic time warping 1-NN on the raw 12-channel series (tslearn's DTW),
  which copes with speed and timing differences by itself. Series are decimated to
  `step`-th frames first (DTW is quadratic in length; 30 Hz keeps every movement).

Both expose `pairwise(X, Y=None)` like the CNN, so the n-way evaluator treats all three
the same way.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from tslearn.metrics import cdist_dtw
from tslearn.utils import to_time_series_dataset

from common.errors import UserError
from recognizers.metrics import euclidean_distances
from recognizers.triplet_cnn import as_images


def series_dataset(series: list[np.ndarray], step: int = 1) -> np.ndarray:
    """Ragged frames × channels series → tslearn's NaN-padded (n, T, channels) array."""
    if not series:
        raise UserError("no demonstrations given")
    return to_time_series_dataset([np.asarray(s, float)[::step] for s in series])


def toy_series(seed: int = 0) -> tuple[list[np.ndarray], np.ndarray]:
    """Three made-up 12-channel movements at different speeds (conformance checks)."""
    rng = np.random.default_rng(seed)
    series, labels = [], []
    for k in range(3):
        for _ in range(8):
            t = np.linspace(0, 1, int(rng.integers(30, 60)))
            base = np.sin(2 * np.pi * (k + 1) * t[:, None] + np.arange(12) * 0.3 * k)
            series.append(base + rng.normal(0, 0.1, base.shape))
            labels.append(f"sign{k}")
    return series, np.array(labels)


class RawOneNN(ClassifierMixin, BaseEstimator):
    """Euclidean nearest neighbour on flattened state images."""

    @classmethod
    def example_data(cls, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        from recognizers.state_image import state_image

        series, labels = toy_series(seed)
        return np.stack([state_image(s) for s in series]), labels

    def fit(self, X: np.ndarray, y: np.ndarray) -> RawOneNN:
        self.X_ = as_images(X).reshape(len(X), -1)
        self.y_ = np.asarray(y)
        self.classes_ = np.unique(self.y_)
        return self

    def transform(self, X: np.ndarray) -> np.ndarray:
        return as_images(X).reshape(len(X), -1)

    def pairwise(self, X: np.ndarray, Y: np.ndarray | None = None) -> np.ndarray:
        return euclidean_distances(self.transform(X), None if Y is None else self.transform(Y))

    def predict(self, X: np.ndarray) -> np.ndarray:
        return self.y_[np.argmin(euclidean_distances(self.transform(X), self.X_), axis=1)]


class DtwOneNN(ClassifierMixin, BaseEstimator):
    """DTW nearest neighbour on NaN-padded series (n, T, 12), see `series_dataset`."""

    def __init__(self, sakoe_chiba_radius: int | None = None) -> None:
        self.sakoe_chiba_radius = sakoe_chiba_radius

    @classmethod
    def example_data(cls, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        series, labels = toy_series(seed)
        return series_dataset(series), labels

    def _check(self, X: np.ndarray) -> np.ndarray:
        X = np.asarray(X, dtype=float)
        if X.ndim != 3:
            raise UserError(f"DTW expects series of shape (n, frames, channels), got {X.shape}")
        finite = np.isfinite(X)
        rows = finite.all(axis=2)
        # NaN is only allowed as tslearn's padding: whole frames, after the last real one
        if (finite.any(axis=2) != rows).any() or (np.diff(rows.astype(int), axis=1) > 0).any():
            raise UserError("DTW series contain NaN or infinite values (other than padding)")
        if not rows[:, 0].all():
            raise UserError("DTW series contain NaN or infinite values (other than padding)")
        return X

    def fit(self, X: np.ndarray, y: np.ndarray) -> DtwOneNN:
        self.X_ = self._check(X)
        self.y_ = np.asarray(y)
        self.classes_ = np.unique(self.y_)
        return self

    def pairwise(self, X: np.ndarray, Y: np.ndarray | None = None) -> np.ndarray:
        kw = {}
        if self.sakoe_chiba_radius is not None:
            kw = {"global_constraint": "sakoe_chiba",
                  "sakoe_chiba_radius": self.sakoe_chiba_radius}
        return cdist_dtw(self._check(X), None if Y is None else self._check(Y), **kw)

    def predict(self, X: np.ndarray) -> np.ndarray:
        return self.y_[np.argmin(self.pairwise(X, self.X_), axis=1)]

