"""`common.stats`: means with their Student-t interval and paired differences, checked
against hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from common.stats import (
    Estimate,
    estimate,
    estimate_columns,
    paired_difference,
    paired_row,
    paired_rows,
    spread_row,
    t_quantile,
)

# Student t with 2 degrees of freedom has a closed-form quantile,
# t_p = (2p - 1) / sqrt(2p(1 - p)); at p = 0.975: 0.95 / sqrt(0.04875) = 4.302653
# (the printed tables' 4.303), so the 3-value intervals below are checked by hand.
T_975_DF2 = 0.95 / math.sqrt(2 * 0.975 * 0.025)


def test_t_quantile_is_the_tabulated_one():
    assert t_quantile(0.975, 2) == pytest.approx(T_975_DF2, rel=1e-12)
    assert t_quantile(0.975, 2) == pytest.approx(4.303, abs=5e-4)
    assert t_quantile(0.975, 4) == pytest.approx(2.776, abs=5e-4)  # five people
    assert t_quantile(0.975, 1) == pytest.approx(12.706, abs=5e-4)  # two seeds


def test_three_values_by_hand():
    # values 1, 2, 3: mean 6/3 = 2; squared deviations 1 + 0 + 1 = 2, over n - 1 = 2 → var 1,
    # sd 1; standard error 1/sqrt(3) = 0.577350; half width 4.302653 · 0.577350 = 2.484138
    e = estimate([1, 2, 3])
    assert (e.mean, e.sd, e.n) == (2.0, 1.0, 3)
    half = T_975_DF2 / math.sqrt(3)
    assert half == pytest.approx(2.484138, abs=1e-6)
    assert e.lo == pytest.approx(2 - half, rel=1e-12) and e.lo == pytest.approx(-0.484138,
                                                                                  abs=1e-6)
    assert e.hi == pytest.approx(2 + half, rel=1e-12) and e.hi == pytest.approx(4.484138,
                                                                                  abs=1e-6)
    assert e.half_width == pytest.approx(half, rel=1e-12) and e.level == 0.95


def test_teach_a_sign_rejection_over_three_seeds_by_hand():
    # the seeds 0, 1, 2: 0.888, 0.919, 0.931. Mean 2.738/3 = 0.912667; deviations
    # -0.024667, 0.006333, 0.018333; squares sum to 0.000984667, /2 = 0.000492333,
    # sd = 0.022189; se = 0.022189/sqrt(3) = 0.012811; half = 4.302653 · 0.012811 = 0.055120
    e = estimate([0.888, 0.919, 0.931])
    assert e.mean == pytest.approx(0.912667, abs=1e-6)
    assert e.sd == pytest.approx(0.022189, abs=1e-6)
    assert (e.lo, e.hi) == (pytest.approx(0.857547, abs=1e-5), pytest.approx(0.967787,
                                                                               abs=1e-5))
    # the 0.90 target lies inside: met or missed by luck, not beyond the spread
    assert e.against(0.90) == "inside"
    assert e.against(0.85) == "below" and e.against(0.97) == "above"
    assert f"{e:.3f}" == "0.913 ± 0.022 [0.858, 0.968] n=3"


def test_a_numpy_array_and_a_list_give_the_same_estimate():
    values = [0.81, 0.86, 0.79, 0.9, 0.84]
    assert estimate(np.array(values)) == estimate(values)


def test_one_value_has_no_sd_and_no_interval_not_zero():
    e = estimate([0.9])
    assert (e.mean, e.sd, e.lo, e.hi, e.n) == (0.9, None, None, None, 1)
    assert e.half_width is None and e.against(0.5) is None
    assert e.columns("acc") == {"acc.mean": 0.9, "acc.sd": None, "acc.ci95_lo": None,
                                "acc.ci95_hi": None, "acc.n": 1}
    assert f"{e:.2f}" == "0.90 (n=1)"


def test_equal_values_give_their_value_and_exactly_zero_spread():
    e = estimate([0.1, 0.1, 0.1])
    assert (e.mean, e.sd, e.lo, e.hi) == (0.1, 0.0, 0.1, 0.1)


def test_a_model_compared_with_itself_differs_by_zero_with_zero_width():
    accuracy = [0.833, 0.612, 0.957, 0.701, 0.889]
    d = paired_difference(accuracy, list(accuracy))
    assert (d.mean, d.sd, d.lo, d.hi, d.n) == (0.0, 0.0, 0.0, 0.0, 5)
    assert d.hi - d.lo == 0.0 and d.half_width == 0.0


def test_paired_difference_is_the_mean_of_per_unit_differences():
    # differences 0.1, 0.2, 0.3: mean 0.2, sd 0.1, half 4.302653 · 0.1/sqrt(3) = 0.248414
    a, b = [0.9, 0.8, 0.7], [0.8, 0.6, 0.4]
    d = paired_difference(a, b)
    assert d.mean == pytest.approx(0.2, abs=1e-12) and d.sd == pytest.approx(0.1, abs=1e-12)
    assert d.half_width == pytest.approx(0.248414, abs=1e-6)
    # pairing removes what the units share: unpaired, the same values overlap far more
    assert d.half_width < estimate(b).half_width


@pytest.mark.parametrize("a, b, named", [
    ([1.0, 2.0], [1.0], r"a \(2 values\) and b \(1 values\)"),
    ([1.0, float("nan")], [1.0, 2.0], r"a\[1\] is nan"),
    ([1.0, 2.0], [1.0, float("inf")], r"b\[1\] is inf"),
    ([], [], "a: no values"),
    ([1.0, "x"], [1.0, 2.0], r"a\[1\] is 'x', not a number"),
])
def test_bad_paired_inputs_raise_value_error_naming_them(a, b, named):
    with pytest.raises(ValueError, match=named):
        paired_difference(a, b)


def test_estimate_refuses_nan_and_empty_and_a_bad_level():
    with pytest.raises(ValueError, match=r"accuracy\[2\] is nan"):
        estimate([0.1, 0.2, float("nan")], what="accuracy")
    with pytest.raises(ValueError, match="no values"):
        estimate([])
    with pytest.raises(ValueError, match="level"):
        estimate([1, 2], level=95)


def test_other_levels_name_their_columns():
    e = estimate([1, 2, 3], level=0.9)
    assert e.hi - e.lo < estimate([1, 2, 3]).hi - estimate([1, 2, 3]).lo
    assert set(e.columns("x")) == {"x.mean", "x.sd", "x.ci90_lo", "x.ci90_hi", "x.n"}
    assert estimate_columns("x", None) == {"x.mean": None, "x.sd": None, "x.ci95_lo": None,
                                           "x.ci95_hi": None, "x.n": 0}


PEOPLE = [  # a leave-one-subject-out table: one row per held-out person, a column per model
    {"held_out_subject": 1, "emg": 0.90, "emg-td-lda": 0.80, "emg.not_adapted": 0.85},
    {"held_out_subject": 2, "emg": 0.80, "emg-td-lda": 0.60, "emg.not_adapted": 0.70},
    {"held_out_subject": 3, "emg": 0.70, "emg-td-lda": 0.40, "emg.not_adapted": 0.65},
]


def test_paired_row_from_a_per_person_table():
    row = paired_row(PEOPLE, "emg", "emg-td-lda", unit="held_out_subject")
    d = paired_difference([0.9, 0.8, 0.7], [0.8, 0.6, 0.4])
    assert row == {"a": "emg", "b": "emg-td-lda", "unit": "held_out_subject",
                   "mean_a": pytest.approx(0.8), "mean_b": pytest.approx(0.6),
                   **d.columns("diff")}
    same = paired_row(PEOPLE, "emg", "emg", unit="held_out_subject")
    assert (same["diff.mean"], same["diff.ci95_lo"], same["diff.ci95_hi"]) == (0.0, 0.0, 0.0)


def test_paired_rows_compare_every_column_with_the_baseline():
    rows = paired_rows(PEOPLE, ["emg", "emg-td-lda", "emg.not_adapted"], "emg-td-lda",
                       unit="held_out_subject")
    assert [(r["a"], r["b"]) for r in rows] == [("emg", "emg-td-lda"),
                                                ("emg.not_adapted", "emg-td-lda")]


def test_spread_row_gives_each_columns_spread_over_the_units():
    row = spread_row(PEOPLE, ["emg", "emg-td-lda"], unit="held_out_subject")
    assert row["unit"] == "held_out_subject"
    assert row["emg.mean"] == pytest.approx(0.8) and row["emg.sd"] == pytest.approx(0.1)
    assert row["emg-td-lda.n"] == 3
    assert row["emg.ci95_hi"] == pytest.approx(0.8 + T_975_DF2 * 0.1 / math.sqrt(3))


@pytest.mark.parametrize("rows, named", [
    ([*PEOPLE, {"held_out_subject": 3, "emg": 0.5, "emg-td-lda": 0.5}],
     "two rows for held_out_subject=3"),
    ([{"emg": 0.5, "emg-td-lda": 0.5}], "no unit column 'held_out_subject'"),
    ([{"held_out_subject": 4, "emg": 0.5}], "held_out_subject=4 has no value in column "
                                           "'emg-td-lda'"),
    ([{"held_out_subject": 5, "emg": float("nan"), "emg-td-lda": 0.5}],
     "held_out_subject=5, column 'emg' is nan"),
    ([], "no rows"),
])
def test_a_table_that_cannot_be_paired_is_refused_naming_the_unit(rows, named):
    with pytest.raises(ValueError, match=named):
        paired_row(rows, "emg", "emg-td-lda", unit="held_out_subject")


def test_estimate_is_a_frozen_value():
    e = estimate([1, 2])
    assert isinstance(e, Estimate)
    with pytest.raises(AttributeError):
        e.mean = 3  # type: ignore[misc]
