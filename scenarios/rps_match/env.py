"""`hri/RPSMatch-v0`: fair-play rock-paper-scissors as a Gymnasium environment.

In the paper the robot answers after seeing the human's gesture; in real RPS both commit
at once, so all a player can use is the history. The observation is the last `memory`
rounds, each as (opponent gesture, agent gesture) with 0 = no round yet and 1..3 = rock,
paper, scissors; the action is the agent's gesture (0..2); the reward +1 win, 0 draw,
−1 lose; an episode is `rounds` rounds (truncation). Registered on import, so
`import scenarios.rps_match.env; gymnasium.make("hri/RPSMatch-v0", opponent="cycling")`
works with any agent; without that import, name the module in the id and Gymnasium
imports it: `gymnasium.make("scenarios.rps_match.env:hri/RPSMatch-v0")`. (Gymnasium 1.0
dropped the `gymnasium.envs` entry-point group that older releases read at import, so an
installed package can no longer register a bare id by itself.)

`opponent` names a synthetic opponent (`performers.rps_opponents`) or a recorded person:
`opponent="replay:PATH", game=K` replays game K of an rps-human CSV (`humans`). A
replay is not reactive, so the agent gesture in the observation is the move the person
faced in the recording (also `info["faced"]`); the action decides only the outcome.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from common.errors import UserError
from performers.rps_opponents import Opponent, make_opponent
from scenarios.rps_match.humans import ReplayOpponent, pick_game, read_games
from scenarios.rps_match.rl import OUTCOMES, outcome

ENV_ID = "hri/RPSMatch-v0"
REWARD = {0: 1.0, 1: 0.0, 2: -1.0}
REPLAY = "replay:"
SYNTHETIC_ROUNDS = 100


class RPSMatchEnv(gymnasium.Env):
    """Repeated RPS against a registered opponent or a replayed person (by name)."""

    metadata = {"render_modes": []}

    def __init__(self, opponent: str = "uniform", rounds: int | None = None, memory: int = 1,
                 game: int | None = None) -> None:
        if opponent.startswith(REPLAY):
            path = opponent[len(REPLAY):]
            self._game = pick_game(read_games(path), game, path)
            available = len(self._game.moves)
            if rounds is not None and rounds > available:
                raise UserError(f"{path}: game {self._game.game} has {available} rounds, "
                                f"not {rounds}")
        else:
            if game is not None:
                raise UserError("game= picks a recorded game: it needs opponent='replay:PATH'")
            self._game = None
            make_opponent(opponent, np.random.default_rng(0))  # checks the name
        self.opponent_name, self.memory = opponent, memory
        self.rounds = rounds or (len(self._game.moves) if self._game else SYNTHETIC_ROUNDS)
        self.observation_space = spaces.MultiDiscrete([4] * (2 * memory))
        self.action_space = spaces.Discrete(3)
        self._history: list[tuple[int, int]] = []
        self._opponent = self._make_opponent(np.random.default_rng(0))

    def _make_opponent(self, rng: np.random.Generator) -> Opponent:
        if self._game is not None:
            return ReplayOpponent(self._game, rng)
        return make_opponent(self.opponent_name, rng)

    def _obs(self) -> np.ndarray:
        last = self._history[-self.memory:]
        pad = [(0, 0)] * (self.memory - len(last))
        return np.array([v for h, a in pad + [(h + 1, a + 1) for h, a in last]
                         for v in (h, a)], dtype=np.int64)

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self._opponent = self._make_opponent(self.np_random)
        self._history = []
        return self._obs(), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        action = int(action)
        if not self.action_space.contains(action):
            raise ValueError(f"action must be 0, 1 or 2, got {action}")
        human = self._opponent.play()
        faced = self._opponent.faced(action)
        self._opponent.observe(human, faced)
        self._history.append((human, faced))
        k = outcome(human, action)
        truncated = len(self._history) >= self.rounds
        return self._obs(), REWARD[k], False, truncated, {
            "outcome": OUTCOMES[k], "opponent_gesture": human, "faced": faced}


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="scenarios.rps_match.env:RPSMatchEnv")
