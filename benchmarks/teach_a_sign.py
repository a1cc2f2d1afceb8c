"""teach-a-sign speed figures, each beside its anchor from the same run, as one JSON object.

- embedding latency per demonstration (state image + CNN at the default width, 1 thread)
- recognition against a library of 1,000 signs (SQLite library, cached gallery), beside
  the 2 ms target
- training throughput (triplets per second, default width, batch 128, 1 thread) on the
  triplets `fit` mines from 380 images of 15 classes (a paper-preset fold's size): the
  stacked float32 step training used before (384 images forwarded per batch) is the
  anchor, beside `fit`'s own epoch in float32 and in bfloat16 (distinct images embedded
  once per batch), each with the network in PyTorch's default memory layout and in
  `channels_last` (`*_channels_last`)
- the 16-fold × 4-repeat leave-one-class-out protocol at the paper preset, beside the
  600 s target: one fold is timed and multiplied by 16 (`--full` runs all 16 folds, on
  the local pool when more than one core is available)
- `--default-embedder`: training the network `hri teach` gives a new library (the broad
  pseudo-sign vocabulary, on up to two threads, as a cold cache does) with its far
  positives, beside the same training with random positives and the 120 s target, and
  the share of it that draws the vocabulary (as many processes as the network has
  threads, beside one process) beside the network's training
- `--presets`: the quick and standard presets as a user runs them (`hri run`, an empty
  cache, a process each): `wall_time_s`, the process's wall and CPU seconds, beside the
  estimate `hri run --plan` gives just before (`preset_seconds` in the scenario's config
  are these figures)

Conditions (load average, cores, CPU seconds) are measured, see `benchmarks/_common.py`.
Never asserted in tests.
`python benchmarks/teach_a_sign.py [--full | --no-protocol] [--default-embedder]
[--presets]`
"""

from __future__ import annotations

import copy
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# `python benchmarks/teach_a_sign.py` puts benchmarks/ first on sys.path, where
# benchmarks/engines.py would shadow the `engines` package the scenario imports
# (the repository root goes first instead, for `benchmarks._common`)
sys.path[:] = [str(Path(__file__).resolve().parents[1])] + [
    p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]
os.environ.setdefault("OMP_NUM_THREADS", "1")  # as `make bench` runs it: no BLAS pool

import numpy as np  # noqa: E402
import torch  # noqa: E402

from benchmarks._common import Conditions, ratio  # noqa: E402
from executors import Execution  # noqa: E402
from recognizers.embedding_net import count_parameters, triplet_loss  # noqa: E402
from recognizers.state_image import state_image  # noqa: E402
from recognizers.triplet_cnn import TripletCNN, _class_members, bf16_supported  # noqa: E402
from scenarios import Events, get  # noqa: E402
from scenarios.teach_a_sign.embedder import default_vocabulary, train_embedder  # noqa: E402
from scenarios.teach_a_sign.library import Example, SignLibrary  # noqa: E402

#: the presets `--presets` runs (the paper's takes hours, the Auslan one needs the data)
PRESETS = ("quick", "standard")


def _median_ms(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1000 * float(np.median(times))


def _stacked_epoch(model: TripletCNN, tx: torch.Tensor, triplets: np.ndarray,
                   optimizer) -> None:
    """The training step before issue 14: every batch forwards all 3 × 128 images."""
    for start in range(0, len(triplets), model.batch_size):
        a, p, n = triplets[start:start + model.batch_size].T
        emb = model.model_(torch.cat([tx[a], tx[p], tx[n]]))
        k = len(a)
        loss = triplet_loss(emb[:k], emb[k:2 * k], emb[2 * k:], model.margin)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()


def training(rng: np.random.Generator, repeats: int = 5) -> dict:
    """Triplets/s of the old stacked float32 step and of `fit`'s epoch in both precisions
    and both memory layouts of the network (PyTorch's default and `channels_last`, a copy
    with its own optimizer), on the same mined triplets, timed in alternation (best of
    `repeats` each), so a neighbour's burst slows all of them alike."""
    X = rng.normal(size=(380, 12, 50)).astype(np.float32)
    y = np.arange(380) % 15
    model = TripletCNN(max_epochs=1, negative_pool=8, precision="float32").fit(X, y, X, y)
    tx = model._tensor(X)
    triplets = model._mine(model._embed(tx, autocast=True), y, _class_members(y), rng, 1)
    layouts = {}
    for name, layout in (("", torch.contiguous_format), ("_channels_last",
                                                         torch.channels_last)):
        twin = copy.deepcopy(model)
        twin.model_.to(memory_format=layout)
        twin.model_.train()
        layouts[name] = (twin, torch.optim.SGD(twin.model_.parameters(), lr=1e-6))

    def fit_epoch(layout: str, precision: str):
        twin, optimizer = layouts[layout]

        def run() -> None:
            twin.precision_ = precision
            twin._train_epoch(tx, triplets, optimizer, None)
        return run

    default, optimizer = layouts[""]
    variants = {"stacked": lambda: _stacked_epoch(default, tx, triplets, optimizer)} | {
        f"{precision}{layout}": fit_epoch(layout, precision)
        for layout in layouts for precision in ("float32", "bfloat16")}
    best = dict.fromkeys(variants, float("inf"))
    for _ in range(repeats):
        for name, epoch in variants.items():
            best[name] = min(best[name], _median_ms(epoch, 1) / 1000)
    rate = {name: len(triplets) / seconds for name, seconds in best.items()}
    return {"training_parameters": count_parameters(model.model_),
            "training_bf16_supported": bf16_supported(),
            **{f"training_triplets_per_s_{name}": ratio(
                rate[name], rate["stacked"], "fit_epoch", "stacked_float32_step")
               for name in variants if name != "stacked"}}


def protocol(full: bool) -> dict:
    """The paper preset's leave-one-class-out folds (no other protocol), timed, beside
    600 s."""
    scenario = get("teach-a-sign")
    folds = 16 if full else 1
    config = scenario.make_config("paper", overrides={"folds": folds, "protocols": "loco"})
    parallel = full and len(os.sched_getaffinity(0)) > 1
    execution = Execution("local", workers=2) if parallel else Execution()
    start = time.perf_counter()
    result = scenario.run(config, Events(), execution)
    protocol_s = (time.perf_counter() - start) * (16 / folds)
    return {"protocol_16fold_s": ratio(protocol_s, 600.0, "seconds", "target_s"),
            "protocol_measured_folds": folds, "protocol_executor": execution.executor,
            "protocol_epochs_first_fold": len(
                result.figures["learning_curves"].series[0].x),
            "table1": {k: v for k, v in result.metrics.items()
                       if k.split(".")[0] in ("cnn", "dtw", "raw")}}


def default_embedder() -> dict:
    """`train_embedder` with far positives and with random ones, one after the other, and
    what of that time drawing its pseudo-sign vocabulary takes (`default_vocabulary`,
    timed on its own first, on as many processes as the network has threads, beside one
    process), beside the rest: the network's training."""
    threads = min(2, len(os.sched_getaffinity(0)))
    seconds = {}
    for workers, name in ((1, "vocabulary_serial"), (threads, "vocabulary")):
        start = time.perf_counter()
        default_vocabulary(workers=workers)
        seconds[name] = time.perf_counter() - start
    for positives in ("random", "farthest"):
        start = time.perf_counter()
        train_embedder(threads=threads, positives=positives)
        seconds[positives] = time.perf_counter() - start
    network = seconds["farthest"] - seconds["vocabulary"]
    return {"default_embedder_threads": threads,
            "default_embedder_s": ratio(seconds["farthest"], seconds["random"], "seconds",
                                        "random_positives_s"),
            "default_embedder_target": ratio(seconds["farthest"], 120.0, "seconds",
                                             "target_s"),
            "default_embedder_vocabulary": ratio(seconds["vocabulary"], network, "seconds",
                                                 "network_s"),
            "default_embedder_vocabulary_workers": ratio(
                seconds["vocabulary"], seconds["vocabulary_serial"], "seconds", "one_process_s")}


def presets(names: tuple[str, ...] = PRESETS) -> dict:
    """Each preset as a user runs it — `hri --json run teach-a-sign --preset P` from an
    empty cache, in a process of its own, `auto` executor — its `wall_time_s`, the
    process's wall and CPU seconds (its workers' included), beside the estimate `hri run
    --plan` gives just before it (the ±30 % target)."""
    out = {}
    for name in names:
        with tempfile.TemporaryDirectory() as tmp:
            env = {**os.environ, "HRI_CACHE_DIR": f"{tmp}/cache", "HRI_RUNS_DIR": f"{tmp}/runs"}
            plan = json.loads(_hri(env, "--json", "run", "teach-a-sign", "--preset", name,
                                   "--plan")[0])
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            text, _ = _hri(env, "--json", "run", "teach-a-sign", "--preset", name)
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
        run_s = json.loads(text)["metrics"]["wall_time_s"]
        out[f"preset_{name}"] = {"wall_time_s": round(run_s, 1), "process_s": round(wall, 1),
                                 "cpu_s": round(cpu, 1),
                                 "plan": ratio(plan["estimate_seconds"], run_s, "estimate_s",
                                               "wall_time_s")}
    return out


def _hri(env: dict, *args: str) -> tuple[str, str]:
    done = subprocess.run([sys.executable, "-m", "console.cli", *args], env=env, check=True,
                          capture_output=True, text=True)
    return done.stdout.strip().splitlines()[-1], done.stderr


def main(full: bool, protocol_too: bool = True, embedder_too: bool = False,
         presets_too: bool = False) -> dict:
    conditions = Conditions()
    torch.set_num_threads(1)
    rng = np.random.default_rng(0)
    X = rng.normal(size=(64, 12, 50)).astype(np.float32)
    y = np.repeat(np.arange(8), 8)
    model = TripletCNN(max_epochs=1, learning_rate=0.001).fit(X, y)
    series = rng.normal(size=(150, 12))
    embed_ms = _median_ms(lambda: model.transform(state_image(series)[None]), 50)

    with SignLibrary(":memory:") as library:
        dim = model.embedding_dim
        for k in range(1000):
            library.teach(f"sign{k}", Example(f"sign{k}", rng.normal(size=dim),
                                              np.zeros((12, 50)), ("j",), np.zeros(2),
                                              np.zeros((2, 1)), "bench"))
        query = rng.normal(size=dim)
        library.recognize(query)
        recognize_ms = _median_ms(lambda: library.recognize(query), 200)

    figures = {
        "benchmark": "teach_a_sign",
        "embedding_ms_per_demo": round(embed_ms, 3),
        "recognition_ms_1000_signs": ratio(recognize_ms, 2.0, "ms", "target_ms"),
        **training(rng),
        "threads": torch.get_num_threads(),
    }
    if protocol_too:
        figures |= protocol(full)
    if embedder_too:
        figures |= default_embedder()
    if presets_too:
        figures |= presets()
    return figures | {"conditions": conditions.report()}


if __name__ == "__main__":
    flags = sys.argv[1:]
    print(json.dumps(main("--full" in flags, "--no-protocol" not in flags,
                          "--default-embedder" in flags, "--presets" in flags)))
