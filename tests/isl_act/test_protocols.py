"""isl-act's protocols as parts: a subset runs alone, a protocol is refused on data it
cannot use, `compare_flow = false` still turns the flow comparison off, `--plan` has rows
for every selected protocol, a plugin protocol runs beside them, a pool gives the same
numbers — and the whole chain twice from nothing, or with another classifier, too."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest
from isl_runs import SCENARIO, TINY, tiny

from common.errors import UserError
from common.registry import load_plugin
from console.cli import main
from executors import Execution
from performers.isl_videos import VideoSetSpec, write_isl_videos
from scenarios import protocols as registry
from scenarios.events import Recorder
from scenarios.isl_act.config import PROTOCOLS
from scenarios.plan import make_plan

pytestmark = pytest.mark.slow
PLUGINS = Path(__file__).parents[1] / "console" / "plugins"
BY_PROTOCOL = {"held-out-performer": {"accuracy", "per_gesture", "confusion", "by_performer"},
               "held-out-illumination": {"accuracy", "by_illumination"},
               "flow-comparison": {"flow_methods"}, "bin-comparison": {"bins_18_vs_36"},
               "robot": {"demo"}}


def test_every_protocol_is_registered_and_reports_its_tables(tiny_run):
    config, result, _ = tiny_run
    assert registry.names("isl-act") == sorted(PROTOCOLS) and config.protocols == PROTOCOLS
    for name in PROTOCOLS:
        protocol = registry.get("isl-act", name)
        assert protocol.name == name and protocol.help
        assert set(protocol.tables) == BY_PROTOCOL[name] <= set(result.tables)
    assert set(result.tables) == set().union(*BY_PROTOCOL.values())
    assert [r["protocol"] for r in result.tables["accuracy"]][-1] == \
        "held-out performer and illumination"  # its row follows the cells'


def test_only_the_selected_protocols_run(isl_cache, tiny_run):
    """`--set protocols=bin-comparison,robot`: those two tables (and the model) alone,
    the same numbers as in a run of everything, and no block-matching motion read."""
    config, result, events = tiny(
        {"protocols": "robot,bin-comparison"})  # kept in run order
    assert config.protocols == ("bin-comparison", "robot")
    assert set(result.tables) == {"bins_18_vs_36", "demo"} and not result.metrics
    assert not result.figures and "model/isl_model.json" in result.files
    assert result.tables["bins_18_vs_36"] == tiny_run[1].tables["bins_18_vs_36"]
    assert result.tables["demo"] == tiny_run[1].tables["demo"]
    assert not any(line.startswith("block:") for line in events.logs)
    alone = tiny({"protocols": "held-out-performer"})[1]
    assert {"flow_methods", "demo", "by_illumination"}.isdisjoint(alone.tables)
    assert "accuracy.block" not in alone.metrics and not alone.files  # no model either
    assert {k: v for k, v in tiny_run[1].metrics.items() if k != "accuracy.block"} == \
        alone.metrics


def test_the_old_compare_flow_switch_turns_the_flow_comparison_off(isl_cache, tiny_run):
    _, result, events = tiny({"compare_flow": "false"})
    assert "protocol flow-comparison is off: compare_flow = false" in events.logs
    assert "flow_methods" not in result.tables and "accuracy.block" not in result.metrics
    assert {r["flow"] for r in result.tables["accuracy"]} == {"farneback"}
    assert result.metrics["accuracy"] == tiny_run[1].metrics["accuracy"]


@pytest.fixture(scope="module")
def one_light(isl_cache, tmp_path_factory):
    """A user's folder of videos (manifest.csv) all under one light."""
    folder = tmp_path_factory.mktemp("one-light")
    write_isl_videos(folder, VideoSetSpec(2, 0, "mujoco", 160, 120, 6.0, 1.0, 2, ("bright",),
                                          ("go", "sweep")))
    return folder


def test_a_protocol_is_refused_on_data_it_cannot_use(one_light, tmp_path, capsys):
    """Held-out illumination on videos under one light: one line naming it, exit 2,
    before anything trains; without it the run goes through."""
    config = SCENARIO.make_config(overrides={"data_dir": str(one_light), "width": 160,
                                             "height": 120, "demo_videos": 1})
    with pytest.raises(UserError, match=r"^protocol 'held-out-illumination' cannot run on "
                                        r"this data: the videos have a single illumination"):
        SCENARIO.run(config, Recorder())
    assert main(["run", "isl-act", "--set", f"data_dir={one_light}", "--set", "width=160",
                 "--set", "height=120", "--runs-dir", str(tmp_path)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if "hri:" in line]
    assert len(err) == 1 and "'held-out-illumination'" in err[0] and "block" not in err[0]
    others = ",".join(p for p in PROTOCOLS if p != "held-out-illumination")
    result = SCENARIO.run(SCENARIO.make_config(overrides={
        "data_dir": str(one_light), "width": 160, "height": 120, "demo_videos": 1,
        "protocols": others}), Recorder())
    assert "by_illumination" not in result.tables and len(result.tables["demo"]) == 1


def test_one_performer_is_refused_by_the_held_out_protocols(isl_cache, tmp_path):
    folder = tmp_path / "one-person"
    write_isl_videos(folder, VideoSetSpec(2, 0, "mujoco", 160, 120, 6.0, 1.0, 1,
                                          gestures=("go", "sweep")))
    config = SCENARIO.make_config(overrides={"data_dir": str(folder), "width": 160,
                                             "height": 120})
    with pytest.raises(UserError, match=r"'held-out-performer'.*a single performer"):
        SCENARIO.run(config, Recorder())


def test_bad_protocol_lists_name_the_field():
    with pytest.raises(UserError, match=r"protocols.*'fold' is not one of"):
        SCENARIO.make_config(overrides={"protocols": "robot,fold"})
    with pytest.raises(UserError, match="field 'protocols': name at least one"):
        SCENARIO.make_config(overrides={"protocols": ()})


def test_the_plan_has_rows_for_every_selected_protocol(isl_cache):
    config = SCENARIO.make_config(overrides=TINY)
    plan = make_plan(SCENARIO, config, Execution("serial"))
    assert plan.protocols == list(PROTOCOLS) and plan.estimate_seconds > plan.read_seconds
    assert {r.protocol for r in plan.rows} == set(PROTOCOLS)
    rows = {(r.protocol, r.unit): r for r in plan.rows}
    assert rows["held-out-performer", "cell"].jobs == 8  # 2 flows × 2 bins × 2 classifiers
    assert rows["bin-comparison", "cell"].jobs == 0  # its cells are held-out-performer's
    assert rows["robot", "video"].jobs == 1 and rows["robot", "video"].seconds_per_unit > 0
    assert plan.trainings == 8 + 1 + 2  # the cells, the illumination split, model + demo
    some = make_plan(SCENARIO, SCENARIO.make_config(overrides={
        **TINY, "protocols": "bin-comparison", "compare_flow": "false"}), Execution("serial"))
    assert [(r.protocol, r.jobs) for r in some.rows] == [("bin-comparison", 4)]


def test_a_plugin_protocol_runs_beside_the_built_in_ones(isl_cache, monkeypatch):
    monkeypatch.setattr(registry.REGISTRY, "_targets", dict(registry.REGISTRY._targets))
    monkeypatch.syspath_prepend(str(PLUGINS))
    sys.modules.pop("extra_protocol", None)
    try:
        load_plugin("extra_protocol")
        config, result, _ = tiny({"protocols": "extra,bin-comparison"})
    finally:
        sys.modules.pop("extra_protocol", None)  # registered afresh by the next who loads it
    assert config.protocols == ("bin-comparison", "extra")  # a plugin's after
    assert result.tables["extra"] == [{"items": 8}] and "bins_18_vs_36" in result.tables


def test_a_pool_gives_the_same_numbers(isl_cache, tiny_run):
    _, pooled, _ = tiny(execution=Execution("local", workers=2))
    _, serial, _ = tiny_run
    assert pooled.metrics == serial.metrics
    strip = {"flow_methods"}  # frames/s is a measurement; NaN (no light held out) ≠ NaN
    assert json.dumps({k: v for k, v in pooled.tables.items() if k not in strip}) == \
        json.dumps({k: v for k, v in serial.tables.items() if k not in strip})
    assert pooled.files == serial.files and pooled.frames.keys() == serial.frames.keys()


def test_same_seed_same_run(isl_cache, tmp_path):
    """The whole chain (render → video files → features → protocols) twice from nothing:
    the same numbers. A tiny config, the quick preset's code path."""
    scenario = SCENARIO
    results = []
    for run in range(2):
        os.environ["HRI_CACHE_DIR"] = str(tmp_path / f"cache{run}")  # render both times
        try:
            results.append(scenario.run(scenario.make_config(overrides=TINY), Recorder()))
        finally:
            os.environ["HRI_CACHE_DIR"] = str(isl_cache)
    assert results[0].metrics == results[1].metrics
    assert results[0].tables["confusion"] == results[1].tables["confusion"]
    other = scenario.run(scenario.make_config(overrides={**TINY, "seed": 1}), Recorder())
    assert other.tables["demo"] != results[0].tables["demo"] or \
        other.metrics != results[0].metrics  # another seed, other videos


def test_a_registered_classifier_by_name(isl_cache):
    """Any registered recognizer classifies, with its parameters, through the whole run:
    the table and metrics name it, the demo has no distance (it has no `distances`), the
    model folder records it."""
    scenario = SCENARIO
    config = scenario.make_config(overrides={
        **TINY, "classifier": "angle-knn", "classifier.n_neighbors": "1",
        "compare_classifiers": "1nn"})
    result = scenario.run(config, Recorder())
    m = result.metrics
    assert m["accuracy"] == m["accuracy.angle_knn"] and "accuracy.1nn" in m
    assert "accuracy.nearest_mean" not in m
    assert {r["classifier"] for r in result.tables["accuracy"]} == {"angle-knn", "1nn"}
    assert set(result.tables["bins_18_vs_36"][0]) == {"bins", "angle-knn", "1nn"}
    assert result.tables["demo"][0]["distance"] is None
    meta = json.loads(result.files["model/isl_model.json"])
    assert meta["classifier"] == "angle-knn" and meta["classifier_params"]["n_neighbors"] == 1
    assert meta["config"]["classifier"] == {"name": "angle-knn", "n_neighbors": 1,
                                            "impute_missing": False, "missing": "mean"}


