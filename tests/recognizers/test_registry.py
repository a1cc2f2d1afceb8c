"""Every registered recognizer keeps the scikit-learn contract (DESIGN.md: a new model
is tested by registering its name)."""

from __future__ import annotations

import pytest

import recognizers
from recognizers.check import check_recognizer


def test_every_registered_recognizer_imports():
    assert all(err is None for err in recognizers.REGISTRY.status().values())


@pytest.mark.parametrize("name", recognizers.names())
def test_registered_recognizer_conforms(name):
    check_recognizer(recognizers.get(name)())


def test_unknown_recognizer_lists_choices():
    from common.errors import UserError

    with pytest.raises(UserError, match="triplet-cnn"):
        recognizers.get("svm")
