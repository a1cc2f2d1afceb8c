"""The sign library: teach → recognise round trip, open set, transactions, kills."""

from __future__ import annotations

import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from common.errors import UserError
from recognizers.metrics import cosine_distances
from recognizers.score_norm import CohortNorm
from scenarios.teach_a_sign.library import Example, SignLibrary


def _example(name: str, vector, source: str = "test") -> Example:
    return Example(name, np.asarray(vector, np.float32), np.zeros((12, 50), np.float32),
                   ("a", "b"), np.array([0.0, 0.1], np.float32),
                   np.zeros((2, 2), np.float32), source)


def test_teach_then_recognise_with_runner_up_and_unknown(tmp_path) -> None:
    with SignLibrary(tmp_path / "signs.db") as lib:
        lib.set_model(b"model", threshold=0.2, dim=3)
        lib.teach("Hi", _example("Hi", [1, 0, 0]))
        lib.teach("Bye", _example("Bye", [0, 1, 0]))
    with SignLibrary(tmp_path / "signs.db") as lib:
        assert lib.names() == ["Bye", "Hi"]
        match = lib.recognize(np.array([0.9, 0.1, 0.0]))
        assert match.sign == "Hi" and match.runner_up == "Bye"
        assert match.distance < match.runner_up_distance
        far = lib.recognize(np.array([0.0, 0.0, 1.0]))
        assert far.sign == "unknown" and far.nearest in ("Hi", "Bye")
        assert lib.model() == b"model" and lib.threshold() == 0.2


def test_reteach_adds_or_replaces_and_names_stay_unique(tmp_path) -> None:
    with SignLibrary(tmp_path / "signs.db") as lib:
        assert lib.teach("Hi", _example("Hi", [1, 0])) == 1
        assert lib.teach("Hi", _example("Hi", [1, 0.1])) == 2
        assert lib.teach("Hi", _example("Hi", [0, 1]), mode="replace") == 1
        with pytest.raises(UserError, match="already in the library"):
            lib.teach("Hi", _example("Hi", [1, 0]), mode="new")
        assert len(lib.examples("Hi")) == 1
        with pytest.raises(UserError):
            lib.teach("  ", _example("x", [1, 0]))


def test_a_failed_teach_leaves_the_library_as_it_was(tmp_path) -> None:
    with SignLibrary(tmp_path / "signs.db") as lib:
        lib.teach("Hi", _example("Hi", [1, 0]))
        with pytest.raises(UserError):
            lib.teach("Hi", _example("Hi", [1, 0]), mode="new")
        assert len(lib.examples()) == 1


def test_not_a_library_is_a_user_error(tmp_path) -> None:
    bad = tmp_path / "junk.db"
    bad.write_bytes(b"this is not sqlite" * 100)
    with pytest.raises(UserError, match="not a sign library"):
        SignLibrary(bad)


def test_library_intact_after_a_process_is_killed_mid_teach(tmp_path) -> None:
    path = tmp_path / "signs.db"
    with SignLibrary(path) as lib:
        lib.teach("Kept", _example("Kept", np.ones(512)))
    script = textwrap.dedent(f"""
        import numpy as np, sys
        from scenarios.teach_a_sign.library import Example, SignLibrary
        lib = SignLibrary({str(path)!r})
        big = np.ones((2000, 600), np.float32)
        k = 0
        while True:
            ex = Example("s", np.ones(512, np.float32), np.zeros((12, 50), np.float32),
                         tuple(f"j{{i}}" for i in range(600)), np.arange(2000, dtype=np.float32),
                         big, "loop")
            lib.teach(f"sign{{k % 7}}", ex, mode="replace")
            k += 1
            if k == 3:
                print("ready", flush=True)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                            text=True)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(0.3)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert sqlite3.connect(path).execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    with SignLibrary(path) as lib:
        assert "Kept" in lib.names()
        np.testing.assert_array_equal(lib.examples("Kept")[0].embedding, np.ones(512))
        for name in lib.names():  # no sign was left half-taught (without its example)
            assert len(lib.examples(name)) == 1


def test_a_library_with_a_cohort_ranks_and_cuts_normalised_scores(tmp_path) -> None:
    rng = np.random.default_rng(0)
    cohort = CohortNorm(rng.normal(size=(50, 3)), top_k=10)
    path = tmp_path / "lib.sqlite"
    with SignLibrary(path) as lib:
        lib.set_model(b"model", threshold=0.0, dim=3, cohort=cohort)
        for name, vec in (("Hi", [1.0, 0.0, 0.0]), ("Bye", [0.0, 1.0, 0.0])):
            lib.teach(name, _example(name, vec))
    with SignLibrary(path) as lib:  # kept in the file
        kept = lib.cohort()
        np.testing.assert_array_equal(kept.cohort, cohort.cohort)
        assert kept.top_k == 10
        query = np.array([0.9, 0.2, 0.1])
        match = lib.recognize(query)
        gallery = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        d = cosine_distances(query[None], gallery)
        z = cohort.normalise(d, cohort.stats(query), cohort.stats(gallery))[0]
        assert match.nearest == ["Hi", "Bye"][int(np.argmin(z))]
        assert match.score == pytest.approx(z.min()) and match.distance == pytest.approx(
            d[0, int(np.argmin(z))])
        assert match.sign == ("unknown" if z.min() > 0.0 else match.nearest)
        lib.set_model(b"model", threshold=0.2, dim=3)  # without one: plain distances again
        assert lib.cohort() is None
        plain = lib.recognize(query)
        assert plain.score == plain.distance
        with pytest.raises(UserError, match="the cohort's embeddings have 3 values, the "
                                             "embedder makes 4"):
            lib.set_model(None, 0.2, 4, cohort=cohort)
