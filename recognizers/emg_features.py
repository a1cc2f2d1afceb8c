"""The sEMG field's textbook baseline: time-domain features per channel and an LDA.

Hudgins' set plus RMS — mean absolute value, root mean square, waveform length, zero
crossings and slope sign changes of each channel — standardised and fed to a linear
discriminant. It is what a DCNN has to beat to be worth its cost, so it is scored beside
it in every sEMG protocol. Zero crossings and slope sign changes count only steps larger
than `threshold` (in the input's units, Myo counts by default): below that the signal is
quantisation noise and the counts would measure the noise, not the muscle.

`validate_windows` is the shared edge of both sEMG models: windows `[n, channels, W]` or
the same rows flattened channel-major, bad input a `UserError` naming what was wrong.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin, TransformerMixin
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils import Tags
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data

from common.errors import UserError
from common.params import check_ranges
from common.ranges import AT_LEAST_ONE, NON_NEGATIVE, Range

FEATURES = ("mav", "rms", "wl", "zc", "ssc")


def validate_windows(est: Any, X: Any, y: Any = "no_validation",
                     reset: bool = False) -> tuple[np.ndarray, np.ndarray | None]:
    """2-D float32 rows (3-D windows flattened) for `est` (its `n_channels`), with
    `n_features_in_` kept; a `UserError` (a `ValueError`) keeps scikit-learn's wording."""
    if getattr(X, "ndim", 0) == 3:
        X = np.asarray(X)
        if X.shape[1] != est.n_channels:
            raise UserError(f"sEMG windows must be [n, {est.n_channels}, samples], "
                            f"got {X.shape}")
        X = X.reshape(X.shape[0], X.shape[1] * X.shape[2])
    try:
        if isinstance(y, str):
            X = validate_data(est, X, reset=reset, dtype=np.float32)
        else:
            X, y = validate_data(est, X, y, reset=reset, dtype=np.float32)
            check_classification_targets(y)
    except ValueError as exc:
        raise UserError(f"sEMG windows: {exc}") from None
    if X.shape[1] % est.n_channels:
        raise UserError(f"sEMG rows must have a multiple of {est.n_channels} "
                        f"columns, got {X.shape[1]}")
    return X, None if isinstance(y, str) else y


def emg_example(seed: int, n: int = 20, size: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """`n` windows per class: white noise scaled by a class's per-channel amplitudes."""
    rng = np.random.default_rng(seed)
    patterns = rng.uniform(5.0, 60.0, (3, 8))
    k = np.repeat(np.arange(3), n)
    X = np.round(rng.normal(0.0, 1.0, (3 * n, 8, size)) * patterns[k][:, :, None])
    labels = np.array(["rock", "paper", "scissors"])
    return np.clip(X, -128, 127).reshape(3 * n, -1).astype(np.float32), labels[k]


def td_features(windows: np.ndarray, threshold: float = 1.0) -> np.ndarray:
    """`[n, channels, W]` → `[n, 5·channels]`: MAV, RMS, WL, ZC, SSC blocks (channel order
    within each); counts are per sample step, so windows of any length compare."""
    x = np.asarray(windows, dtype=np.float64)
    steps = max(x.shape[2] - 1, 1)
    dx = np.diff(x, axis=2)
    mav = np.abs(x).mean(axis=2)
    rms = np.sqrt((x ** 2).mean(axis=2))
    wl = np.abs(dx).sum(axis=2) / steps
    zc = ((x[:, :, :-1] * x[:, :, 1:] < 0) & (np.abs(dx) >= threshold)).sum(axis=2) / steps
    turn = dx[:, :, :-1] * dx[:, :, 1:] < 0
    big = (np.abs(dx[:, :, :-1]) >= threshold) | (np.abs(dx[:, :, 1:]) >= threshold)
    ssc = (turn & big).sum(axis=2) / steps
    return np.concatenate([mav, rms, wl, zc, ssc], axis=1)


class TDFeatures(TransformerMixin, BaseEstimator):
    """Rows of flattened `[n_channels, W]` windows → their time-domain features."""

    def __init__(self, n_channels: int = 8, threshold: float = 1.0) -> None:
        self.n_channels = n_channels
        self.threshold = threshold

    def fit(self, X: np.ndarray, y: np.ndarray | None = None) -> TDFeatures:
        validate_windows(self, X, reset=True)
        return self

    def transform(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self, "n_features_in_")
        X, _ = validate_windows(self, X)
        return td_features(X.reshape(len(X), self.n_channels, -1), self.threshold)


class EmgClassifier(ClassifierMixin, BaseEstimator):
    """What every sEMG classifier here shares: the conformance checks' example windows, and
    `predict` as the most probable class of `predict_proba`."""

    @classmethod
    def example_data(cls, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Three activation patterns over 8 channels as noisy 8×100 windows, flattened."""
        return emg_example(seed)

    def __sklearn_tags__(self) -> Tags:
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True  # [n, n_channels, samples] windows as well
        # features or a few epochs of a convolution over arbitrary tabular columns (what the
        # common checks feed them) are not held to a real classifier's 0.83 training
        # accuracy: energies, lengths and counts drop the columns' signs
        tags.classifier_tags.poor_score = True
        return tags

    def predict(self, X: np.ndarray) -> np.ndarray:
        proba = self.predict_proba(X)  # checks fitted before classes_ is read
        return self.classes_[np.argmax(proba, axis=1)]


class EmgTdLda(EmgClassifier):
    """TD features → standardisation → LDA (a `Pipeline`, kept as `pipeline_`).

    `calibrate(X, y)` is how a linear baseline meets a new person: refit on its training
    windows plus theirs (the training windows are kept for that).
    `shrinkage=None` (default) is the unregularised textbook LDA; `"auto"` (Ledoit–Wolf)
    keeps the covariance well conditioned when channels are silent or collinear.
    """

    param_ranges: ClassVar[dict[str, Range]] = {"n_channels": AT_LEAST_ONE,
                                                "threshold": NON_NEGATIVE}

    def __init__(self, n_channels: int = 8, threshold: float = 1.0,
                 shrinkage: str | None = None) -> None:
        self.n_channels = n_channels
        self.threshold = threshold
        self.shrinkage = shrinkage

    def _pipeline(self) -> Pipeline:
        if self.shrinkage not in ("auto", None):
            raise UserError(f"EmgTdLda.shrinkage: must be 'auto' or None, got "
                            f"{self.shrinkage!r}")
        return Pipeline([("td", TDFeatures(self.n_channels, self.threshold)),
                         ("scale", StandardScaler()),
                         ("lda", LinearDiscriminantAnalysis(solver="lsqr",
                                                            shrinkage=self.shrinkage))])

    def fit(self, X: np.ndarray, y: np.ndarray) -> EmgTdLda:
        check_ranges(self)
        X, y = validate_windows(self, X, y, reset=True)
        if len(np.unique(y)) < 2:
            raise UserError("sEMG windows: an LDA needs at least 2 classes, got 1 class")
        self.train_X_, self.train_y_ = X, np.asarray(y)
        self.pipeline_ = self._pipeline().fit(X, self.train_y_)
        self.classes_ = self.pipeline_.classes_
        return self

    def calibrate(self, X: np.ndarray, y: np.ndarray) -> EmgTdLda:
        """Refit on the training windows plus the new person's labelled `X, y`."""
        check_is_fitted(self)
        X, y = validate_windows(self, X, y)
        unknown = set(np.unique(y)) - set(self.classes_)
        if unknown:
            raise UserError(f"cannot calibrate on unseen classes {sorted(unknown)}")
        self.pipeline_ = self._pipeline().fit(np.concatenate([self.train_X_, X]),
                                              np.concatenate([self.train_y_, y]))
        return self

    def predict_proba(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        X, _ = validate_windows(self, X)
        return self.pipeline_.predict_proba(X)
