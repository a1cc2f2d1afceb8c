"""`FigurePlot`: a `scenarios.events.Figure` drawn in the terminal with plotext."""

from __future__ import annotations

from textual_plotext import PlotextPlot

from scenarios.events import Figure

MAX_POINTS = 400  # more points than cells only costs time: plotext draws ~1 per column


def thin(values: tuple[float, ...], step: int) -> list[float]:
    return list(values[::step]) if step > 1 else list(values)


class FigurePlot(PlotextPlot):
    """Replaces its plot with each `show(figure)`; live curves redraw in place."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.figure: Figure | None = None

    def show(self, figure: Figure) -> None:
        if figure == self.figure:
            return
        self.figure = figure
        plt = self.plt
        plt.clear_figure()
        for series in figure.series:
            step = max(1, len(series.x) // MAX_POINTS)
            xs, ys = thin(series.x, step), thin(series.y, step)
            if not xs:
                continue
            if figure.kind == "scatter":
                plt.scatter(xs, ys, label=series.name)
            else:
                plt.plot(xs, ys, label=series.name, marker="braille")
        plt.title(figure.title)
        plt.xlabel(figure.x_label)
        plt.ylabel(figure.y_label)
        self.refresh()
