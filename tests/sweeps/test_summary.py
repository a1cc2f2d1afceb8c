"""The sweep summary's spread: mean, SD and t interval per metric over seeds, and paired
differences between a grid axis's values seed by seed (on hand-made manifests)."""

from __future__ import annotations

import csv
import json
import math

import pytest

from common.stats import estimate, paired_difference
from console.sweeps.summary import summarize, write_summary

T_975_DF2 = 0.95 / math.sqrt(2 * 0.975 * 0.025)  # Student t, 2 df (see test_stats.py)

ACCURACY = {  # (emg, seed) -> accuracy; emg-td-lda is 0.1, 0.2, 0.3 below emg-cnn
    ("emg-cnn", 0): 0.9, ("emg-cnn", 1): 0.8, ("emg-cnn", 2): 0.7,
    ("emg-td-lda", 0): 0.8, ("emg-td-lda", 1): 0.6, ("emg-td-lda", 2): 0.4,
}


def cell(status: str = "ok", metrics: dict | None = None, **values) -> dict:
    return {"values": values, "status": status, "run_dir": "", "metrics": metrics or {}}


def manifest(cells: list[dict], grid: dict, key_metric: str = "accuracy") -> dict:
    return {"scenario": "rps-match", "key_metric": key_metric, "grid": grid, "cells": cells}


def model_sweep(**overrides) -> dict:
    cells = [cell(emg=m, seed=s, metrics={"accuracy": a, "wall_time_s": 1.0 + s})
             for (m, s), a in ACCURACY.items()]
    cells += [cell(emg="emg-cnn+lda", seed=s, metrics={"accuracy": 0.5}) for s in (0, 1)]
    cells.append(cell("failed", emg="emg-cnn+lda", seed=2))
    return manifest(cells, {"emg": ["emg-cnn", "emg-td-lda", "emg-cnn+lda"],
                            "seed": [0, 1, 2]}, **overrides)


def test_each_metric_has_mean_sd_interval_and_n_over_seeds():
    rows = {r["emg"]: r for r in summarize(model_sweep())["rows"]}
    cnn = rows["emg-cnn"]
    # 0.9, 0.8, 0.7: mean 0.8, sd 0.1, half width 4.302653 · 0.1/sqrt(3) = 0.248414
    assert cnn["accuracy.mean"] == pytest.approx(0.8) and cnn["accuracy.sd"] == pytest.approx(
        0.1)
    assert cnn["accuracy.ci95_lo"] == pytest.approx(0.8 - 0.248414, abs=1e-6)
    assert cnn["accuracy.ci95_hi"] == pytest.approx(0.8 + T_975_DF2 * 0.1 / math.sqrt(3))
    assert cnn["accuracy.n"] == 3 and cnn["seeds"] == "0+1+2"
    assert cnn["wall_time_s.mean"] == 2.0
    # the failed seed is left out: two equal values, sd 0 and a zero-width interval
    both = rows["emg-cnn+lda"]
    assert (both["accuracy.n"], both["accuracy.sd"], both["accuracy.ci95_lo"],
            both["accuracy.ci95_hi"]) == (2, 0.0, 0.5, 0.5)
    assert both["wall_time_s.n"] == 0 and both["wall_time_s.mean"] is None


def test_one_seed_leaves_sd_and_interval_empty():
    summary = summarize(manifest([cell(width=32, seed=0, metrics={"accuracy": 0.7})],
                                 {"width": [32], "seed": [0]}))
    (row,) = summary["rows"]
    assert row["accuracy.mean"] == 0.7 and row["accuracy.n"] == 1
    assert row["accuracy.sd"] is row["accuracy.ci95_lo"] is row["accuracy.ci95_hi"] is None
    assert summary["paired"] == []  # one value: nothing to compare


def test_nan_metrics_are_left_out_and_counted_in_n():
    cells = [cell(seed=s, metrics={"accuracy": v}) for s, v in enumerate([0.5, math.nan, 0.7])]
    (row,) = summarize(manifest(cells, {"seed": [0, 1, 2]}))["rows"]
    assert row["accuracy.n"] == 2 and row["accuracy.mean"] == pytest.approx(0.6)


def test_paired_differences_of_the_key_metric_against_the_first_value_per_seed():
    summary = summarize(model_sweep())
    assert summary["paired_metrics"] == ["accuracy"]
    lda, both = summary["paired"]
    expected = paired_difference([0.8, 0.6, 0.4], [0.9, 0.8, 0.7])
    assert lda == {"axis": "emg", "emg": "emg-td-lda", "baseline": "emg-cnn",
                   "metric": "accuracy", "seeds": "0+1+2", "mean": pytest.approx(0.6),
                   "baseline_mean": pytest.approx(0.8), **expected.columns("diff")}
    assert lda["diff.mean"] == pytest.approx(-0.2) and lda["diff.sd"] == pytest.approx(0.1)
    # only the seeds ok on both sides are paired (seed 2 failed for emg-cnn+lda)
    assert both["seeds"] == "0+1" and both["diff.n"] == 2
    assert both["baseline_mean"] == pytest.approx(estimate([0.9, 0.8]).mean)


def test_a_value_compared_with_itself_is_zero_with_zero_width():
    cells = [cell(emg=m, seed=s, metrics={"accuracy": a})
             for m in ("emg-cnn", "emg-cnn-copy") for (k, s), a in ACCURACY.items()
             if k == "emg-cnn"]
    (row,) = summarize(manifest(cells, {"emg": ["emg-cnn", "emg-cnn-copy"],
                                        "seed": [0, 1, 2]}))["paired"]
    assert (row["diff.mean"], row["diff.sd"], row["diff.ci95_lo"], row["diff.ci95_hi"],
            row["diff.n"]) == (0.0, 0.0, 0.0, 0.0, 3)


def test_two_axes_pair_along_each_with_the_other_held_fixed():
    cells = [cell(emg=m, gamma=g, seed=s, metrics={"accuracy": a + g})
             for g in (0.1, 0.5) for (m, s), a in ACCURACY.items()]
    summary = summarize(manifest(cells, {"emg": ["emg-cnn", "emg-td-lda"],
                                         "gamma": [0.1, 0.5], "seed": [0, 1, 2]}))
    pairs = [(r["axis"], r["emg"], r["gamma"], r["baseline"]) for r in summary["paired"]]
    assert pairs == [("emg", "emg-td-lda", "0.1", "emg-cnn"),
                     ("emg", "emg-td-lda", "0.5", "emg-cnn"),
                     ("gamma", "emg-cnn", "0.5", "0.1"), ("gamma", "emg-td-lda", "0.5", "0.1")]
    gamma = summary["paired"][2]
    assert gamma["diff.mean"] == pytest.approx(0.4) and gamma["diff.sd"] == pytest.approx(
        0.0, abs=1e-12)


def test_without_a_key_metric_every_metric_is_paired():
    summary = summarize(model_sweep(key_metric=""))
    assert summary["paired_metrics"] == ["accuracy", "wall_time_s"]
    assert [r["metric"] for r in summary["paired"]] == ["accuracy", "wall_time_s"] * 2
    pending = summary["paired"][3]  # emg-cnn+lda never recorded wall_time_s
    assert pending["seeds"] == "" and pending["diff.mean"] is None and pending["diff.n"] == 0


def test_written_files_hold_the_columns_and_the_paired_rows(tmp_path):
    summary = write_summary(tmp_path, model_sweep())
    assert json.loads((tmp_path / "summary.json").read_text()) == json.loads(
        json.dumps(summary))
    with (tmp_path / "summary.csv").open() as fh:
        header = next(csv.reader(fh))
    assert header[header.index("accuracy.mean"):header.index("accuracy.mean") + 5] == [
        "accuracy.mean", "accuracy.sd", "accuracy.ci95_lo", "accuracy.ci95_hi", "accuracy.n"]
    with (tmp_path / "paired.csv").open() as fh:
        paired = list(csv.DictReader(fh))
    assert [(r["emg"], r["baseline"], r["seeds"]) for r in paired] == [
        ("emg-td-lda", "emg-cnn", "0+1+2"), ("emg-cnn+lda", "emg-cnn", "0+1")]
    assert float(paired[0]["diff.mean"]) == pytest.approx(-0.2)
    (tmp_path / "single").mkdir()
    write_summary(tmp_path / "single", manifest([cell(seed=0, metrics={"accuracy": 1.0})],
                                                {"seed": [0]}))
    assert not (tmp_path / "single" / "paired.csv").exists()
    with (tmp_path / "single" / "summary.csv").open() as fh:
        (row,) = csv.DictReader(fh)
    assert row["accuracy.sd"] == row["accuracy.ci95_lo"] == ""  # one seed: empty, not 0
