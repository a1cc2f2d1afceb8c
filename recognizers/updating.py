"""The updating module (AdaRL-MDF Algorithm 1): retrain the DCNN when the sensors disagree.

The vision label y^φ is taken as the truth (the paper's k-NN is 100 % accurate). Two
triggers, as in the paper: (1) a window whose sEMG label y^s differs from y^φ is kept
with the vision label (the "new data"); (2) once more than η windows are kept, only the
DCNN is retrained and the ensemble is rebuilt around it.

What the retraining sees: every vision-labelled window streamed so far — the kept
(inconsistent) ones and those on which the two sensors agreed. The paper retrains on
old ∪ new; with an armband turned by one electrode, old rock windows look like new
scissors ones, so the old set contradicts the new and must not outvote it.
`mode="scratch"` retrains a fresh DCNN on old ∪ stream (the paper's reading),
`mode="finetune"` continues from the current weights on the stream (the default: it is
the one that restores accuracy quickly). With `realign` (default) and a DCNN that has
`realign(X, y)`, the armband's turn is found first (the electrode shift under which the
network explains the stream's vision labels); the old windows, read through that turn,
hold again and are replayed beside the stream, so the fine-tuning does not forget them.
Windows without a vision label (occluded) are never kept: nothing can label them.
"""

from __future__ import annotations

import copy
import time
from typing import Literal

import numpy as np
from sklearn.base import clone

from common.errors import UserError
from recognizers.emg_cnn import EmgCNN
from recognizers.fusion_ensemble import FusionEnsemble
from recognizers.rps_windows import split_fused


class UpdatingModule:
    """Algorithm 1 around a fitted DCNN and, optionally, the ensemble it belongs to.

    `observe(X)` takes fused windows and uses the ensemble's k-NN for y^φ;
    `observe_labels(emg, y_vision)` takes sEMG windows and a vision label from elsewhere
    (e.g. a recording's annotation, when there is no Leap).
    """

    def __init__(self, dcnn: EmgCNN, s_old: np.ndarray, y_old: np.ndarray, eta: int = 40,
                 mode: Literal["finetune", "scratch"] = "finetune", finetune_epochs: int = 15,
                 ensemble: FusionEnsemble | None = None, realign: bool = True) -> None:
        if mode not in ("finetune", "scratch"):
            raise UserError(f"updating mode must be finetune or scratch, got {mode!r}")
        if eta < 1:
            raise UserError(f"updating threshold eta must be at least 1, got {eta}")
        self.dcnn, self.ensemble = dcnn, ensemble
        self._s_old, self._y_old = np.asarray(s_old, dtype=np.float32), np.asarray(y_old)
        self.eta, self.mode, self.finetune_epochs = eta, mode, finetune_epochs
        self.realign = realign
        self._stream_s: list[np.ndarray] = []
        self._stream_y: list[object] = []
        self.pending = 0  # L_dnew: kept (inconsistent) windows since the last retraining
        self.kept = 0
        self.retrains = 0
        self.retrain_seconds = 0.0

    @classmethod
    def for_ensemble(cls, ensemble: FusionEnsemble, X_old: np.ndarray, y_old: np.ndarray,
                     **kwargs: object) -> UpdatingModule:
        _, s_old = split_fused(X_old, ensemble.window)
        return cls(ensemble.emg_, s_old, y_old, ensemble=ensemble, **kwargs)

    def observe(self, X: np.ndarray) -> np.ndarray:
        """Classify fused windows with the current ensemble, then run Algorithm 1 on them."""
        if self.ensemble is None:
            raise UserError("observe() needs an ensemble; use observe_labels() for sEMG only")
        labels = self.ensemble.predict(X)
        p_vision, _, seen = self.ensemble.member_proba(X)
        y_phi = self.ensemble.classes_[p_vision.argmax(1)]
        _, emg = split_fused(X, self.ensemble.window)
        self.observe_labels(emg[seen], y_phi[seen])
        return labels

    def observe_labels(self, emg: np.ndarray, y_vision: np.ndarray) -> np.ndarray:
        """sEMG windows with their vision labels; returns the DCNN's labels (before update)."""
        y_s = self.dcnn.predict(emg) if len(emg) else np.asarray([])
        for window, y_phi, y in zip(emg, y_vision, y_s, strict=True):
            self._stream_s.append(window)
            self._stream_y.append(y_phi)
            if y_phi != y:  # line 1–2: inconsistent → new data, with the vision label
                self.pending += 1
                self.kept += 1
        if self.pending > self.eta:  # line 3–4: L_dnew > η
            self._retrain()
        return y_s

    def _with_replay(self, dcnn: EmgCNN, s_new: np.ndarray,
                     y_new: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A DCNN that can `realign` finds the armband's turn first; the old windows, seen
        through the same turn, then still hold and are replayed beside the stream (as many
        as the stream has), so fine-tuning does not forget them. Without `realign` the old
        frame is unknown and the stream is used alone."""
        if not (self.realign and hasattr(dcnn, "realign")):
            return s_new, y_new
        shift = dcnn.realign(s_new, y_new)
        rng = np.random.default_rng(self.retrains)
        pick = rng.choice(len(self._s_old), min(len(s_new), len(self._s_old)), replace=False)
        old = self._s_old[pick].reshape(len(pick), dcnn.n_channels, -1)
        old = np.roll(old, shift, axis=1).reshape((len(pick), *s_new.shape[1:]))
        return np.concatenate([s_new, old]), np.concatenate([y_new, self._y_old[pick]])

    def _retrain(self) -> None:
        start = time.perf_counter()
        s_new, y_new = np.stack(self._stream_s), np.asarray(self._stream_y)  # all streamed
        old = self.dcnn
        if self.mode == "scratch":
            dcnn = clone(old).fit(np.concatenate([self._s_old, s_new]),
                                  np.concatenate([self._y_old, y_new]))
        else:
            dcnn = copy.deepcopy(old)  # every fitted part (weights, statistics) carried over
            s_new, y_new = self._with_replay(dcnn, s_new, y_new)
            dcnn.partial_fit(s_new, y_new, epochs=self.finetune_epochs)
        self.dcnn = dcnn  # line 5: only the DCNN is retrained
        if self.ensemble is not None:  # line 6–7: the new ensemble, same k-NN
            self.ensemble = self.ensemble.with_emg(dcnn)
        self.pending = 0
        self.retrains += 1
        self.retrain_seconds += time.perf_counter() - start
