"""Rock-paper-scissors opponents for fair play (both players commit at once).

Each opponent is a small stateful policy over gestures 0 rock, 1 paper, 2 scissors:
`play()` returns its gesture for the coming round, `observe(own, other)` tells it what
was played. All randomness comes from the generator given at construction.

The human-like model follows what people are reported to do in repeated RPS (Wang, Xu &
Zhou 2014, "Social cycling and conditional responses in the Rock-Paper-Scissors game"):
winners tend to stay, losers tend to shift to the gesture that would have beaten the
winner, and people avoid playing the same gesture three times running.
"""

from __future__ import annotations

import numpy as np

from common.errors import UserError, choices_message


def beats(g: int) -> int:
    """The gesture that beats `g`."""
    return (g + 1) % 3


class Opponent:
    """Base: remembers the last round; subclasses decide `play()`."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.history: list[tuple[int, int]] = []  # (own, other)

    def play(self) -> int:
        return int(self.rng.integers(3))

    def observe(self, own: int, other: int) -> None:
        self.history.append((own, other))


class UniformRandom(Opponent):
    """Each gesture with probability ⅓ — unexploitable."""


class Constant(Opponent):
    """Always the same gesture (rock unless told)."""

    def __init__(self, rng: np.random.Generator, gesture: int = 0) -> None:
        super().__init__(rng)
        self.gesture = gesture

    def play(self) -> int:
        return self.gesture


class Cycling(Opponent):
    """rock → paper → scissors → rock …"""

    def play(self) -> int:
        return len(self.history) % 3


class CopyOpponent(Opponent):
    """Plays what the robot played last round."""

    def play(self) -> int:
        return self.history[-1][1] if self.history else super().play()


class WinStayLoseShift(Opponent):
    """Repeats a winning gesture; otherwise moves on to the next gesture."""

    def play(self) -> int:
        if not self.history:
            return super().play()
        own, other = self.history[-1]
        return own if own == beats(other) else (own + 1) % 3


class FrequencyCounter(Opponent):
    """Plays what beats the robot's most frequent gesture so far."""

    def play(self) -> int:
        if not self.history:
            return super().play()
        counts = np.bincount([o for _, o in self.history], minlength=3)
        return beats(int(np.argmax(counts)))


class HumanLike(Opponent):
    """People's biases: win-stay, lose-shift to beat the winner, no triple repeats."""

    def play(self) -> int:
        if not self.history:
            return 0 if self.rng.random() < 0.4 else int(self.rng.integers(3))  # rock first
        own, other = self.history[-1]
        p = np.full(3, 1 / 3)
        if own == beats(other):  # won: tend to stay
            p = np.full(3, 0.2)
            p[own] = 0.6
        elif other == beats(own):  # lost: tend to switch to what beats the winner
            p = np.full(3, 0.2)
            p[beats(other)] = 0.6
        if len(self.history) >= 2 and self.history[-2][0] == own:
            p[own] *= 0.2  # avoid a third repeat
        return int(self.rng.choice(3, p=p / p.sum()))


OPPONENTS: dict[str, type[Opponent]] = {
    "uniform": UniformRandom, "constant": Constant, "cycling": Cycling,
    "copy": CopyOpponent, "win-stay-lose-shift": WinStayLoseShift,
    "frequency": FrequencyCounter, "human-like": HumanLike,
}


def make_opponent(name: str, rng: np.random.Generator) -> Opponent:
    if name not in OPPONENTS:
        raise UserError(choices_message("opponent", name, list(OPPONENTS)))
    return OPPONENTS[name](rng)
