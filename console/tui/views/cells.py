"""Cell formatting shared by the table views: numbers, percentages and heat colours."""

from __future__ import annotations

import math
from collections.abc import Iterable

from rich.text import Text

# from cool (low) to hot (high); readable with white text on 256-colour and true-colour terminals
_COLD = (35, 55, 120)
_HOT = (190, 55, 35)


def is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def fmt(value: object) -> str:
    """A plain value as a short string: floats with 4 significant digits, None as blank."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if value != 0 and (abs(value) >= 1e5 or abs(value) < 1e-3):
            return f"{value:.3g}"
        return f"{value:.4g}"
    return str(value)


def as_percent(values: Iterable[float]) -> bool:
    """True when every value looks like a fraction 0–1, so the view shows it ×100."""
    numbers = [float(v) for v in values if is_number(v)]
    return bool(numbers) and all(0.0 <= v <= 1.0 for v in numbers)


def percent(value: object, scale: bool) -> str:
    if not is_number(value):
        return fmt(value)
    number = float(value) * (100.0 if scale else 1.0)
    return f"{number:.2f}"


def heat(value: float, low: float, high: float, text: str | None = None,
         bold: bool = False) -> Text:
    """`text` on a background from cold (at `low`) to hot (at `high`)."""
    span = high - low
    t = 0.5 if span <= 0 or not math.isfinite(span) else (value - low) / span
    t = min(1.0, max(0.0, t))
    r, g, b = (round(c0 + (c1 - c0) * t) for c0, c1 in zip(_COLD, _HOT, strict=True))
    style = f"{'bold ' if bold else ''}white on rgb({r},{g},{b})"
    return Text(f" {fmt(value) if text is None else text} ", style=style, justify="right")
