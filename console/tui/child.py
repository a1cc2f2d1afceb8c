"""A scenario run in its own process, talking to the TUI over a pipe.

Why a process: scenario code spends long stretches in C (scipy, MuJoCo, PyBullet's
renderer) that keep the GIL; in a thread that freezes the UI for hundreds of
milliseconds. A child process has its own GIL, so the event loop only ever waits for
its own work.

Protocol (no pickle): the parent writes one JSON job line to the child's stdin, then
possibly `cancel`. The child writes messages to its original stdout, each a 4-byte
big-endian header length, the JSON header, then `header["size"]` payload bytes (a
frame's pixels). Anything the scenario or a C library prints goes to stderr, which the
parent shows in the log. Run as `python -m console.tui.child`.
"""

from __future__ import annotations

import importlib
import json
import os
import struct
import sys
import threading
from typing import Any, BinaryIO

import numpy as np

from scenarios.events import Figure, Recorder, Series

_LENGTH = struct.Struct(">I")


def _plain(value: Any) -> Any:
    """numpy scalars (and, leniently, arrays) in tables become plain JSON values."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


def write_message(out: BinaryIO, header: dict, payload: bytes = b"") -> None:
    head = json.dumps({**header, "size": len(payload)}, default=_plain).encode()
    out.write(_LENGTH.pack(len(head)) + head + payload)
    out.flush()


def read_message(source: BinaryIO) -> tuple[dict, bytes] | None:
    """The next (header, payload), or None at the end of the stream."""
    raw = source.read(_LENGTH.size)
    if len(raw) < _LENGTH.size:
        return None
    header = json.loads(source.read(_LENGTH.unpack(raw)[0]))
    payload = source.read(header["size"]) if header["size"] else b""
    return header, payload


def figure_to_dict(figure: Figure) -> dict:
    return {"title": figure.title, "x_label": figure.x_label, "y_label": figure.y_label,
            "kind": figure.kind,
            "series": [{"name": s.name, "x": s.x, "y": s.y} for s in figure.series]}


def figure_from_dict(data: dict) -> Figure:
    series = tuple(Series(s["name"], tuple(s["x"]), tuple(s["y"])) for s in data["series"])
    return Figure(data["title"], series, data["x_label"], data["y_label"], data["kind"])


def frame_from(header: dict, payload: bytes) -> np.ndarray:
    return np.frombuffer(payload, dtype=np.uint8).reshape(header["shape"]).copy()


class PipeEvents(Recorder):
    """The child's events: recorded (for a partial result) and sent to the parent."""

    def __init__(self, out: BinaryIO) -> None:
        super().__init__()
        self._out = out
        self._lock = threading.Lock()

    def _send(self, header: dict, payload: bytes = b"") -> None:
        with self._lock:
            write_message(self._out, header, payload)

    def progress(self, done: float, total: float, label: str = "") -> None:
        super().progress(done, total, label)
        self._send({"kind": "progress", "done": done, "total": total, "label": label})

    def log(self, message: str) -> None:
        super().log(message)
        self._send({"kind": "log", "message": message})

    def table(self, name: str, rows: list[dict]) -> None:
        super().table(name, rows)
        self._send({"kind": "table", "name": name, "rows": rows})

    def frame(self, name: str, rgb: np.ndarray) -> None:
        rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
        super().frame(name, rgb)
        self._send({"kind": "frame", "name": name, "shape": list(rgb.shape)}, rgb.tobytes())

    def figure(self, name: str, figure: Figure) -> None:
        super().figure(name, figure)
        self._send({"kind": "figure", "name": name, "figure": figure_to_dict(figure)})


def _watch_cancel(events: PipeEvents) -> None:
    """`cancel` on stdin cancels; so does stdin closing (the TUI is gone)."""
    for line in sys.stdin:
        if line.strip() == "cancel":
            break
    events.cancel()


def main() -> None:
    from pathlib import Path

    from console.tui.session import execute
    from scenarios.config import build_config

    out = os.fdopen(os.dup(1), "wb")  # the protocol; fd 1 itself now goes to stderr,
    os.dup2(2, 1)                     # so a C library's printf cannot corrupt it
    sys.stdout = sys.stderr
    job = json.loads(sys.stdin.readline())
    sys.path[:0] = [p for p in job["sys_path"] if p not in sys.path]
    module, attr = job["target"].split(":")
    scenario = getattr(importlib.import_module(module), attr)
    config = build_config(scenario.config_class, job["config"])
    events = PipeEvents(out)
    threading.Thread(target=_watch_cancel, args=(events,), daemon=True).start()
    outcome = execute(scenario, config, events, Path(job["runs_dir"]))
    result = outcome.result
    for name, rows in result.tables.items():
        events.table(name, rows)
    for name, figure in result.figures.items():
        events.figure(name, figure)
    if result.frames:
        name = next(reversed(result.frames))
        events.frame(name, result.frames[name])
    events._send({"kind": "done", "status": result.status, "message": result.message,
                  "metrics": result.metrics, "error": outcome.error,
                  "run_dir": str(outcome.run_dir) if outcome.run_dir else None})


if __name__ == "__main__":
    main()
