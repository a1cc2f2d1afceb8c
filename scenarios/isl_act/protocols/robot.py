"""robot: what HOAP-2 acts on — the run's model, and held-out videos taken all the way.

**The model.** The run's classifier fitted on every video's histogram (its flow and
bins; `model.fit_model`, one keyed training) is the run's `model/` folder for
`hri classify --model`, and is kept as `hri classify`'s default model when the run's
config is the default model's (the `standard` preset; `model.keep_default_model`). It
belongs to this protocol, not to an evaluation: it is the recogniser the robot is driven
by on new video (`hri classify`, `hri act`), and the held-out protocols estimate how
well it does on a new performer; a run without `robot` saves no model.

**The demo.** For each of the paper's gestures in the set (up to `demo_videos`), its
last video goes video → class → action → robot: classified by the model of the
held-out-performer fold that never saw its performer (its class is that fold's
prediction in the `accuracy` table; the Euclidean distance when the classifier has
`distances`), the lookup table names the HOAP-2 action, HOAP-2 plays the action's motion
file on `engine` and three frames of it are rendered. Each demo video is one executor
job (fold fit, class, action, render), so the renders run on the pool beside the other
protocols' trainings.

Reports the `demo` table (video, true, predicted, distance, action); frames
`demo<n>_0_signer_<gesture>` (the video's middle frame) and `demo<n>_<k>_hoap2_<action>`;
files `model/*` and `actions/<action>.csv`. With `demo_videos = 0`, the model alone.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from executors import Job
from performers.isl_gestures import PAPER_GESTURES
from robots.hoap2_actions import LABELS, action_file
from scenarios.events import Events
from scenarios.isl_act import evaluation as ev
from scenarios.isl_act.config import IslActConfig
from scenarios.isl_act.data import IslData
from scenarios.isl_act.lookup import perform_action
from scenarios.isl_act.model import fit_model, keep_default_model
from scenarios.protocols import Protocol, Step, Training
from scenarios.result import Result

MODEL = "robot/model"
DEMO_FRAMES = 3
DEMO_WEIGHT = 10.0
"""A demo job renders HOAP-2 for a second or two: the heaviest of a batch, put first."""


def demo_job(config: IslActConfig, X_train: np.ndarray, y_train: np.ndarray,
             feature: np.ndarray, frame_size: tuple[int, int], lookup: dict[str, str]
             ) -> dict[str, Any]:
    """One demo video as an executor job: the held-out fold's model classifies its
    `feature`, the lookup table names the action, HOAP-2 performs it (rendered frames)."""
    fold = fit_model(config, X_train, y_train, frame_size)
    predicted = str(fold.estimator.predict(feature[None, :])[0])
    action = lookup[predicted]
    _, frames = perform_action(action, config.engine, DEMO_FRAMES, config.width,
                               config.height)
    return {"predicted": predicted, "distance": fold.predict_feature(feature).distance,
            "action": action, "frames": frames}


class Robot(Protocol):
    name = "robot"
    help = ("the model kept for hri classify, and held-out videos taken video → class → "
            "action → HOAP-2 frames (demo table, frames)")
    tables = ("demo",)

    def missing(self, config: IslActConfig, data: IslData) -> str:
        return ev.single_performer(data) if config.demo_videos else ""

    def picks(self, config: IslActConfig, data: IslData) -> list[int]:
        """The demo videos: the last video of each of the paper's gestures in the set."""
        y = data.labels
        wanted = [g for g in PAPER_GESTURES if g in data.classes] or data.classes
        return [int(np.flatnonzero(y == g)[-1]) for g in wanted[: config.demo_videos]]

    def model_job(self, config: IslActConfig, data: IslData) -> Job:
        return Job(fit_model, (config, data.features(config.flow, config.bins), data.labels,
                               data.videos.frame_size), "the model on every video")

    def demo(self, config: IslActConfig, data: IslData, i: int) -> Job:
        X, y = data.features(config.flow, config.bins), data.labels
        train = data.performers != data.performers[i]
        return Job(demo_job, (config, X[train], y[train], X[i], data.videos.frame_size,
                              data.lookup), f"demo: {data.videos.entries[i].file}")

    def trains(self, config: IslActConfig, data: IslData) -> list[Training]:
        return [Training(MODEL, self.model_job(config, data), ev.CELL_WEIGHT),
                *[Training(f"robot/demo/{i}", self.demo(config, data, i), DEMO_WEIGHT)
                  for i in self.picks(config, data)]]

    def report(self, config: IslActConfig, data: IslData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        model = trained[MODEL]
        result.files.update({f"model/{k}": v for k, v in model.to_files().items()})
        if keep_default_model(config, model):
            events.log("kept as the default model of `hri classify`")
        rows = [self._show(n, i, trained[f"robot/demo/{i}"], data, result, events)
                for n, i in enumerate(self.picks(config, data))]
        ev.publish(result, events, {"demo": rows})

    def _show(self, n: int, i: int, demo: dict[str, Any], data: IslData, result: Result,
              events: Events) -> dict:
        """Demo video `i` (the `n`th): its frames and files into `result`; its row."""
        video, true, action = data.videos.video(i), str(data.labels[i]), demo["action"]
        frames = {f"demo{n}_0_signer_{true}": video[len(video) // 2],
                  **{f"demo{n}_{k + 1}_hoap2_{action}": frame
                     for k, frame in enumerate(demo["frames"])}}
        for name, frame in frames.items():
            result.frames[name] = frame
            events.frame(name, frame)
        result.files[f"actions/{action}.csv"] = action_file(action).read_text()
        distance = demo["distance"]
        return {"video": data.videos.entries[i].file, "true": true,
                "predicted": demo["predicted"],
                "distance": None if distance is None else round(distance, 4),
                "action": LABELS[action]}

    def steps(self, config: IslActConfig, data: IslData) -> list[Step]:
        model, picks = self.model_job(config, data), self.picks(config, data)
        out = [Step("fit the model on every video", 1, lambda: model.fn(*model.args),
                    "model", jobs=1)]
        if picks:
            demo = self.demo(config, data, picks[0])
            out.append(Step(f"a demo video: fold model, class, HOAP-2 plays its action "
                            f"({DEMO_FRAMES} frames)", 1, lambda: demo.fn(*demo.args),
                            "video", jobs=len(picks)))
        return out


PROTOCOL = Robot()
