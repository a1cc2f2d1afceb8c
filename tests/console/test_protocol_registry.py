"""Protocols as registered parts: selection, one batch of keyed trainings, refusal of data
a protocol cannot use, the plan's measured estimate, `hri run --plan` and `--help`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import protocol_scenario as tally
import pytest

import scenarios
from common.errors import UserError
from common.registry import load_plugin
from console.commands.run_help import scenario_help
from executors import Execution
from scenarios import Events, Recorder, Result
from scenarios import protocols as registry
from scenarios.plan import make_plan, makespan

PLUGINS = Path(__file__).parent / "plugins"


@pytest.fixture
def with_tally(monkeypatch):
    """`tally` in the scenario registry; the protocol registry restored after."""
    monkeypatch.setattr(registry.REGISTRY, "_targets", dict(registry.REGISTRY._targets))
    reg = scenarios.Registry("scenario")
    for name in scenarios.REGISTRY.names():
        reg.register(name, scenarios.REGISTRY.target(name))
    reg.register("tally", "protocol_scenario:SCENARIO")
    monkeypatch.setattr(scenarios, "REGISTRY", reg)
    for name in ("total", "mean", "by-session", "slow"):
        registry.register("tally", name, f"protocol_scenario:{name.replace('-', '_').upper()}")
    tally.TRAINED.clear()
    yield tally.SCENARIO
    sys.modules.pop("extra_protocol", None)


def test_two_protocols_asking_for_one_key_share_one_training(with_tally):
    config = with_tally.make_config(overrides={"protocols": "total,mean"})
    result = with_tally.execute(config, Events())
    assert tally.TRAINED == ["sum"]
    assert result.metrics == {"total": 10.0, "mean": 2.5}


def test_only_the_selected_protocols_report(with_tally):
    result = with_tally.execute(with_tally.make_config("quick"), Events())
    assert set(result.tables) == {"total"} and "mean" not in result.metrics


def test_a_budget_of_zero_turns_a_protocol_off_and_says_so(with_tally):
    events = Recorder()
    result = with_tally.execute(with_tally.make_config(overrides={"slow_units": "0"}), events)
    assert "slow" not in result.metrics
    assert any("protocol slow is off: slow_units = 0" in line for line in events.logs)


def test_a_protocol_on_data_it_cannot_use_is_refused_before_any_training(with_tally):
    config = with_tally.make_config(overrides={"sessions": "1",
                                               "protocols": "total,by-session"})
    with pytest.raises(UserError, match=r"protocol 'by-session' cannot run on this data: "
                                        r"1 session; it needs two"):
        with_tally.execute(config, Events())
    assert tally.TRAINED == []


def test_an_unknown_protocol_is_one_line_with_the_choices(with_tally):
    with pytest.raises(UserError, match=r"field 'protocols': 'totl' is not one of "
                                        r"by-session, mean, slow, total"):
        with_tally.make_config(overrides={"protocols": "totl"})


def test_a_plugin_protocol_runs_beside_the_built_in_ones(with_tally, monkeypatch):
    monkeypatch.syspath_prepend(str(PLUGINS))
    with pytest.raises(UserError):
        with_tally.make_config(overrides={"protocols": "total,extra"})
    load_plugin("extra_protocol")
    config = with_tally.make_config(overrides={"protocols": "total,extra"})
    result = with_tally.execute(config, Events())
    assert result.metrics == {"total": 10.0, "extra.items": 4.0}
    assert result.tables["extra"] == [{"items": 4}]


def test_the_plan_times_samples_and_lays_jobs_on_workers(with_tally):
    plan = make_plan(with_tally, with_tally.make_config(), Execution("serial"))
    assert plan.protocols == ["total", "mean", "slow"] and plan.trainings == 1
    assert [(r.protocol, r.count, r.jobs) for r in plan.rows] == [
        ("total", 1, 1), ("mean", 1, 1), ("slow", 5, 0)]
    slow = plan.rows[-1]
    assert tally.SLEEP_S <= slow.seconds_per_unit < 10 * tally.SLEEP_S
    # both protocols' steps are shown, one serial worker runs them one after the other
    assert plan.estimate_seconds == pytest.approx(
        plan.read_seconds + plan.rows[0].seconds + plan.rows[1].seconds + slow.seconds)
    assert json.loads(json.dumps(plan.to_dict()))["estimate_seconds"] == pytest.approx(
        plan.estimate_seconds)


def test_makespan_is_longest_first_onto_the_least_loaded_worker():
    assert makespan([3, 3, 2, 2, 2], 2) == 7
    assert makespan([5, 1, 1], 3) == 5
    assert makespan([], 2) == 0


def test_plan_on_the_command_line_trains_nothing(with_tally, capsys):
    from console.cli import main

    assert main(["--json", "run", "tally", "--plan", "--executor", "serial"]) == 0
    plan = json.loads(capsys.readouterr().out)
    assert plan["protocols"] == ["total", "mean", "slow"] and plan["estimate_seconds"] > 0
    assert tally.TRAINED == []
    assert main(["run", "tally", "--plan", "--executor", "serial", "--slow-units", "0"]) == 0
    out = capsys.readouterr().out
    assert "protocol slow is off: slow_units = 0" in out
    assert "estimated wall time on this machine: about" in out


def test_help_lists_protocols_and_what_each_preset_runs_and_costs(with_tally):
    text = scenario_help(with_tally, width=100)
    assert "  total: the numbers' sum, trained as a job" in text
    assert "  by-session: needs two sessions" in text
    assert "quick: the sum alone (1 s on the reference machine; protocols total)" in text
    assert "standard (1 min 15 s on the reference machine; protocols total, mean, slow)" \
        in text


def test_results_keep_the_protocols_a_run_did(with_tally):
    result = with_tally.execute(with_tally.make_config("quick"), Events())
    assert isinstance(result, Result) and result.config.protocols == ("total",)


def test_no_protocol_at_all_is_refused(with_tally):
    with pytest.raises(UserError, match=r"field 'protocols': name at least one protocol"):
        with_tally.make_config(overrides={"protocols": ""})
