"""The AdaRL-MDF ensemble: k-NN on joint angles fused with the DCNN on sEMG.

Both members give class probabilities; the ensemble averages them with weight
`vision_weight` on the k-NN. A row whose angles are incomplete (fingers occluded, hand
lost) gets the DCNN's answer alone — the reason the paper fuses two sensors: the armband
does not care what the camera can see. Input rows are fused windows
(`recognizers.rps_windows`: 15 angles, then 8×W EMG).
"""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.utils.validation import check_is_fitted

from recognizers.angle_knn import AngleKNN
from recognizers.emg_cnn import EmgCNN, emg_example
from recognizers.rps_windows import WINDOW, split_fused


class FusionEnsemble(ClassifierMixin, BaseEstimator):
    """`{f(s, Θs); f(φ, Θφ)}` — DCNN on sEMG `s` and k-NN on angles `φ`."""

    def __init__(self, n_neighbors: int = 5, cnn_epochs: int = 12, cnn_width: int = 16,
                 cnn_lr: float = 3e-3, vision_weight: float = 0.5, window: int = WINDOW,
                 seed: int = 0) -> None:
        self.n_neighbors = n_neighbors
        self.cnn_epochs = cnn_epochs
        self.cnn_width = cnn_width
        self.cnn_lr = cnn_lr
        self.vision_weight = vision_weight
        self.window = window
        self.seed = seed

    def make_dcnn(self) -> EmgCNN:
        return EmgCNN(width=self.cnn_width, epochs=self.cnn_epochs, lr=self.cnn_lr,
                      seed=self.seed)

    @classmethod
    def example_data(cls, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Fused rows: the k-NN example's angles beside the DCNN example's EMG windows."""
        angles, y = AngleKNN.example_data(seed)
        emg, _ = emg_example(seed)  # same class order as the angles
        return np.concatenate([angles, emg], axis=1).astype(np.float32), y

    def fit(self, X: np.ndarray, y: np.ndarray) -> FusionEnsemble:
        """Fit both members; training windows must be fully tracked (no NaN angles)."""
        angles, emg = split_fused(X, self.window)
        y = np.asarray(y)
        self.knn_ = AngleKNN(self.n_neighbors).fit(angles, y)
        self.dcnn_ = self.make_dcnn().fit(emg, y)
        self.classes_ = self.dcnn_.classes_
        return self

    def assemble(self, knn: AngleKNN, dcnn: EmgCNN) -> FusionEnsemble:
        """An ensemble with these parameters around two already fitted members."""
        out = clone(self)
        out.knn_, out.dcnn_, out.classes_ = knn, dcnn, dcnn.classes_
        return out

    def with_dcnn(self, dcnn: EmgCNN) -> FusionEnsemble:
        """A new ensemble: the same k-NN, a retrained DCNN (Algorithm 1, line 6)."""
        return self.assemble(self.knn_, dcnn)

    def vision_available(self, X: np.ndarray) -> np.ndarray:
        angles, _ = split_fused(X, self.window)
        return ~np.isnan(angles).any(axis=1)

    def member_proba(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(k-NN probabilities, DCNN probabilities, rows where vision is complete)."""
        check_is_fitted(self)
        angles, emg = split_fused(X, self.window)
        seen = ~np.isnan(angles).any(axis=1)
        p_vision = np.zeros((len(X), len(self.classes_)))
        if seen.any():
            cols = np.searchsorted(self.classes_, self.knn_.classes_)
            p_vision[np.ix_(seen, cols)] = self.knn_.predict_proba(angles[seen])
        return p_vision, self.dcnn_.predict_proba(emg), seen

    def predict_proba(self, X: np.ndarray) -> np.ndarray:
        p_vision, p_semg, seen = self.member_proba(X)
        w = np.where(seen, self.vision_weight, 0.0)[:, None]
        return w * p_vision + (1.0 - w) * p_semg

    def predict(self, X: np.ndarray) -> np.ndarray:
        proba = self.predict_proba(X)  # checks fitted before classes_ is read
        return self.classes_[np.argmax(proba, axis=1)]
