"""The updating module (AdaRL-MDF Algorithm 1): retrain the DCNN when the sensors disagree.

The vision label y^φ is taken as the truth (the paper's k-NN is 100 % accurate). Two
triggers, as in the paper: (1) a window whose sEMG label y^s differs from y^φ is kept
with the vision label (the "new data"); (2) once more than η windows are kept, only the
DCNN is retrained and the ensemble is rebuilt around it.

What the retraining sees: the kept windows plus the windows of the same stream on which
the two sensors agreed (also vision-labelled). The paper retrains on old ∪ new; with an
armband turned by one electrode, old rock windows look like new scissors ones, so the
old set contradicts the new and must not outvote it. `mode="scratch"` retrains a fresh
DCNN on old ∪ stream (the paper's reading), `mode="finetune"` continues from the current
weights on the stream only (the default: it is the one that restores accuracy quickly).
Windows without a vision label (occluded) are never kept: nothing can label them.
"""

from __future__ import annotations

import copy
from typing import Literal

import numpy as np
from sklearn.base import clone

from common.errors import UserError
from recognizers.fusion_ensemble import FusionEnsemble
from recognizers.rps_windows import split_fused


class UpdatingModule:
    """Wraps a fitted `FusionEnsemble`; `observe` classifies and updates when triggered."""

    def __init__(self, ensemble: FusionEnsemble, X_old: np.ndarray, y_old: np.ndarray,
                 eta: int = 40, mode: Literal["finetune", "scratch"] = "finetune",
                 finetune_epochs: int = 15) -> None:
        if mode not in ("finetune", "scratch"):
            raise UserError(f"updating mode must be finetune or scratch, got {mode!r}")
        if eta < 1:
            raise UserError(f"updating threshold eta must be at least 1, got {eta}")
        self.ensemble = ensemble
        _, self._s_old = split_fused(X_old, ensemble.window)
        self._y_old = np.asarray(y_old)
        self.eta, self.mode, self.finetune_epochs = eta, mode, finetune_epochs
        self._stream_s: list[np.ndarray] = []
        self._stream_y: list[object] = []
        self.pending = 0  # L_dnew: kept (inconsistent) windows since the last retraining
        self.kept = 0
        self.retrains = 0

    def observe(self, X: np.ndarray) -> np.ndarray:
        """Classify fused windows with the current ensemble, then run Algorithm 1 on them."""
        labels = self.ensemble.predict(X)
        p_vision, p_semg, seen = self.ensemble.member_proba(X)
        classes = self.ensemble.classes_
        y_phi, y_s = classes[p_vision.argmax(1)], classes[p_semg.argmax(1)]
        _, emg = split_fused(X, self.ensemble.window)
        for i in np.flatnonzero(seen):
            self._stream_s.append(emg[i])
            self._stream_y.append(y_phi[i])
            if y_phi[i] != y_s[i]:  # line 1–2: inconsistent → new data with vision label
                self.pending += 1
                self.kept += 1
        if self.pending > self.eta:  # line 3–4: L_dnew > η
            self._retrain()
        return labels

    def _retrain(self) -> None:
        s_new, y_new = np.stack(self._stream_s), np.asarray(self._stream_y)
        old = self.ensemble.dcnn_
        if self.mode == "scratch":
            dcnn = clone(old).fit(np.concatenate([self._s_old, s_new]),
                                  np.concatenate([self._y_old, y_new]))
        else:
            dcnn = clone(old)
            dcnn.classes_, dcnn.module_ = old.classes_, copy.deepcopy(old.module_)
            dcnn.n_features_in_ = old.n_features_in_
            dcnn.partial_fit(s_new, y_new, epochs=self.finetune_epochs)
        self.ensemble = self.ensemble.with_dcnn(dcnn)  # line 5–7: only the DCNN changes
        self._s_old = np.concatenate([self._s_old, s_new])
        self._y_old = np.concatenate([self._y_old, y_new])
        self._stream_s, self._stream_y = [], []
        self.pending = 0
        self.retrains += 1
