"""The Play session: built from rps-match's config, its player really plays — the
fair-play agent committing before the person's gesture, or the paper's responder
answering it — the config that ran is what a game records, and the sensor recogniser is
the config's ensemble."""

from __future__ import annotations

import numpy as np
import pytest

import scenarios
from common.errors import UserError
from performers.rps import make_subjects, perform
from scenarios.config import config_to_dict
from scenarios.rps_match import session as play
from scenarios.rps_match.config import robot_responder
from scenarios.rps_match.iocaine import IocaineAgent
from scenarios.rps_match.rl import SarsaResponder
from sensors.leap import write_leap
from sensors.myo import write_myo_csv

SCENARIO = scenarios.get("rps-match")


def test_default_session_is_the_standard_preset_and_its_agent_commits_first():
    session = play.PlaySession()
    assert session.config == SCENARIO.make_config("standard")  # the former quick
    game = session.game
    assert isinstance(game.agent, IocaineAgent)
    for _ in range(30):  # a person who always shows rock
        committed = game.player.commit()
        assert game.play("rock").robot == committed  # chosen before the gesture was seen
    assert sum(game.score().values()) == 30 and game.score()["robot"] > 20
    belief = game.belief()
    assert belief.confidence > 0.5 and "expects" not in belief.describe(reveal=False)
    assert game.rounds[-1].follows  # what the agent went by, recorded with the round
    name, rows = game.model_rows()
    assert name == "predictors" and rows


def test_choices_come_from_the_config_and_the_registries():
    offered = play.choices(play.play_config())
    assert offered["play"] == ("fair", "answer")
    assert offered["ratio"][0] == "3:1:0" and set(offered["ratio"]) == {"3:2:1", "3:1:0",
                                                                         "3:0:0"}
    assert offered["responder"] == ("q-learning", "sarsa")
    assert {"iocaine", "multi-markov", "q-learning"} <= set(offered["agent"])
    assert "mujoco" in offered["engine"] and "pybullet" in offered["engine"]


def test_answering_plays_the_papers_responder_and_learns_from_the_person():
    session = play.PlaySession(SCENARIO.make_config("quick", overrides={
        "robot_play": "answer"}))
    start = robot_responder(session.config).q_  # the robot rounds' responder, same table
    assert np.array_equal(session.game.agent.q_, start)
    assert session.game.belief() is None and session.game.model_rows()[0] == "q_table"
    for gesture in ("rock", "paper", "scissors", "rock"):
        session.game.play(gesture)
    assert not np.array_equal(session.game.agent.q_, start)  # it learnt from the person


def test_the_q_learning_agent_shows_its_q_table():
    session = play.PlaySession(SCENARIO.make_config("quick", overrides={
        "agent": "q-learning"}))
    session.game.play("rock")
    name, rows = session.game.model_rows()
    assert name == "q_table" and "state" in rows[0]


def test_changing_the_player_plays_it_and_records_it():
    config = SCENARIO.make_config("standard", overrides={"responder.alpha": 0.5})
    session = play.PlaySession(config)
    session.change(robot_play="answer", responder="sarsa", robot_ratio="3:2:1")
    assert isinstance(session.game.agent, SarsaResponder)
    assert session.game.agent.alpha == 0.001  # q-learning's alpha went with it
    session.game.play("paper")
    result = session.game.result({})
    recorded = config_to_dict(result.config)
    assert result.scenario == "rps-play" and recorded["robot_ratio"] == "3:2:1"
    assert recorded["responder"]["name"] == "sarsa" and recorded["seconds"] == 30.0
    assert recorded["robot_play"] == "answer"
    assert result.tables["rounds"][0]["you"] == "paper" and "q_table" in result.tables
    assert sum(result.metrics[f"robot.{k}"] for k in ("win", "draw", "lose")) == 1.0
    with pytest.raises(UserError, match=r"^responder\.alpha: 7\.0 is outside"):
        session.change(**{"responder.alpha": 7})
    session.change(robot_play="fair", agent="markov-1")
    session.game.play("rock")
    assert "predictions" in session.game.result({}).tables


def test_the_recogniser_is_trained_once_for_its_specs(monkeypatch):
    trained = []
    monkeypatch.setattr(play, "train_recogniser", lambda config: trained.append(config)
                        or object())
    session = play.PlaySession()
    first = session.recogniser()
    session.change(agent="markov-1", engine="pybullet")  # nothing the recogniser uses
    assert session.recogniser() is first and len(trained) == 1
    session.change(**{"emg.epochs": 3})
    assert session.recogniser() is not first and len(trained) == 2
    assert trained[1].emg.param_dict() == {"epochs": 3}


@pytest.mark.slow
def test_a_sensor_round_reads_the_gesture_through_the_configs_ensemble(tmp_path):
    config = SCENARIO.make_config(overrides={
        "train_subjects": 3, "seconds": 4.0, "emg.epochs": 4, "emg.width": 8,
        "source_seconds": 3.0})
    session = play.PlaySession(config)
    rec = perform(make_subjects(1, np.random.default_rng(5))[0], "paper", 2.0,
                  np.random.default_rng(6))
    write_leap(tmp_path / "me.leap.jsonl", rec.leap)
    write_myo_csv(tmp_path / "me.myo.csv", rec.myo)
    gesture = session.sensor_gesture(str(tmp_path / "me.leap.jsonl"),
                                     str(tmp_path / "me.myo.csv"))
    assert gesture == "paper"
    ensemble = session.recogniser()
    assert ensemble.emg_.epochs == 4 and ensemble.emg_.width == 8
