"""What every benchmark reports beside its figures: the conditions it measured them in.

The machine is shared, so a wall time alone says as much about the neighbours as about
the code. `Conditions` measures them instead of describing them: the load average when
the benchmark started and ended, the cores this process could run on, which processor
they are (AVX2 only, or AVX-512 bf16 and AMX too), and the CPU seconds it used (CPU
seconds / wall seconds = cores actually obtained). `ratio` puts a figure beside its
anchor measured in the same run, which the neighbours slow down alike.
"""

from __future__ import annotations

import os
import resource
import time


def cpu_model() -> dict:
    """The processor a figure was measured on: its model name and whether it has the
    vector units torch's CPU kernels pick between (AVX2; AVX-512 bf16 and AMX)."""
    model, flags = "unknown", set()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                key, _, value = line.partition(":")
                if key.strip() == "model name" and model == "unknown":
                    model = value.strip()
                elif key.strip() == "flags" and not flags:
                    flags = set(value.split())
    except OSError:
        pass
    return {"model": model, "avx2": "avx2" in flags, "avx512_bf16": "avx512_bf16" in flags,
            "amx": "amx_tile" in flags}


def cpu_seconds() -> float:
    """User + system CPU seconds of this process and its finished children (pool
    workers), so a parallel run's CPU is counted too."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


class Conditions:
    """Started at construction; `report()` gives the measured conditions so far."""

    def __init__(self) -> None:
        self.load_start = os.getloadavg()[0]
        self.wall_start = time.perf_counter()
        self.cpu_start = cpu_seconds()

    def report(self) -> dict:
        wall = time.perf_counter() - self.wall_start
        cpu = cpu_seconds() - self.cpu_start
        return {"load_average_start_end": [round(self.load_start, 2),
                                           round(os.getloadavg()[0], 2)],
                "cores_available": len(os.sched_getaffinity(0)), "cpu": cpu_model(),
                "wall_s": round(wall, 2), "cpu_s": round(cpu, 2),
                "cores_obtained": round(cpu / wall, 2) if wall > 0 else None}


def ratio(figure: float, anchor: float, label: str, anchor_label: str) -> dict:
    """`figure` beside `anchor` (same run) and their ratio figure / anchor."""
    return {label: round(figure, 3), anchor_label: round(anchor, 3),
            "ratio": round(figure / anchor, 3) if anchor else None}


def json_documents(text: str) -> list:
    """Every JSON object a script printed, one-line or indented, in order; other lines
    (a library's banner: pybullet prints its build time) are skipped."""
    import json

    decoder, documents, at = json.JSONDecoder(), [], 0
    while (start := text.find("{", at)) >= 0:
        if start and text[start - 1] != "\n":  # an object starts a line
            at = start + 1
            continue
        try:
            document, at = decoder.raw_decode(text, start)
        except ValueError:
            at = start + 1
            continue
        documents.append(document)
    return documents


def collect(paths: list[str]) -> dict:
    """Run each benchmark script (its own process, as `python path`) and gather every
    JSON object it prints into one document, with the conditions of the whole run; a
    script that fails is recorded with its exit code and last error line."""
    import subprocess
    import sys

    conditions, out = Conditions(), {}
    for path in paths:
        name = os.path.splitext(os.path.basename(path))[0]
        print(f"== {path}", file=sys.stderr, flush=True)
        done = subprocess.run([sys.executable, path], capture_output=True, text=True)
        figures = json_documents(done.stdout)
        out[name] = figures[0] if len(figures) == 1 else figures
        if done.returncode:
            error = (done.stderr.strip().splitlines() or ["(no output)"])[-1]
            out[name] = {"exit_code": done.returncode, "error": error, "figures": figures}
    return {"benchmarks": out, "conditions": conditions.report()}


if __name__ == "__main__":
    import argparse
    import json
    import sys

    parser = argparse.ArgumentParser(description="run benchmarks into one JSON document")
    parser.add_argument("--out", required=True, help="the JSON file to write")
    parser.add_argument("paths", nargs="+", help="benchmark scripts")
    args = parser.parse_args()
    document = collect(args.paths)
    with open(args.out, "w") as f:
        json.dump(document, f, indent=1)
    failed = [k for k, v in document["benchmarks"].items()
              if isinstance(v, dict) and "exit_code" in v]
    print(f"wrote {args.out}" + (f"; failed: {', '.join(failed)}" if failed else ""))
    sys.exit(1 if failed else 0)
