"""Interference on real Myo recordings (Roshambo) and the updating module (Algorithm 1).

Three disturbances, each clean → interfered → updated for every model:

- **armband rotated by one electrode** (channels rolled by one) and **electrode gains
  changed** (every channel times a gain exp(N(0, 1)), clipped to int8, as for the
  synthetic subjects): one fit on sessions 1–2 of every subject; clean is session 3 as
  recorded, interfered the same windows disturbed;
- **a new person**: for each subject in turn, a fit on sessions 1–2 of the others; clean
  is the others' session 3 (people the model knows), interfered the new person's; the
  row is the mean over the people.

The second half of session 3 measures. The first half (disturbed) streams through the
updating module — for the new person with their sessions 1–2 before it: the module
retrains only after η inconsistent windows, and a model that reads a new person at 0.7
meets too few of them in half a session (that person plays on; a rotated armband is
noticed at once). There is no Leap here, so the recording's annotation plays
the vision label of Algorithm 1. A model with `adapt` is first adapted to the streamed
half's unlabelled windows (column `adapted`) and the module starts from that; a model
without `partial_fit` is updated with `update_mode = "scratch"` (refit on old ∪ stream).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from recognizers.updating import UpdatingModule
from scenarios.rps_match.config import UpdateSettings
from scenarios.rps_match.roshambo import (
    EmgWindows,
    Factory,
    Fits,
    accuracy,
    adapted,
    model_for,
)

ROTATION = "armband rotated by one electrode"
GAINS = "electrode gains changed"
NEW_PERSON = "new person"


def rotate(data: EmgWindows) -> EmgWindows:
    """The armband turned by one electrode: channel i reads what channel i − 1 did."""
    return EmgWindows(np.roll(data.emg, 1, axis=1), data.y, data.subject, data.session,
                      data.position)


def scale(data: EmgWindows, gains: np.ndarray) -> EmgWindows:
    """New electrode contact: every channel times its gain, clipped to int8."""
    emg = np.clip(np.round(data.emg * gains[None, :, None]), -128, 127).astype(np.float32)
    return EmgWindows(emg, data.y, data.subject, data.session, data.position)


def _updated(model: Any, train: EmgWindows, stream: EmgWindows, settings: UpdateSettings,
             rng: np.random.Generator) -> UpdatingModule:
    """The updating module around `model`, fed `stream` in shuffled batches."""
    mode = settings.mode if callable(getattr(model, "partial_fit", None)) else "scratch"
    module = UpdatingModule(model, train.emg, train.y, eta=settings.eta, mode=mode,
                            finetune_epochs=settings.finetune_epochs)
    order = rng.permutation(len(stream.y))
    for start in range(0, len(order), settings.batch):
        idx = order[start:start + settings.batch]
        module.observe_labels(stream.emg[idx], stream.y[idx])
    return module


def update_scores(model: Any, train: EmgWindows, clean: EmgWindows, stream: EmgWindows,
            later: EmgWindows, settings: UpdateSettings, rng: np.random.Generator
            ) -> dict[str, float]:
    """clean / interfered / (adapted) / updated accuracy of one fitted model: `clean` and
    `later` are measured, `stream` goes through the updating module."""
    scores = {"clean": accuracy(model, clean), "interfered": accuracy(model, later)}
    start = adapted(model, stream.emg)
    if start is not model:
        scores["adapted"] = accuracy(start, later)
    module = _updated(start, train, stream, settings, rng)
    scores["updated"] = accuracy(module.dcnn, later)
    scores["retrains"] = module.retrains
    return scores


def _halves(data: EmgWindows) -> tuple[EmgWindows, EmgWindows]:
    """The last session's first half (with every earlier session) and its second half."""
    last = data.session == data.session.max()
    later = last & (data.position >= 0.5)
    return data.take(~later), data.take(later)


def _row(name: str, scores: dict[str, list[dict[str, float]]]) -> dict:
    """One table row: every model's columns, each the mean over its runs."""
    row: dict = {"interference": name}
    for key, runs in scores.items():
        for column in runs[0]:
            value = float(np.mean([r[column] for r in runs]))
            count = column == "retrains" and len(runs) == 1  # a mean over people otherwise
            row[f"{key}.{column}"] = int(value) if count else round(value, 4)
    return row


def _new_people(data: EmgWindows, train: EmgWindows) -> list[tuple[int, EmgWindows]]:
    """The people a new-person row measures, with the windows its model is fitted on
    (the others' sessions before the last): not those with nothing of theirs to
    measure, nor those the others miss a gesture of."""
    out = []
    for subject in np.unique(data.subject):
        known = train.take(train.subject != subject)
        _, measured = _halves(data.take(data.subject == subject))
        if len(measured.y) and len(np.unique(known.y)) == len(np.unique(data.y)):
            out.append((int(subject), known))
    return out


def interference_fits(data: EmgWindows) -> list[tuple[tuple, EmgWindows, bool]]:
    """Every fit `interference_rows` makes, as `roshambo.loso_fits` names its own: one on
    every session before the last, one per new person (none with one session)."""
    last = data.session == data.session.max()
    if len(np.unique(data.session)) < 2:
        return []
    train = data.take(~last)
    return [((ROTATION,), train, True)] + [((NEW_PERSON, s), known, True)
                                           for s, known in _new_people(data, train)]


def interference_rows(data: EmgWindows, models: dict[str, Factory], settings: UpdateSettings,
                      rng: np.random.Generator, tick: Callable[[], None] = lambda: None,
                      fits: Fits | None = None) -> list[dict]:
    """The rotation, gains and new-person rows (see the module docstring); needs two
    sessions (the last is the one disturbed). The models come from `fits` (as
    `interference_fits` names them) or are fitted here."""
    last = data.session == data.session.max()
    train, test = data.take(~last), data.take(last)
    stream, later = test.take(test.position < 0.5), test.take(test.position >= 0.5)
    gains = np.exp(rng.normal(0.0, 1.0, data.emg.shape[1]))
    rows: dict[str, dict[str, list]] = {name: {key: [] for key in models}
                                        for name in (ROTATION, GAINS, NEW_PERSON)}
    for key, make in models.items():
        model = model_for(fits, (ROTATION,), key, make, train, per_session=True)
        for name, disturb in ((ROTATION, rotate), (GAINS, lambda d: scale(d, gains))):
            rows[name][key].append(update_scores(model, train, later, disturb(stream),
                                           disturb(later), settings, rng))
    tick()
    for subject, known in _new_people(data, train):
        met, measured = _halves(data.take(data.subject == subject))
        for key, make in models.items():
            model = model_for(fits, (NEW_PERSON, subject), key, make, known,
                              per_session=True)
            rows[NEW_PERSON][key].append(update_scores(
                model, known, later.take(later.subject != subject), met, measured,
                settings, rng))
        tick()
    return [_row(name, scores) for name, scores in rows.items() if all(scores.values())]
