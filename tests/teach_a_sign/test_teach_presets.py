"""The quick preset as `hri run` runs it, and `--preset standard --set
protocols=strict-unseen,episodes` at a smaller budget (the shared `quick` and `unseen`
runs of `conftest.py`, each used by this file only: one run each under `pytest -n
--dist loadfile` too)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from teach_runs import tables_of

from scenarios.teach_a_sign.protocol import NWAYS


@pytest.mark.slow
def test_quick_preset_shows_the_papers_pattern_and_the_robot_performs(quick) -> None:
    m, run_dir = quick.results["metrics"], quick.run_dir
    assert set(quick.results["tables"]) == tables_of("loco", "episodes")  # just those two
    for n in (4, 16):
        assert m[f"cnn.test.{n}way"] > m[f"dtw.test.{n}way"], n
        assert m[f"cnn.test.{n}way"] > m[f"raw.test.{n}way"], n
    # the paper's pattern: accuracy falls as n grows
    assert m["cnn.test.4way"] > m["cnn.test.8way"] > m["cnn.test.16way"]
    # the episodes with the first fold's network (no strict-unseen here): every person
    # teaches 3 signs, the others show them, everyone shows the untaught ones; the
    # libraries cut S-norm scores against a cohort of what it trained on, the plain rule
    # on the same lessons beside them
    assert m["episodes.recognised"] >= 0.6 and m["episodes.unknown_rejected"] >= 0.6
    assert np.isfinite(m["open_set.threshold"])
    assert np.isfinite(m["open_set.normalised_threshold"])
    assert 0.0 <= m["episodes.plain.recognised"] <= 1.0
    assert 0.0 <= m["episodes.best_cut.recognised"] <= 1.0
    rows = quick.results["tables"]["episodes"]
    assert all(row["nearest"] != "unknown" and "score" in row for row in rows)
    assert (run_dir / "models" / "cnn.safetensors").exists()
    assert (run_dir / "models" / "cnn.cohort.npy").exists()  # for `hri teach --model`
    assert m["imitation.hand_position_error_m"] < 0.03
    assert m["imitation.parity_mean_rad"] < 0.05
    frames = sorted((run_dir / "frames").glob("perform_*.png"))
    assert len(frames) >= 9
    assert all(np.asarray(Image.open(f)).std() > 1 for f in frames)
    assert list((run_dir / "frames").glob("state_image_*.png"))


@pytest.mark.slow
def test_strict_unseen_and_the_episodes_run_alone_when_named(unseen) -> None:
    """`--preset standard --set protocols=strict-unseen,episodes` (at a smaller budget):
    just those two, the episodes on the network that never saw a paper sign."""
    m, run_dir = unseen.results["metrics"], unseen.run_dir
    assert unseen.results["config"]["protocols"] == ["strict-unseen", "episodes"]
    assert set(unseen.results["tables"]) == tables_of("strict-unseen", "episodes")
    assert not [k for k in m if k.startswith(("cnn.", "strict.", "performer."))]
    # trained on pseudo-signs only, the CNN beats both baselines on the 16 paper signs at
    # every n, for any pair and for a sign taught by somebody else
    for prefix in ("strict_unseen", "strict_unseen_performer"):
        for n in NWAYS:
            for baseline in ("dtw", "raw"):
                assert m[f"{prefix}.cnn.{n}way"] >= m[f"{prefix}.{baseline}.{n}way"] + 0.05
    # one-shot episodes with that network; the threshold lets `open_set_recall` 0.95 of
    # held-out pseudo-signs' cross-person matches through (unseen.open_set_threshold)
    assert m["episodes.recognised"] >= 0.6 and m["episodes.unknown_rejected"] >= 0.6
    assert np.isfinite(m["open_set.normalised_threshold"])
    assert 0.0 <= m["episodes.plain.recognised"] <= 1.0
    assert 0.0 <= m["episodes.best_cut.recognised"] <= 1.0
    models = sorted(p.name for p in (run_dir / "models").iterdir())
    assert models == ["cnn_strict_unseen.cohort.npy", "cnn_strict_unseen.safetensors"]
