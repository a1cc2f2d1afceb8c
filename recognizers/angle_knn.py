"""k-NN on finger joint angles: the vision half of the AdaRL-MDF ensemble.

scikit-learn's `KNeighborsClassifier` does the work. Angles must be complete (NaN is a
`UserError`), unless `impute_missing=True`: then prediction answers a window with
angles missing as `missing` says. `"mean"` fills them with the training mean
(`SimpleImputer`), so k-NN alone still answers under occlusion — badly, which is why
the ensemble falls back on sEMG instead. `"seen"` finds the neighbours on the angles the
window has (scikit-learn's nan-Euclidean distance, rescaled to all 15): right where a
few angles are missing but the rest are clear, as when a recorder clamped the fingertips
of an open hand at the interaction box's edge and mean-filled angles would read curled
(the Leap evaluation scores such windows this way).
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.impute import SimpleImputer
from sklearn.neighbors import KNeighborsClassifier
from sklearn.utils.validation import check_is_fitted, validate_data

from common.errors import UserError
from common.params import check_ranges
from common.ranges import AT_LEAST_ONE, Range

MISSING = ("mean", "seen")


class AngleKNN(ClassifierMixin, BaseEstimator):
    """k nearest neighbours (Euclidean, degrees) on the 15 window-mean joint angles."""

    param_ranges: ClassVar[dict[str, Range]] = {"n_neighbors": AT_LEAST_ONE}

    def __init__(self, n_neighbors: int = 5, impute_missing: bool = False,
                 missing: Literal["mean", "seen"] = "mean") -> None:
        self.n_neighbors = n_neighbors
        self.impute_missing = impute_missing
        self.missing = missing

    def _check_missing(self) -> None:
        if self.missing not in MISSING:
            raise UserError(f"AngleKNN.missing: must be one of {', '.join(MISSING)}, got "
                            f"{self.missing!r}")

    def fit(self, X: np.ndarray, y: np.ndarray) -> AngleKNN:
        check_ranges(self)
        self._check_missing()
        try:
            X, y = validate_data(self, X, y, dtype=float)
        except ValueError as exc:
            raise UserError(f"k-NN training angles: {exc}") from None
        self.imputer_ = SimpleImputer(strategy="mean").fit(X)
        # brute force is the fastest for one window (faster than a k-d tree here); it
        # runs on OpenMP, so keep that to one thread on shared cores (the scenario
        # does): with more, thread hand-off cost up to 250 ms per window under load
        self.knn_ = KNeighborsClassifier(self.n_neighbors, algorithm="brute").fit(X, y)
        # fitting only stores X: both ways of answering stay ready for set_params
        self.seen_knn_ = KNeighborsClassifier(self.n_neighbors, algorithm="brute",
                                              metric="nan_euclidean").fit(X, y)
        self.classes_ = self.knn_.classes_
        return self

    @classmethod
    def example_data(cls, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Three hand shapes as 15 noisy joint angles (degrees), for the conformance check."""
        rng = np.random.default_rng(seed)
        shapes = rng.uniform(5.0, 100.0, (3, 15))
        y = np.repeat(np.array(["rock", "paper", "scissors"]), 20)
        return shapes[np.repeat(np.arange(3), 20)] + rng.normal(0.0, 3.0, (60, 15)), y

    def predict_proba(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        finite = "allow-nan" if self.impute_missing else True
        try:
            X = validate_data(self, X, reset=False, dtype=float, ensure_all_finite=finite)
        except ValueError as exc:
            raise UserError(f"k-NN angles: {exc}") from None
        self._check_missing()
        gaps = np.isnan(X).any(axis=1)
        if not gaps.any():
            return self.knn_.predict_proba(X)
        # a window missing every angle has nothing to compare: the training mean answers
        seen = gaps & ~np.isnan(X).all(axis=1) if self.missing == "seen" else np.zeros_like(gaps)
        out = self.knn_.predict_proba(self.imputer_.transform(X))
        if seen.any():
            out[seen] = self.seen_knn_.predict_proba(X[seen])
        return out

    def predict(self, X: np.ndarray) -> np.ndarray:
        proba = self.predict_proba(X)  # checks fitted before classes_ is read
        return self.classes_[np.argmax(proba, axis=1)]
