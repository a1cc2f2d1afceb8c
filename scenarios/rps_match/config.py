"""rps-match's config: data, the five components by name, protocol, robot, output.

The recognizers (`vision`, `emg`, `fusion`), the robot's fair-play `agent` and the
paper's `responder` are registered components; their hyperparameters are their own
`__init__` parameters (`[emg]` in TOML, `--set emg.epochs=3`), not fields here. The flat
names of earlier versions stay as aliases (`--cnn-epochs 5` is `emg.epochs = 5`,
`--rl-gamma 0.5` is `responder.gamma = 0.5`, `--league-memory 2` is `agent.memory = 2`).

**Agent or responder.** The paper's robot answers after it has seen the human's gesture:
its Q-learning / Sarsa is a *responder* (`train`, `answer(seen)`, `observe`; Table 3).
In fair play both commit at once and a player has only the history: an *agent*
(`act(history)`, `observe`). The two are different kinds of component, so each has its
field — `responder` (`q-learning`, `sarsa`) and `agent` (`iocaine`, `multi-markov`, …) —
and `robot_play` says which one the uHand uses. Before this split the paper's learner was
the field `agent`; a config recorded then names it there (`[agent] name = "sarsa"`,
`q0 = …`): rename that table to `[responder]`.

The Kalman filter's `kalman_q` / `kalman_r` are data fields, not `vision` parameters: the
filter runs when windows are cut from the Leap stream, before any recognizer sees them,
and serves the training data, every disturbance, the occlusion test and the sensor round
alike — a `vision` recognizer only ever receives the filtered window means, so a
different one (say `--set vision=nearest-mean`) must keep the same filter.

**Protocols.** `protocols` names what a run does (`scenarios/rps_match/protocols/`), kept
in run order whatever order it is given in, so a set of protocols draws the same numbers
however it is listed. Three fields of earlier versions still turn one on or off (the
protocol's `off`, logged): `emg_dataset = "roshambo"` turns on `roshambo`, a `leap_eval`
folder `leap-eval`, and `robot_rounds = 0` without a `leap_source` turns `robot` off.
The older `stages` (recognition, rl, fairplay, robot) keep meaning what they meant: any
list but all four replaces `protocols` with what those stages ran (the stage
`recognition` was Table 1, interference, occlusion and leap-eval).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np

from common.errors import UserError
from common.ranges import AT_LEAST_ONE, NON_NEGATIVE, POSITIVE, Range
from recognizers.rps_windows import KalmanSettings
from scenarios.components import Component
from scenarios.fields import component, component_list, protocol_list, setting
from scenarios.rps_match.agents import REGISTRY as AGENTS
from scenarios.rps_match.rl import RULES, TabularResponder, parse_ratio

ALIASES = {
    "knn_neighbors": "vision.n_neighbors",
    "cnn_epochs": "emg.epochs", "cnn_width": "emg.width", "cnn_lr": "emg.lr",
    "vision_weight": "fusion.vision_weight",
    "rl_alpha": "responder.alpha", "rl_gamma": "responder.gamma", "rl_q0": "responder.q0",
    "rl_selection": "responder.selection", "rl_epsilon": "responder.epsilon",
    "rl_temperature": "responder.temperature",
    "league_memory": "agent.memory",
}
"""Old flat field → where its value lives now."""

TABLE3 = (("QL", "q-learning"), ("Sarsa", "sarsa"))
"""Table 3's row label → the registered responder it trains (the paper compares both)."""
PROTOCOLS = ("recognition", "interference", "occlusion", "leap-eval", "rl", "fairplay",
             "roshambo", "robot")
"""The built-in protocols in run order (the order they draw from the run's generator)."""
STAGES = ("recognition", "rl", "fairplay", "robot")
Stage = Literal["recognition", "rl", "fairplay", "robot"]
STAGE_PROTOCOLS = {"recognition": ("recognition", "interference", "occlusion", "leap-eval"),
                   "rl": ("rl",), "fairplay": ("fairplay",), "robot": ("robot",)}
"""What each of the older `stages` ran (leap-eval with a `leap_eval` folder; roshambo
ran with `emg_dataset = "roshambo"`, whatever the stages)."""


@dataclass(frozen=True)
class RPSMatchConfig:
    """Every field has a default that runs; presets change a few."""

    emg_dataset: Literal["synthetic", "roshambo"] = setting(
        "synthetic", "roshambo turns on the protocol roshambo: real Myo sEMG (needs data_dir "
        "or HRI_DATA_DIR)", "data")
    data_dir: str | None = setting(None, "folder holding roshambo/ (blank: HRI_DATA_DIR)",
                                   "data")
    recordings: str | None = setting(
        None, "a folder written by hri data rps: its subjects replace the synthetic ones "
        "for Tables 1–2", "data")
    train_subjects: int = setting(10, "subjects the recognizers train on", "data",
                                  AT_LEAST_ONE)
    test_subjects: int = setting(2, "new subjects they are tested on", "data", AT_LEAST_ONE)
    seconds: float = setting(60.0, "how long each gesture is held (at least two windows)",
                             "data", Range(1))
    kalman_q: float = setting(0.5, "Kalman process noise variance of the Leap angles "
                              "(deg², Eqs. 1–4)", "data", POSITIVE)
    kalman_r: float = setting(4.0, "Kalman measurement noise variance (deg²)", "data",
                              POSITIVE)
    leap_source: str = setting("", "one more round from the person's Leap: a JSON-lines "
                               "file or live:leap://HOST:PORT/v6.json", "data")
    myo_source: str = setting("", "and their Myo: a CSV or live:myo://HOST:PORT (both or "
                              "neither)", "data")
    source_seconds: float = setting(2.0, "seconds a live source is read for", "data",
                                    POSITIVE)
    leap_eval: str = setting(
        "", "a folder of labelled Leap recordings (rock/, paper/, scissors/ of *.jsonl) "
        "the run's vision recognizer is scored on (the protocol leap-eval; blank: none)",
        "data")
    humans: str = setting(
        "", "recorded people every fair-play agent replays: an rps-human CSV (gzip or "
        "plain), 'shared' for rps-human/ in data_dir (skipped where it does not exist), "
        "blank for none", "data")

    vision: Component = component(
        "angle-knn", "classifies a window's 15 finger angles", needs=("fit", "predict_proba"))
    emg: Component = component(
        "emg-cnn", "classifies a window's raw 8-channel sEMG (the updating module "
        "retrains it)", needs=("fit", "predict_proba"))
    emg_baseline: Component = component(
        "emg-td-lda", "the sEMG baseline scored beside emg: Table 1, the interference "
        "table, every Roshambo protocol (it must fit [n, 8, samples] windows)",
        needs=("fit", "predict"))
    fusion: Component = component(
        "fusion-ensemble", "fuses the vision and emg members' probabilities (EMG alone "
        "when the fingers are occluded)",
        needs=("fit", "make_members", "assemble", "with_emg", "member_proba"))
    agent: Component = component(
        "iocaine", "the robot's fair-play player: commits before it sees the person's "
        "gesture (league, robot rounds, sensor round, TUI Play)",
        kind="agent", needs=("act", "observe"))
    responder: Component = component(
        "q-learning", "the paper's learner: answers the recognised gesture (robot_play = "
        f"answer); its α, γ, q0 and selection rule ({', '.join(RULES)}) also train "
        "Table 3", kind="responder", needs=("train", "answer", "observe"))
    fairplay_agents: tuple[str, ...] = component_list(
        (), "agents compared against the league, the modelling adversary and the recorded "
        "people (blank: the agent alone)", kind="agent")

    protocols: tuple[str, ...] = protocol_list(
        PROTOCOLS, "what runs, kept in run order: recognition (Table 1), interference "
        "(Table 2), occlusion, leap-eval (with leap_eval), rl (Table 3, Figs. 8–9), "
        "fairplay (league, recorded people), roshambo (with emg_dataset = roshambo), robot "
        "(uHand rounds, the sensor round)", "rps-match")
    stages: tuple[Stage, ...] = setting(
        STAGES, "the older name of protocols: recognition (= recognition, interference, "
        "occlusion, leap-eval), rl, fairplay, robot; any other list than all four replaces "
        "protocols", "protocol")
    seed: int = setting(0, "seeds every random draw", "protocol", NON_NEGATIVE)
    eta: int = setting(20, "η of Algorithm 1: inconsistent windows before retraining",
                       "protocol", AT_LEAST_ONE)
    update_mode: Literal["finetune", "scratch"] = setting(
        "finetune", "retrain from the current weights on the stream, or afresh on "
        "old ∪ stream", "protocol")
    finetune_epochs: int = setting(15, "epochs of one retraining", "protocol", AT_LEAST_ONE)
    occlusion_rate: float = setting(1.0, "finger-occlusion episodes per second in the "
                                    "occlusion test", "protocol", NON_NEGATIVE)
    rl_ratios: tuple[str, ...] = setting(("3:2:1", "3:1:0", "3:0:0"),
                                         "win:draw:lose rewards of Table 3", "protocol")
    rl_epochs: tuple[int, ...] = setting((1000, 2000, 3000, 4000, 5000),
                                         "Table 3 rows: training epochs of a fresh table",
                                         "protocol", AT_LEAST_ONE)
    rl_gammas: tuple[float, ...] = setting((0.1, 0.3, 0.5), "γ values of Figs. 8–9",
                                           "protocol", Range(0, 1, high_open=True))
    rl_eval_rounds: int = setting(600, "rounds the frozen table plays per Table 3 cell",
                                  "protocol", AT_LEAST_ONE)
    league_rounds: int = setting(2000, "fair-play rounds per opponent", "protocol",
                                 AT_LEAST_ONE)

    engine: str = setting("mujoco", "physics backend of the uHand", "robot",
                          registry="engine")
    robot_rounds: int = setting(6, "rounds the uHand plays against test subjects", "robot",
                                NON_NEGATIVE)
    robot_play: Literal["fair", "answer"] = setting(
        "fair", "fair: the agent commits before the person's gesture is seen; answer: the "
        "responder answers the recognised gesture, as in the paper", "robot")
    robot_ratio: str = setting("3:1:0", "win:draw:lose reward the responder trains with "
                               "(robot_play = answer)", "robot")

    frame_size: int = setting(240, "rendered uHand frame size (pixels)", "output",
                              Range(16))

    def __post_init__(self) -> None:
        if bool(self.leap_source) != bool(self.myo_source):
            missing = "myo_source" if self.leap_source else "leap_source"
            raise UserError(f"field {missing!r} is needed too: a sensor round reads the Leap "
                            "and the Myo together")
        if not self.rl_ratios or not self.rl_epochs:
            raise UserError("fields 'rl_epochs' and 'rl_ratios' need at least one entry each")
        for name, ratios in (("rl_ratios", self.rl_ratios), ("robot_ratio", (self.robot_ratio,))):
            for ratio in ratios:
                _check_ratio(name, ratio)
        if set(self.fusion.param_dict()) & {"vision", "emg"}:
            raise UserError("field 'fusion': its members are set by the fields 'vision' and "
                            "'emg' (e.g. --set vision.n_neighbors=3), not as its parameters")
        if self.update_mode == "finetune" and not callable(getattr(self.emg.cls, "partial_fit",
                                                                   None)):
            raise UserError(f"field 'emg': {self.emg.name!r} has no partial_fit, which "
                            "update_mode 'finetune' needs (or set update_mode=scratch)")
        self._resolve_protocols()
        if self.leap_eval and "leap-eval" not in self.protocols:
            raise UserError("field 'leap_eval': scoring Leap recordings is the protocol "
                            "'leap-eval', which protocols leaves out (add it, or leave "
                            "leap_eval blank)")
        if self.leap_source and "robot" not in self.protocols:
            raise UserError("field 'leap_source': the sensor round is part of the protocol "
                            "'robot', which protocols leaves out")
        for name in ("agent", "responder"):
            try:  # a component checks its own choices (a selection rule, histories);
                getattr(self, name).build(seed=self.seed)  # its message names the param
            except UserError as exc:
                raise UserError(f"{name}.{exc}") from None

    def _resolve_protocols(self) -> None:
        """`protocols` in run order, once each; an older config's `stages` (any list but
        all four) replaces them with what those stages ran — with a sensor round but no
        robot stage, the robot protocol with no rounds — and is then set back to all four,
        so the config records (and rebuilds to) its protocols alone."""
        chosen = self.protocols
        if set(self.stages) != set(STAGES):
            ran = {p for s in self.stages for p in STAGE_PROTOCOLS[s]} | {"roshambo"}
            ran -= {"leap-eval"} if not self.leap_eval else set()
            ran -= {"roshambo"} if self.emg_dataset != "roshambo" else set()
            chosen = tuple(p for p in PROTOCOLS if p in ran)
            if self.leap_source and "robot" not in self.stages:
                chosen += ("robot",)
                object.__setattr__(self, "robot_rounds", 0)
            object.__setattr__(self, "stages", STAGES)
        order = {name: k for k, name in enumerate(PROTOCOLS)}
        unique = dict.fromkeys(chosen)  # a plugin's protocols after the built-in ones
        object.__setattr__(self, "protocols", tuple(sorted(
            unique, key=lambda name: order.get(name, len(order)))))


def _check_ratio(field: str, ratio: str) -> None:
    try:
        parts = parse_ratio(ratio)
    except UserError as exc:
        raise UserError(f"field {field!r}: {exc}") from None
    if not all(np.isfinite(parts)) or min(parts) < 0 or max(parts) <= 0:
        raise UserError(f"field {field!r}: {ratio!r} needs three finite rewards ≥ 0, "
                        "at least one above 0")


QUICK = {"seconds": 10.0, "emg.epochs": 8, "finetune_epochs": 10, "rl_epochs": (1000, 5000),
         "rl_gammas": (0.1, 0.5), "league_rounds": 500, "robot_rounds": 3}
STANDARD = {"seconds": 30.0, "league_rounds": 2000, "robot_rounds": 4}
PAPER = {"seconds": 60.0, "emg.epochs": 15, "league_rounds": 5000, "robot_rounds": 6}
FAIRPLAY = {"protocols": ("fairplay",), "humans": "shared",
            "fairplay_agents": tuple(AGENTS.names())}
ROSHAMBO = {"emg_dataset": "roshambo", "protocols": ("roshambo",)}
PRESETS = {"quick": QUICK, "standard": STANDARD, "paper": PAPER, "fairplay": FAIRPLAY,
           "roshambo": ROSHAMBO}
PRESET_SECONDS = {"quick": 8.8, "standard": 23.1, "paper": 51.3, "fairplay": 13.1,
                  "roshambo": 24.9}
"""Each preset's `wall_time_s` measured on the reference machine: 2 cores shared with
other sessions (load 3.5–4.5, so `auto` ran serially), from an empty cache, 25 Dec 2026
(docs/rps-match.md, Presets)."""
PRESET_HELP = {"quick": "a smoke run: every table, frames and the paper's pattern from 10 s "
                        "per gesture, an 8-epoch DCNN and a 500-round league",
               "standard": "30 s per gesture, 4 robot rounds: the figures the docs quote",
               "paper": "60 s per gesture, a 15-epoch DCNN, a 5000-round league: minutes",
               "fairplay": "fair play alone: every agent against the league, the modelling "
                           "adversary and the shared recorded people (--humans FILE)",
               "roshambo": "the sEMG protocols on real Myo data alone (Roshambo in "
                           "HRI_DATA_DIR or --data-dir): emg and emg_baseline, minutes"}


@dataclass(frozen=True)
class UpdateSettings:
    """Algorithm 1's settings in a run (the config's `eta`, `update_mode`,
    `finetune_epochs`); the disturbed stream reaches the module `batch` windows at a time."""

    eta: int = 20
    mode: str = "finetune"
    finetune_epochs: int = 15
    batch: int = 10


def update_settings(config: RPSMatchConfig) -> UpdateSettings:
    return UpdateSettings(config.eta, config.update_mode, config.finetune_epochs)


# -- what the specs build --------------------------------------------------------------

def kalman(config: RPSMatchConfig) -> KalmanSettings:
    return KalmanSettings(config.kalman_q, config.kalman_r)


def emg_model(config: RPSMatchConfig) -> Any:
    """An unfitted EMG classifier from the `emg` spec (the Roshambo tables train it alone)."""
    return config.emg.build(seed=config.seed)


SHORT_KEYS = {"emg-cnn": "dcnn", "emg-td-lda": "lda"}
"""A recognizer's key in metric names (any other recognizer is named by its registry name)."""


def model_keys(config: RPSMatchConfig) -> dict[str, Component]:
    """The sEMG models under their metric keys, `emg` first: `{"dcnn": config.emg, "lda":
    config.emg_baseline}` by default. Metric names say which model, not which field, so
    `--set emg=other-model` reports `other-model.accuracy`, never a `dcnn` it is not;
    when both fields name the same recognizer the baseline's key is `baseline`."""
    emg = SHORT_KEYS.get(config.emg.name, config.emg.name)
    base = SHORT_KEYS.get(config.emg_baseline.name, config.emg_baseline.name)
    return {emg: config.emg, ("baseline" if base == emg else base): config.emg_baseline}


def fusion_model(config: RPSMatchConfig) -> Any:
    """The unfitted ensemble: the `fusion` component around the `vision` and `emg` ones
    (a member's seed is the ensemble's, by default the run's `seed`)."""
    return config.fusion.build(vision=config.vision.build(seed=config.seed),
                               emg=emg_model(config), seed=config.seed)


def robot_agent(config: RPSMatchConfig) -> Any:
    """The robot's fair-play `agent`, fresh, seeded by the run's seed (robot rounds and
    the TUI's Play screen start from the same agent for the same config)."""
    return config.agent.build(seed=config.seed)


def robot_responder(config: RPSMatchConfig) -> Any:
    """The `responder`, trained at `robot_ratio` for the longest of `rl_epochs` against a
    uniformly random human, on a stream of its own: the robot rounds and the TUI's Play
    screen start from the same table for the same config."""
    responder = config.responder.build(seed=config.seed)
    responder.train(config.robot_ratio, max(config.rl_epochs),
                    np.random.default_rng([config.seed, 1]))
    return responder


def table3_responders(config: RPSMatchConfig) -> list[tuple[str, TabularResponder]]:
    """Table 3's learners (Q-learning and Sarsa) with the hyperparameters of the config's
    responder when that is a tabular learner too, else with their own defaults."""
    tabular = issubclass(config.responder.cls, TabularResponder)
    return [(label, (replace(config.responder, name=name) if tabular
                     else Component("responder", name)).build(seed=config.seed))
            for label, name in TABLE3]


def compared_agents(config: RPSMatchConfig) -> list[Component]:
    """The agents of the fair-play comparison: `fairplay_agents` (the config's `agent`
    with its parameters where it is one of them, the others with their defaults), or the
    config's agent alone."""
    if not config.fairplay_agents:
        return [config.agent]
    return [config.agent if config.agent.name == name else Component("agent", name)
            for name in config.fairplay_agents]
