"""Protocols by name: old fields as aliases, refusals, the plan, a plugin protocol."""

from __future__ import annotations

from pathlib import Path

import pytest
from teach_runs import MICRO, run_scenario, write_auslan_session

import scenarios
from common.errors import UserError
from console.cli import main
from executors import Execution
from scenarios import Recorder
from scenarios import protocols as registry
from scenarios.plan import make_plan
from scenarios.teach_a_sign.config import PROTOCOLS

SCENARIO = scenarios.get("teach-a-sign")
PLUGINS = Path(__file__).resolve().parent / "plugins"


def _names(config) -> list[str]:
    return [p.name for p in registry.selected("teach-a-sign", config)]


def test_the_presets_say_which_protocols_they_run() -> None:
    assert SCENARIO.preset_protocols("quick") == ("loco", "episodes")
    assert SCENARIO.preset_protocols("auslan") == ("loco", "cross-session", "episodes")
    # the default list: each the data and the budget allow (synthetic: no cross-session;
    # no bound without `episode_bound`)
    synthetic = ("loco", "strict", "performer", "strict-unseen", "episodes")
    assert SCENARIO.preset_protocols("standard") == synthetic
    assert SCENARIO.make_config("standard").protocols == PROTOCOLS
    assert set(SCENARIO.preset_seconds) <= set(SCENARIO.presets)
    assert {name for name, _ in SCENARIO.protocols()} == set(PROTOCOLS)


@pytest.mark.parametrize(("overrides", "dropped"), [
    ({"strict_folds": 0}, "strict"),
    ({"performer_folds": 0}, "performer"),
    ({"vocabulary": 0}, "strict-unseen"),
    ({"episodes": 0}, "episodes"),
])
def test_an_old_budget_field_turns_its_protocol_off_and_says_so(overrides, dropped) -> None:
    events = Recorder()
    config = SCENARIO.make_config("standard", overrides=overrides)
    kept = [p.name for p in registry.selected("teach-a-sign", config, events)]
    assert dropped not in kept and "loco" in kept
    assert f"protocol {dropped} is off: {next(iter(overrides))} = 0" in events.logs
    # named in `protocols`, the budget still turns it off (nothing to run)
    named = SCENARIO.make_config("standard", overrides={**overrides,
                                                        "protocols": f"loco,{dropped}"})
    assert _names(named) == ["loco"]


def test_the_bound_runs_when_episode_bound_says_so_or_when_named() -> None:
    assert "bound" not in _names(SCENARIO.make_config("standard"))
    assert "bound" in _names(SCENARIO.make_config("standard", overrides={
        "episode_bound": "true"}))
    assert "bound" in _names(SCENARIO.make_config("standard", overrides={
        "protocols": "strict-unseen,episodes,bound"}))
    assert "bound" not in _names(SCENARIO.make_config("standard", overrides={
        "episode_bound": "true", "vocabulary": 0}))


def test_a_recorded_config_of_before_protocols_means_what_it_meant(tmp_path) -> None:
    """An old config.toml has no `protocols`: the default list, the old fields deciding."""
    old = tmp_path / "config.toml"
    old.write_text('dataset = "synthetic"\nperformers = 6\nstrict_folds = 0\n'
                   'performer_folds = 1\nvocabulary = 0\nepisodes = 3\n'
                   'episode_bound = false\n')
    config = SCENARIO.make_config(None, config_file=old)
    assert config.protocols == PROTOCOLS
    assert _names(config) == ["loco", "performer", "episodes"]
    auslan = SCENARIO.make_config(None, overrides={"dataset": "auslan"})
    assert _names(auslan) == ["loco", "cross-session", "episodes"]  # as the auslan preset


def _auslan(root: Path, sessions: tuple[str, ...] = ("tctodd1", "tctodd2")) -> Path:
    for session in sessions:
        write_auslan_session(root / "auslan" / session, ("cold", "hot", "wet", "dry"))
    return root


@pytest.mark.parametrize(("sets", "named", "why"), [
    (["dataset=auslan", "protocols=loco,strict"], "strict", "class-disjoint already"),
    (["dataset=auslan", "protocols=strict-unseen"], "strict-unseen", "pseudo-signs"),
    (["dataset=auslan", "protocols=loco,performer"], "performer", "recording sessions"),
    (["dataset=auslan", "protocols=loco,bound"], "bound", "pseudo-signs"),
    (["protocols=loco,cross-session", "performers=2", "repeats=1"], "cross-session",
     "record no sessions"),
])
def test_a_protocol_named_on_data_it_cannot_use_is_refused_in_one_line(
        tmp_path, capsys, sets, named, why) -> None:
    root = _auslan(tmp_path)
    args = [a for s in [*sets, f"data_dir={root}", "auslan_folds=2"] for a in ("--set", s)]
    assert main(["run", "teach-a-sign", "--executor", "serial", "--runs-dir",
                 str(tmp_path / "runs"), *args]) == 2
    (err,) = [line for line in capsys.readouterr().err.splitlines()
              if line.startswith("hri:")]
    assert f"protocol {named!r} cannot run on this data" in err and why in err


def test_cross_session_named_on_one_session_is_refused_before_any_training(tmp_path) -> None:
    root = _auslan(tmp_path, ("tctodd2",))
    config = SCENARIO.make_config(None, overrides={
        "dataset": "auslan", "data_dir": str(root), "auslan_folds": 2,
        "protocols": "loco,cross-session"})
    events = Recorder()
    with pytest.raises(UserError, match=r"protocol 'cross-session' cannot run on this data: "
                                        r"it needs two recording sessions; this data has "
                                        r"one \(tctodd2\)"):
        SCENARIO.execute(config, events)
    assert not events.progress_calls or all("epoch" not in str(c)
                                            for c in events.progress_calls)


def test_the_plan_has_rows_for_every_protocol_it_runs() -> None:
    config = SCENARIO.make_config(None, overrides=MICRO)
    plan = make_plan(SCENARIO, config, Execution("serial"))
    assert plan.protocols == ["loco", "strict", "performer", "strict-unseen", "episodes",
                              "bound"]
    assert plan.skipped == {"cross-session": "the synthetic performers record no sessions "
                                             "(dataset = auslan)"}
    assert {row.protocol for row in plan.rows} == set(plan.protocols)
    assert all(row.seconds_per_unit > 0 for row in plan.rows)
    folds = [r for r in plan.rows if r.protocol == "loco" and r.jobs]
    assert [(r.jobs, r.epochs, r.count) for r in folds] == [(2, 3, 3)]
    # 2 loco + 1 strict + 1 performer folds, the strict-unseen network, 3 bound networks
    assert plan.trainings == 2 + 1 + 1 + 1 + 3
    assert plan.estimate_seconds > plan.read_seconds > 0


@pytest.mark.slow
def test_a_plugin_protocol_runs_beside_loco_and_shares_its_training(monkeypatch) -> None:
    monkeypatch.syspath_prepend(str(PLUGINS))
    monkeypatch.setitem(registry.REGISTRY._targets, "teach-a-sign/toy-share",
                        "toy_protocol:PROTOCOL")
    small = {**MICRO, "protocols": "loco,toy-share", "folds": 2}
    config = SCENARIO.make_config(None, overrides=small)
    chosen = registry.selected("teach-a-sign", config)
    data = SCENARIO.read(config, Execution().make(), Recorder())
    trainings, asked = registry.batch(chosen, config, data)
    assert len(trainings) == 2 and asked["toy-share"] == asked["loco"][:1]  # shared
    result, _ = run_scenario(None, **small)
    assert set(result.tables) == {"table1", "table2", "toy_people"}
    assert [r["person"] for r in result.tables["toy_people"]] == ["P01", "P02", "P03"]
    assert result.metrics["toy.embedding_dim"] > 0 and "cnn.test.4way" in result.metrics
