"""The paper's recognition experiments on synthetic subjects: Tables 1–2, interference,
occlusion.

Protocol (paper §5): train on 10 subjects, test on 2 new ones. Interference: the test
subjects' windows are disturbed (armband rotated by one electrode = EMG channels rolled
by one; new electrode gains; a very different new subject). Each disturbed recording is
split in time: its first half streams through the updating module (Algorithm 1), its
second half measures accuracy before and after.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from sklearn.impute import SimpleImputer

from common.errors import UserError
from performers.rps import (
    GESTURES,
    RPSSubject,
    make_subject,
    make_subjects,
    record_session,
)
from recognizers.rps_windows import KalmanSettings, fused_windows, roll_channels, split_fused
from recognizers.updating import UpdatingModule
from scenarios.rps_match.config import RPSMatchConfig, UpdateSettings, fusion_model, kalman
from sensors.leap import read_leap
from sensors.myo import read_myo_csv


@dataclass
class Windows:
    """Fused windows with labels, subject and position within their recording (0..1)."""

    X: np.ndarray
    y: np.ndarray
    subject: np.ndarray
    position: np.ndarray

    def take(self, mask: np.ndarray) -> Windows:
        return Windows(self.X[mask], self.y[mask], self.subject[mask], self.position[mask])

    def with_emg(self, X: np.ndarray) -> Windows:
        return Windows(X, self.y, self.subject, self.position)


def _windows(leap: list, myo, gesture: str, subject: int, kalman: KalmanSettings,
             size: int, step: int) -> Windows:
    X = fused_windows(leap, myo, kalman, size, step)
    n = len(X)
    return Windows(X, np.full(n, gesture), np.full(n, subject), np.arange(n) / max(n - 1, 1))


def _joined(parts: list[Windows]) -> Windows:
    return Windows(*(np.concatenate([getattr(p, f) for p in parts])
                     for f in ("X", "y", "subject", "position")))


def subject_windows(subjects: list[RPSSubject], seconds: float, kalman: KalmanSettings,
                    rng: np.random.Generator, tick: Callable[[], None] = lambda: None,
                    size: int = 100, step: int = 50) -> Windows:
    """Synthetic subjects perform every gesture; their streams become fused windows."""
    parts = []
    for subject in subjects:
        parts += [_windows(rec.leap, rec.myo, rec.gesture, subject.id, kalman, size, step)
                  for rec in record_session(subject, seconds, rng)]
        tick()
    return _joined(parts)


def folder_windows(folder: str | Path, n_subjects: int, kalman: KalmanSettings,
                   tick: Callable[[], None] = lambda: None, size: int = 100,
                   step: int = 50) -> Windows:
    """The first `n_subjects` of a folder in the layout `hri data rps` writes:
    `subjectNN/<gesture>.leap.jsonl` and `<gesture>.myo.csv` for rock, paper and
    scissors (real recordings in that layout work alike). Subjects are numbered 1..n."""
    folder = Path(folder)
    subjects = sorted(p for p in folder.glob("subject*") if p.is_dir())[:n_subjects]
    if len(subjects) < n_subjects:
        raise UserError(f"{folder}: {len(subjects)} subjectNN folders, need {n_subjects} "
                        "(train_subjects + test_subjects; write them with hri data rps)")
    parts = []
    for number, path in enumerate(subjects, start=1):
        for gesture in GESTURES:
            leap = read_leap(path / f"{gesture}.leap.jsonl")
            parts.append(_windows(leap, read_myo_csv(path / f"{gesture}.myo.csv"), gesture,
                                  number, kalman, size, step))
        tick()
    return _joined(parts)


def subject_data(config: RPSMatchConfig, rng: np.random.Generator,
                 tick: Callable[[], None] = lambda: None, with_test: bool = True) -> Windows:
    """The windows of the config's subjects (numbered 1..n, training ones first): its
    `recordings` folder, else new synthetic subjects. `with_test=False` records only the
    training subjects — the same windows, drawn in the same order, as a full run's."""
    people = make_subjects(config.train_subjects + config.test_subjects, rng)
    n = len(people) if with_test else config.train_subjects
    if config.recordings:
        return folder_windows(config.recordings, n, kalman(config), tick)
    return subject_windows(people[:n], config.seconds, kalman(config), rng, tick)


def _timed(fn: Callable[[], object]) -> tuple[object, float]:
    start = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - start


@dataclass
class TrainedEnsemble:
    """The fitted ensemble (the `ensemble` training every protocol shares) and how long
    its members took to fit."""

    model: Any
    knn_s: float
    dcnn_s: float


def fit_ensemble(ensemble: Any, train: Windows) -> TrainedEnsemble:
    """The members of the unfitted `ensemble` fitted apart, each timed (paper Table 1),
    and assembled: the vision member on the fully tracked windows, the EMG one on all."""
    angles, emg = ensemble.split(train.X)
    seen = ~np.isnan(angles).any(axis=1)
    vision, emg_member = ensemble.make_members()
    knn, knn_fit = _timed(lambda: vision.fit(angles[seen], train.y[seen]))
    dcnn, dcnn_fit = _timed(lambda: emg_member.fit(emg, train.y))
    return TrainedEnsemble(ensemble.assemble(knn, dcnn), knn_fit, dcnn_fit)


def ensemble_job(config: RPSMatchConfig, train: Windows) -> TrainedEnsemble:
    """The config's ensemble fitted on the training subjects (an executor job)."""
    return fit_ensemble(fusion_model(config), train)


def table1(trained: TrainedEnsemble, test: Windows) -> list[dict]:
    """Accuracy and training / testing time of the ensemble and each member (paper Table 1:
    Ensemble, k-NN for the vision member, DCNN for the EMG one)."""
    fitted, knn_fit, dcnn_fit = trained.model, trained.knn_s, trained.dcnn_s
    t_angles, t_emg = fitted.split(test.X)
    knn, dcnn = fitted.vision_, fitted.emg_
    knn_acc, knn_test = _timed(lambda: float(np.mean(knn.predict(t_angles) == test.y)))
    dcnn_acc, dcnn_test = _timed(lambda: float(np.mean(dcnn.predict(t_emg) == test.y)))
    ens_acc, ens_test = _timed(lambda: float(np.mean(fitted.predict(test.X) == test.y)))
    rows = [
        {"method": "Ensemble", "accuracy": ens_acc, "training_s": knn_fit + dcnn_fit,
         "testing_s": ens_test, "paper_accuracy": 1.0, "paper_training_s": 123.25,
         "paper_testing_s": 0.42},
        {"method": "k-NN", "accuracy": knn_acc, "training_s": knn_fit, "testing_s": knn_test,
         "paper_accuracy": 1.0, "paper_training_s": 1.44, "paper_testing_s": 0.05},
        {"method": "DCNN", "accuracy": dcnn_acc, "training_s": dcnn_fit,
         "testing_s": dcnn_test, "paper_accuracy": 0.9222, "paper_training_s": 121.48,
         "paper_testing_s": 0.47},
    ]
    return [{k: round(v, 4) if isinstance(v, float) else v for k, v in r.items()}
            for r in rows]


def scale_channels(X: np.ndarray, gains: np.ndarray, size: int = 100) -> np.ndarray:
    """New electrode contact: every EMG channel multiplied by its gain, clipped to int8."""
    angles, emg = split_fused(X, size)
    emg = np.clip(np.round(emg * gains[None, :, None]), -128, 127)
    return np.concatenate([angles, emg.reshape(len(X), -1)], axis=1).astype(np.float32)


def update_experiment(name: str, ensemble: Any, train: Windows, clean: Windows,
                      disturbed: Windows, settings: UpdateSettings,
                      rng: np.random.Generator) -> tuple[dict, UpdatingModule, Windows]:
    """Before/after accuracy of one interference; returns the row, the module, the test half."""
    stream = disturbed.take(disturbed.position < 0.5)
    test = disturbed.take(disturbed.position >= 0.5)
    clean_test = clean.take(clean.position >= 0.5)
    _, s_clean = ensemble.split(clean_test.X)
    _, s_test = ensemble.split(test.X)
    module = UpdatingModule.for_ensemble(ensemble, train.X, train.y, eta=settings.eta,
                                         mode=settings.mode,
                                         finetune_epochs=settings.finetune_epochs)
    order = rng.permutation(len(stream.y))  # the stream arrives as a game would: mixed
    for start in range(0, len(order), settings.batch):
        module.observe(stream.X[order[start:start + settings.batch]])
    row = {
        "interference": name,
        "dcnn.clean": float(np.mean(ensemble.emg_.predict(s_clean) == clean_test.y)),
        "dcnn.interfered": float(np.mean(ensemble.emg_.predict(s_test) == test.y)),
        "dcnn.updated": float(np.mean(module.dcnn.predict(s_test) == test.y)),
        "ensemble.interfered": float(np.mean(ensemble.predict(test.X) == test.y)),
        "ensemble.updated": float(np.mean(module.ensemble.predict(test.X) == test.y)),
        "kept_windows": module.kept, "retrains": module.retrains,
        "retrain_s": module.retrain_seconds,
    }
    return {k: round(v, 4) if isinstance(v, float) else v for k, v in row.items()}, module, test


def interferences(test: Windows, n_subjects: int, seconds: float, kalman: KalmanSettings,
                  rng: np.random.Generator) -> dict[str, Windows]:
    """The three disturbances of the updating experiment, applied to the test subjects."""
    gains = np.exp(rng.normal(0.0, 1.0, 8))
    newcomer = [make_subject(n_subjects + 1, rng, variability=3.0)]
    return {
        "armband rotated by one electrode": test.with_emg(roll_channels(test.X, 1)),
        "electrode gains changed": test.with_emg(scale_channels(test.X, gains)),
        "new subject": subject_windows(newcomer, seconds, kalman, rng),
    }


def table2(row: dict, module: UpdatingModule, test: Windows) -> list[dict]:
    """Paper Table 2 after updating (rotation): accuracy and times of the three models."""
    angles, emg = module.ensemble.split(test.X)
    knn_acc, knn_test = _timed(lambda: float(np.mean(
        module.ensemble.vision_.predict(angles) == test.y)))
    dcnn_acc, dcnn_test = _timed(lambda: float(np.mean(module.dcnn.predict(emg) == test.y)))
    ens_acc, ens_test = _timed(lambda: float(np.mean(module.ensemble.predict(test.X) == test.y)))
    rows = [
        {"method": "Ensemble", "accuracy": ens_acc, "training_s": row["retrain_s"],
         "testing_s": ens_test, "paper_accuracy": 1.0, "paper_training_s": 145.46},
        {"method": "k-NN", "accuracy": knn_acc, "training_s": 0.0, "testing_s": knn_test,
         "paper_accuracy": 1.0, "paper_training_s": 0.0},
        {"method": "DCNN", "accuracy": dcnn_acc, "training_s": row["retrain_s"],
         "testing_s": dcnn_test, "paper_accuracy": 1.0, "paper_training_s": 145.46},
    ]
    return [{k: round(v, 4) if isinstance(v, float) else v for k, v in r.items()} for r in rows]


def occlusion_table(ensemble: Any, train: Windows, n_train: int, n_test: int, seconds: float,
                    rate: float, kalman: KalmanSettings, rng: np.random.Generator
                    ) -> list[dict]:
    """Fresh test subjects with occluded fingers and lost hands: who still recognises?
    The vision member alone answers with an occluded angle set to its training mean."""
    people = make_subjects(n_train + n_test, rng, occlusion=rate)[n_train:]
    occluded = subject_windows(people, seconds, kalman, rng)
    angles, emg = ensemble.split(occluded.X)
    seen = ensemble.vision_available(occluded.X)
    train_angles, _ = ensemble.split(train.X)
    complete = ~np.isnan(train_angles).any(axis=1)
    imputer = SimpleImputer(strategy="mean").fit(train_angles[complete])
    acc = {
        "k-NN": float(np.mean(ensemble.vision_.predict(imputer.transform(angles))
                              == occluded.y)),
        "DCNN": float(np.mean(ensemble.emg_.predict(emg) == occluded.y)),
        "Ensemble": float(np.mean(ensemble.predict(occluded.X) == occluded.y)),
    }
    return [{"method": m, "accuracy": round(a, 4), "vision_complete": round(float(seen.mean()), 4),
             "occlusion_per_s": rate} for m, a in acc.items()]

