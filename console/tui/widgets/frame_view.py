"""`FrameView`: a robot frame drawn with half-block characters, fitted to the pane.

The frame is scaled (OpenCV, area interpolation) to the pane's cells — two pixel rows per
character row — before `console.frames.to_text`, so a 640×480 render costs the same to
paint as a thumbnail and keeps its aspect ratio.
"""

from __future__ import annotations

import cv2
import numpy as np
from textual.widgets import Static

from console import frames


def fit(rgb: np.ndarray, columns: int, rows: int) -> np.ndarray:
    """`rgb` scaled to fit `columns` × `2·rows` pixels, aspect ratio kept."""
    h, w = rgb.shape[:2]
    scale = min(columns / w, 2 * rows / h)
    size = (max(1, int(w * scale)), max(2, int(h * scale) // 2 * 2))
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

    def show(self, name: str, rgb: np.ndarray) -> None:
        self.rgb, self.name_shown = rgb, name
        self._paint()

    def clear_frame(self) -> None:
        self.rgb, self.name_shown = None, ""
        self.update(self.placeholder)

    def on_resize(self) -> None:
        self._paint()

    def _paint(self) -> None:
        if self.rgb is None or self.size.width < 2 or self.size.height < 1:
            return
        self.update(frames.to_text(fit(self.rgb, self.size.width, self.size.height)))
