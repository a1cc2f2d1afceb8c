"""k-NN on finger joint angles: the vision half of the AdaRL-MDF ensemble.

scikit-learn's `KNeighborsClassifier` does the work; the estimator adds mean imputation
(`SimpleImputer`) so an occluded finger's NaN angle does not crash prediction — it then
votes with the training mean, which is exactly why k-NN alone degrades under occlusion
and the ensemble falls back on sEMG instead.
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
        if X.ndim != 2 or np.isnan(X).all(axis=0).any():
            raise UserError("k-NN needs 2-D angle features with every column seen at least once")
        self.pipeline_ = make_pipeline(
            SimpleImputer(strategy="mean"), KNeighborsClassifier(self.n_neighbors))
        self.pipeline_.fit(X, y)
        self.classes_ = self.pipeline_.classes_
        self.n_features_in_ = X.shape[1]
        return self

    def predict_proba(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        return self.pipeline_.predict_proba(np.asarray(X, dtype=float))

    def predict(self, X: np.ndarray) -> np.ndarray:
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]
