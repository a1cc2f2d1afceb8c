"""The paper's evaluation protocol and the stricter ones, for the CNN and both baselines.

- Leave-one-class-out (§2.3.4–2.3.5): one training per excluded class, ~20 % of the other
  classes' data (stratified) for validation; n-way rounds for the *test* group (anchor and
  positive from the excluded class, negatives from the held-out data of the other
  classes) and the *train* group (everything from the validation data); each repeated.
  On Auslan (95 classes) the folds are class-disjoint groups instead (e.g. 5 × 19), and
  the test group's rounds draw every image from the unseen classes.
- Strict k-held-out: k classes left out together, the test rounds drawn from them only.
- Leave-one-performer-out: train without one performer; anchors are that performer's
  demonstrations, positives and negatives other people's (a sign taught by someone else).

The baselines' distance matrices are computed once for all demonstrations; every fold's
rounds are drawn once and scored for every recognizer (paired comparison). The embedder
is any registered recognizer with `fit`, `transform` and `pairwise`; a baseline is any with
`pairwise` (it learns nothing, so its distances are computed once for all demonstrations).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from sklearn.base import clone
from sklearn.model_selection import train_test_split

import recognizers
from executors import job_events
from recognizers.drift import augment_images
from recognizers.nearest_neighbour import series_dataset
from recognizers.nway import draw_rounds, nway_accuracy
from recognizers.state_image import gloves
from scenarios.teach_a_sign.data import Demos

NWAYS = (4, 8, 12, 16)
LABELS = {"triplet-cnn": "cnn", "dtw-1nn": "dtw", "raw-1nn": "raw"}
"""Short names of the paper's three recognizers in metrics and tables (`cnn.test.4way`);
any other registered recognizer appears under its registry name."""


def label(name: str) -> str:
    return LABELS.get(name, name)


@dataclass
class Fold:
    """One training: which items train, validate and form the test group."""

    name: str
    train: np.ndarray
    val: np.ndarray
    test: np.ndarray
    test_pool: np.ndarray      # positives and negatives of the test group's rounds
    anchors: np.ndarray | None = None  # test anchors, if not `test`
    #: further groups scored with this fold's model: name → (anchors, pool) pairs
    extra: dict[str, list[tuple[np.ndarray, np.ndarray]]] = field(default_factory=dict)


@dataclass
class ProtocolResult:
    rows: list[dict] = field(default_factory=list)   # one per fold × group × repeat × rec × n
    histories: dict[str, dict[str, list[float]]] = field(default_factory=dict)
    models: dict[str, Any] = field(default_factory=dict)


def baseline_distances(demos: Demos, names: list[str], dtw_step: int
                       ) -> dict[str, np.ndarray]:
    """All-pairs distances of each baseline, by label (they learn nothing, so once
    suffices). A recognizer of joint-angle series (`input_kind = "series"`) gets the
    demonstrations' series, every `dtw_step`-th frame; the others get state images.

    They read the imitated hand's glove only (the first block of a two-glove image): in a
    frame distance the other hand's noise weighs as much as this one's, and on the Auslan
    recordings both gloves cost DTW and raw 1-NN 1–5 points, so the one glove is the
    stronger baseline to set the CNN beside."""
    hand = gloves(demos.images.shape[1])[0]
    out = {}
    for name in names:
        baseline = recognizers.get(name)()
        series = getattr(baseline, "input_kind", "") == "series"
        X = series_dataset([s[:, hand] for s in demos.series], dtw_step) if series \
            else demos.images[:, hand]
        out[label(name)] = baseline.pairwise(X)
    return out


def _split(demos: Demos, keep: np.ndarray, fraction: float, seed: int
           ) -> tuple[np.ndarray, np.ndarray]:
    labels = demos.labels[keep]
    try:
        train, val = train_test_split(keep, test_size=fraction, stratify=labels,
                                      random_state=seed)
    except ValueError:  # too few items per class to stratify: a plain random split
        train, val = train_test_split(keep, test_size=fraction, random_state=seed)
    return np.sort(train), np.sort(val)


def class_folds(demos: Demos, held_out: list[list[str]], fraction: float, seed: int,
                strict: bool) -> list[Fold]:
    """One fold per list of held-out classes; `strict` draws test negatives from them too."""
    folds = []
    for classes in held_out:
        out = np.isin(demos.labels, classes)
        train, val = _split(demos, np.flatnonzero(~out), fraction, seed)
        test = np.flatnonzero(out)
        pool = test if strict else np.concatenate([test, val])
        folds.append(Fold("+".join(classes), train, val, test, pool))
    return folds


def session_pairs(demos: Demos, items: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Cross-session rounds within `items`, for every ordered pair of sessions: a library
    taught in one session (the round's positive and negatives, all from it) queried with
    a demonstration from the other (the anchor)."""
    sessions = sorted(set(demos.groups[items].tolist()))
    return [(items[demos.groups[items] == queried], items[demos.groups[items] == taught])
            for taught in sessions for queried in sessions if queried != taught]


def performer_folds(demos: Demos, performers: list[str], fraction: float, seed: int
                    ) -> list[Fold]:
    folds = []
    for who in performers:
        mine = demos.groups == who
        train, val = _split(demos, np.flatnonzero(~mine), fraction, seed)
        others = np.flatnonzero(~mine)
        folds.append(Fold(who, train, val, np.flatnonzero(mine), others,
                          anchors=np.flatnonzero(mine)))
    return folds


def spread_pick(items: list[str], count: int) -> list[str]:
    """`count` items spread evenly over the list (all when count ≥ len or ≤ 0)."""
    if count <= 0 or count >= len(items):
        return list(items)
    return [items[int(i)] for i in np.linspace(0, len(items) - 1, count).round()]


def train_fold(prototype: Any, X: np.ndarray, y: np.ndarray, X_val: np.ndarray,
               y_val: np.ndarray) -> Any:
    """One fold's embedder training: a clone of the unfitted `prototype`. Module level and
    seeded by the config alone, so any executor's workers can run it and give the serial
    run's weights bit for bit. Validation data, progress and cancellation go to `fit`
    when it takes them (the triplet CNN does; a plain estimator's `fit(X, y)` does not)."""
    events = job_events()
    model = clone(prototype)
    takes = inspect.signature(model.fit).parameters
    extra: dict[str, Any] = {}
    if "X_val" in takes:
        extra.update(X_val=X_val, y_val=y_val)
    if "progress" in takes:
        extra["progress"] = lambda e, t, _: events.progress(e, t, f"epoch {e}")
    if "cancelled" in takes:
        extra["cancelled"] = events.check_cancelled
    return model.fit(X, y, **extra)


def fold_jobs(demos: Demos, folds: list[Fold], prototype: Any, augment: int, seed: int
              ) -> list[tuple]:
    """`train_fold`'s arguments for each fold: a clone of `prototype` trained on the fold's
    training images (plus `augment` drifted copies of each), validated on its own. Jobs,
    not a loop, so every protocol's folds can share one pool and keep its workers busy."""
    jobs = []
    for k, f in enumerate(folds):
        X, y = augment_images(demos.images[f.train], demos.labels[f.train], augment,
                              np.random.default_rng([seed, k, 2]))
        jobs.append((prototype, X, y, demos.images[f.val], demos.labels[f.val]))
    return jobs


def score_folds(demos: Demos, folds: list[Fold], models: list[Any],
                baselines: dict[str, np.ndarray], embedder: str, nways: tuple[int, ...],
                rounds: int, repeats: int, seed: int, protocol: str,
                on_fold: Callable[[int, str], None],
                on_epoch: Callable[[str, int, int, dict], None] | None = None,
                extra_only: bool = False) -> ProtocolResult:
    """Score every fold's test and train groups for its trained embedder (labelled
    `embedder`) and every baseline, on the same rounds; and its `extra` groups, from a
    generator of their own (only those with `extra_only`)."""
    result = ProtocolResult()
    for f, (fold, model) in enumerate(zip(folds, models, strict=True)):
        on_fold(f, fold.name)
        history = getattr(model, "history_", None)
        if history is not None:
            if on_epoch is not None:
                on_epoch(fold.name, len(history["val_loss"]), 0, history)
            result.histories[fold.name] = history
        result.models[fold.name] = model
        used = np.unique(np.concatenate([fold.test, fold.val, fold.test_pool]))
        local = {i: k for k, i in enumerate(used)}
        dists = {embedder: model.pairwise(demos.images[used]),
                 **{k: v[np.ix_(used, used)] for k, v in baselines.items()}}
        groups = {"test": [(fold.test if fold.anchors is None else fold.anchors,
                            fold.test_pool)], "train": [(fold.val, fold.val)]}
        # the extra groups draw from their own generator: the others' rounds stay as
        # they were without them
        for k, chosen in enumerate((groups, fold.extra)):
            if extra_only and k == 0:
                continue
            local_groups = {g: [(np.array([local[i] for i in a]),
                                 np.array([local[i] for i in p])) for a, p in pairs]
                            for g, pairs in chosen.items()}
            result.rows += score_rounds(dists, demos.labels[used], local_groups, nways,
                                        rounds, repeats, np.random.default_rng(
                                            [seed, f] + [k] * k), protocol, fold.name)
    return result


def score_rounds(dists: dict[str, np.ndarray], labels: np.ndarray,
                 groups: dict[str, list[tuple[np.ndarray, np.ndarray]]],
                 nways: tuple[int, ...], rounds: int, repeats: int,
                 rng: np.random.Generator, protocol: str, fold: str) -> list[dict]:
    """Rows of n-way accuracy: per repeat, group and n, rounds drawn once from each
    (anchors, pool) pair of the group and scored for every recognizer's distances (a
    group of several pairs, e.g. one per performer, pools their rounds)."""
    rows = []
    for repeat in range(repeats):
        for group, pairs in groups.items():
            for n in nways:
                drawn = np.concatenate([draw_rounds(labels, a, p, n, rounds, rng)
                                        for a, p in pairs])
                for rec, dist in dists.items():
                    rows.append({"protocol": protocol, "fold": fold, "repeat": repeat + 1,
                                 "group": group, "recognizer": rec, "n": n,
                                 "accuracy": nway_accuracy(dist, drawn)})
    return rows


def summary(rows: list[dict], protocol: str) -> dict[tuple[str, str, int], tuple[float, float]]:
    """(recognizer, group, n) → (mean, SD) of accuracy over folds and repeats."""
    out: dict[tuple[str, str, int], list[float]] = {}
    for r in rows:
        if r["protocol"] == protocol:
            out.setdefault((r["recognizer"], r["group"], r["n"]), []).append(r["accuracy"])
    return {k: (float(np.mean(v)), float(np.std(v))) for k, v in out.items()}


def table1(stats: dict[tuple[str, str, int], tuple[float, float]], nways: tuple[int, ...],
           groups: tuple[str, ...] = ("test", "train")) -> list[dict]:
    """The paper's Table 1 layout: a Test and a Train row per recognizer, mean ± SD in %
    (or a row per other group named)."""
    rows = []
    for rec in dict.fromkeys(rec for rec, _, _ in stats):
        for group in groups:
            if (rec, group, nways[0]) not in stats:
                continue
            row: dict = {"recognizer": rec, "group": group.replace("_", "-").capitalize()}
            for n in sorted(nways, reverse=True):
                mean, sd = stats[(rec, group, n)]
                row[f"{n}-way"] = f"{100 * mean:.2f} ± {100 * sd:.2f}"
            rows.append(row)
    return rows


def table2(rows: list[dict], protocol: str, nways: tuple[int, ...]) -> list[dict]:
    """The paper's Table 2 layout: per fold and repeat, train and test accuracies in %."""
    cells: dict[tuple[str, str, int], dict] = {}
    for r in rows:
        if r["protocol"] != protocol:
            continue
        key = (r["recognizer"], r["fold"], r["repeat"])
        row = cells.setdefault(key, {"recognizer": r["recognizer"], "test_class": r["fold"],
                                     "repeat": r["repeat"]})
        row[f"{r['group']}_{r['n']}way"] = round(100 * r["accuracy"], 1)
    ordered = [f"{g}_{n}way" for g in ("train", "test") for n in sorted(nways, reverse=True)]
    return [{k: row[k] for k in ("recognizer", "test_class", "repeat")} |
            {k: row.get(k) for k in ordered} for row in cells.values()]
