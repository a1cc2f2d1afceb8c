"""isl-act speed: feature extraction frames/s (640×480 and 320×240, one core) and
synthetic-video rendering frames/s per engine. Prints one JSON object.

Feature extraction is the whole per-frame chain a webcam stream goes through (gray,
equalise, Gaussian, per-cell motion); the target is ≥ 30 frames/s at 640×480 on one core.
Rendering is `performers.isl_signer.perform` (physics, off-screen render, camera jitter)
at the default 320×240, the cost of making a synthetic set.

    MUJOCO_GL=egl .venv/bin/python benchmarks/isl_act.py
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

# this folder holds benchmarks/engines.py, which would shadow the `engines` package
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).parent.resolve()]
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from engines import make_engine  # noqa: E402
from performers.isl_gestures import gesture  # noqa: E402
from performers.isl_signer import SIGNER, make_performers, perform, reach_table  # noqa: E402
from recognizers.orientation_histogram import FLOW_METHODS, video_motion  # noqa: E402
from robots import get_robot  # noqa: E402


def _render(engine_name: str, width: int, height: int, repeats: int = 3) -> tuple[list, float]:
    performer = make_performers(1, seed=0)[0]
    with make_engine(engine_name) as engine:
        engine.load(get_robot(SIGNER))
        perform(engine, gesture("go"), performer, "bright", np.random.default_rng(0),
                width, height)  # warm-up: the renderer's first frame sets up GL
        start, frames, count = time.perf_counter(), [], 0
        for i in range(repeats):
            frames = perform(engine, gesture(("heap", "river", "meet")[i % 3]), performer,
                             "dim", np.random.default_rng(i), width, height)
            count += len(frames)
        return list(frames), count / (time.perf_counter() - start)


def _features_fps(frames: list, method: str, repeats: int = 3) -> float:
    video_motion(frames[:3], method=method)
    start = time.perf_counter()
    for _ in range(repeats):
        video_motion(frames, method=method)
    return repeats * (len(frames) - 1) / (time.perf_counter() - start)


def main() -> None:
    cv2.setNumThreads(1)
    reach_table()  # solved once (or read from the cache) before anything is timed
    out: dict = {"opencv_threads": cv2.getNumThreads(), "features_fps": {}, "render_fps": {}}
    for width, height in ((640, 480), (320, 240)):
        frames, fps = _render("mujoco", width, height)
        if (width, height) == (320, 240):
            out["render_fps"]["mujoco"] = round(fps, 1)
        key = f"{width}x{height}"
        out["features_fps"][key] = {m: round(_features_fps(frames, m), 1) for m in FLOW_METHODS}
    _, fps = _render("pybullet", 320, 240)
    out["render_fps"]["pybullet"] = round(fps, 1)
    out["realtime_640x480"] = out["features_fps"]["640x480"]["farneback"] >= 30.0
    print(json.dumps(out))


if __name__ == "__main__":
    main()
