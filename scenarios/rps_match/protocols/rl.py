"""rl: Q-learning and Sarsa answering the recognised gesture — Table 3, Figs. 8–9.

The robot sees the human's gesture (the state) and answers with its own (the action);
the reward is a win:draw:lose ratio (`rl_ratios`: 3:2:1, 3:1:0, 3:0:0). For every epoch
count of `rl_epochs` and every ratio, a fresh table of each of the paper's learners
(`table3_responders`: Q-learning, Eq. 6, and Sarsa, Eq. 7, with the `responder`'s α, γ,
q0 and selection rule) is trained against a uniformly random human for that many
epochs, then frozen and scored over `rl_eval_rounds` rounds. For the longest count its
Q-tables are shown live while they train. Figs. 8–9 retrain each learner at the first
ratio for the longest count once per γ of `rl_gammas` and follow the mean Q of its
winning, drawing and losing answers.

Reports tables `table3` (win / draw / lose % per epoch count, learner and ratio),
`table3_paper` (the paper's, in the same layout), `qtable.<learner>.<ratio>` (the
longest count's tables), the metrics `rl.<learner>.<ratio>.win|draw|lose` and the
figures `fig8_qlearning_q_values`, `fig9_sarsa_q_values`. Every training and scoring
round draws from the run's generator, one after another, so this runs in the run's own
process (a job could not continue the generator where occlusion left it).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from scenarios.events import Events, Figure
from scenarios.protocols import Step
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig, table3_responders
from scenarios.rps_match.rl import OUTCOMES, outcome_values, q_table_rows
from scenarios.rps_match.run_data import RPSData
from scenarios.rps_match.shared import RPSProtocol, scratch_rng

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
FIGURES = ("fig8_qlearning_q_values", "fig9_sarsa_q_values")
UNIT_EPOCHS = 1000


def paper_table3() -> list[dict]:
    """The paper's Table 3 in the layout of ours (3:1:0 never loses, 3:0:0 always wins)."""
    rows = []
    for epoch, method, w1, d1, l1, w2, d2 in _PAPER_TABLE3:
        rows.append({"epoch": epoch, "method": method, "3:2:1 win": w1, "3:2:1 draw": d1,
                     "3:2:1 lose": l1, "3:1:0 win": w2, "3:1:0 draw": d2, "3:1:0 lose": 0.0,
                     "3:0:0 win": 100.0, "3:0:0 draw": 0.0, "3:0:0 lose": 0.0})
    return rows


def ratio_key(ratio: str) -> str:
    return "-".join(f"{float(p):g}" for p in ratio.split(":"))


def _cell(agent: Any, epochs: int, ratio: str, config: RPSMatchConfig, events: Events,
          rng: np.random.Generator, live: bool) -> dict[str, float]:
    """Train a fresh table for `epochs`, then score it frozen; shows it live if asked."""
    name = f"qtable.{agent.method}.{ratio_key(ratio)}"

    def show(epoch: int, q: np.ndarray) -> None:
        if epoch % 1000 == 0:
            events.table(name, q_table_rows(q))

    agent.train(ratio, epochs, rng, on_snapshot=show if live else None)
    return agent.evaluate(config.rl_eval_rounds, rng)


class ReinforcementLearning(RPSProtocol):
    name = "rl"
    help = ("Table 3: Q-learning and Sarsa for each reward ratio and epoch count, their "
            "Q-tables, and the Q-value curves of Figs. 8–9")
    tables = ("table3", "table3_paper", "qtable.*")
    jobs = False

    def report(self, config: RPSMatchConfig, data: RPSData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        agents = table3_responders(config)
        self._table3(config, agents, data.rng, result, events)
        for (_, agent), fig in zip(agents, FIGURES, strict=True):
            figure = self._figure(config, agent, data.rng)
            result.figures[fig] = figure
            events.figure(fig, figure)

    @staticmethod
    def _table3(config: RPSMatchConfig, agents: list, rng: np.random.Generator,
                result: Result, events: Events) -> None:
        table3: list[dict] = []
        last = max(config.rl_epochs)
        for epochs in sorted(config.rl_epochs):
            for label, agent in agents:
                row: dict = {"epoch": epochs, "method": label}
                for ratio in config.rl_ratios:
                    scores = _cell(agent, epochs, ratio, config, events, rng,
                                   live=epochs == last)
                    for k in OUTCOMES:
                        row[f"{ratio} {k}"] = round(100 * scores[k], 2)
                    if epochs == last:
                        key = f"{agent.method}.{ratio_key(ratio)}"
                        result.tables[f"qtable.{key}"] = q_table_rows(agent.q_)
                        for k in OUTCOMES:
                            result.metrics[f"rl.{key}.{k}"] = scores[k]
                table3.append(row)
                events.table("table3", table3)
                events.check_cancelled()
        result.tables["table3"] = table3
        result.tables["table3_paper"] = paper_table3()

    @staticmethod
    def _figure(config: RPSMatchConfig, agent: Any, rng: np.random.Generator) -> Figure:
        """Fig. 8 or 9: the learner retrained at the first ratio once per γ."""
        last, ratio = max(config.rl_epochs), config.rl_ratios[0]
        lines = {}
        for gamma in config.rl_gammas:
            fresh = type(agent)(**{**agent.get_params(), "gamma": gamma})
            trained = fresh.train(ratio, last, rng)
            for k, values in outcome_values(trained.snapshots).items():
                lines[f"γ={gamma:g} {k}"] = (trained.snapshot_epochs, values)
        return Figure.lines(f"{agent.method}: mean Q of winning / drawing / losing answers "
                            f"({ratio})", lines, "epoch", "Q value")

    def steps(self, config: RPSMatchConfig, data: RPSData) -> list[Step]:
        (_, agent), _ = table3_responders(config)
        ratio = config.rl_ratios[0]

        def train() -> None:
            type(agent)(**agent.get_params()).train(ratio, UNIT_EPOCHS, scratch_rng())

        def score() -> None:
            agent.evaluate(config.rl_eval_rounds, scratch_rng())

        agent.train(ratio, UNIT_EPOCHS, scratch_rng())
        learners, ratios = 2, len(config.rl_ratios)
        table = learners * ratios * sum(config.rl_epochs) / UNIT_EPOCHS
        figures = learners * len(config.rl_gammas) * max(config.rl_epochs) / UNIT_EPOCHS
        return [Step("train Table 3's tables", table, train, f"{UNIT_EPOCHS} epochs"),
                Step("score the frozen tables", learners * ratios * len(config.rl_epochs),
                     score, f"{config.rl_eval_rounds} rounds"),
                Step("train Figs. 8–9 (one per γ)", figures, train, f"{UNIT_EPOCHS} epochs")]


PROTOCOL = ReinforcementLearning()
