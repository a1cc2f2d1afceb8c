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
from typing import Any

import numpy as np

from recognizers.updating import UpdatingModule
from scenarios.components import Component
from scenarios.rps_match.config import UpdateSettings
from scenarios.rps_match.recognition import Windows

LABELS = {"emg-td-lda": "TD+LDA"}
"""Table 1's row label of a baseline (another recognizer: its registered name)."""


def emg_windows(ensemble: Any, data: Windows) -> np.ndarray:
    """The sEMG of fused windows as `[n, channels, window]`."""
    return ensemble.split(data.X)[1].reshape(len(data.y), -1, ensemble.window)


def baseline_row(baseline: Component, seed: int, ensemble: Any, train: Windows,
                 test: Windows) -> tuple[dict, Any]:
    """The baseline in Table 1's layout, trained and tested on the windows' sEMG; and the
    fitted baseline."""
    start = time.perf_counter()
    model = baseline.build(seed=seed).fit(emg_windows(ensemble, train), train.y)
    fitted = time.perf_counter()
    accuracy = float(np.mean(model.predict(emg_windows(ensemble, test)) == test.y))
    return {"method": LABELS.get(baseline.name, baseline.name),
            "accuracy": round(accuracy, 4), "training_s": round(fitted - start, 4),
            "testing_s": round(time.perf_counter() - fitted, 4)}, model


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
