"""teach-a-sign's config: data, the embedder and baselines by name, protocol, robot.

The embedder's hyperparameters are not fields here: they are the parameters of the
registered component (`[embedder]` in TOML, `--set embedder.learning_rate=0.01`), whose
defaults live in its `__init__`. The flat names of earlier versions stay as aliases.
"""

from __future__ import annotations

from dataclasses import dataclass

from common.ranges import AT_LEAST_ONE, FRACTION, NON_NEGATIVE, Range
from scenarios.components import Component
from scenarios.fields import component, component_list, protocol_list, setting

EMBEDDER_PARAMS = ("width", "embedding_dim", "margin", "learning_rate", "batch_size",
                   "max_epochs", "lr_patience", "stop_patience", "negative_pool",
                   "anchor_repeats")
ALIASES = {name: f"embedder.{name}" for name in EMBEDDER_PARAMS} | {
    # how a run executes is an option of `hri run` now (--executor, --address, --workers),
    # recorded as results.json's "execution"; old configs that carry them still load
    "executor": "", "address": "", "workers": ""}


#: every protocol, in the order a run reports them (`protocols/`): the default list runs
#: each one the data and the budget fields allow (`folds.TeachProtocol`)
PROTOCOLS = ("loco", "strict", "performer", "strict-unseen", "cross-session", "episodes",
             "bound")

#: share of the queries of a taught sign, shown by somebody other than its teacher, that
#: the open-set threshold lets through (on signs the embedder never trained on): the
#: recognition a library is asked for. A cut set for 0.90 rejected 0.92-0.95 of the
#: untaught signs and recognised 0.83-0.93 on the synthetic episodes and on Auslan; one set
#: for 0.95 rejects 0.89-0.93 and recognises 0.91-0.96 (docs/teach-a-sign.md, "Recall")
RECALL = 0.95


@dataclass(frozen=True)
class TeachASignConfig:
    """Every field has a default that runs; presets shrink the budget."""

    dataset: str = setting("synthetic", "synthetic glove performers or the real Auslan "
                           "recordings", "data", choices=("synthetic", "auslan"))
    data_dir: str = setting("", "folder holding auslan/ (empty: HRI_DATA_DIR)", "data")
    hand: str = setting("right", "which glove of the Auslan recordings (both: the two "
                        "gloves' 24 rows in each state image; the robot imitates the right)",
                        "data", choices=("right", "left", "both"))
    drift: str = setting("none", "day-to-day drift correction of the Auslan recordings "
                         "(session: each session's tracker offset, rotation and bend gain "
                         "against its own statistics)", "data", choices=("none", "session"))
    velocity: bool = setting(False, "the hand's velocity in place of its tracker position "
                             "(no origin to drift; a sign's movement stands out)", "data")
    auslan_signs: int = setting(0, "use only the first N Auslan signs (0: all 95)", "data",
                                NON_NEGATIVE)
    performers: int = setting(12, "synthetic performers", "data", Range(2))
    repeats: int = setting(3, "demonstrations of each sign per performer", "data",
                           AT_LEAST_ONE)
    variability: float = setting(1.0, "how differently performers sign (1: as measured)",
                                 "data", NON_NEGATIVE)
    bad_rate: float = setting(0.12, "fraction of botched demonstrations", "data", FRACTION)
    vocabulary: int = setting(300, "pseudo-signs the strict-unseen embedder trains on "
                              "(synthetic; 0: strict-unseen and bound off)", "data", NON_NEGATIVE)
    vocabulary_repeats: int = setting(1, "demonstrations of each pseudo-sign per performer",
                                      "data", AT_LEAST_ONE)
    vocabulary_positives: str = setting(
        "farthest", "each triplet's positive when the embedder trains on the pseudo-signs "
        "(strict-unseen, hri teach's default): the take of the anchor's sign "
        "farthest from it, another person's, with margin 0.3; or random, as in the paper "
        "(the paper-sign folds and the bound always draw at random)", "data",
        choices=("farthest", "random"))

    embedder: Component = component(
        "triplet-cnn", "learns the state-image embedding (any registered recognizer "
        "with transform and pairwise)", needs=("fit", "transform", "pairwise"))
    baselines: tuple[str, ...] = component_list(
        ("dtw-1nn", "raw-1nn"), "recognizers scored in the same rounds without training "
        "(one equal to the embedder is scored once, as the embedder)",
        needs=("pairwise",))

    protocols: tuple[str, ...] = protocol_list(
        PROTOCOLS, "the evaluation protocols run (the default list: each one the data and "
        "the fields below allow; named: those, a synthetic-only one refused on Auslan)",
        "teach-a-sign")
    seed: int = setting(0, "seeds every random draw", "protocol", NON_NEGATIVE)
    folds: int = setting(16, "leave-one-class-out folds run (synthetic)", "protocol",
                         AT_LEAST_ONE)
    auslan_folds: int = setting(5, "class-disjoint folds on Auslan (95 classes → 5 × 19; "
                                "quick: 4, two rounds on two workers)",
                                "protocol", Range(2))
    strict_k: int = setting(4, "classes held out together in the strict protocol",
                            "protocol", AT_LEAST_ONE)
    strict_folds: int = setting(4, "strict k-held-out folds (0: strict off)", "protocol",
                                NON_NEGATIVE)
    performer_folds: int = setting(12, "leave-one-performer-out folds (0: performer off)",
                                   "protocol", NON_NEGATIVE)
    augment: int = setting(0, "drifted copies of each training demonstration (tracker "
                           "offset, rotation, scale, bend gain)", "protocol", NON_NEGATIVE)
    rounds: int = setting(1000, "n-way rounds drawn per fold, group and n", "protocol",
                          AT_LEAST_ONE)
    eval_repeats: int = setting(4, "times each fold's rounds are redrawn", "protocol",
                                AT_LEAST_ONE)
    validation_fraction: float = setting(0.2, "share of the training classes' data kept "
                                         "for validation", "protocol",
                                         Range(0, 1, low_open=True, high_open=True))
    dtw_step: int = setting(2, "DTW compares every dtw_step-th frame", "protocol",
                            AT_LEAST_ONE)

    episodes: int = setting(3, "teach → recognise → perform episodes on the robot",
                            "robot", NON_NEGATIVE)
    episode_lessons: int = setting(1, "lessons in all, the people taking turns (each "
                                   "gives an equal share, at least one), each teaching its "
                                   "own draw of `episodes` signs: more give a steadier "
                                   "figure, at a lookup a query", "robot", AT_LEAST_ONE)
    open_set_recall: float = setting(RECALL, "share of another person's takes of a taught "
                                     "sign the episodes' open-set cut lets through, on "
                                     "signs the embedder never trained on: higher "
                                     "recognises more and rejects fewer untaught signs",
                                     "robot", Range(0, 1, low_open=True))
    episode_bound: bool = setting(False, "also score the episodes with, for each person, "
                                  "the embedder trained on the pseudo-signs and every "
                                  "paper-sign take by the others: what knowing the signs "
                                  "gives (synthetic; one strict-unseen training each): "
                                  "the bound protocol with the default list",
                                  "robot")
    robot: str = setting("rasa", "the robot that imitates", "robot", registry="robot")
    engine: str = setting("mujoco", "physics backend", "robot", registry="engine")

    frame_width: int = setting(320, "rendered frame width (pixels)", "output", Range(16))
    frame_height: int = setting(240, "rendered frame height (pixels)", "output", Range(16))


# Auslan in 4 class-disjoint folds (71 training classes each, not 76): two full rounds on a
# pool of two, where 5 leave one core idle for the last fold's whole training
# (`--dataset auslan`: 88 s `wall_time_s` against 128 s, the same session, 2026-12-23).
# `standard` is the budget the docs' figures and the targets are measured on (the quick
# preset until issue 33): each protocol the data allows, the strict-unseen network on 200
# pseudo-signs (`hri teach`'s default embedder, kept in the cache), 60 episode lessons
STANDARD = {"performers": 6, "vocabulary": 200, "folds": 4, "strict_folds": 1,
            "performer_folds": 1, "auslan_folds": 4, "rounds": 300, "eval_repeats": 2,
            "dtw_step": 3, "episodes": 3, "episode_lessons": 60,
            "embedder.width": 8, "embedder.learning_rate": 0.05,
            "embedder.anchor_repeats": 3, "embedder.max_epochs": 40,
            "embedder.negative_pool": 8, "embedder.derivatives": True}
# a smoke run under a minute: Tables 1 and 2 on 3 folds of 4 people (the CNN ahead of
# both baselines at every n; 2 takes a person instead of 3 leave it under a point ahead of
# raw 1-NN at 16-way), and the episodes with the first fold's network (the robot
# performs, on both engines); the embedder spec is standard's, so `hri teach --preset
# quick` gets the default embedder
QUICK = {**STANDARD, "protocols": ("loco", "episodes"), "performers": 4, "folds": 3,
         "rounds": 200, "eval_repeats": 1, "dtw_step": 4, "episode_lessons": 8}
# the paper's budget, spelled out: hours on 2 CPU cores (negative_pool 8: each triplet's
# negative is the hardest of 8 drawn, as this scenario has always trained)
PAPER = {"performers": 12, "repeats": 3, "folds": 16, "rounds": 1000, "eval_repeats": 4,
         "embedder": "triplet-cnn", "embedder.width": 32, "embedder.learning_rate": 0.001,
         "embedder.batch_size": 128, "embedder.max_epochs": 200, "embedder.lr_patience": 4,
         "embedder.stop_patience": 10, "embedder.margin": 0.2,
         "embedder.negative_pool": 8, "episode_lessons": 60}
#: fields a run on the Auslan recordings does not read
SYNTHETIC_ONLY = ("performers", "vocabulary", "folds", "strict_folds", "performer_folds",
                  "episode_bound")
# the real glove across days: quick's budget with the width 95 real classes need, one
# drifted copy of each training demonstration and both gloves (many Auslan signs are
# two-handed: the left glove's rows add 1-3 points at 16-way on every fold); without the
# rates of change, which double an epoch's cost and add 0.4 points on Auslan
AUSLAN = {**{k: v for k, v in STANDARD.items() if k not in SYNTHETIC_ONLY},
          "dataset": "auslan", "protocols": ("loco", "cross-session", "episodes"),
          "embedder.width": 16, "augment": 1, "embedder.derivatives": False, "hand": "both"}
PRESETS = {"quick": QUICK, "standard": STANDARD, "paper": PAPER, "auslan": AUSLAN}
PRESET_HELP = {
    "quick": "a smoke run: loco (Tables 1-2, 3 folds of 4 people) and the episodes on "
             "the first fold's network, the robot performing (under a minute)",
    "standard": "each protocol the data allows: loco on 4 folds, strict, performer, "
                "strict-unseen on 200 pseudo-signs (hri teach's default embedder), 60 "
                "episode lessons (bound with episode_bound = true; Auslan: loco, "
                "cross-session, episodes); the budget the docs' figures are measured on "
                "(minutes)",
    "paper": "the paper's budget (12 people, 16 folds, 200 epochs, SGD 0.001), each "
             "protocol the data allows: about an hour",
    "auslan": "the Auslan recordings: loco's class-disjoint folds, cross-session and the "
              "episodes, both gloves, a width-16 CNN, one drifted copy per training "
              "demonstration (minutes)"}
#: `wall_time_s` of each preset on the reference machine (2 cores shared with other work,
#: load 1-5, seed 0, `auto` executor, an empty cache, 2026-12-25; docs/teach-a-sign.md,
#: "Protocols and presets"; `python benchmarks/teach_a_sign.py --presets` measures them)
PRESET_SECONDS = {"quick": 31.0, "standard": 192.0, "auslan": 240.0}
