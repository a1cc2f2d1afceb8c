"""Engine speed: physics steps/s, real-time factor, render fps, text-frame cost and the
overhead of our `Engine` layer over calling each engine's API directly.

Prints one JSON object: a run per engine × robot, and the measured conditions. The layer
overhead is our `set_targets` + `step` + `joint_positions` cycle against the same cycle
on the engine's raw API, timed in alternation in the same process (median of 21 paired
rounds, thread CPU time), beside the 1.10 target.
MuJoCo runs add the floor: our cycle against a hand-tuned raw loop, and `step()` against
bare `mj_step`. Run: `python benchmarks/engines.py` (or `make bench`; `--engine mujoco
--overhead-only` for the overhead alone). Figures, not assertions.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

# this file is named like the `engines` package it measures: keep its folder off the
# path (the repository root goes first instead, for `benchmarks._common`)
sys.path = [os.path.dirname(os.path.dirname(os.path.abspath(__file__)))] + [
    p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(
        os.path.abspath(__file__))]
os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pybullet  # noqa: E402

import engines  # noqa: E402
from benchmarks._common import Conditions, ratio  # noqa: E402
from console.frames import to_text  # noqa: E402
from robots import get_robot, names  # noqa: E402

STEPS = 2000
FRAMES = 60


def _rate(fn, n: int, repeats: int = 5) -> float:
    """Calls per second, best of `repeats` (other processes on the machine only slow
    a run down, so the fastest repeat is the least disturbed)."""
    fn()  # warm-up (first render creates the GL context)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, time.perf_counter() - t0)
    return n / best


def _paired_rates(ours, raw, n: int, rounds: int = 21) -> tuple[float, float, float]:
    """Calls per CPU-second of this thread for `ours` and `raw`, and their time ratio.

    The two loops run in alternation, `rounds` times: both are single-threaded, so time
    the scheduler gives to a neighbour counts for neither, and a neighbour's burst of
    cache misses slows the two adjacent loops alike. The ratio is the median of the
    rounds' ratios (steadier on a busy machine than a ratio of two best times); the
    rates are each loop's median.
    """
    ours(), raw()
    times: dict = {ours: [], raw: []}
    for _ in range(rounds):
        for fn in (ours, raw):
            t0 = time.thread_time()
            for _ in range(n):
                fn()
            times[fn].append(time.thread_time() - t0)
    time_ratio = statistics.median(a / b for a, b in zip(times[ours], times[raw],
                                                          strict=True))
    return n / statistics.median(times[ours]), n / statistics.median(times[raw]), time_ratio


def _raw_loop(engine, q_full: np.ndarray):
    """The same control cycle written plainly against the engine's own API: the targets
    already expanded to every physical joint (no coupling, no checks), the commanded
    joints read back."""
    if engine.name == "mujoco":
        model, data, qadr = engine.model, engine.data, engine._commanded_qadr

        def cycle():
            data.ctrl[:] = q_full
            mujoco.mj_step(model, data)
            return data.qpos[qadr]  # indexing with an array copies
        return cycle
    client, body, joints = engine._client, engine._body, engine._joints
    n = len(joints)
    targets = q_full.tolist()

    def cycle():
        client.setJointMotorControlArray(
            body, joints, pybullet.POSITION_CONTROL, targetPositions=targets,
            targetVelocities=[0.0] * n, positionGains=[0.35] * n, velocityGains=[1.0] * n,
            forces=engine._forces)
        client.stepSimulation()
        return np.array([s[0] for s in client.getJointStates(body, joints)])
    return cycle


def _mujoco_floors(engine, q_full: np.ndarray, ours) -> dict:
    """MuJoCo only: our cycle against a hand-tuned raw loop (views of `ctrl`/`qpos` made
    once, `take`) — no validation, no coupling, no method calls: the floor — and our
    `step()` against bare `mj_step`. Time ratios, each pair timed in alternation."""
    model, data, qadr = engine.model, engine.data, engine._commanded_qadr
    ctrl, qpos = data.ctrl, data.qpos

    def tuned():
        ctrl[:] = q_full
        mujoco.mj_step(model, data)
        return qpos.take(qadr)

    tuned_ratio = _paired_rates(ours, tuned, STEPS)[2]
    step_ratio = _paired_rates(engine.step, lambda: mujoco.mj_step(model, data), STEPS)[2]
    return {"tuned_raw_time_ratio": round(tuned_ratio, 3),
            "step_vs_bare_mj_step_time_ratio": round(step_ratio, 3)}


def bench(engine_name: str, robot_name: str, renders: bool = True) -> dict:
    robot = get_robot(robot_name)
    with engines.make_engine(engine_name) as engine:
        engine.load(robot)
        q = robot.pose("neutral")

        def ours():
            engine.set_targets(q)
            engine.step()
            return engine.joint_positions()

        q_full = robot.expand(q)
        steps_per_s, raw, time_ratio = _paired_rates(ours, _raw_loop(engine, q_full), STEPS)
        out = {
            "engine": engine_name,
            "robot": robot_name,
            "steps_per_s": round(steps_per_s, 1),
            "real_time_factor": round(_rate(engine.step, STEPS) * engines.TIMESTEP, 1),
            # our control cycle's time / the raw API loop's, the two timed in alternation
            "layer_overhead": ratio(time_ratio, 1.10, "raw_time_ratio", "target"),
            "raw_steps_per_s": round(raw, 1),
        }
        if engine_name == "mujoco":
            out |= _mujoco_floors(engine, q_full, ours)
        if not renders:
            return out
        camera = robot.camera("front")
        out |= {f"render_fps_{w}x{h}": round(
            _rate(lambda w=w, h=h: engine.render(camera, w, h), FRAMES), 1)
            for w, h in ((160, 120), (320, 240))}
        frame = engine.render(camera, 160, 120)
    t0 = time.perf_counter()
    for _ in range(FRAMES):
        to_text(frame)
    return out | {"text_frame_ms": round((time.perf_counter() - t0) / FRAMES * 1000, 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--engine", action="append", choices=engines.names(),
                        help="only this engine (repeatable; default every engine)")
    parser.add_argument("--robot", action="append", choices=names(),
                        help="only this robot (repeatable; default every robot)")
    parser.add_argument("--overhead-only", action="store_true",
                        help="the step and layer-overhead figures only (no renders)")
    args = parser.parse_args()
    conditions = Conditions()
    runs = [bench(engine_name, robot_name, not args.overhead_only)
            for robot_name in args.robot or names()
            for engine_name in args.engine or engines.names()]
    print(json.dumps({"benchmark": "engines", "runs": runs,
                      "conditions": conditions.report()}))


if __name__ == "__main__":
    main()
