"""The sweep directory: `sweep.json` (the manifest), `runs/` (one run directory per cell),
`summary.csv`, `summary.json` and `cells.csv`.

The manifest is what makes a sweep resumable: it records every cell's config id, status,
attempts, worker and run directory, and is replaced atomically after every change, so a
crash or Ctrl-C leaves it describing exactly the cells whose run directories are complete.
A lock file keeps two `hri sweep` processes out of one directory.
"""

from __future__ import annotations

import fcntl
import json
import os
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from common.errors import UserError
from console.sweeps.grid import SEED, Axis, Cell, format_value

MANIFEST = "sweep.json"
SCHEMA_VERSION = 1
RUNS = "runs"


def now() -> str:
    return datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


class SweepDir:
    """An open (locked) sweep directory and its manifest, kept in memory and on disk."""

    def __init__(self, path: Path, manifest: dict[str, Any], lock_fd: int) -> None:
        self.path = path
        self.manifest = manifest
        self._lock_fd = lock_fd
        self._cells = {c["id"]: c for c in manifest["cells"]}

    @property
    def runs(self) -> Path:
        return self.path / RUNS

    def cell(self, cell_id: str) -> dict[str, Any]:
        return self._cells[cell_id]

    def finished(self, cell_id: str) -> bool:
        """ok in the manifest and its run directory complete on disk."""
        cell = self._cells.get(cell_id)
        return bool(cell and cell["status"] == "ok" and cell.get("run_dir")
                    and (self.path / cell["run_dir"] / "results.json").is_file())

    def update(self, cell_id: str, **fields: Any) -> None:
        self._cells[cell_id].update(fields)
        self.save()

    def set_status(self, status: str) -> None:
        self.manifest["status"] = status
        self.save()

    def save(self) -> None:
        self.manifest["updated"] = now()
        tmp = self.path / f".{MANIFEST}.tmp"
        tmp.write_text(json.dumps(self.manifest, indent=2))
        os.replace(tmp, self.path / MANIFEST)

    def close(self) -> None:
        os.close(self._lock_fd)

    def __enter__(self) -> SweepDir:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_sweep(path: str | Path, scenario: str, base: dict[str, Any], axes: list[Axis],
               cells: list[Cell], executor: dict[str, Any], key_metric: str = "") -> SweepDir:
    """Create or reopen the sweep at `path` for these cells.

    Reopening is for resuming or extending (more values, more seeds): the scenario, the
    grid keys and the base config must be those the directory was made with.
    """
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    lock_fd = os.open(path / ".lock", os.O_CREAT | os.O_RDWR)
    try:
        fcntl.flock(lock_fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(lock_fd)
        raise UserError(f"sweep directory {str(path)!r} is in use by another hri sweep"
                        ) from None
    try:
        manifest = _reopen(path, scenario, base, axes) if (path / MANIFEST).exists() else {
            "schema_version": SCHEMA_VERSION, "kind": "sweep", "scenario": scenario,
            "created": now(), "status": "new", "key_metric": key_metric, "base_config": base,
            "grid": {}, "cells": []}
    except UserError:
        os.close(lock_fd)
        raise
    for axis in axes:
        known = manifest["grid"].setdefault(axis.key, [])
        known.extend(v for v in axis.values if v not in known)
    ids = {c["id"] for c in manifest["cells"]}
    manifest["cells"].extend(
        {"id": c.id, "name": c.name, "values": c.values, "status": "pending", "attempts": 0,
         "worker": "", "run_dir": "", "error": "", "metrics": {}}
        for c in cells if c.id not in ids)
    manifest["executor"] = executor
    sweep = SweepDir(path, manifest, lock_fd)
    sweep.save()
    return sweep


def _reopen(path: Path, scenario: str, base: dict[str, Any], axes: list[Axis]) -> dict:
    manifest = read_sweep(path)
    where = f"sweep directory {str(path)!r}"
    if manifest["scenario"] != scenario:
        raise UserError(f"{where} holds a {manifest['scenario']} sweep, not {scenario}; "
                        "use another --out")
    if set(manifest["grid"]) != {a.key for a in axes}:
        raise UserError(f"{where} was made with grid keys "
                        f"{', '.join(manifest['grid']) or '(none)'}; use another --out")
    grid_keys = set(manifest["grid"]) | {SEED}
    old = {k: v for k, v in manifest["base_config"].items() if k not in grid_keys}
    new = {k: v for k, v in base.items() if k not in grid_keys}
    changed = sorted(k for k in old.keys() | new.keys() if old.get(k) != new.get(k))
    if changed:
        raise UserError(f"{where} was made with other values of {', '.join(changed)}; "
                        "use another --out")
    return manifest


def read_sweep(path: str | Path) -> dict[str, Any]:
    """The manifest of the sweep at `path` (with `path` added); `UserError` if malformed."""
    path = Path(path)
    file = path / MANIFEST
    try:
        manifest = json.loads(file.read_text())
    except FileNotFoundError:
        raise UserError(f"{str(path)!r} is not a sweep directory (no {MANIFEST})") from None
    except json.JSONDecodeError as exc:
        raise UserError(f"{file}: not valid JSON ({exc})") from None
    if not isinstance(manifest, dict) or manifest.get("kind") != "sweep" or not isinstance(
            manifest.get("cells"), list):
        raise UserError(f"{file}: not a sweep manifest")
    if manifest.get("schema_version") != SCHEMA_VERSION:
        raise UserError(f"{file}: schema_version {manifest.get('schema_version')!r} "
                        f"(this hri reads {SCHEMA_VERSION})")
    manifest["path"] = str(path)
    return manifest


def cell_rows(manifest: dict[str, Any]) -> list[dict[str, Any]]:
    """One flat row per cell, for a table view: grid values, status, attempts, worker, the
    key metric (if the scenario names one) and `run_dir`, the absolute path to open."""
    key = manifest.get("key_metric", "")
    rows = []
    for cell in manifest["cells"]:
        row: dict[str, Any] = {k: format_value(v) for k, v in cell["values"].items()}
        row.update(status=cell["status"], attempts=cell["attempts"], worker=cell["worker"])
        if key:
            row[key] = cell.get("metrics", {}).get(key)
        row["wall_time_s"] = cell.get("metrics", {}).get("wall_time_s")
        row["run_dir"] = (str(Path(manifest["path"]) / cell["run_dir"])
                          if cell.get("run_dir") else "")
        row["error"] = cell["error"].splitlines()[-1] if cell.get("error") else ""
        rows.append(row)
    return rows


def list_sweeps(parent: str | Path) -> list[dict[str, Any]]:
    """Sweep manifests in `parent` (and `parent` itself if it is one), newest first.

    Each has `path`, plus `counts` ({status: number of cells}) for a one-line overview;
    unreadable manifests are skipped (the Runs screen reports unreadable runs apart).
    """
    parent = Path(parent)
    if not parent.is_dir():
        return []
    candidates = [parent, *sorted(p for p in parent.iterdir() if p.is_dir())]
    out = []
    for path in candidates:
        if not (path / MANIFEST).is_file():
            continue
        try:
            manifest = read_sweep(path)
        except UserError:
            continue
        counts: dict[str, int] = {}
        for cell in manifest["cells"]:
            counts[cell["status"]] = counts.get(cell["status"], 0) + 1
        manifest["counts"] = counts
        out.append(manifest)
    return sorted(out, key=lambda m: m.get("created", ""), reverse=True)
