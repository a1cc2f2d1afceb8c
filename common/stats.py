"""How much a figure moves: a mean with its sample SD and Student-t interval, and paired
differences for comparisons made on the same units (people, rounds, games, seeds).

Why Student t and not the bootstrap: the units here are few — three seeds, five Roshambo
people, ten synthetic subjects. A percentile bootstrap of n = 3 values can only resample
ten distinct means, so its "95 %" interval is far too narrow (it never reaches past the
smallest and largest value); the t interval widens honestly with the t quantile as n
shrinks (12.7 SD/√n at n = 2, 4.30 at n = 3, 2.78 at n = 5). It assumes the unit means are
roughly normal, which averages over many windows or rounds are; with many units the two
agree anyway.

Why paired: when both sides were measured on the same units (the same held-out people,
the same seeds, the same games), most of the spread is shared — a hard person is hard for
every model. The mean of the per-unit differences, with the t interval of those
differences, removes what the sides share, so it can tell a real gap from the
person-to-person spread that two independent intervals would overlap on.

Reading an interval: a target inside it is met or missed by luck (another draw of seeds or
people may land on either side); for a "≥ target" goal, a target below `lo` is met beyond
the spread, one above `hi` missed beyond it. A paired interval that holds 0 does not tell
the two sides apart.

Inputs are figures our own code computed (metrics, table columns), so a NaN, an empty
sample or sides of different lengths is a bug upstream and raises a plain `ValueError`
that names it — not a `UserError`: a user's bad file or value is refused where it is read
(`sensors/`, the config), long before its numbers reach a statistic.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

LEVEL = 0.95


@dataclass(frozen=True)
class Estimate:
    """A sample's mean with its spread: sample SD (ddof 1) and the Student-t interval on
    the mean at `level`. With one value `sd`, `lo` and `hi` are `None` (unknown, not 0)."""

    mean: float
    sd: float | None
    n: int
    lo: float | None
    hi: float | None
    level: float = LEVEL

    @property
    def half_width(self) -> float | None:
        """Half the interval's width (`t · sd / √n`); `None` with one value."""
        return None if self.hi is None else (self.hi - self.lo) / 2

    def against(self, target: float) -> str | None:
        """Where `target` lies: `"below"` the interval (a "≥ target" goal is met beyond
        the spread), `"above"` it (missed beyond the spread), `"inside"` (met or missed by
        luck); `None` with one value."""
        if self.lo is None:
            return None
        return "below" if target < self.lo else "above" if target > self.hi else "inside"

    def columns(self, prefix: str) -> dict[str, float | int | None]:
        """`{prefix}.mean`, `.sd`, `.ci95_lo`, `.ci95_hi`, `.n`: flat table columns."""
        return estimate_columns(prefix, self)

    def __format__(self, spec: str) -> str:
        """`f"{e:.3f}"` → `0.913 ± 0.022 [0.858, 0.968] n=3` (mean ± SD [interval])."""
        spec = spec or ".4g"
        if self.sd is None:
            return f"{self.mean:{spec}} (n={self.n})"
        return (f"{self.mean:{spec}} ± {self.sd:{spec}} "
                f"[{self.lo:{spec}}, {self.hi:{spec}}] n={self.n}")


def interval_name(level: float = LEVEL) -> str:
    """`ci95` for 0.95: the stem of the interval's column names."""
    return f"ci{level * 100:g}"


def estimate_columns(prefix: str, est: Estimate | None,
                     level: float = LEVEL) -> dict[str, float | int | None]:
    """An estimate as flat columns (all `None` and n 0 when there is no estimate)."""
    ci = interval_name(est.level if est is not None else level)
    if est is None:
        return {f"{prefix}.mean": None, f"{prefix}.sd": None, f"{prefix}.{ci}_lo": None,
                f"{prefix}.{ci}_hi": None, f"{prefix}.n": 0}
    return {f"{prefix}.mean": est.mean, f"{prefix}.sd": est.sd, f"{prefix}.{ci}_lo": est.lo,
            f"{prefix}.{ci}_hi": est.hi, f"{prefix}.n": est.n}


def _finite(values: Iterable[Any], what: str) -> list[float]:
    out = []
    for i, value in enumerate(values):
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{what}[{i}] is {value!r}, not a number") from None
        if not math.isfinite(number):
            raise ValueError(f"{what}[{i}] is {number} (every value must be finite)")
        out.append(number)
    if not out:
        raise ValueError(f"{what}: no values")
    return out


def t_quantile(probability: float, df: int) -> float:
    """Student t's quantile (`scipy.stats.t.ppf`)."""
    from scipy.stats import t  # here, so that importing `common` stays cheap

    return float(t.ppf(probability, df))


def estimate(values: Iterable[float], level: float = LEVEL, what: str = "values") -> Estimate:
    """Mean, sample SD and the Student-t interval `mean ± t(1-(1-level)/2, n-1) · sd/√n`.

    The mean and SD are computed exactly (Python's `statistics`, on rationals) and then
    rounded, so equal values give their value and an SD of exactly 0. `ValueError` naming
    `what` on no values or a NaN/infinite/non-numeric one.
    """
    if not 0 < level < 1:
        raise ValueError(f"level {level!r} must lie strictly between 0 and 1")
    xs = _finite(values, what)
    n = len(xs)
    mean = statistics.mean(xs)
    if n < 2:
        return Estimate(mean, None, n, None, None, level)
    sd = statistics.stdev(xs)
    half = t_quantile(1 - (1 - level) / 2, n - 1) * sd / math.sqrt(n)
    return Estimate(mean, sd, n, mean - half, mean + half, level)


def paired_difference(a: Sequence[float], b: Sequence[float], level: float = LEVEL,
                      what: tuple[str, str] = ("a", "b")) -> Estimate:
    """The mean of the per-unit differences `a[i] - b[i]` with its t interval.

    `a[i]` and `b[i]` must be the same unit (person, round, game, seed) measured on both
    sides. Identical sides give a difference of exactly 0 and (n ≥ 2) an interval of
    width exactly 0. `ValueError` naming the side on different lengths, no values or a
    NaN. `what` names the two sides in messages.
    """
    xa, xb = _finite(a, what[0]), _finite(b, what[1])
    if len(xa) != len(xb):
        raise ValueError(f"paired difference of {what[0]} ({len(xa)} values) and {what[1]} "
                         f"({len(xb)} values): each unit needs a value on both sides")
    return estimate([p - q for p, q in zip(xa, xb, strict=True)], level,
                    f"{what[0]} - {what[1]}")


def _by_unit(rows: Sequence[Mapping[str, Any]], unit: str) -> dict[Any, Mapping[str, Any]]:
    out: dict[Any, Mapping[str, Any]] = {}
    for i, row in enumerate(rows):
        if unit not in row:
            raise ValueError(f"row {i} has no unit column {unit!r} (columns: "
                             f"{', '.join(map(str, row))})")
        if row[unit] in out:
            raise ValueError(f"two rows for {unit}={row[unit]!r}: a paired difference needs "
                             "one row per unit")
        out[row[unit]] = row
    if not out:
        raise ValueError(f"no rows to pair by {unit!r}")
    return out


def _column(rows: Mapping[Any, Mapping[str, Any]], column: str, unit: str) -> list[float]:
    values = []
    for key, row in rows.items():
        value = row.get(column)
        if value is None:
            raise ValueError(f"{unit}={key!r} has no value in column {column!r}")
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{unit}={key!r}, column {column!r}: {value!r} is not a number"
                             ) from None
        if not math.isfinite(number):
            raise ValueError(f"{unit}={key!r}, column {column!r} is {number}")
        values.append(number)
    return values


def paired_row(rows: Sequence[Mapping[str, Any]], a: str, b: str, *, unit: str = "person",
               level: float = LEVEL) -> dict[str, Any]:
    """One table row comparing columns `a` and `b` of per-unit `rows` (one row per unit,
    e.g. per held-out person, with each model's accuracy as a column).

    Returns `{"a", "b", "unit", "mean_a", "mean_b", "diff.mean", "diff.sd", "diff.ci95_lo",
    "diff.ci95_hi", "diff.n"}` where diff = a - b per unit. Every row needs the unit key
    (unique) and a finite value in both columns, else `ValueError` naming the unit and the
    column: dropping a person from one side would make the comparison unpaired.
    """
    units = _by_unit(rows, unit)
    xa, xb = _column(units, a, unit), _column(units, b, unit)
    diff = paired_difference(xa, xb, level, (a, b))
    return {"a": a, "b": b, "unit": unit, "mean_a": statistics.mean(xa),
            "mean_b": statistics.mean(xb), **diff.columns("diff")}


def paired_rows(rows: Sequence[Mapping[str, Any]], columns: Iterable[str], baseline: str, *,
                unit: str = "person", level: float = LEVEL) -> list[dict[str, Any]]:
    """`paired_row(rows, c, baseline)` for every column `c` other than `baseline`."""
    return [paired_row(rows, c, baseline, unit=unit, level=level)
            for c in columns if c != baseline]


def spread_row(rows: Sequence[Mapping[str, Any]], columns: Iterable[str], *,
               unit: str = "person", level: float = LEVEL) -> dict[str, Any]:
    """The spread a per-unit table holds: for each column its `<column>.mean`, `.sd`,
    `.ci95_lo`, `.ci95_hi` and `.n` over the rows (one row per unit, as `paired_row`)."""
    units = _by_unit(rows, unit)
    out: dict[str, Any] = {"unit": unit}
    for column in columns:
        out.update(estimate(_column(units, column, unit), level, column).columns(column))
    return out
