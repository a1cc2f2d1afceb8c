"""Each scenario's presets: the wall time `hri run S --plan` estimates beside the wall
time the run then takes, both from an empty cache, on this machine.

Targets (issue 33): every `quick` run ≤ 60 s on 2 cores; every estimate within ±30 % of
the real wall time. The plan and the run each get a cache of their own, so the run pays
what a fresh machine pays (the plan reads the data too, and would warm it).

    python benchmarks/presets.py                        # quick, every scenario
    python benchmarks/presets.py --presets quick,standard --scenarios teach-a-sign
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from benchmarks._common import Conditions  # noqa: E402

SCENARIOS = ("teach-a-sign", "rps-match", "isl-act")
QUICK_TARGET_S = 60.0
PLAN_TOLERANCE = 0.30


def hri_json(args: list[str], cache: str) -> tuple[dict, float]:
    """`hri --json ARGS` in its own process with cache `cache`: its JSON and wall time."""
    env = {**os.environ, "HRI_CACHE_DIR": cache, "MUJOCO_GL": os.environ.get("MUJOCO_GL",
                                                                             "egl")}
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "console.cli", "--json", *args],
                          capture_output=True, text=True, env=env, cwd=ROOT)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"hri {' '.join(args)} exited {done.returncode}: "
                         f"{done.stderr.strip().splitlines()[-1:]}")
    return json.loads(done.stdout.strip().splitlines()[-1]), wall


def measure(scenario: str, preset: str, runs: str) -> dict:
    with tempfile.TemporaryDirectory() as plan_cache, \
            tempfile.TemporaryDirectory() as run_cache:
        plan, plan_wall = hri_json(["run", scenario, "--preset", preset, "--plan"],
                                   plan_cache)
        result, wall = hri_json(["run", scenario, "--preset", preset, "--runs-dir", runs],
                                run_cache)
    estimate = plan["estimate_seconds"]
    out = {"scenario": scenario, "preset": preset, "protocols": plan["protocols"],
           "plan_estimate_s": round(estimate, 1), "plan_took_s": round(plan_wall, 1),
           "run_wall_s": round(wall, 1),
           "run_wall_time_s_metric": result["metrics"].get("wall_time_s"),
           "estimate_over_real": round(estimate / wall, 3),
           "estimate_within_30pct": abs(estimate / wall - 1) <= PLAN_TOLERANCE}
    if preset == "quick":
        out["quick_target_s"], out["quick_met"] = QUICK_TARGET_S, wall <= QUICK_TARGET_S
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--presets", default="quick")
    parser.add_argument("--scenarios", default=",".join(SCENARIOS))
    args = parser.parse_args()
    conditions = Conditions()
    rows = []
    with tempfile.TemporaryDirectory() as runs:
        for scenario in args.scenarios.split(","):
            for preset in args.presets.split(","):
                rows.append(measure(scenario, preset, runs))
                print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    print(json.dumps({"benchmark": "presets", "rows": rows,
                      "conditions": conditions.report()}))


if __name__ == "__main__":
    main()
