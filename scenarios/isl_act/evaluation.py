"""What isl-act's protocols share: who is trained on what, the tables that come out, and
the held-out-performer cells several protocols score.

* **Held-out performer** (the run's main accuracy): leave-one-performer-out
  (`sklearn.model_selection.LeaveOneGroupOut`), so a test performer is never seen in
  training, as with a new user in front of the webcam.
* **Held-out illumination**: for every (performer p, light l) the model is trained on the
  videos of *other* performers under *other* lights and tested on p under l — neither the
  person nor the light was seen.

A *cell* is one (flow method, bin count, classifier) scored under held-out performer: one
keyed training (`cell_key`) whose job returns every video's prediction. The
`held-out-performer` protocol scores every cell, `flow-comparison` and `bin-comparison`
a few of the same (`CellProtocol`), so each cell is trained once whichever run them.
"""

from __future__ import annotations

from abc import abstractmethod
from collections import Counter
from collections.abc import Mapping
from typing import Any

import numpy as np
from sklearn.base import BaseEstimator, clone
from sklearn.decomposition import PCA
from sklearn.metrics import confusion_matrix
from sklearn.model_selection import LeaveOneGroupOut, cross_val_predict

from executors import Job
from scenarios import protocols as registry
from scenarios.components import Component
from scenarios.events import Events, Figure
from scenarios.isl_act.config import SCENARIO_NAME, IslActConfig
from scenarios.isl_act.data import IslData
from scenarios.protocols import Protocol, Step, Training
from scenarios.result import Result

Cell = tuple[str, int, str]
"""(flow method, bins, classifier name)."""
CELL_WEIGHT = 0.01
"""A cell's training is a few milliseconds: it goes after the heavy jobs of a batch."""


def held_out_performer(X: np.ndarray, y: np.ndarray, performers: np.ndarray,
                       classifier: BaseEstimator) -> np.ndarray:
    """Predictions of every video by a clone of `classifier` that never saw its performer."""
    return cross_val_predict(classifier, X, y, groups=performers, cv=LeaveOneGroupOut())


def held_out_illumination(X: np.ndarray, y: np.ndarray, performers: np.ndarray,
                          illuminations: np.ndarray, classifier: BaseEstimator
                          ) -> np.ndarray:
    """Predictions by models that saw neither the video's performer nor its light;
    "" where no such model can be trained (every other video shares one of the two)."""
    pred = np.full(len(y), "", dtype=object)
    for p in np.unique(performers):
        for light in np.unique(illuminations):
            test = (performers == p) & (illuminations == light)
            train = (performers != p) & (illuminations != light)
            if test.any() and len(np.unique(y[train])) == len(np.unique(y)):
                model = clone(classifier).fit(X[train], y[train])
                pred[test] = model.predict(X[test])
    return pred


def held_out_job(X: np.ndarray, y: np.ndarray, performers: np.ndarray,
                 classifier: Component, seed: int) -> np.ndarray:
    """An executor job: `held_out_performer` with the estimator `classifier` builds."""
    return held_out_performer(X, y, performers, classifier.build(seed=seed))


def illumination_job(X: np.ndarray, y: np.ndarray, performers: np.ndarray,
                     illuminations: np.ndarray, classifier: Component, seed: int
                     ) -> np.ndarray:
    """An executor job: `held_out_illumination` with the estimator `classifier` builds."""
    return held_out_illumination(X, y, performers, illuminations,
                                 classifier.build(seed=seed))


def single_performer(data: IslData) -> str:
    """Why `data` cannot hold a performer out ("" when it can)."""
    if len(np.unique(data.performers)) < 2:
        return "the videos have a single performer: nothing to hold out"
    return ""


def cell_key(cell: Cell) -> str:
    flow, bins, classifier = cell
    return f"held-out-performer/{flow}/{bins}bins/{classifier}"


def cell_training(config: IslActConfig, data: IslData, cell: Cell) -> Training:
    flow, bins, classifier = cell
    job = Job(held_out_job, (data.features(flow, bins), data.labels, data.performers,
                             config.classifiers()[classifier], config.seed),
              f"held-out performer: {flow}, {bins} bins, {classifier}")
    return Training(cell_key(cell), job, CELL_WEIGHT)


class CellProtocol(Protocol):
    """A protocol scored on held-out-performer cells (`cells`): it trains them (shared by
    key), and `--plan` lists a cell under the first selected protocol that scores it."""

    @abstractmethod
    def cells(self, config: IslActConfig, data: IslData) -> list[Cell]:
        """The cells this protocol scores."""

    def missing(self, config: IslActConfig, data: IslData) -> str:
        return single_performer(data)

    def trains(self, config: IslActConfig, data: IslData) -> list[Training]:
        return [cell_training(config, data, cell) for cell in self.cells(config, data)]

    def accuracy(self, trained: Mapping[str, Any], data: IslData, cell: Cell) -> float:
        return accuracy(data.labels, trained[cell_key(cell)])

    def steps(self, config: IslActConfig, data: IslData) -> list[Step]:
        """A row for the cells this protocol is the first to score (timed on one), and
        one for those an earlier protocol trains (nothing to time)."""
        earlier: dict[Cell, str] = {}
        for protocol in registry.selected(SCENARIO_NAME, config):
            if protocol.name == self.name:
                break
            if isinstance(protocol, CellProtocol):
                for cell in protocol.cells(config, data):
                    earlier.setdefault(cell, protocol.name)
        cells = self.cells(config, data)
        mine = [cell for cell in cells if cell not in earlier]
        out = []
        if mine:
            job = cell_training(config, data, mine[0]).job
            folds = len(np.unique(data.performers))
            out.append(Step(f"leave-one-performer-out ({folds} folds) of a flow × bins × "
                            "classifier cell", 1, lambda: job.fn(*job.args), "cell",
                            jobs=len(mine)))
        if len(mine) < len(cells):
            owners = ", ".join(dict.fromkeys(earlier[c] for c in cells if c in earlier))
            out.append(Step(f"its cells trained for {owners}", len(cells) - len(mine),
                            None, "cell"))
        return out


def publish(result: Result, events: Events, tables: Mapping[str, list[dict]],
            figures: Mapping[str, Figure] | None = None) -> None:
    """Tables and figures into `result`, and as events."""
    for name, rows in tables.items():
        result.tables[name] = rows
        events.table(name, rows)
    for name, figure in (figures or {}).items():
        result.figures[name] = figure
        events.figure(name, figure)


def accuracy(y: np.ndarray, pred: np.ndarray) -> float:
    scored = pred != ""
    return float(np.mean(y[scored] == pred[scored])) if scored.any() else float("nan")


def per_gesture_rows(y: np.ndarray, pred: np.ndarray, classes: list[str]) -> list[dict]:
    rows = []
    for c in classes:
        mine = y == c
        wrong = Counter(pred[mine & (pred != c)])
        rows.append({"gesture": c, "videos": int(mine.sum()),
                     "accuracy": float(np.mean(pred[mine] == c)),
                     "most_confused_with": wrong.most_common(1)[0][0] if wrong else ""})
    return rows


def confusion_rows(y: np.ndarray, pred: np.ndarray, classes: list[str]) -> list[dict]:
    """Confusion matrix as rows: the true class on each row, predicted counts across."""
    matrix = confusion_matrix(y, pred, labels=classes)
    return [{"true": c, **{p: int(n) for p, n in zip(classes, row, strict=True)}}
            for c, row in zip(classes, matrix, strict=True)]


def group_rows(key: str, groups: np.ndarray, y: np.ndarray, pred: np.ndarray) -> list[dict]:
    rows = []
    for g in np.unique(groups):
        mine = (groups == g) & (pred != "")
        rows.append({key: str(g), "videos": int(mine.sum()),
                     "accuracy": float(np.mean(y[mine] == pred[mine])) if mine.any() else None})
    return rows


def feature_space_figure(X: np.ndarray, y: np.ndarray, classes: list[str]) -> Figure:
    """The paper's Fig. 12: every video's feature and each gesture's mean, projected
    onto the two principal components of the features."""
    pca = PCA(n_components=2).fit(X)
    points = pca.transform(X)
    means = pca.transform(np.stack([X[y == c].mean(axis=0) for c in classes]))
    lines = {c: (points[y == c, 0], points[y == c, 1]) for c in classes}
    lines["gesture means"] = (means[:, 0], means[:, 1])
    share = pca.explained_variance_ratio_
    return Figure.lines("Feature space: orientation histograms (PCA) and gesture means",
                        lines, f"PC1 ({share[0]:.0%})", f"PC2 ({share[1]:.0%})", "scatter")


def pattern_figure(X: np.ndarray, y: np.ndarray, gestures: list[str], bins: int) -> Figure:
    """The paper's Figs. 8–9: the mean orientation histogram of a few gestures."""
    centres = np.arange(bins) * 360.0 / bins
    lines = {g: (centres, X[y == g].mean(axis=0)) for g in gestures if (y == g).any()}
    return Figure.lines(f"Mean orientation histogram ({bins} bins)", lines,
                        "direction (degrees, 0 = right, 90 = up)", "share of moving cells")
