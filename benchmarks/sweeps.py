"""Sweep executors: the same 4 teach-a-sign folds serial, on the local pool and on Dask.

Each fold is a real leave-one-class-out training of the triplet CNN at the `quick`
preset's budget (synthetic glove data). Wall times are reported as speed-ups over serial
(target: 2 workers ≥ 1.7× on a 2-core machine), with a check that every executor gave
the serial run's validation losses bit for bit; then the per-job overhead of each
executor on trivial jobs (`operator.add`), once its workers are up, and its start-up
time. Every executor is timed twice, like with like: from nothing, in a fresh process
of this script that has built the jobs, as a user's script has (serial: that process's
first training, which pays torch's first-optimizer import and kernel set-up; a pool: its
start, the workers' imports and the same first-training costs in each), and warm (serial:
the same folds again; a pool: a fresh one, prestarted with the modules a fold needs and
each worker held for a second, outside the figure, so each has started).
Each fold's own CPU seconds are measured too, because on a crowded machine the wall time
says more about the crowd than about the executor.
Prints one JSON object.
Run: `python benchmarks/sweeps.py` (or `make bench`).
Figures, not assertions; the conditions (load average, cores, CPU seconds) are measured
and printed, because other work on the machine slows the parallel runs more than the
serial one.
"""

from __future__ import annotations

import json
import operator
import os
import subprocess
import sys
import time

# benchmarks/engines.py is named like the `engines` package: keep this folder off the
# path (the repository root goes first instead, for `benchmarks._common`)
sys.path = [os.path.dirname(os.path.dirname(os.path.abspath(__file__)))] + [
    p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(
        os.path.abspath(__file__))]
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from benchmarks._common import Conditions  # noqa: E402
from executors import make_executor, map_jobs  # noqa: E402

FOLDS = 4
WORKERS = 2
TRIVIAL_JOBS = 40
#: what a fold job imports (and warms up) in a worker
PRELOAD = ("scenarios.teach_a_sign.protocol", "recognizers.triplet_cnn")


def fit_fold(config, X, y, X_val, y_val) -> tuple[np.ndarray, float]:
    """One fold's training, as teach-a-sign runs it: its validation-loss curve and the
    CPU seconds it took (of its own thread, which other processes do not inflate)."""
    cpu = time.thread_time()
    model = config.embedder.build(seed=config.seed).fit(X, y, X_val, y_val)
    return np.array(model.history_["val_loss"]), time.thread_time() - cpu


def fold_jobs() -> list[tuple]:
    from scenarios.teach_a_sign.protocols.loco import loco_folds
    from scenarios.teach_a_sign.run_data import RunData, load_demos
    from scenarios.teach_a_sign.scenario import SCENARIO

    config = SCENARIO.make_config("standard")
    demos = load_demos(config)
    folds = loco_folds(config, RunData(config, demos, None))[:FOLDS]
    return [(config, demos.images[f.train], demos.labels[f.train], demos.images[f.val],
             demos.labels[f.val]) for f in folds]


def hold(seconds: float) -> int:
    """Keep a worker busy, so the next hold goes to another one."""
    time.sleep(seconds)
    return os.getpid()


def cold_folds(name: str) -> tuple[dict, list[np.ndarray]]:
    """The folds from nothing on a fresh `name` executor, in a fresh process of this
    script (`--cold NAME`): nothing this process has trained or warmed is inherited by
    a forked worker. Its wall time (`total_s`: what a user waits for), how the local
    pool started its workers, and the curves."""
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--cold", name],
                         check=True, capture_output=True, text=True).stdout
    cold = json.loads(out.strip().splitlines()[-1])
    return cold, [np.array(curve) for curve in cold.pop("curves")]


def print_cold(name: str) -> None:
    jobs = fold_jobs()
    t0 = time.perf_counter()
    with make_executor(name, workers=WORKERS) as executor:
        done = map_jobs(executor, fit_fold, jobs)
        started = getattr(executor, "start_method", None)  # the local pool's
    print(json.dumps({"total_s": time.perf_counter() - t0, "start_method": started,
                      "curves": [curve.tolist() for curve, _ in done]}))


def timed_folds(name: str, jobs: list[tuple]) -> tuple[dict, list[np.ndarray]]:
    """The folds from nothing (`cold_folds`), then on a warm executor in this process
    (`warm_s`: prestarted and every worker up before the clock starts); the folds' CPU
    seconds are the warm run's."""
    first, cold = cold_folds(name)
    t0 = time.perf_counter()
    with make_executor(name, workers=WORKERS) as executor:
        executor.prestart(PRELOAD)
        map_jobs(executor, hold, [(1.0,)] * executor.workers)
        ready = time.perf_counter()
        done = map_jobs(executor, fit_fold, jobs)
        end = time.perf_counter()
    cpu = sum(c for _, c in done)
    curves = [curve for curve, _ in done]
    same = all(np.array_equal(a, b) for a, b in zip(cold, curves, strict=True))
    return {**first, "warm_s": end - ready, "startup_s": ready - t0,
            "cpu_per_fold_s": cpu / len(done), "cores_obtained": cpu / (end - ready),
            "cold_equals_warm": same}, curves


def trivial_overhead(name: str) -> dict:
    t0 = time.perf_counter()
    with make_executor(name, workers=WORKERS) as executor:
        map_jobs(executor, operator.add, [(1, 2)] * WORKERS)  # workers up and warm
        ready = time.perf_counter() - t0
        t1 = time.perf_counter()
        map_jobs(executor, operator.add, [(i, 1) for i in range(TRIVIAL_JOBS)])
        per_job = (time.perf_counter() - t1) / TRIVIAL_JOBS
    return {"startup_s": round(ready, 2), "per_job_ms": round(per_job * 1000, 2)}


def main() -> None:
    conditions = Conditions()
    jobs = fold_jobs()
    fit_fold(*jobs[0])  # this process's first training, which warm runs have behind them
    serial, serial_curves = timed_folds("serial", jobs)
    out: dict = {"benchmark": "sweeps", "cores": os.cpu_count(), "workers": WORKERS,
                 "cells": f"{FOLDS} teach-a-sign quick-preset leave-one-class-out folds",
                 "serial_total_s": round(serial["total_s"], 2),
                 "serial_s": round(serial["warm_s"], 2),
                 "serial_cpu_per_fold_s": round(serial["cpu_per_fold_s"], 2),
                 "serial_cores_obtained": round(serial["cores_obtained"], 2)}
    for name in ("local", "dask"):
        times, curves = timed_folds(name, jobs)
        out[name] = {
            "total_s": round(times["total_s"], 2),
            "workers_started_by": times["start_method"] or "dask nanny (spawn)",
            "startup_and_warm_up_s": round(times["startup_s"], 2),
            "folds_on_warm_workers_s": round(times["warm_s"], 2),
            "speedup_vs_serial": round(serial["total_s"] / times["total_s"], 2),
            "speedup_vs_serial_warm": round(serial["warm_s"] / times["warm_s"], 2),
            "cpu_per_fold_s": round(times["cpu_per_fold_s"], 2),
            "cores_obtained": round(times["cores_obtained"], 2),
            # what 2 free cores would give: 2 folds at a time, each at this CPU cost
            "projected_speedup_on_2_free_cores": round(
                WORKERS * serial["cpu_per_fold_s"] / times["cpu_per_fold_s"], 2),
            "identical_to_serial": times["cold_equals_warm"] and all(
                np.array_equal(a, b) for a, b in zip(serial_curves, curves, strict=True))}
    out["trivial_jobs"] = {name: trivial_overhead(name) for name in ("serial", "local", "dask")}
    out["conditions"] = conditions.report()
    print(json.dumps(out))


if __name__ == "__main__":
    if sys.argv[1:2] == ["--cold"]:
        print_cold(sys.argv[2])
    else:
        main()
