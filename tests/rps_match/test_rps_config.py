"""rps-match's config: components by name, the old flat names as aliases, bad values
refused with one line before any work, and what the specs build."""

from __future__ import annotations

import numpy as np
import pytest

import scenarios
from common.errors import UserError
from console.cli import main
from recognizers.angle_knn import AngleKNN
from recognizers.emg_cnn import EmgCNN
from recognizers.fusion_ensemble import FusionEnsemble
from scenarios.config import config_to_dict, to_toml
from scenarios.rps_match.config import (
    RPSMatchConfig,
    compared_agents,
    emg_model,
    fusion_model,
    robot_agent,
    robot_responder,
    table3_responders,
)
from scenarios.rps_match.iocaine import IocaineAgent
from scenarios.rps_match.q_player import QLearningPlayer
from scenarios.rps_match.rl import QLearningResponder, SarsaResponder, reward_matrix

SCENARIO = scenarios.get("rps-match")


def test_defaults_name_the_papers_components_and_the_fair_play_agent():
    config = RPSMatchConfig()
    assert (config.vision.name, config.emg.name, config.fusion.name,
            config.responder.name) == ("angle-knn", "emg-cnn", "fusion-ensemble", "q-learning")
    assert config.vision.kind == "recognizer" and config.responder.kind == "responder"
    assert (config.agent.kind, config.agent.name, config.robot_play) == ("agent", "iocaine",
                                                                         "fair")


def test_old_flat_names_set_the_component_parameters():
    config = SCENARIO.make_config("quick", overrides={
        "cnn_epochs": "5", "cnn_width": "8", "cnn_lr": "0.01", "knn_neighbors": "3",
        "vision_weight": "0.3", "rl_alpha": "0.01", "rl_gamma": "0.5", "rl_q0": "2",
        "rl_selection": "epsilon-greedy", "rl_epsilon": "0.2", "rl_temperature": "0.7"})
    assert config.emg.param_dict() == {"epochs": 5, "width": 8, "lr": 0.01}
    assert config.vision.param_dict() == {"n_neighbors": 3}
    assert config.fusion.param_dict() == {"vision_weight": 0.3}
    assert config.responder.param_dict() == {"alpha": 0.01, "gamma": 0.5, "q0": 2.0,
                                             "selection": "epsilon-greedy", "epsilon": 0.2,
                                             "temperature": 0.7}
    assert config.agent.name == "iocaine" and not config.agent.params
    same = SCENARIO.make_config("quick", overrides={"emg.epochs": 5, "emg.width": 8,
                                                    "emg.lr": 0.01})
    assert same.emg == SCENARIO.make_config("quick", overrides={"cnn_epochs": 5,
                                                                "cnn_width": 8,
                                                                "cnn_lr": 0.01}).emg


def test_presets_set_the_emg_budget_and_fair_play_alone():
    assert SCENARIO.make_config("paper").emg.param_dict() == {"epochs": 15}
    assert SCENARIO.make_config("standard").seconds == 30.0  # the former quick
    assert SCENARIO.make_config("quick").seconds < 30.0  # a smoke run now
    fair = SCENARIO.make_config("fairplay")
    assert fair.protocols == ("fairplay",) and fair.humans == "shared"
    assert [a.name for a in compared_agents(fair)] == sorted(fair.fairplay_agents)
    assert set(fair.fairplay_agents) == {"q-learning", "frequency", "markov-1",
                                         "markov-joint", "multi-markov", "iocaine"}


def test_league_memory_is_the_q_learning_agents_memory():
    config = SCENARIO.make_config(overrides={"agent": "q-learning", "league_memory": "2"})
    assert config.agent.param_dict() == {"memory": 2}
    assert isinstance(robot_agent(config), QLearningPlayer) and robot_agent(config).memory == 2
    with pytest.raises(UserError, match=r"^agent\.memory: unknown parameter of IocaineAgent"):
        SCENARIO.make_config(overrides={"league_memory": "2"})


def test_compared_agents_keep_the_configs_agent_parameters():
    config = SCENARIO.make_config(overrides={"agent.focus": 10,
                                             "fairplay_agents": "markov-1,iocaine"})
    markov, iocaine = compared_agents(config)
    assert markov.param_dict() == {} and iocaine.param_dict() == {"focus": 10}
    assert compared_agents(SCENARIO.make_config()) == [RPSMatchConfig().agent]


def test_toml_tables_name_components_and_their_parameters(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('seconds = 5.0\n[emg]\nepochs = 3\n[responder]\nname = "sarsa"\n'
                    'alpha = 0.01\n[vision]\nn_neighbors = 7\n[agent]\nname = "markov-1"\n'
                    'decay = 0.8\n')
    config = SCENARIO.make_config(config_file=path)
    assert config.emg.param_dict() == {"epochs": 3}
    assert (config.responder.name, config.responder.param_dict()) == ("sarsa",
                                                                      {"alpha": 0.01})
    assert (config.agent.name, config.agent.param_dict()) == ("markov-1", {"decay": 0.8})
    assert config.vision.param_dict() == {"n_neighbors": 7}


def test_a_recorded_config_builds_back_to_the_same_config(tmp_path):
    config = SCENARIO.make_config("quick", overrides={
        "emg.epochs": 3, "responder": "sarsa", "responder.gamma": 0.3, "agent": "multi-markov",
        "agent.histories": "other,joint", "fairplay_agents": "markov-1"})
    recorded = config_to_dict(config)
    assert recorded["emg"]["epochs"] == 3 and recorded["emg"]["name"] == "emg-cnn"
    assert recorded["responder"] == {"name": "sarsa", "alpha": 0.001, "gamma": 0.3, "q0": 1.0,
                                     "selection": "proportional", "epsilon": 0.1,
                                     "temperature": 0.5}
    assert recorded["agent"]["name"] == "multi-markov"
    assert recorded["agent"]["histories"] == "other,joint"
    assert SCENARIO.build(recorded) == config
    (tmp_path / "config.toml").write_text(to_toml(config))
    assert SCENARIO.make_config(config_file=tmp_path / "config.toml") == config


@pytest.mark.parametrize(("overrides", "message"), [
    ({"emg.epochs": "0"}, r"^emg\.epochs: 0 is outside its range \(≥ 1\)$"),
    ({"cnn_epochs": "0"}, r"^emg\.epochs: 0 is outside"),
    ({"emg.lr": "-1"}, r"^emg\.lr: -1\.0 is outside its range \(> 0\)$"),
    ({"fusion.vision_weight": "1.5"}, r"^fusion\.vision_weight: 1\.5 is outside .*\[0, 1\]"),
    ({"vision.n_neighbors": "0"}, r"^vision\.n_neighbors: 0 is outside"),
    ({"responder.alpha": "-1"},
     r"^responder\.alpha: -1\.0 is outside its range \(\(0, 1\]\)$"),
    ({"responder.gamma": "1"}, r"^responder\.gamma: 1\.0 is outside its range \(\[0, 1\)\)$"),
    ({"responder.epsilon": "2"}, r"^responder\.epsilon: 2\.0 is outside"),
    ({"responder": "dqn"},
     r"^field 'responder': unknown responder 'dqn' \(choices: q-learning, sarsa\)$"),
    ({"responder.selection": "lucky"},
     r"^responder\.selection: unknown action selection 'lucky'"),
    ({"rl_selection": "lucky"}, r"^responder\.selection: unknown action selection 'lucky'"),
    ({"responder.beta": "1"}, r"^responder\.beta: unknown parameter of QLearningResponder"),
    ({"agent": "sarsa"}, r"^field 'agent': unknown agent 'sarsa' \(choices: frequency, "),
    ({"agent.histories": "mine"}, r"^agent\.histories: expected a comma list of other, own"),
    ({"agent.max_order": "9"}, r"^agent\.max_order: 9 is outside its range \(\[1, 8\]\)$"),
    ({"agent.guard": "-1"}, r"^agent\.guard: -1\.0 is outside its range \(≥ 0\)$"),
    ({"fairplay_agents": "iocaine,dqn"}, r"^field 'fairplay_agents': 'dqn' is not one of"),
    ({"stages": "fairplay,paper"}, r"^field 'stages': 'paper' is not one of"),
    ({"protocols": "rl,table9"},
     r"^field 'protocols': 'table9' is not one of fairplay, interference, "),
    ({"protocols": "rl", "leap_source": "a.jsonl", "myo_source": "b.csv"},
     r"^field 'leap_source': the sensor round is part of the protocol 'robot'"),
    ({"robot_play": "cheat"}, r"^field 'robot_play': 'cheat' is not one of fair, answer$"),
    ({"emg": "nope"}, r"^field 'emg': unknown recognizer 'nope'"),
    ({"emg.bogus": "1"}, r"^emg\.bogus: unknown parameter of EmgCNN"),
    ({"emg": "angle-knn"}, r"^field 'emg': 'angle-knn' has no partial_fit"),
    ({"fusion.vision": "angle-knn"}, r"^field 'fusion': its members are set by the fields"),
    ({"test_subjects": "0"}, r"^field 'test_subjects': 0 is outside its range \(≥ 1\)$"),
    ({"seconds": "0.2"}, r"^field 'seconds': 0\.2 is outside its range \(≥ 1\)$"),
    ({"kalman_q": "0"}, r"^field 'kalman_q': 0\.0 is outside its range \(> 0\)$"),
    ({"rl_epochs": "1000,0"}, r"^field 'rl_epochs': 0 is outside"),
    ({"rl_gammas": "0.5,1"}, r"^field 'rl_gammas': 1\.0 is outside its range \(\[0, 1\)\)$"),
    ({"rl_ratios": "3-1-0"}, r"^field 'rl_ratios': reward ratio must look like win:draw:lose"),
    ({"robot_ratio": "3:-1:0"}, r"^field 'robot_ratio': '3:-1:0' needs three finite"),
    ({"robot_ratio": "0:0:0"}, r"^field 'robot_ratio': .*at least one above 0"),
    ({"engine": "unity"}, r"^field 'engine': 'unity' is not one of"),
    ({"emg_dataset": "kinect"}, r"^field 'emg_dataset': 'kinect' is not one of"),
    ({"leap_source": "a.jsonl"}, r"^field 'myo_source' is needed too"),
])
def test_bad_values_are_refused_at_config_time(overrides, message):
    with pytest.raises(UserError, match=message):
        SCENARIO.make_config("quick", overrides=overrides)


def test_cli_refuses_an_out_of_range_component_parameter_in_one_line(capsys, tmp_path):
    for flags in (["--set", "emg.epochs=0"], ["--cnn-epochs", "0"],
                  ["--set", "fusion.vision_weight=1.5"], ["--set", "agent=dqn"],
                  ["--set", "responder=dqn"]):
        code = main(["run", "rps-match", "--preset", "quick", "--runs-dir", str(tmp_path),
                     *flags])
        err = capsys.readouterr().err.strip()
        assert code == 2 and len(err.splitlines()) == 1, (flags, err)
    assert not list(tmp_path.iterdir())  # refused before a run directory exists


def test_the_specs_build_the_models_the_run_trains():
    config = SCENARIO.make_config("quick", overrides={
        "seed": 4, "emg.epochs": 3, "emg.width": 8, "vision.n_neighbors": 3,
        "fusion.vision_weight": 0.25})
    fusion = fusion_model(config)
    assert isinstance(fusion, FusionEnsemble)
    assert (fusion.vision_weight, fusion.seed) == (0.25, 4)
    vision, emg = fusion.make_members()
    assert isinstance(vision, AngleKNN) and vision.n_neighbors == 3
    assert isinstance(emg, EmgCNN) and (emg.epochs, emg.width, emg.seed) == (3, 8, 4)
    alone = emg_model(config)  # what the Roshambo tables train
    assert (alone.epochs, alone.width, alone.seed) == (3, 8, 4)


def test_table3_trains_both_learners_with_the_responders_hyperparameters():
    config = SCENARIO.make_config(overrides={"responder": "sarsa", "responder.alpha": 0.01,
                                             "responder.gamma": 0.5, "seed": 2})
    (ql_label, ql), (sarsa_label, sarsa) = table3_responders(config)
    assert (ql_label, sarsa_label) == ("QL", "Sarsa")
    assert isinstance(ql, QLearningResponder) and isinstance(sarsa, SarsaResponder)
    for responder in (ql, sarsa):
        assert (responder.alpha, responder.gamma, responder.seed) == (0.01, 0.5, 2)


def test_the_robots_responder_is_trained_at_robot_ratio():
    config = SCENARIO.make_config(overrides={"responder": "sarsa", "responder.q0": 2.0,
                                             "robot_ratio": "3:1:0", "rl_epochs": "300"})
    responder = robot_responder(config)
    assert isinstance(responder, SarsaResponder) and responder.q0 == 2.0
    never = reward_matrix((3, 1, 0)) == 0
    assert np.all(responder.q_[never] == 0) and not np.all(responder.q_[~never] == 2.0)
    assert np.array_equal(robot_responder(config).q_, responder.q_)  # same table


def test_the_robots_agent_is_the_config_agent_seeded_by_the_run():
    config = SCENARIO.make_config(overrides={"agent.focus": 12, "seed": 5})
    agent = robot_agent(config)
    assert isinstance(agent, IocaineAgent) and (agent.focus, agent.seed) == (12, 5)
