"""`rps-match`: AdaRL-MDF — Leap + Myo fusion, the updating module, Q-learning / Sarsa,
and a uHand that plays rock-paper-scissors; plus fair play beyond the paper.

The config (`RPSMatchConfig`) and what its component specs build are in `config`. Stages
(each reports progress and its tables as soon as they exist):
1. synthetic subjects (10 train + 2 test) → Table 1 (the `fusion` ensemble, its `vision`
   member — the paper's k-NN — and its `emg` member, the DCNN);
2. interference (rotation, gains, new subject) → the updating module → Table 2;
3. Leap occlusion → the ensemble falls back on sEMG;
4. Q-learning and Sarsa (the `responder`s) for each reward ratio and epoch count →
   Table 3, Q-tables (live), Q-value evolution for γ ∈ rl_gammas (Figs. 8–9);
5. fair play: the config's `agent` (and `fairplay_agents`) against seven synthetic
   opponents, the modelling adversary and the recorded people of `humans`
   (`fairplay_stage`);
6. with `emg_dataset = "roshambo"`: the `emg` and `emg_baseline` components on real
   Myo data (leave-one-subject-out, a new person's calibration, interference and the
   updating module; `roshambo_stage`);
7. the robot: the uHand plays test subjects — the `agent` committing first, or with
   `robot_play = "answer"` the `responder` answering the recognised gesture — (frames);
   with `leap_source`/`myo_source`, one more round from the person's sensors.

With `leap_eval`, the vision recognizer trained in stage 1 also scores a folder of the
researcher's own labelled Leap recordings (`leap_eval`; the folder is read first).

`stages` picks which of 1–3 (recognition), 4 (rl), 5 (fairplay) and 7 (robot) run.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from threadpoolctl import threadpool_limits

from common.errors import UserError
from common.settings import data_dir
from executors import Execution
from scenarios.events import Events, Figure
from scenarios.result import Result
from scenarios.rps_match.baseline import baseline_row, baseline_update
from scenarios.rps_match.config import (
    ALIASES,
    PRESET_HELP,
    PRESETS,
    RPSMatchConfig,
    fusion_model,
    kalman,
    model_keys,
    table3_responders,
    update_settings,
)
from scenarios.rps_match.fairplay_stage import fair_play, recorded_people
from scenarios.rps_match.leap_eval import leap_eval_stage, read_leap_eval
from scenarios.rps_match.player import RobotPlayer
from scenarios.rps_match.recognition import (
    Windows,
    interferences,
    occlusion_table,
    subject_data,
    table1,
    table2,
    update_experiment,
)
from scenarios.rps_match.rl import OUTCOMES, outcome_values, q_table_rows
from scenarios.rps_match.robot_rounds import robot_rounds, sensor_round
from scenarios.rps_match.roshambo import EmgWindows, session_windows
from scenarios.rps_match.roshambo_stage import (
    check_emg_classifier,
    roshambo_stage,
    roshambo_steps,
)
from scenarios.spec import Scenario
from sensors.roshambo import read_roshambo

# The paper's Table 3 (γ = 0.1): epoch, method, 3:2:1 win/draw/lose %, 3:1:0 win/draw %
# (its 3:1:0 losses are 0 and 3:0:0 is 100/0/0 in every row)
_PAPER_TABLE3 = (
    (1000, "QL", 24.84, 38.20, 36.97, 65.33, 34.67),
    (1000, "Sarsa", 25.83, 41.00, 33.17, 61.50, 38.50),
    (2000, "QL", 36.17, 31.83, 32.00, 57.50, 42.50),
    (2000, "Sarsa", 28.83, 36.33, 34.84, 64.17, 35.83),
    (3000, "QL", 36.67, 33.17, 30.16, 60.83, 39.17),
    (3000, "Sarsa", 41.17, 27.50, 31.33, 59.17, 40.83),
    (4000, "QL", 38.83, 34.17, 27.00, 59.00, 41.00),
    (4000, "Sarsa", 39.67, 32.33, 28.00, 58.33, 41.67),
    (5000, "QL", 42.83, 32.33, 24.84, 59.67, 40.33),
    (5000, "Sarsa", 42.83, 31.83, 25.34, 59.33, 40.67),
)


def paper_table3() -> list[dict]:
    """The paper's Table 3 in the layout of ours (3:1:0 never loses, 3:0:0 always wins)."""
    rows = []
    for epoch, method, w1, d1, l1, w2, d2 in _PAPER_TABLE3:
        rows.append({"epoch": epoch, "method": method, "3:2:1 win": w1, "3:2:1 draw": d1,
                     "3:2:1 lose": l1, "3:1:0 win": w2, "3:1:0 draw": d2, "3:1:0 lose": 0.0,
                     "3:0:0 win": 100.0, "3:0:0 draw": 0.0, "3:0:0 lose": 0.0})
    return rows


def _ratio_key(ratio: str) -> str:
    return "-".join(f"{float(p):g}" for p in ratio.split(":"))


def _table1(config: RPSMatchConfig, train: Windows, test: Windows, events: Events,
            result: Result) -> tuple[Any, Any]:
    """Table 1 (ensemble, vision and emg members) and the `emg_baseline` beside them;
    returns the fitted ensemble and baseline."""
    rows, ensemble = table1(fusion_model(config), train, test)
    (emg, _), (base, baseline) = model_keys(config).items()
    row, fitted = baseline_row(baseline, config.seed, ensemble, train, test)
    rows.append(row)
    result.tables["table1"] = rows
    events.table("table1", rows)
    for row, key in zip(rows, ("ensemble", "knn", emg, base), strict=True):
        result.metrics[f"{key}.accuracy"] = row["accuracy"]
    if hasattr(ensemble.emg_, "state_dict"):  # a torch member: keep its weights
        result.models[emg] = ensemble.emg_.state_dict()
    return ensemble, fitted


def _recognition(config: RPSMatchConfig, events: Events, rng: np.random.Generator,
                 result: Result, tick) -> tuple[Any, Windows]:
    n_people = config.train_subjects + config.test_subjects
    if config.recordings:
        events.log(f"reading Leap + Myo recordings from {config.recordings}")
    else:
        events.log(f"recording {n_people} synthetic subjects, {config.seconds:g} s per gesture")
    data = subject_data(config, rng, tick)
    is_train = data.subject <= config.train_subjects
    train, test = data.take(is_train), data.take(~is_train)
    ensemble, baseline = _table1(config, train, test, events, result)
    emg, base = model_keys(config)
    base_rng = np.random.default_rng([config.seed, 2])  # the baseline's: others' draws stay
    tick()

    settings = update_settings(config)
    interference_rows = []
    for name, disturbed in interferences(test, n_people, config.seconds, kalman(config),
                                         rng).items():
        events.check_cancelled()
        row, module, later = update_experiment(name, ensemble, train, test, disturbed,
                                               settings, rng)
        row.update(baseline_update(base, baseline, ensemble, train, test, disturbed,
                                   settings, base_rng))
        interference_rows.append(row)
        events.table("interference", interference_rows)
        if name.startswith("armband"):
            result.metrics[f"{emg}.accuracy.interfered"] = row["dcnn.interfered"]
            result.metrics[f"{emg}.accuracy.updated"] = row["dcnn.updated"]
            result.tables["table2"] = table2(row, module, later)
            events.table("table2", result.tables["table2"])
        tick()
    result.tables["interference"] = interference_rows

    rows = occlusion_table(ensemble, train, config.train_subjects, config.test_subjects,
                           config.seconds, config.occlusion_rate, kalman(config), rng)
    result.tables["occlusion"] = rows
    events.table("occlusion", rows)
    result.metrics["ensemble.accuracy.occluded"] = rows[-1]["accuracy"]
    result.metrics["knn.accuracy.occluded"] = rows[0]["accuracy"]
    tick()
    return ensemble, test


def _table3_cell(agent: Any, epochs: int, ratio: str, config: RPSMatchConfig, events: Events,
                 rng: np.random.Generator, live: bool) -> dict[str, float]:
    """Train a fresh table for `epochs`, then score it frozen; shows it live if asked."""
    name = f"qtable.{agent.method}.{_ratio_key(ratio)}"

    def show(epoch: int, q: np.ndarray) -> None:
        if epoch % 1000 == 0:
            events.table(name, q_table_rows(q))

    agent.train(ratio, epochs, rng, on_snapshot=show if live else None)
    return agent.evaluate(config.rl_eval_rounds, rng)


def _reinforcement(config: RPSMatchConfig, events: Events, rng: np.random.Generator,
                   result: Result, tick) -> None:
    """Table 3: both of the paper's learners for every epoch count and reward ratio."""
    table3: list[dict] = []
    last = max(config.rl_epochs)
    agents = table3_responders(config)
    for epochs in sorted(config.rl_epochs):
        for label, agent in agents:
            row: dict = {"epoch": epochs, "method": label}
            for ratio in config.rl_ratios:
                scores = _table3_cell(agent, epochs, ratio, config, events, rng,
                                      live=epochs == last)
                for k in OUTCOMES:
                    row[f"{ratio} {k}"] = round(100 * scores[k], 2)
                if epochs == last:
                    key = f"{agent.method}.{_ratio_key(ratio)}"
                    result.tables[f"qtable.{key}"] = q_table_rows(agent.q_)
                    for k in OUTCOMES:
                        result.metrics[f"rl.{key}.{k}"] = scores[k]
            table3.append(row)
            events.table("table3", table3)
            events.check_cancelled()
        tick()
    result.tables["table3"] = table3
    result.tables["table3_paper"] = paper_table3()

    for (_, agent), fig in zip(agents, ("fig8_qlearning_q_values", "fig9_sarsa_q_values"),
                               strict=True):
        lines = {}
        for gamma in config.rl_gammas:
            fresh = type(agent)(**{**agent.get_params(), "gamma": gamma})
            trained = fresh.train(config.rl_ratios[0], last, rng)
            for k, values in outcome_values(trained.snapshots).items():
                lines[f"γ={gamma:g} {k}"] = (trained.snapshot_epochs, values)
        figure = Figure.lines(f"{agent.method}: mean Q of winning / drawing / losing "
                              f"answers ({config.rl_ratios[0]})", lines, "epoch", "Q value")
        result.figures[fig] = figure
        events.figure(fig, figure)
    tick()


def _roshambo_data(config: RPSMatchConfig) -> EmgWindows | None:
    """With `emg_dataset = "roshambo"`, its windows; the sEMG models that will train are
    checked too — all before any work (a missing folder or a recognizer that is no sEMG
    classifier is one line, exit 2)."""
    roshambo = config.emg_dataset == "roshambo"
    if roshambo:
        check_emg_classifier(config.emg, "emg", config.seed)
    if roshambo or "recognition" in config.stages:  # Table 1 scores the baseline too
        check_emg_classifier(config.emg_baseline, "emg_baseline", config.seed)
    if not roshambo:
        return None
    folder = data_dir(config.data_dir)
    data = session_windows(read_roshambo(folder))
    if len(np.unique(data.subject)) < 2:
        raise UserError(f"{folder}: Roshambo recordings of {len(np.unique(data.subject))} "
                        "person; leave-one-subject-out needs two or more")
    return data


def run(config: RPSMatchConfig, events: Events,
        execution: Execution | None = None) -> Result:
    """All stages at one thread each for torch and OpenMP (2 cores shared by many); the
    fair-play agents run as jobs on `execution` (serially by default)."""
    torch.set_num_threads(1)
    with threadpool_limits(limits=1):
        return _run(config, events, execution or Execution())


def _run(config: RPSMatchConfig, events: Events, execution: Execution) -> Result:
    rng = np.random.default_rng(config.seed)
    result = Result("rps-match", config)
    games, note = recorded_people(config)  # a bad file fails here, before any work
    evalset = read_leap_eval(config.leap_eval)  # so does a bad leap_eval folder
    if note:
        events.log(note)
    stages = set(config.stages)
    total = ((config.train_subjects + config.test_subjects + 5) * ("recognition" in stages)
             + (len(config.rl_epochs) + 1) * ("rl" in stages) + ("fairplay" in stages)
             + ("robot" in stages))
    roshambo = _roshambo_data(config)  # a missing folder or bad model fails here too
    if roshambo is not None:
        total += roshambo_steps(roshambo)
    done = [0]

    def tick() -> None:
        done[0] += 1
        events.progress(done[0], total, "rps-match")
        events.check_cancelled()

    if "recognition" in stages:
        ensemble, test = _recognition(config, events, rng, result, tick)
        leap_eval_stage(evalset, ensemble, config, events, result)
    if "rl" in stages:
        _reinforcement(config, events, rng, result, tick)
    if "fairplay" in stages:
        fair_play(config, events, result, execution, games, (done[0], total))
        tick()
    if roshambo is not None:
        roshambo_stage(config, roshambo, events, rng, result, tick)
    player = RobotPlayer(config)
    if "robot" in stages:
        robot_rounds(config, events, rng, result, ensemble, test, player)
        tick()
    if config.leap_source:
        sensor_round(config, events, result, ensemble, player)
    return result


SCENARIO = Scenario(
    name="rps-match",
    title="Rock-paper-scissors with a robot hand (AdaRL-MDF)",
    paper="An adaptive reinforcement learning-based multimodal data fusion framework for "
          "human-robot confrontation gaming (Qi, Fan, Karimi, Su)",
    summary="Leap angles (Kalman, k-NN) + Myo sEMG (1-D CNN) ensemble, the updating module, "
            "Q-learning/Sarsa answering the recognised gesture (Table 3), fair-play agents "
            "against a league and recorded people, the uHand",
    config_class=RPSMatchConfig,
    run=run,
    presets=PRESETS,
    key_metric="ensemble.accuracy",
    aliases=ALIASES,
    preset_help=PRESET_HELP,
)
