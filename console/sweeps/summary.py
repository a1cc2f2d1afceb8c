"""The sweep's summary table: one row per grid point, each metric as mean ± SD over seeds.

Written as `summary.csv` (flat: `<metric>.mean`, `<metric>.sd` columns) and
`summary.json` (the same rows, plus the grid keys and the metric names). The SD is the
sample SD (ddof = 1); with one seed it is empty (JSON null), not zero. Beside them
`cells.csv` holds what the means are taken over: one row per cell (its grid values with
the seed, status, run directory and every metric), so a figure can be judged per seed.
"""

from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path
from typing import Any

from console.sweeps.grid import SEED, format_value

CSV_NAME, JSON_NAME, CELLS_NAME = "summary.csv", "summary.json", "cells.csv"


def summarize(manifest: dict[str, Any]) -> dict[str, Any]:
    """Rows grouped by the grid values other than the seed, in the manifest's cell order."""
    keys = [k for k in manifest["grid"] if k != SEED]
    groups: dict[str, list[dict]] = {}
    for cell in manifest["cells"]:
        group = json.dumps([cell["values"].get(k) for k in keys])
        groups.setdefault(group, []).append(cell)
    metric_names: list[str] = []
    for cell in manifest["cells"]:
        metric_names.extend(m for m in cell.get("metrics", {}) if m not in metric_names)
    rows = []
    for cells in groups.values():
        ok = [c for c in cells if c["status"] == "ok"]
        row: dict[str, Any] = {k: format_value(cells[0]["values"].get(k)) for k in keys}
        row["seeds"] = "+".join(str(c["values"][SEED]) for c in ok if SEED in c["values"])
        row["cells_ok"] = len(ok)
        row["cells_failed"] = sum(c["status"] == "failed" for c in cells)
        row["cells_pending"] = len(cells) - len(ok) - row["cells_failed"]
        for name in metric_names:
            values = [float(c["metrics"][name]) for c in ok if name in c.get("metrics", {})]
            mean, sd = _mean_sd(values)
            row[f"{name}.mean"], row[f"{name}.sd"] = mean, sd
        rows.append(row)
    return {"scenario": manifest["scenario"], "grid_keys": keys, "metrics": metric_names,
            "key_metric": manifest.get("key_metric", ""), "rows": rows}


def _mean_sd(values: list[float]) -> tuple[float | None, float | None]:
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return None, None
    mean = sum(finite) / len(finite)
    if len(finite) < 2:
        return mean, None
    return mean, math.sqrt(sum((v - mean) ** 2 for v in finite) / (len(finite) - 1))


def cell_rows(manifest: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per cell, in the manifest's order: grid values (the seed too), status, run
    directory and every metric the cell recorded (empty while it has none)."""
    return [{**{k: format_value(v) for k, v in cell["values"].items()},
             "status": cell["status"], "run_dir": cell.get("run_dir") or "",
             **cell.get("metrics", {})} for cell in manifest["cells"]]


def write_summary(path: str | Path, manifest: dict[str, Any]) -> dict[str, Any]:
    """Write `summary.csv`, `summary.json` and `cells.csv` into the sweep directory;
    return the summary."""
    path = Path(path)
    summary = summarize(manifest)
    tmp_json = path / f".{JSON_NAME}.tmp"
    tmp_json.write_text(json.dumps(summary, indent=2))
    _write_csv(path / CSV_NAME, summary["rows"])
    _write_csv(path / CELLS_NAME, cell_rows(manifest))
    os.replace(tmp_json, path / JSON_NAME)
    return summary


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    """Every key of any row a column, in first-seen order; replaced atomically."""
    fields: list[str] = []
    for row in rows:
        fields.extend(k for k in row if k not in fields)
    tmp = path.with_name(f".{path.name}.tmp")
    with tmp.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(tmp, path)
