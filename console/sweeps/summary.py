"""The sweep's summary: one row per grid point, each metric's mean, SD and 95 % interval
over seeds; and paired differences between the values of a grid axis, seed by seed.

`summary.csv` (flat: `<metric>.mean`, `.sd`, `.ci95_lo`, `.ci95_hi`, `.n` columns) and
`summary.json` (the same rows, plus the grid keys, the metric names and the `paired`
rows). The SD is the sample SD (ddof = 1) and the interval the Student-t interval on the
mean (`common.stats`) over the seeds whose cells finished ok with a finite value; with one
seed both are empty (JSON null), not zero. `paired.csv` (and `paired` in summary.json)
compares each value of every grid axis with the axis's first value, the other axes held
fixed: the mean of the per-seed differences of the key metric (every metric when the
scenario names none or did not record it), over the seeds finished on both sides. Beside
them `cells.csv` holds what the means are taken over: one row per cell (its grid values
with the seed, status, run directory and every metric), so a figure can be judged per seed.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
import os
from pathlib import Path
from typing import Any

from common.stats import estimate, estimate_columns, paired_difference
from console.sweeps.grid import SEED, format_value

CSV_NAME, JSON_NAME, CELLS_NAME, PAIRED_NAME = ("summary.csv", "summary.json", "cells.csv",
                                                "paired.csv")


def summarize(manifest: dict[str, Any]) -> dict[str, Any]:
    """Rows grouped by the grid values other than the seed, in the manifest's cell order,
    and the paired differences along each grid axis (`paired`, for `paired_metrics`)."""
    keys = [k for k in manifest["grid"] if k != SEED]
    groups: dict[str, list[dict]] = {}
    for cell in manifest["cells"]:
        groups.setdefault(_group(cell, keys), []).append(cell)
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
            finite = [v for v in values if math.isfinite(v)]
            row.update(estimate_columns(name, estimate(finite, what=name) if finite else None))
        rows.append(row)
    key_metric = manifest.get("key_metric", "")
    compared = [key_metric] if key_metric in metric_names else metric_names
    return {"scenario": manifest["scenario"], "grid_keys": keys, "metrics": metric_names,
            "key_metric": key_metric, "rows": rows, "paired_metrics": compared,
            "paired": paired_rows(manifest, groups, keys, compared)}


def _group(cell: dict[str, Any], keys: list[str]) -> str:
    return json.dumps([cell["values"].get(k) for k in keys])


def paired_rows(manifest: dict[str, Any], groups: dict[str, list[dict]], keys: list[str],
                metrics: list[str]) -> list[dict[str, Any]]:
    """For every grid axis with two values or more: each later value against the axis's
    first value (its `baseline`), the other axes held at each of their combinations, one
    row per metric: the per-seed differences (value - baseline) over the seeds ok on both
    sides, their mean, SD and t interval (`diff.*`), and both sides' means over those
    seeds. A comparison without a common seed yet has empty figures."""
    out = []
    for axis in keys:
        values = manifest["grid"][axis]
        others = [k for k in keys if k != axis]
        for fixed in itertools.product(*(manifest["grid"][k] for k in others)):
            held = dict(zip(others, fixed, strict=True))
            sides = [groups.get(_group({"values": {**held, axis: v}}, keys)) for v in values]
            if sides[0] is None:
                continue
            for value, cells in zip(values[1:], sides[1:], strict=True):
                if cells is None:
                    continue
                where = {k: format_value({**held, axis: value}[k]) for k in keys}
                out.extend({"axis": axis, **where, "baseline": format_value(values[0]),
                            "metric": m, **_paired(cells, sides[0], m)} for m in metrics)
    return out


def _per_seed(cells: list[dict], metric: str) -> dict[Any, float]:
    """{seed: value} of the ok cells with a finite value of `metric`."""
    out = {}
    for cell in cells:
        value = cell.get("metrics", {}).get(metric)
        if cell["status"] == "ok" and value is not None and math.isfinite(float(value)):
            out[cell["values"].get(SEED)] = float(value)
    return out


def _paired(cells: list[dict], baseline: list[dict], metric: str) -> dict[str, Any]:
    a, b = _per_seed(cells, metric), _per_seed(baseline, metric)
    seeds = [s for s in a if s in b]
    row: dict[str, Any] = {"seeds": "+".join(str(s) for s in seeds if s is not None)}
    if not seeds:
        return {**row, "mean": None, "baseline_mean": None, **estimate_columns("diff", None)}
    xa, xb = [a[s] for s in seeds], [b[s] for s in seeds]
    diff = paired_difference(xa, xb, what=("value", "baseline"))
    return {**row, "mean": estimate(xa).mean, "baseline_mean": estimate(xb).mean,
            **diff.columns("diff")}


def cell_rows(manifest: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per cell, in the manifest's order: grid values (the seed too), status, run
    directory and every metric the cell recorded (empty while it has none)."""
    return [{**{k: format_value(v) for k, v in cell["values"].items()},
             "status": cell["status"], "run_dir": cell.get("run_dir") or "",
             **cell.get("metrics", {})} for cell in manifest["cells"]]


def write_summary(path: str | Path, manifest: dict[str, Any]) -> dict[str, Any]:
    """Write `summary.csv`, `summary.json`, `cells.csv` and (when a grid axis has two
    values or more) `paired.csv` into the sweep directory; return the summary."""
    path = Path(path)
    summary = summarize(manifest)
    tmp_json = path / f".{JSON_NAME}.tmp"
    tmp_json.write_text(json.dumps(summary, indent=2))
    _write_csv(path / CSV_NAME, summary["rows"])
    _write_csv(path / CELLS_NAME, cell_rows(manifest))
    if summary["paired"]:
        _write_csv(path / PAIRED_NAME, summary["paired"])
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
