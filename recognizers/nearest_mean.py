"""Euclidean nearest-mean classifier (paper §3.2) and the 1-NN it is compared with.

The paper keeps one mean feature vector per gesture class and assigns a test gesture to
the class whose mean is nearest in Euclidean distance. `NearestMeanClassifier` computes
what scikit-learn's `NearestCentroid` does with that metric (the class means, checked
equal in the tests) without its within-class spread, which it does not need and which
warns when a class has one training video; it adds `distances`, because `hri classify`
prints how far the winning mean is. `OneNearestNeighbour` keeps every training
sample instead (scikit-learn's `KNeighborsClassifier`, k = 1): it can follow a class
whose samples form several clusters (performers who sign differently) but also follows
any single outlier.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import cdist
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.neighbors import KNeighborsClassifier
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data


def example_histograms(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Three gestures as noisy 18-bin direction histograms (each row sums to 1), for the
    conformance check: a small problem in the recognisers' real input shape."""
    rng = np.random.default_rng(seed)
    peaks = {"right": 0, "up": 4.5, "down": 13.5}
    bins = np.arange(18)
    rows, labels = [], []
    for name, peak in peaks.items():
        distance = np.minimum(np.abs(bins - peak), 18 - np.abs(bins - peak))
        shape = np.exp(-0.5 * distance**2)
        for _ in range(15):
            h = np.clip(shape + rng.normal(0.0, 0.15, 18), 0.0, None)
            rows.append(h / h.sum())
            labels.append(name)
    return np.array(rows), np.array(labels)


class NearestMeanClassifier(ClassifierMixin, BaseEstimator):
    """One mean per class; predict the class of the nearest mean (Euclidean)."""

    example_data = staticmethod(example_histograms)

    def fit(self, X: np.ndarray, y: np.ndarray) -> NearestMeanClassifier:
        X, y = validate_data(self, X, y)
        check_classification_targets(y)
        self.classes_, index = np.unique(y, return_inverse=True)
        self.means_ = np.stack([X[index == k].mean(axis=0) for k in range(len(self.classes_))])
        return self

    def distances(self, X: np.ndarray) -> np.ndarray:
        """Euclidean distance of each sample to each class mean → `float[n, n_classes]`."""
        check_is_fitted(self)
        X = validate_data(self, X, reset=False)
        return cdist(X, self.means_)

    def predict(self, X: np.ndarray) -> np.ndarray:
        nearest = np.argmin(self.distances(X), axis=1)
        return self.classes_[nearest]


class OneNearestNeighbour(ClassifierMixin, BaseEstimator):
    """The class of the single nearest training sample (Euclidean)."""

    example_data = staticmethod(example_histograms)

    def fit(self, X: np.ndarray, y: np.ndarray) -> OneNearestNeighbour:
        X, y = validate_data(self, X, y)
        self.neighbours_ = KNeighborsClassifier(n_neighbors=1).fit(X, y)
        self.classes_ = self.neighbours_.classes_
        return self

    def distances(self, X: np.ndarray) -> np.ndarray:
        """Distance of each sample to the nearest training sample of each class."""
        check_is_fitted(self)
        X = validate_data(self, X, reset=False)
        train = self.neighbours_._fit_X
        labels = self.neighbours_.classes_[self.neighbours_._y]
        full = cdist(X, train)
        return np.stack([full[:, labels == c].min(axis=1) for c in self.classes_], axis=1)

    def predict(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        return self.neighbours_.predict(validate_data(self, X, reset=False))
