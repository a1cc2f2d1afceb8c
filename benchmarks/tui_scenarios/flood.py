"""`flood`: a scenario for benchmarks/tui.py that reports as fast as it can, doing nothing
else — the worst case for the console's event path (not a benchmark itself)."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from scenarios import Events, Figure, Result, Scenario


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


SCENARIO = Scenario("flood", "flood", "", "", FloodConfig, flood)
