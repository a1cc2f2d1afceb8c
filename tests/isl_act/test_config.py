"""The isl-act config: presets resolve, bad values name their field."""

from __future__ import annotations

import pytest

import scenarios
from common.errors import UserError

SCENARIO = scenarios.get("isl-act")


def test_presets_resolve():
    quick, paper = SCENARIO.make_config("quick"), SCENARIO.make_config("paper")
    assert quick.per_gesture < paper.per_gesture and len(paper.gestures) == 20
    assert SCENARIO.key_metric == "accuracy"


@pytest.mark.parametrize(("overrides", "message"), [
    ({"bins": "24"}, "field 'bins': 24 is not one of 18, 36"),
    ({"flow": "lucas"}, "field 'flow'"),
    ({"gestures": "go,wave"}, "field 'gestures': unknown gesture 'wave'"),
    ({"gestures": "go"}, "at least two different gestures"),
    ({"performers": "1"}, "at least 2"),
    ({"width": "50"}, "holds no 60×40 grid cell"),
])
def test_bad_values_name_the_field(overrides, message):
    with pytest.raises(UserError, match=message):
        SCENARIO.make_config("quick", overrides=overrides)
