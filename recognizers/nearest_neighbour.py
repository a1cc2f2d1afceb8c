"""The baselines the triplet CNN must beat, under the same one-shot protocol.

- `RawOneNN`: Euclidean 1-NN on the state images themselves (no learning at all).
- `DtwOneNN`: dynamic time warping 1-NN on the raw 12-channel series (tslearn's DTW,
  compiled over all pairs on every core in `metrics.dtw_distances` when unconstrained),
  which copes with speed and timing differences by itself. Series are decimated to
  `step`-th frames first (DTW is quadratic in length; 30 Hz keeps every movement).

Both expose `pairwise(X, Y=None)` like the CNN, so the n-way evaluator treats all three
the same way.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin, TransformerMixin
from sklearn.utils import Tags
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import (
    check_array,
    check_is_fitted,
    check_X_y,
    validate_data,
)

from common.errors import UserError
from common.params import check_ranges
from common.ranges import NON_NEGATIVE, Range
from recognizers.metrics import dtw_distances, euclidean_distances

FLOATS = (np.float64, np.float32)
"""Float input keeps its precision (state images are float32); anything else → float64."""


def series_dataset(series: list[np.ndarray], step: int = 1) -> np.ndarray:
    """Ragged frames × channels series → tslearn's NaN-padded (n, T, channels) array."""
    from tslearn.utils import to_time_series_dataset  # here: see `DtwOneNN.pairwise`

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


def _rows(X: np.ndarray) -> np.ndarray:
    """Samples of any shape (state images `(n, 12, 50)`, `(n, 12, 50, C)`, or already flat
    rows) → one row per sample, so the embedders compare them as vectors."""
    if getattr(X, "ndim", 2) > 2:
        X = np.asarray(X)
        return X.reshape(len(X), -1)
    return X


class RawOneNN(ClassifierMixin, TransformerMixin, BaseEstimator):
    """Euclidean nearest neighbour on flattened state images (or any flat feature rows).

    `transform` is the identity embedding (the flattened rows, float32 kept), so the n-way
    evaluator treats it like a learnt embedder; `pairwise` needs no fit.
    """

    def __sklearn_tags__(self) -> Tags:
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True  # state images, flattened by `_rows`
        tags.transformer_tags.preserves_dtype = ["float64", "float32"]
        return tags

    @classmethod
    def example_data(cls, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        from recognizers.state_image import state_image

        series, labels = toy_series(seed)
        return np.stack([state_image(s) for s in series]), labels

    def _validate(self, X: np.ndarray) -> np.ndarray:
        """Flat float rows; once fitted, also as wide as the training rows."""
        try:
            if hasattr(self, "X_"):
                return validate_data(self, _rows(X), reset=False, dtype=FLOATS)
            return check_array(_rows(X), dtype=FLOATS)
        except ValueError as exc:
            raise UserError(f"1-NN samples: {exc}") from None

    def fit(self, X: np.ndarray, y: np.ndarray) -> RawOneNN:
        try:
            self.X_, self.y_ = validate_data(self, _rows(X), y, dtype=FLOATS)
            check_classification_targets(self.y_)
        except ValueError as exc:
            raise UserError(f"1-NN training samples: {exc}") from None
        self.classes_ = np.unique(self.y_)
        return self

    def transform(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        return self._validate(X)

    def pairwise(self, X: np.ndarray, Y: np.ndarray | None = None) -> np.ndarray:
        """Euclidean distance between every row of X and every row of Y (or X)."""
        # a fixed metric: comparing two sets needs no training data, so no fit either
        return euclidean_distances(self._validate(X), None if Y is None else self._validate(Y))

    def predict(self, X: np.ndarray) -> np.ndarray:
        rows = self.transform(X)  # checks fitted before y_ is read
        return self.y_[np.argmin(euclidean_distances(rows, self.X_), axis=1)]


class DtwOneNN(ClassifierMixin, BaseEstimator):
    """DTW nearest neighbour on NaN-padded series (n, T, channels), see `series_dataset`.

    A 2-D `X` is n one-frame series (one row of channel values each): DTW between single
    frames is the Euclidean distance, and that is the matrix scikit-learn's checks feed.
    So `n_features_in_` is the channel count; series lengths may differ between fit and
    predict, which is the point of DTW. NaN is accepted only as tslearn's padding (whole
    frames after the last real one), not as missing values, hence `allow_nan` is False.
    """

    param_ranges: ClassVar[dict[str, Range]] = {"sakoe_chiba_radius": NON_NEGATIVE}
    input_kind: ClassVar[str] = "series"
    """What a scenario feeds it: joint-angle series (teach-a-sign's baselines read it)."""

    def __init__(self, sakoe_chiba_radius: int | None = None) -> None:
        self.sakoe_chiba_radius = sakoe_chiba_radius

    def __sklearn_tags__(self) -> Tags:
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True
        return tags

    @classmethod
    def example_data(cls, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        series, labels = toy_series(seed)
        return series_dataset(series), labels

    def _check(self, X: np.ndarray, reset: bool | None = None) -> np.ndarray:
        """Validated (n, T, channels) series; `reset` True/False sets/checks the channel
        count against the fit, None (a bare `pairwise`) checks nothing against it."""
        try:
            X = check_array(X, allow_nd=True, dtype=np.float64, ensure_all_finite=False,
                            input_name="X")
        except ValueError as exc:
            raise UserError(f"DTW series: {exc}") from None
        if X.ndim == 2:
            X = X[:, None, :]
        if X.ndim != 3:
            raise UserError(f"DTW expects series of shape (n, frames, channels), got {X.shape}")
        finite = np.isfinite(X)
        rows = finite.all(axis=2)
        # NaN is only allowed as tslearn's padding: whole frames, after the last real one
        if ((finite.any(axis=2) != rows).any() or (np.diff(rows.astype(int), axis=1) > 0).any()
                or not rows[:, 0].all()):
            raise UserError("DTW series: Input X contains NaN or infinity (other than the "
                            "padding after a series' last frame)")
        if reset:
            self.n_features_in_ = X.shape[2]
        elif reset is False and X.shape[2] != self.n_features_in_:
            raise UserError(f"DTW series: X has {X.shape[2]} features, but "
                            f"{type(self).__name__} is expecting {self.n_features_in_} "
                            f"features as input (channels per frame)")
        return X

    def fit(self, X: np.ndarray, y: np.ndarray) -> DtwOneNN:
        check_ranges(self)
        try:  # y: present, 1-D, finite, as long as X; X's padding is checked by _check
            X, y = check_X_y(X, y, allow_nd=True, dtype=np.float64, ensure_all_finite=False,
                             estimator=self)
            check_classification_targets(y)
        except ValueError as exc:
            raise UserError(f"DTW training series: {exc}") from None
        self.X_ = self._check(X, reset=True)
        self.y_ = y
        self.classes_ = np.unique(self.y_)
        return self

    def pairwise(self, X: np.ndarray, Y: np.ndarray | None = None) -> np.ndarray:
        """DTW distance between every series of X and every series of Y (or X)."""
        fitted = True if hasattr(self, "X_") else None
        kw = {}
        if self.sakoe_chiba_radius is not None:
            kw = {"global_constraint": "sakoe_chiba",
                  "sakoe_chiba_radius": self.sakoe_chiba_radius}
        X = self._check(X, reset=None if fitted is None else False)
        Y = None if Y is None else self._check(Y, reset=None if fitted is None else False)
        if not kw:  # tslearn's DTW compiled over all pairs on all cores (34× tslearn)
            return dtw_distances(X, Y)
        # imported where used: tslearn (and the numba it loads) costs every process that
        # imports this module about half a second, a fold's worker among them, which
        # trains a CNN and never computes a DTW distance
        from tslearn.metrics import cdist_dtw

        return cdist_dtw(X, Y, **kw)

    def predict(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        return self.y_[np.argmin(self.pairwise(X, self.X_), axis=1)]
