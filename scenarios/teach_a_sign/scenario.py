"""teach-a-sign: one-shot learning from demonstration toward a reciprocal sign-language HRI.

A teacher wearing a data glove names a new sign and performs it once; the robot embeds the
demonstration's state image with a triplet-trained CNN, keeps the embedding and an
imitation trajectory in its long-term memory, recognises the sign later and performs it.
`run` reproduces the paper's leave-one-class-out protocol (Tables 1 and 2), adds a stricter
k-held-out protocol and leave-one-performer-out, scores the baselines (DTW and raw-image
1-NN by default) in the same rounds, and ends with a few teach → recognise → perform
episodes on the robot. The embedder and the baselines are components named in the config.
"""

from __future__ import annotations

import numpy as np
import torch

from common.errors import UserError
from common.settings import data_dir
from executors import Execution, Executor, map_jobs
from recognizers.state_image import state_image_rgb
from scenarios.events import Events, Figure
from scenarios.result import Result
from scenarios.spec import Scenario
from scenarios.teach_a_sign.bound import bound_jobs, people, score_bound
from scenarios.teach_a_sign.config import ALIASES, PRESET_HELP, PRESETS, TeachASignConfig
from scenarios.teach_a_sign.data import Demos, auslan_demos, synthetic_demos
from scenarios.teach_a_sign.embedder import keep_run_embedder
from scenarios.teach_a_sign.episodes import run_episodes
from scenarios.teach_a_sign.protocol import (
    NWAYS,
    ProtocolResult,
    baseline_distances,
    class_folds,
    fold_jobs,
    label,
    performer_folds,
    score_folds,
    session_pairs,
    spread_pick,
    summary,
    table1,
    table2,
    train_fold,
)
from scenarios.teach_a_sign.unseen import (
    PROTOCOL,
    OpenSet,
    Vocabulary,
    score_strict_unseen,
    transferred_open_sets,
    unseen_job,
    vocabulary_embedder,
    vocabulary_split,
)


def load_demos(c: TeachASignConfig, executor: Executor | None = None) -> Demos:
    """The run's demonstrations; synthetic sessions are read on `executor` when given."""
    if c.dataset == "auslan":
        demos = auslan_demos(str(data_dir(c.data_dir or None)), c.hand, drift=c.drift,
                             velocity=c.velocity)
        if c.auslan_signs > 0:
            demos = demos.subset(np.isin(demos.labels, demos.classes[:c.auslan_signs]))
        return demos
    demos = synthetic_demos(c.performers, c.repeats, c.seed, c.bad_rate, c.variability,
                            executor=executor)
    return demos.with_velocity() if c.velocity else demos


def _sessions(demos: Demos) -> str:
    days = sorted(set(demos.groups.tolist()))
    return f" from {len(days)} sessions ({', '.join(days)})" if len(days) > 1 else (
        f" from one session ({days[0]}): no cross-session rounds, they need two")


def _plan(c: TeachASignConfig, demos: Demos) -> dict[str, list]:
    classes = demos.classes
    rng = np.random.default_rng(c.seed)
    if c.dataset == "auslan":
        order = list(rng.permutation(classes))
        k = max(c.auslan_folds, 2)
        if len(classes) < 2 * k:  # a fold's rounds need two unseen signs, its net others
            raise UserError(f"Auslan: {len(classes)} sign(s); {k} class-disjoint folds need "
                            f"at least {2 * k} (two unseen signs a fold); lower "
                            f"auslan_folds or give more signs")
        groups = [sorted(order[i::k]) for i in range(k)]
        loco = class_folds(demos, groups, c.validation_fraction, c.seed, strict=True)
        for fold in loco:  # taught on one day, recognised on another (with two days)
            pairs = session_pairs(demos, fold.test)
            if pairs:
                fold.extra["cross_session"] = pairs
        return {"loco": loco, "strict": [], "performer": []}
    loco = class_folds(demos, [[x] for x in spread_pick(classes, c.folds)],
                       c.validation_fraction, c.seed, strict=False)
    order = list(rng.permutation(classes))
    blocks = [sorted(order[i:i + c.strict_k]) for i in range(0, len(order), c.strict_k)]
    strict = class_folds(demos, blocks[:c.strict_folds], c.validation_fraction, c.seed,
                         strict=True) if c.strict_folds > 0 else []
    people = sorted(set(demos.groups.tolist()))
    performer = performer_folds(demos, spread_pick(people, c.performer_folds),
                                c.validation_fraction, c.seed) if c.performer_folds else []
    return {"loco": loco, "strict": strict, "performer": performer}


def run(config: TeachASignConfig, events: Events,
        execution: Execution | None = None) -> Result:
    """Every protocol's folds as jobs on `execution`'s executor (serial by default).

    The executor's workers start first and warm up (imports, the embedder's `warm_up`)
    while this process draws the data; they read the synthetic sessions back, then this
    process computes the baselines' distances.
    """
    torch.set_num_threads(1)
    c = config
    events.log(f"teach-a-sign on {c.dataset} data (seed {c.seed}), embedder "
               f"{c.embedder.name}")
    prototype = c.embedder.build(seed=c.seed)
    with (execution or Execution()).make() as executor:
        executor.prestart((train_fold.__module__, type(prototype).__module__))
        demos = load_demos(c, executor)
        events.log(f"{len(demos)} demonstrations of {len(demos.classes)} signs"
                   + (_sessions(demos) if c.dataset == "auslan" else ""))
        events.check_cancelled()
        plan = _plan(c, demos)  # first: it refuses data too small for the folds
        baselines = baseline_distances(
            demos, [b for b in c.baselines if b != c.embedder.name], c.dtw_step)
        nways = tuple(n for n in NWAYS if c.dataset == "auslan" or n <= len(demos.classes))
        vocabulary = None
        if c.dataset == "synthetic" and c.vocabulary > 0:
            events.log(f"strict-unseen: {c.vocabulary} pseudo-signs to train on")
            vocabulary = vocabulary_split(c.vocabulary, c.performers, c.vocabulary_repeats,
                                          c.seed, c.validation_fraction, c.bad_rate,
                                          c.variability, velocity=c.velocity,
                                          executor=executor)
        bound = vocabulary is not None and c.episode_bound and c.episodes > 0
        persons = people(demos) if bound else []  # one bound network each
        total = (sum(len(v) for v in plan.values()) + (vocabulary is not None)
                 + len(persons) + max(c.episodes, 0))
        result = Result("teach-a-sign", c)
        protocol = _run_protocols(c, prototype, demos, plan, baselines, nways, total,
                                  result, events, executor, vocabulary)
        if bound:  # the rival that knew the signs (`bound`), once the protocols are done
            bound_models = map_jobs(executor, train_fold,
                                    bound_jobs(vocabulary, demos, prototype), events,
                                    labels=[f"bound without {p}" for p in persons],
                                    progress_offset=total - c.episodes - len(persons),
                                    progress_total=total)
    first = plan["loco"][0] if plan["loco"] else None
    model = protocol.models.get(f"loco:{first.name}") if first else None
    kept = label(c.embedder.name)  # the checkpoint of the network the episodes use
    if model is not None and hasattr(model, "to_bytes"):
        result.models[kept] = model.to_bytes()
    calibration, cohort = None, None if first is None else demos.images[first.train]
    if vocabulary is not None and PROTOCOL in protocol.models:
        # episodes with the network that saw no paper sign, its threshold from
        # pseudo-signs it did not train on
        first, model, kept = None, protocol.models[PROTOCOL], f"{kept}_{PROTOCOL}"
        if hasattr(model, "to_bytes"):
            result.models[kept] = model.to_bytes()
        if keep_run_embedder(c, model, vocabulary):
            events.log("its strict-unseen network is kept as the embedder `hri teach` "
                       "gives a new library")
        calibration = vocabulary.demos.subset(np.isin(np.arange(len(vocabulary.demos)),
                                                      vocabulary.val))
        cohort = vocabulary.demos.images[vocabulary.train]
    _learning_curves(protocol, result)
    result.metrics.update({k: float(v) for k, v in demos.stats.items()})
    for k in range(min(4, len(demos))):
        result.frames[f"state_image_{k}_{demos.labels[k]}"] = state_image_rgb(demos.images[k])
    if c.episodes > 0 and model is not None:
        events.progress(total - c.episodes, total, "teach → recognise → perform")
        transferred = _other_folds_open_sets(c, demos, plan["loco"], protocol, model, cohort,
                                             events) if calibration is None else None
        lessons, open_set = run_episodes(c, demos, model, first, result, events,
                                         calibration, cohort, transferred)
        if open_set.cohort is not None and kept in result.models:  # for `hri teach --model`
            result.files[f"models/{kept}.cohort.npy"] = open_set.cohort.npy_bytes()
            result.metrics["open_set.cohort_top_k"] = float(open_set.cohort.top_k)
        if bound:  # the very queries the episodes asked
            score_bound(bound_models, vocabulary, demos, lessons, c.seed, c.open_set_recall,
                        result)
    events.progress(total, total, "done")
    return result


def _other_folds_open_sets(c: TeachASignConfig, demos: Demos, folds: list, protocol:
                           ProtocolResult, model: object, cohort: np.ndarray | None,
                           events: Events) -> tuple[OpenSet, OpenSet] | None:
    """Auslan: the first fold's network cut where the other folds' networks let
    `open_set_recall` of their unseen signs' one-shot matches through
    (`unseen.transferred_open_sets`), not on its own validation takes of signs it trained
    on. None elsewhere (synthetic runs calibrate on held-out pseudo-signs or,
    leave-one-class-out, on the fold's validation)."""
    if c.dataset != "auslan" or cohort is None:
        return None
    others = [(protocol.models[f"loco:{f.name}"], demos.images[f.train],
               demos.subset(np.isin(np.arange(len(demos)), f.test))) for f in folds[1:]
              if f"loco:{f.name}" in protocol.models]
    if not others:
        return None
    events.log(f"open set: the cut that lets {c.open_set_recall:.0%} of the one-shot matches "
               f"through for the other {len(others)} folds' networks, on the signs each "
               "never trained on")
    return transferred_open_sets(model, cohort, others, c.seed, c.open_set_recall)


def _run_protocols(c: TeachASignConfig, prototype: object, demos: Demos,
                   plan: dict[str, list], baselines: dict[str, np.ndarray],
                   nways: tuple[int, ...], total: int, result: Result, events: Events,
                   executor: Executor, vocabulary: Vocabulary | None) -> ProtocolResult:
    """Every protocol's trainings as one batch of jobs, then each protocol scored.

    One batch, not one per protocol: a protocol of one fold (strict, performer,
    strict-unseen) would otherwise hold a pool's other workers idle. The largest training
    (strict-unseen's, on hundreds of pseudo-signs) goes first so it does not start last.
    Each job is seeded by the config alone, so the order changes no number.
    """
    curves: dict[str, tuple] = {}

    def on_fold(_: int, name: str) -> None:  # called when a trained fold is scored
        events.check_cancelled()

    def on_epoch(name: str, epoch: int, _: int, history: dict) -> None:
        xs = list(range(1, epoch + 1))
        curves[f"{name} train"] = (xs, history["train_loss"])
        curves[f"{name} val"] = (xs, history["val_loss"])
        events.figure("learning_curves", Figure.lines(
            "triplet loss per epoch", curves, "epoch", "loss"))

    jobs = [unseen_job(vocabulary, vocabulary_embedder(prototype, c.vocabulary_positives))
            ] if vocabulary is not None else []
    labels = [f"{PROTOCOL} training"] if vocabulary is not None else []
    for name, folds in plan.items():
        jobs += fold_jobs(demos, folds, prototype, c.augment, c.seed)
        labels += [f"{name} fold {k}" for k in range(len(folds))]
    models = map_jobs(executor, train_fold, jobs, events, labels=labels, progress_total=total)
    protocol = ProtocolResult()
    start = int(vocabulary is not None)
    embedder = label(c.embedder.name)
    for name, folds in plan.items():
        part = score_folds(demos, folds, models[start:start + len(folds)], baselines,
                           embedder, nways, c.rounds, c.eval_repeats, c.seed, name, on_fold,
                           on_epoch)
        start += len(folds)
        protocol.rows += part.rows
        protocol.histories.update({f"{name}:{k}": v for k, v in part.histories.items()})
        protocol.models.update({f"{name}:{k}": v for k, v in part.models.items()})
        _report(name, part, nways, result, events)
    if vocabulary is not None:
        part = score_strict_unseen(models[0], demos, baselines, embedder, nways, c.rounds,
                                   c.eval_repeats, c.seed)
        protocol.rows += part.rows
        protocol.histories.update(part.histories)
        protocol.models.update(part.models)
        _report(PROTOCOL, part, nways, result, events)
    return protocol


def _learning_curves(protocol: ProtocolResult, result: Result) -> None:
    shown = [k for k in protocol.histories if k.startswith("loco:")][:4]  # legible plot
    if not shown:  # an embedder that does not train by epochs
        return
    result.figures["learning_curves"] = Figure.lines(
        "triplet loss per epoch (first leave-one-class-out folds)",
        {f"{k[5:]} {s}": (list(range(1, len(protocol.histories[k][f"{s}_loss"]) + 1)),
                          protocol.histories[k][f"{s}_loss"])
         for k in shown for s in ("train", "val")}, "epoch", "loss")


def _report(name: str, part: ProtocolResult, nways: tuple[int, ...], result: Result,
            events: Events) -> None:
    if not part.rows:
        return
    stats = summary(part.rows, name)
    table, prefix = {"loco": ("table1", ""), "strict": ("strict", "strict."),
                     "performer": ("performer_out", "performer."),
                     PROTOCOL: (PROTOCOL, f"{PROTOCOL}.")}[name]
    for (rec, group, n), (mean, _) in stats.items():
        if group == "cross_session":  # Auslan: anchor and query from different sessions
            result.metrics[f"cross_session.{rec}.{n}way"] = mean
        elif name == "loco":
            result.metrics[f"{rec}.{group}.{n}way"] = mean
        elif group == "test":
            result.metrics[f"{prefix}{rec}.{n}way"] = mean
        elif group == "performer":  # strict-unseen, taught by one, shown by another
            result.metrics[f"{name}_performer.{rec}.{n}way"] = mean
    groups = ("test", "performer") if name == PROTOCOL else ("test", "train")
    result.tables[table] = table1(stats, nways, groups)
    if name == "loco":
        result.tables["table2"] = table2(part.rows, name, nways)
        if any(group == "cross_session" for _, group, _ in stats):
            result.tables["cross_session"] = table1(stats, nways, ("cross_session",))
            events.table("cross_session", result.tables["cross_session"])
    events.table(table, result.tables[table])


SCENARIO = Scenario(
    name="teach-a-sign",
    title="Teach a sign: one-shot LfD with a data glove",
    paper="One-shot Learning from Demonstration Approach Toward a Reciprocal Sign "
          "Language-based HRI (RASA robot, Iranian Sign Language)",
    summary="glove demo → state image → triplet CNN embedding → memory → recognise → "
            "imitate on the robot; CNN vs DTW vs raw 1-NN under leave-one-class-out",
    config_class=TeachASignConfig,
    run=run,
    presets=PRESETS,
    key_metric="cnn.test.4way",
    aliases=ALIASES,
    preset_help=PRESET_HELP,
)

__all__ = ["PRESETS", "SCENARIO", "TeachASignConfig", "run"]
