"""rps-match's protocols by name: `--set protocols=A,B` runs just those, the older fields
and `stages` keep meaning what they meant, a protocol is refused on data it cannot use,
shared trainings run once and `--plan` has rows for every selected protocol."""

from __future__ import annotations

import numpy as np
import pytest
from rps_runs import SMALL, run_scenario

import scenarios
from common.errors import UserError
from console.cli import main
from executors import Execution
from scenarios import protocols as registry
from scenarios.config import config_to_dict, to_toml
from scenarios.plan import make_plan
from scenarios.rps_match.config import PROTOCOLS, STAGES
from scenarios.rps_match.run_data import read
from scenarios.rps_match.shared import BASELINE, ENSEMBLE

SCENARIO = scenarios.get("rps-match")
TINY = {**SMALL, "train_subjects": 3, "test_subjects": 1, "seconds": 4.0, "emg.epochs": 2,
        "finetune_epochs": 2, "rl_epochs": (1000,), "rl_gammas": (0.1,), "league_rounds": 60,
        "rl_eval_rounds": 50, "robot_rounds": 1, "frame_size": 32}
"""A budget that only has to run (no pattern is read from it)."""


def test_every_built_in_protocol_is_registered_and_imports():
    assert sorted(registry.names("rps-match")) == sorted(PROTOCOLS)
    for name, what in SCENARIO.protocols():
        assert registry.get("rps-match", name).name == name and "does not import" not in what
    assert SCENARIO.make_config().protocols == PROTOCOLS


def test_protocols_are_kept_in_run_order_once_each():
    config = SCENARIO.make_config(overrides={"protocols": "robot,fairplay,recognition,robot"})
    assert config.protocols == ("recognition", "fairplay", "robot")


def test_older_stages_mean_what_they_ran():
    def protocols(**values) -> tuple[str, ...]:
        return SCENARIO.make_config(overrides=values).protocols

    assert protocols(stages="recognition") == ("recognition", "interference", "occlusion")
    assert protocols(stages="rl,fairplay") == ("rl", "fairplay")
    assert protocols(stages="") == ()  # nothing, as before
    assert protocols(stages="", emg_dataset="roshambo") == ("roshambo",)
    assert protocols(stages="recognition", leap_eval="some/dir") == (
        "recognition", "interference", "occlusion", "leap-eval")
    # a sensor round without the robot stage: the robot protocol with no rounds
    sensor = SCENARIO.make_config(overrides={"stages": "recognition", "leap_source": "a",
                                             "myo_source": "b"})
    assert sensor.protocols[-1] == "robot" and sensor.robot_rounds == 0
    # all four stages (what every config recorded before protocols says) change nothing
    assert protocols(stages=",".join(reversed(STAGES)), protocols="rl") == ("rl",)
    # an older preset's stages on the command line still win over the preset's list
    assert SCENARIO.make_config("fairplay", overrides={"stages": "rl"}).protocols == ("rl",)


def test_a_config_with_older_stages_records_and_rebuilds_to_its_protocols(tmp_path):
    old = tmp_path / "config.toml"
    old.write_text('stages = ["rl", "robot"]\nseconds = 5.0\n')
    config = SCENARIO.make_config(config_file=old)
    assert config.protocols == ("rl", "robot") and config.stages == STAGES
    recorded = config_to_dict(config)
    assert recorded["protocols"] == ["rl", "robot"]
    assert SCENARIO.build(recorded) == config
    (tmp_path / "new.toml").write_text(to_toml(config))
    assert SCENARIO.make_config(config_file=tmp_path / "new.toml") == config


def test_older_fields_turn_protocols_on_and_off():
    off = {p.name: p.off(SCENARIO.make_config(overrides={"robot_rounds": 0}))
           for p in map(lambda n: registry.get("rps-match", n), PROTOCOLS)}
    assert off["robot"].startswith("robot_rounds = 0") and "emg_dataset" in off["roshambo"]
    assert "leap_eval" in off["leap-eval"]
    assert not any(off[name] for name in ("recognition", "interference", "occlusion", "rl",
                                          "fairplay"))
    chosen = registry.selected("rps-match", SCENARIO.make_config(overrides={
        "emg_dataset": "roshambo", "leap_eval": "x"}))
    assert [p.name for p in chosen] == list(PROTOCOLS)  # every one on


def test_the_off_protocols_are_logged_and_report_nothing(small_run):
    logs = small_run.events.logs
    assert any(line.startswith("protocol roshambo is off: emg_dataset") for line in logs)
    assert any(line.startswith("protocol leap-eval is off: no leap_eval") for line in logs)
    assert not any(name.startswith("roshambo") or name == "leap_eval"
                   for name in small_run.result.tables)


@pytest.mark.slow
def test_set_protocols_runs_just_those_and_draw_free_ones_match_a_full_run(small_run):
    subset = run_scenario({**SMALL, "protocols": "recognition,fairplay"})
    tables = set(subset.result.tables)
    assert tables == {"table1", "league"}, tables
    assert not subset.result.frames and not subset.result.figures
    full = small_run.result
    for key in ("ensemble.accuracy", "knn.accuracy", "dcnn.accuracy", "lda.accuracy",
                "league.adversary.lose", "league.uniform.win"):
        assert subset.result.metrics[key] == full.metrics[key], key  # no shared draws


def test_cli_runs_only_the_protocols_asked_for(tmp_path, capsys):
    code = main(["--json", "run", "rps-match", "--preset", "quick", "--runs-dir",
                 str(tmp_path), "--set", "protocols=rl", "--set", "rl_epochs=1000",
                 "--set", "rl_gammas=0.1"])
    assert code == 0
    (run_dir,) = tmp_path.iterdir()
    names = {p.stem for p in run_dir.glob("*.csv")}
    assert "table3" in names and not names & {"table1", "interference", "league",
                                              "robot_rounds"}


def test_a_protocol_is_refused_on_data_it_cannot_use(tmp_path, capsys):
    rng = np.random.default_rng(0)
    np.save(tmp_path / "subject01_session01_emg.npy", rng.integers(-50, 50, (600, 8)))
    np.save(tmp_path / "subject01_session01_ann.npy", np.repeat(["rock", "paper"], 300))
    code = main(["run", "rps-match", "--preset", "roshambo", "--data-dir", str(tmp_path),
                 "--runs-dir", str(tmp_path / "runs")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1, err
    assert "protocol 'roshambo' cannot run on this data" in err and "1 person" in err


def test_the_ensemble_is_one_training_whoever_asks_for_it():
    config = SCENARIO.make_config("standard", overrides={**TINY, "protocols":
                                                          "occlusion,robot,recognition"})
    data = read(config)
    trainings, asked = registry.batch(registry.selected("rps-match", config), config, data)
    assert sorted(t.key for t in trainings) == sorted([ENSEMBLE, BASELINE])
    assert asked == {"recognition": [ENSEMBLE, BASELINE], "occlusion": [ENSEMBLE],
                     "robot": [ENSEMBLE]}


def test_robot_alone_trains_its_own_ensemble():
    run = run_scenario({**TINY, "protocols": "robot"})
    assert set(run.result.tables) == {"robot_rounds"} and len(run.result.frames) == 1


@pytest.mark.slow
def test_the_plan_has_rows_for_every_selected_protocol():
    config = SCENARIO.make_config("standard", overrides=TINY)
    plan = make_plan(SCENARIO, config, Execution("serial"))
    chosen = [p.name for p in registry.selected("rps-match", config)]
    assert plan.protocols == chosen and set(plan.skipped) == {"leap-eval", "roshambo"}
    assert {row.protocol for row in plan.rows} == set(chosen)
    assert [r.step for r in plan.rows].count("fit the ensemble's emg member (DCNN)") == 1
    assert plan.trainings == 3 and plan.estimate_seconds > plan.read_seconds > 0
    assert all(r.seconds_per_unit >= 0 and r.count > 0 for r in plan.rows)
    # without recognition, the first protocol that uses the ensemble lists its training
    fewer = make_plan(SCENARIO, SCENARIO.make_config("standard", overrides={
        **TINY, "protocols": "robot,interference"}), Execution("serial"))
    fits = [r.protocol for r in fewer.rows if r.step == "fit the ensemble's emg member (DCNN)"]
    assert fits == ["interference"] and fewer.trainings == 2


def test_a_plan_refuses_what_the_run_would(tmp_path):
    rng = np.random.default_rng(0)
    np.save(tmp_path / "subject01_session01_emg.npy", rng.integers(-50, 50, (600, 8)))
    np.save(tmp_path / "subject01_session01_ann.npy", np.repeat(["rock", "paper"], 300))
    config = SCENARIO.make_config("roshambo", overrides={"data_dir": str(tmp_path)})
    with pytest.raises(UserError, match="protocol 'roshambo' cannot run"):
        make_plan(SCENARIO, config, Execution("serial"))
