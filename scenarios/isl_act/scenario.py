"""`isl-act`: recognise Indian Sign Language gestures in video and make HOAP-2 act on them.

Nandy et al., "Recognizing & Interpreting Indian Sign Language Gesture for Human Robot
Interaction": webcam video of a signer against a dark background → grayscale, histogram
equalisation, Gaussian filter → one motion vector per 60×40-pixel cell between frames →
a histogram of motion directions (18 or 36 bins) averaged over the video → the nearest
class mean in Euclidean distance → a lookup table names the HOAP-2 action (a CSV motion
file) that the robot performs. The paper's videos are private, so synthetic signers are
rendered by the engines (`performers.isl_signer`); `data_dir` points at real videos with
a `manifest.csv` instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from common.errors import UserError
from executors import Execution
from performers.isl_gestures import NAMES, PAPER_GESTURES
from recognizers.orientation_histogram import FLOW_METHODS
from robots.hoap2_actions import LABELS, action_file
from scenarios.events import Events
from scenarios.isl_act import evaluation as ev
from scenarios.isl_act.config import BIN_COUNTS, PRESET_HELP, PRESETS, IslActConfig
from scenarios.isl_act.data import VideoSet, histograms, set_motion, synthetic_set, user_set
from scenarios.isl_act.lookup import load_lookup, perform_action
from scenarios.isl_act.model import fit_model, keep_default_model
from scenarios.result import Result
from scenarios.spec import Scenario


@dataclass
class Scores:
    """Held-out-performer predictions of every (flow, bins, classifier) cell."""

    y: np.ndarray
    preds: dict[tuple[str, int, str], np.ndarray]

    def accuracy(self, flow: str, bins: int, classifier: str) -> float:
        return ev.accuracy(self.y, self.preds[flow, bins, classifier])


def run(config: IslActConfig, events: Events,
        execution: Execution | None = None) -> Result:
    result = Result("isl-act", config)
    videos = _videos(config, events)
    classes = sorted(set(videos.labels.tolist()))
    lookup = load_lookup(config.lookup, required=tuple(classes),
                         known=None if config.data_dir else NAMES)
    if len(np.unique(videos.performers)) < 2:
        raise UserError("the videos have a single performer: nothing to hold out")
    flows = [config.flow, *[f for f in FLOW_METHODS if f != config.flow and config.compare_flow]]
    motions, speed = {}, {}
    for flow in flows:
        motions[flow], speed[flow] = set_motion(videos, config.features(flow), events.progress,
                                                events.check_cancelled)
        events.log(f"{flow}: {speed[flow]:.0f} frames/s feature extraction")
    rows, scores = _held_out_performer(config, videos, motions, events)
    X = histograms(motions[config.flow], config.bins, config.min_magnitude)
    main = config.classifier.name
    light_pred = ev.held_out_illumination(X, videos.labels, videos.performers,
                                          videos.illuminations,
                                          config.classifier.build(seed=config.seed))
    rows.append({"protocol": "held-out performer and illumination", "flow": config.flow,
                 "bins": config.bins, "classifier": main,
                 "accuracy": ev.accuracy(videos.labels, light_pred)})
    result.metrics = _metrics(config, scores, light_pred, flows)
    if np.isnan(result.metrics["accuracy.illumination_held_out"]):
        del result.metrics["accuracy.illumination_held_out"]
        events.log("too few performers and lights to hold both out: no illumination metric")
    pred = scores.preds[config.flow, config.bins, main]
    result.tables = {"accuracy": rows, **_tables(config, videos, scores, light_pred, speed)}
    for name, table in result.tables.items():
        events.table(name, table)
    shown = [g for g in ("go", "quiet_down") if g in classes] or classes[:2]
    result.figures = {"feature_space": ev.feature_space_figure(X, videos.labels, classes),
                      "patterns": ev.pattern_figure(X, videos.labels, shown, config.bins)}
    for name, figure in result.figures.items():
        events.figure(name, figure)
    model = fit_model(config, X, videos.labels, videos.frame_size)
    result.files.update({f"model/{k}": v for k, v in model.to_files().items()})
    if keep_default_model(config, model):
        events.log("kept as the default model of `hri classify`")
    _demo(config, videos, X, pred, lookup, result, events)
    events.log(f"accuracy {result.metrics['accuracy']:.3f} ({config.bins} bins, "
               f"{config.flow}, {main}); the paper reports about 0.90")
    return result


def _videos(config: IslActConfig, events: Events) -> VideoSet:
    if config.data_dir:
        videos = user_set(config.data_dir)
        events.log(f"{len(videos.entries)} videos from {config.data_dir}")
    else:
        videos = synthetic_set(config.video_spec(), events.progress, events.check_cancelled)
        events.log(f"{len(videos.entries)} synthetic videos in {videos.folder}")
    return videos


def _held_out_performer(config: IslActConfig, videos: VideoSet,
                        motions: dict[str, list[np.ndarray]], events: Events
                        ) -> tuple[list[dict], Scores]:
    """Every flow × bin count × classifier under leave-one-performer-out."""
    classifiers = {name: c.build(seed=config.seed) for name, c in config.classifiers().items()}
    rows, scores = [], Scores(videos.labels, {})
    for flow, motion in motions.items():
        for bins in BIN_COUNTS:
            X = histograms(motion, bins, config.min_magnitude)
            for name, estimator in classifiers.items():
                events.check_cancelled()
                pred = ev.held_out_performer(X, videos.labels, videos.performers, estimator)
                scores.preds[flow, bins, name] = pred
                rows.append({"protocol": "held-out performer", "flow": flow, "bins": bins,
                             "classifier": name, "accuracy": scores.accuracy(flow, bins, name)})
        events.table("accuracy", rows)
    return rows, scores


def _metrics(config: IslActConfig, scores: Scores, light_pred: np.ndarray,
             flows: list[str]) -> dict[str, float]:
    """`accuracy` is the run's own model; `accuracy.<classifier>` each scored one (`-` as
    `_`), at the run's flow and bins; `accuracy.<flow>` the run's classifier."""
    main = config.classifier.name
    return {
        "accuracy": scores.accuracy(config.flow, config.bins, main),
        **{f"accuracy.{b}bins": scores.accuracy(config.flow, b, main) for b in BIN_COUNTS},
        **{f"accuracy.{name.replace('-', '_')}": scores.accuracy(config.flow, config.bins, name)
           for name in sorted(config.classifiers())},
        "accuracy.illumination_held_out": ev.accuracy(scores.y, light_pred),
        **{f"accuracy.{flow}": scores.accuracy(flow, config.bins, main) for flow in flows},
    }


def _tables(config: IslActConfig, videos: VideoSet, scores: Scores, light_pred: np.ndarray,
            speed: dict[str, float]) -> dict[str, list[dict]]:
    y, main = videos.labels, config.classifier.name
    pred = scores.preds[config.flow, config.bins, main]
    classes = sorted(set(y.tolist()))
    return {
        "bins_18_vs_36": [{"bins": b, **{name: scores.accuracy(config.flow, b, name)
                                         for name in config.classifiers()}}
                          for b in BIN_COUNTS],
        "flow_methods": [{"flow": f, "accuracy_18": scores.accuracy(f, 18, main),
                          "accuracy_36": scores.accuracy(f, 36, main),
                          "frames_per_second": round(speed[f], 1)} for f in speed],
        "per_gesture": ev.per_gesture_rows(y, pred, classes),
        "confusion": ev.confusion_rows(y, pred, classes),
        "by_performer": ev.group_rows("performer", videos.performers, y, pred),
        "by_illumination": ev.group_rows("illumination", videos.illuminations, y, light_pred),
    }


def _demo(config: IslActConfig, videos: VideoSet, X: np.ndarray, pred: np.ndarray,
          lookup: dict[str, str], result: Result, events: Events) -> None:
    """A few held-out test videos taken all the way: video → class → action → robot.

    The class and distance are those of the model that never saw the video's performer
    (no distance for a classifier without `distances`).
    """
    y, performers = videos.labels, videos.performers
    wanted = [g for g in PAPER_GESTURES if g in set(y)] or sorted(set(y))
    picks = [int(np.flatnonzero(y == g)[-1]) for g in wanted[: config.demo_videos]]
    rows = []
    for n, i in enumerate(picks):
        events.check_cancelled()
        video = videos.video(i)
        action = lookup[str(pred[i])]
        train = performers != performers[i]
        fold = fit_model(config, X[train], y[train], videos.frame_size)
        distance = fold.predict_feature(X[i]).distance
        _, frames = perform_action(action, config.engine, 3, config.width, config.height)
        result.frames[f"demo{n}_0_signer_{y[i]}"] = video[len(video) // 2]
        for k, frame in enumerate(frames):
            result.frames[f"demo{n}_{k + 1}_hoap2_{action}"] = frame
        for name in [k for k in result.frames if k.startswith(f"demo{n}_")]:
            events.frame(name, result.frames[name])
        result.files[f"actions/{action}.csv"] = action_file(action).read_text()
        rows.append({"video": videos.entries[i].file, "true": str(y[i]),
                     "predicted": str(pred[i]),
                     "distance": None if distance is None else round(distance, 4),
                     "action": LABELS[action]})
        events.progress(n + 1, len(picks), f"HOAP-2 performs {LABELS[action]}")
    result.tables["demo"] = rows
    events.table("demo", rows)


SCENARIO = Scenario(
    name="isl-act",
    title="Indian Sign Language video → orientation histograms → HOAP-2 acts",
    paper="Recognizing & Interpreting Indian Sign Language Gesture for Human Robot "
          "Interaction (Nandy, Mondal, Prasad, Chakraborty, Nandi)",
    summary="20 dynamic ISL gestures on synthetic video, per-cell motion direction "
            "histograms (18/36 bins), Euclidean nearest mean vs 1-NN, lookup table → "
            "HOAP-2 CSV actions",
    config_class=IslActConfig,
    run=run,
    presets=PRESETS,
    key_metric="accuracy",
    preset_help=PRESET_HELP,
)

__all__ = ["SCENARIO", "IslActConfig", "run"]
