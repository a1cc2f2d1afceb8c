"""Strict-unseen: an embedder trained on pseudo-signs only, tested on the 16 paper signs.

What one-shot LfD promises is a sign the network never saw, taught once. Today's strict
protocol holds out 4 of 16 signs and trains on the other 12, so the embedding learns
those 12; here the embedder trains on a broad vocabulary of pseudo-signs
(`performers.pseudo_signs`: hundreds, each at least a stated distance from the paper
signs and from each other) signed by the same people, validates (early stopping) on
pseudo-signs it does not train on, and every n-way round is drawn from the paper signs —
none of them in training. Two groups, scored for the embedder and every baseline on the
same rounds: `test` (any demonstration against any) and `performer` (the anchor by one
person, positive and negatives by the others: a sign taught by one, shown by another).

The open-set threshold is calibrated on the held-out pseudo-signs too (`open_set_threshold`),
on distances as they are and on S-norm scores against a cohort of the training
pseudo-signs (`training_cohort`, `recognizers.score_norm`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from sklearn.base import clone

from common.errors import UserError
from executors import Executor
from recognizers.metrics import cosine_distances
from recognizers.score_norm import CohortNorm
from scenarios.teach_a_sign.config import RECALL
from scenarios.teach_a_sign.data import Demos, pseudo_demos
from scenarios.teach_a_sign.protocol import ProtocolResult, score_rounds

PROTOCOL = "strict_unseen"
#: people who sign the pseudo-vocabulary, at least: the run's performers (the same
#: generator and seed make them the first ones) and then more. An embedder learns what
#: stays the same across people from many people; the run's handful is too few
SIGNERS = 12
#: training demonstrations kept as the score-normalisation cohort, at most
COHORT = 1000
#: `vocabulary_embedder`'s far positives: each triplet's positive the farthest take of
#: the anchor's sign under the current network, and a wider margin, as that positive
#: lies farther from its anchor than a random one does
FAR_POSITIVES = {"positive_pool": 0, "margin": 0.3}


@dataclass
class Vocabulary:
    """Pseudo-sign demonstrations and their class-disjoint train / validation split."""

    demos: Demos
    train: np.ndarray
    val: np.ndarray


def vocabulary_split(count: int, performers: int, repeats: int, seed: int,
                     fraction: float, bad_rate: float = 0.12, variability: float = 1.0,
                     signers: int = SIGNERS, velocity: bool = False,
                     executor: Executor | None = None) -> Vocabulary:
    """`count` pseudo-signs by the run's `performers` and more people, `signers` in all
    (when that is more); `fraction` of the pseudo-signs (not of their demonstrations)
    validate, so early stopping and the open-set threshold see signs the network never
    trained on, as the paper signs will be; `velocity` as `Demos.with_velocity`; the
    sessions are read on `executor` when given (`data.synthetic_demos`)."""
    demos = pseudo_demos(count, max(performers, signers), repeats, seed, bad_rate,
                         variability, executor)
    if velocity:  # the same input as the paper signs it will be tested on
        demos = demos.with_velocity()
    classes = np.array(demos.classes)
    rng = np.random.default_rng([seed, 17])
    held = rng.choice(classes, max(int(round(fraction * len(classes))), 2), replace=False)
    val = np.isin(demos.labels, held)
    return Vocabulary(demos, np.flatnonzero(~val), np.flatnonzero(val))


@dataclass(frozen=True)
class OpenSet:
    """How a library tells a taught sign from an untaught one: the cut, and the cohort
    its scores are normalised against (None: the cut is on plain distances)."""

    threshold: float
    cohort: CohortNorm | None = None


def training_cohort(model: Any, images: np.ndarray, seed: int = 0) -> CohortNorm:
    """The score normalisation of `model`'s one-shot distances: a cohort of up to
    `COHORT` of the demonstrations it trained on (other signs than any it will be taught),
    drawn with `seed`."""
    pick = np.sort(np.random.default_rng([seed, 29]).permutation(len(images))[:COHORT])
    return CohortNorm(np.asarray(model.transform(images[pick])))


def open_set_threshold(model: Any, images: np.ndarray, labels: np.ndarray,
                       groups: np.ndarray | None = None, recall: float = RECALL,
                       norm: CohortNorm | None = None) -> float:
    """The distance under which `recall` of the one-shot matches fall: a demonstration
    against another person's (another group's) demonstration of the same sign, on signs the
    embedder did not train on. Not the cut that best separates known from unknown queries:
    the unknown side depends on how many signs a library holds and how close they lie to
    each other (3 taught of 40 well-spread pseudo-signs reject far more than 3 of the 16
    paper signs, where Blue, Bye and Hi share handshape and palm), so that cut moves with
    the library and does not transfer; the known side is the embedder's spread of one sign
    across people, and the cut taken on held-out pseudo-signs let about `recall` of the
    paper signs' one-shot matches through as well. Without two groups any other
    demonstration of the sign counts. With `norm` the cut is on the S-norm scores
    (`recognizers.score_norm`), as a library with that cohort compares them."""
    return float(np.quantile(one_shot_matches(model.transform(images), labels, groups, norm),
                             recall))


def one_shot_matches(embeddings: np.ndarray, labels: np.ndarray,
                     groups: np.ndarray | None = None, norm: CohortNorm | None = None
                     ) -> np.ndarray:
    """The distances (S-norm scores with `norm`) of `open_set_threshold`'s matches, from
    the demonstrations' embeddings."""
    labels = np.asarray(labels)
    groups = np.zeros(len(labels)) if groups is None else np.asarray(groups)
    same = labels[:, None] == labels[None]
    cross = same & (groups[:, None] != groups[None])
    pairs = cross if cross.any() else same & ~np.eye(len(labels), dtype=bool)
    if not pairs.any():
        raise UserError("open-set calibration needs a sign with two demonstrations")
    dist = cosine_distances(embeddings)
    if norm is not None:
        stats = norm.stats(embeddings)
        dist = norm.normalise(dist, stats, stats)
    return dist[pairs]


def transferred_open_sets(model: Any, cohort_images: np.ndarray,
                          others: list[tuple[Any, np.ndarray, Demos]], seed: int = 0,
                          recall: float = RECALL) -> tuple[OpenSet, OpenSet]:
    """`model`'s plain and S-norm open sets, cut where `recall` of the one-shot matches
    fall for *other* networks of the same recipe, each on the signs it never trained on
    (`others`: network, what it trained on, its unseen demonstrations — an Auslan run's
    other folds). A network's own validation takes are of signs it trained on, which lie
    closer together than a new sign's takes, so a cut taken there lets too few of a new
    sign's matches through; and `model`'s own unseen signs are what its episodes ask.
    The S-norm scores carry over from network to network: each is normalised against
    that network's own cohort."""
    plain, scores = [], []
    for other, trained, unseen in others:
        embeddings = other.transform(unseen.images)
        plain.append(one_shot_matches(embeddings, unseen.labels, unseen.groups))
        scores.append(one_shot_matches(embeddings, unseen.labels, unseen.groups,
                                       training_cohort(other, trained, seed)))
    return (OpenSet(float(np.quantile(np.concatenate(plain), recall))),
            OpenSet(float(np.quantile(np.concatenate(scores), recall)),
                    training_cohort(model, cohort_images, seed)))


def cohort_open_set(model: Any, cohort_images: np.ndarray, images: np.ndarray,
                    labels: np.ndarray, groups: np.ndarray | None, seed: int = 0,
                    recall: float = RECALL) -> OpenSet:
    """The S-norm open set of `model`: a cohort of `cohort_images` (what it trained on,
    `training_cohort`) and the cut on scores against it that lets `recall` of the
    one-shot matches of `images` through, signs it did not train on
    (`open_set_threshold`)."""
    norm = training_cohort(model, cohort_images, seed)
    return OpenSet(open_set_threshold(model, images, labels, groups, recall, norm), norm)


def vocabulary_open_set(model: Any, vocabulary: Vocabulary, seed: int = 0) -> OpenSet:
    """`cohort_open_set` from the vocabulary `model` trained on: its training
    demonstrations as the cohort, the held-out pseudo-signs as the calibration."""
    d, val = vocabulary.demos, vocabulary.val
    return cohort_open_set(model, d.images[vocabulary.train], d.images[val], d.labels[val],
                           d.groups[val], seed)


def performer_pairs(groups: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """(anchors by one person, everybody else's demonstrations) for every person."""
    return [(np.flatnonzero(groups == who), np.flatnonzero(groups != who))
            for who in sorted(set(groups.tolist()))]


def vocabulary_embedder(prototype: Any, positives: str) -> Any:
    """The embedder the pseudo-signs train (this protocol's and `hri teach`'s default):
    `prototype` with `FAR_POSITIVES` when `positives` is `"farthest"` and the embedder
    mines positives, else as it is (`"random"`: the paper's draw).

    With one take per signer of hundreds of signs, a sign's farthest take is another
    person's way of signing it: what a library taught by one person and shown by another
    must bridge. Quick preset, 60 lessons, best cut at 0.90 rejected, seeds 0 / 1 / 2:
    random 0.942 / 0.898 / 0.951, farthest with margin 0.2 0.946 / 0.917 / 0.950, with
    0.3 0.955 / 0.943 / 0.954 (other network seeds: 0.910 / 0.911 / 0.947 → 0.932 /
    0.945 / 0.942). On the 16 paper signs' three takes a person the farthest take is an
    outlier the network chases (leave-one-performer-out 16-way 0.915 → 0.777; trained on
    every paper-sign take, the episodes' best cut 0.989 → 0.622), so the folds and the
    episodes' bound, which train on paper signs, keep the embedder's own draw."""
    if positives != "farthest" or not set(FAR_POSITIVES) <= set(prototype.get_params()):
        return prototype
    return clone(prototype).set_params(**FAR_POSITIVES)


def unseen_job(vocabulary: Vocabulary, prototype: Any) -> tuple:
    """`train_fold`'s arguments for the embedder of this protocol (`vocabulary_embedder`
    of the run's): trained on the pseudo-signs, validated (early stopping) on the held-out
    ones."""
    v, pseudo = vocabulary, vocabulary.demos
    return (prototype, pseudo.images[v.train], pseudo.labels[v.train], pseudo.images[v.val],
            pseudo.labels[v.val])


def score_strict_unseen(model: Any, demos: Demos, baselines: dict[str, np.ndarray],
                        embedder: str, nways: tuple[int, ...], rounds: int, repeats: int,
                        seed: int) -> ProtocolResult:
    """The paper signs' rounds for the embedder `model` trained by `unseen_job` and the
    baselines (distances over `demos`, all of them)."""
    everyone = np.arange(len(demos))
    groups = {"test": [(everyone, everyone)], "performer": performer_pairs(demos.groups)}
    dists = {embedder: model.pairwise(demos.images), **baselines}
    result = ProtocolResult(models={PROTOCOL: model})
    result.rows = score_rounds(dists, demos.labels, groups, nways, rounds, repeats,
                               np.random.default_rng([seed, 23]), PROTOCOL, "paper signs")
    history = getattr(model, "history_", None)
    if history is not None:
        result.histories[PROTOCOL] = history
    return result
