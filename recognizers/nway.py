"""n-way one-shot accuracy (§2.3.5): is the one positive nearer than n − 1 negatives?

A round draws an anchor from the target items, one positive (another item with the
anchor's label) and n − 1 negatives (items with other labels) from the benchmark pool; it
counts as correct when the positive is strictly the nearest. Rounds are drawn once and
scored for every recognizer's distance matrix, so the comparison between recognizers is
paired (same anchors, same benchmarks).
"""

from __future__ import annotations

import numpy as np

from common.errors import UserError


def draw_rounds(labels: np.ndarray, anchors: np.ndarray, pool: np.ndarray, n: int,
                rounds: int, rng: np.random.Generator) -> np.ndarray:
    """`rounds` × (n + 1) indices: anchor, positive, then n − 1 negatives.

    Anchors are drawn from `anchors` among those with a positive in `pool`; negatives are
    drawn without replacement when the pool has enough, else with replacement.
    """
    labels = np.asarray(labels)
    anchors, pool = np.asarray(anchors), np.asarray(pool)
    if n < 2:
        raise UserError(f"n-way needs n ≥ 2, got {n}")
    usable = [a for a in anchors if np.any((labels[pool] == labels[a]) & (pool != a))]
    if not usable:
        raise UserError("no anchor has a positive among the benchmark items")
    out = np.empty((rounds, n + 1), dtype=np.int64)
    for r in range(rounds):
        a = usable[rng.integers(len(usable))]
        positives = pool[(labels[pool] == labels[a]) & (pool != a)]
        negatives = pool[labels[pool] != labels[a]]
        if len(negatives) == 0:
            raise UserError("no negatives: the benchmark items all share one label")
        out[r, 0] = a
        out[r, 1] = positives[rng.integers(len(positives))]
        out[r, 2:] = rng.choice(negatives, n - 1, replace=len(negatives) < n - 1)
    return out


def nway_accuracy(distances: np.ndarray, rounds: np.ndarray) -> float:
    """Fraction of rounds whose positive is strictly nearer the anchor than every negative."""
    d = distances[rounds[:, :1], rounds[:, 1:]]
    return float(np.mean(d[:, 0] < d[:, 1:].min(axis=1)))
