"""Robot frames as terminal text and as PNG files.

`to_text(rgb)` turns an RGB frame into a rich renderable of Unicode upper half blocks
(`▀`): the foreground colour paints the upper pixel, the background the lower one, so
each character cell shows two pixel rows in true colour. Styles are cached by colour
pair: a robot frame has few distinct colours, and building a rich `Style` is the cost.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from rich.color import Color
from rich.console import Console, ConsoleOptions, RenderResult
from rich.segment import Segment
from rich.style import Style

from common.errors import UserError

HALF_BLOCK = "▀"
_STYLES: dict[int, Style] = {}
_STYLE_CACHE_LIMIT = 1 << 16


def _style(code: int) -> Style:
    style = _STYLES.get(code)
    if style is None:
        if len(_STYLES) >= _STYLE_CACHE_LIMIT:
            _STYLES.clear()
        fg, bg = code >> 24, code & 0xFFFFFF
        style = Style.from_color(
            Color.from_rgb(fg >> 16, (fg >> 8) & 0xFF, fg & 0xFF),
            Color.from_rgb(bg >> 16, (bg >> 8) & 0xFF, bg & 0xFF),
        )
        _STYLES[code] = style
    return style


class TextFrame:
    """A frame prepared as rows of half-block segments (a rich renderable)."""

    def __init__(self, rgb: np.ndarray, columns: int | None = None) -> None:
        rgb = _checked(rgb)
        if columns is not None and columns != rgb.shape[1]:
            rows = max(2, round(rgb.shape[0] * columns / rgb.shape[1]))
            rgb = cv2.resize(rgb, (columns, rows + rows % 2), interpolation=cv2.INTER_AREA)
        if rgb.shape[0] % 2:
            rgb = np.concatenate([rgb, rgb[-1:]], axis=0)
        packed = (rgb[..., 0].astype(np.int64) << 16) | (rgb[..., 1].astype(np.int64) << 8) \
            | rgb[..., 2].astype(np.int64)
        codes = (packed[0::2] << 24) | packed[1::2]
        self.width = rgb.shape[1]
        self.height = codes.shape[0]
        self._lines = [self._line(row) for row in codes]

    @staticmethod
    def _line(row: np.ndarray) -> list[Segment]:
        # merge runs of equal colour pairs into one segment: fewer segments to print
        change = np.flatnonzero(np.diff(row)) + 1
        starts = np.concatenate([[0], change])
        ends = np.concatenate([change, [len(row)]])
        return [Segment(HALF_BLOCK * int(e - s), _style(int(row[s])))
                for s, e in zip(starts, ends, strict=True)]

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        newline = Segment.line()
        for line in self._lines:
            yield from line
            yield newline

    def __rich_measure__(self, console, options):
        from rich.measure import Measurement

        return Measurement(self.width, self.width)


def to_text(rgb: np.ndarray, columns: int | None = None) -> TextFrame:
    """A rich renderable of `rgb` (uint8 h×w×3), resized to `columns` wide if given."""
    return TextFrame(rgb, columns)


def save_png(rgb: np.ndarray, path: str | Path) -> Path:
    """Write an RGB frame as PNG (parent folders created)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), cv2.cvtColor(_checked(rgb), cv2.COLOR_RGB2BGR)):
        raise UserError(f"could not write PNG {str(path)!r}")
    return path


def _checked(rgb: np.ndarray) -> np.ndarray:
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError(f"expected a uint8 RGB frame (h, w, 3), got {rgb.dtype} {rgb.shape}")
    return rgb
