"""The robot's long-term memory of signs: one SQLite file, every change one transaction.

A sign has a unique name and one or more examples; an example holds the demonstration's
embedding, its state image and the imitation trajectory (joint names, times, positions).
The embedder that made the embeddings is stored in the same file (safetensors bytes) with
the open-set threshold calibrated for it, so embeddings are never compared across
different networks, and with the cohort its one-shot scores are normalised against
(`recognizers.score_norm`) when it has one. Teaching writes the sign and its example in
one transaction: a crash or a kill mid-teach leaves the file as it was before (SQLite's
rollback journal), and nothing already stored is lost.
"""

from __future__ import annotations

import json
import sqlite3
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from common.errors import UserError
from recognizers.score_norm import CohortNorm

SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS signs (name TEXT PRIMARY KEY, created TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS examples (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    sign TEXT NOT NULL REFERENCES signs(name) ON DELETE CASCADE,
    embedding BLOB NOT NULL,
    state_image BLOB NOT NULL,
    joint_names TEXT NOT NULL,
    times BLOB NOT NULL,
    positions BLOB NOT NULL,
    source TEXT NOT NULL,
    created TEXT NOT NULL
);
"""


@dataclass(frozen=True)
class Example:
    sign: str
    embedding: np.ndarray
    state_image: np.ndarray
    joint_names: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    source: str


@dataclass(frozen=True)
class Match:
    sign: str        # best sign, or "unknown" when its distance is above the threshold
    nearest: str     # best sign regardless of the threshold
    distance: float
    runner_up: str | None
    runner_up_distance: float | None
    threshold: float | None
    score: float      # what the threshold cuts: the S-norm score with a cohort, else distance


def _blob(a: np.ndarray) -> bytes:
    return np.ascontiguousarray(a, dtype=np.float32).tobytes()


class SignLibrary:
    """`with SignLibrary(path) as lib: lib.teach(...)`; ':memory:' works for experiments."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        try:
            self.db = sqlite3.connect(self.path, isolation_level=None)
            self.db.execute("PRAGMA foreign_keys = ON")
            self.db.executescript(SCHEMA)
        except sqlite3.DatabaseError as exc:
            raise UserError(f"{self.path}: not a sign library ({exc})") from None
        self._cache: _Gallery | None = None

    def __enter__(self) -> SignLibrary:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self.db.close()

    # -- the embedder stored with the library ----------------------------------------------
    def set_model(self, checkpoint: bytes | None, threshold: float, dim: int,
                  embedder: str = "", cohort: CohortNorm | None = None,
                  reading: str = "") -> None:
        """The embedder's checkpoint (None: kept by the caller, as in an experiment's
        in-memory library), its open-set threshold, its output size, its spec (JSON), the
        cohort its scores are normalised against (None: the threshold cuts plain
        distances; `recognizers.score_norm`) and how demonstration files are read for it
        (JSON, `reading.GloveReading`; none: the Neuron glove's)."""
        if cohort is not None and cohort.dim != dim:
            raise UserError(f"the cohort's embeddings have {cohort.dim} values, the "
                            f"embedder makes {dim}")
        rows = [("threshold", str(threshold)), ("embedding_dim", str(dim))]
        if checkpoint is not None:
            rows.append(("model", checkpoint))
        if embedder:
            rows.append(("embedder", embedder))
        if reading:
            rows.append(("reading", reading))
        if cohort is not None:
            rows += [("cohort", _blob(cohort.cohort)), ("cohort_top_k", str(cohort.top_k))]
        with self._transaction():
            if cohort is None:
                self.db.execute("DELETE FROM meta WHERE key IN ('cohort', 'cohort_top_k')")
            for key, value in rows:
                self.db.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, value))

    def embedder(self) -> str | None:
        """The stored embedder's spec (JSON: name and parameters), if one was recorded."""
        row = self.db.execute("SELECT value FROM meta WHERE key='embedder'").fetchone()
        return None if row is None else str(row[0])

    def reading(self) -> str | None:
        """How the embedder's demonstration files are read (JSON), if recorded."""
        row = self.db.execute("SELECT value FROM meta WHERE key='reading'").fetchone()
        return None if row is None else str(row[0])

    def model(self) -> bytes | None:
        row = self.db.execute("SELECT value FROM meta WHERE key='model'").fetchone()
        return None if row is None else bytes(row[0])

    def threshold(self) -> float | None:
        row = self.db.execute("SELECT value FROM meta WHERE key='threshold'").fetchone()
        return None if row is None else float(row[0])

    def cohort(self) -> CohortNorm | None:
        """The score normalisation stored with the embedder, if any."""
        rows = dict(self.db.execute("SELECT key, value FROM meta WHERE key IN "
                                    "('cohort', 'cohort_top_k', 'embedding_dim')").fetchall())
        if "cohort" not in rows:
            return None
        flat = np.frombuffer(rows["cohort"], np.float32)
        return CohortNorm(flat.reshape(-1, int(rows["embedding_dim"])),
                          int(rows["cohort_top_k"]))

    # -- teaching ---------------------------------------------------------------------------
    def _transaction(self) -> _Transaction:
        self._cache = None
        return _Transaction(self.db)

    def teach(self, name: str, example: Example, mode: str = "add") -> int:
        """Store `example` under `name`. A new name creates the sign; an existing one gets
        the example added (`mode="add"`) or replaces its examples (`"replace"`); `"new"`
        refuses existing names. Returns the number of examples the sign now has."""
        name = name.strip()
        if not name:
            raise UserError("a sign needs a non-empty name")
        if mode not in ("add", "replace", "new"):
            raise UserError(f"unknown teach mode {mode!r} (choices: add, new, replace)")
        now = datetime.now(UTC).isoformat(timespec="seconds")
        with self._transaction():
            exists = self.db.execute("SELECT 1 FROM signs WHERE name=?", (name,)).fetchone()
            if exists and mode == "new":
                raise UserError(f"sign {name!r} is already in the library "
                                "(re-teach with --add or --replace)")
            if exists and mode == "replace":
                self.db.execute("DELETE FROM examples WHERE sign=?", (name,))
            if not exists:
                self.db.execute("INSERT INTO signs VALUES (?, ?)", (name, now))
            self.db.execute(
                "INSERT INTO examples (sign, embedding, state_image, joint_names, times, "
                "positions, source, created) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                (name, _blob(example.embedding), _blob(example.state_image),
                 json.dumps(list(example.joint_names)), _blob(example.times),
                 _blob(example.positions), example.source, now))
            count = self.db.execute("SELECT COUNT(*) FROM examples WHERE sign=?",
                                    (name,)).fetchone()[0]
        return int(count)

    def forget(self, name: str) -> None:
        with self._transaction():
            if self.db.execute("DELETE FROM signs WHERE name=?", (name,)).rowcount == 0:
                raise UserError(f"no sign {name!r} in the library")

    # -- reading ----------------------------------------------------------------------------
    def names(self) -> list[str]:
        return [r[0] for r in self.db.execute("SELECT name FROM signs ORDER BY name")]

    def examples(self, name: str | None = None) -> list[Example]:
        query = ("SELECT sign, embedding, state_image, joint_names, times, positions, source "
                 "FROM examples")
        rows = self.db.execute(query + (" WHERE sign=? ORDER BY id" if name else " ORDER BY id"),
                               (name,) if name else ()).fetchall()
        out = []
        for sign, emb, image, joints, times, positions, source in rows:
            names = tuple(json.loads(joints))
            t = np.frombuffer(times, np.float32)
            out.append(Example(sign, np.frombuffer(emb, np.float32),
                               np.frombuffer(image, np.float32).reshape(12, -1), names, t,
                               np.frombuffer(positions, np.float32).reshape(len(t), -1),
                               source))
        return out

    def _gallery(self) -> _Gallery:
        """Sign per example, unit-norm embeddings and the cohort with the examples'
        statistics against it, cached until the next change."""
        if self._cache is None:
            rows = self.db.execute("SELECT sign, embedding FROM examples ORDER BY id").fetchall()
            if not rows:
                raise UserError(f"{self.path}: the library has no signs yet (hri teach first)")
            names = np.array([r[0] for r in rows])
            g = np.stack([np.frombuffer(r[1], np.float32) for r in rows]).astype(np.float64)
            g /= np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-12)
            norm = self.cohort()
            self._cache = _Gallery(names, g, norm, None if norm is None else norm.stats(g))
        return self._cache

    def recognize(self, embedding: np.ndarray) -> Match:
        """Nearest sign by d(x, y) = 1 − x̂·ŷ (over every example), with its runner-up;
        with a cohort, ranked and cut by the S-norm score of d instead."""
        gallery = self._gallery()
        names = gallery.names
        if gallery.embeddings.shape[1] != len(embedding):
            raise UserError(f"{self.path}: stored embeddings have "
                            f"{gallery.embeddings.shape[1]} values, this embedder makes "
                            f"{len(embedding)}")
        x = np.asarray(embedding, np.float64)
        dist = 1.0 - gallery.embeddings @ (x / max(np.linalg.norm(x), 1e-12))
        score = dist if gallery.norm is None else gallery.norm.normalise(
            dist[None], gallery.norm.stats(x), gallery.stats)[0]
        order = np.argsort(score, kind="stable")
        best = order[0]
        runner_at = next((i for i in order[1:] if names[i] != names[best]), None)
        threshold = self.threshold()
        unknown = threshold is not None and score[best] > threshold
        runner = (None, None) if runner_at is None else (str(names[runner_at]),
                                                        float(dist[runner_at]))
        return Match("unknown" if unknown else str(names[best]), str(names[best]),
                     float(dist[best]), runner[0], runner[1], threshold, float(score[best]))


@dataclass(frozen=True)
class _Gallery:
    names: np.ndarray
    embeddings: np.ndarray
    norm: CohortNorm | None
    stats: np.ndarray | None


class _Transaction:
    """BEGIN IMMEDIATE … COMMIT, or ROLLBACK on any exception."""

    def __init__(self, db: sqlite3.Connection) -> None:
        self.db = db

    def __enter__(self) -> None:
        self.db.execute("BEGIN IMMEDIATE")

    def __exit__(self, exc_type, exc, tb) -> None:
        self.db.execute("ROLLBACK" if exc_type else "COMMIT")
