"""Figures (plain `scenarios.Figure` data) saved as PNG with matplotlib's Agg backend."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from scenarios.events import Figure


def save_figure(figure: Figure, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    for series in figure.series:
        if figure.kind == "scatter":
            ax.scatter(series.x, series.y, label=series.name, s=14)
        else:
            ax.plot(series.x, series.y, label=series.name)
    ax.set_title(figure.title)
    ax.set_xlabel(figure.x_label)
    ax.set_ylabel(figure.y_label)
    if len(figure.series) > 1:
        ax.legend(fontsize=7, ncol=2 if len(figure.series) > 6 else 1)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
