"""A recognizer registered from outside the repo is teach-a-sign's embedder by name alone:
`hri --plugin toy_recognizer run teach-a-sign --preset quick --set embedder=toy-embedder`.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

PLUGINS = Path(__file__).resolve().parents[1] / "recognizers" / "plugins"
SMALL = ["--set", "folds=2", "--set", "rounds=50", "--set", "eval_repeats=1",
         "--set", "episodes=1", "--set", "vocabulary=30",
         # strict-unseen runs too (the quick preset has loco and the episodes), on a
         # small vocabulary, and the episodes use its network
         "--set", "protocols=loco,strict-unseen,episodes"]


def _hri(*args: str, runs: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(PLUGINS), *sys.path]),
           "HRI_RUNS_DIR": str(runs)}
    env.pop("HRI_PLUGINS", None)
    return subprocess.run([sys.executable, "-m", "console.cli", *args], env=env,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.slow
def test_a_plugin_recognizer_runs_the_quick_preset(tmp_path) -> None:
    done = _hri("--json", "--plugin", "toy_recognizer", "run", "teach-a-sign", "--preset",
                "quick", "--set", "embedder=toy-embedder", "--set",
                "embedder.n_components=6", *SMALL, runs=tmp_path)
    assert done.returncode == 0, done.stderr
    run_dir = Path(json.loads(done.stdout)["run_dir"])
    results = json.loads((run_dir / "results.json").read_text())
    assert results["config"]["embedder"] == {"name": "toy-embedder", "n_components": 6}
    m = results["metrics"]
    assert 0.25 < m["toy-embedder.test.4way"] <= 1.0  # scored beside the baselines
    assert {"dtw.test.4way", "raw.test.4way", "episodes.recognised"} <= set(m)
    assert 0.0 <= m["strict_unseen.toy-embedder.16way"] <= 1.0
    assert "embedder = " not in (run_dir / "config.toml").read_text()  # a [embedder] table
    # the recorded config repeats the run — with the plugin named again
    again = _hri("--json", "--plugin", "toy_recognizer", "run", "teach-a-sign", "--config",
                 str(run_dir / "config.toml"), runs=tmp_path)
    assert again.returncode == 0, again.stderr
    repeat = json.loads((Path(json.loads(again.stdout)["run_dir"]) / "results.json"
                         ).read_text())
    assert repeat["metrics"]["toy-embedder.test.4way"] == m["toy-embedder.test.4way"]


def test_without_the_plugin_the_name_is_refused_with_the_choices(tmp_path) -> None:
    done = _hri("run", "teach-a-sign", "--preset", "quick", "--set", "embedder=toy-embedder",
                runs=tmp_path)
    assert done.returncode == 2
    assert "unknown recognizer 'toy-embedder' (choices:" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_a_plugin_that_does_not_import_is_one_line(tmp_path) -> None:
    done = _hri("--plugin", "no_such_plugin_module", "list", runs=tmp_path)
    assert done.returncode == 2
    assert "plugin 'no_such_plugin_module' cannot be imported" in done.stderr
