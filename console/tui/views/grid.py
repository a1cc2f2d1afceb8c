"""Matrices drawn as heat-coloured grids: confusion matrices and Q-tables.

Confusion matrices put the true class on rows and the predicted class on columns; each
row is coloured relative to its own total, so a weak class stands out. Q-tables put
states on rows and actions on columns, coloured over the whole table, with each state's
greedy action in bold — the picture the RPS paper's Figs. 8–9 summarise over time.
"""

from __future__ import annotations

import re

from console.tui.views.base import TableView, column_names, find_key
from console.tui.views.cells import fmt, heat, is_number

TRUE_KEYS = ("true", "actual", "label", "truth", "true_class", "class")
PRED_KEYS = ("predicted", "pred", "prediction", "predicted_class")
COUNT_KEYS = ("count", "n", "value", "fraction")


def _label_key(rows: list[dict], preferred: tuple[str, ...]) -> str | None:
    keys = column_names(rows)
    key = find_key(keys, *preferred)
    if key is not None:
        return key
    return next((k for k in keys if not all(is_number(r.get(k)) for r in rows)), None)


def is_confusion(name: str, rows: list[dict]) -> bool:
    return "confusion" in name.lower() and _label_key(rows, TRUE_KEYS) is not None


def _wide(rows: list[dict], label: str) -> tuple[list[str], list[str], dict]:
    """(true classes, predicted classes, {(true, pred): value}) from either layout."""
    keys = column_names(rows)
    pred, count = find_key(keys, *PRED_KEYS), find_key(keys, *COUNT_KEYS)
    values: dict[tuple[str, str], float] = {}
    if pred is not None and count is not None:
        for row in rows:
            values[(str(row[label]), str(row[pred]))] = float(row.get(count) or 0)
        trues = list(dict.fromkeys(t for t, _ in values))
        preds = list(dict.fromkeys([*trues, *(p for _, p in values)]))
        return trues, preds, values
    preds = [k for k in keys if k != label and all(is_number(r.get(k, 0)) for r in rows)]
    trues = [str(r[label]) for r in rows]
    for row in rows:
        for p in preds:
            values[(str(row[label]), p)] = float(row.get(p) or 0)
    return trues, preds, values


def confusion_view(name: str, rows: list[dict]) -> TableView:
    label = _label_key(rows, TRUE_KEYS)
    trues, preds, values = _wide(rows, label)
    out = []
    for t in trues:
        line = [t]
        total = sum(values.get((t, p), 0.0) for p in preds)
        for p in preds:
            v = values.get((t, p), 0.0)
            line.append(heat(v, 0.0, total or 1.0, bold=(t == p)))
        out.append(line)
    return TableView(
        kind="confusion", title=name, columns=["true \\ predicted", *preds], rows=out,
        caption="rows: true class, columns: predicted; colour relative to the row total",
    )


def is_q_table(name: str, rows: list[dict]) -> bool:
    lowered = name.lower()
    named = re.search(r"(^|[^a-z])q([_\- ]?(table|values?)|$|[_\- /])", lowered) is not None
    if not named or not rows:
        return False
    label = _label_key(rows, ("state", "states", "s"))
    keys = column_names(rows)
    actions = [k for k in keys if k != label]
    return bool(actions) and all(is_number(r.get(a)) for r in rows for a in actions)


def q_table_view(name: str, rows: list[dict]) -> TableView:
    label = _label_key(rows, ("state", "states", "s"))
    keys = column_names(rows)
    actions = [k for k in keys if k != label]
    numbers = [float(r[a]) for r in rows for a in actions]
    low, high = (min(numbers), max(numbers)) if numbers else (0.0, 1.0)
    out = []
    for i, row in enumerate(rows):
        best = max(actions, key=lambda a: float(row[a]))
        state = fmt(row[label]) if label else str(i)
        out.append([state, *(heat(float(row[a]), low, high, f"{float(row[a]):.3f}",
                                  bold=(a == best)) for a in actions)])
    return TableView(
        kind="q-table", title=name, columns=[label or "state", *actions], rows=out,
        caption=f"Q-values, states × actions; bold = greedy action; {fmt(low)} … {fmt(high)}",
    )
