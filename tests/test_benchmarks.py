"""The benchmarks' shared parts: measured conditions, and `make bench` reading every
script's output (one-line or indented JSON, banners between)."""

from __future__ import annotations

import json
import time
from pathlib import Path

from benchmarks._common import Conditions, json_documents

BENCHMARKS = Path(__file__).resolve().parent.parent / "benchmarks"


def test_every_benchmark_prints_its_measured_conditions():
    scripts = [p for p in BENCHMARKS.glob("*.py") if not p.name.startswith("_")]
    assert len(scripts) >= 5
    missing = [p.name for p in scripts if "conditions.report()" not in p.read_text()]
    assert not missing, f"benchmarks printing no measured conditions: {missing}"


def test_conditions_are_measured_not_described():
    conditions = Conditions()
    end = time.process_time() + 0.05
    while time.process_time() < end:  # some CPU work of this process
        pass
    report = conditions.report()
    assert set(report) == {"load_average_start_end", "cores_available", "cpu", "wall_s",
                           "cpu_s", "cores_obtained"}
    assert set(report["cpu"]) == {"model", "avx2", "avx512_bf16", "amx"}
    assert report["cpu_s"] >= 0.04 and report["cores_available"] >= 1
    assert 0 < report["cores_obtained"] <= report["cores_available"] + 0.01
    assert len(report["load_average_start_end"]) == 2


def test_json_documents_reads_one_line_and_indented_objects_past_banners():
    first, second = {"a": 1, "conditions": {"cpu_s": 0.5}}, {"b": [1, 2], "c": {"d": "{x}"}}
    text = ("pybullet build time: Jan 29 2025 {not json}\n" + json.dumps(first) + "\n"
            + "a banner line\n" + json.dumps(second, indent=1) + "\n")
    assert json_documents(text) == [first, second]
    assert json_documents("no figures here\n") == []
