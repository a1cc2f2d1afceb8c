"""`FrameView`: a robot frame drawn with half-block characters, fitted to the pane.

The frame is scaled (OpenCV, area interpolation) to the pane's cells — two pixel rows per
character row — before `console.frames.to_text`, so a 640×480 render costs the same to
paint as a thumbnail and keeps its aspect ratio.
"""

from __future__ import annotations

import cv2
import numpy as np
from textual.message import Message
from textual.widgets import Static

from console import frames
from console.frames import TextFrame


def fitted_size(shape: tuple[int, ...], columns: int, rows: int) -> tuple[int, int]:
    """(width, height) in pixels of a frame of `shape` fitted into columns × 2·rows."""
    h, w = shape[:2]
    scale = min(columns / w, 2 * rows / h)
    return max(1, int(w * scale)), max(2, int(h * scale) // 2 * 2)


def fit(rgb: np.ndarray, columns: int, rows: int) -> np.ndarray:
    """`rgb` scaled to fit `columns` × `2·rows` pixels, aspect ratio kept."""
    h, w = rgb.shape[:2]
    size = fitted_size(rgb.shape, columns, rows)
    if size == (w, h):
        return rgb
    return cv2.resize(rgb, size, interpolation=cv2.INTER_AREA)


class FrameView(Static):
    """Shows the latest frame; `rgb` keeps it at full size for saving as PNG."""

    DEFAULT_CSS = "FrameView { width: 1fr; height: 1fr; content-align: center middle; }"

    def __init__(self, placeholder: str = "no frame yet", **kwargs) -> None:
        super().__init__(placeholder, **kwargs)
        self.placeholder = placeholder
        self.rgb: np.ndarray | None = None
        self.name_shown = ""

    @property
    def cells(self) -> tuple[int, int] | None:
        """(columns, rows) available for a frame, None before layout."""
        width, height = self.size
        return (width, height) if width >= 2 and height >= 1 else None

    def show(self, name: str, rgb: np.ndarray, text: TextFrame | None = None) -> None:
        """Show `rgb`; `text` is it already fitted and converted (by the worker thread)."""
        self.rgb, self.name_shown = rgb, name
        cells = self.cells
        if text is not None and cells is not None and \
                (text.width, 2 * text.height) == fitted_size(rgb.shape, *cells):
            self.update(text)
            return
        self._paint()

    def clear_frame(self) -> None:
        self.rgb, self.name_shown = None, ""
        self.update(self.placeholder)

    def on_resize(self) -> None:
        self._paint()
        self.post_message(self.Resized(self.cells))

    def _paint(self) -> None:
        cells = self.cells
        if self.rgb is None or cells is None:
            return
        self.update(frames.to_text(fit(self.rgb, *cells)))

    class Resized(Message):
        """The pane's size changed: whoever prepares frames for it should follow."""

        def __init__(self, cells: tuple[int, int] | None) -> None:
            super().__init__()
            self.cells = cells
