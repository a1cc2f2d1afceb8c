"""Teach → recognise → perform episodes at the end of a teach-a-sign run.

With the strict-unseen network when it ran (no paper sign in its training), else the first
fold's network: on the signs that fold held out when they are enough for lessons (an
Auslan fold's, a quarter of the classes), so every sign taught and asked is one the
network never trained on, as a user's will be; a leave-one-class-out fold holds out one,
and then every sign is used, the first teacher starting with that one. Every
person in turn is the teacher: they teach `episodes` signs once each into a fresh library,
every take of those signs by every other person is recognised, and every take of every
sign not taught, by everybody, must come out `unknown`. One teacher with three signs gives
15 taught queries a take — one miss moves the rate by 7 points and the figure says more
about which three signs were drawn than about the embedder — so each teacher draws their
own signs and the rates pool every library, and every take is asked, not only each
person's first (three times the queries at the cost of a lookup each). With few people
(three Auslan sessions: three lessons) each gives several lessons, each its own
draw of signs, for the same reason: `episode_lessons` in all (the presets: 60, so a
figure pools ~60 lessons whether 3 sessions or 12 people teach). The first
lesson's signs are the robot's: it performs each (frames, hand position and orientation
error); the first is also played on another registered engine and the two engines' joint
trajectories compared (parity).
The libraries normalise their one-shot scores against a cohort of what the network
trained on (`recognizers.score_norm`), as the ones `hri teach` starts do; the same lessons
cut on plain distances are scored beside them (`episodes.plain.*`). Beside the rates at the
run's threshold, `episodes.best_cut.recognised` says how many taught queries the best
threshold of all would recognise at 90 % of the untaught rejected: whether the embedding
or the threshold holds the episodes back.
"""

from __future__ import annotations

import numpy as np

import engines
from engines.playback import Playback
from recognizers.hand_track import HandTrack
from robots.trajectory import Trajectory
from scenarios.events import Events
from scenarios.result import Result
from scenarios.teach_a_sign.config import TeachASignConfig
from scenarios.teach_a_sign.data import Demos
from scenarios.teach_a_sign.lfd import Embedder, perform, teach
from scenarios.teach_a_sign.library import Example, SignLibrary
from scenarios.teach_a_sign.protocol import Fold
from scenarios.teach_a_sign.unseen import OpenSet, cohort_open_set, open_set_threshold

#: the share of untaught queries `episodes.best_cut.recognised` rejects: the rejection
#: the episodes are judged at
BEST_CUT_REJECTED = 0.9


def _track(demos: Demos, i: int) -> HandTrack:
    return HandTrack(demos.imitation_series(i), demos.fps, "right", demos.arm_length)


def _first_by(demos: Demos, name: str, who: str) -> int | None:
    """`who`'s first demonstration of `name` (None: all their takes were bad)."""
    idx = np.flatnonzero((demos.labels == name) & (demos.groups == who))
    return int(idx[0]) if len(idx) else None


def _shown_by(demos: Demos, name: str, skip: str | None) -> list[int]:
    """Every demonstration of `name` by every person but `skip` (the teacher)."""
    others = demos.groups != skip if skip is not None else True
    return [int(i) for i in np.flatnonzero((demos.labels == name) & others)]


def draw_lessons(demos: Demos, count: int, first: list[str], seed: int, lessons: int = 1
                 ) -> list[tuple[str, dict[str, int], list[str]]]:
    """Per lesson — at least `lessons` in all, each person in turn giving an equal share,
    at least one —: the teacher, the signs they teach (sign → their demonstration) and the
    signs left untaught, each lesson its own draw; the first lesson starts with `first`."""
    rng = np.random.default_rng(seed)
    teachers = sorted(set(demos.groups.tolist()))
    out = []
    for who in teachers:
        for _ in range(-(-lessons // len(teachers))):  # ceil: an equal share, ≥ 1
            lead = first if not out else []
            order = lead + [str(c) for c in rng.permutation(demos.classes) if c not in lead]
            taught: dict[str, int] = {}
            for name in order:
                i = _first_by(demos, name, who)
                if i is not None and len(taught) < count:
                    taught[name] = i
            out.append((who, taught, [c for c in order if c not in taught]))
    return out


def _queries(library: SignLibrary, embeddings: np.ndarray, demos: Demos, who: str,
             taught: dict[str, int], never: list[str], shown_by: str | None = None
             ) -> list[dict]:
    """Rows: each taught sign shown by everybody else, each untaught one by everybody
    (only the demonstrations by `shown_by`, when given)."""
    asked = [(name, i) for name in taught for i in _shown_by(demos, name, who)]
    asked += [(f"(never taught: {name})", i) for name in never
              for i in _shown_by(demos, name, None)]
    if shown_by is not None:
        asked = [(name, i) for name, i in asked if demos.groups[i] == shown_by]
    rows = []
    for name, i in asked:
        match = library.recognize(embeddings[i])
        rows.append({"taught": name, "by": who if not name.startswith("(") else "",
                     "teacher": who, "shown_by": str(demos.groups[i]),
                     "recognised": match.sign, "nearest": match.nearest,
                     "distance": round(match.distance, 4), "score": round(match.score, 4),
                     "runner_up": match.runner_up or ""})
    return rows


def run_episodes(config: TeachASignConfig, demos: Demos, model: Embedder,
                 fold: Fold | None, result: Result, events: Events,
                 calibration: Demos | None = None,
                 cohort_images: np.ndarray | None = None,
                 open_sets: tuple[OpenSet, OpenSet] | None = None) -> tuple[list, OpenSet]:
    """Every person in turn teaches `episodes` signs once each into a fresh library, in
    `episode_lessons` lessons in all (see the module docstring): `episodes.recognised` is
    the share of the taught signs' queries recognised, `episodes.unknown_rejected` the
    share of the untaught signs' queries that come out `unknown`, over every lesson's
    library. The robot performs the first lesson's signs. The open-set threshold comes
    from `calibration` (signs the network did not train on), else the fold's validation
    data. With `cohort_images` (what the network trained on) the libraries rank and cut
    S-norm scores against a cohort of them, as `hri teach`'s do, and `episodes.plain.*`
    are the same lessons cut on plain distances beside them. `open_sets` (plain, S-norm)
    are cuts calibrated elsewhere (`unseen.transferred_open_sets`: on other folds' unseen
    signs), in place of either. Returns the lessons (`draw_lessons`, over the
    demonstrations asked: `demos`, or its held-out signs' share), for scoring the same
    queries otherwise, and the open set the libraries had."""
    if open_sets is None:
        open_sets = _open_sets(model, demos, fold, calibration, cohort_images, config.seed,
                               config.open_set_recall)
    plain, open_set = open_sets
    result.metrics["open_set.threshold"] = plain.threshold
    if open_set is not plain:
        result.metrics["open_set.normalised_threshold"] = open_set.threshold
    asked = _unseen_signs(demos, fold, config.episodes)
    if asked is not demos:
        events.log(f"episodes: the {len(asked.classes)} signs the first fold's network "
                   "never trained on")
    demos = asked
    first = [fold.name] if fold is not None and fold.name in demos.classes else []
    lessons = draw_lessons(demos, config.episodes, first, config.seed, config.episode_lessons)
    embeddings = np.asarray(model.transform(demos.images))
    rows, imitation, pos_errors, rot_errors = [], [], [], []
    for k, (who, taught, never) in enumerate(lessons):
        events.check_cancelled()
        with _library(open_set, embeddings.shape[1]) as library:
            for j, (name, i) in enumerate(taught.items()):
                if k == 0:  # the robot's teacher: the full teach path, then it performs
                    done = teach(library, model, name, _track(demos, i), f"demo {i}",
                                 config.robot, image=demos.images[i])
                    pos_errors.append(done.imitation.position_error_m)
                    rot_errors.append(done.imitation.orientation_error_deg)
                    imitation.append({"sign": name, "by": who, "hand_position_error_m":
                                      round(float(np.mean(pos_errors[-1])), 4),
                                      "hand_orientation_error_deg":
                                      round(float(np.mean(rot_errors[-1])), 2)})
                    _perform(config, name, done.imitation.trajectory, result, events,
                             j == 0)
                else:  # the other teachers' libraries are for recognition only
                    library.teach(name, _example(demos, embeddings, name, i))
            rows += [{**row, "lesson": k + 1}
                     for row in _queries(library, embeddings, demos, who, taught, never)]
    _record(rows, imitation, pos_errors, rot_errors, result, events)
    if open_set is not plain:
        record_rates(result, "episodes.plain",
                     *rates(recognised_only(lessons, plain, embeddings, demos)))
    return lessons, open_set


def _open_sets(model: Embedder, demos: Demos, fold: Fold | None, calibration: Demos | None,
               cohort_images: np.ndarray | None, seed: int, recall: float
               ) -> tuple[OpenSet, OpenSet]:
    """(plain, S-norm) open sets that let `recall` of `calibration`'s one-shot matches
    through, else of the fold's validation data's; the S-norm one is the plain one
    without `cohort_images`."""
    if calibration is None:
        calibration = demos.subset(np.isin(np.arange(len(demos)), fold.val)
                                   ) if fold is not None else demos
    cal = (model, calibration.images, calibration.labels, calibration.groups)
    plain = OpenSet(open_set_threshold(*cal, recall))
    return plain, plain if cohort_images is None else cohort_open_set(
        model, cohort_images, *cal[1:], seed, recall)


def _unseen_signs(demos: Demos, fold: Fold | None, count: int) -> Demos:
    """The demonstrations of the signs `fold` held out when there are more than `count`
    of them (some to teach, some left untaught), else all of `demos`."""
    if fold is None:
        return demos
    held = np.unique(demos.labels[fold.test])
    return demos.subset(np.isin(demos.labels, held)) if len(held) > count else demos


def _library(open_set: OpenSet, dim: int) -> SignLibrary:
    library = SignLibrary(":memory:")
    library.set_model(None, open_set.threshold, int(dim), cohort=open_set.cohort)
    return library


def _example(demos: Demos, embeddings: np.ndarray, name: str, i: int) -> Example:
    return Example(name, embeddings[i], demos.images[i], (), np.zeros(0), np.zeros((0, 0)),
                   f"demo {i}")


def recognised_only(lessons: list, open_set: OpenSet, embeddings: np.ndarray,
                    demos: Demos, shown_by: str | None = None) -> list[dict]:
    """Every lesson's query rows with `open_set`, without the robot (only the queries
    `shown_by` one person, when given)."""
    rows = []
    for who, taught, never in lessons:
        with _library(open_set, embeddings.shape[1]) as library:
            for name, i in taught.items():
                library.teach(name, _example(demos, embeddings, name, i))
            rows += _queries(library, embeddings, demos, who, taught, never, shown_by)
    return rows


def recognised_at_rejection(rows: list[dict], rejected: float = BEST_CUT_REJECTED) -> float:
    """Share of the taught queries whose nearest sign is theirs and whose score lies under
    the cut that leaves `rejected` of the untaught queries out: the most any one threshold
    could recognise at that rejection. A run's calibrated threshold, chosen without the
    test signs, can only do as well or worse, so the gap between the two is the
    threshold's and this figure is the embedding's (NaN: no taught or untaught query)."""
    taught = [r for r in rows if not r["taught"].startswith("(")]
    untaught = np.sort([r["score"] for r in rows if r["taught"].startswith("(")])
    if not taught or not len(untaught):
        return float("nan")
    through = len(untaught) - int(np.ceil(rejected * len(untaught) - 1e-9))  # 1 − 0.9 ≠ 0.1
    cut = untaught[through] if through < len(untaught) else np.inf
    return float(np.mean([r["nearest"] == r["taught"] and r["score"] < cut for r in taught]))


def rates(rows: list[dict]) -> tuple[float, float]:
    """Share of taught queries recognised, of untaught ones rejected (NaN: none asked)."""
    known = [r["recognised"] == r["taught"] for r in rows if not r["taught"].startswith("(")]
    unknown = [r["recognised"] == "unknown" for r in rows if r["taught"].startswith("(")]
    return (float(np.mean(known)) if known else float("nan"),
            float(np.mean(unknown)) if unknown else float("nan"))


def record_rates(result: Result, prefix: str, known: float, unknown: float) -> None:
    """`<prefix>.recognised` / `.unknown_rejected`, each only when its queries were asked."""
    for name, rate in (("recognised", known), ("unknown_rejected", unknown)):
        if not np.isnan(rate):
            result.metrics[f"{prefix}.{name}"] = rate


def _record(rows: list[dict], imitation: list[dict], pos_errors: list, rot_errors: list,
            result: Result, events: Events) -> None:
    result.tables["episodes"] = rows
    result.tables["imitation"] = imitation  # per taught sign, as the robot performed it
    events.table("episodes", rows)
    known, unknown = rates(rows)
    if np.isnan(known):  # e.g. one Auslan session: nobody else shows the taught signs
        events.log("episodes: no taught sign shown by another person or session")
    record_rates(result, "episodes", known, unknown)
    if not np.isnan(known + unknown):
        result.metrics["episodes.best_cut.recognised"] = recognised_at_rejection(rows)
    result.metrics["imitation.hand_position_error_m"] = float(np.mean(np.concatenate(
        pos_errors))) if pos_errors else 0.0
    result.metrics["imitation.hand_orientation_error_deg"] = float(np.mean(np.concatenate(
        rot_errors))) if rot_errors else 0.0


def _perform(config: TeachASignConfig, name: str, trajectory: Trajectory, result: Result,
             events: Events, parity: bool) -> None:
    """The robot performs a taught sign (frames); the first also on another engine."""
    playback = perform(trajectory, config.robot, config.engine, config.frame_width,
                       config.frame_height)
    for j in np.linspace(0, len(playback.frames) - 1, 3).round().astype(int):
        result.frames[f"perform_{name}_{config.engine}_{j:02d}"] = playback.frames[j]
    events.frame(f"perform {name}", playback.frames[len(playback.frames) // 2])
    if parity:
        _parity(config, trajectory, playback, result)


def _parity(config: TeachASignConfig, trajectory: Trajectory, playback: Playback,
            result: Result) -> None:
    others = [name for name in engines.names() if name != config.engine]
    if not others:  # a single registered engine: nothing to compare with
        return
    other = others[0]
    second = perform(trajectory, config.robot, other, config.frame_width,
                     config.frame_height)
    n = min(len(second.positions), len(playback.positions))
    gap = np.abs(second.positions[:n] - playback.positions[:n])
    result.metrics["imitation.parity_max_rad"] = float(gap.max())
    result.metrics["imitation.parity_mean_rad"] = float(gap.mean())
    result.frames[f"parity_{other}"] = second.frames[len(second.frames) // 2]
