"""sEMG classifiers on real Myo recordings (Roshambo), as a new Myo user meets them.

Windows are the same 100 samples every 50 as for the synthetic data. A window is kept
only when all its samples carry the same gesture label: windows touching `none` (the
rest between gestures) or a transition are dropped — the game has three classes and the
paper's subjects hold a gesture, they do not rest. `scissor` is renamed `scissors`.

Every protocol takes the models as unfitted factories (the config's `emg` and
`emg_baseline` components) and stays model-agnostic: a model gets `[n, 8, 100]` windows
(what makes it an sEMG classifier: `roshambo_stage.check_emg_classifier`), and two
optional methods are called only when the model has them (and `fit` gets `groups=`, each
window's person — or person × session where `adapt` will see one session — when it
takes them):

- `adapt(X)`: unsupervised adaptation to a new person's *unlabelled* windows (e.g. AdaBN
  statistics). Leave-one-subject-out adapts to all the held-out person's windows (they
  are unlabelled, as a new user's stream is; column `<model>.not_adapted` is the model
  before); calibration adapts to the calibration session; interference to the streamed
  half (`roshambo_interference`).
- `calibrate(X, y)`: supervised adaptation of a fitted model from a few labelled windows.
  A model without it is **refitted on its training windows ∪ the calibration windows**
  (the fallback any classifier supports; with a handful of windows among a thousand it
  changes little, which is the honest figure for such a model).

Protocols, per held-out subject (one fit on the other subjects serves both):
leave-one-subject-out on all the person's windows; calibration with their first session
— all of it, and, for the curve, 1, 2, 5 and 10 windows per gesture drawn from it — and
testing on their other sessions.
"""

from __future__ import annotations

import copy
import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from sklearn.base import clone

from recognizers.rps_windows import frame_windows
from sensors.roshambo import RoshamboSession

CURVE_WINDOWS = (1, 2, 5, 10)
"""Calibration windows per gesture of the curve (beside 0 and the whole first session)."""
WHOLE = -1
"""The curve's key for the whole first session (its length varies from person to person)."""

Factory = Callable[[], Any]
"""Makes a new, unfitted classifier (the config's component, seeded)."""
Fits = Mapping[tuple, Any]
"""Models fitted beforehand (as a run's jobs), by `(*fit, model key)` — `fit` as
`loso_fits` and `roshambo_interference.interference_fits` name it."""
LOSO = "loso"


@dataclass
class EmgWindows:
    emg: np.ndarray  # [n, 8, size]
    y: np.ndarray
    subject: np.ndarray
    session: np.ndarray
    position: np.ndarray  # 0..1 within the session

    def take(self, mask: np.ndarray) -> EmgWindows:
        return EmgWindows(self.emg[mask], self.y[mask], self.subject[mask],
                          self.session[mask], self.position[mask])


def session_windows(sessions: list[RoshamboSession], size: int = 100,
                    step: int = 50) -> EmgWindows:
    """Every session's pure gesture windows, with subject, session and position."""
    parts = []
    for s in sessions:
        emg = frame_windows(s.emg.astype(np.float32), size, step)
        labels = frame_windows(s.labels, size, step)
        pure = (labels == labels[:, :1]).all(axis=1) & (labels[:, 0] != "none")
        y = np.where(labels[pure, 0] == "scissor", "scissors", labels[pure, 0])
        n = int(pure.sum())
        parts.append((np.transpose(emg[pure], (0, 2, 1)), y, np.full(n, s.subject),
                      np.full(n, s.session), np.flatnonzero(pure) / max(len(emg) - 1, 1)))
    return joined([EmgWindows(*p) for p in parts])


def joined(parts: list[EmgWindows]) -> EmgWindows:
    return EmgWindows(*(np.concatenate([getattr(p, f) for p in parts])
                        for f in ("emg", "y", "subject", "session", "position")))


def fitted(model: Any, data: EmgWindows, per_session: bool = False) -> Any:
    """`model` fitted on `data`; a `fit` that takes `groups` gets each window's person
    (or person × session), e.g. to normalise each by its own statistics — as `adapt`
    later gives it a new person's (or session's) windows."""
    if "groups" in inspect.signature(model.fit).parameters:
        groups = data.subject * 1000 + data.session if per_session else data.subject
        return model.fit(data.emg, data.y, groups=groups)
    return model.fit(data.emg, data.y)


def fit_job(component: Any, seed: int, train: EmgWindows, per_session: bool) -> Any:
    """The component built with `seed`, fitted on `train` (a picklable executor job)."""
    return fitted(component.build(seed=seed), train, per_session)


def model_for(fits: Fits | None, fit: tuple, key: str, make: Factory, train: EmgWindows,
              per_session: bool = False) -> Any:
    """The model `key` fitted for `fit`: from `fits` when given, else fitted here."""
    return fits[(*fit, key)] if fits is not None else fitted(make(), train, per_session)


def loso_fits(data: EmgWindows) -> list[tuple[tuple, EmgWindows, bool]]:
    """Every fit of leave-one-subject-out and calibration: `(fit, windows, per_session)`,
    one per held-out person (the others' windows)."""
    return [((LOSO, int(s)), data.take(data.subject != s), False)
            for s in np.unique(data.subject)]


def accuracy(model: Any, data: EmgWindows) -> float:
    return round(float(np.mean(model.predict(data.emg) == data.y)), 4)


def adapted(model: Any, unlabelled: np.ndarray) -> Any:
    """A copy adapted to a person's unlabelled windows, or the model itself without
    `adapt`."""
    if not callable(getattr(model, "adapt", None)):
        return model
    return copy.deepcopy(model).adapt(unlabelled)


def calibrated(model: Any, calibration: EmgWindows, train: EmgWindows) -> Any:
    """`model` (fitted on `train`, left untouched) calibrated to a new person: its own
    `calibrate`, else a clone refitted on training ∪ calibration windows."""
    if callable(getattr(model, "calibrate", None)):
        return copy.deepcopy(model).calibrate(calibration.emg, calibration.y)
    return fitted(clone(model), joined([train, calibration]))


def per_gesture(y: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """Indices of `k` windows of every gesture (all of a gesture's when it has fewer)."""
    picks = [rng.permutation(np.flatnonzero(y == g))[:k] for g in np.unique(y)]
    return np.sort(np.concatenate(picks))


def person_split(data: EmgWindows, subject: int
                 ) -> tuple[EmgWindows, EmgWindows, EmgWindows, EmgWindows]:
    """A held-out person: the others' windows, theirs, their first session, the rest."""
    person = data.subject == subject
    train, test = data.take(~person), data.take(person)
    in_first = test.session == test.session.min()
    return train, test, test.take(in_first), test.take(~in_first)


def calibration_draws(first: EmgWindows, rng: np.random.Generator) -> dict[int, np.ndarray]:
    """The calibration windows of each curve point a first session allows, and all."""
    shortest = min(np.sum(first.y == g) for g in np.unique(first.y))
    draws = {k: per_gesture(first.y, k, rng) for k in CURVE_WINDOWS if k < shortest}
    draws[WHOLE] = np.arange(len(first.y))
    return draws


def calibration_scores(model: Any, train: EmgWindows, first: EmgWindows,
                        later: EmgWindows, draws: dict[int, np.ndarray]) -> dict[int, float]:
    """Accuracy on `later` after calibrating with each draw of `first` (0: none)."""
    base = adapted(model, first.emg)
    scores = {0: accuracy(base, later)}
    for k, idx in draws.items():
        scores[k] = accuracy(calibrated(base, first.take(idx), train), later)
    return scores


def person_protocols(data: EmgWindows, models: dict[str, Factory], rng: np.random.Generator,
                     tick: Callable[[], None] = lambda: None, fits: Fits | None = None
                     ) -> tuple[list[dict], list[dict], dict[str, dict[int, list[float]]]]:
    """Leave-one-subject-out and calibration for every model, one fit per held-out person
    (from `fits`, as `loso_fits` names them, or fitted here).

    Returns the LOSO rows, the calibration rows (one per person with two sessions or
    more) and, per model, the
    accuracy of every person at each number of calibration windows per gesture (0: none;
    the whole first session under `WHOLE`)."""
    loso, calibration = [], []
    curve: dict[str, dict[int, list[float]]] = {key: {} for key in models}
    for subject in np.unique(data.subject):
        train, test, first, later = person_split(data, subject)
        draws = calibration_draws(first, rng)
        row = {"held_out_subject": int(subject), "train_windows": len(train.y),
               "test_windows": len(test.y)}
        cal = {"held_out_subject": int(subject), "calibration_windows": len(first.y),
               "per_gesture": round(len(first.y) / len(np.unique(first.y)), 1),
               "test_windows": len(later.y)}
        for key, make in models.items():
            model = model_for(fits, (LOSO, int(subject)), key, make, train)
            row[key] = accuracy(adapted(model, test.emg), test)
            if callable(getattr(model, "adapt", None)):
                row[f"{key}.not_adapted"] = accuracy(model, test)
            if len(later.y):  # a person with one session cannot be calibrated and tested
                scores = calibration_scores(model, train, first, later, draws)
                cal[f"{key}.uncalibrated"], cal[f"{key}.calibrated"] = (scores[0],
                                                                        scores[WHOLE])
                for k, value in scores.items():
                    curve[key].setdefault(k, []).append(value)
        loso.append(row)
        if len(later.y):
            calibration.append(cal)
        tick()
    return loso, calibration, curve


def curve_rows(curve: dict[str, dict[int, list[float]]], calibration: list[dict]
               ) -> list[dict]:
    """One row per number of calibration windows per gesture, each model's mean over the
    people; the whole session is its mean length (a count only some people's sessions
    allow is left out)."""
    keys = list(curve)
    people = len(calibration)
    whole = np.mean([r["per_gesture"] for r in calibration])
    counts = sorted(k for k, v in curve[keys[0]].items() if len(v) == people and k != WHOLE)
    return [{"windows_per_gesture": round(float(whole), 1) if k == WHOLE else k,
             **{key: round(float(np.mean(curve[key][k])), 4) for key in keys}}
            for k in (*counts, WHOLE)]
