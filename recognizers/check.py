"""`check_recognizer`: the scikit-learn contract every registered model must keep.

Each registered estimator class provides `example_data(seed) -> (X, y)` (a classmethod):
a small, learnable problem in its own input shape. The checks then clone it, fit it,
predict, score, refit for determinism, and — where X is a plain 2-D float matrix — run
scikit-learn's own common checks, so `Pipeline`, `clone` and `LeaveOneGroupOut` work on it.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.utils.estimator_checks import check_estimator


class RecognizerCheckError(AssertionError):
    pass


def _expect(condition: bool, message: str) -> None:
    if not condition:
        raise RecognizerCheckError(message)


def check_recognizer(estimator, X=None, y=None, sklearn_checks: bool = False,
                     min_accuracy: float = 0.6) -> None:
    """Raise `RecognizerCheckError` on the first breach of the estimator contract."""
    name = type(estimator).__name__
    if X is None:
        X, y = type(estimator).example_data(0)
    params = estimator.get_params()
    fresh = clone(estimator)
    _expect(fresh.get_params().keys() == params.keys(), f"{name}: clone changed params")
    try:
        fresh.predict(X[:2])
    except (NotFittedError, AttributeError, ValueError):
        pass
    else:
        raise RecognizerCheckError(f"{name}: predict worked before fit")
    _expect(fresh.fit(X, y) is fresh, f"{name}: fit must return self")
    pred = fresh.predict(X)
    _expect(len(pred) == len(X), f"{name}: predict gave {len(pred)} labels for {len(X)}")
    _expect(set(np.unique(pred)) <= set(np.unique(y)), f"{name}: predicted unknown labels")
    score = fresh.score(X, y)
    _expect(0.0 <= score <= 1.0, f"{name}: score {score} outside [0, 1]")
    _expect(score >= min_accuracy, f"{name}: training accuracy {score:.2f} < {min_accuracy}")
    if hasattr(fresh, "transform"):
        emb = np.asarray(fresh.transform(X))
        _expect(emb.ndim == 2 and len(emb) == len(X), f"{name}: transform shape {emb.shape}")
        _expect(bool(np.all(np.isfinite(emb))), f"{name}: transform gave NaN")
    again = clone(estimator).fit(X, y).predict(X)
    _expect(bool(np.array_equal(again, pred)), f"{name}: same data and params, other result")
    bad = np.array(X, dtype=float, copy=True)
    bad.flat[0] = np.nan
    try:
        clone(estimator).fit(bad, y)
    except ValueError:
        pass
    else:
        raise RecognizerCheckError(f"{name}: fit accepted NaN input")
    if sklearn_checks:
        check_estimator(clone(estimator))
