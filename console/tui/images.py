"""Saving what a screen shows as PNG into a run directory (for papers and slides)."""

from __future__ import annotations

import re
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from console import frames
from scenarios.events import Figure


def slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", name).strip("-") or "image"


def stamp() -> str:
    return datetime.now(UTC).strftime("%H%M%S%f")[:-3]


def save_frame(rgb: np.ndarray, run_dir: Path, name: str) -> Path:
    """`<run>/frames/<name>-tui-<time>.png`: never overwrites the run's own frames."""
    return frames.save_png(rgb, run_dir / "frames" / f"{slug(name)}-tui-{stamp()}.png")


def save_figure(figure: Figure, run_dir: Path, name: str) -> Path:
    """`<run>/plots/<name>-tui-<time>.png`, drawn like the run's own plots."""
    from console.plots import save_figure as save

    return save(figure, run_dir / "plots" / f"{slug(name)}-tui-{stamp()}.png")
