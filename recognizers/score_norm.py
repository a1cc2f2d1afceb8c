"""Symmetric score normalisation (adaptive S-norm) of one-shot distances against a cohort.

One distance threshold treats every pair alike, but some people sign further from
everybody (a longer arm, a looser glove, a style of their own), and some taught signs
sit in crowded parts of the embedding. Speaker verification, where one enrolment per
speaker is the rule, answers this with score normalisation against a cohort of other
speakers: each distance is rescaled by how far both the enrolled example and the query
lie from the cohort, z = ½[(d − μ_e)/σ_e + (d − μ_q)/σ_q], with μ and σ over each one's
`top_k` nearest cohort members (the "adaptive" S-norm). A query by a signer far from
everything then gets the allowance its own distances ask for, with no labels and nothing
but its own embedding. On teach-a-sign's episodes (seed 0, quick preset) it lets more
taught signs through at the same rejection of untaught ones (docs/teach-a-sign.md).

Written here because scikit-learn and scipy have no cohort score normalisation.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from common.errors import UserError
from recognizers.metrics import cosine_distances

#: cohort members each embedding's statistics are taken over, at most
TOP_K = 200


class CohortNorm:
    """`normalise(d, stats(enrolled), stats(queries))`: S-norm scores (lower: more alike)."""

    def __init__(self, cohort: np.ndarray, top_k: int = TOP_K) -> None:
        cohort = np.asarray(cohort, dtype=np.float32)
        if cohort.ndim != 2 or len(cohort) < 2 or not np.isfinite(cohort).all():
            raise UserError("score normalisation: the cohort must be a finite (n ≥ 2, dim) "
                            f"array of embeddings, got shape {cohort.shape}")
        if top_k < 2:
            raise UserError(f"score normalisation: top_k must be at least 2, got {top_k}")
        self.cohort = cohort
        self.top_k = min(int(top_k), len(cohort))

    @property
    def dim(self) -> int:
        return int(self.cohort.shape[1])

    def npy_bytes(self) -> bytes:
        """The cohort as a `.npy` file (numpy's own format: loads without pickle)."""
        buffer = io.BytesIO()
        np.save(buffer, self.cohort, allow_pickle=False)
        return buffer.getvalue()

    @classmethod
    def load(cls, path: str | Path, top_k: int = TOP_K) -> CohortNorm:
        """A cohort kept by `npy_bytes`; `UserError` naming the file if it is not one."""
        try:
            return cls(np.load(path, allow_pickle=False), top_k)
        except (OSError, ValueError) as exc:
            raise UserError(f"{path}: not a cohort of embeddings (.npy): {exc}") from None

    def stats(self, embeddings: np.ndarray) -> np.ndarray:
        """(n, 2): mean and spread of each embedding's distances to its `top_k` nearest
        cohort members."""
        embeddings = np.atleast_2d(np.asarray(embeddings, dtype=np.float32))
        if embeddings.shape[1] != self.dim:
            raise UserError(f"score normalisation: the cohort's embeddings have {self.dim} "
                            f"values, these have {embeddings.shape[1]}")
        d = cosine_distances(embeddings, self.cohort)
        near = np.partition(d, self.top_k - 1, axis=1)[:, :self.top_k]
        return np.stack([near.mean(axis=1), near.std(axis=1) + 1e-6], axis=1)

    def normalise(self, dist: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """S-norm of `dist` (rows × cols) given `stats` of its rows and of its columns."""
        dist = np.asarray(dist, dtype=np.float64)
        return 0.5 * ((dist - rows[:, :1]) / rows[:, 1:] + (dist - cols[None, :, 0])
                      / cols[None, :, 1])
