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
    # past ten series the default colour cycle repeats: use 20 colours, then vary the
    # marker (or line style), so every series stays tellable apart
    colours = plt.get_cmap("tab10" if len(figure.series) <= 10 else "tab20").colors
    markers, styles = "os^Dv<>p*h", ("-", "--", ":", "-.")
    for i, series in enumerate(figure.series):
        colour = colours[i % len(colours)]
        if figure.kind == "scatter":
            ax.scatter(series.x, series.y, label=series.name, s=14, color=colour,
                       marker=markers[(i // len(colours)) % len(markers)])
        else:
            ax.plot(series.x, series.y, label=series.name, color=colour,
                    linestyle=styles[(i // len(colours)) % len(styles)])
    ax.set_title(figure.title)
    ax.set_xlabel(figure.x_label)
    ax.set_ylabel(figure.y_label)
    if len(figure.series) > 6:  # many series: the legend goes beside the plot
        fig.set_size_inches(8.4, 4.4)
        ax.legend(fontsize=6, ncol=2 if len(figure.series) > 20 else 1,
                  loc="center left", bbox_to_anchor=(1.01, 0.5))
    elif len(figure.series) > 1:
        ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
