"""How the run's vision recognizer does on a researcher's own labelled Leap recordings.

`--leap-eval DIR` names a folder of recordings sorted by what the person showed:
`DIR/rock/*.jsonl`, `DIR/paper/*.jsonl`, `DIR/scissors/*.jsonl`, Leap JSON v6 as
`sensors.leap` reads it (either service era; `hri record leap` writes it). Every file is
read when the run starts (`read_leap_eval`), so a wrong folder name or a broken file
stops it before any training, with one line naming the file.

After the recognition stage (`leap_eval_stage`) each file is windowed as the scenario
windows its subjects: Eq. 5 angles, the run's Kalman filter, then windows of 100 samples
every 50 on the Myo's 200 Hz clock, spanning the recording (there is no Myo here, so the
EMG columns are empty and unused). Frames without a usable hand — none in view, or no
finger angle measurable (every joint clamped, say) — are skipped and counted. The vision
member the run trained (`ensemble.vision_`, the paper's k-NN by default) scores every
window whose angles are complete. A window with some angles missing (a finger unseen
for most of it, or clamped at the box's edge by the recorder) is scored too when the
member can fill missing angles — a k-NN with `impute_missing`, set on a copy for this —
and counted as `windows_partial`; otherwise it is left unscored (in a game the EMG member
answers it). Recordings clamped to the real box leave most paper and scissors windows
with a fingertip angle missing, so scoring them matters.

Metrics: `leap_eval.accuracy` over all scored windows, `leap_eval.<class>.accuracy` per
labelled class, `leap_eval.file_accuracy` — the share of files whose majority window
label is right (a file without a scored window counts in none of them).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from common.errors import UserError
from performers.rps import GESTURES
from recognizers.joint_angles import leap_angles
from recognizers.rps_windows import fused_windows
from scenarios.events import Events
from scenarios.result import Result
from scenarios.rps_match.config import kalman
from sensors.leap import LeapFrame, load_leap
from sensors.myo import CHANNELS, RATE_HZ, MyoRecording


@dataclass(frozen=True)
class LeapEvalFile:
    """One labelled recording: its path relative to the folder, label and frames."""

    name: str
    label: str
    frames: list[LeapFrame]


@dataclass(frozen=True)
class LeapEvalSet:
    folder: Path
    files: list[LeapEvalFile]


def _read(path: Path, name: str, label: str) -> LeapEvalFile:
    try:
        frames = load_leap(path).frames
    except OSError as exc:  # a directory named *.jsonl, no permission, …
        raise UserError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    return LeapEvalFile(name, label, frames)


def read_leap_eval(folder: str) -> LeapEvalSet | None:
    """Every recording of a labelled folder (see the module doc); None for ""."""
    if not folder:
        return None
    root = Path(folder)
    if not root.is_dir():
        raise UserError(f"leap_eval {folder!r}: not a folder (it needs rock/, paper/ and/or "
                        "scissors/ holding *.jsonl Leap recordings)")
    files = []
    for entry in sorted(root.iterdir()):
        if entry.name.startswith("."):
            continue
        if entry.is_dir() and entry.name not in GESTURES:
            raise UserError(f"{entry}: unknown gesture folder {entry.name!r}; the folders "
                            f"of leap_eval are {', '.join(GESTURES)}")
        if entry.is_dir():
            files += [_read(path, f"{entry.name}/{path.name}", entry.name)
                      for path in sorted(entry.glob("*.jsonl"))]
        elif entry.suffix == ".jsonl":
            raise UserError(f"{entry}: a recording must sit in the folder of its gesture "
                            f"({', '.join(GESTURES)})")
    if not files:
        raise UserError(f"leap_eval {folder!r}: no *.jsonl recordings in its "
                        f"{', '.join(GESTURES)} folders")
    return LeapEvalSet(root, files)


def file_windows(frames: list[LeapFrame], config: Any) -> tuple[np.ndarray, int]:
    """The window-mean angles `[windows, 15]` of one recording (NaN: not seen for most of
    the window) and how many frames were skipped for want of a usable hand."""
    _, raw = leap_angles(frames)
    usable = ~np.isnan(raw).all(axis=1)
    kept = [f for f, ok in zip(frames, usable, strict=True) if ok]
    if len(kept) < 2:
        return np.empty((0, raw.shape[1])), len(frames) - len(kept)
    period = 1e6 / RATE_HZ
    clock = np.arange(kept[0].timestamp, kept[-1].timestamp, period).astype(np.int64)
    silent = MyoRecording(clock, np.zeros((len(clock), CHANNELS), dtype=np.int8))
    X = fused_windows(kept, silent, kalman(config))
    return X[:, :raw.shape[1]], len(frames) - len(kept)


def _partial_scorer(vision: Any) -> Any:
    """The vision member for windows with some angles missing, or None when it cannot
    take them (only a member with an `impute_missing` parameter can; one with
    `missing` compares them on the angles they have, `AngleKNN`'s "seen")."""
    params = vision.get_params()
    if "impute_missing" not in params:
        return None
    fill = {"missing": "seen"} if "missing" in params else {}
    return copy.copy(vision).set_params(impute_missing=True, **fill)


def score_windows(vision: Any, angles: np.ndarray) -> tuple[np.ndarray, int, int]:
    """The labels of the windows that can be scored (see the module doc), how many of
    them had angles missing, and how many windows were left unscored."""
    seen = ~np.isnan(angles)
    complete, partial = seen.all(axis=1), seen.any(axis=1) & ~seen.all(axis=1)
    scorer = _partial_scorer(vision) if partial.any() else None
    if scorer is None:
        partial[:] = False
    labels = np.empty(len(angles), dtype=object)
    if complete.any():
        labels[complete] = vision.predict(angles[complete])
    if partial.any():
        labels[partial] = scorer.predict(angles[partial])
    scored = complete | partial
    return labels[scored].astype(str), int(partial.sum()), int((~scored).sum())


def _row(file: LeapEvalFile, predicted: np.ndarray, skipped: int, partial: int,
         unscored: int) -> dict:
    row: dict = {"file": file.name, "label": file.label, "frames": len(file.frames),
                 "frames_skipped": skipped, "windows": len(predicted),
                 "windows_partial": partial, "windows_unscored": unscored,
                 "accuracy": None, "majority": None, "correct": None}
    if len(predicted):
        labels, counts = np.unique(predicted, return_counts=True)
        row["majority"] = str(labels[np.argmax(counts)])
        row["accuracy"] = round(float(np.mean(predicted == file.label)), 4)
        row["correct"] = row["majority"] == file.label
    return row


def leap_eval_stage(evalset: LeapEvalSet | None, ensemble: Any, config: Any,
                    events: Events, result: Result) -> None:
    """Score the ensemble's vision member on every file: table `leap_eval`, metrics."""
    if evalset is None:
        return
    events.log(f"leap_eval: {len(evalset.files)} labelled Leap recordings from "
               f"{evalset.folder}")
    rows, hits = [], {g: [] for g in GESTURES}
    for file in evalset.files:
        angles, skipped = file_windows(file.frames, config)
        predicted, partial, unscored = score_windows(ensemble.vision_, angles)
        hits[file.label].append(predicted == file.label)
        rows.append(_row(file, predicted, skipped, partial, unscored))
        events.table("leap_eval", rows)
        events.check_cancelled()
    result.tables["leap_eval"] = rows
    every = np.concatenate([h for per in hits.values() for h in per])
    scored = [r for r in rows if r["windows"]]
    events.log(f"leap_eval: {len(every)} windows scored "
               f"({sum(r['windows_partial'] for r in rows)} with angles missing), "
               f"{sum(r['windows_unscored'] for r in rows)} unscored, "
               f"{sum(r['frames_skipped'] for r in rows)} frames without a usable hand")
    if not len(every):
        events.log("leap_eval: no window could be scored, so no leap_eval metrics")
        return
    result.metrics["leap_eval.accuracy"] = float(np.mean(every))
    for gesture, per in hits.items():
        windows = np.concatenate(per) if per else np.empty(0)
        if len(windows):
            result.metrics[f"leap_eval.{gesture}.accuracy"] = float(np.mean(windows))
    result.metrics["leap_eval.file_accuracy"] = float(np.mean([r["correct"] for r in scored]))
