"""The run directory: everything a run produced, written so a crash never looks finished.

`runs/<UTC time>-<scenario>/` holds `config.toml` (the resolved config, to repeat the run),
`results.json` (with `execution`: how the run was executed, which must not change its
metrics), one CSV per table, `frames/*.png`, `plots/*.png`, `models/*.safetensors`
and any extra files. It is written under a hidden temporary name and renamed when complete.
"""

from __future__ import annotations

import csv
import json
import os
import platform
import shutil
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path

from executors import Execution
from scenarios.config import config_to_dict, to_toml
from scenarios.result import Result

SCHEMA_VERSION = 1
RESULTS = "results.json"


def versions() -> dict[str, str | None]:
    """Package and engine versions, and the render backend, for results.json."""
    out: dict[str, str | None] = {"python": platform.python_version()}
    for dist in ("hri-console", "mujoco", "pybullet", "torch", "numpy", "scikit-learn",
                 "textual", "opencv-python-headless"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    out["MUJOCO_GL"] = os.environ.get("MUJOCO_GL")
    return out


def _safe_name(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def write_run(result: Result, runs_dir: str | Path, started: datetime | None = None,
              execution: Execution | None = None) -> Path:
    """Write `result` to a new run directory under `runs_dir` and return its path.

    `execution` (default: serially in this process) is recorded beside the config.
    """
    from console.frames import save_png
    from console.plots import save_figure

    runs_dir = Path(runs_dir)
    runs_dir.mkdir(parents=True, exist_ok=True)
    stamp = (started or datetime.now(UTC)).strftime("%Y%m%dT%H%M%S.%fZ")
    final = runs_dir / f"{stamp}-{result.scenario}"
    tmp = runs_dir / f".{final.name}.partial"
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir()
    config = config_to_dict(result.config)
    (tmp / "config.toml").write_text(to_toml(result.config))
    for name, rows in result.tables.items():
        _write_csv(tmp / f"{_safe_name(name)}.csv", rows)
    for name, rgb in result.frames.items():
        save_png(rgb, tmp / "frames" / f"{_safe_name(name)}.png")
    for name, figure in result.figures.items():
        save_figure(figure, tmp / "plots" / f"{_safe_name(name)}.png")
    if result.models:
        from safetensors.torch import save_file

        (tmp / "models").mkdir()
        for name, state in result.models.items():
            path = tmp / "models" / f"{_safe_name(name)}.safetensors"
            if isinstance(state, bytes):  # a whole file, its metadata included
                path.write_bytes(state)
            else:
                save_file({k: v.contiguous() for k, v in state.items()}, str(path))
    for rel, content in result.files.items():
        target = tmp / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            target.write_bytes(content)
        else:
            target.write_text(content)
    summary = {
        "schema_version": SCHEMA_VERSION,
        "scenario": result.scenario,
        "status": result.status,
        "message": result.message,
        "started": stamp,
        "seed": config.get("seed"),
        "config": config,
        "execution": (execution or Execution()).to_dict(),
        "versions": versions(),
        "metrics": {k: float(v) for k, v in result.metrics.items()},
        "tables": result.tables,
    }
    (tmp / RESULTS).write_text(json.dumps(summary, indent=2, default=_plain))
    tmp.rename(final)
    return final


def _plain(value):
    """numpy scalars and other number-likes in tables become plain JSON numbers."""
    if hasattr(value, "item"):
        return value.item()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


def _write_csv(path: Path, rows: list[dict]) -> None:
    fields: list[str] = []
    for row in rows:
        fields.extend(k for k in row if k not in fields)
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)

