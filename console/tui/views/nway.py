"""n-way one-shot accuracy in the teach-a-sign paper's Table 1 layout.

Columns are the n of the n-way rounds (largest first, as in the paper), rows the trial
sets (Test, Train), each cell `mean ± SD` in percent. Accepts either one row per round
(`{"split", "n_way", "accuracy"}`, the SD is then computed) or summary rows carrying
`mean` and `sd`/`std`.
"""

from __future__ import annotations

import re

import numpy as np

from console.tui.views.base import TableView, column_names, find_key
from console.tui.views.cells import as_percent, is_number

WAY_KEYS = ("n_way", "nway", "way", "ways", "n")
SPLIT_KEYS = ("split", "trials", "trial", "set", "data", "mode", "on")


def _way_key(keys: list[str]) -> str | None:
    return find_key(keys, *WAY_KEYS)


def matches(name: str, rows: list[dict]) -> bool:
    keys = column_names(rows)
    way = _way_key(keys)
    has_value = find_key(keys, "mean", "accuracy", "acc") is not None
    named = re.search(r"n[_\- ]?way", name.lower()) is not None
    return has_value and way is not None and (named or way.lower() != "n")


def view(name: str, rows: list[dict]) -> TableView:
    keys = column_names(rows)
    way = _way_key(keys)
    split = find_key(keys, *SPLIT_KEYS)
    mean_key = find_key(keys, "mean")
    sd_key = find_key(keys, "sd", "std")
    value_key = mean_key or find_key(keys, "accuracy", "acc")
    cells: dict[tuple[str, int], list[float]] = {}
    sds: dict[tuple[str, int], float] = {}
    for row in rows:
        value = row.get(value_key)
        if not is_number(value) or not is_number(row.get(way)):
            continue
        key = (str(row.get(split, "all")) if split else "all", int(row[way]))
        cells.setdefault(key, []).append(float(value))
        if mean_key and sd_key and is_number(row.get(sd_key)):
            sds[key] = float(row[sd_key])
    scale = 100.0 if as_percent(v for vs in cells.values() for v in vs) else 1.0
    ways = sorted({n for _, n in cells}, reverse=True)
    splits = list(dict.fromkeys(s for s, _ in cells))
    out = []
    for s in splits:
        line = [s.capitalize()]
        for n in ways:
            values = cells.get((s, n))
            if not values:
                line.append("")
                continue
            mean = float(np.mean(values))
            sd = sds.get((s, n), float(np.std(values, ddof=1)) if len(values) > 1 else 0.0)
            line.append(f"{mean * scale:.2f} ± {sd * scale:.2f}")
        out.append(line)
    counts = sorted({len(v) for v in cells.values()})
    rounds = "" if mean_key else f" over {'/'.join(map(str, counts))} rounds"
    return TableView(
        kind="n-way", title=name, columns=["", *(f"{n}-way" for n in ways)], rows=out,
        caption=f"accuracy (%) mean ± SD{rounds}",
    )
