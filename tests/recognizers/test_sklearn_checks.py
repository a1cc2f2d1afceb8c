"""Every registered recognizer passes scikit-learn's own estimator checks.

The checks feed small arbitrary feature matrices (1 to 10 columns), so each model is
checked as an instance that takes them: the sEMG models with one channel and a one-sample
EMG window (any column count is then a valid window), with tiny networks and few epochs
so the whole run stays fast. A model registered later is checked at its defaults unless
it gets an entry in `CHECK_PARAMS`.

What cannot apply is declared, not skipped silently: input needs in each estimator's
`__sklearn_tags__` (TripletCNN takes only 12×50 state images, so the data-driven checks
skip it and the data-free API checks below still run on it), and the one expected
failure, with its reason, in `EXPECTED_FAILURES`.
"""

from __future__ import annotations

from typing import Any

import pytest
from sklearn.utils import get_tags
from sklearn.utils.estimator_checks import (
    check_do_not_raise_errors_in_init_or_set_params,
    check_estimator_cloneable,
    check_estimator_repr,
    check_estimator_tags_renamed,
    check_get_params_invariance,
    check_mixin_order,
    check_no_attributes_set_in_init,
    check_parameters_default_constructible,
    check_set_params,
    check_valid_tag_types,
    parametrize_with_checks,
)

import recognizers
from recognizers.emg_classic import VARIANTS

TINY_EMG = {"n_channels": 1, "width": 4, "epochs": 3, "scale": 1.0}
CLASSIC = {"n_channels": 1, "n_estimators": 5}  # a small forest where there is one
CHECK_PARAMS: dict[str, dict[str, Any]] = {
    "emg-cnn": TINY_EMG,
    "emg-td-lda": {"n_channels": 1},  # a tabular column is one channel of one sample
    "triplet-cnn": {"width": 2, "embedding_dim": 8, "max_epochs": 2},
    **{name: CLASSIC for name in ("emg-classic", *VARIANTS)},
}
"""Registered name → parameters of the instance the checks run on (default: `cls()`)."""


def _instance(name: str) -> Any:
    if name == "fusion-ensemble":  # the EMG window is the last column, vision the rest
        cls = recognizers.get(name)
        return cls(emg=recognizers.get("emg-cnn")(**TINY_EMG), window=1)
    return recognizers.get(name)(**CHECK_PARAMS.get(name, {}))


INSTANCES = [_instance(name) for name in recognizers.names()]

EXPECTED_FAILURES: dict[str, dict[str, str]] = {
    "FusionEnsemble": {
        "check_estimators_nan_inf":
            "by design predict accepts NaN in the vision columns (a finger the camera "
            "did not see) and answers those rows from sEMG alone; fit does refuse NaN, "
            "and inf is refused everywhere, but the check wants predict to refuse NaN "
            "too, and allow_nan=True would claim fit takes NaN, which it does not",
    },
}


def _expected_failures(estimator: Any) -> dict[str, str]:
    return EXPECTED_FAILURES.get(type(estimator).__name__, {})


@parametrize_with_checks(INSTANCES, expected_failed_checks=_expected_failures,
                         xfail_strict=True)
def test_sklearn_compatible(estimator, check):
    check(estimator)


DATA_FREE_CHECKS = [
    check_estimator_cloneable, check_estimator_tags_renamed, check_valid_tag_types,
    check_estimator_repr, check_no_attributes_set_in_init, check_mixin_order,
    check_do_not_raise_errors_in_init_or_set_params, check_parameters_default_constructible,
    check_get_params_invariance, check_set_params,
]


@pytest.mark.parametrize("check", DATA_FREE_CHECKS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("name", [n for n, e in zip(recognizers.names(), INSTANCES,
                                                     strict=True)
                                  if not get_tags(e).input_tags.two_d_array])
def test_api_checks_of_models_outside_the_common_checks(name, check):
    """Models whose input the common checks cannot generate still keep the API rules
    that need no data (cloning, params, tags, repr)."""
    estimator = recognizers.get(name)(**CHECK_PARAMS.get(name, {}))
    check(type(estimator).__name__, estimator)


def test_only_triplet_cnn_is_outside_the_common_checks():
    """Declaring `two_d_array=False` skips every data-driven check: keep it the exception."""
    outside = {type(e).__name__ for e in INSTANCES if not get_tags(e).input_tags.two_d_array}
    assert outside == {"TripletCNN"}
