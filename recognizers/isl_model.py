"""A trained isl-act recogniser that can be saved, loaded and asked about one video.

The model is the paper's: orientation-histogram features and the training gestures'
features, from which the nearest-mean classifier (or the 1-NN) is rebuilt on load. On disk
it is a folder with `isl_model.json` (feature settings, classes, classifier, the frame size
it was trained on) and `isl_model.safetensors` (training features and labels) — no
pickle, so a model folder from anyone is safe to open. Videos of another resolution are
resized to the training frame size before feature extraction, because grid cells are a
fixed number of pixels and motion thresholds are in pixels too.
"""

from __future__ import annotations

import json
import tempfile
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from safetensors.numpy import load_file, save_file

from common.errors import UserError
from recognizers.nearest_mean import NearestMeanClassifier, OneNearestNeighbour
from recognizers.orientation_histogram import OrientationHistogramFeatures

CLASSIFIERS = {"nearest-mean": NearestMeanClassifier, "1nn": OneNearestNeighbour}
META, TENSORS = "isl_model.json", "isl_model.safetensors"


def fit_frames(video: np.ndarray, frame_size: tuple[int, int]) -> np.ndarray:
    """Frames resized (area averaging) to `frame_size` = (width, height) if they differ."""
    width, height = frame_size
    if video.shape[1:3] == (height, width):
        return video
    return np.stack([cv2.resize(f, (width, height), interpolation=cv2.INTER_AREA)
                     for f in video])


@dataclass(frozen=True)
class Prediction:
    gesture: str
    distance: float  # Euclidean distance to the winning class (its mean, or nearest sample)
    distances: dict[str, float]


class IslModel:
    """Features + classifier fitted on training feature vectors."""

    def __init__(self, features: OrientationHistogramFeatures, classifier: str,
                 train_features: np.ndarray, train_labels: np.ndarray,
                 frame_size: tuple[int, int]) -> None:
        if classifier not in CLASSIFIERS:
            raise UserError(f"unknown classifier {classifier!r} (choices: "
                            f"{', '.join(CLASSIFIERS)})")
        self.features = features
        self.classifier = classifier
        self.train_features = np.asarray(train_features, dtype=float)
        self.train_labels = np.asarray(train_labels).astype(str)
        self.frame_size = (int(frame_size[0]), int(frame_size[1]))  # width, height
        self.estimator = CLASSIFIERS[classifier]().fit(self.train_features, self.train_labels)

    @property
    def classes(self) -> list[str]:
        return [str(c) for c in self.estimator.classes_]

    def feature(self, video: np.ndarray) -> np.ndarray:
        """The orientation-histogram feature of one video `uint8[n, h, w, 3]`."""
        return self.features.transform([fit_frames(video, self.frame_size)])[0]

    def predict_feature(self, feature: np.ndarray) -> Prediction:
        distances = self.estimator.distances(feature[None, :])[0]
        best = int(np.argmin(distances))
        return Prediction(self.classes[best], float(distances[best]),
                          {c: float(d) for c, d in zip(self.classes, distances, strict=True)})

    def predict_video(self, video: np.ndarray) -> Prediction:
        return self.predict_feature(self.feature(video))

    def save(self, folder: str | Path) -> Path:
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        index = {c: i for i, c in enumerate(self.classes)}
        save_file({"features": self.train_features.astype(np.float64),
                   "labels": np.array([index[c] for c in self.train_labels], dtype=np.int64)},
                  str(folder / TENSORS))
        meta = {"features": self.features.get_params(), "classifier": self.classifier,
                "classes": self.classes, "frame_size": list(self.frame_size)}
        (folder / META).write_text(json.dumps(meta, indent=2) + "\n")
        return folder

    def to_files(self) -> dict[str, bytes]:
        """The saved folder's files as bytes, for a run directory's `files`."""
        with tempfile.TemporaryDirectory() as tmp:
            self.save(tmp)
            return {name: (Path(tmp) / name).read_bytes() for name in (META, TENSORS)}


def load_model(folder: str | Path) -> IslModel:
    """Read a model folder; a missing or malformed file is a `UserError` naming it."""
    folder = Path(folder)
    meta_path, tensor_path = folder / META, folder / TENSORS
    for path in (meta_path, tensor_path):
        if not path.is_file():
            raise UserError(f"model folder {str(folder)!r} has no {path.name}")
    try:
        meta = json.loads(meta_path.read_text())
        features = OrientationHistogramFeatures(**meta["features"])
        classes = [str(c) for c in meta["classes"]]
        classifier, frame_size = str(meta["classifier"]), tuple(meta["frame_size"])
    except (json.JSONDecodeError, KeyError, TypeError) as exc:
        raise UserError(f"{meta_path}: not an isl-act model description ({exc})") from None
    try:
        tensors = load_file(str(tensor_path))
        train, labels = tensors["features"], tensors["labels"]
    except Exception as exc:  # any decoding failure (safetensors raises several kinds)
        raise UserError(f"{tensor_path}: cannot be read ({exc})") from None
    if train.ndim != 2 or train.shape[1] != features.bins or len(labels) != len(train):
        raise UserError(f"{tensor_path}: features must be [n, {features.bins}] with n labels")
    if labels.min() < 0 or labels.max() >= len(classes):
        raise UserError(f"{tensor_path}: labels do not index the {len(classes)} classes")
    return IslModel(features, classifier, train, np.array(classes)[labels], frame_size)


def describe(model: IslModel) -> dict:
    """Settings of a model as plain values (for logs and `--json`)."""
    return {"classifier": model.classifier, "classes": len(model.classes),
            "frame_size": list(model.frame_size), "training_videos": len(model.train_labels),
            **model.features.get_params()}
