"""The sEMG field's classic pipelines: a feature set, standardisation and a classifier.

`EmgClassicPipeline(features=..., classifier=...)` is a scikit-learn `Pipeline` inside
(`pipeline_`: features → person standardisation → `StandardScaler` → classifier), over
the feature sets of `recognizers.emg_feature_sets` (Hudgins' TD `htd`, TD + AR(4) `tdar`,
Phinyomark's `ls9`, Al-Timemy's `tdpsd`; definitions as LibEMG, Eddy et al. 2023) and
three classifiers: `lda` (the field's default since Englehart & Hudgins 2003), an RBF
`svm` (probabilities by Platt scaling on held-out folds) and a random forest `rf`
(seeded). Each
combination is registered under its own name (`emg-htd-lda`, `emg-tdar-rf`,
`emg-ls9-svm`, … — classes whose feature set and classifier are fixed) and the class
itself as `emg-classic`, where both are parameters.

`adapt_features=True` turns on the oldest trick of the myoelectric-control field for a
new person: every person's features are standardised on that person's own windows.
`fit(X, y, groups)` z-scores each training person (`groups`: the person, or session, of
each window) on their own mean and standard deviation, and `adapt(X)` takes a new
person's statistics from their *unlabelled* windows — the same windows `EmgCNN.adapt`
(AdaBN) gets; before `adapt` a new person is standardised on the average training
person's statistics. With `adapt_features=False` (default) `groups` is ignored, features
are standardised once over all training windows, and `adapt` is a no-op returning self,
so a protocol calls `adapt` on every model alike.

`calibrate(X, y)` refits on the training windows plus a new person's labelled ones
(the person's windows standardised as their own group: on the statistics `adapt` took,
or on `X` itself when `adapt` has not run); classes the model never saw are refused.
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.calibration import CalibratedClassifierCV
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.ensemble import RandomForestClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC
from sklearn.utils.validation import check_is_fitted

from common.errors import UserError
from common.params import check_ranges
from common.ranges import AT_LEAST_ONE, NON_NEGATIVE, POSITIVE, Range
from recognizers.emg_feature_sets import FEATURE_SETS
from recognizers.emg_features import EmgClassifier, validate_windows

__all__ = [
    "CLASSIFIERS",
    "VARIANTS",
    "EmgClassicPipeline",
    "EmgFeatureSet",
    "PersonStandardiser",
]

CLASSIFIERS = ("lda", "svm", "rf")
SVM_FOLDS = 5
"""Folds of the SVM's probability calibration (fewer when a class has fewer windows)."""


class EmgFeatureSet(TransformerMixin, BaseEstimator):
    """Rows of flattened `[n_channels, W]` windows → one feature set's features."""

    def __init__(self, features: str = "htd", n_channels: int = 8, threshold: float = 0.0,
                 wamp_threshold: float = 10.0, power_floor: float = 0.0) -> None:
        self.features = features
        self.n_channels = n_channels
        self.threshold = threshold
        self.wamp_threshold = wamp_threshold
        self.power_floor = power_floor

    def fit(self, X: np.ndarray, y: np.ndarray | None = None) -> EmgFeatureSet:
        validate_windows(self, X, reset=True)
        return self

    def transform(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self, "n_features_in_")
        X, _ = validate_windows(self, X)
        x = X.reshape(len(X), self.n_channels, -1).astype(np.float64)
        return FEATURE_SETS[self.features](x, self.threshold, self.wamp_threshold,
                                           self.power_floor)


def _safe_scale(sd: np.ndarray, mean: np.ndarray) -> np.ndarray:
    """A constant feature keeps scale 1 (it becomes 0), as `StandardScaler` does."""
    return np.where(sd > 1e-9 * np.maximum(np.abs(mean), 1.0), sd, 1.0)


class PersonStandardiser(TransformerMixin, BaseEstimator):
    """Features z-scored on one person's statistics (`mean_`, `scale_`).

    `fit_transform(F, groups=...)` z-scores each group on its own statistics (the
    training people) and keeps the average person's (mean of the means, root mean
    square of the standard deviations) for anyone not yet seen; `adapt(F)` takes a new
    person's statistics from their features, which `transform` then uses."""

    def fit(self, F: np.ndarray, y: np.ndarray | None = None,
            groups: np.ndarray | None = None) -> PersonStandardiser:
        self.fit_transform(F, y, groups)
        return self

    def fit_transform(self, F: np.ndarray, y: np.ndarray | None = None,
                      groups: np.ndarray | None = None) -> np.ndarray:
        groups = np.zeros(len(F)) if groups is None else np.asarray(groups)
        out = np.empty_like(F, dtype=np.float64)
        means, variances = [], []
        for g in np.unique(groups):
            mask = groups == g
            mean, sd = F[mask].mean(axis=0), F[mask].std(axis=0)
            out[mask] = (F[mask] - mean) / _safe_scale(sd, mean)
            means.append(mean)
            variances.append(sd ** 2)
        self.mean_ = np.mean(means, axis=0)
        self.scale_ = _safe_scale(np.sqrt(np.mean(variances, axis=0)), self.mean_)
        return out

    def adapt(self, F: np.ndarray) -> PersonStandardiser:
        self.mean_ = F.mean(axis=0)
        self.scale_ = _safe_scale(F.std(axis=0), self.mean_)
        return self

    def transform(self, F: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        return (F - self.mean_) / self.scale_


class _ClassicBase(EmgClassifier):
    """What every classic pipeline does; the parameters are its subclasses'."""

    features: str
    classifier: str
    param_ranges: ClassVar[dict[str, Range]] = {
        "n_channels": AT_LEAST_ONE, "threshold": NON_NEGATIVE,
        "wamp_threshold": NON_NEGATIVE, "power_floor": NON_NEGATIVE, "C": POSITIVE,
        "n_estimators": AT_LEAST_ONE, "seed": NON_NEGATIVE}

    def _check_params(self) -> None:
        check_ranges(self)
        name = type(self).__name__
        if self.features not in FEATURE_SETS:
            raise UserError(f"{name}.features: must be one of {', '.join(FEATURE_SETS)}, "
                            f"got {self.features!r}")
        if self.classifier not in CLASSIFIERS:
            raise UserError(f"{name}.classifier: must be one of {', '.join(CLASSIFIERS)}, "
                            f"got {self.classifier!r}")
        if self.shrinkage not in ("auto", None):
            raise UserError(f"{name}.shrinkage: must be 'auto' or None, got "
                            f"{self.shrinkage!r}")

    def _classifier(self, y: np.ndarray) -> BaseEstimator:
        if self.classifier == "lda":  # the SVD solver (scikit-learn's and LibEMG's
            # default) copes with collinear features; shrinkage needs another solver
            return (LinearDiscriminantAnalysis() if self.shrinkage is None else
                    LinearDiscriminantAnalysis(solver="lsqr", shrinkage=self.shrinkage))
        if self.classifier == "svm":  # Platt scaling of the decision values, fitted on
            # the held-out folds of a stratified (unshuffled, so deterministic) k-fold
            fewest = int(np.unique(y, return_counts=True)[1].min())
            if fewest < 2:
                raise UserError("sEMG windows: the SVM's probability calibration needs at "
                                f"least 2 windows of every class, got {fewest}")
            folds = min(fewest, SVM_FOLDS)
            return CalibratedClassifierCV(SVC(kernel="rbf", C=self.C, gamma="scale"),
                                          method="sigmoid", cv=folds, ensemble=False)
        return RandomForestClassifier(n_estimators=self.n_estimators,
                                      random_state=self.seed, n_jobs=1)

    def _pipeline(self, y: np.ndarray) -> Pipeline:
        features = EmgFeatureSet(self.features, self.n_channels, self.threshold,
                                 self.wamp_threshold, self.power_floor)
        person = PersonStandardiser() if self.adapt_features else "passthrough"
        return Pipeline([("features", features), ("person", person),
                         ("scale", StandardScaler()), ("classifier", self._classifier(y))])

    def fit(self, X: np.ndarray, y: np.ndarray,
            groups: np.ndarray | None = None) -> _ClassicBase:
        """Fit afresh; with `adapt_features`, `groups` (a person or session per window)
        standardises each group's features on its own statistics."""
        self._check_params()
        X, y = validate_windows(self, X, y, reset=True)
        if groups is not None and np.shape(groups) != (len(X),):
            raise UserError(f"groups: {np.size(groups)} labels for {len(X)} windows")
        if len(np.unique(y)) < 2:
            raise UserError("sEMG windows: a classifier needs at least 2 classes, "
                            "got 1 class")
        self.pipeline_ = self._pipeline(y)
        F = self.pipeline_["features"].fit(X).transform(X)
        if self.adapt_features:  # each group z-scored on itself
            F = self.pipeline_["person"].fit_transform(F, groups=groups)
        # what the scaler and classifier learnt from, kept for `calibrate`
        self.train_features_, self.train_y_ = F, np.asarray(y)
        self.pipeline_[2:].fit(F, self.train_y_)
        self.classes_ = self.pipeline_.classes_
        self.adapted_ = False
        return self

    def adapt(self, X: np.ndarray) -> _ClassicBase:
        """With `adapt_features`: a new person's features are standardised from now on on
        the statistics of their unlabelled windows `X`; else nothing changes."""
        check_is_fitted(self)
        X, _ = validate_windows(self, X)
        if not self.adapt_features:
            return self
        if len(X) < 2:
            raise UserError(f"adapt(): standardising a person's features needs at least "
                            f"2 windows, got {len(X)}")
        self.pipeline_["person"].adapt(self.pipeline_["features"].transform(X))
        self.adapted_ = True
        return self

    def calibrate(self, X: np.ndarray, y: np.ndarray) -> _ClassicBase:
        """Refit on the training windows plus a new person's labelled `X, y`, theirs
        standardised as their own group (on `adapt`'s statistics, else on `X`'s, else —
        a single window — on the average training person's)."""
        check_is_fitted(self)
        X, y = validate_windows(self, X, y)
        unknown = set(np.unique(y)) - set(self.classes_)
        if unknown:
            raise UserError(f"cannot calibrate on unseen classes {sorted(unknown)}")
        F = self.pipeline_["features"].transform(X)
        if self.adapt_features:
            if not self.adapted_ and len(X) > 1:  # one window has no spread to take
                self.adapt(X)
            F = self.pipeline_["person"].transform(F)
        self.pipeline_[2:].fit(np.concatenate([self.train_features_, F]),
                               np.concatenate([self.train_y_, y]))
        return self

    def predict_proba(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        X, _ = validate_windows(self, X)
        return self.pipeline_.predict_proba(X)


FeatureName = Literal["htd", "tdar", "ls9", "tdpsd"]
ClassifierName = Literal["lda", "svm", "rf"]


class EmgClassicPipeline(_ClassicBase):
    """A classic sEMG pipeline; `features` ∈ htd, tdar, ls9, tdpsd and `classifier` ∈
    lda, svm, rf pick it (the registered `emg-<features>-<classifier>` fix both).

    `threshold` (input units, Myo counts): the step a zero crossing or slope sign change
    needs (0: every sign change counts, as LibEMG); `wamp_threshold`: the step a
    Willison amplitude counts (LS9); `power_floor`: the floor under TDPSD's log-power
    log(x² + ε) (0: LibEMG's ε = 2.2e-16; 1.0, one count², keeps a zero sample of
    integer Myo counts from reading as a spike of −36); `shrinkage`: the LDA's (None,
    the textbook LDA, or `"auto"`, Ledoit–Wolf); `C`: the SVM's; `n_estimators`: the
    forest's; `seed` seeds the forest (the SVM and the LDA draw nothing: unshuffled
    folds calibrate the SVM)."""

    def __init__(self, features: FeatureName = "htd", classifier: ClassifierName = "lda",
                 n_channels: int = 8, adapt_features: bool = False, threshold: float = 0.0,
                 wamp_threshold: float = 10.0, power_floor: float = 0.0,
                 shrinkage: str | None = None, C: float = 1.0, n_estimators: int = 100,
                 seed: int = 0) -> None:
        self.features = features
        self.classifier = classifier
        self.n_channels = n_channels
        self.adapt_features = adapt_features
        self.threshold = threshold
        self.wamp_threshold = wamp_threshold
        self.power_floor = power_floor
        self.shrinkage = shrinkage
        self.C = C
        self.n_estimators = n_estimators
        self.seed = seed


class _Fixed(_ClassicBase):
    """`EmgClassicPipeline` with the feature set and classifier fixed by the class."""

    def __init__(self, n_channels: int = 8, adapt_features: bool = False,
                 threshold: float = 0.0, wamp_threshold: float = 10.0,
                 power_floor: float = 0.0, shrinkage: str | None = None, C: float = 1.0,
                 n_estimators: int = 100, seed: int = 0) -> None:
        self.n_channels = n_channels
        self.adapt_features = adapt_features
        self.threshold = threshold
        self.wamp_threshold = wamp_threshold
        self.power_floor = power_floor
        self.shrinkage = shrinkage
        self.C = C
        self.n_estimators = n_estimators
        self.seed = seed


def _variant(features: str, classifier: str) -> type[_Fixed]:
    name = f"Emg{features.capitalize()}{classifier.capitalize()}"
    doc = (f"The `{features}` feature set → standardisation → `{classifier}` (registered as "
           f"`emg-{features}-{classifier}`); parameters as `EmgClassicPipeline`'s.")
    return type(name, (_Fixed,), {"features": features, "classifier": classifier,
                                  "__doc__": doc, "__module__": __name__,
                                  "__qualname__": name})


EmgHtdLda = _variant("htd", "lda")
EmgHtdSvm = _variant("htd", "svm")
EmgHtdRf = _variant("htd", "rf")
EmgTdarLda = _variant("tdar", "lda")
EmgTdarSvm = _variant("tdar", "svm")
EmgTdarRf = _variant("tdar", "rf")
EmgLs9Lda = _variant("ls9", "lda")
EmgLs9Svm = _variant("ls9", "svm")
EmgLs9Rf = _variant("ls9", "rf")
EmgTdpsdLda = _variant("tdpsd", "lda")
EmgTdpsdSvm = _variant("tdpsd", "svm")
EmgTdpsdRf = _variant("tdpsd", "rf")

VARIANTS: dict[str, type[_Fixed]] = {
    f"emg-{cls.features}-{cls.classifier}": cls
    for cls in (EmgHtdLda, EmgHtdSvm, EmgHtdRf, EmgTdarLda, EmgTdarSvm, EmgTdarRf,
                EmgLs9Lda, EmgLs9Svm, EmgLs9Rf, EmgTdpsdLda, EmgTdpsdSvm, EmgTdpsdRf)}
"""Registered name → class (each registered in `recognizers/__init__.py`)."""
