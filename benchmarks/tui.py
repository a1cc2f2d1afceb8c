"""TUI responsiveness: worst event-loop stall during a run, and time to first paint.

1. `stall_ms`: the app runs headless (Textual's test driver, full compositing) while a
   scenario runs in its worker; a probe task asks to wake every 10 ms and records how
   late it woke. The worst lateness is the longest the UI could not react (target
   < 100 ms). Measured for a "flood" scenario that reports a Q-table, a 320×240 frame,
   a figure and progress as fast as it can (the UI path alone), and for a real scenario
   (`--scenario`, default rps-match's quick preset, else robot-gallery) that trains and
   renders while it reports. `baseline` is the idle Home screen in the same process:
   on a shared machine, lateness there is the machine's, not the app's.
2. `first_paint_s`: `hri tui` started in a real terminal (tmux, 100×30); wall time until
   the Home screen's heading is on the screen (target < 1.5 s), median of 3.

Prints one JSON object. Run: `.venv/bin/python benchmarks/tui.py [--scenario NAME]`.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np

# `python benchmarks/tui.py` puts benchmarks/ first on sys.path, where benchmarks/engines.py
# would shadow the `engines` package
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).parent]
os.environ.setdefault("MUJOCO_GL", "egl")
import torch  # noqa: E402 — set the thread count before any scenario imports it

torch.set_num_threads(1)

import scenarios  # noqa: E402
from console.tui.app import HriApp  # noqa: E402
from console.tui.screens.run import RunScreen  # noqa: E402
from scenarios import Events, Figure, Result, Scenario  # noqa: E402


@dataclass(frozen=True)
class FloodConfig:
    seconds: float = 3.0


def flood(config: FloodConfig, events: Events) -> Result:
    """Report as fast as possible: the worst case for the UI, with no work of its own."""
    rng = np.random.default_rng(0)
    # a shaded disc on a plain background, like a rendered robot (noise would be far worse)
    yy, xx = np.mgrid[0:240, 0:320]
    frame = np.full((240, 320, 3), (40, 44, 52), dtype=np.uint8)
    disc = (xx - 160) ** 2 + (yy - 120) ** 2 < 70 ** 2
    frame[disc] = np.stack([220 - (yy[disc] - 50) // 2] * 3, -1).astype(np.uint8)
    t0, n, xs, ys = time.perf_counter(), 0, [], []
    while (elapsed := time.perf_counter() - t0) < config.seconds:
        events.check_cancelled()
        q = rng.random((3, 3))
        events.table("q_table", [{"state": s, "rock": q[i, 0], "paper": q[i, 1],
                                  "scissors": q[i, 2]} for i, s in
                                 enumerate(("rock", "paper", "scissors"))])
        xs.append(n)
        ys.append(float(q.max()))
        events.figure("q", Figure.lines("Q", {"max": (xs[-500:], ys[-500:])}))
        events.frame("front", np.roll(frame, n, axis=1))
        events.progress(elapsed, config.seconds, f"update {n}")
        n += 1
    return Result("flood", config, metrics={"updates": n})


FLOOD = Scenario("flood", "flood", "", "", FloodConfig, flood)


async def _probe(done, lateness: list[float]) -> None:
    while not done():
        before = time.perf_counter()
        await asyncio.sleep(0.010)
        lateness.append(time.perf_counter() - before - 0.010)


async def _stall(scenario: Scenario | None, config: object, runs_dir: Path) -> dict:
    """Probe the loop while `scenario` runs on the Run screen; None: Home, idle, 3 s."""
    app = HriApp(runs_dir=runs_dir)
    lateness: list[float] = []
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause(0.5)
        t0 = time.perf_counter()
        if scenario is None:
            await _probe(lambda: time.perf_counter() - t0 > 3.0, lateness)
            status, name = "idle", "idle Home screen"
        else:
            screen = RunScreen(scenario, config)
            app.push_screen(screen)
            await _probe(lambda: screen.outcome is not None, lateness)
            await pilot.pause(0.2)
            status, name = screen.outcome.result.status, scenario.name
        wall = time.perf_counter() - t0
    lateness.sort()
    return {"scenario": name, "status": status, "wall_s": round(wall, 2),
            "stall_ms_max": round(1000 * lateness[-1], 1),
            "stall_ms_p99": round(1000 * lateness[int(0.99 * (len(lateness) - 1))], 1),
            "probes": len(lateness)}


def first_paint(runs_dir: Path, repeats: int = 3) -> dict:
    if shutil.which("tmux") is None:
        return {"first_paint_s": None, "why": "tmux not installed"}
    hri = Path(sys.executable).with_name("hri")
    times = []
    for _ in range(repeats):
        session = f"hri-bench-{uuid.uuid4().hex[:8]}"
        t0 = time.perf_counter()
        subprocess.run(["tmux", "new-session", "-d", "-s", session, "-x", "100", "-y", "30",
                        f"env HRI_RUNS_DIR={runs_dir} {hri} tui"], check=True)
        try:
            while time.perf_counter() - t0 < 30:
                shown = subprocess.run(["tmux", "capture-pane", "-p", "-t", session],
                                       capture_output=True, text=True).stdout
                if "Scenarios — Enter" in shown:
                    times.append(time.perf_counter() - t0)
                    break
                time.sleep(0.01)
        finally:
            subprocess.run(["tmux", "kill-session", "-t", session], capture_output=True)
    return {"first_paint_s": round(statistics.median(times), 3) if times else None,
            "first_paint_runs_s": [round(t, 3) for t in times]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=None,
                        help="real scenario to run (default: rps-match, else robot-gallery)")
    parser.add_argument("--preset", default="quick")
    args = parser.parse_args()
    status = scenarios.REGISTRY.status()
    name = args.scenario or ("rps-match" if status.get("rps-match") is None
                             else "robot-gallery")
    real = scenarios.get(name)
    with tempfile.TemporaryDirectory() as tmp:
        runs = Path(tmp)
        out = {
            "baseline": asyncio.run(_stall(None, None, runs)),
            "flood": asyncio.run(_stall(FLOOD, FloodConfig(), runs)),
            "real": asyncio.run(_stall(real, real.make_config(args.preset), runs)),
            **first_paint(runs),
            "cpu_count": os.cpu_count(),
            "load_avg_1m": round(os.getloadavg()[0], 2),
        }
    out["stall_ms_max"] = max(out["flood"]["stall_ms_max"], out["real"]["stall_ms_max"])
    print(json.dumps(out))


if __name__ == "__main__":
    main()
