"""The `emg_baseline` beside the DCNN on the synthetic subjects: Table 1 and interference.

The baseline (default `emg-td-lda`) sees only a window's sEMG, as `[n, channels, window]`
(the fused rows' EMG columns). In the interference experiment it meets the same disturbed
recordings as the DCNN, and its updating module gets the same stream labelled the same
way — by the ensemble's vision member, windows without a vision label never kept
(`recognizers/updating.py`); a baseline without `partial_fit` is updated with
`update_mode = "scratch"`. Its stream is shuffled by a generator of its own, so scoring
it leaves every other draw of the run as it was.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from recognizers.updating import UpdatingModule
from scenarios.components import Component
from scenarios.rps_match.config import RPSMatchConfig, UpdateSettings, fusion_model
from scenarios.rps_match.recognition import Windows

LABELS = {"emg-td-lda": "TD+LDA"}
"""Table 1's row label of a baseline (another recognizer: its registered name)."""


def emg_windows(ensemble: Any, data: Windows) -> np.ndarray:
    """The sEMG of fused windows as `[n, channels, window]`."""
    return ensemble.split(data.X)[1].reshape(len(data.y), -1, ensemble.window)


@dataclass
class TrainedBaseline:
    """The fitted baseline (the `emg_baseline` training) and its fitting seconds."""

    model: Any
    fit_s: float


def baseline_job(config: RPSMatchConfig, train: Windows) -> TrainedBaseline:
    """The config's `emg_baseline` fitted on the training windows' sEMG (an executor job)."""
    start = time.perf_counter()
    model = config.emg_baseline.build(seed=config.seed).fit(
        emg_windows(fusion_model(config), train), train.y)
    return TrainedBaseline(model, time.perf_counter() - start)


def baseline_row(baseline: Component, trained: TrainedBaseline, ensemble: Any,
                 test: Windows) -> dict:
    """The fitted baseline in Table 1's layout, tested on the test windows' sEMG."""
    start = time.perf_counter()
    accuracy = float(np.mean(trained.model.predict(emg_windows(ensemble, test)) == test.y))
    return {"method": LABELS.get(baseline.name, baseline.name),
            "accuracy": round(accuracy, 4), "training_s": round(trained.fit_s, 4),
            "testing_s": round(time.perf_counter() - start, 4)}


def baseline_update(key: str, model: Any, ensemble: Any, train: Windows, clean: Windows,
                    disturbed: Windows, settings: UpdateSettings,
                    rng: np.random.Generator) -> dict:
    """`<key>.clean`, `.interfered`, `.updated` of the fitted baseline for one
    disturbance: its first half streams, its second half measures (as for the DCNN)."""
    stream = disturbed.take(disturbed.position < 0.5)
    later = disturbed.take(disturbed.position >= 0.5)
    clean_later = clean.take(clean.position >= 0.5)
    p_vision, _, seen = ensemble.member_proba(stream.X)
    y_vision = ensemble.classes_[p_vision.argmax(1)]
    mode = settings.mode if callable(getattr(model, "partial_fit", None)) else "scratch"
    module = UpdatingModule(model, emg_windows(ensemble, train), train.y, eta=settings.eta,
                            mode=mode, finetune_epochs=settings.finetune_epochs)
    emg = emg_windows(ensemble, stream)
    order = rng.permutation(len(stream.y))
    for start in range(0, len(order), settings.batch):
        idx = order[start:start + settings.batch]
        idx = idx[seen[idx]]
        module.observe_labels(emg[idx], y_vision[idx])

    def accuracy(m: Any, data: Windows) -> float:
        return round(float(np.mean(m.predict(emg_windows(ensemble, data)) == data.y)), 4)

    return {f"{key}.clean": accuracy(model, clean_later),
            f"{key}.interfered": accuracy(model, later),
            f"{key}.updated": accuracy(module.dcnn, later), f"{key}.retrains": module.retrains}
