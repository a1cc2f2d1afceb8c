"""k-NN on finger joint angles: the vision half of the AdaRL-MDF ensemble.

scikit-learn's `KNeighborsClassifier` does the work. Training angles must be complete
(a NaN in `fit` is a `UserError`); at prediction a mean imputer (`SimpleImputer`) fills
an occluded finger's NaN angle with the training mean, so k-NN still answers — which is
exactly why k-NN alone degrades under occlusion and the ensemble falls back on sEMG.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.impute import SimpleImputer
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import make_pipeline
from sklearn.utils.validation import check_is_fitted

from common.errors import UserError


class AngleKNN(ClassifierMixin, BaseEstimator):
    """k nearest neighbours (Euclidean, degrees) on the 15 window-mean joint angles."""

    def __init__(self, n_neighbors: int = 5) -> None:
        self.n_neighbors = n_neighbors

    def fit(self, X: np.ndarray, y: np.ndarray) -> AngleKNN:
        X = np.asarray(X, dtype=float)
        if X.ndim != 2 or not np.all(np.isfinite(X)):
            raise UserError(f"k-NN training angles must be a finite 2-D array, got shape "
                            f"{X.shape} with {int(np.sum(~np.isfinite(X)))} NaN/inf values")
        self.pipeline_ = make_pipeline(
            SimpleImputer(strategy="mean"),
            # brute force: one window against a few thousand 15-D points beats a tree
            KNeighborsClassifier(self.n_neighbors, algorithm="brute"))
        self.pipeline_.fit(X, y)
        self.classes_ = self.pipeline_.classes_
        self.n_features_in_ = X.shape[1]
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
        return self.pipeline_.predict_proba(np.asarray(X, dtype=float))

    def predict(self, X: np.ndarray) -> np.ndarray:
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]
